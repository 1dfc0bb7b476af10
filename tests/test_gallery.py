"""The comparison gallery: every figure is a PNG that shows real renders, pixel for pixel, and what it claims.

Each figure function is run at a small panel size; the test opens the PNG with Pillow, checks
its size and that every image panel is the render's 8-bit levels exactly, then checks the
lecture's claim on the renders with numbers worked by hand.
"""

from __future__ import annotations

import re
import runpy
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from PIL import Image

import shadekit as sk
from shadekit import gallery

SIZE = (120, 120)
EXAMPLES = sorted((Path(__file__).parents[1] / "examples" / "gallery").glob("plot_*.py"))


def levels(rgb):
    """Floats in [0, 1] to 8-bit levels as VTK rounds them."""
    return np.floor(np.asarray(rgb, dtype=float) * 255 + 0.5).astype(int)


def check_png(fig: gallery.GalleryFigure) -> np.ndarray:
    """The PNG opens, has the figure's size and holds every image panel pixel for pixel."""
    assert fig.path is not None and fig.path.is_file()
    with Image.open(fig.path) as im:
        assert im.format == "PNG"
        assert im.size == fig.size
        png = np.asarray(im.convert("RGB"))
    for panel in fig.panels:
        if panel.levels is not None:
            left, top, right, bottom = fig.box(panel.label)
            np.testing.assert_array_equal(png[top:bottom, left:right], panel.levels, err_msg=panel.label)
    return png


# -- layout -------------------------------------------------------------------------------------


