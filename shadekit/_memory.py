"""Memory checks before big allocations: work the machine cannot hold is refused up front (not public API).

Linux overcommits: a too large ``numpy`` buffer is not refused when it is made but gets
the process killed when it is filled. So every step whose memory grows with the input
(a window's pixels, a mesh's triangles, a PNG's rows) asks first, with a count of its
own peak measured on the real code, and is refused with the GiB it needs and the GiB
the system has.
"""

from __future__ import annotations

import os

from .errors import ShadekitError, ValidationError


def available_memory() -> int | None:
    """Bytes the system can still hand out (Linux ``MemAvailable``), or ``None`` where unknown.

    Examples
    --------
    >>> have = available_memory()
    >>> have is None or have > 0
    True
    """
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None


def ensure_memory(
    what: str,
    need: int,
    advice: str = "use a smaller window_size or supersample",
    error: type[ShadekitError] = ValidationError,
) -> None:
    """Refuse, before allocating, work that needs more memory than the system has available.

    Parameters
    ----------
    what : str
        The work, as the message names it ("rendering 4096x4096 samples").
    need : int
        Its peak in bytes.
    advice : str
        What the user can do instead.
    error : ShadekitError subclass
        The error raised (``ValidationError`` for sizes, ``MeshError`` for meshes).

    Examples
    --------
    >>> ensure_memory("a small frame", 1000)
    >>> ensure_memory("a frame of 2**62 bytes", 2**62)
    Traceback (most recent call last):
    ...
    shadekit.errors.ValidationError: a frame of 2**62 bytes needs 4294967296.0 GiB of memory, ...
    """
    have = available_memory()
    if have is not None and need > have:
        raise error(
            f"{what} needs {need / 2**30:.1f} GiB of memory, but only {have / 2**30:.1f} GiB is available: {advice}"
        )
