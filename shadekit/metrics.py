"""Image metrics, in the style of ``skimage.metrics``: how far two images differ, over a mask.

Every function takes a reference image ``image_true`` (VTK's screenshot, say) and an
image to test ``image_test`` (shadekit's render), ``(H, W, 3)`` arrays with row 0 at the
top: ``uint8`` or floats in [0, 1], in any mix. Both are measured in 8-bit *levels*, the
units of the 0-255 scale, as unrounded floats (:func:`to_levels`): a float image is
scaled by 255 and not rounded, so a value that VTK's framebuffer rounds correctly
differs from it by at most 0.5 levels. The rounded 8-bit colours themselves are
``uint8`` (:func:`shadekit.rgb_to_uint8`).

The metrics of a comparison (:class:`DifferenceMetrics`) are

``max_abs``
    The largest absolute difference of any channel of any compared pixel.
``mean_abs``
    The mean absolute difference over the channels of the compared pixels.
``within_1``
    The fraction of compared pixels whose three channels all differ by at most one level.
``pixels``
    How many pixels were compared.

This module needs numpy only (no VTK, no PyVista).

Examples
--------
>>> import numpy as np, shadekit as sk
>>> a = np.zeros((2, 2, 3), np.uint8)
>>> b = a.copy(); b[0, 0] = (3, 0, 0)
>>> sk.difference_metrics(a, b)
DifferenceMetrics(max_abs=3.0, mean_abs=0.25, within_1=0.75, pixels=4)
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ._arrays import row_max
from ._typing import ArrayLike
from .errors import ValidationError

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

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.DifferenceMetrics(0.5, 0.25, 1.0, 4).to_dict()["pixels"]
    4
    """

    max_abs: float
    mean_abs: float
    within_1: float
    pixels: int

    def to_dict(self) -> dict[str, float | int]:
        """Return the metrics as plain Python numbers (JSON-ready).

        Examples
        --------
        >>> import shadekit as sk
        >>> sk.DifferenceMetrics(0.5, 0.25, 1.0, 4).to_dict()
        {'max_abs': 0.5, 'mean_abs': 0.25, 'within_1': 1.0, 'pixels': 4}
        """
        return asdict(self)


def to_levels(image: ArrayLike, name: str = "image") -> np.ndarray:
    """Convert an image to ``(H, W, 3)`` float64 in 8-bit levels (0-255), unrounded.

    ``uint8`` images are taken as they are, float images in [0, 1] are scaled by 255
    (not rounded); an alpha channel is dropped.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> sk.to_levels(np.full((1, 1, 3), 0.5))[0, 0].tolist()
    [127.5, 127.5, 127.5]
    """
    rgb = checked_rgb(image, name)
    return rgb.astype(np.float64) if rgb.dtype == np.uint8 else rgb.astype(np.float64) * LEVELS


def checked_rgb(image: ArrayLike, name: str = "image") -> np.ndarray:
    """The ``(H, W, 3)`` colours of an image :func:`to_levels` accepts, unconverted (its checks, without the copy).

    Examples
    --------
    >>> import numpy as np
    >>> checked_rgb(np.zeros((1, 2, 4), np.uint8)).shape
    (1, 2, 3)
    """
    arr = np.asarray(image)
    if arr.ndim != 3 or arr.shape[2] not in (3, 4) or arr.shape[0] == 0 or arr.shape[1] == 0:
        raise ValidationError(f"{name} must be an (H, W, 3) or (H, W, 4) image, got shape {arr.shape}")
    arr = arr[:, :, :3]
    if arr.dtype == np.uint8:
        return arr
    if not np.issubdtype(arr.dtype, np.floating):
        raise ValidationError(f"{name} must be uint8 (0-255) or float (0-1), got dtype {arr.dtype}")
    if not np.all(np.isfinite(arr)):
        raise ValidationError(f"{name} must be finite (no NaN or inf)")
    if arr.min() < 0 or arr.max() > 1:
        raise ValidationError(
            f"{name} is a float image with values in [{arr.min():g}, {arr.max():g}]; floats must lie in [0, 1]"
        )
    return arr


