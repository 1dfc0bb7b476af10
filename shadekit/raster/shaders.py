"""Images of a scene: flat, Gouraud or Phong shading over the G-buffer.

Visibility comes first (:func:`~shadekit.rasterize`), shading after, once per visible
pixel:

``"flat"``
    One intensity per polygon: the reflection model at the polygon's centroid with its
    cell normal, as :func:`~shadekit.cell_illumination` (evaluated for the polygons in
    view only). With ``model="vtk"`` the face normal stays constant but the model is
    evaluated at every pixel's own position, as VTK lights flat polygons per fragment.
``"gouraud"``
    The vertex intensities of :func:`~shadekit.point_illumination`, clamped as vertex
    colours are, and interpolated perspective-correctly over each triangle, as OpenGL
    interpolates vertex colours.
``"phong"``
    Positions and normals interpolated per pixel, the normal renormalized, and the
    reflection model evaluated at every pixel.

Back faces (clockwise on screen) are lit with the normal flipped, as VTK's two-sided
lighting does. The total is clamped to [0, 1] as the framebuffer clamps it; the image's
``overflow`` counts the pixel channel values above 1 before clamping.

A mesh with :attr:`~shadekit.MeshActor.edges` gets VTK's edges (``show_edges=True``,
:mod:`shadekit.raster.edges`) in the shadings that light per fragment: Phong, and flat
with ``model="vtk"``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from .. import _validate as v
from .._jit import jit, nonnegative, parallel_for
from ..errors import ValidationError
from ..light_packing import PackedLights, pack_lights
from ..material import PointMaterial
from ..reflection import MODELS, illuminate
from ..scene import MeshActor, Scene, check_scene
from ..shading import SHADINGS, point_illumination
from .edges import edge_mix, with_edges
from .fragments import Fragments, fragment_positions, fragment_positions_normals, interpolated
from .gbuffer import GBuffer

#: Largest supersampling factor (n x n samples per pixel).
MAX_SUPERSAMPLE = 8
#: Bytes per covered pixel that shading adds to the G-buffer (measured peak, rounded up).
SHADING_BYTES = 144
#: Bytes per sample of the float64 image.
IMAGE_BYTES = 24


class RenderedImage(np.ndarray):
    """An ``(H, W, 3)`` float image in [0, 1] with what made it.

    It is a plain numpy array (row 0 at the top, as ``Plotter.screenshot``) with a few
    attributes; arithmetic on it gives ordinary arrays.

    Attributes
    ----------
    overflow : int
        How many pixel channel values exceeded 1 before clamping ("beware of overflows").
        With supersampling, counted over the samples.
    gbuffer : GBuffer
        The visibility and attributes the image was shaded from (at the sample resolution).
    shading : str or tuple of str
        The shading algorithm used (one per actor where the render was given one per actor).
    model : str
        The reflection model used.
    """

    # set by render(); a view or slice of a render keeps them (__array_finalize__)
    overflow: int
    gbuffer: GBuffer
    shading: str | tuple[str, ...]
    model: str

    def __new__(
        cls, image: np.ndarray, overflow: int, gbuffer: GBuffer, shading: str | tuple[str, ...], model: str
    ) -> RenderedImage:
        obj = np.asarray(image).view(cls)
        obj.overflow, obj.gbuffer, obj.shading, obj.model = int(overflow), gbuffer, shading, model
        return obj

    def __array_finalize__(self, obj: Any) -> None:
        for name in ("overflow", "gbuffer", "shading", "model"):
            setattr(self, name, getattr(obj, name, None))

    def __array_wrap__(self, array: np.ndarray, context: Any = None, return_scalar: bool = False) -> Any:
        array = np.asarray(array)  # results of arithmetic are data, not this render
        return array[()] if return_scalar else array

    def __reduce__(self) -> Any:
        return (np.array, (np.asarray(self),))


def compose(index: np.ndarray, rgb: np.ndarray, out: np.ndarray) -> None:
    """Write each fragment's colour, clamped to [0, 1], into the framebuffer ``out`` (the background already there; compiled)."""
    # 2 ns a fragment into memory already there, 14 into new pages
    parallel_for(_compose_part, index.shape[0], index, rgb, out, item_ns=3)


@jit(nogil=True)
def _compose_part(lo, hi, index, rgb, out):  # pragma: no cover - compiled
    """The fragments ``lo .. hi - 1`` of :func:`compose`."""
    for f in range(lo, hi):
        f = nonnegative(f)
        p = index[f]
        for c in range(3):
            out[p, c] = min(max(rgb[f, c], 0.0), 1.0)


def _oriented(normals: np.ndarray, frag: Fragments) -> np.ndarray:
    """Normals flipped on back faces (two-sided lighting)."""
    if frag.front_facing.all():
        return normals
    return normals * np.where(frag.front_facing, 1.0, -1.0)[:, None]


