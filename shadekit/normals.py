"""Surface normals: geometric cell normals, pymeshlab point normals, and splitting at sharp edges.

Cell normals are computed here with Newell's method. Point normals come from MeshLab's vcglib through
pymeshlab. Each weighting below gives the unit vertex normal as the normalised sum, over the triangles
around a vertex, of the triangle's unit normal ``n_f`` times a weight. MeshLab's filter
``compute_normal_per_vertex`` runs vcglib's ``UpdateNormal``: ``NormalizePerFace`` (resp.
``NormalizePerFaceByArea``) then ``PerVertexFromCurrentFaceNormal`` for "average" (resp. "area"),
``PerVertexAngleWeighted`` for "angle", ``PerVertexNelsonMaxWeighted`` for "max", each followed by
``NormalizePerVertex``. The tests check all four against these formulas written in plain numpy:

``"average"`` ("Simple Average")
    weight 1: the lecture's "average of the neighbouring faces" (every incident triangle counts the same).
``"angle"`` ("By Angle", Thürmer and Wüthrich 1998)
    the triangle's interior angle at the vertex.
``"area"`` ("By Area")
    the triangle's area.
``"max"`` ("As defined by N. Max", Max 1999)
    ``sin(angle) / (|e1| |e2|)``, where ``e1`` and ``e2`` are the two triangle edges that meet at the
    vertex (vcglib adds ``(e1 x e2) / (|e1|^2 |e2|^2)``); Max derived it to be exact for a vertex
    whose neighbours lie on a sphere.

Non-triangle polygons are fanned into triangles ``(v0, vk, vk+1)`` first, so under ``"average"`` a
quad counts twice at two of its corners. Points used by no face (and points whose faces all have zero
area) get a zero normal and a :class:`GeometryWarning`; the output never holds NaN.
"""

from __future__ import annotations

import sys
import warnings
from typing import Any

import numpy as np
import pyvista as pv

from . import _validate as v
from ._typing import ArrayLike, VectorLike
from .errors import MeshError, ValidationError
from .mesh import polygon_arrays, polygons

#: shadekit name -> MeshLab's "weightmode" of ``compute_normal_per_vertex``.
WEIGHTINGS = {
    "average": "Simple Average",
    "angle": "By Angle",
    "area": "By Area",
    "max": "As defined by N. Max",
}

#: A polygon is degenerate when its Newell vector is below this fraction of its squared size: that is
#: within a few thousand rounding errors of zero area, so its direction would be noise.
DEGENERATE_AREA = 1e-12


class GeometryWarning(UserWarning):
    """A mesh has degenerate faces or unused points; shadekit gives them zero normals."""


def _finite_points(points: Any) -> np.ndarray:
    """Point coordinates as a float64 (P, 3) array, refusing NaN and inf."""
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise MeshError(f"points must be an (N, 3) array, got shape {points.shape}")
    if not np.isfinite(points).all():
        bad = int((~np.isfinite(points).all(axis=1)).sum())
        raise MeshError(f"the mesh has {bad} points with NaN or inf coordinates")
    return points


def _warn(message: str) -> None:
    """Issue a :class:`GeometryWarning` attributed to the first caller outside shadekit."""
    frame: Any = sys._getframe(1)
    level = 2
    while frame is not None and frame.f_globals.get("__name__", "").startswith("shadekit."):
        frame, level = frame.f_back, level + 1
    warnings.warn(message, GeometryWarning, stacklevel=level)


