"""Normals: Newell cell normals, pymeshlab point normals under each weighting, point clouds, sharp edges.

Expected values are worked by hand (a box corner under each weighting) or computed independently here
in plain numpy from the weighting formulas (vcglib's UpdateNormal, see shadekit.normals).
"""

from __future__ import annotations

import warnings

import numpy as np
import pymeshlab
import pytest
import pyvista as pv
from shared import polygon_mesh, unit

import shadekit as sk
from shadekit.normals import cell_normals_from_arrays, point_normals_from_arrays

# A box [0, A] x [0, B] x [0, C]; corner i + 2j + 4k sits at (i A, j B, k C).
A, B, C = 1.0, 2.0, 3.0
BOX_POINTS = np.array([[i * A, j * B, k * C] for k in (0, 1) for j in (0, 1) for i in (0, 1)])
# Six outward quads, each starting where its fan (v0, v1, v2), (v0, v2, v3) gives the diagonal wanted:
# the bottom face's diagonal runs through corner 0, the two other faces at corner 0 have theirs away from it.
BOX_QUADS = [[0, 2, 3, 1], [4, 6, 2, 0], [1, 5, 4, 0], [1, 3, 7, 5], [2, 6, 7, 3], [4, 5, 7, 6]]
BOX_TRIANGLES = [tri for q in BOX_QUADS for tri in ([q[0], q[1], q[2]], [q[0], q[2], q[3]])]


# Corner 0 touches: the bottom (-z) in two triangles with angles atan(B/A) and atan(A/B) (together
# 90 degrees) and areas A B / 2 each; the x = 0 side (-x) in one right-angled triangle with legs B and C
# (area B C / 2); the y = 0 side (-y) in one right-angled triangle with legs A and C (area A C / 2).
CORNER_0 = {
    # one unit normal per incident triangle: -z twice, -x and -y once
    "average": -unit([1, 1, 2]),
    # each face's angles at the corner sum to 90 degrees
    "angle": -unit([1, 1, 1]),
    # triangle areas: x side B C / 2, y side A C / 2, bottom A B / 2 + A B / 2
    "area": -unit([B * C / 2, A * C / 2, A * B]),
    # sin(angle) / (|e1| |e2|): x side 1 / (B C), y side 1 / (A C), bottom
    # (B / sqrt(A^2 + B^2)) / (A sqrt(A^2 + B^2)) + (A / sqrt(A^2 + B^2)) / (B sqrt(A^2 + B^2)) = 1 / (A B)
    "max": -unit([1 / (B * C), 1 / (A * C), 1 / (A * B)]),
}


@pytest.mark.parametrize("weighting", sorted(sk.WEIGHTINGS))
def test_box_corner_under_each_weighting(weighting):
    normals = sk.point_normals(polygon_mesh(BOX_POINTS, BOX_TRIANGLES), weighting)
    np.testing.assert_allclose(normals[0], CORNER_0[weighting], atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-15)


def test_the_four_weightings_differ_at_the_corner():
    corner = {w: tuple(np.round(n, 6)) for w, n in CORNER_0.items()}
    assert len(set(corner.values())) == 4
    np.testing.assert_allclose(CORNER_0["max"], -unit([A, B, C]), atol=1e-15)  # Max's weights: -(A, B, C)


@pytest.mark.parametrize("weighting", sorted(sk.WEIGHTINGS))
def test_quads_are_fanned_into_triangles_first(weighting):
    quads = sk.point_normals(polygon_mesh(BOX_POINTS, BOX_QUADS), weighting)
    triangles = sk.point_normals(polygon_mesh(BOX_POINTS, BOX_TRIANGLES), weighting)
    np.testing.assert_allclose(quads, triangles, atol=1e-15)


