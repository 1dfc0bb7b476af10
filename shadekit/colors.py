"""Scalars to colours: the material colour that scientific data gives a surface.

The mapping follows PyVista and VTK exactly: a 256-entry table sampled from a
matplotlib colormap and stored as 8-bit colours (as ``pyvista.LookupTable``), and
VTK's ``vtkLookupTable`` rule for which entry a scalar falls in.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _validate as v
from .errors import ValidationError

N_COLORS = 256


def colormap_table(cmap: str = "viridis", n_colors: int = N_COLORS) -> np.ndarray:
    """The ``(n_colors, 3)`` uint8 colour table PyVista builds for ``cmap``.

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.colormap_table("gray")[[0, -1]].tolist()
    [[0, 0, 0], [255, 255, 255]]
    """
    import matplotlib

    try:
        colormap = matplotlib.colormaps[cmap]
    except KeyError:
        raise ValidationError(f"cmap must be a matplotlib colormap name such as 'viridis', got {cmap!r}") from None
    return (colormap(np.linspace(0, 1, n_colors))[:, :3] * 255).astype(np.uint8)


def map_scalars(values: Any, cmap: str = "viridis", clim: Any = None, n_colors: int = N_COLORS) -> np.ndarray:
    """Map scalars to RGB colours in [0, 1] as VTK's lookup table does.

    Parameters
    ----------
    values : (N,) array
        Scalars; NaN is not accepted.
    cmap : str
        A matplotlib colormap name.
    clim : (min, max), optional
        The scalar range mapped onto the table; the data range by default.
    n_colors : int
        Table size.

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.map_scalars([0.0, 1.0], cmap="gray").tolist()
    [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]
    """
    values = v.finite_array("scalars", values, (None,))
    lo, hi = (float(values.min()), float(values.max())) if clim is None else v.finite_array("clim", clim, (2,))
    if values.size == 0:
        return np.zeros((0, 3))
    if hi <= lo:
        hi = lo + 1.0 if hi == lo else hi
        if hi <= lo:
            raise ValidationError(f"clim must be (min, max) with min <= max, got {clim!r}")
    table = colormap_table(cmap, n_colors)
    # vtkLookupTable::GetIndex: shift/scale onto [0, n), clamp to the end entries.
    index = np.floor((values - lo) * (n_colors / (hi - lo))).astype(np.int64)
    index = np.clip(index, 0, n_colors - 1)
    return table[index] / 255.0


def direct_rgb(values: Any) -> np.ndarray:
    """An RGB(A) array (uint8 0-255 or float 0-1) as RGB floats in [0, 1].

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> sk.direct_rgb(np.array([[255, 0, 0]], dtype=np.uint8)).tolist()
    [[1.0, 0.0, 0.0]]
    """
    arr = np.asarray(values)
    if arr.ndim != 2 or arr.shape[1] not in (3, 4):
        raise ValidationError(f"an RGB array must have shape (N, 3) or (N, 4), got {arr.shape}")
    rgb = arr[:, :3]
    if np.issubdtype(arr.dtype, np.integer):
        if rgb.min(initial=0) < 0 or rgb.max(initial=0) > 255:
            raise ValidationError("an integer RGB array must hold values in 0..255")
        return rgb.astype(np.float64) / 255.0
    rgb = v.finite_array("RGB array", rgb, (None, 3))
    if rgb.min(initial=0) < 0 or rgb.max(initial=0) > 1:
        raise ValidationError("a float RGB array must hold values in [0, 1]")
    return rgb
