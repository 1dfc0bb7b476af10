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
    its clipped ones. The screen is cut into bands of rows; each band is drawn by one
    thread, and sees its triangles in submission order (deterministic binning), so
    every pixel gets the same result on any number of threads.
Small triangles
    A mesh of a million triangles on a 1920 x 1080 window covers a pixel or two per
    triangle. Setup reads the triangles in order (a stream through memory, in chunks of
    a fixed size) and finds the covered pixel centres of each triangle whose pixel box
    is at most 2 x 2; binning then lists those as fragments (pixel, depth, code), each
    with the depth that scanning the triangle would give it, and a band only tests them
    against its depth buffer. Larger triangles are binned whole and scanned per band.
    Nothing but the order of the work changes: the frame is the same bit for bit.
    Setup classifies the triangles without a branch, :data:`CLASSIFY_BLOCK` at a time,
    from a table of their corners (one row per coordinate), so that the compiler runs that
    loop on several triangles at once (SIMD); only the triangles that make entries are
    read again.

The kernels, in the order a frame calls them
    :func:`setup_triangles` classifies the triangles of a :class:`DrawCall` (drawn,
    to be clipped, culled), finds the pixels the small ones cover and counts the bin
    entries of each chunk and band; :func:`bin_triangles` lists each band's entries
    (:class:`Bins`); :func:`raster_bands` draws the bands into a :class:`Frame`;
    :func:`count_fragments` and :func:`collect_fragments` gather the frame's covered pixels;
    :func:`resolve_fragments` computes their cell ids, barycentric weights and depth.
    :mod:`shadekit.raster.reference` says the same in plain Python, one pixel at a time.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._jit import jit, nonnegative, parallel_for
from .clip import CODE, FIXED_ONE, FIXED_ORDER, SX, SY, XW, YW, ZW, Projected
from .fragments import PREFETCH_AHEAD, prefetch_row
from .scratch import scratch

#: Rows per screen band (the unit of parallel work).
BAND_ROWS = 16
# Triangle states after setup
_CULLED, _DRAW, _CLIP = 0, 1, 2
#: Bytes of one bin entry (a fragment of a small triangle, or a larger triangle in a band).
BIN_ENTRY_BYTES = 12
#: Triangles per chunk of setup and binning (a fixed size: the result is independent of the thread count).
SETUP_CHUNK = 4096
#: Triangles setup classifies at a time: its tables (49 KiB a thread) stay in the cache, and under the size
#: (128 KiB) past which malloc maps fresh pages for every call.
CLASSIFY_BLOCK = 1024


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
    """What :func:`setup_triangles` finds in a draw call: each triangle's state, and its bin entries chunk by chunk.

    Attributes
    ----------
    state : (T,) int8
        0 culled (off screen, of zero area, or a small triangle that covers no pixel
        centre), 1 drawn, 2 to be clipped.
    entries : (C * 4 * SETUP_CHUNK, 4) int32
        Chunk ``c`` (:data:`SETUP_CHUNK` triangles) writes its entries, in submission
        order, from row ``c * 4 * SETUP_CHUNK`` on (the rows after its ``filled`` are not
        entries): a covered pixel of a small triangle as ``(pixel, depth, code, band)``, a larger
        triangle as ``(-1 - last band, 0, t, first band)``. ``entries_f`` is the same
        memory as float32 (the depth). Scratch memory (:mod:`shadekit.raster.scratch`):
        valid until the thread's next :func:`setup_triangles`.
    filled : (C,) int64
        How many entries each chunk wrote.
    counts : (C, B) int64
        Bin entries that chunk ``c`` makes in band ``b``: one per covered pixel of a
        small triangle, one per band touched by a larger one.
    """

    state: np.ndarray
    entries: np.ndarray
    entries_f: np.ndarray
    filled: np.ndarray
    counts: np.ndarray


