"""sk.crosscheck against VTK's real offscreen renders: every light type, shading, projection and colouring.

Each test builds a small scene (small windows keep the VTK renders cheap), runs the whole
cross-check (VTK's lit render and G-buffer against shadekit's model and rasterizer) and
asserts the bars of the issue:

* ``gbuffer``: ``max_abs <= 1`` on every pixel VTK covers;
* ``raster``: ``within_1 >= 0.999`` of the pixels whose cell ids agree, and
  ``coverage_agreement >= 0.995``, ``id_agreement >= 0.99``, ``compared_fraction >= 0.99``;

and that enough pixels were compared for the bars to mean something.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk

SIZE = (96, 72)
SHINY = sk.Material(color=(0.9, 0.7, 0.5), ambient=0.2, diffuse=0.7, specular=0.5, specular_power=20)


def sphere():
    return pv.Sphere(radius=1.0, theta_resolution=32, phi_resolution=24)


def bunny():
    return sk.read_mesh(sk.DATA_DIR / "bunny.ply")


def assert_bars(report: sk.CrossCheckReport, min_pixels: int = 300) -> None:
    """The issue's bars, each checked explicitly, over a meaningful number of pixels."""
    detail = "\n" + report.table()
    assert report.passed, "\n".join(report.failures()) + detail
    for m in report.measurements:
        if m.check == "gbuffer":
            assert m.metrics.max_abs <= 1.0, detail
            assert m.metrics.pixels >= min_pixels, detail
        elif m.check == "raster":
            assert m.metrics.within_1 >= 0.999 and m.coverage_agreement >= 0.995, detail
            assert m.id_agreement >= 0.99 and dict((b.metric, b.value) for b in m.bars)["compared_fraction"] >= 0.99
            assert m.metrics.pixels >= min_pixels, detail
        counts = m.pixel_counts  # every pixel in exactly one category, none dropped
        parts = ("compared", "coverage_mismatch", "id_mismatch", "discontinuity", "left_out", "background")
        assert sum(counts[k] for k in parts) == counts["total"] == m.compared.size


def camera_for(mesh, parallel=False, direction=(-1, -1, -1), view_up=(0, 0, 1)):
    return sk.Camera.framing(mesh.bounds, SIZE, direction=direction, view_up=view_up, parallel_projection=parallel)


LIGHTS = {
    "ambient": [sk.AmbientLight(intensity=0.8)],
    "directional": [sk.DirectionalLight(direction=(1, 1, -1), color=(1.0, 0.9, 0.8))],
    "point-attenuation": [sk.PointLight(position=(-2, -1, 2), attenuation=(0.5, 0.3, 0.2))],
    "spot": [
        sk.SpotLight(
            position=(-2.5, -2.5, 2.5), focal_point=(0, 0, 0), cone_angle=15, exponent=3, attenuation=(1, 0, 0.05)
        ),
        sk.AmbientLight(intensity=0.3),
    ],
    "area-samples": [
        sk.AreaLight(center=(-1.5, -1.5, 2), edge1=(1, 0, 0), edge2=(0, 1, 0), samples=(3, 2), intensity=1.2)
    ],
    "headlight-alone": [sk.Headlight()],
    "camera-lights": [
        sk.DirectionalLight(direction=(0.3, -0.5, -1), frame="camera"),
        sk.PointLight(position=(0.5, 0.5, 1.2), frame="camera", intensity=0.6),
    ],
}


@pytest.mark.parametrize("name", list(LIGHTS))
def test_every_light_type(name):
    mesh = sphere()
    scene = sk.Scene(mesh, SHINY, LIGHTS[name], camera=camera_for(mesh), window_size=SIZE)
    report = sk.crosscheck(scene)
    assert_bars(report)
    assert report.shadings == ("flat", "gouraud", "phong")


@pytest.mark.parametrize("parallel", [False, True], ids=["perspective", "parallel"])
def test_projections_on_the_scanned_bunny(parallel):
    mesh = bunny()
    lights = [
        sk.SpotLight(position=(0.0, 0.9, 1.0), focal_point=(0.31, 0.24, 0.31), cone_angle=15, exponent=4),
        sk.DirectionalLight(direction=(0.8, -0.3, -0.5), intensity=0.7),
        sk.AmbientLight(intensity=0.5),
    ]
    camera = camera_for(mesh, parallel, direction=(0.6, -0.25, -1.0), view_up=(0, 1, 0))
    report = sk.crosscheck(sk.Scene(mesh, SHINY, lights, camera=camera, window_size=SIZE))
    assert_bars(report)


