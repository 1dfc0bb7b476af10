"""Pixels within rounding of a discontinuity of the reflection model: found by hand-placed points, counted apart by the cross-check."""

from __future__ import annotations

import numpy as np
import pytest

import shadekit as sk

UP = [[0.0, 0.0, 1.0]]
EDGE = np.tan(np.radians(30))  # where a 30-degree cone from (0, 0, 1) meets the plane z = 0


def spot(**kw):
    return sk.SpotLight(position=(0, 0, 1), focal_point=(0, 0, 0), cone_angle=30, **kw)


@pytest.mark.parametrize("x, expected", [(EDGE, True), (EDGE * (1 + 1e-7), True), (0.1, False), (1.0, False)])
def test_points_at_a_cone_edge(x, expected):
    assert sk.near_discontinuity([[x, 0, 0]], UP, (0, 0, 5), spot(), sk.Material()).tolist() == [expected]


def test_a_step_below_half_a_level_is_no_discontinuity():
    dim = spot(intensity=1e-3)  # the edge step is 1e-3 * cos(30)^1 < 0.5 / 255
    assert not sk.near_discontinuity([[EDGE, 0, 0]], UP, (0, 0, 5), dim, sk.Material()).any()


def test_the_specular_terminator_with_the_eye_opposite_the_light():
    # light grazing the surface, travelling along +x; eye low on the +x side: at n.l = 0, r = -l points at it
    light = sk.DirectionalLight(direction=(1, 0, 0))
    eye = (5, 0, 1e-6)
    shiny, matte = sk.Material(specular=0.5, specular_power=10), sk.Material(specular=0.0)
    assert sk.near_discontinuity([[0, 0, 0]], UP, eye, light, shiny).tolist() == [True]
    assert sk.near_discontinuity([[0, 0, 0]], UP, eye, light, matte).tolist() == [False]
    lit = sk.DirectionalLight(direction=(1, 0, -1))  # well lit: no terminator here
    assert sk.near_discontinuity([[0, 0, 0]], UP, eye, lit, shiny).tolist() == [False]


@pytest.mark.slow
def test_a_pixel_on_a_cone_edge_is_counted_apart_not_failed():
    """The README's scene: one pixel's surface point is 3e-8 (in cosine) inside the spot's cone.

    VTK's float32 shader puts it outside (67 levels darker); shadekit's float64 inside. The
    cross-check passes and reports that pixel as a discontinuity with its difference.
    """
    mesh = sk.read_mesh(sk.DATA_DIR / "bunny.ply")
    material = sk.Material(color="tan", ambient=0.2, diffuse=0.7, specular=0.4, specular_power=30)
    lights = [
        sk.AmbientLight(intensity=0.5),
        sk.DirectionalLight(direction=(1, -1, -1)),
        sk.SpotLight(position=(0, 0.9, 1), focal_point=(0.3, 0.24, 0.3), cone_angle=15, exponent=4),
    ]
    report = sk.crosscheck(sk.Scene(mesh, material, lights, window_size=(400, 300)), shadings="phong")
    assert report.passed, report.table()
    m = report["phong", "gbuffer"]
    assert 1 <= m.discontinuity.pixels <= 100  # a thin ring of pixels, nowhere near the 20,000 compared
    assert m.metrics.max_abs <= 1 and m.metrics.pixels > 19_000
    assert m.discontinuity.max_abs > 50  # the step is real, and reported
    assert m.pixel_counts["discontinuity"] == m.discontinuity.pixels
    assert report.to_dict()["shadings"]["phong"]["gbuffer"]["discontinuity"]["pixels"] == m.discontinuity.pixels


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"points": [[0, 0]]}, r"points must have shape \(N, 3\)"),
        ({"normals": [[0, 0, 1], [0, 0, 1]]}, r"normals must have shape \(1, 3\)"),
        ({"points": [[np.nan, 0, 0]]}, "points must be finite"),
        ({"eye": (0, 0)}, "eye"),
        ({"tolerance": 0}, "tolerance must be a finite number > 0"),
        ({"material": "gold"}, "material must be a shadekit Material or PointMaterial, got str"),
    ],
)
def test_bad_arguments_are_refused(kwargs, message):
    args = {
        "points": [[0, 0, 0]],
        "normals": [[0, 0, 1]],
        "eye": (0, 0, 5),
        "lights": sk.Headlight(),
        "material": sk.Material(),
    }
    args.update(kwargs)
    with pytest.raises(sk.ValidationError, match=message):
        sk.near_discontinuity(
            args.pop("points"), args.pop("normals"), args.pop("eye"), args.pop("lights"), args.pop("material"), **args
        )