class Bins(NamedTuple):
    """The screen cut into bands of ``rows`` rows (window rows, from the bottom) and what each band draws.

    Band ``b`` draws the entries ``entries[offsets[b]:offsets[b + 1]]``, in submission
    order. An entry is a fragment of a small triangle, ``(pixel, depth, code)``: the flat
    pixel index (row 0 at the top), the float32 window depth (read through
    ``entries_f``) and ``2 * triangle id + back``; or a larger triangle to scan in the
    band, ``(-1, 0, t)`` with ``t`` its index in the draw call. ``entries`` is scratch
    memory (:mod:`shadekit.raster.scratch`): valid until the thread's next :func:`bin_triangles`.
    """

    rows: int
    offsets: np.ndarray
    entries: np.ndarray
    entries_f: np.ndarray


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
    def cleared(cls, width: int, height: int, count_mode: bool = False, reuse: bool = False) -> Frame:
        """Buffers of a new frame: depth 1 and code -1 everywhere, or zero counts in ``count_mode``.

        With ``reuse`` the depth, code and mesh buffers are the thread's scratch memory
        (:mod:`shadekit.raster.scratch`): for a frame whose buffers are read, copied out and
        dropped before the next such frame.

        Examples
        --------
        >>> from shadekit.raster.scan import Frame
        >>> frame = Frame.cleared(4, 3)
        >>> frame.depth.shape, int(frame.code.min()), frame.counts.shape
        ((12,), -1, (2, 0))
        """
        n = 0 if count_mode else width * height
        new = (
            (lambda name, dtype: scratch(f"frame {name}", (n,), dtype))
            if reuse
            else (lambda _, dtype: np.empty(n, dtype))
        )
        frame = cls(
            width,
            height,
            new("depth", np.float32),
            new("code", np.int32),
            new("actor", np.int16),
            np.zeros((2, width * height if count_mode else 0), np.int32),
        )
        _clear(frame.depth, frame.code, frame.actor)
        return frame


@jit(nogil=True)
def _clear_part(lo, hi, depth, code, actor):  # pragma: no cover - compiled
    for p in range(lo, hi):
        p = nonnegative(p)
        depth[p] = 1.0
        code[p] = -1
        actor[p] = -1


def _clear(depth: np.ndarray, code: np.ndarray, actor: np.ndarray) -> None:
    """Depth 1, code and actor -1: the cleared buffers (in parallel: they are the largest arrays of a frame)."""
    parallel_for(_clear_part, depth.shape[0], depth, code, actor, item_ns=0.3)  # 1920 x 1080 pixels in 0.6 ms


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


@jit(inline="always")
def _edges(x0, y0, x1, y1, x2, y2):  # pragma: no cover - compiled
    """Facing and edge functions ``E_i(X, Y) = c_i + dcdy_i * Y - dcdx_i * X`` (inside when > 0), with the fill rule."""
    area = (x0 - x1) * (y2 - y0) - (x2 - x0) * (y0 - y1)
    # llvmpipe's area > 0 is clockwise in OpenGL's y-up window: a back face (front is CCW)
    back = 1 if area > 0 else 0
    if back == 0:  # orient as llvmpipe's setup does (swap v0, v1)
        x0, y0, x1, y1 = x1, y1, x0, y0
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
    return back, c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2


@jit(inline="always")
def _inside_bit(e0, e1, e2):  # pragma: no cover - compiled
    """1 when all three edge values are > 0 (the pixel centre is inside), else 0, without a branch."""
    return (~((e0 - 1) | (e1 - 1) | (e2 - 1)) >> 63) & 1


@jit(inline="always")
def _small_coverage(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, px0, px1, py0, py1):  # pragma: no cover
    """The covered pixel centres of a pixel box of at most 2 x 2, as bits, without a branch.

    Bit 0 is ``(px0, py0)``, bit 1 ``(px0 + 1, py0)``, bit 2 ``(px0, py0 + 1)``, bit 3
    ``(px0 + 1, py0 + 1)``; bits outside the box are 0.
    """
    xs, ys = px0 << FIXED_ORDER, py0 << FIXED_ORDER
    e0 = c0 + dcdy0 * ys - dcdx0 * xs
    e1 = c1 + dcdy1 * ys - dcdx1 * xs
    e2 = c2 + dcdy2 * ys - dcdx2 * xs
    sx0, sx1, sx2 = dcdx0 << FIXED_ORDER, dcdx1 << FIXED_ORDER, dcdx2 << FIXED_ORDER
    sy0, sy1, sy2 = dcdy0 << FIXED_ORDER, dcdy1 << FIXED_ORDER, dcdy2 << FIXED_ORDER
    wide = np.int64(px1 > px0)
    tall = np.int64(py1 > py0)
    bits = _inside_bit(e0, e1, e2)
    bits |= (_inside_bit(e0 - sx0, e1 - sx1, e2 - sx2) & wide) << 1
    bits |= (_inside_bit(e0 + sy0, e1 + sy1, e2 + sy2) & tall) << 2
    bits |= (_inside_bit(e0 + sy0 - sx0, e1 + sy1 - sx1, e2 + sy2 - sx2) & wide & tall) << 3
    return bits


