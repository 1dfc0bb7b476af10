"""The comparison gallery: one figure per concept of the lecture, made from real renders.

Every figure is a labelled grid of *panels*: images rendered by shadekit's rasterizer
(:func:`shadekit.render`), by VTK (:func:`shadekit.render_vtk`), maps of numbers
(differences, overflow) and intensity curves. Images are laid out unresampled, one
image pixel per PNG pixel, so a figure shows exactly the pixels the renderer made.

Each figure function renders a default scene (or the one given), returns a
:class:`GalleryFigure` that keeps the panels and their renders (for numbers and tests),
and, given ``out``, writes the figure as a PNG file atomically (never a half-written
file). :func:`build_all` writes them all, and their page ``index.html`` (:func:`write_index`:
each figure's title, its caption and the image)::

    import shadekit.gallery
    shadekit.gallery.build_all("gallery-out")   # one PNG file per name of FIGURES, and index.html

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

import html
import inspect
import re
from collections.abc import Callable, Mapping
from pathlib import Path

from .. import __version__
from .. import _validate as v
from .._files import write_atomic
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


#: The page :func:`build_all` writes next to the figures.
INDEX = "index.html"


def build_all(
    out_dir: PathLike,
    *,
    window_size: WindowSize = PANEL_SIZE,
    vtk: bool = True,
) -> dict[str, GalleryFigure]:
    """Write every gallery figure as ``out_dir/<name>.png`` (the names of :data:`FIGURES`) and their page.

    The page, ``out_dir/index.html`` (:func:`write_index`), shows every figure with its
    caption. Every file is written atomically. A figure of an earlier run that this run
    does not make (a VTK figure, after ``vtk=False``) is removed, so the folder holds
    one run; no other file of the folder is touched.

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
    >>> (figures["overflow"].path.parent / "index.html").is_file()
    True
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
    write_index(folder, {name: figure.title for name, figure in made.items()})
    return made


def caption(name: str) -> str:
    """The caption of a figure of :data:`FIGURES`: the first two paragraphs of its function's docstring.

    The summary line (what the figure shows, without its leading "Draw") and the
    paragraph that explains the lecture's concept, as plain text (reST markup such as
    ````code```` and ``:func:`name``` kept as its text): the docstring is the caption's
    one source.

    Examples
    --------
    >>> from shadekit import gallery
    >>> gallery.caption("mach_bands").split(". ")[0]
    "A coarse cylinder's flat shading steps next to Gouraud shading (the Mach band effect)"
    """
    if name not in FIGURES:
        raise ValidationError(f"no gallery figure {name!r}; the figures are {list(FIGURES)}")
    doc = inspect.getdoc(FIGURES[name]) or ""
    paragraphs = [" ".join(p.split()) for p in re.split(r"\n\s*\n", doc)]
    text = " ".join(paragraphs[:2])
    text = re.sub(r":\w+:`~?(?:[^`<]*<)?([^`>]+)>?`", lambda m: m.group(1).rsplit(".", 1)[-1], text)
    text = text.replace("``", "")
    if text.startswith("Draw "):  # "Draw the lecture's ...": the summary says what the function does
        text = text[5].upper() + text[6:]
    return text


