"""The gallery's default scenes (shadekit.gallery.scenes) and the difference maps of its panels."""

from __future__ import annotations

import numpy as np
import pytest

import shadekit as sk
from shadekit import gallery
from shadekit.gallery.scenes import masked_difference


def test_bunny_scene_frames_the_shipped_bunny():
    scene = gallery.bunny_scene()
    assert scene.window_size == gallery.PANEL_SIZE and scene.background == gallery.BACKGROUND
    (actor,) = scene.actors
    assert actor.material == gallery.BUNNY_MATERIAL and scene.lights == gallery.BUNNY_LIGHTS
    np.testing.assert_array_equal(actor.mesh.points, sk.bunny().points)
    b = np.array(actor.mesh.bounds)
    np.testing.assert_allclose(scene.camera.focal_point, (b[0::2] + b[1::2]) / 2)
    assert gallery.bunny_scene(faces=800).actors[0].mesh.n_cells == 800


def test_ground_scene_stands_the_bunny_on_the_floor():
    floor, rabbit = gallery.ground_scene(()).actors
    assert floor.material == gallery.FLOOR_MATERIAL and rabbit.material == gallery.GROUND_BUNNY_MATERIAL
    assert floor.mesh.bounds[2] == floor.mesh.bounds[3] == pytest.approx(rabbit.mesh.bounds[2])


def test_sphere_scene_exact_normals_are_the_spheres():
    scene = gallery.sphere_scene(sk.Material(), sk.Headlight(), (32, 32), resolution=(12, 8), normals="mesh")
    surf = scene.actors[0].surface()
    np.testing.assert_allclose(
        surf.point_normals, surf.points / np.linalg.norm(surf.points, axis=1)[:, None], atol=1e-6
    )


def test_highlight_scene_mirrors_the_view_into_the_light_at_a_triangles_centroid():
    scene = gallery.highlight_scene((64, 64))
    surf = scene.actors[0].surface()
    ambient, key = scene.lights
    assert isinstance(ambient, sk.AmbientLight) and isinstance(key, sk.DirectionalLight)
    to_light = -np.asarray(key.direction) / np.linalg.norm(key.direction)
    centres = surf.cell_centers
    view = np.asarray(scene.camera.position) - centres
    view /= np.linalg.norm(view, axis=1)[:, None]
    n = centres / np.linalg.norm(centres, axis=1)[:, None]
    mirrored = 2.0 * np.sum(n * view, axis=1)[:, None] * n - view
    # exactly one centroid reflects the view into the light
    assert np.count_nonzero(np.sum(mirrored * to_light, axis=1) > 1 - 1e-9) == 1


def test_masked_difference_shows_the_largest_channel_only_where_asked():
    a = np.zeros((2, 2, 3))
    b = a.copy()
    b[0, 0] = (0.2, 0.6, 0.0)
    b[1, 1] = 1.0
    where = np.array([[True, True], [False, True]])
    diff = masked_difference(a, b, where)
    np.testing.assert_array_equal(diff.mask, ~where)
    np.testing.assert_allclose(diff.filled(-1), [[0.6 * 255, 0.0], [-1, 255.0]])
