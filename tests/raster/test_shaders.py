"""The shaders (shadekit.raster.shaders): flat, Gouraud and Phong shading against hand-worked values, VTK's orientation."""

from __future__ import annotations

import math

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk

EYE_DISTANCE = 5.0


def front_camera(view_angle: float = 30.0) -> sk.Camera:
    return sk.Camera(
        position=(0, 0, EYE_DISTANCE),
        focal_point=(0, 0, 0),
        view_up=(0, 1, 0),
        view_angle=view_angle,
        clipping_range=(1.0, 10.0),
    )


def analytic_sphere(size: tuple[int, int], view_angle: float = 30.0, radius: float = 1.0):
    """Exact ray/sphere hits for :func:`front_camera`: (hit mask, unit normals, hit points), row 0 at the top."""
    width, height = size
    tan = math.tan(math.radians(view_angle) / 2)
    x = ((np.arange(width) + 0.5) * 2 / width - 1) * tan * width / height
    y = (1 - (np.arange(height) + 0.5) * 2 / height) * tan
    d = np.stack(np.broadcast_arrays(x[None, :], y[:, None], -np.ones((height, width))), axis=-1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    eye = np.array([0, 0, EYE_DISTANCE])
    b = d @ eye
    disc = b**2 - (eye @ eye - radius**2)
    hit = disc > 0
    t = -b - np.sqrt(np.where(hit, disc, 0))
    points = eye + t[..., None] * d
    return hit, points / radius, points


def smooth_sphere(resolution: int = 120) -> pv.PolyData:
    return pv.Sphere(radius=1.0, theta_resolution=resolution, phi_resolution=resolution)


# -- Phong -------------------------------------------------------------------------------------------


def test_phong_matches_the_analytic_shading_of_a_sphere():
    """I = k_a L_a + k_d (n.l) L_d + k_s (r.v)^alpha L_s with the exact sphere normals, pixel by pixel."""
    size = (160, 120)
    material = sk.Material(color=(1.0, 0.8, 0.6), ambient=0.1, diffuse=0.5, specular=0.3, specular_power=8)
    to_light = np.array([1.0, 1.0, 2.0]) / math.sqrt(6)
    lights = [sk.AmbientLight(intensity=1.0), sk.DirectionalLight(direction=tuple(-to_light))]
    scene = sk.Scene(
        sk.MeshActor(smooth_sphere(), material, normals="mesh"), lights=lights, camera=front_camera(), window_size=size
    )
    image = sk.render(scene, shading="phong")
    hit, n, p = analytic_sphere(size)
    v = np.array([0, 0, EYE_DISTANCE]) - p
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    ndotl = n @ to_light
    r = 2 * ndotl[..., None] * n - to_light
    spec = np.where(ndotl > 0, np.maximum(np.sum(r * v, axis=-1), 0) ** 8, 0)
    expected = (
        0.1 * np.array([1.0, 0.8, 0.6])
        + np.maximum(ndotl, 0)[..., None] * 0.5 * np.array([1.0, 0.8, 0.6])
        + 0.3 * spec[..., None]
    )
    both = hit & image.gbuffer.mask
    assert np.count_nonzero(hit != image.gbuffer.mask) < 0.02 * hit.sum()  # silhouette of the tessellation
    error = np.abs(np.asarray(image)[both] - np.clip(expected[both], 0, 1))
    assert np.quantile(error, 0.99) < 0.01 and error.max() < 0.03
    assert np.all(np.asarray(image)[~image.gbuffer.mask] == 0.0)  # black background


def test_gouraud_loses_a_highlight_inside_a_large_triangle():
    """The lecture: Gouraud shading interpolates vertex intensities, so a highlight that peaks inside a polygon
    and at none of its vertices is lost; Phong shading evaluates it at every pixel."""
    ico = pv.Icosphere(nsub=1)  # 80 large triangles
    surf = sk.MeshActor(ico).surface()
    face = int(np.argmax(surf.cell_normals @ np.array([0.3, 0.2, 1.0])))
    normal = surf.cell_normals[face]
    centre = surf.cell_centers[face]
    camera = sk.Camera(
        position=tuple(centre + 1.6 * normal), focal_point=tuple(centre), view_up=(0, 1, 0), view_angle=30
    )
    light = sk.DirectionalLight(direction=tuple(-normal))  # along the view: r = v at the face centre
    shiny = sk.Material(diffuse=0.4, specular=0.5, specular_power=200)
    scene = sk.Scene(ico, shiny, [light], camera=camera, window_size=(120, 120))
    phong, gouraud = sk.render(scene, shading="phong"), sk.render(scene, shading="gouraud")
    in_face = phong.gbuffer.cell == face
    assert in_face.sum() > 2000
    # the vertices see the highlight at twice their angle to the face normal: (r.v)^200 vanishes there
    vertex_angle = math.degrees(
        math.acos(
            min(
                1.0,
                float(np.min(surf.point_normals[surf.triangles[surf.triangle_cells == face]].reshape(-1, 3) @ normal)),
            )
        )
    )
    assert vertex_angle > 10
    phong_peak = np.asarray(phong)[in_face].max()
    gouraud_peak = np.asarray(gouraud)[in_face].max()
    assert phong_peak > 0.85  # 0.4 + 0.5 at the centre
    assert gouraud_peak < 0.42  # diffuse only (0.4 cos theta), no highlight
    # where the highlight peaks: at the image centre, the face centre's projection
    row, col = np.unravel_index(np.argmax(np.where(in_face, np.asarray(phong)[..., 0], 0)), in_face.shape)
    assert abs(row - 59.5) < 4 and abs(col - 59.5) < 4
    # without the specular term the two shadings agree closely: the difference is the highlight
    matte = scene.replace(mesh=sk.MeshActor(ico, sk.Material(diffuse=0.4)))
    diff = np.abs(np.asarray(sk.render(matte, "phong")) - np.asarray(sk.render(matte, "gouraud")))[in_face]
    assert diff.max() < 0.03


# -- flat ----------------------------------------------------------------------------------------------


def test_flat_shading_gives_each_face_its_lambert_value():
    """A cube seen from (1, 1, 1), light arriving from (1, 2, 3): the faces +x, +y, +z get k_d cos theta =
    0.8 * (1, 2, 3) / sqrt(14), one value per face."""
    cube = pv.Cube()
    camera = sk.Camera(position=(4, 4, 4), focal_point=(0, 0, 0), view_up=(0, 0, 1))
    to_light = np.array([1.0, 2.0, 3.0]) / math.sqrt(14)
    scene = sk.Scene(
        cube,
        sk.Material(diffuse=0.8),
        [sk.DirectionalLight(direction=tuple(-to_light))],
        camera=camera,
        window_size=(100, 100),
    )
    image = sk.render(scene, shading="flat")
    gb = image.gbuffer
    normals = gb.surfaces[0].cell_normals
    seen = np.unique(gb.cell[gb.mask])
    assert len(seen) == 3
    for cell in seen:
        values = np.asarray(image)[gb.cell == cell]
        expected = 0.8 * float(normals[cell] @ to_light)
        np.testing.assert_allclose(values, expected, atol=1e-12)
    assert sorted(round(0.8 * float(normals[c] @ to_light) * math.sqrt(14) / 0.8) for c in seen) == [1, 2, 3]


def test_flat_vtk_model_lights_each_pixel_with_the_face_normal():
    """VTK lights flat polygons per fragment: with a point light the face normal is constant but the light
    direction is not, so one face shows a gradient; the lecture's flat shading keeps one value per face."""
    square = pv.Plane(i_size=2, j_size=2, i_resolution=1, j_resolution=1)
    light = sk.PointLight(position=(0.9, 0.0, 0.5))
    scene = sk.Scene(square, sk.Material(diffuse=1.0), [light], camera=front_camera(), window_size=(60, 60))
    lecture = sk.render(scene, shading="flat", model="phong")
    vtk_like = sk.render(scene, shading="flat", model="vtk")
    mask = lecture.gbuffer.mask
    assert np.ptp(np.asarray(lecture)[mask]) == 0.0
    # per pixel: n.l = 0.5 / |light - p| for p on the plane z = 0 with n = +z
    p = vtk_like.gbuffer.position[mask]
    expected = 0.5 / np.linalg.norm(np.array([0.9, 0.0, 0.5]) - p, axis=1)
    np.testing.assert_allclose(np.asarray(vtk_like)[mask][:, 0], np.minimum(expected, 1.0), atol=1e-12)


# -- Gouraud: perspective-correct colour interpolation -------------------------------------------------------


@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_vertex_colours_interpolate_perspective_correctly(shading):
    """Red = (x + 4) / 8 and green = (y + 4) / 8 at the corners of a tilted quad, lit by ambient light only:
    both are linear in world space, so at the pixel whose ray meets the quad at (8/3, 8/3, -16/3) both are
    (8/3 + 4) / 8 = 5/6, exactly as OpenGL interpolates colours (screen-linear weights would differ)."""
    pts = np.array([[-4, -4, -2], [4, -4, -6], [4, 4, -6], [-4, 4, -2]], float)
    quad = pv.PolyData(pts, faces=[4, 0, 1, 2, 3])
    colours = np.column_stack([(pts[:, 0] + 4) / 8, (pts[:, 1] + 4) / 8, np.zeros(4)])
    actor = sk.MeshActor(quad, sk.Material(ambient=1.0, diffuse=0.0), scalars=colours, rgb=True)
    camera = sk.Camera(
        position=(0, 0, 0), focal_point=(0, 0, -1), view_up=(0, 1, 0), view_angle=90.0, clipping_range=(1.0, 10.0)
    )
    image = sk.render(sk.Scene(actor, lights=[sk.AmbientLight()], camera=camera, window_size=(2, 2)), shading)
    np.testing.assert_allclose(np.asarray(image)[0, 1], [5 / 6, 5 / 6, 0.0], atol=1e-12)
    # pixel (1, 0) looks along (-0.5, -0.5, -1) and meets the plane at t = 4 / 1.25: x = y = -1.6
    np.testing.assert_allclose(np.asarray(image)[1, 0], [(4 - 1.6) / 8, (4 - 1.6) / 8, 0.0], atol=1e-12)


# -- two-sided lighting, overflow, background, supersampling -------------------------------------------------


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_back_faces_are_lit_with_the_flipped_normal(shading):
    """An open square seen from behind under a headlight is lit as from the front (VTK's two-sided lighting)."""
    square = pv.Plane(i_size=2, j_size=2, i_resolution=4, j_resolution=4)  # normal +z
    lights = [sk.Headlight()]
    front = sk.Scene(square, sk.Material(diffuse=0.7), lights, camera=front_camera(), window_size=(50, 50))
    behind_cam = sk.Camera(
        position=(0, 0, -EYE_DISTANCE), focal_point=(0, 0, 0), view_up=(0, 1, 0), clipping_range=(1.0, 10.0)
    )
    back = front.replace(camera=behind_cam)
    seen_front, seen_back = sk.render(front, shading), sk.render(back, shading)
    assert seen_front.gbuffer.front_facing[seen_front.gbuffer.mask].all()
    assert not seen_back.gbuffer.front_facing.any()
    centre = np.asarray(seen_back)[25, 25]
    np.testing.assert_allclose(centre, np.asarray(seen_front)[25, 25], atol=0.01)
    assert centre[0] > 0.6


def test_overflow_is_counted_and_the_image_clamped():
    """k_a = 0.5 and k_d = 1 under a light along the view: I = 0.5 + cos theta exceeds 1 where cos theta > 0.5,
    on the disc of radius sin(60 degrees) of the sphere's visible cap (in normal terms)."""
    size = (120, 120)
    scene = sk.Scene(
        sk.MeshActor(smooth_sphere(), sk.Material(ambient=0.5, diffuse=1.0), normals="mesh"),
        lights=[sk.AmbientLight(), sk.DirectionalLight((0, 0, -1))],
        camera=front_camera(),
        window_size=size,
    )
    image = sk.render(scene)
    hit, n, _ = analytic_sphere(size)
    over = hit & (n[..., 2] > 0.5)
    assert image.overflow == pytest.approx(3 * over.sum(), rel=0.03)
    assert np.asarray(image).max() == 1.0


def test_background_colour_fills_uncovered_pixels():
    scene = sk.Scene(pv.Sphere(radius=0.2), lights=[sk.Headlight()], window_size=(40, 30), background="steelblue")
    image = sk.render(scene)
    corner = np.asarray(image)[0, 0]
    np.testing.assert_allclose(corner, pv.Color("steelblue").float_rgb)
    assert np.all(np.asarray(image)[~image.gbuffer.mask] == corner)


def test_supersampling_averages_samples_and_smooths_edges():
    size = (80, 60)
    scene = sk.Scene(
        sk.MeshActor(smooth_sphere(), sk.Material(ambient=1.0, diffuse=0.0), normals="mesh"),
        lights=[sk.AmbientLight()],
        camera=front_camera(),
        window_size=size,
    )
    plain, smooth = sk.render(scene), sk.render(scene, supersample=4)
    assert smooth.shape == plain.shape == (60, 80, 3)
    assert smooth.gbuffer.window_size == (320, 240)
    partial = (np.asarray(smooth)[..., 0] > 0) & (np.asarray(smooth)[..., 0] < 1)
    assert partial.sum() > 50 and not ((np.asarray(plain) > 0) & (np.asarray(plain) < 1)).any()
    # the covered fraction approaches the sphere's exact disc: half-angle asin(1/5) of a 15-degree half view
    radius_px = math.tan(math.asin(0.2)) / math.tan(math.radians(15)) * 30
    assert np.asarray(smooth)[..., 0].sum() == pytest.approx(math.pi * radius_px**2, rel=0.01)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"shading": "toon"}, "shading"),
        ({"model": "cook-torrance"}, "model"),
        ({"supersample": 0}, "supersample"),
        ({"supersample": True}, "supersample"),
        ({"supersample": 2.0}, "supersample"),
    ],
)
def test_bad_render_arguments_are_refused(kwargs, message):
    scene = sk.Scene(pv.Sphere(), window_size=(20, 10))
    with pytest.raises(sk.ValidationError, match=message):
        sk.render(scene, **kwargs)


