"""The window check: shadekit's prediction of a plotter's own screenshot, pixel by pixel.

:func:`window_crosscheck` (``sk.crosscheck(plotter)``, ``source="window"``) compares the
picture a ``pyvista.Plotter`` really makes, as its user set it up, with what shadekit
predicts from the plotter's own meshes, materials, lights and camera:

1. **The screenshot**, ``plotter.screenshot()``, with the plotter's settings as they are
   (multisampling included).
2. **What shadekit does not model**, measured from VTK itself: the props a Scene cannot
   hold (:data:`~shadekit.plotter_import.LEFT_OUT_REASONS`: 2D actors, overlay renderers
   such as orientation widgets, edges, unlit, translucent, textured or PBR actors, points
   and lines) are switched off, and back on one group at a time, the window rendered in
   each state; the pixels that change are theirs. The last render, with every setting put
   back, gives the screenshot. Those pixels are counted by reason, shown in the mask
   image and left out of the comparison; a renderer with a render pass (SSAA, shadows,
   eye-dome lighting, SSAO), FXAA or a gradient or textured background is not modelled
   and its viewport is left out, with the reason.
3. **The prediction**: each renderer's meshes rendered by shadekit in its viewport with
   VTK's exact model (``model="vtk"``), the shading VTK used for each actor (flat, or
   Phong for VTK's Gouraud and Phong, which VTK 9.7 both lights per fragment), and the
   window's multisampling as the driver does it (:mod:`shadekit.raster.multisample`).
4. **The measurement**, one per renderer, check ``"window"``: every pixel of the viewport
   not left out is compared, but those within rounding of a discontinuity (a spot's cone
   edge, a terminator, the border of two texels of a colour texture:
   :mod:`shadekit.discontinuity`), which are counted apart as in a scene check. Thresholds (:data:`WINDOW_THRESHOLDS`): ``within_1 >= 0.999``
   of the compared pixels; ``interior_max_abs <= 1`` over the compared pixels away from
   edges (pixels whose samples all see the same triangle, and whose neighbours' samples
   all see the same mesh); and
   ``compared_fraction >= 0.5``: of the pixels covered (by a mesh shadekit predicts, or by
   something left out), at least half compared, so that a check that compares little of
   the picture fails rather than passes.
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from typing import Any, NamedTuple

import numpy as np

from . import _validate as v
from ._arrays import row_max
from .attribution import explain_difference, worst_pixels
from .discontinuity import fragment_discontinuity
from .errors import ValidationError
from .expectation import expectation, expected_scene, settings_differences
from .measurement import Measurement, PixelMasks, measure_masked
from .metrics import difference_map, silhouette_mask
from .plotter_import import LEFT_OUT_REASONS, LeftOut, RendererParts, read_renderer
from .raster.multisample import render_multisampled
from .scene import Scene
from .scene_summary import scene_summary
from .shading import SHADINGS

#: The thresholds of a window check (metric, op, limit).
WINDOW_THRESHOLDS = (
    ("within_1", ">=", 0.999),
    ("interior_max_abs", "<=", 1.0),
    ("compared_fraction", ">=", 0.5),
)
#: What a window check compares.
WINDOW_DESCRIPTION = (
    "shadekit's prediction (model='vtk', the plotter's shadings and multisampling) vs the plotter's own screenshot"
)


class _Renderer(NamedTuple):
    """One renderer of the window being checked: what was read from it, or why its viewport is left out."""

    read: RendererParts | None  # None: nothing a Scene can hold (then ``why`` says so)
    why: str  # why its whole viewport is left out, "" if it is checked


def _whole_viewport_reason(renderer: Any) -> str:
    """Why a renderer's pixels cannot be predicted at all ("" when they can)."""
    render_pass = renderer.GetPass()
    if render_pass is not None:
        return f"a render pass ({type(render_pass).__name__}: SSAA, shadows, eye-dome lighting, SSAO or a custom pass)"
    if renderer.GetUseFXAA():
        return "FXAA (anti-aliasing by a post-processing filter)"
    if renderer.GetUseSSAO():
        return "SSAO (screen-space ambient occlusion)"
    if renderer.GetGradientBackground() or renderer.GetTexturedBackground():
        return "a gradient or textured background"
    return ""


