"""Multisampled plotters: shadekit's prediction (``sk.render(..., multisamples=n)``) next to the window's screenshot.

For each plotter, as users build them (PyVista's default ant plotter, a flat-shaded cube, a
smooth sphere in front of a flat plane), each with the window's sample count set before its
first render (4, and 2), it prints: the fraction of pixels within 1 level of the screenshot,
the largest difference, the pixels off by more than 1 away from edges (where all samples show
one actor), and the time of ``sk.render(scene, multisamples=n)`` against
``sk.render(scene)`` (no multisampling) and the plotter's own render and screenshot,
interleaved (median and best of the repeats), with the load average.

Run: ``python benchmarks/multisample.py [--repeats 5]``
"""

from __future__ import annotations

import argparse
import os
import statistics

import numpy as np
import pyvista as pv
from pyvista import examples
from timing import interleaved

import shadekit as sk

pv.OFF_SCREEN = True


def plotters():
    """(label, shading, builder) of the plotters measured; a builder adds the meshes to a plotter."""
    return [
        (
            "ant, default plotter (1024x768)",
            "phong",
            lambda p: p.add_mesh(examples.load_ant(), color="tan", specular=0.4, smooth_shading=True),
            None,
        ),
        ("flat cube (400x300)", "flat", lambda p: p.add_mesh(pv.Cube(), color="tan"), (400, 300)),
        (
            "sphere before a plane (400x300)",
            ["flat", "phong"],
            lambda p: (
                p.add_mesh(pv.Plane(i_size=4, j_size=4), color="white"),
                p.add_mesh(pv.Sphere(center=(0, 0, 0.6)), color="red", specular=0.5, smooth_shading=True),
            ),
            (400, 300),
        ),
    ]


def measure(label: str, shading, build, size, requested: int, repeats: int) -> str:
    """One plotter with ``requested`` samples: the agreement with its screenshot and the times, as a table row."""
    p = pv.Plotter(window_size=size) if size else pv.Plotter()
    if requested != 4:
        p.ren_win.SetMultiSamples(requested)  # before the first render (changing it later does nothing)
    build(p)
    shot = p.screenshot(return_img=True)[..., :3].astype(int)
    n = p.ren_win.GetMultiSamples()
    scene = sk.Scene.from_plotter(p)
    multi = sk.render_multisampled(scene, shading, "vtk", n)
    diff = np.abs(multi.image.astype(int) - shot).max(axis=2)
    fns = [
        lambda: sk.render(scene, shading, "vtk"),
        lambda: sk.render(scene, shading, "vtk", multisamples=n),
        lambda: (p.render(), p.screenshot(return_img=True)),
    ]
    cols = list(zip(*(interleaved(fns, 1) for _ in range(repeats))))
    p.close()
    timing = "  ".join(f"{statistics.median(c) * 1e3:7.1f} ({min(c) * 1e3:6.1f})" for c in cols)
    return (
        f"{label:36s} {n:7d}  {np.mean(diff <= 1) * 100:7.3f} %  {diff.max():4d}  "
        f"{np.count_nonzero((diff > 1) & ~multi.edge):12d} | {timing}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print(
        "plotter                              samples  within 1   max  bad off edge | "
        "ms: n=1 (best)   n (best)   VTK (best)"
    )
    for label, shading, build, size in plotters():
        for requested in (4, 2):
            print(measure(label, shading, build, size, requested, args.repeats))
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
