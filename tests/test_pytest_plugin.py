"""The pytest plugin and shadekit.testing, run for real: child pytest sessions (pytester), real VTK renders.

The wrong plotter of these tests is one whose window does not show what its settings say: a fragment
shader replacement dims its sphere by 10 % (as a driver or VTK bug would), so the window check's
prediction misses by up to 26 levels. The right one is the same sphere without it.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import shadekit as sk
from shadekit._jit import cache_root
from shadekit.measurement import measure
from shadekit.report import CrossCheckReport
from shadekit.testing import assert_report_passed

pytest_plugins = ["pytester"]

SIZE = (96, 72)
#: shadekit's caches, and the user's cache folder (matplotlib's), found before pytester gives its sessions a HOME.
CACHE_ROOT, CACHE_HOME = cache_root(), os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
#: The child sessions' conftest: offscreen PyVista and the two plotters of these tests (windows of 200 x 150).
CHILD_CONFTEST = """
import pyvista as pv

pv.OFF_SCREEN = True

def dim(actor):  # its fragments dimmed by 10 % behind the plotter's back: the window no longer shows its settings
    replacement = "//VTK::Light::Impl\\n  fragOutput0.rgb *= 0.9;\\n"
    actor.GetShaderProperty().AddFragmentShaderReplacement("//VTK::Light::Impl", True, replacement, False)

def sphere(dimmed):
    pl = pv.Plotter(off_screen=True, window_size=(200, 150))
    actor = pl.add_mesh(pv.Sphere(), color="tan", specular=0.5, smooth_shading=True)
    if dimmed:
        dim(actor)
    return pl

def right():
    return sphere(False)

def wrong():
    return sphere(True)
"""
WRONG_BAR = "phong window: interior_max_abs <= 1 (got 2"


@pytest.fixture
def child(pytester, monkeypatch):
    """A pytester folder with the conftest above, whose sessions find shadekit's compiled kernels.

    pytester gives its sessions a HOME of their own; shadekit's caches and matplotlib's are named
    explicitly instead, so that a child does not compile the kernels again (a minute). ``CI`` and
    ``BUILD_NUMBER`` are unset for the child: under them pytest prints each failure's whole message in
    the short summary too, which would double the texts these tests count.
    """
    for name in ("CI", "BUILD_NUMBER"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("SHADEKIT_CACHE_DIR", str(CACHE_ROOT))
    monkeypatch.setenv("XDG_CACHE_HOME", CACHE_HOME)
    monkeypatch.setenv(
        "PYTHONPATH", os.pathsep.join([str(Path(__file__).parents[1]), os.environ.get("PYTHONPATH", "")])
    )
    pytester.makeconftest(CHILD_CONFTEST)
    return pytester


def run(child, *args):
    """Run pytest in a child process on ``child``'s folder (``-rfEs``: the failures, errors and skip reasons)."""
    return child.runpytest_subprocess("-p", "no:cacheprovider", "-rfEs", *args, timeout=600)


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
def test_the_fixtures_pass_a_right_plotter_and_fail_a_wrong_one_with_its_measurements(child):
    child.makepyfile(
        test_user="""
        import pyvista as pv
        import shadekit as sk
        from conftest import dim, right, wrong

        made = []

        def test_right_scene(shadekit_crosscheck):
            scene = sk.Scene(pv.Sphere(), sk.Material(specular=0.5, specular_power=10),
                             [sk.AmbientLight(), sk.SpotLight((2, 2, 3), (0, 0, 0), 30, 2)], window_size=(96, 72))
            report = shadekit_crosscheck(scene, shadings=("flat", "phong"))
            assert report["phong", "gbuffer"].metrics.max_abs <= 1

        def test_right_plotter(shadekit_crosscheck):
            shadekit_crosscheck(right())

        def test_wrong_plotter(shadekit_crosscheck):
            shadekit_crosscheck(wrong())

        def test_the_plotter_fixture(shadekit_plotter, shadekit_crosscheck):
            made.append(shadekit_plotter)
            assert shadekit_plotter.off_screen and shadekit_plotter.ren_win.GetMultiSamples() == 8 == pv.global_theme.multi_samples
            assert list(shadekit_plotter.window_size) == list(pv.global_theme.window_size)
            shadekit_plotter.window_size = (200, 150)
            dim(shadekit_plotter.add_mesh(pv.Sphere(), smooth_shading=True))
            shadekit_crosscheck(shadekit_plotter)  # fails: the plotter is closed all the same

        def headlit():
            plotter = right()
            plotter.remove_all_lights()
            plotter.add_light(pv.Light(light_type="headlight"))
            return plotter

        def test_the_expected_lighting(shadekit_crosscheck):
            shadekit_crosscheck(headlit(), expected=[sk.AmbientLight(intensity=1.0), sk.Headlight()])

        def test_a_light_5_percent_dimmer_than_expected(shadekit_crosscheck):
            shadekit_crosscheck(headlit(), expected=[sk.AmbientLight(intensity=1.0), sk.Headlight(intensity=1.05)])

        def test_the_failed_tests_plotter_was_closed():
            assert made and made[0]._closed
        """
    )
    result = run(child)
    result.assert_outcomes(passed=4, failed=3)
    out = result.stdout.str()
    # a light 5 % dimmer than expected: which setting differs, and which term of the lighting explains it
    assert "shadekit's expected lighting failed:" in out and "intensity 1 in the plotter, 1.05 expected" in out, out
    assert "the diffuse and specular terms of light 1 (Headlight)" in out, out
    # the measurements, the note that explains them and where the report went; not the plugin's code
    assert out.count(WRONG_BAR) == 2 and out.count("max_abs  mean_abs  within_1") == 3, out
    assert "phong    window" in out and "pytest_shadekit.py" not in out and "def check" not in out, out
    for test in ("test_wrong_plotter", "test_the_plotter_fixture"):
        page = next(child.path.glob(f"runpytest-0/{test}0/shadekit-check-0/index.html"))
        assert f"report and difference images: {page}" in out, (page, out)
    assert not list(child.path.glob("runpytest-0/test_right_plotter0/shadekit-*"))  # passed: nothing saved


