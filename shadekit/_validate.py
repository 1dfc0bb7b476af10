"""Validation helpers shared by the user-facing classes (not public API)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._arrays import power_of_two_scale
from .errors import ValidationError


def float_array(name: str, value: Any, shape: tuple[int | None, ...] | None = None) -> np.ndarray:
    """Return ``value`` as a float64 array of ``shape``, not yet checked to be finite.

    ``None`` in ``shape`` accepts any length along that axis. For callers that check
    finiteness more cheaply themselves (inside a compiled kernel); others use
    :func:`finite_array`.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"{name} must be numeric, got {short(value)}") from None
    if shape is not None:
        ok = arr.ndim == len(shape) and all(s is None or s == a for s, a in zip(shape, arr.shape))
        if not ok:
            raise ValidationError(f"{name} must have shape {_shape_text(shape)}, got shape {arr.shape}")
    return arr


def finite_array(name: str, value: Any, shape: tuple[int | None, ...] | None = None) -> np.ndarray:
    """Return ``value`` as a float64 array, checking that it is finite and of ``shape``.

    ``None`` in ``shape`` accepts any length along that axis.
    """
    arr = float_array(name, value, shape)
    if not np.all(np.isfinite(arr)):
        raise ValidationError(f"{name} must be finite (no NaN or inf), got {short(value)}")
    return arr


def vector3(name: str, value: Any) -> tuple[float, float, float]:
    """A finite 3-vector as a tuple of floats."""
    arr = finite_array(name, value, (3,))
    return (float(arr[0]), float(arr[1]), float(arr[2]))


def unit_vector3(name: str, value: Any) -> tuple[float, float, float]:
    """A finite 3-vector of length > 1e-12, normalised to unit length.

    A vector already of unit length (to within rounding) is kept bit for bit, so that
    normalising is idempotent and round trips through VTK are exact. The length is taken
    of the vector scaled by a power of two (see :func:`power_of_two_scale`), so that
    components up to the largest float do not overflow it (nor underflow) and ordinary
    vectors give the same bits as without scaling.

    >>> unit_vector3("direction", (1e200, 0, 0)), unit_vector3("direction", (3, 4, 0))
    ((1.0, 0.0, 0.0), (0.6, 0.8, 0.0))
    """
    arr = finite_array(name, value, (3,))
    scale = float(power_of_two_scale(arr))
    scaled = arr / scale
    length = float(np.linalg.norm(scaled))
    if not length * scale > 1e-12:
        raise ValidationError(f"{name} must be a non-zero 3-vector (length > 1e-12), got {short(value)}")
    if abs(length * scale - 1.0) > 4 * np.finfo(np.float64).eps:
        arr = scaled / length
    return (float(arr[0]), float(arr[1]), float(arr[2]))


def distinct_points(owner: str, position: tuple[float, float, float], focal_point: tuple[float, float, float]) -> None:
    """Refuse a ``position`` and ``focal_point`` of ``owner`` that differ by no more than rounding.

    The test is relative to the coordinates: a tiny scene (a mesh of size 1e-13) keeps its
    directions, points that differ only in their last bits have none.

    >>> distinct_points("Camera", (0, 0, 1e-13), (0, 0, 0))
    >>> distinct_points("Camera", (1e6, 0, 0), (1e6 + 1e-10, 0, 0))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    shadekit.errors.ValidationError: Camera position and focal_point must differ by more than rounding, ...
    """
    gap = np.abs(np.subtract(position, focal_point)).max()
    if gap > 8 * np.finfo(np.float64).eps * np.abs([position, focal_point]).max():
        return
    if gap == 0:
        raise ValidationError(f"{owner} position and focal_point must differ, both are {short(position)}")
    raise ValidationError(
        f"{owner} position and focal_point must differ by more than rounding, "
        f"got position {short(position)} and focal_point {short(focal_point)}"
    )


def rgb(name: str, value: Any) -> tuple[float, float, float]:
    """A colour: an RGB triple of floats in [0, 1], a colour name or hex string, or a ``pyvista.Color``.

    >>> rgb("color", "red"), rgb("color", (0, 0.5, 1))
    ((1.0, 0.0, 0.0), (0.0, 0.5, 1.0))
    """
    what = f"{name} must be an RGB triple of floats in [0, 1] or a colour name or hex string PyVista knows"
    if isinstance(value, str) or (hasattr(value, "float_rgb") and not isinstance(value, (tuple, list, np.ndarray))):
        import pyvista

        try:
            value = pyvista.Color(value).float_rgb
        except ValueError:
            raise ValidationError(f"{what}, got {value!r}") from None
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"{what}, got {short(value)}") from None
    if arr.shape != (3,) or not np.all(np.isfinite(arr)) or isinstance(value, bool):
        raise ValidationError(f"{what}, got {short(value)}")
    if np.any(arr < 0) or np.any(arr > 1):
        hint = " (divide 0-255 values by 255)" if np.all(arr >= 0) and np.any(arr > 1) else ""
        raise ValidationError(f"{name} must be an RGB triple with values in [0, 1]{hint}, got {short(value)}")
    return (float(arr[0]), float(arr[1]), float(arr[2]))


