"""A rasterizer to read: the rules of :func:`shadekit.rasterize`, one triangle and one pixel at a time.

:func:`rasterize_reference` computes what the fast rasterizer (:mod:`shadekit.raster.clip`,
:mod:`shadekit.raster.scan`) computes, rule for rule and rounding for rounding, in plain
Python and numpy, for small images. A triangle meets, in this order:

1. **Clip space**: ``c = M (x, y, z, 1)`` with the camera's world-to-clip matrix ``M``
   (:func:`~shadekit.raster.clip.clip_matrix`), once in float64 (to interpolate) and once
   in float32 (the position VTK's vertex shader hands to OpenGL).
2. **Clipping** against the view volume ``-w <= x, y, z <= w``: a triangle wholly outside
   one plane is dropped; one crossing a plane is cut (Sutherland-Hodgman, float64) and its
   pieces are drawn after the mesh's other triangles (Mesa draws them in place: only a
   depth tie can tell).
3. **Viewport and snapping**: window coordinates ``x_w = (x/w) W/2 + W/2``,
   ``y_w = (y/w) H/2 + H/2`` (y up), ``z_w = (z/w)/2 + 1/2`` in float32; llvmpipe then
   puts the pixel centres on integers and rounds positions to ``1/256`` pixel.
4. **Coverage**: exact integer edge functions; a pixel centre on an edge belongs to the
   triangle when that is a left or a bottom edge (llvmpipe's fill rule).
5. **Depth test**: window depth, linear in screen space, rounded to float32 and tested
   with ``GL_LEQUAL`` against a buffer cleared to 1; of equal depths the later triangle wins.
6. **Fragments**: at each pixel centre, the winning triangle's perspective-correct
   barycentric weights (from its clip coordinates) and the depth they give.

Sums and products are written out in the fast kernels' order (not as ``@`` or
``np.dot``, which may sum in another order), so that every float rounds as there.
"""

from __future__ import annotations

import numpy as np

from .. import _validate as v
from .._typing import WindowSize
from ..scene import Scene, check_scene
from .clip import FIXED_ONE, FIXED_ORDER, clip_matrix, vertex_buffer
from .fragments import Fragments


def rasterize_reference(scene: Scene, window_size: WindowSize | None = None) -> Fragments:
    """Rasterize a scene one triangle and one pixel at a time, as :func:`shadekit.rasterize` does.

    Slow (plain Python per pixel) and meant to be read; its fragments equal the fast
    rasterizer's bit for bit.

    Parameters
    ----------
    scene : Scene
        Meshes and camera.
    window_size : (width, height), optional
        Render at another size than ``scene.window_size``.

    Returns
    -------
    Fragments
        The covered pixels: ids, barycentric weights, depth and facing.

    Examples
    --------
    >>> import numpy as np, pyvista as pv, shadekit as sk
    >>> from shadekit.raster import rasterize_reference
    >>> scene = sk.Scene(pv.Cube(), window_size=(32, 24))
    >>> reference, fast = rasterize_reference(scene), sk.rasterize(scene).fragments
    >>> sorted(set(reference.cell.tolist()))
    [1, 3, 5]
    >>> all(np.array_equal(value, getattr(fast, name)) for name, value in reference._asdict().items())
    True
    """
    scene = check_scene(scene)
    width, height = scene.window_size if window_size is None else v.window_size("window_size", window_size)
    matrix = clip_matrix(scene.camera, width / height)
    depth = np.ones((height, width), np.float32)  # indexed [y, x], window row 0 at the bottom
    nearest: dict[tuple[int, int], tuple[int, int, bool]] = {}  # (y, x) -> (actor, triangle, front facing)
    meshes = []
    for a, actor in enumerate(scene.actors):
        surface = actor.surface()
        clip64, clip32 = _clip_coordinates(surface.points, matrix)
        meshes.append((surface, clip64))
        pieces = []
        for t, corners in enumerate(surface.triangles):
            codes = [_outcode(clip32[i]) for i in corners]
            if codes[0] | codes[1] | codes[2] == 0:  # wholly inside: drawn as it is
                _draw([_window(clip32[i], width, height) for i in corners], (a, t), depth, nearest)
            elif codes[0] & codes[1] & codes[2] == 0:  # not wholly outside one plane: clipped
                pieces += [(t, piece) for piece in _clip(clip64[corners])]
        for t, piece in pieces:  # the pieces of clipped triangles come after the mesh's other triangles
            _draw([_window(c.astype(np.float32), width, height) for c in piece], (a, t), depth, nearest)
    return _fragments(nearest, meshes, width, height)


