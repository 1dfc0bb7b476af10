"""Shaded meshes: the reflection model evaluated per polygon (flat) or per vertex (Gouraud).

The results are mesh data, ready to be plotted with lighting off (``rgb=True``) or
exported with their colours:

``shade_rgb``
    The clamped total ``I = I_a + I_d + I_s``.
``shade_ambient``, ``shade_diffuse``, ``shade_specular``
    The three terms, unclamped.

The mesh's field data ``shade_overflow`` holds how many channel values exceeded 1.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from . import _validate as v
from .light_packing import pack_lights
from .reflection import MODELS, Illumination, illuminate
from .scene import MeshActor, Scene, check_scene

#: The shading algorithms, in the lecture's order: one intensity per polygon (flat), per vertex
#: interpolated (Gouraud), or per pixel from interpolated normals (Phong).
SHADINGS = ("flat", "gouraud", "phong")
ARRAY_NAMES = {
    "total": "shade_rgb",
    "ambient": "shade_ambient",
    "diffuse": "shade_diffuse",
    "specular": "shade_specular",
}


def cell_illumination(actor: MeshActor, scene: Scene, model: str = "phong", clamp: bool = True) -> Illumination:
    """Light each polygon once, as flat shading does: the model at its centroid with its cell normal.

    Per-point colours are averaged over each polygon's vertices.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Cube(), lights=sk.Headlight())
    >>> sk.cell_illumination(scene.actors[0], scene).total.shape
    (6, 3)
    """
    surf = actor.surface()
    return _lit(actor, scene, surf.cell_centers, surf.cell_normals, actor.cell_colors(), model, clamp)


def point_illumination(
    actor: MeshActor, scene: Scene, model: str = "phong", clamp: bool = True, back: bool = False
) -> Illumination:
    """Light each vertex, as Gouraud shading does: the model at each point with its point normal.

    Per-cell colours are averaged over the cells around each point. With ``back=True``
    the points are lit with their normals flipped: the vertex colours of the back faces
    under two-sided lighting (as OpenGL and VTK light a surface seen from behind).

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), lights=sk.Headlight())
    >>> sk.point_illumination(scene.actors[0], scene).total.shape
    (842, 3)
    """
    surf = actor.surface()
    normals = -surf.point_normals if back else surf.point_normals
    return _lit(actor, scene, surf.points, normals, actor.point_colors(), model, clamp)


def _lit(
    actor: MeshActor,
    scene: Scene,
    points: np.ndarray,
    normals: np.ndarray,
    colors: np.ndarray | None,
    model: str,
    clamp: bool,
) -> Illumination:
    """The scene's lights on an actor's points with ``normals`` and base ``colors``."""
    material = actor.material.per_point(points.shape[0], colors)
    return illuminate(
        points, normals, scene.camera, pack_lights(scene.lights, scene.camera), material, model, clamp=clamp
    )


def _shaded_copy(actor: MeshActor, result: Illumination, data: str, model: str) -> pv.PolyData:
    out = actor.mesh.copy(deep=True)
    target = out.cell_data if data == "cell" else out.point_data
    for part, name in ARRAY_NAMES.items():
        target[name] = getattr(result, part)
    out.field_data["shade_overflow"] = np.array([result.overflow])
    out.field_data["shade_model"] = np.array([model])
    return out


def _check(scene: Scene, model: str) -> None:
    check_scene(scene)
    v.choice("model", model, MODELS)


def shade_cells(scene: Scene, model: str = "phong", clamp: bool = True) -> list[pv.PolyData]:
    """Shade meshes flat, as cell data: one intensity per polygon, from its cell normal at its centroid.

    Parameters
    ----------
    scene : Scene
        Meshes, lights and camera (the eye).
    model : {"phong", "blinn-phong", "vtk"}
        Reflection model.
    clamp : bool
        Clamp ``shade_rgb`` to [0, 1] (the components are never clamped).

    Returns
    -------
    list of pyvista.PolyData
        One new mesh per scene mesh (the inputs are untouched), with cell data
        ``shade_rgb``, ``shade_ambient``, ``shade_diffuse`` and ``shade_specular``.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Cube(), sk.Material(ambient=0.1), [sk.AmbientLight(), sk.Headlight()])
    >>> shaded = sk.shade_cells(scene)[0]
    >>> shaded.cell_data["shade_rgb"].shape
    (6, 3)
    """
    _check(scene, model)
    return [_shaded_copy(a, cell_illumination(a, scene, model, clamp), "cell", model) for a in scene.actors]


def shade_points(scene: Scene, model: str = "phong", clamp: bool = True) -> list[pv.PolyData]:
    """Light meshes per vertex (Gouraud), as point data, from pymeshlab point normals.

    A mesh made with ``MeshActor(..., normals="mesh")`` uses its own ``Normals`` instead.
    Parameters and result as :func:`shade_cells`, with point data instead of cell data.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), sk.Material(specular=0.5, specular_power=30), sk.Headlight())
    >>> shaded = sk.shade_points(scene)[0]
    >>> shaded.point_data["shade_rgb"].shape
    (842, 3)
    """
    _check(scene, model)
    return [_shaded_copy(a, point_illumination(a, scene, model, clamp), "point", model) for a in scene.actors]
