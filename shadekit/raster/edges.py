"""Surface with edges as VTK 9.7 draws it (``show_edges=True``): one pass, the edges mixed into each fragment.

VTK draws a surface and its edges in one pass (``vtkOpenGLPolyDataMapper::ReplaceShaderEdges``
with the geometry shader ``vtkPolyDataEdgesGS.glsl``, desktop OpenGL). The shader text was
read in the VTK 9.7.2 wheel's own library (its strings), the C++ around it in Kitware/VTK's
``vtkOpenGLPolyDataMapper.cxx`` and ``vtkOpenGLIndexBufferObject.cxx`` (9.x), and every rule
was measured against the wheel's renders (``tests/raster/test_edges.py``):

1. **Edge equations, per triangle** (geometry shader). The triangle's vertices in window
   pixels, ``p_i = (c_i.xy / c_i.w * 0.5 + 0.5) * (W, H)`` (the viewport's size; ``c_i`` the
   clip coordinates), and for each edge ``i`` from ``p_i`` to ``p_{i+1}`` the unit normal
   ``n_i = s * (-t_y, t_x)`` of its direction ``t``, turned inwards by the triangle's winding
   ``s = sign(cross(p_1 - p_0, p_2 - p_0))``. The triangle is emitted as it is: not widened,
   so an edge is drawn half by each of the two triangles that share it, and a silhouette
   edge only on its inner side.
2. **Hidden edges** (``vtkOpenGLIndexBufferObject::AppendTriangleIndexBuffer``). A polygon
   of ``n > 3`` corners is fanned into triangles ``(v_0, v_k, v_{k+1})``, ``k = 1 .. n - 2``;
   its edge bits say which triangle edges are polygon edges: edge 1 always, edge 0 for the
   first triangle, edge 2 for the last (a quad's diagonal is hidden). A triangle keeps all
   three. A hidden edge's distance is pushed out by one line width (``edgeEqn[i].z``).
   (A mesh of triangles only, with 32-bit cell arrays, uploads no bits at all: every edge
   shows, as with the bits of a triangle.)
3. **Per fragment, at the pixel centre** ``f = gl_FragCoord.xy`` (also for the samples of a
   multisampled pixel: without sample shading, the centre), with ``line_width`` the
   property's, but at least :data:`MIN_LINE_WIDTH` (VTK's uniform; measured: a width of 1
   draws as 1.1):
   ``edist_i = dot(n_i, f) - dot(n_i, p_i) + (line_width if edge i is hidden else 0)``,
   ``emix = clamp(0.5 + 0.5 * line_width - min_i edist_i, 0, 1)``. The shader also discards
   a fragment more than half a pixel outside a hidden edge; that never happens on llvmpipe,
   whose samples lie within 0.4 pixel of the centre (:data:`~shadekit.raster.multisample.SAMPLE_POSITIONS`):
   a triangle that covers a sample of the pixel has the centre less than 0.4 pixel outside it.
4. **Colour, before lighting**: ``diffuse = mix(diffuse, 0, emix * edge_opacity)`` and
   ``ambient = mix(ambient, edge_color, emix * edge_opacity)``, where ``ambient`` and
   ``diffuse`` are coefficient x colour (:class:`~shadekit.PointMaterial`). The specular
   term is left as it is; the edge colour enters as unlit ambient.

shadekit applies this where it lights per fragment (Phong, and flat with ``model="vtk"``);
the lecture's flat shading (one value per polygon) and Gouraud shading (vertex colours) do
not draw edges. ``render_lines_as_tubes``, VTK's edge flags (``vtkDataSetAttributes::EDGEFLAG``)
and triangle strips are not modelled (:func:`shadekit.plotter_import.read_renderer` leaves
their edges out). Nor is the polygon offset VTK gives a surface with edges, which only
matters where surfaces coincide (where the window check fails with or without edges). Seen
once in the tests: with a geometry shader in the pipeline, llvmpipe put one sample near a
shared edge into the other triangle (one edge pixel of 43200, 8 levels off).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..material import PointMaterial
from ..mesh import polygon_corners
from ..mesh_actor import MeshActor
from .clip import clip_matrix
from .fragments import Fragments

#: The narrowest line width VTK's edge shader is given: ``lineWidth < 1.1 ? 1.1 : lineWidth``
#: (``vtkOpenGLPolyDataMapper::SetMapperShaderParameters``); a width of 1 draws as 1.1.
MIN_LINE_WIDTH = 1.1


def edge_values(actor: MeshActor) -> np.ndarray:
    """VTK's edge bits of each triangle of the actor's surface: bit ``i`` set where edge ``i`` is a polygon edge.

    Edge ``i`` of a triangle runs from its point ``i`` to point ``i + 1`` (mod 3), in
    ``surface.triangles`` order (VTK's fan of each polygon).

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> edge_values(sk.MeshActor(pv.Plane(i_resolution=1, j_resolution=1))).tolist()  # a quad: its diagonal hidden
    [3, 6]
    >>> edge_values(sk.MeshActor(pv.Sphere()))[:3].tolist()
    [7, 7, 7]
    """
    sizes = polygon_corners(actor.mesh)[1]
    cells = actor.surface().triangle_cells
    per_cell = sizes - 2
    k = np.arange(cells.size) - np.repeat(np.cumsum(per_cell) - per_cell, per_cell)  # 0 .. n - 3 within its polygon
    n = sizes[cells]
    return (2 | np.where(k == 0, 1, 0) | np.where(k == n - 3, 4, 0)).astype(np.uint8)


def window_positions(actor: MeshActor, camera: Any, window_size: tuple[int, int]) -> np.ndarray:
    """The actor's points in window pixels ``(x, y)``, y up from the bottom, as VTK's edge shader places them.

    ``(c.xy / c.w * 0.5 + 0.5) * (W, H)`` with ``c`` the clip coordinates: no clipping, the
    division by ``w`` whatever its sign, as the geometry shader does.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Plane(), window_size=(40, 30))
    >>> window_positions(scene.actors[0], scene.camera, (40, 30)).shape
    (121, 2)
    """
    width, height = window_size
    points = actor.surface().points
    matrix = clip_matrix(camera, width / height)
    clip = points @ matrix[:, :3].T + matrix[:, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        ndc = clip[:, :2] / clip[:, 3:4]
    return (ndc * 0.5 + 0.5) * np.array([width, height], dtype=np.float64)


def edge_mix(
    actor: MeshActor, frag: Fragments, camera: Any, window_size: tuple[int, int], scale: float = 1.0
) -> np.ndarray:
    """How much of each fragment is edge: VTK's ``emix * edge_opacity`` at the pixel centre, in [0, 1].

    Parameters
    ----------
    actor : MeshActor
        A mesh with :attr:`~shadekit.MeshActor.edges`.
    frag : Fragments
        Its fragments (of a G-buffer of ``window_size``).
    camera : Camera
        The scene's camera.
    window_size : (width, height)
        The G-buffer's size in pixels.
    scale : float
        Pixels of the G-buffer per pixel of the window (a supersampled render's factor): the
        line width is scaled by it.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> from shadekit.mesh_actor import EdgeStyle
    >>> actor = sk.MeshActor(pv.Plane(i_resolution=1, j_resolution=1), edges=EdgeStyle(line_width=3))
    >>> scene = sk.Scene(actor, window_size=(40, 30))
    >>> frag = sk.rasterize(scene).fragments
    >>> mix = edge_mix(actor, frag, scene.camera, (40, 30))
    >>> float(mix.min()), float(mix.max())  # the square's middle, and along its four sides
    (0.0, 1.0)
    """
    style = actor.edges
    if style is None:
        return np.zeros(frag.index.shape[0])
    width, height = window_size
    line_width = max(style.line_width, MIN_LINE_WIDTH) * scale
    equations = edge_equations(actor, camera, window_size, line_width)
    row, col = np.divmod(frag.index, width)
    x, y = col + 0.5, (height - 1 - row) + 0.5  # gl_FragCoord, y up
    nearest = np.full(frag.index.shape[0], np.inf)
    per_fragment = np.take(equations, frag.triangle, axis=0)  # one gather of the three edges (np.take: faster)
    for i in range(3):
        eq = per_fragment[:, i]
        np.minimum(nearest, eq[:, 0] * x + eq[:, 1] * y + eq[:, 2], out=nearest)
    return np.clip(0.5 + 0.5 * line_width - nearest, 0.0, 1.0) * style.opacity


def edge_equations(actor: MeshActor, camera: Any, window_size: tuple[int, int], line_width: float) -> np.ndarray:
    """VTK's edge equations of each triangle, ``(T, 3, 3)``: for edge ``i``, ``(n_x, n_y, w)`` with ``edist = n . f + w``.

    ``n`` is the edge's inward unit normal in window pixels and ``w = -n . p_i``, plus
    ``line_width`` for an edge hidden inside its polygon (the geometry shader's ``edgeEqn``
    with its ``z`` folded into ``w``). A triangle of no area on screen has zero normals.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Plane(i_resolution=1, j_resolution=1), window_size=(40, 30))
    >>> eq = edge_equations(scene.actors[0], scene.camera, (40, 30), 1.1)
    >>> eq.shape, np.allclose(np.hypot(eq[..., 0], eq[..., 1]), 1.0)
    ((2, 3, 3), True)
    """
    corners = window_positions(actor, camera, window_size)[actor.surface().triangles]  # (T, 3, 2)
    side = np.roll(corners, -1, axis=1) - corners  # edge i runs from corner i to corner i + 1
    length = np.linalg.norm(side, axis=2, keepdims=True)
    unit = np.divide(side, length, out=np.zeros_like(side), where=length > 0)
    e01, e02 = side[:, 0], corners[:, 2] - corners[:, 0]
    winding = np.sign(e01[:, 0] * e02[:, 1] - e01[:, 1] * e02[:, 0])[:, None]
    equations = np.empty((*corners.shape[:2], 3))
    equations[..., 0] = -unit[..., 1] * winding
    equations[..., 1] = unit[..., 0] * winding
    hidden = (edge_values(actor)[:, None] >> np.arange(3)) & 1 == 0
    equations[..., 2] = -(equations[..., :2] * corners).sum(axis=2) + np.where(hidden, line_width, 0.0)
    return equations


def with_edges(material: PointMaterial, mix: np.ndarray, color: tuple[float, float, float]) -> PointMaterial:
    """The fragments' material with VTK's edge colouring: ambient towards ``color``, diffuse towards black, by ``mix``.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> m = with_edges(sk.Material(color=(1, 1, 1), ambient=0.2).per_point(), np.array([0.0, 1.0]), (1.0, 0.0, 0.0))
    >>> m.ambient.tolist(), m.diffuse.tolist()
    ([[0.2, 0.2, 0.2], [1.0, 0.0, 0.0]], [[1.0, 1.0, 1.0], [0.0, 0.0, 0.0]])
    """
    keep = (1.0 - mix)[:, None]
    ambient = material.ambient * keep + mix[:, None] * np.asarray(color, dtype=np.float64)
    return material._replace(ambient=ambient, diffuse=material.diffuse * keep)
