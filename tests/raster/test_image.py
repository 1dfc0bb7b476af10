"""Images to PNG files (shadekit.raster.image): rounding as VTK rounds, atomic writes, refusals."""

from __future__ import annotations

import os

import numpy as np
import pytest
from PIL import Image

import shadekit as sk


def test_save_image_round_trips_and_replaces_atomically(tmp_path):
    image = np.zeros((6, 8, 3))
    image[1, 2] = (1.0, 0.5, 0.25)
    path = tmp_path / "out.png"
    assert sk.save_image(path, image) == path
    back = np.asarray(Image.open(path))
    assert back.shape == (6, 8, 3) and back[1, 2].tolist() == [255, 128, 64] and back[0, 0].tolist() == [0, 0, 0]
    sk.save_image(str(path), np.full((6, 8, 3), 255, np.uint8))
    assert np.asarray(Image.open(path)).min() == 255
    with pytest.raises(sk.ValidationError):
        sk.save_image(path, np.full((6, 8, 3), np.nan))
    assert np.asarray(Image.open(path)).min() == 255  # the old file is intact
    assert sorted(os.listdir(tmp_path)) == ["out.png"]  # no temporary files left behind


@pytest.mark.parametrize(
    "image, message",
    [
        (np.zeros((4, 4)), "shape"),
        (np.zeros((4, 4, 2)), "shape"),
        (np.zeros((0, 4, 3)), "shape"),
        (np.full((4, 4, 3), 1.5), r"\[0, 1\]"),
        (np.zeros((4, 4, 3), bool), "floats"),
        (np.zeros((4, 4, 3), np.int32), "floats"),
    ],
)
def test_save_image_refuses_bad_arrays(tmp_path, image, message):
    with pytest.raises(sk.ValidationError, match=message):
        sk.save_image(tmp_path / "x.png", image)
    assert not os.listdir(tmp_path)


def test_save_image_refuses_bad_paths(tmp_path):
    with pytest.raises(sk.ValidationError, match=r"\.png"):
        sk.save_image(tmp_path / "x.jpg", np.zeros((2, 2, 3)))
    with pytest.raises(sk.ValidationError, match="does not exist"):
        sk.save_image(tmp_path / "missing" / "x.png", np.zeros((2, 2, 3)))