def _clip_coordinates(points: np.ndarray, matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Clip coordinates ``M (x, y, z, 1)`` of the points, in float64 and in float32 arithmetic (rows of 4).

    The float32 ones from the points and matrix as VTK's vertex buffer holds them (shifted and scaled far
    from the origin: :func:`~shadekit.raster.clip.vertex_buffer`).
    """

    def transform(m, xyz):
        x, y, z = xyz.T
        return np.column_stack([row[0] * x + row[1] * y + row[2] * z + row[3] for row in m])

    vbo_points, vbo_matrix = vertex_buffer(points, matrix)  # VTK's shift and scale far from the origin
    return transform(matrix, points), transform(vbo_matrix.astype(np.float32), vbo_points.astype(np.float32))


def _outcode(c: np.ndarray) -> int:
    """Bits of the planes ``-w <= x, x <= w, -w <= y, y <= w, -w <= z, z <= w`` a point lies outside.

    A point at or behind the eye (``w <= 0``) counts as outside the near plane.
    """
    x, y, z, w = c
    outside = (x < -w, x > w, y < -w, y > w, z < -w or not w > 0, z > w)
    return sum(int(bit) << i for i, bit in enumerate(outside))


def _clip(corners: np.ndarray) -> list[tuple[np.ndarray, ...]]:
    """The part of a triangle (rows of float64 clip coordinates) inside the view volume, as a fan of triangles.

    Sutherland-Hodgman: each plane ``w + x >= 0, w - x >= 0, w + y >= 0, ...`` in turn keeps
    the vertices inside it and cuts the edges that cross it.
    """
    polygon = list(corners)
    for axis in (0, 1, 2):
        for sign in (1.0, -1.0):
            kept = []
            for a, b in zip(polygon, polygon[1:] + polygon[:1]):
                da, db = a[3] + sign * a[axis], b[3] + sign * b[axis]  # signed distances to the plane
                if da >= 0:
                    kept.append(a)
                if (da >= 0) != (db >= 0):  # cut from the inside end, so that a shared edge is cut at one point
                    kept.append(a + da / (da - db) * (b - a) if da >= 0 else b + db / (db - da) * (a - b))
            polygon = kept
            if len(polygon) < 3:
                return []
    if any(not np.float32(c[3]) > 0 for c in polygon):  # a near plane within rounding of the eye
        return []
    return [(polygon[0], polygon[j], polygon[j + 1]) for j in range(1, len(polygon) - 1)]  # Mesa's fan


def _window(c: np.ndarray, width: int, height: int) -> tuple[int, int, tuple[np.float32, ...]]:
    """The snapped position ``(X, Y)`` and the float32 window coordinates ``(x_w, y_w, z_w)`` of clip coordinates."""
    x, y, z, w = c  # float32
    inv_w = np.float32(1.0) / w
    # llvmpipe's viewport is a fused multiply-add: the float32 product is exact in float64, one add, one rounding
    xw = np.float32(float(x * inv_w) * (0.5 * width) + 0.5 * width)
    yw = np.float32(float(y * inv_w) * (0.5 * height) + 0.5 * height)
    zw = np.float32(float(z * inv_w) * 0.5 + 0.5)
    return _snap(xw), _snap(yw), (xw, yw, zw)


def _snap(window_coordinate: np.float32) -> int:
    """llvmpipe's ``subpixel_snap(x - 0.5)``: pixel centres to integers, positions to 1/256 pixel (ties to even)."""
    fixed = (float(window_coordinate) - 0.5) * FIXED_ONE
    return int(np.rint(min(max(fixed, -(2.0**30)), 2.0**30)))  # the clamp only matters far outside the window


def _draw(vertices: list, ident: tuple[int, int], depth: np.ndarray, nearest: dict) -> None:
    """Draw one triangle (three :func:`_window` records): the pixel centres it covers that pass ``GL_LEQUAL``."""
    height, width = depth.shape
    snapped = [(x, y) for x, y, _ in vertices]
    (x0, y0), (x1, y1), (x2, y2) = snapped
    twice_area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)  # > 0: counter-clockwise in y-up, a front face
    if twice_area == 0:
        return  # llvmpipe draws no zero-area triangle
    front = twice_area > 0
    if front:  # llvmpipe's setup orients every triangle clockwise (swaps v0 and v1)
        snapped[0], snapped[1] = snapped[1], snapped[0]
    edges = [(snapped[i], snapped[(i + 1) % 3]) for i in range(3)]
    z0, bx, by, dzdx, dzdy = _depth_plane([window for _, _, window in vertices])
    xs, ys = [x for x, _ in snapped], [y for _, y in snapped]  # the pixel centres of the bounding box:
    left, right = max(_ceil_pixel(min(xs)), 0), min(max(xs) >> FIXED_ORDER, width - 1)
    bottom, top = max(_ceil_pixel(min(ys)), 0), min(max(ys) >> FIXED_ORDER, height - 1)
    for py in range(bottom, top + 1):
        z = z0 + dzdx * (left - bx) + dzdy * (py - by)  # the depth plane, stepped along the row as the kernel
        for px in range(left, right + 1):
            centre = (px << FIXED_ORDER, py << FIXED_ORDER)
            if all(_covers(edge, centre) for edge in edges):
                z_window = np.float32(min(max(z, 0.0), 1.0))
                if z_window <= depth[py, px]:  # GL_LEQUAL
                    depth[py, px] = z_window
                    nearest[py, px] = (*ident, front)
            z += dzdx


