"""Lights: validation, VTK round trips, PyVista's light kit placed as VTK places it, area-light samples."""

from __future__ import annotations

import math

import numpy as np
import pytest
import pyvista as pv
import vtk

import shadekit as sk


# -- validation -------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "cls", [sk.AmbientLight, sk.DirectionalLight, sk.Headlight, sk.PointLight, sk.SpotLight, sk.AreaLight]
)
def test_colour_and_intensity_are_validated_for_every_light(cls):
    name = cls.__name__
    with pytest.raises(sk.ValidationError, match=f"{name} intensity must be a finite number >= 0, got -0.5"):
        cls(intensity=-0.5)
    with pytest.raises(sk.ValidationError, match=f"{name} intensity must be a finite number >= 0, got nan"):
        cls(intensity=math.nan)
    with pytest.raises(sk.ValidationError, match=rf"{name} color must be an RGB triple with values in \[0, 1\]"):
        cls(color=(2, 0, 0))
    with pytest.raises(sk.ValidationError, match=f"{name} color must be an RGB triple of floats"):
        cls(color="nocolour")
    assert cls(color="red", intensity=2).color == (1.0, 0.0, 0.0)  # intensities above 1 are fine


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: sk.DirectionalLight(direction=(0, 0, 0)), "DirectionalLight direction must be a non-zero 3-vector"),
        (lambda: sk.DirectionalLight(direction=(0, 0)), r"DirectionalLight direction must have shape \(3,\)"),
        (lambda: sk.DirectionalLight(direction=(0, np.inf, 0)), "DirectionalLight direction must be finite"),
        (
            lambda: sk.DirectionalLight(frame="view"),
            "DirectionalLight frame must be one of 'world', 'camera'; got 'view'",
        ),
        (lambda: sk.PointLight(position=(0, 0)), r"PointLight position must have shape \(3,\)"),
        (
            lambda: sk.PointLight(attenuation=(0, 0, 0)),
            r"PointLight attenuation must be \(constant, linear, quadratic\), each >= 0 and not all zero",
        ),
        (lambda: sk.PointLight(attenuation=(1, -1, 0)), "each >= 0"),
        (lambda: sk.PointLight(attenuation=(1, 0)), r"PointLight attenuation must have shape \(3,\)"),
        (lambda: sk.PointLight(frame=None), "PointLight frame must be one of"),
        (
            lambda: sk.SpotLight(cone_angle=90),
            r"SpotLight cone_angle must be in \(0, 90\) degrees, got 90; VTK treats 90 and more as no cone: use PointLight",
        ),
        (lambda: sk.SpotLight(cone_angle=120), r"must be in \(0, 90\) degrees, got 120"),
        (lambda: sk.SpotLight(cone_angle=0), "SpotLight cone_angle must be a finite number > 0, got 0"),
        (lambda: sk.SpotLight(cone_angle=-10), "SpotLight cone_angle must be a finite number > 0"),
        (lambda: sk.SpotLight(cone_angle=math.nan), "SpotLight cone_angle must be a finite number > 0"),
        (lambda: sk.SpotLight(exponent=-1), "SpotLight exponent must be a finite number >= 0, got -1"),
        (
            lambda: sk.SpotLight(position=(1, 2, 3), focal_point=(1, 2, 3)),
            r"SpotLight position and focal_point must differ, both are \(1.0, 2.0, 3.0\)",
        ),
        (lambda: sk.SpotLight(attenuation=(0, 0, 0)), "SpotLight attenuation must be"),
        (
            lambda: sk.AreaLight(edge1=(1, 0, 0), edge2=(2, 0, 0)),
            "AreaLight edge1 .* and edge2 .* must span a rectangle",
        ),
        (lambda: sk.AreaLight(edge1=(0, 0, 0)), "must span a rectangle"),
        (
            lambda: sk.AreaLight(samples=(0, 4)),
            r"AreaLight samples must be two integers >= 1, such as \(4, 4\); got \(0, 4\)",
        ),
        (lambda: sk.AreaLight(samples=(2.5, 4)), "AreaLight samples must be two integers >= 1"),
        (lambda: sk.AreaLight(samples=4), "AreaLight samples must be two integers >= 1"),
        (lambda: sk.AreaLight(samples=(True, 2)), "AreaLight samples must be two integers >= 1"),
        (lambda: sk.AreaLight(samples=(2, 2, 2)), "AreaLight samples must be two integers >= 1"),
        (lambda: sk.AreaLight(attenuation=(-1, 0, 0)), "AreaLight attenuation must be"),
    ],
)
def test_constructor_validation(make, match):
    with pytest.raises(sk.ValidationError, match=match):
        make()


