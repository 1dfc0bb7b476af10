"""The report of a cross-check (shadekit.report): pass/fail, JSON, the table, and the saved folder as one unit."""

from __future__ import annotations

import hashlib
import json
import re
import signal
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shadekit._files import output_folder, replace_folder, write_atomic
from shadekit.errors import ValidationError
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
        measure(
            "phong",
            "raster",
            "20 bad pixels",
            vtk,
            off,
            ids(cells),
            ids(sk_cells),
            bars=(("within_1", ">=", 0.999), ("coverage_agreement", ">=", 0.995)),
        ),
    )
    return CrossCheckReport(ms, {"window_size": [w, h]}, {"renderer": "hand-made"}, {"total": 0.0})


def test_report_passes_only_when_every_bar_passes(report):
    assert report["phong", "gbuffer"].passed
    assert not report["phong", "raster"].passed
    assert not report.passed
    assert report.failures() == [
        "phong raster: within_1 >= 0.999 (got 0.95614 over 456 px)",
        "phong raster: coverage_agreement >= 0.995 (got 0.98 over 1200 px)",
    ]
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


def test_save_writes_json_pngs_and_page(report, tmp_path):
    files = report.save(tmp_path / "out")
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == sorted(
        ["report.json", "index.html"]
        + [f"phong-{c}-{k}.png" for c in ("gbuffer", "raster") for k in ("heatmap", "mask", "side-by-side")]
    )
    data = json.loads((tmp_path / "out" / "report.json").read_text())
    assert data["images"]["phong-raster-mask"] == "phong-raster-mask.png"
    for path in files.values():
        if path.endswith(".png"):
            with Image.open(path) as im:
                assert im.format == "PNG" and im.width > 40 and im.height > 30


def test_report_json_lists_every_file_with_its_sha256(report, tmp_path):
    report.save(tmp_path / "out")
    assert_consistent(tmp_path / "out")


def assert_consistent(folder):
    """The folder holds report.json and exactly the files it lists, each with its SHA-256."""
    data = json.loads((folder / "report.json").read_text())
    on_disk = {p.name for p in folder.iterdir()} - {"report.json"}
    assert set(data["files"]) == on_disk
    for name, digest in data["files"].items():
        assert hashlib.sha256((folder / name).read_bytes()).hexdigest() == digest, name
    assert set(data["images"].values()) <= on_disk
    return data


def small_report(shading="phong"):
    """A report of one hand-made measurement, no VTK (also built in the child processes below)."""
    cells = np.zeros((30, 40), int)
    vtk = np.random.default_rng(1).integers(0, 255, (30, 40, 3)).astype(np.uint8)
    m = measure(shading, "raster", "noise", vtk, vtk / 255.0, (cells, cells), (cells, cells))
    return CrossCheckReport((m,), {"window_size": [40, 30]}, {}, {})


def test_a_second_save_leaves_only_its_own_files(report, tmp_path):
    out = tmp_path / "out"
    report.save(out)
    out.chmod(0o700)
    small_report("flat").save(out)
    assert out.stat().st_mode & 0o777 == 0o700  # the folder's permissions are kept
    assert sorted(p.name for p in out.iterdir()) == [
        "flat-raster-heatmap.png",
        "flat-raster-mask.png",
        "flat-raster-side-by-side.png",
        "index.html",
        "report.json",
    ]
    assert assert_consistent(out)["shadings"].keys() == {"flat"}
    assert [p.name for p in tmp_path.iterdir()] == ["out"]  # no staging folder left beside it


def test_saves_at_once_into_one_folder_leave_one_complete_report(tmp_path):
    out = tmp_path / "out"
    reports = [small_report("flat"), small_report("gouraud")]
    errors = []

    def save(r):
        try:
            for _ in range(4):
                r.save(out)
        except Exception as err:
            errors.append(err)

    threads = [threading.Thread(target=save, args=(r,)) for r in reports]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert len(assert_consistent(out)["shadings"]) == 1
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


def test_a_folder_being_replaced_passes_the_checks_of_another_save(tmp_path):
    """A check that meets the instant between replace_folder's two renames must not call the folder read-only or gone."""
    out = tmp_path / "out"
    replace_folder(out, lambda tmp: (tmp / "a.txt").write_bytes(b"0"), lambda name: True)
    done = threading.Event()

    def replace_again():
        for i in range(300):
            replace_folder(out, lambda tmp, i=i: (tmp / "a.txt").write_bytes(b"%d" % i), lambda name: True)
        done.set()

    replacer = threading.Thread(target=replace_again)
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)  # switch threads often, so that checks meet the renames
    replacer.start()
    checks = 0
    try:
        while not done.is_set():
            assert output_folder(out, "the report folder", lambda name: name == "a.txt") == out.resolve()
            checks += 1
    finally:
        replacer.join()
        sys.setswitchinterval(interval)
    assert checks > 50
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


