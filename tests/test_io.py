"""Reading mesh files (pymeshlab first, then VTK) and TOML scene files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pymeshlab
import pytest
import pyvista as pv

import shadekit as sk

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "scenes"
BUNNY = sk.DATA_DIR / "bunny.ply"


# -- meshes ----------------------------------------------------------------------------


def test_obj_quads_are_read_by_pymeshlab_as_triangles(tmp_path):
    path = tmp_path / "quad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
    mesh = sk.read_mesh(path)
    assert mesh.n_points == 4 and mesh.n_cells == 2 and mesh.is_all_triangles
    assert mesh.area == pytest.approx(1.0)


def test_vertex_colours_come_back_as_rgb(tmp_path):
    ms = pymeshlab.MeshSet()
    colors = np.array([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]], dtype=np.float64)
    ms.add_mesh(
        pymeshlab.Mesh(
            vertex_matrix=np.eye(3), face_matrix=np.array([[0, 1, 2]], dtype=np.int32), v_color_matrix=colors
        )
    )
    path = tmp_path / "colored.ply"
    ms.save_current_mesh(str(path))
    mesh = sk.read_mesh(path)
    assert mesh.point_data["RGB"].tolist() == [[255, 0, 0], [0, 255, 0], [0, 0, 255]]
    assert sk.MeshActor(mesh, scalars="RGB").colors()[0] == "point"


def test_vtk_only_formats_fall_back_to_pyvista(tmp_path):
    path = tmp_path / "sphere.vtp"
    sphere = pv.Sphere(theta_resolution=8, phi_resolution=8)
    sphere.point_data["height"] = sphere.points[:, 2]
    sphere.save(path)
    mesh = sk.read_mesh(path)
    assert mesh.n_cells == sphere.n_cells
    np.testing.assert_allclose(mesh.point_data["height"], sphere.points[:, 2])


def test_volumetric_file_gives_its_surface(tmp_path):
    path = tmp_path / "grid.vtu"
    pv.ImageData(dimensions=(3, 3, 3)).cast_to_unstructured_grid().save(path)
    mesh = sk.read_mesh(path)
    assert isinstance(mesh, pv.PolyData) and mesh.n_cells == 24  # 6 faces x 4 quads


def test_missing_file_is_a_mesh_error(tmp_path):
    with pytest.raises(sk.MeshError, match="does not exist"):
        sk.read_mesh(tmp_path / "nothing.ply")


def test_unknown_format_names_both_readers(tmp_path):
    path = tmp_path / "garbage.xyz123"
    path.write_bytes(b"\x00\x01 not a mesh")
    with pytest.raises(sk.MeshError, match=r"cannot read mesh file .*pymeshlab does not know .* pyvista\.read says"):
        sk.read_mesh(path)


@pytest.mark.parametrize("binary", [True, False], ids=["binary", "ascii"])
def test_ply_of_mixed_polygons_passes_the_structure_check(tmp_path, binary):
    quad_and_triangle = pv.PolyData(
        np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0.0]]), faces=[4, 0, 1, 2, 3, 3, 1, 4, 2]
    )
    quad_and_triangle.save(tmp_path / "mixed.ply", binary=binary)  # VTK writes the quad as one face of 4
    mesh = sk.read_mesh(tmp_path / "mixed.ply")
    assert (mesh.n_points, mesh.n_cells) == (5, 3) and mesh.area == pytest.approx(1.5)


def test_vtk_reader_log_stays_off_the_terminal(tmp_path, capfd):
    pv.Sphere().save(tmp_path / "whole.vtp")
    data = (tmp_path / "whole.vtp").read_bytes()
    (tmp_path / "cut.vtp").write_bytes(data[: len(data) // 2])
    with pytest.raises(sk.MeshError, match=r"cut\.vtp': VTK's reader says 'Error parsing XML"):
        sk.read_mesh(tmp_path / "cut.vtp")
    assert capfd.readouterr() == ("", "")


def test_mesh_cell_data_survive_the_child_process(tmp_path):
    cube = pv.Cube().triangulate()
    cube.cell_data["id"] = np.arange(cube.n_cells, dtype=np.int32)
    cube.save(tmp_path / "cube.vtk")
    mesh = sk.read_mesh(tmp_path / "cube.vtk")
    assert mesh.cell_data["id"].tolist() == list(range(12)) and mesh.cell_data["id"].dtype == np.int32


def test_points_without_faces_are_refused(tmp_path):
    path = tmp_path / "cloud.vtp"
    pv.PolyData(np.random.default_rng(0).random((10, 3))).save(path)
    with pytest.raises(sk.MeshError, match="no polygons"):
        sk.read_mesh(path)


# -- scene files -----------------------------------------------------------------------


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_example_scenes_load(path):
    scene = sk.read_scene(path)
    assert scene.actors and scene.lights


def write(tmp_path, text, name="scene.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_every_light_type_and_key(tmp_path):
    path = write(
        tmp_path,
        f"""