def cell_normals_from_arrays(
    points: np.ndarray, connectivity: np.ndarray, offsets: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Compute the unit geometric normals (Newell's method) and centroids of polygons given as arrays.

    Polygon ``c`` has the point ids ``connectivity[offsets[c]:offsets[c + 1]]`` (VTK's cell arrays).
    Its normal follows the vertex order (counter-clockwise seen from the front) and is Newell's vector
    ``sum_k (v_k - v_0) x (v_k+1 - v_0)`` (twice the vector area; taking the differences from the
    polygon's first vertex keeps far-from-origin meshes exact), normalised.

    Returns
    -------
    normals : (C, 3) float64
        Unit normals; zero for a degenerate polygon (area below :data:`DEGENERATE_AREA` times its
        squared size), reported with a :class:`GeometryWarning`.
    centers : (C, 3) float64
        The mean of each polygon's vertices.

    Examples
    --------
    >>> import numpy as np
    >>> square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    >>> normals, centers = cell_normals_from_arrays(square, [0, 1, 2, 3], [0, 4])
    >>> normals.tolist(), centers.tolist()
    ([[0.0, 0.0, 1.0]], [[0.5, 0.5, 0.0]])
    """
    points = _finite_points(points)
    connectivity = np.asarray(connectivity, dtype=np.int64)
    offsets = np.asarray(offsets, dtype=np.int64)
    first, sizes = offsets[:-1], np.diff(offsets)
    if sizes.size == 0:
        return np.zeros((0, 3)), np.zeros((0, 3))
    if sizes.min() < 3:
        raise MeshError(f"the mesh has {int(np.sum(sizes < 3))} polygons with fewer than 3 vertices")
    # Newell's sum taken from v0: only the fan triangles (v0, vk, vk+1), k = 1..n-2, contribute.
    fans = sizes - 2
    fan_start = np.cumsum(fans) - fans  # index of each polygon's first fan triangle
    fan_cell = np.repeat(np.arange(sizes.size), fans)
    vk = first[fan_cell] + 1 + np.arange(fan_cell.size) - fan_start[fan_cell]  # where vk is in connectivity
    v0 = np.take(points, connectivity[first[fan_cell]], axis=0)
    e1 = np.take(points, connectivity[vk], axis=0)
    e1 -= v0
    e2 = np.take(points, connectivity[vk + 1], axis=0)
    e2 -= v0

    def per_polygon(fan_values: np.ndarray) -> np.ndarray:
        return fan_values if fans.max() == 1 else np.add.reduceat(fan_values, fan_start, axis=0)

    newell = per_polygon(np.cross(e1, e2))
    size2 = per_polygon(np.einsum("ij,ij->i", e1, e1) + np.einsum("ij,ij->i", e2, e2))  # squared size
    # v1..v(n-1), taken from v0, are the fans' e1 and the last fan's e2 (e1 is summed in place: done with)
    centers = per_polygon(e1)
    centers += e2[fan_start + fans - 1]
    centers /= sizes[:, None]
    centers += v0[fan_start]

    length = np.sqrt(np.einsum("ij,ij->i", newell, newell))
    flat = ~(length > DEGENERATE_AREA * size2)  # NaN-safe
    with np.errstate(divide="ignore", invalid="ignore"):
        normals = np.divide(newell, length[:, None], out=newell)
    normals[flat] = 0.0
    if flat.any():
        _warn(f"{int(flat.sum())} of {sizes.size} faces are degenerate (zero area) and get a zero normal")
    return normals, centers


def point_normals_from_arrays(points: np.ndarray, triangles: np.ndarray, weighting: str = "angle") -> np.ndarray:
    """Compute the unit point normals of a triangle mesh with pymeshlab's ``compute_normal_per_vertex``.

    Parameters
    ----------
    points : (P, 3) array
        Point coordinates.
    triangles : (T, 3) int array
        Point ids of each triangle, counter-clockwise seen from the front.
    weighting : {"average", "angle", "area", "max"}
        See :mod:`shadekit.normals`.

    Returns
    -------
    (P, 3) float64
        One unit normal per point; zero for points used by no face or only by zero-area faces
        (reported with a :class:`GeometryWarning`).

    Notes
    -----
    The cost is getting the mesh into pymeshlab: building a ``pymeshlab.Mesh`` copies the arrays into
    vcglib and already computes angle-weighted vertex normals (MeshLab's ``updateBoxAndNormals`` runs
    vcglib's ``PerVertexAngleWeighted``, the routine the filter's "By Angle" runs), so ``"angle"``
    reads them from the ``Mesh`` directly; the other weightings add the mesh to a ``MeshSet`` (one
    more copy) and run the filter. A face with two coincident corners makes N. Max's weight 0/0;
    under ``"max"`` such faces (which have no direction) are left out.

    Examples
    --------
    >>> import numpy as np
    >>> square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    >>> point_normals_from_arrays(square, [[0, 1, 2], [0, 2, 3]], "area").tolist()
    [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]
    """
    v.choice("weighting", weighting, tuple(WEIGHTINGS))
    points = _finite_points(points)
    triangles = np.asarray(triangles, dtype=np.int32)  # the face index type of pymeshlab.Mesh
    if triangles.ndim != 2 or triangles.shape[1] != 3 or triangles.shape[0] == 0:
        raise MeshError(f"triangles must be a non-empty (T, 3) array of point ids, got shape {triangles.shape}")
    if triangles.min() < 0 or triangles.max() >= points.shape[0]:
        raise MeshError(f"triangles refer to point ids outside 0..{points.shape[0] - 1}")
    normals = _meshlab_vertex_normals(points, triangles, weighting)
    if weighting == "max" and not np.isfinite(normals).all():
        normals = _meshlab_vertex_normals(points, triangles[_has_edge_lengths(points, triangles)], weighting)
    used = np.zeros(points.shape[0], dtype=bool)
    used[triangles.ravel()] = True
    return _unit_or_zero(normals, used)


def _meshlab_vertex_normals(points: np.ndarray, triangles: np.ndarray, weighting: str) -> np.ndarray:
    """The (P, 3) vertex normals pymeshlab computes, not yet normalised, unreferenced points undefined."""
    import pymeshlab

    mesh = pymeshlab.Mesh(vertex_matrix=points, face_matrix=triangles)
    if weighting == "angle":
        return mesh.vertex_normal_matrix()
    meshes = pymeshlab.MeshSet()
    meshes.add_mesh(mesh)
    meshes.compute_normal_per_vertex(weightmode=WEIGHTINGS[weighting])
    return meshes.current_mesh().vertex_normal_matrix()


def _has_edge_lengths(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Which triangles have N. Max's denominators (products of squared edge lengths) non-zero."""
    a, b, c = points[triangles[:, 0]], points[triangles[:, 1]], points[triangles[:, 2]]
    ab, bc, ca = (np.einsum("ij,ij->i", d, d) for d in (b - a, c - b, a - c))
    return (ab * ca > 0) & (ab * bc > 0) & (bc * ca > 0)


def _unit_or_zero(normals: np.ndarray, used: np.ndarray | None) -> np.ndarray:
    """Normalise; zero and report the points in no face (``used`` False) and those without a direction.

    ``used=None`` is a point cloud: every point counts.
    """
    length = np.sqrt(np.einsum("ij,ij->i", normals, normals))
    ok = np.isfinite(length) & (length > 0)
    if used is not None:
        ok &= used
    unit = np.empty(normals.shape)  # C order (pymeshlab's arrays are Fortran order)
    with np.errstate(divide="ignore", invalid="ignore"):
        np.divide(normals, length[:, None], out=unit)
    if not ok.all():
        unit[~ok] = 0.0
        unused = 0 if used is None else int((~used).sum())
        lost = int((~ok).sum()) - unused
        parts = [f"{unused} points are used by no face"] if unused else []
        if lost:
            parts.append(f"{lost} points have {'no normal' if used is None else 'only zero-area faces'}")
        _warn(f"{' and '.join(parts)} (of {ok.size}); they get a zero normal")
    return unit


def _point_cloud(mesh: Any) -> np.ndarray | None:
    """The points of a point cloud (a ``PolyData`` without faces, or a ``PointSet``), else ``None``."""
    kind = mesh.GetClassName() if hasattr(mesh, "GetClassName") else None
    faceless = kind == "vtkPolyData" and mesh.GetNumberOfPolys() + mesh.GetNumberOfStrips() == 0
    if faceless or kind == "vtkPointSet":
        return np.asarray(pv.wrap(mesh).points, dtype=np.float64).reshape(-1, 3)
    return None


def point_cloud_normals(
    points: ArrayLike, neighbours: int = 10, smoothing: int = 0, viewpoint: VectorLike | None = None
) -> np.ndarray:
    """Compute the unit normals of a point cloud with pymeshlab's ``compute_normal_for_point_clouds``.

    vcglib fits a plane to each point's ``neighbours`` nearest points (principal component analysis)
    and then orients the normals consistently from point to point over a nearest-neighbour graph.

    Parameters
    ----------
    points : (P, 3) array
        At least 3 points.
    neighbours : int
        Points in each plane fit (MeshLab's ``k``), at least 3.
    smoothing : int
        Normal smoothing iterations over the same neighbourhoods (MeshLab's ``smoothiter``).
    viewpoint : 3-vector, optional
        Turn the normals to face this position (a scanner or camera). Without one the overall sign
        is arbitrary (consistent from point to point, but possibly inward).

    Examples
    --------
    >>> import numpy as np
    >>> grid = np.stack(np.meshgrid(np.arange(5.0), np.arange(5.0), [0.0]), axis=-1).reshape(-1, 3)
    >>> n = point_cloud_normals(grid, viewpoint=(2, 2, 10))
    >>> np.allclose(n, [0, 0, 1])
    True
    """
    import pymeshlab

    points = _finite_points(points)
    if points.shape[0] < 3:
        raise MeshError(f"a point cloud needs at least 3 points to fit planes, got {points.shape[0]}")
    v.integer("neighbours", neighbours, 3)
    v.integer("smoothing", smoothing, 0)
    view = None if viewpoint is None else np.array(v.vector3("viewpoint", viewpoint))
    meshes = pymeshlab.MeshSet()
    meshes.add_mesh(pymeshlab.Mesh(vertex_matrix=points))
    meshes.compute_normal_for_point_clouds(
        k=int(neighbours),
        smoothiter=int(smoothing),
        flipflag=view is not None,
        viewpos=np.zeros(3) if view is None else view,
    )
    return _unit_or_zero(meshes.current_mesh().vertex_normal_matrix(), None)


def cell_normals(mesh: Any) -> np.ndarray:
    """Compute the geometric unit normal of each polygon, from its vertex order (Newell's method).

    Parameters
    ----------
    mesh : pyvista or VTK mesh
        Any mesh with polygons (see :func:`shadekit.mesh.polygons`); a mesh without faces is refused.

    Returns
    -------
    (C, 3) float64
        One unit normal per polygon; zero (with a :class:`GeometryWarning`) for a zero-area one.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> sk.cell_normals(pv.Plane(direction=(0, 0, 1), i_resolution=1, j_resolution=1)).tolist()
    [[0.0, 0.0, 1.0]]
    """
    mesh = polygons(mesh)
    cells = mesh.GetPolys()
    return cell_normals_from_arrays(mesh.points, cells.GetConnectivityArray(), cells.GetOffsetsArray())[0]


def point_normals(
    mesh: Any,
    weighting: str = "angle",
    *,
    neighbours: int = 10,
    smoothing: int = 0,
    viewpoint: VectorLike | None = None,
) -> np.ndarray:
    """Compute point normals with pymeshlab, one unit normal per input point.

    Parameters
    ----------
    mesh : pyvista or VTK mesh
        A surface: polygons are fanned into triangles and strips, lines and vertices dropped first
        (see :func:`shadekit.mesh.polygons`). A ``PolyData`` (or ``PointSet``) without faces is a
        point cloud: see :func:`point_cloud_normals`.
    weighting : {"average", "angle", "area", "max"}
        How the faces around a point count (see :mod:`shadekit.normals`): MeshLab's "Simple Average"
        (the lecture's average of neighbouring faces), "By Angle", "By Area" and "As defined by N. Max".
    neighbours, smoothing, viewpoint
        Point clouds only: passed to :func:`point_cloud_normals`.

    Returns
    -------
    (P, 3) float64
        One per point of a ``PolyData``, in order (a volumetric mesh: one per point of its outer
        surface, ``polygons(mesh)``). Zero (with a :class:`GeometryWarning`) for points that no face
        uses, as the 359 loose points of pymeshlab's sample ``bone.ply``, and for points whose faces all
        have zero area. Never NaN.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> n = sk.point_normals(pv.Sphere(), weighting="average")
    >>> n.shape
    (842, 3)
    """
    v.choice("weighting", weighting, tuple(WEIGHTINGS))
    cloud = _point_cloud(mesh)
    if cloud is not None:
        if cloud.shape[0] == 0:
            raise MeshError("the mesh is empty: it has neither faces nor points")
        return point_cloud_normals(cloud, neighbours, smoothing, viewpoint)
    mesh = polygons(mesh)
    triangles, _, _ = polygon_arrays(mesh)
    return point_normals_from_arrays(mesh.points, triangles, weighting)


def split_sharp_edges(mesh: Any, feature_angle: float = 30.0) -> pv.PolyData:
    """Split a surface along its sharp edges: a copy with the edges' points duplicated, so hard edges stay hard.

    An edge is sharp when the normals of its two faces differ by more than ``feature_angle``
    (PyVista's ``split_sharp_edges``, VTK's ``vtkPolyDataNormals`` splitting). Each side of a sharp
    edge then has its own copies of the edge's points, so smooth point normals do not blend across it.
    Polygon order and winding are kept (VTK's consistency reordering is off); point and cell data are
    carried over, duplicated points get their original's values, and the point array
    ``vtkOriginalPointIds`` gives each output point's index in ``polygons(mesh)``.

    Parameters
    ----------
    mesh : pyvista or VTK mesh
        A surface (see :func:`shadekit.mesh.polygons`); the input is not modified.
    feature_angle : float
        Degrees in [0, 180].

    Returns
    -------
    pyvista.PolyData
        Polygons only; the original points come first, in order, then the copies.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> box = pv.Box().clean()  # 8 shared corners
    >>> box.n_points, sk.split_sharp_edges(box, 30).n_points
    (8, 24)
    """
    from vtkmodules.vtkFiltersCore import vtkPolyDataNormals

    angle = v.non_negative("feature_angle", feature_angle)
    if angle > 180:
        raise ValidationError(f"feature_angle must be in [0, 180] degrees, got {feature_angle!r}")
    surface = polygons(mesh).copy(deep=False)
    own_normals = surface.point_data.get("Normals")
    surface.point_data["vtkOriginalPointIds"] = np.arange(surface.n_points, dtype=pv.ID_TYPE)
    split = vtkPolyDataNormals()
    split.SetInputData(surface)
    split.SetFeatureAngle(angle)
    split.SplittingOn()
    split.ConsistencyOff()
    split.AutoOrientNormalsOff()
    split.ComputeCellNormalsOff()
    split.ComputePointNormalsOn()  # VTK splits only while computing point normals; they are dropped
    split.Update()
    out = pv.wrap(split.GetOutput())
    del out.point_data["Normals"]
    if own_normals is not None:
        out.point_data["Normals"] = np.asarray(own_normals)[out.point_data["vtkOriginalPointIds"]]
    return out
