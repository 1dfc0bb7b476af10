"""Multisample anti-aliasing (shadekit.raster.multisample) against VTK's own multisampled windows on llvmpipe.

The VTK side is always a real offscreen window and its screenshot; the sample positions and the
resolve are also checked against values worked by hand from Mesa's table and VTK's resolve shader.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from pyvista import examples
from shared import pixel_camera, polygon_mesh

import shadekit as sk
from shadekit.raster.multisample import SAMPLE_POSITIONS, render_multisampled, resolve

# Mesa's lp_sample_pos_4x (lp_rast.c), pixels from the pixel's corner, written here again rather than imported
MESA_4X = [(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)]
# a white sample on black, k of n samples lit, through the gamma-2.2 resolve: round(255 (k / n) ** (1 / 2.2))
WHITE_LEVELS = {4: [0, 136, 186, 224, 255], 3: [0, 155, 212, 255], 2: [0, 186, 255]}


def _levels(image) -> np.ndarray:
    return np.round(np.asarray(image)[..., :3] * 255).astype(int)


def _screenshot(plotter: pv.Plotter) -> tuple[np.ndarray, int]:
    """The window's 8-bit image and the sample count VTK really used."""
    shot = plotter.screenshot(return_img=True)[..., :3].astype(int)
    return shot, plotter.ren_win.GetMultiSamples()


def _plotter(make_plotter, samples: int | None, size=(300, 200)) -> pv.Plotter:
    """An offscreen plotter; ``samples`` set on the window before its first render (``None``: PyVista's theme)."""
    pl = make_plotter(window_size=size)
    if samples is not None:
        pl.ren_win.SetMultiSamples(samples)
    return pl


def _agreement(plotter: pv.Plotter, shading) -> tuple[np.ndarray, sk.raster.MultisampledImage, int]:
    """Per-pixel largest channel difference of shadekit's multisampled prediction from the window's screenshot."""
    shot, n = _screenshot(plotter)
    scene = sk.Scene.from_plotter(plotter)
    predicted = sk.render(scene, shading, "vtk", multisamples=n)
    multi = render_multisampled(scene, shading, "vtk", n)
    assert np.array_equal(_levels(predicted), multi.image)
    return np.abs(_levels(predicted) - shot).max(axis=2), multi, n


# -- the sample positions -----------------------------------------------------------------------------


def _corner_rectangles(width: int, height: int):
    """Rectangles whose upper right corner lies at (fx, fy) inside pixel (c, r) (window x, y, y up), one per cell."""
    fractions = [0.25, 0.5, 0.75, 1.0]
    points, faces, cases = [], [], []
    for i, fx in enumerate(fractions):
        for j, fy in enumerate(fractions):
            c, r = 4 + 8 * i, 4 + 8 * j
            k = len(points)
            for x, y in [(c - 2, r - 2), (c + fx, r - 2), (c + fx, r + fy), (c - 2, r + fy)]:
                points.append((x - width / 2, y - height / 2))
            faces.append([k, k + 1, k + 2, k + 3])
            cases.append((fx, fy, c, r))
    return polygon_mesh(points, faces), cases


@pytest.mark.parametrize("requested", [2, 3, 4, 8])
def test_sample_positions_are_llvmpipes(make_plotter, requested):
    """Pixel (c, r) under a rectangle cornered at (c + fx, r + fy) lights the samples with x < fx and y < fy."""
    width = height = 40
    mesh, cases = _corner_rectangles(width, height)
    pl = _plotter(make_plotter, requested, (width, height))
    pl.add_mesh(mesh, color="white", lighting=False)
    pl.set_background("black")
    pl.camera_position = [(0, 0, 10), (0, 0, 0), (0, 1, 0)]
    pl.enable_parallel_projection()
    pl.camera.parallel_scale = height / 2
    shot, n = _screenshot(pl)
    assert n == min(requested, 4)  # llvmpipe gives at most 4
    for fx, fy, c, r in cases:
        lit = sum(1 for sx, sy in MESA_4X[:n] if sx < fx and sy < fy)  # y up from the pixel's lower edge
        assert shot[height - 1 - r, c, 0] == WHITE_LEVELS[n][lit], (fx, fy)
    # shadekit's model of the same window, level for level
    scene = sk.Scene(
        mesh,
        sk.Material(color="white", ambient=1.0, diffuse=0.0, specular=0.0),
        [sk.AmbientLight(intensity=1.0)],
        camera=pixel_camera(width, height),
        window_size=(width, height),
    )
    assert np.array_equal(_levels(sk.render(scene, "flat", "vtk", multisamples=n)), shot)
    assert [tuple(p) for p in SAMPLE_POSITIONS[n]] == MESA_4X[:n]


