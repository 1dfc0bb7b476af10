"""The G-buffer: what the rasterizer hands to shading, per pixel (and per covered pixel).

:func:`rasterize` runs visibility only (which triangle of which mesh is nearest at each
pixel centre); the covered pixels' triangle, cell, barycentric weights and depth are
then resolved once per pixel (:class:`~shadekit.raster.fragments.Fragments`), so shading
costs one evaluation per pixel whatever the depth complexity ("deferred" shading). The
shaders interpolate positions, normals and colours from the surfaces.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from .. import _validate as v
from .._memory import available_memory, ensure_memory
from ..errors import ValidationError
from ..scene import Scene, check_scene
from ..surface import Surface, surface_counts
from .clip import FIXED_ONE, clip_matrix, clip_triangles, is_shifted_and_scaled, move_to_sample, project
from .fragments import Fragments, fragment_normals, fragment_positions, packed_surface
from .scan import (
    BAND_ROWS,
    BIN_ENTRY_BYTES,
    DrawCall,
    Frame,
    bin_triangles,
    collect_fragments,
    count_fragments,
    raster_bands,
    resolve_fragments,
    setup_triangles,
)


@dataclass(frozen=True, eq=False)
class GBuffer:
    """Per-pixel visibility and surface attributes of a scene, as OpenGL would rasterize it.

    Images are ``(H, W)`` or ``(H, W, 3)``, row 0 at the top (as
    ``pyvista.Plotter.screenshot``). Background pixels hold -1 ids, depth 1 and zero
    vectors. ``position`` and ``normal`` are interpolated from the surfaces when first
    asked for (the fragments hold visibility only).

    Attributes
    ----------
    window_size : (width, height)
        Image size in pixels.
    fragments : Fragments
        The covered pixels as flat arrays (what shading consumes).
    surfaces : tuple of Surface
        The surface of each mesh, which ``triangle`` and ``cell`` index.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> gb = sk.rasterize(sk.Scene(pv.Sphere(), window_size=(64, 48)))
    >>> gb.triangle.shape, bool(gb.mask[24, 32]), int(gb.triangle[0, 0])
    ((48, 64), True, -1)
    """

    window_size: tuple[int, int]
    fragments: Fragments
    surfaces: tuple[Surface, ...]

    def _image(self, values: np.ndarray, fill: Any, dtype: Any) -> np.ndarray:
        w, h = self.window_size
        shape = (h * w, *values.shape[1:])
        out = np.full(shape, fill, dtype=dtype)
        out[self.fragments.index] = values
        return out.reshape((h, w, *values.shape[1:]))

    @cached_property
    def mask(self) -> np.ndarray:
        """(H, W) bool: pixels a triangle covers."""
        return self._image(np.ones(self.fragments.index.shape[0], bool), False, bool)

    @cached_property
    def actor(self) -> np.ndarray:
        """(H, W) int16: mesh index, -1 on the background."""
        return self._image(self.fragments.actor, -1, np.int16)

    @cached_property
    def triangle(self) -> np.ndarray:
        """(H, W) int64: triangle id within its mesh's surface, -1 on the background."""
        return self._image(self.fragments.triangle, -1, np.int64)

    @cached_property
    def cell(self) -> np.ndarray:
        """(H, W) int64: cell (polygon) id within its mesh, -1 on the background."""
        return self._image(self.fragments.cell, -1, np.int64)

    @cached_property
    def depth(self) -> np.ndarray:
        """(H, W) float64: window depth in [0, 1], 1 on the background (the cleared depth buffer)."""
        return self._image(self.fragments.depth, 1.0, np.float64)

    @cached_property
    def front_facing(self) -> np.ndarray:
        """(H, W) bool: the visible triangle is a front face (false on the background)."""
        return self._image(self.fragments.front_facing, False, bool)

    @cached_property
    def barycentric(self) -> np.ndarray:
        """(H, W, 3) float64: perspective-correct barycentric weights, zero on the background."""
        return self._image(self.fragments.barycentric, 0.0, np.float64)

    def _per_surface(self, attribute: Any) -> np.ndarray:
        """``attribute(fragments, surface)`` of every mesh's fragments, in fragment order."""
        frag = self.fragments
        out = np.empty((frag.index.shape[0], 3))
        for k, surf in enumerate(self.surfaces):
            sel = np.flatnonzero(frag.actor == k)
            if sel.size:
                out[sel] = attribute(frag.subset(sel), surf)
        return out

    @cached_property
    def position(self) -> np.ndarray:
        """(H, W, 3) float64: interpolated world position, zero on the background."""
        return self._image(self._per_surface(fragment_positions), 0.0, np.float64)

    @cached_property
    def normal(self) -> np.ndarray:
        """(H, W, 3) float64: interpolated unit point normal (not flipped on back faces), zero on the background."""
        return self._image(self._per_surface(fragment_normals), 0.0, np.float64)

    @property
    def coverage(self) -> float:
        """Fraction of pixels covered."""
        w, h = self.window_size
        return self.fragments.index.shape[0] / (w * h)


