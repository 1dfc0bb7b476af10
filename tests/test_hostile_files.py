"""Hostile files (issue 9): nothing a scene or mesh file holds crashes the process or gives a wrong mesh.

Every case runs in a child process (:func:`read_in_children`: one child for all the cases,
and a new one after each that dies), since before the hardening most of them killed the
interpreter. "before" is the code
before issue 9 (pymeshlab, then VTK's readers, in the process).

=============================  ======================================  ==============================================
case                           outcome before                          outcome after (MeshError or ValidationError)
=============================  ======================================  ==============================================
ply_cut_at_half                SIGSEGV (VTK's PLY reader)              ends in its face element, at row 375 of 10000
ply_cut_in_header              SIGABRT (free(): invalid pointer)       not a PLY file: no header from 'ply' to ...
ply_claims_1e9_vertices        SIGABRT                                 too short for its 1000000000 vertex rows
ply_face_index_99999999        SIGSEGV                                 pymeshlab: Bad vertex index in face
ply_face_of_0_vertices         SIGSEGV                                 PLY face 5459 has 0 vertices
ply_ascii_cut                  a mesh, one face made up                PLY face row 2 has 1 values, its properties 4
ply_face_of_2_vertices_ascii   a mesh, the face made a triangle        PLY face 1 has 2 vertices
ply_face_of_2_vertices_binary  a mesh, the face made a triangle        PLY face 1 has 2 vertices
obj_face_index_99999999        SIGSEGV (pymeshlab)                     the reader crashed (SIGSEGV) on it
off_face_of_200_vertices       SIGSEGV (pymeshlab)                     the reader crashed (SIGSEGV) on it
stl_binary_cut_at_99_percent   a mesh, its last triangles made up      a binary STL file of 10000 triangles has ...
vtk_binary_cut_at_75_percent   11880 polygon corners outside 0..5001   VTK's reader says 'Error reading binary data!'
vtk_offsets_decreasing         a mesh of 2 cells from offsets 0 3 2    polys: cell offsets must rise from 0 to 6
vtk_garbage                    cannot read (both readers named)        cannot read mesh file ...: RuntimeError ...
vtp_cut_at_half                "no polygons to shade (0 points)"       VTK's reader says 'Error parsing XML ...'
mesh_is_a_directory            "does not exist"                        is a directory, not a regular file
mesh_is_dev_zero               "does not exist"                        is a character device, not a regular file
mesh_is_a_fifo                 "does not exist"                        is a FIFO (named pipe), not a regular file
mesh_over_the_size_limit       (not run: VTK would read 4 GiB)         is 4294967297 bytes (4 GiB), over the limit
scene_is_dev_zero              MemoryError (at a 1.5 GB ulimit)        is a character device, not a regular file
scene_is_a_fifo                blocks forever (timeout)                is a FIFO (named pipe), not a regular file
scene_over_the_size_limit      reads it all, then "not valid TOML"     is 16777217 bytes (16 MiB), over the limit
scene_nested_100000_deep       RecursionError                          nests arrays or tables too deeply to parse
scene_path_traversal           no file content shown ("no polygons")   no file content shown ("not a PLY file")
=============================  ======================================  ==============================================
"""

from __future__ import annotations

import json
import os
import re
import struct
import subprocess
import sys
from pathlib import Path

import pytest

import shadekit as sk
from shadekit.mesh_files import MAX_MESH_FILE_BYTES, MAX_SCENE_FILE_BYTES

BUNNY = sk.DATA_DIR / "bunny.ply"

_CHILD = r"""
import json, resource, sys
resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
import shadekit as sk
for line in sys.stdin:
    call, path = json.loads(line)
    print("START", flush=True)
    try:
        result = getattr(sk, call)(path)
        outcome = ["ok", f"{result.n_points} points, {result.n_cells} cells" if call == "read_mesh" else "scene"]
    except sk.ShadekitError as err:
        outcome = [type(err).__name__, str(err)]
    except BaseException as err:
        outcome = ["unexpected " + type(err).__name__, str(err)[:500]]
    print("END", json.dumps(outcome), flush=True)
"""


