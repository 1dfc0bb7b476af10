"""Surface with edges (shadekit.raster.edges) against VTK's own windows with ``show_edges=True``.

The VTK side is always a real offscreen plotter and its screenshot, as the user made it (PyVista's
default multisampling, or none); the edge bits of fanned polygons are also checked against values
worked by hand from VTK's rule (``vtkOpenGLIndexBufferObject``: edge 1 always, edge 0 on the first
triangle of a polygon, edge 2 on the last).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit.errors import ValidationError
from shadekit.mesh_actor import EdgeStyle
from shadekit.plotter_import import read_renderer
from shadekit.raster.edges import MIN_LINE_WIDTH, edge_values
from shadekit.raster.multisample import SAMPLE_POSITIONS
from shadekit.window_check import window_crosscheck

SIZE = (240, 180)
EDGES_LEFT_OUT = "edges (show_edges=True)"


def _fine_sphere(pl: pv.Plotter, line_width: float) -> None:
    pl.add_mesh(pv.Sphere(theta_resolution=60, phi_resolution=60), show_edges=True, line_width=line_width)


def _cube(pl: pv.Plotter, line_width: float) -> None:
    pl.add_mesh(pv.Cube(), color="lightsteelblue", show_edges=True, edge_color="red", line_width=line_width)


def _quads(pl: pv.Plotter, line_width: float) -> None:
    """A plane of quads seen at an angle: each quad is two triangles whose shared diagonal VTK hides."""
    plane = pv.Plane(i_resolution=8, j_resolution=6)
    pl.add_mesh(plane, color="wheat", specular=0.5, show_edges=True, edge_color="blue", line_width=line_width)
    pl.camera_position = [(1, -1.2, 1.4), (0, 0, 0), (0, 0, 1)]


def _smooth(pl: pv.Plotter, line_width: float) -> None:
    sphere = pv.Sphere(theta_resolution=30, phi_resolution=30)
    pl.add_mesh(sphere, show_edges=True, edge_color="yellow", line_width=line_width, smooth_shading=True, specular=0.6)


def _plotter(make_plotter, samples: int | None, size=SIZE, **kwargs) -> pv.Plotter:
    """An offscreen plotter; ``samples`` set on the window before its first render (``None``: PyVista's theme)."""
    pl = make_plotter(window_size=size, **kwargs)
    if samples is not None:
        pl.ren_win.SetMultiSamples(samples)
    return pl


def _metrics(report) -> tuple[float, float, float]:
    m = report.measurements[0]
    extra = {name: value for name, value, _ in m.extra}
    return m.metrics.within_1, extra["interior_max_abs"], extra["compared_fraction"]


def _left_out(report) -> dict[str, int]:
    return {why: int(mask.sum()) for m in report.measurements for why, mask in m.left_out}


# -- the edge bits of fanned polygons, by hand ----------------------------------------------------------


def test_edge_bits_of_a_triangle_a_quad_and_a_pentagon() -> None:
    # one triangle (all edges), one quad (fan (0,1,2) (0,2,3): the diagonal 0-2 hidden in both),
    # one pentagon (fan of three: first keeps edges 0 and 1, the middle only edge 1, the last 1 and 2)
    points = np.array(
        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0], [3, 1, 0], [2, 2, 0], [1.5, 1.5, 0]], float
    )
    faces = [3, 0, 1, 2, 4, 0, 1, 2, 3, 5, 1, 4, 5, 6, 7]
    actor = sk.MeshActor(pv.PolyData(points, faces=faces))
    assert edge_values(actor).tolist() == [0b111, 0b011, 0b110, 0b011, 0b010, 0b110]


def test_edge_styles_are_checked() -> None:
    assert EdgeStyle("red", 2, 0.5) == EdgeStyle((1.0, 0.0, 0.0), 2.0, 0.5)
    for bad in ({"line_width": -1}, {"opacity": 1.5}, {"color": (2, 0, 0)}, {"line_width": float("nan")}):
        with pytest.raises(ValidationError, match="EdgeStyle"):
            EdgeStyle(**bad)
    with pytest.raises(ValidationError, match="edges must be"):
        sk.MeshActor(pv.Cube(), edges="red")


