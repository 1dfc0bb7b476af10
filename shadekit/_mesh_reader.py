"""The child process that reads one mesh file for :func:`shadekit.read_mesh` (not public API).

pymeshlab's and VTK's readers can crash the interpreter on a corrupt file (a segfault in
pymeshlab on a byte-flipped PLY, OBJ or OFF; VTK's PLY reader on any truncated PLY), so
:mod:`shadekit.mesh_files` runs this script in its own process::

    python -P _mesh_reader.py MESH OUT.npz

It imports neither shadekit nor numba (it starts in about half a second) and

* exits 0 after writing the mesh's polygons to ``OUT.npz`` (``points``, then ``KIND_offsets``
  and ``KIND_connectivity`` for the verts, lines, polys and strips present, and ``point:NAME``
  and ``cell:NAME`` for its numeric data arrays);
* exits 3 with the reason on stdout when a reader refuses the file: pymeshlab's own message
  for the formats pymeshlab reads (VTK's readers never see those files), VTK's error
  messages for the others (``.vtk``, ``.vtp``, ``.vtu``, ...), or a check of this script:
  a PLY face with fewer than 3 vertices, a PLY element that the file is too short to hold,
  cell offsets that decrease or point ids outside the mesh;
* dies by a signal when a reader crashes, which only this process sees.

Its address space is limited to :data:`MEMORY_BASE` plus :data:`MEMORY_PER_FILE_BYTE` times
the file size, so that a header that claims billions of elements fails here with a
``MemoryError`` instead of taking the machine's memory.
"""

from __future__ import annotations

import os
import re
import struct
import sys
from typing import Any

import numpy as np

#: The child's address space: this many bytes, plus MEMORY_PER_FILE_BYTE per byte of the file.
MEMORY_BASE = 4 << 30
#: Address space allowed per byte of the file (a mesh in memory takes a few times its file).
MEMORY_PER_FILE_BYTE = 64
#: Exit status of a file refused with a reason on stdout.
REFUSED = 3

_PLY_TYPES = {
    "char": "i1",
    "int8": "i1",
    "uchar": "u1",
    "uint8": "u1",
    "short": "i2",
    "int16": "i2",
    "ushort": "u2",
    "uint16": "u2",
    "int": "i4",
    "int32": "i4",
    "uint": "u4",
    "uint32": "u4",
    "float": "f4",
    "float32": "f4",
    "double": "f8",
    "float64": "f8",
}


class Refused(Exception):
    """The file is not a mesh shadekit can use; the message says why."""


#: What :func:`read` raises on a file it refuses: :class:`Refused`, or a reader's own error.
REFUSALS = (Refused, MemoryError, ValueError, OSError, RuntimeError)


def reason(err: BaseException) -> str:
    """One line that says why a file was refused (one of :data:`REFUSALS`)."""
    text = " ".join(str(err).split())
    return text if isinstance(err, Refused) else f"{type(err).__name__}: {text}"[:500]


def check_cells(kind: str, offsets: np.ndarray, connectivity: np.ndarray, n_points: int) -> None:
    """Refuse VTK cell arrays whose offsets are not 0, ..., len(connectivity) in order or whose ids are not points.

    >>> check_cells("polys", np.array([0, 3, 2]), np.array([0, 1, 2]), 3)
    Traceback (most recent call last):
    ...
    shadekit._mesh_reader.Refused: polys: cell offsets must rise from 0 to 3 (the number of ids), got 0 ... 2, 1 down
    """
    if offsets.size == 0:
        return
    steps = np.diff(offsets)
    if offsets[0] != 0 or offsets[-1] != connectivity.size or (steps < 0).any():
        raise Refused(
            f"{kind}: cell offsets must rise from 0 to {connectivity.size} (the number of ids), got "
            f"{offsets[0]} ... {offsets[-1]}, {int(np.count_nonzero(steps < 0))} down"
        )
    bad = np.count_nonzero((connectivity < 0) | (connectivity >= n_points))
    if bad:
        raise Refused(f"{kind}: {bad} of {connectivity.size} cell corners name point ids outside 0..{n_points - 1}")