def test_open_mesh_seen_from_behind_is_lit_two_sided():
    bowl = pv.Sphere(radius=1.0, theta_resolution=32, phi_resolution=24, end_phi=100)  # open below
    camera = sk.Camera(position=(0.4, -0.3, -3.5), focal_point=(0, 0, 0.3), view_up=(0, 1, 0))
    lights = [sk.PointLight(position=(1.0, -1.0, -2.0)), sk.AmbientLight(intensity=0.2)]
    scene = sk.Scene(bowl, SHINY, lights, camera=camera, window_size=SIZE)
    back = ~sk.rasterize(scene).front_facing & sk.rasterize(scene).mask
    assert back.sum() > 500  # the inside of the bowl: back faces, lit with the flipped normal
    assert_bars(sk.crosscheck(scene))


def test_per_rgb_coefficients():
    mesh = sphere()
    material = sk.Material(
        color=(0.9, 0.8, 0.7),
        ambient=(0.3, 0.1, 0.2),
        diffuse=(0.4, 0.8, 0.6),
        specular=(0.6, 0.3, 0.1),
        specular_color=(1.0, 0.9, 0.8),
        specular_power=30,
    )
    lights = [sk.AmbientLight(color=(0.8, 0.9, 1.0), intensity=0.7), sk.DirectionalLight(direction=(1, 0.5, -1))]
    report = sk.crosscheck(sk.Scene(mesh, material, lights, camera=camera_for(mesh), window_size=SIZE))
    assert_bars(report)


@pytest.mark.parametrize("where", ["point", "cell"])
def test_scalar_coloured_meshes(where):
    mesh = sphere()
    values = mesh.points[:, 2] if where == "point" else mesh.cell_centers().points[:, 0]
    actor = sk.MeshActor(
        mesh, sk.Material(ambient=0.2, diffuse=0.8, specular=0.3, specular_power=15), scalars=values, cmap="viridis"
    )
    lights = [sk.DirectionalLight(direction=(1, 1, -1)), sk.AmbientLight(intensity=0.5)]
    report = sk.crosscheck(sk.Scene(actor, lights=lights, camera=camera_for(mesh), window_size=SIZE))
    assert_bars(report)


def test_several_meshes_in_one_scene():
    ball = sphere()
    box = pv.Cube(center=(0.9, 0.9, -0.3), x_length=1.2, y_length=1.2, z_length=1.2)
    bun = bunny().scale(3.0).translate((-1.8, -0.4, -0.8))
    actors = [
        sk.MeshActor(ball, SHINY),
        sk.MeshActor(box, sk.Material(color="steelblue", ambient=0.1, specular=0.2, specular_power=5)),
        sk.MeshActor(bun, sk.Material(color="white", diffuse=0.9)),
    ]
    scene = sk.Scene(
        actors,
        lights=[
            sk.DirectionalLight(direction=(1, 1, -1)),
            sk.PointLight(position=(-3, -3, 3)),
            sk.AmbientLight(intensity=0.3),
        ],
        window_size=SIZE,
    )
    report = sk.crosscheck(scene)
    assert_bars(report)
    mesh_ids = report["phong", "raster"].compared  # each mesh is seen and compared
    gb = sk.rasterize(scene)
    assert all((gb.actor[mesh_ids] == k).sum() > 100 for k in range(3))


def test_pyvista_default_light_kit_through_from_plotter(make_plotter):
    pl = make_plotter(window_size=SIZE)
    pl.add_mesh(sphere(), color="tan", specular=0.4, specular_power=15, smooth_shading=True)
    pl.camera_position = "xy"
    pl.camera.azimuth = 30
    report = sk.crosscheck(pl)
    # PyVista's light kit: a headlight, then key, fill and two back lights that follow the camera
    # (and VTK's ambient term, which ignores lights: L_a = 1)
    kinds = [(x["type"], x.get("frame")) for x in report.scene["lights"]]
    assert kinds == [("AmbientLight", None), ("Headlight", None)] + [("DirectionalLight", "camera")] * 4
    assert_bars(report)


