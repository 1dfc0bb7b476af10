"""Colours from data: map_scalars equals VTK's lookup-table mapping; direct RGB arrays; 8-bit rounding."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
import vtk
from vtk.util.numpy_support import numpy_to_vtk, vtk_to_numpy

import shadekit as sk


def vtk_map(lut: vtk.vtkScalarsToColors, values: np.ndarray, mode: int = vtk.VTK_COLOR_MODE_DEFAULT) -> np.ndarray:
    """VTK's own colours for ``values`` (uint8 RGB) from a lookup table."""
    return vtk_to_numpy(lut.MapScalars(numpy_to_vtk(np.ascontiguousarray(values)), mode, -1))[:, :3]


def as_uint8(rgb: np.ndarray) -> np.ndarray:
    """map_scalars' floats are table bytes / 255: back to the bytes, exactly."""
    out = np.rint(rgb * 255)
    np.testing.assert_array_equal(out / 255, rgb)
    return out.astype(np.uint8)


RNG = np.random.default_rng(7)
VALUES = np.r_[
    np.linspace(-1.5, 2.5, 2001),
    RNG.uniform(-0.2, 1.2, 5000),
    0.0,
    1.0,
    1 - 1e-12,
    1e-300,
    1e20,
    -1e20,
    1e300,
    -1e300,
    255 / 256,
    1 / 256,
    0.5,
]


@pytest.mark.parametrize("cmap", ["viridis", "coolwarm", "gray", "jet", "turbo", "plasma", "Reds"])
@pytest.mark.parametrize("clim", [(0.0, 1.0), (-0.3, 0.7), (0.25, 0.2500001)])
def test_map_scalars_equals_pyvista_lookup_table(cmap, clim):
    lut = pv.LookupTable(cmap)
    lut.scalar_range = clim
    np.testing.assert_array_equal(as_uint8(sk.map_scalars(VALUES, cmap, clim)), vtk_map(lut, VALUES))


@pytest.mark.parametrize("n_colors", [2, 16, 255])
def test_map_scalars_equals_lookup_table_of_any_size(n_colors):
    lut = pv.LookupTable("coolwarm", n_values=n_colors)
    lut.scalar_range = (-1, 2)
    np.testing.assert_array_equal(as_uint8(sk.map_scalars(VALUES, "coolwarm", (-1, 2), n_colors)), vtk_map(lut, VALUES))
    assert len(sk.colormap_table("coolwarm", n_colors)) == n_colors


@pytest.mark.parametrize("clim", [None, (-0.2, 0.3)])
def test_map_scalars_equals_the_table_add_mesh_builds(make_plotter, clim):
    mesh = pv.Sphere()
    mesh["z"] = mesh.points[:, 2] * 1.7
    pl = make_plotter()
    actor = pl.add_mesh(mesh, scalars="z", cmap="coolwarm", clim=clim)
    lut = actor.mapper.GetLookupTable()
    expected = vtk_map(lut, np.asarray(mesh["z"], dtype=np.float64))
    np.testing.assert_array_equal(as_uint8(sk.map_scalars(mesh["z"], "coolwarm", clim)), expected)
    if clim is None:  # PyVista's default clim is the data range
        assert lut.GetRange() == (mesh["z"].min(), mesh["z"].max())


def test_constant_scalars_map_as_vtk_maps_a_zero_range(make_plotter):
    mesh = pv.Sphere()
    mesh["c"] = np.full(mesh.n_points, 2.0)
    pl = make_plotter()
    lut = pl.add_mesh(mesh, scalars="c").mapper.GetLookupTable()
    assert lut.GetRange() == (2.0, 2.0)
    probe = np.array([1.0, 2.0, 2.0 + 1e-12, 2.5, 3.0])
    np.testing.assert_array_equal(as_uint8(sk.map_scalars(probe, "viridis", (2.0, 2.0))), vtk_map(lut, probe))
    np.testing.assert_array_equal(as_uint8(sk.map_scalars(mesh["c"])), vtk_map(lut, mesh["c"].astype(float)))


def test_table_ends_and_out_of_range_by_hand():
    table = sk.colormap_table("gray")
    assert table.dtype == np.uint8 and table.shape == (256, 3)
    # index floor((v - lo) * 256 / (hi - lo)); 128/256 is the first value of entry 128
    got = sk.map_scalars([-5.0, 0.0, 127.99 / 256, 128 / 256, 1.0, 5.0], "gray", (0, 1))
    np.testing.assert_array_equal(got * 255, [table[i] for i in (0, 0, 127, 128, 255, 255)])


