"""The scene: meshes with their materials, lights, a camera and a window size."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
import pyvista as pv

from . import _validate as v
from ._typing import ColorLike, WindowSize
from .camera import Camera
from .errors import ShadekitError, ValidationError
from .lights import Light, validate_lights
from .material import Material
from .mesh_actor import MeshActor
from .plotter_import import plotter_parts


def check_scene(scene: Any) -> Scene:
    """Return ``scene`` when it is a :class:`Scene`; raise a ValidationError naming what was given otherwise.

    Examples
    --------
    >>> check_scene("bunny.ply")
    Traceback (most recent call last):
    ...
    shadekit.errors.ValidationError: expected a shadekit Scene, got str
    """
    if not isinstance(scene, Scene):
        raise ValidationError(f"expected a shadekit Scene, got {type(scene).__name__}")
    return scene


def _actors(mesh: Any, material: Material | None) -> tuple[MeshActor, ...]:
    """The meshes of a Scene as MeshActors: bare meshes get ``material`` (or the default Material).

    A mesh refused on the way is named in the error by its index, its name (a MultiBlock's
    block name) and its cell count: ``mesh 1 ('floor', 2 cells): ...``.
    """
    items: list[tuple[str | None, Any]]
    if isinstance(mesh, pv.MultiBlock):
        items = [(name, block) for name, block in mesh.recursive_iterator("items") if block is not None]
    else:
        items = [(None, item) for item in (list(mesh) if isinstance(mesh, (list, tuple)) else [mesh])]
    if not items:
        raise ValidationError("a Scene needs at least one mesh")
    out: list[MeshActor] = []
    for index, (name, item) in enumerate(items):
        if isinstance(item, MeshActor):
            out.append(item)
            continue
        try:
            out.append(MeshActor(item, material if material is not None else Material()))
        except ShadekitError as error:
            raise type(error)(f"{describe_mesh(index, name, item)}: {error}") from None
    return tuple(out)


def describe_mesh(index: int, name: str | None, mesh: Any) -> str:
    """Name a mesh of a Scene for an error message: ``mesh 0 ('bunny', 10000 cells)``.

    Examples
    --------
    >>> import pyvista as pv
    >>> describe_mesh(1, "floor", pv.Plane(i_resolution=1, j_resolution=2))
    "mesh 1 ('floor', 2 cells)"
    """
    cells = getattr(mesh, "n_cells", None)
    parts = ([repr(name)] if name else []) + ([f"{cells} cells"] if isinstance(cells, int) else [])
    return f"mesh {index}" + (f" ({', '.join(parts)})" if parts else "")


class Scene:
    """What shadekit lights and renders: meshes, lights, a camera and a window.

    Parameters
    ----------
    mesh : mesh, MeshActor, a sequence of them, or a pyvista.MultiBlock
        One or several meshes (a PyVista plotter with several actors is common); a bare
        mesh gets ``material``, a :class:`MeshActor` keeps its own.
    material : Material, optional
        Material of the bare meshes (the default Material when ``None``).
    lights : light or sequence of lights
        Any mix of shadekit lights.
    camera : Camera, optional
        ``None`` frames the meshes as ``Plotter.reset_camera()`` does with PyVista's
        default isometric view (see :meth:`Camera.framing`). A camera without a
        clipping range gets one fitted to the meshes, as VTK's
        ``ResetCameraClippingRange``.
    window_size : (width, height)
        Image size in pixels, each in 1..16384.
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

    __slots__ = ("_actors", "_background", "_camera", "_camera_given", "_lights", "_window_size")

    def __init__(
        self,
        mesh: Any,
        material: Material | None = None,
        lights: Sequence[Light] | Light = (),
        camera: Camera | None = None,
        window_size: WindowSize = (800, 600),
        background: ColorLike = (0.0, 0.0, 0.0),
    ) -> None:
        if material is not None and not isinstance(material, Material):
            raise ValidationError(f"material must be a shadekit Material, got {v.short(material)}")
        if camera is not None and not isinstance(camera, Camera):
            raise ValidationError(f"camera must be a shadekit Camera or None, got {v.short(camera)}")
        self._window_size = v.window_size("window_size", window_size)
        self._background = v.rgb("background", background)
        self._lights = validate_lights(lights)
        self._actors = _actors(mesh, material)
        self._camera_given = camera
        if camera is None:
            camera = Camera.framing(self.bounds, self._window_size)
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
        lo, hi = b[:, 0::2].min(axis=0), b[:, 1::2].max(axis=0)
        return (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]), float(lo[2]), float(hi[2]))

    @classmethod
    def from_plotter(cls, plotter: Any, renderer: int | tuple[int, int] | None = None) -> Scene:
        """Read a ``pyvista.Plotter`` (one of its renderers) into a Scene.

        See :mod:`shadekit.plotter_import` for what is read and the caveats. Props a
        Scene cannot hold (2D actors, translucent, unlit, textured or PBR actors, points
        and lines, volumes) are left out, as are the edges of ``show_edges=True``:
        :func:`shadekit.crosscheck` lists them in its report and, in a window check,
        leaves their pixels out of the comparison.

        Parameters
        ----------
        plotter : pyvista.Plotter
            A plotter with at least one visible mesh a Scene can hold.
        renderer : (row, col) or int, optional
            Which subplot to read, by its place in ``plotter.shape`` or its index in
            ``plotter.renderers``; ``None`` reads the plotter's only renderer. The Scene's
            window is that renderer's viewport.

        Returns
        -------
        Scene
            The meshes, lights (with ``AmbientLight((1, 1, 1), 1.0)`` first), camera, window
            size and background of the renderer.

        Raises
        ------
        ValidationError
            For subplots without ``renderer``, a renderer that is not one of the plotter's,
            or one without a visible mesh a Scene can hold (the message says what each
            visible prop is and why it is left out).

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> pl = pv.Plotter(off_screen=True, window_size=(64, 48))
        >>> _ = pl.add_mesh(pv.Sphere(), color="tomato", specular=0.5, smooth_shading=True)
        >>> scene = sk.Scene.from_plotter(pl)
        >>> scene.window_size, len(scene.actors), [type(lt).__name__ for lt in scene.lights][:3]
        ((64, 48), 1, ['AmbientLight', 'Headlight', 'DirectionalLight'])
        >>> pl.close()
        >>> pl = pv.Plotter(off_screen=True, window_size=(200, 100), shape=(1, 2))
        >>> _ = pl.add_mesh(pv.Sphere())
        >>> sk.Scene.from_plotter(pl, renderer=(0, 0)).window_size
        (100, 100)
        >>> pl.close()
        """
        parts = plotter_parts(plotter, renderer)
        return cls(
            parts.mesh,
            lights=parts.lights,
            camera=parts.camera,
            window_size=parts.window_size,
            background=parts.background,
        )

    def replace(self, **changes: Any) -> Scene:
        """Return a new scene with some of ``mesh``, ``material``, ``lights``, ``camera``, ``window_size``, ``background`` changed.

        The camera is the one this scene was given: when that was ``None`` (framed) or
        had no clipping range, the new scene frames or clips anew for its own meshes and
        window, as ``Plotter.reset_camera()`` would. ``material`` applies to bare meshes
        passed as ``mesh``.

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> scene = sk.Scene(pv.Sphere(), lights=sk.Headlight())
        >>> scene.replace(window_size=(64, 48)).window_size
        (64, 48)
        """
        allowed = {"mesh", "material", "lights", "camera", "window_size", "background"}
        unknown = set(changes) - allowed
        if unknown:
            raise ValidationError(f"Scene.replace accepts {sorted(allowed)}, got {sorted(unknown)}")
        args: dict[str, Any] = {
            "mesh": self._actors,
            "material": None,
            "lights": self._lights,
            "camera": self._camera_given,
            "window_size": self._window_size,
            "background": self._background,
        }
        args.update(changes)
        return Scene(**args)

    def __repr__(self) -> str:
        return (
            f"Scene({len(self._actors)} mesh(es), {len(self._lights)} light(s), "
            f"window_size={self._window_size}, camera={self._camera!r})"
        )


def scene_from_plotter(plotter: Any) -> Scene:
    """Read a ``pyvista.Plotter`` into a Scene: deprecated, call :meth:`Scene.from_plotter`.

    .. deprecated:: 0.1.0
       Kept one release as an alias; it warns with a ``DeprecationWarning``.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> pl = pv.Plotter(off_screen=True, window_size=(64, 48))
    >>> _ = pl.add_mesh(pv.Sphere())
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", DeprecationWarning)
    ...     sk.scene_from_plotter(pl).window_size
    (64, 48)
    >>> pl.close()
    """
    warnings.warn(
        "shadekit.scene_from_plotter is deprecated: use shadekit.Scene.from_plotter", DeprecationWarning, stacklevel=2
    )
    return Scene.from_plotter(plotter)
