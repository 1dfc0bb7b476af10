"""The layout engine of the gallery: panels laid out as a labelled grid, drawn with matplotlib, written as PNG.

A figure is a grid of :class:`Panel` objects: RGB images drawn unresampled (one image
pixel per PNG pixel, so a figure shows exactly the pixels a renderer made), maps of
values with a colour bar, images with a colour key, or line plots. Every image has a
1 px grey frame just outside its pixels, so that panels stay apart on any background.
:func:`figure_grid` lays them out, row by row under a title, and returns a
:class:`GalleryFigure` that knows where each panel's image lies in the PNG. Nothing here renders: the figure modules make the panels.

Examples
--------
>>> import numpy as np
>>> from shadekit import gallery
>>> fig = gallery.figure_grid([gallery.Panel("grey", np.full((40, 60, 3), 0.5)),
...                            gallery.Panel("ramp", np.linspace(0, 1, 2400).reshape(40, 60))], "two panels")
>>> fig.size, fig.ncols
((152, 136), 2)
"""

from __future__ import annotations

import io
import sys
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _validate as v
from .._files import png_path, write_atomic
from .._typing import ArrayLike, PathLike, WindowSize
from ..colors import image_to_uint8
from ..errors import ValidationError

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure

# Layout of a figure, in PNG pixels (the figure is drawn at 100 dpi).
_DPI = 100
_PAD = 8  # around each panel
_HEAD = 44  # above each panel: its label and its note
_FOOT = 46  # below each panel of a row with a colour bar or a colour key
_FRAME = "0.6"  # the 1 px line around each image: panels stay apart on any background
_TITLE = 36  # above the grid
_FONT = "DejaVu Sans"


def _colour(what: str, colour: Any) -> tuple[float, float, float]:
    """An RGB colour as floats in [0, 1], from floats in [0, 1] or uint8 levels (integers up to 255)."""
    rgb = np.asarray(colour)
    if rgb.shape != (3,) or not np.issubdtype(rgb.dtype, np.number):
        raise ValidationError(f"{what} must be 3 numbers (R, G, B), got {v.short(colour)}")
    scale = 255.0 if np.issubdtype(rgb.dtype, np.integer) else 1.0
    rgb = rgb / scale
    if not np.all((rgb >= 0) & (rgb <= 1)):
        raise ValidationError(f"{what} must be floats in [0, 1] or levels in 0..255, got {v.short(colour)}")
    return (float(rgb[0]), float(rgb[1]), float(rgb[2]))