def _overlays(plotter: Any) -> list[Any]:
    """The window's drawn renderers that are not the plotter's (orientation widgets, axes) and show something."""
    ours = {r.__this__ for r in plotter.renderers}
    collection = plotter.ren_win.GetRenderers()
    out = []
    for k in range(collection.GetNumberOfItems()):
        ren = collection.GetItemAsObject(k)
        if ren.__this__ in ours or not ren.GetDraw():
            continue
        props = ren.GetViewProps()
        if any(props.GetItemAsObject(i).GetVisibility() for i in range(props.GetNumberOfItems())):
            out.append(ren)
    return out


class _Switch(NamedTuple):
    """A group of props switched off together to measure their pixels (``set(False)``), and back on (``set(True)``)."""

    reason: str
    items: tuple[str, ...]
    objects: tuple[Any, ...]
    setter: str  # the VTK method that switches one: "SetDraw", "SetVisibility", or its property's "SetEdgeVisibility"

    def set(self, on: bool) -> None:
        for obj in self.objects:
            target = obj.GetProperty() if self.setter == "SetEdgeVisibility" else obj
            getattr(target, self.setter)(on)


def _switches(plotter: Any, renderers: list[_Renderer]) -> list[_Switch]:
    """One switch per reason of :data:`LEFT_OUT_REASONS` that the window holds, in that order."""
    by_reason: dict[str, list[LeftOut]] = {}
    for r in renderers:
        for item in r.read.left_out if r.read is not None else ():
            by_reason.setdefault(item.reason, []).append(item)
    out = []
    overlays = _overlays(plotter)
    if overlays:
        names = tuple(f"overlay renderer {k} ({type(ren).__name__})" for k, ren in enumerate(overlays))
        out.append(_Switch(LEFT_OUT_REASONS["overlay"], names, tuple(overlays), "SetDraw"))
    for reason, text in LEFT_OUT_REASONS.items():
        items = by_reason.get(reason)
        if items:
            setter = "SetEdgeVisibility" if reason == "edges" else "SetVisibility"
            out.append(_Switch(text, tuple(map(str, items)), tuple(item.prop for item in items), setter))
    return out


def _screenshot(plotter: Any) -> np.ndarray:
    """The window's pixels now, as the user's ``plotter.screenshot()`` gives them: (H, W, 3) uint8, row 0 at the top.

    ``plotter.render()`` first: PyVista's screenshot renders only the first time.
    """
    plotter.render()
    image = np.asarray(plotter.screenshot(return_img=True, transparent_background=False, scale=1))
    return np.ascontiguousarray(image[..., :3], dtype=np.uint8)


def _first_picture_set_up(plotter: Any) -> None:
    """For a plotter never rendered, what PyVista does before its first picture, without rendering it.

    PyVista frames the camera of each renderer the user left unset on its first
    screenshot or render (``_on_first_render_request``): the window is read after that.
    Where PyVista has no such step, its first screenshot is taken (one render more).
    """
    if not getattr(plotter, "_first_time", False):
        return
    set_up = getattr(plotter, "_on_first_render_request", None)
    if callable(set_up):
        set_up()
    else:  # pragma: no cover - PyVista releases without the step
        _screenshot(plotter)


def _switched_screenshots(plotter: Any, switches: list[_Switch]) -> list[np.ndarray]:
    """Screenshots of the window with its first ``k`` groups switched off, for ``k = 0 .. len(switches)``.

    Every group is switched off, and switched back on one at a time in reverse order, the
    window rendered in each state: the last render, with everything on, gives the
    screenshot of ``k = 0`` and leaves the window as it was (one render fewer than
    switching them off from there and rendering it again). On an error part of the way
    every group is switched back on and the window rendered again.
    """
    off: list[_Switch] = []
    shots = []
    try:
        for switch in switches:
            switch.set(False)
            off.append(switch)
        while True:
            shots.append(_screenshot(plotter))
            if not off:
                break
            off.pop().set(True)
    finally:
        for switch in reversed(off):
            switch.set(True)
        if off:
            plotter.render()
    return shots[::-1]


