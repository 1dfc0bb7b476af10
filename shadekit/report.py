"""The report of a cross-check: every measurement, whether its thresholds passed, as a table, JSON and images.

:func:`shadekit.crosscheck` returns a :class:`CrossCheckReport`; :meth:`~CrossCheckReport.save`
writes ``report.json`` and the pictures of :mod:`shadekit.report_images`.
"""

from __future__ import annotations

import functools
import hashlib
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ._files import output_folder, replace_folder
from ._typing import PathLike
from .measurement import Measurement
from .report_images import MASK_COLORS, PICTURES, reports_pngs

#: The files of a report folder besides its pictures.
REPORT_JSON, INDEX_HTML = "report.json", "index.html"
_PICTURE = re.compile(r"^[a-z]+-[a-z_]+-(?:" + "|".join(re.escape(k) for k in PICTURES) + r")\.png$")
#: Why a check without a threshold is only informative.
_INFORMATIVE = {
    "textbook": "informative only, no threshold: how far VTK departs from the textbook Phong model is "
    "measured, not bounded",
    "lit_gouraud": 'informative only, no threshold: VTK lights its "Gouraud" per fragment, so true Gouraud '
    "is expected to differ",
}


def _owned(folder: Path) -> Any:
    """Whether a name in ``folder`` is a report's file: its JSON, its page, a picture, or a file its JSON lists."""
    listed: set[str] = set()
    try:
        data = json.loads((folder / REPORT_JSON).read_text())
        listed = set(data.get("files", {})) | set(data.get("images", {}).values())
    except (OSError, ValueError, AttributeError, TypeError):
        pass
    return lambda name: name in (REPORT_JSON, INDEX_HTML) or name in listed or bool(_PICTURE.match(name))


def prepare_output(folder: PathLike, what: str = "the report folder") -> Path:
    """Check, before any work, that :meth:`CrossCheckReport.save` can write ``folder``; returns it resolved.

    The folder may be missing (its parents are made now), or an earlier report's folder
    (whose files the next save replaces, all of them); it must not be write-protected,
    nor hold files that are not a report's. ``what`` names it in messages (``"--out"``).

    Raises
    ------
    ValidationError
        Naming the folder and why it cannot be used.

    Examples
    --------
    >>> import os, pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "notes.txt").write_text("mine")
    >>> prepare_output(folder)
    Traceback (most recent call last):
    ...
    shadekit.errors.ValidationError: the report folder '...' holds files shadekit did not write (notes.txt); ...
    """
    return output_folder(folder, what, _owned(Path(folder).expanduser().resolve()))


@functools.lru_cache(maxsize=1)
def _library_versions() -> tuple[tuple[str, str], ...]:
    import platform
    from importlib import metadata

    from . import __version__

    out = [("shadekit", __version__), ("python", platform.python_version())]
    for name in ("vtk", "pyvista", "numpy", "numba", "pymeshlab", "pillow", "matplotlib"):
        try:
            out.append((name, metadata.version(name)))
        except metadata.PackageNotFoundError:
            out.append((name, "not installed"))
    return tuple(out)


def versions(gl: dict | None = None) -> dict[str, str]:
    """Return the versions of shadekit, Python and the libraries a report depends on (VTK's from ``gl`` when given).

    Examples
    --------
    >>> sorted(versions())[:3]
    ['matplotlib', 'numba', 'numpy']
    """
    out = dict(_library_versions())
    if gl and gl.get("vtk_version"):
        out["vtk"] = gl["vtk_version"]
    return out


