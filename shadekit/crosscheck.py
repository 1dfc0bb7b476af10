"""The cross-check: a scene rendered by VTK and by shadekit, measured pixel by pixel.

:func:`crosscheck` renders a scene with VTK (:mod:`shadekit.vtk_bridge`) and with
shadekit's rasterizer (:mod:`shadekit.raster`) and returns a
:class:`~shadekit.CrossCheckReport` of :class:`~shadekit.Measurement` s, one per check.
The per-fragment shadings (flat, Phong) take one path: VTK's lit render against
shadekit's shaders on VTK's own pixels and on shadekit's; Gouraud takes the other: VTK
lights its "Gouraud" per fragment, so VTK is handed shadekit's vertex colours to
interpolate, and its lit "Gouraud" is measured apart.
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any, NamedTuple, Union

import numpy as np

from ._arrays import filled, frozen
from ._memory import ensure_memory
from .colors import rgb_to_uint8
from .discontinuity import fragment_discontinuity
from .errors import ValidationError
from .measurement import Measurement, PixelMasks, measure_masked, pixel_masks
from .plotter_import import LEFT_OUT_REASONS, read_renderer
from .raster import GBuffer, rasterize, shade
from .raster.fragments import interpolated
from .raster.shaders import compose
from .report import CrossCheckReport
from .scene import Scene
from .scene_summary import scene_summary
from .shading import SHADINGS, point_illumination
from .window_check import window_crosscheck

if TYPE_CHECKING:  # pragma: no cover - typing only
    import pyvista

#: What :func:`crosscheck` takes: a shadekit Scene, or a pyvista.Plotter to read one from.
SceneOrPlotter = Union[Scene, "pyvista.Plotter"]

#: The thresholds of the checks (metric, op, limit); "textbook" and "lit_gouraud" have none. shadekit's
#: rasterizer gives VTK's (mesh, cell) ids on every pixel of the test suite's scenes (id_agreement 1.0) and
#: leaves at most 0.1 % of the covered pixels uncompared (at a discontinuity); the id and compared-fraction bars
#: fail a check that compares too little rather than pass it on what is left.
THRESHOLDS = {
    "gbuffer": (("max_abs", "<=", 1.0),),
    "raster": (
        ("within_1", ">=", 0.999),
        ("coverage_agreement", ">=", 0.995),
        ("id_agreement", ">=", 0.99),
        ("compared_fraction", ">=", 0.99),
    ),
}
#: What each check compares, by check or by ``"shading:check"`` where the shading changes it.
DESCRIPTIONS = {
    "gbuffer": "shadekit model='vtk' evaluated on VTK's own pixels (its cell ids and facing, at the point of the cell "
    "under each pixel centre) vs VTK's lit render",
    "raster": "shadekit's rasterizer with model='vtk' vs VTK's lit render",
    "textbook": "shadekit's rasterizer with the textbook model (model='phong') vs VTK's lit render",
    "gouraud:gbuffer": "shadekit's interpolation, on VTK's pixels, of the 8-bit vertex colours VTK was given "
    "vs VTK's unlit render of them",
    "gouraud:raster": "shadekit's Gouraud shading (model='vtk') vs VTK's unlit render of shadekit's vertex colours",
    "gouraud:lit_gouraud": "shadekit's Gouraud shading (model='vtk', lit per vertex) vs VTK's lit 'Gouraud' "
    "render (VTK lights per fragment)",
    "gouraud:textbook": "shadekit's Gouraud shading with the textbook model (model='phong') vs VTK's lit 'Gouraud' "
    "render",
}


class _Check(NamedTuple):
    """One comparison to measure: VTK's image, shadekit's, and the pixels compared."""

    name: str
    vtk: np.ndarray
    shadekit: np.ndarray
    masks: PixelMasks


class _VTKPixels(NamedTuple):
    """What VTK's G-buffer gives every shading: its pixels as shadekit fragments, and the pixel masks."""

    gbuffer: GBuffer  # VTK's pixels, for shadekit's shaders
    alone: PixelMasks  # VTK's covered pixels (the gbuffer check)
    both: PixelMasks  # VTK's and shadekit's ids (the checks of shadekit's rasterizer)


class _VertexColors(NamedTuple):
    """Gouraud's per-vertex colours of every mesh: for front faces, and lit from behind for back faces."""

    front: list[np.ndarray]
    back: list[np.ndarray]