def read_in_children(calls: list[tuple[str, Path]], timeout: float = 120.0) -> list[tuple[str, str]]:
    """Run ``shadekit.CALL(path)`` for each ``(CALL, path)`` in child processes, as few as possible.

    Returns ``(kind, message)`` per call: ``("ok", summary)``, the ShadekitError's class name
    and message, ``("unexpected X", message)`` for any other exception, or
    ``("died", "signal N" / "status N" / "timeout")`` when the child died in that call (the
    next child then goes on with the calls after it).
    """
    outcomes: list[tuple[str, str]] = []
    while len(outcomes) < len(calls):
        todo = calls[len(outcomes) :]
        lines = "".join(json.dumps([call, str(path)]) + "\n" for call, path in todo)
        try:
            done = subprocess.run(
                [sys.executable, "-c", _CHILD],
                input=lines,
                capture_output=True,
                text=True,
                timeout=timeout + 10 * len(todo),
            )
            stdout, death = (
                done.stdout,
                (f"signal {-done.returncode}" if done.returncode < 0 else f"status {done.returncode}"),
            )
        except subprocess.TimeoutExpired as err:
            stdout, death = (err.stdout or b"").decode(), "timeout"
        results = [json.loads(line[4:]) for line in stdout.splitlines() if line.startswith("END ")]
        outcomes += [tuple(r) for r in results]
        if len(outcomes) < len(calls):
            outcomes.append(("died", death))
    return outcomes


# -- the cases: each writes its file into `tmp` and returns the call and path ----------------------


