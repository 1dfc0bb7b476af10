"""Fragments: the rasterizer's hand-off to shading, visibility only, and what shaders interpolate from it.

A :class:`Fragments` says which triangle of which mesh each covered pixel shows, with
the perspective-correct barycentric weights of its three points (as PyTorch3D's
``Fragments``); it holds no surface attribute. A shader interpolates what it needs
(positions, normals, colours) from the mesh's :class:`~shadekit.Surface` with these
weights, so a flat render never asks for point normals.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from .._jit import jit
from ..surface import Surface


class Fragments(NamedTuple):
    """The covered pixels of a :class:`~shadekit.GBuffer`, in row-major order (row 0 at the top).

    Attributes
    ----------
    index : (N,) int64
        Flat pixel index ``row * width + column``.
    actor : (N,) int16
        Index of the mesh in ``scene.actors``.
    triangle : (N,) int64
        Triangle of that mesh's :class:`~shadekit.Surface` (``surface.triangles``).
    cell : (N,) int64
        The mesh's cell (polygon) the triangle belongs to.
    barycentric : (N, 3) float64
        Perspective-correct weights of the triangle's three points (in
        ``surface.triangles`` order), summing to 1.
    depth : (N,) float64
        Window depth in [0, 1] at the pixel centre (what OpenGL's depth buffer holds,
        before its rounding to 24 or 32 bits).
    front_facing : (N,) bool
        Counter-clockwise on screen, OpenGL's front face.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> frag = sk.rasterize(sk.Scene(pv.Sphere(), window_size=(40, 30))).fragments
    >>> frag._fields
    ('index', 'actor', 'triangle', 'cell', 'barycentric', 'depth', 'front_facing')
    """

    index: np.ndarray  # type: ignore[assignment]  # the field shadows tuple.index, as it always has
    actor: np.ndarray
    triangle: np.ndarray
    cell: np.ndarray
    barycentric: np.ndarray
    depth: np.ndarray
    front_facing: np.ndarray

    def subset(self, sel: np.ndarray | None) -> Fragments:
        """Select fragments by an index or boolean array (all of them for ``None``).

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> frag = sk.rasterize(sk.Scene(pv.Sphere(), window_size=(40, 30))).fragments
        >>> bool(frag.subset(frag.front_facing).front_facing.all())
        True
        """
        return self if sel is None else Fragments(*(a[sel] for a in self))


@jit(parallel=True, nogil=True)
def interpolate(barycentric, tri_ids, triangles, values, out):  # pragma: no cover - compiled
    """Interpolate in place: ``out[f] = sum_i barycentric[f, i] * values[triangles[tri_ids[f], i]]`` (compiled)."""
    for f in numba.prange(tri_ids.shape[0]):
        t = tri_ids[f]
        i0, i1, i2 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        b0, b1, b2 = barycentric[f, 0], barycentric[f, 1], barycentric[f, 2]
        for c in range(values.shape[1]):
            out[f, c] = b0 * values[i0, c] + b1 * values[i1, c] + b2 * values[i2, c]


@jit(parallel=True, nogil=True)
def interpolate_unit(barycentric, tri_ids, cells, triangles, normals, cell_normals, out):  # pragma: no cover
    """Interpolate unit normals in place: :func:`interpolate`, renormalized; the cell normal where they cancel."""
    for f in numba.prange(tri_ids.shape[0]):
        t = tri_ids[f]
        i0, i1, i2 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        b0, b1, b2 = barycentric[f, 0], barycentric[f, 1], barycentric[f, 2]
        nx = b0 * normals[i0, 0] + b1 * normals[i1, 0] + b2 * normals[i2, 0]
        ny = b0 * normals[i0, 1] + b1 * normals[i1, 1] + b2 * normals[i2, 1]
        nz = b0 * normals[i0, 2] + b1 * normals[i1, 2] + b2 * normals[i2, 2]
        length = np.sqrt(nx * nx + ny * ny + nz * nz)
        if length > 1e-12:
            inv = 1.0 / length
            out[f, 0], out[f, 1], out[f, 2] = nx * inv, ny * inv, nz * inv
        else:
            c = cells[f]
            out[f, 0], out[f, 1], out[f, 2] = cell_normals[c, 0], cell_normals[c, 1], cell_normals[c, 2]


def interpolated(frag: Fragments, triangles: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Interpolate point values over each fragment's triangle with its barycentric weights.

    Parameters
    ----------
    frag : Fragments
        Fragments of one mesh.
    triangles : (T, 3) int array
        The mesh's triangles (``surface.triangles``), which ``frag.triangle`` indexes.
    values : (P, C) array
        One row per point.

    Returns
    -------
    (N, C) float64

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), window_size=(40, 30))
    >>> frag, surf = sk.rasterize(scene).fragments, scene.actors[0].surface()
    >>> interpolated(frag, surf.triangles, surf.points).shape == (frag.index.size, 3)
    True
    """
    out = np.empty((frag.triangle.shape[0], values.shape[1]))
    interpolate(frag.barycentric, frag.triangle, triangles, np.ascontiguousarray(values, dtype=np.float64), out)
    return out


def fragment_positions(frag: Fragments, surf: Surface) -> np.ndarray:
    """Interpolate the world position of each fragment from its triangle's points (perspective-correct).

    Examples
    --------
    >>> import numpy as np, pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(radius=0.5), window_size=(40, 30))
    >>> p = fragment_positions(sk.rasterize(scene).fragments, scene.actors[0].surface())
    >>> bool(np.all(np.linalg.norm(p, axis=1) <= 0.5 + 1e-12))
    True
    """
    return interpolated(frag, surf.triangles, surf.points)


def fragment_normals(frag: Fragments, surf: Surface) -> np.ndarray:
    """Interpolate the unit normal of each fragment: point normals, renormalized (not flipped on back faces).

    Where the interpolated point normals cancel (length below 1e-12) the cell normal is
    used.

    Examples
    --------
    >>> import numpy as np, pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), window_size=(40, 30))
    >>> n = fragment_normals(sk.rasterize(scene).fragments, scene.actors[0].surface())
    >>> bool(np.allclose(np.linalg.norm(n, axis=1), 1.0))
    True
    """
    out = np.empty((frag.triangle.shape[0], 3))
    interpolate_unit(
        frag.barycentric, frag.triangle, frag.cell, surf.triangles, surf.point_normals, surf.cell_normals, out
    )
    return out
