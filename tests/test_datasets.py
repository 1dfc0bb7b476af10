"""The data shipped with shadekit: the bunny scan, the default scene, and their loaders."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit import datasets

BUNNY = sk.DATA_DIR / "bunny.ply"


def test_the_data_lives_inside_the_package():
    assert sk.DATA_DIR.is_dir() and sk.DATA_DIR.parent.name == "shadekit"
    assert sk.DEFAULT_SCENE == sk.DATA_DIR / "default_scene.toml" and sk.DEFAULT_SCENE.is_file()
    assert sk.default_scene is datasets.default_scene and sk.bunny is datasets.bunny


def test_shipped_bunny_is_small_and_real():
    assert BUNNY.stat().st_size < 1_000_000
    bunny = sk.read_mesh(BUNNY)
    assert (bunny.n_points, bunny.n_cells) == (5002, 10000)
    assert bunny.is_all_triangles
    # the points VTK's own PLY reader finds in this file (VTK keeps them as float32)
    np.testing.assert_allclose(bunny.points, pv.read(BUNNY).points, atol=1e-7)
    assert bunny.points.dtype == np.float64


def test_bunny_is_the_shipped_scan():
    mesh, scan = sk.bunny(), sk.read_mesh(BUNNY)
    np.testing.assert_array_equal(mesh.points, scan.points)
    np.testing.assert_array_equal(mesh.regular_faces, scan.regular_faces)


def test_bunny_decimated_is_deterministic_and_smaller():
    coarse = sk.bunny(faces=500)
    assert coarse.n_cells == 500 and coarse.is_all_triangles
    np.testing.assert_array_equal(coarse.points, sk.bunny(faces=500).points)
    # still the bunny: the same box, within a few percent of its size
    np.testing.assert_allclose(coarse.bounds, sk.bunny().bounds, atol=0.05 * max(np.ptp(sk.bunny().points, axis=0)))


@pytest.mark.parametrize("faces", [3, 10001, 2.5, "many"])
def test_bunny_refuses_bad_face_counts(faces):
    with pytest.raises(sk.ValidationError, match="faces"):
        sk.bunny(faces=faces)


def test_default_scene():
    scene = sk.default_scene()
    assert [type(x) for x in scene.lights] == [sk.SpotLight, sk.DirectionalLight, sk.AmbientLight]
    assert scene.window_size == (400, 300)
    assert scene.actors[0].mesh.n_cells == 10000
    assert scene.actors[0].material.specular > 0
    assert scene.camera.view_up == (0.0, 1.0, 0.0)
    # framed: the focal point is the centre of the bunny's bounds
    b = np.array(scene.bounds)
    np.testing.assert_allclose(scene.camera.focal_point, (b[0::2] + b[1::2]) / 2)
    assert sk.default_scene(window_size=(80, 60)).window_size == (80, 60)
