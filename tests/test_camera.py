"""Camera: matrices, clipping range and framing against VTK's own numbers; VTK round trips; validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
import pyvista as pv
import vtk
from pyvista import examples

import shadekit as sk


def matrix(m: vtk.vtkMatrix4x4) -> np.ndarray:
    return np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])


CAMERAS = [
    sk.Camera(position=(0, 0, 5), clipping_range=(1, 10)),
    sk.Camera(position=(3, 4, 5), focal_point=(0.5, -1, 2), view_up=(0, 0, 1), view_angle=40, clipping_range=(0.5, 20)),
    sk.Camera(
        position=(-2, 1, -3), focal_point=(1, 1, 1), view_up=(0.3, 1, 0.2), view_angle=12.5, clipping_range=(0.01, 1000)
    ),
    sk.Camera(
        position=(-2, 1, -3),
        focal_point=(1, 1, 1),
        view_up=(0.3, 1, 0.2),
        parallel_projection=True,
        parallel_scale=2.5,
        clipping_range=(0.1, 7),
    ),
    sk.Camera(
        position=(10, 0, 0),
        focal_point=(0, 0, 0),
        view_up=(0, 0, 1),
        parallel_projection=True,
        parallel_scale=0.3,
        clipping_range=(9, 11),
    ),
]


@pytest.mark.parametrize("cam", CAMERAS)
def test_view_matrix_is_vtks(cam):
    np.testing.assert_allclose(cam.view_matrix(), matrix(cam.to_vtk().GetViewTransformMatrix()), rtol=0, atol=1e-14)


@pytest.mark.parametrize("cam", CAMERAS)
@pytest.mark.parametrize("aspect", [1.0, 4 / 3, 0.6])
def test_projection_matrix_is_vtks(cam, aspect):
    vtk_m = matrix(cam.to_vtk().GetProjectionTransformMatrix(aspect, -1, 1))
    np.testing.assert_allclose(cam.projection_matrix(aspect), vtk_m, rtol=1e-14, atol=1e-14)


def test_projection_matrix_by_hand():
    cam = sk.Camera(position=(0, 0, 5), view_angle=90.0, clipping_range=(1, 3))
    # tan(45) = 1: x' = x / aspect, y' = y; z' = -(f + n)/(f - n) z - 2 f n / (f - n)
    expected = [[0.5, 0, 0, 0], [0, 1, 0, 0], [0, 0, -2, -3], [0, 0, -1, 0]]
    np.testing.assert_allclose(cam.projection_matrix(2.0), expected, atol=1e-15)
    par = sk.Camera(position=(0, 0, 5), parallel_projection=True, parallel_scale=2, clipping_range=(1, 3))
    np.testing.assert_allclose(
        par.projection_matrix(2.0), [[0.25, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, -1, -2], [0, 0, 0, 1]]
    )


def test_projection_matrix_clipping_range_argument():
    cam = sk.Camera(position=(0, 0, 5))
    with pytest.raises(sk.ValidationError, match="this Camera has no clipping_range"):
        cam.projection_matrix(1.0)
    with_range = sk.Camera(position=(0, 0, 5), clipping_range=(2, 8))
    np.testing.assert_array_equal(cam.projection_matrix(1.0, (2, 8)), with_range.projection_matrix(1.0))
    with pytest.raises(sk.ValidationError, match=r"clipping_range must be \(near, far\) with 0 < near < far"):
        cam.projection_matrix(1.0, (8, 2))
    with pytest.raises(sk.ValidationError, match="aspect must be a finite number > 0, got 0"):
        with_range.projection_matrix(0)


@pytest.mark.parametrize("cam", CAMERAS)
def test_camera_light_transform_is_vtks(cam):
    vtk_m = matrix(cam.to_vtk().GetCameraLightTransformMatrix())
    np.testing.assert_allclose(cam.camera_light_transform(), vtk_m, rtol=0, atol=1e-13)


def test_camera_light_frame_by_hand():
    # camera-light frame: camera at (0, 0, 1) looking at the origin, one unit = camera distance
    cam = sk.Camera(position=(0, 0, 4), focal_point=(0, 0, 0))
    m = cam.camera_light_transform()
    np.testing.assert_allclose(m @ [0, 0, 1, 1], [0, 0, 4, 1])  # the camera
    np.testing.assert_allclose(m @ [0, 0, 0, 1], [0, 0, 0, 1])  # the focal point
    np.testing.assert_allclose(m @ [1, 0, 1, 1], [4, 0, 4, 1])  # right of the camera, one distance away


def test_view_matrix_by_hand():
    cam = sk.Camera(position=(0, 0, 5), focal_point=(0, 0, 0), view_up=(0, 1, 0))
    np.testing.assert_allclose(cam.view_matrix() @ [1, 2, 0, 1], [1, 2, -5, 1])
    assert cam.direction_of_projection == (0.0, 0.0, -1.0) and cam.distance == 5.0


# -- clipping range, as vtkRenderer.ResetCameraClippingRange ----------------------------
CLIP_CASES = [
    (sk.Camera(position=(0, 0, 10)), (-1, 1, -1, 1, -1, 1)),
    (sk.Camera(position=(3, 4, 5), focal_point=(0.5, -1, 2), view_up=(0, 0, 1)), (-1, 2, -1, 1, 0, 3)),
    (sk.Camera(position=(0, 0, 10)), (-1, 1, -1, 1, 0, 0)),  # flat box face-on: VTK's minimum gap
    (sk.Camera(position=(0, 0, 10)), (0, 0, 0, 0, 0, 0)),  # a single point
    (sk.Camera(position=(0, 0, 10), parallel_projection=True, parallel_scale=3), (-1, 1, -1, 1, 0, 0)),
    (sk.Camera(position=(0, 0, 0.5)), (-1, 1, -1, 1, -1, 1)),  # camera inside the box
    (sk.Camera(position=(0, 0, -10), focal_point=(0, 0, -20)), (-1, 1, -1, 1, -1, 1)),  # box behind
    (
        sk.Camera(position=(1.3, -2.7, 0.4), focal_point=(0.1, 0.2, 0.3), view_up=(0, 0, 1), view_angle=50),
        (-0.3, 0.7, -1.1, 0.2, -0.5, 0.5),
    ),
]


@pytest.mark.parametrize("cam, bounds", CLIP_CASES)
def test_reset_clipping_range_is_vtks(cam, bounds):
    renderer = vtk.vtkRenderer()
    # 0 (the default) means "pick from the depth buffer": 0.001 for > 16 bits, as offscreen windows have
    renderer.SetNearClippingPlaneTolerance(sk.camera.NEAR_CLIPPING_PLANE_TOLERANCE)
    vtk_cam = cam.to_vtk()
    renderer.SetActiveCamera(vtk_cam)
    renderer.ResetCameraClippingRange(*bounds)
    assert cam.reset_clipping_range(bounds).clipping_range == pytest.approx(vtk_cam.GetClippingRange(), rel=1e-15)


def test_reset_clipping_range_by_hand():
    # box z in [-1, 1] seen from z = 10: near 9, far 11; expanded by half the gap each way
    # near = 0.99 * 9 - 2 * 0.5 = 7.91; far = 1.01 * 11 + (11 - 7.91) * 0.5 = 12.655
    cam = sk.Camera(position=(0, 0, 10)).reset_clipping_range((-1, 1, -1, 1, -1, 1))
    assert cam.clipping_range == pytest.approx((7.91, 12.655), rel=1e-15)


def test_offscreen_plotter_uses_the_same_near_tolerance(make_plotter):
    pl = make_plotter(window_size=(40, 30))
    pl.add_mesh(pv.Sphere())
    pl.screenshot()
    assert pl.renderer.GetNearClippingPlaneTolerance() == sk.camera.NEAR_CLIPPING_PLANE_TOLERANCE


def test_reset_clipping_range_validation():
    cam = sk.Camera()
    with pytest.raises(sk.ValidationError, match=r"bounds must have shape \(6,\), got shape \(4,\)"):
        cam.reset_clipping_range((0, 1, 0, 1))
    with pytest.raises(sk.ValidationError, match="min <= max"):
        cam.reset_clipping_range((1, 0, 0, 1, 0, 1))
    with pytest.raises(sk.ValidationError, match="bounds must be finite"):
        cam.reset_clipping_range((0, np.nan, 0, 1, 0, 1))


# -- framing, as Plotter.reset_camera() with PyVista's isometric view ------------------------
@pytest.mark.parametrize("window_size", [(800, 600), (300, 500), (256, 256)])
@pytest.mark.parametrize("load", [examples.load_airplane, lambda: pv.Sphere(center=(1, 2, -3), radius=0.2)])
def test_framing_is_pyvista_reset_camera(make_plotter, window_size, load):
    mesh = load()
    pl = make_plotter(window_size=window_size)
    pl.add_mesh(mesh)
    pl.reset_camera()
    pl.screenshot()  # the first render sets the isometric view and frames the mesh
    vtk_cam = pl.camera
    cam = sk.Camera.framing(mesh.bounds, window_size)
    np.testing.assert_allclose(cam.position, vtk_cam.position, rtol=1e-12)
    np.testing.assert_allclose(cam.focal_point, vtk_cam.focal_point, rtol=1e-12)
    np.testing.assert_allclose(cam.view_up, vtk_cam.up, rtol=1e-12)
    assert cam.parallel_scale == pytest.approx(vtk_cam.parallel_scale, rel=1e-12)
    assert cam.view_angle == vtk_cam.view_angle
    np.testing.assert_allclose(cam.clipping_range, vtk_cam.clipping_range, rtol=1e-12)


def test_framing_by_hand():
    # cube of side 2 at the origin: bounding-sphere radius sqrt(3); distance r / sin(15 deg)
    cam = sk.Camera.framing((-1, 1, -1, 1, -1, 1), direction=(0, 0, -1), view_up=(0, 1, 0))
    r = math.sqrt(3)
    assert cam.focal_point == (0.0, 0.0, 0.0)
    assert cam.position == pytest.approx((0, 0, r / math.sin(math.radians(15))))
    assert cam.parallel_scale == pytest.approx(r)
    # portrait window: the horizontal angle must hold the sphere; parallel scale / aspect
    tall = sk.Camera.framing((-1, 1, -1, 1, -1, 1), (300, 600), direction=(0, 0, -1), view_up=(0, 1, 0))
    half = math.atan(math.tan(math.radians(15)) * 0.5)
    assert tall.position[2] == pytest.approx(r / math.sin(half))
    assert tall.parallel_scale == pytest.approx(2 * r)


def test_framing_resets_a_parallel_view_up_like_vtk():
    cam = sk.Camera.framing((-1, 1, -1, 1, -1, 1), direction=(0, 0, -1), view_up=(0, 0, 1))
    renderer = vtk.vtkRenderer()
    vtk_cam = renderer.GetActiveCamera()
    vtk_cam.SetPosition(0, 0, 1)
    vtk_cam.SetFocalPoint(0, 0, 0)
    vtk_cam.SetViewUp(0, 0, 1)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(True)
    window.SetSize(800, 600)
    window.AddRenderer(renderer)
    vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)  # VTK warns about the reset view-up
    renderer.ResetCamera(-1, 1, -1, 1, -1, 1)
    assert cam.view_up == tuple(vtk_cam.GetViewUp()) == (-1.0, 0.0, 0.0)
    window.Finalize()


def test_framing_validation():
    with pytest.raises(
        sk.ValidationError, match=r"window_size must be \(width, height\), two integers in 1..16384, got \(800, 0\)"
    ):
        sk.Camera.framing((0, 1, 0, 1, 0, 1), (800, 0))
    with pytest.raises(sk.ValidationError, match="direction must be a non-zero 3-vector"):
        sk.Camera.framing((0, 1, 0, 1, 0, 1), direction=(0, 0, 0))


# -- VTK round trips -----------------------------------------------------------------------------
@pytest.mark.parametrize("cam", CAMERAS)
def test_round_trip_through_vtk_camera(cam):
    assert sk.Camera.from_vtk(cam.to_vtk()) == cam


def test_from_vtk_reads_a_pyvista_camera(make_plotter):
    pl = make_plotter(window_size=(64, 48))
    pl.add_mesh(pv.Cone())
    pl.camera.zoom(1.5)
    pl.camera.azimuth = 20
    pl.enable_parallel_projection()
    pl.screenshot()
    cam = sk.Camera.from_vtk(pl.camera)
    assert cam.position == pytest.approx(pl.camera.position, rel=1e-15)
    assert cam.focal_point == pl.camera.focal_point
    assert cam.parallel_projection and cam.parallel_scale == pl.camera.parallel_scale
    assert cam.clipping_range == pl.camera.clipping_range
    np.testing.assert_allclose(cam.view_matrix(), matrix(pl.camera.GetViewTransformMatrix()), atol=1e-14)


def test_to_vtk_without_clipping_range_keeps_vtks_default():
    assert sk.Camera().to_vtk().GetClippingRange() == vtk.vtkCamera().GetClippingRange()
    assert sk.Camera.from_vtk(vtk.vtkCamera()) == sk.Camera(clipping_range=vtk.vtkCamera().GetClippingRange())


def test_from_vtk_refuses_what_it_does_not_model():
    with pytest.raises(sk.ValidationError, match="needs a vtkCamera or pyvista.Camera, got str"):
        sk.Camera.from_vtk("camera")
    for setup, what in [
        (lambda c: c.SetUseHorizontalViewAngle(True), "UseHorizontalViewAngle on"),
        (lambda c: c.SetWindowCenter(0.2, 0), r"WindowCenter \(0.2, 0.0\)"),
        (lambda c: c.SetUseOffAxisProjection(True), "UseOffAxisProjection on"),
        (lambda c: c.SetViewShear(0.1, 0, 1), "ViewShear"),
    ]:
        cam = vtk.vtkCamera()
        setup(cam)
        with pytest.raises(sk.ValidationError, match=f"this one has {what}"):
            sk.Camera.from_vtk(cam)
    cam = vtk.vtkCamera()
    transform = vtk.vtkTransform()
    transform.Translate(1, 0, 0)
    cam.SetModelTransformMatrix(transform.GetMatrix())
    with pytest.raises(sk.ValidationError, match="ModelTransformMatrix"):
        sk.Camera.from_vtk(cam)


# -- validation --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"position": (0, 0, 0)}, r"Camera position and focal_point must differ, both are \(0.0, 0.0, 0.0\)"),
        ({"view_up": (0, 0, 0)}, "Camera view_up must be a non-zero 3-vector"),
        ({"view_up": (0, 0, 2)}, "Camera view_up .* must not be parallel to the view direction"),
        ({"position": (0, 0, np.nan)}, "Camera position must be finite"),
        ({"focal_point": (0, 0)}, r"Camera focal_point must have shape \(3,\), got shape \(2,\)"),
        ({"view_angle": 0}, "Camera view_angle must be a finite number > 0, got 0"),
        ({"view_angle": 179.5}, r"Camera view_angle must be in \(0, 179\] degrees"),
        ({"view_angle": "wide"}, "Camera view_angle must be a finite number > 0, got 'wide'"),
        ({"parallel_scale": -1}, "Camera parallel_scale must be a finite number > 0, got -1"),
        ({"clipping_range": (5, 2)}, r"Camera clipping_range must be \(near, far\) with 0 < near < far, got \(5, 2\)"),
        ({"clipping_range": (0, 2)}, "0 < near < far"),
        ({"clipping_range": (1, 2, 3)}, r"Camera clipping_range must have shape \(2,\)"),
    ],
)
def test_validation(kwargs, match):
    with pytest.raises(sk.ValidationError, match=match):
        sk.Camera(**kwargs)


def test_vtk_clamps_the_view_angle_we_refuse():
    cam = vtk.vtkCamera()
    cam.SetViewAngle(179.5)
    assert cam.GetViewAngle() == 179.0
    assert sk.Camera(view_angle=179).view_angle == 179.0
