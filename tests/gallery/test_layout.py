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
    fig = gallery.figure_grid(
        [gallery.Panel("rgb", img), gallery.Panel("map", img[..., 0], colorbar="levels")], "t", ncols=1
    )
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


def test_every_image_has_a_grey_frame_around_it_outside_its_pixels(tmp_path, check_png):
    white = np.ones((30, 40, 3))  # a white render on the white figure: only the frame keeps the panels apart
    panels = [
        gallery.Panel("a", white),
        gallery.Panel("b", white),
        gallery.Panel("c", white[..., 0], cmap="gray", vmin=0, vmax=1),
    ]
    fig = gallery.figure_grid(panels, "t", out=tmp_path / "white.png")
    png = check_png(fig).astype(int)
    for label in "abc":
        left, top, right, bottom = fig.box(label)
        assert (png[top:bottom, left:right] == 255).all()
        ring = np.concatenate(
            [
                png[top - 1, left - 1 : right + 1],
                png[bottom, left - 1 : right + 1],
                png[top - 1 : bottom + 1, left - 1],
                png[top - 1 : bottom + 1, right],
            ]
        )
        assert (ring == 153).all(), label  # 1 px of 60 % grey
        assert (png[top - 2, left - 2 : right + 2] == 255).all() and (png[top:bottom, right + 1] == 255).all()


def test_a_colour_key_draws_its_swatches_under_the_image(tmp_path):
    key = [("red", (1.0, 0.0, 0.0)), ("blue", (0, 0, 255))]
    fig = gallery.figure_grid([gallery.Panel("mask", np.zeros((40, 120, 3)), key=key)], "t", out=tmp_path / "k.png")
    assert fig.size[1] == 36 + 44 + 40 + 16 + 46  # the key's row is taller by the foot
    assert fig["mask"].key == (("red", (1.0, 0.0, 0.0)), ("blue", (0.0, 0.0, 1.0)))
    from PIL import Image

    png = np.asarray(Image.open(fig.path).convert("RGB")).astype(int)
    left, _, right, bottom = fig.box("mask")
    foot = png[bottom + 1 :, left:right]
    for colour in ((255, 0, 0), (0, 0, 255)):
        assert (foot == colour).all(axis=2).sum() >= 64, colour  # at least an 8 x 8 swatch
    with pytest.raises(sk.ValidationError, match=r"'red' must be 3 numbers"):
        gallery.Panel("m", np.zeros((4, 4, 3)), key=[("red", (1, 0))])
    with pytest.raises(sk.ValidationError, match=r"in \[0, 1\] or levels in 0..255"):
        gallery.Panel("m", np.zeros((4, 4, 3)), key=[("red", (2.0, 0, 0))])
    with pytest.raises(sk.ValidationError, match="marks need curves"):
        gallery.Panel("m", np.zeros((4, 4, 3)), marks=[("peak", 1, 1)])


def test_small_panels_still_draw_their_colour_bars_and_curves(tmp_path):
    panels = [
        gallery.Panel("map", np.zeros((20, 17)), colorbar="x"),
        gallery.Panel("plot", curves=[("c", [0, 1], [0, 1])], marks=[("top", 1, 1)]),
    ]
    fig = gallery.figure_grid(panels, "t", out=tmp_path / "small.png")
    assert fig.path.stat().st_size > 0


def test_show_writes_next_to_a_script_and_nothing_under_sphinx_gallery(tmp_path, monkeypatch):
    import importlib.util
    import sys

    fig = gallery.figure_grid([gallery.Panel("grey", np.full((8, 8, 3), 0.5))], "t")
    # sphinx-gallery runs an example in a fresh "__main__" module without __file__ (it captures the figure)
    fake_main = importlib.util.module_from_spec(importlib.util.spec_from_loader("__main__", None))
    monkeypatch.setitem(sys.modules, "__main__", fake_main)
    assert fig.show() is None
    # a script: python plot_x.py runs it as "__main__" with its file and no module spec
    script = tmp_path / "plot_x.py"
    fake_main.__file__, fake_main.__spec__ = str(script), None
    assert fig.show() == tmp_path / "plot_x.png"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plot_x.png"]
