"""Lighting baked into a mesh's colours, and the default light rig of a bare mesh, placed relative to its size.

A mesh file brings no lights. :func:`default_lights` builds a rig from the mesh's bounds
alone: an ambient light, a key point light above, in front of and to the right of the
view of :meth:`Camera.framing <shadekit.Camera.framing>` (PyVista's default isometric
view, z up), and a cooler directional fill light from the left. The key light sits at a
fixed multiple of the bounding sphere's radius from the centre and has no fall-off, so a
mesh scaled by any factor is lit (and bakes) exactly as bright as the original: the rig
scales with the mesh. :func:`mesh_scene` puts a mesh, :data:`MATERIAL` and the rig in a
:class:`~shadekit.Scene` (what ``shadekit bake MESH`` and ``examples/bake_lighting.py
--mesh`` light).

:func:`bake` bakes a scene's lighting into one mesh's colours (cell colours for flat
shading, point colours for Gouraud) and :func:`save_baked` writes it as PLY (8-bit
colours), VTP (every ``shade_*`` array) or glTF (8-bit vertex colours), atomically.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pyvista as pv

from . import _validate as v
from ._files import write_atomic
from ._typing import PathLike, WindowSize
from .colors import rgb_to_uint8
from .errors import RenderError, ValidationError
from .lights import AmbientLight, DirectionalLight, Light, PointLight
from .material import Material
from .scene import Scene
from .shading import shade_cells, shade_points

#: The material of a bare mesh: the built-in scene's (a warm tan with a soft highlight).
MATERIAL = Material(color=(0.85, 0.7, 0.5), ambient=0.25, diffuse=0.7, specular=0.4, specular_power=25)
#: Where the key light sits, from the centre, in bounding-sphere radii along this direction.
KEY_DISTANCE = 3.0
KEY_DIRECTION = (1.0, 0.35, 1.2)
#: The way the fill light travels (from the viewer's left, above).
FILL_DIRECTION = (-0.35, -1.0, -0.45)
#: The shadings a mesh can be baked with: one colour per cell (flat) or per point (Gouraud).
BAKE_SHADINGS = ("flat", "gouraud")
#: The 8-bit colour array of a baked mesh (what PLY and glTF keep).
UINT8_NAME = "shade_rgb_uint8"
#: The formats :func:`save_baked` writes, by suffix, and what each keeps.
BAKE_FORMATS = {
    ".ply": "8-bit colours (face colours for flat, vertex colours for Gouraud)",
    ".vtp": "every shade_* array (float colours and terms, the 8-bit colours; overflow count in field data)",
    ".gltf": "8-bit vertex colours (COLOR_0; flat shading's faces get their own vertices), no shade_* arrays",
}


def default_lights(bounds: tuple[float, ...] | np.ndarray) -> tuple[Light, ...]:
    """Build the default light rig for a mesh with these bounds: ambient, a key point light and a fill light.

    Parameters
    ----------
    bounds : (xmin, xmax, ymin, ymax, zmin, zmax)
        The mesh's bounds (``mesh.bounds``); only its centre and size place the lights.

    Returns
    -------
    tuple of Light
        ``AmbientLight``, a ``PointLight`` key (no fall-off) and a ``DirectionalLight`` fill.

    Examples
    --------
    >>> import shadekit as sk
    >>> key = sk.default_lights((-1, 1, -1, 1, -1, 1))[1]
    >>> type(key).__name__, round(float(np.linalg.norm(key.position)), 6)  # 3 radii from the centre
    ('PointLight', 5.196152)
    >>> key10 = sk.default_lights((-10, 10, -10, 10, -10, 10))[1]
    >>> bool(np.allclose(key10.position, np.multiply(key.position, 10)))
    True
    """
    b = v.finite_array("bounds", bounds, (6,))
    lo, hi = b[0::2], b[1::2]
    if np.any(hi < lo):
        raise ValidationError(
            f"bounds must be (xmin, xmax, ymin, ymax, zmin, zmax) with min <= max, got {v.short(bounds)}"
        )
    center = (lo + hi) / 2
    radius = float(np.linalg.norm(hi - lo)) / 2 or 1.0  # a single point: lights one unit away
    key = np.asarray(KEY_DIRECTION) / np.linalg.norm(KEY_DIRECTION)
    return (
        AmbientLight(intensity=0.5),
        PointLight(position=tuple(center + KEY_DISTANCE * radius * key), color=(1.0, 0.95, 0.85), intensity=1.0),
        DirectionalLight(direction=FILL_DIRECTION, color=(0.6, 0.7, 1.0), intensity=0.5),
    )


def mesh_scene(mesh: object, window_size: WindowSize = (800, 600)) -> Scene:
    """Build the Scene of a bare mesh: :data:`MATERIAL`, :func:`default_lights` and a framing camera.

    Examples
    --------
    >>> import pyvista as pv
    >>> scene = mesh_scene(pv.Sphere(radius=100))
    >>> [type(lt).__name__ for lt in scene.lights]
    ['AmbientLight', 'PointLight', 'DirectionalLight']
    """
    scene = Scene(mesh, MATERIAL, window_size=window_size)
    return scene.replace(lights=default_lights(scene.bounds))


def bake(scene: Scene, shading: str = "gouraud", model: str = "phong") -> pv.PolyData:
    """Bake ``scene``'s lighting into its meshes' colours, as one mesh with float and 8-bit colours.

    Parameters
    ----------
    scene : Scene
        Meshes, lights and camera (the eye).
    shading : {"flat", "gouraud"}
        One colour per cell (:func:`~shadekit.shade_cells`, cell data) or per point
        (:func:`~shadekit.shade_points`, point data).
    model : {"phong", "blinn-phong", "vtk"}
        Reflection model.

    Returns
    -------
    pyvista.PolyData
        The shaded mesh (several meshes merged into one) with the ``shade_*`` arrays,
        ``shade_rgb_uint8`` and the field data ``shade_overflow``.

    Examples
    --------
    >>> import pyvista as pv
    >>> baked = bake(mesh_scene(pv.Sphere()), "flat")
    >>> baked.cell_data["shade_rgb_uint8"].dtype.name, baked.n_cells
    ('uint8', 1680)
    """
    v.choice("shading", shading, BAKE_SHADINGS)
    meshes = (shade_cells if shading == "flat" else shade_points)(scene, model=model)
    overflow = sum(int(m.field_data["shade_overflow"][0]) for m in meshes)
    baked = meshes[0] if len(meshes) == 1 else pv.merge(meshes, merge_points=False)
    data = baked.cell_data if shading == "flat" else baked.point_data
    data[UINT8_NAME] = rgb_to_uint8(data["shade_rgb"])
    baked.field_data["shade_overflow"] = np.array([overflow])
    baked.field_data["shade_model"] = np.array([model])
    return baked


def save_baked(baked: pv.PolyData, path: PathLike) -> Path:
    """Write a mesh of :func:`bake` as PLY, VTP or glTF (by the suffix, see :data:`BAKE_FORMATS`), atomically.

    glTF holds no per-face colours, so a flat-baked mesh is written with each cell on
    vertices of its own; the glTF keeps the mesh's coordinates (no rotation to y up), and
    its material is white (glTF multiplies the vertex colours by it). A glTF viewer lights
    the mesh again unless told to show it unlit.

    Examples
    --------
    >>> import pyvista as pv, tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "sphere.ply"
    >>> save_baked(bake(mesh_scene(pv.Sphere())), path).stat().st_size > 0
    True
    """
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in BAKE_FORMATS:
        raise ValidationError(f"a baked mesh is written as {', '.join(BAKE_FORMATS)}; got {str(path)!r}")
    if not target.parent.is_dir():
        raise ValidationError(f"the folder of {str(path)!r} does not exist")
    if target.is_dir():
        raise ValidationError(f"{str(path)!r} is a folder, not a file name")
    with tempfile.TemporaryDirectory(prefix="shadekit-bake-") as tmp:
        scratch = Path(tmp) / f"baked{suffix}"
        if suffix == ".ply":
            baked.save(scratch, texture=UINT8_NAME)
        elif suffix == ".vtp":
            baked.save(scratch)
        else:
            _export_gltf(baked, scratch)
        write_atomic(target, scratch.read_bytes())
    return target


def _export_gltf(baked: pv.PolyData, path: Path) -> None:
    """The baked colours as glTF vertex colours, through PyVista's exporter (VTK's vtkGLTFExporter)."""
    mesh = baked
    if UINT8_NAME in baked.cell_data:  # per-face colours: every cell on its own vertices, then as point data
        mesh = baked.separate_cells().cell_data_to_point_data()
        mesh.point_data[UINT8_NAME] = rgb_to_uint8(mesh.point_data["shade_rgb"])
    plotter = pv.Plotter(off_screen=True)
    try:
        actor = plotter.add_mesh(mesh, scalars=UINT8_NAME, rgb=True, lighting=False, preference="point")
        actor.prop.color = "white"
        plotter.export_gltf(str(path), inline_data=True, rotate_scene=False)
    except Exception as err:  # VTK's exporter reports failures as plain exceptions
        raise RenderError(f"cannot write glTF {path.name!r}: {type(err).__name__}: {err}") from None
    finally:
        plotter.close()
