"""Measurements (shadekit.measurement): pixel categories, thresholds, and the deprecated name Bar."""

from __future__ import annotations

import numpy as np
import pytest

import shadekit as sk
from shadekit.measurement import Threshold, measure


def gray(value, shape=(4, 5)):
    return np.full((*shape, 3), value, dtype=np.uint8)


def ids(cells):
    cells = np.asarray(cells)
    return np.where(cells >= 0, 0, -1), cells


def test_measure_puts_every_pixel_in_one_category():
    vtk_cells = np.array([[0, 1, 2, -1, -1]])
    sk_cells = np.array([[0, 1, 5, 3, -1]])  # id mismatch at 2, coverage mismatch at 3
    vtk = gray(50, (1, 5))
    ours = np.full((1, 5, 3), 50 / 255)
    ours[0, 1] = 52.5 / 255
    m = measure(
        "flat",
        "raster",
        "hand-made",
        vtk,
        ours,
        ids(vtk_cells),
        ids(sk_cells),
        bars=(("within_1", ">=", 0.999), ("coverage_agreement", ">=", 0.995)),
    )
    assert m.pixel_counts == {
        "total": 5,
        "compared": 2,
        "silhouette": 0,
        "coverage_mismatch": 1,
        "id_mismatch": 1,
        "discontinuity": 0,
        "left_out": 0,
        "background": 1,
    }
    assert m.metrics.pixels == 2 and m.metrics.max_abs == pytest.approx(2.5)
    assert m.coverage_agreement == pytest.approx(0.8)
    assert m.id_agreement == pytest.approx(2 / 3)
    assert [b.passed for b in m.bars] == [False, False]
    assert not m.passed


def test_measure_on_vtk_pixels_compares_every_covered_pixel():
    cells = np.array([[0, 1], [-1, 2]])
    vtk = gray(200, (2, 2))
    m = measure(
        "phong",
        "gbuffer",
        "hand-made",
        vtk,
        np.full((2, 2, 3), 200.5 / 255),
        ids(cells),
        bars=(("max_abs", "<=", 1.0),),
    )
    assert m.metrics.pixels == 3 and m.passed
    assert m.coverage_agreement is None and m.id_agreement is None


def test_a_bar_over_no_pixel_fails():
    empty = np.full((2, 2), -1)
    m = measure(
        "flat",
        "gbuffer",
        "nothing on screen",
        gray(0, (2, 2)),
        gray(0, (2, 2)),
        (empty, empty),
        bars=(("max_abs", "<=", 1.0),),
    )
    assert m.metrics.pixels == 0 and not m.passed
    assert not Threshold("max_abs", "<=", 1.0, 0.0, 0).passed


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


def test_bar_is_a_deprecated_name_of_threshold():
    import shadekit.measurement as measurement

    with pytest.warns(DeprecationWarning, match="Threshold"):
        assert sk.Bar is sk.Threshold
    with pytest.warns(DeprecationWarning, match="Threshold"):
        assert measurement.Bar is Threshold
    with pytest.raises(AttributeError):
        measurement.Nothing  # noqa: B018