def test_edges_are_drawn_by_the_per_fragment_shadings_only() -> None:
    plain = sk.Scene(pv.Cube(), window_size=(60, 45))
    edged = plain.replace(mesh=[dataclasses.replace(plain.actors[0], edges=EdgeStyle("red", 3))])
    for shading, drawn in (("phong", True), ("gouraud", False)):
        assert (not np.array_equal(sk.render(plain, shading, "vtk"), sk.render(edged, shading, "vtk"))) is drawn
    assert not np.array_equal(sk.render(plain, "flat", "vtk"), sk.render(edged, "flat", "vtk"))
    assert np.array_equal(sk.render(plain, "flat", "phong"), sk.render(edged, "flat", "phong"))  # one value per polygon


def test_no_sample_is_half_a_pixel_from_the_centre() -> None:
    # why the shader's discard near hidden edges never fires on llvmpipe (see the module docstring)
    for positions in SAMPLE_POSITIONS.values():
        assert max(np.hypot(x - 0.5, y - 0.5) for x, y in positions) < 0.5


# -- VTK's windows --------------------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("samples", [0, None], ids=["no-msaa", "default-msaa"])
@pytest.mark.parametrize("line_width", [1, 3])
@pytest.mark.parametrize(
    "build", [_cube, _fine_sphere, _quads, _smooth], ids=["cube", "fine-sphere", "quads", "smooth"]
)
def test_a_surface_with_edges_matches_its_own_screenshot(make_plotter, build, line_width, samples) -> None:
    pl = _plotter(make_plotter, samples)
    build(pl, line_width)
    report = window_crosscheck(pl)
    assert report.scene["multi_samples"] == (0 if samples == 0 else 4)
    assert report.passed, report.failures()
    within_1, interior, compared = _metrics(report)
    assert within_1 >= 0.999 and interior <= 1
    assert compared == 1.0 and EDGES_LEFT_OUT not in _left_out(report)  # every pixel of the edges compared


@pytest.mark.slow
def test_hidden_diagonals_matter(make_plotter) -> None:
    # the same quads fanned by hand into triangles (all their edges shown) are far from VTK's picture
    pl = _plotter(make_plotter, 0)
    _quads(pl, 2)
    shot = pl.screenshot(return_img=True)[..., :3].astype(int)
    read = read_renderer(pl, edges=True)
    scene = sk.Scene(read.parts.mesh, **{k: x for k, x in read.parts._asdict().items() if k != "mesh"})
    quads = scene.actors[0]
    triangles = dataclasses.replace(quads, mesh=quads.mesh.triangulate())
    predicted = {
        name: np.round(sk.render(scene.replace(mesh=[actor]), "flat", "vtk") * 255).astype(int)
        for name, actor in (("quads", quads), ("triangles", triangles))
    }
    assert np.abs(predicted["quads"] - shot).max() <= 1
    assert np.count_nonzero(np.abs(predicted["triangles"] - shot).max(axis=2) > 50) > 200


@pytest.mark.slow
def test_vtk_draws_a_line_width_below_1_1_as_1_1(make_plotter) -> None:
    shots = {}
    for width in (0.5, 1.0, MIN_LINE_WIDTH, 1.3):
        pl = _plotter(make_plotter, 0, size=(120, 90))
        _cube(pl, width)
        shots[width] = pl.screenshot(return_img=True)
    assert np.array_equal(shots[0.5], shots[MIN_LINE_WIDTH]) and np.array_equal(shots[1.0], shots[MIN_LINE_WIDTH])
    assert not np.array_equal(shots[1.3], shots[MIN_LINE_WIDTH])