def _ceil_pixel(fixed: int) -> int:
    """The first pixel centre at or after a snapped coordinate."""
    return (fixed + FIXED_ONE - 1) >> FIXED_ORDER


def _covers(edge: tuple[tuple[int, int], tuple[int, int]], centre: tuple[int, int]) -> bool:
    """llvmpipe's edge test: the centre lies right of the edge ``i -> j`` of a clockwise triangle, or on it.

    On the edge counts when the edge is a left edge (``y_i < y_j``) or a bottom edge
    (horizontal, ``x_i > x_j``): the fill rule, by which two triangles sharing an edge
    cover each pixel centre on it once.
    """
    (xi, yi), (xj, yj) = edge
    x, y = centre
    e = (yi - yj) * (xi - x) - (xi - xj) * (yi - y)  # exact: integers on the 1/256 grid
    return e > 0 or (e == 0 and (yi < yj or (yi == yj and xi > xj)))


def _depth_plane(windows: list) -> tuple[float, float, float, float, float]:
    """The window depth as a plane over the unsnapped window positions (float64), as llvmpipe's setup.

    Returns ``(z0, bx, by, dzdx, dzdy)``: ``z = z0 + dzdx (X - bx) + dzdy (Y - by)`` at the
    pixel centre ``(X, Y)`` (integers: window coordinates less 1/2).
    """
    (xw0, yw0, zw0), (xw1, yw1, zw1), (xw2, yw2, zw2) = windows
    bx, by, z0 = float(xw0) - 0.5, float(yw0) - 0.5, float(zw0)
    ex1, ey1, ez1 = float(xw1) - 0.5 - bx, float(yw1) - 0.5 - by, float(zw1) - z0
    ex2, ey2, ez2 = float(xw2) - 0.5 - bx, float(yw2) - 0.5 - by, float(zw2) - z0
    det = ex1 * ey2 - ex2 * ey1
    inv_det = 1.0 / det if det != 0.0 else 0.0
    return z0, bx, by, (ez1 * ey2 - ez2 * ey1) * inv_det, (ex1 * ez2 - ex2 * ez1) * inv_det


def _fragments(nearest: dict, meshes: list, width: int, height: int) -> Fragments:
    """The fragments of the nearest triangles, in row-major order from the top row."""
    rows = []
    for (py, px), (a, t, front) in nearest.items():
        surface, clip = meshes[a]
        corners = clip[surface.triangles[t]]
        weights = _barycentric(corners, (px + 0.5) * 2.0 / width - 1.0, (py + 0.5) * 2.0 / height - 1.0)
        zc = weights[0] * corners[0, 2] + weights[1] * corners[1, 2] + weights[2] * corners[2, 2]
        wc = weights[0] * corners[0, 3] + weights[1] * corners[1, 3] + weights[2] * corners[2, 3]
        z = min(max(0.5 * zc / wc + 0.5, 0.0), 1.0) if wc != 0.0 else 1.0  # OpenGL's window depth
        rows.append(((height - 1 - py) * width + px, a, t, surface.triangle_cells[t], weights, z, front))
    rows.sort(key=lambda row: row[0])
    index, actor, triangle, cell, barycentric, z, front = zip(*rows) if rows else [()] * 7
    return Fragments(
        np.array(index, np.int64),
        np.array(actor, np.int16),
        np.array(triangle, np.int64),
        np.array(cell, np.int64),
        np.array(barycentric, np.float64).reshape(-1, 3),
        np.array(z, np.float64),
        np.array(front, bool),
    )


def _barycentric(corners: np.ndarray, xn: float, yn: float) -> list[float]:
    """Perspective-correct weights at the point ``(xn, yn)`` of normalized device coordinates.

    The weights ``b`` solve ``sum_i b_i (x_i, y_i, w_i) ~ (xn, yn, 1)`` in the triangle's
    clip coordinates (exact for clipped triangles too): ``b_i`` is the triple product of the
    other two corners with ``(xn, yn, 1)``, and the weights are scaled to sum to 1.
    """
    a, b, c = corners[:, [0, 1, 3]]  # (x, y, w) of each corner
    weights = [k[0] * xn + k[1] * yn + k[2] for k in (np.cross(b, c), np.cross(c, a), np.cross(a, b))]
    total = weights[0] + weights[1] + weights[2]
    if total == 0.0:
        return [1.0 / 3.0] * 3
    inv = 1.0 / total
    return [w * inv for w in weights]
