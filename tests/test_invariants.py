"""Invariants of the reflection model and the rasterizer, property-based (hypothesis).

Every property runs over 200 generated cases (:data:`PROPERTY`): derandomized and without
an example database, so every run (CI included) draws the same cases and a failure
reproduces. Hypothesis chooses the structure of a case (which lights, which model, how
the eye is given, special values such as a zero intensity); the numbers come from a
numpy generator seeded by hypothesis, which keeps a case cheap to draw.

==============================================  ================================================
property                                        compared
==============================================  ================================================
linear in light intensity                       to rounding (:data:`ROUNDING`)
linear in each coefficient k_a, k_d, k_s        that term to rounding, the others bit for bit
superposition over lights, ambient once         to rounding; the ambient bit for bit
order of lights irrelevant                      to rounding, not bit for bit (see the test)
a light behind the surface adds nothing         bit for bit
rigid motion of scene, lights and camera        :data:`IMAGE_ATOL`, away from edges
uniform scale under directional lights          :data:`IMAGE_ATOL`, away from edges
"phong" equals "vtk" where they agree           bit for bit; elsewhere within VTK's floor
Gouraud equals Phong on a plane                 :data:`PLANE_ATOL`, every pixel
flat shading constant over each polygon         bit for bit, and equal to ``shade_cells``
each pixel of a closed mesh covered once        exact counts
no NaN, no infinity for finite input            exact
==============================================  ================================================

"To rounding" is ``rtol=1e-12``: both sides are sums of the same non-negative products
taken in another order, or with another factor rounded first; each such rewrite moves a
value by a few ulp per light (float64 ulp 2.2e-16, at most about 20 lights here), far
below 1e-12, itself far below one 8-bit level (1/255).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache
from typing import Any

import numpy as np
import pytest
import pyvista as pv
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

import shadekit as sk
from shadekit.reflection import VTK_SPECULAR_FLOOR

#: 200 cases per property, the same cases every run (no randomness, no database).
PROPERTY = settings(
    max_examples=200, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.too_slow]
)
#: Agreement to rounding (see the module docstring); ``atol`` only absorbs subnormal results.
ROUNDING = {"rtol": 1e-12, "atol": 1e-300}
#: Images that must agree away from edges: each pixel's world position and normal come
#: from float64 clip coordinates and point normals that a rotation, translation or scale
#: moves by a few ulp of the coordinates; measured: at most 3e-15 over 200 cases.
IMAGE_ATOL = 1e-12
#: Gouraud and Phong on a plane: the same colour everywhere, interpolated (weights summing
#: to 1 within an ulp) or evaluated with normals that differ by the rounding of a rotated
#: float64 plane (~1e-16; pymeshlab's point normals included).
PLANE_ATOL = 1e-12
TERMS = ("ambient", "diffuse", "specular", "total")
WINDOW = (64, 48)
#: Lights with a place or a direction in the world (they move with the scene) ...
WORLD_KINDS = ("directional", "point", "spot", "area")
#: ... and those that follow the camera.
CAMERA_KINDS = ("headlight", "camera directional", "camera point", "camera spot")
ALL_KINDS = WORLD_KINDS + CAMERA_KINDS
SEEDS = st.integers(0, 2**32 - 1)


# -- building blocks: random lights, materials and cameras from a seeded generator ------------------------------


def _unit(vector: Any) -> np.ndarray:
    vector = np.asarray(vector, dtype=np.float64)
    return vector / np.linalg.norm(vector, axis=-1, keepdims=True)


def _direction(rng: np.random.Generator) -> tuple[float, float, float]:
    """A random unit vector."""
    return tuple(_unit(rng.normal(size=3)).tolist())


def _vector(rng: np.random.Generator, radius: float) -> tuple[float, float, float]:
    return tuple(rng.uniform(-radius, radius, 3).tolist())


def _colour(rng: np.random.Generator) -> tuple[float, float, float]:
    """An RGB colour; one in eight is black, one in eight white."""
    pick = rng.random()
    return (0.0, 0.0, 0.0) if pick < 0.125 else (1.0, 1.0, 1.0) if pick < 0.25 else tuple(rng.random(3).tolist())


def _intensity(rng: np.random.Generator) -> float:
    """An intensity in [0, 3]; one in ten is exactly 0."""
    return 0.0 if rng.random() < 0.1 else float(rng.uniform(0, 3))


def _attenuation(rng: np.random.Generator) -> tuple[float, float, float]:
    return (float(rng.uniform(0.1, 1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1)))


def make_light(rng: np.random.Generator, kind: str) -> sk.Light:
    """One light of ``kind``: ``"ambient"`` or one of :data:`ALL_KINDS`."""
    colour, intensity = _colour(rng), _intensity(rng)
    frame = "camera" if kind.startswith("camera ") else "world"
    kind = kind.removeprefix("camera ")
    if kind == "ambient":
        return sk.AmbientLight(colour, intensity)
    if kind == "headlight":
        return sk.Headlight(colour, intensity)
    if kind == "directional":
        return sk.DirectionalLight(_direction(rng), colour, intensity, frame)
    position = _vector(rng, 2.0 if frame == "camera" else 4.0)
    if kind == "point":
        return sk.PointLight(position, _attenuation(rng), colour, intensity, frame)
    if kind == "spot":
        aim = tuple(np.add(position, _direction(rng)).tolist())
        return sk.SpotLight(
            position,
            aim,
            float(rng.uniform(1, 89)),
            float(rng.choice([0.0, 1.0, rng.uniform(0, 8)])),
            _attenuation(rng),
            colour,
            intensity,
            frame,
        )
    edge1, edge2 = _vector(rng, 1.0), _vector(rng, 1.0)
    samples = (int(rng.integers(1, 4)), int(rng.integers(1, 4)))
    return sk.AreaLight(position, edge1, edge2, samples, _attenuation(rng), colour, intensity)


def make_material(rng: np.random.Generator, specular: bool = True) -> sk.Material:
    """Any material: scalar or per-channel coefficients (in [0, 1.5]), its own ambient colour or not."""

    def coefficient() -> float | tuple[float, ...]:
        return float(rng.uniform(0, 1.5)) if rng.random() < 0.5 else tuple(rng.uniform(0, 1.5, 3).tolist())

    power = float(rng.integers(1, 101)) if rng.random() < 0.5 else float(rng.uniform(0.5, 100))
    return sk.Material(
        color=_colour(rng),
        ambient=coefficient(),
        diffuse=coefficient(),
        specular=coefficient() if specular else 0.0,
        specular_color=_colour(rng),
        specular_power=power,
        ambient_color=_colour(rng) if rng.random() < 0.3 else None,
    )


def make_camera(
    rng: np.random.Generator, parallel: bool | None = None, direction: Any = None, target: Any = (0.0, 0.0, 0.0)
) -> sk.Camera:
    """A camera 3 to 8 away from near ``target``, looking along ``direction`` (random when ``None``).

    Its clipping range, (distance - 2, distance + 2), holds everything within 1.8 of the target.
    """
    look = np.asarray(_direction(rng) if direction is None else direction)
    up = np.asarray(_direction(rng))
    while abs(float(look @ up)) > 0.95:
        up = np.asarray(_direction(rng))
    dist = float(rng.uniform(3, 8))
    focal = np.add(target, rng.uniform(-0.2, 0.2, 3))
    return sk.Camera(
        position=tuple(focal - dist * look),
        focal_point=tuple(focal),
        view_up=tuple(up),
        view_angle=float(rng.uniform(15, 60)),
        parallel_projection=bool(rng.integers(2)) if parallel is None else parallel,
        parallel_scale=float(rng.uniform(0.8, 2.0)),
        clipping_range=(dist - 2.0, dist + 2.0),
    )


def _needs_camera(lights: list[sk.Light]) -> bool:
    return any(isinstance(lt, sk.Headlight) or getattr(lt, "frame", "world") == "camera" for lt in lights)


def _random_points(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` points in a cube of side 3 around the origin and unit normals."""
    return rng.uniform(-1.5, 1.5, (n, 3)), _unit(rng.normal(size=(n, 3)))


