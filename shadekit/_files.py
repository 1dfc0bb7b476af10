"""Writing output files: PNG paths checked before the work, bytes written atomically (not public API)."""

from __future__ import annotations

import os
import secrets
from pathlib import Path
from typing import Any

from .errors import ValidationError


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


def write_atomic(path: Any, data: bytes) -> None:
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