def _opacity(pl: pv.Plotter) -> None:
    sphere = pv.Sphere(theta_resolution=20, phi_resolution=20)
    pl.add_mesh(sphere, color="tan", show_edges=True, edge_color="navy", line_width=2, edge_opacity=0.4, specular=0.5)


def _cell_scalars(pl: pv.Plotter) -> None:
    plane = pv.Plane(i_resolution=5, j_resolution=4)
    plane.cell_data["c"] = np.arange(plane.n_cells)
    pl.add_mesh(plane, scalars="c", show_edges=True, edge_color="white", line_width=2.5, show_scalar_bar=False)
    pl.camera_position = [(0.3, -1.2, 1.4), (0, 0, 0), (0, 0, 1)]


def _point_scalars(pl: pv.Plotter) -> None:
    sphere = pv.Sphere(theta_resolution=20, phi_resolution=20)
    sphere["z"] = sphere.points[:, 2]
    pl.add_mesh(sphere, scalars="z", show_edges=True, line_width=1.5, smooth_shading=True, show_scalar_bar=False)


def _unlit_and_floor(pl: pv.Plotter) -> None:
    pl.add_mesh(pv.Plane(i_resolution=4, j_resolution=4), color="orange", lighting=False, show_edges=True, line_width=2)
    pl.add_mesh(pv.Sphere(center=(0, 0, 0.3), radius=0.2), color="white", show_edges=True)
    pl.add_floor(face="-y", show_edges=True)  # not the -z floor, which would lie in the plane


@pytest.mark.slow
@pytest.mark.parametrize("samples", [0, None], ids=["no-msaa", "default-msaa"])
@pytest.mark.parametrize(
    "build", [_opacity, _cell_scalars, _point_scalars, _unlit_and_floor], ids=["opacity", "cells", "points", "unlit"]
)
def test_edge_opacity_scalars_and_unlit_actors(make_plotter, build, samples) -> None:
    pl = _plotter(make_plotter, samples)
    build(pl)
    report = window_crosscheck(pl)
    assert report.passed, report.failures()
    within_1, interior, compared = _metrics(report)
    assert within_1 >= 0.999 and interior <= 1
    assert compared >= 0.99 and _left_out(report) == {}  # all but the colour texture's texel borders compared


@pytest.mark.slow
def test_each_renderer_draws_edges_in_its_own_viewport(make_plotter) -> None:
    pl = make_plotter(window_size=(301, 150), shape=(1, 2))
    pl.subplot(0, 0)
    _cube(pl, 3)
    pl.subplot(0, 1)
    pl.add_mesh(pv.Cylinder(resolution=12), show_edges=True)
    report = window_crosscheck(pl)
    assert report.passed, report.failures()
    assert len(report.measurements) == 2 and EDGES_LEFT_OUT not in _left_out(report)


def test_edges_drawn_as_tubes_are_left_out_and_a_scene_read_keeps_leaving_edges_out(make_plotter) -> None:
    pl = _plotter(make_plotter, None, size=(120, 90))
    actor = pl.add_mesh(pv.Cube(), render_lines_as_tubes=True, line_width=3)
    actor.GetProperty().SetEdgeVisibility(True)  # PyVista ignores show_edges with tubes; VTK draws its fake tubes
    read = read_renderer(pl, edges=True)
    assert [item.detail for item in read.left_out] == ["show_edges=True with render_lines_as_tubes=True"]
    assert read.parts.mesh[0].edges is None
    report = window_crosscheck(pl)
    assert _left_out(report)[EDGES_LEFT_OUT] > 100
    # without edges=True (Scene.from_plotter, a scene check), edges stay left out: VTK's side renders no edges
    plain = pv.Plotter(off_screen=True, window_size=(64, 48))
    plain.add_mesh(pv.Cube(), show_edges=True)
    read = read_renderer(plain)
    plain.close()
    assert [item.reason for item in read.left_out] == ["edges"] and read.parts.mesh[0].edges is None
