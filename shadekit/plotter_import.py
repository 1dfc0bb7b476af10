"""A ``pyvista.Plotter`` read into the parts of a shadekit Scene: the user's own VTK pipeline, never rendered.

:meth:`Scene.from_plotter <shadekit.Scene.from_plotter>` builds its Scene from what
:func:`plotter_parts` reads from the plotter's active renderer as it is now:

* every visible mesh actor, with its transform applied to the points (and normals),
  its ``vtkProperty`` (:meth:`Material.from_vtk`) and its scalar colouring: the colours
  come from the mapper's own lookup table, through VTK's own ``MapScalars``, one per
  point or per cell as the mapper colours them;
* the normals VTK renders with: the active point normals of the mapper's input (such
  as those ``smooth_shading=True`` gives). A mesh without them gets pymeshlab's point
  normals, which :func:`shadekit.render_vtk` then hands to VTK as well;
* its lights, the default light kit (a headlight and four camera lights) and
  headlights included, plus ``AmbientLight((1, 1, 1), 1.0)``: VTK's ambient term is
  ``ambient * ambient_color`` whatever the lights, which is ``k_a * ambient_color * L_a``
  with ``L_a = 1``;
* its camera (clipping range included), window size and background colour.

Caveats, where the shadekit scene cannot hold what VTK does:

* ``interpolate_before_map=True`` (PyVista's default for point scalars): VTK then maps
  the *interpolated scalar* through a colour texture per fragment, while shadekit (and
  :func:`render_vtk`) interpolate the *vertex colours*; the colours agree at vertices
  and differ inside triangles where the colormap is not linear. Plot with
  ``interpolate_before_map=False`` for pixel-exact agreement.
* Interpolation (flat, Gouraud, Phong) belongs to each VTK actor, but a shadekit render
  takes one ``shading`` for the whole scene: pass the one the plotter used (PyVista's
  ``smooth_shading=True`` is ``"phong"``, the default is ``"flat"``).
* Without point normals VTK's Gouraud/Phong lights with the face normal (from screen
  derivatives), shadekit with pymeshlab's smooth normals: there the renders differ on
  purpose, since shadekit hands VTK the same normals it uses itself.
* Switched-off lights give no light, but VTK still counts some of them when it decides
  whether a lone headlight takes its shortcut (see ``docs/vtk_departures.md``): those
  become lights of intensity 0, which shadekit counts the same way; the others are left out.
* User cell normals on the input are replaced by shadekit's geometric cell normals; a
  non-uniform scale in an actor's transform interpolates normalised normals (VTK
  interpolates the transformed, unnormalised ones).
* 2D actors (scalar bars, text), volumes, multisampling and FXAA are not part of a
  Scene; render the plotter with ``multi_samples=0`` to compare pixel by pixel.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import pyvista as pv
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import reference
from vtkmodules.vtkRenderingCore import vtkActor, vtkLight, vtkPolyDataMapper

from ._typing import WindowSize
from .camera import Camera
from .errors import ValidationError
from .lights import AmbientLight, Headlight, Light
from .material import Material
from .mesh_actor import MeshActor

_COLORS = "vtk_colors"
_VTK_SURFACE, _VTK_PBR = 2, 3


def _unsupported(name: str, actor: vtkActor) -> list[str]:
    """The VTK settings of ``actor`` that a shadekit scene cannot represent."""
    prop = actor.GetProperty()
    found = []
    if prop.GetRepresentation() != _VTK_SURFACE:
        found.append(f"representation {prop.GetRepresentationAsString()!r} (only 'Surface')")
    if prop.GetOpacity() < 1:
        found.append(f"opacity {prop.GetOpacity()} (only 1)")
    if prop.GetEdgeVisibility():
        found.append("show_edges=True")
    if not prop.GetLighting():
        found.append("lighting=False")
    if prop.GetInterpolation() == _VTK_PBR:
        found.append("physically based rendering (pbr=True)")
    if actor.GetTexture() is not None or prop.GetNumberOfTextures():
        found.append("a texture")
    if actor.GetBackfaceProperty() is not None:
        found.append("a backface property")
    if prop.GetBackfaceCulling() or prop.GetFrontfaceCulling():
        found.append("face culling")
    return [f"actor {name!r}: {what}" for what in found]


def _vertex_colors(mapper: Any, data: Any) -> tuple[str, np.ndarray] | None:
    """The mapper's scalar colours as VTK maps them at the vertices (or cells): (association, uint8 RGB)."""
    if not mapper.GetScalarVisibility():
        return None
    vertex_mapper = vtkPolyDataMapper()
    vertex_mapper.ShallowCopy(mapper)  # the same lookup table, range, scalar mode and array
    vertex_mapper.SetInterpolateScalarsBeforeMapping(False)  # colours, not texture coordinates
    cell_flag = reference(0)
    colors = vertex_mapper.MapScalars(data, 1.0, cell_flag)  # type: ignore[call-overload]  # VTK's stub lacks it
    if colors is None:
        return None
    if int(cell_flag) not in (0, 1):
        raise ValidationError("colouring by field data is not supported; colour by point or cell data")
    return ("cell" if int(cell_flag) == 1 else "point"), vtk_to_numpy(colors)[:, :3].copy()