@dataclass(frozen=True)
class Case:
    """Surface points lit by lights: the arguments of :func:`sk.illuminate`."""

    points: np.ndarray
    normals: np.ndarray
    eye: Any
    parallel: bool
    lights: list[sk.Light]
    material: sk.Material
    model: str

    def run(
        self, lights: list[sk.Light] | None = None, material: sk.Material | None = None, model: str | None = None
    ) -> sk.Illumination:
        """``sk.illuminate`` of this case, unclamped, with some of its arguments replaced."""
        return sk.illuminate(
            self.points,
            self.normals,
            self.eye,
            self.lights if lights is None else lights,
            self.material if material is None else material,
            self.model if model is None else model,
            parallel=self.parallel,
            clamp=False,
        )


@st.composite
def light_lists(
    draw: Any, kinds: tuple[str, ...], rng: np.random.Generator, min_direct: int = 0, max_direct: int = 4
) -> list[sk.Light]:
    """``min_direct`` to ``max_direct`` lights of ``kinds`` and up to two ambient lights, in any order."""
    chosen = draw(st.lists(st.sampled_from(kinds), min_size=min_direct, max_size=max_direct))
    chosen += ["ambient"] * draw(st.integers(0, 2))
    return [make_light(rng, kind) for kind in draw(st.permutations(chosen))]


@st.composite
def eyes(draw: Any, lights: list[sk.Light], rng: np.random.Generator, parallel_camera: bool = True) -> tuple[Any, bool]:
    """``(eye, parallel)``: a Camera (parallel too, with ``parallel_camera``), an eye point or a view direction."""
    form = draw(st.sampled_from(["camera"] if _needs_camera(lights) else ["camera", "point", "direction"]))
    if form == "camera":
        return make_camera(rng, None if parallel_camera else False), False
    if form == "point":
        return _vector(rng, 8.0), False
    return _direction(rng), True


@st.composite
def cases(draw: Any, min_direct: int = 0, headlight_in_vtk: bool = True) -> Case:
    """1 to 200 random points and unit normals, any lights, any material, an eye and a model."""
    rng = np.random.default_rng(draw(SEEDS))
    model = draw(st.sampled_from(sk.MODELS))
    kinds = tuple(k for k in ALL_KINDS if headlight_in_vtk or model != "vtk" or k != "headlight")
    lights = draw(light_lists(kinds, rng, min_direct))
    eye, parallel = draw(eyes(lights, rng))
    points, normals = _random_points(rng, draw(st.integers(1, 200)))
    return Case(points, normals, eye, parallel, lights, make_material(rng), model)


def _assert_terms_close(actual: sk.Illumination, expected: dict[str, np.ndarray]) -> None:
    """Each named term of ``actual`` equals ``expected`` to rounding."""
    for name, value in expected.items():
        np.testing.assert_allclose(getattr(actual, name), value, err_msg=name, **ROUNDING)


# -- the reflection model --------------------------------------------------------------------------------------