def _left_out_pixels(switches: list[_Switch], shots: list[np.ndarray]) -> list[tuple[str, np.ndarray]]:
    """Each group's pixels: those that change when it is switched off after the ones before it (and not before)."""
    masks = []
    seen = np.zeros(shots[0].shape[:2], dtype=bool)
    for switch, previous, now in zip(switches, shots, shots[1:]):
        changed = row_max((now != previous).reshape(-1, 3)).reshape(seen.shape) & ~seen  # max of bools: any
        masks.append((switch.reason, changed))
        seen |= changed
    return masks


def _read_renderers(plotter: Any) -> list[_Renderer]:
    """Each renderer of the window as shadekit reads it, or the reason it cannot be checked."""
    renderers = []
    for k, ren in enumerate(plotter.renderers):
        why = _whole_viewport_reason(ren)
        try:
            read = read_renderer(plotter, k, color_texture=True, edges=True)
        except ValidationError as error:
            read, why = None, why or str(error)
        renderers.append(_Renderer(read, why))
    return renderers


class _Prediction(NamedTuple):
    """shadekit's picture of one renderer: the 8-bit image, the pixels a mesh covers, and the edge pixels."""

    image: np.ndarray  # (H, W, 3) uint8
    covered: np.ndarray  # (H, W) bool: some sample covered
    edge: np.ndarray  # (H, W) bool: see _predict
    discontinuity: np.ndarray  # (H, W) bool: the first sample's fragment within rounding of a discontinuity


def _predict(scene: Scene, shadings: tuple[str, ...], samples: int) -> _Prediction:
    """Render ``scene`` as the window does: each mesh in its shading, VTK's model, the window's multisampling.

    Edge pixels are those whose samples see different meshes (or a mesh and the
    background), with their neighbours, and those whose samples see different triangles:
    there the colour of a triangle that misses the pixel centre is extrapolated to it, in
    float32 on VTK's side, and a sample can fall on either side of a shared edge.
    Discontinuity pixels (:func:`~shadekit.discontinuity.fragment_discontinuity`) are
    those of the first sample's fragments (away from edges, every sample's).
    """
    ms = render_multisampled(scene, shadings, "vtk", samples)  # 0 or 1 sample: the pixel centres, as without
    first = ms.gbuffers[0]
    edge = ms.edge | silhouette_mask(ms.edge) | silhouette_mask(first.actor) | ms.triangle_edge
    return _Prediction(ms.image, ms.covered > 0, edge, fragment_discontinuity(first, scene, shadings))


def _check_shadings(shadings: str, read: RendererParts) -> tuple[str, ...]:
    if shadings == "auto":
        return read.shadings
    return (shadings,) * len(read.shadings)


def _label(shadings: tuple[str, ...], read: RendererParts, several: bool) -> str:
    label = "+".join(dict.fromkeys(shadings))
    return f"{label} {read.location}" if several else label


def window_shadings(shadings: str | Iterable[str] | None) -> str:
    """Check the ``shadings`` of a window check: ``"auto"`` (the default) or one shading for every actor."""
    if shadings is None or shadings == "auto":
        return "auto"
    if isinstance(shadings, str) and shadings in SHADINGS:
        return shadings
    items = tuple(shadings) if not isinstance(shadings, str) else (shadings,)
    if len(items) == 1 and items[0] in SHADINGS:
        return str(items[0])
    raise ValidationError(
        "a window check predicts one picture: shadings must be 'auto' (each actor's own) or one of "
        f"{', '.join(map(repr, SHADINGS))}, got {shadings!r}"
    )


def _bars(tolerance: float) -> tuple[tuple[str, str, float], ...]:
    if tolerance == 1.0:
        return WINDOW_THRESHOLDS
    return (("within_tolerance", ">=", 0.999), ("interior_max_abs", "<=", tolerance), WINDOW_THRESHOLDS[2])


