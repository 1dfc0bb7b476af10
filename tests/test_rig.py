"""The default light rig (placed relative to the mesh's size) and baking lighting into PLY, VTP and glTF."""

from __future__ import annotations

import base64
import json

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit.rig import BAKE_FORMATS, UINT8_NAME, bake, mesh_scene, save_baked


def _mean_shade(mesh: pv.PolyData, shading: str) -> float:
    return float(np.mean(bake(mesh_scene(mesh), shading)["shade_rgb"]))


@pytest.mark.parametrize("shading", ["flat", "gouraud"])
def test_a_mesh_1000x_the_bunny_bakes_as_bright_as_the_bunny(shading):
    bunny = sk.bunny()
    small, large = _mean_shade(bunny, shading), _mean_shade(bunny.scale(1000), shading)
    assert small > 0.2
    assert large == pytest.approx(small, rel=0.02)


def test_the_bunny_scene_lights_on_a_large_mesh_were_darker():
    """What the rig fixes: the built-in scene's spot (with fall-off) placed for the bunny, on a mesh 1000x its size."""
    scene, bunny = sk.default_scene(), sk.bunny()
    old = scene.replace(mesh=bunny.scale(1000), material=scene.actors[0].material, camera=None)
    old_mean = float(np.mean(sk.shade_points(old)[0]["shade_rgb"]))
    assert old_mean < 0.85 * _mean_shade(bunny.scale(1000), "gouraud")


def test_the_rig_scales_and_moves_with_the_bounds():
    lights = sk.default_lights((0, 2, 0, 2, 0, 2))
    moved = sk.default_lights((10, 14, 10, 14, 10, 14))
    assert [type(lt).__name__ for lt in lights] == ["AmbientLight", "PointLight", "DirectionalLight"]
    key, key2 = np.array(lights[1].position), np.array(moved[1].position)
    assert np.allclose(key2 - 12, 2 * (key - 1))  # about the centre, twice as far for twice the size
    assert lights[1].attenuation == (1.0, 0.0, 0.0) and lights[2] == moved[2]


@pytest.mark.parametrize(
    "bounds, message",
    [
        ((0, 1, 0, 1), "bounds"),
        ((1, 0, 0, 1, 0, 1), "min <= max"),
        ((0, np.nan, 0, 1, 0, 1), "bounds"),
    ],
)
def test_bad_bounds_are_refused(bounds, message):
    with pytest.raises(sk.ValidationError, match=message):
        sk.default_lights(bounds)


def test_a_point_mesh_gets_lights_one_unit_away():
    key = sk.default_lights((1, 1, 2, 2, 3, 3))[1]
    assert np.linalg.norm(np.subtract(key.position, (1, 2, 3))) == pytest.approx(3.0)


def test_bake_merges_several_meshes_and_sums_their_overflow():
    scene = sk.Scene(
        [pv.Sphere(), pv.Cube(center=(3, 0, 0))], sk.rig.MATERIAL, sk.default_lights((-1, 4, -1, 1, -1, 1))
    )
    baked = bake(scene, "flat")
    assert baked.n_cells == pv.Sphere().n_cells + 6
    parts = sk.shade_cells(scene)
    assert baked.field_data["shade_overflow"][0] == sum(p.field_data["shade_overflow"][0] for p in parts)


def test_bake_refuses_phong_shading():
    with pytest.raises(sk.ValidationError, match="'flat', 'gouraud'"):
        bake(mesh_scene(pv.Sphere()), "phong")


@pytest.mark.parametrize("shading", ["flat", "gouraud"])
def test_ply_keeps_the_8bit_colours(tmp_path, shading):
    baked = bake(mesh_scene(sk.bunny(faces=500)), shading)
    path = save_baked(baked, tmp_path / "b.ply")
    back = pv.read(path)
    data = back.cell_data if shading == "flat" else back.point_data
    expected = baked.cell_data[UINT8_NAME] if shading == "flat" else baked.point_data[UINT8_NAME]
    colors = next(np.asarray(data[k]) for k in data.keys() if np.asarray(data[k]).dtype == np.uint8)
    assert np.array_equal(colors[:, :3], expected)


def test_vtp_keeps_every_shade_array(tmp_path):
    baked = bake(mesh_scene(pv.Sphere()), "gouraud")
    back = pv.read(save_baked(baked, tmp_path / "b.vtp"))
    for name in ("shade_rgb", "shade_ambient", "shade_diffuse", "shade_specular", UINT8_NAME):
        assert np.array_equal(back.point_data[name], baked.point_data[name]), name
    assert back.field_data["shade_overflow"][0] == baked.field_data["shade_overflow"][0]


def _gltf_colors(path) -> np.ndarray:
    doc = json.loads(path.read_text())
    accessor = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"]]
    view = doc["bufferViews"][accessor["bufferView"]]
    raw = base64.b64decode(doc["buffers"][view["buffer"]]["uri"].split(",", 1)[1])
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    assert accessor["componentType"] == 5121 and accessor["normalized"]  # unsigned bytes, as 0..1
    width = {"VEC3": 3, "VEC4": 4}[accessor["type"]]
    return np.frombuffer(raw, np.uint8, accessor["count"] * width, start).reshape(-1, width)[:, :3]


@pytest.mark.parametrize("shading", ["flat", "gouraud"])
def test_gltf_carries_the_baked_colours_on_a_white_material(tmp_path, shading):
    baked = bake(mesh_scene(pv.Sphere(theta_resolution=10, phi_resolution=10)), shading)
    path = save_baked(baked, tmp_path / "b.gltf")
    colors = _gltf_colors(path)
    if shading == "gouraud":
        assert np.array_equal(colors, baked.point_data[UINT8_NAME])
    else:  # every cell on its own three vertices, all of the cell's colour
        assert len(colors) == 3 * baked.n_cells
        assert np.array_equal(colors, np.repeat(baked.cell_data[UINT8_NAME], 3, axis=0))
    material = json.loads(path.read_text())["materials"][0]["pbrMetallicRoughness"]
    assert material["baseColorFactor"] == [1.0, 1.0, 1.0, 1.0]


@pytest.mark.parametrize(
    "name, message",
    [
        ("b.obj", ".ply, .vtp, .gltf"),
        ("missing/b.ply", "does not exist"),
        ("dir.vtp", "is a folder"),
    ],
)
def test_save_baked_refuses_bad_paths_and_writes_nothing(tmp_path, name, message):
    (tmp_path / "dir.vtp").mkdir()
    baked = bake(mesh_scene(pv.Sphere()), "flat")
    before = sorted(tmp_path.iterdir())
    with pytest.raises(sk.ValidationError, match=message):
        save_baked(baked, tmp_path / name)
    assert sorted(tmp_path.iterdir()) == before


def test_every_format_is_described():
    assert sorted(BAKE_FORMATS) == [".gltf", ".ply", ".vtp"]
