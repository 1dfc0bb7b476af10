"""The comparison gallery: one figure per concept of the lecture, made from real renders.

Every figure is a labelled grid of *panels*: images rendered by shadekit's rasterizer
(:func:`shadekit.render`), by VTK (:func:`shadekit.render_vtk`), maps of numbers
(differences, overflow) and intensity curves. Images are laid out unresampled, one
image pixel per PNG pixel, so a figure shows exactly the pixels the renderer made.

Each figure function renders a default scene (or the one given), returns a
:class:`GalleryFigure` that keeps the panels and their renders (for numbers and tests),
and, given ``out``, writes the figure as a PNG file atomically (never a half-written
file). :func:`build_all` writes them all::

    import shadekit.gallery
    shadekit.gallery.build_all("gallery-out")   # 11 PNG files

The figures, in the order of the lecture:

=============================  ===========================================================
:func:`light_types`            point, directional, area and ambient light on a plane
:func:`reflection_terms`       ambient + diffuse + specular = Phong reflection
:func:`specular_power_sweep`   the shininess alpha controls the decay of the highlight
:func:`overflow`               the total can exceed 1: clamped, raw sum, overflow mask
:func:`rgb_coefficients`       different coefficients per RGB component
:func:`shading_comparison`     flat, Gouraud and Phong shading of one scene
:func:`normals_comparison`     flat vs vertex normals, exact vs estimated, by weighting
:func:`mach_bands`             flat shading's intensity steps (Mach bands)
:func:`gouraud_highlight`      Gouraud loses a highlight inside a large triangle
:func:`vtk_vs_textbook`        the lecture's model, shadekit's model of VTK, and VTK
:func:`vtk_gouraud`            the lecture's Gouraud vs VTK's per-fragment "Gouraud"
=============================  ===========================================================

Examples
--------
>>> import tempfile, pathlib
>>> from shadekit import gallery
>>> out = pathlib.Path(tempfile.mkdtemp()) / "terms.png"
>>> fig = gallery.reflection_terms(out=out, window_size=(96, 96))
>>> [p.label for p in fig.panels]
['ambient', 'diffuse', 'specular', 'total']
>>> fig.path.name
'terms.png'
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import pyvista as pv

from . import _validate as v
from .camera import Camera
from ._files import png_path, write_atomic
from .colors import image_to_uint8, rgb_to_uint8
from .measurement import measure
from .metrics import difference_map
from .errors import ValidationError
from .io import DATA_DIR, read_mesh
from .lights import AmbientLight, AreaLight, DirectionalLight, Headlight, Light, PointLight
from .material import Material
from .raster import RenderedImage, render, shade
from .report_images import mask_image
from .scene import MeshActor, Scene
from .shading import point_illumination
from .vtk_bridge import VTKPipeline

#: Default panel size (width, height) in pixels: every render of the gallery has this window size.
PANEL_SIZE = (260, 260)
#: Background of the renders: dark blue-grey, so that unlit surface (black) stands out from it.
BACKGROUND = (0.12, 0.13, 0.16)

# Layout of a figure, in PNG pixels (the figure is drawn at 100 dpi).
_DPI = 100
_PAD = 8  # around each panel
_HEAD = 44  # above each panel: its label and its note
_FOOT = 46  # below each panel of a row with a colour bar
_TITLE = 36  # above the grid
_FONT = "DejaVu Sans"


# -- figures: panels, layout and PNG files ---------------------------------------------------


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
    curves : sequence of (name, x, y)
        Draw a line plot instead of an image.
    xlabel, ylabel : str
        Axis labels of the line plot.
    row : int, optional
        Mark an image row (of a profile plotted elsewhere) with an arrow left of the
        image, outside it, so that the image's pixels stay as rendered.
    """

    label: str
    image: Any = None
    note: str = ""
    cmap: str = "inferno"
    vmin: float | None = None
    vmax: float | None = None
    colorbar: str | None = None
    curves: tuple = ()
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
    panel_size: tuple[int, int]
    size: tuple[int, int]
    figure: Any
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


def _layout(panels: Sequence[Panel], ncols: int, panel_size: tuple[int, int]) -> tuple[tuple[int, int], list]:
    """Figure size and the image box of each panel; a row with a colour bar is taller by its foot."""
    pw, ph = panel_size
    rows = [panels[i : i + ncols] for i in range(0, len(panels), ncols)]
    cell_w = pw + 2 * _PAD
    boxes, top = [], _TITLE
    for row in rows:
        for c in range(len(row)):
            left = c * cell_w + _PAD
            boxes.append((left, top + _PAD + _HEAD, left + pw, top + _PAD + _HEAD + ph))
        top += _HEAD + ph + 2 * _PAD + (_FOOT if any(p.colorbar is not None for p in row) else 0)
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


def _draw_panel(fig: Any, size: tuple[int, int], box: tuple[int, int, int, int], panel: Panel,
                renderer: Any) -> None:
    import matplotlib

    left, top, right, bottom = box
    if panel.curves:
        plot_box = (left + 44, top + 4, right - 6, bottom - 34)
        ax = _axes(fig, size, plot_box)
        for name, x, y in panel.curves:
            ax.plot(x, y, label=name, linewidth=1.4)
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
    if panel.row is not None:
        y = 1 - (top + panel.row + 0.5) / size[1]
        fig.lines.append(matplotlib.lines.Line2D([(left - 5) / size[0]], [y], marker=">", markersize=5,
                                                 color="crimson", transform=fig.transFigure))
    if np.ndim(panel.image) == 3:
        ax.imshow(panel.levels, interpolation="nearest")
        return
    cmap = matplotlib.colormaps[panel.cmap].with_extremes(bad=(0.8, 0.8, 0.8))
    image = ax.imshow(panel.image, cmap=cmap, vmin=panel.vmin, vmax=panel.vmax, interpolation="nearest")
    if panel.colorbar is not None:
        cax = _axes(fig, size, (left + 10, bottom + 6, right - 10, bottom + 16))
        bar = fig.colorbar(image, cax=cax, orientation="horizontal")
        bar.ax.tick_params(labelsize=7)
        bar.set_label(panel.colorbar, fontsize=8)


