"""VTK's per-pixel surface (shadekit.vtk_pixels) and its route to shadekit's fragments."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit.raster.fragments import fragment_positions
from shadekit.vtk_pixels import front_facing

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


def test_front_facing_in_perspective_and_parallel_projection():
    normals = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    points = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 6.0]])  # the second lies behind the eye's plane
    assert front_facing(sk.Camera(position=(0, 0, 5)), normals, points).tolist() == [True, False]
    parallel = sk.Camera(position=(0, 0, 5), parallel_projection=True)
    assert front_facing(parallel, normals, points).tolist() == [True, True]  # only the direction counts
