"""The window check (shadekit.window_check): plotters as PyVista users and PyVista's gallery build them.

Each test builds a real offscreen plotter, lets VTK render its window as the user set it up
(multisampling from PyVista's theme included), and checks shadekit's prediction of that very
screenshot. What shadekit does not model is measured from VTK by switching it off; the tests
check that it is counted and reported, never passed silently.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from pyvista import examples

import shadekit as sk
from shadekit.window_check import window_crosscheck

SIZE = (240, 180)


def _plotter(**kwargs) -> pv.Plotter:
    return pv.Plotter(off_screen=True, window_size=SIZE, **kwargs)


def _bars(report) -> dict[str, float]:
    return {bar.metric: bar.value for m in report.measurements for bar in m.bars}


def _left_out(report) -> dict[str, int]:
    return {why: int(mask.sum()) for m in report.measurements for why, mask in m.left_out}


def test_a_default_plotter_matches_its_own_multisampled_screenshot() -> None:
    pl = _plotter()  # PyVista's theme asks for 8 samples; llvmpipe gives 4
    pl.add_mesh(examples.load_ant(), color="tan", specular=0.4, smooth_shading=True)
    report = sk.crosscheck(pl)
    pl.close()
    assert report.scene["source"] == "window" and report.scene["multi_samples"] == 4
    m = report["phong", "window"]
    assert report.passed, report.failures()
    assert m.metrics.within_1 >= 0.999 and dict((n, v) for n, v, _ in m.extra)["interior_max_abs"] <= 1
    assert m.silhouette.pixels > 500 and m.silhouette.max_abs <= 1  # the anti-aliased edges match too


def test_normals_not_of_unit_length_are_interpolated_as_vtk_interpolates_them() -> None:
    """A subdivided cube's shared corners carry averaged normals 0.577 long: VTK interpolates them as given and
    normalizes per fragment, which weighs the corners less than unit normals would (11 levels apart here)."""
    mesh = pv.Cube().triangulate().subdivide(1)
    lengths = np.linalg.norm(mesh.point_data["Normals"], axis=1)
    assert lengths.min() < 0.6 and lengths.max() > 0.99
    pl = _plotter()
    pl.add_mesh(mesh, color="tan", specular=0.1, smooth_shading=True)
    report = sk.crosscheck(pl)
    pl.close()
    assert report.passed, report.failures()
    assert dict((n, v) for n, v, _ in report["phong", "window"].extra)["interior_max_abs"] <= 1


def test_the_plotter_is_left_as_it_was() -> None:
    pl = _plotter()
    s = pv.Sphere()
    s["z"] = s.points[:, 2]
    pl.add_mesh(s, scalars="z", show_edges=True)
    pl.add_text("title")
    pl.add_axes()
    before = pl.screenshot(return_img=True).copy()
    props = [(a.GetVisibility(), getattr(a, "GetProperty", lambda: None)()) for a in pl.renderer.actors.values()]
    window_crosscheck(pl)
    assert np.array_equal(pl.screenshot(return_img=True), before)  # as the check's last render left the window
    pl.render()
    assert np.array_equal(pl.screenshot(return_img=True), before)
    assert [
        (a.GetVisibility(), getattr(a, "GetProperty", lambda: None)()) for a in pl.renderer.actors.values()
    ] == props
    assert next(iter(pl.renderer.actors.values())).GetProperty().GetEdgeVisibility()
    pl.close()


@pytest.mark.parametrize("rendered", [False, True])
def test_the_window_is_rendered_once_per_group_switched_off_and_once_with_everything_on(rendered) -> None:
    pl = _plotter()
    pl.add_mesh(pv.Sphere(), color="tan")
    pl.add_text("title")  # one group: 2D actors
    pl.add_axes()  # another: overlay renderers
    if rendered:
        pl.screenshot()
    renders = []
    pl.ren_win.AddObserver("StartEvent", lambda *_: renders.append(1))
    report = window_crosscheck(pl)
    assert len(_left_out(report)) == 2 and all(_left_out(report).values())
    assert len(renders) == 2 + 1  # a plotter never rendered too: PyVista's camera set-up renders nothing
    pl.close()


@pytest.mark.parametrize("lighting", ["light kit", "three lights", None])
def test_the_window_is_read_before_its_renders_as_after_them(lighting) -> None:
    """The check reads the plotter before it renders it: a render must change nothing shadekit reads."""
    from shadekit.scene_summary import scene_summary
    from shadekit.window_check import _first_picture_set_up, _read_renderers

    def read(pl):
        parts = [r.read.parts for r in _read_renderers(pl)]
        return [scene_summary(sk.Scene(p.mesh, **{k: x for k, x in p._asdict().items() if k != "mesh"})) for p in parts]

    pl = _plotter(lighting=lighting)
    pl.add_mesh(pv.Sphere(), color="tan", specular=0.5, smooth_shading=True)
    for step in ("fresh", "camera moved after a render"):
        if step != "fresh":
            pl.camera.azimuth = 25
            pl.camera.elevation = 10
        _first_picture_set_up(pl)
        before = read(pl)
        pl.render()  # as the check renders: after the first-picture step, PyVista's screenshot no longer does
        assert read(pl) == before, step
    pl.close()


def test_scalar_bar_text_and_axes_are_left_out_by_reason_and_the_rest_matches() -> None:
    pl = _plotter()
    hills = examples.load_random_hills()
    pl.add_mesh(hills, scalars="Elevation", cmap="terrain", interpolate_before_map=False)  # adds a scalar bar
    pl.add_text("hills", name="title")
    pl.add_axes()
    report = window_crosscheck(pl)
    pl.close()
    assert report.passed, report.failures()
    left = _left_out(report)
    assert left["2D actors (text, scalar bars, annotations)"] > 500
    assert left["overlay renderers (orientation widgets, axes)"] > 50
    what = " ".join(what for what, _ in report.not_checked)
    assert "2D actors (text, scalar bars, annotations): " in what and "pixels left out" in what
    assert any("vtkScalarBarActor" in why and "'title'" in why for _, why in report.not_checked)


def test_edges_are_modelled_and_a_check_that_compares_too_little_fails() -> None:
    pl = _plotter()
    pl.add_mesh(pv.Cube(), show_edges=True, edge_color="red", line_width=2)
    coarse = window_crosscheck(pl)
    pl.close()
    assert coarse.passed, coarse.failures()
    assert _left_out(coarse) == {} and _bars(coarse)["compared_fraction"] == 1.0  # shadekit.raster.edges
    pl = _plotter()
    actor = pl.add_mesh(pv.Sphere(theta_resolution=60, phi_resolution=60), render_lines_as_tubes=True, line_width=2)
    actor.GetProperty().SetEdgeVisibility(True)  # edges as VTK's fake tubes, which shadekit does not model
    fine = window_crosscheck(pl)
    pl.close()
    assert _left_out(fine)["edges (show_edges=True)"] > 100
    assert not fine.passed
    assert _bars(fine)["compared_fraction"] < 0.5
    assert any("compared_fraction >= 0.5" in f for f in fine.failures())


def test_a_floor_is_modelled_as_vtk_draws_an_unlit_actor() -> None:
    pl = _plotter()
    pl.add_mesh(pv.Sphere(), color="orange", smooth_shading=True, specular=0.5)
    pl.add_floor()
    report = window_crosscheck(pl)
    pl.close()
    assert report.passed, report.failures()
    assert _left_out(report) == {} and _bars(report)["compared_fraction"] == 1.0
    assert len(report.scene["meshes"]) == 2  # the floor is a mesh of the prediction


def test_subplots_are_checked_each_in_its_viewport() -> None:
    pl = pv.Plotter(off_screen=True, window_size=(301, 150), shape=(1, 2))
    pl.add_mesh(pv.Sphere(), smooth_shading=True, specular=0.5)
    pl.subplot(0, 1)
    pl.add_mesh(pv.Cube(), color="salmon")
    report = window_crosscheck(pl)
    pl.close()
    assert [m.shading for m in report.measurements] == ["phong (0, 0)", "flat (0, 1)"]
    assert [m.compared.shape for m in report.measurements] == [(150, 151), (150, 150)]
    assert report.passed, report.failures()
    assert [r["renderer"] for r in report.scene["renderers"]] == [[0, 0], [0, 1]]


def test_a_far_from_origin_terrain_with_scalars() -> None:
    hills = examples.load_random_hills().translate((1e5, 2e5, 0))
    pl = _plotter()
    pl.add_mesh(hills, scalars="Elevation", cmap="viridis", smooth_shading=True, show_scalar_bar=False)
    report = window_crosscheck(pl)
    pl.close()
    assert report.passed, report.failures()  # VTK draws it shifted to its centre, and so does shadekit
    assert _bars(report)["compared_fraction"] >= 0.99  # all but texel borders


@pytest.mark.parametrize(
    ("feature", "setup"),
    [
        ("SSAA", lambda pl: pl.enable_anti_aliasing("ssaa")),
        ("shadows", lambda pl: pl.enable_shadows()),
        ("eye-dome lighting", lambda pl: pl.enable_eye_dome_lighting()),
        ("SSAO", lambda pl: pl.enable_ssao()),
        ("gradient background", lambda pl: pl.set_background("white", top="skyblue")),
    ],
)
def test_what_changes_the_whole_viewport_is_reported_not_checked_and_fails(feature, setup) -> None:
    pl = _plotter()
    pl.add_mesh(pv.Sphere(), smooth_shading=True)
    setup(pl)
    report = window_crosscheck(pl)
    pl.close()
    assert not report.passed
    assert any(what == "the renderer: whole viewport not checked" for what, _ in report.not_checked)
    assert _bars(report)["compared_fraction"] == 0.0


@pytest.mark.parametrize(
    ("reason", "add"),
    [
        ("translucent actors (opacity < 1)", lambda pl: pl.add_mesh(pv.Cube(center=(0.6, 0, 0)), opacity=0.4)),
        ("points and lines", lambda pl: pl.add_mesh(pv.Cube(center=(0.9, 0, 0)), style="points", point_size=6)),
        (
            "points and lines",
            lambda pl: pl.add_mesh(
                pv.Cube(center=(0.9, 0, 0)), style="points", render_points_as_spheres=True, point_size=10
            ),
        ),
        ("points and lines", lambda pl: pl.add_mesh(pv.Cube(center=(0.9, 0, 0)), style="wireframe", line_width=2)),
        ("points and lines", lambda pl: pl.add_mesh(pv.Line((-1, -1, 0), (1, 1, 0)), color="red", line_width=3)),
        ("physically based rendering", lambda pl: pl.add_mesh(pv.Cube(center=(1.2, 0, 0)), pbr=True, metallic=0.5)),
        (
            "textures",
            lambda pl: pl.add_mesh(
                pv.Plane(center=(0, 0, -0.6)).texture_map_to_plane(),
                texture=pv.Texture((np.random.default_rng(0).random((8, 8, 3)) * 255).astype(np.uint8)),
            ),
        ),
        (
            "other props (volumes",
            lambda pl: pl.add_volume(examples.load_uniform(), opacity="linear", show_scalar_bar=False),
        ),
    ],
)
def test_each_prop_a_scene_cannot_hold_is_left_out_with_its_reason(reason, add) -> None:
    pl = _plotter()
    pl.add_mesh(pv.Sphere(), smooth_shading=True, specular=0.3)
    add(pl)
    report = window_crosscheck(pl)
    pl.close()
    left = {why: n for why, n in _left_out(report).items() if why.startswith(reason)}
    assert left and all(n > 0 for n in left.values()), report.not_checked
    m = report.measurements[0]
    assert m.metrics.within_1 >= 0.999  # what is compared still matches
    assert m.pixel_counts["left_out"] == sum(_left_out(report).values())


def test_a_wrong_shading_fails_on_the_window() -> None:
    pl = _plotter()
    pl.add_mesh(pv.Sphere(), specular=0.5)  # flat shaded
    assert window_crosscheck(pl).passed
    report = window_crosscheck(pl, shadings="phong")
    pl.close()
    assert not report.passed and report.diagnosis


def test_bad_calls_are_refused_clearly() -> None:
    scene = sk.Scene(pv.Sphere(), window_size=(40, 30))
    with pytest.raises(sk.ValidationError, match="a Scene has no window"):
        sk.crosscheck(scene, source="window")
    with pytest.raises(sk.ValidationError, match="source must be 'window'"):
        sk.crosscheck(scene, source="screen")
    pl = _plotter()
    pl.add_mesh(pv.Sphere())
    with pytest.raises(sk.ValidationError, match="one picture: shadings must be 'auto'"):
        sk.crosscheck(pl, shadings=("flat", "phong"))
    with pytest.raises(sk.ValidationError, match="tolerance"):
        window_crosscheck(pl, tolerance=-1)
    pl.close()
    with pytest.raises(sk.ValidationError, match="the plotter is closed"):
        window_crosscheck(pl)
    pl = _plotter()
    pl.add_volume(examples.load_uniform(), show_scalar_bar=False)
    report = window_crosscheck(pl)  # nothing a Scene can hold: nothing compared, and that fails
    pl.close()
    assert not report.passed and report.failures() == ["nothing was compared"]