def compose(
    panels: Sequence[Panel],
    title: str,
    ncols: int | None = None,
    out: str | os.PathLike | None = None,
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
    >>> fig = gallery.compose([gallery.Panel("grey", np.full((40, 60, 3), 0.5))], "one panel")
    >>> fig.size, fig.box("grey")
    ((76, 136), (8, 88, 68, 128))
    """
    panels = tuple(panels)
    if not panels or not all(isinstance(p, Panel) for p in panels):
        raise ValidationError(f"compose needs one or more Panel objects, got {panels!r}")
    labels = [p.label for p in panels]
    if len(set(labels)) != len(labels):
        raise ValidationError(f"the panels of a figure need different labels, got {labels}")
    shapes = {np.shape(p.image)[:2] for p in panels if p.image is not None}
    if len(shapes) != 1:
        raise ValidationError(f"the image panels of a figure must all have one size (H, W), got {sorted(shapes)}")
    (ph, pw), = shapes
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
        label = fig.text(centre, 1 - (top - _HEAD + 2) / size[1], panel.label, ha="center", va="top",
                         fontsize=11, fontweight="bold", family=_FONT)
        _fit(label, pw, measure_with)
        if panel.note:
            note = fig.text(centre, 1 - (top - _HEAD + 22) / size[1], panel.note, ha="center", va="top",
                            fontsize=9, family=_FONT, color="0.25")
            _fit(note, pw, measure_with)
        _draw_panel(fig, size, box, panel, measure_with)
    result = GalleryFigure(title, panels, ncols, (pw, ph), size, fig, None, tuple(boxes))
    if target is not None:
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=_DPI, facecolor="white")
        write_atomic(target, buffer.getvalue())
        result = replace(result, path=target)
    return result


# -- renders ------------------------------------------------------------------------------------


def _render(scene: Scene, shading: str = "phong", model: str = "phong") -> RenderedImage:
    return render(scene, shading=shading, model=model)


def _unclamped(image: RenderedImage, scene: Scene) -> np.ndarray:
    """The ``(H, W, 3)`` sum ``I_a + I_d + I_s`` behind a render, before the framebuffer clamps it."""
    gb = image.gbuffer
    rgb, _ = shade(gb, scene, image.shading, image.model)
    w, h = gb.window_size
    raw = np.empty((h * w, 3))
    raw[:] = scene.background
    raw[gb.fragments.index] = rgb
    return raw.reshape(h, w, 3)


def _with_materials(scene: Scene, change: Callable[[Material], Material]) -> Scene:
    """The scene with every mesh's material replaced by ``change(material)``."""
    return scene.replace(mesh=[replace(a, material=change(a.material)) for a in scene.actors])


def _pixels(image: RenderedImage, actor: int | None = None) -> np.ndarray:
    """``(H, W)`` bool: pixels a mesh (any mesh when ``actor`` is None) covers."""
    return image.gbuffer.mask if actor is None else image.gbuffer.actor == actor


def _n_colors(image: np.ndarray, where: np.ndarray) -> int:
    """How many different 8-bit colours ``image`` shows over ``where``."""
    return int(np.unique(image_to_uint8(image)[where], axis=0).shape[0])


def _difference(a: Any, b: Any, where: np.ndarray) -> np.ma.MaskedArray:
    """Largest channel difference in 8-bit levels, shown only ``where``."""
    return np.ma.masked_array(difference_map(a, b), mask=~where)


# -- scenes ----------------------------------------------------------------------------------------


def bunny(faces: int | None = None) -> pv.PolyData:
    """shadekit's shipped scan of the Stanford bunny (10,000 triangles), optionally coarser.

    Parameters
    ----------
    faces : int, optional
        Decimate to about this many triangles with pymeshlab's quadric edge collapse
        (deterministic), for figures where the polygons must be visible.

    Examples
    --------
    >>> from shadekit import gallery
    >>> gallery.bunny().n_cells, gallery.bunny(faces=1000).n_cells
    (10000, 1000)
    """
    mesh = read_mesh(DATA_DIR / "bunny.ply")
    if faces is None:
        return mesh
    import pymeshlab

    v.integer("faces", faces, 4, mesh.n_cells)
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(np.asarray(mesh.points, dtype=np.float64),
                               np.asarray(mesh.regular_faces, dtype=np.int32)))
    ms.meshing_decimation_quadric_edge_collapse(targetfacenum=int(faces), qualitythr=0.3, preservenormal=True,
                                                preservetopology=True)
    m = ms.current_mesh()
    return pv.PolyData.from_regular_faces(m.vertex_matrix(), m.face_matrix())


#: The bunny's material in the gallery: tan, with a white highlight.
BUNNY_MATERIAL = Material(color=(0.85, 0.7, 0.5), ambient=0.35, diffuse=0.65, specular=0.5, specular_power=30)
#: The bunny's lights in the gallery: ambient, and a white key light from the upper left, in front.
BUNNY_LIGHTS = (AmbientLight(intensity=0.8), DirectionalLight(direction=(0.7, -0.6, -0.8)))


