"""Small array helpers shared across shadekit (not public API)."""

from __future__ import annotations

import mmap
from typing import Any

import numpy as np


def row_dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.sum(a * b, axis=1)`` of ``(N, k)`` arrays, the same bits, without numpy's reduce over short rows.

    numpy adds fewer than 8 terms of a row in order, one after the other; so does this,
    column by column, four times faster for ``k = 3``.

    >>> row_dot(np.array([[1.0, 2.0, 3.0]]), np.array([[4.0, 5.0, 6.0]])).tolist()
    [32.0]
    """
    if a.ndim != 2 or a.shape[1] >= 8:
        return np.sum(a * b, axis=1)
    out = a[:, 0] * b[:, 0]
    for c in range(1, a.shape[1]):
        out += a[:, c] * b[:, c]
    return out


def row_norm(vectors: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(vectors, axis=1)``, the same bits (see :func:`row_dot`).

    >>> row_norm(np.array([[3.0, 4.0]])).tolist()
    [5.0]
    """
    return np.sqrt(row_dot(vectors, vectors))


def row_max(values: np.ndarray) -> np.ndarray:
    """``values.max(axis=1)`` of an ``(N, k)`` array (``k >= 1``), the same values, column by column.

    numpy's reduce over rows of a few values is several times slower than ``np.maximum``
    of whole columns; NaN propagates as in both.

    >>> row_max(np.array([[1.0, 5.0, 2.0], [-1.0, -3.0, -2.0]])).tolist()
    [5.0, -1.0]
    """
    largest = values[:, 0].copy()
    for c in range(1, values.shape[1]):
        np.maximum(largest, values[:, c], out=largest)
    return largest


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
        lengths = row_norm(vectors)[:, None]
    return np.divide(vectors, lengths, out=np.zeros_like(vectors), where=lengths > 0)


def power_of_two_scale(values: np.ndarray, axis: int | None = None) -> np.ndarray:
    """The power of two at or just below the largest ``|value|`` (along ``axis``), 1 where all are 0.

    Dividing by it is exact, so a length taken of the scaled values and scaled back is the
    length of the values themselves, bit for bit, but cannot overflow or underflow.

    >>> power_of_two_scale(np.array([[3.0, -5.0, 0.0], [0.0, 0.0, 0.0]]), axis=1).tolist()
    [[4.0], [1.0]]
    """
    magnitude = np.abs(values)
    if axis == 1 and magnitude.ndim == 2 and magnitude.shape[1] > 0:
        largest = row_max(magnitude)[:, None]
    else:
        largest = np.max(magnitude, axis=axis, keepdims=axis is not None)
    _, exponent = np.frexp(largest)
    return np.where(largest > 0, np.ldexp(1.0, exponent - 1), 1.0)


def filled(shape: tuple[int, ...], row: Any, dtype: Any) -> np.ndarray:
    """A new C-contiguous array of ``shape`` whose every last-axis row is ``row`` (a background colour, say).

    ``out[:] = row`` broadcasts a 3-element row element by element, 30x slower than
    copying memory; here the row is written once and the filled part copied onto the rest,
    doubling each time.

    >>> filled((2, 2, 3), (1, 2, 3), np.uint8)[1, 1].tolist()
    [1, 2, 3]
    """
    out = np.empty(shape, dtype)
    flat = out.reshape(-1)
    values = np.asarray(row, dtype).reshape(-1)
    if flat.size == 0:
        return out
    if values.size != shape[-1]:
        raise ValueError(f"a row of {values.size} values cannot fill rows of {shape[-1]}")
    flat[: values.size] = values
    done = values.size
    while done < flat.size:
        step = min(done, flat.size - done)
        flat[done : done + step] = flat[:step]
        done += step
    return out


def private_mapping(nbytes: int) -> mmap.mmap:
    """Zeroed anonymous memory of this process alone (``MAP_PRIVATE``: a forked child gets its own copy on write).

    For memory written only in part: the system gives its pages as they are first written,
    and is asked for small ones (no transparent huge pages, where it takes the advice; a
    system that makes huge pages of every mapping would zero 2 MiB at each first write).

    >>> len(private_mapping(10))
    10
    """
    if hasattr(mmap, "MAP_PRIVATE"):
        memory = mmap.mmap(-1, nbytes, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
    else:  # pragma: no cover - Windows: an anonymous mapping is the process's own (there is no fork)
        memory = mmap.mmap(-1, nbytes)
    if hasattr(mmap, "MADV_NOHUGEPAGE"):
        try:
            memory.madvise(mmap.MADV_NOHUGEPAGE)
        except OSError:  # a system without transparent huge pages: small pages already
            pass
    return memory


def zeros_on_demand(shape: tuple[int, ...], dtype: Any = np.float64) -> np.ndarray:
    """A new zeroed C-contiguous array whose memory the system gives in small pages, as they are first written.

    An image a mesh covers in part is written only under the mesh. numpy's ``zeros`` asks
    for huge pages beyond 4 MiB, and the system then zeroes 2 MiB at each first write: a
    1920 x 1080 float64 image under a sphere took 5 ms to compose, against 3 ms in small
    pages (0.5 ms into memory already there).

    >>> image = zeros_on_demand((4, 6, 3))
    >>> image.shape, image.dtype, float(image.max()), image.flags.writeable
    ((4, 6, 3), dtype('float64'), 0.0, True)
    """
    dtype = np.dtype(dtype)
    nbytes = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
    if nbytes == 0:
        return np.zeros(shape, dtype)
    return np.frombuffer(private_mapping(nbytes), dtype).reshape(shape)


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
