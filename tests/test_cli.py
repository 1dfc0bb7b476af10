"""The ``shadekit`` command line, run for real: ``main([...])`` in-process and the installed script."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import shadekit as sk
from shadekit.cli import main

SMALL = """
window_size = [96, 72]
[[mesh]]
file = "{bunny}"
[mesh.material]
color = "tan"
ambient = 0.2
specular = 0.5
specular_power = 20
[[lights]]
type = "ambient"
intensity = 0.5
[[lights]]
type = "directional"
direction = [1, -1, -1]
[camera]
direction = [0.6, -0.25, -1.0]
view_up = [0, 1, 0]
"""


@pytest.fixture
def small_scene(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL.format(bunny=(sk.DATA_DIR / "bunny.ply").as_posix()))
    return path


def test_compare_prints_a_table_writes_images_and_passes(small_scene, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["compare", str(small_scene), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "PASS: all" in text
    for shading in ("flat", "gouraud", "phong"):
        for check in ("gbuffer", "raster", "textbook"):
            assert any(line.split()[:2] == [shading, check] for line in text.splitlines()), (shading, check)
            assert (out / f"{shading}-{check}-heatmap.png").is_file()
    assert json.loads((out / "report.json").read_text())["passed"] is True


def test_compare_json_is_the_report(small_scene, tmp_path, capsys):
    assert main(["compare", str(small_scene), "--shading", "phong", "--json", "--out", str(tmp_path / "o")]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["passed"] is True and list(data["shadings"]) == ["phong"]
    gbuffer = data["shadings"]["phong"]["gbuffer"]
    assert gbuffer["max_abs"] <= 1 and gbuffer["pixels"] > 500
    assert data["scene"]["window_size"] == [96, 72]


def test_a_failed_bar_exits_1(tmp_path, capsys):
    # VTK clamps nothing here, but an empty view compares no pixel, and a bar over no pixel fails
    path = tmp_path / "away.toml"
    path.write_text(SMALL.format(bunny=(sk.DATA_DIR / "bunny.ply").as_posix()).split("[camera]")[0]
                    + "[camera]\nposition = [5, 5, 5]\nfocal_point = [10, 10, 10]\n")
    assert main(["compare", str(path), "--shading", "flat", "--out", str(tmp_path / "o")]) == 1
    text = capsys.readouterr().out
    assert "FAIL" in text and "no pixel compared" in text


@pytest.mark.parametrize(
    "content, message",
    [
        ("[[mesh]]\nfile = 'missing.ply'\n", "missing.ply"),
        ("[[mesh]\n", "not valid TOML"),
        ("[[mesh]]\nfile = '{bunny}'\n[[lights]]\ntype = 'laser'\n", "'laser'"),
    ],
)
def test_bad_scene_files_exit_2_with_one_line(tmp_path, capsys, content, message):
    path = tmp_path / "bad.toml"
    path.write_text(content.replace("{bunny}", (sk.DATA_DIR / "bunny.ply").as_posix()))
    assert main(["compare", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("shadekit: error: ") and message in err and "\n" not in err
    assert not (tmp_path / "o").exists()


def test_an_out_folder_that_cannot_be_made_exits_2(small_scene, tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    assert main(["compare", str(small_scene), "--out", str(blocker / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("shadekit: error: --out") and err.count("\n") == 1


def test_bad_arguments_exit_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["compare", "--shading", "toon"])
    assert info.value.code == 2
    assert "invalid choice: 'toon'" in capsys.readouterr().err
    assert main([]) == 2


@pytest.mark.slow
def test_installed_script_runs_the_default_scene(tmp_path):
    """The README's main command, as a user runs it: the console script with no arguments."""
    script = shutil.which("shadekit", path=str(Path(sys.executable).parent))
    command = [script] if script else [sys.executable, "-m", "shadekit.cli"]
    run = subprocess.run(command + ["compare"], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "PASS: all" in run.stdout
    assert (tmp_path / "shadekit-out" / "report.json").is_file()
    assert (tmp_path / "shadekit-out" / "phong-raster-side-by-side.png").is_file()


def test_render_writes_the_rasterizer_image(small_scene, tmp_path, capsys):
    from PIL import Image

    out = tmp_path / "bunny.png"
    assert main(["render", str(small_scene), "--shading", "flat", "--model", "vtk", "--out", str(out)]) == 0
    assert "96x72, flat shading" in capsys.readouterr().out
    written = np.asarray(Image.open(out).convert("RGB"))
    image = np.asarray(sk.render(sk.read_scene(small_scene), shading="flat", model="vtk"))
    expected = sk.rgb_to_uint8(image.reshape(-1, 3)).reshape(image.shape)
    assert np.array_equal(written, expected)


def test_render_refuses_a_bad_supersample(small_scene, tmp_path, capsys):
    assert main(["render", str(small_scene), "--supersample", "0", "--out", str(tmp_path / "x.png")]) == 2
    assert "supersample" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()


@pytest.mark.slow
def test_gallery_writes_every_figure_without_vtk(tmp_path, capsys):
    assert main(["gallery", "--out", str(tmp_path), "--no-vtk"]) == 0
    written = sorted(p.name for p in tmp_path.glob("*.png"))
    assert len(written) == 9 and "gouraud_highlight.png" in written
    assert all(line.split(": ")[1].endswith(".png") for line in capsys.readouterr().out.splitlines())
