"""The ``shadekit`` command line, run for real: ``main([...])`` in-process and the installed script."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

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
    path.write_text(
        SMALL.format(bunny=(sk.DATA_DIR / "bunny.ply").as_posix()).split("[camera]")[0]
        + "[camera]\nposition = [5, 5, 5]\nfocal_point = [10, 10, 10]\n"
    )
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
    run = subprocess.run([*command, "compare"], cwd=tmp_path, capture_output=True, text=True, timeout=600)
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
    lines = capsys.readouterr().out.splitlines()
    assert all(line.split(": ")[1].endswith(".png") for line in lines[:-1])
    assert lines[-1] == f"page: {tmp_path / 'index.html'}"
    page = (tmp_path / "index.html").read_text()
    assert all(f'src="{name}"' in page for name in written)  # the page shows every figure written


def _shadekit(args, env=None, timeout=600, **kwargs):
    """The command in a child process, as a shell script runs it."""
    import os

    full = dict(os.environ, **(env or {}))
    if "stderr" not in kwargs:
        kwargs["capture_output"] = True
    return subprocess.run([sys.executable, "-m", "shadekit.cli", *args], text=True, timeout=timeout, env=full, **kwargs)


def test_info_json_names_versions_opengl_threads_and_the_cache(capsys):
    from shadekit import _jit

    assert main(["info", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data["versions"]) >= {"shadekit", "vtk", "pyvista", "pymeshlab", "numpy", "numba"}
    assert data["versions"]["shadekit"] == sk.__version__
    assert "renderer" in data["opengl"] or "error" in data["opengl"]
    assert data["threads"]["kernels"] == sk.threads() >= 1
    cache = data["kernel_cache"]
    assert cache["folder"] == str(_jit.cache_dir()) and cache["kernels"] > 10
    assert cache["warm"] == (cache["cold"] == [])


def test_info_says_an_empty_cache_is_cold(tmp_path):
    run = _shadekit(["info"], env={"NUMBA_CACHE_DIR": str(tmp_path)})
    assert run.returncode == 0, run.stderr
    line = next(x for x in run.stdout.splitlines() if x.startswith("kernel cache:"))
    assert str(tmp_path) in line and "cold" in line and "shadekit warmup" in line


@pytest.mark.slow
def test_warmup_announces_compiling_and_leaves_the_cache_warm(tmp_path):
    env = {"NUMBA_CACHE_DIR": str(tmp_path)}
    run = _shadekit(["warmup"], env=env)
    assert run.returncode == 0, run.stderr
    assert run.stderr.strip() == "compiling shadekit's kernels (first run, about 10 s)"
    info = json.loads(_shadekit(["info", "--json"], env=env).stdout)
    assert info["kernel_cache"]["warm"] is True
    again = _shadekit(["render", "--window-size", "40", "30", "--out", str(tmp_path / "r.png")], env=env)
    assert again.returncode == 0 and again.stderr == ""  # warm: no message


@pytest.mark.parametrize("shading", ["flat", "gouraud"])
def test_bake_a_bare_mesh_with_the_default_rig(tmp_path, capsys, shading):
    from shadekit.rig import UINT8_NAME, bake, mesh_scene

    out = tmp_path / "bunny.vtp"
    assert main(["bake", str(sk.DATA_DIR / "bunny.ply"), "--out", str(out), "--shading", shading]) == 0
    text = capsys.readouterr().out
    assert text.startswith(f"{out}: ") and "the default rig" in text and "every shade_* array" in text
    written = pv.read(out)
    expected = bake(mesh_scene(sk.bunny()), shading)
    data, want = (
        (written.cell_data, expected.cell_data) if shading == "flat" else (written.point_data, expected.point_data)
    )
    assert np.array_equal(data[UINT8_NAME], want[UINT8_NAME])
    assert np.allclose(data["shade_specular"], want["shade_specular"])


def test_bake_a_scene_file_to_gltf_with_its_lights(small_scene, tmp_path, capsys):
    out = tmp_path / "small.gltf"
    assert main(["bake", str(small_scene), "--out", str(out)]) == 0
    assert "the scene's lights" in capsys.readouterr().out
    doc = json.loads(out.read_text())
    assert "COLOR_0" in doc["meshes"][0]["primitives"][0]["attributes"]


@pytest.mark.parametrize(
    "args, message",
    [
        (["{bunny}", "--out", "{tmp}/b.obj"], "bake writes .ply, .vtp, .gltf"),
        (["{bunny}", "--out", "{tmp}/no-folder/b.ply"], "is not an existing folder"),
        (["{tmp}/missing.ply", "--out", "{tmp}/b.ply"], "missing.ply"),
        (["{tmp}/missing.toml", "--out", "{tmp}/b.ply"], "missing.toml"),
        (["{bunny}", "--out", "{tmp}/b.ply", "--model", "toon"], "invalid choice: 'toon'"),
    ],
)
def test_bake_errors_exit_2_in_one_line_and_write_nothing(tmp_path, args, message):
    args = [a.format(bunny=sk.DATA_DIR / "bunny.ply", tmp=tmp_path) for a in args]
    run = _shadekit(["bake", *args])
    assert run.returncode == 2 and message in run.stderr, run.stderr
    assert "Traceback" not in run.stderr and list(tmp_path.iterdir()) == []
    if "invalid choice" not in message:
        assert run.stderr.startswith("shadekit: error: ") and run.stderr.count("\n") == 1


def test_an_os_error_is_one_line_without_errno_and_debug_shows_the_traceback(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    run = _shadekit(["gallery", "--no-vtk", "--out", str(blocker / "out")])
    assert run.returncode == 2
    assert run.stderr == f"shadekit: error: not a directory: {str(blocker / 'out')!r}\n"
    debug = _shadekit(["gallery", "--no-vtk", "--out", str(blocker / "out"), "--debug"])
    assert debug.returncode == 2 and "Traceback (most recent call last)" in debug.stderr
    assert debug.stderr.rstrip().endswith(f"shadekit: error: not a directory: {str(blocker / 'out')!r}")


@pytest.mark.parametrize(
    "args", [["compare", "--jobs", "0"], ["gallery", "--jobs", "65"], ["render", "--window-size", "0", "10"]]
)
def test_out_of_range_options_exit_2(tmp_path, capsys, args):
    assert main([*args, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("shadekit: error: ") and err.count("\n") == 1
    assert ("--jobs" in err and "1..64" in err) or "window_size" in err or "--window-size" in err


def test_help_gives_the_ranges(capsys):
    for command, texts in (
        ("render", ["1..8", "1..16384"]),
        ("compare", ["1..64", "1..16384"]),
        ("gallery", ["1..64"]),
        ("bake", [".ply, .vtp, .gltf"]),
    ):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        out = " ".join(capsys.readouterr().out.split())
        assert all(t in out for t in texts), (command, out)


def test_compare_several_scenes_prints_one_summary_and_a_folder_each(small_scene, tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["compare", str(small_scene), str(small_scene), "--shading", "flat", "--out", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    rows = [line.split() for line in lines if line.startswith("small")]
    assert [r[0] for r in rows] == ["small", "small-2"] and all(r[-1] == "PASS" and r[2] == "5/5" for r in rows)
    assert lines[-1] == "PASS: all 2 scenes passed every bar"
    for name in ("small", "small-2"):
        assert json.loads((out / name / "report.json").read_text())["passed"] is True
    page = (out / "index.html").read_text()  # one page for all: each scene linked to its own report page
    assert all(
        f'href="{name}/index.html"' in page and (out / name / "index.html").is_file() for name in ("small", "small-2")
    )
    assert "2 of 2 passed" in page and "http" not in page


@pytest.mark.slow
def test_compare_jobs_2_gives_the_numbers_of_jobs_1(small_scene, tmp_path, capsys):
    runs = {}
    for jobs in ("1", "2"):
        assert (
            main(
                [
                    "compare",
                    str(small_scene),
                    sk.DEFAULT_SCENE.as_posix(),
                    "--shading",
                    "flat",
                    "phong",
                    "--window-size",
                    "80",
                    "60",
                    "--jobs",
                    jobs,
                    "--json",
                    "--out",
                    str(tmp_path / jobs),
                ]
            )
            == 0
        )
        runs[jobs] = json.loads(capsys.readouterr().out)
    strip = lambda run: [(s["name"], s["shadings"]) for s in run["scenes"]]  # noqa: E731
    assert strip(runs["1"]) == strip(runs["2"]) and runs["2"]["passed"] is True
    assert [s["name"] for s in runs["2"]["scenes"]] == ["small", "default_scene"]


@pytest.mark.slow
def test_gallery_in_two_workers_writes_every_figure(tmp_path, capsys):
    assert main(["gallery", "--out", str(tmp_path), "--no-vtk", "--jobs", "2", "--window-size", "64", "64"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(": ")[0] for line in lines][:3] == ["light_types", "reflection_terms", "specular_power_sweep"]
    assert len(list(tmp_path.glob("*.png"))) == 9 and (tmp_path / "index.html").is_file()


def test_a_progress_bar_only_on_a_terminal(tmp_path):
    """bake on a pseudo-terminal's stderr draws a bar (erased at the end); on a pipe, stderr stays empty."""
    import os
    import pty

    args = ["bake", str(sk.DATA_DIR / "bunny.ply"), "--out", str(tmp_path / "b.ply"), "--shading", "flat"]
    main_fd, child_fd = pty.openpty()
    try:
        # read the terminal while the command runs: a full pty buffer would block its progress bar
        proc = subprocess.Popen(
            [sys.executable, "-m", "shadekit.cli", *args], stderr=child_fd, stdout=subprocess.PIPE, text=True
        )
        os.close(child_fd)
        child_fd = -1
        seen = b""
        while True:
            try:
                chunk = os.read(main_fd, 65536)
            except OSError:
                break
            if not chunk:
                break
            seen += chunk
        stdout = proc.communicate(timeout=600)[0]
        run = subprocess.CompletedProcess(proc.args, proc.returncode, stdout)
    finally:
        os.close(main_fd)
        if child_fd >= 0:
            os.close(child_fd)
    assert run.returncode == 0 and "b.ply" in run.stdout
    assert b"baking" in seen and b"\x1b[" in seen  # the bar, drawn with terminal escapes
    piped = _shadekit(args)
    assert piped.returncode == 0 and piped.stderr == ""