def _measure(
    read: RendererParts,
    scene: Scene,
    shadings: tuple[str, ...],
    shot: np.ndarray,
    left: list[tuple[str, np.ndarray]],
    several: bool,
    samples: int,
    tolerance: float,
) -> tuple[Measurement, list[str]]:
    """Measure one renderer's viewport; on failure, also say where and which term of the lighting explains it."""
    x, y, w, h = read.viewport
    top = shot.shape[0] - (y + h)
    crop = np.ascontiguousarray(shot[top : top + h, x : x + w])
    crop_left = [(why, np.ascontiguousarray(mask[top : top + h, x : x + w])) for why, mask in left]
    predicted = _predict(scene, shadings, samples)
    left_mask = np.zeros((h, w), dtype=bool)
    for _, mask in crop_left:
        left_mask |= mask
    disc = predicted.discontinuity & ~left_mask
    compared = ~left_mask & ~disc
    edge = predicted.edge | silhouette_mask(left_mask)  # next to what is left out, samples mix with it
    interior = compared & ~edge
    diff = difference_map(crop, predicted.image)
    drawn = predicted.covered | left_mask
    extra = [
        ("interior_max_abs", float(diff[interior].max()) if interior.any() else 0.0, int(interior.sum())),
        ("compared_fraction", float((drawn & compared).sum() / drawn.sum()) if drawn.any() else 0.0, int(drawn.sum())),
    ]
    if tolerance != 1.0:
        within = float((diff[compared] <= tolerance).mean()) if compared.any() else 0.0
        extra.append(("within_tolerance", within, int(compared.sum())))
    none = np.zeros((h, w), dtype=bool)
    label = _label(shadings, read, several)
    m = measure_masked(
        label,
        "window",
        WINDOW_DESCRIPTION,
        crop,
        predicted.image,
        PixelMasks(compared, edge, none, none, None, None, disc),
        _bars(tolerance),
        left_out=tuple((why, mask) for why, mask in crop_left if mask.any()),
        extra=tuple(extra),
    )
    if m.passed:
        return m, []
    where = f"{label} window" if several else "window"
    lines = [f"{where}: {worst_pixels(diff, compared, tolerance)}"]
    terms = explain_difference(scene, shadings, crop, predicted.image, interior)[:2]
    if terms:
        said = "; ".join(
            f"{t.name} ({100 * t.share:.0f} %, the screenshot holds about {t.factor:.3g}x of it)" for t in terms
        )
        lines.append(f"{where}: the terms of the lighting that explain most of the difference away from edges: {said}")
        if terms[0].share < 0.5:
            lines.append(
                f"{where}: no one term explains most of it: a light that moved, or a term whose shape changed "
                "(a specular power), rather than one that is brighter or darker"
            )
    return m, lines


