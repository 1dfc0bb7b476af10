"""The polygons of a mesh: the one place shadekit reads VTK's cell arrays.

Every other module (normals, surfaces, mesh actors, mesh files) takes its polygons from
here: :func:`polygons` turns any PyVista or VTK mesh into a polygon-only ``PolyData``
(refusing point ids the mesh does not have), :func:`polygon_arrays` fans its polygons
into triangles, and :func:`polygon_corners` lists the corners of each polygon.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyvista as pv

from .errors import MeshError


def dataset(mesh: Any) -> pv.DataSet:
    """Wrap ``mesh`` as a PyVista dataset (VTK objects wrapped), or raise a MeshError.

    Examples
    --------
    >>> import vtk
    >>> type(dataset(vtk.vtkPolyData())).__name__
    'PolyData'
    """
    if isinstance(mesh, pv.DataSet):
        return mesh
    try:
        wrapped = pv.wrap(mesh)
    except Exception:
        wrapped = None
    if not isinstance(wrapped, pv.DataSet):
        raise MeshError(f"expected a PyVista or VTK mesh, got {type(mesh).__name__}")
    return wrapped


def polygons(mesh: Any) -> pv.PolyData:
    """Extract the polygonal surface of any mesh: a ``PolyData`` with faces, or a clear error.

    Volumetric meshes give their outer surface (``extract_surface``); triangle strips
    are triangulated; lines and vertices are dropped, with their cell data. A mesh with
    no polygon at all, or with polygons that name points it does not have, is refused.

    Examples
    --------
    >>> import pyvista as pv
    >>> polygons(pv.Cube()).n_cells
    6
    >>> polygons(pv.ImageData(dimensions=(2, 2, 2))).n_cells  # a voxel's outer surface
    6
    """
    mesh = dataset(mesh)
    if isinstance(mesh, pv.PointSet):
        raise MeshError(
            f"a PointSet ({mesh.n_points} points) has no cells, so no polygons to shade; shadekit shades "
            "surfaces only (pyvista.PolyData, or any mesh with cells)"
        )
    if not isinstance(mesh, pv.PolyData):
        try:
            mesh = mesh.extract_surface(algorithm="dataset_surface")
        except TypeError:  # PyVista before the `algorithm` keyword
            mesh = mesh.extract_surface()
    check_point_ids(mesh)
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


def check_point_ids(mesh: pv.PolyData) -> None:
    """Refuse polygons or strips that name points the mesh does not have, or corrupt cell offsets.

    VTK filters read such ids out of bounds (``vtkPolyDataNormals`` corrupts the heap), and
    numpy or the compiled kernels would index past the point array. The offsets (where
    each cell's ids start) must start at 0, never decrease and end at the number of ids.

    Raises
    ------
    MeshError
        Naming how many corners refer to missing points, or what is wrong with the offsets.

    Examples
    --------
    >>> import pyvista as pv
    >>> check_point_ids(pv.PolyData([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]], faces=[3, 0, 1, 5]))
    Traceback (most recent call last):
    ...
    shadekit.errors.MeshError: 1 polygon corners refer to point ids outside 0..2 (the mesh has 3 points)
    """
    n = mesh.n_points
    for kind, cells in (("polygon", mesh.GetPolys()), ("strip", mesh.GetStrips())):
        conn = np.asarray(cells.GetConnectivityArray())
        offsets = np.asarray(cells.GetOffsetsArray())
        if offsets.size and (offsets[0] != 0 or offsets[-1] != conn.size or np.any(np.diff(offsets) < 0)):
            raise MeshError(
                f"the {kind} offsets are corrupt: they must start at 0, never decrease and end at the "
                f"{conn.size} point ids, got {offsets.size} offsets from {int(offsets[0])} to {int(offsets[-1])}"
                f"{' that decrease' if np.any(np.diff(offsets) < 0) else ''}"
            )
        if conn.size and (conn.min() < 0 or conn.max() >= n):
            bad = int(np.count_nonzero((conn < 0) | (conn >= n)))
            raise MeshError(f"{bad} {kind} corners refer to point ids outside 0..{n - 1} (the mesh has {n} points)")


def polygon_corners(mesh: pv.PolyData) -> tuple[np.ndarray, np.ndarray]:
    """List the point id of every polygon corner, and the number of corners of each polygon.

    Returns ``(connectivity (K,), sizes (C,))`` as int64: polygon ``c`` has the ``sizes[c]``
    point ids that follow those of the polygons before it (VTK's cell arrays).

    Examples
    --------
    >>> import pyvista as pv
    >>> conn, sizes = polygon_corners(pv.Plane(i_resolution=2, j_resolution=1))
    >>> conn.tolist(), sizes.tolist()
    ([0, 1, 4, 3, 1, 2, 5, 4], [4, 4])
    """
    polys = mesh.GetPolys()
    conn = np.asarray(polys.GetConnectivityArray(), dtype=np.int64)
    return conn, np.diff(np.asarray(polys.GetOffsetsArray(), dtype=np.int64))


def polygon_arrays(mesh: pv.PolyData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fan the polygons of a polygon-only PolyData into triangles.

    Returns ``(triangles (T, 3), triangle_cells (T,), offsets (C + 1,))``: polygon ``c``
    with the vertex ids ``connectivity[offsets[c]:offsets[c + 1]]`` gives the triangles
    ``(v0, vk, vk+1)``, each tagged with ``c``.

    Examples
    --------
    >>> import pyvista as pv
    >>> triangles, cells, offsets = polygon_arrays(pv.Plane(i_resolution=1, j_resolution=1))
    >>> triangles.tolist(), cells.tolist(), offsets.tolist()
    ([[0, 1, 3], [0, 3, 2]], [0, 0], [0, 4])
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
