"""VTK's side of the cross-check: the same scene rendered by VTK's own OpenGL, offscreen.

This is the only module of shadekit that renders with VTK. One pipeline
(:class:`VTKPipeline`: a ``vtkRenderWindow`` with ``SetOffScreenRendering(1)``, a
``vtkRenderer``, one ``vtkActor`` per mesh with a ``vtkPolyDataMapper`` per kind of
normals) is built per call and reused by every pass, and by every shading
(:meth:`VTKPipeline.set_shading` switches the lit pass; the cross-check renders all its
shadings in one window):

* the lit render (:func:`render_vtk`), VTK's own lighting of the scene;
* unlit renders of given colours (:meth:`VTKPipeline.vertex_colors`, and the cell-id pass);
* ``vtkValuePass`` renders of point-data arrays (positions, normals), one float
  component per pass, for :func:`vtk_gbuffer`.

:meth:`VTKGBuffer.to_gbuffer` (:mod:`shadekit.vtk_pixels`) turns VTK's per-pixel surface
into shadekit's :class:`~shadekit.GBuffer`, so that shadekit's shaders can light VTK's own pixels.

Both sides light the same surface: the point normals of
:meth:`MeshActor.surface() <shadekit.MeshActor.surface>` (pymeshlab's, or the mesh's own)
are handed to VTK as point ``Normals``, the cell normals as cell ``Normals`` for flat
shading, and the colours of :meth:`MeshActor.colors() <shadekit.MeshActor.colors>` as
8-bit RGB scalars that VTK uses directly. VTK's ambient term ignores lights, so the
scene's ambient radiance ``L_a`` (its :class:`~shadekit.AmbientLight` s) is folded into
each property's ambient colour, and ``model="vtk"`` reproduces
``k_a * ambient_color * L_a``. Multisampling and FXAA are off and no light is created
automatically, so every pixel comes from exactly one fragment of the scene.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Sequence
from typing import Any

import numpy as np
import pyvista as pv
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkVersion
from vtkmodules.vtkRenderingCore import (
    vtkActor,
    vtkPolyDataMapper,
    vtkProperty,
    vtkRenderer,
    vtkRenderWindow,
    vtkWindowToImageFilter,
)

from . import _validate as v
from ._arrays import unit_rows
from ._typing import ArrayLike
from .colors import rgb_to_uint8
from .errors import RenderError, ShadekitError, ValidationError
from .light_packing import ambient_radiance, direct_light_count, direct_lights
from .lights import VTK_MAX_LIGHTS
from .material import Material
from .scene import MeshActor, Scene, check_scene, describe_mesh
from .shading import SHADINGS
from .vtk_pixels import POSITIONS, VTKGBuffer, front_facing, ray_fragments

#: Cell ids are packed into 24-bit RGB (0 is the background).
MAX_CELLS = 2**24 - 1
#: The most lights VTK is given in one render (:data:`shadekit.lights.VTK_MAX_LIGHTS`).
MAX_VTK_LIGHTS = VTK_MAX_LIGHTS

_POINT, _CELL = "point", "cell"
_POSITION, _NORMAL, _RGB = "sk_position", "sk_normal", "sk_rgb"
_VALUE_PASS_POINT_DATA = 3  # VTK_SCALAR_MODE_USE_POINT_FIELD_DATA


def _start_window(size: tuple[int, int]) -> vtkRenderWindow:
    """An initialised offscreen render window, or a :class:`RenderError` saying why not.

    VTK's OpenGL module is loaded here, at the first render, not when shadekit is imported:
    importing it registers the OpenGL implementations of the render window's factory.
    """
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(*size)
    window.Initialize()
    if not window.GetInitialized():
        raise RenderError(
            f"VTK could not start an offscreen OpenGL context ({window.GetClassName()}); VTK needs OpenGL 3.2 or "
            "later through EGL, OSMesa or X. On a machine without a display install Mesa's EGL (libegl1) or "
            "OSMesa (libosmesa6), or use a VTK wheel built for it."
        )
    return window


#: What :func:`gl_info` found, once per process (a render window reports it; it does not change).
_GL_INFO: dict[str, str] = {}


def gl_info() -> dict[str, str]:
    """Report which OpenGL VTK renders with here: backend, window class, vendor, renderer, version.

    Asked once per process: from a window of its own, or from the first
    :class:`VTKPipeline` that reported it (:meth:`VTKPipeline.gl_info`).

    Raises
    ------
    RenderError
        When no offscreen OpenGL context can start.

    Examples
    --------
    >>> import shadekit as sk
    >>> info = sk.gl_info()
    >>> sorted(info)
    ['backend', 'renderer', 'vendor', 'version', 'vtk_version', 'window']
    """
    if not _GL_INFO:
        window = _start_window((1, 1))
        window.AddRenderer(vtkRenderer())
        window.Render()
        _window_info(window)
        window.Finalize()
    return dict(_GL_INFO)


def _window_info(window: vtkRenderWindow) -> None:
    """Fill :data:`_GL_INFO` from a window that has rendered."""
    report = window.ReportCapabilities()
    found = dict(re.findall(r"OpenGL (vendor|renderer|version) string:\s*([^\n]*)", report))
    _GL_INFO.update(
        backend=window.GetRenderingBackend(),
        window=window.GetClassName(),
        vendor=found.get("vendor", "").strip(),
        renderer=found.get("renderer", "").strip(),
        version=found.get("version", "").strip(),
        vtk_version=vtkVersion.GetVTKVersion(),
    )


def _rgb3(value: Any) -> np.ndarray:
    return np.broadcast_to(np.asarray(value, dtype=np.float64), (3,))


def _vtk_property(material: Material, ambient_radiance: np.ndarray, scalar_colors: bool) -> vtkProperty:
    """``material.to_vtk()`` with the scene's ``L_a`` folded into the ambient term.

    VTK's shader computes ``ambient * ambient_color`` whatever the lights, so it gets
    the product ``k_a * ambient_color * L_a`` (coefficient 1, the product as colour:
    colours are not clamped, coefficients are). With scalar colours VTK replaces the
    ambient and diffuse colours by the scalars, so only grey coefficients and a grey
    ``L_a`` can be handed over there, in the coefficients.
    """
    prop = material.to_vtk()
    k_a = _rgb3(material.ambient) * ambient_radiance
    if not scalar_colors:
        prop.SetAmbient(1.0)
        prop.SetAmbientColor(*(k_a * _rgb3(material.effective_ambient_color)))
        return prop
    for name, k, what in (
        ("diffuse", _rgb3(material.diffuse), "coefficient"),
        ("ambient", k_a, "coefficient or a coloured ambient light"),
    ):
        if np.ptp(k) > 0:
            raise RenderError(
                f"with scalar colours VTK replaces the {name} colour, so it cannot apply a per-RGB {name} {what} "
                f"(got {tuple(float(x) for x in k)})"
            )
    if k_a[0] > 1:
        raise RenderError(
            f"VTK clamps the ambient coefficient to 1; with scalar colours it cannot show k_a L_a = {k_a[0]!r}"
        )
    prop.SetAmbient(float(k_a[0]))
    return prop


_INTERPOLATION = {
    "flat": "SetInterpolationToFlat",
    "gouraud": "SetInterpolationToGouraud",
    "phong": "SetInterpolationToPhong",
}


class _VTKActor:
    """One mesh of the scene in VTK: its polydata (with shadekit's normals), mappers, actor and properties.

    Flat shading gets polydata with cell normals only, Gouraud and Phong one with point
    normals (a flat render never sees point normals); each is built, with its own mapper
    (and so its own buffers on the GPU), the first time a shading needs it, and
    :meth:`set_shading` switches between them without rebuilding either.
    """

    def __init__(self, actor: MeshActor, ambient_radiance: np.ndarray) -> None:
        self.source = actor
        self.surface = actor.surface()
        colors = actor.colors()
        self.color_association = None if colors is None else colors[0]
        self._rgb = None if colors is None else rgb_to_uint8(colors[1])
        self._variants: dict[bool, tuple[pv.PolyData, vtkPolyDataMapper]] = {}
        self.actor = vtkActor()
        self.lit_property = _vtk_property(actor.material, ambient_radiance, colors is not None)
        self.unlit_property = vtkProperty()  # lighting off outputs ambient + diffuse colour: exactly the colour
        self.unlit_property.LightingOff()
        self.unlit_property.SetAmbient(0.0)
        self.unlit_property.SetDiffuse(1.0)

    def _variant(self, flat: bool) -> tuple[pv.PolyData, vtkPolyDataMapper]:
        if flat not in self._variants:
            surf = self.surface
            data = pv.PolyData()
            data.points = surf.points
            data.SetPolys(self.source.mesh.GetPolys())
            data.point_data[_POSITION] = surf.points
            if flat:  # flat shading never needs point normals
                data.cell_data["Normals"] = surf.cell_normals
                data.GetCellData().SetActiveNormals("Normals")
            else:
                data.point_data[_NORMAL] = surf.shader_normals
                data.point_data["Normals"] = surf.shader_normals
                data.GetPointData().SetActiveNormals("Normals")
            if self._rgb is not None:
                (data.point_data if self.color_association == _POINT else data.cell_data)[_RGB] = self._rgb
            mapper = vtkPolyDataMapper()
            mapper.SetInputData(data)
            self._variants[flat] = data, mapper
        return self._variants[flat]

    def set_shading(self, shading: str) -> None:
        """Light with VTK's interpolation for ``shading``, on the polydata that shading needs."""
        self.data, self.mapper = self._variant(shading == "flat")
        self.actor.SetMapper(self.mapper)
        getattr(self.lit_property, _INTERPOLATION[shading])()

    def show_colors(self, association: str | None, name: str | None, lit: bool) -> None:
        """Colour by the uint8 RGB array ``name`` of ``association`` data (or not at all), lit or unlit."""
        self.actor.SetProperty(self.lit_property if lit else self.unlit_property)
        if association is None or name is None:
            self.mapper.ScalarVisibilityOff()
            return
        self.mapper.ScalarVisibilityOn()
        self.mapper.SetColorModeToDirectScalars()
        if association == _POINT:
            self.mapper.SetScalarModeToUsePointFieldData()
        else:
            self.mapper.SetScalarModeToUseCellFieldData()
        self.mapper.SelectColorArray(name)
        self.mapper.Modified()


def _scatter(mask: np.ndarray, values: np.ndarray, width: int | None) -> np.ndarray:
    out = np.zeros(mask.shape + (() if width is None else (width,)), dtype=values.dtype)
    out[mask] = values
    return out


class VTKPipeline:
    """A scene built once in VTK, rendered by several passes (lit, unlit colours, value passes).

    Parameters
    ----------
    scene : Scene
        What to render.
    shading : {"flat", "gouraud", "phong"}
        VTK's interpolation for the lit pass. VTK 9.7 lights every fragment in all three:
        flat uses the cell normal, Gouraud and Phong the interpolated point normal.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), lights=sk.Headlight(), window_size=(64, 48))
    >>> with sk.VTKPipeline(scene) as vtk_scene:
    ...     vtk_scene.lit().shape
    (48, 64, 3)
    """

    def __init__(self, scene: Scene, shading: str = "phong") -> None:
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (before any VTK object: the OpenGL classes VTK renders)

        check_scene(scene)
        shading = v.choice("shading", shading, SHADINGS)
        self.scene = scene
        n_cells = sum(a.mesh.n_cells for a in scene.actors)
        if n_cells > MAX_CELLS:
            raise RenderError(f"the scene has {n_cells} cells; the id pass packs at most {MAX_CELLS} into RGB")
        n_lights = direct_light_count(scene.lights)
        if n_lights > MAX_VTK_LIGHTS:
            raise RenderError(
                f"the scene has {n_lights} lights for VTK (area lights count their samples); VTK writes every light "
                "into its fragment shader, whose uniforms OpenGL limits (Mesa's llvmpipe: 4096 vectors, VTK uses 7 "
                f"per light): at most {MAX_VTK_LIGHTS} are rendered. Use fewer AreaLight samples or fewer lights"
            )
        ambient = ambient_radiance(scene.lights)
        lights = [light.to_vtk() for light in direct_lights(scene.lights)]  # area lights as their samples
        self.actors = []
        for k, a in enumerate(scene.actors):
            try:
                self.actors.append(_VTKActor(a, ambient))
            except ShadekitError as error:  # e.g. a material VTK cannot hold: say which mesh has it
                raise type(error)(f"{describe_mesh(k, None, a.mesh)}: {error}") from None
        self.window = _start_window(scene.window_size)
        self.renderer = vtkRenderer()
        self.renderer.AutomaticLightCreationOff()
        self.renderer.SetUseFXAA(False)
        self.renderer.SetActiveCamera(scene.camera.to_vtk())
        for light in lights:
            self.renderer.AddLight(light)
        for a in self.actors:
            self.renderer.AddActor(a.actor)
        self.window.AddRenderer(self.renderer)
        self._gbuffer: VTKGBuffer | None = None
        self._value_passes: tuple[Any, ...] | None = None
        self.set_shading(shading)

    def set_shading(self, shading: str) -> None:
        """Switch the lit pass to another shading, in the same window (nothing is rebuilt that was built once).

        VTK rasterizes the same pixels whatever the shading, so the ids and positions of
        :meth:`gbuffer` read before are kept; its normals (which depend on the shading) are
        read again when asked for.

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> scene = sk.Scene(pv.Sphere(), lights=sk.Headlight(), window_size=(64, 48))
        >>> with sk.VTKPipeline(scene, "flat") as pipe:
        ...     flat = pipe.lit()
        ...     pipe.set_shading("phong")
        ...     bool((pipe.lit() == sk.render_vtk(scene, "phong")).all())
        True
        """
        self.shading = v.choice("shading", shading, SHADINGS)
        for a in self.actors:
            a.set_shading(self.shading)
        known = self._gbuffer
        if known is not None and known.shading != self.shading:
            self._gbuffer = dataclasses.replace(known, normal=None, shading=self.shading)

    def gl_info(self) -> dict[str, str]:
        """:func:`gl_info`, read from this pipeline's window when not known yet (no window of its own).

        Ask it after the pipeline's renders: reading the capabilities can leave the
        context so that later renders of the window draw nothing.

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> with sk.VTKPipeline(sk.Scene(pv.Sphere(), window_size=(16, 12))) as pipe:
        ...     pipe.gl_info() == sk.gl_info()
        True
        """
        if not _GL_INFO:
            self.window.Render()
            _window_info(self.window)
        return dict(_GL_INFO)

    def __enter__(self) -> VTKPipeline:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        """Release the OpenGL context."""
        self.window.Finalize()

    # -- passes ----------------------------------------------------------------------
    def _grab(self) -> np.ndarray:
        grab = vtkWindowToImageFilter()
        grab.SetInput(self.window)
        grab.SetInputBufferTypeToRGB()
        grab.ReadFrontBufferOff()
        grab.ShouldRerenderOff()
        grab.Update()
        w, h = self.scene.window_size
        image = vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars()).reshape(h, w, 3)
        return np.ascontiguousarray(image[::-1])

    def _render(self, background: Sequence[float]) -> np.ndarray:
        self.renderer.SetBackground(*background)
        self.window.Render()
        return self._grab()

    def lit(self) -> np.ndarray:
        """Render the scene with VTK's lighting: uint8 ``(H, W, 3)``, row 0 at the top (as ``Plotter.screenshot()``).

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> with sk.VTKPipeline(sk.Scene(pv.Sphere(), lights=sk.Headlight(), window_size=(64, 48))) as pipe:
        ...     image = pipe.lit()
        >>> image.dtype, int(image[24, 32].max()) > 0
        (dtype('uint8'), True)
        """
        for a in self.actors:
            a.show_colors(a.color_association, _RGB, lit=True)
        return self._render(self.scene.background)

    def unlit(
        self, colors: Sequence[tuple[str, np.ndarray]], background: Sequence[float] = (0.0, 0.0, 0.0)
    ) -> np.ndarray:
        """Render given uint8 colours with lighting off: VTK interpolates point colours, repeats cell colours.

        Parameters
        ----------
        colors : sequence of (association, (N, 3) uint8)
            One per actor: ``"point"`` or ``"cell"`` and the RGB values.
        background : RGB
            Background colour.

        Examples
        --------
        >>> import numpy as np, pyvista as pv, shadekit as sk
        >>> cube = pv.Cube()
        >>> with sk.VTKPipeline(sk.Scene(cube, window_size=(64, 48))) as pipe:
        ...     image = pipe.unlit([("cell", np.full((cube.n_cells, 3), 200, np.uint8))])
        >>> image[24, 32].tolist(), image[0, 0].tolist()
        ([200, 200, 200], [0, 0, 0])
        """
        if len(colors) != len(self.actors):
            raise ValidationError(f"expected colours for {len(self.actors)} meshes, got {len(colors)}")
        for a, (assoc, rgb) in zip(self.actors, colors):
            target = a.data.point_data if assoc == _POINT else a.data.cell_data
            target["sk_unlit"] = rgb
            a.show_colors(assoc, "sk_unlit", lit=False)
        return self._render(background)

    def _value_pass(self, name: str, component: int) -> np.ndarray:
        """One ``vtkValuePass`` render of one component of a point-data array: ``(H, W)`` float32, NaN off it.

        The pass and its chain are built once per pipeline and pointed at each array and component in turn.
        """
        if self._value_passes is None:
            from vtkmodules.vtkRenderingOpenGL2 import (
                vtkCameraPass,
                vtkRenderPassCollection,
                vtkSequencePass,
                vtkValuePass,
            )

            passes = vtkRenderPassCollection()
            passes.AddItem(vtkValuePass())
            sequence = vtkSequencePass()
            sequence.SetPasses(passes)
            camera_pass = vtkCameraPass()
            camera_pass.SetDelegatePass(sequence)
            self._value_passes = (passes.GetItemAsObject(0), camera_pass, passes, sequence)
        value_pass, camera_pass = self._value_passes[:2]
        value_pass.SetInputArrayToProcess(_VALUE_PASS_POINT_DATA, name)
        value_pass.SetInputComponentToProcess(component)
        self.renderer.SetPass(camera_pass)
        try:
            self.window.Render()
            values = vtk_to_numpy(value_pass.GetFloatImageDataArray(self.renderer)).copy()
        finally:
            self.renderer.SetPass(None)  # type: ignore[arg-type]  # None: back to the default passes
        w, h = self.scene.window_size
        if values.size != w * h:
            raise RenderError(f"VTK's value pass returned {values.size} values for a {w}x{h} window")
        return values.reshape(h, w)[::-1]

    def point_values(self, name: str, actor_id: np.ndarray) -> np.ndarray:
        """Read a 3-component point-data array per pixel: ``(H, W, 3)`` float64, NaN where ``actor_id`` is -1.

        VTK 9.7.2's value pass uploads its one buffer for the first mapper of a render
        and reuses it for the others (the upload is skipped when the next input is
        older), so each actor is rendered alone and kept where ``actor_id`` (from
        :meth:`cell_ids`) says it is the visible one.
        """
        out = np.full((*actor_id.shape, 3), np.nan)
        for k, a in enumerate(self.actors):
            here = actor_id == k
            if not here.any():
                continue
            for other in self.actors:
                other.actor.SetVisibility(other is a)
                other.show_colors(None, None, lit=False)
            try:
                for c in range(3):
                    out[here, c] = self._value_pass(name, c)[here]
            finally:
                for other in self.actors:
                    other.actor.SetVisibility(True)
        missing = int(np.count_nonzero(np.isnan(out[..., 0]) != (actor_id < 0)))
        if missing:
            raise RenderError(f"VTK's value pass and id pass disagree on whether {missing} pixels are covered")
        return out

    def cell_ids(self) -> tuple[np.ndarray, np.ndarray]:
        """Read ``(actor_id, cell_id)`` per pixel, ``(H, W)`` int each, -1 off the surface (exact, 24-bit RGB ids).

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> with sk.VTKPipeline(sk.Scene(pv.Cube(), window_size=(80, 60))) as pipe:
        ...     actor_id, cell_id = pipe.cell_ids()
        >>> sorted(set(cell_id[actor_id == 0].tolist()))  # the three faces seen from PyVista's default view
        [1, 3, 5]
        """
        colors = []
        offset = 1
        for a in self.actors:
            ids = offset + np.arange(a.data.n_cells, dtype=np.int64)
            colors.append((_CELL, np.stack([ids & 255, (ids >> 8) & 255, (ids >> 16) & 255], axis=1).astype(np.uint8)))
            offset += a.data.n_cells
        image = self.unlit(colors).astype(np.int64)
        flat = image[..., 0] | (image[..., 1] << 8) | (image[..., 2] << 16)
        starts = np.cumsum([1] + [a.data.n_cells for a in self.actors])
        actor_id = np.searchsorted(starts, flat, side="right") - 1
        actor_id[flat == 0] = -1
        cell_id = np.where(flat == 0, -1, flat - starts[np.maximum(actor_id, 0)])
        return actor_id.astype(np.int32), cell_id

    def gbuffer(self, *, normals: bool = True, positions: str = "vtk") -> VTKGBuffer:
        """Read VTK's per-pixel surface (see :func:`vtk_gbuffer`): an id pass, and 3 value passes per array and mesh read.

        The last one read is kept: asked again with the same ``positions`` it is returned
        (its normals read when first asked for), and the ids are read once per pipeline.
        ``normals=False`` skips the normals' value passes (``normal`` is then ``None``) for
        callers that interpolate their own.

        Parameters
        ----------
        normals : bool
            Read the normals VTK lights with (value passes of the point normals; flat:
            the cell normals).
        positions : {"vtk", "ray"}
            ``"vtk"``: VTK's interpolated positions, read with value passes (float32).
            ``"ray"``: the point of each pixel's cell under the pixel centre, computed
            from the camera in float64 (:func:`~shadekit.vtk_pixels.cell_points`): the
            point VTK interpolates, without its rounding, and no value pass.

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> with sk.VTKPipeline(sk.Scene(pv.Sphere(), window_size=(64, 48)), "flat") as pipe:
        ...     gb = pipe.gbuffer(normals=False, positions="ray")
        >>> gb.normal is None, gb.cell_id.shape, gb.positions
        (True, (48, 64), 'ray')
        """
        positions = v.choice("positions", positions, POSITIONS)
        known = self._gbuffer
        if known is not None and known.positions == positions and (known.normal is not None or not normals):
            return known
        actor_id, cell_id = (known.actor_id, known.cell_id) if known is not None else self.cell_ids()
        mask = actor_id >= 0
        fans = None
        if known is not None and known.positions == positions:
            position, fans = known.position, known.fans
        elif positions == "ray":
            position, fans = ray_fragments(self.scene, actor_id, cell_id)
        else:
            position = self.point_values(_POSITION, actor_id)
        a_ids, c_ids, pos = actor_id[mask], cell_id[mask], position[mask]
        cell_n = np.empty_like(pos)
        for k, a in enumerate(self.actors):
            here = a_ids == k
            cell_n[here] = a.surface.cell_normals[c_ids[here]]
        front = front_facing(self.scene.camera, cell_n, pos)
        normal = None
        if normals:
            nrm = cell_n if self.shading == "flat" else unit_rows(self.point_values(_NORMAL, actor_id)[mask])
            normal = _scatter(mask, np.where(front[:, None], nrm, -nrm), 3)
        self._gbuffer = VTKGBuffer(
            mask=mask,
            actor_id=actor_id,
            cell_id=cell_id,
            position=_scatter(mask, pos, 3),
            normal=normal,
            front_facing=_scatter(mask, front, None),
            shading=self.shading,
            positions=positions,
            fans=fans,
        )
        return self._gbuffer

    def vertex_colors(self, front: Sequence[ArrayLike], back: Sequence[ArrayLike] | None = None) -> np.ndarray:
        """Render per-vertex colours with lighting off, so that VTK's rasterizer interpolates them.

        The colours are handed to VTK as 8-bit RGB point scalars (:func:`shadekit.rgb_to_uint8`,
        VTK's rounding); this is the lecture's Gouraud shading done by VTK.

        Parameters
        ----------
        front : sequence of (N_points, 3) arrays
            One per mesh, RGB in [0, 1].
        back : sequence of (N_points, 3) arrays, optional
            One per mesh: the colours of the back faces (e.g. the vertices lit with
            flipped normals, as two-sided lighting); by default back faces show ``front``.

        Returns
        -------
        numpy.ndarray
            uint8 ``(H, W, 3)``, row 0 at the top, the scene's background off the surface.

        Examples
        --------
        >>> import numpy as np, pyvista as pv, shadekit as sk
        >>> sphere = pv.Sphere()
        >>> with sk.VTKPipeline(sk.Scene(sphere, window_size=(64, 48)), "gouraud") as pipe:
        ...     image = pipe.vertex_colors([np.full((sphere.n_points, 3), 0.5)])
        >>> image[24, 32].tolist()
        [128, 128, 128]
        """
        image = self.unlit([(_POINT, rgb) for rgb in self._point_rgb("front", front)], self.scene.background)
        if back is not None:
            behind = self._point_rgb("back", back)
            # the facing of VTK's pixels, from any G-buffer read before (from the ids and the camera if none was)
            vgb = self._gbuffer if self._gbuffer is not None else self.gbuffer(normals=False, positions="ray")
            seen_from_behind = vgb.mask & ~vgb.front_facing
            if seen_from_behind.any():
                back_image = self.unlit([(_POINT, rgb) for rgb in behind], self.scene.background)
                image = np.where(seen_from_behind[..., None], back_image, image)
        return image

    def _point_rgb(self, name: str, colors: Sequence[ArrayLike]) -> list[np.ndarray]:
        """One (N_points, 3) array of RGB floats per mesh as 8-bit colours, checked against the meshes."""
        if len(colors) != len(self.actors):
            raise ValidationError(f"{name} needs one array per mesh ({len(self.actors)}), got {len(colors)}")
        out = [rgb_to_uint8(c) for c in colors]
        for k, (rgb, a) in enumerate(zip(out, self.actors)):
            if rgb.shape[0] != a.data.n_points:
                raise ValidationError(
                    f"{name}[{k}] must have {a.data.n_points} rows (one per point), got {rgb.shape[0]}"
                )
        return out