window_size = [64, 48]
background = "white"
[[mesh]]
file = "{BUNNY.as_posix()}"
[mesh.material]
ambient = [0.1, 0.2, 0.3]
specular_power = 12
[[lights]]
type = "ambient"
intensity = 0.3
[[lights]]
type = "directional"
direction = [0, 0, -2]
frame = "camera"
[[lights]]
type = "point"
position = [1, 2, 3]
attenuation = [1, 0.5, 0.25]
[[lights]]
type = "spot"
position = [0, 0, 2]
focal_point = [0, 0, 0]
cone_angle = 20
exponent = 3
[[lights]]
type = "area"
center = [0, 1, 0]
edge1 = [1, 0, 0]
edge2 = [0, 0, 1]
samples = [2, 3]
[[lights]]
type = "headlight"
color = "red"
[camera]
position = [0, 0, 3]
focal_point = [0.3, 0.2, 0.3]
parallel_projection = true
parallel_scale = 0.5
""",
    )
    scene = sk.read_scene(path)
    amb, dirl, point, spot, area, head = scene.lights
    assert amb == sk.AmbientLight(intensity=0.3)
    assert dirl.direction == (0.0, 0.0, -1.0) and dirl.frame == "camera"
    assert point.attenuation == (1.0, 0.5, 0.25)
    assert (spot.cone_angle, spot.exponent) == (20.0, 3.0)
    assert area.samples == (2, 3)
    assert head.color == (1.0, 0.0, 0.0)
    assert scene.actors[0].material.ambient == (0.1, 0.2, 0.3)
    assert scene.camera.parallel_projection and scene.camera.parallel_scale == 0.5
    assert scene.background == (1.0, 1.0, 1.0)


def test_scene_file_light_types_name_every_light_class():
    from shadekit.io import SCENE_FILE_LIGHT_TYPES
    from shadekit.lights import LIGHT_CLASSES

    assert sorted(SCENE_FILE_LIGHT_TYPES) == ["ambient", "area", "directional", "headlight", "point", "spot"]
    assert set(SCENE_FILE_LIGHT_TYPES.values()) == set(LIGHT_CLASSES)


def test_mesh_path_is_relative_to_the_scene_file(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "b.ply").write_bytes(BUNNY.read_bytes())
    path = write(
        tmp_path, '[[mesh]]\nfile = "meshes/b.ply"\n[[mesh]]\nfile = "meshes/b.ply"\n[mesh.material]\ncolor = "red"\n'
    )
    scene = sk.read_scene(path)
    assert len(scene.actors) == 2
    assert scene.actors[0].material == sk.Material() and scene.actors[1].material.color == (1.0, 0.0, 0.0)


def test_scalars_keys_reach_the_mesh_actor(tmp_path):
    sphere = pv.Sphere(theta_resolution=8, phi_resolution=8)
    sphere.point_data["height"] = sphere.points[:, 2]
    sphere.save(tmp_path / "s.vtp")
    scene = sk.read_scene(
        write(tmp_path, '[[mesh]]\nfile = "s.vtp"\nscalars = "height"\ncmap = "gray"\nclim = [-0.5, 0.5]\n')
    )
    actor = scene.actors[0]
    assert (actor.scalars, actor.cmap, actor.clim) == ("height", "gray", (-0.5, 0.5))


def test_feature_angle_splits_the_mesh_at_sharp_edges(tmp_path):
    pv.Cube().triangulate().save(tmp_path / "cube.vtp")
    smooth = sk.read_scene(write(tmp_path, '[[mesh]]\nfile = "cube.vtp"\n')).actors[0]
    hard = sk.read_scene(write(tmp_path, '[[mesh]]\nfile = "cube.vtp"\nfeature_angle = 30\n')).actors[0]
    assert hard.feature_angle == 30
    assert (smooth.mesh.n_points, hard.mesh.n_points) == (8, 24)  # each corner split into its 3 faces


@pytest.mark.parametrize(
    "text, error, message",
    [
        ("", sk.ValidationError, r"needs at least one \[\[mesh\]\]"),
        ("{mesh}\n[lights]\n", sk.ValidationError, "array of tables"),
        ("[[mesh]]\nfile = 3\n", sk.ValidationError, r"mesh\[0\] needs 'file'"),
        ('[[mesh]]\nfile = "nope.ply"\n', sk.MeshError, r"mesh\[0\] file = 'nope.ply'.*does not exist"),
        ('{mesh}\ncolour = "red"\n', sk.ValidationError, r"unknown key 'colour' \(= 'red'\)"),
        ("{mesh}\n[mesh.material]\nspecular = -1\n", sk.ValidationError, r"mesh\[0\] material: .*specular"),
        ("{mesh}\nwindow = 3\n", sk.ValidationError, "unknown key 'window'"),
        ("windowsize = [3, 3]\n{mesh}", sk.ValidationError, "unknown top-level key 'windowsize'"),
        ("window_size = [0, 3]\n{mesh}", sk.ValidationError, "window_size"),
        ('{mesh}\n[[lights]]\ntype = "laser"\n', sk.ValidationError, r"lights\[0\] 'type' must be one of .*'laser'"),
        ("{mesh}\n[[lights]]\nposition = [0, 0, 1]\n", sk.ValidationError, r"lights\[0\] 'type'.*None"),
        (
            '{mesh}\n[[lights]]\ntype = "spot"\ncone_angle = 95\n',
            sk.ValidationError,
            r"lights\[0\] \(spot\): SpotLight cone_angle must be in \(0, 90\).*95",
        ),
        (
            '{mesh}\n[[lights]]\ntype = "point"\ndirection = [0, 0, 1]\n',
            sk.ValidationError,
            r"lights\[0\] \(point\) unknown key 'direction'",
        ),
        (
            "{mesh}\n[camera]\nposition = [0, 0, 0]\nfocal_point = [0, 0, 0]\n",
            sk.ValidationError,
            "camera: Camera position and focal_point must differ",
        ),
        (
            "{mesh}\n[camera]\ndirection = [0, 0, -1]\nposition = [0, 0, 5]\n",
            sk.ValidationError,
            r"camera \(framed along 'direction'\) unknown key 'position'",
        ),
        ("camera = 3\n{mesh}", sk.ValidationError, "camera must be a table"),
        ("[[mesh]\n", sk.ValidationError, "not valid TOML"),
    ],
)
def test_bad_scene_files_name_the_key_and_value(tmp_path, text, error, message):
    path = write(tmp_path, text.replace("{mesh}", f'[[mesh]]\nfile = "{BUNNY.as_posix()}"'))
    with pytest.raises(error, match=message) as info:
        sk.read_scene(path)
    assert str(path) in str(info.value)


def test_missing_scene_file(tmp_path):
    with pytest.raises(sk.ValidationError, match="does not exist"):
        sk.read_scene(tmp_path / "none.toml")


def test_scene_from_dict():
    scene = sk.scene_from_dict(
        {"mesh": [{"file": "bunny.ply"}], "lights": [{"type": "headlight"}]}, base_dir=sk.DATA_DIR
    )
    assert isinstance(scene.lights[0], sk.Headlight)
