"""The shading figures: flat, Gouraud and Phong shading, vertex normals, Mach bands, Gouraud's lost highlight.

One figure per concept of the lecture's shading algorithms, in its order; every panel
is a render of shadekit's rasterizer (:func:`shadekit.render`).

=============================  ===========================================================
:func:`shading_comparison`     flat, Gouraud and Phong shading of one scene
:func:`normals_comparison`     flat vs vertex normals, exact vs estimated, by weighting
:func:`mach_bands`             flat shading's intensity steps (Mach bands)
:func:`gouraud_highlight`      Gouraud loses a highlight inside a large triangle
=============================  ===========================================================

Examples
--------
>>> from shadekit import gallery
>>> fig = gallery.gouraud_highlight(window_size=(64, 64))
>>> [p.label for p in fig.panels][:2]
['Gouraud', 'Phong']
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pyvista as pv

from .._typing import ArrayLike, PathLike, WindowSize
from ..camera import Camera
from ..lights import AmbientLight, DirectionalLight
from ..material import Material
from ..raster import render
from ..scene import MeshActor, Scene
from .layout import GalleryFigure, Panel, figure_grid
from .scenes import BACKGROUND, PANEL_SIZE, SPHERE_LIGHTS, bunny_scene, highlight_scene, masked_difference, sphere_scene


def shading_comparison(
    scene: Scene | None = None,
    *,
    model: str = "phong",
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
) -> GalleryFigure:
    """Draw flat, Gouraud and Phong shading of one scene side by side (the lecture's "Comparison").

    Flat shading gives each polygon one intensity; Gouraud interpolates the vertex
    intensities; Phong interpolates the normals and evaluates the model per pixel.

    Parameters
    ----------
    scene : Scene, optional
        By default the bunny decimated to 1,500 triangles, so that its polygons show.
    model : str
        The reflection model of all three.
    out, show, window_size
        As :func:`~shadekit.gallery.reflection_terms`.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.shading_comparison(window_size=(96, 96))
    >>> [p.label for p in fig.panels]
    ['flat', 'Gouraud', 'Phong']
    """
    scene = bunny_scene(window_size=window_size, faces=1500) if scene is None else scene
    notes = {
        "flat": "one intensity per polygon",
        "gouraud": "vertex intensities interpolated",
        "phong": "normals interpolated, lit per pixel",
    }
    panels = [
        Panel(shading if shading == "flat" else shading.capitalize(), render(scene, shading, model), note)
        for shading, note in notes.items()
    ]
    return figure_grid(panels, f"Triangle shading: flat, Gouraud and Phong (model={model!r})", out=out, show=show)


def _corner_normal(actor: MeshActor, corner: Sequence[float]) -> np.ndarray:
    """The point normal of the mesh's vertex nearest ``corner``."""
    surf = actor.surface()
    return surf.point_normals[int(np.argmin(np.linalg.norm(surf.points - np.asarray(corner), axis=1)))]


def normals_comparison(
    *,
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
) -> GalleryFigure:
    """Draw shading with exact vs estimated vertex normals, and with each weighting of the estimate.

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
    reference = render(exact, "phong")
    covered = reference.gbuffer.mask
    for label, scene, shading in sphere:
        image = render(scene, shading)
        diff = float(np.ma.mean(masked_difference(image, reference, covered & image.gbuffer.mask)))
        panels.append(
            Panel(
                label,
                image,
                "the reference"
                if scene is exact and shading == "phong"
                else f"{diff:.1f} levels from exact, on average",
            )
        )
    cube = pv.Cube(clean=True).triangulate()
    corner = (0.5, -0.5, 0.5)  # where two triangles of the +x face meet one of the +z face
    cube_lights = (AmbientLight(intensity=0.3), DirectionalLight(direction=(-0.2, -0.5, -1.0)))
    for weighting, label in (
        ("average", "cube: average"),
        ("angle", "cube: by angle"),
        ("area", "cube: by area"),
        ("max", "cube: N. Max"),
    ):
        actor = MeshActor(cube, material, weighting=weighting)
        camera = Camera.framing(cube.bounds, window_size, direction=(-1.0, -1.0, -1.0), view_up=(0.0, 0.0, 1.0))
        image = render(Scene(actor, None, cube_lights, camera, window_size, BACKGROUND))
        n = _corner_normal(actor, corner)
        panels.append(Panel(label, image, f"corner normal ({n[0]:.2f}, {n[1]:.2f}, {n[2]:.2f})"))
    return figure_grid(
        panels,
        "Normal per vertex: exact or estimated (top); the estimate's weighting (bottom)",
        ncols=4,
        out=out,
        show=show,
    )


def _profile(image: ArrayLike, row: int) -> np.ndarray:
    """Mean of R, G and B along an image row."""
    return np.asarray(image)[row].mean(axis=1)


def mach_bands(
    *,
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
    resolution: int = 14,
) -> GalleryFigure:
    """Draw a coarse cylinder's flat shading steps next to Gouraud shading (the Mach band effect).

    Flat shading "looks non-smooth (worsened by the Mach band effect)": each facet is
    one uniform intensity, so the intensity along a row is a staircase (plotted on the
    right, for the row marked in red), and the eye exaggerates each step into a light
    and a dark band (Mach bands). Gouraud shading of the same facets is continuous
    (its slope still breaks at the edges).

    Parameters
    ----------
    resolution : int
        Facets around the cylinder.
    out, show, window_size
        As :func:`~shadekit.gallery.reflection_terms`.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.mach_bands(window_size=(96, 96))
    >>> [p.label for p in fig.panels]
    ['flat', 'Gouraud', 'intensity along the row']
    """
    mesh = pv.Cylinder(
        center=(0.0, 0.0, 0.0), direction=(0.0, 1.0, 0.0), radius=1.0, height=2.4, resolution=resolution, capping=False
    )
    material = Material(color=(0.9, 0.9, 0.9), ambient=0.2, diffuse=0.8)
    lights = (AmbientLight(intensity=0.5), DirectionalLight(direction=(0.8, 0.0, -0.6)))
    camera = Camera(position=(0.0, 0.0, 6.0), focal_point=(0.0, 0.0, 0.0), view_up=(0.0, 1.0, 0.0), view_angle=30.0)
    scene = Scene(mesh, material, lights, camera, window_size, BACKGROUND)
    row = window_size[1] // 2
    panels, curves = [], []
    for shading, label in (("flat", "flat"), ("gouraud", "Gouraud")):
        image = render(scene, shading)
        covered = image.gbuffer.mask[row]
        values = _profile(image, row)
        steps = int(np.unique(np.round(values[covered], 6)).size)
        note = f"{steps} intensities along the row" if shading == "flat" else "continuous along the row"
        panels.append(Panel(label, image, note, row=row))
        columns = np.flatnonzero(covered)
        curves.append((label, columns, values[columns]))
    panels.append(
        Panel(
            "intensity along the row",
            curves=curves,
            note="flat: a staircase",
            xlabel="pixel column",
            ylabel="mean of R, G, B",
        )
    )
    return figure_grid(panels, "Flat shading's steps: the Mach band effect", out=out, show=show)


def gouraud_highlight(
    scene: Scene | None = None,
    *,
    model: str = "phong",
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
) -> GalleryFigure:
    """Draw a highlight inside one large triangle that Gouraud shading loses and Phong shading keeps.

    The lecture asks "can Gouraud shading support specular lighting?". Gouraud shading
    lights the vertices only, and they lie far from the highlight: it is lost. Phong
    shading lights every pixel with its interpolated normal and keeps it. Panels: both
    images, their difference, and the intensity along the row through the highlight
    (marked in red), with each curve's peak marked where it lies (the images' notes
    give the same peaks).

    Parameters
    ----------
    scene : Scene, optional
        By default :func:`highlight_scene`.
    model : str
        The reflection model.
    out, show, window_size
        As :func:`~shadekit.gallery.reflection_terms`.

    Examples
    --------
    >>> from shadekit import gallery
    >>> fig = gallery.gouraud_highlight(window_size=(96, 96))
    >>> float(fig["Phong"].image.max()) > float(fig["Gouraud"].image.max())
    True
    """
    scene = highlight_scene(window_size) if scene is None else scene
    gouraud, phong = render(scene, "gouraud", model), render(scene, "phong", model)
    diff = masked_difference(phong, gouraud, phong.gbuffer.mask)
    row = int(np.unravel_index(np.argmax(np.asarray(phong).sum(axis=2)), phong.shape[:2])[0])
    columns = np.flatnonzero(phong.gbuffer.mask[row])
    curves, marks, notes = [], [], {}
    for name, img, fate in (("Gouraud", gouraud, "lost"), ("Phong", phong, "kept")):
        profile = _profile(img, row)[columns]
        peak = int(np.argmax(profile))  # the peak of the curve plotted, where it is
        curves.append((name, columns, profile))
        marks.append((f"{profile[peak]:.2f}", int(columns[peak]), float(profile[peak])))
        notes[name] = f"row peak {profile[peak]:.2f} at x = {columns[peak]}: highlight {fate}"
    panels = [
        Panel("Gouraud", gouraud, notes["Gouraud"], row=row),
        Panel("Phong", phong, notes["Phong"], row=row),
        Panel(
            "|Phong - Gouraud|",
            diff,
            f"up to {diff.max():.0f} levels",
            vmin=0.0,
            vmax=255.0,
            colorbar="8-bit levels (max of R, G, B)",
        ),
        Panel(
            "intensity along the row",
            curves=curves,
            marks=marks,
            note="through the highlight: peaks marked",
            xlabel="pixel column",
            ylabel="mean of R, G, B",
        ),
    ]
    return figure_grid(panels, "Gouraud vs Phong shading: a highlight inside a large triangle", out=out, show=show)
