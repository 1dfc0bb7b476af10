"""The cross-check: shadekit's images against VTK's, in numbers (metrics, masks, bars, the report).

:func:`crosscheck` renders a scene with VTK and with shadekit and returns a
:class:`CrossCheckReport` of :class:`Measurement` s; the building blocks (metrics,
silhouette masks, coverage and id agreement) work on any pair of images. The report's
pictures are drawn by :mod:`shadekit.report_images`.

Images are ``(H, W, 3)`` arrays, row 0 at the top: ``uint8`` (VTK's screenshots) or
floats in [0, 1] (shadekit's renders). Both are measured in 8-bit levels (0-255): a
float image is scaled by 255 and *not* rounded, so a shadekit value that VTK's
framebuffer rounds correctly differs from it by at most 0.5 levels.

The metrics of a comparison (:class:`DifferenceMetrics`) are

``max_abs``
    The largest absolute difference of any channel of any compared pixel.
``mean_abs``
    The mean absolute difference over the channels of the compared pixels.
``within_1``
    The fraction of compared pixels whose three channels all differ by at most one level.
``pixels``
    How many pixels were compared.

Examples
--------
>>> import numpy as np, shadekit as sk
>>> a = np.zeros((2, 2, 3), np.uint8)
>>> b = a.copy(); b[0, 0] = (3, 0, 0)
>>> sk.difference_metrics(a, b)
DifferenceMetrics(max_abs=3.0, mean_abs=0.25, within_1=0.75, pixels=4)
"""

from __future__ import annotations

import functools
from dataclasses import asdict, dataclass
from typing import Any, NamedTuple

import numpy as np

from ._arrays import frozen
from .errors import ValidationError
from .vtk_bridge import SHADINGS

#: 8-bit levels per unit of a float image.
LEVELS = 255.0
#: Slack on "at most one level" for float rounding (a difference of 1 + 1e-9 is one level).
_WITHIN_TOL = 1e-6


@dataclass(frozen=True)
class DifferenceMetrics:
    """How far two images differ over a set of pixels, in 8-bit levels.

    Attributes
    ----------
    max_abs : float
        Largest absolute channel difference (0 when no pixel was compared).
    mean_abs : float
        Mean absolute channel difference (0 when no pixel was compared).
    within_1 : float
        Fraction of compared pixels whose three channels all differ by <= 1 level
        (1 when no pixel was compared: check ``pixels``).
    pixels : int
        Number of pixels compared.
    """

    max_abs: float
    mean_abs: float
    within_1: float
    pixels: int

    def to_dict(self) -> dict[str, float | int]:
        """The metrics as plain Python numbers (JSON-ready)."""
        return asdict(self)


def to_levels(image: Any, name: str = "image") -> np.ndarray:
    """An image as ``(H, W, 3)`` float64 in 8-bit levels (0-255).

    ``uint8`` images are taken as they are, float images in [0, 1] are scaled by 255
    (not rounded); an alpha channel is dropped.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> sk.to_levels(np.full((1, 1, 3), 0.5))[0, 0].tolist()
    [127.5, 127.5, 127.5]
    """
    arr = np.asarray(image)
    if arr.ndim != 3 or arr.shape[2] not in (3, 4) or arr.shape[0] == 0 or arr.shape[1] == 0:
        raise ValidationError(f"{name} must be an (H, W, 3) or (H, W, 4) image, got shape {arr.shape}")
    arr = arr[:, :, :3]
    if arr.dtype == np.uint8:
        return arr.astype(np.float64)
    if not np.issubdtype(arr.dtype, np.floating):
        raise ValidationError(f"{name} must be uint8 (0-255) or float (0-1), got dtype {arr.dtype}")
    if not np.all(np.isfinite(arr)):
        raise ValidationError(f"{name} must be finite (no NaN or inf)")
    if arr.min() < 0 or arr.max() > 1:
        raise ValidationError(
            f"{name} is a float image with values in [{arr.min():g}, {arr.max():g}]; floats must lie in [0, 1]"
        )
    return arr.astype(np.float64) * LEVELS


def _mask(mask: Any, shape: tuple[int, int], name: str = "mask") -> np.ndarray:
    if mask is None:
        return np.ones(shape, dtype=bool)
    m = np.asarray(mask)
    if m.shape != shape or m.dtype != bool:
        raise ValidationError(f"{name} must be a boolean array of shape {shape}, got {m.dtype} of shape {m.shape}")
    return m