def check_ply(data: bytes) -> None:
    """Refuse a PLY file whose header does not parse, that is too short for its elements, or with faces of < 3 vertices.

    pymeshlab reads a face of 2 vertices as a triangle (with a third vertex from elsewhere).

    >>> check_ply(b"ply\\nformat ascii 1.0\\nelement face 1\\nproperty list uchar int vertex_indices\\n"
    ...           b"end_header\\n2 0 1\\n")
    Traceback (most recent call last):
    ...
    shadekit._mesh_reader.Refused: PLY face 0 has 2 vertices; a polygon needs at least 3
    """
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise Refused("not a PLY file: no header from 'ply' to 'end_header'")
    body = end + len(b"end_header") + (2 if data[end + 10 : end + 12] == b"\r\n" else 1)
    fmt: str | None = None
    elements: list[Any] = []
    for line in data[:end].decode("ascii", "replace").splitlines()[1:]:
        words = line.split()
        if words[:1] == ["format"] and len(words) == 3:
            fmt = words[1]
        elif words[:1] == ["element"] and len(words) == 3 and words[2].isdigit():
            elements.append((words[1], int(words[2]), []))
        elif words[:1] == ["property"] and elements and _ply_property(words[1:]) is not None:
            elements[-1][2].append(_ply_property(words[1:]))
        elif words[:1] not in (["comment"], ["obj_info"], []):
            raise Refused(f"PLY header line {line.strip()[:80]!r} is not a format, element or property")
    if fmt == "ascii":
        _check_ascii_ply(data[body:].split(b"\n"), elements)
    elif fmt in ("binary_little_endian", "binary_big_endian"):
        _check_binary_ply(data, body, "<" if fmt == "binary_little_endian" else ">", elements)
    else:
        raise Refused(f"PLY format {fmt!r} is not ascii, binary_little_endian or binary_big_endian")


def check_stl(data: bytes) -> None:
    """Refuse a binary STL file whose length is not that of its triangle count (pymeshlab would read zeros).

    An ASCII STL file (it starts with ``solid``) is left to pymeshlab.

    >>> check_stl(bytes(80) + (2).to_bytes(4, "little") + bytes(50))
    Traceback (most recent call last):
    ...
    shadekit._mesh_reader.Refused: a binary STL file of 2 triangles has 184 bytes, this one 134
    """
    if data.lstrip()[:5].lower() == b"solid":
        return
    if len(data) < 84:
        raise Refused(f"a binary STL file has at least 84 bytes, this one {len(data)}")
    count = int.from_bytes(data[80:84], "little")
    if len(data) != 84 + 50 * count:
        raise Refused(f"a binary STL file of {count} triangles has {84 + 50 * count} bytes, this one {len(data)}")


def _ply_property(words: list[str]) -> tuple[str, ...] | None:
    """``("x", "f4")`` for ``float x``, ``("vertex_indices", "u1", "i4")`` for a list, None for an unknown type."""
    if len(words) == 4 and words[0] == "list" and words[1] in _PLY_TYPES and words[2] in _PLY_TYPES:
        return words[3], _PLY_TYPES[words[1]], _PLY_TYPES[words[2]]
    if len(words) == 2 and words[0] in _PLY_TYPES:
        return words[1], _PLY_TYPES[words[0]]
    return None


def _check_face(element: str, row: int, size: int) -> None:
    if element == "face" and size < 3:
        raise Refused(f"PLY face {row} has {size} vertices; a polygon needs at least 3")


