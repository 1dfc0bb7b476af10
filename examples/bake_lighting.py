"""Bake Phong lighting into a mesh's colours, show them unlit in PyVista, and export them.

Flat shading bakes one colour per polygon (cell data), Gouraud shading one per vertex
(point data); both come from :func:`shadekit.shade_cells` / :func:`shadekit.shade_points`
on shadekit's built-in scene (the scanned bunny under a spot, a directional and an
ambient light). Plotted with ``lighting=False`` and ``rgb=True``, PyVista shows exactly
the baked colours: the lighting now lives in the mesh.

Run it headless (a few seconds)::

    python examples/bake_lighting.py --out baked/
    python examples/bake_lighting.py --out baked/ --mesh my_mesh.ply --model blinn-phong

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
    baked = sk.shade_cells(scene)[0]                      # or sk.shade_points(scene)
    baked.cell_data["shade_rgb_uint8"] = sk.rgb_to_uint8(baked.cell_data["shade_rgb"])
    baked.plot(scalars="shade_rgb", rgb=True, lighting=False)
    baked.save("baked.ply", texture="shade_rgb_uint8")
"""

from __future__ import annotations

import argparse
import os
import secrets
import sys
import time
from pathlib import Path
from typing import Callable

import numpy as np
import pyvista as pv

import shadekit as sk

#: name of the 8-bit colour array that the PLY export writes
UINT8_NAME = "shade_rgb_uint8"


def bake(scene: sk.Scene, shading: str = "flat", model: str = "phong") -> pv.PolyData:
    """The first mesh of ``scene`` with its lighting baked in, as float and 8-bit colours.

    Parameters
    ----------
    scene : shadekit.Scene
        Meshes, lights and camera (the eye).
    shading : {"flat", "gouraud"}
        One colour per polygon (cell data) or per vertex (point data).
    model : {"phong", "blinn-phong", "vtk"}
        Reflection model.
    """
    shade = {"flat": sk.shade_cells, "gouraud": sk.shade_points}[shading]
    baked = shade(scene, model=model)[0]
    data = baked.cell_data if shading == "flat" else baked.point_data
    data[UINT8_NAME] = sk.rgb_to_uint8(data["shade_rgb"])
    return baked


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
    ply, vtp = stem.with_suffix(".ply"), stem.with_suffix(".vtp")
    _write_atomic(ply, lambda tmp: baked.save(tmp, texture=UINT8_NAME))
    _write_atomic(vtp, lambda tmp: baked.save(tmp))
    return [ply, vtp]


def save_png(image: np.ndarray, path: Path) -> Path:
    """Write an (H, W, 3) uint8 image as a PNG, atomically."""
    from PIL import Image

    _write_atomic(path, lambda tmp: Image.fromarray(image).save(tmp, format="PNG"))
    return path


def _association(mesh: pv.PolyData, name: str) -> str:
    return "cell" if name in mesh.cell_data else "point"


def _write_atomic(path: Path, write: Callable[[str], object]) -> None:
    """``write`` to a temporary file beside ``path`` (same suffix), then rename it into place."""
    tmp = path.with_name(f".{path.stem}.{os.getpid()}-{secrets.token_hex(4)}{path.suffix}")
    try:
        write(str(tmp))
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="folder for the PNG, PLY and VTP files")
    parser.add_argument("--mesh", type=Path, help="bake this mesh file instead of the bunny (framed anew)")
    parser.add_argument("--model", choices=sk.MODELS, default="phong", help="reflection model (default phong)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    scene = sk.default_scene()
    name = "bunny"
    if args.mesh is not None:
        mesh = sk.read_mesh(args.mesh)
        scene = scene.replace(mesh=mesh, material=scene.actors[0].material, camera=None)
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
        print(f"{shading:8s} {count} {where} baked in {seconds:.2f} s ({overflow} channel values above 1 clamped): "
              + ", ".join(str(p) for p in written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