def test_rendered_image_is_an_array_with_its_provenance():
    image = sk.render(sk.Scene(pv.Sphere(), lights=[sk.Headlight()], window_size=(30, 20)), "gouraud", "vtk")
    assert isinstance(image, np.ndarray) and image.dtype == np.float64 and image.shape == (20, 30, 3)
    assert (image.shading, image.model, image.overflow) == ("gouraud", "vtk", 0)
    assert type(image * 255) is np.ndarray  # arithmetic gives plain data


# -- orientation against pyvista -------------------------------------------------------------------------


def test_orientation_matches_plotter_screenshot(make_plotter):
    """An L of three cubes, unlit white on black: shadekit's image and Plotter.screenshot() cover the same
    pixels, row 0 at the top."""
    blocks = pv.Cube(center=(0, 0, 0)) + pv.Cube(center=(1.5, 0, 0)) + pv.Cube(center=(0, 2, 0), x_length=0.5)
    camera = sk.Camera(position=(0.5, 1.0, 9), focal_point=(0.5, 1.0, 0), view_up=(0, 1, 0), clipping_range=(5.0, 12.0))
    scene = sk.Scene(
        blocks, sk.Material(ambient=1.0, diffuse=0.0), [sk.AmbientLight()], camera=camera, window_size=(90, 70)
    )
    ours = np.asarray(sk.render(scene))[..., 0] > 0.5
    pl = make_plotter(window_size=(90, 70))
    pl.disable_anti_aliasing()
    pl.add_mesh(blocks, color="white", lighting=False)
    pl.background_color = "black"
    vcam = camera.to_vtk()
    pl.camera.position, pl.camera.focal_point, pl.camera.up = vcam.GetPosition(), vcam.GetFocalPoint(), vcam.GetViewUp()
    pl.camera.view_angle = vcam.GetViewAngle()
    pl.camera_set = True
    pl.show(auto_close=False)
    pl.camera.clipping_range = camera.clipping_range
    pl.render()
    theirs = pl.screenshot(return_img=True)[..., 0] > 127
    assert pl.ren_win.GetMultiSamples() == 0
    assert ours[10:20].any() and not ours[-8:].any()  # the tall block is at the top
    assert np.array_equal(ours, theirs)


