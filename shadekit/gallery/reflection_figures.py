"""The reflection model's figures: light sources, the three terms, shininess, overflow, RGB coefficients.

One figure per concept of the lecture's Phong reflection model, in its order; every
panel is a render of shadekit's rasterizer (:func:`shadekit.render`).

=============================  ===========================================================
:func:`light_types`            point, directional, area and ambient light on a plane
:func:`reflection_terms`       ambient + diffuse + specular = Phong reflection
:func:`specular_power_sweep`   the shininess alpha controls the decay of the highlight
:func:`overflow`               the total can exceed 1: clamped, raw sum, overflow mask
:func:`rgb_coefficients`       different coefficients per RGB component
=============================  ===========================================================

Examples
--------
>>> from shadekit import gallery
>>> fig = gallery.overflow(window_size=(64, 64))
>>> fig.ncols, fig["clamped to [0, 1]"].image.shape
(3, (64, 64, 3))
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from functools import partial

import numpy as np

from .. import _validate as v
from .._arrays import filled
from .._typing import ArrayLike, PathLike, WindowSize
from ..colors import image_to_uint8
from ..errors import ValidationError
from ..lights import AmbientLight, AreaLight, DirectionalLight, Headlight, Light, PointLight
from ..material import Material
from ..raster import RenderedImage, render, shade
from ..scene import Scene
from .layout import GalleryFigure, Panel, figure_grid
from .scenes import PANEL_SIZE, SPHERE_LIGHTS, SWEEP_MATERIAL, bunny_scene, ground_scene, sphere_scene


def _unclamped(image: RenderedImage, scene: Scene) -> np.ndarray:
    """The ``(H, W, 3)`` sum ``I_a + I_d + I_s`` behind a render, before the framebuffer clamps it."""
    gb = image.gbuffer
    rgb, _ = shade(gb, scene, image.shading, image.model)
    w, h = gb.window_size
    raw = filled((h * w, 3), scene.background, np.float64)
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


def light_types(
    lights: Mapping[str, Sequence[Light]] | None = None,
    *,
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
) -> GalleryFigure:
    """Draw the lecture's four light sources, each alone, on the bunny standing on a floor.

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
        As :func:`~shadekit.gallery.figure_grid`.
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
        image = render(scene.replace(lights=chosen))
        floor = _pixels(image, 0)
        if any(isinstance(lt, AmbientLight) for lt in chosen) and len(chosen) == 1:
            note = f"{_n_colors(image, floor)} colour on the floor, {_n_colors(image, _pixels(image, 1))} on the bunny"
        else:
            values = np.asarray(image)[floor].max(axis=1)
            note = f"floor: I from {values.min():.2f} to {values.max():.2f}"
        panels.append(Panel(label, image, note))
    return figure_grid(panels, "Light sources: point, directional, area, ambient (each alone)", out=out, show=show)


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
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
) -> GalleryFigure:
    """Draw each term of the Phong reflection model alone, and their sum: ambient + diffuse + specular.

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
        As :func:`~shadekit.gallery.figure_grid`.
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
        term = _with_materials(scene, partial(replace, **zeroed))
        panels.append(Panel(label, render(term, shading, model), formula))
    total = render(scene, shading, model)
    panels.append(Panel("total", total, f"$I = I_a + I_d + I_s$ ({total.overflow} values > 1 clamped)"))
    return figure_grid(
        panels,
        f"Ambient + diffuse + specular = Phong reflection ({shading} shading, model={model!r})",
        out=out,
        show=show,
    )


def _bright(image: ArrayLike, level: float = 0.5) -> int:
    """Pixels brighter than ``level`` in all three channels: a white highlight on a coloured surface."""
    return int(np.count_nonzero(np.asarray(image).min(axis=2) > level))


def specular_power_sweep(
    powers: Sequence[float] = (4, 16, 64, 256),
    scene: Scene | None = None,
    *,
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
) -> GalleryFigure:
    """Draw one sphere at several ``specular_power``: the shininess alpha controls the decay of the highlight.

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
        image = render(_with_materials(scene, partial(replace, specular_power=alpha)))
        panels.append(Panel(f"alpha = {alpha:g}", image, f"highlight: {_bright(image)} px"))
        curves.append((f"alpha = {alpha:g}", phi, np.cos(np.radians(phi)) ** alpha))
    decay = r"$(\mathbf{r}\cdot\mathbf{v})^\alpha = \cos^\alpha\varphi$"
    panels.append(
        Panel(
            "decay factor",
            curves=curves,
            note=decay,
            xlabel=r"$\varphi$, the angle of r to v (degrees)",
            ylabel=r"$\cos^\alpha\varphi$",
        )
    )
    return figure_grid(
        panels, "Specular reflection: the exponent alpha controls the decay of the highlight", out=out, show=show
    )