def window_crosscheck(
    plotter: Any, shadings: str | Iterable[str] | None = "auto", expected: Any = None, tolerance: float = 1.0
) -> Any:
    """Check a plotter's own screenshot against shadekit's prediction (``sk.crosscheck(plotter)``).

    See the module documentation for what is compared and left out, and the thresholds.

    Parameters
    ----------
    plotter : pyvista.Plotter
        An open plotter (offscreen or not), as the user set it up; it is rendered, and left
        as it was.
    shadings : "auto" or one of {"flat", "gouraud", "phong"}
        ``"auto"``: each actor in the shading VTK gave it (flat, or phong for smooth
        shading); one shading: every actor predicted in it (a flat-shaded plotter checked as
        ``"phong"`` fails).
    expected : Scene, Light or Material (or a sequence of either), or mapping, optional
        Predict from these lights and/or materials instead of the plotter's own
        (:func:`shadekit.expectation.expectation`); the geometry, normals, colours, camera
        and window still come from the plotter.
    tolerance : float
        The largest difference, in 8-bit levels, allowed away from edges (and on 99.9 % of
        the compared pixels): 1 by default, VTK's rounding.

    Returns
    -------
    CrossCheckReport
        One ``"window"`` measurement per renderer (labelled with its ``(row, col)`` when the
        plotter has subplots), with what was left out in ``not_checked``.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> pl = pv.Plotter(off_screen=True, window_size=(120, 90))
    >>> _ = pl.add_mesh(pv.Sphere(), color="tan", specular=0.4, smooth_shading=True)
    >>> report = window_crosscheck(pl)
    >>> report.passed, [m.check for m in report.measurements]
    (True, ['window'])
    >>> pl.close()
    """
    from .report import CrossCheckReport
    from .vtk_bridge import gl_info

    start = time.perf_counter()
    shading = window_shadings(shadings)
    tolerance = v.non_negative("tolerance", tolerance)
    wanted = None if expected is None else expectation(expected)
    if getattr(plotter, "ren_win", None) is None or getattr(plotter, "_closed", False):
        raise ValidationError("the plotter is closed: check it before plotter.close() (or in before_close_callback)")
    if getattr(plotter, "_first_time", False) and not getattr(plotter, "off_screen", True):
        raise ValidationError(
            "the plotter has no picture yet: it is not off_screen and has not been shown; make it "
            "pv.Plotter(off_screen=True), call plotter.show(auto_close=False) first, or check the scene it holds "
            "with source='scene'"
        )
    t0 = time.perf_counter()
    _first_picture_set_up(plotter)
    vtk_seconds = time.perf_counter() - t0
    # read before the renders: a render changes nothing shadekit reads (camera lights are read in the camera's
    # frame, a headlight as one, and the light VTK creates at a first render is modelled where it is missing)
    renderers = _read_renderers(plotter)
    switches = _switches(plotter, renderers)
    t0 = time.perf_counter()
    shots = _switched_screenshots(plotter, switches)
    seconds = {"vtk": vtk_seconds + time.perf_counter() - t0}  # VTK's part: its renders and screenshots
    shot, left = shots[0], _left_out_pixels(switches, shots)
    samples = int(plotter.ren_win.GetMultiSamples())
    not_checked: list[tuple[str, str]] = []
    several = len(renderers) > 1
    for switch, (_, mask) in zip(switches, left):
        count = int(mask.sum())
        hint = "" if count else " (switching it off changes no pixel: it is hidden, or not drawn at all)"
        not_checked.append((f"{switch.reason}: {count} pixels left out", "; ".join(switch.items) + hint))
    measurements = []
    diagnosis: list[str] = []
    summaries = []
    t0 = time.perf_counter()
    for r in renderers:
        where = f"renderer {r.read.location}" if r.read is not None and several else "the renderer"
        if r.read is None or r.why:
            not_checked.append((f"{where}: whole viewport not checked", r.why))
            if r.read is None:
                continue
        read = r.read
        scene = Scene(read.parts.mesh, **{k: x for k, x in read.parts._asdict().items() if k != "mesh"})
        own_scene = scene
        if wanted is not None:
            scene = expected_scene(scene, wanted)
        own = _check_shadings(shading, read)
        whole = [] if not r.why else [(r.why, np.ones(shot.shape[:2], dtype=bool))]
        m, lines = _measure(read, scene, own, shot, left + whole, several, samples, tolerance)
        measurements.append(m)
        if lines and wanted is not None:  # after where the worst pixels are, before which term explains them
            where = f"renderer {read.location}" if several else "the plotter"
            lines[1:1] = [f"{where} differs from the expectation: {d}" for d in settings_differences(own_scene, scene)]
        diagnosis += lines
        summaries.append(dict(scene_summary(scene), renderer=list(read.location), shadings=list(own)))
    seconds["shadekit"] = time.perf_counter() - t0
    seconds["total"] = time.perf_counter() - start
    summary = {"source": "window", "window_size": list(shot.shape[1::-1]), "multi_samples": samples}
    summary.update(summaries[0] if len(summaries) == 1 else {"renderers": summaries})
    return CrossCheckReport(tuple(measurements), summary, gl_info(), seconds, tuple(not_checked), tuple(diagnosis))
