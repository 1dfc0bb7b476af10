"""The pictures of a cross-check report: difference heat maps, pixel masks, side-by-side views.

Every function takes a :class:`~shadekit.Measurement` and returns PNG bytes (or an
image array). The heat maps are drawn pixel for pixel, with matplotlib's colour bar
(Agg backend, no display); text and layout are done with Pillow. Float colours (the
colour map's, shadekit's images) become 8-bit colours as VTK rounds them
(:func:`shadekit.rgb_to_uint8`), as :func:`shadekit.save_image` writes them.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from ._arrays import frozen
from .colors import image_to_uint8, rgb_to_uint8
from .measurement import Measurement
from .metrics import difference_map

#: Colours of the pixel categories in the mask image.
MASK_COLORS = {
    "background": (0, 0, 0),
    "compared": (90, 90, 90),
    "silhouette (compared)": (255, 255, 255),
    "id mismatch": (255, 170, 0),
    "coverage mismatch": (230, 30, 30),
    "discontinuity": (40, 150, 255),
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
    out = np.zeros(m.compared.shape + (3,), dtype=np.uint8)
    for name, where in (
        ("compared", m.compared),
        ("silhouette (compared)", m.compared & m.silhouette_mask),
        ("id mismatch", m.id_mismatch),
        ("coverage mismatch", m.coverage_mismatch),
        ("discontinuity", m.discontinuity_mask),
    ):
        out[where] = MASK_COLORS[name]
    return out


def _difference(m: Measurement) -> tuple[np.ndarray, float]:
    """Per pixel max-channel difference in levels, and the top of the colour scale (at least 2 levels)."""
    return difference_map(m.vtk_image, m.shadekit_image), max(2.0, float(np.ceil(m.metrics.max_abs)))


#: Colour of pixels left out of the heat map (not compared).
_NOT_COMPARED = (89, 115, 140)


def _heat_rgb(m: Measurement) -> np.ndarray:
    """The heat map as a uint8 RGB image (compared pixels coloured, the others slate grey)."""
    import matplotlib

    diff, vmax = _difference(m)
    rgb = matplotlib.colormaps[_HEAT_CMAP](np.clip(diff / vmax, 0.0, 1.0))[..., :3]
    out = rgb_to_uint8(rgb.reshape(-1, 3)).reshape(rgb.shape)
    out[~m.compared] = _NOT_COMPARED
    return out


def _title(m: Measurement) -> str:
    d = m.metrics
    return (f"{m.shading} / {m.check}: max_abs {d.max_abs:.2f}, mean_abs {d.mean_abs:.3f} levels; "
            f"{100 * d.within_1:.2f} % of {d.pixels} compared pixels within 1 level")


def _png_of(image: Any) -> bytes:
    import io

    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    return buffer.getvalue()


@functools.lru_cache(maxsize=32)
def _colour_bar(vmax: float, height: int) -> np.ndarray:
    """The heat map's colour bar, drawn by matplotlib (Agg), as a read-only uint8 RGB image.

    The bar itself spans rows 10 to ``10 + height``; one drawing serves every heat map
    with the same scale.
    """
    import matplotlib
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

    W, H = 130, height + 20
    fig = Figure(figsize=(W / 100, H / 100), dpi=100)
    canvas = FigureCanvasAgg(fig)
    cax = fig.add_axes((4 / W, 10 / H, 12 / W, height / H))
    bar = fig.colorbar(ScalarMappable(Normalize(0.0, vmax), matplotlib.colormaps[_HEAT_CMAP]), cax=cax)
    bar.set_label("|VTK - shadekit| (8-bit levels,\nmax of R, G, B)", fontsize=7)
    bar.ax.tick_params(labelsize=7)
    canvas.draw()
    return frozen(np.asarray(canvas.buffer_rgba())[..., :3])


def heatmap_png(measurement: Measurement) -> bytes:
    """Draw the absolute difference of the compared pixels as a heat map with a colour bar (PNG bytes).

    The heat map is pixel for pixel (no resampling); pixels not compared (background,
    coverage or id mismatch) are slate grey; the colour bar is matplotlib's.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> cells = np.zeros((20, 30), int)
    >>> m = sk.measure("flat", "gbuffer", "", np.zeros((20, 30, 3), np.uint8), np.zeros((20, 30, 3)), (cells, cells))
    >>> heatmap_png(m)[:4]
    b'\x89PNG'
    """
    from PIL import Image, ImageDraw

    m = measurement
    h, w = m.compared.shape
    _, vmax = _difference(m)
    bar = _colour_bar(vmax, h)
    canvas = Image.new("RGB", (w + 20 + bar.shape[1], h + 40), "white")
    canvas.paste(Image.fromarray(_heat_rgb(m)), (10, 30))
    canvas.paste(Image.fromarray(np.ascontiguousarray(bar)), (w + 15, 20))
    ImageDraw.Draw(canvas).text((10, 8), _title(m), fill="black", font=_font())
    return _png_of(canvas)


def _font(size: int = 11) -> Any:
    from PIL import ImageFont

    return ImageFont.load_default(size=size)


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
    from PIL import Image, ImageDraw

    m = measurement
    h, w = m.compared.shape
    counts = m.pixel_counts
    n_of = {"background": counts["background"], "compared": counts["compared"] - counts["silhouette"],
            "silhouette (compared)": counts["silhouette"], "id mismatch": counts["id_mismatch"],
            "coverage mismatch": counts["coverage_mismatch"], "discontinuity": counts["discontinuity"]}
    canvas = Image.new("RGB", (w + 230, max(h, 20 * len(MASK_COLORS) + 20) + 24), "white")
    canvas.paste(Image.fromarray(mask_image(m)), (0, 24))
    draw = ImageDraw.Draw(canvas)
    font = _font()
    draw.text((4, 5), f"{m.shading} / {m.check}: pixels by category", fill="black", font=font)
    for k, (name, colour) in enumerate(MASK_COLORS.items()):
        y = 34 + 20 * k
        draw.rectangle((w + 10, y, w + 24, y + 12), fill=colour, outline=(128, 128, 128))
        draw.text((w + 30, y - 1), f"{name}: {n_of[name]}", fill="black", font=font)
    return _png_of(canvas)


def side_by_side_png(measurement: Measurement) -> bytes:
    """Draw VTK's image, shadekit's image and their difference (heat map with its scale) side by side (PNG bytes).

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> cells = np.zeros((20, 30), int)
    >>> m = sk.measure("flat", "gbuffer", "", np.zeros((20, 30, 3), np.uint8), np.zeros((20, 30, 3)), (cells, cells))
    >>> side_by_side_png(m)[:4]
    b'\x89PNG'
    """
    from PIL import Image, ImageDraw

    m = measurement
    h, w = m.compared.shape
    _, vmax = _difference(m)
    gap, top, bar_w = 6, 40, 60
    canvas = Image.new("RGB", (3 * w + 2 * gap + bar_w, h + top), "white")
    draw = ImageDraw.Draw(canvas)
    font = _font()
    panels = (("VTK", image_to_uint8(m.vtk_image)), ("shadekit", image_to_uint8(m.shadekit_image)),
              ("|difference| on compared pixels", _heat_rgb(m)))
    for k, (label, image) in enumerate(panels):
        x = k * (w + gap)
        canvas.paste(Image.fromarray(image), (x, top))
        draw.text((x + 2, top - 14), label, fill="black", font=font)
    draw.text((2, 2), _title(m), fill="black", font=font)
    # the heat map's colour scale
    import matplotlib

    x0 = 3 * w + 2 * gap + 6
    ramp = matplotlib.colormaps[_HEAT_CMAP](np.linspace(1, 0, h))[:, :3]
    column = np.repeat(rgb_to_uint8(ramp)[:, None, :], 10, axis=1)
    canvas.paste(Image.fromarray(column), (x0, top))
    draw.text((x0 + 13, top - 2), f"{vmax:g}", fill="black", font=font)
    draw.text((x0 + 13, top + h - 12), "0", fill="black", font=font)
    draw.text((x0 + 13, top + h // 2 - 6), "levels", fill="black", font=font)
    return _png_of(canvas)