@dataclass(frozen=True, eq=False)
class Panel:
    """One cell of a gallery figure: an image, a map of values, or curves.

    Parameters
    ----------
    label : str
        Shown above the panel (one line).
    image : array, optional
        ``(H, W, 3)`` RGB (floats in [0, 1], such as a :class:`~shadekit.RenderedImage`,
        or uint8 levels such as a VTK screenshot), drawn pixel for pixel; or ``(H, W)``
        values (a masked array hides the masked pixels), drawn with ``cmap``.
    note : str
        A second, smaller line under the label: the numbers that matter.
    cmap, vmin, vmax : optional
        Colormap and range of an ``(H, W)`` map.
    colorbar : str, optional
        Label of the colour bar drawn under an ``(H, W)`` map.
    key : sequence of (name, colour)
        The meaning of an image's colours (such as a mask's categories), drawn under it
        as a row of swatches; colours as RGB floats in [0, 1] or uint8 levels.
    curves : sequence of (name, x, y)
        Draw a line plot instead of an image.
    marks : sequence of (text, x, y)
        Points of the line plot marked with a dot and their text (such as a curve's peak).
    xlabel, ylabel : str
        Axis labels of the line plot.
    row : int, optional
        Mark an image row (of a profile plotted elsewhere) with an arrow left of the
        image, outside it, so that the image's pixels stay as rendered.
    """

    label: str
    image: ArrayLike | None = None
    note: str = ""
    cmap: str = "inferno"
    vmin: float | None = None
    vmax: float | None = None
    colorbar: str | None = None
    key: Sequence[tuple[str, Sequence[float]]] = ()
    curves: Sequence[tuple[str, ArrayLike, ArrayLike]] = ()
    marks: Sequence[tuple[str, float, float]] = ()
    xlabel: str = ""
    ylabel: str = ""
    row: int | None = None

    def __post_init__(self) -> None:
        if (self.image is None) == (not self.curves):
            raise ValidationError(f"panel {self.label!r} needs an image or curves (exactly one of them)")
        if self.image is not None:
            shape = np.shape(self.image)
            if not (len(shape) == 2 or (len(shape) == 3 and shape[2] == 3)) or 0 in shape:
                raise ValidationError(f"panel {self.label!r}: the image must be (H, W) or (H, W, 3), got {shape}")
        object.__setattr__(self, "curves", tuple(self.curves))
        object.__setattr__(self, "marks", tuple(self.marks))
        key = tuple(
            (str(name), _colour(f"panel {self.label!r}: the colour of {name!r}", colour)) for name, colour in self.key
        )
        object.__setattr__(self, "key", key)
        if key and self.image is None:
            raise ValidationError(f"panel {self.label!r}: a colour key needs an image")
        if self.marks and not self.curves:
            raise ValidationError(f"panel {self.label!r}: marks need curves to mark")

    @property
    def foot(self) -> bool:
        """Whether the panel draws a colour bar or a colour key under its image."""
        return self.colorbar is not None or bool(self.key)

    @property
    def levels(self) -> np.ndarray | None:
        """The RGB image as the 8-bit levels the PNG holds (``None`` for maps and curves)."""
        if self.image is None or np.ndim(self.image) != 3:
            return None
        return image_to_uint8(self.image)


@dataclass(frozen=True, eq=False)
class GalleryFigure:
    """A drawn gallery figure: its panels (with the renders behind them) and where it was written.

    Attributes
    ----------
    title : str
        The figure's title.
    panels : tuple of Panel
        Row by row, ``ncols`` per row.
    ncols : int
        Panels per row.
    panel_size : (width, height)
        Size of every panel in pixels.
    size : (width, height)
        Size of the PNG in pixels.
    figure : matplotlib.figure.Figure
        The drawn figure.
    path : pathlib.Path or None
        The PNG file written, if any.
    """

    title: str
    panels: tuple[Panel, ...]
    ncols: int
    panel_size: WindowSize
    size: WindowSize
    figure: Figure
    path: Path | None = None
    boxes: tuple[tuple[int, int, int, int], ...] = field(default=(), repr=False)

    def __getitem__(self, label: str) -> Panel:
        for panel in self.panels:
            if panel.label == label:
                return panel
        raise KeyError(f"no panel {label!r}; the panels are {[p.label for p in self.panels]}")

    def box(self, label: str) -> tuple[int, int, int, int]:
        """``(left, top, right, bottom)`` of a panel's image area in the PNG, in pixels.

        ``png[top:bottom, left:right]`` is the panel's image, pixel for pixel.
        """
        return self.boxes[self.panels.index(self[label])]

    def show(self) -> Path | None:
        """Show the figure; run as a script, also write it as a PNG file next to the script.

        The last line of every gallery example: ``python examples/gallery/plot_03_shininess.py``
        writes ``examples/gallery/plot_03_shininess.png`` (atomically) and prints its path,
        so that a headless run leaves the figure, then calls ``matplotlib.pyplot.show()``,
        which opens a window on an interactive backend. Under sphinx-gallery, in a notebook
        or at the prompt there is no script (the ``__main__`` module has no ``.py`` file):
        nothing is written, and sphinx-gallery's scraper captures the figure drawn with
        ``show=True``.

        Returns
        -------
        pathlib.Path or None
            The PNG file written, if any.

        Examples
        --------
        >>> import numpy as np
        >>> from shadekit import gallery
        >>> fig = gallery.figure_grid([gallery.Panel("grey", np.full((8, 8, 3), 0.5))], "t")
        >>> fig.show() is None  # doctests run in no script
        True
        """
        import matplotlib.pyplot as plt

        main = sys.modules.get("__main__")
        script = getattr(main, "__file__", None)
        written = None
        if script is not None and getattr(main, "__spec__", None) is None and Path(script).suffix == ".py":
            written = Path(script).with_suffix(".png")
            write_atomic(written, _png_bytes(self.figure))
            print(f"{self.title}: {written}")
        plt.show()
        return written


