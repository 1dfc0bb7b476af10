"""The reference rasterizer: hand-worked coverage and fill rule, and bit-for-bit agreement with the fast one."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import pyvista as pv
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from shared import pixel_camera

import shadekit as sk
from shadekit.raster import rasterize_reference, scan


def window_mesh(width: int, height: int, window_xy, faces, z=0.0) -> pv.PolyData:
    """A mesh with points given in window coordinates of :func:`pixel_camera`, at world ``z`` (one or per point)."""
    xy = np.asarray(window_xy, float) - [width / 2, height / 2]
    z = np.broadcast_to(np.asarray(z, float), len(xy))
    return pv.PolyData(np.column_stack([xy, z]), faces=np.hstack([[len(f), *f] for f in faces]))


def covered(fragments, width: int, height: int) -> np.ndarray:
    """(H, W) bool image of the covered pixels, row 0 at the top."""
    mask = np.zeros(width * height, bool)
    mask[fragments.index] = True
    return mask.reshape(height, width)


def window_rows(pixels: set[tuple[int, int]], width: int, height: int) -> np.ndarray:
    """(H, W) bool image of pixels given as (column, window row from the bottom)."""
    mask = np.zeros((height, width), bool)
    for x, y in pixels:
        mask[height - 1 - y, x] = True
    return mask


# -- hand-worked cases ----------------------------------------------------------------------------


def test_right_triangle_covers_the_pixels_worked_out_by_hand():
    """Corners at window (2, 2), (10, 2), (2, 10): the legs run between pixel centres, the hypotenuse
    x + y = 12 through them. Covered: centres (x + 1/2, y + 1/2) with x, y >= 2 and x + y <= 10; the 7
    centres on the hypotenuse (x + y = 11) are on a right (top) edge and not covered. Counter-clockwise:
    a front face."""
    width, height = 16, 12
    mesh = window_mesh(width, height, [(2, 2), (10, 2), (2, 10)], [(0, 1, 2)])
    fragments = rasterize_reference(sk.Scene(mesh, camera=pixel_camera(width, height), window_size=(width, height)))
    expected = {(x, y) for x in range(2, 11) for y in range(2, 11) if x + y <= 10}
    assert len(expected) == 28
    assert np.array_equal(covered(fragments, width, height), window_rows(expected, width, height))
    assert fragments.front_facing.all() and not fragments.triangle.any() and not fragments.actor.any()
    assert np.allclose(fragments.depth, (10 - 1) / (20 - 1))  # parallel: linear from near (1) to far (20)
    assert np.allclose(fragments.barycentric.sum(axis=1), 1.0)


def test_clockwise_triangle_is_a_back_face_with_the_same_pixels():
    width, height = 16, 12
    camera = pixel_camera(width, height)
    ccw = rasterize_reference(
        sk.Scene(
            window_mesh(width, height, [(2, 2), (10, 2), (2, 10)], [(0, 1, 2)]),
            camera=camera,
            window_size=(width, height),
        )
    )
    cw = rasterize_reference(
        sk.Scene(
            window_mesh(width, height, [(2, 2), (10, 2), (2, 10)], [(0, 2, 1)]),
            camera=camera,
            window_size=(width, height),
        )
    )
    assert np.array_equal(cw.index, ccw.index) and not cw.front_facing.any()


@pytest.mark.parametrize(
    "diagonals", [[(0, 1, 2), (0, 2, 3)], [(0, 1, 3), (1, 2, 3)], [(4, 0, 1), (4, 1, 2), (4, 2, 3), (4, 3, 0)]]
)
def test_fill_rule_covers_each_centre_on_a_shared_edge_once(diagonals):
    """A square with corners on pixel centres cut along one diagonal or both: drawn one triangle at a time,
    the triangles' pixels are disjoint, and together they are the square's centres less its top row and
    right column (the bottom-left fill rule)."""
    width, height = 16, 12
    corners = [(2.5, 3.5), (10.5, 3.5), (10.5, 11.5), (2.5, 11.5), (6.5, 7.5)]  # and the centre
    camera = pixel_camera(width, height)
    total = np.zeros((height, width), int)
    for face in diagonals:
        mesh = window_mesh(width, height, corners, [face])
        total += covered(rasterize_reference(sk.Scene(mesh, camera=camera, window_size=(width, height))), width, height)
    expected = window_rows({(x, y) for x in range(2, 10) for y in range(3, 11)}, width, height)
    assert np.array_equal(total, expected.astype(int))


def test_depth_test_keeps_the_nearer_and_the_later_of_equal_depths():
    """GL_LEQUAL in submission order: a nearer square hides a farther one, and of two equal squares the
    one drawn later (the second actor) is kept."""
    width, height = 16, 12
    square = [(2, 2), (12, 2), (12, 10), (2, 10)]
    camera = pixel_camera(width, height)
    near, far = (
        window_mesh(width, height, square, [(0, 1, 2, 3)], z=1.0),
        window_mesh(width, height, square, [(0, 1, 2, 3)]),
    )
    for meshes, winner in [([near, far], 0), ([far, near], 1), ([far, far.copy()], 1)]:
        fragments = rasterize_reference(sk.Scene(meshes, camera=camera, window_size=(width, height)))
        assert fragments.index.size == 80 and np.all(fragments.actor == winner)


def test_triangle_behind_the_eye_is_not_drawn_and_one_through_the_near_plane_is_clipped():
    """A triangle behind the camera covers nothing; one reaching from in front to behind the eye covers the
    pixels of its visible part only, each with weights of the whole triangle."""
    camera = sk.Camera(position=(0, 0, 0), focal_point=(0, 0, -1), view_up=(0, 1, 0), clipping_range=(0.1, 10))
    behind = pv.PolyData(np.array([[-1.0, -1, 2], [1, -1, 2], [0, 1, 2]]), faces=[3, 0, 1, 2])
    assert rasterize_reference(sk.Scene(behind, camera=camera, window_size=(20, 16))).index.size == 0
    through = pv.PolyData(np.array([[-0.3, -0.3, -2], [0.3, -0.3, -2], [0, 0.3, 4]]), faces=[3, 0, 1, 2])
    fragments = rasterize_reference(sk.Scene(through, camera=camera, window_size=(20, 16)))
    assert fragments.index.size > 0 and np.all(fragments.depth >= 0) and np.all(fragments.depth <= 1)
    assert np.all(fragments.barycentric[:, 2] < (2 - 0.1) / 6)  # no further than the near plane towards the apex


def test_empty_scene_view_and_window_size():
    mesh = pv.PolyData(np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]), faces=[3, 0, 1, 2])
    away = sk.Camera(position=(0, 0, 5), focal_point=(0, 0, 10), view_up=(0, 1, 0), clipping_range=(1, 10))
    fragments = rasterize_reference(sk.Scene(mesh, camera=away, window_size=(16, 12)))
    assert fragments.index.shape == (0,) and fragments.barycentric.shape == (0, 3)
    scene = sk.Scene(mesh, window_size=(16, 12))
    assert covered(rasterize_reference(scene, window_size=(32, 24)), 32, 24).any()
    with pytest.raises(sk.ValidationError, match="window_size"):
        rasterize_reference(scene, window_size=(0, 12))


# -- the fast rasterizer agrees bit for bit --------------------------------------------------------


def assert_bit_identical(scene: sk.Scene, window_size: tuple[int, int]) -> None:
    """The fast rasterizer's visibility fields equal the reference's: same pixels, ids, and float bits.

    Bit identity is expected, not approximate agreement: the kernels of ``raster.clip`` and
    ``raster.scan`` are compiled without ``fastmath``, so LLVM fuses no multiply-add and
    each float64 or float32 operation rounds as numpy's and Python's do; the reference
    writes every sum and product in the kernels' order (llvmpipe's fused viewport
    multiply-add is emulated explicitly by both).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sk.GeometryWarning)  # degenerate generated cells
        fast = sk.rasterize(scene, window_size=window_size).fragments
        reference = rasterize_reference(scene, window_size=window_size)
    for name, value in reference._asdict().items():
        other = getattr(fast, name)
        assert value.dtype == other.dtype and value.shape == other.shape, name
        if value.tobytes() != other.tobytes():
            rows = np.flatnonzero((value != other).reshape(value.shape[0], -1).any(axis=1))
            raise AssertionError(
                f"{name} differs at pixel {reference.index[rows[0]]}: {value[rows[0]]!r} (reference) "
                f"!= {other[rows[0]]!r} (fast), {rows.size} of {value.shape[0]} fragments"
            )


