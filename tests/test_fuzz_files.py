"""Fuzzing the mesh readers: the shipped bunny in every format shadekit writes it in, cut and byte-flipped.

Each file is cut at 1 %, 5 %, ..., 99 % of its length and has random bytes overwritten
(a fixed seed); :func:`shadekit.read_mesh` must give a mesh or a :class:`~shadekit.MeshError`,
never kill the process. The cases run in child processes, one per format (see
``test_hostile_files.read_in_children``); the full grid is slow, a subset of the shipped
PLY file runs always.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pymeshlab
import pytest
import pyvista as pv
from test_hostile_files import read_in_children

import shadekit as sk

FRACTIONS = (0.01, 0.05, 0.10, 0.25, 0.50, 0.75, 0.90, 0.95, 0.99)
FLIPS = 8  # variants with 8 random bytes overwritten
#: name -> how to write the bunny in that format
FORMATS = {
    "shipped.ply": None,
    "binary.ply": {"binary": True},
    "ascii.ply": {"binary": False},
    "bunny.obj": {},
    "bunny.stl": {},
    "bunny.off": {},
    "legacy.vtk": "pyvista",
    "bunny.vtp": "pyvista",
}


def _whole(folder: Path, name: str) -> bytes:
    how = FORMATS[name]
    path = folder / name
    if how is None:
        return sk.DATA_DIR.joinpath("bunny.ply").read_bytes()
    if how == "pyvista":
        pv.read(sk.DATA_DIR / "bunny.ply").save(path)
    else:
        ms = pymeshlab.MeshSet()
        ms.load_new_mesh(str(sk.DATA_DIR / "bunny.ply"))
        ms.save_current_mesh(str(path), **how)
    return path.read_bytes()


def mutants(folder: Path, name: str, fractions=FRACTIONS, flips=FLIPS) -> list[Path]:
    """Write the bunny as ``name``, cut at each fraction and with ``flips`` byte-flipped variants."""
    data = _whole(folder, name)
    rng = np.random.default_rng(9)
    variants = {f"cut{int(f * 100):02d}": data[: int(len(data) * f)] for f in fractions}
    for k in range(flips):
        flipped = bytearray(data)
        for at in rng.integers(len(data) // 100, len(data), size=8):  # past the first 1 %: the magic bytes stay
            flipped[at] = int(rng.integers(0, 256))
        variants[f"flip{k}"] = bytes(flipped)
    paths = []
    for tag, content in variants.items():
        path = folder / f"{tag}-{name}"
        path.write_bytes(content)
        paths.append(path)
    return paths


def _assert_mesh_or_mesh_error(paths: list[Path]) -> None:
    outcomes = read_in_children([("read_mesh", path) for path in paths])
    bad = {path.name: outcome for path, outcome in zip(paths, outcomes) if outcome[0] not in ("ok", "MeshError")}
    assert not bad, bad


def test_the_shipped_bunny_cut_and_flipped(tmp_path):
    _assert_mesh_or_mesh_error(mutants(tmp_path, "shipped.ply", fractions=(0.05, 0.5, 0.99), flips=3))


@pytest.mark.slow
@pytest.mark.parametrize("name", list(FORMATS))
def test_every_format_cut_and_flipped(tmp_path, name):
    _assert_mesh_or_mesh_error(mutants(tmp_path, name))