def scene_and_left_out(scene_or_plotter: SceneOrPlotter) -> tuple[Scene, tuple[tuple[str, str], ...]]:
    """The scene to check, and what a plotter held that the scene leaves out, as ``(what, why)`` notes.

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True, window_size=(64, 48))
    >>> _ = pl.add_mesh(pv.Cube(), show_edges=True)
    >>> scene, notes = scene_and_left_out(pl)
    >>> len(scene.actors), notes
    (1, (('edges (show_edges=True) (not in the scene)', 'actor 0 (6 cells): show_edges=True'),))
    >>> pl.close()
    """
    if isinstance(scene_or_plotter, Scene):
        return scene_or_plotter, ()
    read = read_renderer(scene_or_plotter)
    parts = read.parts
    scene = Scene(
        parts.mesh, lights=parts.lights, camera=parts.camera, window_size=parts.window_size, background=parts.background
    )
    notes = tuple((f"{LEFT_OUT_REASONS[item.reason]} (not in the scene)", str(item)) for item in read.left_out)
    return scene, notes


#: Where a cross-check's VTK image comes from: the plotter's own window, or VTK rendering the scene again.
SOURCES = ("window", "scene")


def _source(scene_or_plotter: SceneOrPlotter, source: str | None) -> str:
    import pyvista as pv

    # a Scene first: pv.Plotter imports pyvista's plotting (and matplotlib), most of a second
    if not (isinstance(scene_or_plotter, Scene) or isinstance(scene_or_plotter, pv.Plotter)):
        raise ValidationError(
            f"crosscheck takes a shadekit Scene or a pyvista.Plotter, got {type(scene_or_plotter).__name__}"
        )
    if source is None:
        return "scene" if isinstance(scene_or_plotter, Scene) else "window"
    if source not in SOURCES:
        raise ValidationError(f"source must be 'window' (a plotter's own screenshot) or 'scene', got {source!r}")
    if source == "window" and isinstance(scene_or_plotter, Scene):
        raise ValidationError(
            "source='window' compares a plotter's own screenshot, and a Scene has no window: pass the "
            "pyvista.Plotter, or use source='scene'"
        )
    return source


def _shadings(shadings: str | Iterable[str]) -> tuple[str, ...]:
    items = (shadings,) if isinstance(shadings, str) else tuple(shadings)
    if not items:
        raise ValidationError(f"shadings must name at least one of {', '.join(map(repr, SHADINGS))}")
    for s in items:
        if s not in SHADINGS:
            raise ValidationError(f"each shading must be one of {', '.join(map(repr, SHADINGS))}; got {s!r}")
    return tuple(dict.fromkeys(items))


def _image_of(gbuffer: GBuffer, rgb: np.ndarray, background: Any) -> np.ndarray:
    """An (H, W, 3) float image: ``rgb`` (clamped) on the fragments of ``gbuffer``, ``background`` elsewhere.

    Clamped to [0, 1] and frozen where it is made.
    """
    w, h = gbuffer.window_size
    image = filled((h, w, 3), background, np.float64)
    compose(gbuffer.fragments.index, np.ascontiguousarray(rgb, dtype=np.float64), image.reshape(h * w, 3))
    image.flags.writeable = False
    return image


def _shaded(gbuffer: GBuffer, scene: Scene, shading: str, model: str) -> np.ndarray:
    """shadekit's shaders on the fragments of ``gbuffer``, as an image."""
    return _image_of(gbuffer, shade(gbuffer, scene, shading, model)[0], scene.background)


def _vertex_colors(scene: Scene, model: str) -> _VertexColors:
    return _VertexColors(
        [point_illumination(actor, scene, model).total for actor in scene.actors],
        [point_illumination(actor, scene, model, back=True).total for actor in scene.actors],
    )


def _interpolated(gb: GBuffer, colors: _VertexColors) -> np.ndarray:
    """shadekit's interpolation of the 8-bit vertex colours VTK is given, over the fragments of ``gb`` (facing-aware)."""
    frag = gb.fragments
    out = np.empty((frag.index.size, 3))
    for k, surf in enumerate(gb.surfaces):
        for facing, side in ((True, colors.front[k]), (False, colors.back[k])):
            sel = np.flatnonzero((frag.actor == k) & (frag.front_facing == facing))
            if sel.size:
                out[sel] = interpolated(frag.subset(sel), surf.triangles, rgb_to_uint8(side) / 255.0)
    return out