@dataclass(frozen=True, eq=False)
class CrossCheckReport:
    """The result of :func:`shadekit.crosscheck`: every measurement, its bars and the images.

    Attributes
    ----------
    measurements : tuple of Measurement
        In the order shading by shading, check by check.
    scene : dict
        A JSON-ready summary of the scene (meshes, lights, camera, window size).
    gl : dict
        The OpenGL that rendered VTK's side (:func:`shadekit.gl_info`).
    seconds : dict
        Wall time of the VTK renders, of shadekit's renders and of the whole cross-check.
    not_checked : tuple of (str, str)
        What this cross-check did not check, and why, as ``(what, why)``; :meth:`caveats`
        adds what follows from the measurements themselves.
    diagnosis : tuple of str
        For a failed window check: where the worst pixels lie and which term of the
        lighting (ambient, or which light's diffuse or specular) explains most of the difference.

    Examples
    --------
    >>> import shadekit as sk
    >>> report = sk.crosscheck(sk.default_scene(window_size=(80, 60)), shadings=("phong",))
    >>> report["phong", "gbuffer"].metrics.max_abs <= 1, report.passed
    (True, True)
    """

    measurements: tuple[Measurement, ...]
    scene: dict
    gl: dict
    seconds: dict
    not_checked: tuple[tuple[str, str], ...] = ()
    diagnosis: tuple[str, ...] = ()

    @property
    def passed(self) -> bool:
        """Whether every bar of every measurement passed (and there was at least one measurement)."""
        return bool(self.measurements) and all(m.passed for m in self.measurements)

    @property
    def shadings(self) -> tuple[str, ...]:
        """The shadings checked, in order."""
        return tuple(dict.fromkeys(m.shading for m in self.measurements))

    def __getitem__(self, key: tuple[str, str]) -> Measurement:
        for m in self.measurements:
            if (m.shading, m.check) == tuple(key):
                return m
        have = ", ".join(f"({m.shading!r}, {m.check!r})" for m in self.measurements)
        raise KeyError(f"no measurement {key!r}; the report has {have}")

    def failures(self) -> list[str]:
        """List the failed thresholds, one line each: ``"flat raster: within_1 >= 0.999 (got 0.9912 over 31520 px)"``.

        Examples
        --------
        >>> import numpy as np, shadekit as sk
        >>> cells = np.zeros((1, 2), int)
        >>> m = sk.measure("flat", "gbuffer", "", np.zeros((1, 2, 3), np.uint8), np.full((1, 2, 3), 0.1),
        ...                (cells, cells), bars=(("max_abs", "<=", 1.0),))
        >>> sk.CrossCheckReport((m,), {}, {}, {}).failures()
        ['flat gbuffer: max_abs <= 1 (got 25.5 over 2 px)']
        """
        out = [] if self.measurements else ["nothing was compared"]
        for m in self.measurements:
            for bar in m.bars:
                if not bar.passed:
                    got = "no pixel compared" if bar.pixels == 0 else f"got {bar.value:.6g} over {bar.pixels} px"
                    out.append(f"{m.shading} {m.check}: {bar} ({got})")
        return out

    def versions(self) -> dict[str, str]:
        """Return the versions of shadekit, Python and the libraries (VTK's as this report measured it).

        Examples
        --------
        >>> import shadekit as sk
        >>> "numpy" in sk.CrossCheckReport((), {}, {"vtk_version": "9.7.2"}, {}).versions()
        True
        """
        return versions(self.gl)

    def caveats(self) -> list[tuple[str, str]]:
        """List what was not checked and why, as ``(what, why)``: :attr:`not_checked`, then what the measurements imply.

        A check without a threshold is informative only; pixels where the two sides
        cover different meshes or cells, or at a discontinuity of the model, are counted
        and shown in the masks but not compared; shadings not asked for were not checked.

        Examples
        --------
        >>> import numpy as np, shadekit as sk
        >>> cells = np.zeros((1, 2), int)
        >>> m = sk.measure("phong", "textbook", "", np.zeros((1, 2, 3), np.uint8), np.zeros((1, 2, 3)), (cells, cells))
        >>> what, why = sk.CrossCheckReport((m,), {}, {}, {}).caveats()[0]
        >>> what, why[:30]
        ('phong textbook', 'informative only, no threshold')
        """
        from .shading import SHADINGS

        out = list(self.not_checked)
        grouped: dict[str, list[str]] = {}
        for m in self.measurements:
            if not m.bars:
                grouped.setdefault(_INFORMATIVE.get(m.check, "informative only, no threshold"), []).append(
                    f"{m.shading} {m.check}"
                )
        out += [(", ".join(whats), why) for why, whats in grouped.items()]
        left_out = []
        for m in self.measurements:
            counts = m.pixel_counts
            left = {
                "coverage mismatch": counts["coverage_mismatch"],
                "id mismatch": counts["id_mismatch"],
                "discontinuity": counts["discontinuity"],
            }
            if m.bars and any(left.values()):
                left_out.append(f"{m.shading} {m.check}: " + ", ".join(f"{n} {k}" for k, n in left.items() if n))
        if left_out:
            out.append(
                (
                    f"pixels counted, not compared ({'; '.join(left_out)})",
                    "shown in the masks: there the two sides cover different meshes or cells, or the pixel lies "
                    "within float32 rounding of a jump of the model (a spot cone's edge, a light's horizon, the "
                    "border of two texels of a colour texture), where VTK may land on either side",
                )
            )
        for shading in () if any(m.check == "window" for m in self.measurements) else SHADINGS:
            if shading not in self.shadings:
                out.append((f"{shading} shading", "not asked for in this run"))
        return out

    def to_dict(self) -> dict[str, Any]:
        """Return everything but the images, as plain JSON types.

        Examples
        --------
        >>> import numpy as np, shadekit as sk
        >>> cells = np.zeros((1, 2), int)
        >>> m = sk.measure("flat", "gbuffer", "", np.zeros((1, 2, 3), np.uint8), np.zeros((1, 2, 3)), (cells, cells))
        >>> sk.CrossCheckReport((m,), {}, {}, {}).to_dict()["shadings"]["flat"]["gbuffer"]["pixels"]
        2
        """
        from . import __version__

        shadings: dict[str, dict[str, Any]] = {}
        for m in self.measurements:
            shadings.setdefault(m.shading, {})[m.check] = m.to_dict()
        return {
            "passed": self.passed,
            "failures": self.failures(),
            "shadekit_version": __version__,
            "versions": self.versions(),
            "gl": dict(self.gl),
            "scene": self.scene,
            "shadings": shadings,
            "not_checked": [{"what": what, "why": why} for what, why in self.caveats()],
            "diagnosis": list(self.diagnosis),
            "seconds": dict(self.seconds),
        }

    def table(self) -> str:
        """Format the metrics as a plain-text table, one row per measurement.

        ``silh.px`` counts the compared pixels on the silhouette, ``disc.px`` the pixels
        at a discontinuity of the model (not compared).

        Examples
        --------
        >>> import numpy as np, shadekit as sk
        >>> cells = np.zeros((1, 2), int)
        >>> m = sk.measure("flat", "gbuffer", "", np.zeros((1, 2, 3), np.uint8), np.zeros((1, 2, 3)), (cells, cells))
        >>> print(sk.CrossCheckReport((m,), {}, {}, {}).table().splitlines()[2])
        flat     gbuffer     0.00     0.000    1.0000       2        0        0         -    -  (no bar)
        """
        head = (
            "shading",
            "check",
            "max_abs",
            "mean_abs",
            "within_1",
            "pixels",
            "silh.px",
            "disc.px",
            "coverage",
            "ids",
            "bars",
        )
        rows = [head]
        for m in self.measurements:
            d = m.metrics
            bars = ", ".join(f"{b} {'ok' if b.passed else 'FAIL'}" for b in m.bars) or "(no bar)"
            opt = lambda x: "-" if x is None else f"{x:.4f}"  # noqa: E731
            rows.append(
                (
                    m.shading,
                    m.check,
                    f"{d.max_abs:.2f}",
                    f"{d.mean_abs:.3f}",
                    f"{d.within_1:.4f}",
                    str(d.pixels),
                    str(m.silhouette.pixels),
                    str(m.discontinuity.pixels),
                    opt(m.coverage_agreement),
                    opt(m.id_agreement),
                    bars,
                )
            )
        widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
        right = {2, 3, 4, 5, 6, 7, 8, 9}
        lines = [
            "  ".join(c.rjust(w) if i in right else c.ljust(w) for i, (c, w) in enumerate(zip(r, widths))).rstrip()
            for r in rows
        ]
        lines.insert(1, "  ".join("-" * w for w in widths))
        return "\n".join(lines)

    def save(self, folder: PathLike) -> dict[str, str]:
        """Write the report's folder: the pictures of each measurement, ``index.html`` and ``report.json``.

        The pictures are a heat map, a mask and a side-by-side PNG per measurement.

        The folder is written as one unit: into a new folder beside it, which then takes
        its place, so that it holds this report's files and no earlier one's (an earlier
        report's folder is replaced as a whole; a folder holding other files, or a
        write-protected one, is refused first: :func:`prepare_output`). A failure
        leaves the earlier folder as it was. ``report.json`` lists every other file
        with its SHA-256 (``"files"``). Returns ``{name: path}`` of the files.

        Examples
        --------
        >>> import tempfile, shadekit as sk
        >>> report = sk.crosscheck(sk.default_scene(window_size=(80, 60)), shadings=("flat",))
        >>> files = report.save(tempfile.mkdtemp())
        >>> sorted(files)[:4]
        ['flat-gbuffer-heatmap', 'flat-gbuffer-mask', 'flat-gbuffer-side-by-side', 'flat-raster-heatmap']
        """
        from .report_html import report_page

        target = prepare_output(folder)
        names = {
            f"{m.shading}-{m.check}-{kind}": f"{m.shading}-{m.check}-{kind}.png"
            for m in self.measurements
            for kind in PICTURES
        }

        def write(tmp: Path) -> None:
            sha256: dict[str, str] = {}

            def put(name: str, data: bytes) -> None:
                (tmp / name).write_bytes(data)
                sha256[name] = hashlib.sha256(data).hexdigest()

            for m, pngs in zip(self.measurements, reports_pngs(self.measurements)):
                for kind, png in pngs.items():
                    put(names[f"{m.shading}-{m.check}-{kind}"], png)
            put(INDEX_HTML, report_page(self, names, json_file=REPORT_JSON).encode())
            data = self.to_dict()
            data["images"] = names
            data["mask_colors"] = {name: list(c) for name, c in MASK_COLORS.items()}
            data["files"] = sha256
            (tmp / REPORT_JSON).write_bytes((json.dumps(data, indent=2) + "\n").encode())

        replace_folder(target, write, _owned(target))
        files = {name: str(target / file) for name, file in names.items()}
        files.update(index=str(target / INDEX_HTML), report=str(target / REPORT_JSON))
        return files
