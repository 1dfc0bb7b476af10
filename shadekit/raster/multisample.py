"""Images of a scene as a window makes them: one sample per pixel, supersampled, or multisampled as llvmpipe does.

:func:`render` is shadekit's picture of a scene. Without multisampling it shades each
pixel centre; ``supersample=n`` averages ``n x n`` sub-pixels (a box filter, shadekit's own
smoothing); ``multisamples=n`` models the anti-aliasing of a multisampled OpenGL window on
Mesa's llvmpipe, which is what PyVista's default plotter asks for. :func:`render_multisampled`
gives the multisampled image with what made it (:class:`MultisampledImage`).

Multisample anti-aliasing, step by step (OpenGL without sample shading)
    1. **Samples**: each pixel has ``n`` sample positions (:data:`SAMPLE_POSITIONS`).
       Coverage and the depth test are decided per sample: the scene is rasterized once per
       sample position (:func:`~shadekit.rasterize` with ``sample=``), on the same
       fixed-point grid and with the same fill rule as pixel centres.
    2. **Shading once per pixel and primitive**: a triangle that covers some samples of a
       pixel is shaded once, with its attributes interpolated at the pixel centre (also when
       the centre lies outside the triangle: the weights are extrapolated), and that colour
       is stored, as 8 bits, in each covered sample that passes the depth test. Samples no
       triangle covers keep the background.
    3. **Resolve**: VTK resolves the multisampled framebuffer with its own shader
       (``vtkOpenGLRenderWindow``'s resolve pass), a gamma-2.2 average of the samples:
       ``out = (sum_k c_k ** 2.2 / n) ** (1 / 2.2)`` per channel on [0, 1] values, then
       8 bits again.

What was read and what was measured (VTK 9.7 wheel, Mesa llvmpipe through EGL)
    llvmpipe has one pattern, four samples (``lp_sample_pos_4x`` in ``lp_rast.c``): (0.375,
    0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875) pixels from the pixel's corner,
    turned into 1/256 units (``lp_scene.c``). Rendering rectangles whose corners lie at known
    sub-pixel offsets shows that y is measured upwards from the pixel's lower edge in
    OpenGL's window (the rows of ``glReadPixels``, the bottom row of a screenshot first), and
    that a window asked for 2 or 3 samples (``GetMultiSamples()`` says 2 or 3) shows the
    first 2 or 3 samples of that pattern, averaged over 2 or 3, while one asked for more
    than 4 gets 4 (PyVista's theme asks for 8). ``GetMultiSamples()`` after a render tells
    the count a window uses: pass it as ``samples`` (``SetMultiSamples`` after the window's
    first render changes what it reports, not the image). Attributes are interpolated at
    the pixel centre, not at the covered samples: with the weights at the samples a smooth
    ant at 400 x 300 is within 1 level on 98.5 % of pixels (max 59), at the centre on 100 %
    (max 1). ``tests/raster/test_multisample.py`` renders each of these with VTK;
    ``benchmarks/multisample.py`` measures plotters (100 % within 1 level on each, with 4
    and 2 samples).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _validate as v
from .._arrays import filled, zeros_on_demand
from .._jit import jit, nonnegative, parallel_for
from .._memory import ensure_memory
from ..colors import rgb_to_uint8
from ..errors import ValidationError
from ..reflection import MODELS
from ..scene import Scene, check_scene
from .fragments import Fragments
from .gbuffer import FRAGMENT_BYTES, MAX_SAMPLES_PER_SIDE, GBuffer, ensure_raster_memory, rasterize
from .shaders import IMAGE_BYTES, MAX_SUPERSAMPLE, SHADING_BYTES, RenderedImage, compose, shade, shadings_per_actor

_LLVMPIPE_4X = ((0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875))
#: llvmpipe's sample positions for each sample count a window reports, ``(x, y)`` in pixels from
#: the pixel's lower left corner (y up, as OpenGL's window): its one 4x pattern, of which a window
#: of 2 or 3 samples resolves the first 2 or 3; and 1, the pixel centre (no multisampling).
SAMPLE_POSITIONS: dict[int, tuple[tuple[float, float], ...]] = {
    1: ((0.5, 0.5),),
    **{n: _LLVMPIPE_4X[:n] for n in (2, 3, 4)},
}
#: The exponent of VTK's resolve of a multisampled framebuffer.
RESOLVE_GAMMA = 2.2
# each 8-bit level in the resolve's linear space
_GAMMA_TABLE = (np.arange(256) / 255.0) ** RESOLVE_GAMMA
# Bytes per pixel and per sample of the per-sample images (the primitive's key, 8-bit colour), and per pixel
# of the results (resolved image, covered count, the two edge masks).
_SAMPLE_PIXEL_BYTES = 11
_PIXEL_BYTES = 6


@dataclass(frozen=True, eq=False)
class MultisampledImage:
    """A multisampled render: the resolved 8-bit image, and per pixel what its samples hold.

    Images are row 0 at the top, as ``pyvista.Plotter.screenshot()``.

    Attributes
    ----------
    image : (H, W, 3) uint8
        The resolved image, level for level what the window's screenshot holds.
    covered : (H, W) uint8
        How many of the pixel's samples a triangle covers.
    edge : (H, W) bool
        Pixels whose samples do not all show the same actor (the background counting as one):
        where the resolve mixes surfaces. Pixels off it show one actor in every sample (the
        triangles of one mesh can still meet there). Not dilated: on every plotter measured
        (``benchmarks/multisample.py``) each pixel off it agreed within 1 level.
    triangle_edge : (H, W) bool
        Pixels whose samples do not all show the same triangle of the same actor (the
        background counting as one): ``edge``, and where triangles of one mesh meet in a pixel.
    samples : int
        The sample count.
    sample_colors : (samples, H, W, 3) uint8
        The 8-bit colour each sample holds before the resolve.
    gbuffers : tuple of GBuffer
        The G-buffer of each sample position (fragments with pixel-centre weights).
    overflow : int
        Channel values above 1 before clamping, over the fragments shaded (one per pixel and
        primitive).

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> from shadekit.raster.multisample import render_multisampled
    >>> ms = render_multisampled(sk.Scene(pv.Sphere(), window_size=(40, 30)), samples=4)
    >>> ms.image.dtype, ms.image.shape, int(ms.covered.max()), bool(ms.edge[15, 20]), bool(ms.edge.any())
    (dtype('uint8'), (30, 40, 3), 4, False, True)
    """

    image: np.ndarray
    covered: np.ndarray
    edge: np.ndarray
    triangle_edge: np.ndarray
    samples: int
    sample_colors: np.ndarray
    gbuffers: tuple[GBuffer, ...]
    overflow: int


def sample_count(samples: Any, name: str = "samples") -> int:
    """Check a sample count, as ``ren_win.GetMultiSamples()`` reports it after a render: 0 (no multisampling) is 1.

    Examples
    --------
    >>> sample_count(4), sample_count(0)
    (4, 1)
    """
    n = v.integer(name, samples)
    if n != 0 and n not in SAMPLE_POSITIONS:
        raise ValidationError(
            f"{name} must be 0 or one of {', '.join(map(str, SAMPLE_POSITIONS))} (the counts llvmpipe resolves), "
            f"got {n}; a window asked for more than 4 uses 4: pass ren_win.GetMultiSamples() after a render"
        )
    return max(n, 1)


def _stored(rgb: np.ndarray) -> np.ndarray:
    """Colours as the 8-bit framebuffer stores them: clamped to [0, 1], then :func:`~shadekit.rgb_to_uint8`."""
    return rgb_to_uint8(np.clip(rgb, 0.0, 1.0).reshape(-1, 3))


@jit(nogil=True)
def _resolve_part(lo, hi, samples, table, inv_gamma, out):  # pragma: no cover - compiled
    """``out[p, c]`` for the pixels ``lo .. hi - 1``: the gamma average of ``samples[:, p, c]`` (levels), a level itself
    where they are all equal."""
    n = samples.shape[0]
    for p in range(lo, hi):
        p = nonnegative(p)
        for c in range(3):
            first = samples[0, p, c]
            same = True
            for s in range(1, n):
                same = same and samples[s, p, c] == first
            if same:  # every level comes back through the gamma round trip: equal samples stay
                out[p, c] = first
                continue
            acc = 0.0
            for s in range(n):
                acc += table[samples[s, p, c]]
            out[p, c] = np.uint8(np.floor(min((acc / n) ** inv_gamma, 1.0) * 255.0 + 0.5))  # as rgb_to_uint8 rounds


def resolve(sample_colors: np.ndarray) -> np.ndarray:
    """Resolve 8-bit samples as VTK's resolve shader does: the gamma-2.2 average, back to 8 bits.

    Parameters
    ----------
    sample_colors : (n, ..., 3) uint8
        RGB samples along the first axis.

    Returns
    -------
    (..., 3) uint8

    Examples
    --------
    >>> white, black, grey = [255, 255, 255], [0, 0, 0], [128, 128, 128]
    >>> resolve(np.array([white, black, black, black], np.uint8)).tolist()  # a quarter white on black
    [136, 136, 136]
    >>> resolve(np.array([grey, grey], np.uint8)).tolist()  # equal samples stay
    [128, 128, 128]
    """
    samples = np.asarray(sample_colors, dtype=np.uint8)
    flat = np.ascontiguousarray(samples.reshape(samples.shape[0], -1, 3))
    out = np.empty(flat.shape[1:], np.uint8)
    parallel_for(_resolve_part, flat.shape[1], flat, _GAMMA_TABLE, 1.0 / RESOLVE_GAMMA, out, item_ns=6)
    return out.reshape(samples.shape[1:])


def _primitive_samples(gbuffers: Sequence[GBuffer], pixels: int) -> tuple[np.ndarray, list[np.ndarray]]:
    """The primitive each sample of each pixel shows, and each fragment's first earlier sample showing its primitive.

    Returns ``keys``, ``(samples, pixels)`` int64: ``actor << 32 | 2 * triangle + back``
    (-1 on the background), so that two samples show the same primitive (the same face of
    one triangle of one mesh) when their keys are equal, ``key >> 32`` is the mesh and
    ``key >> 1`` the mesh and triangle together; and per sample, for each of its fragments,
    the first earlier sample of its pixel with the same key, else -1.
    """
    keys = np.full((len(gbuffers), pixels), -1, np.int64)
    earlier = []
    for s, gb in enumerate(gbuffers):
        frag = gb.fragments
        earlier.append(np.empty(frag.index.shape[0], np.int64))
        parallel_for(
            _key_part,
            frag.index.shape[0],
            s,
            frag.index,
            frag.actor,
            frag.triangle,
            frag.front_facing,
            keys,
            earlier[s],
            item_ns=8,
        )
    return keys, earlier


@jit(nogil=True)
def _key_part(lo, hi, s, index, actor, triangle, front, keys, earlier):  # pragma: no cover - compiled
    """The keys of the fragments ``lo .. hi - 1`` of sample ``s``, and their first earlier samples
    (:func:`_primitive_samples`): a fragment writes its own pixel of its own sample, and reads the earlier ones."""
    for f in range(lo, hi):
        f = nonnegative(f)
        p = index[f]
        key = (np.int64(actor[f]) << 32) | (2 * triangle[f] + (0 if front[f] else 1))
        keys[s, p] = key
        first = -1
        for j in range(s):
            if keys[j, p] == key:
                first = j
                break
        earlier[f] = first


@jit(nogil=True)
def _store_part(lo, hi, s, index, earlier, slot, levels, colors):  # pragma: no cover - compiled
    """Store the 8-bit colour of the fragments ``lo .. hi - 1`` of sample ``s``: its own shaded level
    (``levels[slot[f]]``) where it is the first of its pixel's primitive, else the earlier sample's."""
    for f in range(lo, hi):
        f = nonnegative(f)
        p, j = index[f], earlier[f]
        for c in range(3):
            colors[s, p, c] = levels[slot[f], c] if j < 0 else colors[j, p, c]


@jit(nogil=True)
def _coverage_part(lo, hi, keys, covered, edge, triangle_edge):  # pragma: no cover - compiled
    """For the pixels ``lo .. hi - 1``: how many samples a triangle covers, and whether the samples' meshes (and
    their triangles) differ, the background counting as one."""
    for p in range(lo, hi):
        p = nonnegative(p)
        first = keys[0, p]
        count, mesh, triangle = 0, False, False
        for s in range(keys.shape[0]):
            key = keys[s, p]
            count += 1 if key >= 0 else 0
            mesh = mesh or (key >> 32) != (first >> 32)
            triangle = triangle or (key >> 1) != (first >> 1)
        covered[p], edge[p], triangle_edge[p] = count, mesh, triangle


def _join(parts: list[Fragments]) -> Fragments:
    return Fragments(*(np.concatenate(columns) for columns in zip(*parts)))


def render_multisampled(
    scene: Scene, shading: str | Sequence[str] = "phong", model: str = "vtk", samples: int = 4
) -> MultisampledImage:
    """Render a scene as a multisampled llvmpipe window shows it (see the module docstring).

    Parameters
    ----------
    scene : Scene
        Meshes, materials, lights, camera, window size and background.
    shading : str or sequence of str
        The shading, or one per actor (as :func:`~shadekit.raster.shade`).
    model : {"vtk", "phong", "blinn-phong"}
        The reflection model; ``"vtk"`` (the default) is VTK's.
    samples : int
        The window's sample count (``ren_win.GetMultiSamples()`` after a render), a key of
        :data:`SAMPLE_POSITIONS`, or 0 as 1: no multisampling (the image is then
        :func:`render`'s, in 8 bits, and no pixel is an edge).

    Returns
    -------
    MultisampledImage

    Raises
    ------
    ValidationError
        For a bad argument, or, before anything is drawn, a render the memory cannot hold.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> white = sk.Material(color="white", ambient=1.0, diffuse=0.0, specular=0.0)
    >>> scene = sk.Scene(pv.Cube(), white, [sk.AmbientLight()], window_size=(40, 30))
    >>> ms = render_multisampled(scene, "flat", samples=4)
    >>> sorted(set(ms.image[ms.edge, 0].tolist()))  # 1, 2 or 3 of 4 samples white on black, resolved
    [136, 186, 224]
    """
    scene = check_scene(scene)
    shadings = shadings_per_actor(shading, len(scene.actors))
    model = v.choice("model", model, MODELS)
    n = sample_count(samples)
    width, height = scene.window_size
    pixels = width * height
    ensure_raster_memory(
        scene,
        width,
        height,
        f"rendering {n} samples of",
        n * _SAMPLE_PIXEL_BYTES + _PIXEL_BYTES,
        n * (FRAGMENT_BYTES + SHADING_BYTES),
    )
    gbuffers = tuple(rasterize(scene, sample=position) for position in SAMPLE_POSITIONS[n])
    keys, earlier = _primitive_samples(gbuffers, pixels)
    # shade each (pixel, primitive) once: the fragments no earlier sample of their pixel has
    fresh = [e < 0 for e in earlier]
    shaded = _join([gb.fragments.subset(None if f.all() else np.flatnonzero(f)) for gb, f in zip(gbuffers, fresh)])
    ensure_memory(f"shading {shaded.index.size} fragments", shaded.index.size * SHADING_BYTES)
    rgb, overflow = shade(GBuffer((width, height), shaded, gbuffers[0].surfaces), scene, shadings, model)
    levels = _stored(rgb)
    colors = filled((n, pixels, 3), _stored(np.asarray(scene.background, dtype=np.float64)), np.uint8)
    start = 0
    for s, (gb, e, f) in enumerate(zip(gbuffers, earlier, fresh)):
        slot = start + np.cumsum(f) - 1  # each fresh fragment's row of the shaded levels
        parallel_for(_store_part, e.shape[0], s, gb.fragments.index, e, slot, levels, colors, item_ns=4)
        start += int(np.count_nonzero(f))
    covered, edge, triangle_edge = np.empty(pixels, np.uint8), np.empty(pixels, bool), np.empty(pixels, bool)
    parallel_for(_coverage_part, pixels, keys, covered, edge, triangle_edge, item_ns=7)
    return MultisampledImage(
        image=resolve(colors).reshape(height, width, 3),
        covered=covered.reshape(height, width),
        edge=edge.reshape(height, width),
        triangle_edge=triangle_edge.reshape(height, width),
        samples=n,
        sample_colors=colors.reshape(n, height, width, 3),
        gbuffers=gbuffers,
        overflow=overflow,
    )


def render(
    scene: Scene,
    shading: str | Sequence[str] = "phong",
    model: str = "phong",
    *,
    supersample: int = 1,
    multisamples: int = 0,
) -> RenderedImage:
    """Render a scene with shadekit's own rasterizer: flat, Gouraud or Phong shading.

    Parameters
    ----------
    scene : Scene
        Meshes, materials, lights, camera, window size and background.
    shading : {"flat", "gouraud", "phong"} or a sequence of them
        The shading algorithm (see :mod:`shadekit.raster.shaders`), or one per actor of the
        scene (flat for a plotter's flat-shaded actors, phong for its smooth ones).
    model : {"phong", "blinn-phong", "vtk"}
        The reflection model (:func:`~shadekit.illuminate`).
    supersample : int
        ``n`` renders ``n x n`` samples per pixel and averages them (a box filter), for
        smooth edges; 1 (the default) samples pixel centres only, as OpenGL without
        multisampling, so that images compare pixel for pixel with VTK's.
    multisamples : int
        The anti-aliasing of a multisampled VTK window on llvmpipe (:func:`render_multisampled`):
        the window's sample count (``ren_win.GetMultiSamples()`` after a render; 4 for
        PyVista's default plotter), one of :data:`SAMPLE_POSITIONS`. The image is then the
        resolved 8-bit levels divided by 255, to compare with the window's screenshot level
        for level. 0 or 1 (the default 0): no multisampling, the float image as before. Not
        with ``supersample``.

    Returns
    -------
    RenderedImage
        ``(H, W, 3)`` float array in [0, 1], row 0 at the top as
        ``pyvista.Plotter.screenshot()``, the background where nothing is drawn, with
        ``overflow`` and ``gbuffer`` attributes (multisampled: the G-buffer of the first
        sample position).

    Raises
    ------
    ValidationError
        For a bad argument, or, before anything is drawn, a render the memory cannot
        hold: the message gives the GiB needed and the GiB available.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> material = sk.Material(color="gold", diffuse=0.6, specular=0.3, specular_power=20)
    >>> scene = sk.Scene(pv.Sphere(), material, [sk.Headlight()], window_size=(64, 48))
    >>> image = sk.render(scene, shading="phong")
    >>> image.shape, image.overflow
    ((48, 64, 3), 0)
    >>> image[0, 0].tolist()  # the background
    [0.0, 0.0, 0.0]
    >>> smooth = sk.render(scene, "phong", "vtk", multisamples=4)
    >>> bool(((smooth * 255).round() == smooth * 255).all())  # 8-bit levels, as a screenshot
    True
    """
    scene = check_scene(scene)
    shadings = shadings_per_actor(shading, len(scene.actors))
    shading_name = shadings[0] if isinstance(shading, str) else shadings
    v.choice("model", model, MODELS)
    n = v.integer("supersample", supersample, 1, MAX_SUPERSAMPLE)
    ms = sample_count(multisamples, "multisamples")
    if ms > 1:
        if n > 1:
            raise ValidationError(f"multisamples={ms} and supersample={n} cannot be combined: choose one")
        multi = render_multisampled(scene, shadings, model, ms)
        return RenderedImage(multi.image / 255.0, multi.overflow, multi.gbuffers[0], shading_name, model)
    width, height = scene.window_size
    if max(width, height) * n > MAX_SAMPLES_PER_SIDE:
        raise ValidationError(
            f"supersample={n} on a {width}x{height} window needs {width * n}x{height * n} samples; "
            f"at most {MAX_SAMPLES_PER_SIDE} per side are rasterized"
        )
    samples = width * n * height * n
    # the peak, before anything is drawn: the frame buffers and the meshes' raster records, the G-buffer and the
    # shading of every pixel the meshes may cover, and the float64 image (measured: 212 bytes per sample for a
    # window the mesh covers, 84 for a sphere covering a quarter of it; counted: 242 and 86)
    ensure_raster_memory(scene, width * n, height * n, "rendering", IMAGE_BYTES, FRAGMENT_BYTES + SHADING_BYTES)
    gbuffer = rasterize(scene, window_size=(width * n, height * n))
    ensure_memory(
        f"shading {gbuffer.fragments.index.size} covered pixels",
        gbuffer.fragments.index.size * SHADING_BYTES + samples * IMAGE_BYTES,
    )
    rgb, overflow = shade(gbuffer, scene, shadings, model)
    black = not any(scene.background)  # zeroed memory: pages no fragment writes stay untouched
    image = zeros_on_demand((samples, 3)) if black else filled((samples, 3), scene.background, np.float64)
    compose(gbuffer.fragments.index, rgb, image)
    image = image.reshape(height * n, width * n, 3)
    if n > 1:
        image = image.reshape(height, n, width, n, 3).mean(axis=(1, 3))
    return RenderedImage(image, overflow, gbuffer, shading_name, model)
