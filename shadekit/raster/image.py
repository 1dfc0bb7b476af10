"""Images to PNG files, converted in bands of rows (no full-size float temporary)."""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import Any

import numpy as np

from .._files import png_path, write_atomic
from .._memory import ensure_memory
from ..colors import image_to_uint8

#: Rows are converted to 8 bits in bands of about this many input bytes.
BAND_BYTES = 2**25
#: Bytes per pixel of the PNG being made: Pillow's image (4) and, at worst, an incompressible encoding (4).
PNG_BYTES = 8


def save_image(path: str | os.PathLike, image: Any) -> Path:
    """Write an image as a PNG file, atomically (never a half-written file).

    Parameters
    ----------
    path : str or path-like
        Where to write; must end in ``.png`` and its folder must exist.
    image : (H, W, 3) floats in [0, 1] or (H, W, 3 or 4) uint8
        As :func:`shadekit.render` or ``Plotter.screenshot`` return it. Floats become
        8-bit levels as VTK rounds colours (:func:`shadekit.rgb_to_uint8`), in bands of
        rows, straight into the PNG's image: the memory used beyond the input is about
        8 bytes per pixel, checked before anything is made.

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
    arr = np.asarray(image)
    image_to_uint8(arr if arr.ndim != 3 else arr[:1, :1])  # the shape and dtype, checked before the work
    height, width, channels = arr.shape
    ensure_memory(f"writing a {width}x{height} PNG", height * width * PNG_BYTES, "save a smaller image")
    picture = Image.new("RGBA" if channels == 4 else "RGB", (width, height))
    rows = max(1, BAND_BYTES // (width * channels * arr.itemsize))
    for top in range(0, height, rows):
        band = np.ascontiguousarray(image_to_uint8(arr[top : top + rows]))
        picture.paste(Image.fromarray(band), (0, top))
    buffer = io.BytesIO()
    picture.save(buffer, format="PNG")
    del picture
    write_atomic(target, buffer.getbuffer())
    return target