def _pixel_colors(actor: MeshActor, frag: Fragments) -> np.ndarray | None:
    """Base colour of each fragment: point colours interpolated, cell colours looked up.

    Interpolated colours are not clamped above: at a pixel centre outside its triangle
    (a multisampled edge pixel) they extrapolate, and OpenGL lights the extrapolated
    colour and clamps only the result. Below 0 they are clamped (shadekit's materials
    are not negative), which can brighten such a pixel where VTK's would go darker.
    With a :class:`~shadekit.mesh_actor.ColorTexture` the fragment takes the colour of
    the texel at its interpolated coordinate (nearest, clamped to the edge), as VTK does
    for scalars interpolated before mapping.
    """
    colors = actor.colors()
    if colors is None:
        return None
    assoc, rgb = colors
    if assoc == "cell":
        return rgb[frag.cell]
    texture = actor.texture()
    triangles = actor.surface().triangles
    if texture is not None:
        s = interpolated(frag, triangles, texture.s[:, None])[:, 0]
        width = texture.table.shape[0]
        return texture.table[np.clip(np.floor(s * width), 0, width - 1).astype(np.intp)]
    return np.maximum(interpolated(frag, triangles, rgb), 0.0)


class FragmentSurface(NamedTuple):
    """What a per-pixel shader lights each fragment with."""

    position: np.ndarray  #: (N, 3) interpolated world position
    normal: np.ndarray  #: (N, 3) unit normal, flipped on back faces (two-sided lighting)
    material: PointMaterial  #: the material with the fragment's base colour


def fragment_surface(
    actor: MeshActor, frag: Fragments, shading: str, edges: np.ndarray | None = None
) -> FragmentSurface:
    """Interpolate the surface a per-pixel shader lights at each fragment: position, normal, material.

    The normal is the cell normal for ``"flat"`` (VTK's flat shading) or the interpolated
    point normal, flipped on back faces (two-sided lighting); the material carries the
    fragment's base colour (point colours interpolated, cell colours looked up), and with
    ``edges`` (:func:`~shadekit.raster.edges.edge_mix` of each fragment) VTK's edge colouring.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), window_size=(40, 30))
    >>> frag = sk.rasterize(scene).fragments
    >>> lit = fragment_surface(scene.actors[0], frag, "phong")
    >>> lit.position.shape == lit.normal.shape == (frag.index.size, 3)
    True
    """
    surf = actor.surface()
    if shading == "flat":
        position, normal = fragment_positions(frag, surf), _oriented(surf.cell_normals[frag.cell], frag)
    else:
        position, normal = fragment_positions_normals(frag, surf, two_sided=True)  # one pass over the mesh
    material = actor.material.per_point(frag.index.shape[0], _pixel_colors(actor, frag), in_unit_range=False)
    if edges is not None and actor.edges is not None:
        material = with_edges(material, edges, actor.edges.color)
    return FragmentSurface(position, normal, material)


def _shade_phong(actor: MeshActor, frag: Fragments, scene: Scene, lights: PackedLights, model: str, edges):
    at = fragment_surface(actor, frag, "phong", edges)
    lit = illuminate(at.position, at.normal, scene.camera, lights, at.material, model, clamp=False, terms=False)
    return lit.total, lit.overflow


def _shade_flat(actor: MeshActor, frag: Fragments, scene: Scene, lights: PackedLights, model: str, edges):
    surf = actor.surface()
    cell_rgb = actor.cell_colors()
    if model == "vtk":  # VTK: the face normal, but light, view vectors and point colours per fragment
        # (VTK interpolates point colours even with flat interpolation: tests/test_crosscheck.py, point scalars)
        at = fragment_surface(actor, frag, "flat", edges)
        lit = illuminate(at.position, at.normal, scene.camera, lights, at.material, model, clamp=False, terms=False)
        return lit.total, lit.overflow
    # the lecture's flat shading (as cell_illumination): one value per polygon, at its centroid with its
    # normal, flipped when it is seen from behind; evaluated for the polygons in view only
    key = 2 * frag.cell + ~frag.front_facing
    seen = np.zeros(2 * surf.cell_normals.shape[0], bool)
    seen[key] = True
    keys = np.flatnonzero(seen)
    slot = np.cumsum(seen) - 1
    cells = keys >> 1
    normals = surf.cell_normals[cells] * np.where(keys & 1, -1.0, 1.0)[:, None]
    material = actor.material.per_point(cells.size, None if cell_rgb is None else cell_rgb[cells])
    lit = illuminate(surf.cell_centers[cells], normals, scene.camera, lights, material, model, clamp=False, terms=False)
    total = lit.total[slot[key]]
    return total, int(np.count_nonzero(total > 1.0))


