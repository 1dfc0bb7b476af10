"""VTK's per-pixel surface (shadekit.vtk_pixels) and its route to shadekit's fragments."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit.colors import rgb_to_uint8
from shadekit.raster import shade
from shadekit.raster.fragments import fragment_positions
from shadekit.vtk_pixels import cell_points, front_facing

WINDOW = (160, 120)
LIGHTS = [sk.AmbientLight(intensity=1.0), sk.DirectionalLight((0, 0, -1))]


def test_to_gbuffer_recovers_vtks_cells_and_positions() -> None:
    """VTK's pixels as shadekit fragments: VTK's ids and facing, weights that put each pixel at VTK's position."""
    plane = pv.Plane(i_size=1.0, j_size=1.0, i_resolution=5, j_resolution=4)
    scene = sk.Scene(
        [sk.MeshActor(pv.Sphere(radius=0.4)), sk.MeshActor(plane.translate((0, 0, -0.5)))],
        lights=LIGHTS,
        camera=sk.Camera(position=(0.4, 0.3, 3.0)),
        window_size=WINDOW,
    )
    vgb = sk.vtk_gbuffer(scene)
    gb = vgb.to_gbuffer(scene)
    np.testing.assert_array_equal(gb.mask, vgb.mask)
    np.testing.assert_array_equal(gb.cell, np.where(vgb.mask, vgb.cell_id, -1))
    np.testing.assert_array_equal(gb.actor, np.where(vgb.mask, vgb.actor_id, -1))
    np.testing.assert_array_equal(gb.front_facing, vgb.front_facing)
    frag = gb.fragments
    assert np.all(frag.barycentric >= -1e-3) and np.allclose(frag.barycentric.sum(axis=1), 1.0)
    for k, actor in enumerate(scene.actors):
        surf = actor.surface()
        here = frag.actor == k
        assert np.all(surf.triangle_cells[frag.triangle[here]] == frag.cell[here])
        part = frag.subset(here)
        np.testing.assert_allclose(fragment_positions(part, surf), vgb.position.reshape(-1, 3)[part.index], atol=1e-6)
    with pytest.raises(sk.ValidationError, match="not of this scene"):
        vgb.to_gbuffer(sk.Scene(pv.Sphere(), window_size=(20, 10)))


def test_a_ray_gbuffer_keeps_the_fans_its_points_were_found_with() -> None:
    """to_gbuffer of a ray G-buffer takes the triangles and weights its positions came from, mesh by mesh: the
    same as finding them again, and the fragments sit at the G-buffer's positions."""
    plane = pv.Plane(i_size=1.0, j_size=1.0, i_resolution=5, j_resolution=4)  # quads: fans of two triangles
    scene = sk.Scene(
        [sk.MeshActor(pv.Sphere(radius=0.4)), sk.MeshActor(plane.translate((0, 0, -0.5)))],
        camera=sk.Camera(position=(0.4, 0.3, 3.0)),
        window_size=WINDOW,
    )
    with sk.VTKPipeline(scene) as pipe:
        by_ray = pipe.gbuffer(normals=False, positions="ray")
    assert by_ray.fans is not None and set(np.unique(by_ray.actor_id[by_ray.mask])) == {0, 1}
    kept = by_ray.to_gbuffer(scene).fragments
    again = dataclasses.replace(by_ray, fans=None).to_gbuffer(scene).fragments
    np.testing.assert_array_equal(kept.triangle, again.triangle)
    np.testing.assert_array_equal(kept.barycentric, again.barycentric)
    for k, actor in enumerate(scene.actors):
        here = kept.actor == k
        at = fragment_positions(kept.subset(np.flatnonzero(here)), actor.surface())
        np.testing.assert_array_equal(at, by_ray.position.reshape(-1, 3)[kept.index[here]])


def test_front_facing_in_perspective_and_parallel_projection():
    normals = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    points = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 6.0]])  # the second lies behind the eye's plane
    assert front_facing(sk.Camera(position=(0, 0, 5)), normals, points).tolist() == [True, False]
    parallel = sk.Camera(position=(0, 0, 5), parallel_projection=True)
    assert front_facing(parallel, normals, points).tolist() == [True, True]  # only the direction counts


def _saddle_of_quads() -> pv.PolyData:
    """A saddle of 8 x 8 quads, none of them planar: each pixel's point depends on the fan triangle it is on."""
    x, y = np.meshgrid(np.linspace(-1, 1, 9), np.linspace(-1, 1, 9))
    return pv.StructuredGrid(x, y, 0.6 * x * y).extract_surface(algorithm="dataset_surface")


