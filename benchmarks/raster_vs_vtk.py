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

Run: ``python benchmarks/raster_vs_vtk.py [--size 1920x1080] [--resolution 1000 502] [--repeats 5]
[--zoom 1.0] [--shading phong] [--cold] [--json]``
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
    packed = sk.raster.fragments.packed_surface(surf).triangles
    return [packed, surf.points, surf.point_normals, surf.triangle_cells, projected.clip, projected.screen]


@numba.njit(parallel=True, nogil=True, cache=True)
def _stream(words):  # pragma: no cover - compiled
    """Read every word of a flat uint32 array once (a sum, so that nothing is skipped)."""
    total = 0
    for i in numba.prange(words.shape[0]):
        total += words[i]
    return total


def stream_once(arrays: list[np.ndarray]) -> float:
    """Floor (a): the wall time of one compiled pass that reads every byte of ``arrays``."""
    t0 = time.perf_counter()
    for a in arrays:
        _stream(a.reshape(-1).view(np.uint32))
    return time.perf_counter() - t0


def between_pixel_centres(mesh: pv.PolyData, scene: sk.Scene) -> sk.Scene:
    """Floor (b): the scene with the mesh shrunk about the focal point to a fifth of a pixel on screen.

    The focal point projects to the window's centre, a pixel corner on an even-sized window, so every triangle's
    pixel box is empty: the render does all its per-triangle work (projection, setup) and per-frame work, and no
    per-pixel work. Needs an even width and height.
    """
    w, h = scene.window_size
    if w % 2 or h % 2:
        raise SystemExit("the floor scene needs an even window width and height")
    cam = scene.camera
    centre = np.asarray(cam.focal_point)
    distance = float(np.linalg.norm(np.asarray(cam.position) - centre))
    pixel = 2 * distance * math.tan(math.radians(cam.view_angle) / 2) / h  # world size of a pixel at the centre
    radius = float(np.ptp(np.asarray(mesh.points), axis=0).max()) / 2
    tiny = mesh.copy()
    tiny.points = centre + (np.asarray(mesh.points) - centre) * (0.2 * pixel / radius)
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
    packed_bytes = sum(a.nbytes for a in sk.raster.fragments.packed_surface(surf))  # int32 triangles, point rows
    frame = scene.replace(camera=camera)
    rss_before, _ = rss_mb()
    tracemalloc.start()
    image = sk.render(frame, shading, model)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss_after, rss_peak = rss_mb()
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
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)  # fills numba's cache if cold
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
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
        "threads": numba.get_num_threads(),
        "gl_renderer": sk.gl_info().get("renderer", "?"),
        "load_average": os.getloadavg()[0],
    }
    result.update(memory(scene, cameras[0], args.shading, args.model))
    if args.cold:
        result.update(cold_start(args))
    if args.json:
        print(json.dumps(result))
        return
    print(
        f"{result['triangles']:,} triangles, {args.size[0]}x{args.size[1]}, {args.shading} shading "
        f"(model {args.model!r}), 3 lights + ambient, "
        f"{result['covered_pixels']:,} pixels covered, {result['threads']} numba threads, VTK on "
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
        f"({result['gbuffer_as_images_mb']:.1f} MiB as full images); render peak (tracemalloc) "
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


if __name__ == "__main__":
    main()