def bunny_scene(
    material: Material = BUNNY_MATERIAL,
    lights: Sequence[Light] | Light = BUNNY_LIGHTS,
    window_size: tuple[int, int] = PANEL_SIZE,
    faces: int | None = None,
) -> Scene:
    """The bunny seen from the front, a little from above, framed as ``Plotter.reset_camera`` frames it.

    Examples
    --------
    >>> from shadekit import gallery
    >>> gallery.bunny_scene(window_size=(64, 64)).window_size
    (64, 64)
    """
    mesh = bunny(faces)
    camera = Camera.framing(mesh.bounds, window_size, direction=(0.3, -0.35, -1.0), view_up=(0.0, 1.0, 0.0))
    return Scene(mesh, material, lights, camera, window_size, BACKGROUND)


def sphere_scene(
    material: Material,
    lights: Sequence[Light] | Light,
    window_size: tuple[int, int] = PANEL_SIZE,
    resolution: tuple[int, int] = (80, 80),
    parallel_projection: bool = False,
    normals: str = "pymeshlab",
) -> Scene:
    """A unit sphere at the origin seen along -z from (0, 0, 4.2) (a camera light's frame is that view).

    Parameters
    ----------
    material, lights
        The sphere's material and the lights.
    window_size : (width, height)
        Pixels.
    resolution : (theta, phi)
        ``pyvista.Sphere``'s resolutions: low values give large triangles.
    parallel_projection : bool
        Project in parallel (the sphere then fills a disc of radius 1 / 1.1 of the half-height).
    normals : {"pymeshlab", "mesh"}
        Estimated point normals, or the sphere's exact ones (``pyvista.Sphere``'s ``Normals``).

    Examples
    --------
    >>> import shadekit as sk
    >>> from shadekit import gallery
    >>> scene = gallery.sphere_scene(sk.Material(), sk.Headlight(), (64, 64), resolution=(12, 8))
    >>> scene.actors[0].mesh.n_cells
    144
    """
    mesh = pv.Sphere(radius=1.0, theta_resolution=resolution[0], phi_resolution=resolution[1])
    camera = Camera(position=(0.0, 0.0, 4.2), focal_point=(0.0, 0.0, 0.0), view_up=(0.0, 1.0, 0.0),
                    view_angle=36.0, parallel_projection=parallel_projection, parallel_scale=1.1)
    return Scene(MeshActor(mesh, material, normals=normals), None, lights, camera, window_size, BACKGROUND)


#: Materials of :func:`ground_scene`: a matte grey floor and the tan bunny.
FLOOR_MATERIAL = Material(color=(0.85, 0.85, 0.85), ambient=0.45, diffuse=0.9)
GROUND_BUNNY_MATERIAL = Material(color=(0.85, 0.7, 0.5), ambient=0.7, diffuse=0.8, specular=0.3, specular_power=20)


def ground_scene(lights: Sequence[Light] | Light, window_size: tuple[int, int] = PANEL_SIZE) -> Scene:
    """The bunny on a square floor (mesh 0), seen from the front and above.

    Examples
    --------
    >>> import shadekit as sk
    >>> from shadekit import gallery
    >>> [a.mesh.n_cells for a in gallery.ground_scene(sk.Headlight(), (64, 64)).actors]
    [400, 10000]
    """
    rabbit = bunny()
    x0, x1, y0, _, z0, z1 = rabbit.bounds
    floor = pv.Plane(center=((x0 + x1) / 2, y0, (z0 + z1) / 2), direction=(0.0, 1.0, 0.0), i_size=1.4,
                     j_size=1.4, i_resolution=20, j_resolution=20)
    actors = [MeshActor(floor, FLOOR_MATERIAL), MeshActor(rabbit, GROUND_BUNNY_MATERIAL)]
    # frame the middle of the floor (its corners may leave the picture): the bunny fills more of it
    c, half = np.array(floor.center), 0.42
    bounds = (c[0] - half, c[0] + half, c[1], c[1] + 0.5, c[2] - half, c[2] + half)
    camera = Camera.framing(bounds, window_size, direction=(0.25, -0.75, -1.0), view_up=(0.0, 1.0, 0.0))
    return Scene(actors, None, lights, camera, window_size, BACKGROUND)


# -- the figures -----------------------------------------------------------------------------------


def light_types(
    lights: Mapping[str, Sequence[Light]] | None = None,
    *,
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
) -> GalleryFigure:
    """The lecture's four light sources, each alone, on the bunny standing on a floor.

    A point light's rays meet the floor at angles that vary from place to place; a
    directional light's all meet it at the same angle, so the floor is one colour; an
    area light, in between, spreads the point light's peak into a soft fall-off; ambient
    light alone makes every mesh one flat colour: a silhouette. shadekit's model is
    local: no light casts a shadow.

    Parameters
    ----------
    lights : mapping of label -> lights, optional
        The panels; by default a point light and an area light of the same total
        intensity centred at the same place, a directional light and an ambient light.
    out, show
        As :func:`compose`.
    window_size : (width, height)
        Size of each panel.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.light_types(window_size=(96, 96))
    >>> [p.label for p in fig.panels]
    ['point', 'directional', 'area', 'ambient']
    """
    scene = ground_scene((), window_size)
    if lights is None:
        x0, _, y0, _, z0, z1 = scene.actors[1].mesh.bounds
        above = (x0 + 0.05, y0 + 0.45, (z0 + z1) / 2 + 0.3)  # in front of the bunny, to its left
        lights = {
            "point": [PointLight(position=above)],
            "directional": [DirectionalLight(direction=(0.35, -1.0, -0.45))],
            "area": [AreaLight(center=above, edge1=(0.7, 0.0, 0.0), edge2=(0.0, 0.0, 0.7), samples=(6, 6))],
            "ambient": [AmbientLight(intensity=1.0)],
        }
    panels = []
    for label, chosen in lights.items():
        image = _render(scene.replace(lights=chosen))
        floor = _pixels(image, 0)
        if any(isinstance(lt, AmbientLight) for lt in chosen) and len(chosen) == 1:
            note = f"{_n_colors(image, floor)} colour on the floor, {_n_colors(image, _pixels(image, 1))} on the bunny"
        else:
            values = np.asarray(image)[floor].max(axis=1)
            note = f"floor: I from {values.min():.2f} to {values.max():.2f}"
        panels.append(Panel(label, image, note))
    return compose(panels, "Light sources: point, directional, area, ambient (each alone)", out=out, show=show)