def difference_map(image_a: Any, image_b: Any) -> np.ndarray:
    """Per pixel, the largest absolute channel difference of two images, in 8-bit levels.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> a = np.zeros((1, 2, 3), np.uint8); b = np.full((1, 2, 3), 0.01)
    >>> sk.difference_map(a, b).round(3).tolist()
    [[2.55, 2.55]]
    """
    a, b = to_levels(image_a, "image_a"), to_levels(image_b, "image_b")
    if a.shape != b.shape:
        raise ValidationError(f"the images must have the same shape, got {a.shape} and {b.shape}")
    return np.abs(a - b).max(axis=2)


def difference_metrics(image_a: Any, image_b: Any, mask: Any = None) -> DifferenceMetrics:
    """Compare two images over the pixels of ``mask`` (all pixels by default).

    Parameters
    ----------
    image_a, image_b : (H, W, 3) arrays
        ``uint8`` or floats in [0, 1], in any mix (see :func:`to_levels`).
    mask : (H, W) bool array, optional
        The pixels to compare.

    Returns
    -------
    DifferenceMetrics

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> a = np.zeros((1, 4, 3), np.uint8)
    >>> b = a.copy(); b[0, :, 0] = (0, 1, 2, 5)
    >>> m = sk.difference_metrics(a, b, mask=np.array([[True, True, True, False]]))
    >>> m.max_abs, m.within_1, m.pixels
    (2.0, 0.6666666666666666, 3)
    """
    a, b = to_levels(image_a, "image_a"), to_levels(image_b, "image_b")
    if a.shape != b.shape:
        raise ValidationError(f"the images must have the same shape, got {a.shape} and {b.shape}")
    return _metrics(a, b, _mask(mask, a.shape[:2]))


def _metrics(a: np.ndarray, b: np.ndarray, mask: np.ndarray) -> DifferenceMetrics:
    """:class:`DifferenceMetrics` of two images already in levels, over a boolean mask."""
    diff = np.abs(a[mask] - b[mask])  # (n, 3)
    n = int(diff.shape[0])
    if n == 0:
        return DifferenceMetrics(0.0, 0.0, 1.0, 0)
    within = np.all(diff <= 1.0 + _WITHIN_TOL, axis=1)
    return DifferenceMetrics(float(diff.max()), float(diff.mean()), float(within.mean()), n)


def _neighbourhood_differs(labels: np.ndarray) -> np.ndarray:
    """True where any pixel of the 3x3 neighbourhood has another label (borders replicated)."""
    padded = np.pad(labels, 1, mode="edge")
    h, w = labels.shape
    out = np.zeros((h, w), dtype=bool)
    for dy in (0, 1, 2):
        for dx in (0, 1, 2):
            if dy != 1 or dx != 1:
                out |= padded[dy : dy + h, dx : dx + w] != labels
    return out


def silhouette_mask(*labels: Any) -> np.ndarray:
    """Pixels on an outline: their 3x3 neighbourhood mixes different labels.

    Each argument is an ``(H, W)`` label image, such as coverage (bool) or which mesh
    covers the pixel (-1 for background); a pixel is on the silhouette when its
    neighbourhood mixes labels in any of them. Pixels at the image border are compared
    with their neighbours inside the image only.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> covered = np.zeros((5, 5), bool); covered[1:4, 1:4] = True
    >>> mask = sk.silhouette_mask(covered)
    >>> int(mask.sum()), bool(mask[2, 2])
    (24, False)
    """
    if not labels:
        raise ValidationError("silhouette_mask needs at least one (H, W) label image")
    arrays = [np.asarray(x) for x in labels]
    shape = arrays[0].shape
    for arr in arrays:
        if arr.ndim != 2 or arr.shape != shape:
            raise ValidationError(f"label images must all be (H, W) of one shape, got {[a.shape for a in arrays]}")
    out = np.zeros(shape, dtype=bool)
    for arr in arrays:
        out |= _neighbourhood_differs(arr)
    return out


def coverage_agreement(covered_a: Any, covered_b: Any) -> float:
    """The fraction of all pixels where both images agree on background vs surface.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> sk.coverage_agreement(np.array([[True, True]]), np.array([[True, False]]))
    0.5
    """
    a, b = np.asarray(covered_a, dtype=bool), np.asarray(covered_b, dtype=bool)
    if a.shape != b.shape or a.ndim != 2:
        raise ValidationError(f"coverage masks must be (H, W) of one shape, got {a.shape} and {b.shape}")
    return float(np.mean(a == b))


def id_agreement(ids_a: Any, ids_b: Any, covered: Any = None) -> float:
    """The fraction of ``covered`` pixels (both sides covered) where the cell ids are the same.

    Ids are integers (any negative value is background); without ``covered``, the
    pixels where both id images are non-negative are used. 1.0 when there are none.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> sk.id_agreement(np.array([[0, 1, 2, -1]]), np.array([[0, 1, 3, 5]]))
    0.6666666666666666
    """
    a, b = np.asarray(ids_a), np.asarray(ids_b)
    if a.shape != b.shape or a.ndim != 2:
        raise ValidationError(f"id images must be (H, W) of one shape, got {a.shape} and {b.shape}")
    both = (a >= 0) & (b >= 0) if covered is None else _mask(covered, a.shape, "covered")
    n = int(both.sum())
    return 1.0 if n == 0 else float(np.mean(a[both] == b[both]))