def test_spot_cone_just_below_90_is_a_spot():
    assert sk.SpotLight(cone_angle=89.999).cone_angle == 89.999


def test_directions_are_normalised_and_values_floats():
    light = sk.DirectionalLight(direction=(0, 3, -4))
    assert light.direction == (0.0, 0.6, -0.8)
    spot = sk.SpotLight(position=(0, 0, 2), focal_point=(0, 0, -3), cone_angle=20)
    assert spot.direction == (0.0, 0.0, -1.0)
    assert sk.PointLight(position=np.array([1, 2, 3])).position == (1.0, 2.0, 3.0)


def test_lights_are_immutable():
    light = sk.PointLight()
    with pytest.raises(AttributeError):
        light.position = (1, 1, 1)  # type: ignore[misc]


# -- to_vtk / from_vtk ----------------------------------------------------------------------------
ROUND_TRIP = [
    sk.DirectionalLight(direction=(1, -2, 0.5), color=(1, 0.5, 0.25), intensity=0.8),
    sk.DirectionalLight(direction=(0.3, 0.2, -1), intensity=0.5, frame="camera"),
    sk.PointLight(position=(1, 2, 3), attenuation=(1, 0.5, 0.25), color=(0.1, 0.2, 0.3), intensity=3.0),
    sk.PointLight(position=(0.5, 0, 1), frame="camera"),
    sk.SpotLight(
        position=(0, 0, 5),
        focal_point=(1, 1, 0),
        cone_angle=25,
        exponent=7,
        attenuation=(0, 0, 1),
        color=(0, 1, 0),
        intensity=1.5,
    ),
    sk.SpotLight(position=(0.2, 0.1, 1), focal_point=(0, 0, 0), cone_angle=10, frame="camera"),
    sk.Headlight(color=(1, 0.9, 0.8), intensity=0.6),
]


@pytest.mark.parametrize("light", ROUND_TRIP, ids=lambda lt: f"{type(lt).__name__}-{getattr(lt, 'frame', 'head')}")
def test_round_trip_through_vtk_light(light):
    back = sk.Light.from_vtk(light.to_vtk())
    if isinstance(light, sk.DirectionalLight):
        assert back.direction == pytest.approx(light.direction, rel=1e-15, abs=1e-16)
        assert back == type(light)(back.direction, light.color, light.intensity, light.frame)
    else:
        assert back == light


@pytest.mark.parametrize(
    "light, vtk_type, positional, cone",
    [
        (ROUND_TRIP[0], vtk.VTK_LIGHT_TYPE_SCENE_LIGHT, False, None),
        (ROUND_TRIP[1], vtk.VTK_LIGHT_TYPE_CAMERA_LIGHT, False, None),
        (ROUND_TRIP[2], vtk.VTK_LIGHT_TYPE_SCENE_LIGHT, True, 180.0),
        (ROUND_TRIP[3], vtk.VTK_LIGHT_TYPE_CAMERA_LIGHT, True, 180.0),
        (ROUND_TRIP[4], vtk.VTK_LIGHT_TYPE_SCENE_LIGHT, True, 25.0),
        (ROUND_TRIP[6], vtk.VTK_LIGHT_TYPE_HEADLIGHT, False, None),
    ],
)
def test_to_vtk_sets_vtks_own_fields(light, vtk_type, positional, cone):
    out = light.to_vtk()
    assert out.GetLightType() == vtk_type
    assert bool(out.GetPositional()) == positional
    assert out.GetDiffuseColor() == light.color and out.GetSpecularColor() == light.color
    assert out.GetIntensity() == light.intensity
    if cone is not None:
        assert out.GetConeAngle() == cone
        assert out.GetAttenuationValues() == light.attenuation
    if isinstance(light, sk.DirectionalLight):  # VTK's direction: position -> focal point
        d = np.subtract(out.GetFocalPoint(), out.GetPosition())
        np.testing.assert_allclose(d / np.linalg.norm(d), light.direction, rtol=1e-15)
    if isinstance(light, sk.SpotLight):
        assert out.GetPosition() == light.position and out.GetFocalPoint() == light.focal_point
        assert out.GetExponent() == light.exponent