def _draw(frame: Frame, call: DrawCall, actor: int) -> np.ndarray:
    """Set up, bin and rasterize one draw call into the frame; returns the triangles' setup states."""
    setup = setup_triangles(call, frame.width, frame.height, BAND_ROWS)
    ensure_memory(f"binning {call.triangles.shape[0]} triangles", int(setup.counts.sum()) * BIN_ENTRY_BYTES)
    bins = bin_triangles(setup, BAND_ROWS)
    raster_bands(call, bins, frame, actor)
    return setup.state


_NO_SOURCE = np.zeros(0, np.int64)
#: Most pixels (samples) one rasterization takes.
MAX_PIXELS = 2**30
#: The largest side of the sample grid (a window of :data:`shadekit._validate.MAX_WINDOW_SIDE`, supersampled).
MAX_SAMPLES_PER_SIDE = 65536
#: Bytes per pixel of the frame buffers (float32 depth, int32 fragment code, int16 actor).
FRAME_BYTES = 10
#: Bytes per covered pixel of the fragments and their resolution (measured peak, rounded up; the
#: interpolated position and normal, 48 bytes, are now made by the shaders: :data:`~shadekit.raster.shaders.SHADING_BYTES`).
FRAGMENT_BYTES = 64


#: Bytes per triangle and per point of a mesh's raster records: per triangle the packed int32 triangles (12),
#: its setup state (1) and its bin entries (16 in setup's scratch and 12 in the bands, for each covered pixel of
#: a small triangle: about one a triangle where triangles are pixel-sized, measured 0.6), and per point its clip
#: coordinates and screen record (64). Bins beyond the count are checked again when they are made.
RASTER_MESH_BYTES = (32, 64)
#: Bytes per point of a mesh whose points VTK shifts and scales: the rasterizer keeps them shifted and scaled too,
#: in float64 (:func:`~shadekit.raster.clip.shift_scale`).
SHIFTED_POINT_BYTES = 24
#: Bytes per triangle that crosses a clip plane: its clipped pieces, their vertices and screen records.
CLIP_BYTES = 1280


def _screen_extent(points: np.ndarray, matrix: np.ndarray, width: int, height: int) -> np.ndarray | None:
    """Window ``[x_min, x_max, y_min, y_max]`` of world points; ``None`` when one is not in front of the near plane."""
    clip = np.asarray(points, np.float64) @ matrix[:, :3].T + matrix[:, 3]
    w = clip[:, 3]
    if not (np.all(w > 0) and np.all(clip[:, 2] >= -w)):
        return None
    x = (clip[:, 0] / w + 1) * (0.5 * width)
    y = (clip[:, 1] / w + 1) * (0.5 * height)
    return np.array([x.min(), x.max(), y.min(), y.max()])


def covered_bound(scene: Scene, width: int, height: int, exact: bool = False) -> int:
    """An upper bound on the pixels the scene's meshes cover, before anything is drawn.

    Each mesh covers at most the screen rectangle of its bounding box's corners (or,
    with ``exact``, of its points, projected a million at a time), where they all lie in
    front of the near plane; otherwise (a mesh around the camera) the whole window.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), window_size=(64, 48))
    >>> 0 < covered_bound(scene, 64, 48, exact=True) <= covered_bound(scene, 64, 48) < 64 * 48
    True
    """
    matrix = clip_matrix(scene.camera, width / height)
    total = 0
    for actor in scene.actors:
        if exact:
            points = actor.mesh.points
            parts = [_screen_extent(points[i : i + 2**20], matrix, width, height) for i in range(0, len(points), 2**20)]
        else:
            x0, x1, y0, y1, z0, z1 = actor.mesh.bounds
            parts = [
                _screen_extent(
                    np.array([[x, y, z] for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]), matrix, width, height
                )
            ]
        if any(p is None for p in parts):
            return width * height
        if not parts:
            continue
        extent = np.array(parts)
        cols = np.clip([np.floor(extent[:, 0].min()) - 1, np.ceil(extent[:, 1].max()) + 1], 0, width)
        rows = np.clip([np.floor(extent[:, 2].min()) - 1, np.ceil(extent[:, 3].max()) + 1], 0, height)
        total += int((cols[1] - cols[0]) * (rows[1] - rows[0]))
    return min(total, width * height)


