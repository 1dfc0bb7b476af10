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
from typing import Callable

import numpy as np
import pyvista as pv

from ._arrays import unit_rows
from .errors import MeshError
from .mesh import polygon_arrays
from .normals import cell_normals_from_arrays, point_normals_from_arrays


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


# id(mesh) -> (weak reference to the mesh, cache key, Surface); entries leave with their mesh.
_CACHE: dict[int, tuple[weakref.ref, tuple, Surface]] = {}


def surface_of(mesh: pv.PolyData, weighting: str = "angle", normals: str = "pymeshlab") -> Surface:
    """Compute the :class:`Surface` of a polygon PolyData, or return it from the cache.

    Parameters
    ----------
    mesh : pyvista.PolyData
        Polygons only (see :func:`shadekit.mesh.polygons`).
    weighting : str
        Point-normal weighting for pymeshlab (see :func:`shadekit.point_normals`).
    normals : {"pymeshlab", "mesh"}
        Compute point normals with pymeshlab, or use the mesh's own ``Normals`` point array.

    Examples
    --------
    >>> import pyvista as pv
    >>> cube = pv.Cube()
    >>> surface = surface_of(cube)
    >>> surface.triangles.shape, surface.cell_normals.shape, surface_of(cube) is surface
    ((12, 3), (6, 3), True)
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
