"""shadekit's pytest plugin (registered through the ``pytest11`` entry point).

A module of its own beside the ``shadekit`` package, so that pytest sessions in every environment
where shadekit is installed load only this file: shadekit (and numba, VTK, pyvista) is imported
when a test first uses one of its fixtures, not before.

It adds

- the option ``--shadekit-out DIR``: where reports of failing cross-checks are saved (by
  default each failing test's own ``tmp_path``);
- the fixture ``shadekit_crosscheck``: a function ``check(scene_or_plotter, shadings=...)`` that
  runs :func:`shadekit.crosscheck`, returns the report when every bar passes and fails the test
  with the failed bars, the metrics table and the path of the saved difference images otherwise.

Example test::

    import pyvista as pv

    def test_my_pipeline_lights_as_vtk(shadekit_crosscheck):
        plotter = pv.Plotter(off_screen=True, window_size=(160, 120))
        plotter.add_mesh(pv.Sphere(), specular=0.5, smooth_shading=True)
        shadekit_crosscheck(plotter, shadings=("phong",))
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest


def pytest_addoption(parser: Any) -> None:
    group = parser.getgroup("shadekit")
    group.addoption(
        "--shadekit-out",
        default=None,
        metavar="DIR",
        help="save the report of every shadekit cross-check under DIR (a folder per test and check) and "
        "DIR/index.html, one page of them all",
    )


def _folder_of(nodeid: str) -> str:
    """A test's folder under ``--shadekit-out``: its node id (unique across modules and parameters), made safe."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", nodeid).strip("_")


@pytest.fixture
def shadekit_crosscheck(request: Any, tmp_path: Path) -> Callable[..., Any]:
    """A function that asserts a scene or plotter is lit by VTK as shadekit predicts.

    With ``--shadekit-out DIR`` every check's report is saved (passed or not) under
    ``DIR/<test node id>/check-<n>``; otherwise a failing check's report goes to the test's
    ``tmp_path``.
    """
    from shadekit.crosscheck import crosscheck
    from shadekit.testing import assert_report_passed

    root = request.config.getoption("--shadekit-out")
    calls = iter(range(1_000_000))

    def check(scene_or_plotter: Any, shadings: Any = ("flat", "gouraud", "phong")) -> Any:
        n = next(calls)
        folder = Path(root) / _folder_of(request.node.nodeid) / f"check-{n}" if root else tmp_path / f"shadekit-{n}"
        report = crosscheck(scene_or_plotter, shadings=shadings)
        if root and report.passed:
            report.save(folder)  # a failing report is saved by assert_report_passed, with its message
        return assert_report_passed(report, save_to=folder)

    return check


def pytest_sessionfinish(session: Any) -> None:
    """Write ``--shadekit-out``'s page of every saved report (in the main process only, under pytest-xdist)."""
    root = session.config.getoption("--shadekit-out", default=None)
    if not root or hasattr(session.config, "workerinput") or not Path(root).is_dir():
        return
    import json

    from shadekit._files import write_atomic
    from shadekit.report_html import summary_page

    reports = {
        saved.parent.relative_to(root).as_posix(): json.loads(saved.read_text())
        for saved in sorted(Path(root).glob("*/check-*/report.json"))
    }
    if reports:
        page = summary_page(reports, title="shadekit cross-checks of this test session")
        write_atomic(Path(root) / "index.html", page.encode())
