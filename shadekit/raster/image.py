"""Images to PNG files."""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import Any

import numpy as np

from .._files import png_path, write_atomic
from ..colors import image_to_uint8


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

    target = png_path(path, "save_image")
    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image_to_uint8(image))).save(buffer, format="PNG")
    write_atomic(target, buffer.getvalue())
    return target