#: The lecture's three terms, each alone: a material keeps one coefficient and zeroes the others.
_TERMS = {
    "ambient": (dict(diffuse=0.0, specular=0.0), r"$I_a = k_a L_a$"),
    "diffuse": (dict(ambient=0.0, specular=0.0), r"$I_d = k_d\,(\mathbf{l}\cdot\mathbf{n})\,L_d$"),
    "specular": (dict(ambient=0.0, diffuse=0.0), r"$I_s = k_s\,(\mathbf{r}\cdot\mathbf{v})^\alpha L_s$"),
}


def reflection_terms(
    scene: Scene | None = None,
    *,
    shading: str = "phong",
    model: str = "phong",
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
) -> GalleryFigure:
    """Ambient + diffuse + specular = Phong reflection: each term alone, and their sum.

    Each term is a render of the scene with the other two coefficients set to zero, so
    every panel is a real render; the total is the render of the full material. Ambient
    light alone gives one flat colour (a silhouette).

    Parameters
    ----------
    scene : Scene, optional
        By default :func:`bunny_scene` (an ambient and a directional light).
    shading, model : str
        As :func:`shadekit.render`.
    out, show
        As :func:`compose`.
    window_size : (width, height)
        Panel size of the default scene.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.reflection_terms(window_size=(96, 96))
    >>> fig["ambient"].note
    '$I_a = k_a L_a$'
    """
    scene = bunny_scene(window_size=window_size) if scene is None else scene
    panels = []
    for label, (zeroed, formula) in _TERMS.items():
        term = _with_materials(scene, lambda m, z=zeroed: replace(m, **z))
        panels.append(Panel(label, _render(term, shading, model), formula))
    total = _render(scene, shading, model)
    panels.append(Panel("total", total, f"$I = I_a + I_d + I_s$ ({total.overflow} values > 1 clamped)"))
    return compose(panels, f"Ambient + diffuse + specular = Phong reflection ({shading} shading, model={model!r})",
                   out=out, show=show)


#: Material of the shininess sweep: a blue diffuse sphere with a white highlight.
SWEEP_MATERIAL = Material(color=(0.2, 0.35, 0.8), ambient=0.2, diffuse=0.6, specular=0.8)
#: Lights of the sphere figures: ambient and a key light from the upper left, in front.
SPHERE_LIGHTS = (AmbientLight(intensity=0.3), DirectionalLight(direction=(0.45, -0.45, -1.0)))


def _bright(image: Any, level: float = 0.5) -> int:
    """Pixels brighter than ``level`` in all three channels: a white highlight on a coloured surface."""
    return int(np.count_nonzero(np.asarray(image).min(axis=2) > level))


def specular_power_sweep(
    powers: Sequence[float] = (4, 16, 64, 256),
    scene: Scene | None = None,
    *,
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
) -> GalleryFigure:
    """The shininess alpha controls the decay of the highlight: the same sphere at several ``specular_power``.

    The last panel plots the lecture's decay factor ``cos^alpha(phi)`` for each alpha;
    each image's note counts its highlight: pixels brighter than 0.5 in R, G and B.

    Parameters
    ----------
    powers : sequence of float
        The ``specular_power`` (alpha) of each panel.
    scene : Scene, optional
        By default a blue sphere (:data:`SWEEP_MATERIAL`) under :data:`SPHERE_LIGHTS`;
        every mesh's ``specular_power`` is replaced.
    out, show, window_size
        As :func:`reflection_terms`.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.specular_power_sweep((5, 50), window_size=(96, 96))
    >>> [p.label for p in fig.panels]
    ['alpha = 5', 'alpha = 50', 'decay factor']
    """
    powers = [v.positive("specular power", p) for p in powers]
    if not powers:
        raise ValidationError("specular_power_sweep needs at least one power")
    scene = sphere_scene(SWEEP_MATERIAL, SPHERE_LIGHTS, window_size) if scene is None else scene
    panels, curves = [], []
    phi = np.linspace(0.0, 90.0, 361)
    for alpha in powers:
        image = _render(_with_materials(scene, lambda m, a=alpha: replace(m, specular_power=a)))
        panels.append(Panel(f"alpha = {alpha:g}", image, f"highlight: {_bright(image)} px"))
        curves.append((f"alpha = {alpha:g}", phi, np.cos(np.radians(phi)) ** alpha))
    decay = r"$(\mathbf{r}\cdot\mathbf{v})^\alpha = \cos^\alpha\varphi$"
    panels.append(Panel("decay factor", curves=curves, note=decay, xlabel=r"$\varphi$, the angle of r to v (degrees)",
                        ylabel=r"$\cos^\alpha\varphi$"))
    return compose(panels, "Specular reflection: the exponent alpha controls the decay of the highlight",
                   out=out, show=show)


#: Material and lights of :func:`overflow`: an orange sphere lit head-on by a light of intensity 1.6.
OVERFLOW_MATERIAL = Material(color=(1.0, 0.75, 0.3), ambient=0.1, diffuse=0.9)
OVERFLOW_LIGHTS = (AmbientLight(intensity=0.5), Headlight(intensity=1.6))


