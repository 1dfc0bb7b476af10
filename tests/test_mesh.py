"""The polygons of any mesh (shadekit.mesh): surfaces of volumes, strips, lines and vertices dropped, bad point ids refused."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit.mesh import check_point_ids, dataset, polygon_arrays, polygon_corners, polygons


@pytest.mark.parametrize(
    "mesh", [pv.PolyData(), pv.PolyData(np.random.default_rng(0).random((10, 3))), pv.Line(), pv.UnstructuredGrid()]
)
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
    for make in (
        sk.Scene,
        sk.cell_normals,
        sk.point_normals,
        lambda m: sk.split_sharp_edges(m, 30),
        lambda m: sk.MeshActor(m, feature_angle=30),
    ):
        with pytest.raises(sk.MeshError, match=rf"1 {kind} corners refer to point ids outside 0\.\.2"):
            make(mesh)
    assert sk.cell_normals(_triangle_naming(2, strip)).shape == (1, 3)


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


# -- the functions of shadekit.mesh, by hand -----------------------------------------------------------
def test_polygons_is_the_one_route_of_every_module():
    """normals, surfaces, mesh actors and mesh files all take their polygons from shadekit.mesh."""
    import shadekit.io
    import shadekit.mesh_actor
    import shadekit.normals
    import shadekit.surface

    assert shadekit.normals.polygons is polygons and shadekit.io.polygons is polygons
    assert shadekit.mesh_actor.polygons is polygons
    assert shadekit.surface.polygon_arrays is polygon_arrays and shadekit.normals.polygon_arrays is polygon_arrays


def test_polygon_arrays_fan_each_polygon_from_its_first_vertex():
    points = np.array([[0, 0, 0], [1, 0, 0], [2, 1, 0], [1, 2, 0], [0, 1, 0], [3, 3, 0.0]], dtype=float)
    mesh = pv.PolyData(points, faces=[5, 0, 1, 2, 3, 4, 3, 1, 5, 2])  # a pentagon, then a triangle
    triangles, cells, offsets = polygon_arrays(mesh)
    np.testing.assert_array_equal(triangles, [[0, 1, 2], [0, 2, 3], [0, 3, 4], [1, 5, 2]])
    np.testing.assert_array_equal(cells, [0, 0, 0, 1])
    np.testing.assert_array_equal(offsets, [0, 5, 8])
    assert triangles.dtype == cells.dtype == offsets.dtype == np.int64


def test_polygon_arrays_of_triangles_only_are_the_connectivity():
    sphere = pv.Sphere()
    triangles, cells, _ = polygon_arrays(sphere)
    np.testing.assert_array_equal(triangles, sphere.regular_faces)
    np.testing.assert_array_equal(cells, np.arange(sphere.n_cells))


def test_polygon_arrays_refuse_polygons_with_fewer_than_3_vertices():
    mesh = pv.PolyData(np.eye(3), faces=[3, 0, 1, 2, 2, 0, 1])
    with pytest.raises(sk.MeshError, match="1 polygons with fewer than 3 vertices"):
        polygon_arrays(mesh)


def test_polygon_corners_are_the_point_ids_and_the_sizes():
    mesh = pv.PolyData(np.eye(4)[:, :3], faces=[3, 0, 1, 2, 4, 0, 1, 2, 3])
    conn, sizes = polygon_corners(mesh)
    np.testing.assert_array_equal(conn, [0, 1, 2, 0, 1, 2, 3])
    np.testing.assert_array_equal(sizes, [3, 4])


def test_check_point_ids_accepts_a_valid_mesh_and_names_the_bad_corners():
    check_point_ids(pv.Sphere())
    mesh = pv.PolyData(np.eye(3), faces=[3, 0, 1, 2])
    mesh.GetPolys().GetConnectivityArray().SetValue(2, 9)
    with pytest.raises(
        sk.MeshError, match=r"1 polygon corners refer to point ids outside 0\.\.2 \(the mesh has 3 points\)"
    ):
        check_point_ids(mesh)


def test_dataset_wraps_vtk_objects_and_refuses_the_rest():
    import vtk

    sphere = pv.Sphere()
    assert dataset(sphere) is sphere
    assert isinstance(dataset(vtk.vtkPolyData()), pv.PolyData)
    for bad in ("sphere.ply", 3, None, pv.MultiBlock()):
        with pytest.raises(sk.MeshError, match=f"expected a PyVista or VTK mesh, got {type(bad).__name__}"):
            dataset(bad)
    with pytest.raises(sk.MeshError, match="expected a PyVista or VTK mesh, got str"):
        polygons("sphere.ply")