def _layout(panels: Sequence[Panel], ncols: int, panel_size: WindowSize) -> tuple[WindowSize, list]:
    """Figure size and the image box of each panel; a row with a colour bar is taller by its foot."""
    pw, ph = panel_size
    rows = [panels[i : i + ncols] for i in range(0, len(panels), ncols)]
    cell_w = pw + 2 * _PAD
    boxes, top = [], _TITLE
    for row in rows:
        for c in range(len(row)):
            left = c * cell_w + _PAD
            boxes.append((left, top + _PAD + _HEAD, left + pw, top + _PAD + _HEAD + ph))
        top += _HEAD + ph + 2 * _PAD + (_FOOT if any(p.foot for p in row) else 0)
    return (ncols * cell_w, top), boxes


def _fit(text: Any, width_px: float, renderer: Any, smallest: float = 6.0, along: str = "width") -> None:
    """Shrink a text until its extent ``along`` ("width" or "height") fits ``width_px``; hide it if it cannot."""
    while getattr(text.get_window_extent(renderer=renderer), along) > width_px:
        if text.get_fontsize() <= smallest:
            text.set_visible(False)
            return
        text.set_fontsize(text.get_fontsize() - 0.5)


def _axes(fig: Any, size: tuple[int, int], box: tuple[float, float, float, float]) -> Any:
    """Axes over ``box`` = (left, top, right, bottom) in figure pixels."""
    w, h = size
    left, top, right, bottom = box
    return fig.add_axes((left / w, 1 - bottom / h, (right - left) / w, (bottom - top) / h))


def _frame(fig: Any, size: tuple[int, int], box: tuple[int, int, int, int]) -> None:
    """A 1 px grey line just outside ``box``: the image's own pixels stay as rendered."""
    import matplotlib

    w, h = size
    left, top, right, bottom = box
    # on column left - 1 and right, row top - 1 and bottom: Agg snaps a 1 px line at x.5 to the pixel after
    fig.patches.append(
        matplotlib.patches.Rectangle(
            ((left - 1.5) / w, 1 - (bottom - 0.5) / h),
            (right - left + 1) / w,
            (bottom - top + 1) / h,
            transform=fig.transFigure,
            fill=False,
            edgecolor=_FRAME,
            linewidth=72 / _DPI,
            antialiased=False,
        )
    )


def _draw_key(fig: Any, size: tuple[int, int], box: tuple[int, int, int, int], panel: Panel, renderer: Any) -> None:
    """The panel's colour key under its image: a swatch and its name per colour, wrapped into lines."""
    import matplotlib

    w, h = size
    left, _, right, bottom = box
    x, y = left + 4, bottom + 8
    for name, colour in panel.key:
        text = fig.text((x + 14) / w, 1 - (y + 5) / h, name, ha="left", va="center", fontsize=8, family=_FONT)
        width = text.get_window_extent(renderer=renderer).width
        if x + 14 + width > right and x > left + 4:  # next line
            x, y = left + 4, y + 14
            text.set_position(((x + 14) / w, 1 - (y + 5) / h))
        fig.patches.append(
            matplotlib.patches.Rectangle(
                (x / w, 1 - (y + 10) / h),
                10 / w,
                10 / h,
                transform=fig.transFigure,
                facecolor=colour,
                edgecolor=_FRAME,
                linewidth=72 / _DPI,
            )
        )
        x += 14 + width + 10


