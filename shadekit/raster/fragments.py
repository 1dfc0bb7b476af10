"""Fragments: the rasterizer's hand-off to shading, visibility only, and what shaders interpolate from it.

A :class:`Fragments` says which triangle of which mesh each covered pixel shows, with
the perspective-correct barycentric weights of its three points (as PyTorch3D's
``Fragments``); it holds no surface attribute. A shader interpolates what it needs
(positions, normals, colours) from the mesh's :class:`~shadekit.Surface` with these
weights, so a flat render never asks for point normals.
"""

from __future__ import annotations

import weakref
from typing import NamedTuple

import numpy as np
from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic

from .._jit import jit, nonnegative, parallel_for
from ..errors import MeshError
from ..surface import Surface
from .clip import shift_scale


class PackedSurface(NamedTuple):
    """Camera-independent buffers of a surface in the layouts the kernels read."""

    triangles: np.ndarray  # (T, 3) int32: half the memory traffic of int64
    uploaded: tuple[np.ndarray, np.ndarray | None]  # the points as VTK uploads them (clip.shift_scale)


def packed_surface(surf: Surface) -> PackedSurface:
    """The surface's packed buffers, made once and cached with the surface.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> surf = sk.MeshActor(pv.Sphere()).surface()
    >>> packed_surface(surf).triangles.dtype, packed_surface(surf) is packed_surface(surf)
    (dtype('int32'), True)
    """
    packed = _PACKED.get(surf)
    if packed is None:
        if surf.triangles.shape[0] >= 2**30 or surf.points.shape[0] >= 2**31:
            raise MeshError(
                f"the rasterizer takes meshes of under 2**30 triangles and 2**31 points, this one has "
                f"{surf.triangles.shape[0]} triangles and {surf.points.shape[0]} points"
            )
        triangles = np.ascontiguousarray(surf.triangles, dtype=np.int32)
        packed = _PACKED[surf] = PackedSurface(triangles, shift_scale(surf.points))
    return packed


# Surface -> packed buffers; a Surface is replaced (and its entry dropped) when its mesh changes.
_PACKED: weakref.WeakKeyDictionary[Surface, PackedSurface] = weakref.WeakKeyDictionary()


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


@intrinsic
def prefetch_row(typingctx, array, row):  # pragma: no cover - compiled
    """Ask the CPU to bring the first element of ``array[row]`` into its caches (``llvm.prefetch``), in a kernel.

    A hint only: nothing is read or changed. The fragment kernels read the mesh in pixel
    order, which jumps across its arrays; asking for the rows of a fragment some way
    ahead overlaps those waits for memory.
    """
    sig = types.void(array, row)

    def codegen(context, builder, signature, args):
        aryty = signature.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        index = [context.cast(builder, args[1], signature.args[1], types.intp)]
        index += [context.get_constant(types.intp, 0)] * (aryty.ndim - 1)
        pointer = cgutils.get_item_pointer(context, builder, aryty, ary, index, wraparound=False)
        i8p, i32 = ir.IntType(8).as_pointer(), ir.IntType(32)
        fn = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32]), "llvm.prefetch.p0"
        )
        # read, keep in all cache levels, data cache
        builder.call(fn, [builder.bitcast(pointer, i8p), ir.Constant(i32, 0), ir.Constant(i32, 3), ir.Constant(i32, 1)])
        return context.get_dummy_value()

    return sig, codegen


#: How many fragments ahead the fragment kernels ask for the vertex rows (twice as far for the triangle's row).
PREFETCH_AHEAD = 16


def interpolate(
    barycentric: np.ndarray, tri_ids: np.ndarray, triangles: np.ndarray, values: np.ndarray, out: np.ndarray
) -> None:
    """Interpolate in place: ``out[f] = sum_i barycentric[f, i] * values[triangles[tri_ids[f], i]]`` (compiled)."""
    args = barycentric, tri_ids, triangles, values, out
    parallel_for(_interpolate_part, tri_ids.shape[0], *args, item_ns=10)  # 20,000 fragments in 0.2 ms


@jit(nogil=True)
def _interpolate_part(lo, hi, barycentric, tri_ids, triangles, values, out):  # pragma: no cover - compiled
    """The fragments ``lo .. hi - 1`` of :func:`interpolate`."""
    for f in range(lo, hi):
        f = nonnegative(f)
        t = tri_ids[f]
        i0, i1, i2 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        b0, b1, b2 = barycentric[f, 0], barycentric[f, 1], barycentric[f, 2]
        for c in range(values.shape[1]):
            out[f, c] = b0 * values[i0, c] + b1 * values[i1, c] + b2 * values[i2, c]


