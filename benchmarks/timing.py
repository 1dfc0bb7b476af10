"""Timing shared by the benchmark scripts (imported as ``timing``: a script's own folder is on ``sys.path``)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from typing import Any


def interleaved(fns: Sequence[Callable[[], object]], repeats: int, best: bool = False) -> list[Any]:
    """Median wall time of each of ``fns``, run in turn ``repeats`` times (so that a busy machine slows all alike).

    With ``best``, each is a ``(median, best)`` pair.
    """
    times: list[list[float]] = [[] for _ in fns]
    for _ in range(repeats):
        for fn, out in zip(fns, times):
            t0 = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t0)
    return [(statistics.median(t), min(t)) if best else statistics.median(t) for t in times]


def timed_run(
    cmd: Sequence[str], env: dict[str, str] | None = None, ok: tuple[int, ...] = (0,), cwd: Any = None
) -> float:
    """Wall time of a child process ``cmd`` (its exit status must be one of ``ok``; else the benchmark stops)."""
    import subprocess

    t0 = time.perf_counter()
    done = subprocess.run(list(cmd), env=env, cwd=cwd, capture_output=True, text=True, timeout=900)
    seconds = time.perf_counter() - t0
    if done.returncode not in ok:
        raise SystemExit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stdout[-2000:]}\n{done.stderr[-3000:]}")
    return seconds
