"""shadekit's kernel cache: whether it is warm, and filling it before a test run (``shadekit warmup``).

numba compiles each kernel the first time it runs and keeps it on disk (:func:`shadekit._jit.cache_dir`);
a CI job that keeps that folder between runs, or runs :func:`warmup` first, never waits for a compile
in its tests.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Any

from .reflection import MODELS
from .shading import SHADINGS


def kernel_cache(modules: Sequence[str] | None = None) -> dict[str, Any]:
    """Report whether shadekit's kernel cache is warm: its folder, and which kernels have a cached entry.

    A kernel counts as cached when its index file in the cache holds at least one compiled
    signature for its current source (numba reads an index of an edited source as empty).
    Kernels inlined into others (``inline="always"``) are never cached on their own and are
    not counted. ``modules`` limits the check to the kernels of those modules.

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
            and obj.targetoptions.get("inline") != "always"
            and (modules is None or name in modules)
        ),
        key=lambda item: item[0],
    )
    cold = [name for name, kernel in kernels if not kernel._cache._cache_file._load_index()]
    return {"folder": str(_jit.cache_dir()), "kernels": len(kernels), "cold": cold, "warm": not cold}


def warmup() -> dict[str, Any]:
    """Compile every shadekit kernel into the on-disk cache, by rendering and shading tiny scenes.

    Renders a small scene (every kind of light) in every shading and reflection model, and
    multisampled, and shades it per cell and per point; returns :func:`kernel_cache` afterwards.

    Examples
    --------
    >>> warmup()["warm"]
    True
    """
    import pyvista as pv

    from .camera import Camera
    from .lights import AmbientLight, AreaLight, DirectionalLight, Headlight, PointLight, SpotLight
    from .material import Material
    from .raster import rasterize, render
    from .scene import Scene
    from .shading import shade_cells, shade_points

    lights = [
        AmbientLight(intensity=0.2),
        DirectionalLight(direction=(1, -1, -1)),
        Headlight(intensity=0.3),
        PointLight(position=(1, 1, 2), attenuation=(1, 0.1, 0.1)),
        SpotLight(position=(0, 2, 2), focal_point=(0, 0, 0), cone_angle=30, exponent=2),
        AreaLight(center=(0, 2, 0), edge1=(0.5, 0, 0), edge2=(0, 0, 0.5), samples=(2, 2)),
    ]
    scene = Scene(
        pv.Sphere(theta_resolution=8, phi_resolution=8),
        Material(specular=0.5, specular_power=10),
        lights,
        window_size=(16, 12),
    )
    inside = Camera(position=(0, 0, 0.3), focal_point=(0, 0, 0), clipping_range=(0.1, 2))  # clips triangles
    rasterize(scene.replace(camera=inside))
    for shading in SHADINGS:
        for model in MODELS:
            render(scene, shading=shading, model=model)
    render(scene, multisamples=2)  # the resolve of the samples
    shade_cells(scene)
    shade_points(scene)
    return kernel_cache()
