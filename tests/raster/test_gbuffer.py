"""The rasterizer: coverage, fill rule, clipping, interpolation, G-buffer, determinism, and VTK's own pixels."""

from __future__ import annotations

import math

import numpy as np
import pytest
import pyvista as pv
import vtk
from shared import pixel_camera, polygon_mesh
from vtkmodules.util.numpy_support import vtk_to_numpy

import shadekit as sk


def vtk_cell_ids(scene: sk.Scene) -> np.ndarray:
    """VTK's own per-pixel cell ids (-1 on the background): an unlit render of ids packed in RGB.

    A raw VTK pipeline (no multisampling, no FXAA), the scene's camera with its clipping
    range, read back with ``vtkWindowToImageFilter`` and flipped to row 0 at the top.
    """
    width, height = scene.window_size
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(width, height)
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0, 0, 0)
    renderer.SetUseFXAA(False)
    window.AddRenderer(renderer)
    base = 0
    for actor in scene.actors:
        mesh = pv.PolyData(actor.mesh.points, actor.mesh.faces)
        ids = np.arange(mesh.n_cells) + 1 + base
        base += mesh.n_cells
        mesh.cell_data["ids"] = np.column_stack([ids & 255, (ids >> 8) & 255, (ids >> 16) & 255]).astype(np.uint8)
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(mesh)
        mapper.SetScalarModeToUseCellFieldData()
        mapper.SelectColorArray("ids")
        mapper.SetColorModeToDirectScalars()
        prop_actor = vtk.vtkActor()
        prop_actor.SetMapper(mapper)
        prop_actor.GetProperty().LightingOff()
        renderer.AddActor(prop_actor)
    renderer.SetActiveCamera(scene.camera.to_vtk())
    window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    assert renderer.GetActiveCamera().GetClippingRange() == pytest.approx(scene.camera.clipping_range)
    rgb = vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars()).reshape(height, width, 3)[::-1].astype(np.int64)
    window.Finalize()
    return rgb[..., 0] + (rgb[..., 1] << 8) + (rgb[..., 2] << 16) - 1


# -- coverage of single triangles and the fill rule --------------------------------------------------


