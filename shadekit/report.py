"""The report of a cross-check: every measurement, whether its thresholds passed, as a table, JSON and images.

:func:`shadekit.crosscheck` returns a :class:`CrossCheckReport`; :meth:`~CrossCheckReport.save`
writes ``report.json`` and the pictures of :mod:`shadekit.report_images`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ._files import write_atomic
from ._typing import PathLike
from .errors import ValidationError
from .measurement import Measurement
from .report_images import MASK_COLORS, heatmap_png, mask_png, side_by_side_png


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

    @property
    def passed(self) -> bool:
        """Whether every bar of every measurement passed."""
        return all(m.passed for m in self.measurements)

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
        out = []
        for m in self.measurements:
            for bar in m.bars:
                if not bar.passed:
                    got = "no pixel compared" if bar.pixels == 0 else f"got {bar.value:.6g} over {bar.pixels} px"
                    out.append(f"{m.shading} {m.check}: {bar} ({got})")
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
            "gl": dict(self.gl),
            "scene": self.scene,
            "shadings": shadings,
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
        head = ("shading", "check", "max_abs", "mean_abs", "within_1", "pixels", "silh.px", "disc.px", "coverage", "ids",
                "bars")
        rows = [head]
        for m in self.measurements:
            d = m.metrics
            bars = ", ".join(f"{b} {'ok' if b.passed else 'FAIL'}" for b in m.bars) or "(no bar)"
            opt = lambda x: "-" if x is None else f"{x:.4f}"  # noqa: E731
            rows.append((m.shading, m.check, f"{d.max_abs:.2f}", f"{d.mean_abs:.3f}", f"{d.within_1:.4f}",
                         str(d.pixels), str(m.silhouette.pixels), str(m.discontinuity.pixels), opt(m.coverage_agreement),
                         opt(m.id_agreement), bars))
        widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
        right = {2, 3, 4, 5, 6, 7, 8, 9}
        lines = ["  ".join(c.rjust(w) if i in right else c.ljust(w) for i, (c, w) in enumerate(zip(r, widths))).rstrip()
                 for r in rows]
        lines.insert(1, "  ".join("-" * w for w in widths))
        return "\n".join(lines)

    def save(self, folder: PathLike) -> dict[str, str]:
        """Write ``report.json`` and, per measurement, a heat map, a mask and a side-by-side PNG.

        Every file is written atomically (a temporary file, then a rename), and
        ``report.json`` last, listing the images. Returns ``{name: path}`` of the files.

        Examples
        --------
        >>> import tempfile, shadekit as sk
        >>> report = sk.crosscheck(sk.default_scene(window_size=(80, 60)), shadings=("flat",))
        >>> files = report.save(tempfile.mkdtemp())
        >>> sorted(files)[:3]
        ['flat-gbuffer-heatmap', 'flat-gbuffer-mask', 'flat-gbuffer-side-by-side']
        """
        folder = Path(folder)
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise ValidationError(f"cannot create the output folder {str(folder)!r}: {err}") from None
        files: dict[str, str] = {}
        for m in self.measurements:
            for kind, make in (("heatmap", heatmap_png), ("mask", mask_png), ("side-by-side", side_by_side_png)):
                name = f"{m.shading}-{m.check}-{kind}"
                path = folder / f"{name}.png"
                write_atomic(path, make(m))
                files[name] = str(path)
        data = self.to_dict()
        data["images"] = {name: Path(p).name for name, p in files.items()}
        data["mask_colors"] = {name: list(c) for name, c in MASK_COLORS.items()}
        write_atomic(folder / "report.json", (json.dumps(data, indent=2) + "\n").encode())
        files["report"] = str(folder / "report.json")
        return files
