"""The VTK comparison figures: the lecture's model and shading next to VTK's own OpenGL renders.

Each figure renders one scene with shadekit's rasterizer (:func:`shadekit.render`) and
with VTK offscreen (:class:`shadekit.VTKPipeline`), and maps where and by how much they
differ; they need an OpenGL context (:data:`shadekit.gallery.VTK_FIGURES`).

=============================  ===========================================================
:func:`vtk_vs_textbook`        the lecture's model, shadekit's model of VTK, and VTK
:func:`vtk_gouraud`            the lecture's Gouraud vs VTK's per-fragment "Gouraud"
=============================  ===========================================================

Examples
--------
>>> from shadekit import gallery
>>> fig = gallery.vtk_gouraud(window_size=(64, 64))
>>> fig.ncols
4
"""

from __future__ import annotations

import numpy as np

from .._typing import PathLike, WindowSize
from ..lights import AmbientLight, Headlight
from ..material import Material
from ..measurement import measure
from ..raster import render
from ..report_images import MASK_COLORS, mask_image
from ..scene import Scene
from ..shading import point_illumination
from ..vtk_bridge import VTKPipeline
from .layout import GalleryFigure, Panel, figure_grid
from .scenes import PANEL_SIZE, bunny_scene, highlight_scene, masked_difference


def _vtk_label() -> str:
    """``"VTK <version>"``: the name of VTK's panels."""
    from vtkmodules.vtkCommonCore import vtkVersion

    return f"VTK {vtkVersion.GetVTKVersion()}"


#: Material of :func:`vtk_vs_textbook`'s default scene: the bunny, shiny, under a single headlight.
HEADLIGHT_MATERIAL = Material(color=(0.85, 0.7, 0.5), ambient=0.2, diffuse=0.7, specular=0.6, specular_power=20)


def vtk_vs_textbook(
    scene: Scene | None = None,
    *,
    shading: str = "phong",
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
) -> GalleryFigure:
    """Draw one scene with the lecture's model, shadekit's model of VTK, and VTK's own render, and their differences.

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
        As :func:`~shadekit.gallery.reflection_terms`.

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
    renders = {"phong": render(scene, shading, "phong"), "vtk": render(scene, shading, "vtk")}
    found = {
        model: measure(
            shading,
            model,
            f"model={model!r} vs {label}",
            vtk_image,
            image,
            vtk_ids,
            (image.gbuffer.actor, image.gbuffer.cell),
        )
        for model, image in renders.items()
    }
    vmax = max(2.0, float(np.ceil(found["phong"].metrics.max_abs)))
    panels = [
        Panel("lecture: model='phong'", renders["phong"], "shadekit's rasterizer"),
        Panel("shadekit: model='vtk'", renders["vtk"], "shadekit's model of VTK's shader"),
        Panel(label, vtk_image, "offscreen OpenGL render"),
    ]
    for model, name in (("phong", "|lecture - VTK|"), ("vtk", "|vtk model - VTK|")):
        m = found[model]
        panels.append(
            Panel(
                name,
                masked_difference(vtk_image, renders[model], m.compared),
                f"mean {m.metrics.mean_abs:.2f}, max {m.metrics.max_abs:.1f} levels; "
                f"{100 * m.metrics.within_1:.1f} % within 1",
                vmin=0.0,
                vmax=vmax,
                colorbar="8-bit levels (max of R, G, B)",
            )
        )
    counts = found["vtk"].pixel_counts
    mask = mask_image(found["vtk"])
    shown = {tuple(c) for c in np.unique(mask.reshape(-1, 3), axis=0).tolist()}
    panels.append(
        Panel(
            "pixels compared",
            mask,
            f"{counts['compared']} compared ({counts['silhouette']} on the outline), "
            f"{counts['coverage_mismatch'] + counts['id_mismatch']} mismatched",
            key=[(name, colour) for name, colour in MASK_COLORS.items() if colour in shown],
        )
    )
    return figure_grid(
        panels,
        f"The lecture's Phong model, shadekit's model of VTK, and {label} ({shading} shading)",
        ncols=3,
        out=out,
        show=show,
    )


def vtk_gouraud(
    scene: Scene | None = None,
    *,
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
) -> GalleryFigure:
    """Draw the lecture's Gouraud shading next to VTK's "Gouraud", which lights every fragment.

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
    vertex = [point_illumination(a, scene, "vtk").total for a in scene.actors]
    with VTKPipeline(scene, "gouraud") as pipe:
        lit, ids = pipe.lit(), pipe.cell_ids()
        interpolated = pipe.vertex_colors(vertex)
    ours = render(scene, "gouraud", "vtk")
    label = _vtk_label()
    shadekit_ids = (ours.gbuffer.actor, ours.gbuffer.cell)
    same = measure("gouraud", "interpolation", "", interpolated, ours, ids, shadekit_ids)
    lit_vs = measure("gouraud", "lit", "", lit, ours, ids, shadekit_ids)
    panels = [
        Panel("shadekit Gouraud", ours, f"brightest channel {np.asarray(ours).max():.2f}"),
        Panel(
            f"{label}: vertex colours", interpolated, f"{100 * same.metrics.within_1:.2f} % within 1 level of shadekit"
        ),
        Panel(f"{label}: lit 'Gouraud'", lit, f"brightest channel {lit.max() / 255:.2f}: lit per fragment"),
        Panel(
            "|lit 'Gouraud' - Gouraud|",
            masked_difference(lit, ours, lit_vs.compared),
            f"up to {lit_vs.metrics.max_abs:.0f} levels",
            vmin=0.0,
            vmax=255.0,
            colorbar="8-bit levels (max of R, G, B)",
        ),
    ]
    return figure_grid(panels, f"The lecture's Gouraud shading and {label}'s", out=out, show=show)
