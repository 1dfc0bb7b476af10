"""Writing output files: paths checked before the work, files and folders written atomically (not public API)."""

from __future__ import annotations

import errno
import glob
import os
import re
import secrets
import shutil
import stat
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from .errors import ValidationError

T = TypeVar("T")


def png_path(path: Any, what: str) -> Path:
    """``path`` as a :class:`~pathlib.Path` that ends in ``.png`` and whose folder exists.

    ``what`` names the writer in the error message ("save_image", "a gallery figure").

    >>> png_path("out.png", "save_image").name
    'out.png'
    """
    target = Path(path)
    if target.suffix.lower() != ".png":
        raise ValidationError(f"{what} writes PNG files; the path must end in .png, got {str(path)!r}")
    if not target.parent.is_dir():
        raise ValidationError(f"the folder of {str(path)!r} does not exist")
    return target


def write_atomic(path: Any, data: bytes | bytearray | memoryview) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename.

    A reader never sees a half-written file, and a failure leaves no temporary file behind.
    The file gets mode 0o666 less the umask, as :func:`open` would give it.

    >>> import pathlib, tempfile
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "a.txt"
    >>> write_atomic(target, b"hello"); target.read_bytes()
    b'hello'
    """
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise TypeError(f"write_atomic writes bytes, got {type(data).__name__}")
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}-{secrets.token_hex(4)}.tmp")
    try:
        with open(tmp, "xb") as handle:
            handle.write(data)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


#: How a folder being written (``.tmp``) or being replaced (``.old``) is named beside its target.
_STAGING = re.compile(r"^\.(?P<name>.+)\.shadekit-(?P<pid>\d+)-[0-9a-f]+\.(?:tmp|old)$")


def _staging_name(target: Path, suffix: str) -> Path:
    return target.with_name(f".{target.name}.shadekit-{os.getpid()}-{secrets.token_hex(4)}.{suffix}")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def _present_folder(target: Path, shown: str, owned: Callable[[str], bool]) -> os.stat_result | None:
    """The status of ``target`` once checked that it is a folder that may be replaced; None where it is absent.

    Another save may replace the folder while it is checked (:func:`replace_folder` moves
    the earlier folder away and the new one in): the checks are made again until the folder
    stays the same one through them, so that a folder gone for an instant is not
    reported read-only. A folder replaced through 100 checks in a row counts as absent
    (:func:`replace_folder` checks its files again before it replaces it).
    """
    for _ in range(100):
        try:
            before = target.stat()
        except (FileNotFoundError, NotADirectoryError):  # absent, or a parent is a file (refused below)
            return None
        if not stat.S_ISDIR(before.st_mode):
            raise ValidationError(f"{shown} is not a folder")
        try:
            writable = os.access(target, os.W_OK | os.X_OK) and before.st_mode & 0o222
            foreign = sorted(p.name + ("/" if p.is_dir() else "") for p in target.iterdir() if not owned(p.name))
            after = target.stat()
        except FileNotFoundError:
            continue
        if (after.st_dev, after.st_ino) != (before.st_dev, before.st_ino):
            continue
        if not writable:
            raise ValidationError(
                f"{shown} is read-only (mode {stat.filemode(before.st_mode)}): give a writable folder"
            )
        if foreign:
            listed = ", ".join(foreign[:5]) + (f" and {len(foreign) - 5} more" if len(foreign) > 5 else "")
            raise ValidationError(
                f"{shown} holds files shadekit did not write ({listed}); shadekit replaces its output folder "
                f"as a whole, so give an empty or new folder"
            )
        return before
    return None  # pragma: no cover - replaced by other saves through 100 checks in a row


def output_folder(path: Any, what: str, owned: Callable[[str], bool]) -> Path:
    """Check, before any work, that ``path`` can become an output folder that :func:`replace_folder` writes.

    The folder may be missing (its parents are created) or hold only files for which
    ``owned(name)`` is true (an earlier run's outputs, replaced as a whole); it must not
    be write-protected (no write bit, even for root, or on a read-only file system), and
    its parent must take the new folder written beside it. ``what`` names the folder in
    messages (``"--out"``, ``"the report folder"``). Returns the resolved path.

    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp()) / "out"
    >>> output_folder(folder, "the report folder", lambda name: False) == folder.resolve()
    True
    """
    target = Path(path).expanduser().resolve()
    shown = f"{what} {str(path)!r}"
    present = _present_folder(target, shown, owned)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ValidationError(f"{shown} cannot be created as a folder: {err.strerror or err}") from None
    parent = target.parent
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValidationError(
            f"{shown}: its parent folder {str(parent)!r} is read-only, and shadekit writes the "
            f"new folder beside it before moving it into place"
        )
    if present is not None and present.st_dev != parent.stat().st_dev:
        raise ValidationError(
            f"{shown} is a mount point: shadekit writes a new folder beside it and moves it "
            f"into place; give a folder inside it, such as {str(target / 'shadekit-out')!r}"
        )
    return target


def replace_folder(target: Path, write: Callable[[Path], T], owned: Callable[[str], bool]) -> T:
    """Write a folder as one unit: ``write(tmp)`` fills a new folder beside ``target``, which then replaces it.

    At every moment ``target`` is either the complete earlier folder, absent (for the
    instant between two renames), or the complete new one: a failure or an interrupt
    inside ``write`` leaves the earlier folder as it was (an ``OSError`` of ``write``
    is raised again naming ``target``). Two processes replacing the
    same folder at once each put a complete folder in place; the last one stays.
    Folders left beside ``target`` by a process that was killed are removed. The
    earlier folder must hold only files for which ``owned(name)`` is true (checked
    again here, just before it is replaced). Returns what ``write`` returns.

    >>> import pathlib, tempfile
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "out"
    >>> replace_folder(target, lambda tmp: (tmp / "a.txt").write_bytes(b"new"), lambda name: True)
    3
    >>> sorted(p.name for p in target.iterdir())
    ['a.txt']
    """
    for stale in target.parent.glob(f".{glob.escape(target.name)}.shadekit-*"):
        found = _STAGING.match(stale.name)
        if found and found["name"] == target.name and not _alive(int(found["pid"])):
            shutil.rmtree(stale, ignore_errors=True)
    tmp = _staging_name(target, "tmp")
    os.mkdir(tmp)
    replaced: list[Path] = []
    try:
        try:
            result = write(tmp)
            try:  # the new folder keeps the earlier one's permissions
                os.chmod(tmp, stat.S_IMODE(target.stat().st_mode))
            except FileNotFoundError:  # no earlier folder, or another save is replacing it
                pass
        except OSError as err:  # name the folder, not the hidden one being written
            raise OSError(f"cannot write {str(target)!r}: {err.strerror or err}") from err
        for _ in range(100):  # another process may put its folder in place between our two renames
            try:
                os.rename(tmp, target)  # atomic where target is absent or an empty folder
                break
            except OSError as err:
                if err.errno not in (errno.ENOTEMPTY, errno.EEXIST):
                    raise
            try:
                foreign = [p.name for p in target.iterdir() if not owned(p.name)]
            except FileNotFoundError:
                continue
            if foreign:
                raise ValidationError(f"{str(target)!r} now holds files shadekit did not write ({', '.join(foreign)})")
            old = _staging_name(target, "old")
            try:
                os.rename(target, old)
            except FileNotFoundError:
                continue
            replaced.append(old)
        else:  # pragma: no cover - 100 lost races in a row
            raise OSError(errno.EBUSY, f"{str(target)!r} is being replaced by other processes")
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        if replaced and not target.exists():  # put the earlier folder back
            os.rename(replaced.pop(), target)
        raise
    finally:
        for old in replaced:
            shutil.rmtree(old, ignore_errors=True)
    return result
