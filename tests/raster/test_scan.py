"""Scan conversion's records and binning: bands of any height give the same frame, in submission order."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit.raster.clip import clip_matrix, project
from shadekit.raster.scan import DrawCall, Frame, bin_triangles, raster_bands, setup_triangles

WIDTH, HEIGHT = 64, 48


@pytest.fixture(scope="module")
def call() -> DrawCall:
    """The triangles of a sphere seen from PyVista's default view, as one draw call."""
    scene = sk.Scene(pv.Sphere(theta_resolution=30, phi_resolution=30), window_size=(WIDTH, HEIGHT))
    surface = scene.actors[0].surface()
    points = project(surface.points, clip_matrix(scene.camera, WIDTH / HEIGHT), WIDTH, HEIGHT)
    return DrawCall(surface.triangles.astype(np.int32), points, np.zeros(0, np.int64))


def draw(call: DrawCall, band_rows: int, count_mode: bool = False) -> Frame:
    frame = Frame.cleared(WIDTH, HEIGHT, count_mode)
    bins = bin_triangles(setup_triangles(call, WIDTH, HEIGHT, band_rows), HEIGHT, band_rows)
    raster_bands(call, bins, frame, 0)
    return frame


@pytest.mark.parametrize("band_rows", [1, 7, 1000])
def test_bands_of_any_height_give_the_same_frame(call, band_rows):
    expected, frame = draw(call, 16), draw(call, band_rows)
    assert np.array_equal(frame.code, expected.code) and np.array_equal(frame.depth, expected.depth)
    assert np.count_nonzero(frame.code >= 0) > 500 and np.all(frame.actor[frame.code >= 0] == 0)
    assert np.array_equal(draw(call, band_rows, count_mode=True).counts, draw(call, 16, count_mode=True).counts)


def test_each_band_lists_the_drawn_triangles_that_touch_it_in_submission_order(call):
    setup = setup_triangles(call, WIDTH, HEIGHT, 5)
    bins = bin_triangles(setup, HEIGHT, 5)
    drawn = np.flatnonzero(setup.state == 1)
    assert bins.rows == 5 and bins.offsets.shape == (-(-HEIGHT // 5) + 1,) and drawn.size > 0
    for b in range(bins.offsets.size - 1):
        items = bins.items[bins.offsets[b] : bins.offsets[b + 1]]
        touching = drawn[(setup.band0[drawn] <= b) & (b <= setup.band1[drawn])]
        assert np.array_equal(items, touching)


def test_a_cleared_frame_holds_the_background():
    frame = Frame.cleared(4, 3)
    assert np.all(frame.depth == 1) and np.all(frame.code == -1) and np.all(frame.actor == -1)
    counting = Frame.cleared(4, 3, count_mode=True)
    assert counting.depth.size == counting.code.size == 0 and counting.counts.shape == (2, 12)
