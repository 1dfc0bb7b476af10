"""Issue 11's figures for two checkouts side by side: each benchmark run on the one, then the other, in turn.

Each benchmark script of this folder (``cold_start.py``, ``xdist_scaling.py``,
``crosscheck_cost.py``, ``report_cost.py``, ``window_check.py``; the scripts of this checkout, with their
``--json`` output) runs once with ``PYTHONPATH`` set to the ``--before`` checkout and once
with the ``--after`` one, interleaved benchmark by benchmark, so that both figures of a
row were measured minutes apart under the same load. Prints one table (and the load
average beside each figure) or, with ``--json``, every result.

Run: ``python benchmarks/before_after.py --before DIR --after DIR [--only NAME ...] [--quick] [--json]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: (script, arguments, arguments with --quick)
BENCHMARKS = {
    "cold_start": ("cold_start.py", ["--repeats", "2", "--warm"], ["--repeats", "1", "--warm"]),
    "xdist_scaling": ("xdist_scaling.py", ["--repeats", "3"], ["--repeats", "1"]),
    "crosscheck_cost": ("crosscheck_cost.py", ["--repeats", "9"], ["--repeats", "5"]),
    "report_cost": ("report_cost.py", ["--repeats", "9"], ["--repeats", "5"]),
    "window_check": ("window_check.py", ["--repeats", "5"], ["--repeats", "3"]),
}

#: The rows of the table: (benchmark, label, how to read the figure from its JSON, unit).
ROWS = [
    ("cold_start", "cold compare, empty caches", lambda r: r["cold_compare_s"], "s"),
    ("cold_start", "  pyvista + 3 VTK renders, new process", lambda r: r["vtk_s"], "s"),
    ("cold_start", "warm compare, new process", lambda r: r["warm_compare_s"], "s"),
    ("xdist_scaling", "20 plotter checks, no xdist", lambda r: r["serial_s"], "s"),
    ("xdist_scaling", "20 plotter checks, -n 1", lambda r: r["one_worker_s"], "s"),
    ("xdist_scaling", "20 plotter checks, -n 2", lambda r: r["parallel_s"], "s"),
    ("xdist_scaling", "  speed-up -n 2 over -n 1 (goal >= 1.6)", lambda r: r["speedup"], "x"),
    ("xdist_scaling", "  speed-up -n 2 over no xdist", lambda r: r["speedup_over_no_xdist"], "x"),
    ("xdist_scaling", "  worker start to first check", lambda r: r["worker_start_to_first_test_s"], "s"),
    ("xdist_scaling", "  worker start to first check's end", lambda r: r["worker_start_to_first_check_end_s"], "s"),
    ("crosscheck_cost", "crosscheck, nothing else open", lambda r: r["alone"]["crosscheck_s"] * 1000, "ms"),
    ("crosscheck_cost", "  3x sk.render_vtk", lambda r: r["alone"]["render_vtk_s"] * 1000, "ms"),
    ("crosscheck_cost", "  ratio (goal <= 1.5)", lambda r: r["alone"]["ratio"], "x"),
    ("crosscheck_cost", "crosscheck beside open windows", lambda r: r["beside"]["crosscheck_s"] * 1000, "ms"),
    ("crosscheck_cost", "  VTK's passes", lambda r: r["beside"]["crosscheck_vtk_s"] * 1000, "ms"),
    ("crosscheck_cost", "  shadekit and metrics", lambda r: r["beside"]["crosscheck_shadekit_s"] * 1000, "ms"),
    ("crosscheck_cost", "  3x sk.render_vtk", lambda r: r["beside"]["render_vtk_s"] * 1000, "ms"),
    ("crosscheck_cost", "  ratio (goal <= 2)", lambda r: r["beside"]["ratio"], "x"),
    ("report_cost", "report.save", lambda r: r["save_s"] * 1000, "ms"),
    ("report_cost", "  crosscheck (same run)", lambda r: r["crosscheck_s"] * 1000, "ms"),
    ("report_cost", "  ratio (goal <= 0.5)", lambda r: r["ratio"], "x"),
    ("window_check", "window check, default plotter (the ant)", lambda r: r["rows"][0]["check_s"] * 1000, "ms"),
    ("window_check", "  its warm render and screenshot", lambda r: r["rows"][0]["render_warm_s"] * 1000, "ms"),
    ("window_check", "window check, median of 12 plotters", lambda r: r["median_check_s"] * 1000, "ms"),
    ("window_check", "  median ratio to the warm render", lambda r: r["median_ratio"], "x"),
]


def _run(name: str, checkout: Path, quick: bool) -> dict:
    script, full, short = BENCHMARKS[name]
    env = dict(os.environ, PYTHONPATH=str(checkout))
    load = os.getloadavg()[0]
    done = subprocess.run(
        [sys.executable, str(HERE / script), *(short if quick else full), "--json"],
        cwd=checkout,
        env=env,
        capture_output=True,
        text=True,
        timeout=3600,
    )
    if done.returncode != 0:
        raise SystemExit(f"{script} on {checkout} failed:\n{done.stderr[-3000:]}")
    result = json.loads(done.stdout[done.stdout.index("{") :])
    result["_load"] = [load, os.getloadavg()[0]]
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", type=Path, required=True)
    parser.add_argument("--after", type=Path, required=True)
    parser.add_argument("--only", nargs="+", choices=list(BENCHMARKS))
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    parser.add_argument("--json", action="store_true", help="print every result as JSON")
    args = parser.parse_args()

    results: dict[str, dict[str, dict]] = {}
    for name in args.only or BENCHMARKS:
        results[name] = {}
        for side, checkout in (("before", args.before), ("after", args.after)):
            results[name][side] = _run(name, checkout.resolve(), args.quick)
            print(f"{name} {side}: done", file=sys.stderr, flush=True)
    if args.json:
        print(json.dumps(results, indent=2))
        return
    print(f"{'figure':42s} {'before':>10s} {'after':>10s}   load (1 min) before, after")
    for name, label, read, unit in ROWS:
        if name not in results:
            continue
        before, after = results[name]["before"], results[name]["after"]
        try:
            b, a = read(before), read(after)
        except (KeyError, TypeError):
            continue
        loads = f"{before['_load'][0]:.1f}-{before['_load'][1]:.1f}, {after['_load'][0]:.1f}-{after['_load'][1]:.1f}"
        print(f"{label:42s} {b:9.2f}{unit:>1s} {a:9.2f}{unit:>1s}   {loads}")


if __name__ == "__main__":
    main()