def test_the_resolve_is_vtks_gamma_average():
    # measured on this machine's VTK (../shared/facts): 0.5 on black and 0.8 on 0.2, 1 to 3 of 4 samples
    for fg, bg, expected in [(128, 0, [68, 93, 112]), (204, 51, [115, 152, 180])]:
        for k, level in zip((1, 2, 3), expected):
            samples = np.array([[fg, bg, fg]] * k + [[bg, fg, bg]] * (4 - k), np.uint8)
            assert resolve(samples)[[0, 2]].tolist() == [level, level]


# -- meshes as plotters hold them ---------------------------------------------------------------------


@pytest.mark.parametrize("samples", [2, 4])
@pytest.mark.parametrize("shape", ["flat cube", "smooth sphere"])
def test_flat_and_smooth_meshes_match_the_window(make_plotter, samples, shape):
    pl = _plotter(make_plotter, samples)
    if shape == "flat cube":
        pl.add_mesh(pv.Cube(), color="tan")
        pl.camera.azimuth = 20  # every edge slanted
    else:
        pl.add_mesh(pv.Sphere(), color="tan", specular=0.4, smooth_shading=True)
    diff, multi, n = _agreement(pl, "flat" if shape == "flat cube" else "phong")
    assert n == samples
    assert diff.max() <= 1
    assert multi.edge.sum() > 100  # there was something to anti-alias
    assert np.array_equal(multi.edge, (multi.covered > 0) & (multi.covered < n))  # one mesh: edges are partly covered


def test_overlapping_meshes_are_depth_tested_per_sample(make_plotter):
    """A plane, a sphere half sunk into it and a second sphere crossing the first: edges where surfaces cut."""
    pl = _plotter(make_plotter, 4)
    pl.add_mesh(pv.Plane(i_size=4, j_size=4), color="white")
    pl.add_mesh(pv.Sphere(center=(0, 0, 0.0)), color="red", smooth_shading=True)
    pl.add_mesh(pv.Sphere(radius=0.4, center=(0.4, 0.2, 0.35)), color="blue", specular=0.5, smooth_shading=True)
    diff, multi, _ = _agreement(pl, ["flat", "phong", "phong"])
    assert diff.max() <= 1
    # pixels where two meshes share the samples, neither of them the background
    both = multi.edge & (multi.covered == 4)
    assert both.sum() > 50


def test_a_default_plotter_of_the_ant(make_plotter):
    """PyVista's default plotter (the theme asks for 8 samples, llvmpipe gives 4): the issue's bar."""
    pl = make_plotter(window_size=(400, 300))
    pl.add_mesh(examples.load_ant(), color="tan", specular=0.4, smooth_shading=True)
    diff, multi, n = _agreement(pl, "phong")
    assert n == 4
    assert np.mean(diff <= 1) >= 0.999
    assert diff[~multi.edge].max() <= 1
    # attributes come from the pixel centre: covered samples whose triangle misses the centre, extrapolated
    assert any((gb.fragments.barycentric.min(axis=1) < -0.05).any() for gb in multi.gbuffers)


# -- the rasterizer at a sample -------------------------------------------------------------------------


def test_sample_none_is_the_pixel_centre_bit_for_bit():
    scene = sk.Scene(pv.Sphere(), window_size=(64, 48))
    centre, at_half = sk.rasterize(scene), sk.rasterize(scene, sample=(0.5, 0.5))
    for a, b in zip(centre.fragments, at_half.fragments):
        assert np.array_equal(a, b)


def test_one_sample_is_the_render_without_multisampling(make_plotter):
    pl = _plotter(make_plotter, 0)
    pl.add_mesh(pv.Sphere(), color="tan", specular=0.4, smooth_shading=True)
    diff, multi, n = _agreement(pl, "phong")
    assert n == 0 and multi.samples == 1 and diff.max() <= 1
    scene = sk.Scene.from_plotter(pl)
    assert np.array_equal(
        multi.image,
        sk.rgb_to_uint8(np.asarray(sk.render(scene, "phong", "vtk")).reshape(-1, 3)).reshape(multi.image.shape),
    )
    assert not multi.edge.any() and np.array_equal(multi.covered == 1, sk.rasterize(scene).mask)


def test_a_sample_sees_its_own_position():
    """A triangle edge at window x = 10.3 covers pixel 10's samples left of 0.3 and keeps the centre's weights."""
    width, height = 20, 10
    mesh = polygon_mesh([(0 - 10, 0 - 5), (10.3 - 10, 0 - 5), (10.3 - 10, 10 - 5), (0 - 10, 10 - 5)], [[0, 1, 2, 3]])
    scene = sk.Scene(mesh, camera=pixel_camera(width, height), window_size=(width, height))
    centre = sk.rasterize(scene)
    assert not centre.mask[5, 10] and centre.mask[5, 9]
    left = sk.rasterize(scene, sample=(0.125, 0.625))
    assert left.mask[5, 10] and not sk.rasterize(scene, sample=(0.375, 0.125)).mask[5, 10]
    # the weights are the pixel centre's, extrapolated outside the square
    i = np.flatnonzero(left.fragments.index == 5 * width + 10)[0]
    weights = left.fragments.barycentric[i]
    surf = scene.actors[0].surface()
    position = weights @ surf.points[surf.triangles[left.fragments.triangle[i]]]
    assert np.allclose(position[:2], (10.5 - 10, (height - 1 - 5 + 0.5) - 5))