def test_box_cell_normals_and_centers_by_hand():
    box = polygon_mesh(BOX_POINTS, BOX_QUADS)
    expected = [[0, 0, -1], [-1, 0, 0], [0, -1, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    np.testing.assert_array_equal(sk.cell_normals(box), expected)
    cells = box.GetPolys()
    _, centers = cell_normals_from_arrays(box.points, cells.GetConnectivityArray(), cells.GetOffsetsArray())
    np.testing.assert_allclose(
        centers,
        [
            [A / 2, B / 2, 0],
            [0, B / 2, C / 2],
            [A / 2, 0, C / 2],
            [A, B / 2, C / 2],
            [A / 2, B, C / 2],
            [A / 2, B / 2, C],
        ],
    )


def test_newell_normal_of_a_non_planar_and_a_concave_polygon():
    # A concave "L" hexagon in z = 0, counter-clockwise from next to its reflex corner: the normal is +z
    # although the first fan triangle (v0, v1, v2) is clockwise. A twisted quad: the mean plane's normal.
    ell = [[2, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0], [0, 0, 0], [2, 0, 0]]  # fan triangle 1 points down
    twisted = [[0, 0, 0], [1, 0, 0.5], [1, 1, 0], [0, 1, 0.5]]
    points = np.array(ell + twisted, dtype=float)
    normals, _ = cell_normals_from_arrays(points, np.arange(10), [0, 6, 10])
    # twisted quad: sum_k (v_k - v_0) x (v_k+1 - v_0) = (1, 0, 0.5) x (1, 1, 0) + (1, 1, 0) x (0, 1, 0.5)
    np.testing.assert_allclose(normals, [[0, 0, 1], unit([-0.5 + 0.5, 0.5 - 0.5, 1 + 1])], atol=1e-15)


def test_cell_normals_are_exact_far_from_the_origin_and_at_small_scale():
    box = polygon_mesh(BOX_POINTS, BOX_QUADS)
    for points in (BOX_POINTS + 1e7, BOX_POINTS * 1e-9):
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no face may be taken for degenerate
            moved = sk.cell_normals(polygon_mesh(points, BOX_QUADS))
        np.testing.assert_allclose(moved, sk.cell_normals(box), atol=1e-12)


def test_cell_normals_agree_with_vtk_on_the_bunny():
    bunny = sk.read_mesh(sk.DATA_DIR / "bunny.ply")
    vtk_normals = bunny.compute_normals(cell_normals=True, point_normals=False, consistent_normals=False)
    np.testing.assert_allclose(sk.cell_normals(bunny), vtk_normals.cell_data["Normals"], atol=1e-6)


def flat_mesh_with_degenerate_faces() -> pv.PolyData:
    """A unit square (2 triangles) and two zero-area triangles on its corners.

    Triangle (1, 4, 5) has three distinct collinear corners; triangle (1, 2, 6) has two coincident
    ones (point 6 lies on point 2), for which N. Max's weight is 0/0 at point 2, a corner of the square.
    """
    points = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0], [3, 0, 0], [1, 1, 0]]
    return polygon_mesh(points, [[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 2, 6]])


def test_degenerate_faces_get_a_zero_cell_normal_and_a_warning():
    with pytest.warns(sk.GeometryWarning, match=r"2 of 4 faces are degenerate"):
        normals = sk.cell_normals(flat_mesh_with_degenerate_faces())
    np.testing.assert_array_equal(normals, [[0, 0, 1], [0, 0, 1], [0, 0, 0], [0, 0, 0]])


@pytest.mark.parametrize("weighting", sorted(sk.WEIGHTINGS))
def test_points_on_degenerate_faces_only_get_zero_normals_never_nan(weighting):
    with pytest.warns(sk.GeometryWarning, match=r"3 points have only zero-area faces"):
        normals = sk.point_normals(flat_mesh_with_degenerate_faces(), weighting)
    assert np.isfinite(normals).all()
    np.testing.assert_allclose(normals[:4], [[0, 0, 1]] * 4, atol=1e-15)
    np.testing.assert_array_equal(normals[4:], 0.0)


def test_a_sliver_is_not_degenerate():
    # 1e-6 high over a unit base: tiny area for its size, but its normal is exact.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        normals = sk.cell_normals(polygon_mesh([[0, 0, 0], [1, 0, 0], [0.5, 1e-6, 0]], [[0, 1, 2]]))
    np.testing.assert_array_equal(normals, [[0, 0, 1]])


@pytest.mark.parametrize("weighting", sorted(sk.WEIGHTINGS))
def test_reversed_winding_flips_cell_and_point_normals(weighting, sphere):
    flipped = sphere.copy()
    flipped.flip_faces(inplace=True)
    outward = sk.cell_normals(sphere)
    assert np.all(np.einsum("ij,ij->i", outward, sphere.cell_centers().points) > 0)
    np.testing.assert_allclose(sk.cell_normals(flipped), -outward, atol=1e-15)
    np.testing.assert_allclose(sk.point_normals(flipped, weighting), -sk.point_normals(sphere, weighting), atol=1e-14)


def test_points_used_by_no_face_get_zero_normals_as_in_bone_ply():
    # The square with a loose point (like the 359 of pymeshlab's bone.ply) and a point held by a
    # vertex cell only (polygons() keeps every point, drops the vertex cell).
    mesh = polygon_mesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [5, 5, 5], [6, 6, 6]], [[0, 1, 2], [0, 2, 3]])
    mesh.verts = [1, 5]
    for weighting in sk.WEIGHTINGS:
        with pytest.warns(sk.GeometryWarning, match=r"2 points are used by no face \(of 6\)"):
            normals = sk.point_normals(mesh, weighting)
        assert normals.shape == (6, 3)
        np.testing.assert_array_equal(normals[:4], [[0, 0, 1]] * 4)
        np.testing.assert_array_equal(normals[4:], 0.0)


