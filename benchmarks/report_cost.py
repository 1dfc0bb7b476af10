"""Cost of saving a cross-check's report: ``report.save`` next to ``sk.crosscheck`` itself, before and after.

The goal (issue 11) is ``report.save`` at most 0.5x the cross-check's own time. Both run
warm on the default scene (after one untimed run, so that EGL is up, numba's cache is
loaded and the colour bars are drawn), in turn, ``--repeats`` times, each reported as its
median, so that a busy machine slows all of them alike; the load average is printed
beside. ``--before REV`` also times the report code of a git revision (its
``shadekit/report.py`` and ``shadekit/report_images.py``, loaded from ``git show REV:...``
into this process, with the rest of shadekit as it is now) on the same report, so that
both figures come from one run.

Run: ``python benchmarks/report_cost.py [--repeats R] [--before REV] [--window-size W H] [--json]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import types
from pathlib import Path

from timing import interleaved

import shadekit as sk

ROOT = Path(__file__).resolve().parents[1]
GOAL = 0.5


def _module(name: str, source: str) -> types.ModuleType:
    module = types.ModuleType(f"shadekit.{name}")
    module.__package__ = "shadekit"
    sys.modules[module.__name__] = module
    exec(compile(source, f"<{name}>", "exec"), module.__dict__)
    return module


def report_class_at(rev: str) -> type:
    """``CrossCheckReport`` as the revision ``rev`` defines it, on the shadekit of this checkout."""

    def show(path: str) -> str:
        return subprocess.run(
            ["git", "show", f"{rev}:{path}"], cwd=ROOT, check=True, capture_output=True, text=True
        ).stdout

    _module("_before_report_images", show("shadekit/report_images.py"))
    report = show("shadekit/report.py").replace("from .report_images import", "from ._before_report_images import")
    return _module("_before_report", report).CrossCheckReport


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--before", metavar="REV", help="also time report.save of this git revision")
    parser.add_argument("--window-size", type=int, nargs=2, metavar=("W", "H"))
    parser.add_argument("--json", action="store_true", help="print a JSON object instead of text")
    args = parser.parse_args()

    scene = sk.default_scene(window_size=tuple(args.window_size) if args.window_size else None)
    report = sk.crosscheck(scene)  # warm-up
    with tempfile.TemporaryDirectory() as tmp:
        fns = [lambda: sk.crosscheck(scene), lambda: report.save(Path(tmp) / "after")]
        names = ["crosscheck", "save"]
        if args.before:
            old = report_class_at(args.before)(report.measurements, report.scene, report.gl, report.seconds)
            fns.append(lambda: old.save(Path(tmp) / "before"))
            names.append("save_before")
        for fn in fns[1:]:
            fn()  # warm-up: colour bars, fonts, matplotlib
        load = os.getloadavg()
        timed = dict(zip(names, interleaved(fns, args.repeats)))
        load_after = os.getloadavg()
        size = sum(p.stat().st_size for p in (Path(tmp) / "after").iterdir())
    w, h = scene.window_size
    result = {
        "scene": f"default scene ({scene.actors[0].mesh.n_cells} triangles, {w}x{h}), {len(report.measurements)} "
        f"measurements",
        "repeats": args.repeats,
        "load_average_1min": [load[0], load_after[0]],
        "cpus": os.cpu_count(),
        "crosscheck_s": timed["crosscheck"],
        "save_s": timed["save"],
        "ratio": timed["save"] / timed["crosscheck"],
        "goal_ratio": GOAL,
        "folder_bytes": size,
    }
    if args.before:
        result.update(
            before=args.before,
            save_before_s=timed["save_before"],
            ratio_before=timed["save_before"] / timed["crosscheck"],
        )
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(
        f"{result['scene']}, median of {args.repeats}, warm; load average {load[0]:.2f} -> {load_after[0]:.2f} "
        f"on {os.cpu_count()} CPUs"
    )
    print(f"  crosscheck (3 shadings)          {timed['crosscheck'] * 1000:8.1f} ms")
    if args.before:
        print(
            f"  report.save at {args.before:<17} {timed['save_before'] * 1000:8.1f} ms   ratio "
            f"{result['ratio_before']:.2f}x"
        )
    print(
        f"  report.save now                  {timed['save'] * 1000:8.1f} ms   ratio {result['ratio']:.2f}x "
        f"(goal <= {GOAL:g}x: {'met' if result['ratio'] <= GOAL else 'NOT met'}); {size / 1e6:.1f} MB written"
    )


if __name__ == "__main__":
    main()