def test_colormap_table_is_pyvista_lookup_table():
    for cmap in ("viridis", "coolwarm", "binary"):
        lut = pv.LookupTable(cmap)
        vtk_table = np.array([lut.GetTableValue(i)[:3] for i in range(lut.n_values)])
        np.testing.assert_array_equal(sk.colormap_table(cmap), np.rint(vtk_table * 255))


def test_map_scalars_validation():
    with pytest.raises(sk.ValidationError, match="scalars must be finite"):
        sk.map_scalars([0.0, np.nan])
    with pytest.raises(sk.ValidationError, match=r"scalars must have shape \(N,\), got shape \(2, 2\)"):
        sk.map_scalars(np.zeros((2, 2)))
    with pytest.raises(sk.ValidationError, match=r"clim must be \(min, max\) with min <= max, got \(2, 1\)"):
        sk.map_scalars([1.0], clim=(2, 1))
    with pytest.raises(sk.ValidationError, match=r"clim must have shape \(2,\)"):
        sk.map_scalars([1.0], clim=1)
    with pytest.raises(
        sk.ValidationError, match="cmap must be a matplotlib colormap name such as 'viridis', got 'nope'"
    ):
        sk.map_scalars([1.0], cmap="nope")
    with pytest.raises(sk.ValidationError, match="n_colors must be an integer in 1..65536, got 0"):
        sk.map_scalars([1.0], n_colors=0)
    assert sk.map_scalars(np.zeros(0)).shape == (0, 3)


# -- direct colours ----------------------------------------------------------------------------
def test_direct_rgb_uint8_and_float():
    u8 = np.array([[255, 0, 128, 7], [0, 255, 1, 255]], dtype=np.uint8)  # RGBA: alpha dropped
    np.testing.assert_array_equal(sk.direct_rgb(u8), u8[:, :3] / 255.0)
    f = np.array([[0.1, 0.2, 0.3], [1.0, 0.0, 0.5]], dtype=np.float32)
    np.testing.assert_array_equal(sk.direct_rgb(f), f)


@pytest.mark.parametrize(
    "arr, match",
    [
        (np.zeros((3, 2)), r"an RGB array must have shape \(N, 3\) or \(N, 4\), got shape \(3, 2\)"),
        (np.zeros(3), r"got shape \(3,\)"),
        (np.array([[300, 0, 0]]), r"an integer RGB array must hold values in 0..255, got values in \[0, 300\]"),
        (np.array([[1.5, 0, 0]]), r"a float RGB array must hold values in \[0, 1\], got values in \[0, 1.5\]"),
        (np.array([[np.nan, 0, 0]]), "RGB array must be finite"),
        (np.array([["a", "b", "c"]]), "an RGB array must hold numbers"),
    ],
)
def test_direct_rgb_validation(arr, match):
    with pytest.raises(sk.ValidationError, match=match):
        sk.direct_rgb(arr)


def test_rgb_to_uint8_rounds_as_vtk_direct_scalars():
    rng = np.random.default_rng(3)
    f = np.r_[rng.random((20000, 3)), (np.arange(255 * 3).reshape(-1, 3) % 255 + 0.5) / 255, [[0, 1, 0.5]]]
    lut = pv.LookupTable()
    for dtype in (np.float64, np.float32):
        arr = f.astype(dtype)
        expected = vtk_map(lut, arr, vtk.VTK_COLOR_MODE_DIRECT_SCALARS)
        np.testing.assert_array_equal(sk.rgb_to_uint8(arr), expected)
    assert sk.rgb_to_uint8([[0.5, 0.25, 1.0]]).tolist() == [[128, 64, 255]]  # floor(255 v + 0.5)


def test_rgb_to_uint8_validation():
    with pytest.raises(
        sk.ValidationError, match=r"RGB colours must be in \[0, 1\] to become 8-bit colours, got values in \[0, 1.2\]"
    ):
        sk.rgb_to_uint8([[1.2, 0, 0]])
    with pytest.raises(sk.ValidationError, match=r"RGB colours must have shape \(N, 3\)"):
        sk.rgb_to_uint8([0.1, 0.2, 0.3])
