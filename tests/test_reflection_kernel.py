"""The compiled kernel's own contract (shadekit._reflection_kernel.reflect); its agreement with the numpy
reference and across thread counts is tested in test_reflection.py."""

from __future__ import annotations

import numpy as np

import shadekit as sk
from shadekit._reflection_kernel import BLOCK, reflect

PHONG = (False, 0.0, False, False)  # (half_vector, specular_floor, headlight_shortcut, unlit)


def _inputs(n: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    points = rng.uniform(-2, 2, (n, 3))
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    lights = sk.pack_lights([sk.AmbientLight(intensity=0.3), sk.PointLight((0, 0, 4)), sk.DirectionalLight((1, 0, -1))])
    material = sk.Material(ambient=0.5, diffuse=0.9, specular=0.8, specular_power=9).per_point()
    return points, normals, np.array([0.0, 1.0, 6.0]), lights, material


def test_each_point_is_computed_on_its_own_whatever_block_it_falls_in():
    points, normals, eye, lights, material = _inputs(3 * BLOCK + 17)
    whole = reflect(points, normals, eye, False, lights, PHONG, material, True)
    start = BLOCK // 2  # the same points, cut into blocks at other places
    part = reflect(points[start:].copy(), normals[start:].copy(), eye, False, lights, PHONG, material, True)
    for a, b in zip(whole[:4], part[:4]):
        assert np.array_equal(a[start:], b)


def test_overflow_counts_values_above_one_in_every_block_and_clamp_is_optional():
    points, normals, eye, lights, material = _inputs(2 * BLOCK + 5, seed=1)
    clamped = reflect(points, normals, eye, False, lights, PHONG, material, True)
    free = reflect(points, normals, eye, False, lights, PHONG, material, False)
    assert clamped[4] == free[4] == int(np.count_nonzero(free[3] > 1.0)) > 0
    assert clamped[3].max() == 1.0 and np.array_equal(clamped[3], np.clip(free[3], 0.0, 1.0))
    assert not clamped[5]


def test_bad_values_are_flagged_not_raised():
    points, normals, eye, lights, material = _inputs(BLOCK + 3, seed=2)
    points[-1, 0] = np.nan
    assert reflect(points, normals, eye, False, lights, PHONG, material, True)[5]
    points[-1, 0] = 0.0
    negative = material._replace(diffuse=np.array([[0.5, -0.1, 0.5]]))
    assert reflect(points, normals, eye, False, lights, PHONG, negative, True)[5]
    zero_power = material._replace(specular_power=np.zeros(1))
    assert reflect(points, normals, eye, False, lights, PHONG, zero_power, True)[5]
    assert not reflect(points, normals, eye, False, lights, PHONG, material, True)[5]