def _per_fragment_checks(scene: Scene, shading: str, lit: np.ndarray, vtk: _VTKPixels, ours: GBuffer) -> list[_Check]:
    """Flat and Phong: VTK's lit render against shadekit's shaders on VTK's pixels and on its own."""
    vtk_disc = fragment_discontinuity(vtk.gbuffer, scene, shading)
    disc = vtk_disc | fragment_discontinuity(ours, scene, shading)
    return [
        _Check("gbuffer", lit, _shaded(vtk.gbuffer, scene, shading, "vtk"), vtk.alone.without(vtk_disc)),
        _Check("raster", lit, _shaded(ours, scene, shading, "vtk"), vtk.both.without(disc)),
        _Check("textbook", lit, _shaded(ours, scene, shading, "phong"), vtk.both.without(disc)),
    ]


def _gouraud_checks(
    scene: Scene, lit: np.ndarray, unlit: np.ndarray, colors: _VertexColors, vtk: _VTKPixels, ours: GBuffer
) -> list[_Check]:
    """Gouraud: VTK's interpolation of shadekit's vertex colours against shadekit's, and VTK's lit "Gouraud"."""
    on_vtk = _image_of(vtk.gbuffer, _interpolated(vtk.gbuffer, colors), scene.background)
    raster = _shaded(ours, scene, "gouraud", "vtk")
    return [
        _Check("gbuffer", unlit, on_vtk, vtk.alone),
        _Check("raster", unlit, raster, vtk.both),
        _Check("lit_gouraud", lit, raster, vtk.both),
        _Check("textbook", lit, _shaded(ours, scene, "gouraud", "phong"), vtk.both),
    ]


def _measured(shading: str, checks: list[_Check]) -> list[Measurement]:
    """The measurements of one shading's checks, with their descriptions and thresholds."""
    out = []
    for check in checks:
        key = f"{shading}:{check.name}" if f"{shading}:{check.name}" in DESCRIPTIONS else check.name
        out.append(
            measure_masked(
                shading,
                check.name,
                DESCRIPTIONS[key],
                check.vtk,
                check.shadekit,
                check.masks,
                THRESHOLDS.get(check.name, ()),
            )
        )
    return out


#: Peak bytes per window pixel of a cross-check (VTK's window, both G-buffers, the images of
#: every check): 393 measured on the built-in scene at 1200x900 (peak RSS against 400x300; 582 when VTK's
#: positions came from value passes), rounded up.
CROSSCHECK_BYTES_PER_PIXEL = 448


