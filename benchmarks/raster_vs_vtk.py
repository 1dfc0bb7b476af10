"""shadekit's rasterizer next to VTK's offscreen OpenGL (Mesa llvmpipe here) on the same scene, in one run.

Both render the same mesh (a UV sphere of about 1,000,000 triangles by default), material,
3 lights (directional, point, spot; and the ambient term) and window (1920 x 1080), with Phong
shading (``model="phong"``, the lecture's; ``sk.render(..., model="vtk")`` matches VTK's pixels
to 1 level on this scene). Each is
warmed up with one untimed frame, then every timed frame orbits the camera, so nothing that
depends on the camera can be reused, as when a user turns a model around; the two alternate
frame by frame, so that both see the same load on a shared machine:

* shadekit: ``sk.render(scene.replace(camera=...))`` -> (H, W, 3) float image; the
  camera-independent arrays (triangles, normals) come from the per-mesh cache.
* VTK: set the camera of a ``pyvista.Plotter(off_screen=True)``, ``plotter.render()`` and
  ``plotter.screenshot()`` (the 8-bit image read back).

Printed: the time of each (best and median of the repeats, and the median CPU time of the
process, llvmpipe's threads included, which a busy shared machine distorts less), their
ratios, and shadekit's peak
memory during a render (numpy allocations traced by ``tracemalloc``, and the process RSS)
against the bytes of the mesh arrays plus the G-buffer. ``--cold`` also starts a new process
that imports shadekit and renders once (numba's on-disk cache warm, the mesh cache empty).

The camera orbits as ``Plotter.reset_camera()`` frames the sphere (``--zoom 1``, about 290,000
pixels covered); ``--zoom 1.6`` brings it closer (about 790,000 pixels, more per-pixel shading).

``--stages`` adds the time of each stage of ``sk.render`` (its kernels, timed where they are called; the
same table times an older checkout put first on ``PYTHONPATH``); ``--scaling`` adds the table of 0.1M to 10M
triangles at 1920x1080 and 400x300 to 3840x2160 pixels for 1M, each renderer in a new process whose
peak RSS over its warm frames is read (``/proc/self/clear_refs``), and which is killed past
``--memory-limit-mb`` (6 GiB: a quarter of a 24 GB machine).

Run: ``python benchmarks/raster_vs_vtk.py [--size 1920x1080] [--resolution 1000 502] [--repeats 5]
[--zoom 1.0] [--shading phong] [--cold] [--stages] [--scaling] [--json]``
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import textwrap
import time
import tracemalloc

import numba
import numpy as np
import pyvista as pv

import shadekit as sk
from shadekit._jit import nonnegative, parallel_for


def packed_triangles(surf) -> np.ndarray:
    """The rasterizer's cached int32 copy of a surface's triangles (found where an older checkout keeps it too)."""
    fragments = sk.raster.fragments
    packed = fragments.packed_surface if hasattr(fragments, "packed_surface") else sk.raster.gbuffer._packed
    return packed(surf).triangles


def rss_mb() -> tuple[float, float]:
    """(current, peak) resident set size of this process in MiB."""
    fields = {}
    with open("/proc/self/status") as status:
        for line in status:
            key, _, value = line.partition(":")
            fields[key] = value
    return int(fields["VmRSS"].split()[0]) / 1024, int(fields["VmHWM"].split()[0]) / 1024


def build(resolution: tuple[int, int], size: tuple[int, int], zoom: float):
    """The mesh, its actor, the lights, and the scene of the benchmark."""
    mesh = pv.Sphere(radius=1.0, theta_resolution=resolution[0], phi_resolution=resolution[1])
    material = sk.Material(color=(0.9, 0.6, 0.3), ambient=0.1, diffuse=0.7, specular=0.5, specular_power=30)
    lights = [
        sk.AmbientLight(intensity=1.0),  # VTK's ambient term is the property's k_a * ambient colour: L_a = 1
        sk.DirectionalLight(direction=(-1, -1, -1), intensity=0.8),
        sk.PointLight(position=(2.5, 2.0, 2.0), attenuation=(1.0, 0.05, 0.0), color=(1.0, 0.95, 0.9)),
        sk.SpotLight(position=(0, 3, 3), focal_point=(0, 0, 0), cone_angle=25, exponent=2, color=(0.7, 0.8, 1.0)),
    ]
    actor = sk.MeshActor(mesh, material, normals="mesh")  # the sphere's own normals, as VTK uses them
    scene = sk.Scene(actor, lights=lights, camera=orbit(mesh, size, 0, zoom), window_size=size)
    return mesh, actor, scene


def orbit(mesh: pv.PolyData, size: tuple[int, int], k: int, zoom: float = 1.0) -> sk.Camera:
    """Frame k of an orbit, 7 degrees of azimuth per frame, framed as ``Plotter.reset_camera()`` frames the
    mesh, then moved ``zoom`` times closer (``zoom=1.6``: the sphere fills most of the window's height)."""
    angle = math.radians(30 + 7 * k)
    direction = (-math.cos(angle), -math.sin(angle), -0.5)
    cam = sk.Camera.framing(mesh.bounds, size, direction=direction)
    centre = np.asarray(cam.focal_point)
    closer = centre + (np.asarray(cam.position) - centre) / zoom
    return sk.Camera(position=tuple(closer), focal_point=cam.focal_point, view_up=cam.view_up).reset_clipping_range(
        mesh.bounds
    )


def vtk_plotter(mesh: pv.PolyData, scene: sk.Scene, shading: str) -> pv.Plotter:
    pl = pv.Plotter(off_screen=True, window_size=scene.window_size, lighting=None)
    pl.disable_anti_aliasing()
    actor = pl.add_mesh(mesh)  # the sphere's own point normals, as shadekit's actor uses them
    prop = scene.actors[0].material.to_vtk()
    prop.SetInterpolation({"flat": 0, "gouraud": 1, "phong": 2}[shading])
    actor.SetProperty(prop)
    for light in scene.lights:
        if not isinstance(light, sk.AmbientLight):
            pl.renderer.AddLight(light.to_vtk())
    pl.background_color = scene.background
    pl.camera_set = True
    return pl


def set_vtk_camera(pl: pv.Plotter, cam: sk.Camera) -> None:
    vcam = pl.renderer.GetActiveCamera()
    vcam.SetPosition(*cam.position)
    vcam.SetFocalPoint(*cam.focal_point)
    vcam.SetViewUp(*cam.view_up)
    vcam.SetViewAngle(cam.view_angle)
    vcam.SetClippingRange(*cam.clipping_range)


def streamed_arrays(scene: sk.Scene) -> list[np.ndarray]:
    """The arrays a render of the benchmark's one mesh reads: the packed triangles, the mesh's points, point normals
    and triangles' cells, and the per-frame point records (clip coordinates and screen records) of its camera."""
    surf = scene.actors[0].surface()
    w, h = scene.window_size
    projected = sk.raster.clip.project(surf.points, sk.raster.clip.clip_matrix(scene.camera, w / h), w, h)
    packed = packed_triangles(surf)
    return [packed, surf.points, surf.point_normals, surf.triangle_cells, projected.clip, projected.screen]


@numba.njit(nogil=True, cache=True)
def _stream_part(lo, hi, words, sink):  # pragma: no cover - compiled
    """Read the words ``lo .. hi - 1`` of a flat uint32 array once (summed, and the sum used, so nothing is skipped)."""
    total = 0
    for i in range(lo, hi):
        i = nonnegative(i)  # as shadekit's kernels tell the compiler
        total += words[i]
    if total == 0x7FFFFFFF:  # a sum that can happen: the compiler cannot drop the loop
        sink[0] = total


def stream_once(arrays: list[np.ndarray]) -> float:
    """Floor (a): the wall time of one compiled pass that reads every byte of ``arrays``, on shadekit's threads."""
    sink = np.zeros(1, np.int64)
    t0 = time.perf_counter()
    for a in arrays:
        words = a.reshape(-1).view(np.uint32)
        parallel_for(_stream_part, words.shape[0], words, sink)
    return time.perf_counter() - t0


def between_pixel_centres(mesh: pv.PolyData, scene: sk.Scene) -> sk.Scene:
    """Floor (b): the scene with the mesh shrunk to a fifth of a pixel on screen, about a pixel corner.

    The focal point projects to the window's centre, a pixel corner on an even-sized window (moved by half a pixel
    along an odd side), so every triangle's pixel box is empty: the render does all its per-triangle work
    (projection, setup) and per-frame work, and no per-pixel work. So small and far from the origin, its points are
    shifted and scaled as VTK uploads them (``clip.shift_scale``), which the sphere's are not; the rasterizer keeps
    that copy with the mesh, so neither frame pays for it (before 442dd97 the floor paid it every frame, 6-8 ms).
    """
    w, h = scene.window_size
    cam = scene.camera
    centre, eye = np.asarray(cam.focal_point), np.asarray(cam.position)
    distance = float(np.linalg.norm(eye - centre))
    pixel = 2 * distance * math.tan(math.radians(cam.view_angle) / 2) / h  # world size of a pixel at the centre
    forward = (centre - eye) / distance
    right = np.cross(forward, cam.view_up)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    corner = centre + 0.5 * pixel * ((w % 2) * right + (h % 2) * up)
    radius = float(np.ptp(np.asarray(mesh.points), axis=0).max()) / 2
    tiny = mesh.copy()
    tiny.points = corner + (np.asarray(mesh.points) - np.asarray(mesh.center)) * (0.2 * pixel / radius)
    floor = scene.replace(mesh=sk.MeshActor(tiny, scene.actors[0].material, normals="mesh"))
    assert sk.rasterize(floor).fragments.index.size == 0, "the floor scene covers a pixel centre"
    return floor


def time_both(mesh: pv.PolyData, scene: sk.Scene, cameras: list[sk.Camera], shading: str, model: str):
    """Frame by frame, VTK, shadekit and the two floors on the same camera, so that all see the same load."""
    pl = vtk_plotter(mesh, scene, shading)
    set_vtk_camera(pl, scene.camera)
    pl.show(auto_close=False)  # warm-up: context, shaders, vertex buffers
    pl.screenshot(return_img=True)
    sk.render(scene, shading, model)  # warm-up: numba cache load, surface arrays, first touch of memory
    floor_scene = between_pixel_centres(mesh, scene)
    sk.render(floor_scene, shading, model)
    arrays = streamed_arrays(scene)
    stream_once(arrays)
    times: dict[str, list[float]] = {k: [] for k in ("sk", "vtk", "sk_cpu", "vtk_cpu", "floor", "floor_cpu", "stream")}
    for cam in cameras:
        set_vtk_camera(pl, cam)
        t0, c0 = time.perf_counter(), time.process_time()
        pl.render()
        pl.screenshot(return_img=True)
        times["vtk"].append(time.perf_counter() - t0)
        times["vtk_cpu"].append(time.process_time() - c0)
        frame = scene.replace(camera=cam)
        t0, c0 = time.perf_counter(), time.process_time()
        image = sk.render(frame, shading, model)
        times["sk"].append(time.perf_counter() - t0)
        times["sk_cpu"].append(time.process_time() - c0)
        t0, c0 = time.perf_counter(), time.process_time()
        sk.render(floor_scene.replace(camera=cam), shading, model)
        times["floor"].append(time.perf_counter() - t0)
        times["floor_cpu"].append(time.process_time() - c0)
        times["stream"].append(stream_once(arrays))
    multisamples = pl.ren_win.GetMultiSamples()
    pl.close()
    assert multisamples == 0
    return times, image, sum(a.nbytes for a in arrays)


def memory(scene: sk.Scene, camera: sk.Camera, shading: str, model: str) -> dict:
    """Peak memory of one render (tracemalloc traces numpy's allocations) against the mesh arrays + G-buffer."""
    surf = scene.actors[0].surface()
    mesh_bytes = sum(
        a.nbytes
        for a in (
            surf.points,
            surf.triangles,
            surf.triangle_cells,
            surf.cell_normals,
            surf.cell_centers,
            surf.point_normals,
        )
    )
    packed_bytes = packed_triangles(surf).nbytes  # the int32 triangles
    frame = scene.replace(camera=camera)
    rss_before, _ = rss_mb()
    tracemalloc.start()
    image = sk.render(frame, shading, model)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss_after, rss_peak = rss_mb()
    scratch = sys.modules.get("shadekit.raster.scratch")
    peak += scratch.kept_bytes() if scratch is not None else 0  # kept from the frames before, used by this one
    gbuffer_bytes = sum(a.nbytes for a in image.gbuffer.fragments)
    w, h = scene.window_size
    gbuffer_images = w * h * (2 + 8 + 8 + 8 + 1 + 1 + 3 * 24)  # the same G-buffer as full (H, W) images
    budget = 3 * (mesh_bytes + gbuffer_bytes)
    return {
        "mesh_array_mb": mesh_bytes / 2**20,
        "gbuffer_mb": gbuffer_bytes / 2**20,
        "gbuffer_as_images_mb": gbuffer_images / 2**20,
        "render_peak_mb": peak / 2**20,
        "packed_cache_mb": packed_bytes / 2**20,
        "peak_with_mesh_mb": (peak + mesh_bytes + packed_bytes) / 2**20,
        "budget_mb": budget / 2**20,
        "peak_over_budget": (peak + mesh_bytes + packed_bytes) / budget,
        "rss_before_mb": rss_before,
        "rss_after_mb": rss_after,
        "rss_peak_process_mb": rss_peak,
    }


#: The kernels of a render by stage, as (module, name, stage): each is timed where its caller looks it up; a name
#: a version of shadekit does not have is skipped, so the same table times an older checkout (PYTHONPATH).
STAGES = [
    ("shadekit.raster.gbuffer", "project", "project (clip.py)"),
    ("shadekit.raster.gbuffer", "setup_triangles", "setup (scan.py)"),
    ("shadekit.raster.gbuffer", "bin_triangles", "bin (scan.py)"),
    ("shadekit.raster.gbuffer", "raster_bands", "raster (scan.py)"),
    ("shadekit.raster.gbuffer", "clip_triangles", "clip (clip.py)"),
    ("shadekit.raster.gbuffer", "count_fragments", "collect (scan.py)"),
    ("shadekit.raster.gbuffer", "collect_fragments", "collect (scan.py)"),
    ("shadekit.raster.gbuffer", "resolve_fragments", "resolve (scan.py)"),
    ("shadekit.raster.fragments", "interpolate_surface", "positions + normals (fragments.py)"),
    ("shadekit.raster.fragments", "interpolate_unit", "normals (fragments.py)"),
    ("shadekit.raster.fragments", "interpolate", "positions (fragments.py)"),
    ("shadekit.reflection", "reflect", "reflection kernel"),
    ("shadekit.raster.multisample", "compose", "compose (shaders.py)"),
]


def stage_times(scene: sk.Scene, cameras: list[sk.Camera], shading: str, model: str) -> dict[str, tuple[float, float]]:
    """Median wall and CPU seconds of each stage of ``sk.render`` over the cameras; "other" is the rest (Python, numpy)."""
    import importlib

    spent: dict[str, list[float]] = {}
    patched = []
    for module_name, name, stage in STAGES:
        module = importlib.import_module(module_name)
        kernel = getattr(module, name, None)
        if kernel is None:
            continue

        def timed(*args, _kernel=kernel, _stage=stage, **kwargs):
            t0, c0 = time.perf_counter(), time.process_time()
            out = _kernel(*args, **kwargs)
            spent[_stage][-1][0] += time.perf_counter() - t0
            spent[_stage][-1][1] += time.process_time() - c0
            return out

        spent[stage] = []  # two names of one stage share it
        patched.append((module, name, kernel))
        setattr(module, name, timed)
    spent["total"] = []
    try:
        for runs in spent.values():
            runs.append([0.0, 0.0])
        sk.render(scene, shading, model)  # warm-up, not counted
        for runs in spent.values():
            runs.clear()
        for cam in cameras:
            for runs in spent.values():
                runs.append([0.0, 0.0])
            t0, c0 = time.perf_counter(), time.process_time()
            sk.render(scene.replace(camera=cam), shading, model)
            spent["total"][-1] = [time.perf_counter() - t0, time.process_time() - c0]
    finally:
        for module, name, kernel in patched:
            setattr(module, name, kernel)
    medians = {k: (statistics.median(r[0] for r in v), statistics.median(r[1] for r in v)) for k, v in spent.items()}
    total = medians.pop("total")
    medians["other (Python, numpy)"] = (
        total[0] - sum(w for w, _ in medians.values()),
        total[1] - sum(c for _, c in medians.values()),
    )
    medians["total"] = total
    return medians


SCALING_CHILD = """
import json, math, os, sys, time, statistics  # run with -P: shadekit from PYTHONPATH, not the working folder
sys.path.insert(0, {bench!r})
import numba, numpy as np, pyvista as pv
import shadekit as sk
import raster_vs_vtk as bench

def rss():
    fields = dict(line.split(":", 1) for line in open("/proc/self/status"))
    return int(fields["VmRSS"].split()[0]) / 1024, int(fields["VmHWM"].split()[0]) / 1024

mesh, actor, scene = bench.build(({r0}, {r1}), ({w}, {h}), 1.0)
cameras = [bench.orbit(mesh, ({w}, {h}), k + 1) for k in range({repeats})]
if {renderer!r} == "vtk":
    pl = bench.vtk_plotter(mesh, scene, "phong")
    bench.set_vtk_camera(pl, scene.camera)
    pl.show(auto_close=False)
    pl.screenshot(return_img=True)
    def frame(cam):
        bench.set_vtk_camera(pl, cam)
        pl.render()
        pl.screenshot(return_img=True)
else:
    sk.render(scene, "phong", "phong")
    def frame(cam):
        sk.render(scene.replace(camera=cam), "phong", "phong")
before, _ = rss()
open("/proc/self/clear_refs", "w").write("5")  # the peak from here on: warm frames only
times = []
for cam in cameras:
    t0 = time.perf_counter()
    frame(cam)
    times.append(time.perf_counter() - t0)
_, peak = rss()
print(json.dumps({{"triangles": mesh.n_cells, "median_s": statistics.median(times), "best_s": min(times),
                  "rss_before_mb": before, "peak_mb": peak}}))
"""

#: Sphere resolutions of the scaling table's meshes (theta, phi): about 0.1, 1, 4 and 10 million triangles.
SCALING_MESHES = [(316, 160), (1000, 502), (2000, 1002), (3162, 1583)]
SCALING_SIZES = [(400, 300), (800, 600), (1920, 1080), (3840, 2160)]


def run_child(code: str, limit_mb: float, timeout_s: float) -> dict:
    """Run ``code`` in a new process, killed if its resident memory passes ``limit_mb``; its JSON line, or the failure."""
    child = subprocess.Popen(
        [sys.executable, "-P", "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    status = f"/proc/{child.pid}/status"
    t0 = time.monotonic()
    while child.poll() is None:
        try:
            with open(status) as f:
                rss = next(int(line.split()[1]) for line in f if line.startswith("VmRSS")) / 1024
        except (OSError, StopIteration):
            rss = 0.0
        if rss > limit_mb or time.monotonic() - t0 > timeout_s:
            child.kill()
            child.wait()
            return {"failed": f"killed at {rss:.0f} MiB after {time.monotonic() - t0:.0f} s"}
        time.sleep(0.05)
    out, err = child.communicate()
    lines = [line for line in out.splitlines() if line.startswith("{")]
    if child.returncode != 0 or not lines:
        return {"failed": (err.strip().splitlines() or ["exit " + str(child.returncode)])[-1][:120]}
    return json.loads(lines[-1])


def scaling(repeats: int, limit_mb: float) -> list[dict]:
    """The scaling table: each mesh at 1920x1080, and the 1M mesh at each size; shadekit and VTK in turn, each in a
    new process (its peak RSS of warm frames, the mesh included)."""
    bench = os.path.dirname(os.path.abspath(__file__))
    configs = [(r, (1920, 1080)) for r in SCALING_MESHES] + [
        (SCALING_MESHES[1], s) for s in SCALING_SIZES if s != (1920, 1080)
    ]
    rows = []
    for (r0, r1), (w, h) in configs:
        row: dict = {"resolution": [r0, r1], "window_size": [w, h]}
        for renderer in ("shadekit", "vtk"):
            code = textwrap.dedent(
                SCALING_CHILD.format(bench=bench, r0=r0, r1=r1, w=w, h=h, repeats=repeats, renderer=renderer)
            )
            row[renderer] = run_child(code, limit_mb, timeout_s=600)
        rows.append(row)
        print_scaling_row(row)
    return rows


def print_scaling_row(row: dict) -> None:
    cells = []
    for renderer in ("shadekit", "vtk"):
        r = row[renderer]
        if "failed" in r:
            cells.append(f"{r['failed'][:38]:>38}")
        else:
            cells.append(f"{r['median_s']:10.3f}{r['best_s']:9.3f}{r['peak_mb']:10.0f}{r['rss_before_mb']:9.0f}")
    triangles = next((row[k]["triangles"] for k in ("shadekit", "vtk") if "triangles" in row[k]), 0)
    w, h = row["window_size"]
    print(f"{triangles / 1e6:8.2f}M {w:>5}x{h:<5}" + "  ".join(cells))


COLD = """
import time
t0 = time.perf_counter()
import pyvista as pv, shadekit as sk
t1 = time.perf_counter()
mesh = pv.Sphere(radius=1.0, theta_resolution={r0}, phi_resolution={r1})
t2 = time.perf_counter()
lights = [sk.AmbientLight(), sk.DirectionalLight((-1, -1, -1)), sk.PointLight((2.5, 2, 2)),
          sk.SpotLight((0, 3, 3), (0, 0, 0), cone_angle=25)]
scene = sk.Scene(sk.MeshActor(mesh, sk.Material(specular=0.5, specular_power=30), normals="mesh"), lights=lights,
                 window_size=({w}, {h}))
image = sk.render(scene, "{shading}")
t3 = time.perf_counter()
print(t1 - t0, t3 - t2)
"""


def cold_start(args) -> dict:
    code = textwrap.dedent(
        COLD.format(r0=args.resolution[0], r1=args.resolution[1], w=args.size[0], h=args.size[1], shading=args.shading)
    )
    subprocess.run([sys.executable, "-P", "-c", code], check=True, capture_output=True)  # fills numba's cache if cold
    out = subprocess.run([sys.executable, "-P", "-c", code], check=True, capture_output=True, text=True)
    import_s, first_render_s = map(float, out.stdout.split())
    return {"import_s": import_s, "first_render_s": first_render_s, "cold_total_s": import_s + first_render_s}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1920x1080", help="window WIDTHxHEIGHT")
    parser.add_argument(
        "--resolution",
        type=int,
        nargs=2,
        default=(1000, 502),
        metavar=("THETA", "PHI"),
        help="pv.Sphere theta and phi resolution (default: 1,000,000 triangles)",
    )
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument(
        "--zoom",
        type=float,
        default=1.0,
        help="camera this many times closer than Plotter.reset_camera() (more pixels to shade)",
    )
    parser.add_argument("--shading", default="phong", choices=("flat", "gouraud", "phong"))
    parser.add_argument("--model", default="phong", choices=sk.MODELS, help="shadekit's reflection model")
    parser.add_argument("--cold", action="store_true", help="also time a cold first call in a new process")
    parser.add_argument("--stages", action="store_true", help="also time each stage of sk.render (median wall, CPU)")
    parser.add_argument(
        "--scaling", action="store_true", help="also the scaling table (0.1M-10M triangles, 400x300-3840x2160)"
    )
    parser.add_argument("--memory-limit-mb", type=float, default=6144, help="a scaling child is killed past this RSS")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    args.size = tuple(int(s) for s in args.size.lower().split("x"))

    mesh, actor, scene = build(args.resolution, args.size, args.zoom)
    t0 = time.perf_counter()
    actor.surface()
    surface_s = time.perf_counter() - t0
    cameras = [orbit(mesh, args.size, k + 1, args.zoom) for k in range(args.repeats)]
    times, image, stream_bytes = time_both(mesh, scene, cameras, args.shading, args.model)
    sk_times, vtk_times = times["sk"], times["vtk"]
    med = statistics.median
    result = {
        "triangles": int(actor.surface().triangles.shape[0]),
        "window_size": list(args.size),
        "shading": args.shading,
        "model": args.model,
        "covered_pixels": int(image.gbuffer.fragments.index.size),
        "zoom": args.zoom,
        "shadekit_s": min(sk_times),
        "vtk_s": min(vtk_times),
        "ratio": min(sk_times) / min(vtk_times),
        "shadekit_median_s": med(sk_times),
        "vtk_median_s": med(vtk_times),
        "median_ratio": med(sk_times) / med(vtk_times),
        "shadekit_times_s": sk_times,
        "vtk_times_s": vtk_times,
        "shadekit_cpu_s": med(times["sk_cpu"]),
        "vtk_cpu_s": med(times["vtk_cpu"]),
        "cpu_ratio": med(times["sk_cpu"]) / med(times["vtk_cpu"]),
        "stream_s": min(times["stream"]),
        "stream_median_s": med(times["stream"]),
        "stream_mb": stream_bytes / 2**20,
        "floor_s": min(times["floor"]),
        "floor_median_s": med(times["floor"]),
        "floor_cpu_s": med(times["floor_cpu"]),
        "over_floor": min(sk_times) / min(times["floor"]),
        "over_floor_median": med(sk_times) / med(times["floor"]),
        "over_floor_cpu": med(times["sk_cpu"]) / med(times["floor_cpu"]),
        "over_stream": min(sk_times) / min(times["stream"]),
        "surface_cache_fill_s": surface_s,
        "threads": sk.threads(),
        "gl_renderer": sk.gl_info().get("renderer", "?"),
        "load_average": os.getloadavg()[0],
    }
    result.update(memory(scene, cameras[0], args.shading, args.model))
    if args.cold:
        result.update(cold_start(args))
    if args.stages:
        result["stages"] = stage_times(scene, cameras, args.shading, args.model)
    if args.json and args.scaling:
        result["scaling"] = scaling(args.repeats, args.memory_limit_mb)
    if args.json:
        print(json.dumps(result))
        return
    print(
        f"{result['triangles']:,} triangles, {args.size[0]}x{args.size[1]}, {args.shading} shading "
        f"(model {args.model!r}), 3 lights + ambient, "
        f"{result['covered_pixels']:,} pixels covered, {result['threads']} kernel threads, VTK on "
        f"{result['gl_renderer']}"
    )
    print(f"{'':24}{'best s':>10}{'median s':>10}{'CPU s':>10}")
    print(
        f"{'shadekit sk.render':24}{result['shadekit_s']:10.3f}{result['shadekit_median_s']:10.3f}"
        f"{result['shadekit_cpu_s']:10.3f}"
    )
    print(
        f"{'VTK render+screenshot':24}{result['vtk_s']:10.3f}{result['vtk_median_s']:10.3f}{result['vtk_cpu_s']:10.3f}"
    )
    print(
        f"{'ratio shadekit / VTK':24}{result['ratio']:10.3f}{result['median_ratio']:10.3f}{result['cpu_ratio']:10.3f}"
        "   (goal <= 0.25 in wall time)"
    )
    print(
        f"{'floor (b): no pixel':24}{result['floor_s']:10.3f}{result['floor_median_s']:10.3f}"
        f"{result['floor_cpu_s']:10.3f}   (the mesh shrunk between pixel centres: per-triangle and per-frame work only)"
    )
    print(
        f"{'ratio shadekit / (b)':24}{result['over_floor']:10.3f}{result['over_floor_median']:10.3f}"
        f"{result['over_floor_cpu']:10.3f}   (goal <= 2)"
    )
    print(
        f"{'floor (a): stream once':24}{result['stream_s']:10.4f}{result['stream_median_s']:10.4f}{'':10}"
        f"   ({result['stream_mb']:.0f} MiB: packed triangles, points, point normals, cells, clip and screen "
        f"records; shadekit = {result['over_stream']:.0f} x)"
    )
    print(f"load average at the end: {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    print(f"surface cache fill (once per mesh): {surface_s:.3f} s")
    print(
        f"memory: mesh arrays {result['mesh_array_mb']:.1f} MiB (+ {result['packed_cache_mb']:.1f} MiB of the "
        f"rasterizer's cached packed copies), G-buffer {result['gbuffer_mb']:.1f} MiB "
        f"({result['gbuffer_as_images_mb']:.1f} MiB as full images); render peak (tracemalloc, + scratch kept) "
        f"{result['render_peak_mb']:.1f} MiB, + mesh + packed {result['peak_with_mesh_mb']:.1f} MiB = "
        f"{result['peak_over_budget']:.2f} x the budget 3 x (mesh + G-buffer) = {result['budget_mb']:.1f} MiB; "
        f"RSS {result['rss_before_mb']:.0f} -> {result['rss_after_mb']:.0f} MiB (process peak "
        f"{result['rss_peak_process_mb']:.0f} MiB, VTK included)"
    )
    if args.cold:
        print(
            f"cold first call (new process, numba cache warm): import {result['import_s']:.2f} s + first render "
            f"{result['first_render_s']:.2f} s = {result['cold_total_s']:.2f} s   (goal < 3 s)"
        )

    if args.stages:
        print(f"stages of sk.render (median of {args.repeats} frames, ms):  {'wall':>8}{'CPU':>8}")
        for stage, (wall, cpu) in result["stages"].items():
            print(f"  {stage:42}{1000 * wall:8.1f}{1000 * cpu:8.1f}")
    if args.scaling:
        print(
            f"scaling (median and best of {args.repeats} warm frames, s; peak RSS of the frames and RSS before them, "
            f"MiB; each renderer in its own process, killed past {args.memory_limit_mb:.0f} MiB)"
        )
        print(f"{'':20}{'shadekit':^38}  {'VTK':^38}")
        print(f"{'triangles window':20}" + f"{'median':>10}{'best':>9}{'peak':>10}{'before':>9}  " * 2)
        scaling(args.repeats, args.memory_limit_mb)


if __name__ == "__main__":
    main()
