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
    bins = bin_triangles(setup_triangles(call, WIDTH, HEIGHT, band_rows), band_rows)
    raster_bands(call, bins, frame, 0)
    return frame


@pytest.mark.parametrize("band_rows", [1, 7, 1000])
def test_bands_of_any_height_give_the_same_frame(call, band_rows):
    expected, frame = draw(call, 16), draw(call, band_rows)
    assert np.array_equal(frame.code, expected.code) and np.array_equal(frame.depth, expected.depth)
    assert np.count_nonzero(frame.code >= 0) > 500 and np.all(frame.actor[frame.code >= 0] == 0)
    assert np.array_equal(draw(call, band_rows, count_mode=True).counts, draw(call, 16, count_mode=True).counts)


def test_each_band_lists_what_it_draws_in_submission_order(call):
    """Small triangles come as their covered pixels in the band, larger ones whole, in triangle order."""
    setup = setup_triangles(call, WIDTH, HEIGHT, 5)
    bins = bin_triangles(setup, 5)
    assert bins.rows == 5 and bins.offsets.shape == (-(-HEIGHT // 5) + 1,) and bins.offsets[-1] == len(bins.entries)
    assert np.array_equal(setup.counts.sum(axis=0), np.diff(bins.offsets))
    drawn = np.flatnonzero(setup.state == 1)
    fragments = whole = 0
    for b in range(bins.offsets.size - 1):
        entries = bins.entries[bins.offsets[b] : bins.offsets[b + 1]]
        pixel = entries[:, 0]
        triangle = np.where(pixel >= 0, entries[:, 2] >> 1, entries[:, 2])
        assert np.all(np.diff(triangle) >= 0) and np.all(np.isin(triangle, drawn))  # submission order, drawn ones
        rows = HEIGHT - 1 - pixel[pixel >= 0] // WIDTH  # window rows, from the bottom
        assert np.all((rows >= 5 * b) & (rows < 5 * b + 5))
        assert np.all(bins.entries_f[bins.offsets[b] : bins.offsets[b + 1]][pixel >= 0, 1] >= 0)  # depths
        fragments += np.count_nonzero(pixel >= 0)
        whole += np.count_nonzero(pixel < 0)
    assert fragments > 100 and whole > 100  # both kinds on this sphere
    front, back = draw(call, 5, count_mode=True).counts
    assert fragments <= front.sum() + back.sum()


def test_a_cleared_frame_holds_the_background():
    frame = Frame.cleared(4, 3)
    assert np.all(frame.depth == 1) and np.all(frame.code == -1) and np.all(frame.actor == -1)
    counting = Frame.cleared(4, 3, count_mode=True)
    assert counting.depth.size == counting.code.size == 0 and counting.counts.shape == (2, 12)