def row_differences(rgb_true: np.ndarray, rgb_test: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """The absolute channel differences in levels of the pixels ``rows`` (flat indices) of two :func:`checked_rgb` images.

    Only the rows are converted (a fraction of the image where few pixels are compared);
    ``rows`` holds each index once, in increasing order, as :func:`numpy.flatnonzero` gives
    them. Two 8-bit images differ by whole levels, which are given exactly as ``int16``, a
    quarter of the memory of float64 and the same numbers; otherwise the differences of
    :func:`to_levels` (float64).

    Examples
    --------
    >>> import numpy as np
    >>> row_differences(np.full((1, 2, 3), 0.5), np.zeros((1, 2, 3), np.uint8), np.array([1])).tolist()
    [[127.5, 127.5, 127.5]]
    >>> row_differences(np.full((1, 2, 3), 7, np.uint8), np.full((1, 2, 3), 9, np.uint8), np.array([0])).tolist()
    [[2, 2, 2]]
    """
    every = rows.shape[0] == rgb_true.shape[0] * rgb_true.shape[1]  # rows from np.flatnonzero: all of them, in order
    # np.take: a third of the time of fancy indexing
    a, b = (rgb.reshape(-1, 3) if every else np.take(rgb.reshape(-1, 3), rows, axis=0) for rgb in (rgb_true, rgb_test))
    if a.dtype == b.dtype == np.uint8:
        return np.abs(a.astype(np.int16) - b)
    a, b = (x.astype(np.float64) if x.dtype == np.uint8 else x.astype(np.float64) * LEVELS for x in (a, b))
    return np.abs(a - b)


def pixel_mask(mask: ArrayLike | None, shape: tuple[int, int], name: str = "mask") -> np.ndarray:
    """Check a boolean ``(H, W)`` pixel mask (``None``: every pixel).

    Examples
    --------
    >>> pixel_mask(None, (1, 2)).tolist()
    [[True, True]]
    """
    if mask is None:
        return np.ones(shape, dtype=bool)
    m = np.asarray(mask)
    if m.shape != shape or m.dtype != bool:
        raise ValidationError(f"{name} must be a boolean array of shape {shape}, got {m.dtype} of shape {m.shape}")
    return m


def _two_images(image_true: ArrayLike, image_test: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The two images' colours as :func:`checked_rgb` gives them, of one shape."""
    a, b = checked_rgb(image_true, "image_true"), checked_rgb(image_test, "image_test")
    if a.shape != b.shape:
        raise ValidationError(f"the images must have the same shape, got {a.shape} and {b.shape}")
    return a, b


def difference_map(image_true: ArrayLike, image_test: ArrayLike) -> np.ndarray:
    """Compute, per pixel, the largest absolute channel difference of two images, in 8-bit levels.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> a = np.zeros((1, 2, 3), np.uint8); b = np.full((1, 2, 3), 0.01)
    >>> sk.difference_map(a, b).round(3).tolist()
    [[2.55, 2.55]]
    """
    a, b = _two_images(image_true, image_test)
    h, w = a.shape[:2]
    return row_max(row_differences(a, b, np.arange(h * w))).reshape(h, w).astype(np.float64)


def difference_metrics(
    image_true: ArrayLike, image_test: ArrayLike, mask: ArrayLike | None = None
) -> DifferenceMetrics:
    """Compare two images over the pixels of ``mask`` (all pixels by default).

    Parameters
    ----------
    image_true, image_test : (H, W, 3) arrays
        The reference and the image tested: ``uint8`` or floats in [0, 1], in any mix
        (see :func:`to_levels`).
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
    a, b = _two_images(image_true, image_test)
    return row_metrics(row_differences(a, b, np.flatnonzero(pixel_mask(mask, a.shape[:2]))))


def row_metrics(diff: np.ndarray) -> DifferenceMetrics:
    """Compute :class:`DifferenceMetrics` from ``(n, 3)`` absolute differences in levels, one row per pixel compared.

    Examples
    --------
    >>> import numpy as np
    >>> row_metrics(np.array([[2.0, 0.0, 0.0], [0.5, 0.5, 0.5]])).within_1
    0.5
    """
    n = int(diff.shape[0])
    if n == 0:
        return DifferenceMetrics(0.0, 0.0, 1.0, 0)
    largest = row_max(diff)  # per pixel
    within = int(np.count_nonzero(largest <= 1.0 + _WITHIN_TOL))
    return DifferenceMetrics(float(largest.max()), float(diff.mean()), within / n, n)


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


def silhouette_mask(*labels: ArrayLike) -> np.ndarray:
    """Find the pixels on an outline: those whose 3x3 neighbourhood mixes different labels.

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


def coverage_agreement(covered_true: ArrayLike, covered_test: ArrayLike) -> float:
    """Compute the fraction of all pixels where both images agree on background vs surface.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> sk.coverage_agreement(np.array([[True, True]]), np.array([[True, False]]))
    0.5
    """
    a, b = np.asarray(covered_true, dtype=bool), np.asarray(covered_test, dtype=bool)
    if a.shape != b.shape or a.ndim != 2:
        raise ValidationError(f"coverage masks must be (H, W) of one shape, got {a.shape} and {b.shape}")
    return float(np.mean(a == b))


def id_agreement(ids_true: ArrayLike, ids_test: ArrayLike, covered: ArrayLike | None = None) -> float:
    """Compute the fraction of ``covered`` pixels (both sides covered) where the cell ids are the same.

    Ids are integers (any negative value is background); without ``covered``, the
    pixels where both id images are non-negative are used. 1.0 when there are none.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> sk.id_agreement(np.array([[0, 1, 2, -1]]), np.array([[0, 1, 3, 5]]))
    0.6666666666666666
    """
    a, b = np.asarray(ids_true), np.asarray(ids_test)
    if a.shape != b.shape or a.ndim != 2:
        raise ValidationError(f"id images must be (H, W) of one shape, got {a.shape} and {b.shape}")
    both = (a >= 0) & (b >= 0) if covered is None else pixel_mask(covered, a.shape, "covered")
    n = int(both.sum())
    return 1.0 if n == 0 else float(np.mean(a[both] == b[both]))
