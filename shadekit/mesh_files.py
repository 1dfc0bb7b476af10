"""Opening user files safely: regular files under a size limit, meshes read in a child process.

A scene or mesh path must name a regular file (not a directory, FIFO, device or socket:
``/dev/zero`` would grow without limit, a FIFO block forever) of at most
:data:`MAX_SCENE_FILE_BYTES` or :data:`MAX_MESH_FILE_BYTES`.

pymeshlab's and VTK's mesh readers can crash the interpreter on a corrupt file, so
:func:`read_mesh_file` runs them in a child process (``shadekit/_mesh_reader.py``, about
half a second per file) that hands the arrays back through a temporary ``.npz`` file; a
reader that crashes there or refuses the file gives a :class:`~shadekit.MeshError` here.
The meshes shadekit ships (:data:`SHIPPED_DATA`) come with its code and are read in this
process, by the same reader (a child took 0.34 s of a first ``compare`` on a fresh machine).

A file read once is remembered: the child's ``.npz`` of a file it read without complaint is
kept in ``cache_root() / "meshes"`` (:func:`shadekit._jit.cache_root`), keyed by the SHA-256
of the file's bytes, its suffix and the reader (its source and pymeshlab's and VTK's
versions), so that reading the same file again (a test suite's meshes, a gallery's) starts
no child. Only files of at most :data:`MAX_CACHED_MESH_BYTES`
are kept, only after a read that succeeded and of bytes that did not change during it (a
file that the reader refuses or crashes on never enters the cache), at most
:data:`MAX_CACHED_MESHES` of them; an entry that cannot be read back is a miss.
"""

from __future__ import annotations

import functools
import hashlib
import io
import signal
import stat
import subprocess
import sys
import tempfile
from importlib.metadata import version
from pathlib import Path

import numpy as np
import pyvista as pv

from . import _mesh_reader
from ._files import write_atomic
from ._jit import cache_root
from .errors import MeshError

#: The largest scene file (TOML) that :func:`shadekit.read_scene` reads: 16 MiB.
MAX_SCENE_FILE_BYTES = 16 << 20
#: The largest mesh file that :func:`shadekit.read_mesh` reads: 4 GiB.
MAX_MESH_FILE_BYTES = 4 << 30

#: Mesh files up to this size are remembered once read (hashing a bigger one would cost more than it saves).
MAX_CACHED_MESH_BYTES = 64 << 20
#: The most meshes remembered; the least recently read go first.
MAX_CACHED_MESHES = 64

#: The folder of the meshes and scenes shipped with shadekit (``shadekit.DATA_DIR``).
SHIPPED_DATA = Path(__file__).parent / "data"

_READER = Path(__file__).with_name("_mesh_reader.py")
_KINDS = {
    stat.S_IFDIR: "a directory",
    stat.S_IFIFO: "a FIFO (named pipe)",
    stat.S_IFCHR: "a character device",
    stat.S_IFBLK: "a block device",
    stat.S_IFSOCK: "a socket",
}


def regular_file(path: str | Path, what: str, limit: int, error: type[Exception]) -> Path:
    """``path`` if it names a readable regular file of at most ``limit`` bytes, else ``error`` saying why.

    ``what`` names the file in the message ("scene file", "mesh file").

    Examples
    --------
    >>> regular_file("/dev/zero", "mesh file", MAX_MESH_FILE_BYTES, MeshError)
    Traceback (most recent call last):
    ...
    shadekit.errors.MeshError: mesh file '/dev/zero' is a character device, not a regular file
    """
    path = Path(path)
    try:
        info = path.stat()
    except FileNotFoundError:
        raise error(f"{what} {str(path)!r} does not exist") from None
    except OSError as err:
        raise error(f"cannot read {what} {str(path)!r}: {err.strerror or err}") from None
    if not stat.S_ISREG(info.st_mode):
        kind = _KINDS.get(stat.S_IFMT(info.st_mode), "not a file")
        raise error(f"{what} {str(path)!r} is {kind}, not a regular file")
    if info.st_size > limit:
        raise error(
            f"{what} {str(path)!r} is {info.st_size} bytes ({_gib(info.st_size)}), over shadekit's limit of "
            f"{limit} bytes ({_gib(limit)}) for a {what}"
        )
    try:
        with open(path, "rb"):
            pass
    except OSError as err:
        raise error(f"cannot read {what} {str(path)!r}: {err.strerror or err}") from None
    return path


def _gib(n: int) -> str:
    return f"{n / 2**30:.3g} GiB" if n >= 2**30 else f"{n / 2**20:.3g} MiB"


