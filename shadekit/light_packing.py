"""Lights as the renderers take them: the ambient sum, the area-light expansion and the packed arrays.

Both shadekit's reflection kernel and VTK's pipeline (:mod:`shadekit.vtk_bridge`) read
a list of lights the same way: the ambient lights add up to one radiance ``L_a``
(:func:`ambient_radiance`), and every other light shines from a place or a direction,
an area light as its point-light samples (:func:`direct_lights`). :func:`pack_lights`
then places those in the world and packs them into the flat arrays of
:class:`PackedLights` that the compiled kernel reads.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from .camera import Camera
from .lights import AmbientLight, AreaLight, Headlight, Light, SpotLight, validate_lights

#: ``PackedLights.cos_cone`` of a light without a cone (no cosine is below -1).
NO_CONE = -2.0


class PackedLights(NamedTuple):
    """Lights in world coordinates as flat arrays, the form the kernels read.

    ``positional[k]`` is 0 for a directional light (``direction`` is the way it
    travels) and 1 for a point or spot light (``direction`` is the spot axis);
    ``cos_cone[k]`` is -2 where there is no cone. ``ambient`` is the summed L_a.
    ``headlight_only`` is true when VTK would take its single-headlight shortcut.
    """

    positional: np.ndarray
    position: np.ndarray
    direction: np.ndarray
    radiance: np.ndarray
    attenuation: np.ndarray
    cos_cone: np.ndarray
    exponent: np.ndarray
    ambient: np.ndarray
    headlight_only: bool


def ambient_radiance(lights: Sequence[Light] | Light) -> np.ndarray:
    """Sum the radiance ``L_a`` (RGB) of the ambient lights among ``lights``.

    Examples
    --------
    >>> import shadekit as sk
    >>> ambient_radiance([sk.AmbientLight(intensity=0.25), sk.Headlight(), sk.AmbientLight((1, 0, 0), 0.5)])
    array([0.75, 0.25, 0.25])
    """
    total = np.zeros(3)
    with np.errstate(over="ignore"):  # a sum beyond float64 saturates at its largest value
        for light in validate_lights(lights):
            if isinstance(light, AmbientLight):
                total += light.radiance
    return np.minimum(total, np.finfo(np.float64).max)


def direct_lights(lights: Sequence[Light] | Light) -> list[Light]:
    """List the lights that shine from a place or a direction: ambient lights left out, area lights as their samples.

    Each :class:`~shadekit.AreaLight` becomes its :meth:`~shadekit.AreaLight.sample`
    point lights, in place; the other lights stay as they are, in order.

    Examples
    --------
    >>> import shadekit as sk
    >>> area = sk.AreaLight(samples=(1, 2))
    >>> [type(lt).__name__ for lt in direct_lights([sk.AmbientLight(), area, sk.Headlight()])]
    ['PointLight', 'PointLight', 'Headlight']
    """
    out: list[Light] = []
    for light in validate_lights(lights):
        if isinstance(light, AreaLight):
            out.extend(light.sample())
        elif not isinstance(light, AmbientLight):
            out.append(light)
    return out


def direct_light_count(lights: Sequence[Light] | Light) -> int:
    """Count the lights :func:`direct_lights` lists (an area light counts its samples), without making them.

    Examples
    --------
    >>> import shadekit as sk
    >>> direct_light_count([sk.AmbientLight(), sk.AreaLight(samples=(3, 4)), sk.Headlight()])
    13
    """
    return sum(
        lt.samples[0] * lt.samples[1] if isinstance(lt, AreaLight) else 1
        for lt in validate_lights(lights)
        if not isinstance(lt, AmbientLight)
    )


def pack_lights(lights: Sequence[Light] | Light, camera: Camera | None = None) -> PackedLights:
    """Place every light in the world and pack them into :class:`PackedLights`.

    Area lights become their point-light samples; camera lights and headlights are
    placed with ``camera``.

    Examples
    --------
    >>> import shadekit as sk
    >>> packed = sk.pack_lights([sk.AmbientLight(intensity=0.5), sk.DirectionalLight((0, 0, -1))])
    >>> packed.ambient, packed.positional
    (array([0.5, 0.5, 0.5]), array([0], dtype=int8))
    """
    lights = validate_lights(lights)
    active = [lt for lt in lights if not isinstance(lt, AmbientLight)]  # VTK counts zero-intensity lights too
    headlight_only = len(active) == 1 and isinstance(active[0], Headlight)
    rows: list[tuple] = []
    for light in direct_lights(lights):
        lt: Any = light.in_world(camera)  # a DirectionalLight, PointLight or SpotLight in world coordinates
        radiance = tuple(c * lt.intensity for c in lt.color)
        if hasattr(lt, "position"):
            is_spot = isinstance(lt, SpotLight)
            rows.append(
                (
                    1,
                    lt.position,
                    lt.direction if is_spot else (0.0, 0.0, -1.0),
                    radiance,
                    lt.attenuation,
                    np.cos(np.radians(lt.cone_angle)) if is_spot else NO_CONE,
                    lt.exponent if is_spot else 0.0,
                )
            )
        else:
            rows.append((0, (0.0, 0.0, 0.0), lt.direction, radiance, (1.0, 0.0, 0.0), NO_CONE, 0.0))
    cols = list(zip(*rows)) if rows else [()] * 7
    as3 = lambda c: np.array(c, dtype=np.float64).reshape(-1, 3)  # noqa: E731
    return PackedLights(
        positional=np.array(cols[0], dtype=np.int8),
        position=as3(cols[1]),
        direction=as3(cols[2]),
        radiance=as3(cols[3]),
        attenuation=as3(cols[4]),
        cos_cone=np.array(cols[5], dtype=np.float64),
        exponent=np.array(cols[6], dtype=np.float64),
        ambient=ambient_radiance(lights),
        headlight_only=headlight_only,
    )
