"""Which term of the lighting explains a difference: ambient, or the diffuse or specular term of which light.

When a plotter's screenshot differs from shadekit's prediction, :func:`explain_difference`
splits the prediction into its terms (the ambient term, and each direct light's diffuse and
specular term, with VTK's model) and fits the difference ``D`` (screenshot minus
prediction, over the pixels away from edges, channels clamped at 0 or 255 on either side
left out) by least squares with one multiple ``a T`` of each term image ``T`` in turn:
that multiple removes the share ``<D, T>^2 / (<T, T> <D, D>)`` of ``D``'s energy, and the
screenshot holds about ``1 + a`` times that term. The terms are the ambient term, and
each direct light's diffuse term, specular term, and the two together (what a change of
the light's intensity or colour scales). A light 5 % dimmer shows as its terms at 0.95x;
another specular power as a specular term.

:func:`worst_pixels` says where the largest differences lie.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .lights import AmbientLight
from .raster import rasterize
from .raster.fragments import Fragments
from .raster.shaders import FragmentSurface, fragment_surface
from .reflection import Illumination, illuminate
from .scene import Scene


class Term(NamedTuple):
    """One term of the prediction as an image, and what it explains of a difference."""

    name: str  #: "the ambient term", "the diffuse term of light 2 (PointLight)"
    share: float  #: fraction of the difference's energy a multiple of this term removes, in [0, 1]
    factor: float  #: about how many times this term the screenshot holds (1 + the best multiple)


def _term_images(scene: Scene, shadings: tuple[str, ...]) -> list[tuple[str, np.ndarray]]:
    """The prediction's terms at the pixel centres, each an (H, W, 3) image in [0, 1] units (unclamped)."""
    gbuffer = rasterize(scene)
    frag = gbuffer.fragments
    w, h = scene.window_size
    ambient = [light for light in scene.lights if isinstance(light, AmbientLight)]
    direct = [(k, light) for k, light in enumerate(scene.lights) if not isinstance(light, AmbientLight)]
    names = ["the ambient term"] + [
        f"the {term} of light {k} ({type(light).__name__})"
        for k, light in direct
        for term in ("diffuse term", "specular term", "diffuse and specular terms")
    ]
    images = np.zeros((len(names), h * w, 3))
    for a, actor in enumerate(scene.actors):
        part: Fragments = frag.subset(np.flatnonzero(frag.actor == a))
        if part.index.size == 0 or shadings[a] not in ("flat", "gouraud", "phong"):
            continue
        at = fragment_surface(actor, part, "flat" if shadings[a] == "flat" else "phong")

        def lit(lights: list, at: FragmentSurface = at) -> Illumination:
            return illuminate(at.position, at.normal, scene.camera, lights, at.material, "vtk", clamp=False)

        images[0, part.index] = lit(ambient).ambient
        for j, (_, light) in enumerate(direct):
            one = lit([*ambient, light])
            images[1 + 3 * j, part.index] = one.diffuse
            images[2 + 3 * j, part.index] = one.specular
            images[3 + 3 * j, part.index] = one.diffuse + one.specular
    return [(name, image.reshape(h, w, 3)) for name, image in zip(names, images)]


def explain_difference(
    scene: Scene, shadings: tuple[str, ...], screenshot: np.ndarray, prediction: np.ndarray, where: np.ndarray
) -> list[Term]:
    """Rank the terms of the prediction by how much of ``screenshot - prediction`` each explains over ``where``.

    Parameters
    ----------
    scene : Scene
        The scene the prediction was made from (one renderer's).
    shadings : tuple of str
        The shading of each mesh in the prediction.
    screenshot, prediction : (H, W, 3) uint8
        The plotter's pixels and shadekit's, in the renderer's viewport.
    where : (H, W) bool
        The pixels to explain (compared, away from edges).

    Returns
    -------
    list of Term
        Best first; empty when there is no difference there.

    Examples
    --------
    >>> import numpy as np, pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), lights=[sk.AmbientLight("white", 1.0), sk.Headlight()], window_size=(40, 30))
    >>> dim = scene.replace(lights=[sk.AmbientLight("white", 1.0), sk.Headlight(intensity=0.9)])
    >>> shot, pred = (sk.to_levels(sk.render(s, "phong", model="vtk")) for s in (dim, scene))
    >>> best = explain_difference(scene, ("phong",), shot, pred, np.ones((30, 40), bool))[0]
    >>> best.name, round(best.factor, 2)
    ('the diffuse term of light 1 (Headlight)', 0.9)
    """
    # channels clamped at 0 or 255 on either side carry no term linearly: fit the others
    unclamped = where[..., None] & (screenshot > 0) & (screenshot < 255) & (prediction > 0) & (prediction < 255)
    difference = (screenshot.astype(np.float64) - prediction.astype(np.float64))[unclamped] / 255.0
    energy = float(difference @ difference)
    if energy == 0.0:
        return []
    named = [(name, image[unclamped]) for name, image in _term_images(scene, shadings)]
    terms = []
    for name, t in named:
        norm = float(t @ t)
        if norm > 0.0:
            dot = float(difference @ t)
            terms.append(Term(name, min(dot * dot / (norm * energy), 1.0), 1.0 + dot / norm))
    return sorted(terms, key=lambda term: -term.share)


def worst_pixels(difference: np.ndarray, where: np.ndarray, limit: float) -> str:
    """Where the differences above ``limit`` lie: their count, largest value and bounding box (row 0 at the top).

    Examples
    --------
    >>> d = np.zeros((4, 5)); d[1, 2] = 9; d[2, 3] = 4
    >>> worst_pixels(d, np.ones((4, 5), bool), 1.0)
    '2 pixels differ by more than 1 level (up to 9) in x 2..3, y 1..2 (row 0 at the top)'
    """
    bad = where & (difference > limit)
    if not bad.any():
        return f"no pixel differs by more than {limit:g} level{'s' if limit != 1 else ''}"
    rows, cols = np.nonzero(bad)
    return (
        f"{int(bad.sum())} pixels differ by more than {limit:g} level{'s' if limit != 1 else ''} "
        f"(up to {float(difference[bad].max()):g}) in x {cols.min()}..{cols.max()}, y {rows.min()}..{rows.max()} "
        "(row 0 at the top)"
    )
