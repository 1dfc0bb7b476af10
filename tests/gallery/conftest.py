"""Checks shared by the gallery's tests: a figure's PNG holds its panels pixel for pixel."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from PIL import Image

from shadekit import gallery


def _levels(rgb) -> np.ndarray:
    """Floats in [0, 1] to 8-bit levels as VTK rounds them (as ``int``, so that differences may be negative)."""
    return np.floor(np.asarray(rgb, dtype=float) * 255 + 0.5).astype(int)


def _check_png(fig: gallery.GalleryFigure) -> np.ndarray:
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


@pytest.fixture
def levels() -> Callable[..., np.ndarray]:
    """``levels(rgb)``: floats in [0, 1] to integer 8-bit levels, ``floor(255 x + 0.5)``."""
    return _levels


@pytest.fixture
def check_png() -> Callable[[gallery.GalleryFigure], np.ndarray]:
    """``check_png(fig)``: assert the written PNG holds the figure's image panels exactly; return its RGB pixels."""
    return _check_png
