"""vtk_bridge: VTK's offscreen renders of a shadekit scene, its G-buffer passes and gl_info."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk

WINDOW = (160, 120)
HEAD_ON = sk.Camera(position=(0, 0, 3), focal_point=(0, 0, 0), view_up=(0, 1, 0))
GREY = sk.Material(color=(0.7, 0.7, 0.7), ambient=0.3, diffuse=0.7)
LIGHTS = [sk.AmbientLight(intensity=1.0), sk.DirectionalLight((0, 0, -1))]


def _pixel_of(camera: sk.Camera, point, window=WINDOW) -> tuple[int, int]:
    """(row from the top, column) of the pixel whose centre a world point projects into."""
    w, h = window
    clip = camera.projection_matrix(w / h) @ camera.view_matrix() @ np.append(point, 1.0)
    x, y = clip[:2] / clip[3]
    return int((1 - y) / 2 * h), int((x + 1) / 2 * w)


# -- gl_info ---------------------------------------------------------------------------
def test_gl_info_names_the_opengl_that_ran() -> None:
    info = sk.gl_info()
    assert info["backend"] == "OpenGL2"
    assert info["window"].startswith("vtk") and info["window"].endswith("RenderWindow")
    assert info["vendor"] and info["renderer"]
    assert info["version"][0].isdigit() and float(info["version"].split()[0]) >= 3.2
    assert tuple(int(x) for x in info["vtk_version"].split(".")[:2]) == tuple(pv.vtk_version_info[:2])


def test_gl_info_fails_clearly_without_a_context() -> None:
    """Mesa refuses a context when its GL version is forced below VTK's 3.2: a RenderError, not a crash."""
    if "Mesa" not in sk.gl_info()["version"]:
        pytest.skip("forcing the GL version down needs Mesa")
    code = (
        "import shadekit as sk\ntry:\n    sk.gl_info()\nexcept sk.RenderError as err:\n    print('RenderError', err)\n"
    )
    env = dict(os.environ, MESA_GL_VERSION_OVERRIDE="2.1")
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "RenderError VTK could not start an offscreen OpenGL context" in done.stdout


# -- the lit render ----------------------------------------------------------------------
def test_orientation_matches_the_screen() -> None:
    """A mesh in the top-left of the view is in the top-left of the image, as in Plotter.screenshot()."""
    patch = pv.Plane(center=(-0.5, 0.3, 0), i_size=0.3, j_size=0.2)
    scene = sk.Scene(patch, GREY, LIGHTS, camera=HEAD_ON, window_size=WINDOW)
    image = sk.render_vtk(scene)
    rows, cols = np.nonzero(image.any(axis=2))
    assert rows.size > 100
    assert rows.max() < WINDOW[1] / 2 and cols.max() < WINDOW[0] / 2
    # the patch's left end (x = -0.65) and top (y = 0.4) are where the camera puts them
    top, left = _pixel_of(scene.camera, (-0.65, 0.4, 0.0))
    assert abs(rows.min() - top) <= 1 and abs(cols.min() - left) <= 1

    pl = pv.Plotter(off_screen=True, window_size=WINDOW)
    pl.background_color = "black"
    pl.add_mesh(patch, color="white", lighting=False)
    pl.camera_position = [HEAD_ON.position, HEAD_ON.focal_point, HEAD_ON.view_up]
    pl.camera.clipping_range = scene.camera.clipping_range
    shot = pl.screenshot(return_img=True)
    pl.close()
    theirs, ours = shot.any(axis=2), image.any(axis=2)
    assert (theirs & ours).sum() / (theirs | ours).sum() > 0.99


def test_background_colour() -> None:
    scene = sk.Scene(
        pv.Sphere(radius=0.3), GREY, LIGHTS, camera=HEAD_ON, window_size=WINDOW, background=(0.2, 0.4, 0.6)
    )
    image = sk.render_vtk(scene)
    assert image.shape == (WINDOW[1], WINDOW[0], 3) and image.dtype == np.uint8
    assert image[0, 0].tolist() == [51, 102, 153]
    assert image[-1, -1].tolist() == [51, 102, 153]


