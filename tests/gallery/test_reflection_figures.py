"""The reflection model's figures (shadekit.gallery.reflection_figures): each PNG shows real renders,
pixel for pixel, and the lecture's claim holds on them, with numbers worked by hand.
"""

from __future__ import annotations

import numpy as np
import pytest

import shadekit as sk
from shadekit import gallery

SIZE = (120, 120)


def test_light_types(tmp_path, levels, check_png):
    fig = gallery.light_types(out=tmp_path / "lights.png", window_size=SIZE)
    check_png(fig)
    floor = {
        label: np.asarray(fig[label].image)[fig[label].image.gbuffer.actor == 0]
        for label in ("point", "directional", "area", "ambient")
    }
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


def test_reflection_terms_add_up_to_the_total(tmp_path, levels, check_png):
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


def test_specular_power_sweep_highlight_narrows(tmp_path, check_png):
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


def test_overflow_matches_the_analytic_caps(tmp_path, check_png):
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
    # the mask's colours have their key under it, drawn in the PNG: a swatch of each colour the mask shows
    assert fig["channels above 1"].key == (
        ("no channel > 1", (0.0, 0.0, 0.0)),
        ("R > 1", (1.0, 0.0, 0.0)),
        ("R and G > 1", (1.0, 1.0, 0.0)),
    )
    from PIL import Image

    png = np.asarray(Image.open(fig.path).convert("RGB")).astype(int)
    left, _, right, bottom = fig.box("channels above 1")
    foot = png[bottom + 1 :, left:right]
    for _, colour in fig["channels above 1"].key:
        assert (foot == np.multiply(colour, 255)).all(axis=2).sum() >= 64, colour
    left, _, right, bottom = fig.box("raw sum")  # and the raw sum's colour bar: a gradient of the colour map
    assert len(np.unique(png[bottom + 1 :, left:right].reshape(-1, 3), axis=0)) > 50


def test_rgb_coefficients_scale_each_channel(tmp_path, check_png):
    fig = gallery.rgb_coefficients(out=tmp_path / "rgb.png", window_size=SIZE)
    check_png(fig)
    grey, orange, shiny = (np.asarray(p.image) for p in fig.panels[:3])
    lit = fig.panels[0].image.gbuffer.mask & (grey[..., 0] > 0.05)
    # white light, white colour, diffuse only: the channels are k_d = (0.9, 0.5, 0.2) times the same cos(theta)
    np.testing.assert_allclose(
        orange[lit] / orange[lit][:, [0]], np.broadcast_to([1.0, 0.5 / 0.9, 0.2 / 0.9], (lit.sum(), 3)), rtol=1e-9
    )
    below = lit & (orange[..., 0] < 1.0)
    np.testing.assert_allclose(orange[below][:, 0], grey[below][:, 0] * 0.9 / 0.6, rtol=1e-9)
    # the blue-tinted specular adds most to blue: k_s = (0.2, 0.5, 1.0)
    added = shiny - orange
    peak = np.unravel_index(np.argmax(added[..., 2]), added.shape[:2])
    assert added[peak][2] > added[peak][1] > added[peak][0] > 0
    for c, name in enumerate("RGB"):
        np.testing.assert_array_equal(fig[f"{name} channel"].image, shiny[..., c])
