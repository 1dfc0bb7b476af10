"""Small array helpers shared across shadekit (not public API)."""

from __future__ import annotations

from typing import Any

import numpy as np


def unit_rows(vectors: np.ndarray, lengths: np.ndarray | None = None) -> np.ndarray:
    """Each row divided by its length; a zero row stays zero (no NaN).

    >>> unit_rows(np.array([[3.0, 4.0, 0.0], [0.0, 0.0, 0.0]])).tolist()
    [[0.6, 0.8, 0.0], [0.0, 0.0, 0.0]]
    """
    if lengths is None:
        lengths = np.linalg.norm(vectors, axis=1, keepdims=True)
    return np.divide(vectors, lengths, out=np.zeros_like(vectors), where=lengths > 0)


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