def test_coverage_mask_matches_the_lit_image() -> None:
    """Every covered pixel of the G-buffer is a surface pixel of the lit render and vice versa."""
    mesh = pv.Sphere(radius=0.6, theta_resolution=16, phi_resolution=16)
    scene = sk.Scene(mesh, GREY, LIGHTS, window_size=WINDOW, background=(1.0, 0.0, 1.0))
    with sk.VTKPipeline(scene, "phong") as vtk_scene:
        image = vtk_scene.lit()
        gb = vtk_scene.gbuffer()
    surface = np.any(image != (255, 0, 255), axis=2)
    assert gb.mask.sum() > 1000
    assert np.array_equal(surface, gb.mask)
    assert np.all(gb.cell_id[~gb.mask] == -1) and np.all(gb.actor_id[~gb.mask] == -1)


def test_lit_gouraud_equals_phong_in_vtk() -> None:
    """VTK 9.7 lights every fragment in Gouraud mode too: its Gouraud render is its Phong render."""
    scene = sk.Scene(
        pv.Sphere(theta_resolution=12, phi_resolution=12),
        sk.Material(specular=0.8, specular_power=30),
        [sk.DirectionalLight((-1, -1, -1))],
        window_size=WINDOW,
    )
    gouraud, phong, flat = (sk.render_vtk(scene, s) for s in ("gouraud", "phong", "flat"))
    assert np.array_equal(gouraud, phong)
    assert np.abs(flat.astype(int) - phong).max() > 20


# -- ids and G-buffer --------------------------------------------------------------------
def test_cell_ids_are_exact() -> None:
    """Each pixel's id is the cell its VTK position lies in (ids above 2**16 use all three bytes)."""
    mesh = pv.Sphere(radius=0.6, theta_resolution=240, phi_resolution=160)
    assert mesh.n_cells > 2**16
    quads = pv.Plane(center=(0, 0, 0.7), i_size=0.5, j_size=0.4, i_resolution=5, j_resolution=4)
    scene = sk.Scene(
        [sk.MeshActor(mesh, GREY), sk.MeshActor(quads, GREY)], lights=LIGHTS, camera=HEAD_ON, window_size=WINDOW
    )
    gb = sk.vtk_gbuffer(scene)
    assert set(np.unique(gb.actor_id)) == {-1, 0, 1}
    for k, actor in enumerate(scene.actors):
        here = gb.actor_id == k
        surf = actor.surface()
        cells = gb.cell_id[here]
        assert cells.min() >= 0 and cells.max() < actor.mesh.n_cells
        corners = actor.mesh.points[actor.mesh.regular_faces[cells]]
        centre = corners.mean(axis=1)
        reach = np.linalg.norm(corners - centre[:, None], axis=2).max(axis=1)
        dist = np.linalg.norm(gb.position[here] - centre, axis=1)
        assert np.all(dist <= reach * 1.001 + 1e-6)
        assert np.allclose(surf.cell_centers[cells], centre)
    assert gb.cell_id[gb.actor_id == 0].max() > 2**16
    # the centre of each front quad shows that quad's id
    for c, centre in enumerate(scene.actors[1].surface().cell_centers):
        row, col = _pixel_of(scene.camera, centre)
        assert (gb.actor_id[row, col], gb.cell_id[row, col]) == (1, c)


def test_gbuffer_positions_and_normals_lie_on_the_surface() -> None:
    mesh = pv.Sphere(radius=0.5, theta_resolution=64, phi_resolution=64)
    scene = sk.Scene(mesh, GREY, LIGHTS, window_size=WINDOW)
    gb = sk.vtk_gbuffer(scene, "phong")
    pos, nrm = gb.position[gb.mask], gb.normal[gb.mask]
    assert np.allclose(np.linalg.norm(pos, axis=1), 0.5, atol=2e-3)
    assert np.allclose(np.linalg.norm(nrm, axis=1), 1.0, atol=1e-6)
    radial = pos / np.linalg.norm(pos, axis=1, keepdims=True)
    assert np.einsum("ij,ij->i", nrm, radial).min() > 0.9999  # a sphere's normal is along its radius
    assert gb.front_facing[gb.mask].all()
    assert gb.to_gbuffer(scene).fragments.index.shape == (pos.shape[0],)