@pytest.mark.slow
def test_the_automatic_mode_checks_every_rendered_plotter_without_an_assertion(child):
    child.makepyfile(
        test_auto="""
        import pytest
        import pyvista as pv
        from conftest import dim, right, wrong

        closed = []

        def remember(plotter):  # the user's own theme callback: still called, and put back afterwards
            closed.append(plotter.render_window is not None)  # called with the window still open

        pv.global_theme.before_close_callback = remember

        @pytest.fixture
        def shown_at_teardown():
            plotter = wrong()
            yield plotter
            plotter.show()

        @pytest.mark.shadekit
        def test_right_shown():
            right().show()

        @pytest.mark.shadekit(shadings="flat")  # the marker's options go to the check
        def test_wrong_shown():
            wrong().show()

        def test_wrong_shown_with_the_fixture(shadekit_verify):
            wrong().show()

        @pytest.mark.shadekit
        def test_right_shown_with_its_own_callback():
            mine = []
            right().show(before_close_callback=lambda plotter: mine.append(plotter.render_window is not None))
            assert mine == [True]

        @pytest.mark.shadekit
        def test_wrong_screenshot_left_open():
            wrong().screenshot()

        @pytest.mark.shadekit
        def test_wrong_never_rendered_is_not_checked():
            wrong().close()

        @pytest.mark.shadekit
        def test_wrong_in_the_plotter_fixture(shadekit_plotter):
            shadekit_plotter.window_size = (200, 150)
            dim(shadekit_plotter.add_mesh(pv.Sphere(), smooth_shading=True))
            shadekit_plotter.render()  # does nothing before the first show() or screenshot()
            shadekit_plotter.screenshot()

        @pytest.mark.shadekit
        def test_wrong_shown_by_a_fixture_at_teardown(shown_at_teardown):
            pass

        def test_afterwards_the_theme_and_render_are_as_before():
            assert pv.global_theme.before_close_callback is remember
            assert not hasattr(pv.Plotter.render, "__wrapped__")
            assert closed == [True] * 4  # the four shown plotters
        """
    )
    result = run(child)
    result.assert_outcomes(passed=5, failed=4, errors=1)
    out = result.stdout.str()
    failed = ("test_wrong_shown", "test_wrong_shown_with_the_fixture", "test_wrong_screenshot_left_open")
    result.stdout.fnmatch_lines_random(
        [f"FAILED test_auto.py::{t} - *" for t in (*failed, "test_wrong_in_the_plotter_fixture")]
    )
    result.stdout.fnmatch_lines(["*ERROR at teardown of test_wrong_shown_by_a_fixture_at_teardown*"])
    assert out.count("shadekit's check of plotter 1 of this test (200 x 150 pixels) failed:") == 5, out
    assert out.count(WRONG_BAR) == 4 and "pytest_shadekit.py" not in out, out
    # the plotter's own shading by default; the marker's shadings="flat" once
    assert out.count("phong    window") == 4 and out.count("flat     window") == 1, out


