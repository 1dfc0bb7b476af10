"""The pytest plugin and shadekit.testing, run for real: a child pytest session, real VTK renders."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import shadekit as sk
from shadekit.measurement import measure
from shadekit.report import CrossCheckReport
from shadekit.testing import assert_report_passed

SIZE = (96, 72)


@pytest.fixture(scope="module")
def failing_report() -> CrossCheckReport:
    """VTK's render of a scene lit from the left against shadekit's of it lit from the right: a real failure."""
    import pyvista as pv

    mesh = pv.Sphere(theta_resolution=24, phi_resolution=24)
    left = sk.Scene(mesh, sk.Material(), sk.DirectionalLight((1, 0, 0)), window_size=SIZE)
    right = left.replace(lights=sk.DirectionalLight((-1, 0, 0)))
    gb = sk.rasterize(left)
    ids = (gb.actor, gb.cell)
    vtk_image = sk.render_vtk(left, shading="phong")
    image = sk.render(right, shading="phong", model="vtk")
    m = measure(
        "phong",
        "raster",
        "left-lit VTK vs right-lit shadekit",
        vtk_image,
        image,
        ids,
        ids,
        bars=(("max_abs", "<=", 1.0),),
    )
    return CrossCheckReport(measurements=(m,), scene={}, gl={}, seconds={})


def test_a_failing_report_raises_with_the_failed_bars_and_saves_its_images(failing_report, tmp_path):
    assert not failing_report.passed
    with pytest.raises(AssertionError) as err:
        assert_report_passed(failing_report, save_to=tmp_path / "out")
    text = str(err.value)
    assert "phong raster: max_abs <= 1" in text and "FAIL" in text
    saved = json.loads((tmp_path / "out" / "report.json").read_text())
    assert saved["passed"] is False
    assert (tmp_path / "out" / "phong-raster-heatmap.png").stat().st_size > 0


def test_a_passing_report_is_returned():
    report = sk.crosscheck(sk.default_scene(window_size=SIZE), shadings="phong")
    assert assert_report_passed(report) is report


@pytest.mark.slow
def test_the_fixture_in_a_child_pytest_session(tmp_path):
    """The plugin is found through its entry point; a passing check passes, a failing one fails with a report."""
    (tmp_path / "test_user.py").write_text(
        "import pyvista as pv\n"
        "import shadekit as sk\n"
        "def test_lit_as_vtk(shadekit_crosscheck):\n"
        "    scene = sk.Scene(pv.Sphere(), sk.Material(specular=0.5, specular_power=10),\n"
        "                     [sk.AmbientLight(), sk.SpotLight((2, 2, 3), (0, 0, 0), 30, 2)], window_size=(96, 72))\n"
        "    report = shadekit_crosscheck(scene, shadings=('flat', 'phong'))\n"
        "    assert report['phong', 'gbuffer'].metrics.max_abs <= 1\n"
        "def test_plotter_lit_as_vtk(shadekit_crosscheck):\n"
        "    pl = pv.Plotter(off_screen=True, window_size=(96, 72))\n"
        "    pl.add_mesh(pv.Sphere(), specular=0.5, smooth_shading=True)\n"
        "    shadekit_crosscheck(pl, shadings='phong')\n"
    )
    out = tmp_path / "reports"
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tmp_path), f"--shadekit-out={out}"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=600,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "2 passed" in run.stdout
    # every check saved under its test's node id, and one page of them all linking each report's page
    folders = sorted(p.parent.relative_to(out).as_posix() for p in out.glob("*/check-*/report.json"))
    assert folders == ["test_user.py_test_lit_as_vtk/check-0", "test_user.py_test_plotter_lit_as_vtk/check-0"]
    page = (out / "index.html").read_text()
    assert all(f'href="{f}/index.html"' in page and (out / f / "index.html").is_file() for f in folders)
    assert "2 of 2 passed" in page and "http" not in page


def test_the_plugin_imports_nothing_of_shadekit_in_a_session_that_does_not_use_it(tmp_path):
    (tmp_path / "test_other.py").write_text("def test_other():\n    pass\n")
    code = (
        "import sys, pytest\n"
        "rc = pytest.main(['--co', '-q', '-p', 'no:cacheprovider'])\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('shadekit', 'numba', 'vtkmodules')))\n"
        "print('plugin' if 'pytest_shadekit' in sys.modules else 'no plugin')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    lines = out.stdout.strip().splitlines()
    assert lines[-1] == "plugin", out.stdout + out.stderr  # the entry point did load the plugin...
    assert lines[-2] == "[]", out.stdout  # ...and it imported neither shadekit nor numba nor VTK