def overflow(
    scene: Scene | None = None,
    *,
    shading: str = "phong",
    model: str = "phong",
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
) -> GalleryFigure:
    """"Beware of overflows": the sum of the terms can exceed 1, and the framebuffer clamps it.

    Panels: the clamped image (what the screen shows: the hue shifts where a channel
    saturates), the raw sum (its largest channel, as a map with a colour bar) and, per
    channel, where it exceeds 1 (red, green and blue masks added: yellow = R and G).

    With the default scene (parallel projection, a headlight, diffuse only) the red
    channel is ``0.05 + 1.44 cos(theta)``: it overflows where ``cos(theta) > 0.66``,
    on 56 % of the disc; green ``0.0375 + 1.08 cos(theta)`` on 21 %; blue never.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.overflow(window_size=(96, 96))
    >>> [p.label for p in fig.panels]
    ['clamped to [0, 1]', 'raw sum', 'channels above 1']
    """
    if scene is None:
        scene = sphere_scene(OVERFLOW_MATERIAL, OVERFLOW_LIGHTS, window_size, parallel_projection=True)
    image = _render(scene, shading, model)
    raw = _unclamped(image, scene)
    covered = image.gbuffer.mask
    above = (raw > 1.0) & covered[..., None]
    counts = above.sum(axis=(0, 1))
    panels = [
        Panel("clamped to [0, 1]", image, f"as shown: {image.overflow} values clamped"),
        Panel("raw sum", np.ma.masked_array(raw.max(axis=2), mask=~covered), f"max(R, G, B) up to {raw.max():.2f}",
              cmap="magma", vmin=0.0, vmax=max(1.0, float(raw.max())), colorbar=r"$I = I_a + I_d + I_s$, unclamped"),
        Panel("channels above 1", above.astype(np.float64),
              f"R {counts[0]} px, G {counts[1]} px, B {counts[2]} px"),
    ]
    return compose(panels, "Total illumination: beware of overflows", out=out, show=show)


#: Materials of :func:`rgb_coefficients`: one scalar coefficient, then per-channel ones.
RGB_MATERIALS = {
    "k_d = 0.6": Material(diffuse=0.6),
    "k_d = (0.9, 0.5, 0.2)": Material(diffuse=(0.9, 0.5, 0.2)),
    "+ k_s = (0.2, 0.5, 1.0)": Material(diffuse=(0.9, 0.5, 0.2), specular=(0.2, 0.5, 1.0), specular_power=30),
}


def rgb_coefficients(
    materials: Mapping[str, Material] | None = None,
    *,
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
) -> GalleryFigure:
    """"May use different coefficients for RGB components": a white sphere under a white light.

    The first row shows a scalar ``k_d``, then ``k_d`` per channel (orange), then a
    blue-tinted ``k_s`` added; the second row splits the last image into its R, G and
    B channels, each lit by its own ``k_d`` and ``k_s``.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.rgb_coefficients(window_size=(96, 96))
    >>> [p.label for p in fig.panels][-3:]
    ['R channel', 'G channel', 'B channel']
    """
    materials = RGB_MATERIALS if materials is None else materials
    lights = (DirectionalLight(direction=(0.45, -0.45, -1.0)),)
    panels = []
    for label, material in materials.items():
        kd, ks = (np.broadcast_to(np.asarray(c, dtype=float), 3) for c in (material.diffuse, material.specular))
        note = f"k_d R:G:B = {kd[0]:g}:{kd[1]:g}:{kd[2]:g}" + (f", k_s = {ks[0]:g}:{ks[1]:g}:{ks[2]:g}"
                                                               if ks.any() else "")
        panels.append(Panel(label, _render(sphere_scene(material, lights, window_size)), note))
    last = np.asarray(panels[-1].image)
    for c, name in enumerate("RGB"):
        channel = last[..., c]
        panels.append(Panel(f"{name} channel", channel, f"peak {channel.max():.2f}", cmap="gray", vmin=0.0, vmax=1.0))
    return compose(panels, "Different coefficients for the R, G and B components", ncols=len(materials),
                   out=out, show=show)


def shading_comparison(
    scene: Scene | None = None,
    *,
    model: str = "phong",
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
) -> GalleryFigure:
    """Flat, Gouraud and Phong shading of one scene, side by side (the lecture's "Comparison").

    Flat shading gives each polygon one intensity; Gouraud interpolates the vertex
    intensities; Phong interpolates the normals and evaluates the model per pixel.

    Parameters
    ----------
    scene : Scene, optional
        By default the bunny decimated to 1,500 triangles, so that its polygons show.
    model : str
        The reflection model of all three.
    out, show, window_size
        As :func:`reflection_terms`.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.shading_comparison(window_size=(96, 96))
    >>> [p.label for p in fig.panels]
    ['flat', 'Gouraud', 'Phong']
    """
    scene = bunny_scene(window_size=window_size, faces=1500) if scene is None else scene
    notes = {"flat": "one intensity per polygon", "gouraud": "vertex intensities interpolated",
             "phong": "normals interpolated, lit per pixel"}
    panels = [Panel(shading if shading == "flat" else shading.capitalize(), _render(scene, shading, model), note)
              for shading, note in notes.items()]
    return compose(panels, f"Triangle shading: flat, Gouraud and Phong (model={model!r})", out=out, show=show)


def _corner_normal(actor: MeshActor, corner: Sequence[float]) -> np.ndarray:
    surf = actor.surface()
    return surf.point_normals[int(np.argmin(np.linalg.norm(surf.points - np.asarray(corner), axis=1)))]


