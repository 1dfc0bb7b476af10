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
from .errors import ValidationError
from .reflection import MODELS, Illumination, illuminate, pack_lights
from .scene import MeshActor, Scene

ARRAY_NAMES = {"total": "shade_rgb", "ambient": "shade_ambient", "diffuse": "shade_diffuse", "specular": "shade_specular"}


def _point_colors(actor: MeshActor) -> np.ndarray | None:
    """Per-point base colours of an actor (cell colours averaged over the polygons around each point)."""
    colors = actor.colors()
    if colors is None:
        return None
    assoc, rgb = colors
    if assoc == "point":
        return rgb
    conn, sizes = _polygon_corners(actor)
    corner_cells = np.repeat(np.arange(sizes.size), sizes)
    n_points = actor.mesh.n_points
    total = np.zeros((n_points, 3))
    np.add.at(total, conn, rgb[corner_cells])
    count = np.bincount(conn, minlength=n_points).astype(np.float64)[:, None]
    # a point that no polygon uses has no colour of its own: it keeps black (and gets no light either)
    return np.divide(total, count, out=np.zeros_like(total), where=count > 0)


def _cell_colors(actor: MeshActor) -> np.ndarray | None:
    """Per-cell base colours of an actor (point colours averaged over each polygon's vertices)."""
    colors = actor.colors()
    if colors is None:
        return None
    assoc, rgb = colors
    if assoc == "cell":
        return rgb
    conn, sizes = _polygon_corners(actor)
    offsets = np.concatenate(([0], np.cumsum(sizes)[:-1]))
    return np.add.reduceat(rgb[conn], offsets, axis=0) / sizes[:, None]


def _polygon_corners(actor: MeshActor) -> tuple[np.ndarray, np.ndarray]:
    """The point id of every polygon corner, and the number of corners of each polygon."""
    polys = actor.mesh.GetPolys()
    conn = np.asarray(polys.GetConnectivityArray(), dtype=np.int64)
    return conn, np.diff(np.asarray(polys.GetOffsetsArray(), dtype=np.int64))


def cell_illumination(actor: MeshActor, scene: Scene, model: str = "phong", clamp: bool = True) -> Illumination:
    """Flat shading's one intensity per polygon: the model at each centroid with the cell normal.

    Per-point colours are averaged over each polygon's vertices.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Cube(), lights=sk.Headlight())
    >>> sk.cell_illumination(scene.actors[0], scene).total.shape
    (6, 3)
    """
    surf = actor.surface()
    colors = _cell_colors(actor)
    material = actor.material.per_point(surf.cell_centers.shape[0], colors)
    return illuminate(surf.cell_centers, surf.cell_normals, scene.camera, pack_lights(scene.lights, scene.camera),
                      material, model, clamp=clamp)


def point_illumination(actor: MeshActor, scene: Scene, model: str = "phong", clamp: bool = True) -> Illumination:
    """Gouraud shading's per-vertex intensities: the model at each point with its point normal.

    Per-cell colours are averaged over the cells around each point.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), lights=sk.Headlight())
    >>> sk.point_illumination(scene.actors[0], scene).total.shape
    (842, 3)
    """
    surf = actor.surface()
    material = actor.material.per_point(surf.points.shape[0], _point_colors(actor))
    return illuminate(surf.points, surf.point_normals, scene.camera, pack_lights(scene.lights, scene.camera),
                      material, model, clamp=clamp)


def _shaded_copy(actor: MeshActor, result: Illumination, data: str, model: str) -> pv.PolyData:
    out = actor.mesh.copy(deep=True)
    target = out.cell_data if data == "cell" else out.point_data
    for part, name in ARRAY_NAMES.items():
        target[name] = getattr(result, part)
    out.field_data["shade_overflow"] = np.array([result.overflow])
    out.field_data["shade_model"] = np.array([model])
    return out


def _check(scene: Scene, model: str) -> None:
    if not isinstance(scene, Scene):
        raise ValidationError(f"expected a shadekit Scene, got {type(scene).__name__}")
    v.choice("model", model, MODELS)


def shade_cells(scene: Scene, model: str = "phong", clamp: bool = True) -> list[pv.PolyData]:
    """Flat shading as cell data: one intensity per polygon, from its cell normal at its centroid.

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
    """Gouraud shading's per-vertex lighting as point data, from pymeshlab point normals.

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
