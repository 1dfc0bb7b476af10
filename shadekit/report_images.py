"""The pictures of a cross-check report: difference heat maps, pixel masks, side-by-side views.

Every function takes a :class:`~shadekit.Measurement` and returns PNG bytes (or an
image array); :func:`measurement_pngs` draws the three pictures of a measurement with
its difference computed once. The heat maps are drawn pixel for pixel in matplotlib's
``inferno`` colours, with a labelled colour bar drawn once per scale and reused; text
and layout are done with Pillow, each image in a thin grey frame so that panels stay
apart on a white background. Float colours (the colour map's, shadekit's images)
become 8-bit colours as VTK rounds them (:func:`shadekit.rgb_to_uint8`), as
:func:`shadekit.save_image` writes them. PNGs are encoded unfiltered at zlib-ng's fastest level, the
pictures of a report's measurements in a thread per CPU (:func:`reports_pngs`).
"""

from __future__ import annotations

import functools
import os
import threading
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from ._arrays import filled, frozen, row_max
from .colors import image_to_uint8, rgb_to_uint8
from .measurement import Measurement
from .metrics import row_differences

#: Colours of the pixel categories in the mask image.
MASK_COLORS = {
    "background": (0, 0, 0),
    "compared": (90, 90, 90),
    "silhouette (compared)": (255, 255, 255),
    "id mismatch": (255, 170, 0),
    "coverage mismatch": (230, 30, 30),
    "discontinuity": (40, 150, 255),
    "left out": (170, 70, 210),
}
_HEAT_CMAP = "inferno"


def mask_image(measurement: Measurement) -> np.ndarray:
    """Draw the pixel categories of a measurement as a uint8 RGB image (colours of :data:`MASK_COLORS`).

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> ids = (np.array([[0, -1]]), np.array([[0, -1]]))
    >>> m = sk.measure("flat", "gbuffer", "", np.zeros((1, 2, 3), np.uint8), np.zeros((1, 2, 3)), ids)
    >>> mask_image(m)[0].tolist()
    [[255, 255, 255], [0, 0, 0]]
    """
    m = measurement
    names = list(MASK_COLORS)
    category = np.zeros(m.compared.shape, dtype=np.uint8)  # index into MASK_COLORS; later categories win
    for name, where in (
        ("compared", m.compared),
        ("silhouette (compared)", m.compared & m.silhouette_mask),
        ("id mismatch", m.id_mismatch),
        ("coverage mismatch", m.coverage_mismatch),
        ("discontinuity", m.discontinuity_mask),
        ("left out", m.left_out_mask),
    ):
        category[where] = names.index(name)
    return np.take(np.array(list(MASK_COLORS.values()), dtype=np.uint8), category, axis=0)


#: Colour of pixels left out of the heat map (not compared).
_NOT_COMPARED = (89, 115, 140)
#: Colour of the frame around each panel, margin and gap between panels, in pixels.
_FRAME, _MARGIN, _GAP = (150, 150, 150), 8, 14
#: Deflate level of the PNGs: zlib-ng's 1 compresses a report's pictures three times as fast as zlib's 1
#: (20 ms against 57 for the built-in scene's 30 pictures, 26 MB of pixels), into files a fifth larger.
_PNG_LEVEL = 1
_BAR_LABEL = "|VTK - shadekit|, 8-bit levels (max of R, G, B)"


@functools.lru_cache(maxsize=1)
def _heat_lut() -> np.ndarray:
    """The colour map as 256 uint8 colours: ``lut[min(int(256 x), 255)]`` is matplotlib's ``cmap(x)`` rounded."""
    import matplotlib

    return frozen(rgb_to_uint8(matplotlib.colormaps[_HEAT_CMAP](np.arange(256))[:, :3]))


def _heat_index(fraction: np.ndarray) -> np.ndarray:
    """Index of :func:`_heat_lut` for values in [0, 1], as matplotlib's colour map picks its entry."""
    return np.minimum((np.clip(fraction, 0.0, 1.0) * 256).astype(np.intp), 255)


def _vmax(m: Measurement) -> float:
    """The top of the heat map's scale: the largest difference, rounded up to a level (at least 2)."""
    return max(2.0, float(np.ceil(m.metrics.max_abs)))


