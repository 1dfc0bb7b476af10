"""Measurements: one shadekit image against one VTK image, its pixel categories and its thresholds.

:func:`measure` compares two images pixel by pixel (:mod:`shadekit.metrics`), sorts the
pixels by what the two sides' mesh and cell ids say about them (:class:`PixelMasks`),
and applies pass/fail :class:`Threshold` s ("bars") to the metrics: a
:class:`Measurement` is one row of a :class:`~shadekit.CrossCheckReport`.

Examples
--------
>>> import numpy as np, shadekit as sk
>>> ids = (np.zeros((1, 2), int), np.arange(2).reshape(1, 2))
>>> m = sk.measure("flat", "gbuffer", "demo", np.zeros((1, 2, 3), np.uint8), np.zeros((1, 2, 3)), ids)
>>> m.metrics.pixels, m.passed
(2, True)
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from ._arrays import frozen
from ._typing import ArrayLike
from .errors import ValidationError
from .metrics import DifferenceMetrics, checked_rgb, coverage_agreement, row_differences, row_metrics, silhouette_mask

_OPS = {"<=": lambda value, limit: value <= limit, ">=": lambda value, limit: value >= limit}


@dataclass(frozen=True)
class Threshold:
    """A pass/fail threshold (a "bar") on one metric of a measurement, with the value measured.

    A threshold over no pixel fails: nothing compared proves nothing.

    Examples
    --------
    >>> import shadekit as sk
    >>> bar = sk.Threshold("max_abs", "<=", 1.0, value=0.5, pixels=100)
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
        """Return the threshold, its measured value and whether it passed, JSON-ready.

        Examples
        --------
        >>> import shadekit as sk
        >>> sk.Threshold("max_abs", "<=", 1.0, 0.5, 10).to_dict()["passed"]
        True
        """
        return {
            "metric": self.metric,
            "op": self.op,
            "limit": self.limit,
            "value": self.value,
            "pixels": self.pixels,
            "passed": self.passed,
        }


