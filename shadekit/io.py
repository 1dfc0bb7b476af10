"""Reading meshes and scene files.

Meshes are read with pymeshlab (OBJ, PLY, STL, OFF, 3DS, ...), since VTK's PLY reader
crashes on some valid PLY files, and with :func:`pyvista.read` only for the formats
pymeshlab does not know (VTK's own ``.vtk``, ``.vtp``, ``.vtu``, ...), both in a child
process (:mod:`shadekit.mesh_files`).

Scene files
-----------
A scene file is TOML. Every key is optional except at least one ``[[mesh]]`` with a
``file``; the keyword names are those of the shadekit constructors (and of VTK and
PyVista)::

    window_size = [400, 300]          # (width, height) in pixels; default [800, 600]
    background = "black"              # colour name or [r, g, b] in [0, 1]

    [[mesh]]                          # one table per mesh
    file = "bunny.ply"                # relative to the scene file; any format read_mesh reads
    scalars = "RGB"                   # optional: colour by a point/cell array of the file ...
    cmap = "viridis"                  # ... with MeshActor's cmap, clim, rgb, preference,
                                      #     normals, weighting and feature_angle keywords
    [mesh.material]                   # optional: Material keywords
    color = "tan"                     # colour name or [r, g, b]
    ambient = 0.2                     # scalars or [r, g, b] coefficients
    diffuse = 0.7
    specular = 0.4
    specular_power = 30

    [[lights]]                        # one table per light; `type` picks the class
    type = "spot"                     # ambient | directional | point | spot | area | headlight
    position = [1, 1, 1]              # then the keywords of that light's constructor
    focal_point = [0, 0, 0]
    cone_angle = 30

    [camera]                          # optional: omitted, the meshes are framed as
    position = [0, 0, 5]              # Plotter.reset_camera() frames them; or give
    focal_point = [0, 0, 0]           # Camera keywords, or `direction` (and view_up,
    view_up = [0, 1, 0]               # view_angle, parallel_projection) to frame the
    view_angle = 30                   # meshes looking along that direction

Errors name the file, the key and the value (:class:`~shadekit.ValidationError` for
bad values, :class:`~shadekit.MeshError` for unreadable meshes).
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pyvista as pv

from .camera import Camera
from .errors import MeshError, ShadekitError, ValidationError
from .lights import AmbientLight, AreaLight, DirectionalLight, Headlight, PointLight, SpotLight
from .material import Material
from .mesh import polygons
from .mesh_files import MAX_MESH_FILE_BYTES, MAX_SCENE_FILE_BYTES, read_mesh_file, regular_file
from .scene import MeshActor, Scene

#: Scene files' light type names: the ``type`` value of a ``[[lights]]`` table -> light class.
SCENE_FILE_LIGHT_TYPES = {
    "ambient": AmbientLight,
    "directional": DirectionalLight,
    "point": PointLight,
    "spot": SpotLight,
    "area": AreaLight,
    "headlight": Headlight,
}
_SCENE_KEYS = ("window_size", "background", "mesh", "lights", "camera")
_MESH_KEYS = (
    "file",
    "material",
    "scalars",
    "cmap",
    "clim",
    "rgb",
    "preference",
    "normals",
    "weighting",
    "feature_angle",
)
_MATERIAL_KEYS = tuple(Material.__dataclass_fields__)
_CAMERA_KEYS = tuple(Camera.__dataclass_fields__)
_FRAMING_KEYS = ("direction", "view_up", "view_angle", "parallel_projection")


def read_mesh(path: str | Path) -> pv.PolyData:
    """Read a mesh file into a polygon ``pyvista.PolyData``: pymeshlab's formats with pymeshlab, the others with VTK.

    The file is read in a child process (see :mod:`shadekit.mesh_files`), so that no corrupt
    file can crash the interpreter. pymeshlab's per-vertex colours, where the file has them,
    come back as a uint8 ``"RGB"`` point array (usable as ``MeshActor(mesh, scalars="RGB")``).
    A file that only VTK reads keeps its numeric point and cell data and gives its polygons
    (a volumetric mesh its outer surface; lines and vertices are dropped, see
    :func:`shadekit.mesh.polygons`).

    Parameters
    ----------
    path : str or Path
        A regular file of at most :data:`~shadekit.mesh_files.MAX_MESH_FILE_BYTES`, in any
        format pymeshlab (OBJ, PLY, STL, OFF, 3DS, ...) or VTK (``.vtk``, ``.vtp``, ``.vtu``, ...) reads.

    Raises
    ------
    MeshError
        The file does not exist, is not a regular file or is too big; its reader refuses it
        (pymeshlab's or VTK's message is given) or crashes on it; a PLY face has fewer than 3
        vertices; cells name points the file does not have; or it holds no polygons.

    Examples
    --------
    >>> import shadekit as sk
    >>> bunny = sk.read_mesh(sk.DATA_DIR / "bunny.ply")
    >>> bunny.n_cells
    10000
    """
    path = regular_file(path, "mesh file", MAX_MESH_FILE_BYTES, MeshError)
    mesh = read_mesh_file(path)
    try:
        return polygons(mesh)
    except MeshError as err:
        raise MeshError(f"mesh file {str(path)!r}: {err}") from None


def read_scene(path: str | Path) -> Scene:
    """Read a TOML scene file (format in :mod:`shadekit.io`) into a :class:`~shadekit.Scene`.

    The path must name a regular file of at most :data:`~shadekit.mesh_files.MAX_SCENE_FILE_BYTES`.

    Examples
    --------
    >>> import shadekit as sk
    >>> scene = sk.read_scene(sk.DEFAULT_SCENE)
    >>> [type(light).__name__ for light in scene.lights]
    ['SpotLight', 'DirectionalLight', 'AmbientLight']
    """
    path = regular_file(path, "scene file", MAX_SCENE_FILE_BYTES, ValidationError)
    try:
        with open(path, "rb") as handle:
            raw = handle.read(MAX_SCENE_FILE_BYTES + 1)
        if len(raw) > MAX_SCENE_FILE_BYTES:  # it grew since it was checked
            raise ValidationError(f"scene file {str(path)!r} is over shadekit's limit of {MAX_SCENE_FILE_BYTES} bytes")
        text = raw.decode("utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise ValidationError(f"cannot read scene file {str(path)!r}: {err}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ValidationError(f"scene file {str(path)!r} is not valid TOML: {err}") from None
    except RecursionError:
        raise ValidationError(f"scene file {str(path)!r} nests arrays or tables too deeply to parse") from None
    return scene_from_dict(data, path.parent, source=str(path))


def scene_from_dict(data: Mapping[str, Any], base_dir: str | Path = ".", source: str = "scene") -> Scene:
    """Build a :class:`~shadekit.Scene` from the parsed contents of a scene file.

    Parameters
    ----------
    data : mapping
        The TOML document as a dict (see :mod:`shadekit.io` for the keys).
    base_dir : str or Path
        Folder that relative mesh paths start from.
    source : str
        Name used in error messages.

    Examples
    --------
    >>> import shadekit as sk
    >>> scene = sk.scene_from_dict({
    ...     "mesh": [{"file": "bunny.ply", "material": {"color": "tan"}}],
    ...     "lights": [{"type": "headlight"}],
    ...     "window_size": [64, 48],
    ... }, base_dir=sk.DATA_DIR)
    >>> scene.window_size, scene.actors[0].material.color
    ((64, 48), (0.8235294117647058, 0.7058823529411765, 0.5490196078431373))
    """
    where = f"{source}:"
    _known(data, _SCENE_KEYS, where, "top-level key")
    meshes = data.get("mesh")
    if not isinstance(meshes, list) or not meshes or not all(isinstance(m, dict) for m in meshes):
        raise ValidationError(f"{where} needs at least one [[mesh]] table with a 'file' key, got mesh = {meshes!r}")
    actors = [_mesh_actor(m, Path(base_dir), f"{where} mesh[{i}]") for i, m in enumerate(meshes)]
    lights_data = data.get("lights", [])
    if not isinstance(lights_data, list) or not all(isinstance(x, dict) for x in lights_data):
        raise ValidationError(f"{where} 'lights' must be an array of tables ([[lights]]), got {lights_data!r}")
    lights = [_light(x, f"{where} lights[{i}]") for i, x in enumerate(lights_data)]
    kwargs: dict[str, Any] = {}
    for key in ("window_size", "background"):
        if key in data:
            kwargs[key] = tuple(data[key]) if isinstance(data[key], list) else data[key]
    scene = _build(f"{where}", lambda: Scene(actors, lights=lights, **kwargs))
    if "camera" in data:
        camera = _camera(data["camera"], scene, f"{where} camera")
        scene = _build(f"{where} camera:", lambda: scene.replace(camera=camera))
    return scene


def _mesh_actor(item: Mapping[str, Any], base_dir: Path, where: str) -> MeshActor:
    _known(item, _MESH_KEYS, where, "key")
    if "file" not in item or not isinstance(item["file"], str):
        raise ValidationError(
            f"{where} needs 'file', a mesh path (relative to the scene file), got {item.get('file')!r}"
        )
    path = Path(item["file"])
    path = path if path.is_absolute() else base_dir / path
    try:
        mesh = read_mesh(path)
    except MeshError as err:
        raise MeshError(f"{where} file = {item['file']!r}: {err}") from None
    material = item.get("material", {})
    if not isinstance(material, dict):
        raise ValidationError(f"{where} 'material' must be a table of Material keywords, got {material!r}")
    _known(material, _MATERIAL_KEYS, f"{where} material", "key")
    mat = _build(f"{where} material:", lambda: Material(**_tuples(material)))
    options = _tuples({k: val for k, val in item.items() if k not in ("file", "material")})
    return _build(f"{where}:", lambda: MeshActor(mesh, mat, **options))


def _light(item: Mapping[str, Any], where: str) -> Any:
    kind = item.get("type")
    if kind not in SCENE_FILE_LIGHT_TYPES:
        raise ValidationError(
            f"{where} 'type' must be one of {', '.join(map(repr, SCENE_FILE_LIGHT_TYPES))}; got {kind!r}"
        )
    cls = SCENE_FILE_LIGHT_TYPES[kind]
    options = {k: val for k, val in item.items() if k != "type"}
    _known(options, tuple(f.name for f in dataclasses.fields(cls)), f"{where} ({kind})", "key")
    return _build(f"{where} ({kind}):", lambda: cls(**_tuples(options)))


def _camera(item: Any, scene: Scene, where: str) -> Camera:
    if not isinstance(item, dict):
        raise ValidationError(f"{where} must be a table of Camera keywords, got {item!r}")
    if "direction" in item:
        _known(item, _FRAMING_KEYS, f"{where} (framed along 'direction')", "key")
        kw = _tuples(item)
        return _build(f"{where}:", lambda: Camera.framing(scene.bounds, scene.window_size, **kw))
    _known(item, _CAMERA_KEYS, where, "key")
    kw = _tuples(item)
    return _build(f"{where}:", lambda: Camera(**kw))


def _known(item: Mapping[str, Any], allowed: tuple[str, ...], where: str, what: str) -> None:
    unknown = [k for k in item if k not in allowed]
    if unknown:
        raise ValidationError(
            f"{where} unknown {what} {unknown[0]!r} (= {item[unknown[0]]!r}); accepted: {', '.join(allowed)}"
        )


def _tuples(item: Mapping[str, Any]) -> dict[str, Any]:
    return {k: tuple(val) if isinstance(val, list) else val for k, val in item.items()}


def _build(where: str, make: Any) -> Any:
    try:
        return make()
    except ShadekitError as err:
        raise type(err)(f"{where} {err}") from None
    except (TypeError, ValueError) as err:
        raise ValidationError(f"{where} {err}") from None