SCALES = st.one_of(st.floats(0, 50, allow_nan=False), st.sampled_from([0.0, 0.5, 2.0]))


@PROPERTY
@given(case=cases(min_direct=1), t=SCALES)
def test_linear_in_light_intensity(case, t):
    """Every light's intensity times t: every term, and the unclamped total, times t.

    At least one direct light, because with none the ``"vtk"`` model draws unlit,
    ``I_d = k_d * color`` (departure 7 of docs/vtk_departures.md), which no light scales.
    """
    scaled = [replace(light, intensity=light.intensity * t) for light in case.lights]
    base = case.run()
    _assert_terms_close(case.run(lights=scaled), {name: t * getattr(base, name) for name in TERMS})


@pytest.mark.parametrize("term", ["ambient", "diffuse", "specular"])
@PROPERTY
@given(case=cases(), t=SCALES)
def test_linear_in_each_coefficient(term, case, t):
    """k_a, k_d or k_s times t: that term times t, the other two unchanged bit for bit, the total their sum."""
    k = getattr(case.material, term)
    scaled = replace(case.material, **{term: tuple(np.multiply(k, t).tolist()) if isinstance(k, tuple) else k * t})
    base, out = case.run(), case.run(material=scaled)
    _assert_terms_close(out, {term: t * getattr(base, term)})
    for other in {"ambient", "diffuse", "specular"} - {term}:
        assert np.array_equal(getattr(out, other), getattr(base, other)), other
    # the unclamped total is the sum of the terms it reports (within the rounding of a fused multiply-add)
    np.testing.assert_allclose(out.total, out.ambient + out.diffuse + out.specular, rtol=1e-15, atol=0)


@PROPERTY
@given(case=cases(min_direct=1, headlight_in_vtk=False))
def test_superposition_over_lights(case):
    """The diffuse and specular terms of several lights are the sums of each light's alone; the ambient counted once.

    No headlight in the ``"vtk"`` model: a lone headlight takes VTK's shortcut formula
    (departure 5), which the same headlight among other lights does not; and at least one
    direct light, as the ``"vtk"`` model without any draws unlit (departure 7).
    """
    direct = [lt for lt in case.lights if not isinstance(lt, sk.AmbientLight)]
    ambient_lights = [lt for lt in case.lights if isinstance(lt, sk.AmbientLight)]
    together = case.run()
    alone = [case.run(lights=[light]) for light in direct]
    assert not any(one.ambient.any() for one in alone)  # no ambient light, no ambient term
    ambient = case.run(lights=ambient_lights).ambient
    assert np.array_equal(together.ambient, ambient)  # L_a: the same sum of the same ambient lights
    diffuse = sum((one.diffuse for one in alone), np.zeros_like(ambient))
    specular = sum((one.specular for one in alone), np.zeros_like(ambient))
    _assert_terms_close(together, {"diffuse": diffuse, "specular": specular, "total": ambient + diffuse + specular})


@PROPERTY
@given(case=cases(), data=st.data())
def test_order_of_lights_is_irrelevant(case, data):
    """Any permutation of the lights gives the same result to rounding, but not bit for bit.

    The kernel adds each light's ``df * att * L`` to a running sum, and its fastmath
    ``"contract"`` flag fuses that multiply-add: the first light's product is rounded
    before the add and the others are not, so even two lights in swapped order can
    differ in the last bit (measured: 2.2e-16 on a diffuse term; the numpy reference,
    without fused adds, is bit for bit the same for two lights). The ambient radiance
    is a sum over the ambient lights, also taken in their order.
    """
    shuffled = data.draw(st.permutations(case.lights))
    a, b = case.run(), case.run(lights=shuffled)
    _assert_terms_close(b, {name: getattr(a, name) for name in TERMS})
    near_one = int(np.count_nonzero(np.abs(a.total - 1.0) < 1e-12))  # where rounding decides "above 1"
    assert abs(a.overflow - b.overflow) <= near_one


