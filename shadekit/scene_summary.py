"""What a report says about the scene it checked: a summary of it, and float32 far from the origin."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

import numpy as np

from .scene import Scene, describe_mesh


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


#: A mesh whose float32 coordinates step by more than this fraction of its size gets a note in the report.
FLOAT32_NOTE_FRACTION = 1e-4


def float32_notes(scene: Scene) -> tuple[tuple[str, str], ...]:
    """Say which meshes lie so far from the origin that VTK's float32 points move them visibly.

    VTK hands points to OpenGL as float32; far from the origin their spacing is a large part
    of a small mesh (a mesh of size 1 at 1e5 steps by 0.0078), and differences between the
    two sides there come from that rounding, not from the lighting. Each note is a
    ``(what, why)`` pair for :attr:`CrossCheckReport.not_checked`.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> what, why = float32_notes(sk.Scene(pv.Sphere(center=(1e5, 0, 0), radius=0.5)))[0]
    >>> what, why[:50]
    ('float32 precision', 'mesh 0 (1680 cells) lies up to 1e+05 from the orig')
    >>> float32_notes(sk.Scene(pv.Sphere()))
    ()
    """
    notes = []
    for k, actor in enumerate(scene.actors):
        points = actor.surface().points
        if points.size == 0:
            continue
        largest = float(np.abs(points).max())
        size = float((points.max(axis=0) - points.min(axis=0)).max())
        step = float(np.spacing(np.float32(largest)))
        if size > 0 and step > FLOAT32_NOTE_FRACTION * size:
            notes.append(
                (
                    "float32 precision",
                    f"{describe_mesh(k, None, actor.mesh)} lies up to {largest:.3g} from the origin with size "
                    f"{size:.3g}: float32 world positions step by {step:.3g} there ({100 * step / size:.2g} % of its "
                    "size). VTK draws it shifted to its centre (as shadekit's rasterizer models), but the positions "
                    "its value passes give the gbuffer check are float32 world coordinates: differences there can "
                    "come from that rounding rather than the lighting (translate the mesh nearer the origin)",
                )
            )
    return tuple(notes)