def test_vtk_refusals():
    with pytest.raises(sk.ValidationError, match="an AmbientLight has no vtkLight"):
        sk.AmbientLight().to_vtk()
    with pytest.raises(sk.ValidationError, match=r"an AreaLight has no single vtkLight: give VTK its samples"):
        sk.AreaLight().to_vtk()
    light = vtk.vtkLight()
    light.SetExponent(500)
    assert light.GetExponent() == 128.0  # VTK clamps, so shadekit refuses rather than let it
    with pytest.raises(
        sk.ValidationError, match=r"SpotLight exponent=500.0 cannot go to VTK: vtkLight clamps it to \[0, 128\]"
    ):
        sk.SpotLight(exponent=500).to_vtk()


def test_from_vtk_light_kinds():
    d = vtk.vtkLight()  # VTK's default: a scene light at (0, 0, 1) shining at the origin
    assert sk.Light.from_vtk(d) == sk.DirectionalLight(direction=(0, 0, -1))
    p = vtk.vtkLight()
    p.SetPositional(True)
    p.SetConeAngle(90)  # 90 and more: no cone
    p.SetPosition(1, 1, 1)
    assert sk.Light.from_vtk(p) == sk.PointLight(position=(1, 1, 1))
    p.SetConeAngle(45)
    assert sk.Light.from_vtk(p) == sk.SpotLight(position=(1, 1, 1), focal_point=(0, 0, 0), cone_angle=45)
    pvl = pv.Light(position=(0, 2, 0), focal_point=(0, 0, 0), color="red", intensity=0.3, light_type="scene light")
    assert sk.Light.from_vtk(pvl) == sk.DirectionalLight(direction=(0, -1, 0), color=(1, 0, 0), intensity=0.3)


def test_from_vtk_uses_the_diffuse_colour():
    light = vtk.vtkLight()
    light.SetDiffuseColor(0.2, 0.4, 0.6)
    light.SetSpecularColor(1, 0, 0)
    assert sk.Light.from_vtk(light).color == (0.2, 0.4, 0.6)


def test_from_vtk_scene_light_with_a_transform_matrix_is_read_where_vtk_puts_it():
    light = pv.Light(
        position=(1, 0, 0), focal_point=(0, 0, 0), positional=True, cone_angle=30, light_type="scene light"
    )
    transform = vtk.vtkTransform()
    transform.Translate(0, 0, 5)
    transform.RotateZ(90)
    light.SetTransformMatrix(transform.GetMatrix())
    got = sk.Light.from_vtk(light)
    assert got.position == pytest.approx(light.GetTransformedPosition(), abs=1e-15)
    assert got.position == pytest.approx((0, 1, 5), abs=1e-15)
    assert got.focal_point == pytest.approx((0, 0, 5), abs=1e-15)


def test_from_vtk_refusals():
    with pytest.raises(sk.ValidationError, match="expected a vtkLight or pyvista.Light, got tuple"):
        sk.Light.from_vtk((0, 0, 1))
    off = vtk.vtkLight()
    off.SwitchOff()
    with pytest.raises(sk.ValidationError, match="switched off"):
        sk.Light.from_vtk(off)
    same = vtk.vtkLight()
    same.SetPosition(0, 0, 0)
    with pytest.raises(sk.ValidationError, match="DirectionalLight direction must be a non-zero 3-vector"):
        sk.Light.from_vtk(same)


def test_camera_frame_lights_need_a_camera():
    with pytest.raises(sk.ValidationError, match="DirectionalLight with frame='camera' needs a Camera"):
        sk.DirectionalLight(frame="camera").in_world()
    with pytest.raises(sk.ValidationError, match="a Headlight needs a Camera"):
        sk.Headlight().in_world()
    world = sk.PointLight(position=(1, 2, 3))
    assert world.in_world() is world