@pytest.mark.slow
def test_the_output_folder_under_xdist_one_folder_per_test_replaced_per_session_and_one_page(child):
    """Same test names in two modules and parametrised ones: one folder each; a re-run leaves no stale file."""
    test = """
        import pytest
        from conftest import right, wrong

        @pytest.mark.parametrize("where", ["right", "wrong"])
        def test_plotter(shadekit_crosscheck, where):
            shadekit_crosscheck({"right": right, "wrong": wrong}[where]())
            if where == "right":
                shadekit_crosscheck(right(), source="scene", shadings="flat")

        @pytest.mark.shadekit
        def test_auto():
            right().show()
            wrong().show()
        """
    child.makepyfile(test_a=test)
    sub = child.mkpydir("sub")
    (sub / "test_a.py").write_text(child.path.joinpath("test_a.py").read_text())
    out = child.path / "out"
    result = run(child, "-n", "2", "-p", "xdist", f"--shadekit-out={out}")
    result.assert_outcomes(passed=2, failed=4)
    tests = [
        f"{module}::{name}"
        for module in ("sub/test_a.py", "test_a.py")
        for name in ("test_auto", "test_plotter[right]", "test_plotter[wrong]")
    ]
    folders = {f.name: sorted(c.name for c in f.iterdir()) for f in out.iterdir() if f.is_dir()}
    assert len(folders) == 6 and sorted(folders.values()) == [["check-0"]] * 2 + [["check-0", "check-1"]] * 4
    page = (out / "index.html").read_text()
    checks = [f"{t} (check-{n})" for t in tests for n in ((0, 1) if "wrong" not in t else (0,))]
    assert all(c in page for c in checks) and page.count("full report</a>") == 10, page
    assert "6 of 10 passed every threshold" in page and "http" not in page
    for folder, names in folders.items():  # every check's report, with its pictures, linked from the page
        for name in names:
            saved = json.loads((out / folder / name / "report.json").read_text())
            assert f'href="{folder}/{name}/index.html"' in page
            assert all((out / folder / name / png).is_file() for png in saved["images"].values())
            for shading, checks in saved["shadings"].items():
                pictures = [saved["images"][f"{shading}-{c}-side-by-side"] for c, m in checks.items() if m["bars"]]
                assert pictures and all(f'src="{folder}/{name}/{p}"' in page for p in pictures)
    # a second session with fewer tests and checks: the first session's folders and checks are gone
    (sub / "test_a.py").unlink()
    child.makepyfile(
        test_a="""
        from conftest import right

        def test_plotter(shadekit_crosscheck):
            shadekit_crosscheck(right())
        """
    )
    run(child, f"--shadekit-out={out}").assert_outcomes(passed=1)
    (left,) = [p.relative_to(out).as_posix() for p in out.glob("*/*")]
    assert re.fullmatch(r"test_a\.py_test_plotter-[0-9a-f]{8}/check-0", left), left
    page = (out / "index.html").read_text()
    assert "1 of 1 passed" in page and "test_a.py::test_plotter (check-0)" in page and "wrong" not in page


@pytest.mark.slow
def test_an_output_folder_holding_other_files_is_refused_and_left_alone(child):
    child.makepyfile(test_a="def test_nothing():\n    pass\n")
    out = child.path / "out"
    (out / "a-test").mkdir(parents=True)
    (out / "a-test" / "notes.txt").write_text("mine")
    result = run(child, f"--shadekit-out={out}")
    assert result.ret == pytest.ExitCode.USAGE_ERROR
    result.stderr.fnmatch_lines(["*--shadekit-out * holds files shadekit did not write (a-test/)*"])
    assert (out / "a-test" / "notes.txt").read_text() == "mine"


@pytest.mark.slow
def test_without_an_opengl_context_the_render_tests_skip_saying_why(child, monkeypatch):
    # an EGL that loads no vendor library: VTK falls back to OSMesa, which fails here too
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.setenv("__EGL_VENDOR_LIBRARY_FILENAMES", str(child.path / "no-such-vendor.json"))
    probe = "import shadekit as sk\ntry:\n    sk.gl_info()\nexcept sk.RenderError:\n    print('no context')\n"
    if "no context" not in subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True).stdout:
        pytest.skip("VTK opens an OpenGL context here even without an EGL vendor library (OSMesa or X)")
    child.makepyfile(
        test_gl="""
        import pytest
        from conftest import right

        def test_plotter(shadekit_plotter):
            shadekit_plotter.screenshot()  # would crash VTK: a render without a context

        def test_check(shadekit_crosscheck):
            shadekit_crosscheck(right())

        @pytest.mark.shadekit
        def test_auto():
            right().show()
        """
    )
    result = run(child)
    result.assert_outcomes(skipped=3)
    result.stdout.fnmatch_lines(["SKIPPED * shadekit: no OpenGL context can start here*VTK could not start*"])


def test_the_plugin_imports_nothing_of_shadekit_in_a_session_that_does_not_use_it(tmp_path):
    (tmp_path / "test_other.py").write_text("def test_other():\n    pass\n")
    code = (
        "import sys, pytest\n"
        "rc = pytest.main(['-q', '-p', 'no:cacheprovider'])\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('shadekit', 'numba', 'vtkmodules', 'pyvista')))\n"
        "print('plugin' if 'pytest_shadekit' in sys.modules else 'no plugin')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    lines = out.stdout.strip().splitlines()
    assert lines[-1] == "plugin", out.stdout + out.stderr  # the entry point did load the plugin...
    assert lines[-2] == "[]", out.stdout  # ...and running a test imported neither shadekit nor numba nor VTK
