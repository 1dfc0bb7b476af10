"""VTK's per-pixel surface as data (:class:`VTKGBuffer`), and its one route to shadekit's fragments.

:meth:`VTKPipeline.gbuffer <shadekit.VTKPipeline.gbuffer>` reads what VTK's shader lit at
each pixel (mesh and cell ids, position, normal, facing); :meth:`VTKGBuffer.to_gbuffer`
turns those pixels into a shadekit :class:`~shadekit.GBuffer` (visibility only: triangle
and barycentric weights recovered from VTK's position), so that shadekit's shaders can
light VTK's own pixels. This module renders nothing and needs no VTK.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .camera import Camera
from .errors import ValidationError
from .raster.fragments import Fragments
from .raster.gbuffer import GBuffer
from .scene import Scene, check_scene
from .surface import Surface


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
        World position (VTK's interpolated point coordinates, float32 precision).
    normal : (H, W, 3) float64 or None
        The unit normal VTK's shader lights the pixel with: the interpolated point normal
        (Gouraud, Phong) or the cell normal (flat), flipped on back faces as VTK's
        two-sided lighting does; ``None`` when not read (``gbuffer(normals=False)``).
    front_facing : (H, W) bool
        Whether the pixel's polygon faces the camera (its vertex order is
        counter-clockwise on screen, as OpenGL's ``gl_FrontFacing``).
    shading : str
        The shading the normals are for.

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

    def to_gbuffer(self, scene: Scene) -> GBuffer:
        """Turn VTK's pixels into shadekit's :class:`~shadekit.GBuffer`, for shadekit's shaders to light.

        Each covered pixel becomes a fragment of VTK's mesh, cell and facing; its
        triangle (of the cell's fan in ``surface.triangles``) and barycentric weights are
        recovered from VTK's interpolated world position. Depth plays no part in
        shading and is left at 0.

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
        position = self.position.reshape(-1, 3)[index]
        triangle = np.empty(index.size, dtype=np.int64)
        bary = np.empty((index.size, 3))
        surfaces = tuple(a.surface() for a in scene.actors)
        for k, surf in enumerate(surfaces):
            here = actor == k
            triangle[here], bary[here] = _fan_triangle(surf, cell[here], position[here])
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


def _fan_triangle(surf: Surface, cells: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The triangle of each polygon ``cells[i]`` that holds ``points[i]``, and its barycentric weights.

    Polygons are fans of ``surf.triangles`` (``surf.triangle_cells`` is sorted); the fan
    triangle whose smallest weight is largest is the one the point lies in.
    """
    first = np.searchsorted(surf.triangle_cells, cells, side="left")
    count = np.searchsorted(surf.triangle_cells, cells, side="right") - first
    best_tri = first.copy()
    best_bary = np.zeros((cells.size, 3))
    best_score = np.full(cells.size, -np.inf)
    for k in range(int(count.max(initial=1))):
        ok = k < count
        tri = np.where(ok, first + k, first)
        a, b, c = (surf.points[surf.triangles[tri, i]] for i in range(3))
        e1, e2, p = b - a, c - a, points - a
        d11, d12, d22 = (np.einsum("ij,ij->i", x, y) for x, y in ((e1, e1), (e1, e2), (e2, e2)))
        dp1, dp2 = np.einsum("ij,ij->i", p, e1), np.einsum("ij,ij->i", p, e2)
        det = d11 * d22 - d12 * d12
        safe = np.where(det > 0, det, 1.0)
        w1 = (d22 * dp1 - d12 * dp2) / safe
        w2 = (d11 * dp2 - d12 * dp1) / safe
        bary = np.stack([1.0 - w1 - w2, w1, w2], axis=1)
        score = np.where(ok & (det > 0), bary.min(axis=1), -np.inf)
        better = score > best_score
        best_tri[better], best_bary[better], best_score[better] = tri[better], bary[better], score[better]
    return best_tri, best_bary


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