@st.composite
def lit_from_behind(draw: Any) -> tuple[Case, list[sk.Light]]:
    """Points of a plane with its normal, lit by lights on the side it faces and lights behind it.

    Behind: directional lights travelling along the normal, point and spot lights below
    the plane, area lights parallel to it below, and (except in the ``"vtk"`` model,
    whose lone-headlight shortcut floors ``n.l`` at 1e-6, departure 5) the headlight of
    a camera looking at the plane's back. In front: directional and point lights.
    Returns the case (all lights, the behind ones anywhere among the others, which
    keep their order) and the lights in front alone.
    """
    rng = np.random.default_rng(draw(SEEDS))
    normal = np.asarray(_direction(rng))
    e1 = _unit(np.cross(normal, (1.0, 0.0, 0.0) if abs(normal[0]) < 0.9 else (0.0, 1.0, 0.0)))
    e2 = np.cross(normal, e1)
    centre = rng.uniform(-1, 1, 3)
    uv = rng.uniform(-1, 1, (draw(st.integers(1, 200)), 2))
    points = centre + uv[:, :1] * e1 + uv[:, 1:] * e2
    normals = np.broadcast_to(normal, points.shape).copy()
    model = draw(st.sampled_from(sk.MODELS))

    def place(side: float) -> tuple[float, ...]:  # a point at 0.05 to 3 on the ``side`` of the plane (+1: in front)
        return tuple(centre + rng.uniform(-3, 3) * e1 + rng.uniform(-3, 3) * e2 + side * rng.uniform(0.05, 3) * normal)

    def travel(side: float) -> tuple[float, ...]:  # a direction against (+1) or along (-1) the normal, 3 degrees off
        d = np.asarray(_direction(rng))
        while abs(d @ normal) < 0.05:
            d = np.asarray(_direction(rng))
        return tuple(d if (d @ normal) * side < 0 else d - 2 * (d @ normal) * normal)

    def light(kind: str, side: float) -> sk.Light:
        colour, intensity = _colour(rng), _intensity(rng)
        if kind == "directional":
            return sk.DirectionalLight(travel(side), colour, intensity)
        if kind == "point":
            return sk.PointLight(place(side), _attenuation(rng), colour, intensity)
        if kind == "spot":
            where = place(side)
            return sk.SpotLight(
                where,
                tuple(np.add(where, _direction(rng))),
                float(rng.uniform(1, 89)),
                float(rng.uniform(0, 8)),
                _attenuation(rng),
                colour,
                intensity,
            )
        if kind == "area":  # parallel to the plane: every sample on the same side
            return sk.AreaLight(
                place(side),
                tuple(rng.uniform(0.1, 2) * e1),
                tuple(rng.uniform(0.1, 2) * e2),
                (int(rng.integers(1, 4)), int(rng.integers(1, 4))),
                _attenuation(rng),
                colour,
                intensity,
            )
        return sk.Headlight(colour, intensity)

    behind_kinds = ["directional", "point", "spot", "area"] + ([] if model == "vtk" else ["headlight"])
    behind = [light(kind, -1.0) for kind in draw(st.lists(st.sampled_from(behind_kinds), min_size=1, max_size=4))]
    front = [light(kind, 1.0) for kind in draw(st.lists(st.sampled_from(["directional", "point"]), max_size=3))]
    front += [make_light(rng, "ambient") for _ in range(draw(st.integers(0, 1)))]
    slots = draw(st.lists(st.integers(0, len(front)), min_size=len(behind), max_size=len(behind)))
    both = []
    for j in range(len(front) + 1):
        both += [lt for lt, slot in zip(behind, slots) if slot == j] + front[j : j + 1]
    headlight = any(isinstance(lt, sk.Headlight) for lt in behind)
    camera = make_camera(rng, direction=travel(-1.0) if headlight else None, target=centre)
    return Case(points, normals, camera, False, both, make_material(rng), model), front


@PROPERTY
@given(scene=lit_from_behind())
def test_light_behind_the_surface_adds_nothing(scene):
    """Lights behind the surface add no diffuse and no specular light: the result of the lights in front, bit for bit.

    Their contribution is multiplied by exactly 0 (``sign(df)``; VTK's specular floor
    applies only where ``df > 0``), and adding an exact 0 changes no bit.
    """
    case, front = scene
    out = case.run()
    if any(not isinstance(lt, sk.AmbientLight) for lt in front):
        alone = case.run(lights=front)
        for name in TERMS:
            assert np.array_equal(getattr(out, name), getattr(alone, name)), name
    else:  # nothing lights the side the normals face (and the "vtk" model is not unlit: it has lights)
        assert not out.diffuse.any() and not out.specular.any()
        assert np.array_equal(out.total, out.ambient)


@st.composite
def phong_vtk_cases(draw: Any) -> Case:
    """One light, not a headlight (and ambient lights), seen from a point, along a direction or by a perspective camera.

    Parallel cameras are left out: with one, ``"vtk"`` takes ``v`` towards the camera
    position (departure 6) and ``"phong"`` the direction of projection. Half the
    materials have a specular power below 4, where the floor ``1e-5^alpha`` is large.
    """
    rng = np.random.default_rng(draw(SEEDS))
    kind = draw(st.sampled_from(("directional", "point", "spot", "camera directional", "camera point", "camera spot")))
    lights = [make_light(rng, kind)] + [make_light(rng, "ambient") for _ in range(draw(st.integers(0, 2)))]
    lights = draw(st.permutations(lights))
    eye, parallel = draw(eyes(lights, rng, parallel_camera=False))
    points, normals = _random_points(rng, draw(st.integers(1, 200)))
    material = make_material(rng)
    if draw(st.booleans()):
        material = replace(material, specular_power=float(rng.uniform(0.2, 4)))
    return Case(points, normals, eye, parallel, lights, material, "phong")


@PROPERTY
@given(case=phong_vtk_cases())
def test_phong_equals_vtk_where_they_agree(case):
    """``model="vtk"`` is ``"phong"`` bit for bit wherever VTK's specular floor is not in play.

    With one light that is not a lone headlight (no shortcut, departure 5; not unlit,
    departure 7) and no parallel camera (departure 6), the two differ only in the
    specular base, ``max(1e-5, r.v)`` against ``max(0, r.v)`` (departure 3). Where
    ``r.v`` clears 1e-5 (by a margin for the kernel's rounding), or the point is unlit
    (``l.n < 0``), they agree bit for bit; elsewhere only the specular term differs,
    by at most ``k_s L att 1e-5^alpha`` (``att`` without the spot factor, which is <= 1).
    """
    phong, vtk = case.run(), case.run(model="vtk")
    packed = sk.pack_lights(case.lights, case.eye if isinstance(case.eye, sk.Camera) else None)
    assert packed.positional.shape == (1,)
    if packed.positional[0]:
        to_light = packed.position[0] - case.points
        distance = np.linalg.norm(to_light, axis=1, keepdims=True)
        to_light = to_light / distance
        c, linear, quadratic = packed.attenuation[0]
        att = 1.0 / (c + linear * distance + quadratic * distance**2)
    else:
        to_light, att = np.broadcast_to(-packed.direction[0], case.points.shape), np.ones((len(case.points), 1))
    if case.parallel:
        view = np.broadcast_to(-np.asarray(case.eye), case.points.shape)
    else:
        eye = case.eye.position if isinstance(case.eye, sk.Camera) else case.eye
        view = _unit(np.subtract(eye, case.points))
    ndotl = np.sum(to_light * case.normals, axis=1)
    rv = np.sum((2 * ndotl[:, None] * case.normals - to_light) * view, axis=1)
    same = (rv > VTK_SPECULAR_FLOOR + 1e-9) | (ndotl < -1e-9)
    for name in TERMS:
        assert np.array_equal(getattr(phong, name)[same], getattr(vtk, name)[same]), name
    assert np.array_equal(phong.ambient, vtk.ambient) and np.array_equal(phong.diffuse, vtk.diffuse)
    floor = (
        case.material.per_point().specular * packed.radiance[0] * att * VTK_SPECULAR_FLOOR**case.material.specular_power
    )
    gap = vtk.specular - phong.specular
    assert (gap >= 0).all() and (gap <= floor * (1 + 1e-9) + 1e-300).all()