def interpolate_surface(
    barycentric: np.ndarray,
    tri_ids: np.ndarray,
    cells: np.ndarray,
    triangles: np.ndarray,
    points: np.ndarray,
    normals: np.ndarray,
    cell_normals: np.ndarray,
    front: np.ndarray,
    out_position: np.ndarray,
    out_normal: np.ndarray,
) -> None:
    """Interpolate positions and unit normals in place, in one pass over the fragments (compiled).

    ``out_position[f]`` is :func:`interpolate` of ``points`` (skipped when
    ``out_position`` has no rows); ``out_normal[f]`` is :func:`interpolate` of
    ``normals``, renormalized, or the cell normal where they cancel (length below
    1e-12), negated where ``front[f]`` is false (``front`` empty: never).
    """
    args = barycentric, tri_ids, cells, triangles, points, normals, cell_normals, front, out_position, out_normal
    parallel_for(_interpolate_surface_part, tri_ids.shape[0], *args, item_ns=20)  # 291,404 fragments in 4.3-6 ms


@jit(nogil=True)
def _interpolate_surface_part(
    lo, hi, barycentric, tri_ids, cells, triangles, points, normals, cell_normals, front, out_position, out_normal
):  # pragma: no cover - compiled
    """The fragments ``lo .. hi - 1`` of :func:`interpolate_surface`."""
    positions = out_position.shape[0] > 0
    two_sided = front.shape[0] > 0
    n = tri_ids.shape[0]
    for f in range(lo, hi):
        f = nonnegative(f)
        if f + 2 * PREFETCH_AHEAD < n:
            prefetch_row(triangles, tri_ids[f + 2 * PREFETCH_AHEAD])
        if f + PREFETCH_AHEAD < n:
            ahead = tri_ids[f + PREFETCH_AHEAD]
            for j in range(3):
                prefetch_row(normals, triangles[ahead, j])
                if positions:
                    prefetch_row(points, triangles[ahead, j])
        t = tri_ids[f]
        i0, i1, i2 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        b0, b1, b2 = barycentric[f, 0], barycentric[f, 1], barycentric[f, 2]
        if positions:
            for c in range(3):
                out_position[f, c] = b0 * points[i0, c] + b1 * points[i1, c] + b2 * points[i2, c]
        nx = b0 * normals[i0, 0] + b1 * normals[i1, 0] + b2 * normals[i2, 0]
        ny = b0 * normals[i0, 1] + b1 * normals[i1, 1] + b2 * normals[i2, 1]
        nz = b0 * normals[i0, 2] + b1 * normals[i1, 2] + b2 * normals[i2, 2]
        length = np.sqrt(nx * nx + ny * ny + nz * nz)
        if length > 1e-12:
            inv = 1.0 / length
            nx, ny, nz = nx * inv, ny * inv, nz * inv
        else:
            c = cells[f]
            nx, ny, nz = cell_normals[c, 0], cell_normals[c, 1], cell_normals[c, 2]
        if two_sided and not front[f]:
            nx, ny, nz = -nx, -ny, -nz
        out_normal[f, 0], out_normal[f, 1], out_normal[f, 2] = nx, ny, nz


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
    return _surface(frag, surf, False, False)[1]


def fragment_positions_normals(
    frag: Fragments, surf: Surface, two_sided: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`fragment_positions` and :func:`fragment_normals` in one pass, the normals negated on back faces when ``two_sided``.

    The values are those of the two functions bit for bit (a negated normal for a back
    face with ``two_sided``, as two-sided lighting takes it), read from the mesh once.

    Examples
    --------
    >>> import numpy as np, pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), window_size=(40, 30))
    >>> frag, surf = sk.rasterize(scene).fragments, scene.actors[0].surface()
    >>> p, n = fragment_positions_normals(frag, surf)
    >>> bool(np.array_equal(p, fragment_positions(frag, surf)) and np.array_equal(n, fragment_normals(frag, surf)))
    True
    """
    return _surface(frag, surf, True, two_sided)


def _surface(frag: Fragments, surf: Surface, positions: bool, two_sided: bool) -> tuple[np.ndarray, np.ndarray]:
    """The fused pass of :func:`fragment_positions_normals` (positions skipped unless asked for)."""
    n = frag.triangle.shape[0]
    out_position = np.empty((n if positions else 0, 3))
    out_normal = np.empty((n, 3))
    front = frag.front_facing if two_sided and not frag.front_facing.all() else _ALL_FRONT
    interpolate_surface(
        frag.barycentric,
        frag.triangle,
        frag.cell,
        packed_surface(surf).triangles,  # int32: half the bytes of the random reads of int64
        surf.points,
        surf.shader_normals,  # as VTK's fragment shader: interpolated as given, then normalized
        surf.cell_normals,
        front,
        out_position,
        out_normal,
    )
    return out_position, out_normal


_ALL_FRONT = np.zeros(0, np.bool_)