def write_index(out_dir: PathLike, titles: Mapping[str, str]) -> Path:
    """Write ``out_dir/index.html``: the page of the figures ``out_dir/<name>.png`` with titles and captions.

    The page is self-contained: its style is inline and it links the figures by their
    relative file names, so the folder can be moved, served or opened from disk, with no
    network. The figures of :data:`FIGURES` that ``titles`` leaves out are removed from
    the folder (a figure of an earlier run that this one did not make); no other file is
    touched. Written atomically.

    Parameters
    ----------
    out_dir : path
        The folder of the figures.
    titles : mapping of name -> title
        The figures written, by their name in :data:`FIGURES`, in the page's order; each
        title as :attr:`GalleryFigure.title`. The caption is :func:`caption`.

    Returns
    -------
    pathlib.Path
        The page written.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from shadekit import gallery
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> fig = gallery.mach_bands(out=folder / "mach_bands.png", window_size=(64, 64))
    >>> page = gallery.write_index(folder, {"mach_bands": fig.title})
    >>> '<img src="mach_bands.png"' in page.read_text()
    True
    """
    folder = Path(out_dir)
    unknown = [name for name in titles if name not in FIGURES]
    if unknown:
        raise ValidationError(f"no gallery figure {unknown[0]!r}; the figures are {list(FIGURES)}")
    missing = [name for name in titles if not (folder / f"{name}.png").is_file()]
    if missing:
        raise ValidationError(f"the gallery figure {str(folder / (missing[0] + '.png'))!r} does not exist")
    for name in FIGURES:
        if name not in titles:
            (folder / f"{name}.png").unlink(missing_ok=True)
    contents = "\n".join(f'<li><a href="#{name}">{html.escape(title)}</a></li>' for name, title in titles.items())
    figures = "\n".join(
        f'<section class="figure" id="{name}">\n<h2>{html.escape(title)}</h2>\n'
        f'<p class="caption">{html.escape(caption(name))}</p>\n'
        f'<a href="{name}.png"><img src="{name}.png" alt="{html.escape(title)}"></a>\n'
        f'<p class="file"><code>{name}.png</code></p>\n</section>'
        for name, title in titles.items()
    )
    page = _PAGE.format(version=html.escape(__version__), count=len(titles), contents=contents, figures=figures)
    target = folder / INDEX
    write_atomic(target, page.encode("utf-8"))
    return target


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>shadekit gallery: the lecture, concept by concept</title>
<style>
body {{ font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; max-width: 1440px; margin: 0 auto;
       padding: 1em 2em; color: #222; background: #fafafa; }}
h1 {{ font-size: 1.6em; margin-bottom: 0.2em; }}
h2 {{ font-size: 1.2em; margin: 0 0 0.4em 0; }}
.lead {{ color: #555; margin-top: 0; }}
ol.contents {{ columns: 2; column-gap: 3em; padding-left: 1.5em; }}
.figure {{ background: #fff; border: 1px solid #ccc; border-radius: 4px; padding: 1em 1.2em;
          margin: 1.5em 0; }}
.caption {{ max-width: 60em; line-height: 1.45; margin: 0 0 0.8em 0; }}
.figure img {{ display: block; max-width: 100%; height: auto; border: 1px solid #ddd; }}
.file {{ color: #777; font-size: 0.85em; margin: 0.4em 0 0 0; }}
</style>
</head>
<body>
<h1>shadekit gallery: the lecture, concept by concept</h1>
<p class="lead">{count} figures, each made from real renders by shadekit {version}
(the rasterizer; VTK's offscreen OpenGL in the VTK figures). Click a figure for its PNG file.</p>
<ol class="contents">
{contents}
</ol>
{figures}
</body>
</html>
"""


__all__ = [
    # layout
    "Panel",
    "GalleryFigure",
    "figure_grid",
    "compose",
    # scenes
    "PANEL_SIZE",
    "BACKGROUND",
    "bunny",
    "bunny_scene",
    "sphere_scene",
    "ground_scene",
    "highlight_scene",
    "BUNNY_MATERIAL",
    "BUNNY_LIGHTS",
    "FLOOR_MATERIAL",
    "GROUND_BUNNY_MATERIAL",
    "SWEEP_MATERIAL",
    "SPHERE_LIGHTS",
    # the figures
    "FIGURES",
    "VTK_FIGURES",
    "INDEX",
    "build_all",
    "caption",
    "write_index",
    "light_types",
    "reflection_terms",
    "specular_power_sweep",
    "overflow",
    "rgb_coefficients",
    "OVERFLOW_MATERIAL",
    "OVERFLOW_LIGHTS",
    "RGB_MATERIALS",
    "shading_comparison",
    "normals_comparison",
    "mach_bands",
    "gouraud_highlight",
    "vtk_vs_textbook",
    "vtk_gouraud",
    "HEADLIGHT_MATERIAL",
]
