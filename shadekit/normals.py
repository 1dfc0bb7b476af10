"""Surface normals: geometric cell normals, and point normals computed with pymeshlab."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from .errors import MeshError, ValidationError

#: shadekit name -> MeshLab's "weightmode" of ``compute_normal_per_vertex``.
WEIGHTINGS = {
    "average": "Simple Average",
    "angle": "By Angle",
    "area": "By Area",
    "max": "As defined by N. Max",
}


class GeometryWarning(UserWarning):
    """A mesh has degenerate faces or unused points; shadekit gives them zero normals."""


def cell_normals_from_arrays(points: np.ndarray, connectivity: np.ndarray, offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit geometric normals (Newell's method) and centroids of polygons.

    Returns ``(normals (C, 3), centers (C, 3))``; degenerate polygons get a zero normal
    and a :class:`GeometryWarning`.
    """
    conn = np.asarray(connectivity, dtype=np.int64)
    offsets = np.asarray(offsets, dtype=np.int64)
    sizes = np.diff(offsets)
    cells = np.repeat(np.arange(sizes.size), sizes)
    nxt = np.arange(conn.size) + 1
    last = offsets[1:] - 1
    nxt[last] = offsets[:-1]
    a, b = points[conn], points[conn[nxt]]
    terms = np.cross(a, b)
    normals = np.zeros((sizes.size, 3))
    np.add.at(normals, cells, terms) if sizes.size and sizes.max() != sizes.min() else None
    if sizes.size and sizes.max() == sizes.min():
        normals = terms.reshape(sizes.size, sizes[0], 3).sum(axis=1)
        centers = a.reshape(sizes.size, sizes[0], 3).mean(axis=1)
    else:
        centers = np.zeros((sizes.size, 3))
        np.add.at(centers, cells, a)
        centers /= sizes[:, None]
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    scale = np.abs(points).max() if points.size else 1.0
    ok = length[:, 0] > 1e-12 * max(scale, 1e-300) ** 2
    normals = np.divide(normals, length, out=np.zeros_like(normals), where=ok[:, None])
    if not ok.all():
        warnings.warn(f"{int((~ok).sum())} degenerate (zero-area) faces get a zero normal", GeometryWarning, stacklevel=3)
    return normals, centers


def point_normals_from_arrays(points: np.ndarray, triangles: np.ndarray, weighting: str = "angle") -> np.ndarray:
    """Unit point normals of a triangle mesh from pymeshlab's ``compute_normal_per_vertex``."""
    import pymeshlab

    if weighting not in WEIGHTINGS:
        raise ValidationError(f"weighting must be one of {', '.join(map(repr, WEIGHTINGS))}; got {weighting!r}")
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=np.asarray(points, dtype=np.float64), face_matrix=np.asarray(triangles, dtype=np.int32)))
    ms.compute_normal_per_vertex(weightmode=WEIGHTINGS[weighting])
    normals = np.array(ms.current_mesh().vertex_normal_matrix(), dtype=np.float64)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    ok = np.isfinite(length[:, 0]) & (length[:, 0] > 1e-12)
    normals = np.divide(normals, length, out=np.zeros_like(normals), where=ok[:, None])
    if not ok.all():
        warnings.warn(f"{int((~ok).sum())} points are used by no face and get a zero normal", GeometryWarning, stacklevel=3)
    return normals


def cell_normals(mesh: Any) -> np.ndarray:
    """The geometric unit normal of each polygon, from its vertex order.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> sk.cell_normals(pv.Plane(direction=(0, 0, 1), i_resolution=1, j_resolution=1)).tolist()
    [[0.0, 0.0, 1.0]]
    """
    from .surface import polygon_arrays, polygons

    mesh = polygons(mesh)
    _, _, offsets = polygon_arrays(mesh)
    return cell_normals_from_arrays(np.asarray(mesh.points, dtype=np.float64), np.asarray(mesh.GetPolys().GetConnectivityArray()), offsets)[0]


def point_normals(mesh: Any, weighting: str = "angle") -> np.ndarray:
    """Point normals computed with pymeshlab, one per input point.

    Parameters
    ----------
    mesh : pyvista mesh
        Polygons are fanned into triangles first.
    weighting : {"average", "angle", "area", "max"}
        MeshLab's "Simple Average" (the lecture's average of neighbouring faces),
        "By Angle", "By Area" and "As defined by N. Max".

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> n = sk.point_normals(pv.Sphere(), weighting="average")
    >>> n.shape
    (842, 3)
    """
    from .surface import polygon_arrays, polygons

    mesh = polygons(mesh)
    triangles, _, _ = polygon_arrays(mesh)
    if triangles.size == 0:
        raise MeshError("point_normals needs a mesh with faces")
    return point_normals_from_arrays(np.asarray(mesh.points, dtype=np.float64), triangles, weighting)
