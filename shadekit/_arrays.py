"""Small array helpers shared across shadekit (not public API)."""

from __future__ import annotations

from typing import Any

import numpy as np


def unit_rows(vectors: np.ndarray, lengths: np.ndarray | None = None) -> np.ndarray:
    """Each row divided by its length; a zero row stays zero (no NaN).

    Without ``lengths``, each row is first divided by a power of two near its largest
    component (exact, so ordinary rows give the same bits), so that rows with components
    beyond 1e154, whose squares overflow, still come out of unit length.

    >>> unit_rows(np.array([[3.0, 4.0, 0.0], [0.0, 0.0, 0.0], [1e200, 0.0, 0.0]])).tolist()
    [[0.6, 0.8, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
    """
    if lengths is None:
        vectors = vectors / power_of_two_scale(vectors, axis=1)
        lengths = np.linalg.norm(vectors, axis=1, keepdims=True)
    return np.divide(vectors, lengths, out=np.zeros_like(vectors), where=lengths > 0)


def power_of_two_scale(values: np.ndarray, axis: int | None = None) -> np.ndarray:
    """The power of two at or just below the largest ``|value|`` (along ``axis``), 1 where all are 0.

    Dividing by it is exact, so a length taken of the scaled values and scaled back is the
    length of the values themselves, bit for bit, but cannot overflow or underflow.

    >>> power_of_two_scale(np.array([[3.0, -5.0, 0.0], [0.0, 0.0, 0.0]]), axis=1).tolist()
    [[4.0], [1.0]]
    """
    largest = np.max(np.abs(values), axis=axis, keepdims=axis is not None)
    _, exponent = np.frexp(largest)
    return np.where(largest > 0, np.ldexp(1.0, exponent - 1), 1.0)


def frozen(arr: Any) -> np.ndarray:
    """A read-only copy of ``arr`` (``arr`` itself when it already is one).

    >>> frozen([1, 2]).flags.writeable
    False
    """
    arr = np.asarray(arr)
    if not arr.flags.writeable and arr.base is None:
        return arr
    arr = np.array(arr, copy=True)
    arr.flags.writeable = False
    return arr
