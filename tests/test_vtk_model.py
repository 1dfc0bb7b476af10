"""shadekit's model="vtk" predicts VTK's pixels: the G-buffer bar of the cross-check.

For each scene, VTK renders the lit image and, from the same pipeline, its own per-pixel
positions and cell ids (value passes and an id pass). shadekit's shaders with
``model="vtk"`` on those pixels (:meth:`VTKGBuffer.to_gbuffer <shadekit.VTKGBuffer.to_gbuffer>`,
the route of the cross-check's ``gbuffer`` check) must give VTK's 8-bit pixels within one
level on every covered pixel. The expected values are VTK's own framebuffer; the
framebuffer quantises, so the prediction is ``rgb_to_uint8(clip(total))`` (VTK's rounding).
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit.raster import shade

WINDOW = (160, 120)
BAR = 1  # 8-bit levels, on every covered pixel


def _sphere() -> pv.PolyData:
    return pv.Sphere(radius=0.5, theta_resolution=24, phi_resolution=24)


def _plane() -> pv.PolyData:
    """An open mesh: a square in z = 0 with normals +z."""
    return pv.Plane(i_size=1.0, j_size=1.0, i_resolution=6, j_resolution=6)


def _gbuffer_vs_vtk(scene: sk.Scene, shading: str, model: str = "vtk") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(|prediction - VTK| per covered pixel and channel, VTK's covered pixels, mask) from one VTK pipeline."""
    with sk.VTKPipeline(scene, shading) as vtk_scene:
        image = vtk_scene.lit()
        gb = vtk_scene.gbuffer(normals=False)
    rgb, _ = shade(gb.to_gbuffer(scene), scene, shading, model)  # in VTK's pixel order, gb.mask's
    predicted = sk.rgb_to_uint8(np.clip(rgb, 0.0, 1.0)).astype(np.float64)
    vtk_pixels = image[gb.mask].astype(np.float64)
    return np.abs(predicted - vtk_pixels), vtk_pixels, gb.mask


def _assert_bar(scene: sk.Scene, shading: str, min_range: float = 40.0) -> None:
    diff, vtk_pixels, mask = _gbuffer_vs_vtk(scene, shading)
    assert mask.sum() > 0.1 * mask.size, "the mesh must cover a good part of the window"
    # the scene must exercise the lighting: VTK's pixels span a range of levels
    assert np.ptp(vtk_pixels.mean(axis=1)) >= min_range
    assert diff.max() <= BAR, f"max_abs {diff.max()} levels (mean {diff.mean():.4f})"


_SHINY = sk.Material(color=(0.9, 0.6, 0.3), ambient=0.15, diffuse=0.7, specular=0.5, specular_power=25)

