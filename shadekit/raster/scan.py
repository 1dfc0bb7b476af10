"""Scan conversion of triangles: llvmpipe's fixed-point coverage, OpenGL's depth test, per screen band.

Coverage
    A pixel is covered when its centre lies inside the triangle on llvmpipe's subpixel
    grid (see :mod:`shadekit.raster.clip`). For each directed edge ``i -> j`` of the
    triangle, oriented as llvmpipe's setup orients it (``lp_setup_tri.c``), the edge
    function ``E = (y_i - y_j)(x_i - X) - (x_i - x_j)(y_i - Y)`` is an exact 64-bit
    integer; the pixel centre ``(X, Y)`` is inside when ``E > 0`` for all three edges,
    or ``E >= 0`` on a *left* edge (``y_i < y_j``) or a horizontal edge with
    ``x_i > x_j``. In OpenGL's window coordinates (y up) that is a bottom-left fill rule:
    an edge through pixel centres belongs to the triangle on its left or lower side, so
    two triangles sharing an edge cover each of its pixels exactly once.
Depth
    Window depth is a plane over the unsnapped float32 window positions (float64,
    stepped along each row), rounded to float32 and tested with ``GL_LEQUAL`` (VTK's
    depth function) against a buffer cleared to 1. Nothing is culled: back faces are
    drawn and flagged.
Order and threads
    Triangles are drawn in submission order: each mesh's triangles, then the pieces of
    its clipped ones. The screen is cut into bands of rows; each band is rasterized by
    one thread, and sees its triangles in submission order (deterministic binning), so
    every pixel gets the same result on any number of threads.

The kernels, in the order a frame calls them
    :func:`setup_triangles` classifies the triangles of a :class:`DrawCall` (drawn,
    to be clipped, culled) and finds the bands each touches; :func:`bin_triangles` lists
    each band's triangles (:class:`Bins`); :func:`raster_bands` rasterizes the bands into
    a :class:`Frame`; :func:`collect_fragments` gathers the frame's covered pixels;
    :func:`resolve_fragments` computes their cell ids, barycentric weights and depth.
    :mod:`shadekit.raster.reference` says the same in plain Python, one pixel at a time.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from .._jit import jit
from .clip import CODE, FIXED_ONE, FIXED_ORDER, SX, SY, XW, YW, ZW, Projected

#: Rows per screen band (the unit of parallel work).
BAND_ROWS = 16
# Triangle states after setup
_CULLED, _DRAW, _CLIP = 0, 1, 2
# Fixed chunk count for binning, independent of the thread count (determinism).
_BIN_CHUNKS = 32


class DrawCall(NamedTuple):
    """Triangles to rasterize, in submission order, and the projected points they index.

    Attributes
    ----------
    triangles : (T, 3) int32
        Point indices.
    points : Projected
        The points' screen records (``points.screen``, ``points.screen_f``).
    source : (T,) int64 or (0,) int64
        The triangle id each triangle writes (the pieces of a clipped triangle write the
        triangle they came from); empty: its own index.
    """

    triangles: np.ndarray
    points: Projected
    source: np.ndarray


class Setup(NamedTuple):
    """What :func:`setup_triangles` finds per triangle of a draw call.

    Attributes
    ----------
    state : (T,) int8
        0 culled (or off screen), 1 drawn, 2 to be clipped.
    band0, band1 : (T,) int32
        First and last band a drawn triangle touches (unset for the others).
    """

    state: np.ndarray
    band0: np.ndarray
    band1: np.ndarray


class Bins(NamedTuple):
    """The screen cut into bands of ``rows`` rows (window rows, from the bottom) and the triangles of each.

    Band ``b`` holds the triangles ``items[offsets[b]:offsets[b + 1]]``, in submission order.
    """

    rows: int
    offsets: np.ndarray
    items: np.ndarray


class Frame(NamedTuple):
    """The buffers a frame is rasterized into: flat, ``width * height`` pixels, row 0 at the top of the image.

    Attributes
    ----------
    width, height : int
        The window.
    depth : (W*H,) float32
        Window depth, cleared to 1 (empty when counting).
    code : (W*H,) int32
        ``2 * triangle + back`` of the nearest fragment, -1 on the background (empty when counting).
    actor : (W*H,) int16
        Mesh index of the nearest fragment, -1 on the background (empty when counting).
    counts : (2, W*H) int32 or (2, 0) int32
        When not empty, the depth test is off and these count the front and the back faces
        covering each pixel.
    """

    width: int
    height: int
    depth: np.ndarray
    code: np.ndarray
    actor: np.ndarray
    counts: np.ndarray

    @classmethod
    def cleared(cls, width: int, height: int, count_mode: bool = False) -> Frame:
        """Buffers of a new frame: depth 1 and code -1 everywhere, or zero counts in ``count_mode``.

        Examples
        --------
        >>> from shadekit.raster.scan import Frame
        >>> frame = Frame.cleared(4, 3)
        >>> frame.depth.shape, int(frame.code.min()), frame.counts.shape
        ((12,), -1, (2, 0))
        """
        n = 0 if count_mode else width * height
        return cls(
            width,
            height,
            np.ones(n, np.float32),
            np.full(n, -1, np.int32),
            np.full(n, -1, np.int16),
            np.zeros((2, width * height if count_mode else 0), np.int32),
        )


@jit(inline="always")
def _vertices(triangles, screen, t):  # pragma: no cover - compiled
    """The point indices and snapped window positions of triangle ``t``."""
    i0, i1, i2 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
    return (
        i0,
        i1,
        i2,
        np.int64(screen[i0, SX]),
        np.int64(screen[i0, SY]),
        np.int64(screen[i1, SX]),
        np.int64(screen[i1, SY]),
        np.int64(screen[i2, SX]),
        np.int64(screen[i2, SY]),
    )


@jit(inline="always")
def _pixel_box(x0, y0, x1, y1, x2, y2, width, row0, row1):  # pragma: no cover - compiled
    """Pixel centres (integers on the snapped grid) of the bounding box, clamped to the screen rows given."""
    px0 = max((min(x0, x1, x2) + FIXED_ONE - 1) >> FIXED_ORDER, 0)
    px1 = min(max(x0, x1, x2) >> FIXED_ORDER, width - 1)
    py0 = max((min(y0, y1, y2) + FIXED_ONE - 1) >> FIXED_ORDER, row0)
    py1 = min(max(y0, y1, y2) >> FIXED_ORDER, row1)
    return px0, px1, py0, py1


@jit(parallel=True, nogil=True)
def setup_triangles(call, width, height, band_rows):  # pragma: no cover - compiled
    """Classify the triangles of a :class:`DrawCall` (drawn, to be clipped, culled) for a ``width`` x ``height`` window.

    A triangle with a point outside a clip plane is to be clipped, unless all three are
    outside one plane (culled); one of zero area on the subpixel grid, or off the
    screen, is culled. Returns a :class:`Setup`, with the bands of ``band_rows`` rows
    each drawn triangle touches.
    """
    triangles, screen = call.triangles, call.points.screen
    n = triangles.shape[0]
    state = np.empty(n, np.int8)
    band0 = np.empty(n, np.int32)
    band1 = np.empty(n, np.int32)
    for t in numba.prange(n):
        i0, i1, i2, x0, y0, x1, y1, x2, y2 = _vertices(triangles, screen, t)
        state[t] = _CULLED
        o0, o1, o2 = screen[i0, CODE], screen[i1, CODE], screen[i2, CODE]
        if (o0 | o1 | o2) != 0:
            if (o0 & o1 & o2) == 0:
                state[t] = _CLIP
            continue
        if (x0 - x1) * (y2 - y0) - (x2 - x0) * (y0 - y1) == 0:
            continue  # llvmpipe draws neither orientation of a zero-area triangle
        px0, px1, py0, py1 = _pixel_box(x0, y0, x1, y1, x2, y2, width, 0, height - 1)
        if px0 <= px1 and py0 <= py1:
            band0[t] = py0 // band_rows
            band1[t] = py1 // band_rows
            state[t] = _DRAW
    return Setup(state, band0, band1)


@jit(parallel=True, nogil=True)
def bin_triangles(setup, height, band_rows):  # pragma: no cover - compiled
    """List the drawn triangles of each band of ``band_rows`` rows, in submission order (:class:`Bins`).

    Work is split into a fixed number of chunks, so the result does not depend on the
    thread count.
    """
    state, band0, band1 = setup.state, setup.band0, setup.band1
    n_bands = (height + band_rows - 1) // band_rows
    n = state.shape[0]
    n_chunks = _BIN_CHUNKS
    step = (n + n_chunks - 1) // n_chunks
    counts = np.zeros((n_chunks, n_bands + 1), np.int64)
    for c in numba.prange(n_chunks):
        for t in range(c * step, min(n, (c + 1) * step)):
            if state[t] == _DRAW:
                for b in range(band0[t], band1[t] + 1):
                    counts[c, b] += 1
    offsets = np.zeros(n_bands + 1, np.int64)
    starts = np.empty((n_chunks, n_bands), np.int64)
    total = 0
    for b in range(n_bands):
        offsets[b] = total
        for c in range(n_chunks):
            starts[c, b] = total
            total += counts[c, b]
    offsets[n_bands] = total
    items = np.empty(total, np.int32)
    for c in numba.prange(n_chunks):
        pos = starts[c].copy()
        for t in range(c * step, min(n, (c + 1) * step)):
            if state[t] == _DRAW:
                for b in range(band0[t], band1[t] + 1):
                    items[pos[b]] = t
                    pos[b] += 1
    return Bins(band_rows, offsets, items)


@jit(parallel=True, nogil=True)
def raster_bands(call, bins, frame, actor):  # pragma: no cover - compiled
    """Rasterize the binned triangles of a :class:`DrawCall` into a :class:`Frame`, band by band.

    Each covered pixel centre that passes ``z <= depth`` writes its depth, the code
    ``2 * id + back`` (``id`` is ``call.source[t]`` when ``source`` is not empty, else
    ``t``; ``back`` is 1 for a back face) and the mesh index ``actor``. When
    ``frame.counts`` is not empty the depth test is off and ``counts[0]`` /
    ``counts[1]`` count the covering front and back faces instead.
    """
    triangles, screen, screen_f, source = call.triangles, call.points.screen, call.points.screen_f, call.source
    band_rows, offsets, items = bins.rows, bins.offsets, bins.items
    width, height = frame.width, frame.height
    depth, code, actor_buf, counts = frame.depth, frame.code, frame.actor, frame.counts
    n_bands = offsets.shape[0] - 1
    use_source = source.shape[0] > 0
    count_mode = counts.shape[1] > 0
    for b in numba.prange(n_bands):
        row0 = b * band_rows
        row1 = min(row0 + band_rows, height) - 1
        for k in range(offsets[b], offsets[b + 1]):
            t = items[k]
            i0, i1, i2, x0, y0, x1, y1, x2, y2 = _vertices(triangles, screen, t)
            # depth plane over the unsnapped window positions, as llvmpipe's setup computes it
            bx, by = np.float64(screen_f[i0, XW]) - 0.5, np.float64(screen_f[i0, YW]) - 0.5
            z0 = np.float64(screen_f[i0, ZW])
            ex1, ey1 = screen_f[i1, XW] - 0.5 - bx, screen_f[i1, YW] - 0.5 - by
            ex2, ey2 = screen_f[i2, XW] - 0.5 - bx, screen_f[i2, YW] - 0.5 - by
            ez1, ez2 = screen_f[i1, ZW] - z0, screen_f[i2, ZW] - z0
            det = ex1 * ey2 - ex2 * ey1
            inv_det = 1.0 / det if det != 0.0 else 0.0
            dzdx = (ez1 * ey2 - ez2 * ey1) * inv_det
            dzdy = (ex1 * ez2 - ex2 * ez1) * inv_det
            area = (x0 - x1) * (y2 - y0) - (x2 - x0) * (y0 - y1)
            # llvmpipe's area > 0 is clockwise in OpenGL's y-up window: a back face (front is CCW)
            back = 1 if area > 0 else 0
            if back == 0:  # orient as llvmpipe's setup does (swap v0, v1)
                x0, y0, x1, y1 = x1, y1, x0, y0
            # edge functions E_i(X, Y) = c_i + dcdy_i * Y - dcdx_i * X, inside when > 0
            dcdx0, dcdy0 = y0 - y1, x0 - x1
            dcdx1, dcdy1 = y1 - y2, x1 - x2
            dcdx2, dcdy2 = y2 - y0, x2 - x0
            c0 = dcdx0 * x0 - dcdy0 * y0
            c1 = dcdx1 * x1 - dcdy1 * y1
            c2 = dcdx2 * x2 - dcdy2 * y2
            # fill rule: left edges, and horizontal edges running towards -x, are inclusive
            if dcdx0 < 0 or (dcdx0 == 0 and dcdy0 > 0):
                c0 += 1
            if dcdx1 < 0 or (dcdx1 == 0 and dcdy1 > 0):
                c1 += 1
            if dcdx2 < 0 or (dcdx2 == 0 and dcdy2 > 0):
                c2 += 1
            px0, px1, py0, py1 = _pixel_box(x0, y0, x1, y1, x2, y2, width, row0, row1)
            value = 2 * (source[t] if use_source else t) + back
            step0, step1, step2 = dcdx0 << FIXED_ORDER, dcdx1 << FIXED_ORDER, dcdx2 << FIXED_ORDER
            for py in range(py0, py1 + 1):
                ys, xs = py << FIXED_ORDER, px0 << FIXED_ORDER
                e0 = c0 + dcdy0 * ys - dcdx0 * xs
                e1 = c1 + dcdy1 * ys - dcdx1 * xs
                e2 = c2 + dcdy2 * ys - dcdx2 * xs
                row = (height - 1 - py) * width
                z = z0 + dzdx * (px0 - bx) + dzdy * (py - by)
                for px in range(px0, px1 + 1):
                    if ((e0 - 1) | (e1 - 1) | (e2 - 1)) >= 0:  # all three > 0
                        p = row + px
                        if count_mode:
                            counts[back, p] += 1
                        else:
                            zf = np.float32(min(max(z, 0.0), 1.0))
                            if zf <= depth[p]:  # GL_LEQUAL
                                depth[p] = zf
                                code[p] = value
                                actor_buf[p] = actor
                    e0 -= step0
                    e1 -= step1
                    e2 -= step2
                    z += dzdx


@jit(parallel=True, nogil=True)
def collect_fragments(frame, n_blocks):  # pragma: no cover - compiled
    """Gather the covered pixels of a :class:`Frame` in row-major order: (index, triangle, front, actor).

    Two passes over ``n_blocks`` fixed blocks of the buffers (count, then write), so the
    order and the result do not depend on the thread count.
    """
    code, actor_buf = frame.code, frame.actor
    n = code.shape[0]
    step = (n + n_blocks - 1) // n_blocks
    counts = np.zeros(n_blocks + 1, np.int64)
    for blk in numba.prange(n_blocks):
        c = 0
        for p in range(blk * step, min(n, (blk + 1) * step)):
            if code[p] >= 0:
                c += 1
        counts[blk + 1] = c
    starts = np.cumsum(counts)
    total = starts[n_blocks]
    index = np.empty(total, np.int64)
    triangle = np.empty(total, np.int64)
    front = np.empty(total, np.bool_)
    actor = np.empty(total, np.int16)
    for blk in numba.prange(n_blocks):
        f = starts[blk]
        for p in range(blk * step, min(n, (blk + 1) * step)):
            value = code[p]
            if value >= 0:
                index[f] = p
                triangle[f] = value >> 1
                front[f] = (value & 1) == 0
                actor[f] = actor_buf[p]
                f += 1
    return index, triangle, front, actor


@jit(parallel=True, nogil=True)
def resolve_fragments(
    which,
    pixels,
    fragment_actor,
    tri_ids,
    triangles,
    clip,
    triangle_cells,
    width,
    height,
    out_cell,
    out_bary,
    out_depth,
):  # pragma: no cover - compiled
    """Cell id, perspective-correct barycentric weights and window depth of the fragments of actor ``which``.

    The weights solve ``sum_i b_i (X_i, Y_i, W_i) ~ (x_ndc, y_ndc, 1)`` in the
    triangle's homogeneous clip coordinates, which is exact for clipped triangles
    too; the depth is ``(z / w) / 2 + 1/2`` of the interpolated clip coordinates
    (OpenGL's window depth). Surface attributes are left to the shaders
    (:mod:`shadekit.raster.fragments`).
    """
    for f in numba.prange(pixels.shape[0]):
        if fragment_actor[f] != which:
            continue
        p = pixels[f]
        t = tri_ids[f]
        row = p // width
        col = p - row * width
        xn = (col + 0.5) * 2.0 / width - 1.0
        yn = (height - row - 0.5) * 2.0 / height - 1.0
        i0, i1, i2 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        ax, ay, aw = clip[i0, 0], clip[i0, 1], clip[i0, 3]
        bx, by, bw = clip[i1, 0], clip[i1, 1], clip[i1, 3]
        cx, cy, cw = clip[i2, 0], clip[i2, 1], clip[i2, 3]
        # rows of adj([a b c]) dotted with (xn, yn, 1)
        w0 = (by * cw - bw * cy) * xn + (bw * cx - bx * cw) * yn + (bx * cy - by * cx)
        w1 = (cy * aw - cw * ay) * xn + (cw * ax - cx * aw) * yn + (cx * ay - cy * ax)
        w2 = (ay * bw - aw * by) * xn + (aw * bx - ax * bw) * yn + (ax * by - ay * bx)
        s = w0 + w1 + w2
        if s != 0.0:
            inv = 1.0 / s
            w0, w1, w2 = w0 * inv, w1 * inv, w2 * inv
        else:
            w0 = w1 = w2 = 1.0 / 3.0
        out_cell[f] = triangle_cells[t]
        out_bary[f, 0], out_bary[f, 1], out_bary[f, 2] = w0, w1, w2
        zc = w0 * clip[i0, 2] + w1 * clip[i1, 2] + w2 * clip[i2, 2]
        wc = w0 * aw + w1 * bw + w2 * cw
        out_depth[f] = min(max(0.5 * zc / wc + 0.5, 0.0), 1.0) if wc != 0.0 else 1.0