def __getattr__(name: str) -> Any:
    """``Bar``: the old name of :class:`Threshold`, deprecated (it read as a colour bar)."""
    if name == "Bar":
        warnings.warn("shadekit.Bar is deprecated: it is now shadekit.Threshold", DeprecationWarning, stacklevel=2)
        return Threshold
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@dataclass(frozen=True, eq=False)
class Measurement:
    """One comparison of a shadekit image with a VTK image, with its masks and thresholds.

    Every pixel falls in exactly one of: ``background`` (neither side covers it),
    ``coverage_mismatch`` (one side only), ``id_mismatch`` (both cover it with a
    different mesh or cell), ``discontinuity`` (the surface point lies within float32
    rounding of a discontinuity of the reflection model, a spot cone's edge or a terminator, where
    VTK's float32 shader may land on either side: see :mod:`shadekit.discontinuity`) and
    ``compared``; ``pixel_counts`` says how many of each, ``silhouette`` gives the metrics
    of the compared pixels on an outline apart, and ``discontinuity`` those of the
    pixels at a discontinuity (never part of a threshold, never dropped from the report).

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
    bars : tuple of Threshold
        The thresholds this check must meet (empty: informative only).
    vtk_image, shadekit_image : (H, W, 3) arrays
        The two images (uint8, and floats in [0, 1]).
    compared, silhouette_mask, coverage_mismatch, id_mismatch, discontinuity_mask : (H, W) bool
        The pixel masks.
    left_out : tuple of (str, (H, W) bool)
        Pixels a window check leaves out, by reason (``"2D actors (text, scalar bars,
        annotations)"``): drawn by what shadekit does not model, measured from VTK itself.
    extra : tuple of (str, float, int)
        Further metrics as ``(name, value, pixels)``: a window check's ``interior_max_abs``
        (over the compared pixels away from edges) and ``compared_fraction`` (of the covered
        pixels, those compared).

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> ids = (np.zeros((1, 2), int), np.arange(2).reshape(1, 2))
    >>> m = sk.measure("flat", "gbuffer", "demo", np.zeros((1, 2, 3), np.uint8), np.zeros((1, 2, 3)), ids)
    >>> m.pixel_counts["compared"], m.to_dict()["check"]
    (2, 'gbuffer')
    """

    shading: str
    check: str
    description: str
    metrics: DifferenceMetrics
    silhouette: DifferenceMetrics
    coverage_agreement: float | None
    id_agreement: float | None
    bars: tuple[Threshold, ...]
    vtk_image: np.ndarray
    shadekit_image: np.ndarray
    compared: np.ndarray
    silhouette_mask: np.ndarray
    coverage_mismatch: np.ndarray
    id_mismatch: np.ndarray
    discontinuity: DifferenceMetrics
    discontinuity_mask: np.ndarray
    left_out: tuple[tuple[str, np.ndarray], ...] = ()
    extra: tuple[tuple[str, float, int], ...] = ()

    @property
    def left_out_mask(self) -> np.ndarray:
        """(H, W) bool: the pixels left out of the comparison, whatever the reason (:attr:`left_out`)."""
        out = np.zeros(self.compared.shape, dtype=bool)
        for _, where in self.left_out:
            out |= where
        return out

    @property
    def passed(self) -> bool:
        """Whether every threshold of this check passed (true for a check without thresholds)."""
        return all(bar.passed for bar in self.bars)

    @property
    def pixel_counts(self) -> dict[str, int]:
        """How many pixels are compared (and of those, on the silhouette), mismatched, or background."""
        total = self.compared.size
        cov, ids, cmp_, disc, left = (
            int(np.count_nonzero(m))
            for m in (
                self.coverage_mismatch,
                self.id_mismatch,
                self.compared,
                self.discontinuity_mask,
                self.left_out_mask,
            )
        )
        return {
            "total": total,
            "compared": cmp_,
            "silhouette": int(np.count_nonzero(self.compared & self.silhouette_mask)),
            "coverage_mismatch": cov,
            "id_mismatch": ids,
            "discontinuity": disc,
            "left_out": left,
            "background": total - cov - ids - cmp_ - disc - left,
        }

    def to_dict(self) -> dict[str, Any]:
        """Return the metrics, the masks' pixel counts and the thresholds (no images), JSON-ready."""
        out: dict[str, Any] = {"shading": self.shading, "check": self.check, "description": self.description}
        out.update(self.metrics.to_dict())
        out["silhouette"] = self.silhouette.to_dict()
        out["discontinuity"] = self.discontinuity.to_dict()
        out["coverage_agreement"] = self.coverage_agreement
        out["id_agreement"] = self.id_agreement
        out["pixel_counts"] = self.pixel_counts
        if self.left_out:
            out["left_out"] = {why: int(where.sum()) for why, where in self.left_out}
        for name, value, pixels in self.extra:
            out[name] = {"value": value, "pixels": pixels}
        out["bars"] = [bar.to_dict() for bar in self.bars]
        out["passed"] = self.passed
        return out