def normals_comparison(
    *,
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
) -> GalleryFigure:
    """Normal per vertex: exact vs estimated normals, and the estimate's weighting.

    Top row, a coarse sphere (an approximation of a smooth surface): flat shading with
    the polygons' normals, then Phong shading with the sphere's exact normals, with
    normals estimated as the average of the neighbouring faces, and by angle. The notes
    give the mean difference from the exact normals' image in 8-bit levels.

    Bottom row, a triangulated cube under Phong shading with each of pymeshlab's
    weightings: the cube is not smooth, and the weighting decides where each corner's
    normal points (the notes give it for the corner (0.5, -0.5, 0.5), at the bottom,
    where two triangles of one face and one of another meet: the average of faces and
    the area weighting lean it to one side, by angle and N. Max keep it symmetric).

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.normals_comparison(window_size=(96, 96))
    >>> len(fig.panels), fig.ncols
    (8, 4)
    """
    material = Material(color=(0.55, 0.75, 0.55), ambient=0.25, diffuse=0.7, specular=0.5, specular_power=40)
    exact = sphere_scene(material, SPHERE_LIGHTS, window_size, resolution=(12, 8), normals="mesh")
    mesh = exact.actors[0].mesh
    sphere = [
        ("flat: polygon normals", exact, "flat"),
        ("exact normals", exact, "phong"),
        ("average of faces", exact.replace(mesh=MeshActor(mesh, material, weighting="average")), "phong"),
        ("by angle", exact.replace(mesh=MeshActor(mesh, material, weighting="angle")), "phong"),
    ]
    panels = []
    reference = _render(exact, "phong")
    covered = reference.gbuffer.mask
    for label, scene, shading in sphere:
        image = _render(scene, shading)
        diff = float(np.ma.mean(_difference(image, reference, covered & image.gbuffer.mask)))
        panels.append(Panel(label, image, "the reference" if scene is exact and shading == "phong"
                            else f"{diff:.1f} levels from exact, on average"))
    cube = pv.Cube(clean=True).triangulate()
    corner = (0.5, -0.5, 0.5)  # where two triangles of the +x face meet one of the +z face
    cube_lights = (AmbientLight(intensity=0.3), DirectionalLight(direction=(-0.2, -0.5, -1.0)))
    for weighting, label in (("average", "cube: average"), ("angle", "cube: by angle"), ("area", "cube: by area"),
                             ("max", "cube: N. Max")):
        actor = MeshActor(cube, material, weighting=weighting)
        camera = Camera.framing(cube.bounds, window_size, direction=(-1.0, -1.0, -1.0), view_up=(0.0, 0.0, 1.0))
        image = _render(Scene(actor, None, cube_lights, camera, window_size, BACKGROUND))
        n = _corner_normal(actor, corner)
        panels.append(Panel(label, image, f"corner normal ({n[0]:.2f}, {n[1]:.2f}, {n[2]:.2f})"))
    return compose(panels, "Normal per vertex: exact or estimated (top); the estimate's weighting (bottom)",
                   ncols=4, out=out, show=show)


def _profile(image: Any, row: int) -> np.ndarray:
    """Mean of R, G and B along an image row."""
    return np.asarray(image)[row].mean(axis=1)


def mach_bands(
    *,
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
    resolution: int = 14,
) -> GalleryFigure:
    """Flat shading "looks non-smooth (worsened by the Mach band effect)": a coarse cylinder.

    Under flat shading each facet is one uniform intensity, so the intensity along a
    row is a staircase (plotted on the right, for the row marked in red): the eye
    exaggerates each step into a light and a dark band (Mach bands). Gouraud shading
    of the same facets is continuous (its slope still breaks at the edges).

    Parameters
    ----------
    resolution : int
        Facets around the cylinder.
    out, show, window_size
        As :func:`reflection_terms`.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.mach_bands(window_size=(96, 96))
    >>> [p.label for p in fig.panels]
    ['flat', 'Gouraud', 'intensity along the row']
    """
    mesh = pv.Cylinder(center=(0.0, 0.0, 0.0), direction=(0.0, 1.0, 0.0), radius=1.0, height=2.4,
                       resolution=resolution, capping=False)
    material = Material(color=(0.9, 0.9, 0.9), ambient=0.2, diffuse=0.8)
    lights = (AmbientLight(intensity=0.5), DirectionalLight(direction=(0.8, 0.0, -0.6)))
    camera = Camera(position=(0.0, 0.0, 6.0), focal_point=(0.0, 0.0, 0.0), view_up=(0.0, 1.0, 0.0), view_angle=30.0)
    scene = Scene(mesh, material, lights, camera, window_size, BACKGROUND)
    row = window_size[1] // 2
    panels, curves = [], []
    for shading, label in (("flat", "flat"), ("gouraud", "Gouraud")):
        image = _render(scene, shading)
        covered = image.gbuffer.mask[row]
        values = _profile(image, row)
        steps = int(np.unique(np.round(values[covered], 6)).size)
        note = f"{steps} intensities along the row" if shading == "flat" else "continuous along the row"
        panels.append(Panel(label, image, note, row=row))
        columns = np.flatnonzero(covered)
        curves.append((label, columns, values[columns]))
    panels.append(Panel("intensity along the row", curves=curves, note="flat: a staircase",
                        xlabel="pixel column", ylabel="mean of R, G, B"))
    return compose(panels, "Flat shading's steps: the Mach band effect", out=out, show=show)


