"""Bake Phong lighting into a mesh's colours, show them unlit in PyVista, and export them.

Flat shading bakes one colour per polygon (cell data), Gouraud shading one per vertex
(point data); both come from :func:`shadekit.shade_cells` / :func:`shadekit.shade_points`
on shadekit's built-in scene (the scanned bunny under a spot, a directional and an
ambient light). Plotted with ``lighting=False`` and ``rgb=True``, PyVista shows exactly
the baked colours: the lighting now lives in the mesh.

Run it headless (a few seconds)::

    python examples/bake_lighting.py --out baked/
    python examples/bake_lighting.py --out baked/ --mesh my_mesh.ply --model blinn-phong

A mesh given with ``--mesh`` is lit by shadekit's default rig (:func:`shadekit.default_lights`),
placed relative to the mesh's size, so a mesh of any scale bakes as bright as the bunny.
``shadekit bake MESH --out FILE`` does the same from the command line.

It writes, for ``flat`` and ``gouraud``:

``bunny_<shading>.png``
    PyVista's offscreen screenshot of the baked mesh, unlit.
``bunny_<shading>.ply``
    The mesh with 8-bit colours (face colours for flat, vertex colours for Gouraud),
    as MeshLab, Blender and pymeshlab read them:
    ``baked.save("x.ply", texture="shade_rgb_uint8")``.
``bunny_<shading>.vtp``
    The mesh with every shade_* array (float colours and terms, the uint8 colours and
    the overflow count in field data): ``baked.save("x.vtp")``.

To bake your own scene::

    import shadekit as sk
    from shadekit.rig import bake, save_baked
    baked = bake(scene, "flat")                           # sk.shade_cells + 8-bit colours
    baked.plot(scalars="shade_rgb", rgb=True, lighting=False)
    save_baked(baked, "baked.ply")                        # or .vtp, .gltf
"""

from __future__ import annotations

import argparse
import io
import sys
import time
from pathlib import Path

import numpy as np
import pyvista as pv

import shadekit as sk
from shadekit._files import write_atomic
from shadekit.rig import UINT8_NAME, bake, mesh_scene, save_baked  # noqa: F401 (UINT8_NAME: the tests)


def show_unlit(baked: pv.PolyData, scene: sk.Scene, scalars: str = "shade_rgb") -> np.ndarray:
    """PyVista's offscreen screenshot of ``baked`` coloured by ``scalars``, lighting off, with the scene's camera.

    Anti-aliasing is off, so every pixel is exactly the colour of the polygon (or the
    interpolated vertex colours) it shows.
    """
    pl = pv.Plotter(off_screen=True, window_size=scene.window_size)
    try:
        pl.disable_anti_aliasing()
        pl.set_background(scene.background)
        pl.add_mesh(baked, scalars=scalars, rgb=True, lighting=False, preference=_association(baked, scalars))
        camera = pv.Camera()
        camera.DeepCopy(scene.camera.to_vtk())
        pl.camera = camera
        return pl.screenshot(return_img=True)
    finally:
        pl.close()


def export(baked: pv.PolyData, stem: Path) -> list[Path]:
    """Write ``stem.ply`` (8-bit colours) and ``stem.vtp`` (all arrays), each atomically."""
    return [save_baked(baked, stem.with_suffix(".ply")), save_baked(baked, stem.with_suffix(".vtp"))]


def save_png(image: np.ndarray, path: Path) -> Path:
    """Write an (H, W, 3) uint8 image as a PNG, atomically."""
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(image).save(buffer, format="PNG")
    write_atomic(path, buffer.getvalue())
    return path


def _association(mesh: pv.PolyData, name: str) -> str:
    return "cell" if name in mesh.cell_data else "point"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="folder for the PNG, PLY and VTP files")
    parser.add_argument(
        "--mesh", type=Path, help="bake this mesh file instead of the bunny (framed anew, lit by the default rig)"
    )
    parser.add_argument("--model", choices=sk.MODELS, default="phong", help="reflection model (default phong)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    scene = sk.default_scene()
    name = "bunny"
    if args.mesh is not None:
        scene = mesh_scene(sk.read_mesh(args.mesh), window_size=scene.window_size)
        name = args.mesh.stem

    for shading in ("flat", "gouraud"):
        start = time.perf_counter()
        baked = bake(scene, shading, args.model)
        seconds = time.perf_counter() - start
        stem = args.out / f"{name}_{shading}"
        written = [save_png(show_unlit(baked, scene), stem.with_suffix(".png")), *export(baked, stem)]
        where = "cells" if shading == "flat" else "points"
        count = baked.n_cells if shading == "flat" else baked.n_points
        overflow = int(baked.field_data["shade_overflow"][0])
        print(
            f"{shading:8s} {count} {where} baked in {seconds:.2f} s ({overflow} channel values above 1 clamped): "
            + ", ".join(str(p) for p in written)
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
