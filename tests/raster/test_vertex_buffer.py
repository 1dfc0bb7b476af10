"""VTK's shift and scale of the points it uploads (raster.clip.vertex_buffer), against VTK's own vertex buffers.

VTK's polydata mapper shifts and scales the float32 points it hands the GPU when they lie far
from the origin for their size or their size is far from 1; shadekit's rasterizer rounds the
same float32 numbers, so a mesh at 1e5 gets VTK's pixels, not float32's noise.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from pyvista import examples

import shadekit as sk
from shadekit.raster.clip import vertex_buffer


@pytest.mark.parametrize(
    "mesh",
    [
        pv.Sphere(),  # near the origin, of size 1: not shifted
        pv.Sphere(radius=50),  # size 100: scaled
        pv.Sphere(radius=0.005),  # size 0.01: scaled
        pv.Sphere(radius=0.025),  # size 0.05: not
        pv.Sphere(center=(1000, 0, 0)),  # 1000 away, size 1: not
        examples.load_random_hills().translate((1e5, 2e5, 0)),  # far: shifted and scaled
    ],
    ids=["unit", "size-100", "size-0.01", "size-0.05", "at-1000", "hills-at-1e5"],
)
def test_the_shift_and_scale_are_vtks(mesh) -> None:
    pl = pv.Plotter(off_screen=True, window_size=(64, 48))
    actor = pl.add_mesh(mesh)
    pl.screenshot()
    vbo = actor.GetMapper().GetPolyDataMapper().GetVBOs().GetVBO("vertexMC")
    points = np.asarray(mesh.points, dtype=np.float64)
    shifted, matrix = vertex_buffer(points, np.eye(4))
    if vbo.GetCoordShiftAndScaleEnabled():
        shift, scale = np.array(vbo.GetShift()), np.array(vbo.GetScale())
        assert np.array_equal(shifted, (points - shift) * scale)
        assert np.allclose(matrix @ np.c_[shifted, np.ones(len(points))].T, np.c_[points, np.ones(len(points))].T)
    else:
        assert shifted is points and np.array_equal(matrix, np.eye(4))
    pl.close()


def test_a_terrain_far_from_the_origin_gets_vtks_pixels() -> None:
    far = examples.load_random_hills().translate((1e5, 2e5, 0))
    report = sk.crosscheck(sk.Scene(far, lights=sk.Headlight(), window_size=(160, 120)), shadings=("phong",))
    raster = report["phong", "raster"]
    assert raster.id_agreement == 1.0 and raster.passed  # float32 without VTK's shift: 0.92 of the ids


@pytest.mark.parametrize("n", [1, 2, 63, 64, 65, 129, 4097])
@pytest.mark.parametrize("threads", [1, 3])
def test_the_compiled_bounds_are_numpys_for_any_point_count_and_thread_count(n, threads, split_kernels):
    import shadekit as sk
    from shadekit.raster.clip import _bounds

    points = np.random.default_rng(n).normal(size=(n, 3)) * [1.0, 1e5, 1e-5]
    before = sk.set_threads(threads)
    try:
        low, high = _bounds(points)
    finally:
        sk.set_threads(before)
    assert np.array_equal(low, points.min(axis=0)) and np.array_equal(high, points.max(axis=0))