def _per_image(convert: Any) -> Any:
    """``convert`` of a measurement's (frozen) image, remembered for the last few images.

    The measurements of one shading share VTK's image (and two of Gouraud's share
    shadekit's), so that each is converted once per report. An image is known by identity
    and kept alive beside its result, so a new image never takes an old one's place.
    """
    known: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    lock = threading.Lock()  # the pictures of a report are drawn in threads (:func:`reports_pngs`)

    def converted(image: np.ndarray) -> np.ndarray:
        with lock:
            hit = known.get(id(image))
        if hit is not None and hit[0] is image and not image.flags.writeable:
            return hit[1]
        out = convert(image)
        if not image.flags.writeable:
            with lock:
                if len(known) >= 4:
                    known.pop(next(iter(known)))
                known[id(image)] = (image, out)
        return out

    return converted


_uint8 = _per_image(image_to_uint8)


def _heat_rgb(m: Measurement) -> np.ndarray:
    """The heat map as a uint8 RGB image (compared pixels coloured, the others slate grey)."""
    rows = np.flatnonzero(m.compared)
    diff = row_max(row_differences(m.vtk_image[:, :, :3], m.shadekit_image[:, :, :3], rows))  # shadekit.difference_map
    out = filled((m.compared.size, 3), _NOT_COMPARED, np.uint8)
    out[rows] = _heat_lut()[np.minimum((diff * (256 / _vmax(m))).astype(np.intp), 255)]  # _heat_index
    return out.reshape(*m.compared.shape, 3)


def _title(m: Measurement) -> str:
    d = m.metrics
    return (
        f"{m.shading} / {m.check}: max_abs {d.max_abs:.2f}, mean_abs {d.mean_abs:.3f} levels; "
        f"{100 * d.within_1:.2f} % of {d.pixels} compared pixels within 1 level"
    )


def _png_of(image: Any) -> bytes:
    """Encode a Pillow RGB image as PNG: every row unfiltered, deflated by zlib-ng at level :data:`_PNG_LEVEL`.

    Pillow's encoder tries every PNG filter on every row, which costs three times
    the compression itself; these pictures (flat backgrounds, frames, text) come out
    about as small without filters. zlib-ng writes the same format as zlib, faster.
    """
    import struct

    from zlib_ng import zlib_ng

    if image.mode != "RGB":
        image = image.convert("RGB")
    w, h = image.size
    rows = np.empty((h, 1 + 3 * w), dtype=np.uint8)
    rows[:, 0] = 0  # filter type None
    rows[:, 1:] = np.asarray(image).reshape(h, 3 * w)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib_ng.crc32(kind + data))

    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
        + chunk(b"IDAT", zlib_ng.compress(rows.data, _PNG_LEVEL))
        + chunk(b"IEND", b"")
    )


@functools.lru_cache(maxsize=4)
def _font(size: int = 11) -> Any:
    from PIL import ImageFont

    return ImageFont.load_default(size=size)


#: Held while a font draws: a FreeType face is not for two threads at once (:func:`reports_pngs` draws in threads).
_FONT_LOCK = threading.RLock()


@functools.lru_cache(maxsize=256)
def _text(text: str) -> Any:
    """``text`` in black on white, drawn once and reused (the same labels and titles recur in every picture)."""
    from PIL import Image, ImageDraw

    with _FONT_LOCK:
        font = _font()
        _, _, right, bottom = font.getbbox(text)
        image = Image.new("RGB", (max(1, right), max(1, bottom)), "white")
        ImageDraw.Draw(image).text((0, 0), text, fill="black", font=font)
    return image


def _label(canvas: Any, xy: tuple[int, int], text: str) -> None:
    """Put ``text`` at ``xy`` (its top left) on a white part of ``canvas``."""
    canvas.paste(_text(text), xy)


def _framed(canvas: Any, image: np.ndarray, xy: tuple[int, int]) -> None:
    """Paste ``image`` at ``xy`` on ``canvas`` inside a one-pixel grey frame (drawn just outside it)."""
    from PIL import Image, ImageDraw

    x, y = xy
    h, w = image.shape[:2]
    ImageDraw.Draw(canvas).rectangle((x - 1, y - 1, x + w, y + h), outline=_FRAME)
    canvas.paste(Image.fromarray(np.ascontiguousarray(image)), (x, y))


@functools.lru_cache(maxsize=32)
def _colour_bar(vmax: float, height: int) -> Any:
    """The heat map's colour bar for the scale ``0 .. vmax`` over ``height`` pixels, drawn once and reused.

    A Pillow image (white background): the colour ramp (``vmax`` at the top) in a grey
    frame, ticks with their values, and the label along the bar.
    """
    with _FONT_LOCK:
        return _draw_colour_bar(vmax, height)