@pytest.mark.parametrize(
    "camera",
    [
        None,  # PyVista's default view
        sk.Camera(position=(0.1, 0.05, 0.1), focal_point=(0.3, -0.2, -1.0)),  # inside both meshes: clipped
        sk.Camera(position=(2, 1.5, 2.5), parallel_projection=True, parallel_scale=0.6),
    ],
)
def test_fast_rasterizer_equals_reference_on_a_sphere_inside_a_cube(camera):
    meshes = [pv.Sphere(theta_resolution=12, phi_resolution=10), pv.Cube(center=(0.1, 0.0, -0.1), x_length=1.4)]
    assert_bit_identical(sk.Scene(meshes, camera=camera, window_size=(40, 30)), (40, 30))


@pytest.mark.parametrize(
    "camera",
    [
        None,  # PyVista's default view: triangles of a pixel or less, set up as fragments
        sk.Camera(position=(0.3, 0.2, 0.45), focal_point=(0.0, 0.0, 0.0)),  # close: larger ones, and clipped ones
    ],
)
def test_fast_rasterizer_equals_reference_on_10000_triangles_across_setup_chunks(camera):
    """Setup works on chunks of triangles and classifies them in blocks (``scan.SETUP_CHUNK``,
    ``scan.CLASSIFY_BLOCK``); 10,000 triangles span three chunks and ten blocks, on a window
    whose height is a whole number of bands (the top row ends the last band)."""
    mesh = pv.Sphere(theta_resolution=100, phi_resolution=52)
    assert mesh.n_cells > 2 * scan.SETUP_CHUNK and scan.SETUP_CHUNK > scan.CLASSIFY_BLOCK
    window_size = (64, 3 * scan.BAND_ROWS)
    assert_bit_identical(sk.Scene(mesh, camera=camera, window_size=window_size), window_size)