#: Material and lights of :func:`overflow`: an orange sphere lit head-on by a light of intensity 1.6.
OVERFLOW_MATERIAL = Material(color=(1.0, 0.75, 0.3), ambient=0.1, diffuse=0.9)
OVERFLOW_LIGHTS = (AmbientLight(intensity=0.5), Headlight(intensity=1.6))


def _overflow_key(above: np.ndarray) -> list[tuple[str, tuple[float, float, float]]]:
    """The colour key of the overflow mask: each combination of channels above 1 that it shows."""
    shown = np.unique(above.reshape(-1, 3), axis=0)
    key = []
    for combination in sorted(map(tuple, shown.tolist()), key=lambda c: (sum(c), c[::-1])):
        names = [name for name, on in zip("RGB", combination) if on]
        label = "no channel > 1" if not names else f"{' and '.join(names)} > 1"
        r, g, b = (float(c) for c in combination)
        key.append((label, (r, g, b)))
    return key


def overflow(
    scene: Scene | None = None,
    *,
    shading: str = "phong",
    model: str = "phong",
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
) -> GalleryFigure:
    """Draw where the sum of the terms exceeds 1 and the framebuffer clamps it.

    "Beware of overflows": nothing keeps the sum of the terms below 1. Panels: the
    clamped image (what the screen shows: the hue shifts where a channel saturates),
    the raw sum (its largest channel, as a map with a colour bar) and, per channel,
    where it exceeds 1 (red, green and blue masks added: yellow = R and G; a key
    under it names each colour).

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
    image = render(scene, shading, model)
    raw = _unclamped(image, scene)
    covered = image.gbuffer.mask
    above = (raw > 1.0) & covered[..., None]
    counts = above.sum(axis=(0, 1))
    panels = [
        Panel("clamped to [0, 1]", image, f"as shown: {image.overflow} values clamped"),
        Panel(
            "raw sum",
            np.ma.masked_array(raw.max(axis=2), mask=~covered),
            f"max(R, G, B) up to {raw.max():.2f}",
            cmap="magma",
            vmin=0.0,
            vmax=max(1.0, float(raw.max())),
            colorbar=r"$I = I_a + I_d + I_s$, unclamped",
        ),
        Panel(
            "channels above 1",
            above.astype(np.float64),
            f"R {counts[0]} px, G {counts[1]} px, B {counts[2]} px",
            key=_overflow_key(above),
        ),
    ]
    return figure_grid(panels, "Total illumination: beware of overflows", out=out, show=show)


#: Materials of :func:`rgb_coefficients`: one scalar coefficient, then per-channel ones.
RGB_MATERIALS = {
    "k_d = 0.6": Material(diffuse=0.6),
    "k_d = (0.9, 0.5, 0.2)": Material(diffuse=(0.9, 0.5, 0.2)),
    "+ k_s = (0.2, 0.5, 1.0)": Material(diffuse=(0.9, 0.5, 0.2), specular=(0.2, 0.5, 1.0), specular_power=30),
}


def rgb_coefficients(
    materials: Mapping[str, Material] | None = None,
    *,
    out: PathLike | None = None,
    show: bool = False,
    window_size: WindowSize = PANEL_SIZE,
) -> GalleryFigure:
    """Draw a white sphere under a white light with different coefficients per RGB component.

    The lecture "may use different coefficients for RGB components". The first row
    shows a scalar ``k_d``, then ``k_d`` per channel (orange), then a blue-tinted
    ``k_s`` added; the second row splits the last image into its R, G and B channels,
    each lit by its own ``k_d`` and ``k_s``.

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
        note = f"k_d R:G:B = {kd[0]:g}:{kd[1]:g}:{kd[2]:g}" + (
            f", k_s = {ks[0]:g}:{ks[1]:g}:{ks[2]:g}" if ks.any() else ""
        )
        panels.append(Panel(label, render(sphere_scene(material, lights, window_size)), note))
    last = np.asarray(panels[-1].image)
    for c, name in enumerate("RGB"):
        channel = last[..., c]
        panels.append(Panel(f"{name} channel", channel, f"peak {channel.max():.2f}", cmap="gray", vmin=0.0, vmax=1.0))
    return figure_grid(
        panels, "Different coefficients for the R, G and B components", ncols=len(materials), out=out, show=show
    )
