"""First run: ``shadekit compare`` on the built-in scene in a new process with empty caches, next to VTK alone.

The shadekit figure is the wall time of ``shadekit compare --out DIR`` in a new process
whose kernel cache (``NUMBA_CACHE_DIR``) and mesh cache (``SHADEKIT_CACHE_DIR``) are empty
folders: it compiles every kernel the command uses. ``--warm`` also times the same command
with the caches it just filled. The baseline is a new process that imports pyvista, reads
the bunny and renders the same three images (flat, Gouraud and Phong, 400x300) with VTK
through ``pyvista.Plotter(off_screen=True).screenshot()``. They run in turn, ``--repeats``
times, and each is reported as its median (and best), with the load average.

Goal (issue 11): the cold ``compare`` at most 8 s, or at most 2x the VTK baseline, whichever is larger.

Run: ``python benchmarks/cold_start.py [--repeats R] [--warm] [--json]``
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
from pathlib import Path

from timing import timed_run

GOAL_S, GOAL_RATIO = 8.0, 2.0

VTK_ALONE = """
import pyvista as pv
from shadekit_data import BUNNY
mesh = pv.read(BUNNY)
for interpolation in ("flat", "gouraud", "phong"):
    plotter = pv.Plotter(off_screen=True, window_size=(400, 300))
    plotter.add_mesh(mesh, color="tan", specular=0.4, interpolation=interpolation)
    plotter.screenshot()
    plotter.close()
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--warm", action="store_true", help="also time compare with the caches it filled")
    parser.add_argument("--json", action="store_true", help="print a JSON object instead of text")
    args = parser.parse_args()

    import shadekit

    bunny = Path(shadekit.__file__).with_name("data") / "bunny.ply"
    load_before = os.getloadavg()
    times: dict[str, list[float]] = {"vtk": [], "cold": [], "warm": []}
    with tempfile.TemporaryDirectory() as tmp:
        helper = Path(tmp, "shadekit_data.py")
        helper.write_text(f"BUNNY = {str(bunny)!r}\n")
        vtk_env = dict(os.environ, PYTHONPATH=os.pathsep.join([tmp, os.environ.get("PYTHONPATH", "")]))
        for r in range(args.repeats):
            times["vtk"].append(timed_run([sys.executable, "-c", VTK_ALONE], vtk_env, ok=(0, 1)))
            caches = Path(tmp, f"caches{r}")
            env = dict(os.environ, NUMBA_CACHE_DIR=str(caches / "numba"), SHADEKIT_CACHE_DIR=str(caches))
            compare = [sys.executable, "-m", "shadekit.cli", "compare", "--out", str(Path(tmp, f"out{r}"))]
            times["cold"].append(timed_run(compare, env, ok=(0, 1)))  # 1: a bar failed, still a full run
            if args.warm:
                times["warm"].append(timed_run(compare, env, ok=(0, 1)))  # 1: a bar failed, still a full run
    load_after = os.getloadavg()
    med = {k: statistics.median(v) for k, v in times.items() if v}
    goal = max(GOAL_S, GOAL_RATIO * med["vtk"])
    result = {
        "vtk_s": med["vtk"],
        "vtk_best_s": min(times["vtk"]),
        "cold_compare_s": med["cold"],
        "cold_compare_best_s": min(times["cold"]),
        "warm_compare_s": med.get("warm"),
        "goal_s": goal,
        "met": med["cold"] <= goal,
        "load_average": [load_before, load_after],
    }
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(
        f"new processes, median (best) of {args.repeats}, load average {load_before[0]:.2f} -> {load_after[0]:.2f} "
        f"(1 min), {os.cpu_count()} cores"
    )
    print(f"  import pyvista + 3 VTK renders of the bunny   {med['vtk']:6.2f} s ({min(times['vtk']):.2f})")
    print(
        f"  shadekit compare, empty caches               {med['cold']:6.2f} s ({min(times['cold']):.2f})   "
        f"goal <= {goal:.1f} s: {'met' if result['met'] else 'NOT met'}"
    )
    if args.warm:
        print(f"  shadekit compare, caches filled              {med['warm']:6.2f} s ({min(times['warm']):.2f})")


if __name__ == "__main__":
    main()