def test_shading_a_gbuffer_of_another_scene_is_refused():
    from shadekit.raster import shade

    scene = sk.Scene(pv.Sphere(), lights=[sk.Headlight()], window_size=(20, 10))
    other = sk.Scene(pv.Cube(), lights=[sk.Headlight()], window_size=(20, 10))
    with pytest.raises(sk.ValidationError, match="G-buffer"):
        shade(sk.rasterize(other), scene)
    rgb, _ = shade(sk.rasterize(scene, window_size=(40, 20)), scene, "flat")
    assert rgb.shape[1] == 3 and np.all(rgb >= 0)


def test_supersampling_beyond_the_sample_limit_is_refused():
    scene = sk.Scene(pv.Sphere(), window_size=(16384, 16))
    with pytest.raises(sk.ValidationError, match="per side"):
        sk.render(scene, supersample=8)


def test_a_render_larger_than_the_memory_is_refused_before_it_is_drawn():
    # Linux overcommits: without the check the process was killed when the buffers were filled
    from shadekit._memory import available_memory, ensure_memory

    with pytest.raises(sk.ValidationError, match=r"needs 4294967296\.0 GiB of memory, but only .* GiB is available"):
        ensure_memory("it", 2**62)
    ensure_memory("it", 1)
    have = available_memory()
    need = 32768 * 32768 * 34  # frame buffers and float64 image of 2**30 samples: 34 GiB
    if have is None or have >= need:
        pytest.skip(f"this machine has {have} bytes available, enough for the 2**30-sample render")
    scene = sk.Scene(pv.Sphere(), lights=[sk.Headlight()], window_size=(16384, 16384))
    refused = r"rendering 32768x32768 pixels \(up to \d+ covered\) needs [\d.]+ GiB"
    with pytest.raises(sk.ValidationError, match=refused):
        sk.render(scene, supersample=2)