def vtk_gbuffer(scene: Scene, shading: str = "phong") -> VTKGBuffer:
    """Read VTK's per-pixel positions, normals, cell ids and coverage for ``scene``.

    Positions and normals come from ``vtkValuePass`` renders of point-data arrays (one
    float component per pass), ids from an unlit render of ids packed into 8-bit RGB
    cell colours, which VTK returns exactly. Shading VTK's own pixels with shadekit's
    ``model="vtk"`` (through :meth:`VTKGBuffer.to_gbuffer`) isolates the lighting
    formula from rasterization. To get the lit render from the same VTK pipeline, use
    :meth:`VTKPipeline.gbuffer` and :meth:`VTKPipeline.lit`.

    Parameters
    ----------
    scene : Scene
        What to render.
    shading : {"flat", "gouraud", "phong"}
        Which normals VTK lights with: the cell normal (flat) or the interpolated point
        normal (Gouraud and Phong, which VTK 9.7 both lights per fragment).

    Examples
    --------
    >>> import numpy as np, pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), lights=sk.DirectionalLight((0, 0, -1)), window_size=(64, 48))
    >>> gb = sk.vtk_gbuffer(scene)
    >>> bool(np.allclose(np.linalg.norm(gb.normal[gb.mask], axis=1), 1.0))
    True
    """
    with VTKPipeline(scene, shading) as pipe:
        return pipe.gbuffer()


