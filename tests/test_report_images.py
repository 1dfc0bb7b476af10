"""The pictures of a report (shadekit.report_images): the mask's colours, PNG bytes, 8-bit rounding."""

from __future__ import annotations

import io

import numpy as np
from PIL import Image

import shadekit as sk
from shadekit.measurement import measure
from shadekit.report_images import (
    MASK_COLORS,
    SIDE_BY_SIDE_ORIGIN,
    heatmap_png,
    mask_image,
    mask_png,
    measurement_pngs,
    side_by_side_png,
)


def _measurement():
    cells = np.full((30, 40), -1)
    cells[5:25, 8:32] = np.arange(20 * 24).reshape(20, 24)
    sk_cells = cells.copy()
    sk_cells[5, 8:32] = -1  # one row of coverage lost
    vtk = np.random.default_rng(0).integers(0, 200, (30, 40, 3)).astype(np.uint8)
    return measure(
        "phong",
        "raster",
        "",
        vtk,
        vtk / 255.0,
        (np.where(cells >= 0, 0, -1), cells),
        (np.where(sk_cells >= 0, 0, -1), sk_cells),
    )


def test_mask_image_colours():
    image = mask_image(_measurement())
    assert tuple(image[0, 0]) == MASK_COLORS["background"]
    assert tuple(image[5, 10]) == MASK_COLORS["coverage mismatch"]
    assert tuple(image[15, 20]) == MASK_COLORS["compared"]


def test_pngs_are_pngs_larger_than_the_image():
    m = _measurement()
    for make in (heatmap_png, mask_png, side_by_side_png):
        with Image.open(io.BytesIO(make(m))) as im:
            assert im.format == "PNG" and im.width > 40 and im.height > 30


def test_side_by_side_shows_shadekit_rounded_as_vtk_rounds():
    """The shadekit panel holds rgb_to_uint8 of the float image (VTK's floor(255 x + 0.5), as save_image)."""
    vtk = np.zeros((2, 2, 3), np.uint8)
    ours = np.full((2, 2, 3), 0.5 / 255)  # exactly half a level: VTK rounds it up
    cells = np.zeros((2, 2), int)
    m = measure("flat", "gbuffer", "", vtk, ours, (cells, cells))
    x0, top = SIDE_BY_SIDE_ORIGIN
    with Image.open(io.BytesIO(side_by_side_png(m))) as im:
        x = x0 + 2 + 14  # the second panel: after the first (2 pixels wide) and the gap
        panel = np.asarray(im.convert("RGB"))[top : top + 2, x : x + 2]
    assert panel.tolist() == sk.rgb_to_uint8(ours.reshape(-1, 3)).reshape(2, 2, 3).tolist()


def test_panels_are_framed_apart_on_a_white_background():
    """On white images, each panel keeps a grey frame: panels do not run together."""
    white = np.full((20, 30, 3), 255, np.uint8)
    cells = np.zeros((20, 30), int)
    m = measure("flat", "gbuffer", "", white, white / 255.0, (cells, cells))
    x0, top = SIDE_BY_SIDE_ORIGIN
    with Image.open(io.BytesIO(side_by_side_png(m))) as im:
        rgb = np.asarray(im.convert("RGB"))
    row = rgb[top + 10]
    for k in range(2):  # the frames on both sides of the gap between panel k and k + 1
        right, left = x0 + k * 44 + 30, x0 + (k + 1) * 44 - 1
        assert tuple(row[right]) == tuple(row[left]) == (150, 150, 150)
        assert (row[right + 1 : left] == 255).all()


def test_measurement_pngs_are_the_single_pictures():
    m = _measurement()
    assert measurement_pngs(m) == {"heatmap": heatmap_png(m), "mask": mask_png(m), "side-by-side": side_by_side_png(m)}


def test_heat_colours_are_matplotlibs():
    import matplotlib

    from shadekit.report_images import _heat_index, _heat_lut

    x = np.linspace(0, 1, 1001)
    expected = sk.rgb_to_uint8(matplotlib.colormaps["inferno"](x)[:, :3])
    assert np.array_equal(_heat_lut()[_heat_index(x)], expected)


def test_heat_map_is_the_difference_map_in_colour():
    from shadekit.report_images import _heat_index, _heat_lut, _heat_rgb

    m = _measurement()
    off = measure(
        "phong",
        "raster",
        "",
        m.vtk_image,
        np.clip(m.shadekit_image + 0.013, 0, 1),
        (np.zeros((30, 40), int), np.zeros((30, 40), int)),
    )
    vmax = max(2.0, float(np.ceil(off.metrics.max_abs)))
    expected = _heat_lut()[_heat_index(sk.difference_map(off.vtk_image, off.shadekit_image) / vmax)]
    assert np.array_equal(_heat_rgb(off), expected)


def test_conversions_of_a_frozen_image_are_shared_and_a_writeable_one_is_converted_anew():
    from shadekit._arrays import frozen
    from shadekit.report_images import _uint8

    image = frozen(np.full((2, 2, 3), 0.5))
    assert _uint8(image) is _uint8(image) and int(_uint8(image)[0, 0, 0]) == 128
    loose = np.full((2, 2, 3), 0.5)
    first = _uint8(loose)
    loose[:] = 1.0
    assert int(first[0, 0, 0]) == 128 and int(_uint8(loose)[0, 0, 0]) == 255


def test_the_pictures_drawn_in_threads_are_the_bytes_drawn_in_one():
    from shadekit.report_images import reports_pngs

    m = _measurement()
    cells = np.zeros((30, 40), int)
    off = measure("phong", "raster", "", m.vtk_image, np.clip(m.shadekit_image + 0.013, 0, 1), (cells, cells))
    one = [measurement_pngs(x) for x in (m, off, m, off)]
    assert reports_pngs([m, off, m, off]) == one and one[0] != one[1]
