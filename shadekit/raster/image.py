"""Images to 8 bits and to PNG files."""

from __future__ import annotations

import os
import secrets
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ValidationError


def to_uint8(image: Any) -> np.ndarray:
    """An ``(H, W, 3|4)`` image as 8-bit levels, as the framebuffer stores it.

    Floats in [0, 1] round to the nearest of 256 levels (OpenGL's conversion to an
    8-bit normalized colour); uint8 images pass through unchanged.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> sk.to_uint8(np.array([[[0.0, 0.5, 1.0]]])).tolist()
    [[[0, 128, 255]]]
    """
    arr = np.asarray(image)
    if arr.ndim != 3 or arr.shape[2] not in (3, 4) or arr.shape[0] == 0 or arr.shape[1] == 0:
        raise ValidationError(f"an image must have shape (H, W, 3) or (H, W, 4) with H, W > 0, got shape {arr.shape}")
    if arr.dtype == np.uint8:
        return arr
    if arr.dtype == np.bool_ or not np.issubdtype(arr.dtype, np.floating):
        raise ValidationError(f"an image must hold floats in [0, 1] or uint8 levels, got dtype {arr.dtype}")
    if not np.all(np.isfinite(arr)):
        raise ValidationError("an image must be finite (no NaN or inf)")
    low, high = float(arr.min()), float(arr.max())
    if low < 0.0 or high > 1.0:
        raise ValidationError(f"a float image must hold values in [0, 1], got values in [{low:.6g}, {high:.6g}]")
    return np.rint(np.asarray(arr, dtype=np.float64) * 255.0).astype(np.uint8)


def save_image(path: str | os.PathLike, image: Any) -> Path:
    """Write an image as a PNG file, atomically (never a half-written file).

    Parameters
    ----------
    path : str or path-like
        Where to write; must end in ``.png`` and its folder must exist.
    image : (H, W, 3) or (H, W, 4) array
        Floats in [0, 1] (as :func:`shadekit.render` returns) or uint8 levels.

    Returns
    -------
    pathlib.Path
        The path written.

    Examples
    --------
    >>> import numpy as np, pathlib, tempfile, shadekit as sk
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "grey.png"
    >>> sk.save_image(out, np.full((4, 6, 3), 0.5)).name
    'grey.png'
    """
    from PIL import Image

    target = Path(path)
    if target.suffix.lower() != ".png":
        raise ValidationError(f"save_image writes PNG files; the path must end in .png, got {str(path)!r}")
    if not target.parent.is_dir():
        raise ValidationError(f"the folder of {str(path)!r} does not exist")
    levels = np.ascontiguousarray(to_uint8(image))
    # a new file beside the target (mode 0o666 less the umask, as open() would), then an atomic rename
    tmp = target.parent / f".{target.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp"
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as handle:
            Image.fromarray(levels).save(handle, format="PNG")
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return target