# Coordinates: arbitrary floats, and multiples of 1/8 (edges through pixel centres, shared and equal depths).
# float32 values, as a mesh VTK can draw holds (a Scene refuses a mesh that collapses in float32)
COORDINATE = st.one_of(st.floats(-1, 1, width=32, allow_subnormal=False), st.integers(-8, 8).map(lambda k: k / 8))
POINT = st.tuples(COORDINATE, COORDINATE, COORDINATE)
WINDOW = st.tuples(st.integers(16, 40), st.integers(12, 30))


@st.composite
def meshes(draw) -> pv.PolyData:
    """A few triangles and quads over a handful of shared points (shared edges, degenerate cells too)."""
    n = draw(st.integers(3, 7))
    points = np.array(draw(st.lists(POINT, min_size=n, max_size=n)), float)
    faces = draw(
        st.lists(
            st.integers(3, min(4, n)).flatmap(
                lambda k: st.lists(st.integers(0, n - 1), min_size=k, max_size=k, unique=True)
            ),
            min_size=1,
            max_size=5,
        )
    )
    return pv.PolyData(points, faces=np.hstack([[len(f), *f] for f in faces]))


def _accepted_scene(actors: list, camera: sk.Camera, window_size: tuple[int, int]) -> sk.Scene:
    """The scene of drawn meshes, or no example where shadekit refuses a mesh that float32 collapses to a point."""
    try:
        return sk.Scene(actors, camera=camera, window_size=window_size)
    except sk.MeshError as err:
        assume("collapses in VTK" not in str(err))
        raise