CASES = {
    "directional": dict(lights=[sk.AmbientLight(intensity=0.4), sk.DirectionalLight((-1, -1, -2))]),
    "point with attenuation": dict(lights=[sk.PointLight((0.6, 0.8, 1.5), attenuation=(0.5, 0.3, 0.4))]),
    "spot with attenuation and exponent": dict(
        lights=[sk.SpotLight((0.2, 0.3, 1.5), (0, 0, 0), cone_angle=20, exponent=4, attenuation=(1, 0.2, 0.3))],
        min_range=100,
    ),
    "headlight alone": dict(lights=[sk.Headlight(color=(1.0, 0.9, 0.8))]),
    "headlight and a dark light (no shortcut)": dict(
        lights=[sk.Headlight(), sk.DirectionalLight((1, 0, 0), intensity=0.0)]
    ),
    "camera lights": dict(
        lights=[
            sk.DirectionalLight((0.3, -0.4, -1), frame="camera", intensity=0.7),
            sk.PointLight((-0.5, 0.6, 1.2), attenuation=(1, 0, 0.3), frame="camera"),
            sk.SpotLight((0.4, 0.2, 1.0), (0, 0, 0), cone_angle=25, exponent=2, frame="camera"),
        ]
    ),
    "several lights": dict(
        lights=[
            sk.AmbientLight(color=(0.3, 0.4, 0.5), intensity=0.5),
            sk.DirectionalLight((-1, -1, -1), color=(1, 0.8, 0.6), intensity=0.6),
            sk.PointLight((-1, 1, 1), attenuation=(1, 0.1, 0.1), color=(0.4, 0.6, 1.0)),
            sk.SpotLight((0, -1.5, 1), (0, 0, 0), cone_angle=30, exponent=1, intensity=0.8),
            sk.Headlight(intensity=0.3),
        ]
    ),
    "area light as samples": dict(
        lights=[sk.AreaLight(center=(0, 1, 1.5), edge1=(1, 0, 0), edge2=(0, 0.4, -0.3), samples=(3, 2))]
    ),
    "per-RGB coefficients": dict(
        lights=[
            sk.AmbientLight(color=(1.0, 0.6, 0.3), intensity=0.7),
            sk.DirectionalLight((-1, -0.5, -1), color=(0.9, 1.0, 0.7)),
        ],
        material=sk.Material(
            color=(0.8, 0.7, 0.5),
            ambient=(0.1, 0.3, 0.2),
            diffuse=(0.5, 0.9, 0.7),
            specular=(0.6, 0.2, 0.4),
            specular_color=(1.0, 0.9, 0.6),
            specular_power=12,
        ),
    ),
    "no light (VTK draws unlit)": dict(lights=[sk.AmbientLight(intensity=0.5)], min_range=0),
    "ambient light above 1 (k_a L_a > 1, VTK clamps coefficients: folded into the colour)": dict(
        lights=[
            sk.AmbientLight(color=(1.0, 0.8, 0.6), intensity=1.5),
            sk.DirectionalLight((-1, -1, -1), intensity=0.4),
        ],
        material=sk.Material(color=(0.4, 0.3, 0.2), ambient=0.9, diffuse=0.6, specular=0.5, specular_power=8),
    ),
}


@pytest.mark.parametrize("shading", ["flat", "phong"])
@pytest.mark.parametrize("case", sorted(CASES))
def test_lights_on_a_sphere(case: str, shading: str) -> None:
    spec = dict(CASES[case])
    min_range = spec.pop("min_range", 40.0)
    material = spec.pop("material", _SHINY)
    scene = sk.Scene(_sphere(), material, spec["lights"], window_size=WINDOW)
    _assert_bar(scene, shading, min_range)


@pytest.mark.parametrize("power", [1.0, 4.0, 30.0, 128.0])
def test_specular_powers(power: float) -> None:
    material = sk.Material(color=(0.6, 0.7, 0.9), diffuse=0.4, specular=0.9, specular_power=power)
    scene = sk.Scene(
        _sphere(), material, [sk.PointLight((0.8, 0.8, 1.5), attenuation=(1, 0.05, 0.05))], window_size=WINDOW
    )
    _assert_bar(scene, "phong")


@pytest.mark.parametrize("shading", ["flat", "phong"])
def test_open_mesh_seen_from_behind(shading: str) -> None:
    """Back faces flip the normal: a plane lit from behind, seen from behind, is lit."""
    camera = sk.Camera(position=(0.4, 0.3, -2.0), focal_point=(0, 0, 0))
    lights = [sk.PointLight((0.3, -0.2, -1.0), attenuation=(1, 0.5, 0.5)), sk.DirectionalLight((0.2, 0.3, 1.0))]
    scene = sk.Scene(_plane(), _SHINY, lights, camera=camera, window_size=WINDOW)
    with sk.VTKPipeline(scene, shading) as vtk_scene:
        gb = vtk_scene.gbuffer()
    assert not gb.front_facing[gb.mask].any()
    assert np.allclose(gb.normal[gb.mask], (0, 0, -1), atol=1e-6)
    _assert_bar(scene, shading)


@pytest.mark.parametrize(
    "light",
    [sk.DirectionalLight((-1, -1, -1)), sk.Headlight(), sk.PointLight((0.5, 0.5, 1.0), attenuation=(1, 0, 0.5))],
)
def test_parallel_projection(light) -> None:
    camera = sk.Camera(position=(0.5, 0.4, 2.5), focal_point=(0, 0, 0), parallel_projection=True, parallel_scale=0.6)
    scene = sk.Scene(_sphere(), _SHINY, [light], camera=camera, window_size=WINDOW)
    _assert_bar(scene, "phong")