# -- images: the rasterizer and the shading algorithms ---------------------------------------------------------


@cache
def _mesh(name: str) -> pv.PolyData:
    """A test mesh, built once (so that its Surface, point normals included, is cached too)."""
    if name.isdigit():  # a sphere of this resolution
        return pv.Sphere(radius=1.0, theta_resolution=int(name), phi_resolution=int(name) // 2 + 2)
    if name == "torus":
        return pv.ParametricTorus(ringradius=0.8, crosssectionradius=0.35, u_res=16, v_res=10).clean().triangulate()
    if name == "plane":  # open: seen from behind too
        return pv.Plane(i_size=2.0, j_size=1.5, i_resolution=4, j_resolution=3)
    return {"cube": pv.Cube, "dodecahedron": pv.Dodecahedron, "icosahedron": pv.Icosahedron}[name]()


#: Closed meshes of radius at most 1.15: quads (2 triangles a cell), pentagons (3), triangles; convex or not.
MESHES = ("14", "cube", "dodecahedron", "icosahedron", "torus")


@st.composite
def render_scenes(draw: Any, kinds: tuple[str, ...] = ALL_KINDS) -> sk.Scene:
    """One of :data:`MESHES`, any material, one to three lights of ``kinds`` (and ambient ones), a camera 3-8 away."""
    rng = np.random.default_rng(draw(SEEDS))
    lights = draw(light_lists(kinds, rng, min_direct=1, max_direct=3))
    return sk.Scene(
        _mesh(draw(st.sampled_from(MESHES))), make_material(rng), lights, make_camera(rng), window_size=WINDOW
    )


def _moved_light(light: sk.Light, matrix: np.ndarray, shift: np.ndarray) -> sk.Light:
    """``light`` under ``x -> matrix @ x + shift``; lights that follow the camera or have no place stay."""

    def at(p: Any) -> tuple[float, ...]:
        return tuple(matrix @ np.asarray(p) + shift)

    def along(d: Any) -> tuple[float, ...]:
        return tuple(matrix @ np.asarray(d))

    if isinstance(light, (sk.AmbientLight, sk.Headlight)) or getattr(light, "frame", "world") == "camera":
        return light
    if isinstance(light, sk.DirectionalLight):
        return replace(light, direction=along(light.direction))
    if isinstance(light, sk.SpotLight):
        return replace(light, position=at(light.position), focal_point=at(light.focal_point))
    if isinstance(light, sk.PointLight):
        return replace(light, position=at(light.position))
    return replace(light, center=at(light.center), edge1=along(light.edge1), edge2=along(light.edge2))


def _moved_scene(scene: sk.Scene, rotation: np.ndarray, shift: np.ndarray, scale: float = 1.0) -> sk.Scene:
    """The scene under ``x -> scale * rotation @ x + shift``: mesh, world lights and camera (clipping range too)."""
    matrix = scale * rotation
    (actor,) = scene.actors
    mesh = actor.mesh.copy()
    mesh.points = np.asarray(actor.mesh.points, dtype=np.float64) @ matrix.T + shift
    cam = scene.camera
    camera = replace(
        cam,
        position=tuple(matrix @ np.asarray(cam.position) + shift),
        focal_point=tuple(matrix @ np.asarray(cam.focal_point) + shift),
        view_up=tuple(rotation @ np.asarray(cam.view_up)),
        parallel_scale=cam.parallel_scale * scale,
        clipping_range=tuple(scale * np.asarray(cam.clipping_range)),
    )
    return scene.replace(
        mesh=mesh,
        material=actor.material,
        camera=camera,
        lights=[_moved_light(lt, matrix, shift) for lt in scene.lights],
    )


def _rotation(rng: np.random.Generator) -> np.ndarray:
    """A uniformly random rotation (from a unit quaternion)."""
    w, x, y, z = _unit(rng.normal(size=4))
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _interior(ids: np.ndarray) -> np.ndarray:
    """(H, W) bool: pixels whose 3x3 neighbourhood (inside the image) one and the same triangle covers."""
    h, w = ids.shape
    out = np.zeros((h, w), bool)
    centre = ids[1:-1, 1:-1]
    same = centre >= 0
    for dy in range(3):
        for dx in range(3):
            same &= ids[dy : dy + h - 2, dx : dx + w - 2] == centre
    out[1:-1, 1:-1] = same
    return out


def _assert_same_image_away_from_edges(a: sk.RenderedImage, b: sk.RenderedImage) -> None:
    """Two renders of one scene, moved: the same colours wherever the same triangle covers a pixel's 3x3 neighbourhood.

    Coverage is decided on float32 vertex positions snapped to 1/256 pixel (as
    llvmpipe does): moving the scene changes their rounding, so a pixel centre within a
    rounding of an edge may go to the neighbouring triangle (or the background) in one
    render and not in the other. Its 3x3 neighbourhood then holds two triangles (or a
    triangle and the background) in that render, and the pixel is left out, with its
    neighbours. Inside a triangle the barycentric weights come from float64 clip
    coordinates, and the colours agree to :data:`IMAGE_ATOL`; the background agrees bit
    for bit. Pixels that change triangle must be rare: at most 2, or 1 % of the covered
    ones (measured: 1 pixel in 200 cases of about 300 covered pixels each).
    """
    ta, tb = a.gbuffer.triangle, b.gbuffer.triangle
    inner = _interior(ta) & _interior(tb) & (ta == tb)
    np.testing.assert_allclose(a[inner], b[inner], rtol=0, atol=IMAGE_ATOL)
    background = (ta < 0) & (tb < 0)
    assert np.array_equal(a[background], b[background])
    assert np.count_nonzero(ta != tb) <= max(2, np.count_nonzero(ta >= 0) // 100)


@pytest.mark.slow
@PROPERTY
@given(scene=render_scenes(), seed=SEEDS, shading=st.sampled_from(sk.SHADINGS), model=st.sampled_from(sk.MODELS))
def test_rigid_motion_leaves_the_image_unchanged(scene, seed, shading, model):
    """Rotate and translate the mesh, the world lights and the camera together: the same image away from edges.

    Camera lights and headlights follow the camera, ambient light has no place: they
    stay as they are. The clipping range is the camera's own (not fitted to the bounds).
    """
    rng = np.random.default_rng(seed)
    moved = _moved_scene(scene, _rotation(rng), rng.uniform(-5, 5, 3))
    _assert_same_image_away_from_edges(sk.render(scene, shading, model), sk.render(moved, shading, model))


@pytest.mark.slow
@PROPERTY
@given(
    scene=render_scenes(kinds=("directional", "headlight", "camera directional")),
    seed=SEEDS,
    scale=st.one_of(st.floats(0.01, 100), st.sampled_from([0.5, 2.0, 1024.0])),
    shading=st.sampled_from(sk.SHADINGS),
    model=st.sampled_from(sk.MODELS),
)
def test_uniform_scale_leaves_directional_light_images_unchanged(scene, seed, scale, shading, model):
    """Scale mesh and camera (position, focal point, clipping range, parallel scale): the same image away from edges.

    Under directional lights alone (in the world, in the camera frame, headlights: none
    has a distance to attenuate with) normals, light and view directions are unchanged.
    The scene is rotated about the origin as well, so that the scale acts on every axis
    of the camera's frame.
    """
    moved = _moved_scene(scene, _rotation(np.random.default_rng(seed)), np.zeros(3), scale)
    _assert_same_image_away_from_edges(sk.render(scene, shading, model), sk.render(moved, shading, model))


@st.composite
def planes(draw: Any, parallel: bool | None, specular: bool, models: tuple[str, ...]) -> tuple[sk.Scene, str]:
    """A plane of 4 x 3 quads (float64, flat to rounding) in any place, under directional lights, seen from either side.

    ``pv.Plane`` in another direction than z has float32 points off the plane by ~1e-8,
    and normals that vary by as much; so the plane is made in the xy plane, where
    z = 0 exactly, and rotated in float64.
    """
    rng = np.random.default_rng(draw(SEEDS))
    flat = pv.Plane(i_size=rng.uniform(0.5, 2.5), j_size=rng.uniform(0.5, 2.5), i_resolution=4, j_resolution=3)
    rotation = _rotation(rng)
    mesh = pv.PolyData(np.asarray(flat.points, dtype=np.float64) @ rotation.T + rng.uniform(-0.3, 0.3, 3), flat.faces)
    normal = rotation[:, 2]
    look = np.asarray(_direction(rng))
    while abs(look @ normal) < 0.2:  # not edge-on
        look = np.asarray(_direction(rng))
    lights = draw(light_lists(("directional", "headlight", "camera directional"), rng, min_direct=1, max_direct=3))
    scene = sk.Scene(mesh, make_material(rng, specular), lights, make_camera(rng, parallel, look), window_size=(32, 24))
    return scene, draw(st.sampled_from(models))


@pytest.mark.slow
@pytest.mark.parametrize("view", ["parallel projection", "ambient and diffuse only"])
@PROPERTY
@given(data=st.data())
def test_gouraud_equals_phong_on_a_plane_under_directional_lights(view, data):
    """On a plane lit by directional lights, Gouraud's interpolated vertex colours are Phong's per-pixel colours.

    ``n`` and ``l`` are the same all over the plane; so is the view vector in the
    lecture's parallel projection (models ``"phong"`` and ``"blinn-phong"``; not
    ``"vtk"``, which takes ``v`` towards the camera position, departure 6). In perspective,
    or in the ``"vtk"`` model, ``v`` varies and so does the specular term, which Gouraud
    interpolates and Phong evaluates: there the plane has ``k_s = 0``. Every covered pixel
    is compared, front and back faces, to :data:`PLANE_ATOL`.
    """
    if view == "parallel projection":
        scene, model = data.draw(planes(parallel=True, specular=True, models=("phong", "blinn-phong")))
    else:
        scene, model = data.draw(planes(parallel=None, specular=False, models=sk.MODELS))
    gouraud, phong = sk.render(scene, "gouraud", model), sk.render(scene, "phong", model)
    assert np.array_equal(gouraud.gbuffer.triangle, phong.gbuffer.triangle)
    np.testing.assert_allclose(gouraud, phong, rtol=0, atol=PLANE_ATOL)


@st.composite
def flat_scenes(draw: Any) -> sk.Scene:
    """One of :data:`MESHES` or the open plane, plain or coloured by point or cell scalars, in any light."""
    rng = np.random.default_rng(draw(SEEDS))
    mesh = _mesh(draw(st.sampled_from((*MESHES, "plane"))))
    colouring = draw(st.sampled_from(["none", "point", "cell"]))
    scalars = {"none": None, "point": np.asarray(mesh.points)[:, 0], "cell": rng.random(mesh.n_cells)}[colouring]
    preference = "cell" if colouring == "cell" else "point"
    actor = sk.MeshActor(mesh, make_material(rng), scalars=scalars, preference=preference)
    return sk.Scene(
        actor,
        lights=draw(light_lists(ALL_KINDS, rng, min_direct=1, max_direct=3)),
        camera=make_camera(rng),
        window_size=WINDOW,
    )


@pytest.mark.slow
@PROPERTY
@given(scene=flat_scenes(), model=st.sampled_from(["phong", "blinn-phong"]))
def test_flat_shading_is_constant_over_each_polygon(scene, model):
    """Flat shading gives all pixels of a polygon (seen from one side) one colour, bit for bit: ``shade_cells``'s.

    The lecture's flat shading evaluates the model once per polygon, at its centroid;
    not the ``"vtk"`` model, which lights flat polygons per fragment (departure 9). The
    key is the G-buffer's cell id (a polygon of several triangles is one cell) and the
    side (a back face is lit with the normal flipped, which ``shade_cells`` does not do).
    """
    image = sk.render(scene, "flat", model)
    gb = image.gbuffer
    cell, front, colours = gb.cell[gb.mask], gb.front_facing[gb.mask], np.asarray(image)[gb.mask]
    _, first, group = np.unique(2 * cell + ~front, return_index=True, return_inverse=True)
    assert np.array_equal(colours, colours[first][group])  # each pixel has its polygon's first pixel's colour
    shaded = sk.shade_cells(scene, model)[0].cell_data["shade_rgb"]
    assert np.array_equal(colours[front], shaded[cell[front]])


CONVEX = ("3", "5", "8", "14", "40", "cube", "dodecahedron", "icosahedron")


def _hull_distance(xy: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """Signed distance of ``pixels`` to the boundary of the convex hull of the points ``xy`` (positive inside)."""
    points = sorted(set(map(tuple, xy.tolist())))

    def chain(ordered: list) -> list:  # one half of Andrew's monotone chain, counter-clockwise
        out: list = []
        for p in ordered:
            while (
                len(out) >= 2
                and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1]) - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0]))
                <= 0
            ):
                out.pop()
            out.append(p)
        return out[:-1]

    hull = np.array(chain(points) + chain(points[::-1]))
    edge = np.roll(hull, -1, axis=0) - hull
    rel = pixels[:, None, :] - hull[None]
    cross = edge[None, :, 0] * rel[..., 1] - edge[None, :, 1] * rel[..., 0]  # > 0 left of an edge: inside
    return (cross / np.linalg.norm(edge, axis=1)).min(axis=1)