def test_compose_lays_panels_out_unresampled(tmp_path):
    rng = np.random.default_rng(1)
    a = rng.integers(0, 256, (40, 60, 3)).astype(np.uint8)
    b = rng.random((40, 60, 3))
    fig = gallery.compose([gallery.Panel("a", a, "note"), gallery.Panel("b", b), gallery.Panel("c", a[..., 0] * 1.0)],
                          "title", ncols=2, out=tmp_path / "grid.png")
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
    fig = gallery.compose([gallery.Panel("rgb", img), gallery.Panel("map", img[..., 0], colorbar="levels")],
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
def test_compose_refuses_bad_panels(panels, match):
    with pytest.raises(sk.ValidationError, match=match):
        gallery.compose(panels, "t")


def test_panel_needs_one_image_or_curves():
    with pytest.raises(sk.ValidationError, match="an image or curves"):
        gallery.Panel("empty")
    with pytest.raises(sk.ValidationError, match=r"\(H, W\) or \(H, W, 3\)"):
        gallery.Panel("rgba", np.zeros((4, 4, 4)))


def test_figures_are_written_as_png_only_into_existing_folders(tmp_path):
    panel = [gallery.Panel("a", np.zeros((4, 4, 3)))]
    with pytest.raises(sk.ValidationError, match="must end in .png"):
        gallery.compose(panel, "t", out=tmp_path / "a.jpg")
    with pytest.raises(sk.ValidationError, match="does not exist"):
        gallery.compose(panel, "t", out=tmp_path / "missing" / "a.png")
    with pytest.raises(sk.ValidationError, match="ncols"):
        gallery.compose(panel, "t", ncols=0)
    assert list(tmp_path.iterdir()) == []


# -- the figures --------------------------------------------------------------------------------


def test_light_types(tmp_path):
    fig = gallery.light_types(out=tmp_path / "lights.png", window_size=SIZE)
    check_png(fig)
    floor = {label: np.asarray(fig[label].image)[fig[label].image.gbuffer.actor == 0]
             for label in ("point", "directional", "area", "ambient")}
    # directional: every ray meets the floor at the same angle: I = k_d cos(theta) color, one colour
    d = np.array([0.35, -1.0, -0.45])
    cos_theta = 1.0 / np.linalg.norm(d)
    assert np.unique(levels(floor["directional"]), axis=0).tolist() == [[levels(0.9 * cos_theta * 0.85).item()] * 3]
    # point: the angle varies over the floor; area: the same total intensity, a lower, softer peak
    assert np.ptp(floor["point"][:, 0]) > 0.3
    assert floor["area"].max() < floor["point"].max() - 0.05
    assert np.ptp(floor["area"][:, 0]) < np.ptp(floor["point"][:, 0])
    # ambient alone: a silhouette, I_a = k_a L_a color on each mesh
    ambient = fig["ambient"].image
    bunny = np.asarray(ambient)[ambient.gbuffer.actor == 1]
    assert np.unique(levels(floor["ambient"]), axis=0).tolist() == [levels(0.45 * np.array([0.85] * 3)).tolist()]
    assert np.unique(levels(bunny), axis=0).tolist() == [levels(0.7 * np.array([0.85, 0.7, 0.5])).tolist()]


def test_reflection_terms_add_up_to_the_total(tmp_path):
    fig = gallery.reflection_terms(out=tmp_path / "terms.png", window_size=SIZE)
    check_png(fig)
    assert [p.label for p in fig.panels] == ["ambient", "diffuse", "specular", "total"]
    amb, dif, spe, tot = (np.asarray(p.image) for p in fig.panels)
    covered = fig["total"].image.gbuffer.mask
    # ambient alone is a flat silhouette: k_a L_a color = 0.35 * 0.8 * (0.85, 0.7, 0.5)
    assert np.unique(levels(amb[covered]), axis=0).tolist() == [levels(0.28 * np.array([0.85, 0.7, 0.5])).tolist()]
    unclamped = covered & (tot < 1.0).all(axis=2)
    assert unclamped.sum() > 0.9 * covered.sum()
    np.testing.assert_allclose((amb + dif + spe)[unclamped], tot[unclamped], atol=1e-12)
    assert spe[covered].max() > 0.3 and np.median(spe[covered]) < 0.01  # the highlights are small


def test_specular_power_sweep_highlight_narrows(tmp_path):
    fig = gallery.specular_power_sweep((4, 16, 64, 256), out=tmp_path / "sweep.png", window_size=SIZE)
    check_png(fig)
    bright = [int((np.asarray(p.image).min(axis=2) > 0.5).sum()) for p in fig.panels[:4]]
    assert bright[0] > bright[1] > bright[2] > bright[3] > 0
    assert [p.note for p in fig.panels[:4]] == [f"highlight: {n} px" for n in bright]
    curves = fig["decay factor"].curves
    assert [name for name, _, _ in curves] == ["alpha = 4", "alpha = 16", "alpha = 64", "alpha = 256"]
    _, phi, y = curves[1]
    assert y[0] == 1.0 and y[np.searchsorted(phi, 60.0)] == pytest.approx(0.5**16)
    with pytest.raises(sk.ValidationError, match="specular power"):
        gallery.specular_power_sweep((4, 0))


def test_overflow_matches_the_analytic_caps(tmp_path):
    fig = gallery.overflow(out=tmp_path / "overflow.png", window_size=SIZE)
    check_png(fig)
    image = fig["clamped to [0, 1]"].image
    covered = image.gbuffer.mask
    mask = fig["channels above 1"].image
    # parallel projection, headlight: channel c is k_a L_a C_c + k_d L C_c cos(theta) with cos(theta) = sqrt(1 - r^2),
    # so it exceeds 1 on the disc fraction 1 - t^2, t = (1 - k_a L_a C_c) / (k_d L C_c)
    for c, color in enumerate((1.0, 0.75, 0.3)):
        t = (1 - 0.1 * 0.5 * color) / (0.9 * 1.6 * color)
        expected = max(0.0, 1 - t**2)
        assert mask[..., c][covered].mean() == pytest.approx(expected, abs=0.01)
        assert (np.asarray(image)[..., c][mask[..., c] > 0] == 1.0).all()  # clamped to exactly 1
    assert image.overflow == int(mask.sum())
    raw = fig["raw sum"].image
    assert raw.max() == pytest.approx(0.05 + 1.44, abs=0.01)


def test_rgb_coefficients_scale_each_channel(tmp_path):
    fig = gallery.rgb_coefficients(out=tmp_path / "rgb.png", window_size=SIZE)
    check_png(fig)
    grey, orange, shiny = (np.asarray(p.image) for p in fig.panels[:3])
    lit = fig.panels[0].image.gbuffer.mask & (grey[..., 0] > 0.05)
    # white light, white colour, diffuse only: the channels are k_d = (0.9, 0.5, 0.2) times the same cos(theta)
    np.testing.assert_allclose(orange[lit] / orange[lit][:, [0]], np.broadcast_to([1.0, 0.5 / 0.9, 0.2 / 0.9],
                                                                                   (lit.sum(), 3)), rtol=1e-9)
    below = lit & (orange[..., 0] < 1.0)
    np.testing.assert_allclose(orange[below][:, 0], grey[below][:, 0] * 0.9 / 0.6, rtol=1e-9)
    # the blue-tinted specular adds most to blue: k_s = (0.2, 0.5, 1.0)
    added = shiny - orange
    peak = np.unravel_index(np.argmax(added[..., 2]), added.shape[:2])
    assert added[peak][2] > added[peak][1] > added[peak][0] > 0
    for c, name in enumerate("RGB"):
        np.testing.assert_array_equal(fig[f"{name} channel"].image, shiny[..., c])


def test_shading_comparison(tmp_path):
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


def test_normals_comparison(tmp_path):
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


def test_mach_bands_flat_is_a_staircase(tmp_path):
    fig = gallery.mach_bands(out=tmp_path / "mach.png", window_size=SIZE, resolution=14)
    check_png(fig)
    row = SIZE[1] // 2
    flat, gouraud = (fig[label].image for label in ("flat", "Gouraud"))
    covered = flat.gbuffer.mask[row]
    steps = np.unique(np.asarray(flat)[row][covered], axis=0).shape[0]
    assert 4 <= steps <= 8  # about half of the 14 facets face the camera
    assert np.unique(np.asarray(gouraud)[row][covered], axis=0).shape[0] > 30
    assert fig["flat"].row == row


def test_gouraud_loses_the_highlight_phong_keeps(tmp_path):
    fig = gallery.gouraud_highlight(out=tmp_path / "highlight.png", window_size=SIZE)
    check_png(fig)
    gouraud, phong = np.asarray(fig["Gouraud"].image), np.asarray(fig["Phong"].image)
    assert phong.min(axis=2).max() > 0.9  # a white highlight
    assert gouraud.max() < 0.6 and gouraud.min(axis=2).max() < 0.2  # no highlight at all
    assert fig["|Phong - Gouraud|"].image.max() > 150


@pytest.mark.slow
def test_vtk_vs_textbook(tmp_path):
    fig = gallery.vtk_vs_textbook(out=tmp_path / "vtk.png", window_size=SIZE)
    check_png(fig)
    own = fig["|vtk model - VTK|"].image
    lecture = fig["|lecture - VTK|"].image
    assert own.count() > 0.9 * fig["shadekit: model='vtk'"].image.gbuffer.mask.sum()
    assert own.max() <= 1.0  # shadekit's model of VTK: within one level of VTK on every compared pixel
    assert lecture.mean() > 5.0  # the lecture's model is not VTK's (the single-headlight shortcut)


@pytest.mark.slow
def test_vtk_gouraud(tmp_path):
    fig = gallery.vtk_gouraud(out=tmp_path / "vtk_gouraud.png", window_size=SIZE)
    check_png(fig)
    ours = fig["shadekit Gouraud"].image
    label = gallery._vtk_label()
    interpolated = fig[f"{label}: vertex colours"].image
    lit = fig[f"{label}: lit 'Gouraud'"].image
    both = ours.gbuffer.mask & (interpolated != levels(gallery.BACKGROUND)).any(axis=2)
    assert np.abs(interpolated.astype(int) - levels(ours))[both].max() <= 1
    assert lit.min(axis=2).max() > 0.9 * 255  # VTK lights per fragment: a white highlight
    assert np.asarray(ours).min(axis=2).max() < 0.2  # the lecture's Gouraud: none


@pytest.mark.slow
def test_build_all_writes_every_figure(tmp_path):
    out = tmp_path / "gallery"
    figures = gallery.build_all(out, window_size=(64, 64), vtk=False)
    assert sorted(figures) == sorted(set(gallery.FIGURES) - set(gallery.VTK_FIGURES))
    assert sorted(p.name for p in out.iterdir()) == sorted(f"{name}.png" for name in figures)
    for fig in figures.values():
        check_png(fig)
    (tmp_path / "file").write_text("")
    with pytest.raises(sk.ValidationError, match="not a folder"):
        gallery.build_all(tmp_path / "file")


@pytest.mark.slow
@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_gallery_example_runs(script, monkeypatch):
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.chdir(script.parent)
    try:
        runpy.run_path(str(script), run_name="__main__")
        assert plt.get_fignums(), f"{script.name} shows no figure"
    finally:
        plt.close("all")


def test_there_is_an_example_per_concept():
    assert len(EXAMPLES) >= 10
    for script in EXAMPLES:
        text = script.read_text()
        assert text.startswith('"""\n') and "\n===" in text.split('"""')[1], f"{script.name}: no title docstring"


def test_the_api_reference_documents_every_public_name():
    api = (Path(__file__).parents[1] / "docs" / "api.rst").read_text()
    documented = set(re.findall(r"^\.\. (?:autofunction|autoclass|autodata|data):: (\w+)", api, flags=re.M))
    assert sorted(set(sk.__all__) - documented) == []
    assert sorted(documented - set(sk.__all__)) == []
