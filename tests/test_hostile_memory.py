"""Hostile sizes (issue 9): whatever can grow past the machine is refused up front, with the GiB it needs.

Each row is one parametrized case below, run in its own child process, which reports its
outcome and its peak resident memory: a refusal must come before any big allocation
(the peak stays under :data:`PEAK_LIMIT`). "Before" is the code before the hardening
(``/work/wt/base``), each case run there on its own, except the cases that exhaust the
memory there (their outcome is the issue's).

case | outcome before | outcome after

- render_16384_filled: render at window_size 16384x16384 (the documented maximum), a plane filling it |
  killed at 24 GB (issue text: render peaks at 14 GB, save_image then adds 6.4 GB) | ValidationError up
  front, "rendering 16384x16384 pixels (up to 268435456 covered) needs 60.5 GiB of memory, but only
  18.9 GiB is available", peak 0.19 GiB
- save_image_16384: save_image of a 16384x16384 float image | killed at 24 GB (issue text: 6.4 GB float
  temporaries) | written in bands of rows, peak 1.25 GiB (Pillow's image of the PNG, 1 GiB)
- save_image_bands: a 300x200 float and an RGBA uint8 image saved in bands of 7 rows | one PNG each |
  the same bytes as in one band
- mesh_150m_triangles: MeshActor of a mesh of 150M triangles (one 150M-gon over 3 points) | accepted
  (peak 0.20 GiB); its render would build the surface (issue text: a 70M-triangle sphere killed after
  90 s at 24.3 GB) | MeshError at MeshActor, "the surface of a mesh of 150000000 triangles and 3 points
  needs 36.9 GiB of memory, but only 18.8 GiB is available: decimate the mesh ...", peak 0.18 GiB
- mesh_150m_own_normals: the same with normals="mesh" (no pymeshlab normals) | accepted, as above |
  MeshError at MeshActor, 27.9 GiB needed
- area_light_1000x1000: AreaLight(samples=(1000, 1000)) | accepted (compare then made 10^6 VTK lights:
  killed at 23.6 GB, issue text) | ValidationError: "make 1000000 point lights; at most 4096 in all ...
  VTK renders at most 512 lights in all"
- area_light_64x65: AreaLight(samples=(64, 65)) | accepted | ValidationError: 4160 point lights, at most 4096
- area_light_64x64_vtk: render_vtk with AreaLight(samples=(64, 64)) | not run (4096 lights in VTK's shader;
  issue text: from about 2,000 lights the shader fails to link, failed bars in compare) | RenderError
  "the scene has 4096 lights for VTK ... at most 512 are rendered", peak 0.19 GiB
- vtk_513_lights: VTKPipeline with 513 point lights | accepted | RenderError naming VTK's limit
- vtk_512_lights: VTKPipeline with 512 point lights | accepted | accepted
- rasterize_30000: rasterize at window_size 30000x30000, a plane filling it | refused after using 10 GB
  (issue text) | ValidationError up front, "rasterizing 30000x30000 pixels (up to 900000000 covered)
  needs 62.0 GiB of memory, but only 19.0 GiB is available", peak 0.19 GiB
- crosscheck_16384: sk.crosscheck at window_size 16384x16384 | killed at 24 GB (issue text: compare) |
  ValidationError before VTK's window opens, "a cross-check of 16384x16384 pixels needs ... GiB"
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: The peak resident memory a refused case may reach: importing shadekit, VTK and numba takes about 0.5 GB.
PEAK_LIMIT = 1.5 * 2**30

_PRELUDE = """
import json, resource, numpy as np, pyvista as pv, shadekit as sk
from shadekit._memory import available_memory

def report(outcome, message=""):
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print("RESULT " + json.dumps({"outcome": outcome, "message": str(message), "peak": peak,
                                  "available": available_memory()}))

def filled_plane(size):
    camera = sk.Camera(position=(0, 0, 0.2), focal_point=(0, 0, 0), view_up=(0, 1, 0), clipping_range=(0.1, 1))
    return sk.Scene(pv.Plane(i_resolution=4, j_resolution=4), lights=[sk.Headlight()], camera=camera,
                    window_size=size)

KEEP = []  # the arrays VTK's cell arrays share

def fan(n_triangles):
    # one polygon of n + 2 vertices over 3 points: n triangles for 4 bytes each, as VTK's 32-bit cell array holds it
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkCellArray
    ids = np.zeros(n_triangles + 2, np.int32)
    ids[1], ids[2] = 1, 2
    offsets = np.array([0, ids.size], np.int32)
    KEEP.extend([ids, offsets])
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtk(offsets), numpy_to_vtk(ids))
    mesh = pv.PolyData(np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]))
    mesh.SetPolys(cells)
    mesh.point_data["Normals"] = np.tile([0.0, 0, 1], (3, 1))
    return mesh

try:
{body}
except sk.ShadekitError as error:
    report(type(error).__name__, error)
