"""Cost of a cross-check: ``sk.crosscheck`` on the default scene next to VTK rendering the same three lit images.

The cross-check renders, per shading, VTK's lit image, VTK's G-buffer (an id pass and
value passes for positions and normals), for Gouraud VTK's unlit render of the vertex
colours, and shadekit's images; then it measures them. The baseline is what a render
test does without shadekit: VTK's three lit renders (flat, Gouraud, Phong), timed two
ways, both warm (after one untimed run of everything, so EGL is up and numba's cache
is loaded):

The three are run in turn, ``--repeats`` times, and each reported as its median, so
that a busy machine slows all of them alike.

``render_vtk``
    ``sk.render_vtk(scene, shading)`` three times: a fresh offscreen window each, as a
    test calls it.
``re-render``
    one already-open VTK window per shading re-rendering (``VTKPipeline.lit``): the
    bare cost of VTK's drawing.

The goal is ``crosscheck`` at most 5x the ``render_vtk`` baseline. Saving the report's
PNGs (``report.save``) is timed apart: it is not part of a render test's check.

Run: ``python benchmarks/crosscheck_cost.py [--repeats R] [--window-size W H] [--json]``
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile

from timing import interleaved

import shadekit as sk
from shadekit.vtk_bridge import VTKPipeline

SHADINGS = ("flat", "gouraud", "phong")
GOAL = 5.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--window-size", type=int, nargs=2, metavar=("W", "H"))
    parser.add_argument("--json", action="store_true", help="print a JSON object instead of text")
    args = parser.parse_args()

    scene = sk.default_scene(window_size=tuple(args.window_size) if args.window_size else None)

    def vtk_renders():
        for shading in SHADINGS:
            sk.render_vtk(scene, shading)

    pipes = [VTKPipeline(scene, shading) for shading in SHADINGS]

    def vtk_rerenders():
        for pipe in pipes:
            pipe.lit()

    def check():
        return sk.crosscheck(scene, SHADINGS)

    report = check()  # warm-up: EGL, numba cache, pymeshlab normals of the mesh (cached on the mesh)
    vtk_renders()
    vtk_rerenders()
    splits = []
    t_vtk, t_rerender, t_check = interleaved(
        [vtk_renders, vtk_rerenders, lambda: splits.append(check().seconds)], args.repeats
    )
    with tempfile.TemporaryDirectory() as folder:
        (t_save,) = interleaved([lambda: report.save(folder)], max(1, args.repeats // 2))
    for pipe in pipes:
        pipe.close()

    w, h = scene.window_size
    result = {
        "scene": f"default scene ({scene.actors[0].mesh.n_cells} triangles, {len(scene.lights)} lights, {w}x{h})",
        "renderer": report.gl.get("renderer", "?"),
        "crosscheck_s": t_check,
        "crosscheck_vtk_s": statistics.median(x["vtk"] for x in splits),
        "crosscheck_shadekit_s": statistics.median(x["shadekit"] for x in splits),
        "vtk_render_vtk_s": t_vtk,
        "vtk_rerender_s": t_rerender,
        "ratio": t_check / t_vtk,
        "ratio_to_rerender": t_check / t_rerender,
        "goal_ratio": GOAL,
        "save_s": t_save,
        "passed": report.passed,
    }
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(f"{result['scene']}, VTK on {result['renderer']}, median of {args.repeats}, warm")
    print(
        f"  crosscheck (3 shadings)                  {t_check * 1000:8.1f} ms   (VTK's passes "
        f"{result['crosscheck_vtk_s'] * 1000:.0f} ms, shadekit and metrics {result['crosscheck_shadekit_s'] * 1000:.0f} ms)"
    )
    print(
        f"  VTK: 3 lit renders with sk.render_vtk    {t_vtk * 1000:8.1f} ms   ratio {result['ratio']:.2f}x "
        f"(goal <= {GOAL:g}x: {'met' if result['ratio'] <= GOAL else 'NOT met'})"
    )
    print(
        f"  VTK: 3 lit re-renders of open windows    {t_rerender * 1000:8.1f} ms   ratio "
        f"{result['ratio_to_rerender']:.2f}x"
    )
    print(f"  report.save (PNGs + report.json, apart)  {t_save * 1000:8.1f} ms")
    print(f"  bars {'passed' if report.passed else 'FAILED'}")


if __name__ == "__main__":
    main()