def cross2(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def inside_centres(tri: np.ndarray, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Independent reference: which pixel centres lie inside a window-space triangle, and which lie within
    rounding (1/256 pixel, llvmpipe's subpixel grid) of one of its edges."""
    cx, cy = np.meshgrid(np.arange(width) + 0.5, np.arange(height)[::-1] + 0.5)
    dist = []
    for i in range(3):
        a, b = tri[i], tri[(i + 1) % 3]
        edge = b - a
        cross = edge[0] * (cy - a[1]) - edge[1] * (cx - a[0])
        dist.append(cross / np.hypot(*edge))
    dist = np.array(dist)
    sign = 1.0 if cross2(tri[1] - tri[0], tri[2] - tri[0]) > 0 else -1.0
    inside = np.all(sign * dist > 0, axis=0)
    near_edge = np.any(np.abs(dist) < 2.0 / 256, axis=0)
    return inside, near_edge


@pytest.mark.parametrize(
    "vertices",
    [
        [(3.3, 2.7), (121.9, 17.2), (40.4, 88.8)],
        [(100.05, 5.5), (10.5, 60.25), (115.7, 89.9)],
        [(0.5, 0.5), (127.5, 0.5), (0.5, 95.5)],  # edges through pixel centres
    ],
)
def test_single_triangle_coverage_matches_pixel_centres_and_area(vertices):
    width, height = 128, 96
    tri = np.array(vertices, float)
    mesh = polygon_mesh(tri - [width / 2, height / 2], [(0, 1, 2)])
    gb = sk.rasterize(sk.Scene(mesh, camera=pixel_camera(width, height), window_size=(width, height)))
    inside, near_edge = inside_centres(tri, width, height)
    assert np.array_equal(gb.mask[~near_edge], inside[~near_edge])
    area = 0.5 * abs(cross2(tri[1] - tri[0], tri[2] - tri[0]))
    perimeter = sum(np.hypot(*(tri[(i + 1) % 3] - tri[i])) for i in range(3))
    assert abs(int(gb.mask.sum()) - area) <= perimeter / 2 + 3


def test_fill_rule_square_on_pixel_centres_is_bottom_left():
    """A square whose edges run through pixel centres covers its left column and bottom row, not its right
    column and top row (OpenGL window coordinates, y up), as llvmpipe's fill rule says."""
    width, height = 16, 12
    # corners at the centres of pixel columns 2 and 6, window rows (from the bottom) 3 and 8
    x0, x1, y0, y1 = 2.5 - 8, 6.5 - 8, 3.5 - 6, 8.5 - 6
    square = polygon_mesh([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], [(0, 1, 2), (0, 2, 3)])
    scene = sk.Scene(square, camera=pixel_camera(width, height), window_size=(width, height))
    front, back = sk.coverage_count(scene)
    expected = np.zeros((height, width), int)
    expected[height - 1 - 7 : height - 3, 2:6] = 1  # window rows 3..7 are image rows 4..8
    assert np.array_equal(front, expected)
    assert not back.any()
    assert np.array_equal(vtk_cell_ids(scene) >= 0, expected == 1)


def test_shared_edges_through_pixel_centres_are_covered_once():
    """A fan of triangles whose edges all pass through pixel centres: every centre inside the polygon is
    covered exactly once (no cracks, no double hits)."""
    width, height = 40, 40
    centre = np.array([20.5, 20.5])
    ring = [centre + r for r in [(-15, -15), (0, -17), (15, -15), (17, 0), (15, 15), (0, 17), (-15, 15), (-17, 0)]]
    pts = [centre, *ring]
    faces = [(0, 1 + i, 1 + (i + 1) % 8) for i in range(8)]
    mesh = polygon_mesh(np.array(pts) - [width / 2, height / 2], faces)
    front, back = sk.coverage_count(sk.Scene(mesh, camera=pixel_camera(width, height), window_size=(width, height)))
    assert front.max() == 1 and not back.any()
    poly = np.array(ring)
    cx, cy = np.meshgrid(np.arange(width) + 0.5, np.arange(height)[::-1] + 0.5)
    strictly_inside = np.ones((height, width), bool)
    for i in range(8):
        a, b = poly[i], poly[(i + 1) % 8]
        strictly_inside &= (b[0] - a[0]) * (cy - a[1]) - (b[1] - a[1]) * (cx - a[0]) > 1e-9
    assert np.all(front[strictly_inside] == 1)


def _views(n: int, seed: int = 3):
    rng = np.random.default_rng(seed)
    for k in range(n):
        d = rng.normal(size=3)
        yield d / np.linalg.norm(d), k % 3 == 2


@pytest.mark.parametrize("name", ["icosphere", "torus"])
def test_closed_mesh_has_no_holes_and_no_double_front_hits(name):
    """Seen from outside, every pixel of a watertight surface is crossed by as many back faces as front faces;
    a convex one by exactly one of each."""
    if name == "icosphere":
        mesh = pv.Icosphere(nsub=3)
    else:
        mesh = pv.ParametricTorus(ringradius=1.0, crosssectionradius=0.35).clean().triangulate()
    convex = name == "icosphere"
    for direction, parallel in _views(10):
        up = (0, 0, 1) if abs(direction[2]) < 0.9 else (0, 1, 0)
        cam = sk.Camera.framing(mesh.bounds, (97, 73), direction=direction, view_up=up, parallel_projection=parallel)
        front, back = sk.coverage_count(sk.Scene(mesh, camera=cam, window_size=(97, 73)))
        assert front.sum() > 500
        assert np.array_equal(front, back)
        if convex:
            assert front.max() == 1


# -- VTK's own coverage and ids ---------------------------------------------------------------------------


@pytest.mark.slow
def test_coverage_and_cell_ids_match_vtk_pixel_for_pixel():
    bunny = pv.read(sk.DATA_DIR / "bunny.ply")  # shipped with shadekit: a real scan, non-convex
    meshes = [pv.Sphere(theta_resolution=80, phi_resolution=80), bunny, pv.Plane(i_resolution=20, j_resolution=20)]
    compared = coverage_disagree = id_disagree = 0
    for mesh in meshes:
        for direction, parallel in _views(3, seed=11):
            up = (0, 0, 1) if abs(direction[2]) < 0.9 else (0, 1, 0)
            cam = sk.Camera.framing(
                mesh.bounds, (240, 180), direction=direction, view_up=up, parallel_projection=parallel, view_angle=40.0
            )
            scene = sk.Scene(mesh, camera=cam, window_size=(240, 180))
            ours, theirs = sk.rasterize(scene).cell, vtk_cell_ids(scene)
            compared += ours.size
            coverage_disagree += int(np.count_nonzero((ours >= 0) != (theirs >= 0)))
            id_disagree += int(np.count_nonzero(ours != theirs))
    # measured here: both exactly 0 (llvmpipe's snapping and fill rule reproduced)
    assert coverage_disagree / compared <= 1e-4
    assert id_disagree / compared <= 1e-4


def test_camera_inside_mesh_and_near_plane_clipping_match_vtk():
    sphere = pv.Sphere(radius=1.0, theta_resolution=30, phi_resolution=30)
    inside = sk.Camera(
        position=(0.1, 0.05, 0.0),
        focal_point=(1, 0.2, 0.1),
        view_up=(0, 0, 1),
        view_angle=70,
        clipping_range=(0.01, 5.0),
    )
    scene = sk.Scene(sphere, camera=inside, window_size=(120, 90))
    gb = sk.rasterize(scene)
    assert gb.mask.all()  # every view ray leaves the sphere
    assert not gb.front_facing.any()  # from inside, the outward-wound faces are clockwise: back faces
    assert np.array_equal(gb.cell, vtk_cell_ids(scene))
    # a ground plane reaching behind the camera: its triangles cross the near plane and are clipped
    ground = pv.Plane(center=(0, 0, 0), direction=(0, 0, 1), i_size=40, j_size=40, i_resolution=4, j_resolution=4)
    low = sk.Camera(
        position=(0, 0, 0.5), focal_point=(0, 10, 0.5), view_up=(0, 0, 1), view_angle=50, clipping_range=(0.1, 100.0)
    )
    scene = sk.Scene(ground, camera=low, window_size=(120, 90))
    gb = sk.rasterize(scene)
    assert gb.mask[-1].all() and not gb.mask[0].any()  # ground below the horizon, sky above
    assert np.array_equal(gb.cell, vtk_cell_ids(scene))


@pytest.mark.parametrize("focal_point, view_up", [((0, 0, 1), (0, 1, 0)), ((0, 1, 0.5), (0, 0, 1))])
def test_eye_on_the_surface_matches_vtk(focal_point, view_up):
    # the eye at the sphere's pole: looking out, the fitted clipping range is (1.8e-21, 1.8e-18) and
    # clipped vertices had w = 0 in float32 (a ZeroDivisionError in the clipper); looking along the
    # tangent plane, half the view sees the inside of the sphere
    scene = sk.Scene(pv.Sphere(), camera=sk.Camera((0, 0, 0.5), focal_point, view_up), window_size=(40, 30))
    cells = sk.rasterize(scene).cell
    assert np.array_equal(cells, vtk_cell_ids(scene))
    assert np.count_nonzero(cells >= 0) == (0 if focal_point == (0, 0, 1) else 480)  # VTK's count
    assert np.all(np.isfinite(sk.render(scene, shading="phong")))


def test_mesh_behind_the_camera_is_not_drawn():
    cam = sk.Camera(position=(0, 0, 0), focal_point=(0, 0, 1), view_up=(0, 1, 0), clipping_range=(0.1, 10))
    gb = sk.rasterize(sk.Scene(pv.Sphere(center=(0, 0, -3)), camera=cam, window_size=(40, 30)))
    assert not gb.mask.any() and gb.fragments.index.size == 0
    assert np.all(gb.depth == 1.0) and np.all(gb.triangle == -1)


# -- interpolation ---------------------------------------------------------------------------------------


def test_perspective_correct_interpolation_on_a_tilted_quad():
    """Camera at the origin looking down -z with a 90 degree view: the centre of pixel (row 0, column 1) of a
    2x2 image looks along (0.5, 0.5, -1). The quad lies in the plane z = -4 - x/2, so that ray meets it at
    t = 16/3: (8/3, 8/3, -16/3). Screen-linear interpolation would give another point."""
    quad = pv.PolyData(np.array([[-4, -4, -2], [4, -4, -6], [4, 4, -6], [-4, 4, -2]], float), faces=[4, 0, 1, 2, 3])
    near, far = 1.0, 10.0
    cam = sk.Camera(
        position=(0, 0, 0), focal_point=(0, 0, -1), view_up=(0, 1, 0), view_angle=90.0, clipping_range=(near, far)
    )
    gb = sk.rasterize(sk.Scene(quad, camera=cam, window_size=(2, 2)))
    assert gb.mask.all()
    expected = {(0, 1): (0.5, 0.5), (0, 0): (-0.5, 0.5), (1, 0): (-0.5, -0.5), (1, 1): (0.5, -0.5)}
    for (row, col), (dx, dy) in expected.items():
        t = 4.0 / (1.0 - dx / 2)  # -t = -4 - (dx t) / 2
        point = np.array([dx * t, dy * t, -t])
        np.testing.assert_allclose(gb.position[row, col], point, atol=1e-12)
        # OpenGL window depth of eye distance t: ((f + n) / (f - n) - 2 f n / ((f - n) t) + 1) / 2
        depth = ((far + near) / (far - near) - 2 * far * near / ((far - near) * t) + 1) / 2
        assert gb.depth[row, col] == pytest.approx(depth, abs=1e-12)
        tri = gb.surfaces[0].triangles[gb.triangle[row, col]]
        np.testing.assert_allclose(gb.barycentric[row, col] @ quad.points[tri], point, atol=1e-12)
    # screen-linear weights would give another point: the quad's window-space interpolation at that pixel
    screen_linear = _screen_linear_position(quad.points, cam, (2, 2), (0, 1))
    assert np.linalg.norm(screen_linear - [8 / 3, 8 / 3, -16 / 3]) > 0.1


def _screen_linear_position(points, cam, size, pixel):
    """Affine (not perspective-correct) interpolation of world positions in window space, for contrast."""
    width, height = size
    clip = (cam.projection_matrix(width / height) @ cam.view_matrix() @ np.c_[points, np.ones(len(points))].T).T
    win = np.c_[(clip[:, 0] / clip[:, 3] + 1) * width / 2, (clip[:, 1] / clip[:, 3] + 1) * height / 2]
    row, col = pixel
    target = np.array([col + 0.5, height - row - 0.5])
    for tri in ((0, 1, 2), (0, 2, 3)):
        a, b, c = win[list(tri)]
        weights = np.linalg.solve(np.array([[a[0], b[0], c[0]], [a[1], b[1], c[1]], [1, 1, 1]]), [*target, 1])
        if np.all(weights >= -1e-12):
            return weights @ points[list(tri)]
    raise AssertionError("pixel outside the quad")


def test_parallel_projection_covers_the_predicted_rectangle():
    """Parallel scale 6 over 120 rows: 10 pixels per world unit. The unit square [0, 2] x [-1, 1] covers
    columns 80..99 and rows 50..69 (edges on pixel borders, so no rounding can move them)."""
    square = polygon_mesh([(0, -1), (2, -1), (2, 1), (0, 1)], [(0, 1, 2, 3)])
    cam = pixel_camera(160, 120, scale=0.1)
    gb = sk.rasterize(sk.Scene(square, camera=cam, window_size=(160, 120)))
    expected = np.zeros((120, 160), bool)
    expected[50:70, 80:100] = True
    assert np.array_equal(gb.mask, expected)
    assert set(np.unique(gb.cell[gb.mask])) == {0}
    assert gb.front_facing[gb.mask].all()
    # pixel (row 55, column 85) has its centre at world x = (85.5 - 80) / 10, y = (120 - 55.5 - 60) / 10
    np.testing.assert_allclose(gb.position[55, 85], [0.55, 0.45, 0.0], atol=1e-12)


# -- G-buffer contents ---------------------------------------------------------------------------------


def test_gbuffer_ids_depth_and_normals_on_a_cube():
    cube = pv.Cube()
    cam = sk.Camera(position=(0, 0, 5), focal_point=(0, 0, 0), view_up=(0, 1, 0))
    scene = sk.Scene(cube, camera=cam, window_size=(64, 64))
    gb = sk.rasterize(scene)
    surf = gb.surfaces[0]
    # facing the camera: the +z face only, with normal +z, front facing, depth from z = 0.5 (eye distance 4.5)
    faces = set(np.unique(gb.cell[gb.mask]).tolist())
    assert len(faces) == 1
    (face,) = faces
    np.testing.assert_allclose(surf.cell_normals[face], [0, 0, 1], atol=1e-12)
    # the 8 corners' point normals point along (+-1, +-1, 1); around the face centre they tilt symmetrically
    np.testing.assert_allclose(np.linalg.norm(gb.normal[gb.mask], axis=1), 1.0, atol=1e-12)
    assert np.all(gb.normal[gb.mask][:, 2] > 0.5)
    centre = gb.normal[31:33, 31:33]
    np.testing.assert_allclose(centre[:, ::-1, 0], -centre[:, :, 0], atol=1e-12)
    np.testing.assert_allclose(centre[::-1, :, 1], -centre[:, :, 1], atol=1e-12)
    assert np.all(centre[..., 2] > 0.99)
    np.testing.assert_allclose(gb.position[gb.mask][:, 2], 0.5, atol=1e-12)
    assert gb.front_facing[gb.mask].all() and not gb.front_facing[~gb.mask].any()
    near, far = scene.camera.clipping_range
    depth = ((far + near) / (far - near) - 2 * far * near / ((far - near) * 4.5) + 1) / 2
    np.testing.assert_allclose(gb.depth[gb.mask], depth, atol=1e-9)
    assert np.all(gb.depth[~gb.mask] == 1.0) and np.all(gb.actor[~gb.mask] == -1)
    np.testing.assert_allclose(gb.barycentric[gb.mask].sum(axis=1), 1.0, atol=1e-12)
    assert np.all(surf.triangle_cells[gb.triangle[gb.mask]] == gb.cell[gb.mask])


def test_nearer_mesh_occludes_and_actor_ids_follow_the_scene():
    far_sphere = pv.Sphere(center=(0, 0, -2), radius=1.5)
    near_sphere = pv.Sphere(center=(0.5, 0, 1), radius=0.5)
    cam = sk.Camera(position=(0, 0, 8), focal_point=(0, 0, 0), view_up=(0, 1, 0))
    scene = sk.Scene([far_sphere, near_sphere], camera=cam, window_size=(80, 60))
    gb = sk.rasterize(scene)
    assert set(np.unique(gb.actor).tolist()) == {-1, 0, 1}
    centre_of_near = gb.actor[30, 40 + 5]
    assert centre_of_near == 1
    assert np.array_equal(gb.cell, vtk_cell_ids(scene) - np.where(gb.actor == 1, far_sphere.n_cells, 0))


def test_non_triangle_cells_map_back_to_their_polygon():
    plane = pv.Plane(i_resolution=3, j_resolution=2)  # 6 quads
    gb = sk.rasterize(sk.Scene(plane, window_size=(60, 40)))
    assert set(np.unique(gb.cell[gb.mask]).tolist()) == set(range(6))


@pytest.mark.parametrize(
    "mesh, message",
    [
        (pv.PolyData(np.random.default_rng(0).random((5, 3))), "no polygons"),
        (pv.Line(), "no polygons"),
        (pv.PolyData(), "no polygons"),
    ],
)
def test_meshes_without_polygons_are_refused_clearly(mesh, message):
    with pytest.raises(sk.MeshError, match=message):
        sk.rasterize(sk.Scene(mesh))


@pytest.mark.filterwarnings("ignore::shadekit.GeometryWarning")  # the line's end points belong to no face
def test_lines_beside_polygons_are_ignored():
    mesh = pv.Plane(i_resolution=2, j_resolution=2) + pv.Line((-1, -1, 0), (1, 1, 0))
    gb = sk.rasterize(sk.Scene(mesh, window_size=(40, 30)))
    assert gb.mask.any() and gb.cell.max() < 4


def test_bad_arguments_are_refused():
    scene = sk.Scene(pv.Sphere(), window_size=(20, 10))
    with pytest.raises(sk.ValidationError, match="expected a shadekit Scene"):
        sk.rasterize(pv.Sphere())
    with pytest.raises(sk.ValidationError, match="window_size"):
        sk.rasterize(scene, window_size=(0, 10))


# -- determinism and the camera-independent cache -----------------------------------------------------


def test_bit_identical_across_runs_and_thread_counts(split_kernels):
    mesh = pv.Sphere(theta_resolution=200, phi_resolution=200)
    scene = sk.Scene(mesh, sk.Material(specular=0.6, specular_power=40), [sk.Headlight()], window_size=(320, 240))
    before = sk.threads()
    images, gbuffers = [], []
    try:
        for threads in (1, 2, 3, 1):  # 3: parts of unequal length
            sk.set_threads(threads)
            images.append(np.asarray(sk.render(scene)))
            gbuffers.append(sk.rasterize(scene))
    finally:
        sk.set_threads(before)
    for image, gb in zip(images[1:], gbuffers[1:]):
        assert np.array_equal(image, images[0])
        for a, b in zip(gb.fragments, gbuffers[0].fragments):
            assert np.array_equal(a, b)


def test_orbiting_reuses_the_cached_surface():
    actor = sk.MeshActor(pv.Sphere())
    scene = sk.Scene(actor, window_size=(40, 30))
    surface = actor.surface()
    gb = sk.rasterize(scene.replace(camera=sk.Camera(position=(3, 1, 2))))
    assert gb.surfaces[0] is surface
    actor.mesh.points = actor.mesh.points * 2.0  # a changed mesh gets a new surface
    assert actor.surface() is not surface
    assert sk.rasterize(scene).surfaces[0] is actor.surface()


def test_view_angle_and_aspect_follow_vtk():
    """The same camera at two window sizes: VTK's vertical view angle is kept, the width follows the aspect."""
    sphere = pv.Sphere(radius=1.0, theta_resolution=60, phi_resolution=60)
    cam = sk.Camera(position=(0, 0, 5), focal_point=(0, 0, 0), view_up=(0, 1, 0), view_angle=30)
    tall = sk.rasterize(sk.Scene(sphere, camera=cam, window_size=(100, 200)))
    wide = sk.rasterize(sk.Scene(sphere, camera=cam, window_size=(200, 100)))
    # the sphere's angular radius asin(1/5) over the half view angle of 15 degrees, in half-heights
    radius = math.tan(math.asin(0.2)) / math.tan(math.radians(15))
    assert tall.mask[:, 50].sum() == pytest.approx(radius * 200, abs=2)
    assert wide.mask[:, 100].sum() == pytest.approx(radius * 100, abs=2)
    assert wide.mask[50].sum() == pytest.approx(radius * 100, abs=2)


def test_renders_in_several_threads_at_once_match_one_alone():
    """Each thread keeps its own scratch memory, and the kernels' helper threads serve every caller."""
    from concurrent.futures import ThreadPoolExecutor

    scenes = [
        sk.Scene(pv.Sphere(theta_resolution=40 + 10 * k, phi_resolution=40), window_size=(160 + 16 * k, 120))
        for k in range(4)
    ]
    alone = [np.asarray(sk.render(s)) for s in scenes]
    with ThreadPoolExecutor(4) as pool:
        together = list(pool.map(lambda s: np.asarray(sk.render(s)), scenes * 3))
    assert all(np.array_equal(image, alone[k % 4]) for k, image in enumerate(together))


def test_a_scene_of_many_meshes_keeps_one_meshs_projection():
    """Scratch memory is kept for one mesh's projection, however many meshes a scene has; the others are let go."""
    from shadekit.raster.scratch import kept_bytes

    meshes = [pv.Sphere(center=(k, 0, 0), theta_resolution=80, phi_resolution=80) for k in range(5)]
    one = sk.Scene(meshes[0], window_size=(64, 48))
    sk.rasterize(one)
    kept = kept_bytes()
    many = sk.Scene(meshes, window_size=(64, 48))
    gb = sk.rasterize(many)
    assert kept_bytes() == kept  # the same frame buffers and the first mesh's projection
    assert set(np.unique(gb.actor[gb.mask]).tolist()) == {0, 1, 2, 3, 4}
    np.testing.assert_array_equal(sk.rasterize(many).cell, gb.cell)
