"""Offscreen render tests: assert that VTK lights a scene as shadekit predicts.

Use :func:`assert_lighting_matches_vtk` in any test, or the ``shadekit_crosscheck`` fixture of
shadekit's pytest plugin (installed with shadekit), which saves the report and its images
when a bar fails.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .errors import ValidationError


def assert_lighting_matches_vtk(
    scene_or_plotter: Any,
    shadings: Sequence[str] | str = ("flat", "gouraud", "phong"),
    save_to: str | Path | None = None,
) -> Any:
    """Cross-check a scene or plotter against VTK and fail with a readable message if a bar fails.

    Parameters
    ----------
    scene_or_plotter : Scene or pyvista.Plotter
        What to check (a plotter is read with :meth:`shadekit.Scene.from_plotter`).
    shadings : str or sequence of str
        Any of ``"flat"``, ``"gouraud"``, ``"phong"``.
    save_to : path, optional
        Folder where the report and its difference images are written when a bar fails.

    Returns
    -------
    CrossCheckReport
        The report, when every bar passed.

    Raises
    ------
    AssertionError
        When a bar fails; the message lists each failed bar and the metrics table.

    Examples
    --------
    >>> import shadekit as sk
    >>> from shadekit.testing import assert_lighting_matches_vtk
    >>> report = assert_lighting_matches_vtk(sk.default_scene(window_size=(80, 60)), shadings="phong")
    >>> report.passed
    True
    """
    from .crosscheck import crosscheck

    return assert_report_passed(crosscheck(scene_or_plotter, shadings=shadings), save_to)


def assert_report_passed(report: Any, save_to: str | Path | None = None) -> Any:
    """Return ``report`` if every bar passed; else save it to ``save_to`` and raise AssertionError.

    The message lists each failed bar, the metrics table and where the images went.

    Examples
    --------
    >>> import shadekit as sk
    >>> from shadekit.testing import assert_report_passed
    >>> report = sk.crosscheck(sk.default_scene(window_size=(80, 60)), shadings="flat")
    >>> assert_report_passed(report) is report
    True
    """
    if report.passed:
        return report
    lines = [_failure_message(report, "shadekit's prediction of VTK's lighting failed")]
    if save_to is not None:
        try:
            report.save(save_to)
        except (OSError, ValidationError) as err:
            lines.append(f"(could not save the report to {str(save_to)!r}: {err})")
        else:
            lines.append(f"report and difference images saved in {save_to}")
    raise AssertionError("\n".join(lines))


def _failure_message(report: Any, what: str) -> str:
    """The text of a failed check: ``what``, each failed threshold, the notes and the metrics table.

    Shared by :func:`assert_report_passed` and the pytest plugin's fixtures.

    Examples
    --------
    >>> import shadekit as sk
    >>> report = sk.crosscheck(sk.default_scene(window_size=(80, 60)), shadings="flat")
    >>> print(_failure_message(report, "the check failed").splitlines()[0])
    the check failed:
    """
    lines = [f"{what}:"]
    lines += [f"  - {failure}" for failure in report.failures()]
    lines += [f"  note ({item}): {why}" for item, why in report.not_checked]  # e.g. float32 far from the origin
    lines += ["", report.table()]
    return "\n".join(lines)
