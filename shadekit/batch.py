"""Many cross-checks at once, in this process or on any :class:`concurrent.futures.Executor`.

:func:`crosscheck_many` runs :func:`shadekit.crosscheck` over a list of scenes (Scene
objects or TOML scene files) and returns the reports in the order of the scenes. Without
an executor it runs them one after the other in this process; with one, each scene is one
task, so the same call runs on a local process pool or on a cluster::

    from concurrent.futures import ProcessPoolExecutor
    import multiprocessing
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        reports = sk.crosscheck_many(scene_files, executor=pool)

    from dask.distributed import Client            # a dask cluster: its executor is one too
    with Client("scheduler:8786") as client:
        reports = sk.crosscheck_many(scene_files, executor=client.get_executor())

Scenes and reports travel by pickle (a Scene pickles with its meshes); a scene file is
sent as its path and read by the worker, which then needs the file too (on a cluster,
a shared file system). Start worker processes with ``"spawn"`` (or ``"forkserver"``): a
forked copy of a process whose VTK context already started can hang. Each worker compiles
nothing when shadekit's kernel cache is warm (``shadekit warmup``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Executor, as_completed
from pathlib import Path
from typing import Any, TypeVar

from .crosscheck import crosscheck
from .errors import ValidationError
from .report import CrossCheckReport
from .scene import Scene
from .shading import SHADINGS

#: A scene for :func:`crosscheck_many`: a Scene, or the path of a TOML scene file.
SceneOrFile = Scene | str | Path
T = TypeVar("T")
R = TypeVar("R")


def run_tasks(
    task: Callable[[T], R],
    items: Sequence[T],
    executor: Executor | None = None,
    on_done: Callable[[int, R], None] | None = None,
) -> list[R]:
    """Call ``task`` on every item, in this process or on ``executor``; the results in the order of ``items``.

    ``on_done(i, result)`` is called in this process as each task finishes (in the order
    they finish), for a progress bar. The first task to raise cancels the tasks not yet
    started and raises its error.

    Examples
    --------
    >>> run_tasks(abs, [-2, 3, -4])
    [2, 3, 4]
    """
    if executor is None:
        results = []
        for i, item in enumerate(items):
            results.append(task(item))
            if on_done is not None:
                on_done(i, results[-1])
        return results
    futures = {executor.submit(task, item): i for i, item in enumerate(items)}
    out: dict[int, R] = {}
    try:
        for future in as_completed(futures):
            i = futures[future]
            out[i] = future.result()
            if on_done is not None:
                on_done(i, out[i])
    finally:
        for future in futures:
            future.cancel()
    return [out[i] for i in range(len(items))]


class _CrossCheck:
    """One task of :func:`crosscheck_many`: a scene (or its file) in, its report out (picklable)."""

    def __init__(self, shadings: tuple[str, ...]) -> None:
        self.shadings = shadings

    def __call__(self, scene: SceneOrFile) -> CrossCheckReport:
        if not isinstance(scene, Scene):
            from .io import read_scene

            scene = read_scene(scene)
        return crosscheck(scene, shadings=self.shadings)


def crosscheck_many(
    scenes: Iterable[SceneOrFile],
    executor: Executor | None = None,
    shadings: str | Iterable[str] = SHADINGS,
    on_done: Callable[[int, CrossCheckReport], None] | None = None,
) -> list[CrossCheckReport]:
    """Cross-check many scenes against VTK, in this process or on any ``concurrent.futures.Executor``.

    Parameters
    ----------
    scenes : iterable of Scene, str or Path
        Scenes, or TOML scene files (read by the worker that checks them).
    executor : concurrent.futures.Executor, optional
        Where to run: ``None`` runs the scenes one after the other in this process; a
        ``ProcessPoolExecutor`` (started with ``"spawn"``) runs them in parallel on this
        machine, and a dask.distributed client's ``client.get_executor()`` on a cluster.
    shadings : sequence of {"flat", "gouraud", "phong"}
        The shadings to check in every scene.
    on_done : callable, optional
        ``on_done(index, report)``, called in this process as each scene finishes.

    Returns
    -------
    list of CrossCheckReport
        One per scene, in the order of ``scenes``.

    Examples
    --------
    >>> import shadekit as sk
    >>> scenes = [sk.default_scene(window_size=(64, 48)), sk.DEFAULT_SCENE]
    >>> reports = sk.crosscheck_many(scenes, shadings=("flat",))
    >>> [r.scene["window_size"] for r in reports], all(r.passed for r in reports)
    ([[64, 48], [400, 300]], True)
    """
    from .crosscheck import _shadings

    items: list[Any] = list(scenes)
    for i, scene in enumerate(items):
        if not isinstance(scene, (Scene, str, Path)):
            raise ValidationError(
                f"scenes[{i}] must be a shadekit Scene or the path of a scene file, got {type(scene).__name__}"
            )
    return run_tasks(_CrossCheck(_shadings(shadings)), items, executor, on_done)
