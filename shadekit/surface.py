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
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pyvista as pv

from ._arrays import unit_rows
from ._memory import ensure_memory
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
    shader_normals : (P, 3) float64
        The point normals a fragment shader interpolates: the mesh's own ``Normals`` as
        given (``normals="mesh"``), else :attr:`point_normals`. VTK's vertex shader hands
        a vertex's normal on without normalizing it and the fragment shader normalizes
        the interpolated sum, so normals that are not of unit length (averaged ones)
        weigh their vertices unequally.
    """

    points: np.ndarray
    triangles: np.ndarray
    triangle_cells: np.ndarray
    cell_normals: np.ndarray
    cell_centers: np.ndarray
    compute_point_normals: Callable[[], np.ndarray] = field(repr=False)
    own_normals: np.ndarray | None = field(default=None, repr=False)

    @functools.cached_property
    def point_normals(self) -> np.ndarray:
        """Unit point normals, computed once on first use."""
        return self.compute_point_normals()

    @property
    def shader_normals(self) -> np.ndarray:
        """The point normals a fragment shader interpolates (see the class's attributes)."""
        return self.point_normals if self.own_normals is None else self.own_normals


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
    ensure_surface_memory(mesh, normals)
    points = check_points(mesh)
    triangles, triangle_cells, offsets = polygon_arrays(mesh)
    cell_n, centers = cell_normals_from_arrays(points, np.asarray(mesh.GetPolys().GetConnectivityArray()), offsets)
    given = None
    if normals == "mesh":
        given = given_point_normals(mesh)
        unit = unit_rows(given)
        point_n = lambda: unit  # noqa: E731
        if np.abs(given).max(initial=0.0) > _LARGEST_GIVEN_NORMAL:
            given = unit  # beyond float32, as VTK holds them: interpolated normalized instead (no overflow)
    else:  # the closure holds arrays, not the mesh, so the cache never keeps a mesh alive
        point_n = functools.partial(_point_normals, points, triangles, weighting)
    surf = Surface(points, triangles, triangle_cells, cell_n, centers, point_n, given)
    if hit is None or hit[0]() is not mesh:
        weakref.finalize(mesh, _CACHE.pop, id(mesh), None)
    _CACHE[id(mesh)] = (weakref.ref(mesh), key, surf)
    return surf


#: Peak bytes of building a :class:`Surface`, per triangle and per point (measured: 212 bytes per triangle of a
#: 2-million-triangle sphere, which has half as many points; the model gives 224).
SURFACE_BYTES = (200, 48)
#: Bytes a :class:`Surface` keeps, per triangle and per point (measured 84 per triangle of the sphere; model 84).
SURFACE_KEPT_BYTES = (64, 40)
#: Peak bytes of pymeshlab's point normals on top of the Surface, per triangle and per point (measured 236 per
#: triangle of the sphere; model 240).
POINT_NORMAL_BYTES = (200, 80)


def surface_counts(mesh: pv.PolyData) -> tuple[int, int]:
    """The triangles and points a mesh's :class:`Surface` will have, read from its cell arrays without building them.

    Examples
    --------
    >>> import pyvista as pv
    >>> surface_counts(pv.Cube())  # 6 quads, fanned into 2 triangles each
    (12, 8)
    """
    polys = mesh.GetPolys()
    return max(polys.GetNumberOfConnectivityIds() - 2 * polys.GetNumberOfCells(), 0), mesh.GetNumberOfPoints()


def _bytes(per: tuple[int, int], triangles: int, points: int) -> int:
    return per[0] * triangles + per[1] * points


def ensure_surface_memory(mesh: pv.PolyData, normals: str = "pymeshlab") -> None:
    """Refuse, before anything is built, a mesh whose :class:`Surface` (and point normals) the memory cannot hold.

    The count is the peak of building the surface, or of the surface kept plus
    pymeshlab's point normals (``normals="pymeshlab"``), whichever is larger.

    Raises
    ------
    MeshError
        With the triangles and points of the mesh, the GiB needed and the GiB available.

    Examples
    --------
    >>> import pyvista as pv
    >>> ensure_surface_memory(pv.Sphere())
    """
    triangles, points = surface_counts(mesh)
    need = _bytes(SURFACE_BYTES, triangles, points)
    if normals != "mesh":
        need = max(need, _bytes(SURFACE_KEPT_BYTES, triangles, points) + _bytes(POINT_NORMAL_BYTES, triangles, points))
    ensure_memory(
        f"the surface of a mesh of {triangles} triangles and {points} points",
        need,
        "decimate the mesh (e.g. pyvista's decimate) or render it in parts",
        MeshError,
    )


def _point_normals(points: np.ndarray, triangles: np.ndarray, weighting: str) -> np.ndarray:
    """pymeshlab's point normals, refused first when the memory cannot hold them."""
    ensure_memory(
        f"the point normals of a mesh of {triangles.shape[0]} triangles and {points.shape[0]} points",
        _bytes(POINT_NORMAL_BYTES, triangles.shape[0], points.shape[0]),
        "decimate the mesh (e.g. pyvista's decimate) or use flat shading",
        MeshError,
    )
    return point_normals_from_arrays(points, triangles, weighting)


def check_surface(mesh: pv.PolyData, normals: str = "pymeshlab") -> None:
    """Check up front what :func:`surface_of` and VTK would refuse later: points, polygon sizes, own normals, memory.

    So that a bad mesh is refused when its :class:`~shadekit.MeshActor` (or Scene) is made,
    not in the middle of a render. See :func:`check_points` and :func:`given_point_normals`.

    Raises
    ------
    MeshError
        For points VTK cannot draw, polygons with fewer than 3 vertices, a missing or
        malformed ``Normals`` array with ``normals="mesh"``, or a mesh whose surface the
        memory cannot hold (:func:`ensure_surface_memory`).

    Examples
    --------
    >>> import pyvista as pv
    >>> check_surface(pv.PolyData([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]], faces=[3, 0, 1, 2, 2, 0, 1]))
    Traceback (most recent call last):
    ...
    shadekit.errors.MeshError: the mesh has 1 polygons with fewer than 3 vertices
    """
    ensure_surface_memory(mesh, normals)
    check_points(mesh)
    sizes = np.diff(np.asarray(mesh.GetPolys().GetOffsetsArray()))
    if sizes.size and sizes.min() < 3:
        raise MeshError(f"the mesh has {int(np.sum(sizes < 3))} polygons with fewer than 3 vertices")
    if normals == "mesh":
        given_point_normals(mesh)


#: The largest coordinate VTK's float32 pipeline draws: beyond it its transforms overflow (black or partial images).
MAX_VTK_COORDINATE = 1e37


def check_points(mesh: pv.PolyData) -> np.ndarray:
    """The points of a polygon mesh as float64 ``(P, 3)``, refused unless VTK's float32 pipeline can draw them.

    Every point must be finite and within :data:`MAX_VTK_COORDINATE`, and the mesh must
    span at least two float32 steps where it lies: a mesh of size 1 at 1e7 collapses to a
    point in float32, which VTK renders in.

    Raises
    ------
    MeshError
        Naming how many points are not finite, the largest coordinate, or the mesh's size
        and the float32 step where it lies.

    Examples
    --------
    >>> import pyvista as pv
    >>> check_points(pv.Sphere(center=(1e7, 0, 0), radius=0.5))
    Traceback (most recent call last):
    ...
    shadekit.errors.MeshError: the mesh spans 1 at coordinates up to 1e+07, where float32 (VTK's points) steps by 1: ...
    """
    points = np.asarray(mesh.points, dtype=np.float64)
    finite = np.isfinite(points).all(axis=1)
    if not finite.all():
        raise MeshError(f"the mesh has {int(np.count_nonzero(~finite))} points with NaN or inf coordinates")
    if points.size == 0:
        return points
    largest = float(np.abs(points).max())
    if largest > MAX_VTK_COORDINATE:
        raise MeshError(
            f"the mesh has coordinates up to {largest:.3g}, beyond the {MAX_VTK_COORDINATE:g} that VTK's float32 "
            "pipeline can draw; scale or translate it nearer the origin"
        )
    extent = float((points.max(axis=0) - points.min(axis=0)).max())
    step = float(np.spacing(np.float32(largest)))
    if 0 < extent < 2 * step:
        raise MeshError(
            f"the mesh spans {extent:.3g} at coordinates up to {largest:.3g}, where float32 (VTK's points) steps by "
            f"{step:.3g}: it collapses in VTK; translate it nearer the origin"
        )
    return points


#: Components of a mesh's own normals beyond this are normalized before interpolation (float32 holds 3.4e38).
_LARGEST_GIVEN_NORMAL = 1e30


def given_point_normals(mesh: pv.PolyData) -> np.ndarray:
    """The mesh's own ``Normals`` point array (``normals="mesh"``) as given, checked, ``(P, 3)`` float64.

    Raises
    ------
    MeshError
        When the array is missing, not numeric, not one 3-vector per point, or holds NaN or inf.

    Examples
    --------
    >>> import pyvista as pv
    >>> sphere = pv.Sphere()
    >>> sphere.point_data["Normals"] = sphere.points[:, :2]
    >>> given_point_normals(sphere)
    Traceback (most recent call last):
    ...
    shadekit.errors.MeshError: normals='mesh': the 'Normals' point array must have shape (842, 3), got shape (842, 2)
    """
    own = mesh.point_data.get("Normals")
    if own is None:
        raise MeshError("normals='mesh' asks for the mesh's own point normals, but it has no 'Normals' point array")
    what = "normals='mesh': the 'Normals' point array"
    try:
        normals = np.asarray(own, dtype=np.float64)
    except (TypeError, ValueError):
        raise MeshError(f"{what} must be numeric, got dtype {np.asarray(own).dtype}") from None
    if normals.shape != (mesh.n_points, 3):
        raise MeshError(f"{what} must have shape ({mesh.n_points}, 3), got shape {normals.shape}")
    finite = np.isfinite(normals).all(axis=1)
    if not finite.all():
        raise MeshError(f"{what} has {int(np.count_nonzero(~finite))} rows with NaN or inf")
    return normals
