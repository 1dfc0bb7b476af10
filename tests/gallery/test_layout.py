"""shadekit.gallery.layout: panels laid out unresampled, as a labelled grid, and written as PNG."""

from __future__ import annotations

import numpy as np
import pytest

import shadekit as sk
from shadekit import gallery


def test_figure_grid_lays_panels_out_unresampled(tmp_path, levels, check_png):
    rng = np.random.default_rng(1)
    a = rng.integers(0, 256, (40, 60, 3)).astype(np.uint8)
    b = rng.random((40, 60, 3))
    panels = [gallery.Panel("a", a, "note"), gallery.Panel("b", b), gallery.Panel("c", a[..., 0] * 1.0)]
    fig = gallery.figure_grid(panels, "title", ncols=2, out=tmp_path / "grid.png")
    # two columns of 60 + 2 * 8 px; a 36 px title, then rows of 44 + 40 + 2 * 8 px
    assert fig.size == (2 * 76, 36 + 2 * 100)
    assert fig.box("a") == (8, 36 + 8 + 44, 68, 36 + 8 + 44 + 40)
    assert fig.box("c") == (8, 136 + 8 + 44, 68, 136 + 8 + 44 + 40)
    png = check_png(fig)
    left, top, right, bottom = fig.box("b")
    np.testing.assert_array_equal(png[top:bottom, left:right], levels(b))
    assert fig["b"].label == "b"
    with pytest.raises(KeyError, match="no panel 'x'"):
        fig["x"]


def test_a_colour_bar_makes_only_its_row_taller():
    img = np.zeros((30, 30, 3))
    fig = gallery.figure_grid([gallery.Panel("rgb", img), gallery.Panel("map", img[..., 0], colorbar="levels")],
                              "t", ncols=1)
    assert fig.size == (46, 36 + (44 + 30 + 16) + (44 + 30 + 16 + 46))


@pytest.mark.parametrize(
    "panels, match",
    [
        ([], "one or more Panel"),
        (["not a panel"], "one or more Panel"),
        ([gallery.Panel("a", np.zeros((4, 4, 3))), gallery.Panel("b", np.zeros((5, 4, 3)))], "one size"),
        ([gallery.Panel("a", np.zeros((4, 4, 3))), gallery.Panel("a", np.zeros((4, 4, 3)))], "different labels"),
    ],
)
def test_figure_grid_refuses_bad_panels(panels, match):
    with pytest.raises(sk.ValidationError, match=match):
        gallery.figure_grid(panels, "t")


def test_panel_needs_one_image_or_curves():
    with pytest.raises(sk.ValidationError, match="an image or curves"):
        gallery.Panel("empty")
    with pytest.raises(sk.ValidationError, match=r"\(H, W\) or \(H, W, 3\)"):
        gallery.Panel("rgba", np.zeros((4, 4, 4)))


def test_figures_are_written_as_png_only_into_existing_folders(tmp_path):
    panel = [gallery.Panel("a", np.zeros((4, 4, 3)))]
    with pytest.raises(sk.ValidationError, match="must end in .png"):
        gallery.figure_grid(panel, "t", out=tmp_path / "a.jpg")
    with pytest.raises(sk.ValidationError, match="does not exist"):
        gallery.figure_grid(panel, "t", out=tmp_path / "missing" / "a.png")
    with pytest.raises(sk.ValidationError, match="ncols"):
        gallery.figure_grid(panel, "t", ncols=0)
    assert list(tmp_path.iterdir()) == []


def test_compose_is_a_deprecated_alias_of_figure_grid(tmp_path):
    panels = [gallery.Panel("a", np.zeros((20, 40, 3))), gallery.Panel("b", np.ones((20, 40)), colorbar="x")]
    with pytest.warns(DeprecationWarning, match="figure_grid"):
        old = gallery.compose(panels, "t", ncols=1, out=tmp_path / "old.png")
    new = gallery.figure_grid(panels, "t", ncols=1, out=tmp_path / "new.png")
    assert (old.size, old.boxes, old.ncols) == (new.size, new.boxes, new.ncols)
    assert old.path.read_bytes() == new.path.read_bytes()
