"""Lights as the renderers take them (shadekit.light_packing): the ambient sum, the area-light expansion, the packed arrays."""

from __future__ import annotations

import math

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit.light_packing import NO_CONE, ambient_radiance, direct_lights


def test_ambient_radiance_sums_the_ambient_lights_only():
    lights = [sk.AmbientLight((1.0, 0.5, 0.0), 0.5), sk.Headlight(intensity=3.0), sk.AmbientLight(intensity=0.25)]
    np.testing.assert_array_equal(ambient_radiance(lights), [0.75, 0.5, 0.25])
    np.testing.assert_array_equal(ambient_radiance(sk.AmbientLight(intensity=0.2)), [0.2, 0.2, 0.2])
    np.testing.assert_array_equal(ambient_radiance([sk.Headlight()]), [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(ambient_radiance(()), [0.0, 0.0, 0.0])


def test_direct_lights_expand_area_lights_in_place_and_leave_ambient_out():
    head, spot = sk.Headlight(), sk.SpotLight(position=(0, 0, 3))
    area = sk.AreaLight(samples=(2, 3))
    out = direct_lights([sk.AmbientLight(), head, area, spot, sk.AmbientLight()])
    assert out == [head, *area.sample(), spot]
    assert direct_lights(sk.AmbientLight()) == []


def test_light_lists_are_validated():
    for function in (ambient_radiance, direct_lights, sk.pack_lights):
        with pytest.raises(sk.ValidationError, match="each light must be one of"):
            function([sk.Headlight(), "sun"])


def test_pack_lights_by_hand():
    spot = sk.SpotLight(position=(0, 0, 2), focal_point=(0, 0, 0), cone_angle=60, exponent=2, attenuation=(1, 0.5, 0))
    lights = [
        sk.DirectionalLight((0, 0, -2), color=(1, 0.5, 0), intensity=2),
        sk.PointLight((1, 2, 3)),
        spot,
        sk.AmbientLight(intensity=0.1),
    ]
    packed = sk.pack_lights(lights)
    np.testing.assert_array_equal(packed.positional, [0, 1, 1])
    np.testing.assert_array_equal(packed.position, [[0, 0, 0], [1, 2, 3], [0, 0, 2]])
    np.testing.assert_array_equal(packed.direction, [[0, 0, -1], [0, 0, -1], [0, 0, -1]])
    np.testing.assert_array_equal(packed.radiance, [[2, 1, 0], [1, 1, 1], [1, 1, 1]])
    np.testing.assert_array_equal(packed.attenuation, [[1, 0, 0], [1, 0, 0], [1, 0.5, 0]])
    np.testing.assert_array_equal(packed.cos_cone, [NO_CONE, NO_CONE, math.cos(math.radians(60))])
    np.testing.assert_array_equal(packed.exponent, [0, 0, 2])
    np.testing.assert_array_equal(packed.ambient, [0.1, 0.1, 0.1])
    assert not packed.headlight_only
    assert packed.position.dtype == packed.cos_cone.dtype == np.float64 and packed.positional.dtype == np.int8


def test_no_lights_pack_into_empty_arrays():
    packed = sk.pack_lights([])
    assert packed.positional.shape == (0,) and packed.position.shape == (0, 3) and packed.radiance.shape == (0, 3)
    assert not packed.headlight_only


def test_camera_lights_and_headlights_are_placed_with_the_camera():
    camera = sk.Camera(position=(0, 5, 0), focal_point=(0, 0, 0), view_up=(0, 0, 1))
    packed = sk.pack_lights([sk.Headlight(), sk.PointLight((0, 0, 1), frame="camera")], camera)
    np.testing.assert_allclose(packed.direction[0], [0, -1, 0], atol=1e-15)
    np.testing.assert_allclose(
        packed.position[1], [0, 5, 0], atol=1e-15
    )  # the camera-frame point (0, 0, 1) is the camera
    with pytest.raises(sk.ValidationError, match="Headlight needs a Camera"):
        sk.pack_lights(sk.Headlight())


@pytest.mark.parametrize(
    "lights, shortcut",
    [
        ([sk.Headlight()], True),
        ([sk.AmbientLight(), sk.Headlight(intensity=0.3), sk.AmbientLight()], True),
        ([sk.Headlight(), sk.DirectionalLight(intensity=0.0)], False),  # VTK counts zero-intensity lights too
        ([sk.DirectionalLight()], False),
        ([sk.AreaLight(samples=(1, 1))], False),
    ],
)
def test_headlight_only_is_vtks_lone_headlight(lights, shortcut):
    assert sk.pack_lights(lights, sk.Camera()).headlight_only is shortcut


def test_vtk_gets_the_same_lights_and_ambient_sum_as_the_kernel():
    """One expansion and one sum: VTK's pipeline is given what pack_lights packs for shadekit."""
    lights = [
        sk.AmbientLight(intensity=0.2),
        sk.AreaLight(center=(0, 0, 3), samples=(2, 2)),
        sk.Headlight(),
        sk.SpotLight(position=(1, 1, 2)),
        sk.AmbientLight((1, 0, 0), 0.3),
    ]
    material = sk.Material(ambient=0.5)
    scene = sk.Scene(pv.Sphere(), material, lights=lights)
    packed = sk.pack_lights(lights, scene.camera)
    with sk.VTKPipeline(scene) as pipe:
        vtk_lights = list(pipe.renderer.GetLights())
        ambient_color = pipe.actors[0].lit_property.GetAmbientColor()
        ambient = pipe.actors[0].lit_property.GetAmbient()
    assert [sk.Light.from_vtk(lt) for lt in vtk_lights] == direct_lights(lights)
    assert len(vtk_lights) == packed.positional.shape[0] == 6
    # VTK's ambient term is ambient * ambient_color: k_a times the summed L_a of the ambient lights
    np.testing.assert_allclose(np.multiply(ambient, ambient_color), 0.5 * packed.ambient, rtol=1e-12)