def test_gouraud_reports_true_gouraud_against_vtks_lit_gouraud():
    """VTK's lit 'Gouraud' is per-fragment lighting: against true Gouraud a sharp highlight differs a lot."""
    coarse = pv.Sphere(radius=1.0, theta_resolution=10, phi_resolution=8)
    material = sk.Material(color="white", diffuse=0.5, specular=0.8, specular_power=60)
    scene = sk.Scene(
        coarse,
        material,
        [sk.DirectionalLight(direction=(0.2, 0.3, -1))],
        camera=sk.Camera(position=(0, 0, 5)),
        window_size=SIZE,
    )
    report = sk.crosscheck(scene, shadings="gouraud")
    assert_bars(report)
    assert [m.check for m in report.measurements] == ["gbuffer", "raster", "lit_gouraud", "textbook"]
    assert report["gouraud", "lit_gouraud"].metrics.max_abs > 30


def test_the_bars_catch_a_different_lighting_formula():
    """The textbook Phong specular (model="phong") is not VTK's headlight shortcut: under the raster bar the textbook check fails."""
    mesh = sphere()
    scene = sk.Scene(
        mesh,
        sk.Material(specular=0.8, specular_power=40),
        [sk.Headlight()],
        camera=sk.Camera(position=(0.5, 0.3, 4.0)),
        window_size=SIZE,
    )
    report = sk.crosscheck(scene, shadings="phong")
    assert_bars(report)
    textbook = report["phong", "textbook"]
    assert textbook.metrics.within_1 < 0.999 and textbook.metrics.max_abs > 5


def test_report_to_dict_and_save(tmp_path):
    import json

    report = sk.crosscheck(sk.default_scene(window_size=SIZE), shadings=("flat",))
    data = json.loads(json.dumps(report.to_dict()))
    assert data["passed"] and data["gl"]["vtk_version"].startswith("9.")
    assert set(data["shadings"]["flat"]) == {"gbuffer", "raster", "textbook"}
    files = report.save(tmp_path)
    assert len(files) == 3 * 3 + 2  # the pictures, index.html and report.json


def test_bad_arguments():
    scene = sk.default_scene(window_size=SIZE)
    with pytest.raises(sk.ValidationError, match="'toon'"):
        sk.crosscheck(scene, shadings=("phong", "toon"))
    with pytest.raises(sk.ValidationError, match="at least one"):
        sk.crosscheck(scene, shadings=())
    with pytest.raises(sk.ValidationError, match="Scene or a pyvista.Plotter"):
        sk.crosscheck(pv.Sphere())


@pytest.mark.slow
def test_default_scene_at_full_size():
    report = sk.crosscheck(sk.default_scene())
    assert report.passed, report.table()
    assert report["phong", "raster"].metrics.pixels > 15000
    assert np.isclose(report["phong", "raster"].coverage_agreement, 1.0, atol=0.005)


def test_vtk_gbuffer_does_not_depend_on_the_shading():
    """crosscheck reads VTK's G-buffer once: VTK draws the same pixels, ids and positions in every shading."""
    mesh = bunny()
    scene = sk.Scene(
        mesh,
        SHINY,
        [sk.Headlight()],
        camera=camera_for(mesh, direction=(0.6, -0.25, -1.0), view_up=(0, 1, 0)),
        window_size=SIZE,
    )
    flat, gouraud, phong = (sk.vtk_gbuffer(scene, s) for s in ("flat", "gouraud", "phong"))
    for other in (flat, gouraud):
        np.testing.assert_array_equal(other.cell_id, phong.cell_id)
        np.testing.assert_array_equal(other.position, phong.position)
        np.testing.assert_array_equal(other.front_facing, phong.front_facing)
    np.testing.assert_array_equal(gouraud.normal, phong.normal)
    assert phong.mask.sum() > 500


def test_a_mesh_far_from_the_origin_passes_every_bar():
    """A unit mesh at 1e5, whose float32 points step by 1/128 there: VTK draws it shifted to its centre and lights it
    in view coordinates, shadekit models the shift and lights VTK's pixels on the camera's rays (float64), so every
    bar holds. (VTK's value-pass positions, float32 world coordinates, had missed by up to 42 levels at 1e4.)"""
    far = pv.Sphere(center=(1e5, 0, 0), radius=0.5, theta_resolution=16, phi_resolution=12)
    report = sk.crosscheck(sk.Scene(far, lights=sk.Headlight(), window_size=(64, 48)))
    assert report.passed and report.not_checked == ()
    assert max(m.metrics.max_abs for m in report.measurements if m.check == "gbuffer") <= 0.5