def measure(
    shading: str,
    check: str,
    description: str,
    vtk_image: ArrayLike,
    shadekit_image: ArrayLike,
    vtk_ids: tuple[ArrayLike, ArrayLike],
    shadekit_ids: tuple[ArrayLike, ArrayLike] | None = None,
    bars: tuple[tuple[str, str, float], ...] = (),
) -> Measurement:
    """Compare a shadekit image with a VTK image, pixel by pixel, and apply the thresholds ``bars``.

    Parameters
    ----------
    shading, check, description : str
        Labels of the measurement.
    vtk_image, shadekit_image : (H, W, 3) arrays
        uint8 or float in [0, 1] (see :func:`~shadekit.to_levels`).
    vtk_ids : (actor_id, cell_id)
        VTK's mesh and cell per pixel, ``(H, W)`` ints, negative off the surface.
    shadekit_ids : (actor_id, cell_id), optional
        shadekit's own; ``None`` when shadekit evaluated VTK's pixels (every VTK pixel
        is then compared).
    bars : tuple of (metric, op, limit)
        The thresholds: ``metric`` is a :class:`~shadekit.DifferenceMetrics` field,
        ``"coverage_agreement"`` or ``"id_agreement"``; ``op`` is ``"<="`` or ``">="``.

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
    return measure_masked(
        shading, check, description, vtk_image, shadekit_image, pixel_masks(vtk_ids, shadekit_ids, shape), bars
    )


class PixelMasks(NamedTuple):
    """Which pixels a comparison compares, and how the two sides' coverage and ids agree."""

    compared: np.ndarray
    silhouette: np.ndarray
    coverage_mismatch: np.ndarray
    id_mismatch: np.ndarray
    coverage_agreement: float | None
    id_agreement: float | None
    discontinuity: np.ndarray | None = None

    def without(self, discontinuity: np.ndarray) -> PixelMasks:
        """Move the pixels of ``discontinuity`` from compared to discontinuity.

        Examples
        --------
        >>> import numpy as np
        >>> masks = pixel_masks((np.zeros((1, 2), int), np.zeros((1, 2), int)), None, (1, 2))
        >>> masks.without(np.array([[True, False]])).compared.tolist()
        [[False, True]]
        """
        return self._replace(
            compared=frozen(self.compared & ~discontinuity), discontinuity=frozen(self.compared & discontinuity)
        )