def test_triangle_edge_marks_pixels_whose_samples_see_different_triangles_of_one_mesh():
    """Two squares of one mesh meet at window x = 10.3: pixel 10's first sample on the left, the others right."""
    width, height = 20, 10
    corners = [(0, 0), (10.3, 0), (10.3, 10), (0, 10), (20, 0), (20, 10)]
    mesh = polygon_mesh([(x - 10, y - 5) for x, y in corners], [[0, 1, 2, 3], [1, 4, 5, 2]])
    scene = sk.Scene(mesh, camera=pixel_camera(width, height), window_size=(width, height))
    multi = render_multisampled(scene, "flat", "vtk", 4)
    assert (multi.covered == 4).all() and not multi.edge.any()  # one mesh covers every sample
    assert multi.triangle_edge[:, 10].all()  # every row's pixel 10 straddles the squares' shared edge
    # the same pixels as the per-sample images' triangles give (each square's diagonal too)
    first = multi.gbuffers[0]
    expected = np.zeros((height, width), bool)
    for gb in multi.gbuffers[1:]:
        expected |= (gb.actor != first.actor) | (gb.triangle != first.triangle)
    assert np.array_equal(multi.triangle_edge, expected)
    assert np.count_nonzero(multi.triangle_edge) < width * height // 2  # most pixels' samples see one triangle


def test_deterministic_on_any_thread_count(split_kernels):
    scene = sk.Scene(pv.Sphere(theta_resolution=80, phi_resolution=80), window_size=(160, 120))
    before = sk.threads()
    images = []
    try:
        for threads in (1, 2, 3, 1):  # 3: parts of unequal length
            sk.set_threads(threads)
            images.append(render_multisampled(scene, "phong", "vtk", 4).image)
    finally:
        sk.set_threads(before)
    assert all(np.array_equal(image, images[0]) for image in images[1:])


# -- per-actor shadings and bad values ---------------------------------------------------------------------


def test_one_shading_per_actor():
    scene = sk.Scene(
        [sk.MeshActor(pv.Sphere(center=(-0.6, 0, 0))), sk.MeshActor(pv.Sphere(center=(0.6, 0, 0)))],
        lights=[sk.Headlight()],
        window_size=(80, 40),
    )
    mixed = np.asarray(sk.render(scene, ["flat", "phong"]))
    flat, phong = np.asarray(sk.render(scene, "flat")), np.asarray(sk.render(scene, "phong"))
    actor = sk.rasterize(scene).actor
    assert np.array_equal(mixed[actor == 0], flat[actor == 0])
    assert np.array_equal(mixed[actor == 1], phong[actor == 1])
    assert not np.array_equal(flat[actor == 1], phong[actor == 1])
    with pytest.raises(sk.ValidationError, match="1 names for a scene of 2 actors"):
        sk.render(scene, ["flat"])
    with pytest.raises(sk.ValidationError, match=r"shading\[1\]"):
        sk.render(scene, ["flat", "toon"])


@pytest.mark.parametrize("bad", [8, 5, -1, 2.5, True])
def test_bad_multisample_counts_are_refused(bad):
    scene = sk.Scene(pv.Sphere(), window_size=(20, 10))
    with pytest.raises(sk.ValidationError, match="multisamples"):
        sk.render(scene, multisamples=bad)


def test_bad_samples_are_refused():
    scene = sk.Scene(pv.Sphere(), window_size=(20, 10))
    with pytest.raises(sk.ValidationError, match="GetMultiSamples"):
        render_multisampled(scene, samples=8)
    with pytest.raises(sk.ValidationError, match="cannot be combined"):
        sk.render(scene, multisamples=4, supersample=2)
    for sample in [(1.0, 0.5), (0.3, 0.5), (-0.125, 0.5), (0.5,), "centre"]:
        with pytest.raises(sk.ValidationError, match="sample"):
            sk.rasterize(scene, sample=sample)


def test_a_multisampled_render_the_memory_cannot_hold_is_refused_before_drawing():
    from shadekit._memory import available_memory

    scene = sk.Scene(pv.Plane(i_size=10, j_size=10), window_size=(16384, 16384))
    have = available_memory()
    if have is None or have > 16384**2 * 100:  # the frame buffers and per-sample images alone: ~90 bytes a pixel
        pytest.skip("this machine could hold the render")
    with pytest.raises(sk.ValidationError, match=r"rendering 4 samples of 16384x16384 pixels .* GiB"):
        sk.render(scene, multisamples=4)