def test_point_normals_match_pymeshlabs_filter_for_every_weighting():
    bunny = sk.read_mesh(sk.DATA_DIR / "bunny.ply")
    meshes = pymeshlab.MeshSet()
    meshes.add_mesh(pymeshlab.Mesh(np.asarray(bunny.points), bunny.regular_faces.astype(np.int32)))
    for weighting, mode in sk.WEIGHTINGS.items():
        meshes.compute_normal_per_vertex(weightmode=mode)
        np.testing.assert_allclose(
            sk.point_normals(bunny, weighting), meshes.current_mesh().vertex_normal_matrix(), atol=1e-15
        )


def numpy_vertex_normals(points: np.ndarray, triangles: np.ndarray, weighting: str) -> np.ndarray:
    """Vertex normals written out from the weighting formulas, independently of shadekit and vcglib."""
    corners = points[triangles]  # (T, 3 corners, 3)
    face = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    double_area = np.linalg.norm(face, axis=1)
    face_unit = face / double_area[:, None]
    total = np.zeros_like(points)
    for i in range(3):
        e1 = corners[:, (i + 1) % 3] - corners[:, i]
        e2 = corners[:, (i + 2) % 3] - corners[:, i]
        l1, l2 = np.linalg.norm(e1, axis=1), np.linalg.norm(e2, axis=1)
        angle = np.arccos(np.clip(np.einsum("ij,ij->i", e1, e2) / (l1 * l2), -1, 1))
        weight = {
            "average": np.ones(len(triangles)),
            "angle": angle,
            "area": double_area / 2,
            "max": np.sin(angle) / (l1 * l2),
        }[weighting]
        np.add.at(total, triangles[:, i], face_unit * weight[:, None])
    return total / np.linalg.norm(total, axis=1, keepdims=True)


@pytest.mark.parametrize("weighting", sorted(sk.WEIGHTINGS))
def test_point_normals_agree_with_an_independent_numpy_computation(weighting):
    bunny = sk.read_mesh(sk.DATA_DIR / "bunny.ply")  # a real, irregular scan: 5,002 points
    expected = numpy_vertex_normals(np.asarray(bunny.points), bunny.regular_faces, weighting)
    np.testing.assert_allclose(sk.point_normals(bunny, weighting), expected, atol=1e-12)


def test_point_normals_are_c_contiguous_float64_on_float32_meshes(sphere):
    assert sphere.points.dtype == np.float32
    normals = sk.point_normals(sphere)
    assert normals.dtype == np.float64 and normals.flags.c_contiguous and normals.shape == (sphere.n_points, 3)


def grid_cloud() -> np.ndarray:
    x, y = np.meshgrid(np.linspace(-1, 1, 12), np.linspace(-1, 1, 12))
    return np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])


def test_point_cloud_normals_of_a_plane_face_the_viewpoint():
    above = sk.point_normals(pv.PolyData(grid_cloud()), viewpoint=(0, 0, 5))
    below = sk.point_normals(pv.PolyData(grid_cloud()), viewpoint=(0, 0, -5))
    np.testing.assert_allclose(above, [[0, 0, 1]] * 144, atol=1e-12)
    np.testing.assert_allclose(below, [[0, 0, -1]] * 144, atol=1e-12)


def test_point_cloud_normals_of_a_sphere_are_radial_and_consistent():
    k = np.arange(800) + 0.5  # a Fibonacci sphere: evenly spread points
    z, phi = 1 - 2 * k / 800, np.pi * (1 + 5**0.5) * k
    points = np.column_stack([np.sqrt(1 - z**2) * np.cos(phi), np.sqrt(1 - z**2) * np.sin(phi), z])
    radial = np.einsum("ij,ij->i", sk.point_normals(pv.PointSet(points)), points)
    assert np.all(np.abs(radial) > 0.99)
    assert np.all(radial > 0) or np.all(radial < 0)  # one orientation throughout
    inward = np.einsum("ij,ij->i", sk.point_cloud_normals(points, viewpoint=(0, 0, 0)), points)
    assert np.all(inward < -0.99)  # facing the viewpoint at the centre


def test_a_polydata_of_vertex_cells_is_a_point_cloud():
    cloud = pv.PolyData(grid_cloud())
    assert cloud.n_verts == 144 and cloud.n_cells == 144
    np.testing.assert_allclose(np.abs(sk.point_normals(cloud)[:, 2]), 1.0, atol=1e-12)


