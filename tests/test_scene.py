"""Scene and MeshActor: several meshes, framing, validation, replace, surfaces of any mesh, colouring from data."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk


# -- several meshes -----------------------------------------------------------------------------
def test_several_meshes_keep_their_own_materials():
    red, blue = sk.Material(color="red"), sk.Material(color="blue", specular=0.5)
    scene = sk.Scene([sk.MeshActor(pv.Sphere(), red), sk.MeshActor(pv.Cube(center=(2, 0, 0)), blue), pv.Cone()],
                     material=sk.Material(color="green"))
    assert [a.material.color for a in scene.actors] == [(1, 0, 0), (0, 0, 1), (0, 128 / 255, 0)]
    assert scene.actors[1].material.specular == 0.5
    default = sk.Scene([pv.Sphere(), pv.Cone()])
    assert all(a.material == sk.Material() for a in default.actors)


def test_a_multiblock_gives_one_actor_per_block():
    blocks = pv.MultiBlock([pv.Sphere(), pv.MultiBlock([pv.Cube(), pv.Cone()])])
    scene = sk.Scene(blocks)
    assert [a.mesh.n_cells for a in scene.actors] == [pv.Sphere().n_cells, 6, pv.Cone().n_cells]


def test_bounds_cover_all_meshes():
    scene = sk.Scene([pv.Cube(center=(-3, 0, 0)), pv.Cube(center=(0, 5, 1), x_length=0.5)])
    assert scene.bounds == (-3.5, 0.25, -0.5, 5.5, -0.5, 1.5)
    assert all(type(b) is float for b in scene.bounds)


# -- camera=None framing, as PyVista frames the same meshes -------------------------------------------
@pytest.mark.parametrize("window_size", [(400, 300), (240, 400)])
def test_camera_none_frames_like_pyvista(make_plotter, window_size):
    meshes = [pv.Cube(center=(-3, 0, 0)), pv.Sphere(center=(0, 5, 1), radius=0.5)]
    scene = sk.Scene(meshes, window_size=window_size)
    pl = make_plotter(window_size=window_size)
    for mesh in meshes:
        pl.add_mesh(mesh)
    pl.screenshot()  # first render: isometric view, reset_camera
    cam = pl.camera
    np.testing.assert_allclose(scene.camera.position, cam.position, rtol=1e-12)
    np.testing.assert_allclose(scene.camera.focal_point, cam.focal_point, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(scene.camera.view_up, cam.up, rtol=1e-12)
    np.testing.assert_allclose(scene.camera.clipping_range, cam.clipping_range, rtol=1e-12)
    assert scene.camera.parallel_scale == pytest.approx(cam.parallel_scale, rel=1e-12)
    assert scene.camera == sk.Camera.framing(scene.bounds, window_size)


def test_given_camera_is_kept_and_clipped_only_when_it_has_no_range():
    fixed = sk.Camera(position=(0, 0, 9), clipping_range=(1, 2))
    assert sk.Scene(pv.Sphere(), camera=fixed).camera is fixed
    free = sk.Camera(position=(0, 0, 9))
    scene = sk.Scene(pv.Sphere(), camera=free)
    assert scene.camera == free.reset_clipping_range(scene.bounds)


# -- validation --------------------------------------------------------------------------------
@pytest.mark.parametrize("size", [(0, 10), (10,), (10.5, 10), "800x600", (20000, 10), (True, 10), None, (10, -1)])
def test_window_size_validation(size):
    with pytest.raises(sk.ValidationError, match=r"window_size must be \(width, height\), two integers in 1..16384, got"):
        sk.Scene(pv.Sphere(), window_size=size)


def test_window_size_accepts_numpy_integers():
    assert sk.Scene(pv.Sphere(), window_size=np.array([64, 48])).window_size == (64, 48)


@pytest.mark.parametrize("bg, match", [
    ((1, 2, 3), r"background must be an RGB triple with values in \[0, 1\]"),
    ("nocolour", "background must be an RGB triple of floats in"),
    ((0, 0), "background must be an RGB triple of floats in"),
])
def test_background_validation(bg, match):
    with pytest.raises(sk.ValidationError, match=match):
        sk.Scene(pv.Sphere(), background=bg)
    assert sk.Scene(pv.Sphere(), background="white").background == (1.0, 1.0, 1.0)


def test_other_scene_validation():
    with pytest.raises(sk.ValidationError, match="a Scene needs at least one mesh"):
        sk.Scene([])
    with pytest.raises(sk.ValidationError, match="material must be a shadekit Material, got 'red'"):
        sk.Scene(pv.Sphere(), material="red")
    with pytest.raises(sk.ValidationError, match="camera must be a shadekit Camera or None"):
        sk.Scene(pv.Sphere(), camera=pv.Camera())
    with pytest.raises(sk.ValidationError, match="each light must be one of AmbientLight, DirectionalLight"):
        sk.Scene(pv.Sphere(), lights=[sk.Headlight(), pv.Light()])
    with pytest.raises(sk.ValidationError, match="lights must be a light or a sequence of lights, got 'headlight'"):
        sk.Scene(pv.Sphere(), lights="headlight")
    with pytest.raises(sk.MeshError, match="expected a PyVista or VTK mesh, got str"):
        sk.Scene("sphere.ply")


def test_lights_single_or_sequence():
    head = sk.Headlight()
    assert sk.Scene(pv.Sphere(), lights=head).lights == (head,)
    assert sk.Scene(pv.Sphere(), lights=[head, sk.AmbientLight()]).lights == (head, sk.AmbientLight())


@pytest.mark.parametrize("mesh", [pv.PolyData(), pv.PolyData(np.random.default_rng(0).random((10, 3))),
                                  pv.Line(), pv.UnstructuredGrid()])
def test_meshes_without_polygons_are_refused(mesh):
    with pytest.raises(sk.MeshError, match="the mesh has no polygons to shade"):
        sk.Scene(mesh)


def _triangle_naming(point_id: int, strip: bool = False) -> pv.PolyData:
    """Three points and one triangle (or strip) whose last corner is ``point_id``."""
    from vtkmodules.vtkCommonDataModel import vtkCellArray

    mesh = pv.PolyData()
    mesh.points = np.eye(3)
    cells = vtkCellArray()
    cells.InsertNextCell(3)
    for i in (0, 1, point_id):
        cells.InsertCellPoint(i)
    (mesh.SetStrips if strip else mesh.SetPolys)(cells)
    return mesh


@pytest.mark.parametrize("point_id", [7, -1])
@pytest.mark.parametrize("strip", [False, True])
def test_point_ids_outside_the_mesh_are_refused_before_vtk_reads_them(point_id, strip):
    # VTK's vtkPolyDataNormals (split_sharp_edges) aborted the process on such a mesh; -1 silently
    # took the last point in cell_normals
    mesh = _triangle_naming(point_id, strip)
    kind = "strip" if strip else "polygon"
    for make in (sk.Scene, sk.cell_normals, sk.point_normals, lambda m: sk.split_sharp_edges(m, 30),
                 lambda m: sk.MeshActor(m, feature_angle=30)):
        with pytest.raises(sk.MeshError, match=rf"1 {kind} corners refer to point ids outside 0\.\.2"):
            make(mesh)
    assert sk.cell_normals(_triangle_naming(2, strip)).shape == (1, 3)


# -- replace ---------------------------------------------------------------------------------------
def test_replace_changes_only_what_is_asked():
    lights = (sk.Headlight(),)
    scene = sk.Scene(pv.Sphere(), sk.Material(color="red"), lights, window_size=(64, 48), background="white")
    other = scene.replace(background=(0, 0, 0))
    assert other.background == (0.0, 0.0, 0.0) and scene.background == (1.0, 1.0, 1.0)
    assert other.actors == scene.actors and other.lights == lights and other.window_size == (64, 48)
    assert other.camera == scene.camera
    assert scene.replace(lights=[]).lights == ()


def test_replace_frames_anew_when_the_camera_was_framed():
    scene = sk.Scene(pv.Sphere(), window_size=(64, 48))
    tall = scene.replace(window_size=(48, 96))
    assert tall.camera == sk.Camera.framing(scene.bounds, (48, 96)) != scene.camera
    moved = scene.replace(mesh=pv.Sphere(center=(5, 0, 0)))
    assert moved.camera.focal_point == pytest.approx((5, 0, 0), abs=1e-6)


def test_replace_keeps_a_given_camera_and_reclips_one_without_range():
    fixed = sk.Camera(position=(0, 0, 9), clipping_range=(1, 2))
    assert sk.Scene(pv.Sphere(), camera=fixed).replace(window_size=(10, 10)).camera is fixed
    free = sk.Camera(position=(0, 0, 9))
    big = sk.Scene(pv.Sphere(), camera=free).replace(mesh=pv.Sphere(radius=3))
    assert big.camera == free.reset_clipping_range(big.bounds)


def test_replace_mesh_with_material_and_refuses_unknown_keys():
    scene = sk.Scene(pv.Sphere())
    assert scene.replace(mesh=pv.Cube(), material=sk.Material(color="red")).actors[0].material.color == (1, 0, 0)
    with pytest.raises(sk.ValidationError, match=r"Scene.replace accepts .*, got \['size'\]"):
        scene.replace(size=(1, 1))
    with pytest.raises(sk.ValidationError, match="window_size must be"):
        scene.replace(window_size=(0, 1))


# -- surfaces of any mesh -----------------------------------------------------------------------------
def test_unstructured_grid_gives_its_outer_surface():
    grid = pv.ImageData(dimensions=(4, 3, 3)).cast_to_unstructured_grid()
    actor = sk.MeshActor(grid)
    assert isinstance(actor.mesh, pv.PolyData)
    # a 3 x 2 x 2 block of voxels has 2 (3*2 + 3*2 + 2*2) = 32 boundary quads
    assert actor.mesh.n_cells == 32
    assert actor.mesh.bounds == grid.bounds


def test_image_data_gives_its_surface():
    image = pv.ImageData(dimensions=(3, 3, 3), spacing=(0.5, 1, 2))
    actor = sk.MeshActor(image)
    assert actor.mesh.n_cells == 24 and actor.mesh.bounds == image.bounds
    normals = sk.cell_normals(actor.mesh)
    assert np.allclose(np.abs(normals).sum(axis=1), 1.0)  # axis-aligned faces


def test_lines_and_vertices_are_dropped_with_cell_data_kept_aligned():
    points = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 2, 2.0]])
    mesh = pv.PolyData(points, faces=[3, 0, 1, 2, 4, 0, 1, 2, 3], lines=[2, 0, 4, 3, 1, 2, 3], verts=[1, 4])
    assert (mesh.n_verts, mesh.n_lines, mesh.n_faces) == (1, 2, 2)
    # VTK orders cells vertices, lines, polygons: tag each cell with its kind
    mesh.cell_data["tag"] = np.array([100, 200, 201, 300, 301])
    actor = sk.MeshActor(mesh, scalars="tag")
    assert actor.mesh.n_cells == 2 and actor.mesh.n_lines == 0 and actor.mesh.n_verts == 0
    np.testing.assert_array_equal(actor.mesh.cell_data["tag"], [300, 301])
    assoc, rgb = actor.colors()
    # colours are mapped over the whole array (range 100..301), then kept for the polygons
    assert assoc == "cell"
    np.testing.assert_array_equal(rgb, sk.map_scalars(mesh.cell_data["tag"])[3:])
    assert "tag" in mesh.cell_data and mesh.n_cells == 5  # the input is untouched


STRIP_POINTS = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.0], [2, 0, 0]])


def test_triangle_strips_are_triangulated():
    mixed = pv.PolyData(STRIP_POINTS, faces=[3, 1, 4, 3], strips=[4, 0, 1, 2, 3])
    assert sk.MeshActor(mixed).mesh.n_cells == 3


def test_a_strip_only_mesh_is_triangulated():
    strip = pv.PolyData(STRIP_POINTS, strips=[4, 0, 1, 2, 3])
    assert sk.MeshActor(strip).mesh.n_cells == 2


def test_a_polygon_mesh_is_used_as_it_is():
    sphere = pv.Sphere()
    assert sk.MeshActor(sphere).mesh is sphere


def test_vtk_objects_are_wrapped():
    import vtk

    source = vtk.vtkSphereSource()
    source.Update()
    assert sk.MeshActor(source.GetOutput()).mesh.n_cells == source.GetOutput().GetNumberOfPolys()


# -- colouring from data --------------------------------------------------------------------------------
@pytest.fixture
def plane() -> pv.PolyData:
    """A 3 x 2 quad plane: 12 points, 6 cells."""
    plane = pv.Plane(i_resolution=3, j_resolution=2)
    plane.point_data["height"] = np.linspace(0, 1, plane.n_points)
    plane.cell_data["cell_id"] = np.arange(plane.n_cells, dtype=float)
    return plane


def test_named_point_scalars(plane):
    actor = sk.MeshActor(plane, scalars="height", cmap="coolwarm")
    assoc, rgb = actor.colors()
    assert assoc == "point"
    np.testing.assert_array_equal(rgb, sk.map_scalars(plane["height"], "coolwarm"))


def test_named_cell_scalars_with_clim(plane):
    actor = sk.MeshActor(plane, scalars="cell_id", cmap="gray", clim=(0, 10))
    assoc, rgb = actor.colors()
    assert assoc == "cell" and rgb.shape == (6, 3)
    np.testing.assert_array_equal(rgb, sk.map_scalars(np.arange(6.0), "gray", (0, 10)))


def test_array_scalars_choose_by_length_and_preference():
    tet = pv.Tetrahedron()  # 4 points, 4 faces: a length-4 array matches both
    values = np.array([0.0, 1.0, 2.0, 3.0])
    assert sk.MeshActor(tet, scalars=values).colors()[0] == "point"
    assert sk.MeshActor(tet, scalars=values, preference="cell").colors()[0] == "cell"
    both = tet.copy()
    both.point_data["x"] = values
    both.cell_data["x"] = values[::-1]
    np.testing.assert_array_equal(sk.MeshActor(both, scalars="x", preference="cell").colors()[1],
                                  sk.map_scalars(values[::-1]))
    np.testing.assert_array_equal(sk.MeshActor(both, scalars="x").colors()[1], sk.map_scalars(values))


def test_uint8_rgb_arrays_are_colours(plane):
    rgb = np.zeros((plane.n_cells, 4), dtype=np.uint8)
    rgb[:, 0] = np.arange(6) * 50
    rgb[:, 3] = 255
    assoc, colors = sk.MeshActor(plane, scalars=rgb).colors()
    assert assoc == "cell"
    np.testing.assert_array_equal(colors, rgb[:, :3] / 255.0)
    # rgb=False maps them by magnitude, as PyVista does
    np.testing.assert_array_equal(sk.MeshActor(plane, scalars=rgb, rgb=False).colors()[1],
                                  sk.map_scalars(np.linalg.norm(rgb, axis=1)))


def test_float_rgb_needs_rgb_true_or_an_rgb_name(plane):
    colours = np.random.default_rng(1).random((plane.n_points, 3))
    np.testing.assert_array_equal(sk.MeshActor(plane, scalars=colours, rgb=True).colors()[1], colours)
    # without rgb=True a float (N, 3) array is a vector field, coloured by magnitude
    np.testing.assert_array_equal(sk.MeshActor(plane, scalars=colours).colors()[1],
                                  sk.map_scalars(np.linalg.norm(colours, axis=1)))
    plane.point_data["paint_rgb"] = colours  # PyVista's rule: a name ending in _rgb is colours
    np.testing.assert_array_equal(sk.MeshActor(plane, scalars="paint_rgb").colors()[1], colours)


def test_volume_point_scalars_are_carried_to_the_surface():
    grid = pv.ImageData(dimensions=(4, 4, 4)).cast_to_unstructured_grid()
    values = np.linalg.norm(grid.points - 1.5, axis=1)  # smallest inside, where no surface point is
    actor = sk.MeshActor(grid, scalars=values, cmap="viridis")
    assoc, rgb = actor.colors()
    assert assoc == "point" and rgb.shape == (actor.mesh.n_points, 3)
    original = actor.mesh.point_data["vtkOriginalPointIds"]
    # mapped with the whole grid's range (as PyVista's add_mesh), then carried to the surface points
    np.testing.assert_array_equal(rgb, sk.map_scalars(values)[original])
    assert rgb.min() > sk.map_scalars(values).min()  # the darkest colour is inside


def test_scalars_are_validated(plane):
    with pytest.raises(sk.ValidationError, match=r"scalars 'nope' is not a point or cell array of the mesh; it has \[.*'cell_id', 'height'\]"):
        sk.MeshActor(plane, scalars="nope")
    with pytest.raises(sk.ValidationError, match=r"scalars must have one value \(or one row\) per point \(12\) or per cell \(6\) of the mesh, got an array of shape \(5,\)"):
        sk.MeshActor(plane, scalars=np.zeros(5))
    with pytest.raises(sk.ValidationError, match=r"got an array of shape \(12, 2, 2\)"):
        sk.MeshActor(plane, scalars=np.zeros((12, 2, 2)))
    with pytest.raises(sk.ValidationError, match=r"an RGB array must have shape \(N, 3\) or \(N, 4\), got shape \(12,\)"):
        sk.MeshActor(plane, scalars="height", rgb=True)
    with pytest.raises(sk.ValidationError, match="scalars must be finite"):
        sk.MeshActor(plane, scalars=np.full(12, np.nan))
    with pytest.raises(sk.ValidationError, match="cmap must be a matplotlib colormap name"):
        sk.MeshActor(plane, scalars="height", cmap="nope")
    with pytest.raises(sk.ValidationError, match=r"a float RGB array must hold values in \[0, 1\]"):
        sk.MeshActor(plane, scalars=np.full((12, 3), 2.0), rgb=True)


@pytest.mark.parametrize("kwargs, match", [
    ({"material": "red"}, "material must be a shadekit Material, got 'red'"),
    ({"preference": "field"}, "preference must be one of 'point', 'cell'; got 'field'"),
    ({"normals": "vtk"}, "normals must be one of 'pymeshlab', 'mesh'; got 'vtk'"),
    ({"weighting": "cotangent"}, "weighting must be one of 'average', 'angle', 'area', 'max'; got 'cotangent'"),
    ({"rgb": "yes"}, "rgb must be True, False or None, got 'yes'"),
])
def test_mesh_actor_validation(kwargs, match):
    with pytest.raises(sk.ValidationError, match=match):
        sk.MeshActor(pv.Sphere(), **kwargs)


def test_mesh_actor_leaves_the_input_untouched(plane):
    before = {name: plane[name].copy() for name in plane.array_names}
    actor = sk.MeshActor(plane, scalars=np.arange(12.0))
    assert sorted(plane.array_names) == sorted(before) and sorted(actor.mesh.array_names) == sorted(before)
    for name, values in before.items():
        np.testing.assert_array_equal(plane[name], values)


def test_colours_are_fixed_when_the_actor_is_made(plane):
    actor = sk.MeshActor(plane, scalars="height", cmap="gray")
    first = actor.colors()[1].copy()
    plane.point_data["height"] = np.zeros(12)  # a later change to the mesh does not recolour the actor
    np.testing.assert_array_equal(actor.colors()[1], first)
