"""Render tests at scale: a user's suite of 20 plotter checks under ``pytest -p no:xdist`` and ``pytest -n 2``.

The script writes a small suite into a temporary folder: 20 tests, each an offscreen
``pyvista.Plotter(window_size=(300, 225))`` (``--size``: another window) with one mesh (spheres, cubes, cylinders,
cones... of several resolutions and materials) cross-checked with the plugin's
``shadekit_crosscheck`` fixture, as a user's render tests are written. It runs the suite
without xdist, with one xdist worker (``-n 1``, the issue's baseline) and with two, in
turn, ``--repeats`` times, and prints the medians, the best times, the speed-ups and the
load average. ``--no-hypothesis`` runs pytest without hypothesis's plugin (``-p
no:hypothesispytest``), as in an environment without hypothesis: this project's test extra
installs it (its plugin, 6.177 here, imports hypothesis only for a test that uses it, and turning it off
changed nothing measurable).

A ``conftest.py`` in the suite records, per process, the time from the process's start
(``/proc/self/stat``) to its first test and to the end of its first check, and how long
each check took; the script prints the medians over the workers of the last ``-n 2`` run:
where a worker's time goes before its first check. The kernel cache is warmed first
(``shadekit warmup``), as a CI job that keeps it between runs finds it.

Goal (issue 11): ``-n 2`` at least 1.6x faster than serial on a quiet 2-core machine, and at
most 1 s from a worker's start to its first check with a warm cache.

Run: ``python benchmarks/xdist_scaling.py [--repeats R] [--tests N] [--workers W] [--size WxH] [--no-hypothesis]
[--json]``
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

GOAL_SPEEDUP, GOAL_FIRST_CHECK_S = 1.6, 1.0

CONFTEST = textwrap.dedent(
    '''
    """Records when this process started, reached its first test and ended its first check (for xdist_scaling.py)."""
    import json, os, time
    from pathlib import Path

    import pytest

    def _process_start() -> float:
        """The process's start, in time.time() seconds (Linux: from /proc)."""
        ticks = int(Path("/proc/self/stat").read_text().rsplit(")", 1)[1].split()[19])
        boot = next(float(line.split()[1]) for line in open("/proc/stat") if line.startswith("btime"))
        return boot + ticks / os.sysconf("SC_CLK_TCK")

    _T = {"start": _process_start(), "conftest": time.time(), "checks": []}

    def pytest_collection_finish(session):
        _T.setdefault("collected", time.time())

    def pytest_runtest_setup(item):
        _T.setdefault("first_setup", time.time())

    @pytest.fixture
    def timed_check(shadekit_crosscheck):
        def check(plotter):
            t0 = time.time()
            _T.setdefault("first_test", t0)
            report = shadekit_crosscheck(plotter)
            _T["checks"].append(time.time() - t0)
            _T.setdefault("first_check_end", time.time())
            return report
        return check

    def pytest_sessionfinish(session):
        out = os.environ.get("XDIST_SCALING_OUT")
        if out:
            name = os.environ.get("PYTEST_XDIST_WORKER", "main")
            Path(out, f"{name}-{os.getpid()}.json").write_text(json.dumps(_T))
    '''
)

MESHES = [
    "pv.Sphere(theta_resolution={r}, phi_resolution={r})",
    "pv.Cube().triangulate().subdivide(1)",
    "pv.Cylinder(resolution={r})",
    "pv.Cone(resolution={r})",
    "pv.ParametricTorus().decimate(0.5)",
]


def _suite(folder: Path, n_tests: int, size: tuple[int, int] = (300, 225)) -> None:
    (folder / "conftest.py").write_text(CONFTEST)
    tests = ["import pyvista as pv", ""]
    for k in range(n_tests):
        mesh = MESHES[k % len(MESHES)].format(r=12 + 4 * (k // len(MESHES)))
        smooth = k % 2 == 0
        tests.append(
            textwrap.dedent(
                f"""
                def test_plotter_{k:02d}(timed_check):
                    plotter = pv.Plotter(off_screen=True, window_size={size})
                    plotter.add_mesh({mesh}, color="tan", specular={0.1 * (k % 5):.1f}, smooth_shading={smooth})
                    timed_check(plotter)
                    plotter.close()
                """
            )
        )
    (folder / "test_renders.py").write_text("\n".join(tests))


#: The summary lines of runs in which checks failed (printed with the figures: their times still count).
FAILED: set[str] = set()


def _pytest(folder: Path, args: list[str], out: Path, env_extra: dict[str, str] | None = None) -> float:
    env = dict(os.environ, XDIST_SCALING_OUT=str(out), **(env_extra or {}))
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *args, str(folder)]
    t0 = time.perf_counter()
    run = subprocess.run(cmd, cwd=folder, env=env, capture_output=True, text=True, timeout=900)
    seconds = time.perf_counter() - t0
    if run.returncode not in (0, 1):  # 1: some checks failed (an older checkout's), still a full run to time
        raise SystemExit(f"{' '.join(cmd)} failed:\n{run.stdout[-3000:]}\n{run.stderr[-3000:]}")
    if run.returncode == 1:
        FAILED.add(run.stdout.strip().splitlines()[-1])
    return seconds


def _workers(out: Path) -> list[dict]:
    return [json.loads(p.read_text()) for p in sorted(out.glob("gw*.json"))]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--tests", type=int, default=20)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument(
        "--threads-ab",
        action="store_true",
        help="also time -n W with NUMBA_NUM_THREADS=1 and with NUMBA_NUM_THREADS=2 in the workers, interleaved",
    )
    parser.add_argument("--no-hypothesis", action="store_true", help="run pytest with -p no:hypothesispytest")
    parser.add_argument("--size", default="300x225", help="the plotters' window, WIDTHxHEIGHT (PyVista's: 1024x768)")
    parser.add_argument("--json", action="store_true", help="print a JSON object instead of text")
    args = parser.parse_args()
    plugins = ["-p", "no:hypothesispytest"] if args.no_hypothesis else []
    size = tuple(int(x) for x in args.size.split("x"))

    subprocess.run([sys.executable, "-m", "shadekit.cli", "warmup"], check=True, capture_output=True, timeout=900)
    load_before = os.getloadavg()
    serial, one_worker, parallel, workers = [], [], [], []
    ab: dict[str, list[float]] = {"1": [], "2": []}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp, "suite")
        folder.mkdir()
        _suite(folder, args.tests, size)
        for r in range(args.repeats):
            serial.append(_pytest(folder, [*plugins, "-p", "no:xdist"], Path(tmp)))
            one_worker.append(_pytest(folder, [*plugins, "-n", "1"], Path(tmp)))
            out = Path(tmp, f"run{r}")
            out.mkdir()
            parallel.append(_pytest(folder, [*plugins, "-n", str(args.workers)], out))
            workers = _workers(out)
            for threads in ab if args.threads_ab else ():
                ab[threads].append(
                    _pytest(folder, [*plugins, "-n", str(args.workers)], Path(tmp), {"NUMBA_NUM_THREADS": threads})
                )
    load_after = os.getloadavg()

    def median_of(key: str) -> float:
        return statistics.median(w[key] - w["start"] for w in workers)

    result = {
        "tests": args.tests,
        "window_size": list(size),
        "workers": args.workers,
        "serial_s": statistics.median(serial),
        "serial_best_s": min(serial),
        "one_worker_s": statistics.median(one_worker),
        "one_worker_best_s": min(one_worker),
        "parallel_s": statistics.median(parallel),
        "parallel_best_s": min(parallel),
        "speedup": statistics.median(one_worker) / statistics.median(parallel),
        "speedup_over_no_xdist": statistics.median(serial) / statistics.median(parallel),
        "hypothesis_plugin": not args.no_hypothesis,
        "failed_runs": sorted(FAILED),
        "goal_speedup": GOAL_SPEEDUP,
        "worker_start_to_conftest_s": median_of("conftest"),
        "worker_start_to_collected_s": median_of("collected"),
        "worker_start_to_first_setup_s": median_of("first_setup"),
        "worker_start_to_first_test_s": median_of("first_test"),
        "worker_start_to_first_check_end_s": median_of("first_check_end"),
        "first_check_s": statistics.median(w["checks"][0] for w in workers),
        "later_check_s": statistics.median(c for w in workers for c in w["checks"][1:]),
        "goal_first_check_s": GOAL_FIRST_CHECK_S,
        "load_average": [load_before, load_after],
    }
    if args.threads_ab:
        result["parallel_numba_threads_s"] = {k: statistics.median(v) for k, v in ab.items()}
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(
        f"{args.tests} plotter checks ({size[0]}x{size[1]}), median of {args.repeats} (best), load average "
        f"{load_before[0]:.2f} -> {load_after[0]:.2f} (1 min), {os.cpu_count()} cores, hypothesis's plugin "
        f"{'off' if args.no_hypothesis else 'on'}"
    )
    for line in result["failed_runs"]:
        print(f"  (checks failed in some runs: {line})")
    print(f"  pytest -p no:xdist      {result['serial_s']:6.2f} s ({result['serial_best_s']:.2f})")
    print(f"  pytest -n 1             {result['one_worker_s']:6.2f} s ({result['one_worker_best_s']:.2f})")
    print(
        f"  pytest -n {args.workers}             {result['parallel_s']:6.2f} s ({result['parallel_best_s']:.2f})   "
        f"speed-up {result['speedup']:.2f}x over -n 1 (goal >= {GOAL_SPEEDUP}x on a quiet machine: "
        f"{'met' if result['speedup'] >= GOAL_SPEEDUP else 'NOT met'}), "
        f"{result['speedup_over_no_xdist']:.2f}x over no xdist"
    )
    for threads, seconds in result.get("parallel_numba_threads_s", {}).items():
        print(f"  pytest -n {args.workers}, NUMBA_NUM_THREADS={threads}  {seconds:6.2f} s")
    print("  a worker of the last -n run, median over workers, from the process's start:")
    print(f"    to conftest.py imported     {result['worker_start_to_conftest_s']:6.2f} s")
    print(f"    to its tests collected      {result['worker_start_to_collected_s']:6.2f} s")
    print(f"    to its first test's setup   {result['worker_start_to_first_setup_s']:6.2f} s")
    print(f"    to its first check starting {result['worker_start_to_first_test_s']:6.2f} s")
    print(
        f"    to its first check's end    {result['worker_start_to_first_check_end_s']:6.2f} s   "
        f"(first check {result['first_check_s']:.2f} s, later checks {result['later_check_s']:.2f} s; "
        f"goal: first test at most {GOAL_FIRST_CHECK_S:g} s after the start)"
    )


if __name__ == "__main__":
    main()
