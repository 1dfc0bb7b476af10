"""Shaded meshes: flat (cell) and Gouraud (point) lighting as mesh data, checked by hand, analytically and on screen."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv
from shared import unit

import shadekit as sk

NAMES = ("shade_rgb", "shade_ambient", "shade_diffuse", "shade_specular")
S60, C60 = math.sin(math.radians(60)), math.cos(math.radians(60))


def face_of(center: np.ndarray) -> str:
    """'+z', '-x', ... : which face of the unit cube at the origin a centroid belongs to."""
    axis = int(np.argmax(np.abs(center)))
    return ("+" if center[axis] > 0 else "-") + "xyz"[axis]


# -- flat shading of a cube, worked by hand ---------------------------------------------------------
# The light travels along -l with l = (0, sin 60, cos 60) (towards the light); the eye sits on the
# mirror ray of the top face's centroid, so r = v there: a specular peak.
LIGHT_L = np.array([0.0, S60, C60])
TOP = np.array([0.0, 0.0, 0.5])
EYE = TOP + 10 * np.array([0.0, -S60, C60])
CUBE_MATERIAL = sk.Material(ambient=0.1, diffuse=0.6, specular=0.3, specular_power=10)


@pytest.fixture
def cube_scene(cube) -> sk.Scene:
    lights = [sk.AmbientLight(intensity=1.0), sk.DirectionalLight(direction=-LIGHT_L)]
    return sk.Scene(cube, CUBE_MATERIAL, lights, camera=sk.Camera(position=EYE, view_up=(0, 0, 1)))


def test_shade_cells_cube_by_hand(cube_scene):
    shaded = sk.shade_cells(cube_scene)[0]
    # I = k_a L_a + k_d cos(theta) L_d + k_s (r.v)^alpha L_s, per face (white light, white material)
    expected_diffuse = {"+z": 0.6 * C60, "+y": 0.6 * S60, "-y": 0.0, "+x": 0.0, "-x": 0.0, "-z": 0.0}
    # +z: r = v exactly; +y: r = (0, sin 60, -cos 60) points away from the eye (r.v < 0), so no highlight
    expected_specular = {"+z": 0.3, "+y": 0.0, "-y": 0.0, "+x": 0.0, "-x": 0.0, "-z": 0.0}
    centers = shaded.cell_centers().points
    seen = set()
    for c, center in enumerate(centers):
        face = face_of(center)
        seen.add(face)
        np.testing.assert_allclose(shaded.cell_data["shade_ambient"][c], 0.1, rtol=1e-15)
        np.testing.assert_allclose(shaded.cell_data["shade_diffuse"][c], expected_diffuse[face], rtol=1e-14, atol=1e-16)
        np.testing.assert_allclose(
            shaded.cell_data["shade_specular"][c], expected_specular[face], rtol=1e-12, atol=1e-16
        )
        total = 0.1 + expected_diffuse[face] + expected_specular[face]
        np.testing.assert_allclose(shaded.cell_data["shade_rgb"][c], total, rtol=1e-12)
    assert seen == {"+x", "-x", "+y", "-y", "+z", "-z"}
    top = next(c for c, center in enumerate(centers) if face_of(center) == "+z")
    np.testing.assert_allclose(shaded.cell_data["shade_rgb"][top], 0.7, rtol=1e-12)


def test_shade_cells_leaves_the_input_untouched(cube_scene, cube):
    before = (cube.points.copy(), sorted(cube.array_names), cube.n_cells)
    shaded = sk.shade_cells(cube_scene)[0]
    assert shaded is not cube and shaded is not cube_scene.actors[0].mesh
    np.testing.assert_array_equal(cube.points, before[0])
    assert sorted(cube.array_names) == before[1] and not any(n.startswith("shade_") for n in cube.array_names)
    assert not cube.field_data.keys()
    # the output keeps the input's own arrays
    assert set(before[1]) <= set(shaded.array_names)


def test_shaded_arrays_names_shapes_and_field_data(cube_scene):
    cells = sk.shade_cells(cube_scene)[0]
    points = sk.shade_points(cube_scene)[0]
    for mesh, data, n in ((cells, cells.cell_data, cells.n_cells), (points, points.point_data, points.n_points)):
        for name in NAMES:
            assert data[name].shape == (n, 3) and data[name].dtype == np.float64
        np.testing.assert_allclose(
            data["shade_rgb"], data["shade_ambient"] + data["shade_diffuse"] + data["shade_specular"], rtol=1e-15
        )
        assert mesh.field_data["shade_overflow"].tolist() == [0]
        assert mesh.field_data["shade_model"].tolist() == ["phong"]
    assert not any(name in cells.point_data for name in NAMES)
    assert not any(name in points.cell_data for name in NAMES)


def test_one_shaded_mesh_per_scene_mesh_each_with_its_material():
    light = [sk.DirectionalLight(direction=(0, 0, -1))]
    red = sk.MeshActor(pv.Plane(), sk.Material(color="red", diffuse=0.5))
    blue = sk.MeshActor(pv.Plane(center=(2, 0, 0), i_resolution=3), sk.Material(color="blue", diffuse=1.0))
    shaded = sk.shade_cells(sk.Scene([red, blue], lights=light, camera=sk.Camera(position=(1, 0, 9))))
    assert len(shaded) == 2
    np.testing.assert_allclose(shaded[0].cell_data["shade_diffuse"], [[0.5, 0, 0]] * shaded[0].n_cells)
    np.testing.assert_allclose(shaded[1].cell_data["shade_diffuse"], [[0, 0, 1.0]] * shaded[1].n_cells)


# -- Gouraud vertex lighting on a sphere, against the analytic sphere -------------------------------
def test_shade_points_sphere_matches_the_analytic_sphere(sphere):
    material = sk.Material(ambient=0.2, diffuse=0.7, specular=0.5, specular_power=8)
    eye = np.array([0.0, 0.0, 6.0])
    lights = [sk.AmbientLight(intensity=0.5), sk.DirectionalLight(direction=(0, 0, -1))]
    scene = sk.Scene(sphere, material, lights, camera=sk.Camera(position=eye))
    shaded = sk.shade_points(scene)[0]
    p = np.asarray(sphere.points, dtype=np.float64)
    n = unit(p)  # the sphere's true normal is radial
    # how far pymeshlab's estimated normals are from it: the tolerance below is derived from this angle
    estimated = scene.actors[0].surface().point_normals
    delta = float(np.arccos(np.clip(np.sum(estimated * n, axis=1), -1, 1)).max())
    assert delta < math.radians(0.1)
    l = np.array([0.0, 0.0, 1.0])
    cos_theta = n @ l  # = z on the unit sphere
    np.testing.assert_allclose(shaded.point_data["shade_ambient"], 0.2 * 0.5, rtol=1e-15)
    # I_d = k_d cos(theta) L_d: |d cos| <= angle error
    diffuse = 0.7 * np.maximum(cos_theta, 0.0)
    assert np.abs(shaded.point_data["shade_diffuse"][:, 0] - diffuse).max() <= 0.7 * delta + 1e-7
    np.testing.assert_allclose(
        shaded.point_data["shade_diffuse"][:, 0], 0.7 * np.maximum(p[:, 2], 0), atol=0.7 * delta + 1e-6
    )
    # I_s = k_s (r.v)^alpha: r.v moves by at most 2 delta (the reflection doubles the angle), x^8 by 8 times that
    r = 2 * cos_theta[:, None] * n - l
    v = unit(eye - p)
    specular = 0.5 * np.where(cos_theta > 0, np.maximum(np.sum(r * v, axis=1), 0.0) ** 8, 0.0)
    assert np.abs(shaded.point_data["shade_specular"][:, 0] - specular).max() <= 0.5 * 8 * 2 * delta + 1e-6
    # the pole facing the light and the eye: r = v, the highlight peak k_s
    pole = int(np.argmax(p[:, 2]))
    terms = sum(shaded.point_data[name][pole] for name in NAMES[1:])
    np.testing.assert_allclose(terms, 0.1 + 0.7 + 0.5, rtol=1e-6)
    np.testing.assert_array_equal(shaded.point_data["shade_rgb"][pole], 1.0)  # clamped
    assert shaded.field_data["shade_overflow"][0] > 0
    # the dark half gets ambient light only
    dark = p[:, 2] < -0.05
    np.testing.assert_array_equal(shaded.point_data["shade_rgb"][dark], 0.1)


def test_shade_points_can_use_the_meshes_own_normals(sphere):
    radial = sphere.copy()
    radial.point_data["Normals"] = unit(radial.points) * 3  # normalised on use
    scene = sk.Scene(
        sk.MeshActor(radial, normals="mesh"),
        lights=sk.DirectionalLight(direction=(0, 0, -1)),
        camera=sk.Camera(position=(0, 0, 6)),
    )
    shaded = sk.shade_points(scene)[0]
    np.testing.assert_allclose(
        shaded.point_data["shade_diffuse"][:, 2],
        np.maximum(unit(np.asarray(radial.points, dtype=float))[:, 2], 0),
        rtol=1e-12,
        atol=1e-15,
    )


# -- overflow ----------------------------------------------------------------------------------------
def test_overflow_is_counted_in_field_data_and_clamping_is_the_callers_choice(cube):
    scene = sk.Scene(
        cube,
        sk.Material(ambient=1, diffuse=1, specular=1),
        [sk.AmbientLight(), sk.DirectionalLight(direction=(0, 0, -1))],
        camera=sk.Camera(position=(0, 0, 9)),
    )
    clamped = sk.shade_cells(scene)[0]
    centers = clamped.cell_centers().points
    top = next(c for c, center in enumerate(centers) if face_of(center) == "+z")
    # top face: 1 + 1 + (r.v)^1 with r = (0,0,1), v nearly (0,0,1): above 1 in 3 channels; other faces: exactly 1
    assert clamped.field_data["shade_overflow"].tolist() == [3]
    np.testing.assert_array_equal(clamped.cell_data["shade_rgb"][top], [1.0, 1.0, 1.0])
    raw = sk.shade_cells(scene, clamp=False)[0]
    assert raw.field_data["shade_overflow"].tolist() == [3]
    np.testing.assert_allclose(raw.cell_data["shade_rgb"][top], 3.0, rtol=1e-15)
    # the components are never clamped
    np.testing.assert_array_equal(clamped.cell_data["shade_ambient"], raw.cell_data["shade_ambient"])
    np.testing.assert_array_equal(np.delete(clamped.cell_data["shade_rgb"], top, 0), 1.0)


# -- colours from data ---------------------------------------------------------------------------------
def test_cell_colours_are_the_diffuse_and_ambient_colour():
    plane = pv.Plane(i_resolution=2, j_resolution=1)  # two cells, centroids at x = -0.25 and +0.25
    colours = np.array([[255, 0, 0], [0, 0, 255]], dtype=np.uint8)
    material = sk.Material(color="green", ambient=0.2, diffuse=0.5, specular=0.4, specular_power=5)
    eye = np.array([0.0, 0.0, 5.0])
    scene = sk.Scene(
        sk.MeshActor(plane, material, scalars=colours),
        lights=[sk.AmbientLight(intensity=0.5), sk.DirectionalLight(direction=(0, 0, -1))],
        camera=sk.Camera(position=eye),
    )
    shaded = sk.shade_cells(scene)[0]
    rgb = colours / 255.0
    for c, center in enumerate(shaded.cell_centers().points):
        k = 0 if center[0] < 0 else 1
        np.testing.assert_allclose(shaded.cell_data["shade_ambient"][c], 0.2 * 0.5 * rgb[k], rtol=1e-15)
        np.testing.assert_allclose(shaded.cell_data["shade_diffuse"][c], 0.5 * 1.0 * rgb[k], rtol=1e-15)
        # the highlight keeps the specular colour (white), not the data colour
        rv = unit(eye - center)[2]  # r = n = (0, 0, 1)
        np.testing.assert_allclose(shaded.cell_data["shade_specular"][c], 0.4 * rv**5, rtol=1e-6)


def test_point_colours_in_flat_shading_are_averaged_over_the_polygon():
    quad = pv.Plane(i_resolution=1, j_resolution=1)
    colours = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1.0]])
    scene = sk.Scene(
        sk.MeshActor(quad, scalars=colours, rgb=True),
        lights=sk.DirectionalLight(direction=(0, 0, -1)),
        camera=sk.Camera(position=(0, 0, 5)),
    )
    shaded = sk.shade_cells(scene)[0]
    np.testing.assert_allclose(shaded.cell_data["shade_diffuse"], [[0.5, 0.5, 0.5]], rtol=1e-15)
    gouraud = sk.shade_points(scene)[0]
    np.testing.assert_allclose(gouraud.point_data["shade_diffuse"], colours, rtol=1e-12)


def test_cell_colours_in_gouraud_shading_are_averaged_over_the_polygons_around_a_point():
    # one quad (red) beside two triangles (blue): a point shared by the quad and one triangle is half/half
    points = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0], [2, 1, 0.0]])
    mesh = pv.PolyData(points, faces=[4, 0, 1, 2, 3, 3, 1, 4, 5, 3, 1, 5, 2])
    colours = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, 0, 1.0]])
    scene = sk.Scene(
        sk.MeshActor(mesh, scalars=colours, rgb=True),
        lights=sk.DirectionalLight(direction=(0, 0, -1)),
        camera=sk.Camera(position=(1, 0.5, 5)),
    )
    diffuse = sk.shade_points(scene)[0].point_data["shade_diffuse"]
    # point 1 is used by the quad and both triangles: (red + 2 blue) / 3; point 2 by the quad and one triangle
    expected = [[1, 0, 0], [1 / 3, 0, 2 / 3], [0.5, 0, 0.5], [1, 0, 0], [0, 0, 1], [0, 0, 1]]
    np.testing.assert_allclose(diffuse, expected, rtol=1e-12, atol=1e-15)


def test_scalars_through_a_colormap_colour_the_shading():
    plane = pv.Plane(i_resolution=4, j_resolution=1)
    plane.cell_data["temperature"] = np.array([10.0, 20.0, 30.0, 40.0])
    actor = sk.MeshActor(plane, sk.Material(ambient=0.0, diffuse=1.0), scalars="temperature", cmap="coolwarm")
    scene = sk.Scene(actor, lights=sk.DirectionalLight(direction=(0, 0, -1)), camera=sk.Camera(position=(0, 0, 5)))
    shaded = sk.shade_cells(scene)[0]
    np.testing.assert_allclose(
        shaded.cell_data["shade_rgb"], sk.map_scalars(plane.cell_data["temperature"], "coolwarm"), rtol=1e-15
    )


# -- reflection models -------------------------------------------------------------------------------
def quad_scene(lights, tilt_deg: float, power: float, parallel: bool = True) -> sk.Scene:
    """A unit quad facing +z, seen from a camera tilted by ``tilt_deg`` about y, at distance 10."""
    t = math.radians(tilt_deg)
    cam = sk.Camera(position=(10 * math.sin(t), 0, 10 * math.cos(t)), parallel_projection=parallel)
    material = sk.Material(ambient=0.0, diffuse=1.0, specular=1.0, specular_power=power)
    return sk.Scene(pv.Plane(i_resolution=1, j_resolution=1), material, lights, camera=cam)


def test_models_by_hand_light_overhead_eye_at_30_degrees():
    # l = n = (0, 0, 1), v at 30 degrees: phong (r.v)^10 = cos(30)^10; blinn (n.h)^10 = cos(15)^10
    scene = quad_scene([sk.DirectionalLight(direction=(0, 0, -1))], 30, 10)
    spec = {m: sk.shade_cells(scene, model=m)[0].cell_data["shade_specular"][0, 0] for m in sk.MODELS}
    assert spec["phong"] == pytest.approx(math.cos(math.radians(30)) ** 10, rel=1e-12)
    assert spec["blinn-phong"] == pytest.approx(math.cos(math.radians(15)) ** 10, rel=1e-12)
    assert spec["vtk"] == pytest.approx(spec["phong"], rel=1e-12)
    for model in sk.MODELS:
        assert sk.shade_cells(scene, model=model)[0].field_data["shade_model"].tolist() == [model]


def test_vtk_model_floors_r_dot_v():
    # light from 45 degrees on +x, eye low on the +x side: r points away from the eye (r.v < 0)
    scene = quad_scene([sk.DirectionalLight(direction=(-1, 0, -1))], 80, 1.0, parallel=False)
    phong = sk.shade_cells(scene, model="phong")[0].cell_data
    vtk_ = sk.shade_cells(scene, model="vtk")[0].cell_data
    assert phong["shade_specular"][0, 0] == 0.0
    assert vtk_["shade_specular"][0, 0] == pytest.approx(sk.reflection.VTK_SPECULAR_FLOOR, rel=1e-12)
    np.testing.assert_allclose(vtk_["shade_diffuse"], phong["shade_diffuse"], rtol=1e-15)
    assert phong["shade_diffuse"][0, 0] == pytest.approx(math.cos(math.radians(45)), rel=1e-12)


def test_vtk_model_headlight_shortcut():
    # a lone headlight, parallel view at 30 degrees: the lecture's r.v = cos(60 deg); VTK uses n_z = cos(30 deg)
    scene = quad_scene([sk.Headlight()], 30, 10)
    phong = sk.shade_cells(scene, model="phong")[0].cell_data
    vtk_ = sk.shade_cells(scene, model="vtk")[0].cell_data
    assert phong["shade_diffuse"][0, 0] == pytest.approx(math.cos(math.radians(30)), rel=1e-12)
    assert phong["shade_specular"][0, 0] == pytest.approx(0.5**10, rel=1e-9)
    assert vtk_["shade_specular"][0, 0] == pytest.approx(math.cos(math.radians(30)) ** 10, rel=1e-9)


def test_spot_light_cone_edge_on_a_fine_plane():
    # a spot 1 above a plane, aimed straight down with a 30 degree cone: lit inside radius tan(30), dark outside
    plane = pv.Plane(i_size=4, j_size=4, i_resolution=80, j_resolution=80)
    spot = sk.SpotLight(position=(0, 0, 1), focal_point=(0, 0, 0), cone_angle=30, exponent=2)
    scene = sk.Scene(plane, sk.Material(diffuse=1.0), spot, camera=sk.Camera(position=(0, 0, 5)))
    shaded = sk.shade_cells(scene)[0]
    c = shaded.cell_centers().points.astype(np.float64)
    rho = np.hypot(c[:, 0], c[:, 1])
    cos_axis = 1 / np.sqrt(1 + rho**2)  # angle to the axis = angle of incidence here
    inside = rho < math.tan(math.radians(30))
    # inside: cos(theta) (diffuse) * cos(theta)^exponent (cone); outside: 0
    expected = np.where(inside, cos_axis * cos_axis**2, 0.0)
    np.testing.assert_allclose(shaded.cell_data["shade_diffuse"][:, 0], expected, rtol=1e-6, atol=1e-15)
    assert inside.sum() > 100 and (~inside).sum() > 100


# -- validation ---------------------------------------------------------------------------------------
def test_validation(cube_scene):
    for shade in (sk.shade_cells, sk.shade_points):
        with pytest.raises(sk.ValidationError, match="expected a shadekit Scene, got PolyData"):
            shade(pv.Cube())
        with pytest.raises(
            sk.ValidationError, match="model must be one of 'phong', 'blinn-phong', 'vtk'; got 'gouraud'"
        ):
            shade(cube_scene, model="gouraud")


def test_degenerate_faces_get_ambient_only_never_nan():
    points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0], [3, 0, 0.0]])
    mesh = pv.PolyData(points, faces=[3, 0, 1, 2, 3, 1, 3, 4])  # the second triangle has zero area
    scene = sk.Scene(
        mesh,
        sk.Material(ambient=0.3),
        [sk.AmbientLight(), sk.DirectionalLight((0, 0, -1))],
        camera=sk.Camera(position=(0, 0, 5)),
    )
    with pytest.warns(sk.GeometryWarning):
        shaded = sk.shade_cells(scene)[0]
    assert np.isfinite(shaded.cell_data["shade_rgb"]).all()
    np.testing.assert_allclose(shaded.cell_data["shade_rgb"][1], 0.3)


# -- the baking example: PyVista shows exactly the baked colours ---------------------------------------
def load_example():
    path = Path(__file__).resolve().parents[1] / "examples" / "bake_lighting.py"
    spec = importlib.util.spec_from_file_location("bake_lighting", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def id_colours(n: int) -> np.ndarray:
    """Cell c as the 24-bit colour c + 1 (0 is the background)."""
    ids = np.arange(1, n + 1)
    return np.stack([ids & 255, (ids >> 8) & 255, ids >> 16], axis=1).astype(np.uint8)


def decode_ids(image: np.ndarray) -> np.ndarray:
    image = image.astype(np.int64)
    return image[..., 0] + (image[..., 1] << 8) + (image[..., 2] << 16) - 1


@pytest.mark.slow
def test_baked_colours_are_exactly_what_pyvista_shows_unlit():
    example = load_example()
    scene = sk.default_scene(window_size=(800, 600))
    baked = example.bake(scene, "flat")
    image = example.show_unlit(baked, scene)
    # which cell each pixel shows: the same plot with a unique colour per cell, on black
    ids_mesh = baked.copy()
    ids_mesh.cell_data["id_rgb"] = id_colours(baked.n_cells)
    ids = decode_ids(example.show_unlit(ids_mesh, scene.replace(background=(0, 0, 0)), scalars="id_rgb"))
    assert ids.max() < baked.n_cells
    # pixels well inside a cell: their 3 x 3 neighbourhood shows the same cell
    h, w = ids.shape
    centre = ids[1:-1, 1:-1]
    inside = centre >= 0
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            inside &= ids[1 + dy : h - 1 + dy, 1 + dx : w - 1 + dx] == centre
    cells = centre[inside]
    assert inside.sum() > 5000 and np.unique(cells).size > 1000
    colours = sk.rgb_to_uint8(baked.cell_data["shade_rgb"])  # VTK's own 8-bit rounding of rgb=True floats
    np.testing.assert_array_equal(image[1:-1, 1:-1][inside], colours[cells])
    np.testing.assert_array_equal(colours, baked.cell_data[example.UINT8_NAME])
    # with anti-aliasing off, every covered pixel (edges too) shows its cell's baked colour exactly
    covered = ids >= 0
    np.testing.assert_array_equal(image[covered], colours[ids[covered]])
    # and the background is the scene's
    background = sk.rgb_to_uint8([scene.background])[0]
    np.testing.assert_array_equal(image[ids < 0], np.broadcast_to(background, image[ids < 0].shape))


@pytest.mark.slow
def test_bake_lighting_example_writes_images_and_coloured_meshes(tmp_path, capsys):
    example = load_example()
    assert example.main(["--out", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [f"bunny_{s}.{e}" for s in ("flat", "gouraud") for e in ("ply", "png", "vtp")]
    scene = sk.default_scene()
    flat = example.bake(scene, "flat")
    gouraud = example.bake(scene, "gouraud")
    # the PLY files carry the 8-bit colours: per face for flat, per vertex for Gouraud
    np.testing.assert_array_equal(
        pv.read(tmp_path / "bunny_flat.ply").cell_data["RGB"], flat.cell_data["shade_rgb_uint8"]
    )
    np.testing.assert_array_equal(
        pv.read(tmp_path / "bunny_gouraud.ply").point_data["RGB"], gouraud.point_data["shade_rgb_uint8"]
    )
    # the VTP files keep every array
    vtp = pv.read(tmp_path / "bunny_flat.vtp")
    np.testing.assert_array_equal(vtp.cell_data["shade_rgb"], flat.cell_data["shade_rgb"])
    assert vtp.field_data["shade_overflow"].tolist() == flat.field_data["shade_overflow"].tolist()
    # the PNG is the unlit screenshot
    from PIL import Image

    png = np.asarray(Image.open(tmp_path / "bunny_flat.png"))
    assert png.shape == (scene.window_size[1], scene.window_size[0], 3)
    np.testing.assert_array_equal(png, example.show_unlit(flat, scene))
    assert "flat" in capsys.readouterr().out


def test_flat_shading_computes_no_point_normals_and_the_cache_keeps_no_mesh_alive():
    import gc
    import weakref

    mesh = pv.Sphere()
    scene = sk.Scene(mesh, lights=sk.Headlight())
    sk.shade_cells(scene)
    surf = scene.actors[0].surface()
    assert "point_normals" not in vars(surf)  # pymeshlab not asked: flat shading needs cell normals only
    assert surf.point_normals.shape == (mesh.n_points, 3) and "point_normals" in vars(surf)
    alive = weakref.ref(mesh)
    del mesh, scene, surf
    gc.collect()
    assert alive() is None