def raster_bytes(scene: Scene, width: int, height: int, per_pixel: int) -> int:
    """The bytes a rasterization of the scene takes whatever it covers: the frame buffers and ``per_pixel`` more
    bytes a pixel, and the meshes' raster records (:data:`RASTER_MESH_BYTES`, :data:`SHIFTED_POINT_BYTES`).

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> near = pv.Sphere()
    >>> far = near.translate((1e5, 0, 0))
    >>> raster_bytes(sk.Scene(far), 64, 48, 0) - raster_bytes(sk.Scene(near), 64, 48, 0) == 24 * near.n_points
    True
    """
    total = width * height * (FRAME_BYTES + per_pixel)
    for actor in scene.actors:
        triangles, points = surface_counts(actor.mesh)
        x0, x1, y0, y1, z0, z1 = actor.mesh.bounds
        shifted = is_shifted_and_scaled(np.array([x0, y0, z0]), np.array([x1, y1, z1]))
        total += RASTER_MESH_BYTES[0] * triangles + (RASTER_MESH_BYTES[1] + shifted * SHIFTED_POINT_BYTES) * points
    return total


def ensure_raster_memory(scene: Scene, width: int, height: int, what: str, per_pixel: int, per_covered: int) -> None:
    """Refuse, before anything is made, a rasterization (and what follows it) the memory cannot hold.

    The count is the frame buffers and the meshes' raster records, ``per_pixel`` more
    bytes per pixel and ``per_covered`` per pixel the meshes may cover
    (:func:`covered_bound`: the corners' bound first, the points' tighter bound only
    when that one does not fit).

    Raises
    ------
    ValidationError
        With the window, the bound on covered pixels, the GiB needed and the GiB available.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> ensure_raster_memory(sk.Scene(pv.Sphere()), 64, 48, "rasterizing", 0, FRAGMENT_BYTES)
    """
    fixed = raster_bytes(scene, width, height, per_pixel)
    have = available_memory()
    bound = covered_bound(scene, width, height)
    if have is not None and fixed + bound * per_covered > have:
        bound = covered_bound(scene, width, height, exact=True)
    ensure_memory(f"{what} {width}x{height} pixels (up to {bound} covered)", fixed + bound * per_covered)


# Fixed block count for collecting fragments (independent of the thread count).
_COLLECT_BLOCKS = 64


def _draw_scene(
    scene: Scene, width: int, height: int, count_mode: bool, offset: tuple[int, int] | None = None
) -> tuple[Frame, list]:
    """Rasterize every mesh of the scene, in order, into one frame (each mesh's clipped pieces after its others).

    With ``offset`` (a sample's position from the pixel centre, in subpixel units) the
    frame is rasterized at that sample of each pixel (:func:`~shadekit.raster.clip.move_to_sample`).
    """
    matrix = clip_matrix(scene.camera, width / height)
    frame = Frame.cleared(width, height, count_mode, reuse=True)  # read, collected and dropped by the caller
    drawn = []
    for a, actor in enumerate(scene.actors):
        surf = actor.surface()
        packed = packed_surface(surf)
        # the first mesh's projection is scratch memory, dropped with the frame (one mesh's, however many a scene has)
        reuse = "first mesh" if a == 0 else None
        proj = project(surf.points, matrix, width, height, reuse, packed.uploaded)
        if offset is not None:  # the clip coordinates, which the fragments are resolved from, stay
            move_to_sample(proj, offset)
        state = _draw(frame, DrawCall(packed.triangles, proj, _NO_SOURCE), a)
        crossing = np.flatnonzero(state == 2)
        if crossing.size:
            ensure_memory(
                f"clipping {crossing.size} triangles at the view volume's planes",
                crossing.size * CLIP_BYTES,
                "move the camera away from the mesh, or decimate the mesh",
            )
            source, pieces, vertices = clip_triangles(crossing, packed.triangles, proj.clip, width, height)
            if offset is not None:
                move_to_sample(vertices, offset)
            if source.size:
                _draw(frame, DrawCall(pieces, vertices, source), a)
        drawn.append((surf, packed, proj))
    return frame, drawn


def _size(scene: Scene, window_size: Any) -> tuple[int, int]:
    if window_size is None:
        return scene.window_size
    size = v.window_size("window_size", window_size, MAX_SAMPLES_PER_SIDE)
    if size[0] * size[1] > MAX_PIXELS:
        raise ValidationError(f"window_size {size[0]}x{size[1]} has more than {MAX_PIXELS} pixels")
    return int(size[0]), int(size[1])