def _draw_panel(fig: Any, size: tuple[int, int], box: tuple[int, int, int, int], panel: Panel, renderer: Any) -> None:
    """Draw one panel's image, map (with its colour bar or key) or curves into its box of the figure."""
    import matplotlib

    left, top, right, bottom = box
    if panel.curves:
        # room for the tick labels and axis labels, less in a small panel
        plot_box = (left + min(44, (right - left) // 3), top + 4, right - 6, bottom - min(34, (bottom - top) // 3))
        ax = _axes(fig, size, plot_box)
        for name, x, y in panel.curves:
            ax.plot(x, y, label=name, linewidth=1.4)
        for text, x, y in panel.marks:
            ax.plot([x], [y], "o", color="crimson", markersize=4)
            ax.annotate(
                text,
                (x, y),
                xytext=(6, -2),
                textcoords="offset points",
                fontsize=7,
                color="crimson",
                ha="left",
                va="top",
            )
        # the axis labels are centred on the plot, which is off the cell's centre: keep them inside the cell
        centre = (plot_box[0] + plot_box[2]) / 2
        _fit(ax.set_xlabel(panel.xlabel, fontsize=8), 2 * min(centre - left, right - centre), renderer)
        _fit(ax.set_ylabel(panel.ylabel, fontsize=8), plot_box[3] - plot_box[1], renderer, along="height")
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
        if any(name for name, _, _ in panel.curves):
            legend = ax.legend(fontsize=7, frameon=False)
            extent = legend.get_window_extent(renderer=renderer)
            if extent.x0 < left - _PAD or extent.x1 > right + _PAD:  # a small panel: no room for it
                legend.set_visible(False)
        return
    ax = _axes(fig, size, box)
    ax.set_axis_off()
    _frame(fig, size, box)
    if panel.row is not None:
        y = 1 - (top + panel.row + 0.5) / size[1]
        fig.lines.append(
            matplotlib.lines.Line2D(
                [(left - 5) / size[0]], [y], marker=">", markersize=5, color="crimson", transform=fig.transFigure
            )
        )
    if panel.key:
        _draw_key(fig, size, box, panel, renderer)
    if panel.image is not None and np.ndim(panel.image) == 3:
        ax.imshow(panel.levels, interpolation="nearest")
        return
    cmap = matplotlib.colormaps[panel.cmap].with_extremes(bad=(0.8, 0.8, 0.8))
    image = ax.imshow(panel.image, cmap=cmap, vmin=panel.vmin, vmax=panel.vmax, interpolation="nearest")
    if panel.colorbar is not None:
        inset = min(10, (right - left) // 4)  # a narrow panel's bar takes its whole width
        cax = _axes(fig, size, (left + inset, bottom + 6, right - inset, bottom + 16))
        bar = fig.colorbar(image, cax=cax, orientation="horizontal")
        bar.ax.tick_params(labelsize=7)
        bar.set_label(panel.colorbar, fontsize=8)


def figure_grid(
    panels: Sequence[Panel],
    title: str,
    ncols: int | None = None,
    out: PathLike | None = None,
    show: bool = False,
) -> GalleryFigure:
    """Lay out panels as a labelled grid and optionally write it as a PNG file.

    Parameters
    ----------
    panels : sequence of Panel
        Row by row, each with its own label. Image panels must all have the same size;
        curve panels take that size.
    title : str
        Shown above the grid.
    ncols : int, optional
        Panels per row (all in one row by default).
    out : path, optional
        A ``.png`` file to write (atomically); its folder must exist.
    show : bool
        Draw on a ``matplotlib.pyplot`` figure (so that ``plt.show()`` and sphinx-gallery
        show it) instead of a figure of its own.

    Returns
    -------
    GalleryFigure

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit import gallery
    >>> fig = gallery.figure_grid([gallery.Panel("grey", np.full((40, 60, 3), 0.5))], "one panel")
    >>> fig.size, fig.box("grey")
    ((76, 136), (8, 88, 68, 128))
    """
    panels = tuple(panels)
    if not panels or not all(isinstance(p, Panel) for p in panels):
        raise ValidationError(f"figure_grid needs one or more Panel objects, got {panels!r}")
    labels = [p.label for p in panels]
    if len(set(labels)) != len(labels):
        raise ValidationError(f"the panels of a figure need different labels, got {labels}")
    shapes = {np.shape(p.image)[:2] for p in panels if p.image is not None}
    if len(shapes) != 1:
        raise ValidationError(f"the image panels of a figure must all have one size (H, W), got {sorted(shapes)}")
    ((ph, pw),) = shapes
    ncols = len(panels) if ncols is None else ncols
    ncols = min(v.integer("ncols", ncols, 1), len(panels))
    target = None if out is None else png_path(out, "a gallery figure")
    size, boxes = _layout(panels, ncols, (pw, ph))

    from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg

    figsize = (size[0] / _DPI, size[1] / _DPI)
    if show:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=figsize, dpi=_DPI)
    else:
        from matplotlib.figure import Figure

        fig = Figure(figsize=figsize, dpi=_DPI)
        FigureCanvasAgg(fig)
    fig.set_facecolor("white")
    measure_with = RendererAgg(size[0], size[1], _DPI)
    heading = fig.text(0.5, 1 - 8 / size[1], title, ha="center", va="top", fontsize=13, family=_FONT)
    _fit(heading, size[0] - 2 * _PAD, measure_with)
    for panel, box in zip(panels, boxes):
        left, top, right, _ = box
        centre = (left + right) / 2 / size[0]
        label = fig.text(
            centre,
            1 - (top - _HEAD + 2) / size[1],
            panel.label,
            ha="center",
            va="top",
            fontsize=11,
            fontweight="bold",
            family=_FONT,
        )
        _fit(label, pw, measure_with)
        if panel.note:
            note = fig.text(
                centre,
                1 - (top - _HEAD + 22) / size[1],
                panel.note,
                ha="center",
                va="top",
                fontsize=9,
                family=_FONT,
                color="0.25",
            )
            _fit(note, pw, measure_with)
        _draw_panel(fig, size, box, panel, measure_with)
    result = GalleryFigure(title, panels, ncols, (pw, ph), size, fig, None, tuple(boxes))
    if target is not None:
        write_atomic(target, _png_bytes(fig))
        result = replace(result, path=target)
    return result


def _png_bytes(fig: Any) -> bytes:
    """The drawn figure as the bytes of a PNG file, one figure pixel per PNG pixel."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=_DPI, facecolor="white")
    return buffer.getvalue()


def compose(
    panels: Sequence[Panel],
    title: str,
    ncols: int | None = None,
    out: PathLike | None = None,
    show: bool = False,
) -> GalleryFigure:
    """Lay out panels as a labelled grid: the deprecated name of :func:`figure_grid`.

    .. deprecated:: 0.1
        ``compose`` also names the rasterizer's framebuffer step; use :func:`figure_grid`.
        This alias goes in the next release.

    Examples
    --------
    >>> import warnings
    >>> import numpy as np
    >>> from shadekit import gallery
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     fig = gallery.compose([gallery.Panel("grey", np.zeros((4, 4, 3)))], "t")
    >>> caught[0].category.__name__, fig.size
    ('DeprecationWarning', (20, 100))
    """
    warnings.warn(
        "shadekit.gallery.compose is deprecated and will be removed; use shadekit.gallery.figure_grid",
        DeprecationWarning,
        stacklevel=2,
    )
    return figure_grid(panels, title, ncols, out, show)