def _draw_colour_bar(vmax: float, height: int) -> Any:
    from matplotlib.ticker import MaxNLocator
    from PIL import Image, ImageDraw

    font = _font()
    ticks = [t for t in MaxNLocator(nbins=5).tick_values(0.0, vmax) if 0.0 <= t <= vmax]
    labels = [f"{t:g}" for t in ticks]
    probe = ImageDraw.Draw(Image.new("RGB", (1, 1)))
    label_w = max(int(probe.textlength(text, font=font)) for text in labels)
    label = next(
        text
        for text in (_BAR_LABEL, "|VTK - shadekit|, levels", "levels")
        if probe.textlength(text, font=font) <= height or text == "levels"
    )
    ramp_w, pad = 14, 6
    bar = Image.new("RGB", (1 + ramp_w + 4 + label_w + 6 + 14, height + 2 * pad), "white")
    column = _heat_lut()[_heat_index(np.linspace(1.0, 0.0, height))]
    _framed(bar, np.repeat(column[:, None, :], ramp_w, axis=1), (1, pad))
    draw = ImageDraw.Draw(bar)
    for tick, text in zip(ticks, labels):
        y = pad + round((1 - tick / vmax) * (height - 1))
        draw.line((ramp_w + 1, y, ramp_w + 4, y), fill="black")
        draw.text((ramp_w + 6, y), text, fill="black", font=font, anchor="lm")
    along = Image.new("RGB", (int(probe.textlength(label, font=font)) + 2, 14), "white")
    ImageDraw.Draw(along).text((1, 7), label, fill="black", font=font, anchor="lm")
    along = along.rotate(90, expand=True)
    bar.paste(along, (bar.width - along.width, pad + (height - along.height) // 2))
    return bar


def _heatmap(m: Measurement, heat: np.ndarray) -> Any:
    from PIL import Image

    h, w = heat.shape[:2]
    bar = _colour_bar(_vmax(m), h)
    title = _text(_title(m))
    top = 28
    width = max(_MARGIN + w + _GAP + bar.width + _MARGIN, 2 * _MARGIN + title.width)
    canvas = Image.new("RGB", (width, top + max(h, bar.height) + _MARGIN), "white")
    _framed(canvas, heat, (_MARGIN, top))
    canvas.paste(bar, (_MARGIN + w + _GAP, top - 6))
    canvas.paste(title, (_MARGIN, 8))
    return canvas


def heatmap_png(measurement: Measurement) -> bytes:
    """Draw the absolute difference of the compared pixels as a heat map with a colour bar (PNG bytes).

    The heat map is pixel for pixel (no resampling); pixels not compared (background,
    coverage or id mismatch) are slate grey; the colour bar is labelled in 8-bit levels.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> cells = np.zeros((20, 30), int)
    >>> m = sk.measure("flat", "gbuffer", "", np.zeros((20, 30, 3), np.uint8), np.zeros((20, 30, 3)), (cells, cells))
    >>> heatmap_png(m)[:4]
    b'\x89PNG'
    """
    return _png_of(_heatmap(measurement, _heat_rgb(measurement)))


def _mask(m: Measurement) -> Any:
    from PIL import Image, ImageDraw

    h, w = m.compared.shape
    counts = m.pixel_counts
    n_of = {
        "background": counts["background"],
        "compared": counts["compared"] - counts["silhouette"],
        "silhouette (compared)": counts["silhouette"],
        "id mismatch": counts["id_mismatch"],
        "coverage mismatch": counts["coverage_mismatch"],
        "discontinuity": counts["discontinuity"],
        "left out": counts["left_out"],
    }
    top = 26
    canvas = Image.new("RGB", (_MARGIN + w + 230, top + max(h, 20 * len(MASK_COLORS)) + _MARGIN), "white")
    _framed(canvas, mask_image(m), (_MARGIN, top))
    draw = ImageDraw.Draw(canvas)
    _label(canvas, (_MARGIN, 7), f"{m.shading} / {m.check}: pixels by category")
    x = _MARGIN + w + _GAP
    for k, (name, colour) in enumerate(MASK_COLORS.items()):
        y = top + 4 + 20 * k
        draw.rectangle((x, y, x + 14, y + 12), fill=colour, outline=(128, 128, 128))
        _label(canvas, (x + 20, y), f"{name}:")
        _label(canvas, (x + 24 + _text(f"{name}:").width, y), str(n_of[name]))
    return canvas


def mask_png(measurement: Measurement) -> bytes:
    """Draw the silhouette mask with every pixel category, and a legend with their counts (PNG bytes).

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> cells = np.zeros((20, 30), int)
    >>> m = sk.measure("flat", "gbuffer", "", np.zeros((20, 30, 3), np.uint8), np.zeros((20, 30, 3)), (cells, cells))
    >>> mask_png(m)[:4]
    b'\x89PNG'
    """
    return _png_of(_mask(measurement))


#: Where the side-by-side view puts its first panel (x, y); the next panels follow every ``width + _GAP``.
SIDE_BY_SIDE_ORIGIN = (_MARGIN, 44)


def _side_by_side(m: Measurement, heat: np.ndarray) -> Any:
    from PIL import Image

    h, w = heat.shape[:2]
    bar = _colour_bar(_vmax(m), h)
    x0, top = SIDE_BY_SIDE_ORIGIN
    canvas = Image.new("RGB", (x0 + 3 * (w + _GAP) + bar.width + _MARGIN, top + max(h, bar.height) + _MARGIN), "white")
    panels = (
        ("the plotter's screenshot" if m.check == "window" else "VTK", _uint8(m.vtk_image)),
        ("shadekit", _uint8(m.shadekit_image)),
        ("|difference| on compared pixels", heat),
    )
    for k, (label, image) in enumerate(panels):
        x = x0 + k * (w + _GAP)
        _framed(canvas, image, (x, top))
        _label(canvas, (x, top - 16), label)
    _label(canvas, (x0, 6), _title(m))
    canvas.paste(bar, (x0 + 3 * (w + _GAP), top - 6))
    return canvas


def side_by_side_png(measurement: Measurement) -> bytes:
    """Draw VTK's image, shadekit's image and their difference (heat map with its colour bar) side by side (PNG bytes).

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> cells = np.zeros((20, 30), int)
    >>> m = sk.measure("flat", "gbuffer", "", np.zeros((20, 30, 3), np.uint8), np.zeros((20, 30, 3)), (cells, cells))
    >>> side_by_side_png(m)[:4]
    b'\x89PNG'
    """
    return _png_of(_side_by_side(measurement, _heat_rgb(measurement)))


#: The pictures of a measurement, in the order :func:`measurement_pngs` gives them.
PICTURES = ("heatmap", "mask", "side-by-side")


def measurement_pngs(measurement: Measurement) -> dict[str, bytes]:
    """Draw the heat map, the mask and the side-by-side view of a measurement, its difference computed once.

    Returns ``{kind: PNG bytes}`` for the kinds of :data:`PICTURES`, the same bytes as
    :func:`heatmap_png`, :func:`mask_png` and :func:`side_by_side_png`.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> cells = np.zeros((20, 30), int)
    >>> m = sk.measure("flat", "gbuffer", "", np.zeros((20, 30, 3), np.uint8), np.zeros((20, 30, 3)), (cells, cells))
    >>> sorted(measurement_pngs(m))
    ['heatmap', 'mask', 'side-by-side']
    """
    heat = _heat_rgb(measurement)
    return {
        "heatmap": _png_of(_heatmap(measurement, heat)),
        "mask": _png_of(_mask(measurement)),
        "side-by-side": _png_of(_side_by_side(measurement, heat)),
    }


def reports_pngs(measurements: Sequence[Measurement]) -> list[dict[str, bytes]]:
    """:func:`measurement_pngs` of each measurement, drawn in a thread per CPU.

    zlib-ng, numpy and Pillow's pasting let go of Python's lock, so that the pictures of a
    report are drawn and compressed side by side; the bytes are those of one thread.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> cells = np.zeros((20, 30), int)
    >>> m = sk.measure("flat", "gbuffer", "", np.zeros((20, 30, 3), np.uint8), np.zeros((20, 30, 3)), (cells, cells))
    >>> [sorted(p) for p in reports_pngs([m, m])] == [sorted(measurement_pngs(m))] * 2
    True
    """
    workers = min(len(measurements), os.cpu_count() or 1)
    if workers <= 1:
        return [measurement_pngs(m) for m in measurements]
    with ThreadPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(measurement_pngs, measurements))
