"""The reflection model against hand-worked values, and the compiled kernel against the numpy reference.

Every analytic test runs on both implementations (``kernel`` is :func:`sk.illuminate`,
``numpy`` is :func:`sk.illuminate_reference`); the expected numbers are worked out by
hand from the lecture's formulas in each test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import shadekit as sk
from shadekit.reflection import VTK_HEADLIGHT_FLOOR

IMPLEMENTATIONS = pytest.mark.parametrize(
    "illuminate", [sk.illuminate, sk.illuminate_reference], ids=["kernel", "numpy"]
)
UP = (0.0, 0.0, 1.0)
DOWN = (0.0, 0.0, -1.0)  # a light travelling down the z axis: l = +z
ORIGIN = [[0.0, 0.0, 0.0]]


def _rad(degrees: float) -> float:
    return math.radians(degrees)


def _in_xz(degrees: float) -> tuple[float, float, float]:
    """The unit vector at ``degrees`` from +z towards +x."""
    return (math.sin(_rad(degrees)), 0.0, math.cos(_rad(degrees)))


# -- the lecture's model, term by term ------------------------------------------------------------


@IMPLEMENTATIONS
def test_sphere_under_one_directional_light(illuminate):
    """I = k_a L_a + k_d cos(theta) L_d + k_s cos(2 theta)^alpha L_s on a unit sphere, seen from +z.

    With the light along -z (l = +z) and a parallel view along -z (v = +z), a sphere point
    at angle theta from the pole has n.l = cos(theta) and r.v = 2 cos^2(theta) - 1 = cos(2 theta).
    """
    thetas = [0.0, 30.0, 60.0, 90.0, 120.0, 180.0]
    points = np.array([_in_xz(t) for t in thetas])
    material = sk.Material(ambient=0.1, diffuse=0.6, specular=0.3, specular_power=4)
    lights = [sk.AmbientLight(intensity=0.5), sk.DirectionalLight(direction=DOWN)]
    out = illuminate(points, points, DOWN, lights, material, parallel=True)

    ambient = 0.1 * 0.5
    diffuse = [0.6, 0.6 * math.sqrt(3) / 2, 0.6 * 0.5, 0.0, 0.0, 0.0]
    specular = [0.3, 0.3 * 0.5**4, 0.0, 0.0, 0.0, 0.0]  # cos(60) = 0.5; cos(120) < 0 and beyond: none
    np.testing.assert_allclose(out.ambient, ambient, atol=1e-15)
    np.testing.assert_allclose(out.diffuse, np.repeat(np.c_[diffuse], 3, axis=1), atol=1e-15)
    np.testing.assert_allclose(out.specular, np.repeat(np.c_[specular], 3, axis=1), atol=1e-15)
    np.testing.assert_allclose(out.total[:, 0], ambient + np.add(diffuse, specular), atol=1e-15)
    assert out.overflow == 0


@IMPLEMENTATIONS
def test_specular_peak_where_r_equals_v_and_its_fall_off(illuminate):
    """At r = v, I_s = k_s L_s exactly; turning the eye by phi away from r gives k_s L_s cos^alpha(phi)."""
    material = sk.Material(diffuse=0.0, specular=0.7, specular_color=(1.0, 0.5, 0.25), specular_power=50)
    light = sk.DirectionalLight(direction=(-1.0, 0.0, -1.0), intensity=0.8)  # l = (1, 0, 1)/sqrt(2)
    peak = np.array([0.7 * 0.8 * 1.0, 0.7 * 0.8 * 0.5, 0.7 * 0.8 * 0.25])
    # r = 2 (l.n) n - l = (-1, 0, 1)/sqrt(2): 45 degrees from +z towards -x
    for phi, factor in [
        (0.0, 1.0),
        (10.0, math.cos(_rad(10.0)) ** 50),
        (45.0, math.cos(_rad(45.0)) ** 50),
        (90.0, 0.0),
    ]:
        eye = 3.0 * np.array(_in_xz(-45.0 - phi))
        out = illuminate(ORIGIN, [UP], eye, light, material)
        np.testing.assert_allclose(out.specular[0], factor * peak, rtol=1e-13, atol=1e-16)
        assert out.diffuse[0].tolist() == [0.0, 0.0, 0.0]


@IMPLEMENTATIONS
def test_blinn_phong_uses_the_half_vector(illuminate):
    """l 45 degrees from n and v = n: h lies 22.5 degrees from n, so (n.h)^alpha = cos^8(22.5 deg), where Phong has cos^8(45 deg)."""
    material = sk.Material(diffuse=0.0, specular=1.0, specular_power=8)
    light = sk.DirectionalLight(direction=(-1.0, 0.0, -1.0))
    blinn = illuminate(ORIGIN, [UP], DOWN, light, material, "blinn-phong", parallel=True)
    phong = illuminate(ORIGIN, [UP], DOWN, light, material, "phong", parallel=True)
    np.testing.assert_allclose(blinn.specular[0], math.cos(_rad(22.5)) ** 8, rtol=1e-13)
    np.testing.assert_allclose(phong.specular[0], 1.0 / 16.0, rtol=1e-13)  # (1/sqrt(2))^8


@IMPLEMENTATIONS
def test_point_light_attenuation(illuminate):
    """1 / (c + l d + q d^2) with (c, l, q) = (1, 0.5, 0.25): 1/3 at d = 2, 1/1.75 at d = 1; (1, 0, 0) does not fall off."""
    light = sk.PointLight(position=(0.0, 0.0, 2.0), attenuation=(1.0, 0.5, 0.25))
    points = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    out = illuminate(points, [UP, UP], (0, 0, 10), light, sk.Material(diffuse=0.9))
    np.testing.assert_allclose(out.diffuse[:, 0], [0.9 / 3.0, 0.9 / 1.75], rtol=1e-14)
    plain = illuminate(points, [UP, UP], (0, 0, 10), sk.PointLight(position=(0.0, 0.0, 2.0)))
    np.testing.assert_allclose(plain.diffuse, 1.0, rtol=1e-15)


@IMPLEMENTATIONS
def test_spot_cone_inside_at_the_edge_and_outside(illuminate):
    """A spot 1 above the plane z = 0, axis down, 30 degree cone, exponent 2: at angle phi, I_d = cos(phi) * cos(phi)^2.

    The distance is 1 / cos(phi) and there is no attenuation; n.l = cos(phi) and the spot
    factor is (cos phi)^exponent inside the cone. The edge is hard: just inside it the
    light is still cos^3(30 deg), just outside it is 0.
    """
    angles = [0.0, 20.0, 29.99, 30.01, 60.0]
    points = [[math.tan(_rad(a)), 0.0, 0.0] for a in angles]
    normals = [UP] * len(angles)
    spot = sk.SpotLight(position=(0.0, 0.0, 1.0), focal_point=(0.0, 0.0, 0.0), cone_angle=30.0, exponent=2.0)
    out = illuminate(points, normals, (0, 0, 5), spot)
    cos = np.cos(np.radians(angles))
    np.testing.assert_allclose(out.diffuse[:, 1], [1.0, cos[1] ** 3, cos[2] ** 3, 0.0, 0.0], rtol=1e-13)
    assert out.diffuse[2, 1] > 0.64  # cos^3(29.99 deg) = 0.6497...: no fade towards the edge
    flat = illuminate(points, normals, (0, 0, 5), sk.SpotLight((0, 0, 1), (0, 0, 0), cone_angle=30.0, exponent=0.0))
    np.testing.assert_allclose(flat.diffuse[:, 1], [1.0, cos[1], cos[2], 0.0, 0.0], rtol=1e-13)


@IMPLEMENTATIONS
def test_area_light_is_its_samples(illuminate):
    """Samples at the cell centres of a 3 x 2 grid, intensities summing to the light's; lit together = lit one by one."""
    area = sk.AreaLight(
        center=(0.0, 0.0, 2.0),
        edge1=(1.0, 0.0, 0.0),
        edge2=(0.0, 2.0, 0.0),
        samples=(3, 2),
        intensity=0.9,
        attenuation=(1.0, 0.0, 0.2),
    )
    samples = area.sample()
    assert sum(s.intensity for s in samples) == pytest.approx(0.9, rel=1e-15)
    assert all(s.intensity == pytest.approx(0.15, rel=1e-15) for s in samples)
    positions = sorted(s.position for s in samples)
    expected = sorted((x, y, 2.0) for x in (-1 / 3, 0.0, 1 / 3) for y in (-0.5, 0.5))
    np.testing.assert_allclose(positions, expected, atol=1e-15)

    rng = np.random.default_rng(3)
    points = rng.uniform(-1, 1, size=(40, 3)) * [1, 1, 0]
    normals = np.tile(UP, (40, 1))
    material = sk.Material(specular=0.5, specular_power=12)
    together = illuminate(points, normals, (0.3, -0.2, 4.0), area, material, clamp=False)
    one_by_one = [illuminate(points, normals, (0.3, -0.2, 4.0), s, material, clamp=False) for s in samples]
    for part in ("diffuse", "specular"):
        np.testing.assert_allclose(getattr(together, part), sum(getattr(o, part) for o in one_by_one), rtol=1e-13)


