"""The scene: meshes with their materials, lights, a camera and a window size."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Sequence

import numpy as np
import pyvista as pv

from . import _validate as v
from .camera import Camera
from .colors import direct_rgb, map_scalars
from .errors import MeshError, ValidationError
from .lights import Light, validate_lights
from .material import Material
from .normals import WEIGHTINGS
from .surface import Surface, polygons, surface_of

NORMAL_SOURCES = ("pymeshlab", "mesh")


@dataclass(frozen=True, eq=False)
class MeshActor:
    """One mesh of a scene with its material and colouring, as one ``add_mesh`` call.

    Parameters
    ----------
    mesh : pyvista.DataSet or vtkDataSet
        The surface (a volumetric mesh contributes its outer surface).
    material : Material
        Reflection coefficients.
    scalars : str or array, optional
        Colour the surface from data, as ``add_mesh(scalars=...)``: the name of a point
        or cell array, or an array with one value (or one RGB row) per point or cell.
        The colours replace the material's diffuse and ambient colour.
    cmap : str
        Matplotlib colormap for scalar data.
    clim : (min, max), optional
        Scalar range of the colormap; the data range by default.
    rgb : bool
        Use a 3- or 4-component array as colours directly (uint8 or floats in [0, 1]).
    preference : {"point", "cell"}
        Which association to take when a name or array length matches both.
    normals : {"pymeshlab", "mesh"}
        Point normals computed by pymeshlab (default), or the mesh's own ``Normals``.
    weighting : str
        pymeshlab point-normal weighting (see :func:`shadekit.point_normals`).

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> sphere = pv.Sphere()
    >>> actor = sk.MeshActor(sphere, scalars=sphere.points[:, 2], cmap="coolwarm")
    >>> actor.colors()[0], actor.colors()[1].shape
    ('point', (842, 3))
    """

    mesh: Any
    material: Material = field(default_factory=Material)
    scalars: Any = None
    cmap: str = "viridis"
    clim: Any = None
    rgb: bool = False
    preference: str = "point"
    normals: str = "pymeshlab"
    weighting: str = "angle"

    def __post_init__(self) -> None:
        object.__setattr__(self, "mesh", polygons(self.mesh))
        if not isinstance(self.material, Material):
            raise ValidationError(f"material must be a shadekit Material, got {self.material!r}")
        v.choice("preference", self.preference, ("point", "cell"))
        v.choice("normals", self.normals, NORMAL_SOURCES)
        v.choice("weighting", self.weighting, WEIGHTINGS)
        self.colors()  # validate the colouring now, not at render time

    def surface(self) -> Surface:
        """The cached camera-independent arrays of this mesh (see :class:`shadekit.surface.Surface`)."""
        return surface_of(self.mesh, self.weighting, self.normals)

    def colors(self) -> tuple[str, np.ndarray] | None:
        """``(association, (N, 3) RGB in [0, 1])`` from the scalars, or ``None`` without scalars."""
        if self.scalars is None:
            return None
        mesh = self.mesh
        if isinstance(self.scalars, str):
            where = [("point", mesh.point_data), ("cell", mesh.cell_data)]
            if self.preference == "cell":
                where.reverse()
            for assoc, data in where:
                if self.scalars in data:
                    values = np.asarray(data[self.scalars])
                    break
            else:
                names = sorted(set(mesh.point_data) | set(mesh.cell_data))
                raise ValidationError(f"scalars {self.scalars!r} is not an array of the mesh; it has {names}")
        else:
            values = np.asarray(self.scalars)
            sizes = {"point": mesh.n_points, "cell": mesh.n_cells}
            order = ["point", "cell"] if self.preference == "point" else ["cell", "point"]
            matches = [a for a in order if values.shape[:1] == (sizes[a],)]
            if not matches:
                raise ValidationError(
                    f"scalars must have one value per point ({mesh.n_points}) or per cell ({mesh.n_cells}), "
                    f"got an array of shape {values.shape}"
                )
            assoc = matches[0]
        if values.ndim == 2 and (self.rgb or values.dtype == np.uint8):
            return assoc, direct_rgb(values)
        if values.ndim == 2:
            values = np.linalg.norm(values, axis=1)  # VTK colours vectors by magnitude
        return assoc, map_scalars(values, self.cmap, self.clim)


def _actors(mesh: Any, material: Material | None) -> tuple[MeshActor, ...]:
    items = mesh if isinstance(mesh, (list, tuple)) else [mesh]
    if not items:
        raise ValidationError("a Scene needs at least one mesh")
    out = []
    for item in items:
        if isinstance(item, MeshActor):
            out.append(item)
        else:
            out.append(MeshActor(item, material if material is not None else Material()))
    return tuple(out)


class Scene:
    """What shadekit lights and renders: meshes, lights, a camera and a window.

    Parameters
    ----------
    mesh : mesh, MeshActor, or a sequence of them
        One or several meshes; a bare mesh gets ``material``.
    material : Material, optional
        Material of the bare meshes (the default Material when ``None``).
    lights : light or sequence of lights
        Any mix of shadekit lights.
    camera : Camera, optional
        ``None`` frames the meshes as ``Plotter.reset_camera()`` does with PyVista's
        default isometric view. A camera without a clipping range gets one fitted to
        the meshes, as VTK's ``ResetCameraClippingRange``.
    window_size : (width, height)
        Image size in pixels.
    background : RGB triple or colour name
        Background colour.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), sk.Material(color="gold"), [sk.Headlight()], window_size=(320, 240))
    >>> scene.window_size, len(scene.actors)
    ((320, 240), 1)
    >>> scene.camera.clipping_range is not None
    True
    """

    __slots__ = ("_actors", "_lights", "_camera", "_window_size", "_background")

    def __init__(
        self,
        mesh: Any,
        material: Material | None = None,
        lights: Sequence[Light] | Light = (),
        camera: Camera | None = None,
        window_size: tuple[int, int] = (800, 600),
        background: Any = (0.0, 0.0, 0.0),
    ) -> None:
        if material is not None and not isinstance(material, Material):
            raise ValidationError(f"material must be a shadekit Material, got {material!r}")
        self._actors = _actors(mesh, material)
        self._lights = validate_lights(lights)
        size = tuple(window_size) if isinstance(window_size, (tuple, list, np.ndarray)) else ()
        if len(size) != 2 or not all(isinstance(s, (int, np.integer)) and 0 < s <= 16384 for s in size):
            raise ValidationError(f"window_size must be (width, height), integers in 1..16384, got {window_size!r}")
        self._window_size = (int(size[0]), int(size[1]))
        self._background = v.rgb("background", background)
        if camera is None:
            camera = Camera.framing(self.bounds, self._window_size)
        elif not isinstance(camera, Camera):
            raise ValidationError(f"camera must be a shadekit Camera or None, got {camera!r}")
        elif camera.clipping_range is None:
            camera = camera.reset_clipping_range(self.bounds)
        self._camera = camera

    actors = property(lambda self: self._actors, doc="The meshes, each a :class:`MeshActor`.")
    lights = property(lambda self: self._lights, doc="The lights, as given.")
    camera = property(lambda self: self._camera, doc="The camera, with a clipping range.")
    window_size = property(lambda self: self._window_size, doc="(width, height) in pixels.")
    background = property(lambda self: self._background, doc="Background RGB.")

    @property
    def aspect(self) -> float:
        """Width / height of the window."""
        return self._window_size[0] / self._window_size[1]

    @property
    def bounds(self) -> tuple[float, ...]:
        """(xmin, xmax, ymin, ymax, zmin, zmax) over all meshes."""
        b = np.array([a.mesh.bounds for a in self._actors], dtype=np.float64)
        return (b[:, 0].min(), b[:, 1].max(), b[:, 2].min(), b[:, 3].max(), b[:, 4].min(), b[:, 5].max())

    def replace(self, **changes: Any) -> "Scene":
        """A new scene with some of ``mesh``, ``lights``, ``camera``, ``window_size``, ``background`` changed.

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> scene = sk.Scene(pv.Sphere(), lights=sk.Headlight())
        >>> scene.replace(window_size=(64, 48)).window_size
        (64, 48)
        """
        allowed = {"mesh", "lights", "camera", "window_size", "background"}
        unknown = set(changes) - allowed
        if unknown:
            raise ValidationError(f"Scene.replace accepts {sorted(allowed)}, got {sorted(unknown)}")
        args = {
            "mesh": self._actors,
            "lights": self._lights,
            "camera": self._camera,
            "window_size": self._window_size,
            "background": self._background,
        }
        args.update(changes)
        return Scene(args["mesh"], None, args["lights"], args["camera"], args["window_size"], args["background"])

    def __repr__(self) -> str:
        return (
            f"Scene({len(self._actors)} mesh(es), {len(self._lights)} light(s), "
            f"window_size={self._window_size}, camera={self._camera!r})"
        )
