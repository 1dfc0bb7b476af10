"""The pictures of a report (shadekit.report_images): the mask's colours, PNG bytes, 8-bit rounding."""

from __future__ import annotations

import io

import numpy as np
from PIL import Image

import shadekit as sk
from shadekit.measurement import measure
from shadekit.report_images import MASK_COLORS, heatmap_png, mask_image, mask_png, side_by_side_png


def _measurement():
    cells = np.full((30, 40), -1)
    cells[5:25, 8:32] = np.arange(20 * 24).reshape(20, 24)
    sk_cells = cells.copy()
    sk_cells[5, 8:32] = -1  # one row of coverage lost
    vtk = np.random.default_rng(0).integers(0, 200, (30, 40, 3)).astype(np.uint8)
    return measure("phong", "raster", "", vtk, vtk / 255.0, (np.where(cells >= 0, 0, -1), cells),
                   (np.where(sk_cells >= 0, 0, -1), sk_cells))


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
    with Image.open(io.BytesIO(side_by_side_png(m))) as im:
        panel = np.asarray(im.convert("RGB"))[40:42, 2 + 6:4 + 6]
    assert panel.tolist() == sk.rgb_to_uint8(ours.reshape(-1, 3)).reshape(2, 2, 3).tolist()