@IMPLEMENTATIONS
def test_per_rgb_coefficients(illuminate):
    """k_a, k_d each an RGB triple: I_a = k_a * ambient_color * L_a and I_d = k_d * color * (l.n) L_d per channel."""
    material = sk.Material(
        color=(1.0, 0.5, 1.0), diffuse=(0.2, 0.5, 0.8), ambient=(0.1, 0.2, 0.3), ambient_color=(1.0, 1.0, 0.5)
    )
    lights = [sk.AmbientLight(intensity=0.5), sk.DirectionalLight(direction=DOWN, color=(1.0, 1.0, 0.5))]
    out = illuminate(ORIGIN, [UP], (0, 0, 3), lights, material)
    np.testing.assert_allclose(out.ambient[0], [0.05, 0.1, 0.075], rtol=1e-15)
    np.testing.assert_allclose(out.diffuse[0], [0.2, 0.25, 0.4], rtol=1e-15)
    np.testing.assert_allclose(out.total[0], [0.25, 0.35, 0.475], rtol=1e-15)


@IMPLEMENTATIONS
def test_overflow_is_counted_and_clamping_is_the_callers_choice(illuminate):
    """Two head-on lights of 0.8 sum to 1.6 on each channel of each lit point: 6 overflows on 2 lit points."""
    lights = [sk.DirectionalLight(direction=DOWN, intensity=0.8), sk.DirectionalLight(direction=DOWN, intensity=0.8)]
    points = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]
    normals = [UP, UP, DOWN]  # the third faces away from both lights
    clamped = illuminate(points, normals, (0, 0, 5), lights)
    raw = illuminate(points, normals, (0, 0, 5), lights, clamp=False)
    assert clamped.overflow == raw.overflow == 6
    np.testing.assert_allclose(clamped.total, [[1.0] * 3, [1.0] * 3, [0.0] * 3], atol=1e-15)
    np.testing.assert_allclose(raw.total, [[1.6] * 3, [1.6] * 3, [0.0] * 3], rtol=1e-15)
    np.testing.assert_allclose(clamped.diffuse, raw.diffuse, rtol=0)  # the components are never clamped
    assert clamped.diffuse.max() == pytest.approx(1.6)
    exactly_one = illuminate(points, normals, (0, 0, 5), sk.DirectionalLight(direction=DOWN))
    assert exactly_one.total[0].tolist() == [1.0, 1.0, 1.0] and exactly_one.overflow == 0  # 1 is not above 1


