"""Images to PNG files."""

from __future__ import annotations

import os
import secrets
from pathlib import Path
from typing import Any

import numpy as np

from ..colors import rgb_to_uint8
from ..errors import ValidationError


def _levels(image: Any) -> np.ndarray:
    """An image as 8-bit levels: uint8 as given, floats in [0, 1] rounded as VTK rounds colours."""
    arr = np.asarray(image)
    if arr.ndim != 3 or arr.shape[2] not in (3, 4) or arr.shape[0] == 0 or arr.shape[1] == 0:
        raise ValidationError(f"an image must have shape (H, W, 3) or (H, W, 4) with H, W > 0, got shape {arr.shape}")
    if arr.dtype == np.uint8:
        return arr
    if arr.shape[2] != 3 or arr.dtype == np.bool_ or not np.issubdtype(arr.dtype, np.floating):
        raise ValidationError(
            f"an image must be (H, W, 3) floats in [0, 1] or (H, W, 3|4) uint8 levels, got {arr.dtype} {arr.shape}"
        )
    return rgb_to_uint8(arr.reshape(-1, 3)).reshape(arr.shape)


def save_image(path: str | os.PathLike, image: Any) -> Path:
    """Write an image as a PNG file, atomically (never a half-written file).

    Parameters
    ----------
    path : str or path-like
        Where to write; must end in ``.png`` and its folder must exist.
    image : (H, W, 3) floats in [0, 1] or (H, W, 3 or 4) uint8
        As :func:`shadekit.render` or ``Plotter.screenshot`` return it. Floats become
        8-bit levels as VTK rounds colours (:func:`shadekit.rgb_to_uint8`).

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
    levels = np.ascontiguousarray(_levels(image))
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
