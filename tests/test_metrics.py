"""Image metrics (shadekit.metrics) on hand-made images with known differences."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import shadekit as sk
from shadekit.metrics import row_differences, row_metrics, to_levels


def gray(value, shape=(4, 5)):
    return np.full((*shape, 3), value, dtype=np.uint8)


def test_identical_images_have_zero_difference():
    m = sk.difference_metrics(gray(17), gray(17))
    assert m == sk.DifferenceMetrics(0.0, 0.0, 1.0, 20)


def test_metrics_of_known_differences():
    a = gray(100, (2, 2))
    b = a.copy()
    b[0, 0] = (103, 100, 100)  # 3 levels in one channel
    b[0, 1] = (101, 99, 101)  # one level in every channel: still within 1
    b[1, 0] = (100, 100, 98)  # 2 levels
    m = sk.difference_metrics(a, b)
    assert m.max_abs == 3.0
    assert m.mean_abs == pytest.approx((3 + 3 + 2) / 12)
    assert m.within_1 == pytest.approx(0.5)  # pixels (0, 1) and (1, 1)
    assert m.pixels == 4


def test_float_images_are_measured_unrounded_in_levels():
    vtk = gray(128, (1, 2))
    ours = np.full((1, 2, 3), 127.6 / 255)  # VTK's framebuffer rounds 127.6 to 128: 0.4 levels off
    m = sk.difference_metrics(vtk, ours)
    assert m.max_abs == pytest.approx(0.4)
    assert m.within_1 == 1.0


def test_mask_selects_pixels_and_empty_mask_compares_nothing():
    a, b = gray(0, (1, 3)), gray(0, (1, 3))
    b[0, 2] = 200
    assert sk.difference_metrics(a, b, np.array([[True, True, False]])).max_abs == 0.0
    empty = sk.difference_metrics(a, b, np.zeros((1, 3), bool))
    assert empty.pixels == 0 and empty.max_abs == 0.0


def test_alpha_is_dropped():
    rgba = np.zeros((1, 1, 4), np.uint8)
    rgba[..., 3] = 255
    assert sk.difference_metrics(rgba, gray(0, (1, 1))).max_abs == 0.0


@pytest.mark.parametrize(
    "image, message",
    [
        (np.zeros((4, 4)), r"\(H, W, 3\)"),
        (np.full((2, 2, 3), 1.5), r"floats must lie in \[0, 1\]"),
        (np.full((2, 2, 3), np.nan), "finite"),
        (np.zeros((2, 2, 3), np.int32), "uint8"),
    ],
)
def test_bad_images_are_refused(image, message):
    with pytest.raises(sk.ValidationError, match=message):
        sk.difference_metrics(image, image)


def test_shape_mismatch_and_bad_mask_are_refused():
    with pytest.raises(sk.ValidationError, match="same shape"):
        sk.difference_metrics(gray(0, (2, 2)), gray(0, (2, 3)))
    with pytest.raises(sk.ValidationError, match="boolean"):
        sk.difference_metrics(gray(0, (2, 2)), gray(0, (2, 2)), np.ones((2, 2)))


def test_difference_map_is_the_largest_channel_difference():
    a, b = gray(10, (1, 1)), gray(10, (1, 1))
    b[0, 0] = (12, 5, 11)
    assert sk.difference_map(a, b).tolist() == [[5.0]]


# -- masks and agreement ---------------------------------------------------------------


def test_silhouette_of_a_square():
    covered = np.zeros((6, 6), bool)
    covered[1:5, 1:5] = True
    mask = sk.silhouette_mask(covered)
    # the square's 12 outer pixels, the 4 inner ones stay off, the whole ring around it is on
    assert not mask[2:4, 2:4].any()
    assert mask[1:5, 1:5].sum() == 12
    assert mask[0].all() and mask[5].all() and mask[:, 0].all() and mask[:, 5].all()


def test_silhouette_between_two_meshes_and_at_the_image_border():
    labels = np.full((3, 6), 0)
    labels[:, 3:] = 1  # two meshes side by side filling the image
    mask = sk.silhouette_mask(labels)
    assert mask[:, 2:4].all() and not mask[:, :2].any() and not mask[:, 4:].any()


def test_coverage_and_id_agreement():
    a = np.array([[True, True, False, False]])
    b = np.array([[True, False, False, True]])
    assert sk.coverage_agreement(a, b) == 0.5
    ids_a = np.array([[3, 4, -1, 7]])
    ids_b = np.array([[3, 5, 6, 7]])
    assert sk.id_agreement(ids_a, ids_b) == pytest.approx(2 / 3)
    assert sk.id_agreement(np.full((1, 2), -1), np.full((1, 2), -1)) == 1.0


def test_keyword_names_follow_skimage_and_positional_use_is_unchanged():
    a, b = gray(0, (1, 2)), gray(2, (1, 2))
    assert sk.difference_metrics(image_true=a, image_test=b) == sk.difference_metrics(a, b)
    assert sk.difference_map(image_true=a, image_test=b).tolist() == [[2.0, 2.0]]


def test_difference_metrics_and_map_are_those_of_the_masked_pixels_in_levels():
    a, b = gray(10, (2, 3)), np.full((2, 3, 3), 0.05)  # 8-bit against float: levels 10 and 12.75
    mask = np.array([[True, False, True], [True, True, False]])
    levels = np.abs(to_levels(a) - to_levels(b))
    assert sk.difference_metrics(a, b, mask) == row_metrics(levels[mask])
    m = sk.difference_metrics(a, b, mask)
    assert (m.max_abs, m.mean_abs, m.within_1, m.pixels) == (pytest.approx(2.75), pytest.approx(2.75), 0.0, 4)
    c = gray(10, (2, 3))
    c[0, 1] = (13, 10, 9)
    assert sk.difference_metrics(a, c) == row_metrics(np.abs(to_levels(a) - to_levels(c)).reshape(-1, 3))
    for image in (b, c):
        result = sk.difference_map(a, image)
        assert result.dtype == np.float64 and np.array_equal(
            result, np.abs(to_levels(a) - to_levels(image)).max(axis=2)
        )


def test_row_differences_of_8_bit_images_are_whole_levels_with_the_metrics_of_floats():
    rng = np.random.default_rng(7)
    a = rng.integers(0, 256, (37, 53, 3)).astype(np.uint8)
    b = np.clip(a.astype(int) + rng.integers(-2, 3, a.shape), 0, 255).astype(np.uint8)
    for rows in (np.flatnonzero(rng.random(37 * 53) < 0.4), np.arange(37 * 53)):  # some pixels, every pixel
        whole = row_differences(a, b, rows)
        levels = np.abs(to_levels(a).reshape(-1, 3)[rows] - to_levels(b).reshape(-1, 3)[rows])
        assert whole.dtype == np.int16 and np.array_equal(whole, levels)
        assert row_metrics(whole) == row_metrics(levels)
    floats = row_differences(a, b / 255.0, rows)  # a float image: its levels unrounded
    assert floats.dtype == np.float64 and np.allclose(floats, np.abs(a.astype(float) - b).reshape(-1, 3))


def test_the_metrics_module_loads_no_vtk_of_its_own():
    """shadekit.metrics imports numpy and shadekit's private helpers only (no VTK, no PyVista)."""
    code = (
        "import ast, pathlib, shadekit.metrics as m\n"
        "tree = ast.parse(pathlib.Path(m.__file__).read_text())\n"
        "names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]\n"
        "names += [n.module or '' for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]\n"
        "print(sorted(set(names)))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    # _arrays: shadekit's array helpers, which import numpy and mmap only
    assert out.strip() == "['__future__', '_arrays', '_typing', 'dataclasses', 'errors', 'numpy']"
