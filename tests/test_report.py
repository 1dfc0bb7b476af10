"""The report of a cross-check (shadekit.report): pass/fail, JSON, the table and the saved files."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from shadekit._files import write_atomic
from shadekit.measurement import measure
from shadekit.report import CrossCheckReport


def ids(cells):
    cells = np.asarray(cells)
    return np.where(cells >= 0, 0, -1), cells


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
    assert lines[0].split()[6:8] == ["silh.px", "disc.px"]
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


def test_write_atomic_leaves_the_old_file_on_failure(tmp_path):
    target = tmp_path / "x.bin"
    write_atomic(target, b"old")
    with pytest.raises(TypeError):
        write_atomic(target, "not bytes")  # type: ignore[arg-type]
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["x.bin"]