# -- one measurement -------------------------------------------------------------------

_OPS = {"<=": lambda value, limit: value <= limit, ">=": lambda value, limit: value >= limit}


@dataclass(frozen=True)
class Bar:
    """A pass/fail threshold on one metric of a measurement.

    A bar over no pixel fails: nothing compared proves nothing.

    Examples
    --------
    >>> import shadekit as sk
    >>> bar = sk.Bar("max_abs", "<=", 1.0, value=0.5, pixels=100)
    >>> bar.passed, str(bar)
    (True, 'max_abs <= 1')
    """

    metric: str
    op: str
    limit: float
    value: float
    pixels: int

    @property
    def passed(self) -> bool:
        """Whether ``value op limit`` holds over at least one pixel."""
        return self.pixels > 0 and _OPS[self.op](self.value, self.limit)

    def __str__(self) -> str:
        return f"{self.metric} {self.op} {self.limit:g}"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the bar, its measured value and whether it passed."""
        return {"metric": self.metric, "op": self.op, "limit": self.limit, "value": self.value,
                "pixels": self.pixels, "passed": self.passed}


@dataclass(frozen=True, eq=False)
class Measurement:
    """One comparison of a shadekit image with a VTK image, with its masks and bars.

    Every pixel falls in exactly one of: ``background`` (neither side covers it),
    ``coverage_mismatch`` (one side only), ``id_mismatch`` (both cover it with a
    different mesh or cell), ``discontinuity`` (the surface point lies within float32
    rounding of a jump of the reflection model, a spot cone's edge or a terminator, where
    VTK's float32 shader may land on either side: see :mod:`shadekit.discontinuity`) and
    ``compared``; ``pixel_counts`` says how many of each, ``silhouette`` gives the metrics
    of the compared pixels on an outline apart, and ``discontinuity`` those of the
    pixels at a jump (never part of a bar, never dropped from the report).

    Attributes
    ----------
    shading, check : str
        Which shading and which check (``"gbuffer"``, ``"raster"``, ``"textbook"``,
        ``"lit_gouraud"``).
    description : str
        What was compared with what.
    metrics, silhouette, discontinuity : DifferenceMetrics
        Over all compared pixels, over the compared pixels on the silhouette, and over
        the pixels at a discontinuity of the model (not compared).
    coverage_agreement, id_agreement : float or None
        Fraction of all pixels where both agree on background vs surface, and of the
        pixels both cover where the (mesh, cell) ids agree; ``None`` where shadekit
        evaluated VTK's own pixels (``gbuffer``).
    bars : tuple of Bar
        The thresholds this check must meet (empty: informative only).
    vtk_image, shadekit_image : (H, W, 3) arrays
        The two images (uint8, and floats in [0, 1]).
    compared, silhouette_mask, coverage_mismatch, id_mismatch, discontinuity_mask : (H, W) bool
        The pixel masks.
    """

    shading: str
    check: str
    description: str
    metrics: DifferenceMetrics
    silhouette: DifferenceMetrics
    coverage_agreement: float | None
    id_agreement: float | None
    bars: tuple[Bar, ...]
    vtk_image: np.ndarray
    shadekit_image: np.ndarray
    compared: np.ndarray
    silhouette_mask: np.ndarray
    coverage_mismatch: np.ndarray
    id_mismatch: np.ndarray
    discontinuity: DifferenceMetrics
    discontinuity_mask: np.ndarray

    @property
    def passed(self) -> bool:
        """Whether every bar of this check passed (true for a check without bars)."""
        return all(bar.passed for bar in self.bars)

    @property
    def pixel_counts(self) -> dict[str, int]:
        """How many pixels are compared (and of those, on the silhouette), mismatched, or background."""
        total = self.compared.size
        cov, ids, cmp_, jumps = (int(m.sum()) for m in (self.coverage_mismatch, self.id_mismatch, self.compared,
                                                         self.discontinuity_mask))
        return {
            "total": total,
            "compared": cmp_,
            "silhouette": int((self.compared & self.silhouette_mask).sum()),
            "coverage_mismatch": cov,
            "id_mismatch": ids,
            "discontinuity": jumps,
            "background": total - cov - ids - cmp_ - jumps,
        }

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready metrics, masks' pixel counts and bars (no images)."""
        out: dict[str, Any] = {"shading": self.shading, "check": self.check, "description": self.description}
        out.update(self.metrics.to_dict())
        out["silhouette"] = self.silhouette.to_dict()
        out["discontinuity"] = self.discontinuity.to_dict()
        out["coverage_agreement"] = self.coverage_agreement
        out["id_agreement"] = self.id_agreement
        out["pixel_counts"] = self.pixel_counts
        out["bars"] = [bar.to_dict() for bar in self.bars]
        out["passed"] = self.passed
        return out


def measure(
    shading: str,
    check: str,
    description: str,
    vtk_image: Any,
    shadekit_image: Any,
    vtk_ids: tuple[Any, Any],
    shadekit_ids: tuple[Any, Any] | None = None,
    bars: tuple[tuple[str, str, float], ...] = (),
) -> Measurement:
    """Compare a shadekit image with a VTK image, pixel by pixel, and apply ``bars``.

    Parameters
    ----------
    shading, check, description : str
        Labels of the measurement.
    vtk_image, shadekit_image : (H, W, 3) arrays
        uint8 or float in [0, 1] (see :func:`to_levels`).
    vtk_ids : (actor_id, cell_id)
        VTK's mesh and cell per pixel, ``(H, W)`` ints, negative off the surface.
    shadekit_ids : (actor_id, cell_id), optional
        shadekit's own; ``None`` when shadekit evaluated VTK's pixels (every VTK pixel
        is then compared).
    bars : tuple of (metric, op, limit)
        ``metric`` is a :class:`DifferenceMetrics` field, ``"coverage_agreement"`` or
        ``"id_agreement"``; ``op`` is ``"<="`` or ``">="``.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> ids = (np.zeros((2, 2), int), np.arange(4).reshape(2, 2))
    >>> vtk = np.full((2, 2, 3), 100, np.uint8)
    >>> m = sk.measure("flat", "gbuffer", "demo", vtk, np.full((2, 2, 3), 100.4 / 255), ids,
    ...                bars=(("max_abs", "<=", 1.0),))
    >>> m.passed, m.metrics.pixels, round(m.metrics.max_abs, 3)
    (True, 4, 0.4)
    """
    shape = np.asarray(vtk_image).shape[:2]
    return _measure(shading, check, description, vtk_image, shadekit_image,
                    _pixel_masks(vtk_ids, shadekit_ids, shape), bars)


class _PixelMasks(NamedTuple):
    """Which pixels a comparison compares, and how the two sides' coverage and ids agree."""

    compared: np.ndarray
    silhouette: np.ndarray
    coverage_mismatch: np.ndarray
    id_mismatch: np.ndarray
    coverage_agreement: float | None
    id_agreement: float | None
    discontinuity: np.ndarray | None = None

    def without(self, jumps: np.ndarray) -> "_PixelMasks":
        """These masks with the pixels of ``jumps`` moved from compared to discontinuity."""
        return self._replace(compared=frozen(self.compared & ~jumps), discontinuity=frozen(self.compared & jumps))


def _ids(name: str, ids: tuple[Any, Any], shape: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    actor, cell = (np.asarray(x) for x in ids)
    if actor.shape != shape or cell.shape != shape:
        raise ValidationError(f"{name} must be two (H, W) = {shape} arrays, got {actor.shape} and {cell.shape}")
    return actor, cell


def _pixel_masks(vtk_ids: tuple[Any, Any], shadekit_ids: tuple[Any, Any] | None, shape: tuple[int, ...]) -> _PixelMasks:
    """The pixel categories of :class:`Measurement` from both sides' (actor, cell) ids."""
    v_actor, v_cell = _ids("vtk_ids", vtk_ids, shape)
    v_cov = v_actor >= 0
    if shadekit_ids is None:
        none = np.zeros(shape, dtype=bool)
        return _PixelMasks(frozen(v_cov), frozen(silhouette_mask(np.where(v_cov, v_actor, -1))),
                           frozen(none), frozen(none), None, None)
    s_actor, s_cell = _ids("shadekit_ids", shadekit_ids, shape)
    s_cov = s_actor >= 0
    both = v_cov & s_cov
    id_mismatch = both & ((v_actor != s_actor) | (v_cell != s_cell))
    silhouette = silhouette_mask(np.where(v_cov, v_actor, -1), np.where(s_cov, s_actor, -1))
    id_agree = 1.0 if not both.any() else float(1.0 - id_mismatch.sum() / both.sum())
    return _PixelMasks(frozen(both & ~id_mismatch), frozen(silhouette), frozen(v_cov != s_cov),
                       frozen(id_mismatch), coverage_agreement(v_cov, s_cov), id_agree)


def _measure(shading: str, check: str, description: str, vtk_image: Any, shadekit_image: Any,
             masks: _PixelMasks, bars: tuple[tuple[str, str, float], ...],
             levels: tuple[np.ndarray, np.ndarray] | None = None) -> Measurement:
    """:func:`measure` with the masks made; ``levels`` are the two images in levels when known already."""
    if levels is None:
        levels = to_levels(vtk_image, "vtk_image"), to_levels(shadekit_image, "shadekit_image")
    ref, cand = levels
    if ref.shape != cand.shape:
        raise ValidationError(f"the images must have the same shape, got {ref.shape} and {cand.shape}")
    if masks.compared.shape != ref.shape[:2]:
        raise ValidationError(f"the ids have shape {masks.compared.shape}, the images {ref.shape[:2]}")
    metrics = _metrics(ref, cand, masks.compared)
    jumps = masks.discontinuity if masks.discontinuity is not None else frozen(np.zeros_like(masks.compared))
    values = dict(metrics.to_dict(), coverage_agreement=masks.coverage_agreement, id_agreement=masks.id_agreement)
    made = []
    for metric, op, limit in bars:
        if metric not in values or values[metric] is None or op not in _OPS:
            raise ValidationError(f"cannot apply bar {metric} {op} {limit} to a {check!r} measurement")
        pixels = metrics.pixels if metric in DifferenceMetrics.__dataclass_fields__ else masks.compared.size
        made.append(Bar(metric, op, float(limit), float(values[metric]), int(pixels)))
    return Measurement(
        shading=shading, check=check, description=description,
        metrics=metrics, silhouette=_metrics(ref, cand, masks.compared & masks.silhouette),
        coverage_agreement=masks.coverage_agreement, id_agreement=masks.id_agreement, bars=tuple(made),
        vtk_image=frozen(np.asarray(vtk_image)), shadekit_image=frozen(np.asarray(shadekit_image)),
        compared=masks.compared, silhouette_mask=masks.silhouette,
        coverage_mismatch=masks.coverage_mismatch, id_mismatch=masks.id_mismatch,
        discontinuity=_metrics(ref, cand, jumps), discontinuity_mask=jumps,
    )


# -- the report -------------------------------------------------------------------------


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
        """One line per failed bar: ``"flat raster: within_1 >= 0.999 (got 0.9912 over 31520 px)"``."""
        out = []
        for m in self.measurements:
            for bar in m.bars:
                if not bar.passed:
                    got = "no pixel compared" if bar.pixels == 0 else f"got {bar.value:.6g} over {bar.pixels} px"
                    out.append(f"{m.shading} {m.check}: {bar} ({got})")
        return out

    def to_dict(self) -> dict[str, Any]:
        """Everything but the images, as plain JSON types."""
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
        """The metrics as a plain-text table, one row per measurement."""
        head = ("shading", "check", "max_abs", "mean_abs", "within_1", "pixels", "silh.px", "jump.px", "coverage", "ids",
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

    def save(self, folder: Any) -> dict[str, str]:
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
        import json
        from pathlib import Path

        from ._files import write_atomic
        from .report_images import MASK_COLORS, heatmap_png, mask_png, side_by_side_png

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


# -- the cross-check --------------------------------------------------------------------

#: The bars of the checks (metric, op, limit); "textbook" and "lit_gouraud" have none.
BARS = {
    "gbuffer": (("max_abs", "<=", 1.0),),
    "raster": (("within_1", ">=", 0.999), ("coverage_agreement", ">=", 0.995)),
}
DESCRIPTIONS = {
    "gbuffer": "shadekit model='vtk' evaluated on VTK's own per-pixel positions, normals and cell ids "
               "vs VTK's lit render",
    "raster": "shadekit's rasterizer with model='vtk' vs VTK's lit render",
    "textbook": "shadekit's rasterizer with model='phong' (the lecture's model) vs VTK's lit render",
    "gouraud:gbuffer": "shadekit's interpolation, on VTK's pixels, of the 8-bit vertex colours VTK was given "
                       "vs VTK's unlit render of them",
    "gouraud:raster": "shadekit's Gouraud shading (model='vtk') vs VTK's unlit render of shadekit's vertex colours",
    "gouraud:lit_gouraud": "shadekit's Gouraud shading (model='vtk', lit per vertex) vs VTK's lit 'Gouraud' "
                           "render (VTK lights per fragment)",
    "gouraud:textbook": "shadekit's Gouraud shading with model='phong' (the lecture's) vs VTK's lit 'Gouraud' render",
}


@functools.lru_cache(maxsize=1)
def _gl_info() -> dict[str, str]:
    """:func:`shadekit.gl_info`, asked once per process (it opens a window of its own)."""
    from .vtk_bridge import gl_info

    return gl_info()


def _as_scene(scene_or_plotter: Any) -> Any:
    from .scene import Scene

    if isinstance(scene_or_plotter, Scene):
        return scene_or_plotter
    import pyvista as pv

    if isinstance(scene_or_plotter, pv.Plotter):
        return Scene.from_plotter(scene_or_plotter)
    raise ValidationError(
        f"crosscheck takes a shadekit Scene or a pyvista.Plotter, got {type(scene_or_plotter).__name__}"
    )


def _shadings(shadings: Any) -> tuple[str, ...]:
    items = (shadings,) if isinstance(shadings, str) else tuple(shadings)
    if not items:
        raise ValidationError(f"shadings must name at least one of {', '.join(map(repr, SHADINGS))}")
    for s in items:
        if s not in SHADINGS:
            raise ValidationError(f"each shading must be one of {', '.join(map(repr, SHADINGS))}; got {s!r}")
    return tuple(dict.fromkeys(items))


def _fan_triangle(surf: Any, cells: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The triangle of each polygon ``cells[i]`` that holds ``points[i]``, and its barycentric weights.

    Polygons are fans of ``surf.triangles`` (``surf.triangle_cells`` is sorted); the fan
    triangle whose smallest weight is largest is the one the point lies in.
    """
    first = np.searchsorted(surf.triangle_cells, cells, side="left")
    count = np.searchsorted(surf.triangle_cells, cells, side="right") - first
    best_tri = first.copy()
    best_bary = np.zeros((cells.size, 3))
    best_score = np.full(cells.size, -np.inf)
    for k in range(int(count.max(initial=1))):
        ok = k < count
        tri = np.where(ok, first + k, first)
        a, b, c = (surf.points[surf.triangles[tri, i]] for i in range(3))
        e1, e2, p = b - a, c - a, points - a
        d11, d12, d22 = (np.einsum("ij,ij->i", x, y) for x, y in ((e1, e1), (e1, e2), (e2, e2)))
        dp1, dp2 = np.einsum("ij,ij->i", p, e1), np.einsum("ij,ij->i", p, e2)
        det = d11 * d22 - d12 * d12
        safe = np.where(det > 0, det, 1.0)
        w1 = (d22 * dp1 - d12 * dp2) / safe
        w2 = (d11 * dp2 - d12 * dp1) / safe
        bary = np.stack([1.0 - w1 - w2, w1, w2], axis=1)
        score = np.where(ok & (det > 0), bary.min(axis=1), -np.inf)
        better = score > best_score
        best_tri[better], best_bary[better], best_score[better] = tri[better], bary[better], score[better]
    return best_tri, best_bary


def _vtk_fragments(vgb: Any, scene: Any) -> Any:
    """VTK's per-pixel surface as a shadekit :class:`~shadekit.raster.GBuffer`, to shade with shadekit's code.

    Triangle ids and (perspective-correct) barycentric weights are recovered from VTK's
    interpolated world position within the pixel's polygon; depth is not used by
    shading and is left at 0.
    """
    from .raster import Fragments, GBuffer

    index = np.flatnonzero(vgb.mask.ravel())
    actor = vgb.actor_id.ravel()[index]
    cell = vgb.cell_id.ravel()[index].astype(np.int64)
    position = vgb.position.reshape(-1, 3)[index]
    front = vgb.front_facing.ravel()[index]
    normal = vgb.normal.reshape(-1, 3)[index] * np.where(front, 1.0, -1.0)[:, None]  # unflip, as Fragments
    triangle = np.empty(index.size, dtype=np.int64)
    bary = np.empty((index.size, 3))
    surfaces = tuple(a.surface() for a in scene.actors)
    for k, surf in enumerate(surfaces):
        here = actor == k
        triangle[here], bary[here] = _fan_triangle(surf, cell[here], position[here])
    frags = Fragments(index=index, actor=actor.astype(np.int16), triangle=triangle, cell=cell, barycentric=bary,
                      position=position, normal=normal, front_facing=front, depth=np.zeros(index.size))
    return GBuffer(scene.window_size, frags, surfaces)


def _jumps(gbuffer: Any, scene: Any, shading: str) -> np.ndarray:
    """(H, W) bool: fragments lit within rounding of a jump of the model (:mod:`shadekit.discontinuity`)."""
    from .discontinuity import near_discontinuity
    from .raster import Fragments
    from .raster.shaders import fragment_surface
    from .reflection import pack_lights

    frag = gbuffer.fragments
    w, h = gbuffer.window_size
    out = np.zeros(h * w, dtype=bool)
    lights = pack_lights(scene.lights, scene.camera)
    for k, actor in enumerate(scene.actors):
        part = Fragments(*(a[frag.actor == k] for a in frag))
        normals, material = fragment_surface(actor, part, shading)  # what the shaders light it with
        out[part.index] = near_discontinuity(part.position, normals, scene.camera, lights, material)
    return out.reshape(h, w)


def _image_of(gbuffer: Any, rgb: np.ndarray, background: Any) -> np.ndarray:
    """An (H, W, 3) float image: ``rgb`` (clamped) on the fragments of ``gbuffer``, ``background`` elsewhere."""
    from .raster.shaders import compose

    w, h = gbuffer.window_size
    image = np.empty((h * w, 3))
    compose(gbuffer.fragments.index, np.ascontiguousarray(rgb, dtype=np.float64),
            np.asarray(background, dtype=np.float64), image)
    return image.reshape(h, w, 3)


def _vertex_colors(scene: Any, model: str) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Gouraud's per-vertex colours of every mesh, for front faces and (normals flipped) for back faces."""
    from .shading import point_illumination

    front = [point_illumination(actor, scene, model).total for actor in scene.actors]
    back = [point_illumination(actor, scene, model, back=True).total for actor in scene.actors]
    return front, back


def _gouraud_vtk_side(pipe: Any, vgb: Any, scene: Any, colors: tuple[list, list]) -> tuple[np.ndarray, list]:
    """VTK's unlit render of the 8-bit vertex colours (back faces from the back-face colours)."""
    quantised = [[np.rint(np.clip(c, 0, 1) * 255.0).astype(np.uint8) for c in side] for side in colors]
    image = pipe.unlit([("point", q) for q in quantised[0]], scene.background)
    back = vgb.mask & ~vgb.front_facing
    if back.any():
        behind = pipe.unlit([("point", q) for q in quantised[1]], scene.background)
        image = np.where(back[..., None], behind, image)
    return image, quantised


def _interpolated(gb: Any, quantised: tuple[list, list]) -> np.ndarray:
    """shadekit's interpolation of the 8-bit vertex colours over the fragments of ``gb`` (facing-aware)."""
    from .raster.shaders import interpolate

    frag = gb.fragments
    out = np.empty((frag.index.size, 3))
    for k, surf in enumerate(gb.surfaces):
        for facing, side in ((True, quantised[0][k]), (False, quantised[1][k])):
            sel = np.flatnonzero((frag.actor == k) & (frag.front_facing == facing))
            if sel.size:
                part = np.empty((sel.size, 3))
                interpolate(frag.barycentric[sel], frag.triangle[sel], surf.triangles, side / 255.0, part)
                out[sel] = part
    return out


def _scene_summary(scene: Any) -> dict[str, Any]:
    def plain(x: Any) -> Any:
        if isinstance(x, (tuple, list)):
            return [plain(i) for i in x]
        return x

    lights = [dict({"type": type(lt).__name__}, **{k: plain(val) for k, val in asdict(lt).items()})
              for lt in scene.lights]
    meshes = [{"points": int(a.mesh.n_points), "cells": int(a.mesh.n_cells), "scalars": a.scalars is not None,
               "material": {k: plain(val) for k, val in asdict(a.material).items()}} for a in scene.actors]
    return {
        "window_size": list(scene.window_size),
        "background": list(scene.background),
        "camera": {k: plain(val) for k, val in asdict(scene.camera).items()},
        "meshes": meshes,
        "lights": lights,
    }


def crosscheck(scene_or_plotter: Any, shadings: Any = SHADINGS) -> CrossCheckReport:
    """Render a scene with VTK offscreen and with shadekit, and measure where and by how much they agree.

    Per shading, three measurements (each with ``max_abs``, ``mean_abs``, ``within_1``
    and ``pixels``, see :class:`Measurement`):

    ``gbuffer``
        shadekit's ``model="vtk"`` evaluated on VTK's own per-pixel positions, normals
        and cell ids, against VTK's lit render: the lighting formula alone. Bar:
        ``max_abs <= 1`` on every covered pixel.
    ``raster``
        shadekit's rasterizer with ``model="vtk"`` against VTK's lit render, with
        ``coverage_agreement`` and ``id_agreement``; pixels whose (mesh, cell) ids differ
        are counted, not compared. Bars: ``within_1 >= 0.999`` of the pixels whose ids
        agree, ``coverage_agreement >= 0.995``.
    ``textbook``
        shadekit's ``model="phong"`` (the lecture's model) against VTK: how far VTK
        departs from the lecture. No bar.

    VTK 9.7 lights its "Gouraud" per fragment (as Phong), so for ``"gouraud"`` the
    ``gbuffer`` and ``raster`` checks hand VTK shadekit's per-vertex colours (lighting
    off, 8-bit RGB point scalars, which VTK interpolates) and compare them with
    shadekit's own interpolation; ``lit_gouraud`` gives true Gouraud against VTK's lit
    "Gouraud" render (no bar).

    Parameters
    ----------
    scene_or_plotter : Scene or pyvista.Plotter
        A Plotter is read with :meth:`Scene.from_plotter <shadekit.Scene.from_plotter>`.
    shadings : sequence of {"flat", "gouraud", "phong"}
        Which shadings to check.

    Returns
    -------
    CrossCheckReport

    Examples
    --------
    >>> import shadekit as sk
    >>> report = sk.crosscheck(sk.default_scene(window_size=(80, 60)), shadings=("flat", "phong"))
    >>> report.passed, [m.check for m in report.measurements][:3]
    (True, ['gbuffer', 'raster', 'textbook'])
    """
    import time

    from .raster import rasterize, shade
    from .vtk_bridge import VTKPipeline

    start = time.perf_counter()
    scene = _as_scene(scene_or_plotter)
    shadings = _shadings(shadings)
    gl = _gl_info()
    seconds = {"vtk": 0.0, "shadekit": 0.0}
    t0 = time.perf_counter()
    ours = rasterize(scene)  # visibility does not depend on the shading: once for all
    sk_ids = (ours.actor, ours.cell)
    seconds["shadekit"] += time.perf_counter() - t0
    measurements: list[Measurement] = []
    # VTK rasterizes the same pixels, cell ids and positions whatever the interpolation (only the lit
    # pass and the normals differ), and flat shading takes its normals from the cell ids: so VTK's
    # G-buffer is read once, in a smooth shading's pipeline when one is asked for (it has the
    # point normals), and what follows from it is made once.
    first = next((s for s in shadings if s != "flat"), shadings[0])
    on_vtk: tuple[Any, Any, _PixelMasks, _PixelMasks] | None = None
    for shading in (first,) + tuple(s for s in shadings if s != first):
        if shading == "gouraud":  # the vertex colours VTK will be handed
            t0 = time.perf_counter()
            colors = _vertex_colors(scene, "vtk")
            seconds["shadekit"] += time.perf_counter() - t0
        t0 = time.perf_counter()
        with VTKPipeline(scene, shading) as pipe:
            lit = pipe.lit()
            vgb = pipe.gbuffer() if on_vtk is None else on_vtk[0]
            if shading == "gouraud":
                unlit, quantised = _gouraud_vtk_side(pipe, vgb, scene, colors)
        seconds["vtk"] += time.perf_counter() - t0
        t0 = time.perf_counter()
        if on_vtk is None:
            vtk_ids = (vgb.actor_id, vgb.cell_id)
            on_vtk = (vgb, _vtk_fragments(vgb, scene), _pixel_masks(vtk_ids, None, lit.shape[:2]),
                      _pixel_masks(vtk_ids, sk_ids, lit.shape[:2]))
        _, vtk_pixels, vtk_masks, both_masks = on_vtk
        raster = _image_of(ours, shade(ours, scene, shading, "vtk")[0], scene.background)
        textbook = _image_of(ours, shade(ours, scene, shading, "phong")[0], scene.background)
        if shading == "gouraud":
            evaluated = _image_of(vtk_pixels, _interpolated(vtk_pixels, quantised), scene.background)
            checks = [("gbuffer", unlit, evaluated, vtk_masks), ("raster", unlit, raster, both_masks),
                      ("lit_gouraud", lit, raster, both_masks), ("textbook", lit, textbook, both_masks)]
        else:
            evaluated = _image_of(vtk_pixels, shade(vtk_pixels, scene, shading, "vtk")[0], scene.background)
            vtk_jumps = _jumps(vtk_pixels, scene, shading)
            jumps = vtk_jumps | _jumps(ours, scene, shading)
            checks = [("gbuffer", lit, evaluated, vtk_masks.without(vtk_jumps)),
                      ("raster", lit, raster, both_masks.without(jumps)),
                      ("textbook", lit, textbook, both_masks.without(jumps))]
        levels = {id(image): (frozen(image), to_levels(image)) for image in (lit, raster, textbook, evaluated)
                  + ((unlit,) if shading == "gouraud" else ())}  # each image frozen and converted once
        for check, vtk_image, sk_image, masks in checks:
            key = f"{shading}:{check}" if f"{shading}:{check}" in DESCRIPTIONS else check
            (ref, ref_levels), (cand, cand_levels) = levels[id(vtk_image)], levels[id(sk_image)]
            measurements.append(_measure(shading, check, DESCRIPTIONS[key], ref, cand, masks, BARS.get(check, ()),
                                         (ref_levels, cand_levels)))
        seconds["shadekit"] += time.perf_counter() - t0
    measurements.sort(key=lambda m: shadings.index(m.shading))  # stable: checks keep their order
    seconds["total"] = time.perf_counter() - start
    return CrossCheckReport(tuple(measurements), _scene_summary(scene), gl, seconds)