CHILD = """
import resource, signal, sys
sys.path.insert(0, {tests!r})
from test_report import small_report
signal.signal(signal.SIGXFSZ, signal.{handler})
report = small_report("flat")
resource.setrlimit(resource.RLIMIT_FSIZE, ({limit}, {limit}))
report.save({out!r})
"""


@pytest.mark.parametrize("handler", ["SIG_IGN", "SIG_DFL"], ids=["write-fails", "process-killed"])
def test_an_interrupted_save_leaves_the_earlier_folder(tmp_path, handler):
    """A file larger than RLIMIT_FSIZE fails to write (EFBIG) or kills the process (SIGXFSZ) in the middle of a save."""
    from shadekit.report_images import measurement_pngs

    out = tmp_path / "out"
    small_report("phong").save(out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    sizes = sorted(len(b) for b in measurement_pngs(small_report("flat").measurements[0]).values())
    code = CHILD.format(tests=str(Path(__file__).parent), handler=handler, limit=sizes[-1] - 1, out=str(out))
    run = subprocess.run([sys.executable, "-B", "-c", code], capture_output=True, text=True, timeout=120)
    if handler == "SIG_IGN":
        assert run.returncode == 1 and f"OSError: cannot write {str(out)!r}: File too large" in run.stderr, run.stderr
        assert [p.name for p in tmp_path.iterdir()] == ["out"]  # the new folder is removed
    else:
        assert run.returncode == -signal.SIGXFSZ, run.stderr
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert_consistent(out)
    small_report("gouraud").save(out)  # the next save removes what the killed one left
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


def test_a_read_only_or_foreign_folder_is_refused_before_writing(report, tmp_path):
    from shadekit.report import prepare_output

    out = tmp_path / "out"
    report.save(out)
    out.chmod(0o555)
    try:
        with pytest.raises(ValidationError, match=re.escape(repr(str(out))) + " is read-only"):
            small_report("flat").save(out)
    finally:
        out.chmod(0o755)
    assert_consistent(out)
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine")
    with pytest.raises(ValidationError, match=r"holds files shadekit did not write \(notes.txt\)"):
        prepare_output(mine)
    with pytest.raises(ValidationError, match="is not a folder"):
        prepare_output(mine / "notes.txt")
    assert (mine / "notes.txt").read_text() == "mine"
    assert prepare_output(tmp_path / "new" / "deeper") == (tmp_path / "new" / "deeper").resolve()
    assert not (tmp_path / "new" / "deeper").exists()  # only its parents are made before the work


def test_write_atomic_leaves_the_old_file_on_failure(tmp_path):
    target = tmp_path / "x.bin"
    write_atomic(target, b"old")
    with pytest.raises(TypeError):
        write_atomic(target, "not bytes")  # type: ignore[arg-type]
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["x.bin"]


SCENE = """
window_size = [64, 48]
[[mesh]]
file = "{bunny}"
[[lights]]
type = "directional"
direction = [1, -1, -1]
"""


@pytest.fixture
def scene_file(tmp_path):
    import shadekit as sk

    path = tmp_path / "scene.toml"
    path.write_text(SCENE.format(bunny=(sk.DATA_DIR / "bunny.ply").as_posix()))
    return path


def test_compare_refuses_a_read_only_out_before_any_render(scene_file, tmp_path, capsys, monkeypatch):
    import importlib

    from shadekit.cli import main

    def no_render(*args, **kwargs):
        raise AssertionError("compare rendered before checking --out")

    monkeypatch.setattr(importlib.import_module("shadekit.crosscheck"), "crosscheck", no_render)
    out = tmp_path / "read-only"
    out.mkdir()
    out.chmod(0o555)
    try:
        assert main(["compare", str(scene_file), "--out", str(out)]) == 2
    finally:
        out.chmod(0o755)
    err = capsys.readouterr().err
    assert err == f"shadekit: error: --out {str(out)!r} is read-only (mode dr-xr-xr-x): give a writable folder\n"
    (out / "notes.txt").write_text("mine")
    assert main(["compare", str(scene_file), "--out", str(out)]) == 2
    assert "holds files shadekit did not write (notes.txt)" in capsys.readouterr().err


def test_compare_replaces_the_earlier_runs_files(scene_file, tmp_path, capsys):
    from shadekit.cli import main

    out = tmp_path / "out"
    assert main(["compare", str(scene_file), "--shading", "flat", "--out", str(out)]) == 0
    assert main(["compare", str(scene_file), "--shading", "phong", "--out", str(out)]) == 0
    assert f"report: {out / 'index.html'}" in capsys.readouterr().out
    names = {p.name for p in out.iterdir()}
    assert not any(name.startswith("flat-") for name in names)
    assert {"index.html", "report.json", "phong-raster-side-by-side.png"} <= names
    assert_consistent(out)