@st.composite
def coverage_scenes(draw: Any) -> tuple[sk.Scene, str]:
    """A closed mesh seen from outside, in part off-screen at times, in a window of 16..64 x 12..48 pixels.

    The camera looks at a point within 0.6 of the mesh's centre from 2.2 to 6 away, so the
    whole mesh (radius <= 1.15) lies in front of it, and the clipping range holds all of it:
    only the side planes clip.
    """
    rng = np.random.default_rng(draw(SEEDS))
    name = draw(st.sampled_from((*CONVEX, "torus")))
    mesh = _mesh(name)
    look, up = np.asarray(_direction(rng)), np.asarray(_direction(rng))
    while abs(look @ up) > 0.95:
        up = np.asarray(_direction(rng))
    focal = rng.uniform(-0.35, 0.35, 3)
    position = focal - rng.uniform(2.2, 6.0) * look
    depth = (np.asarray(mesh.points) - position) @ look
    camera = sk.Camera(
        position=tuple(position),
        focal_point=tuple(focal),
        view_up=tuple(up),
        view_angle=float(rng.uniform(10, 90)),
        parallel_projection=draw(st.booleans()),
        parallel_scale=float(rng.uniform(0.3, 2.0)),
        clipping_range=(0.5 * depth.min(), 2 * depth.max()),
    )
    size = (draw(st.integers(16, 64)), draw(st.integers(12, 48)))
    return sk.Scene(mesh, camera=camera, window_size=size), name