def render_vtk(scene: Scene, shading: str = "phong") -> np.ndarray:
    """Render ``scene`` with VTK's own lighting, offscreen.

    Parameters
    ----------
    scene : Scene
        Meshes, lights, camera, window size and background.
    shading : {"flat", "gouraud", "phong"}
        VTK's interpolation. VTK 9.7 lights every fragment: its "Gouraud" equals its
        Phong (not the lecture's Gouraud; see :func:`render_vtk_colors` for that).

    Returns
    -------
    numpy.ndarray
        uint8 ``(H, W, 3)``, row 0 at the top, as ``pyvista.Plotter.screenshot()``.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), lights=sk.Headlight(), window_size=(64, 48))
    >>> image = sk.render_vtk(scene, shading="flat")
    >>> image.shape, image.dtype
    ((48, 64, 3), dtype('uint8'))
    """
    with VTKPipeline(scene, shading) as pipe:
        return pipe.lit()


def render_vtk_colors(scene: Scene, point_colors: Sequence[ArrayLike]) -> np.ndarray:
    """Render given per-vertex colours with lighting off, so that VTK interpolates them.

    This is the lecture's Gouraud shading done by VTK's rasterizer: hand it the
    per-vertex intensities (e.g. ``sk.point_illumination(actor, scene).total``). It is
    :meth:`VTKPipeline.vertex_colors` in a pipeline of its own.

    Parameters
    ----------
    scene : Scene
        Meshes, camera, window size and background (lights and materials are unused).
    point_colors : sequence of (N_points, 3) arrays
        One per mesh, RGB in [0, 1]; VTK receives them as 8-bit colours (:func:`shadekit.rgb_to_uint8`).

    Returns
    -------
    numpy.ndarray
        uint8 ``(H, W, 3)``, row 0 at the top.

    Examples
    --------
    >>> import numpy as np, pyvista as pv, shadekit as sk
    >>> sphere = pv.Sphere()
    >>> scene = sk.Scene(sphere, window_size=(64, 48))
    >>> image = sk.render_vtk_colors(scene, [np.full((sphere.n_points, 3), 0.5)])
    >>> image[24, 32].tolist()
    [128, 128, 128]
    """
    with VTKPipeline(scene, "gouraud") as pipe:
        return pipe.vertex_colors(point_colors)
