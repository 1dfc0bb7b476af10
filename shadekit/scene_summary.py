"""What a report says about the scene it checked: a summary of it."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

from .scene import Scene


def scene_summary(scene: Scene) -> dict[str, Any]:
    """A JSON-ready summary of a scene for a report: window, background, camera, meshes and lights.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene_summary(sk.Scene(pv.Sphere(), window_size=(64, 48)))["window_size"]
    [64, 48]
    """

    def plain(x: Any) -> Any:
        if isinstance(x, (tuple, list)):
            return [plain(i) for i in x]
        return x

    lights = [
        dict({"type": type(lt).__name__}, **{k: plain(val) for k, val in asdict(lt).items()}) for lt in scene.lights
    ]
    meshes = [
        {
            "points": int(a.mesh.n_points),
            "cells": int(a.mesh.n_cells),
            "scalars": a.scalars is not None,
            "material": {k: plain(val) for k, val in asdict(a.material).items()},
        }
        for a in scene.actors
    ]
    return {
        "window_size": list(scene.window_size),
        "background": list(scene.background),
        "camera": {k: plain(val) for k, val in asdict(scene.camera).items()},
        "meshes": meshes,
        "lights": lights,
    }
