"""Vertex processing as OpenGL on Mesa's llvmpipe: clip coordinates, viewport, subpixel snapping, clipping.

The stages follow the fixed part of the OpenGL pipeline that VTK draws through:

1. **Clip coordinates** ``c = MCDC @ (x, y, z, 1)``, with VTK's ``MCDCMatrix``
   (projection x view, computed in double and handed to the shader as float32) and the
   shader's float32 arithmetic, so that vertex positions round as VTK's do; far from the
   origin (or at sizes far from 1) VTK shifts and scales the points it uploads, and folds
   the inverse into the matrix, and so does :func:`vertex_buffer`.
2. **Outcodes** against the six planes ``-w <= x, y, z <= w``. llvmpipe clips against
   all six (it has no guard band), so a triangle that crosses any of them is clipped in
   homogeneous coordinates (:func:`clip_triangles`); one wholly outside one plane is dropped.
3. **Viewport**: ``x_w = (x / w) * W/2 + W/2`` and ``y_w = (y / w) * H/2 + H/2`` (y up,
   row 0 at the bottom as ``glReadPixels``), ``z_w = (z / w) / 2 + 1/2``.
4. **Subpixel snapping**: llvmpipe moves the pixel centres to integers (subtracts 0.5)
   and rounds positions to a fixed-point grid of ``1 / 2**FIXED_ORDER`` pixel
   (``lp_setup_tri.c``: ``subpixel_snap``, round to nearest even). Coverage is decided
   on that grid with exact integer edge functions (see :mod:`shadekit.raster.scan`).
5. **Multisampling** (:func:`move_to_sample`): with multisampling on, llvmpipe evaluates
   the edge functions and the depth plane at each sample's position in the pixel instead of
   its centre (``lp_rast_tri.c``, ``scene->fixed_sample_pos``). Those positions are
   multiples of 1/256 pixel, so moving every snapped vertex by minus the sample's offset
   from the centre, after snapping, puts the sample where the centre was, exactly, and the
   same scan conversion gives the sample's coverage and depth.

The kernels
    :func:`project_points` projects a mesh's points into a :class:`Projected` record
    (clip coordinates, outcode, window coordinates, snapped position);
    :func:`clip_triangles` cuts the triangles that cross the view volume into pieces
    inside it, with a :class:`Projected` record of the pieces' new vertices.
    :func:`project` is the call a frame makes; :func:`move_to_sample` moves its result (and
    the clipped pieces') so that a frame is rasterized at one sample of each pixel.
    :mod:`shadekit.raster.reference` says the same in plain Python, one point at a time.

How closely this agrees with VTK's own pixels is in ``docs/vtk_departures.md``
("Rasterizer agreement").
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._jit import jit, nonnegative, parallel_for
from .scratch import scratch

#: Subpixel bits of llvmpipe's fixed-point positions (``FIXED_ORDER`` in ``lp_rast.h``).
FIXED_ORDER = 8
FIXED_ONE = 1 << FIXED_ORDER
# Snapped coordinates are clamped here; only vertices of clipped or dropped
# triangles can be that far out, and they never reach the edge functions.
_FIXED_LIMIT = float(1 << 30)

#: Columns of the per-point screen record (:attr:`Projected.screen`): snapped x, y (int32);
#: window x, y, z (float32); outcode (int32). Eight columns: two records per cache line.
SX, SY, XW, YW, ZW, CODE = 0, 1, 2, 3, 4, 5
SCREEN_COLUMNS = 8
# outcode bits: x < -w, x > w, y < -w, y > w, z < -w (near), z > w (far); the planes as dot(plane, c) >= 0
_PLANES = np.array(
    [
        [1.0, 0.0, 0.0, 1.0],
        [-1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
        [0.0, -1.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
        [0.0, 0.0, -1.0, 1.0],
    ]
)


class Projected(NamedTuple):
    """Camera-dependent vertex data of one mesh (or of the new vertices of its clipped pieces) for one frame.

    Attributes
    ----------
    clip : (P, 4) float64
        Clip coordinates (for perspective-correct interpolation).
    screen : (P, 8) int32
        One 32-byte record per point, what the rasterizer reads: columns ``SX, SY`` hold
        the window position (pixels, y up) on llvmpipe's subpixel grid,
        ``round(256 (x_w - 1/2))``, so that pixel centres are multiples of 256; columns
        ``XW, YW, ZW`` hold the float32 window coordinates ``x_w, y_w, z_w`` as llvmpipe
        computes them (read through :attr:`screen_f`); ``CODE`` the outcode, the bits of
        the clip planes the point is outside. Points outside have zero positions.
    screen_f : (P, 8) float32
        The same memory as ``screen``, seen as float32.
    """

    clip: np.ndarray
    screen: np.ndarray
    screen_f: np.ndarray


def shift_scale(points: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """The points as VTK uploads them to its vertex shader, and the matrix that undoes its shift and scale.

    VTK's polydata mapper uploads its points to the GPU as float32, and by default
    (``AUTO_SHIFT_SCALE``, ``vtkOpenGLVertexBufferObject``) first shifts and scales them
    when they lie far from the origin for their size (``|centre|^2 > 1e6 diagonal^2``),
    when their size is far from 1 (``|log10 diagonal^2| > 3``), or when they are one point
    far away: it uploads ``(p - shift) * scale``, ``shift`` the centre of their bounds and
    ``scale`` one over their extent on each axis (1 where they are flat). The matrix is
    ``None`` where it uploads them as given. Nothing here depends on the camera: a
    rasterized mesh keeps it with its surface (:func:`~shadekit.raster.fragments.packed_surface`),
    as VTK keeps its vertex buffer.

    Examples
    --------
    >>> import numpy as np
    >>> far = np.array([[1e5, 0.0, 0.0], [1e5 + 1.0, 2.0, 0.0]])
    >>> shifted, inverse = shift_scale(far)
    >>> shifted.tolist(), (inverse @ [*shifted[1], 1.0])[:3].tolist()
    ([[-0.5, -0.5, 0.0], [0.5, 0.5, 0.0]], [100001.0, 2.0, 0.0])
    >>> near = np.eye(3)
    >>> shift_scale(near)[0] is near, shift_scale(near)[1] is None  # near the origin, of size 1: as given
    (True, True)
    """
    if points.shape[0] == 0:
        return points, None
    low, high = _bounds(points)
    if not is_shifted_and_scaled(low, high):
        return points, None
    delta = high - low
    centre = 0.5 * (high + low)
    scale = np.where(delta > 0, 1.0 / np.where(delta > 0, delta, 1.0), 1.0)
    inverse = np.eye(4)
    inverse[:3, :3] = np.diag(1.0 / scale)
    inverse[:3, 3] = centre
    return np.ascontiguousarray((points - centre) * scale), inverse


def is_shifted_and_scaled(low: np.ndarray, high: np.ndarray) -> bool:
    """Whether VTK shifts and scales points of these bounds before it uploads them (:func:`shift_scale`'s test).

    Examples
    --------
    >>> import numpy as np
    >>> is_shifted_and_scaled(np.array([1e5, 0, 0]), np.array([1e5 + 1, 1, 1]))  # far from the origin for its size
    True
    >>> is_shifted_and_scaled(-np.ones(3), np.ones(3))
    False
    """
    low, high = np.asarray(low, np.float64), np.asarray(high, np.float64)
    delta, centre = high - low, 0.5 * (high + low)
    diag2, dist2 = float(delta @ delta), float(centre @ centre)
    far_or_odd = diag2 > 0 and (dist2 / diag2 > 1e6 or abs(np.log10(diag2)) > 3.0)
    return bool(far_or_odd or (diag2 == 0 and dist2 > 1e6))


def vertex_buffer(
    points: np.ndarray, matrix: np.ndarray, uploaded: tuple[np.ndarray, np.ndarray | None] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The points and the world-to-clip matrix as VTK hands them to its vertex shader: shifted and scaled where VTK does.

    ``uploaded`` is :func:`shift_scale` of ``points`` where the caller keeps it (else it
    is computed). The inverse of the shift and scale is folded into the matrix (in
    float64, rounded to float32 in the shader). The float32 clip coordinates of
    :func:`project_points` come from these; the float64 ones (for interpolation) from
    ``points`` and ``matrix`` as given.

    Examples
    --------
    >>> import numpy as np
    >>> far = np.array([[1e5, 0.0, 0.0], [1e5 + 1.0, 2.0, 0.0]])
    >>> shifted, m = vertex_buffer(far, np.eye(4))
    >>> shifted.tolist(), (m @ [*shifted[1], 1.0])[:3].tolist()
    ([[-0.5, -0.5, 0.0], [0.5, 0.5, 0.0]], [100001.0, 2.0, 0.0])
    >>> near = np.eye(3)
    >>> vertex_buffer(near, np.eye(4))[0] is near  # near the origin, of size 1: as given
    True
    """
    shifted, inverse = shift_scale(points) if uploaded is None else uploaded
    return shifted, matrix if inverse is None else matrix @ inverse


#: Blocks of points whose bounds :func:`_bounds` takes apart (a fixed number: the same result on any thread count).
_BOUND_BLOCKS = 64


def _bounds(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The smallest and the largest coordinate of ``(n, 3)`` points on each axis (``n > 0``), compiled.

    numpy's ``points.min(axis=0)`` walks an ``(n, 3)`` array column by column, ten times
    slower than one pass over it (20 ms for 500,000 points, a third of a frame's time).

    Examples
    --------
    >>> import numpy as np
    >>> [b.tolist() for b in _bounds(np.array([[0.0, 5.0, -1.0], [2.0, -3.0, 4.0]]))]
    [[0.0, -3.0, -1.0], [2.0, 5.0, 4.0]]
    """
    step = -(-points.shape[0] // _BOUND_BLOCKS)
    blocks = -(-points.shape[0] // step)  # each holds a point
    out = np.empty((blocks, 6))
    parallel_for(_bounds_part, blocks, points, step, out, item_ns=float(step))  # 1 ns a point
    return out[:, :3].min(axis=0), out[:, 3:].max(axis=0)


@jit(nogil=True)
def _bounds_part(lo, hi, points, step, out):  # pragma: no cover - compiled
    """``out[b]``: the low and high corner of the points of the blocks ``lo .. hi - 1`` (``step`` points each)."""
    n = points.shape[0]
    for blk in range(lo, hi):
        blk = nonnegative(blk)
        first = blk * step
        x0, y0, z0 = points[first, 0], points[first, 1], points[first, 2]
        x1, y1, z1 = x0, y0, z0
        for i in range(first, min(n, first + step)):
            i = nonnegative(i)
            x, y, z = points[i, 0], points[i, 1], points[i, 2]
            x0, y0, z0 = min(x0, x), min(y0, y), min(z0, z)
            x1, y1, z1 = max(x1, x), max(y1, y), max(z1, z)
        out[blk, 0], out[blk, 1], out[blk, 2] = x0, y0, z0
        out[blk, 3], out[blk, 4], out[blk, 5] = x1, y1, z1


def project(
    points: np.ndarray,
    matrix: np.ndarray,
    width: int,
    height: int,
    reuse: str | None = None,
    uploaded: tuple[np.ndarray, np.ndarray | None] | None = None,
) -> Projected:
    """Project points (world coordinates) for a window of ``width`` x ``height`` pixels.

    With ``reuse`` (a name), the record is the thread's scratch memory under that name
    (:mod:`shadekit.raster.scratch`): for a frame that drops it before it projects under
    that name again. The screen record's two padding columns are then left as they were.
    ``uploaded`` is :func:`shift_scale` of ``points``, where the caller keeps it.

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.raster.clip import SX, SY, CODE, project
    >>> eye = np.diag([1.0, 1.0, -1.0, 1.0])  # orthographic: clip coordinates (x, y, -z, 1)
    >>> p = project(np.array([[0.0, 0.0, 0.0], [0.5, -0.5, 0.0], [0.0, 0.0, 2.0]]), eye, 4, 4)
    >>> p.screen[:, [SX, SY, CODE]].tolist()  # the centre, a pixel centre, and a point outside the near plane
    [[384, 384, 0], [640, 128, 0], [0, 0, 16]]
    """
    n = points.shape[0]
    if reuse is None:
        clip, screen = np.empty((n, 4)), np.zeros((n, SCREEN_COLUMNS), np.int32)
    else:
        clip = scratch(f"{reuse} clip", (n, 4), np.float64)
        screen = scratch(f"{reuse} screen", (n, SCREEN_COLUMNS), np.int32)
    projected = Projected(clip, screen, screen.view(np.float32))
    project_points(points, matrix, *vertex_buffer(points, matrix, uploaded), width, height, projected)
    return projected


def clip_matrix(camera, aspect: float) -> np.ndarray:
    """VTK's world-to-clip matrix ``projection @ view`` (float64) for a window of this aspect.

    Examples
    --------
    >>> import shadekit as sk
    >>> from shadekit.raster.clip import clip_matrix
    >>> cam = sk.Camera(position=(0, 0, 5), clipping_range=(1, 10))
    >>> clip_matrix(cam, 1.0) @ [0, 0, 0, 1]
    array([0.        , 0.        , 3.88888889, 5.        ])
    """
    return camera.projection_matrix(aspect) @ camera.view_matrix()


def move_to_sample(projected: Projected, offset: tuple[int, int]) -> Projected:
    """Move projected points by minus ``offset`` (subpixel units) so that pixel centres fall on a sample, in place.

    ``offset`` is the sample's position relative to the pixel centre in units of
    ``1 / FIXED_ONE`` pixel (x right, y up as OpenGL's window). The snapped position moves
    exactly, so coverage is the sample's; the float32 window coordinates (which the depth
    plane is set up from) move too, exactly but where the moved coordinate crosses a power
    of two (then rounded to float32, by at most a 1/512 pixel below 2**16). Points outside
    the view volume keep their zero positions. Returns ``projected``.

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.raster.clip import SX, SY, XW, project, move_to_sample
    >>> p = move_to_sample(project(np.zeros((1, 3)), np.diag([1.0, 1.0, -1.0, 1.0]), 4, 4), (-32, -96))
    >>> p.screen[0, [SX, SY]].tolist(), float(p.screen_f[0, XW])  # 384 + 32, 384 + 96; 2 + 0.125
    ([416, 480], 2.125)
    """
    dx, dy = int(offset[0]), int(offset[1])
    inside = projected.screen[:, CODE] == 0
    screen, screen_f = projected.screen, projected.screen_f
    screen[inside, SX] -= dx
    screen[inside, SY] -= dy
    screen_f[inside, XW] -= np.float32(dx / FIXED_ONE)
    screen_f[inside, YW] -= np.float32(dy / FIXED_ONE)
    return projected


@jit(inline="always")
def _snap(window_coordinate):  # pragma: no cover - compiled
    """llvmpipe's ``subpixel_snap(x - 0.5)``: pixel centres to integers, round to 1/256 (ties to even)."""
    fixed = (np.float64(window_coordinate) - 0.5) * FIXED_ONE
    return np.int32(np.rint(min(max(fixed, -_FIXED_LIMIT), _FIXED_LIMIT)))


@jit(inline="always")
def _viewport(cx, cy, cz, cw, width, height, screen, screen_f, i):  # pragma: no cover - compiled
    """Window coordinates in float32 arithmetic, as llvmpipe's draw module computes them, and snapped."""
    f32 = np.float32
    inv_w = f32(1.0) / cw
    # llvmpipe's viewport is a multiply-add (fused when the CPU has FMA): the float32 product
    # is exact in float64, so one float64 add and a float32 rounding reproduce it.
    xw = f32(np.float64(cx * inv_w) * (0.5 * width) + 0.5 * width)
    yw = f32(np.float64(cy * inv_w) * (0.5 * height) + 0.5 * height)
    screen[i, SX] = _snap(xw)
    screen[i, SY] = _snap(yw)
    screen_f[i, XW] = xw
    screen_f[i, YW] = yw
    screen_f[i, ZW] = f32(np.float64(cz * inv_w) * 0.5 + 0.5)


@jit(inline="always")
def _outcode(cx, cy, cz, cw):  # pragma: no cover - compiled
    """The bits of the clip planes a point (clip coordinates) lies outside."""
    code = 0
    if cx < -cw:
        code |= 1
    if cx > cw:
        code |= 2
    if cy < -cw:
        code |= 4
    if cy > cw:
        code |= 8
    if cz < -cw:
        code |= 16
    if cz > cw:
        code |= 32
    if not cw > 0.0:  # at the eye (x = y = z = w = 0 after rounding): no window position
        code |= 16
    return code


def project_points(
    points: np.ndarray,
    matrix: np.ndarray,
    vbo_points: np.ndarray,
    vbo_matrix: np.ndarray,
    width: int,
    height: int,
    out: Projected,
) -> None:
    """Fill the :class:`Projected` record ``out`` of points (world coordinates) for a ``width`` x ``height`` window.

    Clip coordinates are computed twice: in float64 with ``matrix`` (kept in
    ``out.clip`` for interpolation), and in float32 from ``vbo_points`` and ``vbo_matrix``
    (:func:`vertex_buffer`) rounded to float32, as VTK's vertex shader computes the
    position that OpenGL rasterizes: the outcode, window coordinates and snapped position
    of ``out.screen`` come from those.
    """
    args = points, matrix, vbo_points, vbo_matrix, width, height, out
    parallel_for(_project_part, points.shape[0], *args, item_ns=10)  # 500,000 points in 5 ms


@jit(nogil=True)
def _project_part(lo, hi, points, matrix, vbo_points, vbo_matrix, width, height, out):  # pragma: no cover - compiled
    """The points ``lo .. hi - 1`` of :func:`project_points`."""
    f32 = np.float32
    m64, m32 = matrix, vbo_matrix.astype(np.float32)
    out_clip, screen, screen_f = out.clip, out.screen, out.screen_f
    for i in range(lo, hi):
        i = nonnegative(i)
        x, y, z = points[i, 0], points[i, 1], points[i, 2]
        for r in range(4):
            out_clip[i, r] = m64[r, 0] * x + m64[r, 1] * y + m64[r, 2] * z + m64[r, 3]
        xs, ys, zs = f32(vbo_points[i, 0]), f32(vbo_points[i, 1]), f32(vbo_points[i, 2])
        c0 = m32[0, 0] * xs + m32[0, 1] * ys + m32[0, 2] * zs + m32[0, 3]
        c1 = m32[1, 0] * xs + m32[1, 1] * ys + m32[1, 2] * zs + m32[1, 3]
        c2 = m32[2, 0] * xs + m32[2, 1] * ys + m32[2, 2] * zs + m32[2, 3]
        c3 = m32[3, 0] * xs + m32[3, 1] * ys + m32[3, 2] * zs + m32[3, 3]
        code = _outcode(c0, c1, c2, c3)
        screen[i, CODE] = code
        if code == 0:
            _viewport(c0, c1, c2, c3, width, height, screen, screen_f, i)
        else:
            screen[i, SX] = screen[i, SY] = 0
            screen_f[i, XW] = screen_f[i, YW] = screen_f[i, ZW] = 0.0


@jit(nogil=True)
def clip_triangles(candidates, triangles, clip, width, height):  # pragma: no cover - compiled
    """Cut triangles that cross the view volume into pieces inside it (Sutherland-Hodgman, homogeneous coordinates).

    Each triangle is clipped by the six planes in turn (float64, an edge cut from its
    inside end so that a shared edge is cut at one point) and the polygon left is
    emitted as a fan from its first vertex, as Mesa's draw module does.

    Parameters
    ----------
    candidates : (K,) int64
        Triangles that cross at least one plane.
    triangles : (T, 3) int32
        Point indices.
    clip : (P, 4) float64
        Clip coordinates of the points.
    width, height : int
        The window, for the new vertices' screen records.

    Returns
    -------
    source : (S,) int64
        The triangle each piece came from.
    pieces : (S, 3) int32
        The pieces, as indices into the new vertices.
    vertices : Projected
        The new vertices (screen records from their float64 clip coordinates rounded to float32).
    """
    f32 = np.float32
    planes = _PLANES
    n_max = 9  # a triangle clipped by 6 planes has at most 9 vertices
    poly = np.empty((n_max + 1, 4))
    nxt = np.empty((n_max + 1, 4))
    k_cand = candidates.shape[0]
    src = np.empty(k_cand * (n_max - 2), np.int64)
    sub = np.empty((k_cand * (n_max - 2), 3), np.int32)
    verts = np.empty((k_cand * n_max, 4))
    n_sub = 0
    n_vert = 0
    for k in range(k_cand):
        t = candidates[k]
        n = 3
        for j in range(3):
            for r in range(4):
                poly[j, r] = clip[triangles[t, j], r]
        for p in range(planes.shape[0]):
            m = 0
            for j in range(n):
                a = poly[j]
                b = poly[(j + 1) % n]
                da = planes[p, 0] * a[0] + planes[p, 1] * a[1] + planes[p, 2] * a[2] + planes[p, 3] * a[3]
                db = planes[p, 0] * b[0] + planes[p, 1] * b[1] + planes[p, 2] * b[2] + planes[p, 3] * b[3]
                if da >= 0.0:
                    for r in range(4):
                        nxt[m, r] = a[r]
                    m += 1
                if (da >= 0.0) != (db >= 0.0):
                    # interpolate from the inside vertex, so a shared edge clips to the same point
                    if da >= 0.0:
                        s = da / (da - db)
                        for r in range(4):
                            nxt[m, r] = a[r] + s * (b[r] - a[r])
                    else:
                        s = db / (db - da)
                        for r in range(4):
                            nxt[m, r] = b[r] + s * (a[r] - b[r])
                    m += 1
            n = m
            for j in range(n):
                for r in range(4):
                    poly[j, r] = nxt[j, r]
            if n < 3:
                break
        if n < 3:
            continue
        at_eye = False
        for j in range(n):  # a near plane within rounding of the eye leaves w <= 0 after interpolation
            at_eye = at_eye or not f32(poly[j, 3]) > 0.0
        if at_eye:
            continue
        for j in range(n):
            for r in range(4):
                verts[n_vert + j, r] = poly[j, r]
        for j in range(1, n - 1):  # a fan from the first vertex, as Mesa's draw module emits it
            src[n_sub] = t
            sub[n_sub, 0] = n_vert
            sub[n_sub, 1] = n_vert + j
            sub[n_sub, 2] = n_vert + j + 1
            n_sub += 1
        n_vert += n
    sub_clip = verts[:n_vert].copy()
    sub_screen = np.zeros((n_vert, SCREEN_COLUMNS), np.int32)
    sub_screen_f = sub_screen.view(np.float32)
    for i in range(n_vert):
        _viewport(
            f32(sub_clip[i, 0]),
            f32(sub_clip[i, 1]),
            f32(sub_clip[i, 2]),
            f32(sub_clip[i, 3]),
            width,
            height,
            sub_screen,
            sub_screen_f,
            i,
        )
    return src[:n_sub].copy(), sub[:n_sub].copy(), Projected(sub_clip, sub_screen, sub_screen_f)
