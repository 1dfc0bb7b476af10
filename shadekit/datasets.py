"""The meshes and scenes shipped with shadekit, as ``pyvista.examples`` holds PyVista's.

The files live in ``shadekit/data/`` (inside the package, so that ``pip install .`` ships
them); ``shadekit/data/README.md`` gives each file's origin, licence and the command that
made it.

Examples
--------
>>> import shadekit as sk
>>> sorted(p.name for p in sk.DATA_DIR.iterdir() if p.suffix in (".ply", ".toml"))
['bunny.ply', 'default_scene.toml']
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from . import _validate as v
from ._typing import WindowSize
from .io import read_mesh, read_scene
from .mesh_files import SHIPPED_DATA
from .scene import Scene

#: Folder of the meshes and scenes shipped with shadekit (its meshes are read without a child process).
DATA_DIR = SHIPPED_DATA
#: The built-in scene of ``shadekit compare``.
DEFAULT_SCENE = DATA_DIR / "default_scene.toml"


def default_scene(window_size: WindowSize | None = None) -> Scene:
    """Read the built-in scene of ``shadekit compare``: the bunny under a spot, a directional and an ambient light.

    Parameters
    ----------
    window_size : (width, height), optional
        Override the scene file's window size (the camera is framed again).

    Returns
    -------
    Scene
        The scene of :data:`DEFAULT_SCENE`.

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.default_scene().actors[0].mesh.n_cells
    10000
    >>> sk.default_scene(window_size=(80, 60)).window_size
    (80, 60)
    """
    scene = read_scene(DEFAULT_SCENE)
    if window_size is not None:
        scene = scene.replace(window_size=window_size)
    return scene


def bunny(faces: int | None = None) -> pv.PolyData:
    """Load shadekit's shipped scan of the Stanford bunny (10,000 triangles), optionally decimated.

    Parameters
    ----------
    faces : int, optional
        Decimate to about this many triangles with pymeshlab's quadric edge collapse
        (deterministic), for figures where the polygons must be visible.

    Returns
    -------
    pyvista.PolyData
        ``DATA_DIR / "bunny.ply"`` as :func:`~shadekit.read_mesh` reads it, or its decimation.

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.bunny().n_cells, sk.bunny(faces=1000).n_cells
    (10000, 1000)
    """
    mesh = read_mesh(DATA_DIR / "bunny.ply")
    if faces is None:
        return mesh
    import pymeshlab

    v.integer("faces", faces, 4, mesh.n_cells)
    ms = pymeshlab.MeshSet()
    ms.add_mesh(
        pymeshlab.Mesh(np.asarray(mesh.points, dtype=np.float64), np.asarray(mesh.regular_faces, dtype=np.int32))
    )
    ms.meshing_decimation_quadric_edge_collapse(
        targetfacenum=int(faces), qualitythr=0.3, preservenormal=True, preservetopology=True
    )
    m = ms.current_mesh()
    return pv.PolyData.from_regular_faces(m.vertex_matrix(), m.face_matrix())
