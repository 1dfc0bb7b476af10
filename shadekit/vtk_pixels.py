"""VTK's per-pixel surface as data (:class:`VTKGBuffer`), and its one route to shadekit's fragments.

:meth:`VTKPipeline.gbuffer <shadekit.VTKPipeline.gbuffer>` reads what VTK's shader lit at
each pixel (mesh and cell ids, position, normal, facing); :meth:`VTKGBuffer.to_gbuffer`
turns those pixels into a shadekit :class:`~shadekit.GBuffer` (visibility only: triangle
and barycentric weights recovered from VTK's position), so that shadekit's shaders can
light VTK's own pixels. This module renders nothing and needs no VTK.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ._arrays import row_norm
from .camera import Camera
from .errors import ValidationError
from .raster.clip import clip_matrix, project
from .raster.fragments import Fragments, interpolate, packed_surface
from .raster.gbuffer import GBuffer
from .raster.scan import resolve_fragments
from .scene import Scene, check_scene
from .surface import Surface

#: Where a :class:`VTKGBuffer`'s positions come from: VTK's value passes, or the pixel centre's ray.
POSITIONS = ("vtk", "ray")


@dataclass(frozen=True, eq=False)
class VTKGBuffer:
    """VTK's own per-pixel surface: what its shader lit at each pixel.

    Arrays are ``(H, W, ...)``, row 0 at the top; off the surface (``mask`` false)
    positions and normals are 0 and ids are -1.

    Attributes
    ----------
    mask : (H, W) bool
        Pixels covered by a surface.
    actor_id, cell_id : (H, W) int
        Which mesh of the scene and which of its cells (polygons) each pixel shows.
    position : (H, W, 3) float64
        World position: VTK's interpolated point coordinates (float32 precision), or
        computed from the camera (see ``positions``).
    normal : (H, W, 3) float64 or None
        The unit normal VTK's shader lights the pixel with: the interpolated point normal
        (Gouraud, Phong) or the cell normal (flat), flipped on back faces as VTK's
        two-sided lighting does; ``None`` when not read (``gbuffer(normals=False)``).
    front_facing : (H, W) bool
        Whether the pixel's polygon faces the camera (its vertex order is
        counter-clockwise on screen, as OpenGL's ``gl_FrontFacing``).
    shading : str
        The shading the normals are for.
    positions : {"vtk", "ray"}
        Where ``position`` comes from: VTK's interpolated positions (value passes), or
        the point of the pixel's cell under the pixel centre (:func:`~shadekit.vtk_pixels.cell_points`).
    fans : tuple of (N,) int and (N, 3) float64, or None
        The triangle of each covered pixel's cell fan and its barycentric weights (the
        pixels in ``np.flatnonzero(mask)`` order), where they were found with the
        positions (:func:`~shadekit.vtk_pixels.ray_fragments`); :meth:`to_gbuffer`
        finds them otherwise.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> gb = sk.vtk_gbuffer(sk.Scene(pv.Sphere(), window_size=(64, 48)))
    >>> gb.position.shape, bool(gb.front_facing[gb.mask].all())
    ((48, 64, 3), True)
    """

    mask: np.ndarray
    actor_id: np.ndarray
    cell_id: np.ndarray
    position: np.ndarray
    normal: np.ndarray | None
    front_facing: np.ndarray
    shading: str
    positions: str = "vtk"
    fans: tuple[np.ndarray, np.ndarray] | None = None

    def to_gbuffer(self, scene: Scene) -> GBuffer:
        """Turn VTK's pixels into shadekit's :class:`~shadekit.GBuffer`, for shadekit's shaders to light.

        Each covered pixel becomes a fragment of VTK's mesh, cell and facing; its
        triangle (of the cell's fan in ``surface.triangles``) and barycentric weights are
        those found with the positions (``fans``), or else recovered from VTK's
        interpolated world position (with ``positions="ray"``: found again on the pixel
        centre's ray). Depth plays no part in shading and is left at 0.

        Parameters
        ----------
        scene : Scene
            The scene VTK rendered (the same meshes, in the same order).

        Returns
        -------
        GBuffer

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> from shadekit.raster import shade
        >>> scene = sk.Scene(pv.Sphere(), lights=sk.Headlight(), window_size=(64, 48))
        >>> vtk_pixels = sk.vtk_gbuffer(scene).to_gbuffer(scene)
        >>> rgb, overflow = shade(vtk_pixels, scene, "phong", model="vtk")
        >>> rgb.shape == (int(vtk_pixels.mask.sum()), 3)
        True
        """
        check_scene(scene)
        h, w = self.mask.shape
        if scene.window_size != (w, h) or self.actor_id.max(initial=-1) >= len(scene.actors):
            raise ValidationError(
                f"this VTK G-buffer ({w}x{h}, meshes up to {int(self.actor_id.max())}) is not "
                f"of this scene ({scene.window_size[0]}x{scene.window_size[1]}, "
                f"{len(scene.actors)} meshes)"
            )
        index = np.flatnonzero(self.mask.ravel())
        actor = self.actor_id.ravel()[index]
        cell = self.cell_id.ravel()[index].astype(np.int64)
        if self.fans is not None:
            triangle, bary = self.fans
        else:
            at = None if self.positions == "ray" else self.position.reshape(-1, 3)[index]
            triangle, bary = _pixel_fans(scene, (w, h), index, actor, cell, at)
        surfaces = tuple(a.surface() for a in scene.actors)
        frags = Fragments(
            index=index,
            actor=actor.astype(np.int16),
            triangle=triangle,
            cell=cell,
            barycentric=bary,
            depth=np.zeros(index.size),
            front_facing=self.front_facing.ravel()[index],
        )
        return GBuffer(scene.window_size, frags, surfaces)


def _fans(surf: Surface) -> tuple[np.ndarray, np.ndarray]:
    """Each cell's first triangle in ``surf.triangles`` and how many its fan has (made once per surface)."""
    fans = _FANS.get(surf)
    if fans is None:
        cells = np.arange(surf.cell_normals.shape[0])
        first = np.searchsorted(surf.triangle_cells, cells, side="left")
        fans = _FANS[surf] = (first, np.searchsorted(surf.triangle_cells, cells, side="right") - first)
    return fans


# Surface -> its fans; a Surface is replaced (and its entry dropped) when its mesh changes.
_FANS: weakref.WeakKeyDictionary[Surface, tuple[np.ndarray, np.ndarray]] = weakref.WeakKeyDictionary()


def _fan_triangle(
    surf: Surface, cells: np.ndarray, weights: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
) -> tuple[np.ndarray, np.ndarray]:
    """The triangle of each polygon ``cells[i]`` that pixel ``i`` shows, and its barycentric weights.

    Polygons are fans of ``surf.triangles`` (``surf.triangle_cells`` is sorted).
    ``weights(tri)`` gives each pixel's ``(n, 3)`` weights in the triangles ``tri`` (one
    per pixel; NaN in a triangle of no area) and a score; the fan triangle of the highest
    score is the one shown.
    """
    starts, counts = _fans(surf)
    first, count = starts[cells], counts[cells]
    if count.max(initial=1) == 1:  # every cell a triangle: no fan to choose from
        bary = weights(first)[0]
        return first, np.where(np.isfinite(bary), bary, 0.0)
    best_tri = first.copy()
    best_bary = np.zeros((cells.size, 3))
    best_score = np.full(cells.size, -np.inf)
    for k in range(int(count.max(initial=1))):
        ok = k < count
        tri = np.where(ok, first + k, first)
        bary, score = weights(tri)
        score = np.where(ok & np.isfinite(score), score, -np.inf)
        better = score > best_score
        best_tri[better], best_bary[better], best_score[better] = tri[better], bary[better], score[better]
    return best_tri, best_bary


def _weights_at(surf: Surface, points: np.ndarray) -> Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """Barycentric weights of ``points`` (world, one per pixel) in given triangles: their projection on each plane.

    The score is minus the distance from the point to the triangle (to the point of the
    triangle that the weights, clipped to the triangle, give): a point VTK interpolated
    lies on the triangle it was drawn from, to float32 rounding, and a folded polygon's
    other triangle can hold the point's projection on its own plane.
    """

    def weights(tri: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a, b, c = (surf.points[surf.triangles[tri, i]] for i in range(3))
        e1, e2, p = b - a, c - a, points - a
        d11, d12, d22 = (np.einsum("ij,ij->i", x, y) for x, y in ((e1, e1), (e1, e2), (e2, e2)))
        dp1, dp2 = np.einsum("ij,ij->i", p, e1), np.einsum("ij,ij->i", p, e2)
        det = d11 * d22 - d12 * d12
        safe = np.where(det > 0, det, 1.0)
        w1 = (d22 * dp1 - d12 * dp2) / safe
        w2 = (d11 * dp2 - d12 * dp1) / safe
        bary = np.where((det > 0)[:, None], np.stack([1.0 - w1 - w2, w1, w2], axis=1), np.nan)
        inside = np.maximum(bary, 0.0)
        inside /= inside.sum(axis=1, keepdims=True)  # the weights sum to 1: one of them is positive
        on_triangle = a + inside[:, 1:2] * e1 + inside[:, 2:3] * e2
        return bary, -row_norm(points - on_triangle)

    return weights


def _flat_triangles(surf: Surface) -> np.ndarray:
    """Which triangles of ``surf`` have no area (a repeated point, or three in a line): ``(T,)`` bool, made once."""
    flat = _FLAT.get(surf)
    if flat is None:
        a, b, c = (surf.points[surf.triangles[:, i]] for i in range(3))
        flat = _FLAT[surf] = np.all(np.cross(b - a, c - a) == 0.0, axis=1)
    return flat


# Surface -> its triangles of no area; dropped with the Surface.
_FLAT: weakref.WeakKeyDictionary[Surface, np.ndarray] = weakref.WeakKeyDictionary()


def _weights_on_rays(
    surf: Surface, pixels: np.ndarray, matrix: np.ndarray, width: int, height: int
) -> Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """Barycentric weights, in given triangles, of where the rays through the centres of ``pixels`` meet their planes.

    The score puts the triangles that hold the pixel centre first, the nearest of them
    first (as the depth test keeps it: the fan of a folded polygon can cover a pixel
    twice), and then the others by their smallest weight (a pixel at a polygon's edge,
    covered on llvmpipe's snapped grid).
    """
    packed = packed_surface(surf)
    triangles, clip = packed.triangles, project(surf.points, matrix, width, height, uploaded=packed.uploaded).clip
    one_mesh = np.zeros(pixels.size, np.int16)

    def weights(tri: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        bary, cell, depth = np.empty((tri.size, 3)), np.empty(tri.size, np.int64), np.empty(tri.size)
        resolve_fragments(
            0, pixels, one_mesh, tri, triangles, clip, surf.triangle_cells, width, height, cell, bary, depth
        )
        bary[_flat_triangles(surf)[tri]] = np.nan
        smallest = bary.min(axis=1)
        return bary, np.where(smallest >= 0.0, 2.0 - depth, smallest)

    return weights


def _pixel_fans(
    scene: Scene, size: tuple[int, int], index: np.ndarray, actor: np.ndarray, cell: np.ndarray, at: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """The fan triangle and barycentric weights of the pixels ``index`` (flat, of a window of ``size``), showing
    cell ``cell`` of mesh ``actor``: on the pixel centres' rays, or at the world points ``at`` where given."""
    w, h = size
    triangle, bary = np.empty(index.size, dtype=np.int64), np.empty((index.size, 3))
    matrix = clip_matrix(scene.camera, w / h)
    for k, actor_k in enumerate(scene.actors):
        here = np.flatnonzero(actor == k)
        if here.size == 0:
            continue
        surf = actor_k.surface()
        weights = _weights_on_rays(surf, index[here], matrix, w, h) if at is None else _weights_at(surf, at[here])
        triangle[here], bary[here] = _fan_triangle(surf, cell[here], weights)
    return triangle, bary


def ray_fragments(
    scene: Scene, actor_id: np.ndarray, cell_id: np.ndarray
) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """:func:`cell_points`, and the fan triangle and weights each covered pixel's point was interpolated with.

    Returns
    -------
    points : (H, W, 3) float64
        As :func:`cell_points`.
    fans : tuple of (N,) int and (N, 3) float64
        The triangle (of ``surface.triangles``) and barycentric weights of each covered
        pixel (``actor_id >= 0``, in ``np.flatnonzero`` order): a :class:`VTKGBuffer`'s ``fans``.

    Examples
    --------
    >>> import numpy as np, pyvista as pv, shadekit as sk
    >>> plane = pv.Plane(i_size=4, j_size=4, i_resolution=1, j_resolution=1)  # z = 0, filling the window
    >>> scene = sk.Scene(plane, camera=sk.Camera(position=(0, 0, 2)), window_size=(8, 6))
    >>> points, (triangle, bary) = ray_fragments(scene, np.zeros((6, 8), int), np.zeros((6, 8), int))
    >>> triangle.shape, bool(np.allclose(bary.sum(axis=1), 1.0))
    ((48,), True)
    """
    h, w = actor_id.shape
    index = np.flatnonzero(actor_id.ravel() >= 0)
    actor, cell = actor_id.ravel()[index], cell_id.ravel()[index].astype(np.int64)
    triangle, bary = _pixel_fans(scene, (w, h), index, actor, cell, None)
    out = np.zeros((h * w, 3))
    for k, actor_k in enumerate(scene.actors):
        here = np.flatnonzero(actor == k)
        if here.size == 0:
            continue
        surf = actor_k.surface()
        position = np.empty((here.size, 3))
        interpolate(bary[here], triangle[here], surf.triangles, surf.points, position)
        out[index[here]] = position
    return out.reshape(h, w, 3), (triangle, bary)


def cell_points(scene: Scene, actor_id: np.ndarray, cell_id: np.ndarray) -> np.ndarray:
    """The point of each pixel's cell under the pixel centre: ``(H, W, 3)`` float64, 0 where ``actor_id`` is -1.

    OpenGL interpolates a fragment's attributes perspective-correctly at the pixel centre,
    which puts VTK's interpolated position where the ray through the pixel centre meets
    the triangle. This computes that point in float64 from the camera and the cell's
    points (shadekit's rasterizer's weights, :func:`~shadekit.raster.scan.resolve_fragments`),
    so that VTK's pixels need only their ids: it is VTK's position without VTK's float32
    rounding (``tests/test_vtk_pixels.py`` compares the two). A polygon's point is on
    the triangle of its fan that holds the pixel centre, the nearest where two do (a
    folded polygon), leaving out triangles of no area.

    Parameters
    ----------
    scene : Scene
        The scene the ids were rendered from (its camera and meshes).
    actor_id, cell_id : (H, W) int
        Which mesh and which of its cells each pixel shows (-1 off the surface), as
        :meth:`VTKPipeline.cell_ids <shadekit.VTKPipeline.cell_ids>` reads them.

    Examples
    --------
    >>> import numpy as np, pyvista as pv, shadekit as sk
    >>> plane = pv.Plane(i_size=4, j_size=4, i_resolution=1, j_resolution=1)  # z = 0, filling the window
    >>> scene = sk.Scene(plane, camera=sk.Camera(position=(0, 0, 2)), window_size=(8, 6))
    >>> points = cell_points(scene, np.zeros((6, 8), int), np.zeros((6, 8), int))
    >>> half = 2 * np.tan(np.radians(15))  # half the view's height at distance 2 (VTK's 30-degree view angle)
    >>> corner = (-7 / 8 * half * 8 / 6, 5 / 6 * half, 0.0)  # the top left pixel's centre: (-7/8, 5/6) on the screen
    >>> bool(np.allclose(points[0, 0], corner)), bool(np.allclose(points[..., 2], 0.0))
    (True, True)
    """
    return ray_fragments(scene, actor_id, cell_id)[0]


def front_facing(cam: Camera, normals: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """Decide whether geometric cell normals face the camera at the given positions (OpenGL's ``gl_FrontFacing``).

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> front_facing(sk.Camera(position=(0, 0, 5)), np.array([[0, 0, 1.0], [0, 0, -1.0]]), np.zeros((2, 3))).tolist()
    [True, False]
    """
    if cam.parallel_projection:
        toward_eye = -np.asarray(cam.direction_of_projection)
    else:
        toward_eye = np.asarray(cam.position) - positions
    return np.einsum("ij,ij->i", normals, np.broadcast_to(toward_eye, positions.shape)) >= 0
