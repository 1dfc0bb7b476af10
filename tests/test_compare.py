"""Image metrics, masks, measurements and the report's files, on hand-made images with known differences."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

import shadekit as sk
from shadekit.compare import Bar, CrossCheckReport, measure
from shadekit._files import write_atomic
from shadekit.report_images import MASK_COLORS, mask_image


def gray(value, shape=(4, 5)):
    return np.full(shape + (3,), value, dtype=np.uint8)


# -- metrics ---------------------------------------------------------------------------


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


# -- measurements ----------------------------------------------------------------------


def ids(cells):
    cells = np.asarray(cells)
    return np.where(cells >= 0, 0, -1), cells


def test_measure_puts_every_pixel_in_one_category():
    vtk_cells = np.array([[0, 1, 2, -1, -1]])
    sk_cells = np.array([[0, 1, 5, 3, -1]])  # id mismatch at 2, coverage mismatch at 3
    vtk = gray(50, (1, 5))
    ours = np.full((1, 5, 3), 50 / 255)
    ours[0, 1] = 52.5 / 255
    m = measure("flat", "raster", "hand-made", vtk, ours, ids(vtk_cells), ids(sk_cells),
                bars=(("within_1", ">=", 0.999), ("coverage_agreement", ">=", 0.995)))
    assert m.pixel_counts == {"total": 5, "compared": 2, "silhouette": 0, "coverage_mismatch": 1,
                              "id_mismatch": 1, "discontinuity": 0, "background": 1}
    assert m.metrics.pixels == 2 and m.metrics.max_abs == pytest.approx(2.5)
    assert m.coverage_agreement == pytest.approx(0.8)
    assert m.id_agreement == pytest.approx(2 / 3)
    assert [b.passed for b in m.bars] == [False, False]
    assert not m.passed


def test_measure_on_vtk_pixels_compares_every_covered_pixel():
    cells = np.array([[0, 1], [-1, 2]])
    vtk = gray(200, (2, 2))
    m = measure("phong", "gbuffer", "hand-made", vtk, np.full((2, 2, 3), 200.5 / 255), ids(cells),
                bars=(("max_abs", "<=", 1.0),))
    assert m.metrics.pixels == 3 and m.passed
    assert m.coverage_agreement is None and m.id_agreement is None


def test_a_bar_over_no_pixel_fails():
    empty = np.full((2, 2), -1)
    m = measure("flat", "gbuffer", "nothing on screen", gray(0, (2, 2)), gray(0, (2, 2)), (empty, empty),
                bars=(("max_abs", "<=", 1.0),))
    assert m.metrics.pixels == 0 and not m.passed
    assert not Bar("max_abs", "<=", 1.0, 0.0, 0).passed


def test_a_bar_on_an_unknown_metric_is_refused():
    cells = np.zeros((1, 1), int)
    with pytest.raises(sk.ValidationError, match="cannot apply bar"):
        measure("flat", "gbuffer", "", gray(0, (1, 1)), gray(0, (1, 1)), ids(cells), bars=(("id_agreement", ">=", 1),))


def test_measurement_is_immutable():
    cells = np.zeros((1, 1), int)
    m = measure("flat", "gbuffer", "", gray(0, (1, 1)), gray(0, (1, 1)), ids(cells))
    with pytest.raises(ValueError):
        m.compared[0, 0] = False
    with pytest.raises(AttributeError):
        m.check = "raster"


# -- the report ------------------------------------------------------------------------


@pytest.fixture
def report():
    rng = np.random.default_rng(0)
    h, w = 30, 40
    cells = np.full((h, w), -1)
    cells[5:25, 8:32] = np.arange(20 * 24).reshape(20, 24)
    vtk = rng.integers(0, 200, (h, w, 3)).astype(np.uint8)
    exact = vtk / 255.0
    off = exact.copy()
    off[10:12, 10:20] = np.clip(off[10:12, 10:20] + 0.1, 0, 1)  # 20 pixels up to 25.5 levels off
    sk_cells = cells.copy()
    sk_cells[5, 8:32] = -1  # one row of coverage lost
    ms = (
        measure("phong", "gbuffer", "exact", vtk, exact, ids(cells), bars=(("max_abs", "<=", 1.0),)),
        measure("phong", "raster", "20 bad pixels", vtk, off, ids(cells), ids(sk_cells),
                bars=(("within_1", ">=", 0.999), ("coverage_agreement", ">=", 0.995))),
    )
    return CrossCheckReport(ms, {"window_size": [w, h]}, {"renderer": "hand-made"}, {"total": 0.0})


def test_report_passes_only_when_every_bar_passes(report):
    assert report["phong", "gbuffer"].passed
    assert not report["phong", "raster"].passed
    assert not report.passed
    assert report.failures() == ["phong raster: within_1 >= 0.999 (got 0.95614 over 456 px)",
                                 "phong raster: coverage_agreement >= 0.995 (got 0.98 over 1200 px)"]
    with pytest.raises(KeyError, match="no measurement"):
        report["flat", "raster"]


def test_report_dict_is_json_ready(report):
    data = json.loads(json.dumps(report.to_dict()))
    raster = data["shadings"]["phong"]["raster"]
    assert raster["pixels"] == 456 and raster["max_abs"] == pytest.approx(25.5)
    assert sum(v for k, v in raster["pixel_counts"].items() if k not in ("total", "silhouette")) == 1200
    assert data["passed"] is False and len(data["failures"]) == 2


def test_report_table_has_a_row_per_measurement(report):
    lines = report.table().splitlines()
    assert lines[0].split()[:3] == ["shading", "check", "max_abs"]
    assert len(lines) == 4 and "FAIL" in lines[3] and "ok" in lines[2]


def test_save_writes_json_and_pngs(report, tmp_path):
    files = report.save(tmp_path / "out")
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == sorted(["report.json"] + [f"phong-{c}-{k}.png" for c in ("gbuffer", "raster")
                                                for k in ("heatmap", "mask", "side-by-side")])
    data = json.loads((tmp_path / "out" / "report.json").read_text())
    assert data["images"]["phong-raster-mask"] == "phong-raster-mask.png"
    for name, path in files.items():
        if path.endswith(".png"):
            with Image.open(path) as im:
                assert im.format == "PNG" and im.width > 40 and im.height > 30


def test_mask_image_colours(report):
    m = report["phong", "raster"]
    image = mask_image(m)
    assert tuple(image[0, 0]) == MASK_COLORS["background"]
    assert tuple(image[5, 10]) == MASK_COLORS["coverage mismatch"]
    assert tuple(image[15, 20]) == MASK_COLORS["compared"]


def test_write_atomic_leaves_the_old_file_on_failure(tmp_path):
    target = tmp_path / "x.bin"
    write_atomic(target, b"old")
    with pytest.raises(TypeError):
        write_atomic(target, "not bytes")  # type: ignore[arg-type]
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["x.bin"]