@pytest.mark.parametrize("parallel", [False, True], ids=["perspective", "parallel"])
@pytest.mark.parametrize(
    "mesh",
    [pv.Sphere(), pv.Cube(), _saddle_of_quads()],
    ids=["sphere", "cube of quads", "saddle of non-planar quads"],
)
def test_cell_points_are_the_points_vtk_interpolates(mesh: pv.PolyData, parallel: bool) -> None:
    """The ray through each pixel centre meets VTK's cell where VTK's value pass says it is, within float32 rounding."""
    cam = sk.Camera.framing(mesh.bounds, WINDOW, direction=(-1.0, -0.7, -0.5))
    if parallel:
        cam = dataclasses.replace(cam, parallel_projection=True, parallel_scale=0.5 * mesh.length)
    scene = sk.Scene(mesh, camera=cam, window_size=WINDOW)
    with sk.VTKPipeline(scene) as pipe:
        vgb, by_ray = pipe.gbuffer(normals=False), pipe.gbuffer(normals=False, positions="ray")
    points = cell_points(scene, vgb.actor_id, vgb.cell_id)
    off = np.linalg.norm(points - vgb.position, axis=-1)[vgb.mask] / mesh.length
    assert vgb.mask.sum() > 1000
    assert off.max() < 5e-5 and np.quantile(off, 0.99) < 1e-6  # grazing pixels move most with VTK's float32 ray
    assert not points[~vgb.mask].any()
    # the pipeline's ray G-buffer holds these points, and its fragments' triangles and weights put them there
    np.testing.assert_array_equal(by_ray.position, points)
    frag, surf = by_ray.to_gbuffer(scene).fragments, scene.actors[0].surface()
    assert np.all(surf.triangle_cells[frag.triangle] == frag.cell)
    np.testing.assert_allclose(fragment_positions(frag, surf), points.reshape(-1, 3)[frag.index], atol=1e-12)


def _fans_with_a_catch():
    """Polygons whose fans hold a triangle of no area, or cover a pixel twice."""
    theta, phi = np.meshgrid(np.linspace(0, 2 * np.pi, 25), np.linspace(0, np.pi, 13))
    grid = pv.StructuredGrid(np.sin(phi) * np.cos(theta), np.sin(phi) * np.sin(theta), np.cos(phi))
    pole_quads = grid.extract_surface(algorithm="dataset_surface")  # at the poles, two points of each quad are one
    yield "pole quads", pole_quads, sk.Camera(position=(0.3, 0.2, 4.0))
    pentagon = pv.PolyData(np.array([[-1, -1, 0], [0, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0.0]]), [5, 0, 1, 2, 3, 4])
    yield "pentagon, a vertex on an edge", pentagon, sk.Camera(position=(0.2, 0.1, 4.0))  # a fan triangle in a line
    folded = pv.PolyData(np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0.8, 0.2, 1.0]]), [4, 0, 1, 2, 3])
    yield "folded quad", folded, sk.Camera(position=(0.5, 0.5, 5.0), focal_point=(0.5, 0.5, 0.0))  # fans overlap


@pytest.mark.filterwarnings("ignore:.*zero-area faces")  # the pole's point, and the pentagon's point on an edge
@pytest.mark.parametrize(("mesh", "camera"), [pytest.param(m, c, id=name) for name, m, c in _fans_with_a_catch()])
def test_fan_triangles_are_the_ones_vtk_shows(mesh: pv.PolyData, camera: sk.Camera) -> None:
    """A fan triangle of no area never holds a pixel, and where a folded polygon's fan covers a pixel twice the
    nearer triangle does: on the rays and from VTK's own positions, each pixel lands where VTK's value pass says."""
    scene = sk.Scene(mesh, camera=camera.reset_clipping_range(mesh.bounds), window_size=(120, 90))
    with sk.VTKPipeline(scene) as pipe:
        by_value_pass, by_ray = pipe.gbuffer(normals=False), pipe.gbuffer(normals=False, positions="ray")
    covered, surf = by_value_pass.mask, scene.actors[0].surface()
    assert covered.sum() > 500
    for gb in (by_value_pass, by_ray):
        frag = gb.to_gbuffer(scene).fragments
        at = fragment_positions(frag, surf)
        off = np.linalg.norm(at - by_value_pass.position.reshape(-1, 3)[frag.index], axis=1) / mesh.length
        assert off.max() < 1e-5, (gb.positions, int((off >= 1e-5).sum()))


def test_cell_points_light_a_mesh_far_from_the_origin_as_vtk_does() -> None:
    """Far from the origin VTK's value pass rounds positions to float32 (1e-3 at 1e4), where its shader lights
    shifted points; the cross-check's G-buffer, on the camera's rays, agrees with VTK's lit image within 1 level."""
    far = pv.Sphere(theta_resolution=60, phi_resolution=60).translate((1e4, 0.0, 0.0))
    lights = [sk.PointLight(position=(1e4 + 2.0, 2.0, 2.0)), sk.Headlight()]
    scene = sk.Scene(far, sk.Material(specular=0.6, specular_power=60), lights, window_size=(200, 200))
    with sk.VTKPipeline(scene, "phong") as pipe:
        lit = pipe.lit().astype(float)
        by_ray, by_value_pass = pipe.gbuffer(normals=False, positions="ray"), pipe.gbuffer(normals=False)
    np.testing.assert_array_equal(by_ray.cell_id, by_value_pass.cell_id)  # the ids are read once
    assert np.abs(by_ray.position - by_value_pass.position)[by_ray.mask].max() > 1e-4  # VTK's float32 positions
    levels_off = []
    for gb in (by_ray, by_value_pass):
        vtk_pixels = gb.to_gbuffer(scene)
        rgb, _ = shade(vtk_pixels, scene, "phong", model="vtk")
        levels_off.append(
            np.abs(rgb_to_uint8(np.clip(rgb, 0, 1)) - lit.reshape(-1, 3)[vtk_pixels.fragments.index]).max()
        )
    assert levels_off[0] <= 1 < 5 < levels_off[1]  # lit at the value pass's positions, a highlight moves


def test_gbuffer_positions_are_checked() -> None:
    with sk.VTKPipeline(sk.Scene(pv.Sphere(), window_size=(16, 12))) as pipe:
        with pytest.raises(sk.ValidationError, match=r"positions must be one of.*'surface'"):
            pipe.gbuffer(positions="surface")
