"""Cost of shadekit's sphinx-gallery scraper per figure, next to the example's own plotting time.

Two plotters, each as a docs build meets it (``pyvista.BUILDING_GALLERY = True``):

``plot_12``
    ``examples/gallery/plot_12_crosscheck_a_plotter.py`` (the bunny, 400 x 300, smooth shaded).
``default window``
    a sphere (smooth) and a cube (flat) in PyVista's default 1024 x 768 window: the
    scraper cross-checks it at its ``max_width`` (400 x 300), for flat and Phong.

Per plotter, timed in turn ``--repeats`` times and reported as medians (a busy machine
slows both alike):

``example + PyVista``
    the example's own plotting: building the plotter, then PyVista's scraper (its
    screenshot, the first render, and closing it), what a docs build spends without shadekit.
``shadekit scraper``
    ``shadekit.scraper.Scraper()`` called as sphinx-gallery calls it on the open plotter:
    reading it, ``sk.crosscheck`` (VTK's renders and shadekit's), the figure drawn and written.

Warm: one untimed run of everything first (EGL up, numba's cache loaded). The load
average is printed before and after, since 2 shared cores make the numbers move.

Run: ``python benchmarks/scraper_cost.py [--repeats R] [--json]``
"""

from __future__ import annotations

import argparse
import json
import os
import runpy
import statistics
import tempfile
import time
from pathlib import Path

import pyvista as pv
from pyvista.plotting.utilities.sphinx_gallery import Scraper as PyVistaScraper
from sphinx_gallery.scrapers import ImagePathIterator

from shadekit.scraper import Scraper

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "gallery" / "plot_12_crosscheck_a_plotter.py"


def plot_12() -> None:
    runpy.run_path(str(EXAMPLE))


def default_window() -> None:
    pl = pv.Plotter()
    pl.add_mesh(pv.Sphere(), color="tan", specular=0.5, smooth_shading=True)
    pl.add_mesh(pv.Cube(center=(1.2, 0, 0), x_length=0.6, y_length=0.6, z_length=0.6), color="steelblue")


def scrape(scraper, folder: str, tag: str) -> float:
    """Call ``scraper`` as sphinx-gallery does after a block; its wall time."""
    block_vars = {"image_path_iterator": ImagePathIterator(Path(folder) / f"sphx_glr_{tag}_{{0:03}}.png")}
    conf = {"src_dir": folder, "image_scrapers": ("shadekit", "pyvista")}
    t0 = time.perf_counter()
    scraper(None, block_vars, conf)
    return time.perf_counter() - t0


def one_round(build, folder: str, tag: str) -> tuple[float, float]:
    """(example + PyVista's scraper, shadekit's scraper) seconds for one plotter."""
    t0 = time.perf_counter()
    build()
    scrape(PyVistaScraper(), folder, tag + "_pv")
    example = time.perf_counter() - t0
    build()
    ours = scrape(Scraper(), folder, tag + "_sk")
    pv.close_all()
    return example, ours


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", action="store_true", help="print a JSON object instead of text")
    args = parser.parse_args()

    pv.OFF_SCREEN = True
    pv.BUILDING_GALLERY = True
    cases = {"plot_12": plot_12, "default window": default_window}
    load_before = os.getloadavg()
    results = {}
    with tempfile.TemporaryDirectory() as folder:
        for name, build in cases.items():
            one_round(build, folder, "warm")
            times = [one_round(build, folder, f"r{k}") for k in range(args.repeats)]
            example, ours = (statistics.median(t[i] for t in times) for i in (0, 1))
            results[name] = {"example_and_pyvista_s": example, "shadekit_scraper_s": ours, "ratio": ours / example}
    out = {
        "repeats": args.repeats,
        "load_average_before": load_before,
        "load_average_after": os.getloadavg(),
        "cases": results,
    }
    if args.json:
        print(json.dumps(out, indent=2))
        return
    print(
        f"load average before {load_before[0]:.2f}, after {out['load_average_after'][0]:.2f} "
        f"(1 min); medians of {args.repeats}"
    )
    print(f"{'plotter':16s} {'example + PyVista':>18s} {'shadekit scraper':>17s} {'ratio':>6s}")
    for name, r in results.items():
        print(f"{name:16s} {r['example_and_pyvista_s']:17.3f}s {r['shadekit_scraper_s']:16.3f}s {r['ratio']:6.1f}")


if __name__ == "__main__":
    main()