def _check_ascii_ply(lines: list[bytes], elements: list) -> None:
    rows = (line for line in lines if line.strip())
    for name, count, props in elements:
        for row in range(count):
            words = next(rows, b"").split()
            if not words:
                raise Refused(f"the PLY file ends in its {name} element, at row {row} of {count}")
            at = 0
            for prop in props:
                if len(prop) == 3:
                    if at >= len(words) or not words[at].isdigit():
                        got = words[at].decode("ascii", "replace") if at < len(words) else "nothing"
                        raise Refused(f"PLY {name} row {row}: a list size must be a count, got {got!r}")
                    size = int(words[at])
                    _check_face(name, row, size)
                    at += 1 + size
                else:
                    at += 1
            if at != len(words):
                raise Refused(f"PLY {name} row {row} has {len(words)} values, its properties {at}")


def _check_binary_ply(data: bytes, pos: int, endian: str, elements: list) -> None:
    for name, count, props in elements:
        lists = [i for i, p in enumerate(props) if len(p) == 3]
        if not lists:  # fixed-size rows: check the length only
            pos += count * sum(np.dtype(p[1]).itemsize for p in props)
            if pos > len(data):
                raise Refused(f"the PLY file is too short for its {count} {name} rows")
            continue
        # The common case: every list as long as in the first row (a triangle mesh), checked at once.
        sizes = _first_list_sizes(data, pos, endian, props)
        if sizes and min(sizes.values()) >= 0:
            fields = []
            for i, p in enumerate(props):
                fields += [(f"p{i}", endian + p[1])] + ([(f"v{i}", endian + p[2], (sizes[i],))] if i in sizes else [])
            uniform = np.dtype(fields)
            if pos + count * uniform.itemsize <= len(data):
                table = np.frombuffer(data, uniform, count, pos)
                if all((table[f"p{i}"] == sizes[i]).all() for i in lists):
                    for i in lists:
                        _check_face(name, 0, sizes[i])
                    pos += count * uniform.itemsize
                    continue
        for row in range(count):  # mixed polygon sizes: row by row
            for p in props:
                pos = _skip_binary(data, pos, endian, p, name, row, count)
    if pos > len(data):
        raise Refused("the PLY file is shorter than its elements")


def _first_list_sizes(data: bytes, pos: int, endian: str, props: list) -> dict[int, int]:
    """The list sizes of the row at ``pos``, by property index ({} if the file ends in that row)."""
    sizes = {}
    for i, p in enumerate(props):
        width = np.dtype(p[1]).itemsize
        if pos + width > len(data):
            return {}
        if len(p) == 3:
            sizes[i] = int(np.frombuffer(data, endian + p[1], 1, pos)[0])
            pos += width + sizes[i] * np.dtype(p[2]).itemsize
        else:
            pos += width
    return sizes


def _skip_binary(data: bytes, pos: int, endian: str, prop: tuple, name: str, row: int, count: int) -> int:
    width = np.dtype(prop[1]).itemsize
    if pos + width > len(data):
        raise Refused(f"the PLY file ends in its {name} element, at row {row} of {count}")
    if len(prop) == 2:
        return pos + width
    size = struct.unpack_from(endian + np.dtype(prop[1]).char, data, pos)[0]
    _check_face(name, row, size)
    if size < 0:
        raise Refused(f"PLY {name} row {row} has a list of {size} values")
    return pos + width + size * np.dtype(prop[2]).itemsize


def read_pymeshlab(path: str) -> dict[str, np.ndarray] | None:
    """The mesh as pymeshlab reads it (faces triangulated, colours as uint8 ``point:RGB``); None: not its format."""
    import pymeshlab

    check = {".ply": check_ply, ".stl": check_stl}.get(os.path.splitext(path)[1].lower())
    if check is not None:
        with open(path, "rb") as handle:
            check(handle.read())
    ms = pymeshlab.MeshSet()
    try:
        ms.load_new_mesh(path)
    except pymeshlab.PyMeshLabException as err:
        if str(err).startswith("Unknown format for load"):
            return None
        raise Refused(" ".join(str(err).split("Error details:")[-1].split())) from None
    m = ms.current_mesh()
    faces = np.asarray(m.face_matrix(), dtype=np.int64)
    arrays = {
        "points": np.asarray(m.vertex_matrix(), dtype=np.float64),
        "polys_offsets": np.arange(0, faces.size + 1, 3, dtype=np.int64),
        "polys_connectivity": faces.ravel(),
    }
    if m.has_vertex_color():
        arrays["point:RGB"] = np.round(np.asarray(m.vertex_color_matrix())[:, :3] * 255).astype(np.uint8)
    return arrays