@pytest.mark.parametrize("clamp", [True, False])
def test_the_total_alone_is_the_same_total(clamp):
    """``terms=False`` (what the renderer asks for) stores the total only: the same bits and overflow count."""
    rng = np.random.default_rng(7)
    points, normals = rng.normal(size=(1000, 3)), rng.normal(size=(1000, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    lights = [sk.DirectionalLight(direction=DOWN, intensity=0.9), sk.PointLight((1, 2, 3)), sk.AmbientLight()]
    material = sk.Material(specular=0.6, specular_power=20)
    full = sk.illuminate(points, normals, (0, 0, 5), lights, material, clamp=clamp)
    total = sk.illuminate(points, normals, (0, 0, 5), lights, material, clamp=clamp, terms=False)
    assert np.array_equal(total.total, full.total) and total.overflow == full.overflow > 0
    assert total.ambient.shape == total.diffuse.shape == total.specular.shape == (0, 3)


@IMPLEMENTATIONS
@pytest.mark.parametrize("model", sk.MODELS)
def test_light_behind_the_surface_gives_nothing(illuminate, model):
    """l.n < 0: no diffuse and no specular, even where the mirror direction r points straight at the eye."""
    material = sk.Material(ambient=0.2, diffuse=1.0, specular=1.0, specular_power=1)
    lights = [sk.DirectionalLight(direction=UP), sk.PointLight(position=(0.3, 0.0, -1.0))]
    out = illuminate(ORIGIN, [UP], (0, 0, -5), lights, material, model)  # r = -z, v = -z: r.v = 1
    assert out.diffuse.tolist() == [[0.0, 0.0, 0.0]]
    assert out.specular.tolist() == [[0.0, 0.0, 0.0]]


# -- how model="vtk" departs from the lecture -------------------------------------------------------


@IMPLEMENTATIONS
def test_vtk_floor_on_r_dot_v(illuminate):
    """VTK: sf = sign(df) max(1e-5, r.v)^alpha, so a lit point whose r turns away from v still gets 1e-5^alpha."""
    light = sk.DirectionalLight(direction=DOWN)  # l = r = +z at a normal +z
    eye = (5.0, 0.0, -1.0)  # v has a negative z: r.v < 0
    for power, floor in [(1, 1e-5), (2, 1e-10)]:
        material = sk.Material(diffuse=0.0, specular=1.0, specular_power=power)
        vtk = illuminate(ORIGIN, [UP], eye, light, material, "vtk")
        phong = illuminate(ORIGIN, [UP], eye, light, material, "phong")
        np.testing.assert_allclose(vtk.specular[0], floor, rtol=1e-12)
        assert phong.specular.tolist() == [[0.0, 0.0, 0.0]]


@IMPLEMENTATIONS
def test_vtk_single_headlight_shortcut(illuminate):
    """VTK with only a headlight: df = max(1e-6, n_z) and sf = df^alpha, n_z towards the viewer; not the reflection formula.

    A normal 60 degrees from the view axis has n_z = 0.5: df = 0.5 and sf = 0.5^3 = 0.125,
    where Phong's r.v = cos(120 deg) < 0 gives no highlight. A normal facing away gets the floor.
    """
    camera = sk.Camera(position=(0.0, 0.0, 5.0), focal_point=(0.0, 0.0, 0.0))
    material = sk.Material(diffuse=1.0, specular=1.0, specular_power=3)
    points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    normals = [_in_xz(60.0), _in_xz(60.0), DOWN]
    vtk = illuminate(points, normals, camera, sk.Headlight(), material, "vtk")
    np.testing.assert_allclose(vtk.diffuse[:, 0], [0.5, 0.5, VTK_HEADLIGHT_FLOOR], rtol=1e-13)
    np.testing.assert_allclose(vtk.specular[:, 0], [0.125, 0.125, VTK_HEADLIGHT_FLOOR**3], rtol=1e-12)
    phong = illuminate(points[:1], normals[:1], camera, sk.Headlight(), material, "phong")
    np.testing.assert_allclose(phong.diffuse[0], 0.5, rtol=1e-13)
    assert phong.specular.tolist() == [[0.0, 0.0, 0.0]]
    # with a second light VTK uses its general formula: sign(df) * max(1e-5, r.v)^alpha
    two = illuminate(
        points[:1], normals[:1], camera, [sk.Headlight(), sk.DirectionalLight(DOWN, intensity=0.0)], material, "vtk"
    )
    np.testing.assert_allclose(two.specular[0], 1e-15, rtol=1e-9)


@IMPLEMENTATIONS
def test_vtk_without_lights_draws_unlit(illuminate):
    """No light at all: VTK shows I_a + k_d * color; the lecture's model shows only I_a."""
    material = sk.Material(color=(0.2, 0.4, 0.6), diffuse=0.5, specular=1.0)
    vtk = illuminate(ORIGIN, [UP], (0, 0, 5), [], material, "vtk")
    phong = illuminate(ORIGIN, [UP], (0, 0, 5), [], material, "phong")
    np.testing.assert_allclose(vtk.diffuse[0], [0.1, 0.2, 0.3], rtol=1e-15)
    assert vtk.specular.tolist() == phong.diffuse.tolist() == [[0.0, 0.0, 0.0]]


# -- the eye: cameras, camera lights, parallel projection -----------------------------------------


@IMPLEMENTATIONS
def test_headlight_and_camera_lights_follow_the_camera(illuminate):
    """A headlight shines along the camera's view direction; a camera light at (0, 0, 1) sits at the camera position."""
    camera = sk.Camera(position=(5.0, 0.0, 0.0), focal_point=(0.0, 0.0, 0.0), view_up=(0.0, 0.0, 1.0))
    normals = [(1.0, 0.0, 0.0), UP]
    points = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    head = illuminate(points, normals, camera, sk.Headlight(intensity=0.5))
    np.testing.assert_allclose(head.diffuse[:, 0], [0.5, 0.0], atol=1e-15)
    # the camera-light frame: camera at (0, 0, 1), one unit = the camera distance (5)
    lamp = sk.PointLight(position=(0.0, 0.0, 1.0), attenuation=(0.0, 0.0, 1.0), frame="camera")
    lit = illuminate(points, normals, camera, lamp)
    np.testing.assert_allclose(lit.diffuse[:, 0], [1.0 / 25.0, 0.0], rtol=1e-13, atol=1e-15)
    along = sk.DirectionalLight(direction=(0.0, 0.0, -1.0), frame="camera")  # the camera's own view direction
    np.testing.assert_allclose(illuminate(points, normals, camera, along).diffuse, head.diffuse * 2, atol=1e-15)


@IMPLEMENTATIONS
def test_parallel_projection_uses_one_view_direction(illuminate):
    """Parallel view along -z: v = +z at every point, so both highlights peak; a perspective eye at (0, 0, 2) sees r.v = cos 45."""
    points = [[-2.0, 0.0, 0.0], [2.0, 0.0, 0.0]]
    normals = [UP, UP]
    light = sk.DirectionalLight(direction=DOWN)
    material = sk.Material(diffuse=0.0, specular=0.5, specular_power=10)
    parallel = illuminate(points, normals, DOWN, light, material, parallel=True)
    perspective = illuminate(points, normals, (0.0, 0.0, 2.0), light, material)
    np.testing.assert_allclose(parallel.specular, 0.5, rtol=1e-15)
    np.testing.assert_allclose(perspective.specular, 0.5 / 32.0, rtol=1e-13)  # (1/sqrt(2))^10 = 1/32
    camera = sk.Camera(position=(0.0, 0.0, 2.0), focal_point=(0.0, 0.0, 0.0), parallel_projection=True)
    np.testing.assert_allclose(illuminate(points, normals, camera, light, material).specular, parallel.specular)
    # VTK's shader keeps v towards the camera position in parallel projection
    np.testing.assert_allclose(
        illuminate(points, normals, camera, light, material, "vtk").specular, perspective.specular, rtol=1e-13
    )


# -- bad input ---------------------------------------------------------------------------------------


def _call(illuminate, **changes):
    args = dict(
        points=[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
        normals=[UP, UP],
        eye=(0.0, 0.0, 5.0),
        lights=[sk.DirectionalLight(DOWN)],
        material=sk.Material(),
        model="phong",
    )
    parallel = changes.pop("parallel", False)
    args.update(changes)
    return illuminate(**args, parallel=parallel)


BAD_INPUTS = [
    ({"points": [[0.0, 0.0], [1.0, 0.0]]}, r"points must have shape \(N, 3\)"),
    ({"points": [[0, 0, 0], [1, 0, "a"]]}, "points must be numeric"),
    ({"normals": [UP]}, r"normals must have shape \(2, 3\)"),
    ({"points": [[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]]}, "points must be finite"),
    ({"normals": [UP, (0.0, np.inf, 1.0)]}, "normals must be finite"),
    ({"eye": (0.0, 5.0)}, r"eye must have shape \(3,\)"),
    ({"eye": (0.0, 0.0, 0.0), "parallel": True}, "view direction.*non-zero"),
    ({"model": "gouraud"}, "model must be one of 'phong', 'blinn-phong', 'vtk'"),
    ({"lights": ["sun"]}, "each light must be one of"),
    ({"material": "shiny"}, "material must be a Material or a PointMaterial"),
    (
        {"material": sk.PointMaterial(np.zeros((3, 3)), np.ones((1, 3)), np.zeros((1, 3)), np.ones(1))},
        "material ambient must have 1 or 2 rows",
    ),
    (
        {"material": sk.PointMaterial(np.zeros((1, 3)), np.ones((1, 3)), np.zeros((1, 3)), np.ones(5))},
        "material specular_power must have 1 or 2 rows",
    ),
    (
        {"material": sk.PointMaterial(np.zeros((1, 2)), np.ones((1, 3)), np.zeros((1, 3)), np.ones(1))},
        r"material ambient must have shape \(N, 3\)",
    ),
    (
        {"material": sk.PointMaterial(np.zeros((1, 3)), -np.ones((1, 3)), np.zeros((1, 3)), np.ones(1))},
        "material diffuse must be >= 0",
    ),
    (
        {"material": sk.PointMaterial(np.zeros((1, 3)), np.ones((1, 3)), np.zeros((1, 3)), np.zeros(1))},
        "material specular_power must be > 0",
    ),
    (
        {"material": sk.PointMaterial(np.zeros((1, 3)), np.full((1, 3), np.nan), np.zeros((1, 3)), np.ones(1))},
        "material diffuse must be finite",
    ),
    ({"lights": [sk.DirectionalLight(DOWN, frame="camera")]}, "frame='camera' needs a Camera"),
    ({"lights": [sk.Headlight()]}, "Headlight needs a Camera"),
]


@IMPLEMENTATIONS
@pytest.mark.parametrize("changes, message", BAD_INPUTS, ids=[m for _, m in BAD_INPUTS])
def test_bad_input_is_a_clear_validation_error(illuminate, changes, message):
    with pytest.raises(sk.ValidationError, match=message):
        _call(illuminate, **changes)


def test_kernel_finds_nan_in_any_block():
    """The kernel checks finiteness itself: a NaN in the last of several blocks is still reported."""
    rng = np.random.default_rng(0)
    points = rng.normal(size=(1000, 3))
    normals = points / np.linalg.norm(points, axis=1, keepdims=True)
    points[-1, 2] = np.nan
    with pytest.raises(sk.ValidationError, match="points must be finite"):
        sk.illuminate(points, normals, (0, 0, 5), sk.DirectionalLight(DOWN))
    points[-1, 2] = 0.0
    normals[300, 0] = -np.inf
    with pytest.raises(sk.ValidationError, match="normals must be finite"):
        sk.illuminate(points, normals, (0, 0, 5), sk.DirectionalLight(DOWN))
    normals[300, 0] = 0.0
    colours, powers = np.full((1000, 3), 0.5), np.full(1000, 10.0)
    for array, index, value, message in [
        (colours, (700, 1), np.nan, "material diffuse must be finite"),
        (colours, (999, 2), -0.1, "material diffuse must be >= 0"),
        (powers, 900, 0.0, "material specular_power must be > 0"),
    ]:
        array[index] = value
        material = sk.PointMaterial(np.zeros((1, 3)), colours, np.zeros((1, 3)), powers)
        with pytest.raises(sk.ValidationError, match=message):
            sk.illuminate(points, normals, (0, 0, 5), sk.DirectionalLight(DOWN), material)
        array[index] = 0.5 if array is colours else 10.0


# -- the kernel against the reference ----------------------------------------------------------------


def _random_scene(rng: np.random.Generator, n: int, kinds: list[str], per_point: bool, whole_power: bool):
    points = rng.uniform(-3, 3, size=(n, 3))
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    normals[rng.random(n) < 0.05] = 0.0  # degenerate faces have zero normals
    normals[rng.random(n) < 0.05] *= 3.0  # not unit length (against the contract): still no inf or NaN
    lights: list[sk.Light] = []
    for kind in kinds:
        colour = tuple(rng.random(3))
        intensity = float(rng.uniform(0, 2))
        att = (float(rng.uniform(0.1, 1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1)))
        where = tuple(rng.uniform(-4, 4, 3))
        if kind == "ambient":
            lights.append(sk.AmbientLight(colour, intensity))
        elif kind == "directional":
            lights.append(sk.DirectionalLight(tuple(rng.normal(size=3) + 1e-3), colour, intensity))
        elif kind == "point":
            lights.append(sk.PointLight(where, att, colour, intensity))
            points[0] = where  # a point on the light itself: l is undefined there, and must not give NaN
        elif kind == "spot":
            lights.append(
                sk.SpotLight(
                    where,
                    tuple(rng.uniform(-1, 1, 3)),
                    float(rng.uniform(1, 89)),
                    float(rng.choice([0.0, 1.0, 2.0, rng.uniform(0, 5)])),
                    att,
                    colour,
                    intensity,
                )
            )
        else:
            lights.append(sk.AreaLight(where, (1.0, 0.0, 0.0), (0.0, 0.5, 0.5), (2, 2), att, colour, intensity))
    power = float(rng.integers(1, 200)) if whole_power else float(rng.uniform(0.05, 200))
    if per_point:
        material = sk.PointMaterial(
            rng.random((n, 3)), rng.random((n, 3)) * 2, rng.random((n, 3)), rng.uniform(0.05, 100, n)
        )
    else:
        material = sk.Material(
            tuple(rng.random(3)),
            float(rng.random()),
            float(rng.uniform(0, 2)),
            float(rng.random()),
            tuple(rng.random(3)),
            power,
        )
    return points, normals, lights, material


LIGHT_KINDS = st.sampled_from(["ambient", "directional", "point", "spot", "area"])


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 700),
    kinds=st.lists(LIGHT_KINDS, max_size=5),
    model=st.sampled_from(sk.MODELS),
    per_point=st.booleans(),
    whole_power=st.booleans(),
    view=st.sampled_from(["eye", "parallel", "on a point", "camera"]),
    clamp=st.booleans(),
    headlight=st.booleans(),
)
def test_kernel_agrees_with_reference_and_never_gives_nan(
    seed, n, kinds, model, per_point, whole_power, view, clamp, headlight
):
    rng = np.random.default_rng(seed)
    points, normals, lights, material = _random_scene(rng, n, kinds, per_point, whole_power)
    parallel = view == "parallel"
    eye = tuple(rng.normal(size=3) * 5) if view != "on a point" else tuple(points[-1])
    if view == "camera":
        up = tuple(np.cross(eye, rng.normal(size=3)))  # square to the view direction
        eye = sk.Camera(
            position=eye, focal_point=(0.0, 0.0, 0.0), view_up=up, parallel_projection=bool(rng.integers(2))
        )
        if headlight:
            lights.append(sk.Headlight(intensity=float(rng.uniform(0, 1))))
    kernel = sk.illuminate(points, normals, eye, lights, material, model, parallel=parallel, clamp=clamp)
    reference = sk.illuminate_reference(points, normals, eye, lights, material, model, parallel=parallel, clamp=clamp)
    for name in ("ambient", "diffuse", "specular", "total"):
        k, r = getattr(kernel, name), getattr(reference, name)
        assert k.shape == (n, 3) and k.dtype == np.float64 and k.flags.c_contiguous
        assert np.isfinite(k).all() and np.isfinite(r).all(), name
        np.testing.assert_allclose(k, r, rtol=1e-12, atol=1e-12, err_msg=name)
    total = kernel.diffuse + kernel.ambient + kernel.specular
    near_one = int(np.count_nonzero(np.abs(total - 1.0) < 1e-12))  # where rounding may decide
    assert abs(kernel.overflow - reference.overflow) <= near_one
    if clamp:
        assert kernel.total.min() >= 0.0 and kernel.total.max() <= 1.0


def test_kernel_is_bit_identical_across_thread_counts(split_kernels):
    """Each point is computed on its own in fixed blocks: 1 thread and all threads give the same bits."""
    rng = np.random.default_rng(7)
    points, normals, lights, material = _random_scene(
        rng, 20_001, ["directional", "point", "spot", "ambient"], per_point=False, whole_power=True
    )
    before = sk.threads()
    try:
        results = []
        for threads in (1, 2, 3):  # 3: parts of unequal length
            sk.set_threads(threads)
            results.append(sk.illuminate(points, normals, (1.0, 2.0, 9.0), lights, material))
    finally:
        sk.set_threads(before)
    for other in results[1:]:
        for a, b in zip(results[0], other):
            assert np.array_equal(a, b)


def test_packed_lights_are_reusable():
    """pack_lights once and pass the PackedLights: the same result as passing the lights."""
    rng = np.random.default_rng(5)
    points, normals, lights, material = _random_scene(
        rng, 50, ["directional", "spot", "area", "ambient"], per_point=False, whole_power=False
    )
    packed = sk.pack_lights(lights)
    assert packed.positional.tolist() == [0, 1, 1, 1, 1, 1]  # the area light is its 4 samples
    direct = sk.illuminate(points, normals, (0, 0, 6), lights, material)
    again = sk.illuminate(points, normals, (0, 0, 6), packed, material)
    for a, b in zip(direct[:4], again[:4]):
        assert np.array_equal(a, b)