@PROPERTY
@given(case=coverage_scenes())
def test_closed_mesh_covers_each_pixel_once_from_each_side(case):
    """Depth test off, a closed mesh seen from outside: each pixel centre has as many front faces as back faces.

    A ray from outside enters and leaves a closed surface in turn, so a crack (a pixel
    that no triangle along a shared edge covers) or a double hit (one that two triangles
    both take) unbalances the counts. A convex mesh is crossed at most once each way, and
    its silhouette is the convex hull of its projected vertices: every pixel centre more
    than 0.02 pixel inside it has exactly one front and one back face, every one 0.02
    outside none (float32 vertex positions snapped to 1/256 pixel move an edge by less
    than 0.005 pixel).
    """
    scene, name = case
    front, back = sk.coverage_count(scene)
    assert np.array_equal(front, back)
    if name not in CONVEX:
        return
    assert front.max(initial=0) <= 1
    width, height = scene.window_size
    cam = scene.camera
    points = np.asarray(scene.actors[0].mesh.points, dtype=np.float64)
    clip = np.c_[points, np.ones(len(points))] @ (cam.projection_matrix(scene.aspect) @ cam.view_matrix()).T
    xy = (clip[:, :2] / clip[:, 3:] + 1.0) * 0.5 * np.array([width, height])
    rows, cols = np.mgrid[0:height, 0:width]
    centres = np.stack([cols.ravel() + 0.5, height - rows.ravel() - 0.5], axis=1)
    distance = _hull_distance(xy, centres).reshape(height, width)
    assert (front[distance > 0.02] == 1).all()
    assert (front[distance < -0.02] == 0).all()


