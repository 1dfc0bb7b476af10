"""shadekit's kernel cache: whether it is warm, and filling it before a test run (``shadekit warmup``).

numba compiles each kernel the first time it runs and keeps it on disk (:func:`shadekit._jit.cache_dir`);
a CI job that keeps that folder between runs, or runs :func:`warmup` first, never waits for a compile
in its tests. On a cold cache, :func:`compiling_beside` compiles the reflection model's kernels in a
child process while this one compiles the rasterizer's (numba compiles on one core; the cache's
per-kernel locks, :mod:`shadekit._jit`, let each process read what the other wrote).
"""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from .reflection import MODELS
from .shading import SHADINGS


def kernel_cache(modules: Sequence[str] | None = None) -> dict[str, Any]:
    """Report whether shadekit's kernel cache is warm: its folder, and which kernels have a cached entry.

    A kernel counts as cached when its index file in the cache holds at least one compiled
    signature for its current source (numba reads an index of an edited source as empty).
    Only the kernels that Python calls are counted: one that only other kernels call
    (:func:`shadekit._jit.is_inner`) is compiled into their cache entries and has none of
    its own. ``modules`` limits the check to the kernels of those modules.

    Examples
    --------
    >>> cache = kernel_cache()
    >>> sorted(cache), cache["kernels"] > 10
    (['cold', 'folder', 'kernels', 'warm'], True)
    """
    from numba.core.registry import CPUDispatcher

    from . import _jit, raster, reflection  # noqa: F401 (every kernel module loaded)

    kernels: list[tuple[str, Any]] = sorted(
        (
            (f"{obj.py_func.__module__}.{obj.py_func.__qualname__}", obj)
            for name, module in list(sys.modules.items())
            if (name == "shadekit" or name.startswith("shadekit.")) and module is not None
            for obj in vars(module).values()
            if isinstance(obj, CPUDispatcher)
            and obj.py_func.__module__ == name
            and not _jit.is_inner(obj)
            and (modules is None or name in modules)
        ),
        key=lambda item: item[0],
    )
    cold = [name for name, kernel in kernels if not kernel._cache._cache_file._load_index()]
    return {"folder": str(_jit.cache_dir()), "kernels": len(kernels), "cold": cold, "warm": not cold}


def _scene() -> Any:
    """A small scene with every kind of light, whose renders use every kernel."""
    import pyvista as pv

    from .lights import AmbientLight, AreaLight, DirectionalLight, Headlight, PointLight, SpotLight
    from .material import Material
    from .scene import Scene

    lights = [
        AmbientLight(intensity=0.2),
        DirectionalLight(direction=(1, -1, -1)),
        Headlight(intensity=0.3),
        PointLight(position=(1, 1, 2), attenuation=(1, 0.1, 0.1)),
        SpotLight(position=(0, 2, 2), focal_point=(0, 0, 0), cone_angle=30, exponent=2),
        AreaLight(center=(0, 2, 0), edge1=(0.5, 0, 0), edge2=(0, 0, 0.5), samples=(2, 2)),
    ]
    return Scene(
        pv.Sphere(theta_resolution=8, phi_resolution=8),
        Material(specular=0.5, specular_power=10),
        lights,
        window_size=(16, 12),
    )


def _warm_reflection() -> None:
    """Compile the reflection model's kernels (per cell and per point, as every shading calls them)."""
    from .shading import shade_cells, shade_points

    scene = _scene()
    shade_cells(scene)
    shade_points(scene)


def _warm_shaders() -> None:
    """Compile the reflection model's and the shaders' kernels without the rasterizer's setup and scan.

    The fragments come from the reference rasterizer (plain Python; of the fast rasterizer's
    kernels it runs only the bounds of the points, for their vertex buffer), and are shaded
    in every shading and composed into an image, with the kernels and argument types of
    :func:`~shadekit.render`.
    """
    import numpy as np

    from .raster import GBuffer, rasterize_reference, shade
    from .raster.shaders import compose

    scene = _scene()
    width, height = scene.window_size
    gbuffer = GBuffer((width, height), rasterize_reference(scene), tuple(a.surface() for a in scene.actors))
    for shading in SHADINGS:
        rgb, _ = shade(gbuffer, scene, shading, "vtk")
        compose(gbuffer.fragments.index, rgb, np.zeros((width * height, 3)))


def _warm_beside() -> None:
    """The child of :func:`compiling_beside`: the reflection model's and the shaders' kernels, then every shading's render.

    The parent compiles the rasterizer's kernels first and reaches the shaders' last. This
    process compiles the reflection model's, then the shaders' (:func:`_warm_shaders`),
    before the parent needs them. The renders come last: the child then reads the kernels
    the parent has written and compiles those the parent has not reached yet (the
    per-kernel locks let one process compile each).
    """
    from .raster import render

    _warm_reflection()
    _warm_shaders()
    scene = _scene()
    for shading in SHADINGS:
        render(scene, shading=shading, model="vtk")


@contextmanager
def compiling_beside(cold: bool) -> Iterator[None]:
    """While inside, and only when ``cold``, a child process compiles the reflection model's kernels, then the shaders'.

    This process meanwhile compiles the rasterizer's (a cross-check rasterizes first); when
    it reaches a kernel the child is compiling it waits for the child's lock on it and reads
    it from the cache (:func:`_warm_beside`). The child is stopped on leaving (its cache
    entries are written atomically).

    Examples
    --------
    >>> with compiling_beside(cold=False):  # a warm cache: no child
    ...     pass
    """
    child = None
    if cold:
        child = subprocess.Popen(
            [sys.executable, "-c", "from shadekit.kernel_cache import _warm_beside; _warm_beside()"],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    try:
        yield
    finally:
        if child is not None:
            child.terminate()
            child.wait()


def warmup() -> dict[str, Any]:
    """Compile every shadekit kernel into the on-disk cache, by rendering and shading tiny scenes.

    Renders a small scene (every kind of light) in every shading and reflection model, and
    multisampled, and shades it per cell and per point (the reflection model's kernels in a child process
    meanwhile, :func:`compiling_beside`); returns :func:`kernel_cache` afterwards.

    Examples
    --------
    >>> warmup()["warm"]
    True
    """
    from .camera import Camera
    from .raster import rasterize, render

    scene = _scene()
    with compiling_beside(cold=not kernel_cache()["warm"]):
        inside = Camera(position=(0, 0, 0.3), focal_point=(0, 0, 0), clipping_range=(0.1, 2))  # clips triangles
        rasterize(scene.replace(camera=inside))
        for shading in SHADINGS:
            for model in MODELS:
                render(scene, shading=shading, model=model)
        render(scene, multisamples=2)  # the resolve of the samples
        _warm_reflection()
    return kernel_cache()