def highlight_scene(
    window_size: tuple[int, int] = PANEL_SIZE,
    resolution: tuple[int, int] = (12, 8),
    specular_power: float = 60.0,
) -> Scene:
    """A coarse sphere whose highlight falls in the middle of one large triangle.

    The directional light is placed so that the mirror direction of the view, about
    the normal at the centroid of the triangle nearest the upper right of the view,
    points at the light: Phong shading puts the highlight there, while the triangle's
    vertices, some 30 degrees of reflection away, see almost none of it.

    Examples
    --------
    >>> from shadekit import gallery
    >>> scene = gallery.highlight_scene((64, 64))
    >>> scene.actors[0].mesh.n_cells
    144
    """
    material = replace(SWEEP_MATERIAL, specular_power=specular_power)
    scene = sphere_scene(material, (), window_size, resolution)
    surf = scene.actors[0].surface()
    target = np.array([0.25, 0.3, 1.0]) / np.linalg.norm([0.25, 0.3, 1.0])
    centre = surf.cell_centers[int(np.argmax(surf.cell_centers @ target / np.linalg.norm(surf.cell_centers, axis=1)))]
    n = centre / np.linalg.norm(centre)
    view = np.asarray(scene.camera.position) - centre
    view /= np.linalg.norm(view)
    to_light = 2.0 * (n @ view) * n - view
    return scene.replace(lights=(AmbientLight(intensity=0.3), DirectionalLight(direction=tuple(-to_light))))


def gouraud_highlight(
    scene: Scene | None = None,
    *,
    model: str = "phong",
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
) -> GalleryFigure:
    """"Can Gouraud shading support specular lighting?": a highlight inside one large triangle.

    Gouraud shading lights the vertices only, and they lie far from the highlight: it
    is lost. Phong shading lights every pixel with its interpolated normal and keeps
    it. Panels: both images, their difference, and the intensity along the row through
    the highlight (marked in red).

    Parameters
    ----------
    scene : Scene, optional
        By default :func:`highlight_scene`.
    model : str
        The reflection model.
    out, show, window_size
        As :func:`reflection_terms`.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.gouraud_highlight(window_size=(96, 96))
    >>> float(fig["Phong"].image.max()) > float(fig["Gouraud"].image.max())
    True
    """
    scene = highlight_scene(window_size) if scene is None else scene
    gouraud, phong = _render(scene, "gouraud", model), _render(scene, "phong", model)
    diff = _difference(phong, gouraud, phong.gbuffer.mask)
    row = int(np.unravel_index(np.argmax(np.asarray(phong).sum(axis=2)), phong.shape[:2])[0])
    columns = np.flatnonzero(phong.gbuffer.mask[row])
    panels = [
        Panel("Gouraud", gouraud, f"peak {np.asarray(gouraud).max():.2f}: the highlight is lost", row=row),
        Panel("Phong", phong, f"peak {np.asarray(phong).max():.2f}: the highlight is kept", row=row),
        Panel("|Phong - Gouraud|", diff, f"up to {diff.max():.0f} levels", vmin=0.0, vmax=255.0,
              colorbar="8-bit levels (max of R, G, B)"),
        Panel("intensity along the row", curves=[(name, columns, _profile(img, row)[columns])
                                                 for name, img in (("Gouraud", gouraud), ("Phong", phong))],
              note="through the highlight", xlabel="pixel column", ylabel="mean of R, G, B"),
    ]
    return compose(panels, "Gouraud vs Phong shading: a highlight inside a large triangle", out=out, show=show)


def _vtk_label() -> str:
    from vtkmodules.vtkCommonCore import vtkVersion

    return f"VTK {vtkVersion.GetVTKVersion()}"


#: Material of :func:`vtk_vs_textbook`'s default scene: the bunny, shiny, under a single headlight.
HEADLIGHT_MATERIAL = Material(color=(0.85, 0.7, 0.5), ambient=0.2, diffuse=0.7, specular=0.6, specular_power=20)


def vtk_vs_textbook(
    scene: Scene | None = None,
    *,
    shading: str = "phong",
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
) -> GalleryFigure:
    """The lecture's model, shadekit's model of VTK, and VTK's own render of one scene.

    Top row: shadekit's rasterizer with ``model="phong"`` (the lecture), with
    ``model="vtk"`` (VTK's shader) and VTK's offscreen OpenGL render. Bottom row: how
    far each shadekit image is from VTK's (8-bit levels, on the pixels where both show
    the same cell; grey elsewhere), and the pixel categories of that comparison
    (:func:`shadekit.report_images.mask_image`). The default scene is lit by a single
    headlight, where VTK takes a shortcut: its specular term is ``(n_z)^alpha`` instead
    of the lecture's ``(r.v)^alpha``, so its highlights are broader.

    Parameters
    ----------
    scene : Scene, optional
        By default the bunny (:data:`HEADLIGHT_MATERIAL`) under one :class:`~shadekit.Headlight`.
    shading : str
        Shading of all three renders.
    out, show, window_size
        As :func:`reflection_terms`.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.vtk_vs_textbook(window_size=(96, 96))
    >>> fig["|vtk model - VTK|"].note.startswith("mean")
    True
    """
    if scene is None:
        scene = bunny_scene(HEADLIGHT_MATERIAL, (AmbientLight(intensity=1.0), Headlight()), window_size)
    with VTKPipeline(scene, shading) as pipe:
        vtk_image, vtk_ids = pipe.lit(), pipe.cell_ids()
    label = _vtk_label()
    renders = {"phong": _render(scene, shading, "phong"), "vtk": _render(scene, shading, "vtk")}
    found = {model: measure(shading, model, f"model={model!r} vs {label}", vtk_image, image, vtk_ids,
                            (image.gbuffer.actor, image.gbuffer.cell)) for model, image in renders.items()}
    vmax = max(2.0, float(np.ceil(found["phong"].metrics.max_abs)))
    panels = [
        Panel("lecture: model='phong'", renders["phong"], "shadekit's rasterizer"),
        Panel("shadekit: model='vtk'", renders["vtk"], "shadekit's model of VTK's shader"),
        Panel(label, vtk_image, "offscreen OpenGL render"),
    ]
    for model, name in (("phong", "|lecture - VTK|"), ("vtk", "|vtk model - VTK|")):
        m = found[model]
        panels.append(Panel(name, _difference(vtk_image, renders[model], m.compared),
                            f"mean {m.metrics.mean_abs:.2f}, max {m.metrics.max_abs:.1f} levels; "
                            f"{100 * m.metrics.within_1:.1f} % within 1",
                            vmin=0.0, vmax=vmax, colorbar="8-bit levels (max of R, G, B)"))
    counts = found["vtk"].pixel_counts
    panels.append(Panel("pixels compared", mask_image(found["vtk"]),
                        f"{counts['compared']} compared ({counts['silhouette']} on the outline), "
                        f"{counts['coverage_mismatch'] + counts['id_mismatch']} mismatched"))
    return compose(panels, f"The lecture's Phong model, shadekit's model of VTK, and {label} ({shading} shading)",
                   ncols=3, out=out, show=show)