def test_gbuffer_without_normals_skips_them_and_is_read_once() -> None:
    scene = sk.Scene(pv.Sphere(), GREY, LIGHTS, window_size=WINDOW)
    with sk.VTKPipeline(scene, "phong") as pipe:
        bare = pipe.gbuffer(normals=False)
        assert bare.normal is None and pipe.gbuffer(normals=False) is bare
        full = pipe.gbuffer()
        assert pipe.gbuffer(normals=False) is full
    np.testing.assert_array_equal(full.position, bare.position)
    np.testing.assert_array_equal(full.normal, sk.vtk_gbuffer(scene, "phong").normal)


def test_flat_gbuffer_uses_cell_normals() -> None:
    scene = sk.Scene(pv.Cube(), GREY, LIGHTS, window_size=WINDOW)
    gb = sk.vtk_gbuffer(scene, "flat")
    normals = np.unique(np.round(gb.normal[gb.mask], 6), axis=0)
    assert len(normals) == 3  # PyVista's isometric view shows three faces of the cube
    assert np.allclose(np.abs(normals).sum(axis=1), 1.0)


# -- unlit colours (true Gouraud through VTK) ------------------------------------------------
def test_gouraud_colours_pass_through() -> None:
    """Given per-vertex colours come back exactly where constant and interpolated linearly elsewhere."""
    plane = pv.Plane(i_size=1.0, j_size=1.0, i_resolution=8, j_resolution=8)
    scene = sk.Scene(plane, GREY, LIGHTS, camera=sk.Camera(position=(0.3, -0.4, 2.0)), window_size=WINDOW)
    flat_colour = np.tile((0.2, 0.6, 1.0), (plane.n_points, 1))
    image = sk.render_vtk_colors(scene, [flat_colour])
    gb = sk.vtk_gbuffer(scene)
    assert np.all(image[gb.mask] == (51, 153, 255))

    def ramp(p):  # linear in position, so interpolation reproduces it exactly
        return np.stack([p[:, 0] + 0.5, 0.5 - p[:, 1], 0.25 + 0.5 * (p[:, 0] + 0.5)], axis=1)

    image = sk.render_vtk_colors(scene, [ramp(plane.points)])
    expected = np.rint(ramp(gb.position[gb.mask]) * 255)
    assert np.abs(image[gb.mask] - expected).max() <= 1
    assert np.all(image[~gb.mask] == 0)


def test_vertex_colors_takes_back_faces_from_back() -> None:
    """One pipeline method hands VTK 8-bit vertex colours (VTK's rounding) and shows ``back`` on back faces."""
    plane = pv.Plane(i_size=1.0, j_size=1.0, i_resolution=4, j_resolution=4)
    tilted = sk.Scene(plane, camera=sk.Camera(position=(0.3, -0.4, 2.0)), window_size=WINDOW)
    behind = sk.Scene(plane, camera=sk.Camera(position=(0.3, -0.4, -2.0)), window_size=WINDOW)
    front = [np.full((plane.n_points, 3), 0.5 / 255)]  # half a level: VTK's floor(255 x + 0.5) gives 1
    back = [np.tile((0.2, 0.6, 1.0), (plane.n_points, 1))]
    for scene, expected in ((tilted, (1, 1, 1)), (behind, (51, 153, 255))):
        with sk.VTKPipeline(scene, "gouraud") as pipe:
            image = pipe.vertex_colors(front, back)
            mask = pipe.gbuffer(normals=False).mask
        assert mask.sum() > 1000 and np.all(image[mask] == expected) and np.all(image[~mask] == 0)
        np.testing.assert_array_equal(sk.render_vtk_colors(scene, front)[mask], np.ones((int(mask.sum()), 3)))