def _sample_offset(sample: Any) -> tuple[int, int] | None:
    """A sample position in the pixel (pixels from its lower left corner) as an offset from the centre in subpixel units."""
    if sample is None:
        return None
    pos = v.finite_array("sample", sample, (2,))
    fixed = pos * FIXED_ONE
    if pos.min() < 0 or pos.max() >= 1 or np.any(fixed != np.round(fixed)):
        raise ValidationError(
            f"sample must be a position (x, y) in the pixel, each in [0, 1) and a multiple of 1/{FIXED_ONE} "
            f"(llvmpipe's subpixel grid), got {tuple(pos.tolist())}"
        )
    return int(fixed[0]) - FIXED_ONE // 2, int(fixed[1]) - FIXED_ONE // 2


def rasterize(scene: Scene, *, window_size: tuple[int, int] | None = None, sample: Any = None) -> GBuffer:
    """Rasterize a scene into a :class:`GBuffer`, as OpenGL (Mesa's llvmpipe) would.

    Parameters
    ----------
    scene : Scene
        Meshes and camera (lights and materials play no part in visibility).
    window_size : (width, height), optional
        Render at another size than ``scene.window_size`` (the camera is unchanged;
        the aspect follows the size, as when a VTK window is resized).
    sample : (x, y), optional
        Rasterize one sample of each pixel of a multisampled window: coverage and the depth
        test at this position in the pixel (pixels from its lower left corner, y up as
        OpenGL's window, multiples of 1/256; :data:`shadekit.raster.multisample.SAMPLE_POSITIONS`
        has llvmpipe's). The fragments are the pixels whose sample is covered, with the
        barycentric weights and depth of the pixel centre, where OpenGL interpolates a
        fragment's attributes without sample shading (extrapolated where the triangle misses
        the centre). ``None`` (the default): the pixel centre, a window without multisampling.

    Returns
    -------
    GBuffer
        Per-pixel actor, triangle and cell ids, barycentric weights, depth, facing and
        coverage (position and normal are interpolated when asked for).

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> gb = sk.rasterize(sk.Scene(pv.Cube(), window_size=(80, 60)))
    >>> sorted(set(gb.cell[gb.mask].tolist()))  # the three faces seen from PyVista's default view
    [1, 3, 5]
    >>> at_sample = sk.rasterize(sk.Scene(pv.Cube(), window_size=(80, 60)), sample=(0.375, 0.125))
    >>> int(gb.mask.sum()), int(at_sample.mask.sum())  # the silhouette's pixels at the centre, at a sample
    (1956, 1951)
    """
    scene = check_scene(scene)
    width, height = _size(scene, window_size)
    offset = _sample_offset(sample)
    ensure_raster_memory(scene, width, height, "rasterizing", 0, FRAGMENT_BYTES)
    frame, drawn = _draw_scene(scene, width, height, False, offset)
    starts = count_fragments(frame, _COLLECT_BLOCKS)
    covered = int(starts[-1])
    ensure_memory(f"the G-buffer of {covered} covered pixels", covered * FRAGMENT_BYTES)
    pixels, triangle, front, actor = collect_fragments(frame, starts)
    n = pixels.size
    cell, depth, bary = np.empty(n, np.int64), np.empty(n), np.empty((n, 3))
    for a, (surf, packed, proj) in enumerate(drawn):
        resolve_fragments(
            a,
            pixels,
            actor,
            triangle,
            packed.triangles,
            proj.clip,
            surf.triangle_cells,
            width,
            height,
            cell,
            bary,
            depth,
        )
    fragments = Fragments(pixels, actor, triangle, cell, bary, depth, front)
    return GBuffer((width, height), fragments, tuple(d[0] for d in drawn))


def coverage_count(scene: Scene, *, window_size: tuple[int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Count the front and back faces that cover each pixel centre, with the depth test off.

    A test of the fill rule: seen from outside, a closed convex surface covers every
    pixel inside its silhouette with exactly one front and one back face.

    Returns
    -------
    front, back : (H, W) int32
        Counts per pixel, row 0 at the top.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> front, back = sk.coverage_count(sk.Scene(pv.Cube(), window_size=(64, 48)))
    >>> int(front.max()), int(back.max())
    (1, 1)
    """
    scene = check_scene(scene)
    width, height = _size(scene, window_size)
    ensure_raster_memory(scene, width, height, "counting coverage of", 8, 0)  # the frame and two int32 counts
    frame, _ = _draw_scene(scene, width, height, True)
    return frame.counts[0].reshape(height, width), frame.counts[1].reshape(height, width)
