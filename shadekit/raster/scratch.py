"""Scratch memory of the rasterizer: buffers a frame works in and drops, kept per thread for the next frame.

A frame of a million triangles at 1920 x 1080 works in some 100 MB of buffers that live
only while it is drawn: the depth, code and mesh buffers, the bin entries of its
triangles, and the projection of its first mesh (one mesh's, so that a scene of many meshes
keeps no more). Fresh from the allocator each frame, their pages are faulted in and zeroed by
the operating system every time, which cost a quarter of such a frame (80 ms against 60
ms with the pages kept). :func:`scratch` hands out the same memory again to the next
frame of the thread, and keeps at most :data:`MAX_KEPT_BYTES` per buffer, so that one
huge render does not hold its memory afterwards. Nothing that leaves a render is ever
scratch memory. A buffer written only in part (``sparse``) is an anonymous memory mapping
(the process's own: a forked child copies what it writes),
whose pages the system gives only as they are first written: setup writes only the start
of each chunk's rows of bin entries, and numpy, which asks for huge pages, would have all
of them zeroed (640 MiB resident instead of 10 MiB for the entries of 10 million
triangles); the others are numpy's, whose huge pages suit the random writes of a depth test.
"""

from __future__ import annotations

import threading

import numpy as np

from .._arrays import private_mapping

#: The largest buffer kept for the next frame (larger ones are allocated each time and let go).
MAX_KEPT_BYTES = 256 * 2**20

_kept = threading.local()


def scratch(name: str, shape: tuple[int, ...], dtype: type | np.dtype, sparse: bool = False) -> np.ndarray:
    """An uninitialized array for work that ends before this thread asks for ``name`` again.

    The memory is the last one handed out under ``name`` in this thread when it is large
    enough, else new (and kept, up to :data:`MAX_KEPT_BYTES`): a memory mapping when
    ``sparse`` (the work writes only parts of it), else numpy's.

    Examples
    --------
    >>> a = scratch("example", (2, 3), np.int32)
    >>> b = scratch("example", (3,), np.float32)  # the same memory, when a's work is done
    >>> a.shape, b.shape, np.shares_memory(a, b)
    ((2, 3), (3,), True)
    """
    dtype = np.dtype(dtype)
    nbytes = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
    buffers = getattr(_kept, "buffers", None)
    if buffers is None:
        buffers = _kept.buffers = {}
    held = buffers.get(name)
    if held is None or held.nbytes < nbytes:
        size = max(nbytes, 1)
        held = np.frombuffer(private_mapping(size), np.uint8) if sparse else np.empty(size, np.uint8)
        if nbytes <= MAX_KEPT_BYTES:
            buffers[name] = held
        else:
            buffers.pop(name, None)
    return held[:nbytes].view(dtype).reshape(shape)


def kept_bytes() -> int:
    """The bytes of scratch memory this thread keeps for its next frame.

    Examples
    --------
    >>> kept_bytes() >= 0
    True
    """
    return sum(held.nbytes for held in getattr(_kept, "buffers", {}).values())
