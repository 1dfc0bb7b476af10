"""Cost of a cross-check: ``sk.crosscheck`` on the default scene next to VTK rendering the same three lit images.

The cross-check renders, in one window, VTK's three lit images, its G-buffer (an id pass;
the positions come from the camera's rays) and for Gouraud VTK's unlit render of the vertex
colours, and shadekit's images; then it measures them. The baseline is what a render test
does without shadekit: VTK's three lit renders (flat, Gouraud, Phong) with
``sk.render_vtk``, a fresh offscreen window each. Everything runs warm (after one untimed
run, so that numba's cache is loaded), in turn, ``--repeats`` times, each reported as its
median (and best), so that a busy machine slows all of them alike; the load average is
printed beside. Two settings, as issue 11 states its goals:

``alone``
    nothing else open in the process (as in a test): each window is the only one, so
    each start pays for the OpenGL display. Goal: ``crosscheck`` at most 1.5x ``render_vtk``.
``beside open windows``
    one already-open VTK window per shading kept open (``VTKPipeline``), whose re-renders
    are also timed: the bare cost of VTK's drawing. Goal: at most 2x ``render_vtk``.

Saving the report (``report.save``) is timed apart (``benchmarks/report_cost.py`` compares it).

Run: ``python benchmarks/crosscheck_cost.py [--repeats R] [--window-size W H] [--json]``
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile

from timing import interleaved

import shadekit as sk
from shadekit.vtk_bridge import VTKPipeline

SHADINGS = ("flat", "gouraud", "phong")
GOALS = {"alone": 1.5, "beside": 2.0}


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

    splits = {"alone": [], "beside": []}

    def check(setting):
        return lambda: splits[setting].append(sk.crosscheck(scene, SHADINGS).seconds)

    load_before = os.getloadavg()
    report = sk.crosscheck(scene, SHADINGS)  # warm-up: numba's cache, pymeshlab normals of the mesh (cached on it)
    vtk_renders()
    t_alone = interleaved([vtk_renders, check("alone")], args.repeats, best=True)
    pipes = [VTKPipeline(scene, shading) for shading in SHADINGS]

    def vtk_rerenders():
        for pipe in pipes:
            pipe.lit()

    vtk_rerenders()
    t_beside = interleaved([vtk_renders, vtk_rerenders, check("beside")], args.repeats, best=True)
    with tempfile.TemporaryDirectory() as folder:
        (t_save,) = interleaved([lambda: report.save(folder)], max(1, args.repeats // 2))
    for pipe in pipes:
        pipe.close()
    load_after = os.getloadavg()

    w, h = scene.window_size
    result = {
        "scene": f"default scene ({scene.actors[0].mesh.n_cells} triangles, {len(scene.lights)} lights, {w}x{h})",
        "renderer": report.gl.get("renderer", "?"),
        "load_average": [load_before, load_after],
        "save_s": t_save,
        "passed": report.passed,
    }
    for setting, ((vtk_median, vtk_best), *_, (check_median, check_best)) in (("alone", t_alone), ("beside", t_beside)):
        result[setting] = {
            "crosscheck_s": check_median,
            "crosscheck_best_s": check_best,
            "crosscheck_vtk_s": statistics.median(x["vtk"] for x in splits[setting]),
            "crosscheck_shadekit_s": statistics.median(x["shadekit"] for x in splits[setting]),
            "render_vtk_s": vtk_median,
            "render_vtk_best_s": vtk_best,
            "ratio": check_median / vtk_median,
            "goal_ratio": GOALS[setting],
        }
    result["beside"]["rerender_s"] = t_beside[1][0]
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(
        f"{result['scene']}, VTK on {result['renderer']}, median (best) of {args.repeats}, warm, load average "
        f"{load_before[0]:.2f} -> {load_after[0]:.2f} (1 min)"
    )
    for setting, title in (("alone", "nothing else open"), ("beside", "beside 3 open VTK windows")):
        r = result[setting]
        print(f"  {title}:")
        print(
            f"    crosscheck (3 shadings)                {r['crosscheck_s'] * 1000:8.1f} ms ({r['crosscheck_best_s'] * 1000:.1f})"
            f"   VTK's passes {r['crosscheck_vtk_s'] * 1000:.0f} ms, shadekit and metrics "
            f"{r['crosscheck_shadekit_s'] * 1000:.0f} ms"
        )
        print(
            f"    VTK: 3 lit renders with sk.render_vtk  {r['render_vtk_s'] * 1000:8.1f} ms ({r['render_vtk_best_s'] * 1000:.1f})"
            f"   ratio {r['ratio']:.2f}x (goal <= {r['goal_ratio']:g}x: {'met' if r['ratio'] <= r['goal_ratio'] else 'NOT met'})"
        )
    print(f"    VTK: 3 lit re-renders of open windows  {result['beside']['rerender_s'] * 1000:8.1f} ms")
    print(f"  report.save (PNGs, report.json, index.html; apart) {t_save * 1000:8.1f} ms")
    print(f"  bars {'passed' if report.passed else 'FAILED'}")


if __name__ == "__main__":
    main()
