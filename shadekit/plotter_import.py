"""A ``pyvista.Plotter`` read into the parts of a shadekit Scene: the user's own VTK pipeline, never rendered.

:meth:`Scene.from_plotter <shadekit.Scene.from_plotter>` builds its Scene from what
:func:`read_renderer` reads from one renderer of the plotter as it is now (the window
check, :mod:`shadekit.window_check`, reads every renderer the same way):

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
* its camera (clipping range included), the renderer's viewport as the window size, and
  its background colour;
* what a Scene cannot hold, as :class:`LeftOut` items with their reason
  (:data:`LEFT_OUT_REASONS`): 2D actors, translucent, textured or PBR actors, points
  and lines, volumes; ``lighting=False`` actors are held, with :func:`unlit_material`.

Caveats, where the shadekit scene cannot hold what VTK does:

* ``interpolate_before_map=True`` (PyVista's default for point scalars): VTK then maps
  the *interpolated scalar* through a colour texture per fragment. The window check reads
  that texture (``read_renderer(..., color_texture=True)``) and colours each fragment as
  VTK does; a Scene for VTK to render again (``Scene.from_plotter``) holds the *vertex
  colours*, which agree at vertices and differ inside triangles where the colormap is not
  linear (plot with ``interpolate_before_map=False`` for pixel-exact agreement there).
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
* Multisampling is not part of a Scene: a scene check renders without it, a window check
  models the window's (:mod:`shadekit.raster.multisample`).
"""

from __future__ import annotations

import dataclasses
from typing import Any, NamedTuple

import numpy as np
import pyvista as pv
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import reference
from vtkmodules.vtkCommonDataModel import vtkDataSetAttributes
from vtkmodules.vtkRenderingCore import vtkActor, vtkActor2D, vtkLight, vtkPolyDataMapper

from ._typing import WindowSize
from .camera import Camera
from .errors import ValidationError
from .lights import AmbientLight, Headlight, Light
from .material import Material
from .mesh_actor import ColorTexture, EdgeStyle, MeshActor

_COLORS = "vtk_colors"
_VTK_SURFACE, _VTK_PBR = 2, 3

#: Why a prop's pixels are left out of a window check (:func:`shadekit.crosscheck`), in the order the check
#: switches them off to measure their pixels. Keys are short names; values say what they are.
LEFT_OUT_REASONS = {
    "overlay": "overlay renderers (orientation widgets, axes)",
    "2d": "2D actors (text, scalar bars, annotations)",
    "edges": "edges (show_edges=True)",
    "translucent": "translucent actors (opacity < 1)",
    "points_lines": "points and lines (style 'points' or 'wireframe', line and vertex cells)",
    "texture": "textures",
    "pbr": "physically based rendering (pbr=True)",
    "culling": "face culling and backface properties",
    "other": "other props (volumes, images, assemblies)",
}


class LeftOut(NamedTuple):
    """A prop of a renderer that a Scene does not hold (or, for ``"edges"``, the part of one it does not).

    Attributes
    ----------
    what : str
        The prop named for a message: ``"actor 2 ('Floor(-z)', 1 cells)"``.
    reason : str
        A key of :data:`LEFT_OUT_REASONS`.
    detail : str
        The setting that puts it there: ``"opacity 0.5"``, ``"lighting=False"``.
    prop : vtkProp
        The prop itself (the window check switches it off a moment to measure its pixels).
    """

    what: str
    reason: str
    detail: str
    prop: Any

    def __str__(self) -> str:
        return f"{self.what}: {self.detail}"


def _describe(index: int, name: str, prop: Any) -> str:
    """``actor 2 ('Floor(-z)', 1 cells)``: by index, the name the user gave (not an address) and the cell count."""
    parts = [] if not name or "Addr=" in name else [repr(name)]
    mapper = prop.GetMapper() if hasattr(prop, "GetMapper") else None
    data = mapper.GetInput() if mapper is not None and hasattr(mapper, "GetInput") else None
    if data is not None and hasattr(data, "GetNumberOfCells"):
        parts.append(f"{data.GetNumberOfCells()} cells")
    elif not isinstance(prop, vtkActor):
        parts.append(type(prop).__name__)
    return f"actor {index}" + (f" ({', '.join(parts)})" if parts else "")