@jit(inline="always")
def _depth_plane(screen_f, i0, i1, i2):  # pragma: no cover - compiled
    """The depth plane over the unsnapped window positions, as llvmpipe's setup computes it: origin and slopes."""
    bx, by = np.float64(screen_f[i0, XW]) - 0.5, np.float64(screen_f[i0, YW]) - 0.5
    z0 = np.float64(screen_f[i0, ZW])
    ex1, ey1 = screen_f[i1, XW] - 0.5 - bx, screen_f[i1, YW] - 0.5 - by
    ex2, ey2 = screen_f[i2, XW] - 0.5 - bx, screen_f[i2, YW] - 0.5 - by
    ez1, ez2 = screen_f[i1, ZW] - z0, screen_f[i2, ZW] - z0
    det = ex1 * ey2 - ex2 * ey1
    inv_det = 1.0 / det if det != 0.0 else 0.0
    dzdx = (ez1 * ey2 - ez2 * ey1) * inv_det
    dzdy = (ex1 * ez2 - ex2 * ez1) * inv_det
    return bx, by, z0, dzdx, dzdy


@jit(inline="always")
def _window_depth(z):  # pragma: no cover - compiled
    """The depth buffer's value of a fragment at plane depth ``z``: clamped to [0, 1], as float32."""
    return np.float32(min(max(z, 0.0), 1.0))


@jit(inline="always")
def _fragment_code(source, t, back):  # pragma: no cover - compiled
    """The code buffer's value of triangle ``t``'s fragment: ``2 * id + back``, ``id`` from ``source`` unless empty."""
    return 2 * (source[t] if source.shape[0] > 0 else t) + back


@jit(inner=True, nogil=True)
def _gather_corners(triangles, screen, t0, t1, corners):  # pragma: no cover - compiled
    """The snapped corners and outcodes of the triangles ``t0 .. t1 - 1``, one row per quantity, for :func:`_classify`.

    Rows 0-5 are ``x0, y0, x1, y1, x2, y2``, row 6 the outcodes' OR, row 7 their AND;
    column ``k`` is triangle ``t0 + k``. Contiguous rows let the compiler classify the
    triangles several at a time (SIMD), which the point indices' gather would prevent.
    """
    for t in range(t0, t1):
        t = nonnegative(t)
        k = t - t0
        i0, i1, i2 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        corners[0, k], corners[1, k] = screen[i0, SX], screen[i0, SY]
        corners[2, k], corners[3, k] = screen[i1, SX], screen[i1, SY]
        corners[4, k], corners[5, k] = screen[i2, SX], screen[i2, SY]
        o0, o1, o2 = screen[i0, CODE], screen[i1, CODE], screen[i2, CODE]
        corners[6, k], corners[7, k] = o0 | o1 | o2, o0 & o1 & o2


