"""Fragments hold visibility only (shadekit.raster.fragments); shaders interpolate the surface from them."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit.raster.fragments import fragment_normals, fragment_positions, fragment_positions_normals, interpolated


def _scene(mesh=None, **kwargs) -> sk.Scene:
    kwargs.setdefault("lights", [sk.PointLight((0.5, 0.5, 2.0))])
    return sk.Scene(pv.Sphere() if mesh is None else mesh, window_size=(60, 45), **kwargs)


def test_fragments_hold_visibility_only():
    frag = sk.rasterize(_scene()).fragments
    assert frag._fields == ("index", "actor", "triangle", "cell", "barycentric", "depth", "front_facing")
    np.testing.assert_allclose(frag.barycentric.sum(axis=1), 1.0, atol=1e-12)


def test_a_flat_render_never_computes_point_normals():
    """The rasterizer needs positions only; flat shading lights with cell normals (and VTK's flat pipeline too)."""
    for model in ("phong", "vtk"):
        scene = _scene()
        sk.render(scene, shading="flat", model=model)
        assert "point_normals" not in vars(scene.actors[0].surface())
    scene = _scene()
    sk.render_vtk(scene, "flat")
    assert "point_normals" not in vars(scene.actors[0].surface())
    sk.render(scene, shading="phong")
    assert "point_normals" in vars(scene.actors[0].surface())


def test_gbuffer_position_and_normal_are_interpolated_from_the_surface_when_asked_for():
    scene = _scene(pv.Sphere().translate((0.6, 0, 0)))
    gb = sk.rasterize(scene)
    assert "position" not in vars(gb) and "normal" not in vars(gb)
    surf = scene.actors[0].surface()
    np.testing.assert_array_equal(gb.position[gb.mask], fragment_positions(gb.fragments, surf))
    np.testing.assert_array_equal(gb.normal[gb.mask], fragment_normals(gb.fragments, surf))
    np.testing.assert_allclose(np.linalg.norm(gb.normal[gb.mask], axis=1), 1.0, atol=1e-12)
    assert not gb.position[~gb.mask].any() and not gb.normal[~gb.mask].any()


def test_normals_of_back_faces_are_not_flipped_in_the_gbuffer():
    """Seen from behind, a plane's G-buffer normal is its own (+z); the shaders flip it for lighting."""
    plane = pv.Plane(i_resolution=2, j_resolution=2)
    scene = _scene(plane, camera=sk.Camera(position=(0.2, 0.1, -3.0), focal_point=(0, 0, 0)))
    gb = sk.rasterize(scene)
    assert not gb.front_facing[gb.mask].any()
    np.testing.assert_allclose(gb.normal[gb.mask], np.tile((0.0, 0.0, 1.0), (int(gb.mask.sum()), 1)), atol=1e-12)


def test_interpolation_reproduces_a_linear_function_of_position():
    scene = _scene(camera=sk.Camera(position=(1.0, 2.0, 3.0), focal_point=(0, 0, 0)))
    gb = sk.rasterize(scene)
    surf = scene.actors[0].surface()
    ramp = surf.points @ np.array([[1.0, 0.5], [-2.0, 0.25], [0.5, 1.0]])
    np.testing.assert_allclose(
        interpolated(gb.fragments, surf.triangles, ramp),
        gb.position[gb.mask] @ np.array([[1.0, 0.5], [-2.0, 0.25], [0.5, 1.0]]),
        atol=1e-12,
    )


def test_several_meshes_interpolate_their_own_surface():
    left, right = pv.Sphere(radius=0.4).translate((-0.5, 0, 0)), pv.Cube(x_length=0.6).translate((0.5, 0, 0))
    scene = sk.Scene([sk.MeshActor(left), sk.MeshActor(right)], window_size=(80, 40))
    gb = sk.rasterize(scene)
    for k, mesh in enumerate((left, right)):
        here = gb.actor == k
        assert here.any()
        lo, hi = np.array(mesh.bounds[::2]), np.array(mesh.bounds[1::2])
        p = gb.position[here]
        assert np.all((p >= lo - 1e-9) & (p <= hi + 1e-9))


@pytest.mark.filterwarnings("ignore::shadekit.GeometryWarning")  # the clip leaves degenerate slivers, on purpose
def test_positions_and_normals_in_one_pass_are_those_of_the_two_functions_bit_for_bit():
    """The fused pass (what Phong shading reads) gives fragment_positions and fragment_normals exactly; with two-sided
    lighting the normals of back faces are negated, the front faces' untouched."""
    scene = _scene(
        pv.Sphere(theta_resolution=40, phi_resolution=40).clip("x"), camera=sk.Camera(position=(1.2, 2.0, 0.4))
    )
    frag, surf = sk.rasterize(scene).fragments, scene.actors[0].surface()
    back = ~frag.front_facing
    assert back.sum() > 50 and frag.front_facing.sum() > 50  # the inside of the cut sphere shows
    positions, normals = fragment_positions_normals(frag, surf)
    assert np.array_equal(positions, fragment_positions(frag, surf))
    assert np.array_equal(normals, fragment_normals(frag, surf))
    positions, lit = fragment_positions_normals(frag, surf, two_sided=True)
    assert np.array_equal(positions, fragment_positions(frag, surf))
    assert np.array_equal(lit[back], -normals[back]) and np.array_equal(lit[~back], normals[~back])
