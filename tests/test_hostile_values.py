"""Hostile values (issue 9): no silent wrong result, no NaN or inf out, clear errors.

Each row is one parametrized case below; "before" is the code before the hardening
(``/work/wt/base``), each case run there on its own.

case | outcome before | outcome after

- huge_direction: DirectionalLight((1e200, 0, 0)) | direction (0, 0, 0): black image | direction (1, 0, 0)
- huge_view_up: Camera(view_up=(0, 1e200, 0)) | view_up (0, 0, 0) accepted | view_up (0, 1, 0)
- huge_rows: unit_rows of 1e200 rows | zero rows | unit rows
- two_lights_1e308: illuminate, default material | total NaN, overflow 0 | total 1, overflow 3
- two_lights_1e308_reference: illuminate_reference | total 1, overflow 3, with RuntimeWarnings |
  total 1, overflow 3, no warning
- two_lights_1e308_unclamped: clamp=False, k_d = 1 | diffuse and total inf, overflow 3 |
  all finite (the largest float), overflow 3
- two_ambient_1e308: k_a = 0 | ambient NaN, total NaN | ambient 0, total 0
- shade_points_1e308: shaded mesh data | NaN in shade_rgb and shade_specular | finite, shade_overflow > 0
- rasterize_1e308: image from the rasterizer | NaN pixels | finite image in [0, 1], overflow > 0
- normals_2_components: normals="mesh" | rendered (a kernel reads past each row) | MeshError at MeshActor: shape (N, 3)
- normals_4_components: normals="mesh" | rendered, 4th component dropped | MeshError: shape (N, 3)
- normals_1d: normals="mesh" | numpy AxisError at render | MeshError: shape (N, 3)
- normals_nan: normals="mesh" | rendered, the NaN row as a zero normal | MeshError: rows with NaN or inf
- normals_missing: normals="mesh", no array | MeshError at render | MeshError at MeshActor construction
- point_set: Scene(pv.PointSet) | pyvista PointSetCellOperationError | MeshError "a PointSet ... has no cells"
- corrupt_offsets: PolyData offsets past the ids | IndexError at render (index 36 ...) | MeshError "offsets are corrupt"
- nan_points: NaN coordinates | MeshError at render, no actor named | MeshError at Scene, "mesh 1 (...)"
- two_vertex_face: a 2-id polygon | MeshError at render, no actor named | MeshError at Scene, "mesh 0 ('bad', 2 cells)"
- tiny_mesh: a sphere of radius 1e-13 | "position and focal_point must differ, ..." | framed and rendered
- numpy_reprs: np.float64 view_angle, cone_angle | message shows "np.float64(200.0)" | message shows 200.0
- far_mesh_1e38: coordinates 5e37 | VTK image: 11 % lit instead of 19 % | MeshError at Scene: beyond 1e37
- collapsed_float32: size 1 at 1e7 | VTK draws the float32-rounded mesh | MeshError at Scene: collapses in float32
- corrupt_cache: garbage numba index and data files | ValueError / UnpicklingError from pickle |
  recompiled, cache rewritten
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

import shadekit as sk
from shadekit._arrays import unit_rows

ROOT = Path(__file__).resolve().parents[1]
HUGE = [sk.DirectionalLight((0, 0, -1), intensity=1e308)] * 2
ONE_POINT = ([[0.0, 0.0, 0.0]], [[0.0, 0.0, 1.0]], (0.0, 0.0, 5.0))


def _sphere_with_normals(normals: np.ndarray | None) -> pv.PolyData:
    sphere = pv.Sphere(theta_resolution=8, phi_resolution=8)
    if normals is not None:
        sphere.point_data.set_array(normals(sphere.n_points) if callable(normals) else normals, "Normals")
    return sphere


def _nan_normals(n: int) -> np.ndarray:
    normals = np.tile([0.0, 0.0, 1.0], (n, 1))
    normals[3] = np.nan
    return normals


def _finite_outputs(out: sk.Illumination) -> bool:
    return all(np.isfinite(a).all() for a in (out.ambient, out.diffuse, out.specular, out.total))


# -- vectors beyond 1e154 ----------------------------------------------------------------------


def test_huge_direction():
    assert sk.DirectionalLight((1e200, 0, 0)).direction == (1.0, 0.0, 0.0)
    assert sk.DirectionalLight((1.7e308, -1.7e308, 0)).direction == pytest.approx((2**-0.5, -(2**-0.5), 0.0))


def test_huge_view_up():
    camera = sk.Camera(position=(0, 0, 5), view_up=(0, 1e200, 0))
    assert camera.view_up == (0.0, 1.0, 0.0)


def test_huge_rows():
    rows = np.array([[1e200, 1e200, 0.0], [0.0, -1e300, 0.0], [3.0, 4.0, 0.0], [0.0, 0.0, 0.0]])
    out = unit_rows(rows)
    assert np.allclose(np.linalg.norm(out[:3], axis=1), 1.0)
    assert out[2].tolist() == [0.6, 0.8, 0.0] and out[3].tolist() == [0.0, 0.0, 0.0]


# -- sums beyond float64 -----------------------------------------------------------------------


@pytest.mark.parametrize("evaluate", [sk.illuminate, sk.illuminate_reference], ids=["kernel", "reference"])
def test_two_lights_1e308(evaluate):
    with np.errstate(all="raise"):  # the reference must not even warn
        out = evaluate(*ONE_POINT, HUGE)
    assert _finite_outputs(out)
    assert out.total.tolist() == [[1.0, 1.0, 1.0]] and out.overflow == 3


@pytest.mark.parametrize("evaluate", [sk.illuminate, sk.illuminate_reference], ids=["kernel", "reference"])
def test_two_lights_1e308_unclamped(evaluate):
    material = sk.Material(ambient=0.5, diffuse=1.0, specular=1.0, specular_power=1)
    out = evaluate(*ONE_POINT, HUGE + [sk.AmbientLight(intensity=1e308)] * 2, material, clamp=False)
    assert _finite_outputs(out)
    assert out.diffuse.max() == np.finfo(np.float64).max and out.overflow == 3


@pytest.mark.parametrize("evaluate", [sk.illuminate, sk.illuminate_reference], ids=["kernel", "reference"])
def test_two_ambient_1e308(evaluate):
    out = evaluate(*ONE_POINT, [sk.AmbientLight(intensity=1e308)] * 2, sk.Material(ambient=0.0))
    assert _finite_outputs(out)
    assert out.ambient.tolist() == [[0.0, 0.0, 0.0]] and out.total.tolist() == [[0.0, 0.0, 0.0]]


def test_shade_points_1e308():
    scene = sk.Scene(pv.Sphere(theta_resolution=8, phi_resolution=8), lights=HUGE, window_size=(32, 24))
    (shaded,) = sk.shade_points(scene, clamp=False)
    for name in shaded.point_data.keys():
        assert np.isfinite(np.asarray(shaded.point_data[name], dtype=np.float64)).all(), name
    assert int(shaded.field_data["shade_overflow"][0]) > 0


def test_rasterize_1e308():
    scene = sk.Scene(pv.Sphere(theta_resolution=8, phi_resolution=8), lights=HUGE, window_size=(32, 24))
    image = sk.render(scene, shading="phong")
    pixels = np.asarray(image)
    assert np.isfinite(pixels).all() and pixels.min() >= 0 and pixels.max() == 1.0
    assert image.overflow > 0


# -- arrays a kernel reads ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("normals", "message"),
    [
        (lambda n: np.tile([0.0, 1.0], (n, 1)), r"must have shape \(50, 3\), got shape \(50, 2\)"),
        (lambda n: np.tile([0.0, 0.0, 1.0, 0.0], (n, 1)), r"must have shape \(50, 3\), got shape \(50, 4\)"),
        (lambda n: np.ones(n), r"must have shape \(50, 3\), got shape \(50,\)"),
        (_nan_normals, "has 1 rows with NaN or inf"),
    ],
    ids=["normals_2_components", "normals_4_components", "normals_1d", "normals_nan"],
)
def test_bad_mesh_normals(normals, message):
    mesh = _sphere_with_normals(normals)
    with pytest.raises(sk.MeshError, match="^normals='mesh': the 'Normals' point array " + message):
        sk.MeshActor(mesh, normals="mesh")  # when it is made, before any kernel runs


def test_normals_missing():
    mesh = _sphere_with_normals(None)
    del mesh.point_data["Normals"]
    with pytest.raises(sk.MeshError, match="it has no 'Normals' point array"):
        sk.MeshActor(mesh, normals="mesh")


# -- clear errors ------------------------------------------------------------------------------


def test_point_set():
    with pytest.raises(sk.MeshError, match=r"^mesh 0 \(0 cells\): a PointSet \(4 points\) has no cells"):
        sk.Scene(pv.PointSet(np.eye(4, 3)))


def test_corrupt_offsets():
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk

    cube = pv.Cube().triangulate()
    offsets = np.array(cube.GetPolys().GetOffsetsArray(), dtype=np.int64)
    offsets[-1] += 50  # past the end of the point ids
    cells = vtk.vtkCellArray()
    conn = np.array(cube.GetPolys().GetConnectivityArray(), dtype=np.int64)
    cells.SetData(numpy_to_vtk(offsets, deep=1), numpy_to_vtk(conn, deep=1))
    bad = pv.PolyData()
    bad.points = cube.points
    bad.SetPolys(cells)
    with pytest.raises(sk.MeshError, match=r"polygon offsets are corrupt: .* end at the 36 point ids"):
        sk.Scene(bad)


def test_nan_points():
    sphere = pv.Sphere(theta_resolution=8, phi_resolution=8)
    sphere.points[5] = np.nan
    with pytest.raises(sk.MeshError, match=r"^mesh 1 \(96 cells\): the mesh has 1 points with NaN or inf"):
        sk.Scene([pv.Cube(), sphere])


def test_two_vertex_face():
    bad = pv.PolyData([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]], faces=[3, 0, 1, 2, 2, 0, 1])
    with pytest.raises(sk.MeshError, match=r"^mesh 0 \('bad', 2 cells\): the mesh has 1 polygons with fewer than 3"):
        sk.Scene(pv.MultiBlock({"bad": bad}))


def test_tiny_mesh():
    scene = sk.Scene(pv.Sphere(radius=1e-13), lights=sk.Headlight(), window_size=(32, 24))
    assert 0 < scene.camera.distance < 1e-11
    assert np.asarray(sk.render(scene)).max() > 0.5


def test_numpy_reprs():
    with pytest.raises(sk.ValidationError) as info:
        sk.Camera(position=(0, 0, 5), view_angle=np.float64(200))
    assert "got 200.0" in str(info.value) and "np." not in str(info.value)
    with pytest.raises(sk.ValidationError) as info:
        sk.SpotLight(cone_angle=np.float64(95))
    assert "got 95.0" in str(info.value) and "np." not in str(info.value)


def test_far_mesh_1e38():
    with pytest.raises(sk.MeshError, match=r"coordinates up to 5e\+37, beyond the 1e\+37 that VTK's float32"):
        sk.Scene(pv.Sphere(radius=1e37, center=(4e37, 0, 0)))


def test_collapsed_float32():
    with pytest.raises(sk.MeshError, match=r"where float32 .* steps by 1: it collapses in VTK"):
        sk.Scene(pv.Sphere(radius=0.5, center=(1e7, 0, 0)))
    sk.Scene(pv.Sphere(radius=0.5, center=(1e5, 0, 0)))  # coarse in float32, but drawn


def test_corrupt_cache(tmp_path):
    """Garbage in every index and data file of the reflection kernel: it is compiled again, in a child process."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path), PYTHONPATH=str(ROOT))
    code = textwrap.dedent(
        """
        import shadekit as sk
        out = sk.illuminate([[0, 0, 0]], [[0, 0, 1]], (0, 0, 5), sk.DirectionalLight((0, 0, -1)))
        print(out.diffuse.tolist())
        """
    )

    def run() -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=600)

    assert run().returncode == 0
    files = sorted(tmp_path.rglob("_reflection_kernel.*.nb[ic]"))
    assert files
    for path in files:
        path.write_bytes(b"garbage, not a pickle")
    again = run()
    assert again.returncode == 0, again.stderr
    assert again.stdout.strip() == "[[1.0, 1.0, 1.0]]"
    index = next(p for p in files if p.name.startswith("_reflection_kernel._kernel-") and p.suffix == ".nbi")
    with open(index, "rb") as f:  # written anew: numba's version, then the pickled index
        assert isinstance(pickle.load(f), str)