def test_render_vtk_colors_validates() -> None:
    scene = sk.Scene(pv.Sphere(), window_size=WINDOW)
    with pytest.raises(sk.ValidationError, match="one array per mesh"):
        sk.render_vtk_colors(scene, [])
    with pytest.raises(sk.ValidationError, match="one per point"):
        sk.render_vtk_colors(scene, [np.zeros((3, 3))])
    with pytest.raises(sk.ValidationError, match=r"\[0, 1\]"):
        sk.render_vtk_colors(scene, [np.full((scene.actors[0].mesh.n_points, 3), 2.0)])


# -- what VTK cannot show ----------------------------------------------------------------
def test_refuses_what_vtk_would_clamp() -> None:
    sphere = pv.Sphere()
    with pytest.raises(sk.ShadekitError, match=rf"^mesh 1 \({pv.Cube().n_cells} cells\): .*specular_power"):
        too_shiny = sk.MeshActor(pv.Cube(), sk.Material(specular=1, specular_power=200))  # the second mesh: named
        sk.render_vtk(sk.Scene([sphere, too_shiny], lights=sk.Headlight(), window_size=WINDOW))
    spot = sk.SpotLight((0, 0, 2), (0, 0, 0), cone_angle=20, exponent=300)
    with pytest.raises(sk.ShadekitError, match="exponent"):
        sk.render_vtk(sk.Scene(sphere, lights=spot, window_size=WINDOW))
    with pytest.raises(sk.ShadekitError, match="diffuse"):
        sk.render_vtk(sk.Scene(sphere, sk.Material(diffuse=1.5), sk.Headlight(), window_size=WINDOW))
    bright = sk.MeshActor(sphere, sk.Material(ambient=0.8), scalars=sphere.points[:, 2])
    with pytest.raises(sk.RenderError, match="clamps the ambient coefficient"):
        sk.render_vtk(sk.Scene(bright, lights=sk.AmbientLight(intensity=2.0), window_size=WINDOW))
    coloured = sk.MeshActor(sphere, sk.Material(diffuse=(0.2, 0.5, 0.9)), scalars=sphere.points[:, 2])
    with pytest.raises(sk.RenderError, match="per-RGB diffuse"):
        sk.render_vtk(sk.Scene(coloured, lights=sk.Headlight(), window_size=WINDOW))
    tinted = sk.MeshActor(sphere, sk.Material(ambient=0.3), scalars=sphere.points[:, 2])
    with pytest.raises(sk.RenderError, match="coloured ambient light"):
        sk.render_vtk(sk.Scene(tinted, lights=sk.AmbientLight(color=(1, 0.5, 0.5)), window_size=WINDOW))


def test_bad_arguments() -> None:
    scene = sk.Scene(pv.Sphere(), window_size=WINDOW)
    with pytest.raises(sk.ValidationError, match="shading"):
        sk.render_vtk(scene, shading="smooth")
    with pytest.raises(sk.ValidationError, match="Scene"):
        sk.vtk_gbuffer(pv.Sphere())


def test_switching_the_shading_of_one_pipeline_renders_as_a_pipeline_of_that_shading():
    """set_shading in any order (flat's and the smooth polydata both built once) gives render_vtk's pixels."""
    plotter = pv.Plotter(off_screen=True, window_size=(80, 60))
    plotter.add_mesh(pv.Sphere(), color="tan", specular=0.4, smooth_shading=True)
    plotter.add_mesh(pv.Cube(center=(1, 0, 0)), scalars=np.arange(6.0), show_scalar_bar=False)
    scene = sk.Scene.from_plotter(plotter)
    plotter.close()
    with sk.VTKPipeline(scene, "gouraud") as pipe:
        ids = pipe.gbuffer(normals=False)
        for shading in ("flat", "phong", "flat", "gouraud"):
            pipe.set_shading(shading)
            assert np.array_equal(pipe.lit(), sk.render_vtk(scene, shading)), shading
        assert pipe.gbuffer(normals=False).cell_id is ids.cell_id  # the ids are kept across shadings
        read = pipe.gbuffer()  # the normals of the shading switched to last
    fresh = sk.vtk_gbuffer(scene, "gouraud")
    assert read.shading == "gouraud" and np.array_equal(read.normal, fresh.normal)
