"""Scene: several meshes, framing, validation, replace, and the deprecated scene_from_plotter."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk


# -- several meshes -----------------------------------------------------------------------------
def test_several_meshes_keep_their_own_materials():
    red, blue = sk.Material(color="red"), sk.Material(color="blue", specular=0.5)
    scene = sk.Scene(
        [sk.MeshActor(pv.Sphere(), red), sk.MeshActor(pv.Cube(center=(2, 0, 0)), blue), pv.Cone()],
        material=sk.Material(color="green"),
    )
    assert [a.material.color for a in scene.actors] == [(1, 0, 0), (0, 0, 1), (0, 128 / 255, 0)]
    assert scene.actors[1].material.specular == 0.5
    default = sk.Scene([pv.Sphere(), pv.Cone()])
    assert all(a.material == sk.Material() for a in default.actors)


def test_a_multiblock_gives_one_actor_per_block():
    blocks = pv.MultiBlock([pv.Sphere(), pv.MultiBlock([pv.Cube(), pv.Cone()])])
    scene = sk.Scene(blocks)
    assert [a.mesh.n_cells for a in scene.actors] == [pv.Sphere().n_cells, 6, pv.Cone().n_cells]


def test_bounds_cover_all_meshes():
    scene = sk.Scene([pv.Cube(center=(-3, 0, 0)), pv.Cube(center=(0, 5, 1), x_length=0.5)])
    assert scene.bounds == (-3.5, 0.25, -0.5, 5.5, -0.5, 1.5)
    assert all(type(b) is float for b in scene.bounds)


# -- camera=None framing, as PyVista frames the same meshes -------------------------------------------
@pytest.mark.parametrize("window_size", [(400, 300), (240, 400)])
def test_camera_none_frames_like_pyvista(make_plotter, window_size):
    meshes = [pv.Cube(center=(-3, 0, 0)), pv.Sphere(center=(0, 5, 1), radius=0.5)]
    scene = sk.Scene(meshes, window_size=window_size)
    pl = make_plotter(window_size=window_size)
    for mesh in meshes:
        pl.add_mesh(mesh)
    pl.screenshot()  # first render: isometric view, reset_camera
    cam = pl.camera
    np.testing.assert_allclose(scene.camera.position, cam.position, rtol=1e-12)
    np.testing.assert_allclose(scene.camera.focal_point, cam.focal_point, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(scene.camera.view_up, cam.up, rtol=1e-12)
    np.testing.assert_allclose(scene.camera.clipping_range, cam.clipping_range, rtol=1e-12)
    assert scene.camera.parallel_scale == pytest.approx(cam.parallel_scale, rel=1e-12)
    assert scene.camera == sk.Camera.framing(scene.bounds, window_size)


def test_given_camera_is_kept_and_clipped_only_when_it_has_no_range():
    fixed = sk.Camera(position=(0, 0, 9), clipping_range=(1, 2))
    assert sk.Scene(pv.Sphere(), camera=fixed).camera is fixed
    free = sk.Camera(position=(0, 0, 9))
    scene = sk.Scene(pv.Sphere(), camera=free)
    assert scene.camera == free.reset_clipping_range(scene.bounds)


# -- validation --------------------------------------------------------------------------------
@pytest.mark.parametrize("size", [(0, 10), (10,), (10.5, 10), "800x600", (20000, 10), (True, 10), None, (10, -1)])
def test_window_size_validation(size):
    with pytest.raises(
        sk.ValidationError, match=r"window_size must be \(width, height\), two integers in 1..16384, got"
    ):
        sk.Scene(pv.Sphere(), window_size=size)


def test_window_size_accepts_numpy_integers():
    assert sk.Scene(pv.Sphere(), window_size=np.array([64, 48])).window_size == (64, 48)


@pytest.mark.parametrize(
    "bg, match",
    [
        ((1, 2, 3), r"background must be an RGB triple with values in \[0, 1\]"),
        ("nocolour", "background must be an RGB triple of floats in"),
        ((0, 0), "background must be an RGB triple of floats in"),
    ],
)
def test_background_validation(bg, match):
    with pytest.raises(sk.ValidationError, match=match):
        sk.Scene(pv.Sphere(), background=bg)
    assert sk.Scene(pv.Sphere(), background="white").background == (1.0, 1.0, 1.0)


def test_other_scene_validation():
    with pytest.raises(sk.ValidationError, match="a Scene needs at least one mesh"):
        sk.Scene([])
    with pytest.raises(sk.ValidationError, match="material must be a shadekit Material, got 'red'"):
        sk.Scene(pv.Sphere(), material="red")
    with pytest.raises(sk.ValidationError, match="camera must be a shadekit Camera or None"):
        sk.Scene(pv.Sphere(), camera=pv.Camera())
    with pytest.raises(sk.ValidationError, match="each light must be one of AmbientLight, DirectionalLight"):
        sk.Scene(pv.Sphere(), lights=[sk.Headlight(), pv.Light()])
    with pytest.raises(sk.ValidationError, match="lights must be a light or a sequence of lights, got 'headlight'"):
        sk.Scene(pv.Sphere(), lights="headlight")
    with pytest.raises(sk.MeshError, match="expected a PyVista or VTK mesh, got str"):
        sk.Scene("sphere.ply")


def test_lights_single_or_sequence():
    head = sk.Headlight()
    assert sk.Scene(pv.Sphere(), lights=head).lights == (head,)
    assert sk.Scene(pv.Sphere(), lights=[head, sk.AmbientLight()]).lights == (head, sk.AmbientLight())


# -- replace ---------------------------------------------------------------------------------------
def test_replace_changes_only_what_is_asked():
    lights = (sk.Headlight(),)
    scene = sk.Scene(pv.Sphere(), sk.Material(color="red"), lights, window_size=(64, 48), background="white")
    other = scene.replace(background=(0, 0, 0))
    assert other.background == (0.0, 0.0, 0.0) and scene.background == (1.0, 1.0, 1.0)
    assert other.actors == scene.actors and other.lights == lights and other.window_size == (64, 48)
    assert other.camera == scene.camera
    assert scene.replace(lights=[]).lights == ()


def test_replace_frames_anew_when_the_camera_was_framed():
    scene = sk.Scene(pv.Sphere(), window_size=(64, 48))
    tall = scene.replace(window_size=(48, 96))
    assert tall.camera == sk.Camera.framing(scene.bounds, (48, 96)) != scene.camera
    moved = scene.replace(mesh=pv.Sphere(center=(5, 0, 0)))
    assert moved.camera.focal_point == pytest.approx((5, 0, 0), abs=1e-6)


def test_replace_keeps_a_given_camera_and_reclips_one_without_range():
    fixed = sk.Camera(position=(0, 0, 9), clipping_range=(1, 2))
    assert sk.Scene(pv.Sphere(), camera=fixed).replace(window_size=(10, 10)).camera is fixed
    free = sk.Camera(position=(0, 0, 9))
    big = sk.Scene(pv.Sphere(), camera=free).replace(mesh=pv.Sphere(radius=3))
    assert big.camera == free.reset_clipping_range(big.bounds)


def test_replace_mesh_with_material_and_refuses_unknown_keys():
    scene = sk.Scene(pv.Sphere())
    assert scene.replace(mesh=pv.Cube(), material=sk.Material(color="red")).actors[0].material.color == (1, 0, 0)
    with pytest.raises(sk.ValidationError, match=r"Scene.replace accepts .*, got \['size'\]"):
        scene.replace(size=(1, 1))
    with pytest.raises(sk.ValidationError, match="window_size must be"):
        scene.replace(window_size=(0, 1))


# -- the deprecated alias ---------------------------------------------------------------------------
def test_scene_from_plotter_is_a_deprecated_alias_of_scene_from_plotter_method(make_plotter):
    pl = make_plotter(window_size=(64, 48))
    pl.add_mesh(pv.Sphere(), color="tomato", specular=0.5)
    with pytest.warns(DeprecationWarning, match=r"scene_from_plotter is deprecated: use shadekit\.Scene\.from_plotter"):
        scene = sk.scene_from_plotter(pl)
    method = sk.Scene.from_plotter(pl)
    assert (scene.window_size, scene.lights, scene.camera, scene.background) == (
        method.window_size,
        method.lights,
        method.camera,
        method.background,
    )
    assert scene.actors[0].material == method.actors[0].material
    np.testing.assert_array_equal(scene.actors[0].mesh.points, method.actors[0].mesh.points)