@pytest.mark.parametrize("shading", ["flat", "phong"])
def test_vtk_model_matches_a_lit_plotter_screenshot(make_plotter, shading):
    """With model="vtk" the rasterizer's pixels are VTK's: a lit pyvista render of the same sphere, material,
    lights and camera agrees within one 8-bit level on every covered pixel (measured: at most 1)."""
    sphere = pv.Sphere(radius=1.0, theta_resolution=48, phi_resolution=48)
    material = sk.Material(color=(0.9, 0.6, 0.3), ambient=0.1, diffuse=0.7, specular=0.5, specular_power=30)
    lights = [
        sk.AmbientLight(),
        sk.DirectionalLight((-1, -1, -1), intensity=0.8),
        sk.SpotLight((0, 3, 3), (0, 0, 0), cone_angle=25, exponent=2),
    ]
    camera = sk.Camera(position=(3.0, 2.0, 2.5), focal_point=(0, 0, 0), view_up=(0, 0, 1), clipping_range=(1.0, 9.0))
    normals = "pymeshlab" if shading == "flat" else "mesh"
    scene = sk.Scene(
        sk.MeshActor(sphere, material, normals=normals), lights=lights, camera=camera, window_size=(120, 90)
    )
    ours = sk.render(scene, shading, model="vtk")
    pl = make_plotter(window_size=(120, 90), lighting=None)
    pl.disable_anti_aliasing()
    actor = pl.add_mesh(sphere)
    prop = material.to_vtk()
    prop.SetInterpolation({"flat": 0, "phong": 2}[shading])
    actor.SetProperty(prop)
    for light in lights[1:]:
        pl.renderer.AddLight(light.to_vtk())
    pl.camera_set = True
    vcam = pl.renderer.GetActiveCamera()
    vcam.SetPosition(*camera.position)
    vcam.SetFocalPoint(*camera.focal_point)
    vcam.SetViewUp(*camera.view_up)
    pl.show(auto_close=False)
    vcam.SetClippingRange(*camera.clipping_range)
    pl.render()
    theirs = pl.screenshot(return_img=True).astype(float)
    ours_8bit = sk.rgb_to_uint8(np.asarray(ours).reshape(-1, 3)).reshape(ours.shape)  # VTK's rounding
    diff = np.abs(ours_8bit - theirs).max(axis=2)[ours.gbuffer.mask]
    assert diff.size > 2000 and diff.max() <= 1