def test_parallel_projection_departs_from_the_textbook_model() -> None:
    """VTK's specular view vector points to the camera even in parallel projection:
    the textbook model's parallel v misses VTK's pixels by many levels, model="vtk" does not."""
    camera = sk.Camera(position=(0.3, 0.2, 1.5), focal_point=(0, 0, 0), parallel_projection=True, parallel_scale=0.6)
    material = sk.Material(diffuse=0.3, specular=1.0, specular_power=40)
    scene = sk.Scene(_sphere(), material, [sk.DirectionalLight((-1, -1, -1))], camera=camera, window_size=WINDOW)
    vtk_diff, _, _ = _gbuffer_vs_vtk(scene, "phong", "vtk")
    textbook_diff, _, _ = _gbuffer_vs_vtk(scene, "phong", "phong")
    assert vtk_diff.max() <= BAR
    assert textbook_diff.max() >= 20


@pytest.mark.parametrize("shading", ["flat", "phong"])
@pytest.mark.parametrize("association", ["point", "cell"])
def test_scalar_coloured_mesh(association: str, shading: str) -> None:
    mesh = _sphere()
    values = mesh.points[:, 2] + mesh.points[:, 0] if association == "point" else np.arange(mesh.n_cells) % 9
    actor = sk.MeshActor(
        mesh,
        sk.Material(ambient=0.3, diffuse=0.7, specular=0.4, specular_power=15),
        scalars=values,
        cmap="coolwarm",
        preference=association,
    )
    lights = [sk.AmbientLight(intensity=0.8), sk.DirectionalLight((-1, -1, -1)), sk.PointLight((1, -1, 1))]
    _assert_bar(sk.Scene(actor, lights=lights, window_size=WINDOW), shading)


def test_scalar_colours_with_ambient_above_diffuse() -> None:
    """VTK's default scalar material mode still colours both terms when ambient > diffuse."""
    mesh = _sphere()
    actor = sk.MeshActor(mesh, sk.Material(ambient=0.8, diffuse=0.3), scalars=mesh.points[:, 1], cmap="viridis")
    scene = sk.Scene(
        actor, lights=[sk.AmbientLight(intensity=0.9), sk.DirectionalLight((0, -1, -1))], window_size=WINDOW
    )
    _assert_bar(scene, "phong")


def test_several_meshes() -> None:
    left = _sphere().translate((-0.6, 0, 0))
    right = pv.Cube(center=(0.6, 0.1, 0), x_length=0.7, y_length=0.7, z_length=0.7).rotate_z(30)
    actors = [
        sk.MeshActor(left, _SHINY),
        sk.MeshActor(right, sk.Material(color=(0.3, 0.8, 0.4), ambient=0.2, specular=0.7, specular_power=60)),
    ]
    lights = [sk.AmbientLight(intensity=0.5), sk.DirectionalLight((-1, -2, -1)), sk.PointLight((0, 1, 1.5))]
    scene = sk.Scene(actors, lights=lights, window_size=WINDOW)
    for shading in ("flat", "phong"):
        _assert_bar(scene, shading)


def test_headlight_shortcut_departs_from_the_textbook_model() -> None:
    """With a headlight alone VTK's specular is ``n_z ** alpha``, not ``(r.v) ** alpha``: the
    textbook model misses VTK's pixels by many levels (so this check can fail), model="vtk" does not."""
    material = sk.Material(color=(0.3, 0.3, 0.3), diffuse=0.3, specular=0.8, specular_power=10)
    scene = sk.Scene(_sphere(), material, [sk.Headlight()], window_size=WINDOW)
    textbook_diff, _, _ = _gbuffer_vs_vtk(scene, "phong", "phong")
    vtk_diff, _, _ = _gbuffer_vs_vtk(scene, "phong", "vtk")
    assert vtk_diff.max() <= BAR
    assert textbook_diff.max() >= 20


@pytest.mark.parametrize("shading", ["flat", "phong"])
def test_pyvista_default_light_kit(shading: str) -> None:
    """PyVista's light kit (a headlight and four camera lights), as Scene.from_plotter reads it."""
    pl = pv.Plotter(off_screen=True, window_size=WINDOW)
    pl.add_mesh(_sphere(), color="tan", ambient=0.2, specular=0.6, specular_power=15, smooth_shading=True)
    scene = sk.Scene.from_plotter(pl)
    pl.close()
    assert len(scene.lights) == 6
    _assert_bar(scene, shading)
