"""Type aliases of the public API, in the style of PyVista's ``ColorLike`` and ``VectorLike``.

They say what a parameter accepts; the validators in :mod:`shadekit._validate` check it at run time.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Union

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:  # pragma: no cover - typing only
    import pyvista

#: A colour: a name or hex string PyVista knows, an RGB triple of floats in [0, 1], or a ``pyvista.Color``.
ColorLike = Union[
    str, Sequence[float], npt.NDArray[np.floating], "pyvista.Color"
]  # Union: a forward reference cannot take | at run time
#: A 3-vector: three numbers (a tuple, list or numpy array).
VectorLike = Sequence[float] | npt.NDArray[np.floating]
#: A reflection coefficient: one number, or one per RGB channel.
CoefficientLike = float | Sequence[float] | npt.NDArray[np.floating]
#: Any array-like of numbers (points, normals, images).
ArrayLike = npt.ArrayLike
#: A file path.
PathLike = str | os.PathLike[str]
#: ``(width, height)`` in pixels.
WindowSize = tuple[int, int]
