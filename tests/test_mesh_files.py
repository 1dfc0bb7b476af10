"""The cache of mesh files read before: the same bytes start no reader child; refused files never enter it."""

from __future__ import annotations

import shutil
import sys

import numpy as np
import pytest

import shadekit as sk
from shadekit import mesh_files


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SHADEKIT_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache" / "meshes"


class _Children:
    """Counts the processes this interpreter starts (Python's audit events, no patching)."""

    def __init__(self) -> None:
        self.started = 0
        self.active = True
        sys.addaudithook(self._hook)

    def _hook(self, event: str, args: tuple) -> None:
        if self.active and event == "subprocess.Popen":
            self.started += 1


@pytest.fixture(scope="module")
def children():
    counter = _Children()
    yield counter
    counter.active = False  # audit hooks cannot be removed


def test_a_file_read_again_starts_no_child_and_gives_the_same_mesh(tmp_path, cache, children):
    path = tmp_path / "bunny.ply"
    shutil.copyfile(sk.DATA_DIR / "bunny.ply", path)
    before = children.started
    first = sk.read_mesh(path)
    assert children.started == before + 1 and len(list(cache.glob("*.npz"))) == 1
    again = sk.read_mesh(path)
    assert children.started == before + 1
    assert np.array_equal(again.points, first.points) and np.array_equal(again.faces, first.faces)
    assert set(again.point_data) == set(first.point_data)


def test_a_shipped_mesh_is_read_in_this_process_as_a_child_reads_a_copy_of_it(tmp_path, cache, children):
    before = children.started
    shipped = sk.read_mesh(sk.DATA_DIR / "bunny.ply")
    assert children.started == before and not list(cache.glob("*.npz"))  # no child, nothing remembered
    path = tmp_path / "bunny.ply"
    shutil.copyfile(sk.DATA_DIR / "bunny.ply", path)
    copy = sk.read_mesh(path)
    assert children.started == before + 1
    assert np.array_equal(shipped.points, copy.points) and np.array_equal(shipped.faces, copy.faces)
    assert shipped.points.dtype == copy.points.dtype and set(shipped.point_data) == set(copy.point_data)
    assert all(np.array_equal(shipped.point_data[k], copy.point_data[k]) for k in copy.point_data)


def test_a_file_of_the_data_folder_that_is_no_mesh_is_refused_as_a_child_refuses_it(tmp_path, cache):
    """Read in this process, the shipped scene file gives the MeshError and the reason the child would give."""
    copy = tmp_path / "default_scene.toml"
    shutil.copyfile(sk.DATA_DIR / "default_scene.toml", copy)
    messages = []
    for path in (sk.DATA_DIR / "default_scene.toml", copy):
        with pytest.raises(sk.MeshError, match="cannot read mesh file .*pymeshlab does not know its format") as err:
            sk.read_mesh(path)
        messages.append(str(err.value).replace(str(path), "PATH"))
    assert messages[0] == messages[1] and not list(cache.glob("*.npz"))  # a refused file is never remembered


def test_changed_bytes_or_another_suffix_are_read_again(tmp_path, cache, children):
    path = tmp_path / "bunny.ply"
    shutil.copyfile(sk.DATA_DIR / "bunny.ply", path)
    sk.read_mesh(path)
    before = children.started
    other = tmp_path / "bunny.PLY"  # the same bytes under another suffix: the reader may choose otherwise
    shutil.copyfile(path, other)
    sk.read_mesh(other)
    with open(path, "ab") as f:
        f.write(b"\n")  # another file now (PLY ignores trailing bytes)
    sk.read_mesh(path)
    assert children.started == before + 2 and len(list(cache.glob("*.npz"))) == 3


def test_a_refused_file_never_enters_the_cache(tmp_path, cache):
    path = tmp_path / "bad.ply"
    path.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n")
    for _ in range(2):  # refused both times: nothing remembered between
        with pytest.raises(sk.MeshError, match="cannot read mesh file"):
            sk.read_mesh(path)
    assert not list(cache.glob("*.npz"))


def test_a_damaged_entry_is_a_miss_and_is_written_anew(tmp_path, cache, children):
    path = tmp_path / "bunny.ply"
    shutil.copyfile(sk.DATA_DIR / "bunny.ply", path)
    sk.read_mesh(path)
    (entry,) = cache.glob("*.npz")
    good = entry.read_bytes()
    for damage in (good[: len(good) // 2], good[:100] + bytes(200) + good[300:], b"garbage"):
        entry.write_bytes(damage)
        before = children.started
        assert sk.read_mesh(path).n_cells == 10000
        assert children.started == before + 1 and entry.read_bytes() == good


def test_the_cache_keeps_at_most_its_limit(tmp_path, cache, monkeypatch):
    monkeypatch.setattr(mesh_files, "MAX_CACHED_MESHES", 2)
    for k in range(3):
        path = tmp_path / f"tri{k}.ply"
        path.write_text(
            f"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            f"property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
            f"0 0 {k}\n1 0 0\n0 1 0\n3 0 1 2\n"
        )
        sk.read_mesh(path)
    assert len(list(cache.glob("*.npz"))) == 2