@jit(inner=True, nogil=True)
def _classify(corners, m, width, height, state, kind, box):  # pragma: no cover - compiled
    """The state of the first ``m`` triangles of :func:`_gather_corners`'s table, and what setup does with each.

    Without a branch, so that the loop runs several triangles at a time. ``state[k]`` is
    culled, drawn or to be clipped; ``kind[k]`` holds the covered pixel centres of a small
    drawn triangle (:func:`_small_coverage`'s bits 0-3), bit 4 for a larger drawn one, bit
    5 for a back face (0 in bits 0-4: the triangle makes no entry); ``box[:, k]`` holds the
    first column, first row and last row of its pixel box.
    """
    x0s, y0s, x1s, y1s, x2s, y2s, any_out, all_out = (
        corners[0],
        corners[1],
        corners[2],
        corners[3],
        corners[4],
        corners[5],
        corners[6],
        corners[7],
    )
    first_column, first_row, last_row = box[0], box[1], box[2]
    for k in range(m):
        x0, y0, x1, y1 = np.int64(x0s[k]), np.int64(y0s[k]), np.int64(x1s[k]), np.int64(y1s[k])
        x2, y2 = np.int64(x2s[k]), np.int64(y2s[k])
        px0, px1, py0, py1 = _pixel_box(x0, y0, x1, y1, x2, y2, width, 0, height - 1)
        back, c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2 = _edges(x0, y0, x1, y1, x2, y2)
        bits = _small_coverage(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, px0, px1, py0, py1)
        # llvmpipe draws neither orientation of a zero-area triangle
        drawn = (any_out[k] == 0) & ((x0 - x1) * (y2 - y0) - (x2 - x0) * (y0 - y1) != 0)
        small = (px1 - px0 <= 1) & (py1 - py0 <= 1)  # a box of 2 x 2 pixels at most: binned as fragments
        bits *= np.int64(drawn & small)
        larger = drawn & ~small & (px0 <= px1) & (py0 <= py1)
        clipped = (any_out[k] != 0) & (all_out[k] == 0)
        kind[k] = np.uint8(bits | (np.int64(larger) << 4) | (back << 5))
        state[k] = _CLIP if clipped else (_DRAW if (bits != 0) | larger else _CULLED)
        first_column[k], first_row[k], last_row[k] = px0, py0, py1