def crosscheck(
    scene_or_plotter: SceneOrPlotter, shadings: str | Iterable[str] | None = None, source: str | None = None
) -> CrossCheckReport:
    """Render a scene with VTK offscreen and with shadekit, and measure where and by how much they agree.

    A ``pyvista.Plotter`` is checked by its own window by default (``source="window"``,
    :func:`shadekit.window_check.window_crosscheck`): its screenshot, as the user set it
    up, against shadekit's prediction, one ``"window"`` measurement per renderer.
    ``source="scene"`` (the default for a :class:`Scene`) reads the plotter into a Scene
    and lets VTK render that scene again, with the checks below.

    Per shading, three measurements (each with ``max_abs``, ``mean_abs``, ``within_1``
    and ``pixels``, see :class:`~shadekit.Measurement`):

    ``gbuffer``
        shadekit's ``model="vtk"`` evaluated on VTK's own pixels (VTK's cell ids and
        facing, at the point of each pixel's cell under its centre, which is where VTK
        interpolates, :meth:`VTKPipeline.gbuffer(positions="ray") <shadekit.VTKPipeline.gbuffer>`
        and :meth:`VTKGBuffer.to_gbuffer
        <shadekit.VTKGBuffer.to_gbuffer>`), against VTK's lit render: the lighting
        formula alone. Threshold: ``max_abs <= 1`` on every covered pixel.
    ``raster``
        shadekit's rasterizer with ``model="vtk"`` against VTK's lit render, with
        ``coverage_agreement`` and ``id_agreement``; pixels whose (mesh, cell) ids differ
        are counted, not compared. Thresholds: ``within_1 >= 0.999`` of the pixels whose
        ids agree, ``coverage_agreement >= 0.995``, ``id_agreement >= 0.99`` and
        ``compared_fraction >= 0.99`` (of the pixels either side covers, those compared:
        a check that compares little of the picture fails).
    ``textbook``
        shadekit's textbook model (``model="phong"``) against VTK: how far VTK departs
        from it. No threshold.

    VTK 9.7 lights its "Gouraud" per fragment (as Phong), so for ``"gouraud"`` the
    ``gbuffer`` and ``raster`` checks hand VTK shadekit's per-vertex colours
    (:meth:`VTKPipeline.vertex_colors <shadekit.VTKPipeline.vertex_colors>`, which VTK
    interpolates) and compare them with shadekit's own interpolation; ``lit_gouraud``
    gives true Gouraud against VTK's lit "Gouraud" render (no threshold).

    Parameters
    ----------
    scene_or_plotter : Scene or pyvista.Plotter
        What to check.
    shadings : sequence of {"flat", "gouraud", "phong"}, optional
        Which shadings to check: all three by default. A window check predicts one
        picture: ``"auto"`` (the default: each actor in the shading VTK gave it) or one shading.
    source : {"window", "scene"}, optional
        Compare with the plotter's own screenshot, or with VTK's render of the scene read
        from it (:meth:`Scene.from_plotter <shadekit.Scene.from_plotter>`, whose left-out
        props are listed in ``not_checked``).

    Returns
    -------
    CrossCheckReport

    Examples
    --------
    >>> import shadekit as sk
    >>> report = sk.crosscheck(sk.default_scene(window_size=(80, 60)), shadings=("flat", "phong"))
    >>> report.passed, [m.check for m in report.measurements][:3]
    (True, ['gbuffer', 'raster', 'textbook'])
    """
    from .vtk_bridge import VTKPipeline

    start = time.perf_counter()
    if _source(scene_or_plotter, source) == "window":
        return window_crosscheck(scene_or_plotter, shadings)
    scene, left_out = scene_and_left_out(scene_or_plotter)
    shadings = _shadings(SHADINGS if shadings is None else shadings)
    width, height = scene.window_size
    ensure_memory(f"a cross-check of {width}x{height} pixels", width * height * CROSSCHECK_BYTES_PER_PIXEL)
    seconds = {"vtk": 0.0, "shadekit": 0.0}
    t0 = time.perf_counter()
    ours = rasterize(scene)  # visibility does not depend on the shading: once for all
    seconds["shadekit"] += time.perf_counter() - t0
    # VTK rasterizes the same pixels, cell ids and positions whatever the shading, so its G-buffer is read
    # once; in Gouraud's pipeline when Gouraud is checked, whose vertex colours need its facing.
    first = "gouraud" if "gouraud" in shadings else shadings[0]
    vtk: _VTKPixels | None = None
    measurements: list[Measurement] = []
    t0 = time.perf_counter()
    with VTKPipeline(scene, first) as pipe:  # one window for every shading: passes switched, not rebuilt
        seconds["vtk"] += time.perf_counter() - t0
        for shading in (first, *tuple(s for s in shadings if s != first)):
            if shading == "gouraud":  # the vertex colours VTK will be handed
                t0 = time.perf_counter()
                colors = _vertex_colors(scene, "vtk")
                seconds["shadekit"] += time.perf_counter() - t0
            t0 = time.perf_counter()
            pipe.set_shading(shading)
            lit = pipe.lit()
            if vtk is None:
                vgb = pipe.gbuffer(normals=False, positions="ray")
            if shading == "gouraud":
                unlit = pipe.vertex_colors(colors.front, colors.back)
            seconds["vtk"] += time.perf_counter() - t0
            t0 = time.perf_counter()
            if vtk is None:
                vtk_ids, shape = (vgb.actor_id, vgb.cell_id), lit.shape[:2]
                vtk = _VTKPixels(
                    vgb.to_gbuffer(scene),
                    pixel_masks(vtk_ids, None, shape),
                    pixel_masks(vtk_ids, (ours.actor, ours.cell), shape),
                )
            if shading == "gouraud":
                checks = _gouraud_checks(scene, frozen(lit), frozen(unlit), colors, vtk, ours)
            else:
                checks = _per_fragment_checks(scene, shading, frozen(lit), vtk, ours)
            measurements.extend(_measured(shading, checks))
            seconds["shadekit"] += time.perf_counter() - t0
        t0 = time.perf_counter()
        gl = pipe.gl_info()  # read from this window after its renders (no window of its own), once per process
    seconds["vtk"] += time.perf_counter() - t0  # closing the window
    measurements.sort(key=lambda m: shadings.index(m.shading))  # stable: checks keep their order
    seconds["total"] = time.perf_counter() - start
    return CrossCheckReport(tuple(measurements), scene_summary(scene), gl, seconds, left_out)
