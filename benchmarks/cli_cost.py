"""What the command line costs a user: ``shadekit gallery`` cold and warm, ``compare --jobs 2`` against ``--jobs 1``.

Every figure is the wall time of a fresh ``shadekit`` process, as a shell script runs it
(Python's start, the imports, the work and the files):

``gallery cold``
    ``shadekit gallery`` with an empty kernel cache: ``NUMBA_CACHE_DIR`` pointed at a new
    temporary folder for that child process, so every kernel compiles.
``gallery warm``
    The same command again on the now-filled cache.
``compare --jobs 1`` and ``--jobs 2``
    ``shadekit compare`` on 8 small scene files (written to a temporary folder from
    ``examples/scenes`` and the built-in scene, at different window sizes), all three
    shadings, in this process or in 2 worker processes (warm cache).

The runs are interleaved, ``--repeats`` times each, and reported as medians with every
time, with the load average before and after (on a shared machine the load moves the
times; the ratio of runs interleaved in one call is the figure to read).

Run: ``python benchmarks/cli_cost.py [--repeats R] [--no-vtk] [--json]``
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import sys
import tempfile
from pathlib import Path

from timing import timed_run

ROOT = Path(__file__).resolve().parents[1]
SOURCES = [
    ROOT / "examples" / "scenes" / "bunny_all_lights.toml",
    ROOT / "examples" / "scenes" / "bunny_parallel_headlight.toml",
    ROOT / "shadekit" / "data" / "default_scene.toml",
]
WINDOW_SIZES = [(160, 120), (200, 150), (120, 160), (240, 180)]


def write_scenes(folder: Path, count: int = 8) -> list[Path]:
    """``count`` scene files in ``folder``: the source scenes in turn, each at a window size of its own."""
    paths = []
    for k in range(count):
        source = SOURCES[k % len(SOURCES)]
        text = source.read_text()
        absolute = lambda m, at=source.parent: f'file = "{(at / m.group(1)).resolve().as_posix()}"'  # noqa: E731
        text = re.sub(r'^file = "([^"]+)"', absolute, text, flags=re.M)
        w, h = WINDOW_SIZES[k % len(WINDOW_SIZES)]
        text = re.sub(r"^window_size = .*$", f"window_size = [{w}, {h}]", text, count=1, flags=re.M)
        path = folder / f"scene{k}_{source.stem}.toml"
        path.write_text(text)
        paths.append(path)
    return paths


def timed(args: list[str], env: dict[str, str] | None = None) -> float:
    """Wall time of ``shadekit ARGS`` in a child process (which must succeed)."""
    return timed_run([sys.executable, "-m", "shadekit.cli", *args], dict(os.environ, **(env or {})), cwd=ROOT)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-vtk", action="store_true", help="gallery without its two VTK figures")
    parser.add_argument("--json", action="store_true", help="print a JSON object instead of text")
    args = parser.parse_args()

    load_before = os.getloadavg()
    times: dict[str, list[float]] = {
        "gallery cold": [],
        "gallery warm": [],
        "compare --jobs 1": [],
        "compare --jobs 2": [],
    }
    with tempfile.TemporaryDirectory(prefix="shadekit-cli-cost-") as tmp:
        folder = Path(tmp)
        scenes = [str(p) for p in write_scenes(folder)]
        gallery = ["gallery", "--out", str(folder / "gallery")] + (["--no-vtk"] if args.no_vtk else [])
        timed(["warmup"])  # the default cache warm for the compare runs
        for r in range(args.repeats):
            cache = {"NUMBA_CACHE_DIR": str(folder / f"cache{r}")}  # a new, empty folder: cold
            times["gallery cold"].append(timed(gallery, cache))
            times["gallery warm"].append(timed(gallery, cache))
            for jobs in ("1", "2"):
                times[f"compare --jobs {jobs}"].append(
                    timed(["compare", *scenes, "--jobs", jobs, "--out", str(folder / f"compare{jobs}")])
                )
    medians = {name: statistics.median(t) for name, t in times.items()}
    result = {
        "medians_s": medians,
        "times_s": times,
        "gallery_cold_over_warm": medians["gallery cold"] / medians["gallery warm"],
        "compare_jobs2_over_jobs1": medians["compare --jobs 2"] / medians["compare --jobs 1"],
        "scenes": len(scenes),
        "cpus": os.cpu_count(),
        "load_average_before": load_before,
        "load_average_after": os.getloadavg(),
    }
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(f"shadekit command line, {args.repeats} interleaved runs each, {os.cpu_count()} CPUs")
    for name, t in times.items():
        print(f"  {name:18s} median {medians[name]:7.2f} s   ({', '.join(f'{x:.2f}' for x in t)})")
    print(f"  gallery cold / warm:            {result['gallery_cold_over_warm']:.2f}x")
    print(f"  compare --jobs 2 / --jobs 1:    {result['compare_jobs2_over_jobs1']:.2f}x  ({len(scenes)} scenes)")
    print(
        "  load average before: {:.2f} {:.2f} {:.2f}, after: {:.2f} {:.2f} {:.2f}".format(
            *load_before, *result["load_average_after"]
        )
    )


if __name__ == "__main__":
    main()