def _ids(name: str, ids: tuple[ArrayLike, ArrayLike], shape: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    actor, cell = (np.asarray(x) for x in ids)
    if actor.shape != shape or cell.shape != shape:
        raise ValidationError(f"{name} must be two (H, W) = {shape} arrays, got {actor.shape} and {cell.shape}")
    return actor, cell


def pixel_masks(
    vtk_ids: tuple[ArrayLike, ArrayLike], shadekit_ids: tuple[ArrayLike, ArrayLike] | None, shape: tuple[int, ...]
) -> PixelMasks:
    """Sort the pixels into the categories of :class:`Measurement` from both sides' (actor, cell) ids.

    Examples
    --------
    >>> import numpy as np
    >>> vtk = (np.array([[0, 0, -1]]), np.array([[0, 1, -1]]))
    >>> ours = (np.array([[0, 0, 0]]), np.array([[0, 2, 3]]))
    >>> masks = pixel_masks(vtk, ours, (1, 3))
    >>> masks.compared.tolist(), masks.id_mismatch.tolist(), masks.coverage_mismatch.tolist()
    ([[True, False, False]], [[False, True, False]], [[False, False, True]])
    """
    v_actor, v_cell = _ids("vtk_ids", vtk_ids, shape)
    v_cov = v_actor >= 0
    if shadekit_ids is None:
        none = np.zeros(shape, dtype=bool)
        return PixelMasks(
            frozen(v_cov), frozen(silhouette_mask(np.where(v_cov, v_actor, -1))), frozen(none), frozen(none), None, None
        )
    s_actor, s_cell = _ids("shadekit_ids", shadekit_ids, shape)
    s_cov = s_actor >= 0
    both = v_cov & s_cov
    id_mismatch = both & ((v_actor != s_actor) | (v_cell != s_cell))
    silhouette = silhouette_mask(np.where(v_cov, v_actor, -1), np.where(s_cov, s_actor, -1))
    id_agree = 1.0 if not both.any() else float(1.0 - id_mismatch.sum() / both.sum())
    return PixelMasks(
        frozen(both & ~id_mismatch),
        frozen(silhouette),
        frozen(v_cov != s_cov),
        frozen(id_mismatch),
        coverage_agreement(v_cov, s_cov),
        id_agree,
    )


def measure_masked(
    shading: str,
    check: str,
    description: str,
    vtk_image: ArrayLike,
    shadekit_image: ArrayLike,
    masks: PixelMasks,
    bars: tuple[tuple[str, str, float], ...],
    left_out: tuple[tuple[str, np.ndarray], ...] = (),
    extra: tuple[tuple[str, float, int], ...] = (),
) -> Measurement:
    """Measure as :func:`measure` does, with the pixel masks made (the images converted to levels where compared).

    ``left_out`` and ``extra`` become the :class:`Measurement`'s own; a bar may name an
    ``extra`` metric, or ``compared_fraction``: the compared share of the pixels either
    side covers (compared, coverage or id mismatch, discontinuity) unless ``extra`` gives it.

    Examples
    --------
    >>> import numpy as np
    >>> masks = pixel_masks((np.zeros((1, 1), int), np.zeros((1, 1), int)), None, (1, 1))
    >>> measure_masked("flat", "gbuffer", "", np.zeros((1, 1, 3), np.uint8), np.zeros((1, 1, 3)), masks, ()).passed
    True
    """
    ref, cand = checked_rgb(vtk_image, "vtk_image"), checked_rgb(shadekit_image, "shadekit_image")
    if ref.shape != cand.shape:
        raise ValidationError(f"the images must have the same shape, got {ref.shape} and {cand.shape}")
    if masks.compared.shape != ref.shape[:2]:
        raise ValidationError(f"the ids have shape {masks.compared.shape}, the images {ref.shape[:2]}")
    disc = masks.discontinuity if masks.discontinuity is not None else frozen(np.zeros_like(masks.compared))
    # the differences of the pixels any of the three masks holds, taken once, in the images' order
    rows = np.flatnonzero(masks.compared | disc)
    diff = row_differences(ref, cand, rows)

    def metrics_of(mask: np.ndarray) -> DifferenceMetrics:
        picked = mask.ravel() if rows.shape[0] == mask.size else np.take(mask.ravel(), rows)
        return row_metrics(diff if np.count_nonzero(picked) == picked.size else np.compress(picked, diff, axis=0))

    metrics = metrics_of(masks.compared)
    values = dict(metrics.to_dict(), coverage_agreement=masks.coverage_agreement, id_agreement=masks.id_agreement)
    covered = masks.compared | masks.coverage_mismatch | masks.id_mismatch | disc
    n_covered = int(np.count_nonzero(covered))
    values["compared_fraction"] = float(np.count_nonzero(masks.compared)) / n_covered if n_covered else 0.0
    values.update((name, value) for name, value, _ in extra)
    extra_pixels = {"compared_fraction": n_covered}
    extra_pixels.update((name, pixels) for name, _, pixels in extra)
    made = []
    for metric, op, limit in bars:
        value = values.get(metric)
        if value is None or op not in _OPS:
            raise ValidationError(f"cannot apply bar {metric} {op} {limit} to a {check!r} measurement")
        pixels = metrics.pixels if metric in DifferenceMetrics.__dataclass_fields__ else masks.compared.size
        pixels = extra_pixels.get(metric, pixels)
        made.append(Threshold(metric, op, float(limit), float(value), int(pixels)))
    return Measurement(
        shading=shading,
        check=check,
        description=description,
        metrics=metrics,
        silhouette=metrics_of(masks.compared & masks.silhouette),
        coverage_agreement=masks.coverage_agreement,
        id_agreement=masks.id_agreement,
        bars=tuple(made),
        vtk_image=frozen(np.asarray(vtk_image)),
        shadekit_image=frozen(np.asarray(shadekit_image)),
        compared=masks.compared,
        silhouette_mask=masks.silhouette,
        coverage_mismatch=masks.coverage_mismatch,
        id_mismatch=masks.id_mismatch,
        discontinuity=metrics_of(disc),
        discontinuity_mask=disc,
        left_out=tuple((why, frozen(where)) for why, where in left_out),
        extra=tuple((name, float(value), int(pixels)) for name, value, pixels in extra),
    )
