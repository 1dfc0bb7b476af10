"""Camera-independent geometry of a mesh, computed once and cached.

A :class:`Surface` is what shading and the rasterizer consume: triangles (non-triangle
polygons fanned), the original cell of each triangle, cell and point normals and the
per-point or per-cell colours. It is cached per mesh and invalidated by the mesh's VTK
modification time (``GetMTime()``), so orbiting a camera re-renders without
recomputing it, as VTK itself does.
"""

from __future__ import annotations

import functools
import weakref
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
import pyvista as pv

from .errors import MeshError
from .normals import cell_normals_from_arrays, point_normals_from_arrays
from ._arrays import unit_rows


@dataclass(frozen=True, eq=False)
class Surface:
    """Triangulated, camera-independent arrays of one mesh.

    Attributes
    ----------
    points : (P, 3) float64
        Point coordinates.
    triangles : (T, 3) int64
        Point indices of each triangle, in the cell's vertex order.
    triangle_cells : (T,) int64
        The polygon (cell index of the polygon mesh) each triangle came from.
    cell_normals : (C, 3) float64
        Unit geometric normal of each polygon; zero for a degenerate one.
    cell_centers : (C, 3) float64
        Centroid (mean of the vertices) of each polygon.
    point_normals : (P, 3) float64
        Unit point normals; zero for points no face uses. Computed (with pymeshlab) on
        first use, so flat shading alone never pays for them.
    """

    points: np.ndarray
    triangles: np.ndarray
    triangle_cells: np.ndarray
    cell_normals: np.ndarray
    cell_centers: np.ndarray
    compute_point_normals: Callable[[], np.ndarray] = field(repr=False)

    @functools.cached_property
    def point_normals(self) -> np.ndarray:
        """Unit point normals, computed once on first use."""
        return self.compute_point_normals()


def polygons(mesh: Any) -> pv.PolyData:
    """The polygonal surface of any mesh: a ``PolyData`` with faces, or a clear error.

    Volumetric meshes give their outer surface (``extract_surface``); lines and vertices
    are dropped. A mesh with no polygon at all is refused.
    """
    if not isinstance(mesh, pv.DataSet):
        try:
            mesh = pv.wrap(mesh)
        except Exception:
            raise MeshError(f"expected a PyVista or VTK mesh, got {type(mesh).__name__}") from None
        if mesh is None or not isinstance(mesh, pv.DataSet):
            raise MeshError("expected a PyVista or VTK mesh, got something pyvista.wrap cannot read")
    if not isinstance(mesh, pv.PolyData):
        try:
            mesh = mesh.extract_surface(algorithm="dataset_surface")
        except TypeError:  # PyVista before the `algorithm` keyword
            mesh = mesh.extract_surface()
    _check_point_ids(mesh)
    if mesh.n_strips:
        mesh = mesh.triangulate()
    if mesh.n_points == 0 or mesh.GetNumberOfPolys() == 0:
        kinds = f"{mesh.n_points} points, {mesh.n_lines} lines, {mesh.n_verts} vertices"
        raise MeshError(f"the mesh has no polygons to shade ({kinds}); shadekit shades surfaces only")
    if mesh.n_lines or mesh.n_verts:
        first = mesh.n_verts + mesh.n_lines  # VTK numbers vertices, then lines, then polygons
        only = pv.PolyData()
        only.points = mesh.points
        only.SetPolys(mesh.GetPolys())
        only.point_data.update(mesh.point_data)
        for name, array in mesh.cell_data.items():
            only.cell_data[name] = np.asarray(array)[first : first + mesh.GetNumberOfPolys()]
        mesh = only
    return mesh


