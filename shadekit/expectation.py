"""What a plotter's lighting should be: lights and materials that replace the plotter's own in a prediction.

:func:`shadekit.testing.assert_lighting_matches` predicts a plotter's screenshot from an
expectation instead of the plotter's own settings; the geometry, the normals VTK renders
with, the colours from scalars, the camera and the window always come from the plotter.
:func:`expectation` reads what a test states, :func:`expected_scene` applies it.

An expected Scene states its ambient light as shadekit does: ``AmbientLight((1, 1, 1), 1.0)``
is what VTK's ambient term amounts to (VTK adds ``ambient * ambient_color`` whatever its
lights), and :meth:`Scene.from_plotter <shadekit.Scene.from_plotter>` puts it first.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np

from . import _validate as v
from .errors import ValidationError
from .lights import Light, validate_lights
from .material import Material
from .scene import Scene


class Expectation(NamedTuple):
    """Lights and/or materials a prediction uses instead of the plotter's (``None``: the plotter's own)."""

    lights: tuple[Light, ...] | None
    materials: tuple[Material, ...] | None  # one for every mesh, or one per mesh


def _materials(value: Any) -> tuple[Material, ...]:
    items = (value,) if isinstance(value, Material) else tuple(value)
    if not items or not all(isinstance(m, Material) for m in items):
        raise ValidationError(
            f"expected materials must be a shadekit Material or a sequence of them, got {v.short(value)}"
        )
    return items


def expectation(expected: Any) -> Expectation:
    """Read what a test expects: a Scene, lights, materials, or a mapping with ``"lights"`` and/or ``"materials"``.

    A Scene gives its lights and its meshes' materials; a Light or a sequence of lights
    gives lights; a Material or a sequence of them gives materials (one for every mesh, or
    one per mesh, in the plotter's order).

    Examples
    --------
    >>> import shadekit as sk
    >>> exp = expectation([sk.AmbientLight("white", 1.0), sk.Headlight()])
    >>> len(exp.lights), exp.materials
    (2, None)
    >>> expectation({"materials": sk.Material(specular=0.5)}).materials[0].specular
    0.5
    """
    if isinstance(expected, Scene):
        return Expectation(tuple(expected.lights), tuple(actor.material for actor in expected.actors))
    if isinstance(expected, Mapping):
        unknown = set(expected) - {"lights", "materials"}
        if unknown or not expected:
            raise ValidationError(
                f"an expected mapping holds 'lights' and/or 'materials', got keys {sorted(map(str, expected))}"
            )
        lights = expected.get("lights")
        materials = expected.get("materials")
        return Expectation(
            None if lights is None else validate_lights(lights), None if materials is None else _materials(materials)
        )
    if isinstance(expected, Material) or (
        isinstance(expected, Sequence) and expected and all(isinstance(m, Material) for m in expected)
    ):
        return Expectation(None, _materials(expected))
    try:
        return Expectation(validate_lights(expected), None)
    except ValidationError:
        raise ValidationError(
            "expected must be a shadekit Scene, lights, materials, or a mapping of 'lights' and/or 'materials'; "
            f"got {v.short(expected)}"
        ) from None


def expected_scene(scene: Scene, expected: Expectation) -> Scene:
    """``scene`` (read from a plotter) with the expected lights and materials in place of its own.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), lights=[sk.Headlight()])
    >>> new = expected_scene(scene, expectation(sk.Material(specular=0.3)))
    >>> new.actors[0].material.specular, new.lights == scene.lights
    (0.3, True)
    """
    materials = expected.materials
    if materials is not None and len(materials) not in (1, len(scene.actors)):
        raise ValidationError(
            f"expected {len(materials)} materials for a renderer of {len(scene.actors)} meshes: give one for all, "
            "or one per mesh"
        )
    actors = scene.actors
    if materials is not None:
        per_mesh = materials * len(actors) if len(materials) == 1 else materials
        actors = tuple(dataclasses.replace(actor, material=m) for actor, m in zip(actors, per_mesh))
    return scene.replace(mesh=actors, lights=scene.lights if expected.lights is None else expected.lights)


def _fields(item: Any) -> dict[str, Any]:
    return {f.name: getattr(item, f.name) for f in dataclasses.fields(item)}


def _differs(a: Any, b: Any) -> bool:
    if a is None or b is None:
        return (a is None) != (b is None)
    try:
        return not np.allclose(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64), rtol=1e-9, atol=1e-12)
    except (TypeError, ValueError):
        return a != b


def _short(value: Any) -> str:
    if isinstance(value, tuple):
        return "(" + ", ".join(f"{x:.4g}" if isinstance(x, float) else str(x) for x in value) + ")"
    return f"{value:.4g}" if isinstance(value, float) else repr(value)


def settings_differences(own: Scene, expected: Scene) -> list[str]:
    """Say how the expected lights and materials differ from the plotter's own, setting by setting.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> own = sk.Scene(pv.Sphere(), lights=[sk.Headlight(intensity=0.8)])
    >>> settings_differences(own, own.replace(lights=[sk.Headlight(intensity=0.76)]))
    ['light 0 (Headlight): intensity 0.8 in the plotter, 0.76 expected']
    """
    out = []
    if len(own.lights) != len(expected.lights):
        out.append(f"the plotter has {len(own.lights)} lights, {len(expected.lights)} are expected")
    for k, (a, b) in enumerate(zip(own.lights, expected.lights)):
        if type(a) is not type(b):
            out.append(f"light {k}: a {type(a).__name__} in the plotter, a {type(b).__name__} expected")
            continue
        fa, fb = _fields(a), _fields(b)
        out += [
            f"light {k} ({type(a).__name__}): {name} {_short(fa[name])} in the plotter, {_short(fb[name])} expected"
            for name in fa
            if _differs(fa[name], fb[name])
        ]
    for k, (a, b) in enumerate(zip(own.actors, expected.actors)):
        fa, fb = _fields(a.material), _fields(b.material)
        out += [
            f"mesh {k}: material {name} {_short(fa[name])} in the plotter, {_short(fb[name])} expected"
            for name in fa
            if _differs(fa[name], fb[name])
        ]
    return out
