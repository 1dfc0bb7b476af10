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
    shadekit.gallery.build_all("gallery-out")   # one PNG file per name of FIGURES

The package's modules:

- :mod:`shadekit.gallery.layout`: :class:`Panel`, :class:`GalleryFigure` and :func:`figure_grid`,
  the layout engine (it renders nothing);
- :mod:`shadekit.gallery.scenes`: the default scenes (:func:`bunny_scene`, ...);
- :mod:`shadekit.gallery.reflection_figures`: the reflection model's figures;
- :mod:`shadekit.gallery.shading_figures`: the shading algorithms' figures;
- :mod:`shadekit.gallery.vtk_figures`: the figures that compare with VTK's renders.

The figures, in the order of the lecture (:data:`FIGURES`):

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

from pathlib import Path
from typing import Callable

from .. import _validate as v
from .._typing import PathLike, WindowSize
from ..datasets import bunny
from ..errors import ValidationError
from .layout import GalleryFigure, Panel, compose, figure_grid
from .reflection_figures import (
    OVERFLOW_LIGHTS,
    OVERFLOW_MATERIAL,
    RGB_MATERIALS,
    light_types,
    overflow,
    reflection_terms,
    rgb_coefficients,
    specular_power_sweep,
)
from .scenes import (
    BACKGROUND,
    BUNNY_LIGHTS,
    BUNNY_MATERIAL,
    FLOOR_MATERIAL,
    GROUND_BUNNY_MATERIAL,
    PANEL_SIZE,
    SPHERE_LIGHTS,
    SWEEP_MATERIAL,
    bunny_scene,
    ground_scene,
    highlight_scene,
    sphere_scene,
)
from .shading_figures import gouraud_highlight, mach_bands, normals_comparison, shading_comparison
from .vtk_figures import HEADLIGHT_MATERIAL, _vtk_label, vtk_gouraud, vtk_vs_textbook  # noqa: F401 (_vtk_label: tests)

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
    out_dir: PathLike,
    *,
    window_size: WindowSize = PANEL_SIZE,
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


__all__ = [
    # layout
    "Panel", "GalleryFigure", "figure_grid", "compose",
    # scenes
    "PANEL_SIZE", "BACKGROUND", "bunny", "bunny_scene", "sphere_scene", "ground_scene", "highlight_scene",
    "BUNNY_MATERIAL", "BUNNY_LIGHTS", "FLOOR_MATERIAL", "GROUND_BUNNY_MATERIAL", "SWEEP_MATERIAL", "SPHERE_LIGHTS",
    # the figures
    "FIGURES", "VTK_FIGURES", "build_all",
    "light_types", "reflection_terms", "specular_power_sweep", "overflow", "rgb_coefficients",
    "OVERFLOW_MATERIAL", "OVERFLOW_LIGHTS", "RGB_MATERIALS",
    "shading_comparison", "normals_comparison", "mach_bands", "gouraud_highlight",
    "vtk_vs_textbook", "vtk_gouraud", "HEADLIGHT_MATERIAL",
]
