"""shadekit.testing: asserting what a plotter's lighting should be, on its own multisampled screenshot.

The plotter is lit by a key light that is not the headlight's direction (so the terms of the
lights can be told apart); each wrong expectation (a light moved, recoloured or 5 % dimmer, a
specular power of 30 instead of 25) must fail, saying where and which term explains it.
"""

from __future__ import annotations

import dataclasses

import pytest
import pyvista as pv

import shadekit as sk
from shadekit.testing import assert_lighting_matches, assert_lighting_matches_vtk


@pytest.fixture
def plotter():
    pl = pv.Plotter(off_screen=True, window_size=(200, 150))
    pl.add_mesh(
        pv.Sphere(theta_resolution=48, phi_resolution=48),
        color="tan",
        specular=0.5,
        specular_power=25,
        smooth_shading=True,
    )
    pl.remove_all_lights()
    pl.add_light(pv.Light(position=(2, -1, 1.5), light_type="scene light", intensity=0.8))
    pl.add_light(pv.Light(light_type="headlight", intensity=0.3))
    yield pl
    pl.close()


def _key(scene: sk.Scene) -> int:
    return next(k for k, light in enumerate(scene.lights) if isinstance(light, sk.DirectionalLight))


def test_the_plotters_own_settings_pass_and_so_does_the_same_expectation(plotter) -> None:
    assert assert_lighting_matches(plotter).passed
    expected = sk.Scene.from_plotter(plotter)
    assert assert_lighting_matches(plotter, expected).passed
    assert assert_lighting_matches(plotter, {"lights": expected.lights}).passed


def _with_key(plotter, **change) -> list:
    lights = list(sk.Scene.from_plotter(plotter).lights)
    k = _key(sk.Scene.from_plotter(plotter))
    lights[k] = dataclasses.replace(lights[k], **change)
    return lights


@pytest.mark.parametrize(
    "change",
    [
        lambda key: {"intensity": key.intensity * 0.95},  # 5 % dimmer than the plotter's
        lambda key: {"color": (1.0, 0.8, 0.8)},
        lambda key: {"direction": (key.direction[1], -key.direction[0], key.direction[2])},  # moved
    ],
    ids=["dimmer", "recoloured", "moved"],
)
def test_a_wrong_light_fails_and_says_which_term_explains_it(plotter, change) -> None:
    key = sk.Scene.from_plotter(plotter).lights[1]
    with pytest.raises(AssertionError) as err:
        assert_lighting_matches(plotter, _with_key(plotter, **change(key)))
    message = str(err.value)
    assert "window: within_1 >= 0.999" in message or "interior_max_abs <= 1" in message
    assert "pixels differ by more than 1 level" in message and "(row 0 at the top)" in message
    assert message.startswith("the plotter's screenshot does not show the expected lighting:")
    assert "the plotter differs from the expectation: light 1 (DirectionalLight): " in message
    assert "explain most of the difference" in message


def test_a_dimmer_light_is_explained_by_its_own_terms(plotter) -> None:
    with pytest.raises(AssertionError) as err:
        assert_lighting_matches(plotter, _with_key(plotter, intensity=0.8 * 0.95))
    assert "light 1 (DirectionalLight): intensity 0.8 in the plotter, 0.76 expected" in str(err.value)
    line = next(line for line in str(err.value).splitlines() if "explain most" in line)
    first = line.split(": ", 2)[2].split(";")[0]
    assert "light 1 (DirectionalLight)" in first and "1.05x" in first


def test_a_wrong_specular_power_fails_on_a_specular_term(plotter) -> None:
    material = sk.Scene.from_plotter(plotter).actors[0].material
    with pytest.raises(AssertionError) as err:
        assert_lighting_matches(plotter, dataclasses.replace(material, specular_power=30.0))
    assert "specular term" in str(err.value)
    assert assert_lighting_matches(plotter, material).passed


def test_a_tolerance_in_levels(plotter) -> None:
    dimmer = _with_key(plotter, intensity=0.8 * 0.99)
    with pytest.raises(AssertionError):
        assert_lighting_matches(plotter, dimmer)
    report = assert_lighting_matches(plotter, dimmer, tolerance=3)
    assert {b.metric for b in report.measurements[0].bars} >= {"within_tolerance", "interior_max_abs"}


def test_bad_expectations_are_refused(plotter) -> None:
    with pytest.raises(sk.ValidationError, match="expected must be a shadekit Scene, lights, materials"):
        assert_lighting_matches(plotter, "bright")
    with pytest.raises(sk.ValidationError, match="holds 'lights' and/or 'materials'"):
        assert_lighting_matches(plotter, {"light": []})
    with pytest.raises(sk.ValidationError, match="expected 2 materials for a renderer of 1 meshes"):
        assert_lighting_matches(plotter, [sk.Material(), sk.Material()])


def test_the_scene_check_still_runs_on_a_plotter(plotter) -> None:
    report = assert_lighting_matches_vtk(plotter, shadings="phong")
    assert report.passed and {m.check for m in report.measurements} == {"gbuffer", "raster", "textbook"}