def test_validation_errors(sphere):
    with pytest.raises(
        sk.ValidationError, match=r"weighting must be one of 'average', 'angle', 'area', 'max'; got 'mean'"
    ):
        sk.point_normals(sphere, weighting="mean")
    with pytest.raises(sk.ValidationError, match="weighting"):
        point_normals_from_arrays(BOX_POINTS, BOX_TRIANGLES, "By Angle")
    with pytest.raises(sk.MeshError, match="no polygons"):
        sk.cell_normals(pv.PolyData(grid_cloud()))
    with pytest.raises(sk.MeshError, match="neither faces nor points"):
        sk.point_normals(pv.PolyData())
    with pytest.raises(sk.MeshError, match="at least 3 points"):
        sk.point_normals(pv.PolyData(np.zeros((2, 3))))
    with pytest.raises(sk.ValidationError, match="neighbours must be an integer >= 3, got 2"):
        sk.point_normals(pv.PolyData(grid_cloud()), neighbours=2)
    with pytest.raises(sk.ValidationError, match="viewpoint"):
        sk.point_cloud_normals(grid_cloud(), viewpoint=(0, np.nan, 1))
    broken = sphere.copy()
    broken.points[3] = np.nan
    with pytest.raises(sk.MeshError, match="1 points with NaN or inf"):
        sk.point_normals(broken)
    with pytest.raises(sk.MeshError, match="1 points with NaN or inf"):
        sk.cell_normals(broken)
    with pytest.raises(sk.MeshError, match="outside 0..7"):
        point_normals_from_arrays(BOX_POINTS, [[0, 1, 8]])
    with pytest.raises(sk.MeshError, match="expected a PyVista or VTK mesh"):
        sk.cell_normals("sphere.ply")
    for angle in (-1, 181, np.nan, "sharp"):
        with pytest.raises(sk.ValidationError, match="feature_angle"):
            sk.split_sharp_edges(sphere, angle)


@pytest.mark.parametrize("weighting", sorted(sk.WEIGHTINGS))
def test_split_sharp_edges_keeps_a_box_hard(weighting):
    box = polygon_mesh(BOX_POINTS, BOX_QUADS)
    box.point_data["height"] = BOX_POINTS[:, 2]
    box.cell_data["face"] = np.arange(6)
    split = sk.split_sharp_edges(box, 30.0)
    assert split.n_points == 24 and split.n_cells == 6  # each corner once per face
    ids = split.point_data["vtkOriginalPointIds"]
    np.testing.assert_array_equal(ids[:8], np.arange(8))
    np.testing.assert_array_equal(split.points, BOX_POINTS[ids])
    np.testing.assert_array_equal(split.point_data["height"], BOX_POINTS[ids, 2])  # data follows the copies
    np.testing.assert_array_equal(split.cell_data["face"], np.arange(6))
    # every point normal now equals the normal of the one face that uses the point
    faces = split.irregular_faces
    normals = sk.point_normals(split, weighting)
    for face, face_normal in zip(faces, sk.cell_normals(box)):
        np.testing.assert_allclose(normals[list(face)], [face_normal] * 4, atol=1e-15)


def test_split_sharp_edges_follows_the_feature_angle_and_keeps_the_input(sphere):
    box = polygon_mesh(BOX_POINTS, BOX_QUADS)
    assert sk.split_sharp_edges(box, 100.0).n_points == 8  # 90 degree edges are not sharper than 100
    assert sk.split_sharp_edges(box, 80.0).n_points == 24
    before = (sphere.n_points, sorted(sphere.point_data.keys()), sphere.GetMTime())
    split = sk.split_sharp_edges(sphere, 30.0)  # neighbouring faces differ by ~6 degrees: nothing to split
    assert (sphere.n_points, sorted(sphere.point_data.keys()), sphere.GetMTime()) == before
    assert split.n_points == sphere.n_points
    np.testing.assert_array_equal(split.point_data["Normals"], sphere.point_data["Normals"])  # its own kept
    np.testing.assert_array_equal(sk.cell_normals(split), sk.cell_normals(sphere))  # order and winding kept


def test_mesh_actor_feature_angle_splits_and_keeps_its_colours():
    box = polygon_mesh(BOX_POINTS, BOX_QUADS)
    smooth = sk.MeshActor(box, scalars=BOX_POINTS[:, 2], cmap="gray")
    hard = sk.MeshActor(box, scalars=BOX_POINTS[:, 2], cmap="gray", feature_angle=30.0)
    assert smooth.mesh.n_points == 8 and hard.mesh.n_points == 24
    ids = hard.mesh.point_data["vtkOriginalPointIds"]
    np.testing.assert_array_equal(hard.colors()[1], smooth.colors()[1][ids])
    normals = hard.surface().point_normals
    for face, face_normal in zip(hard.mesh.irregular_faces, sk.cell_normals(box)):
        np.testing.assert_allclose(normals[list(face)], [face_normal] * 4, atol=1e-15)
    with pytest.raises(sk.ValidationError, match="feature_angle"):
        sk.MeshActor(box, feature_angle=-5)