def _ply_binary(tmp: Path, faces: bytes, n_faces: int, name: str) -> tuple[str, Path]:
    header = (
        "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        f"property float z\nelement face {n_faces}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    path = tmp / name
    path.write_bytes(header.encode() + struct.pack("<12f", 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0) + faces)
    return "read_mesh", path


def _write(tmp: Path, name: str, data: bytes | str, call: str = "read_mesh") -> tuple[str, Path]:
    path = tmp / name
    path.write_bytes(data.encode() if isinstance(data, str) else data)
    return call, path


def _bunny_as(tmp: Path, name: str, fraction: float, **save) -> tuple[str, Path]:
    import pyvista as pv

    whole = tmp / f"whole-{name}"
    if whole.suffix == ".stl":
        import pymeshlab

        ms = pymeshlab.MeshSet()
        ms.load_new_mesh(str(BUNNY))
        ms.save_current_mesh(str(whole))
    else:
        pv.read(BUNNY).save(whole, **save)
    data = whole.read_bytes()
    return _write(tmp, name, data[: int(len(data) * fraction)])


def _vtk_offsets_decreasing(tmp: Path) -> tuple[str, Path]:
    text = (
        "# vtk DataFile Version 5.1\nx\nASCII\nDATASET POLYDATA\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 1 1 0\n"
        "POLYGONS 3 6\nOFFSETS vtktypeint64\n0 3 2\nCONNECTIVITY vtktypeint64\n0 1 2 1 3 2\n"
    )
    return _write(tmp, "offsets.vtk", text)


def _fifo(tmp: Path, call: str) -> tuple[str, Path]:
    path = tmp / ("fifo.toml" if call == "read_scene" else "fifo.ply")
    os.mkfifo(path)
    return call, path


def _sparse(tmp: Path, name: str, size: int, call: str) -> tuple[str, Path]:
    path = tmp / name
    with open(path, "wb") as handle:
        handle.truncate(size)
    return call, path


def _face_count_flipped(tmp: Path) -> tuple[str, Path]:
    data = bytearray(BUNNY.read_bytes())
    header = data.index(b"end_header\n") + len(b"end_header\n")
    data[header + 5002 * 24 + 5459 * 13] = 0  # the list size of face 5459 (rows: uchar + 3 int32)
    return _write(tmp, "flipped.ply", bytes(data))


def _traversal(tmp: Path) -> tuple[str, Path]:
    (tmp / "secret.ply").write_text("TOPSECRET-LINE-1\nTOPSECRET-LINE-2\n")
    (tmp / "scenes").mkdir()
    return _write(tmp / "scenes", "scene.toml", '[[mesh]]\nfile = "../secret.ply"\n', "read_scene")


_PLY_ASCII = (
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n{}\n3 1 3 2\n"
)

CASES = {
    "ply_cut_at_half": (
        lambda t: _write(t, "half.ply", BUNNY.read_bytes()[:125126]),
        "MeshError",
        r"cannot read mesh file .*half\.ply.*ends in its face element, at row 375",
    ),
    "ply_cut_in_header": (
        lambda t: _write(t, "header.ply", BUNNY.read_bytes()[:150]),
        "MeshError",
        r"not a PLY file: no header from 'ply' to 'end_header'",
    ),
    "ply_claims_1e9_vertices": (
        lambda t: _write(
            t, "1e9.ply", BUNNY.read_bytes().replace(b"element vertex 5002", b"element vertex 1000000000")
        ),
        "MeshError",
        r"too short for its 1000000000 vertex rows",
    ),
    "ply_face_index_99999999": (
        lambda t: _ply_binary(t, struct.pack("<B3i", 3, 0, 1, 99999999), 1, "idx.ply"),
        "MeshError",
        r"cannot read mesh file .*idx\.ply.*Bad vertex index",
    ),
    "ply_face_of_0_vertices": (_face_count_flipped, "MeshError", r"PLY face 5459 has 0 vertices"),
    "ply_ascii_cut": (
        lambda t: _write(t, "cut.ply", _PLY_ASCII.format("3 1 3 2")[:-6]),
        "MeshError",
        r"PLY face row 2 has 1 values, its properties 4",
    ),
    "ply_face_of_2_vertices_ascii": (
        lambda t: _write(t, "two.ply", _PLY_ASCII.format("2 1 3")),
        "MeshError",
        r"PLY face 1 has 2 vertices; a polygon needs at least 3",
    ),
    "ply_face_of_2_vertices_binary": (
        lambda t: _ply_binary(
            t,
            struct.pack("<B3i", 3, 0, 1, 2) + struct.pack("<B2i", 2, 1, 3) + struct.pack("<B3i", 3, 1, 3, 2),
            3,
            "two.ply",
        ),
        "MeshError",
        r"PLY face 1 has 2 vertices",
    ),
    "obj_face_index_99999999": (
        lambda t: _write(t, "idx.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999\n"),
        "MeshError",
        r"idx\.obj.*the reader crashed \(SIGSEGV\) on it",
    ),
    "off_face_of_200_vertices": (
        lambda t: _write(t, "big.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n"),
        "MeshError",
        r"big\.off.*the reader crashed \(SIGSEGV\)",
    ),
    "stl_binary_cut_at_99_percent": (
        lambda t: _bunny_as(t, "cut.stl", 0.99),
        "MeshError",
        r"a binary STL file of 10000 triangles has 500084 bytes, this one 495083",
    ),
    "vtk_binary_cut_at_75_percent": (
        lambda t: _bunny_as(t, "cut.vtk", 0.75),
        "MeshError",
        r"VTK's reader says 'Error reading binary data!'",
    ),
    "vtk_offsets_decreasing": (_vtk_offsets_decreasing, "MeshError", r"polys: cell offsets must rise from 0 to 6"),
    "vtk_garbage": (
        lambda t: _write(t, "garbage.vtk", b"\x00\x01 not a mesh\n" * 10),
        "MeshError",
        r"cannot read mesh file .*garbage\.vtk': RuntimeError: File reader failed",
    ),
    "vtp_cut_at_half": (
        lambda t: _bunny_as(t, "cut.vtp", 0.5),
        "MeshError",
        r"cannot read mesh file .*VTK's reader says 'Error parsing XML",
    ),
    "mesh_is_a_directory": (lambda t: ("read_mesh", t), "MeshError", r"is a directory, not a regular file"),
    "mesh_is_dev_zero": (
        lambda t: ("read_mesh", Path("/dev/zero")),
        "MeshError",
        r"'/dev/zero' is a character device, not a regular file",
    ),
    "mesh_is_a_fifo": (lambda t: _fifo(t, "read_mesh"), "MeshError", r"is a FIFO \(named pipe\), not a regular file"),
    "mesh_over_the_size_limit": (
        lambda t: _sparse(t, "huge.ply", MAX_MESH_FILE_BYTES + 1, "read_mesh"),
        "MeshError",
        rf"is {MAX_MESH_FILE_BYTES + 1} bytes \(4 GiB\), over shadekit's limit "
        rf"of {MAX_MESH_FILE_BYTES} bytes",
    ),
    "scene_is_dev_zero": (
        lambda t: ("read_scene", Path("/dev/zero")),
        "ValidationError",
        r"scene file '/dev/zero' is a character device",
    ),
    "scene_is_a_fifo": (lambda t: _fifo(t, "read_scene"), "ValidationError", r"is a FIFO \(named pipe\)"),
    "scene_over_the_size_limit": (
        lambda t: _sparse(t, "huge.toml", MAX_SCENE_FILE_BYTES + 1, "read_scene"),
        "ValidationError",
        r"\(16 MiB\), over shadekit's limit of 16777216 bytes",
    ),
    "scene_nested_100000_deep": (
        lambda t: _write(t, "deep.toml", "a = " + "[" * 100_000 + "]" * 100_000, "read_scene"),
        "ValidationError",
        r"nests arrays or tables too deep",
    ),
    "scene_path_traversal": (_traversal, "MeshError", r"mesh\[0\] file = '\.\./secret\.ply': cannot read mesh file"),
}


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory) -> dict[str, tuple[str, str]]:
    """Every case's outcome, read in child processes all at once."""
    calls = {}
    for name, (make, _, _) in CASES.items():
        folder = tmp_path_factory.mktemp(name)
        calls[name] = make(folder)
    return dict(zip(calls, read_in_children(list(calls.values()))))


@pytest.mark.parametrize("case", list(CASES))
def test_hostile_file_gives_a_clear_error(outcomes, case):
    _, error, message = CASES[case]
    kind, text = outcomes[case]
    assert kind == error, f"{case}: {kind}: {text}"
    assert re.search(message, text), text
    assert "TOPSECRET" not in text
