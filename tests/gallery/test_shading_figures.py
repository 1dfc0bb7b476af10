"""The shading figures (shadekit.gallery.shading_figures): each PNG shows real renders, pixel for
pixel, and the lecture's claim holds on them.
"""

from __future__ import annotations

import numpy as np
import pytest

from shadekit import gallery

SIZE = (120, 120)


def test_shading_comparison(tmp_path, levels, check_png):
    fig = gallery.shading_comparison(out=tmp_path / "shading.png", window_size=SIZE)
    check_png(fig)
    flat, gouraud = fig["flat"].image, fig["Gouraud"].image
    cells = flat.gbuffer.cell[flat.gbuffer.mask]
    colours = levels(np.asarray(flat)[flat.gbuffer.mask])
    pairs = np.unique(np.column_stack([cells, colours]), axis=0)
    assert pairs.shape[0] == np.unique(cells).size  # flat: one intensity per polygon
    # Gouraud: intensities vary inside a polygon (the polygons covering 10 pixels or more)
    g_cells = gouraud.gbuffer.cell[gouraud.gbuffer.mask]
    g_colours = levels(np.asarray(gouraud)[gouraud.gbuffer.mask])
    ids, sizes = np.unique(g_cells, return_counts=True)
    large = ids[sizes >= 10]
    varied = [np.unique(g_colours[g_cells == c], axis=0).shape[0] > 1 for c in large]
    assert large.size > 20 and np.mean(varied) > 0.9


def test_normals_comparison(tmp_path, levels, check_png):
    fig = gallery.normals_comparison(out=tmp_path / "normals.png", window_size=SIZE)
    check_png(fig)
    exact = fig["exact normals"].image
    covered = exact.gbuffer.mask

    def mean_levels(label):
        return float(np.abs(levels(fig[label].image) - levels(exact))[covered].mean())

    assert mean_levels("average of faces") < 2.0 and mean_levels("by angle") < 2.0
    assert mean_levels("flat: polygon normals") > 3 * mean_levels("average of faces")
    # the cube: average and area weighting lean the corner normals, angle and N. Max do not (same image)
    np.testing.assert_array_equal(fig["cube: by angle"].levels, fig["cube: N. Max"].levels)
    np.testing.assert_array_equal(fig["cube: average"].levels, fig["cube: by area"].levels)
    assert np.abs(levels(fig["cube: average"].image) - levels(fig["cube: by angle"].image)).max() > 20
    assert fig["cube: by angle"].note == "corner normal (0.58, -0.58, 0.58)"
    assert fig["cube: average"].note == "corner normal (0.67, -0.33, 0.67)"  # (2, -1, 2) / 3 by hand


def test_mach_bands_flat_is_a_staircase(tmp_path, check_png):
    fig = gallery.mach_bands(out=tmp_path / "mach.png", window_size=SIZE, resolution=14)
    check_png(fig)
    row = SIZE[1] // 2
    flat, gouraud = (fig[label].image for label in ("flat", "Gouraud"))
    covered = flat.gbuffer.mask[row]
    steps = np.unique(np.asarray(flat)[row][covered], axis=0).shape[0]
    assert 4 <= steps <= 8  # about half of the 14 facets face the camera
    assert np.unique(np.asarray(gouraud)[row][covered], axis=0).shape[0] > 30
    assert fig["flat"].row == row


def test_gouraud_loses_the_highlight_phong_keeps(tmp_path, check_png):
    fig = gallery.gouraud_highlight(out=tmp_path / "highlight.png", window_size=SIZE)
    check_png(fig)
    gouraud, phong = np.asarray(fig["Gouraud"].image), np.asarray(fig["Phong"].image)
    assert phong.min(axis=2).max() > 0.9  # a white highlight
    assert gouraud.max() < 0.6 and gouraud.min(axis=2).max() < 0.2  # no highlight at all
    assert fig["|Phong - Gouraud|"].image.max() > 150
    # each curve's peak is marked where it is, and the image's note gives the same peak
    plot = fig["intensity along the row"]
    for (name, columns, values), (text, x, y) in zip(plot.curves, plot.marks):
        peak = int(np.argmax(values))
        assert (x, y) == (columns[peak], values[peak]) and text == f"{values[peak]:.2f}"
        assert fig[name].note.startswith(f"row peak {text} at x = {x}:")
        row = np.asarray(fig[name].image)[fig[name].row].mean(axis=1)
        assert row.max() == pytest.approx(y)  # the plotted profile is the marked image row's
    assert plot.marks[0][1] != plot.marks[1][1]  # Gouraud's row peaks elsewhere than the highlight
