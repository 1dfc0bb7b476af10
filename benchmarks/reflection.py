"""Speed of the reflection model: the compiled kernel next to the plain numpy reference.

Shades 1,000,000 points of a sphere under 4 lights (directional, point with
attenuation, spot, ambient) with a specular material, and prints millions of
point-light evaluations per second (points x 4 lights / seconds) for
``sk.illuminate`` (numba) and ``sk.illuminate_reference`` (numpy), measured in the
same run, best of several repeats after a warm-up, and their ratio.

The kernel is also timed on one thread, and the machine's load average is printed:
the figures are wall-clock times on a machine that other jobs may share.

Run: ``python benchmarks/reflection.py [--points N] [--repeats R] [--model phong]``
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import shadekit as sk


def scene(n_points: int, seed: int = 0):
    """Points on a unit sphere with outward normals, a camera, 4 lights and a shiny material."""
    rng = np.random.default_rng(seed)
    normals = rng.normal(size=(n_points, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    points = normals.copy()
    lights = [
        sk.DirectionalLight(direction=(-1, -1, -1), intensity=0.7),
        sk.PointLight(position=(3, 0, 2), attenuation=(1, 0.1, 0.05), color=(1, 0.9, 0.8)),
        sk.SpotLight(position=(0, 4, 1), focal_point=(0, 0, 0), cone_angle=30, exponent=2, color=(0.8, 0.8, 1)),
        sk.AmbientLight(intensity=0.2),
    ]
    material = sk.Material(color=(0.8, 0.5, 0.3), ambient=0.1, diffuse=0.7, specular=0.4, specular_power=30)
    return points, normals, (0.0, -2.0, 5.0), lights, material


def best_time(fn, repeats: int) -> float:
    fn()  # warm-up (compilation or cache load, first-touch of memory)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--model", default="phong", choices=sk.MODELS)
    args = parser.parse_args()

    points, normals, eye, lights, material = scene(args.points)
    evaluations = args.points * len(lights)

    def compiled():
        return sk.illuminate(points, normals, eye, lights, material, args.model)

    def reference():
        return sk.illuminate_reference(points, normals, eye, lights, material, args.model)

    diff = max(float(np.max(np.abs(a - b))) for a, b in zip(compiled()[:4], reference()[:4]))
    threads = sk.threads()
    t_kernel = best_time(compiled, args.repeats)
    sk.set_threads(1)
    t_single = best_time(compiled, max(2, args.repeats // 2))
    sk.set_threads(threads)
    t_numpy = best_time(reference, max(2, args.repeats // 2))
    rate = {name: evaluations / t / 1e6 for name, t in (("kernel", t_kernel), ("single", t_single), ("numpy", t_numpy))}
    print(
        f"{args.points:,} points x {len(lights)} lights, model={args.model!r}, "
        f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs"
    )
    print(
        f"sk.illuminate, {threads} threads          : {t_kernel * 1e3:8.1f} ms  {rate['kernel']:8.1f} M point-lights/s"
    )
    print(f"sk.illuminate, 1 thread           : {t_single * 1e3:8.1f} ms  {rate['single']:8.1f} M point-lights/s")
    print(f"sk.illuminate_reference (numpy)   : {t_numpy * 1e3:8.1f} ms  {rate['numpy']:8.1f} M point-lights/s")
    print(f"ratio kernel / numpy              : {rate['kernel'] / rate['numpy']:8.1f} x")
    print(f"max |kernel - reference|          : {diff:.2e}")
    print(f"goal >= 100 M point-lights/s      : {'met' if rate['kernel'] >= 100 else 'NOT met'}")


if __name__ == "__main__":
    main()