def _check_point_ids(mesh: pv.PolyData) -> None:
    """Refuse polygons or strips that name points the mesh does not have.

    VTK filters read such ids out of bounds (``vtkPolyDataNormals`` corrupts the heap), and
    numpy or the compiled kernels would index past the point array.
    """
    n = mesh.n_points
    for kind, cells in (("polygon", mesh.GetPolys()), ("strip", mesh.GetStrips())):
        conn = np.asarray(cells.GetConnectivityArray())
        if conn.size and (conn.min() < 0 or conn.max() >= n):
            bad = int(np.count_nonzero((conn < 0) | (conn >= n)))
            raise MeshError(f"{bad} {kind} corners refer to point ids outside 0..{n - 1} (the mesh has {n} points)")


def polygon_arrays(mesh: pv.PolyData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Triangles, their cell ids and the polygon offsets of a polygon-only PolyData.

    Returns ``(triangles (T, 3), triangle_cells (T,), offsets (C + 1,))`` where polygon
    ``c`` has the vertex ids ``connectivity[offsets[c]:offsets[c + 1]]``.
    """
    conn = np.asarray(mesh.GetPolys().GetConnectivityArray(), dtype=np.int64)
    offsets = np.asarray(mesh.GetPolys().GetOffsetsArray(), dtype=np.int64)
    sizes = np.diff(offsets)
    if sizes.size and sizes.min() == 3 and sizes.max() == 3:
        return conn.reshape(-1, 3), np.arange(sizes.size, dtype=np.int64), offsets
    if sizes.size and sizes.min() < 3:
        raise MeshError(f"the mesh has {int(np.sum(sizes < 3))} polygons with fewer than 3 vertices")
    n_tri = sizes - 2
    cells = np.repeat(np.arange(sizes.size, dtype=np.int64), n_tri)
    first = np.repeat(offsets[:-1], n_tri)
    k = np.arange(cells.size) - np.repeat(np.cumsum(n_tri) - n_tri, n_tri)
    tris = np.stack([conn[first], conn[first + k + 1], conn[first + k + 2]], axis=1)
    return tris, cells, offsets


# id(mesh) -> (weak reference to the mesh, cache key, Surface); entries leave with their mesh.
_CACHE: dict[int, tuple[weakref.ref, tuple, Surface]] = {}


def surface_of(mesh: pv.PolyData, weighting: str = "angle", normals: str = "pymeshlab") -> Surface:
    """The cached :class:`Surface` of a polygon PolyData.

    Parameters
    ----------
    mesh : pyvista.PolyData
        Polygons only (see :func:`polygons`).
    weighting : str
        Point-normal weighting for pymeshlab (see :func:`shadekit.point_normals`).
    normals : {"pymeshlab", "mesh"}
        Compute point normals with pymeshlab, or use the mesh's own ``Normals`` point array.
    """
    key = (mesh.GetMTime(), weighting, normals)
    hit = _CACHE.get(id(mesh))
    if hit is not None and hit[0]() is mesh and hit[1] == key:
        return hit[2]
    points = np.asarray(mesh.points, dtype=np.float64)
    triangles, triangle_cells, offsets = polygon_arrays(mesh)
    cell_n, centers = cell_normals_from_arrays(points, np.asarray(mesh.GetPolys().GetConnectivityArray()), offsets)
    if normals == "mesh":
        own = mesh.point_data.get("Normals")
        if own is None:
            raise MeshError("normals='mesh' asks for the mesh's own point normals, but it has no 'Normals' point array")
        own_normals = unit_rows(np.array(own, dtype=np.float64))
        point_n = lambda: own_normals  # noqa: E731
    else:  # the closure holds arrays, not the mesh, so the cache never keeps a mesh alive
        point_n = functools.partial(point_normals_from_arrays, points, triangles, weighting)
    surf = Surface(points, triangles, triangle_cells, cell_n, centers, point_n)
    if hit is None or hit[0]() is not mesh:
        weakref.finalize(mesh, _CACHE.pop, id(mesh), None)
    _CACHE[id(mesh)] = (weakref.ref(mesh), key, surf)
    return surf