def _mesh_actor(name: str, actor: vtkActor) -> MeshActor:
    mapper = actor.GetMapper()
    mapper.Update()  # runs the mapper's input pipeline (PyVista's active-scalars filter); renders nothing
    data = pv.wrap(mapper.GetInput())
    if data is None or data.n_points == 0:
        raise ValidationError(f"actor {name!r} has no mesh on its mapper")
    colors = _vertex_colors(mapper, data)
    matrix = pv.array_from_vtkmatrix(actor.GetMatrix())
    data = data.copy(deep=False) if np.allclose(matrix, np.eye(4)) else data.transform(matrix, inplace=False)
    if colors is not None:
        (data.point_data if colors[0] == "point" else data.cell_data)[_COLORS] = colors[1]
    normals = data.GetPointData().GetNormals()
    if normals is not None:
        data.point_data["Normals"] = vtk_to_numpy(normals)
    return MeshActor(
        data,
        Material.from_vtk(actor.GetProperty()),
        scalars=None if colors is None else _COLORS,
        rgb=True,
        preference="point" if colors is None else colors[0],
        normals="mesh" if normals is not None else "pymeshlab",
    )


def _lights(renderer: Any) -> list[Light]:
    """The renderer's lights; a switched-off light that VTK counts becomes a light of intensity 0.

    VTK's lone-headlight shortcut is off as soon as a light follows the first light switched
    on, or a positional light stands anywhere, switched on or not (vtkOpenGLRenderer's light
    complexity); a shadekit light of intensity 0 has the same effect and adds no light.
    """
    lights: list[Light] = [AmbientLight((1.0, 1.0, 1.0), 1.0)]
    seen_on = False
    for light in renderer.GetLights():
        if light.GetSwitch():
            seen_on = True
            lights.append(Light.from_vtk(light))
        elif seen_on or light.GetPositional():
            dark = vtkLight()
            dark.DeepCopy(light)
            dark.SetSwitch(True)
            dark.SetIntensity(0.0)
            lights.append(Light.from_vtk(dark))
    if not seen_on and renderer.GetAutomaticLightCreation():
        lights.append(Headlight())  # what vtkRenderer::CreateLight adds at the first render
    return lights


def _camera(renderer: Any, window_size: tuple[int, int]) -> Camera:
    """The camera the plotter renders with.

    PyVista frames a camera nobody has set at its first render (reading ``Plotter.camera``
    would do it now, changing the plotter): that framing is VTK's ``ResetCamera`` along
    PyVista's default view, which :meth:`Camera.framing` reproduces.
    """
    camera = getattr(renderer, "camera", None) or renderer.GetActiveCamera()
    if getattr(camera, "is_set", True):
        return Camera.from_vtk(camera)
    position, focal_point, view_up = renderer.get_default_cam_pos()
    return Camera.framing(
        renderer.ComputeVisiblePropBounds(),
        window_size,
        direction=np.subtract(focal_point, position),
        view_up=view_up,
        view_angle=camera.GetViewAngle(),
        parallel_projection=bool(camera.GetParallelProjection()),
    )


class PlotterParts(NamedTuple):
    """What a plotter holds, as the keyword arguments of :class:`shadekit.Scene`."""

    mesh: list[MeshActor]
    lights: list[Light]
    camera: Camera
    window_size: WindowSize
    background: tuple[float, float, float]


def plotter_parts(plotter: Any) -> PlotterParts:
    """Read a ``pyvista.Plotter`` (its active renderer) into the parts of a :class:`shadekit.Scene`.

    :meth:`Scene.from_plotter <shadekit.Scene.from_plotter>` is the public way in; see
    it for the parameters and errors, and the module documentation for what is read.

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True, window_size=(64, 48))
    >>> _ = pl.add_mesh(pv.Sphere())
    >>> parts = plotter_parts(pl)
    >>> len(parts.mesh), parts.window_size
    (1, (64, 48))
    >>> pl.close()
    """
    renderers = getattr(plotter, "renderers", None)
    if renderers is None or not hasattr(plotter, "renderer"):
        raise ValidationError(f"expected a pyvista.Plotter, got {type(plotter).__name__}")
    if len(renderers) > 1:
        raise ValidationError(f"the plotter has {len(renderers)} renderers (subplots); shadekit reads one")
    renderer = plotter.renderer
    items = [
        (name, prop)
        for name, prop in renderer.actors.items()
        if isinstance(prop, vtkActor) and prop.GetVisibility() and prop.GetMapper() is not None
    ]
    if not items:
        raise ValidationError("the plotter has no visible mesh actor")
    problems = [p for name, actor in items for p in _unsupported(name, actor)]
    if problems:
        raise ValidationError("shadekit cannot represent these VTK settings: " + "; ".join(problems))
    actors = [_mesh_actor(name, actor) for name, actor in items]
    window_size = (int(plotter.window_size[0]), int(plotter.window_size[1]))
    return PlotterParts(
        mesh=actors,
        lights=_lights(renderer),
        camera=_camera(renderer, window_size),
        window_size=window_size,
        background=tuple(renderer.GetBackground()),
    )