DISTANCE = st.floats(0.2, 4.0)  # of the eye from the focal point


@st.composite
def cameras(draw, distance: st.SearchStrategy[float] = DISTANCE) -> sk.Camera:
    """Perspective or parallel cameras looking at or near the meshes; close ones have triangles behind the eye
    and across the near plane; an unset clipping range is fitted to the meshes (VTK's)."""
    direction = np.array(draw(st.tuples(*[st.floats(-1, 1)] * 3)))
    up = np.array(draw(st.tuples(*[st.floats(-1, 1)] * 3)))
    assume(np.linalg.norm(direction) > 0.1 and np.linalg.norm(up) > 0.1)
    focal = np.array(draw(st.tuples(*[st.floats(-0.5, 0.5)] * 3)))
    position = focal + draw(distance) * direction / np.linalg.norm(direction)
    assume(abs(np.dot(direction, up)) < 0.95 * np.linalg.norm(direction) * np.linalg.norm(up))
    near = draw(st.floats(0.01, 2.0))
    clipping_range = draw(st.sampled_from([None, (near, near + draw(st.floats(0.05, 8.0)))]))
    return sk.Camera(
        position=tuple(position),
        focal_point=tuple(focal),
        view_up=tuple(up),
        view_angle=draw(st.floats(10.0, 120.0)),
        parallel_projection=draw(st.booleans()),
        parallel_scale=draw(st.floats(0.2, 2.0)),
        clipping_range=clipping_range,
    )


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mesh=meshes(), camera=cameras(), window_size=WINDOW)
def test_fast_rasterizer_equals_reference_bit_for_bit(mesh, camera, window_size):
    assert_bit_identical(sk.Scene(mesh, camera=camera, window_size=window_size), window_size)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    actors=st.lists(meshes(), min_size=2, max_size=3), camera=cameras(distance=st.floats(0.05, 1.5)), window_size=WINDOW
)
def test_fast_rasterizer_equals_reference_with_several_meshes_and_the_eye_among_them(actors, camera, window_size):
    assert_bit_identical(_accepted_scene(actors, camera, window_size), window_size)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    points=st.lists(st.tuples(st.integers(0, 64), st.integers(0, 48), st.integers(-2, 2)), min_size=4, max_size=6),
    window_size=st.sampled_from([(16, 12), (32, 24)]),
)
def test_fast_rasterizer_equals_reference_on_the_pixel_grid(points, window_size):
    """Points on half-pixel positions of a pixel camera: edges through pixel centres, ties of the fill rule
    and of the depth test at every turn."""
    width, height = window_size
    xy = [(x * width / 64, y * height / 48) for x, y, _ in points]
    n = len(points)
    faces = [(i, (i + 1) % n, (i + 2) % n) for i in range(n)] + [(0, 1, 2)]  # a ring of shared edges, and a twin
    mesh = window_mesh(width, height, xy, faces, z=[z / 4 for _, _, z in points])
    assert_bit_identical(sk.Scene(mesh, camera=pixel_camera(width, height), window_size=window_size), window_size)


@pytest.mark.slow
@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    actors=st.lists(meshes(), min_size=1, max_size=3),
    camera=cameras(distance=st.floats(0.05, 4.0)),
    window_size=st.tuples(st.integers(16, 64), st.integers(12, 48)),
)
def test_fast_rasterizer_equals_reference_on_many_more_scenes(actors, camera, window_size):
    assert_bit_identical(_accepted_scene(actors, camera, window_size), window_size)
