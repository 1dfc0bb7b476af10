"""Window checks of plotters as PyVista users and PyVista's gallery build them, in one run.

For each plotter: the fraction of its screenshot's pixels within 1 level of shadekit's
prediction (and the largest difference away from edges), the fraction of the covered pixels
compared (the rest is left out, by reason), whether every threshold passed, and the time of
the window check next to the time of the plotter's own render (its first screenshot, which
builds VTK's pipeline, and a warm re-render plus screenshot, medians of interleaved repeats).

The plotters use PyVista's default theme (8 samples asked, 4 given by llvmpipe) and window
(1024 x 768) unless said otherwise; the meshes come with PyVista's wheel and shadekit.

Run: ``python benchmarks/window_check.py [--size 1024x768] [--repeats 3] [--json]``
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from collections.abc import Callable

import numpy as np
import pyvista as pv
from pyvista import examples

import shadekit as sk
from shadekit.window_check import window_crosscheck


def _hills(pl: pv.Plotter) -> None:
    pl.add_mesh(examples.load_random_hills(), scalars="Elevation", cmap="terrain", smooth_shading=True)


def _far_hills(pl: pv.Plotter) -> None:
    hills = examples.load_random_hills().translate((1e5, 2e5, 0))
    pl.add_mesh(hills, scalars="Elevation", cmap="viridis", smooth_shading=True, show_scalar_bar=False)


def _sphere_scalars_text(pl: pv.Plotter) -> None:
    sphere = pv.Sphere(theta_resolution=60, phi_resolution=60)
    sphere["height"] = sphere.points[:, 2]
    pl.add_mesh(sphere, scalars="height", cmap="coolwarm", smooth_shading=True, specular=0.5)
    pl.add_text("A sphere coloured by height", font_size=12)


def _cube_edges(pl: pv.Plotter) -> None:
    pl.add_mesh(pv.Cube(), color="lightsteelblue", show_edges=True, line_width=3)
    pl.add_axes()


def _ant_floor(pl: pv.Plotter) -> None:
    pl.add_mesh(examples.load_ant(), color="tan", specular=0.4, smooth_shading=True)
    pl.add_floor()


def _subplots(pl: pv.Plotter) -> None:
    meshes = [examples.load_airplane(), pv.read(os.path.join(examples.dir_path, "nut.ply")), sk.bunny(), pv.Cone()]
    for k, mesh in enumerate(meshes):
        pl.subplot(k // 2, k % 2)
        pl.add_mesh(mesh, color=("gold", "silver", "tan", "tomato")[k], smooth_shading=k % 2 == 1, specular=0.3)


def _bunny_lights(pl: pv.Plotter) -> None:
    pl.add_mesh(sk.bunny(), color=(0.85, 0.7, 0.5), ambient=0.15, specular=0.5, specular_power=25, smooth_shading=True)
    pl.remove_all_lights()
    pl.add_light(pv.Light(position=(1, 1, 1), color=(1.0, 0.95, 0.85), light_type="scene light"))
    pl.add_light(pv.Light(position=(-1, 0.2, 0.5), color=(0.35, 0.4, 0.55), intensity=0.6, light_type="scene light"))
    pl.add_light(pv.Light(position=(0, 0, 1), focal_point=(0, 0, 0), positional=True, cone_angle=30, exponent=5))


def _airplane_flat(pl: pv.Plotter) -> None:
    pl.add_mesh(examples.load_airplane(), color="white")
    pl.camera_position = "xy"


def _nut_cells(pl: pv.Plotter) -> None:
    nut = pv.read(os.path.join(examples.dir_path, "nut.ply"))
    nut.cell_data["id"] = np.arange(nut.n_cells) % 7
    pl.add_mesh(nut, scalars="id", cmap="tab10", show_scalar_bar=True)


def _translucent(pl: pv.Plotter) -> None:
    pl.add_mesh(pv.Sphere(), color="orange", smooth_shading=True)
    pl.add_mesh(pv.Cube(center=(0.6, 0, 0)), color="blue", opacity=0.35)


def _globe_texture(pl: pv.Plotter) -> None:
    pl.add_mesh(examples.load_globe(), texture=examples.load_globe_texture(), smooth_shading=True)
    pl.add_mesh(pv.Sphere(center=(2.5, 0, 0), radius=0.6), color="lightgreen", smooth_shading=True)


def _ssaa(pl: pv.Plotter) -> None:
    pl.add_mesh(examples.load_ant(), color="tan", smooth_shading=True)
    pl.enable_anti_aliasing("ssaa")


PLOTTERS: dict[str, tuple[Callable[[pv.Plotter], None], dict]] = {
    "ant, default plotter, floor": (_ant_floor, {}),
    "sphere, scalars, scalar bar, text": (_sphere_scalars_text, {}),
    "random hills, terrain colormap": (_hills, {}),
    "random hills at (1e5, 2e5, 0)": (_far_hills, {}),
    "cube, show_edges, axes": (_cube_edges, {}),
    "2 x 2 subplots": (_subplots, {"shape": (2, 2)}),
    "bunny, 3 lights incl. a spot": (_bunny_lights, {}),
    "airplane, flat": (_airplane_flat, {}),
    "nut, cell scalars": (_nut_cells, {}),
    "translucent cube over a sphere": (_translucent, {}),
    "textured globe, and a sphere": (_globe_texture, {}),
    "ant, SSAA": (_ssaa, {}),
}


def _plotter(build: Callable[[pv.Plotter], None], size: tuple[int, int], options: dict) -> pv.Plotter:
    pl = pv.Plotter(off_screen=True, window_size=size, **options)
    build(pl)
    return pl


def _measure(name: str, size: tuple[int, int], repeats: int) -> dict:
    build, options = PLOTTERS[name]
    pl = _plotter(build, size, options)
    t0 = time.perf_counter()
    pl.screenshot(return_img=True)  # the plotter's own first render
    first = time.perf_counter() - t0
    warm, check = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        pl.render()
        pl.screenshot(return_img=True)
        warm.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        report = window_crosscheck(pl)
        check.append(time.perf_counter() - t0)
    pl.close()
    compared = within = covered = 0.0
    interior = 0.0
    for m in report.measurements:
        extra = {n: (value, pixels) for n, value, pixels in m.extra}
        within += m.metrics.within_1 * m.metrics.pixels
        compared += m.metrics.pixels
        fraction, drawn = extra["compared_fraction"]
        covered += fraction * drawn
        interior = max(interior, extra["interior_max_abs"][0])
    drawn_total = sum(dict((n, p) for n, _, p in m.extra)["compared_fraction"] for m in report.measurements)
    return {
        "plotter": name,
        "renderers": len(report.measurements),
        "samples": report.scene["multi_samples"],
        "within_1": within / compared if compared else 0.0,
        "interior_max_abs": interior,
        "compared_of_covered": covered / drawn_total if drawn_total else 0.0,
        "left_out": sorted({why for m in report.measurements for why, mask in m.left_out if mask.any()}),
        "passed": report.passed,
        "check_s": statistics.median(check),
        "check_best_s": min(check),
        "render_first_s": first,
        "render_warm_s": statistics.median(warm),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1024x768")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    size = tuple(int(x) for x in args.size.split("x"))
    load = os.getloadavg()
    rows = [_measure(name, size, args.repeats) for name in PLOTTERS]
    checks = [r["check_s"] for r in rows]
    warm = [r["render_warm_s"] for r in rows]
    medians = {
        "median_check_s": statistics.median(checks),
        "median_warm_render_s": statistics.median(warm),
        "median_ratio": statistics.median(c / w for c, w in zip(checks, warm)),
    }
    if args.json:
        print(json.dumps({"size": size, "load": load, "rows": rows, **medians}, indent=2))
        return
    print(f"window checks at {size[0]}x{size[1]}, {args.repeats} repeats, load average {load[0]:.2f} {load[1]:.2f}")
    head = f"{'plotter':34} {'within 1':>9} {'int.max':>7} {'compared':>9} {'pass':>5} {'check s':>8} {'render 1st/warm s':>18}"
    print(head)
    print("-" * len(head))
    for r in rows:
        print(
            f"{r['plotter']:34} {100 * r['within_1']:8.3f}% {r['interior_max_abs']:7.0f} "
            f"{100 * r['compared_of_covered']:8.1f}% {'yes' if r['passed'] else 'NO':>5} {r['check_s']:8.2f} "
            f"{r['render_first_s']:9.2f}/{r['render_warm_s']:.3f}"
        )
        if r["left_out"]:
            print(f"{'':36}left out: {'; '.join(r['left_out'])}")
    print(
        f"median check {medians['median_check_s']:.2f} s; median warm render {medians['median_warm_render_s']:.3f} s; "
        f"ratio {medians['median_ratio']:.1f}x"
    )


if __name__ == "__main__":
    main()
