"""Camera and mesh builders shared by the tests (importable from every test folder: ``from shared import ...``).

pytest puts ``tests/`` on ``sys.path`` when it loads ``tests/conftest.py``, so the test modules of
``tests/`` and its subfolders import these as ``shared``; fixtures stay in ``tests/conftest.py``.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

import shadekit as sk


def pixel_camera(width: int, height: int, scale: float = 1.0) -> sk.Camera:
    """A parallel camera looking down -z on which world (x, y) = scale * (window x - W/2, window y - H/2)."""
    return sk.Camera(
        position=(0, 0, 10),
        focal_point=(0, 0, 0),
        view_up=(0, 1, 0),
        parallel_projection=True,
        parallel_scale=scale * height / 2,
        clipping_range=(1, 20),
    )


def polygon_mesh(points, faces) -> pv.PolyData:
    """A PolyData of ``faces`` (lists of point ids) over ``points``: (N, 3), or (N, 2) in the plane z = 0."""
    points = np.asarray(points, dtype=float)
    if points.shape[1] == 2:
        points = np.column_stack([points, np.zeros(len(points))])
    return pv.PolyData(points, faces=np.hstack([[len(f), *f] for f in faces]))


def unit(v) -> np.ndarray:
    """``v`` (a vector or rows of vectors) divided by its length."""
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)