def coefficient(name: str, value: Any) -> float | tuple[float, float, float]:
    """A reflection coefficient: a scalar or an RGB triple, finite and >= 0."""
    what = f"{name} must be a finite value >= 0 (a scalar or an RGB triple), got {short(value)}"
    if _is_bool(value):
        raise ValidationError(what)
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(what) from None
    if arr.shape not in ((), (3,)) or not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise ValidationError(what)
    if arr.shape == ():
        return float(arr)
    return (float(arr[0]), float(arr[1]), float(arr[2]))


def positive(name: str, value: Any) -> float:
    """A finite scalar > 0."""
    try:
        v = _scalar(value)
    except (TypeError, ValueError):
        raise ValidationError(f"{name} must be a finite number > 0, got {short(value)}") from None
    if not (np.isfinite(v) and v > 0):
        raise ValidationError(f"{name} must be a finite number > 0, got {short(value)}")
    return v


def non_negative(name: str, value: Any) -> float:
    """A finite scalar >= 0."""
    try:
        v = _scalar(value)
    except (TypeError, ValueError):
        raise ValidationError(f"{name} must be a finite number >= 0, got {short(value)}") from None
    if not (np.isfinite(v) and v >= 0):
        raise ValidationError(f"{name} must be a finite number >= 0, got {short(value)}")
    return v


#: The largest window side, in pixels, that a Scene, the rasterizer and VTK's bridge accept.
MAX_WINDOW_SIDE = 16384


def is_integer(value: Any) -> bool:
    """True for Python and numpy integers, False for booleans (which Python counts as integers)."""
    return isinstance(value, (int, np.integer)) and not _is_bool(value)


def integer(name: str, value: Any, low: int | None = None, high: int | None = None) -> int:
    """An integer in ``low..high`` (either bound may be open), as a Python ``int``.

    >>> integer("n", 3, 1, 8)
    3
    """
    if not is_integer(value) or (low is not None and value < low) or (high is not None and value > high):
        if high is None:
            what = "an integer" if low is None else f"an integer >= {low}"
        else:
            what = f"an integer in {low}..{high}" if low is not None else f"an integer <= {high}"
        raise ValidationError(f"{name} must be {what}, got {short(value)}")
    return int(value)


def window_size(name: str, value: Any, max_side: int = MAX_WINDOW_SIDE) -> tuple[int, int]:
    """An image size ``(width, height)``: two integers in 1..``max_side`` (a window: :data:`MAX_WINDOW_SIDE`)."""
    size = tuple(value) if isinstance(value, (tuple, list, np.ndarray)) else ()
    if not (len(size) == 2 and all(is_integer(s) and 0 < s <= max_side for s in size)):
        raise ValidationError(f"{name} must be (width, height), two integers in 1..{max_side}, got {short(value)}")
    return (int(size[0]), int(size[1]))


def choice(name: str, value: Any, options: Any) -> str:
    """One of a fixed set of strings (``options``: any iterable of them, a dict's keys included)."""
    if not isinstance(value, str) or value not in options:
        raise ValidationError(f"{name} must be one of {', '.join(map(repr, options))}; got {short(value)}")
    return value


def _scalar(value: Any) -> float:
    """``float(value)`` for a real number; TypeError for booleans, strings, sequences and None."""
    if _is_bool(value) or isinstance(value, str) or np.ndim(value) != 0:
        raise TypeError(value)
    return float(value)


def _is_bool(value: Any) -> bool:
    return isinstance(value, (bool, np.bool_))


def _shape_text(shape: tuple[int | None, ...]) -> str:
    """``(3,)``, ``(N, 3)``: a shape as numpy prints it, ``N`` for any length."""
    dims = ["N" if s is None else str(s) for s in shape]
    return "(" + ", ".join(dims) + ("," if len(dims) == 1 else "") + ")"


def short(value: Any) -> str:
    """A value for an error message: numpy arrays and scalars as plain Python, at most 80 characters."""
    if isinstance(value, (np.ndarray, np.generic)):
        value = value.tolist()
    text = repr(value)
    return text if len(text) < 80 else text[:77] + "..."