def _left_out_reason(actor: vtkActor) -> tuple[str, str] | None:
    """Why a visible ``vtkActor`` cannot be a mesh of a Scene: (a key of :data:`LEFT_OUT_REASONS`, the setting), or None."""
    prop = actor.GetProperty()
    data = actor.GetMapper().GetInput()
    if prop.GetRepresentation() != _VTK_SURFACE:
        return "points_lines", f"style {prop.GetRepresentationAsString().lower()!r}"
    if hasattr(data, "GetNumberOfLines"):
        polys, lines, verts = (
            data.GetNumberOfPolys() + data.GetNumberOfStrips(),
            data.GetNumberOfLines(),
            data.GetNumberOfVerts(),
        )
        if lines or verts or not polys:
            return "points_lines", f"{polys} polygons, {lines} lines, {verts} vertices"
    if prop.GetOpacity() < 1:
        return "translucent", f"opacity {prop.GetOpacity():g}"
    if prop.GetInterpolation() == _VTK_PBR:
        return "pbr", "pbr=True"
    if actor.GetTexture() is not None or prop.GetNumberOfTextures():
        return "texture", "a texture"
    if actor.GetBackfaceProperty() is not None:
        return "culling", "a backface property"
    if prop.GetBackfaceCulling() or prop.GetFrontfaceCulling():
        return "culling", "face culling"
    return None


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


def _color_texture(mapper: Any, data: Any) -> ColorTexture | None:
    """VTK's colour texture of point scalars interpolated before mapping, or None where VTK colours vertices."""
    if not mapper.GetScalarVisibility() or not mapper.GetInterpolateScalarsBeforeMapping():
        return None
    texture_mapper = vtkPolyDataMapper()
    texture_mapper.ShallowCopy(mapper)  # the same lookup table, range and array
    texture_mapper.MapScalars(data, 1.0)  # sets ColorCoordinates and ColorTextureMap where VTK uses them
    coords, image = texture_mapper.GetColorCoordinates(), texture_mapper.GetColorTextureMap()
    if coords is None or image is None:
        return None
    st = vtk_to_numpy(coords)
    if st.shape[0] != data.GetNumberOfPoints() or np.any(st[:, 1] != np.float32(0.49)):
        return None  # NaN scalars (t = 1): left to the vertex colours
    width = image.GetDimensions()[0]
    table = vtk_to_numpy(image.GetPointData().GetScalars())[:width, :3] / 255.0
    return ColorTexture(st[:, 0].astype(np.float64), table)


def unlit_material(material: Material) -> Material:
    """The material that, lit by VTK's ambient term alone, gives VTK's colour of an actor with ``lighting=False``.

    Unlit, VTK's shader writes ``ambient * ambient_color + diffuse * color`` (its light
    complexity 0; scalar colours replace both colours). A material with that as its
    ambient term and no diffuse or specular term gives the same colour under any lights
    whose ambient radiance is 1, as a plotter's (:mod:`shadekit.plotter_import`).

    Examples
    --------
    >>> import shadekit as sk
    >>> m = unlit_material(sk.Material(color=(0.5, 0.5, 0.5), ambient=0.2, diffuse=1.0, specular=0.7))
    >>> m.ambient, m.effective_ambient_color, m.diffuse, m.specular
    (1.2, (0.5, 0.5, 0.5), 0.0, 0.0)
    """
    ka = np.broadcast_to(np.asarray(material.ambient, dtype=np.float64), (3,))
    kd = np.broadcast_to(np.asarray(material.diffuse, dtype=np.float64), (3,))
    total = ka + kd
    mixed = ka * np.asarray(material.effective_ambient_color) + kd * np.asarray(material.color)
    color = np.divide(mixed, total, out=np.zeros(3), where=total > 0)
    ambient: float | tuple[float, float, float] = (
        float(total[0]) if np.all(total == total[0]) else (float(total[0]), float(total[1]), float(total[2]))
    )
    return dataclasses.replace(
        material,
        ambient=ambient,
        ambient_color=(float(color[0]), float(color[1]), float(color[2])),
        diffuse=0.0,
        specular=0.0,
    )


def _edges_not_modelled(actor: vtkActor) -> str:
    """Why the edges of a visible surface with ``show_edges=True`` are not modelled ("" when they are).

    :mod:`shadekit.raster.edges` models VTK's edges of polygons; not its fake tubes, the
    edge flags that hide some edges, or the edges inside triangle strips.
    """
    prop = actor.GetProperty()
    data = actor.GetMapper().GetInput()
    if prop.GetRenderLinesAsTubes():
        return "show_edges=True with render_lines_as_tubes=True"
    if data.GetPointData().GetAttribute(vtkDataSetAttributes.EDGEFLAG) is not None:
        return "show_edges=True with edge flags (vtkDataSetAttributes EDGEFLAG)"
    if hasattr(data, "GetNumberOfStrips") and data.GetNumberOfStrips():
        return "show_edges=True on triangle strips"
    return ""


def _edge_style(actor: vtkActor) -> EdgeStyle:
    prop = actor.GetProperty()
    return EdgeStyle(prop.GetEdgeColor(), prop.GetLineWidth(), prop.GetEdgeOpacity())


