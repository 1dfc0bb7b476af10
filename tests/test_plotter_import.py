"""Scene.from_plotter: a pyvista.Plotter read into a Scene renders in VTK as the plotter does."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit.raster import shade

WINDOW = (200, 150)


def _plotter(multi_samples: int = 0, **kwargs) -> pv.Plotter:
    pl = pv.Plotter(off_screen=True, window_size=WINDOW, **kwargs)
    pl.ren_win.SetMultiSamples(multi_samples)  # PyVista's theme asks for 8; see test_multisampling_only_changes_edges
    return pl


def _three_meshes(pl: pv.Plotter, smooth: bool, interpolate_before_map: bool = False) -> None:
    ball = pv.Sphere(radius=0.6, theta_resolution=30, phi_resolution=30)
    ball["height"] = ball.points[:, 2]
    pl.add_mesh(
        ball,
        scalars="height",
        cmap="coolwarm",
        smooth_shading=smooth,
        specular=0.5,
        specular_power=20,
        ambient=0.1,
        interpolate_before_map=interpolate_before_map,
        show_scalar_bar=False,
    )
    box = pl.add_mesh(
        pv.Cube(center=(1.2, 0.2, 0), x_length=0.8, y_length=0.8, z_length=0.8),
        color="gold",
        smooth_shading=smooth,
        specular=0.3,
    )
    box.rotate_z(25)
    box.position = (0.1, 0.3, 0.2)
    ring = pv.ParametricTorus(ringradius=0.5, crosssectionradius=0.15).translate((-1.2, 0, 0))
    cells = ring.cell_centers().points[:, 0]
    pl.add_mesh(
        ring,
        scalars=cells,
        cmap="tab10",
        preference="cell",
        smooth_shading=smooth,
        ambient=0.2,
        diffuse=0.8,
        show_scalar_bar=False,
    )


def _levels(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a.astype(int) - b.astype(int)).max(axis=2)


@pytest.mark.parametrize("smooth, shading", [(True, "phong"), (False, "flat")])
def test_default_light_kit_reproduces_the_screenshot(smooth: bool, shading: str) -> None:
    pl = _plotter()
    _three_meshes(pl, smooth)
    shot = pl.screenshot(return_img=True)
    scene = sk.Scene.from_plotter(pl)
    pl.close()
    diff = _levels(shot, sk.render_vtk(scene, shading))
    assert diff.max() <= 1, f"max_abs {diff.max()}, {(diff > 1).sum()} pixels above 1"
    assert (shot != shot[0, 0]).any(axis=2).mean() > 0.1  # the meshes are in the picture


def test_what_is_read() -> None:
    pl = _plotter()
    _three_meshes(pl, smooth=True)
    scene = sk.Scene.from_plotter(pl)
    lights = scene.lights
    assert lights[0] == sk.AmbientLight((1, 1, 1), 1.0)
    assert isinstance(lights[1], sk.Headlight)  # PyVista's light kit: a headlight and four camera lights
    assert [lt.frame for lt in lights[2:]] == ["camera"] * 4
    assert scene.window_size == WINDOW
    assert not pl.renderer.camera.is_set  # reading the plotter did not frame its camera
    assert scene.camera == sk.Camera.from_vtk(pl.camera)  # but framed it as PyVista does
    assert scene.background == tuple(pl.renderer.GetBackground())
    ball, box, ring = scene.actors
    assert ball.material.specular == 0.5 and ball.material.specular_power == 20 and ball.material.ambient == 0.1
    # the colours are VTK's lookup table's, which equal shadekit's own colormap of the same data
    assoc, colours = ball.colors()
    assert assoc == "point"
    assert np.array_equal(colours, sk.map_scalars(ball.mesh.point_data["height"], "coolwarm"))
    assert ring.colors()[0] == "cell"
    # the actor's transform is applied to the points
    centre = np.asarray(box.mesh.center)
    matrix = pv.array_from_vtkmatrix(pl.renderer.actors[list(pl.renderer.actors)[1]].GetMatrix())
    assert np.allclose(centre, (matrix @ np.array([1.2, 0.2, 0, 1]))[:3])
    # smooth_shading gave the meshes point normals, which the Scene keeps
    assert ball.normals == "mesh"
    pl.close()


def test_headlight_and_spot_light() -> None:
    pl = _plotter(lighting="none")
    pl.add_mesh(
        pv.Sphere(radius=0.8, theta_resolution=40, phi_resolution=40),
        color="lightblue",
        smooth_shading=True,
        specular=0.6,
        specular_power=30,
    )
    pl.add_light(pv.Light(light_type="headlight", intensity=0.6))
    spot = pv.Light(
        position=(1, 1, 2),
        focal_point=(0, 0, 0),
        positional=True,
        cone_angle=25,
        exponent=3,
        attenuation_values=(1, 0.1, 0.05),
        color="orange",
    )
    pl.add_light(spot)
    shot = pl.screenshot(return_img=True)
    scene = sk.Scene.from_plotter(pl)
    pl.close()
    assert [type(lt).__name__ for lt in scene.lights] == ["AmbientLight", "Headlight", "SpotLight"]
    assert _levels(shot, sk.render_vtk(scene, "phong")).max() <= 1


def test_lone_headlight_takes_vtks_shortcut() -> None:
    pl = _plotter(lighting="none")
    pl.add_mesh(pv.Sphere(radius=0.8), color="white", smooth_shading=True, specular=0.8, specular_power=10)
    pl.add_light(pv.Light(light_type="headlight"))
    shot = pl.screenshot(return_img=True)
    scene = sk.Scene.from_plotter(pl)
    pl.close()
    assert _levels(shot, sk.render_vtk(scene, "phong")).max() <= 1
    gb = sk.vtk_gbuffer(scene)
    rgb, _ = shade(gb.to_gbuffer(scene), scene, "phong", "vtk")  # the cross-check's gbuffer route
    assert np.abs(sk.rgb_to_uint8(np.clip(rgb, 0, 1)).astype(int) - shot[gb.mask]).max() <= 1


@pytest.mark.parametrize("order", ["headlight first", "off light first", "off positional light first"])
def test_switched_off_lights_count_for_the_headlight_shortcut_as_in_vtk(order: str) -> None:
    """VTK drops its lone-headlight shortcut for an off light after the headlight, or an off positional one."""
    pl = _plotter(lighting="none")
    pl.add_mesh(pv.Sphere(radius=0.8), color="white", smooth_shading=True, specular=0.8, specular_power=10)
    off = pv.Light(position=(1, 1, 1), positional=order == "off positional light first")
    off.switch_off()
    lights = [pv.Light(light_type="headlight"), off]
    for light in lights if order == "headlight first" else lights[::-1]:
        pl.add_light(light)
    shot = pl.screenshot(return_img=True)
    scene = sk.Scene.from_plotter(pl)
    pl.close()
    assert _levels(shot, sk.render_vtk(scene, "phong")).max() <= 1
    shortcut = sk.pack_lights(scene.lights, scene.camera).headlight_only
    assert shortcut == (order == "off light first")


def test_multisampling_only_changes_edges() -> None:
    """With PyVista's default 8 samples VTK blends the pixels that a triangle edge crosses
    (silhouettes, and edges between differently coloured cells); every other pixel agrees."""
    pl = _plotter(multi_samples=8)
    _three_meshes(pl, smooth=True)
    shot = pl.screenshot(return_img=True)
    scene = sk.Scene.from_plotter(pl)
    pl.close()
    diff = _levels(shot, sk.render_vtk(scene, "phong"))
    gb = sk.vtk_gbuffer(scene)
    owner = np.where(gb.mask, gb.actor_id * 10**7 + gb.cell_id, -1)
    padded = np.pad(owner, 1, mode="edge")
    h, w = owner.shape
    edge = np.zeros_like(gb.mask)
    for dy in range(3):
        for dx in range(3):
            edge |= padded[dy : dy + h, dx : dx + w] != owner
    assert diff[edge].max() > 20  # multisampling did blend the edges
    assert diff[~edge].max() <= 1
    assert (~edge).sum() > 0.7 * edge.size


def test_interpolate_before_map_differs_inside_triangles_only_where_colours_are_mapped() -> None:
    """PyVista's default interpolate_before_map maps interpolated scalars per fragment; shadekit
    interpolates vertex colours: the difference is confined to the scalar-coloured sphere."""
    pl = _plotter()
    _three_meshes(pl, smooth=True, interpolate_before_map=True)
    shot = pl.screenshot(return_img=True)
    scene = sk.Scene.from_plotter(pl)
    pl.close()
    diff = _levels(shot, sk.render_vtk(scene, "phong"))
    gb = sk.vtk_gbuffer(scene)
    assert diff.max() > 1
    assert np.all(gb.actor_id[diff > 1] == 0)


def test_leaves_out_what_a_scene_cannot_hold_and_names_it() -> None:
    from shadekit.plotter_import import read_renderer

    pl = _plotter()
    pl.add_mesh(pv.Sphere(), show_edges=True, name="ball")
    pl.add_mesh(pv.Cube(center=(2, 0, 0)), opacity=0.5)
    pl.add_mesh(pv.Cube(center=(-2, 0, 0)), style="wireframe")
    pl.add_mesh(pv.Line())
    pl.add_floor()
    pl.add_text("title", name="title")
    read = read_renderer(pl)
    assert len(read.parts.mesh) == 2 and read.shadings == ("flat", "flat")  # the sphere, and the unlit floor
    assert [(item.what, item.reason, item.detail) for item in read.left_out] == [
        ("actor 0 ('ball', 1680 cells)", "edges", "show_edges=True"),
        ("actor 1 (6 cells)", "translucent", "opacity 0.5"),
        ("actor 2 (6 cells)", "points_lines", "style 'wireframe'"),
        ("actor 3 (1 cells)", "points_lines", "0 polygons, 1 lines, 0 vertices"),
        ("actor 4 (vtkScalarBarActor)", "2d", "vtkScalarBarActor"),  # the line's scalars
        ("actor 6 ('title', CornerAnnotation)", "2d", "CornerAnnotation"),
    ]
    assert len(sk.Scene.from_plotter(pl).actors) == 2
    pl.close()


def test_refuses_a_plotter_with_nothing_a_scene_can_hold() -> None:
    pl = _plotter()
    pl.add_mesh(pv.Sphere(), opacity=0.5)
    with pytest.raises(
        sk.ValidationError, match=r"no visible mesh a Scene can hold \(actor 0 \(1680 cells\): opacity 0.5"
    ):
        sk.Scene.from_plotter(pl)
    pl.close()
    pl = _plotter()
    with pytest.raises(sk.ValidationError, match="no visible mesh"):
        sk.Scene.from_plotter(pl)
    pl.close()
    with pytest.raises(sk.ValidationError, match="pyvista.Plotter"):
        sk.Scene.from_plotter(pv.Sphere())


def test_a_subplot_is_read_by_its_place_or_index() -> None:
    pl = pv.Plotter(off_screen=True, shape=(1, 2), window_size=(301, 200))
    pl.add_mesh(pv.Sphere())
    pl.subplot(0, 1)
    pl.add_mesh(pv.Cube(), color="red")
    with pytest.raises(
        sk.ValidationError, match=r"2 renderers \(subplots of shape \(1, 2\)\); pass renderer=\(row, col\)"
    ):
        sk.Scene.from_plotter(pl)
    with pytest.raises(sk.ValidationError, match=r"renderer must be a \(row, col\).*got \(1, 0\)"):
        sk.Scene.from_plotter(pl, renderer=(1, 0))
    right = sk.Scene.from_plotter(pl, renderer=(0, 1))
    assert right.actors[0].mesh.n_cells == 6 and right.window_size == (150, 200)
    assert sk.Scene.from_plotter(pl, renderer=0).window_size == (151, 200)
    pl.render()
    assert [(r.GetOrigin(), r.GetSize()) for r in pl.renderers] == [((0, 0), (151, 200)), ((151, 0), (150, 200))]
    pl.close()


def test_plotter_parts_are_the_keywords_of_a_scene() -> None:
    """plotter_import reads the parts; Scene.from_plotter only assembles them (no import circle)."""
    from shadekit.plotter_import import PlotterParts, plotter_parts

    pl = _plotter()
    pl.add_mesh(pv.Sphere(), color="gold")
    pl.set_background((0.2, 0.4, 0.6))  # PyVista stores 8-bit colours: 51, 102, 153
    parts = plotter_parts(pl)
    assert isinstance(parts, PlotterParts)
    assert [type(a) for a in parts.mesh] == [sk.MeshActor] and parts.window_size == WINDOW
    assert parts.background == pytest.approx((0.2, 0.4, 0.6))
    scene = sk.Scene.from_plotter(pl)
    assert (scene.lights, scene.camera, scene.window_size, scene.background) == (
        tuple(parts.lights),
        parts.camera,
        parts.window_size,
        parts.background,
    )
    pl.close()