def setup_triangles(call: DrawCall, width: int, height: int, band_rows: int) -> Setup:
    """Classify the triangles of a :class:`DrawCall` (drawn, to be clipped, culled) and make their bin entries.

    A triangle with a point outside a clip plane is to be clipped, unless all three are
    outside one plane (culled); one of zero area on the subpixel grid, off the screen,
    or small (a pixel box of at most 2 x 2) and covering no pixel centre, is culled. A
    small drawn triangle makes one entry per covered pixel centre, with its window
    depth stepped along the row from the pixel box's first column as
    :func:`raster_bands` steps it, so both give the same bits; a larger one makes one
    entry, and is scanned in each band it touches. The triangles are read in order (a
    stream through memory), in chunks of a fixed size, so the result does not depend on
    the thread count. Returns a :class:`Setup`; :func:`bin_triangles` sorts the entries
    into bands.
    """
    n = call.triangles.shape[0]
    n_chunks = (n + SETUP_CHUNK - 1) // SETUP_CHUNK
    state = np.empty(n, np.int8)
    # scratch, sparse: a chunk writes only the start of its rows
    entries = scratch("setup entries", (n_chunks * 4 * SETUP_CHUNK, 4), np.int32, sparse=True)
    filled, counts = np.zeros(n_chunks, np.int64), np.zeros((n_chunks, (height + band_rows - 1) // band_rows), np.int64)
    parallel_for(_setup_part, n_chunks, call, width, height, band_rows, state, entries, filled, counts)
    return Setup(state, entries, entries.view(np.float32), filled, counts)


@jit(inline="always")
def _small_entry(entries, entries_f, e, pixel, z, value, band, covered):  # pragma: no cover - compiled
    """Write a small triangle's entry for one pixel centre at row ``e``; the next row to write: ``e + covered``.

    Written whether covered or not (the next entry overwrites an uncovered one), so
    that a triangle's entries take no branch.
    """
    entries[e, 0], entries[e, 2], entries[e, 3] = pixel, value, band
    entries_f[e, 1] = _window_depth(z)
    return e + covered


@jit(nogil=True)
def _setup_part(lo, hi, call, width, height, band_rows, state, entries, filled, counts):  # pragma: no cover - compiled
    """The chunks ``lo .. hi - 1`` of :func:`setup_triangles`.

    A chunk's triangles are classified :data:`CLASSIFY_BLOCK` at a time (:func:`_classify`),
    listed when they make entries, and only those are read again to make them.
    """
    n = call.triangles.shape[0]
    capacity = 4 * SETUP_CHUNK  # entries a chunk may make: 4 per small triangle, 1 per larger one
    corners = np.empty((8, CLASSIFY_BLOCK), np.int32)
    kind, listed = np.empty(CLASSIFY_BLOCK, np.uint8), np.empty(CLASSIFY_BLOCK, np.int32)
    box = np.empty((3, CLASSIFY_BLOCK), np.int32)
    for c in range(lo, hi):
        c = nonnegative(c)
        e = c * capacity
        for t0 in range(c * SETUP_CHUNK, min(n, (c + 1) * SETUP_CHUNK), CLASSIFY_BLOCK):
            t1 = min(n, t0 + CLASSIFY_BLOCK)
            _gather_corners(call.triangles, call.points.screen, t0, t1, corners)
            _classify(corners, t1 - t0, width, height, state[t0:t1], kind, box)
            m = 0
            for k in range(t1 - t0):  # the triangles that make entries, without a branch
                listed[nonnegative(m)] = k
                m += np.int64(kind[k] & 31 != 0)
            e = _make_entries(call, t0, listed[:m], kind, box, width, height, band_rows, entries, counts[c], e)
        filled[c] = e - c * capacity


@jit(inline="always")
def _make_entries(call, t0, listed, kind, box, width, height, band_rows, entries, counts, e):  # pragma: no cover
    """The entries of the listed triangles ``t0 + listed`` (classified by :func:`_classify`), from row ``e``; the next row."""
    triangles, screen_f, source = call.triangles, call.points.screen_f, call.source
    entries_f = entries.view(np.float32)
    for k in listed:
        k = nonnegative(k)
        t, how = t0 + k, np.int64(kind[k])
        px0, py0 = np.int64(box[0, k]), np.int64(box[1, k])
        b0 = py0 // band_rows
        if how & 16:  # a larger triangle: one entry, scanned in each band it touches
            b1 = np.int64(box[2, k]) // band_rows
            entries[e, 0], entries[e, 1], entries[e, 2], entries[e, 3] = -1 - b1, 0, t, b0
            e += 1
            for b in range(b0, b1 + 1):
                counts[b] += 1
            continue
        # a small one: an entry per covered pixel centre
        i0, i1, i2 = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        bx, by, z0, dzdx, dzdy = _depth_plane(screen_f, i0, i1, i2)
        value = _fragment_code(source, t, how >> 5)
        b1 = b0 + np.int64(how & 12 != 0 and py0 + 1 == (b0 + 1) * band_rows)  # the upper row's band
        pixel = (height - 1 - py0) * width + px0
        z = z0 + dzdx * (px0 - bx) + dzdy * (py0 - by)  # stepped along the row from px0, as raster_bands
        z_up = z0 + dzdx * (px0 - bx) + dzdy * (py0 + 1 - by)
        e = _small_entry(entries, entries_f, e, pixel, z, value, b0, how & 1)
        e = _small_entry(entries, entries_f, e, pixel + 1, z + dzdx, value, b0, (how >> 1) & 1)
        e = _small_entry(entries, entries_f, e, pixel - width, z_up, value, b1, (how >> 2) & 1)
        e = _small_entry(entries, entries_f, e, pixel - width + 1, z_up + dzdx, value, b1, (how >> 3) & 1)
        counts[b0] += (how & 1) + ((how >> 1) & 1)
        counts[b1] += ((how >> 2) & 1) + ((how >> 3) & 1)
    return e


def bin_triangles(setup: Setup, band_rows: int) -> Bins:
    """Sort the entries of :func:`setup_triangles` into bands of ``band_rows`` rows, in submission order (:class:`Bins`).

    A larger triangle's entry goes to every band it touches. The chunks are binned in
    parallel into the places their counts give, so the result does not depend on the
    thread count.
    """
    counts = setup.counts
    # entry k of band b goes after the bands before b and, in band b, after the chunks before its own
    flat = counts.T.ravel()  # band by band, chunk by chunk
    places = np.cumsum(flat) - flat
    starts = np.ascontiguousarray(places.reshape(counts.shape[1], counts.shape[0]).T)
    offsets = (
        np.append(places[:: counts.shape[0]], flat.sum()) if counts.size else np.zeros(counts.shape[1] + 1, np.int64)
    )
    entries = scratch("bin entries", (int(offsets[-1]), 3), np.int32)
    parallel_for(_bin_part, setup.counts.shape[0], setup, starts, entries)
    return Bins(band_rows, offsets, entries, entries.view(np.float32))


@jit(nogil=True)
def _bin_part(lo, hi, setup, starts, entries):  # pragma: no cover - compiled
    """The chunks ``lo .. hi - 1`` of :func:`bin_triangles`."""
    src, filled = setup.entries, setup.filled
    capacity = 4 * SETUP_CHUNK
    for c in range(lo, hi):
        c = nonnegative(c)
        pos = starts[c].copy()
        for k in range(c * capacity, c * capacity + filled[c]):
            k = nonnegative(k)
            p = src[k, 0]
            if p >= 0:
                b = src[k, 3]
                e = pos[b]
                entries[e, 0], entries[e, 1], entries[e, 2] = p, src[k, 1], src[k, 2]
                pos[b] = e + 1
            else:
                for b in range(src[k, 3], -p):  # first band .. last band
                    e = pos[b]
                    entries[e, 0], entries[e, 1], entries[e, 2] = -1, 0, src[k, 2]
                    pos[b] = e + 1


@jit(inline="always")
def _raster_triangle(
    triangles, screen, screen_f, source, t, depth, code, actor_buf, counts, actor, width, height, row0, row1
):  # pragma: no cover - compiled
    """Scan triangle ``t`` of a draw call over the rows ``row0..row1`` of the frame (see :func:`raster_bands`)."""
    count_mode = counts.shape[1] > 0
    i0, i1, i2, x0, y0, x1, y1, x2, y2 = _vertices(triangles, screen, t)
    bx, by, z0, dzdx, dzdy = _depth_plane(screen_f, i0, i1, i2)
    back, c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2 = _edges(x0, y0, x1, y1, x2, y2)
    px0, px1, py0, py1 = _pixel_box(x0, y0, x1, y1, x2, y2, width, row0, row1)
    value = _fragment_code(source, t, back)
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
                    zf = _window_depth(z)
                    if zf <= depth[p]:  # GL_LEQUAL
                        depth[p] = zf
                        code[p] = value
                        actor_buf[p] = actor
            e0 -= step0
            e1 -= step1
            e2 -= step2
            z += dzdx


def raster_bands(call: DrawCall, bins: Bins, frame: Frame, actor: int) -> None:
    """Draw the bins of a :class:`DrawCall` into a :class:`Frame`, band by band, each in submission order.

    Each covered pixel centre that passes ``z <= depth`` writes its depth, the code
    ``2 * id + back`` (``id`` is ``call.source[t]`` when ``source`` is not empty, else
    ``t``; ``back`` is 1 for a back face) and the mesh index ``actor``: a binned
    fragment is tested as it is, a binned triangle is scanned over the band's rows. When
    ``frame.counts`` is not empty the depth test is off and ``counts[0]`` /
    ``counts[1]`` count the covering front and back faces instead.
    """
    parallel_for(_raster_part, bins.offsets.shape[0] - 1, call, bins, frame, actor)


@jit(nogil=True)
def _raster_part(lo, hi, call, bins, frame, actor):  # pragma: no cover - compiled
    """The bands ``lo .. hi - 1`` of :func:`raster_bands`."""
    triangles, screen, screen_f, source = call.triangles, call.points.screen, call.points.screen_f, call.source
    band_rows, offsets, entries, entries_f = bins.rows, bins.offsets, bins.entries, bins.entries_f
    width, height = frame.width, frame.height
    depth, code, actor_buf, counts = frame.depth, frame.code, frame.actor, frame.counts
    count_mode = counts.shape[1] > 0
    for b in range(lo, hi):
        b = nonnegative(b)
        row0 = b * band_rows
        row1 = min(row0 + band_rows, height) - 1
        for k in range(offsets[b], offsets[b + 1]):
            k = nonnegative(k)
            p = entries[k, 0]
            if p < 0:
                t = entries[k, 2]
                _raster_triangle(
                    triangles,
                    screen,
                    screen_f,
                    source,
                    t,
                    depth,
                    code,
                    actor_buf,
                    counts,
                    actor,
                    width,
                    height,
                    row0,
                    row1,
                )
            elif count_mode:
                counts[entries[k, 2] & 1, p] += 1
            else:  # GL_LEQUAL, without a branch (the nearer of a front and a back face is a coin toss)
                zf, held = entries_f[k, 1], depth[p]
                passed = zf <= held
                depth[p] = zf if passed else held
                code[p] = entries[k, 2] if passed else code[p]
                actor_buf[p] = actor if passed else actor_buf[p]


def count_fragments(frame: Frame, n_blocks: int) -> np.ndarray:
    """The first pass of :func:`collect_fragments`: where each of ``n_blocks`` fixed blocks of the frame starts its
    fragments (``starts[-1]``: how many pixels a fragment covers, what the second pass will gather)."""
    step = (frame.code.shape[0] + n_blocks - 1) // n_blocks
    counts = np.zeros(n_blocks + 1, np.int64)
    parallel_for(_count_part, n_blocks, frame.code, step, counts, item_ns=0.15 * step)  # 0.15 ns a pixel
    return np.cumsum(counts)


def collect_fragments(frame: Frame, starts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Gather the covered pixels of a :class:`Frame` in row-major order: (index, triangle, front, actor).

    The second pass over the fixed blocks :func:`count_fragments` counted (``starts``), so
    the order and the result do not depend on the thread count.
    """
    n_blocks = starts.shape[0] - 1
    step = (frame.code.shape[0] + n_blocks - 1) // n_blocks
    total = int(starts[n_blocks])
    out = np.empty(total, np.int64), np.empty(total, np.int64), np.empty(total, np.bool_), np.empty(total, np.int16)
    parallel_for(_collect_part, n_blocks, frame, step, starts, *out, item_ns=0.5 * step)  # 0.4-0.55 ns a pixel
    return out


@jit(nogil=True)
def _count_part(lo, hi, code, step, counts):  # pragma: no cover - compiled
    """The covered pixels of the blocks ``lo .. hi - 1`` of :func:`collect_fragments`, block ``b``'s in ``counts[b + 1]``."""
    n = code.shape[0]
    for blk in range(lo, hi):
        blk = nonnegative(blk)
        c = 0
        for p in range(blk * step, min(n, (blk + 1) * step)):
            p = nonnegative(p)
            if code[p] >= 0:
                c += 1
        counts[blk + 1] = c


@jit(nogil=True)
def _collect_part(lo, hi, frame, step, starts, index, triangle, front, actor):  # pragma: no cover - compiled
    """The fragments of the blocks ``lo .. hi - 1`` of :func:`collect_fragments`."""
    code, actor_buf = frame.code, frame.actor
    n = code.shape[0]
    for blk in range(lo, hi):
        blk = nonnegative(blk)
        f = starts[blk]
        for p in range(blk * step, min(n, (blk + 1) * step)):
            p = nonnegative(p)
            value = code[p]
            if value >= 0:
                index[f] = p
                triangle[f] = value >> 1
                front[f] = (value & 1) == 0
                actor[f] = actor_buf[p]
                f += 1


def resolve_fragments(
    which: int,
    pixels: np.ndarray,
    fragment_actor: np.ndarray,
    tri_ids: np.ndarray,
    triangles: np.ndarray,
    clip: np.ndarray,
    triangle_cells: np.ndarray,
    width: int,
    height: int,
    out_cell: np.ndarray,
    out_bary: np.ndarray,
    out_depth: np.ndarray,
) -> None:
    """Cell id, perspective-correct barycentric weights and window depth of the fragments of actor ``which``.

    The weights solve ``sum_i b_i (X_i, Y_i, W_i) ~ (x_ndc, y_ndc, 1)`` in the
    triangle's homogeneous clip coordinates, which is exact for clipped triangles
    too; the depth is ``(z / w) / 2 + 1/2`` of the interpolated clip coordinates
    (OpenGL's window depth). Surface attributes are left to the shaders
    (:mod:`shadekit.raster.fragments`).
    """
    parallel_for(
        _resolve_part,
        pixels.shape[0],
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
        item_ns=15,  # 291,404 fragments in 4.4-5.5 ms
    )


@jit(nogil=True)
def _resolve_part(
    lo,
    hi,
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
    """The fragments ``lo .. hi - 1`` of :func:`resolve_fragments`."""
    n = pixels.shape[0]
    for f in range(lo, hi):
        f = nonnegative(f)
        if f + 2 * PREFETCH_AHEAD < n:
            prefetch_row(triangles, tri_ids[f + 2 * PREFETCH_AHEAD])
            prefetch_row(triangle_cells, tri_ids[f + 2 * PREFETCH_AHEAD])
        if f + PREFETCH_AHEAD < n and fragment_actor[f + PREFETCH_AHEAD] == which:
            ahead = tri_ids[f + PREFETCH_AHEAD]
            prefetch_row(clip, triangles[ahead, 0])
            prefetch_row(clip, triangles[ahead, 1])
            prefetch_row(clip, triangles[ahead, 2])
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