# -- no NaN, no infinity -------------------------------------------------------------------------------------

#: A failing regime shows its first failing case and stops (shrinking a case of arrays would take minutes).
EXTREME = settings(PROPERTY, phases=[Phase.explicit, Phase.generate])
#: numpy's overflow warnings are expected at the ends of float64 (the results are what is tested).
OVERFLOW_WARNINGS = pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
#: The regimes of finite but extreme input.
REGIMES = (
    "moderate",
    "huge intensities",
    "huge coefficients",
    "huge coordinates",
    "tiny attenuation",
    "extreme exponents",
    "extreme normals",
)


@st.composite
def extreme_cases(draw: Any, regime: str) -> Case:
    """Finite input with one ``regime`` of its values pushed to the ends of float64."""
    rng = np.random.default_rng(draw(SEEDS))
    model = draw(st.sampled_from(sk.MODELS))
    lights = draw(light_lists(ALL_KINDS, rng, min_direct=1))
    material = make_material(rng)
    n = draw(st.integers(1, 50))
    points = rng.uniform(-1.5, 1.5, (n, 3)) * (1e300 if regime == "huge coordinates" else 1.0)
    normals = _unit(rng.normal(size=(n, 3)))
    normals[rng.random(n) < 0.1] = 0.0  # degenerate faces have zero normals

    def huge() -> float:
        return float(rng.choice([np.finfo(np.float64).max, 1e308, 10 ** rng.uniform(300, 308)]))

    if regime == "huge intensities":
        lights = [replace(lt, intensity=huge()) for lt in lights]
    elif regime == "huge coefficients":
        material = replace(
            material, **{name: huge() if rng.random() < 0.7 else 0.0 for name in ("ambient", "diffuse", "specular")}
        )
    elif regime == "huge coordinates":
        lights = [
            replace(lt, position=tuple(1.7e308 * rng.uniform(-1, 1, 3)))
            if hasattr(lt, "position") and getattr(lt, "frame", "world") == "world"
            else lt
            for lt in lights
        ]
        points[0] = (1.7e308, -1.7e308, 1.7e308)
    elif regime == "tiny attenuation":
        lights = [
            replace(lt, attenuation=(float(rng.choice([5e-324, 10 ** rng.uniform(-323, -300)])), 0.0, 0.0))
            if hasattr(lt, "attenuation")
            else lt
            for lt in lights
        ]
        lights.append(sk.PointLight((0.0, 0.0, 2.0), (5e-324, 0.0, 0.0)))
        near = points[0] + 10 ** rng.uniform(-170, -155) * np.asarray(_direction(rng))  # pure quadratic, 1e-160 away
        lights.append(sk.PointLight(tuple(near), (0.0, 0.0, 1.0)))
    elif regime == "extreme exponents":
        material = replace(
            material,
            specular_power=float(rng.choice([10 ** rng.uniform(-300, -3), 10 ** rng.uniform(3, 300), 2.0**31 + 1])),
        )
        lights = [
            replace(
                lt,
                exponent=float(rng.choice([0.0, 10 ** rng.uniform(-300, 300)])),
                cone_angle=float(rng.choice([10 ** rng.uniform(-300, 1), 89.99999999])),
            )
            if isinstance(lt, sk.SpotLight)
            else lt
            for lt in lights
        ]
    elif regime == "extreme normals":  # not unit length, against the contract: still no NaN
        normals *= 10 ** rng.uniform(-300, 300, (n, 1))
    eye = make_camera(rng) if _needs_camera(lights) or draw(st.booleans()) else tuple(points[-1])  # or on a point
    return Case(points, normals, eye, False, lights, material, model)


@OVERFLOW_WARNINGS
@pytest.mark.parametrize("regime", REGIMES)
@EXTREME
@given(data=st.data())
def test_no_nan_for_finite_input(regime, data):
    """Finite input never gives NaN, in any term, clamped or not; the clamped total lies in [0, 1]."""
    case = data.draw(extreme_cases(regime))
    for clamp in (False, True):
        out = sk.illuminate(case.points, case.normals, case.eye, case.lights, case.material, case.model, clamp=clamp)
        for name in TERMS:
            assert not np.isnan(getattr(out, name)).any(), (name, clamp)
        if clamp:
            assert ((out.total >= 0) & (out.total <= 1)).all()


@OVERFLOW_WARNINGS
@pytest.mark.parametrize("regime", REGIMES)
@EXTREME
@given(data=st.data())
def test_no_infinity_for_finite_input(regime, data):
    """Finite input never gives infinity either (issue 9: "outputs never hold NaN or infinity"; overflow saturates)."""
    out = data.draw(extreme_cases(regime)).run()
    for name in TERMS:
        assert np.isfinite(getattr(out, name)).all(), name