def read_vtk(path: str) -> dict[str, np.ndarray]:
    """The polygons of the file as ``pyvista.read`` reads it, its cells checked before any VTK filter runs."""
    import pyvista as pv

    with pv.VtkErrorCatcher(send_to_logging=False) as caught:
        try:
            mesh = pv.read(path)
        except (OSError, ValueError) as err:
            raise Refused(f"pymeshlab does not know its format, and pyvista.read says: {err}") from None
    events = caught.error_events + caught.warning_events  # a warning too: "Error reading binary data!"
    if events:
        lines = [line for line in events[0].alert.splitlines() if line.strip()]
        message = re.sub(r"^\w+ \(0x[0-9a-fA-F]+\): ", "", lines[-1].strip() if lines else "")
        more = f" (and {len(events) - 1} more messages)" if len(events) > 1 else ""
        raise Refused(f"VTK's reader says {message[:300]!r}{more}")
    if isinstance(mesh, pv.MultiBlock):
        mesh = mesh.combine()
    if not isinstance(mesh, pv.DataSet):
        raise Refused(f"it holds a {type(mesh).__name__}, not a mesh")
    if isinstance(mesh, pv.UnstructuredGrid):
        check_cells("cells", np.asarray(mesh.offset), np.asarray(mesh.cell_connectivity), mesh.n_points)
    if not isinstance(mesh, pv.PolyData):
        mesh = mesh.extract_surface()
    arrays: dict[str, np.ndarray] = {"points": np.asarray(mesh.points, dtype=np.float64)}
    for kind, cells in (
        ("verts", mesh.GetVerts()),
        ("lines", mesh.GetLines()),
        ("polys", mesh.GetPolys()),
        ("strips", mesh.GetStrips()),
    ):
        offsets = np.asarray(cells.GetOffsetsArray(), dtype=np.int64)
        if offsets.size > 1:
            arrays[f"{kind}_offsets"] = offsets
            arrays[f"{kind}_connectivity"] = np.asarray(cells.GetConnectivityArray(), dtype=np.int64)
    for prefix, data in (("point", mesh.point_data), ("cell", mesh.cell_data)):
        for name in data.keys():
            values = np.asarray(data[name])
            if values.dtype.kind in "biuf":
                arrays[f"{prefix}:{name}"] = values
    return arrays


def read(path: str) -> dict[str, np.ndarray]:
    """Read ``path`` with pymeshlab, or with VTK if pymeshlab does not know its format; check its cells."""
    arrays = read_pymeshlab(path)
    if arrays is None:
        arrays = read_vtk(path)
    for kind in ("verts", "lines", "polys", "strips"):
        if f"{kind}_offsets" in arrays:
            check_cells(kind, arrays[f"{kind}_offsets"], arrays[f"{kind}_connectivity"], len(arrays["points"]))
    return arrays


def _limit_memory(file_bytes: int) -> None:
    try:
        import resource
    except ImportError:  # not on Windows
        return
    limit = MEMORY_BASE + MEMORY_PER_FILE_BYTE * file_bytes
    _soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    if hard != resource.RLIM_INFINITY:  # never above a limit set from outside
        limit = min(limit, hard)
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))


def main(argv: list[str]) -> int:
    """Read ``argv[1]`` into the ``.npz`` file ``argv[2]``; the exit status as described above."""
    path, out = argv[1], argv[2]
    _limit_memory(os.path.getsize(path))
    try:
        arrays = read(path)
    except REFUSALS as err:
        print(reason(err))
        return REFUSED
    np.savez(out, **arrays)  # type: ignore[arg-type]  # numpy's stub types **kwds as allow_pickle
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