"""

CASES = {
    "render_16384_filled": "image = sk.render(filled_plane((16384, 16384)))\nreport('rendered')",
    "save_image_16384": (
        "import tempfile, os\n"
        "path = os.path.join(tempfile.mkdtemp(), 'big.png')\n"
        "sk.save_image(path, np.broadcast_to(np.float64(0.5), (16384, 16384, 3)))\n"
        "head = open(path, 'rb').read(24)\n"
        "report('written', [int.from_bytes(head[16:20], 'big'), int.from_bytes(head[20:24], 'big')])"
    ),
    "save_image_bands": (
        "import tempfile, os, shadekit.raster.image as image\n"
        "rng = np.random.default_rng(0)\n"
        "pictures = [rng.random((200, 300, 3)), rng.integers(0, 256, (200, 300, 4), dtype=np.uint8)]\n"
        "folder = tempfile.mkdtemp()\n"
        "def saved(stem): return [open(sk.save_image(os.path.join(folder, f'{stem}{k}.png'), p), 'rb').read()\n"
        "                         for k, p in enumerate(pictures)]\n"
        "one = saved('one')\n"
        "image.BAND_BYTES = 7 * 300 * 8\n"
        "banded = saved('banded')\n"
        "report('same' if one == banded else 'different')"
    ),
    "mesh_150m_triangles": "sk.MeshActor(fan(150_000_000))\nreport('accepted')",
    "mesh_150m_own_normals": "sk.MeshActor(fan(150_000_000), normals='mesh')\nreport('accepted')",
    "area_light_1000x1000": "sk.AreaLight(samples=(1000, 1000))\nreport('accepted')",
    "area_light_64x65": "sk.AreaLight(samples=(64, 65))\nreport('accepted')",
    "area_light_64x64_vtk": (
        "sk.render_vtk(sk.Scene(pv.Sphere(), lights=[sk.AreaLight(samples=(64, 64))], window_size=(32, 24)))\n"
        "report('rendered')"
    ),
    "vtk_513_lights": (
        "lights = [sk.PointLight((0, 0, 3))] * 513\n"
        "sk.VTKPipeline(sk.Scene(pv.Sphere(), lights=lights, window_size=(32, 24))).close()\n"
        "report('accepted')"
    ),
    "vtk_512_lights": (
        "lights = [sk.PointLight((0, 0, 3))] * 512\n"
        "sk.VTKPipeline(sk.Scene(pv.Sphere(), lights=lights, window_size=(32, 24))).close()\n"
        "report('accepted')"
    ),
    "rasterize_30000": "sk.rasterize(filled_plane((300, 300)), window_size=(30000, 30000))\nreport('rasterized')",
}

#: case -> (expected outcome, a regular expression its message must match, whether the case may skip when the
#: machine has the memory the work needs)
EXPECTED = {
    "render_16384_filled": (
        "ValidationError",
        r"rendering 16384x16384 pixels \(up to 268435456 covered\) needs "
        r"[\d.]+ GiB of memory, but only [\d.]+ GiB is available",
        True,
    ),
    "save_image_16384": ("written", r"\[16384, 16384\]", False),
    "save_image_bands": ("same", "", False),
    "mesh_150m_triangles": (
        "MeshError",
        r"the surface of a mesh of 150000000 triangles and 3 points needs [\d.]+ "
        r"GiB of memory, but only [\d.]+ GiB is available: decimate the mesh",
        True,
    ),
    "mesh_150m_own_normals": ("MeshError", r"150000000 triangles and 3 points needs [\d.]+ GiB", True),
    "area_light_1000x1000": (
        "ValidationError",
        r"samples 1000x1000 make 1000000 point lights; at most 4096 in all "
        r".*VTK renders at most 512 lights",
        False,
    ),
    "area_light_64x65": ("ValidationError", r"make 4160 point lights; at most 4096", False),
    "area_light_64x64_vtk": ("RenderError", r"the scene has 4096 lights for VTK .* at most 512 are rendered", False),
    "vtk_513_lights": ("RenderError", r"the scene has 513 lights for VTK .* at most 512 are rendered", False),
    "vtk_512_lights": ("accepted", "", False),
    "rasterize_30000": (
        "ValidationError",
        r"rasterizing 30000x30000 pixels \(up to 900000000 covered\) needs "
        r"[\d.]+ GiB of memory",
        True,
    ),
}


def run_case(name: str) -> dict:
    """Run one case in a child process; its outcome, message, peak resident bytes and the memory available."""
    code = _PRELUDE.replace("{body}", textwrap.indent(CASES[name], "    "))
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=600)
    lines = [line for line in done.stdout.splitlines() if line.startswith("RESULT ")]
    assert done.returncode == 0 and lines, f"{name}: exit {done.returncode}\n{done.stderr[-3000:]}"
    return json.loads(lines[-1][len("RESULT ") :])


@pytest.mark.parametrize("name", list(CASES))
def test_hostile_memory(name):
    outcome, message, may_fit = EXPECTED[name]
    result = run_case(name)
    if may_fit and result["outcome"] != outcome and result["available"] and result["available"] > 64 * 2**30:
        pytest.skip(f"this machine has {result['available'] / 2**30:.0f} GiB available: the work fits")
    assert result["outcome"] == outcome, result
    assert re.search(message, result["message"]), result
    # refused (or done) without a big allocation: the child's whole peak stays near the cost of its imports
    limit = PEAK_LIMIT + (1.5 * 2**30 if name == "save_image_16384" else 0)  # Pillow's 1 GiB image of the PNG
    assert result["peak"] < limit, f"{name}: peak {result['peak'] / 2**30:.2f} GiB"


def test_a_cross_check_at_the_largest_window_is_refused_before_vtk_opens_it():
    """compare at 16384x16384 was killed at 24 GB (issue 9): the whole cross-check is counted first."""
    import pyvista as pv

    import shadekit as sk

    scene = sk.Scene(pv.Sphere(), window_size=(16384, 16384))
    with pytest.raises(sk.ValidationError, match=r"a cross-check of 16384x16384 pixels needs [0-9.]+ GiB"):
        sk.crosscheck(scene, shadings="flat")
