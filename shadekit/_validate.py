"""Validation helpers shared by the user-facing classes (not public API)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import ValidationError


def finite_array(name: str, value: Any, shape: tuple[int | None, ...] | None = None) -> np.ndarray:
    """Return ``value`` as a float64 array, checking that it is finite and of ``shape``.

    ``None`` in ``shape`` accepts any length along that axis.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"{name} must be numeric, got {value!r}") from None
    if shape is not None:
        ok = arr.ndim == len(shape) and all(s is None or s == a for s, a in zip(shape, arr.shape))
        if not ok:
            want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
            raise ValidationError(f"{name} must have shape {want}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValidationError(f"{name} must be finite (no NaN or inf), got {_short(value)}")
    return arr


def vector3(name: str, value: Any) -> tuple[float, float, float]:
    """A finite 3-vector as a tuple of floats."""
    arr = finite_array(name, value, (3,))
    return (float(arr[0]), float(arr[1]), float(arr[2]))


def unit_vector3(name: str, value: Any) -> tuple[float, float, float]:
    """A finite, non-zero 3-vector, normalised to unit length."""
    arr = finite_array(name, value, (3,))
    length = float(np.linalg.norm(arr))
    if not length > 1e-12:
        raise ValidationError(f"{name} must be a non-zero 3-vector, got {_short(value)}")
    arr = arr / length
    return (float(arr[0]), float(arr[1]), float(arr[2]))


def rgb(name: str, value: Any) -> tuple[float, float, float]:
    """A colour: an RGB triple of floats in [0, 1], or anything ``pyvista.Color`` accepts."""
    if isinstance(value, str) or (hasattr(value, "float_rgb") and not isinstance(value, (tuple, list, np.ndarray))):
        import pyvista

        try:
            value = pyvista.Color(value).float_rgb
        except ValueError:
            raise ValidationError(
                f"{name} must be an RGB triple in [0, 1] or a colour name PyVista knows, got {value!r}"
            ) from None
    arr = finite_array(name, value, (3,))
    if np.any(arr < 0) or np.any(arr > 1):
        raise ValidationError(f"{name} must be an RGB triple with values in [0, 1], got {_short(value)}")
    return (float(arr[0]), float(arr[1]), float(arr[2]))


def coefficient(name: str, value: Any) -> float | tuple[float, float, float]:
    """A reflection coefficient: a scalar or an RGB triple, finite and >= 0."""
    what = f"{name} must be a finite value >= 0 (a scalar or an RGB triple), got {_short(value)}"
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
        v = float(value)
    except (TypeError, ValueError):
        raise ValidationError(f"{name} must be a finite number > 0, got {value!r}") from None
    if not (np.isfinite(v) and v > 0):
        raise ValidationError(f"{name} must be a finite number > 0, got {value!r}")
    return v


def non_negative(name: str, value: Any) -> float:
    """A finite scalar >= 0."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValidationError(f"{name} must be a finite number >= 0, got {value!r}") from None
    if not (np.isfinite(v) and v >= 0):
        raise ValidationError(f"{name} must be a finite number >= 0, got {value!r}")
    return v


def choice(name: str, value: Any, options: tuple[str, ...]) -> str:
    """One of a fixed set of strings."""
    if value not in options:
        raise ValidationError(f"{name} must be one of {', '.join(map(repr, options))}; got {value!r}")
    return value


def _short(value: Any) -> str:
    text = repr(value.tolist() if isinstance(value, np.ndarray) else value)
    return text if len(text) < 80 else text[:77] + "..."