def vtk_gouraud(
    scene: Scene | None = None,
    *,
    out: str | os.PathLike | None = None,
    show: bool = False,
    window_size: tuple[int, int] = PANEL_SIZE,
) -> GalleryFigure:
    """The lecture's Gouraud shading vs VTK's "Gouraud", which lights every fragment.

    shadekit's Gouraud render, VTK interpolating the same vertex colours (lighting off:
    the lecture's Gouraud done by OpenGL), VTK's lit render with Gouraud interpolation
    (VTK 9.7 lights per fragment, so it keeps the highlight Gouraud shading loses), and
    the difference between VTK's "Gouraud" and the lecture's. All use ``model="vtk"``.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.vtk_gouraud(window_size=(96, 96))
    >>> [p.label for p in fig.panels][0]
    'shadekit Gouraud'
    """
    scene = highlight_scene(window_size) if scene is None else scene
    vertex = [rgb_to_uint8(point_illumination(a, scene, "vtk").total) for a in scene.actors]
    with VTKPipeline(scene, "gouraud") as pipe:
        lit, ids = pipe.lit(), pipe.cell_ids()
        interpolated = pipe.unlit([("point", rgb) for rgb in vertex], scene.background)
    ours = _render(scene, "gouraud", "vtk")
    label = _vtk_label()
    shadekit_ids = (ours.gbuffer.actor, ours.gbuffer.cell)
    same = measure("gouraud", "interpolation", "", interpolated, ours, ids, shadekit_ids)
    lit_vs = measure("gouraud", "lit", "", lit, ours, ids, shadekit_ids)
    panels = [
        Panel("shadekit Gouraud", ours, f"peak {np.asarray(ours).max():.2f}"),
        Panel(f"{label}: vertex colours", interpolated,
              f"{100 * same.metrics.within_1:.2f} % within 1 level of shadekit"),
        Panel(f"{label}: lit 'Gouraud'", lit, f"peak {lit.max() / 255:.2f}: lit per fragment"),
        Panel("|lit 'Gouraud' - Gouraud|", _difference(lit, ours, lit_vs.compared),
              f"up to {lit_vs.metrics.max_abs:.0f} levels", vmin=0.0, vmax=255.0,
              colorbar="8-bit levels (max of R, G, B)"),
    ]
    return compose(panels, f"The lecture's Gouraud shading and {label}'s", out=out, show=show)


#: The figures :func:`build_all` writes, by file name (without ``.png``), in the order of the lecture.
FIGURES: dict[str, Callable[..., GalleryFigure]] = {
    "light_types": light_types,
    "reflection_terms": reflection_terms,
    "specular_power_sweep": specular_power_sweep,
    "overflow": overflow,
    "rgb_coefficients": rgb_coefficients,
    "shading_comparison": shading_comparison,
    "normals_comparison": normals_comparison,
    "mach_bands": mach_bands,
    "gouraud_highlight": gouraud_highlight,
    "vtk_vs_textbook": vtk_vs_textbook,
    "vtk_gouraud": vtk_gouraud,
}
#: The figures that render with VTK (they need an OpenGL context).
VTK_FIGURES = ("vtk_vs_textbook", "vtk_gouraud")


def build_all(
    out_dir: str | os.PathLike,
    *,
    window_size: tuple[int, int] = PANEL_SIZE,
    vtk: bool = True,
) -> dict[str, GalleryFigure]:
    """Write every gallery figure as ``out_dir/<name>.png`` (the names of :data:`FIGURES`).

    Parameters
    ----------
    out_dir : path
        Folder to write to; created if missing.
    window_size : (width, height)
        Panel size of every figure.
    vtk : bool
        Include the figures that render with VTK (:data:`VTK_FIGURES`).

    Returns
    -------
    dict of name -> GalleryFigure

    Examples
    --------
    >>> import tempfile
    >>> from shadekit import gallery
    >>> figures = gallery.build_all(tempfile.mkdtemp(), window_size=(64, 64), vtk=False)
    >>> sorted(f.path.name for f in figures.values())[:2]
    ['gouraud_highlight.png', 'light_types.png']
    """
    folder = Path(out_dir)
    if folder.exists() and not folder.is_dir():
        raise ValidationError(f"out_dir {str(out_dir)!r} exists and is not a folder")
    window_size = v.window_size("window_size", window_size)
    folder.mkdir(parents=True, exist_ok=True)
    made = {}
    for name, make in FIGURES.items():
        if vtk or name not in VTK_FIGURES:
            made[name] = make(out=folder / f"{name}.png", window_size=window_size)
    return made
