"""Speed of ``sk.point_normals`` next to the shortest plain pymeshlab round trip on the same mesh.

The mesh is a PyVista sphere of 1,000,002 points and 2,000,000 triangles. The plain round trip
starts from numpy arrays already in pymeshlab's types (float64 points, int32 triangles, not timed):
build a ``pymeshlab.Mesh``, ``MeshSet.add_mesh`` it, run ``compute_normal_per_vertex`` and read
``vertex_normal_matrix()`` back. ``sk.point_normals`` starts from the ``PolyData`` (float32 points)
and includes everything: polygon arrays, type conversion, checks, normalisation, zeroing unused points.

For ``"angle"`` shadekit skips ``add_mesh`` and the filter, because building the ``Mesh`` already
computes the same angle-weighted normals (see ``shadekit.normals``); so the build-and-read round trip
is printed as a second, stricter baseline for that weighting.

Timings interleave the contenders in each repeat and keep the best wall-clock and the best CPU time
(``time.process_time``; all the work is single-threaded, so on an idle machine the two agree). The goal
is judged on CPU time, which other processes on a shared machine disturb far less than wall time.
Run: ``python benchmarks/normals.py [--resolution 1000] [--repeats 5] [--weightings angle area ...]``
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
import pymeshlab
import pyvista as pv

import shadekit as sk


def round_trip(points: np.ndarray, triangles: np.ndarray, weighting: str) -> np.ndarray:
    """Build, add, filter, read back: the plain pymeshlab way to vertex normals."""
    meshes = pymeshlab.MeshSet()
    meshes.add_mesh(pymeshlab.Mesh(vertex_matrix=points, face_matrix=triangles))
    meshes.compute_normal_per_vertex(weightmode=sk.WEIGHTINGS[weighting])
    return meshes.current_mesh().vertex_normal_matrix()


def build_and_read(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Build a Mesh and read the angle-weighted normals it computed (not normalised)."""
    return pymeshlab.Mesh(vertex_matrix=points, face_matrix=triangles).vertex_normal_matrix()


def stages(points: np.ndarray, triangles: np.ndarray) -> dict[str, float]:
    """Seconds of each stage of one plain round trip (by angle)."""
    t0 = time.perf_counter()
    mesh = pymeshlab.Mesh(vertex_matrix=points, face_matrix=triangles)
    t1 = time.perf_counter()
    meshes = pymeshlab.MeshSet()
    meshes.add_mesh(mesh)
    t2 = time.perf_counter()
    meshes.compute_normal_per_vertex(weightmode="By Angle")
    t3 = time.perf_counter()
    meshes.current_mesh().vertex_normal_matrix()
    t4 = time.perf_counter()
    return {"build Mesh": t1 - t0, "add_mesh": t2 - t1, "filter": t3 - t2, "read back": t4 - t3}


def best_times(contenders: dict[str, object], repeats: int) -> dict[str, tuple[float, float]]:
    """Best (wall, CPU) seconds of each contender, run in turn in every repeat."""
    best = {name: (float("inf"), float("inf")) for name in contenders}
    for _ in range(repeats):
        for name, fn in contenders.items():
            wall, cpu = time.perf_counter(), time.process_time()
            fn()
            wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
            best[name] = (min(best[name][0], wall), min(best[name][1], cpu))
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--resolution", type=int, default=1000, help="sphere theta resolution (phi = +2)")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--weightings", nargs="+", default=list(sk.WEIGHTINGS), choices=list(sk.WEIGHTINGS))
    args = parser.parse_args()

    mesh = pv.Sphere(theta_resolution=args.resolution, phi_resolution=args.resolution + 2)
    points = np.asarray(mesh.points, dtype=np.float64)
    triangles = np.asarray(mesh.regular_faces, dtype=np.int32)
    print(f"mesh: {mesh.n_points:,} points, {mesh.n_cells:,} triangles ({mesh.points.dtype} points)")
    warnings.simplefilter("error", sk.GeometryWarning)  # the sphere has no unused points or flat faces
    print(
        "one plain round trip, by stage: " + ", ".join(f"{k} {v:.3f} s" for k, v in stages(points, triangles).items())
    )

    goal_met = True
    for weighting in args.weightings:
        ours = sk.point_normals(mesh, weighting)
        plain = round_trip(points, triangles, weighting)
        agree = float(np.max(np.abs(ours - plain)))
        contenders = {
            "plain round trip": lambda w=weighting: round_trip(points, triangles, w),
            "sk.point_normals": lambda w=weighting: sk.point_normals(mesh, w),
        }
        if weighting == "angle":
            contenders["build + read only"] = lambda: build_and_read(points, triangles)
        best = best_times(contenders, args.repeats)
        ours_wall, ours_cpu = best["sk.point_normals"]
        ratio = ours_cpu / best["plain round trip"][1]
        goal_met &= ratio <= 1.2
        print(f"\nweighting {weighting!r} (MeshLab {sk.WEIGHTINGS[weighting]!r}), best of {args.repeats}:")
        print(f"  {'':28s}   wall s    CPU s   sk/this wall   sk/this CPU")
        for name, (wall, cpu) in best.items():
            print(f"  {name:28s} {wall:8.3f} {cpu:8.3f}   {ours_wall / wall:12.2f}  {ours_cpu / cpu:12.2f}")
        print(f"  ratio sk / plain round trip (CPU): {ratio:.2f}   (goal <= 1.2)")
        print(f"  max |sk - plain round trip|: {agree:.1e}")
    print(f"\ngoal sk.point_normals <= 1.2 x plain round trip: {'met' if goal_met else 'NOT met'}")


if __name__ == "__main__":
    main()