# -- PyVista's light kit, placed in the world as VTK places it ---------------------------------------
def vtk_world_geometry(renderer: vtk.vtkRenderer, light: vtk.vtkLight) -> tuple[np.ndarray, np.ndarray]:
    """Where VTK puts a light for rendering: its transformed position and focal point."""
    renderer.UpdateLightsGeometryToFollowCamera()  # headlights: camera pose; camera lights: TransformMatrix
    return np.array(light.GetTransformedPosition()), np.array(light.GetTransformedFocalPoint())


def kit_plotter(make_plotter):
    pl = make_plotter(window_size=(64, 48))
    pl.add_mesh(pv.Sphere(center=(1, -2, 0.5), radius=3))
    pl.screenshot()
    return pl


def test_pyvista_default_light_kit_is_read(make_plotter):
    pl = kit_plotter(make_plotter)
    lights = [sk.Light.from_vtk(lt) for lt in pl.renderer.lights]
    assert [type(lt).__name__ for lt in lights] == ["Headlight"] + ["DirectionalLight"] * 4
    assert all(lt.frame == "camera" for lt in lights[1:])
    # vtkLightKit with PyVista's settings: key 0.75, head 0.25, fill 0.25, two backs 0.75 / 3.5 each
    assert lights[1].intensity == 0.75
    assert sum(lt.intensity for lt in lights) == pytest.approx(0.25 + 0.75 + 0.25 + 2 * 0.75 / 3.5)


@pytest.mark.parametrize(
    "move",
    [
        lambda cam: None,
        lambda cam: (cam.Azimuth(40), cam.Elevation(25), cam.OrthogonalizeViewUp(), cam.Dolly(1.7), cam.Roll(15)),
    ],
)
def test_pyvista_light_kit_world_placement_is_vtks(make_plotter, move):
    pl = kit_plotter(make_plotter)
    move(pl.camera)
    camera = sk.Camera.from_vtk(pl.camera)
    for vtk_light in pl.renderer.lights:
        pos, fp = vtk_world_geometry(pl.renderer, vtk_light)
        vtk_direction = (fp - pos) / np.linalg.norm(fp - pos)
        placed = sk.Light.from_vtk(vtk_light, camera)
        assert isinstance(placed, sk.DirectionalLight) and placed.frame == "world"
        np.testing.assert_allclose(placed.direction, vtk_direction, rtol=0, atol=1e-14)
        # the vtkCamera itself may be passed as well
        np.testing.assert_allclose(sk.Light.from_vtk(vtk_light, pl.camera).direction, vtk_direction, atol=1e-14)


def test_positional_camera_light_placement_is_vtks(make_plotter):
    pl = kit_plotter(make_plotter)
    pl.remove_all_lights()
    spot = pv.Light(
        position=(0.3, -0.2, 1.5), focal_point=(0.1, 0, 0), light_type="camera light", positional=True, cone_angle=20
    )
    point = pv.Light(position=(-0.5, 0.5, 0.8), light_type="camera light", positional=True, cone_angle=120)
    pl.add_light(spot)
    pl.add_light(point)
    pl.camera.Azimuth(30)
    pl.camera.Dolly(0.6)
    camera = sk.Camera.from_vtk(pl.camera)
    for vtk_light in (spot, point):
        pos, fp = vtk_world_geometry(pl.renderer, vtk_light)
        placed = sk.Light.from_vtk(vtk_light, camera)
        np.testing.assert_allclose(placed.position, pos, rtol=1e-14, atol=1e-13)
        if isinstance(placed, sk.SpotLight):
            np.testing.assert_allclose(placed.focal_point, fp, rtol=1e-14, atol=1e-13)
            assert placed.cone_angle == 20
    assert isinstance(sk.Light.from_vtk(point), sk.PointLight)


def test_headlight_shines_along_the_view_direction():
    cam = sk.Camera(position=(3, 0, 4), focal_point=(0, 0, 0), view_up=(0, 1, 0))
    light = sk.Headlight(intensity=0.5).in_world(cam)
    assert light == sk.DirectionalLight(direction=(-0.6, 0, -0.8), intensity=0.5)


