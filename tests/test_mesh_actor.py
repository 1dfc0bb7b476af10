"""MeshActor (shadekit.mesh_actor): colouring from point or cell data, validation, the input left untouched."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk


# -- colouring from data --------------------------------------------------------------------------------
@pytest.fixture
def plane() -> pv.PolyData:
    """A 3 x 2 quad plane: 12 points, 6 cells."""
    plane = pv.Plane(i_resolution=3, j_resolution=2)
    plane.point_data["height"] = np.linspace(0, 1, plane.n_points)
    plane.cell_data["cell_id"] = np.arange(plane.n_cells, dtype=float)
    return plane


def test_named_point_scalars(plane):
    actor = sk.MeshActor(plane, scalars="height", cmap="coolwarm")
    assoc, rgb = actor.colors()
    assert assoc == "point"
    np.testing.assert_array_equal(rgb, sk.map_scalars(plane["height"], "coolwarm"))


def test_named_cell_scalars_with_clim(plane):
    actor = sk.MeshActor(plane, scalars="cell_id", cmap="gray", clim=(0, 10))
    assoc, rgb = actor.colors()
    assert assoc == "cell" and rgb.shape == (6, 3)
    np.testing.assert_array_equal(rgb, sk.map_scalars(np.arange(6.0), "gray", (0, 10)))


def test_array_scalars_choose_by_length_and_preference():
    tet = pv.Tetrahedron()  # 4 points, 4 faces: a length-4 array matches both
    values = np.array([0.0, 1.0, 2.0, 3.0])
    assert sk.MeshActor(tet, scalars=values).colors()[0] == "point"
    assert sk.MeshActor(tet, scalars=values, preference="cell").colors()[0] == "cell"
    both = tet.copy()
    both.point_data["x"] = values
    both.cell_data["x"] = values[::-1]
    np.testing.assert_array_equal(
        sk.MeshActor(both, scalars="x", preference="cell").colors()[1], sk.map_scalars(values[::-1])
    )
    np.testing.assert_array_equal(sk.MeshActor(both, scalars="x").colors()[1], sk.map_scalars(values))


def test_uint8_rgb_arrays_are_colours(plane):
    rgb = np.zeros((plane.n_cells, 4), dtype=np.uint8)
    rgb[:, 0] = np.arange(6) * 50
    rgb[:, 3] = 255
    assoc, colors = sk.MeshActor(plane, scalars=rgb).colors()
    assert assoc == "cell"
    np.testing.assert_array_equal(colors, rgb[:, :3] / 255.0)
    # rgb=False maps them by magnitude, as PyVista does
    np.testing.assert_array_equal(
        sk.MeshActor(plane, scalars=rgb, rgb=False).colors()[1], sk.map_scalars(np.linalg.norm(rgb, axis=1))
    )


def test_float_rgb_needs_rgb_true_or_an_rgb_name(plane):
    colours = np.random.default_rng(1).random((plane.n_points, 3))
    np.testing.assert_array_equal(sk.MeshActor(plane, scalars=colours, rgb=True).colors()[1], colours)
    # without rgb=True a float (N, 3) array is a vector field, coloured by magnitude
    np.testing.assert_array_equal(
        sk.MeshActor(plane, scalars=colours).colors()[1], sk.map_scalars(np.linalg.norm(colours, axis=1))
    )
    plane.point_data["paint_rgb"] = colours  # PyVista's rule: a name ending in _rgb is colours
    np.testing.assert_array_equal(sk.MeshActor(plane, scalars="paint_rgb").colors()[1], colours)


def test_volume_point_scalars_are_carried_to_the_surface():
    grid = pv.ImageData(dimensions=(4, 4, 4)).cast_to_unstructured_grid()
    values = np.linalg.norm(grid.points - 1.5, axis=1)  # smallest inside, where no surface point is
    actor = sk.MeshActor(grid, scalars=values, cmap="viridis")
    assoc, rgb = actor.colors()
    assert assoc == "point" and rgb.shape == (actor.mesh.n_points, 3)
    original = actor.mesh.point_data["vtkOriginalPointIds"]
    # mapped with the whole grid's range (as PyVista's add_mesh), then carried to the surface points
    np.testing.assert_array_equal(rgb, sk.map_scalars(values)[original])
    assert rgb.min() > sk.map_scalars(values).min()  # the darkest colour is inside


def test_scalars_are_validated(plane):
    with pytest.raises(
        sk.ValidationError,
        match=r"scalars 'nope' is not a point or cell array of the mesh; it has \[.*'cell_id', 'height'\]",
    ):
        sk.MeshActor(plane, scalars="nope")
    with pytest.raises(
        sk.ValidationError,
        match=r"scalars must have one value \(or one row\) per point \(12\) or per cell \(6\) of the mesh, got an array of shape \(5,\)",
    ):
        sk.MeshActor(plane, scalars=np.zeros(5))
    with pytest.raises(sk.ValidationError, match=r"got an array of shape \(12, 2, 2\)"):
        sk.MeshActor(plane, scalars=np.zeros((12, 2, 2)))
    with pytest.raises(
        sk.ValidationError, match=r"an RGB array must have shape \(N, 3\) or \(N, 4\), got shape \(12,\)"
    ):
        sk.MeshActor(plane, scalars="height", rgb=True)
    with pytest.raises(sk.ValidationError, match="scalars must be finite"):
        sk.MeshActor(plane, scalars=np.full(12, np.nan))
    with pytest.raises(sk.ValidationError, match="cmap must be a matplotlib colormap name"):
        sk.MeshActor(plane, scalars="height", cmap="nope")
    with pytest.raises(sk.ValidationError, match=r"a float RGB array must hold values in \[0, 1\]"):
        sk.MeshActor(plane, scalars=np.full((12, 3), 2.0), rgb=True)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"material": "red"}, "material must be a shadekit Material, got 'red'"),
        ({"preference": "field"}, "preference must be one of 'point', 'cell'; got 'field'"),
        ({"normals": "vtk"}, "normals must be one of 'pymeshlab', 'mesh'; got 'vtk'"),
        ({"weighting": "cotangent"}, "weighting must be one of 'average', 'angle', 'area', 'max'; got 'cotangent'"),
        ({"rgb": "yes"}, "rgb must be True, False or None, got 'yes'"),
    ],
)
def test_mesh_actor_validation(kwargs, match):
    with pytest.raises(sk.ValidationError, match=match):
        sk.MeshActor(pv.Sphere(), **kwargs)


def test_mesh_actor_leaves_the_input_untouched(plane):
    before = {name: plane[name].copy() for name in plane.array_names}
    actor = sk.MeshActor(plane, scalars=np.arange(12.0))
    assert sorted(plane.array_names) == sorted(before) and sorted(actor.mesh.array_names) == sorted(before)
    for name, values in before.items():
        np.testing.assert_array_equal(plane[name], values)


def test_colours_are_fixed_when_the_actor_is_made(plane):
    actor = sk.MeshActor(plane, scalars="height", cmap="gray")
    first = actor.colors()[1].copy()
    plane.point_data["height"] = np.zeros(12)  # a later change to the mesh does not recolour the actor
    np.testing.assert_array_equal(actor.colors()[1], first)
