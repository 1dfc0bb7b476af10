"""Offscreen render tests: assert that a plotter's picture is lit as it should be.

:func:`assert_lighting_matches` checks a plotter's own screenshot against shadekit's
prediction, from the plotter's settings or from what the test expects;
:func:`assert_lighting_matches_vtk` checks a scene (or the scene read from a plotter) against
VTK rendering it again. The fixtures of shadekit's pytest plugin (installed with shadekit)
wrap both and save the report and its images.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .errors import ValidationError


def assert_lighting_matches(
    plotter: Any,
    expected: Any = None,
    tolerance: float = 1.0,
    shadings: str = "auto",
    save_to: str | Path | None = None,
) -> Any:
    """Assert that a plotter's own screenshot shows the lighting it should, within ``tolerance`` levels.

    With ``expected=None`` the plotter's window is checked against shadekit's prediction
    from the plotter's own settings (a driver or VTK bug fails it). With ``expected``, the
    prediction uses the expected lights and/or materials instead of the plotter's, so a
    light moved, recoloured or dimmed, or another specular power, fails the test; the
    geometry, the normals VTK renders with, scalar colours, the camera and the window
    always come from the plotter. The check and its thresholds are those of a window
    check (:mod:`shadekit.window_check`): 99.9 % of the compared pixels and every pixel
    away from edges within ``tolerance``, at least half the covered pixels compared.

    An expected :class:`~shadekit.Scene` states its ambient light as shadekit does:
    ``AmbientLight((1, 1, 1), 1.0)`` is what VTK's ambient term amounts to (VTK adds
    ``ambient * ambient_color`` whatever its lights), as :meth:`Scene.from_plotter
    <shadekit.Scene.from_plotter>` puts it first; leave it out and the ambient term is lost.

    Parameters
    ----------
    plotter : pyvista.Plotter
        An open plotter, as the test set it up; it is left as it was.
    expected : Scene, light(s), material(s) or mapping, optional
        A Scene (its lights and its meshes' materials), lights, one material for every mesh
        or one per mesh, or ``{"lights": ..., "materials": ...}``
        (:func:`shadekit.expectation.expectation`).
    tolerance : float
        Levels (of 255) allowed; 1 (the default) is VTK's rounding, which the prediction
        meets on every pixel of a plotter it models (``docs/testing.md`` has the numbers).
    shadings : {"auto", "flat", "gouraud", "phong"}
        ``"auto"``: each actor in the shading the plotter gave it.
    save_to : path, optional
        Where to save the report and its images when the assertion fails.

    Returns
    -------
    CrossCheckReport
        The report, when the assertion holds.

    Raises
    ------
    AssertionError
        Which measurement failed and by how much, where the worst pixels are, and which
        term of the lighting (ambient, or which light's diffuse or specular term) explains
        most of the difference.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> from shadekit.testing import assert_lighting_matches
    >>> pl = pv.Plotter(off_screen=True, window_size=(120, 90))
    >>> _ = pl.add_mesh(pv.Sphere(), color="tan", specular=0.4, smooth_shading=True)
    >>> expected = [sk.AmbientLight("white", 1.0), sk.Headlight(intensity=0.9)]
    >>> assert_lighting_matches(pl, expected)
    Traceback (most recent call last):
    ...
    AssertionError: the plotter's screenshot does not show the expected lighting:
    ...
    >>> assert_lighting_matches(pl).passed
    True
    >>> pl.close()
    """
    from .window_check import window_crosscheck

    report = window_crosscheck(plotter, shadings, expected=expected, tolerance=tolerance)
    headline = (
        "the plotter's screenshot does not show the expected lighting:"
        if expected is not None
        else "the plotter's screenshot differs from shadekit's prediction of its own settings:"
    )
    return assert_report_passed(report, save_to, headline)


def assert_lighting_matches_vtk(
    scene_or_plotter: Any,
    shadings: Sequence[str] | str = ("flat", "gouraud", "phong"),
    save_to: str | Path | None = None,
) -> Any:
    """Cross-check a scene (or the scene read from a plotter) against VTK rendering it again; fail if a bar fails.

    This is the ``source="scene"`` check of :func:`shadekit.crosscheck`: the lighting
    formula and shadekit's rasterizer against VTK's own render of the same scene. To
    check the picture a plotter really made, use :func:`assert_lighting_matches`.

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

    return assert_report_passed(crosscheck(scene_or_plotter, shadings=shadings, source="scene"), save_to)


def assert_report_passed(
    report: Any, save_to: str | Path | None = None, headline: str = "shadekit's prediction of VTK's lighting failed:"
) -> Any:
    """Return ``report`` if every bar passed; else save it to ``save_to`` and raise AssertionError.

    The message, after ``headline``, lists each failed bar, the diagnosis (for a window
    check), the metrics table and where the images went.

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
    lines = [headline]
    lines += [f"  - {failure}" for failure in report.failures()]
    lines += [f"  {line}" for line in report.diagnosis]
    lines += [f"  note ({what}): {why}" for what, why in report.not_checked]  # e.g. float32 far from the origin
    lines += ["", report.table()]
    if save_to is not None:
        try:
            report.save(save_to)
        except (OSError, ValidationError) as err:
            lines.append(f"(could not save the report to {str(save_to)!r}: {err})")
        else:
            lines.append(f"report and difference images saved in {save_to}")
    raise AssertionError("\n".join(lines))
