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
        help="save the reports and difference images of failing shadekit cross-checks under DIR",
    )


@pytest.fixture
def shadekit_crosscheck(request: Any, tmp_path: Path) -> Callable[..., Any]:
    """A function that asserts a scene or plotter is lit by VTK as shadekit predicts."""
    from shadekit.testing import assert_lighting_matches_vtk

    root = request.config.getoption("--shadekit-out")
    test_name = re.sub(r"[^A-Za-z0-9_.-]+", "_", request.node.name)
    calls = iter(range(1_000_000))

    def check(scene_or_plotter: Any, shadings: Any = ("flat", "gouraud", "phong")) -> Any:
        folder = (Path(root) / test_name if root else tmp_path / "shadekit") / f"check-{next(calls)}"
        return assert_lighting_matches_vtk(scene_or_plotter, shadings=shadings, save_to=folder)

    return check