def test_camera_light_in_world_by_hand():
    # camera at (0, 0, 4) looking down -z: the camera-light frame is the world frame scaled by 4
    cam = sk.Camera(position=(0, 0, 4), focal_point=(0, 0, 0), view_up=(0, 1, 0))
    assert sk.PointLight(position=(0.5, 0, 1), frame="camera").in_world(cam).position == (2.0, 0.0, 4.0)
    light = sk.DirectionalLight(direction=(1, 0, 0), frame="camera").in_world(cam)
    assert light.direction == (1.0, 0.0, 0.0) and light.frame == "world"


# -- area lights -----------------------------------------------------------------------------------
def test_area_light_samples_are_stratified_cell_centres():
    area = sk.AreaLight(
        center=(1, 2, 3),
        edge1=(2, 0, 0),
        edge2=(0, 0, 1),
        samples=(2, 3),
        intensity=0.6,
        color=(1, 0.5, 0),
        attenuation=(1, 0, 0.5),
    )
    samples = area.sample()
    assert len(samples) == 6
    # edge1 split in 2 cells (centres at -1/4, +1/4 of it), edge2 in 3 (centres at -1/3, 0, +1/3)
    expected = [(1 + 2 * s, 2, 3 + t) for s in (-0.25, 0.25) for t in (-1 / 3, 0.0, 1 / 3)]
    np.testing.assert_allclose([p.position for p in samples], expected, rtol=0, atol=1e-15)
    assert all(isinstance(p, sk.PointLight) and p.frame == "world" for p in samples)
    assert all(p.color == (1.0, 0.5, 0.0) and p.attenuation == (1.0, 0.0, 0.5) for p in samples)
    assert all(p.intensity == pytest.approx(0.1) for p in samples)


@pytest.mark.parametrize("samples", [(1, 1), (4, 4), (3, 7), (16, 16)])
def test_area_light_intensities_sum_to_the_light(samples):
    area = sk.AreaLight(samples=samples, intensity=2.5)
    points = area.sample()
    assert len(points) == samples[0] * samples[1]
    assert math.fsum(p.intensity for p in points) == pytest.approx(2.5, rel=1e-15)
    centroid = np.mean([p.position for p in points], axis=0)
    np.testing.assert_allclose(centroid, area.center, atol=1e-15)
    # all samples inside the rectangle, none on its edge
    local = np.array([p.position for p in points]) - area.center
    assert np.all(np.abs(local[:, :2]) < 0.5)


def test_area_light_samples_are_deterministic():
    area = sk.AreaLight(center=(0, 0, 2), edge1=(1, 1, 0), edge2=(-1, 1, 0.5), samples=(5, 3))
    assert area.sample() == area.sample() == sk.AreaLight(**vars(area)).sample()


def test_one_sample_area_light_is_a_point_light_at_the_centre():
    area = sk.AreaLight(center=(1, 2, 3), samples=(1, 1), intensity=0.7, attenuation=(1, 0, 1))
    assert area.sample() == [sk.PointLight(position=(1, 2, 3), attenuation=(1, 0, 1), intensity=0.7)]


def test_area_light_samples_go_to_vtk_as_point_lights():
    area = sk.AreaLight(samples=(2, 2))
    vtk_lights = [p.to_vtk() for p in area.sample()]
    assert all(lt.GetPositional() and lt.GetConeAngle() >= 90 for lt in vtk_lights)
    assert [sk.Light.from_vtk(lt) for lt in vtk_lights] == area.sample()


# -- the deprecated alias -----------------------------------------------------------------------
def test_light_from_vtk_is_a_deprecated_alias_of_light_from_vtk_method():
    vtk_light = sk.SpotLight(position=(1, 1, 1), cone_angle=20).to_vtk()
    with pytest.warns(DeprecationWarning, match=r"light_from_vtk is deprecated: use shadekit\.Light\.from_vtk"):
        light = sk.light_from_vtk(vtk_light)
    assert light == sk.Light.from_vtk(vtk_light)
    with pytest.warns(DeprecationWarning), pytest.raises(sk.ValidationError, match="expected a vtkLight"):
        sk.light_from_vtk((0, 0, 1))
