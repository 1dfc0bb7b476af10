"""Scalars to colours: the material colour that scientific data gives a surface.

The mapping follows PyVista and VTK exactly: a 256-entry table sampled from a
matplotlib colormap and stored as 8-bit colours (as ``pyvista.LookupTable``), and
VTK's ``vtkLookupTable`` rule for which entry a scalar falls in.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _validate as v
from ._validate import short
from .errors import ValidationError

N_COLORS = 256


def colormap_table(cmap: str = "viridis", n_colors: int = N_COLORS) -> np.ndarray:
    """The ``(n_colors, 3)`` uint8 colour table PyVista builds for ``cmap``.

    ``pyvista.LookupTable(cmap, n_values=n_colors)`` samples the matplotlib colormap at
    ``n_colors`` evenly spaced points and truncates ``255 * colour`` to 8 bits.

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.colormap_table("gray")[[0, -1]].tolist()
    [[0, 0, 0], [255, 255, 255]]
    """
    import matplotlib

    v.integer("n_colors", n_colors, 1, 65536)
    try:
        colormap = matplotlib.colormaps[cmap]
    except (KeyError, TypeError):
        raise ValidationError(f"cmap must be a matplotlib colormap name such as 'viridis', got {cmap!r}") from None
    return (colormap(np.linspace(0, 1, n_colors))[:, :3] * 255).astype(np.uint8)


def map_scalars(values: Any, cmap: str = "viridis", clim: Any = None, n_colors: int = N_COLORS) -> np.ndarray:
    """Map scalars to RGB colours in [0, 1] as VTK's lookup table does.

    The result equals ``pyvista.LookupTable(cmap)`` with ``scalar_range = clim``
    mapping ``values`` (``MapScalars``), divided by 255: the table entry is
    ``floor((value - min) * n_colors / (max - min))``, values below ``min`` take the
    first entry and values above ``max`` the last. With ``min == max`` values up to
    ``min`` take the first entry and larger ones the last, as in VTK.

    Parameters
    ----------
    values : (N,) array
        Scalars; NaN and inf are not accepted.
    cmap : str
        A matplotlib colormap name.
    clim : (min, max), optional
        The scalar range mapped onto the table (``add_mesh(clim=...)``); the data
        range by default, as PyVista does.
    n_colors : int
        Table size (``add_mesh(n_colors=...)``, 256 by default).

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.map_scalars([0.0, 0.5, 1.0, 7.0], cmap="gray", clim=(0, 1)).round(3).tolist()
    [[0.0, 0.0, 0.0], [0.502, 0.502, 0.502], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]]
    """
    values = v.finite_array("scalars", values, (None,))
    table = colormap_table(cmap, n_colors)
    if clim is None:
        if values.size == 0:
            return np.zeros((0, 3))
        lo, hi = float(values.min()), float(values.max())
    else:
        lo, hi = (float(x) for x in v.finite_array("clim", clim, (2,)))
        if lo > hi:
            raise ValidationError(f"clim must be (min, max) with min <= max, got {short(clim)}")
    if hi > lo:
        # vtkLookupTable: (value - min) * scale, clamped to the table, truncated
        with np.errstate(over="ignore"):  # huge values overflow to +-inf, which the clamp handles
            position = (values - lo) * (n_colors / (hi - lo))
        index = np.clip(position, 0, n_colors - 1).astype(np.int64)
    else:
        index = np.where(values > hi, n_colors - 1, 0)
    return table[index] / 255.0


def rgb_to_uint8(rgb: Any) -> np.ndarray:
    """RGB floats in [0, 1] as 8-bit colours, rounded as VTK rounds direct float colours.

    VTK turns a float colour array (``add_mesh(..., rgb=True)``) into 8 bits with
    ``floor(255 * value + 0.5)``; this gives the same bytes, for PLY export or for
    comparing with a screenshot. Values outside [0, 1] are refused (clamp first).

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.rgb_to_uint8([[0.5, 0.25, 1.0]]).tolist()
    [[128, 64, 255]]
    """
    arr = v.finite_array("RGB colours", rgb, (None, 3))
    if arr.size and (arr.min() < 0 or arr.max() > 1):
        raise ValidationError(
            f"RGB colours must be in [0, 1] to become 8-bit colours, got values in [{arr.min():g}, {arr.max():g}]"
        )
    levels = arr * 255.0
    levels += 0.5
    return np.floor(levels, out=levels).astype(np.uint8)


def image_to_uint8(image: Any) -> np.ndarray:
    """An ``(H, W, 3)`` image as 8-bit levels: uint8 (``(H, W, 3|4)``) as given, floats in [0, 1] by :func:`rgb_to_uint8`.

    Examples
    --------
    >>> import numpy as np
    >>> image_to_uint8(np.full((1, 2, 3), 0.5))[0, 0].tolist()
    [128, 128, 128]
    """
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


def direct_rgb(values: Any) -> np.ndarray:
    """An RGB(A) array (uint8 0-255 or float 0-1) as RGB floats in [0, 1].

    This is how ``add_mesh(scalars=..., rgb=True)`` colours a surface: the alpha
    component, if any, is dropped; integers are divided by 255.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> sk.direct_rgb(np.array([[255, 0, 0]], dtype=np.uint8)).tolist()
    [[1.0, 0.0, 0.0]]
    """
    arr = np.asarray(values)
    if arr.ndim != 2 or arr.shape[1] not in (3, 4):
        raise ValidationError(f"an RGB array must have shape (N, 3) or (N, 4), got shape {arr.shape}")
    rgb = arr[:, :3]
    if arr.dtype == np.bool_ or not np.issubdtype(arr.dtype, np.number):
        raise ValidationError(
            f"an RGB array must hold numbers (uint8 0..255 or floats in [0, 1]), got dtype {arr.dtype}"
        )
    if np.issubdtype(arr.dtype, np.integer):
        if rgb.size and (rgb.min() < 0 or rgb.max() > 255):
            raise ValidationError(
                f"an integer RGB array must hold values in 0..255, got values in [{rgb.min()}, {rgb.max()}]"
            )
        return rgb.astype(np.float64) / 255.0
    rgb = v.finite_array("RGB array", rgb, (None, 3))
    if rgb.size and (rgb.min() < 0 or rgb.max() > 1):
        raise ValidationError(
            f"a float RGB array must hold values in [0, 1], got values in [{rgb.min():g}, {rgb.max():g}]"
        )
    return rgb