def read_mesh_file(path: Path) -> pv.PolyData:
    """Read a mesh file (a checked :func:`regular_file`) in a child process into a ``PolyData``.

    The result has the file's points, its verts, lines, polygons and strips (cell offsets
    and point ids checked) and its numeric point and cell data arrays. A file read before
    (the same bytes and suffix) comes from the cache of the module's description, and a
    file of :data:`SHIPPED_DATA` is read in this process: neither starts a child.

    Raises
    ------
    MeshError
        ``cannot read mesh file PATH: REASON``: the reader's own message, or that it crashed.
    """
    if path.resolve().is_relative_to(SHIPPED_DATA.resolve()):
        try:
            return _polydata(_mesh_reader.read(str(path)))
        except _mesh_reader.REFUSALS as err:  # the child's refusal, read here
            raise MeshError(f"cannot read mesh file {str(path)!r}: {_mesh_reader.reason(err)}") from None
    key = _content_key(path)
    arrays = _cached(key) if key is not None else None
    if arrays is None:
        data = _read_in_child(path)
        with np.load(io.BytesIO(data), allow_pickle=False) as npz:
            arrays = dict(npz)
        if key is not None and _content_key(path) == key:  # the bytes the child read are those hashed
            _remember(key, data)
    return _polydata(arrays)


def _polydata(arrays: dict[str, np.ndarray]) -> pv.PolyData:
    """The mesh of the reader's arrays (its ``.npz`` names: ``points``, ``KIND_offsets``, ``point:NAME``...)."""
    mesh = pv.PolyData()
    mesh.points = arrays.pop("points")
    for kind in ("verts", "lines", "polys", "strips"):
        if f"{kind}_offsets" in arrays:
            cells = pv.CellArray.from_arrays(arrays.pop(f"{kind}_offsets"), arrays.pop(f"{kind}_connectivity"))
            setattr(mesh, kind, cells)
    for key_, values in arrays.items():
        prefix, name = key_.split(":", 1)
        (mesh.point_data if prefix == "point" else mesh.cell_data)[name] = values
    return mesh


def _read_in_child(path: Path) -> bytes:
    """The ``.npz`` bytes the reader child writes for ``path``, or a :class:`~shadekit.MeshError`."""
    with tempfile.TemporaryDirectory(prefix="shadekit-mesh-") as tmp:
        out = Path(tmp) / "mesh.npz"
        try:
            done = subprocess.run(
                [sys.executable, "-P", str(_READER), str(path.resolve()), str(out)],
                stdin=subprocess.DEVNULL,
                capture_output=True,
                text=True,
                errors="replace",
            )
        except OSError as err:
            raise MeshError(
                f"cannot read mesh file {str(path)!r}: the reader process ({sys.executable!r}) did not start: {err}"
            ) from None
        if done.returncode != 0 or not out.is_file():
            raise MeshError(f"cannot read mesh file {str(path)!r}: {_reason(done)}")
        return out.read_bytes()


def mesh_cache_dir() -> Path:
    """The folder of the meshes remembered: ``cache_root() / "meshes"``.

    Examples
    --------
    >>> mesh_cache_dir().name
    'meshes'
    """
    return cache_root() / "meshes"


@functools.lru_cache(maxsize=1)
def _reader_version() -> bytes:
    """What the child's output depends on besides the file: its source, and pymeshlab's and VTK's versions."""
    from vtkmodules.vtkCommonCore import vtkVersion

    return hashlib.sha256(
        _READER.read_bytes() + f"\0{version('pymeshlab')}\0{vtkVersion.GetVTKVersion()}".encode()
    ).digest()


def _content_key(path: Path) -> str | None:
    """The cache key of ``path``'s bytes and suffix, or ``None`` for a file too big to remember or unreadable."""
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_CACHED_MESH_BYTES + 1)
    except OSError:
        return None
    if len(data) > MAX_CACHED_MESH_BYTES:
        return None
    return hashlib.sha256(_reader_version() + path.suffix.encode("utf-8", "replace") + b"\0" + data).hexdigest()


def _cached(key: str) -> dict[str, np.ndarray] | None:
    """The arrays remembered under ``key``, or ``None`` (not there, or not readable: a miss, never an error)."""
    entry = mesh_cache_dir() / f"{key}.npz"
    try:
        with np.load(entry, allow_pickle=False) as npz:  # a damaged entry fails its zip checksum here
            arrays = dict(npz)
        entry.touch()  # recently used: pruned last
    except Exception:  # a missing, truncated or overwritten entry: numpy and zipfile raise many kinds
        return None
    return arrays if "points" in arrays else None


def _remember(key: str, data: bytes) -> None:
    """Keep the child's output for ``key`` (best effort: a cache that cannot be written is no error)."""
    folder = mesh_cache_dir()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        write_atomic(folder / f"{key}.npz", data)
        entries = sorted(folder.glob("*.npz"), key=lambda p: p.stat().st_mtime)
        for old in entries[: max(0, len(entries) - MAX_CACHED_MESHES)]:
            old.unlink(missing_ok=True)
    except OSError:
        pass


def _reason(done: subprocess.CompletedProcess) -> str:
    """Why the child failed: its message, or the signal that killed it."""
    if done.returncode < 0:
        try:
            name = signal.Signals(-done.returncode).name
        except ValueError:
            name = f"signal {-done.returncode}"
        return f"the reader crashed ({name}) on it: the file is corrupt, or not in a format shadekit reads"
    lines = (done.stdout.strip() or done.stderr.strip()).splitlines()
    return lines[-1] if lines else f"the reader exited with status {done.returncode}"