def _mesh_actor(what: str, actor: vtkActor, color_texture: bool, edges: bool = False) -> MeshActor:
    mapper = actor.GetMapper()
    data = pv.wrap(mapper.GetInput())
    if data is None or data.n_points == 0:
        raise ValidationError(f"{what} has no mesh on its mapper")
    colors = _vertex_colors(mapper, data)
    texture = _color_texture(mapper, data) if color_texture and colors is not None and colors[0] == "point" else None
    matrix = pv.array_from_vtkmatrix(actor.GetMatrix())
    data = data.copy(deep=False) if np.allclose(matrix, np.eye(4)) else data.transform(matrix, inplace=False)
    if colors is not None:
        (data.point_data if colors[0] == "point" else data.cell_data)[_COLORS] = colors[1]
    normals = data.GetPointData().GetNormals()
    if normals is not None:
        data.point_data["Normals"] = vtk_to_numpy(normals)
    material = Material.from_vtk(actor.GetProperty())
    return MeshActor(
        data,
        material if actor.GetProperty().GetLighting() else unlit_material(material),
        scalars=None if colors is None else _COLORS,
        rgb=True,
        preference="point" if colors is None else colors[0],
        normals="mesh" if normals is not None else "pymeshlab",
        color_texture=texture,
        edges=_edge_style(actor) if edges else None,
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


#: VTK's interpolation of an actor, as the shading that predicts its pixels: VTK 9.7 lights "Gouraud" per
#: fragment, as Phong (``docs/vtk_departures.md``).
_PREDICTED_SHADING = {0: "flat", 1: "phong", 2: "phong"}


def predicted_shading(actor: vtkActor) -> str:
    """The shading that predicts a VTK actor's pixels: ``"flat"`` for flat interpolation, else ``"phong"``.

    VTK 9.7 lights Gouraud per fragment, as Phong (``docs/vtk_departures.md``).

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True)
    >>> predicted_shading(pl.add_mesh(pv.Sphere())), predicted_shading(pl.add_mesh(pv.Cube(), smooth_shading=True))
    ('flat', 'phong')
    >>> pl.close()
    """
    return _PREDICTED_SHADING.get(actor.GetProperty().GetInterpolation(), "phong")


class RendererParts(NamedTuple):
    """One renderer of a plotter read for a check: the Scene's parts, what is left out, and where it draws.

    Attributes
    ----------
    parts : PlotterParts
        The Scene's keyword arguments (``window_size`` is the renderer's viewport in pixels).
    shadings : tuple of str
        Per mesh, the shading that predicts VTK's pixels: ``"flat"`` for flat interpolation,
        ``"phong"`` for VTK's Gouraud and Phong (both lit per fragment in VTK 9.7).
    left_out : tuple of LeftOut
        The visible props (or parts of them) the Scene does not hold.
    number : int
        The renderer's index in ``plotter.renderers``.
    location : (row, col)
        Its place in the plotter's grid of subplots.
    viewport : (x, y, width, height)
        Its pixels in the window, ``(x, y)`` the lower-left corner (as VTK counts, y up).
    """

    parts: PlotterParts
    shadings: tuple[str, ...]
    left_out: tuple[LeftOut, ...]
    number: int
    location: tuple[int, int]
    viewport: tuple[int, int, int, int]


def _renderers(plotter: Any) -> Any:
    renderers = getattr(plotter, "renderers", None)
    if renderers is None or not hasattr(plotter, "renderer") or not hasattr(plotter, "window_size"):
        raise ValidationError(f"expected a pyvista.Plotter, got {type(plotter).__name__}")
    return renderers


def renderer_index(plotter: Any, renderer: int | tuple[int, int] | None) -> int:
    """The index in ``plotter.renderers`` of ``renderer``: an index, a ``(row, col)`` of the subplots, or None.

    ``None`` takes the plotter's only renderer; a plotter with subplots must say which.

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True, shape=(1, 2))
    >>> renderer_index(pl, (0, 1)), renderer_index(pl, 0)
    (1, 0)
    >>> pl.close()
    """
    renderers = _renderers(plotter)
    count = len(renderers)
    if renderer is None:
        if count == 1:
            return 0
        raise ValidationError(
            f"the plotter has {count} renderers (subplots of shape {tuple(plotter.shape)}); pass renderer=(row, col) "
            f"or an index 0..{count - 1} to read one"
        )
    if isinstance(renderer, (int, np.integer)) and not isinstance(renderer, bool) and 0 <= renderer < count:
        return int(renderer)
    if isinstance(renderer, tuple) and len(renderer) == 2 and all(isinstance(i, (int, np.integer)) for i in renderer):
        try:
            index = int(renderers.loc_to_index(renderer))
        except (IndexError, ValueError, TypeError):
            index = -1
        if 0 <= index < count:
            return index
    raise ValidationError(
        f"renderer must be a (row, col) of the plotter's subplots of shape {tuple(plotter.shape)} or an index "
        f"0..{count - 1}, got {renderer!r}"
    )


def viewport_pixels(viewport: Any, window_size: tuple[int, int]) -> tuple[int, int, int, int]:
    """A renderer's normalised viewport in window pixels ``(x, y, width, height)``, as VTK rounds it.

    VTK rounds each corner to the nearest pixel (``vtkViewport::GetTiledSizeAndOrigin``).

    Examples
    --------
    >>> viewport_pixels((0.5, 0.0, 1.0, 1.0), (301, 200))
    (151, 0, 150, 200)
    """
    w, h = window_size
    x0, y0, x1, y1 = (int(c * size + 0.5) for c, size in zip(viewport, (w, h, w, h)))
    return x0, y0, x1 - x0, y1 - y0


def read_renderer(
    plotter: Any, renderer: int | tuple[int, int] | None = None, color_texture: bool = False, edges: bool = False
) -> RendererParts:
    """Read one renderer of a ``pyvista.Plotter`` for a check: a Scene's parts and what is left out of it.

    Every visible prop is either a mesh of the Scene or left out with its reason
    (:data:`LEFT_OUT_REASONS`); a mesh with ``show_edges=True`` is both: its surface is
    read and its edges are left out. A renderer with nothing a Scene can hold is refused
    with what was left out and why. With ``color_texture``, point scalars that VTK
    interpolates before mapping (PyVista's default) get VTK's colour texture
    (:class:`~shadekit.mesh_actor.ColorTexture`), so that shadekit colours each fragment
    as VTK does; without it they are vertex colours, which VTK's side of a scene check
    renders the same way. With ``edges``, the edges of ``show_edges=True`` become the
    mesh's :class:`~shadekit.mesh_actor.EdgeStyle` (:mod:`shadekit.raster.edges`, which
    shadekit draws as VTK does) and are no longer left out, but where that model does not
    cover them (``render_lines_as_tubes``, edge flags, triangle strips).

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True, window_size=(64, 48))
    >>> _ = pl.add_mesh(pv.Sphere(), smooth_shading=True, show_edges=True)
    >>> _ = pl.add_floor()
    >>> read = read_renderer(pl)
    >>> read.shadings, [str(item) for item in read.left_out]
    (('phong', 'flat'), ['actor 0 (1680 cells): show_edges=True'])
    >>> pl.close()
    """
    renderers = _renderers(plotter)
    index = renderer_index(plotter, renderer)
    ren = renderers[index]
    names = {prop.__this__: name for name, prop in ren.actors.items()}  # by the VTK object, not the wrapper
    meshes: list[MeshActor] = []
    shadings: list[str] = []
    left_out: list[LeftOut] = []
    props = ren.GetViewProps()
    for k in range(props.GetNumberOfItems()):
        prop = props.GetItemAsObject(k)
        if not prop.GetVisibility():
            continue
        what = _describe(k, names.get(prop.__this__, ""), prop)
        if not isinstance(prop, vtkActor) or prop.GetMapper() is None:
            reason = "2d" if isinstance(prop, vtkActor2D) else "other"
            left_out.append(LeftOut(what, reason, type(prop).__name__, prop))
            continue
        prop.GetMapper().Update()  # runs the mapper's input pipeline (PyVista's active-scalars filter); renders nothing
        why = _left_out_reason(prop)
        if why is not None:
            left_out.append(LeftOut(what, *why, prop))
            continue
        shown = bool(prop.GetProperty().GetEdgeVisibility())
        not_modelled = _edges_not_modelled(prop) if shown and edges else "show_edges=True"
        meshes.append(_mesh_actor(what, prop, color_texture, edges=shown and not not_modelled))
        shadings.append(predicted_shading(prop))
        if shown and not_modelled:
            left_out.append(LeftOut(what, "edges", not_modelled, prop))
    if not meshes:
        listed = "; ".join(map(str, left_out))
        raise ValidationError("the plotter has no visible mesh a Scene can hold" + (f" ({listed})" if listed else ""))
    window = (int(plotter.window_size[0]), int(plotter.window_size[1]))
    viewport = viewport_pixels(ren.GetViewport(), window)
    size = (max(viewport[2], 1), max(viewport[3], 1))
    parts = PlotterParts(
        mesh=meshes,
        lights=_lights(ren),
        camera=_camera(ren, size),
        window_size=size,
        background=tuple(ren.GetBackground()),
    )
    location = tuple(int(i) for i in renderers.index_to_loc(index)) if len(renderers) > 1 else (0, 0)
    return RendererParts(parts, tuple(shadings), tuple(left_out), index, location, viewport)  # type: ignore[arg-type]


def plotter_parts(plotter: Any, renderer: int | tuple[int, int] | None = None) -> PlotterParts:
    """Read a ``pyvista.Plotter`` (one renderer) into the parts of a :class:`shadekit.Scene`.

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
    return read_renderer(plotter, renderer).parts