def _shade_gouraud(actor: MeshActor, frag: Fragments, scene: Scene, lights: PackedLights, model: str, edges):
    surf = actor.surface()
    groups = [(frag.front_facing, point_illumination(actor, scene, model, clamp=False).total)]
    if not frag.front_facing.all():  # the vertices lit from behind, for the back faces in view
        groups.append((~frag.front_facing, point_illumination(actor, scene, model, clamp=False, back=True).total))
    total = np.empty((frag.index.shape[0], 3))
    overflow = 0
    for mask, vertex in groups:
        whole = bool(mask.all())
        part = frag if whole else frag.subset(np.flatnonzero(mask))
        # vertex colours are clamped before OpenGL interpolates them; overflow is counted unclamped
        overflow += int(np.count_nonzero(interpolated(part, surf.triangles, vertex) > 1.0))
        colours = interpolated(part, surf.triangles, np.clip(vertex, 0.0, 1.0))
        if whole:
            total = colours
        else:
            total[mask] = colours
    return total, overflow


_SHADERS = {"flat": _shade_flat, "gouraud": _shade_gouraud, "phong": _shade_phong}


def shadings_per_actor(shading: Any, n_actors: int) -> tuple[str, ...]:
    """One shading name per actor: a name for all of them, or a sequence of one name per actor (checked).

    Examples
    --------
    >>> shadings_per_actor("phong", 2), shadings_per_actor(["flat", "phong"], 2)
    (('phong', 'phong'), ('flat', 'phong'))
    """
    if isinstance(shading, str):
        return (v.choice("shading", shading, SHADINGS),) * n_actors
    try:
        names = tuple(shading)
    except TypeError:
        raise ValidationError(
            f"shading must be one of {', '.join(SHADINGS)} or a sequence of them, one per actor, got {shading!r}"
        ) from None
    if len(names) != n_actors:
        raise ValidationError(f"shading has {len(names)} names for a scene of {n_actors} actors: give one per actor")
    return tuple(v.choice(f"shading[{k}]", name, SHADINGS) for k, name in enumerate(names))


def shade(
    gbuffer: GBuffer, scene: Scene, shading: str | Sequence[str] = "phong", model: str = "phong"
) -> tuple[np.ndarray, int]:
    """Shade the covered pixels of a G-buffer (the second half of :func:`~shadekit.render`).

    Parameters
    ----------
    gbuffer : GBuffer
        :func:`~shadekit.rasterize` of ``scene`` (at any window size).
    scene : Scene
        The scene the G-buffer was rasterized from: materials, lights and camera.
    shading : str or sequence of str
        As in :func:`~shadekit.render`: one shading for every actor, or one per actor of the scene
        (in ``scene.actors`` order), as a plotter holds flat and smooth actors side by side.
    model : str
        As in :func:`~shadekit.render`.

    Returns
    -------
    rgb : (N, 3) float64
        Unclamped intensity of each fragment, in ``gbuffer.fragments`` order.
    overflow : int
        Channel values above 1.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> from shadekit.raster import shade
    >>> scene = sk.Scene(pv.Sphere(), lights=[sk.Headlight()], window_size=(40, 30))
    >>> gbuffer = sk.rasterize(scene)
    >>> rgb, overflow = shade(gbuffer, scene, "gouraud")
    >>> rgb.shape == (gbuffer.fragments.index.size, 3), overflow
    (True, 0)
    >>> bool((shade(gbuffer, scene, ["flat"])[0] == shade(gbuffer, scene, "flat")[0]).all())
    True
    """
    scene = check_scene(scene)
    shaders = [_SHADERS[name] for name in shadings_per_actor(shading, len(scene.actors))]
    model = v.choice("model", model, MODELS)
    if (
        not isinstance(gbuffer, GBuffer)
        or len(gbuffer.surfaces) != len(scene.actors)
        or any(surf is not actor.surface() for surf, actor in zip(gbuffer.surfaces, scene.actors))
    ):
        raise ValidationError("the G-buffer must come from sk.rasterize of this scene (same meshes, unchanged)")
    lights = pack_lights(scene.lights, scene.camera)
    frag = gbuffer.fragments
    rgb = np.empty((frag.index.shape[0], 3))
    overflow = 0
    for a, (actor, shader) in enumerate(zip(scene.actors, shaders)):
        sel = np.flatnonzero(frag.actor == a) if len(scene.actors) > 1 else None
        part = frag.subset(sel)
        if part.index.shape[0] == 0:
            continue
        edges = None  # VTK's edges (show_edges=True), mixed in by the per-fragment shaders
        if actor.edges is not None:
            edges = edge_mix(
                actor, part, scene.camera, gbuffer.window_size, gbuffer.window_size[0] / scene.window_size[0]
            )
        total, over = shader(actor, part, scene, lights, model, edges)
        overflow += over
        if sel is None:
            rgb = total
        else:
            rgb[sel] = total
    return rgb, overflow
