"""One mesh of a scene with its material and colouring, as one ``add_mesh`` call."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import pyvista as pv

from . import _validate as v
from ._typing import ArrayLike
from .colors import direct_rgb, map_scalars
from .errors import ValidationError
from .material import Material
from .mesh import dataset, polygon_corners, polygons
from .normals import WEIGHTINGS, split_sharp_edges
from .surface import Surface, check_surface, surface_of

NORMAL_SOURCES = ("pymeshlab", "mesh")


#: Private names of the arrays carried through ``polygons`` (surface extraction, dropping lines).
_CARRIED = "_shadekit_rgb"
_CARRIED_S = "_shadekit_texture_s"


class ColorTexture(NamedTuple):
    """VTK's colouring of point scalars interpolated before mapping (``interpolate_before_map=True``).

    VTK then interpolates a texture coordinate ``s`` per fragment and looks its colour up in
    a one-row texture of the colormap, nearest texel, instead of interpolating vertex colours
    (``vtkMapper::MapScalars``: its ``ColorCoordinates`` and ``ColorTextureMap``).

    Attributes
    ----------
    s : (P,) float array
        The texture coordinate of each point of the mesh as given, in [0, 1].
    table : (W, 3) float array
        The texture's colours in [0, 1]; a fragment at ``s`` takes
        ``table[clip(floor(s * W), 0, W - 1)]``.
    """

    s: np.ndarray
    table: np.ndarray


@dataclass(frozen=True)
class EdgeStyle:
    """The edges VTK draws over a surface with ``show_edges=True``: colour, line width and opacity.

    VTK draws them in the surface's own pass (:mod:`shadekit.raster.edges`): near each
    polygon edge the fragment's ambient colour is mixed towards ``color`` and its diffuse
    colour towards black, before lighting, by up to ``opacity``, over about ``line_width``
    pixels across the edge (half of it on each side).

    Parameters
    ----------
    color : RGB triple or colour name
        ``edge_color`` (``vtkProperty.GetEdgeColor``).
    line_width : float
        ``line_width`` in pixels, >= 0 (``vtkProperty.GetLineWidth``).
    opacity : float
        ``edge_opacity`` in [0, 1] (``vtkProperty.GetEdgeOpacity``).

    Examples
    --------
    >>> from shadekit.mesh_actor import EdgeStyle
    >>> EdgeStyle("red", line_width=3)
    EdgeStyle(color=(1.0, 0.0, 0.0), line_width=3.0, opacity=1.0)
    """

    color: tuple[float, float, float] = (0.0, 0.0, 0.0)
    line_width: float = 1.0
    opacity: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "color", v.rgb("EdgeStyle color", self.color))
        object.__setattr__(self, "line_width", v.non_negative("EdgeStyle line_width", self.line_width))
        opacity = v.non_negative("EdgeStyle opacity", self.opacity)
        if opacity > 1:
            raise ValidationError(f"EdgeStyle opacity must be in [0, 1], got {opacity!r}")
        object.__setattr__(self, "opacity", opacity)


@dataclass(frozen=True, eq=False)
class MeshActor:
    """One mesh of a scene with its material and colouring, as one ``add_mesh`` call.

    The colours are worked out once, on the mesh as given (so a colormap's range is
    the whole array's, as PyVista's), then carried to the polygons that are shaded.

    Parameters
    ----------
    mesh : pyvista.DataSet or vtkDataSet
        The surface. A volumetric mesh (UnstructuredGrid, ImageData, ...) contributes
        its outer surface; lines and vertices are dropped, their cell data with them.
    material : Material
        Reflection coefficients.
    scalars : str or array, optional
        Colour the surface from data, as ``add_mesh(scalars=...)``: the name of a point
        or cell array, or an array with one value (or one row) per point or cell of
        ``mesh``. The colours replace the material's diffuse and ambient colour.
    cmap : str
        Matplotlib colormap for scalar data.
    clim : (min, max), optional
        Scalar range of the colormap; the data range by default.
    rgb : bool or None
        Use a 3- or 4-component array as colours directly (uint8 0-255 or floats in
        [0, 1]). ``None`` (the default) does so for an array named ``*_rgb`` or
        ``*_rgba`` (PyVista's rule) or of dtype uint8 (VTK's default colour mode);
        ``False`` maps any multi-component array by its magnitude, as PyVista does.
    preference : {"point", "cell"}
        Which association to take when a name or array length matches both.
    normals : {"pymeshlab", "mesh"}
        Point normals computed by pymeshlab (default), or the mesh's own ``Normals``.
    weighting : str
        pymeshlab point-normal weighting (see :func:`shadekit.point_normals`).
    feature_angle : float, optional
        Split the surface along edges sharper than this many degrees (see
        :func:`shadekit.split_sharp_edges`), so hard edges stay hard under smooth shading.
    color_texture : ColorTexture, optional
        Colour each fragment as VTK does for point scalars interpolated before mapping
        (:class:`ColorTexture`; :meth:`Scene.from_plotter <shadekit.Scene.from_plotter>`
        reads it for a window check). The ``scalars`` still give the vertex colours, which
        Gouraud shading and VTK's side of a scene check use.
    edges : EdgeStyle, optional
        Draw the polygons' edges over the surface as VTK does for ``show_edges=True``
        (:class:`EdgeStyle`, :mod:`shadekit.raster.edges`), in the per-fragment shadings
        (Phong, and flat with ``model="vtk"``); a window check reads it from the plotter.

    Attributes
    ----------
    mesh : pyvista.PolyData
        The polygons that are shaded (the input itself when it is polygons only).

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
    scalars: str | ArrayLike | None = None
    cmap: str = "viridis"
    clim: tuple[float, float] | None = None
    rgb: bool | None = None
    preference: str = "point"
    normals: str = "pymeshlab"
    weighting: str = "angle"
    feature_angle: float | None = None
    color_texture: ColorTexture | None = field(default=None, repr=False)
    edges: EdgeStyle | None = None
    _colors: tuple[str, np.ndarray] | None = field(default=None, init=False, repr=False)
    _texture: ColorTexture | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.material, Material):
            raise ValidationError(f"material must be a shadekit Material, got {v.short(self.material)}")
        v.choice("preference", self.preference, ("point", "cell"))
        v.choice("normals", self.normals, NORMAL_SOURCES)
        v.choice("weighting", self.weighting, WEIGHTINGS)
        if self.rgb not in (None, True, False):
            raise ValidationError(f"rgb must be True, False or None, got {v.short(self.rgb)}")
        if self.edges is not None and not isinstance(self.edges, EdgeStyle):
            raise ValidationError(f"edges must be a shadekit.mesh_actor.EdgeStyle or None, got {v.short(self.edges)}")
        if self.scalars is None:
            object.__setattr__(self, "mesh", self._split(polygons(self.mesh)))
            check_surface(self.mesh, self.normals)
            return
        given = dataset(self.mesh)
        assoc, rgb = self._resolve_colors(given)
        carrier = given.copy(deep=False)
        (carrier.point_data if assoc == "point" else carrier.cell_data)[_CARRIED] = rgb
        texture = self.color_texture
        if texture is not None:
            texture = _check_texture(texture, given.n_points, assoc)
            carrier.point_data[_CARRIED_S] = texture.s
        mesh = self._split(polygons(carrier))
        data = mesh.point_data if assoc == "point" else mesh.cell_data
        rgb = np.asarray(data.pop(_CARRIED), dtype=np.float64)
        if texture is not None:
            texture = ColorTexture(np.asarray(mesh.point_data.pop(_CARRIED_S), dtype=np.float64), texture.table)
        object.__setattr__(self, "mesh", mesh)
        object.__setattr__(self, "_colors", (assoc, rgb))
        object.__setattr__(self, "_texture", texture)
        check_surface(mesh, self.normals)

    def _split(self, mesh: pv.PolyData) -> pv.PolyData:
        """The polygons, split along sharp edges when a ``feature_angle`` is given."""
        return mesh if self.feature_angle is None else split_sharp_edges(mesh, self.feature_angle)

    def surface(self) -> Surface:
        """Return the cached camera-independent arrays of this mesh (see :class:`shadekit.surface.Surface`)."""
        return surface_of(self.mesh, self.weighting, self.normals)

    def texture(self) -> ColorTexture | None:
        """Return the :class:`ColorTexture` per point of :attr:`mesh` (carried to its polygons), or ``None``."""
        return self._texture

    def colors(self) -> tuple[str, np.ndarray] | None:
        """Return the colours ``(association, (N, 3) RGB in [0, 1])`` per point or cell of :attr:`mesh`, or ``None`` without scalars."""
        return self._colors

    def point_colors(self) -> np.ndarray | None:
        """Average the colours to one base colour per point, ``(P, 3)``: cell colours are averaged over the polygons around each point.

        ``None`` without scalars. A point that no polygon uses keeps black.

        Examples
        --------
        >>> import numpy as np, pyvista as pv, shadekit as sk
        >>> square = pv.Plane(i_resolution=2, j_resolution=1)  # two quads side by side
        >>> actor = sk.MeshActor(square, scalars=np.array([[255, 0, 0], [0, 0, 255]], np.uint8))
        >>> actor.point_colors()[:3].round(2).tolist()
        [[1.0, 0.0, 0.0], [0.5, 0.0, 0.5], [0.0, 0.0, 1.0]]
        """
        if self._colors is None:
            return None
        assoc, rgb = self._colors
        if assoc == "point":
            return rgb
        conn, sizes = polygon_corners(self.mesh)
        total = np.zeros((self.mesh.n_points, 3))
        np.add.at(total, conn, rgb[np.repeat(np.arange(sizes.size), sizes)])
        count = np.bincount(conn, minlength=self.mesh.n_points).astype(np.float64)[:, None]
        return np.divide(total, count, out=np.zeros_like(total), where=count > 0)

    def cell_colors(self) -> np.ndarray | None:
        """Average the colours to one base colour per polygon, ``(C, 3)``: point colours are averaged over each polygon's vertices.

        ``None`` without scalars.

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> quad = pv.Plane(i_resolution=1, j_resolution=1)
        >>> sk.MeshActor(quad, scalars=[0.0, 0.0, 1.0, 1.0], cmap="gray").cell_colors().tolist()
        [[0.5, 0.5, 0.5]]
        """
        if self._colors is None:
            return None
        assoc, rgb = self._colors
        if assoc == "cell":
            return rgb
        conn, sizes = polygon_corners(self.mesh)
        offsets = np.concatenate(([0], np.cumsum(sizes)[:-1]))
        return np.add.reduceat(rgb[conn], offsets, axis=0) / sizes[:, None]

    def _resolve_colors(self, mesh: pv.DataSet) -> tuple[str, np.ndarray]:
        """Association and RGB colours of the scalars on the mesh as given."""
        name = self.scalars if isinstance(self.scalars, str) else None
        if name is not None:
            where = [("point", mesh.point_data), ("cell", mesh.cell_data)]
            if self.preference == "cell":
                where.reverse()
            found = [(assoc, data[name]) for assoc, data in where if name in data]
            if not found:
                names = sorted(set(mesh.point_data) | set(mesh.cell_data))
                raise ValidationError(f"scalars {name!r} is not a point or cell array of the mesh; it has {names}")
            assoc, values = found[0][0], np.asarray(found[0][1])
        else:
            values = np.asarray(self.scalars)
            sizes = {"point": mesh.n_points, "cell": mesh.n_cells}
            order = ["point", "cell"] if self.preference == "point" else ["cell", "point"]
            matches = [a for a in order if values.ndim in (1, 2) and values.shape[0] == sizes[a]]
            if not matches:
                raise ValidationError(
                    f"scalars must have one value (or one row) per point ({mesh.n_points}) or per cell "
                    f"({mesh.n_cells}) of the mesh, got an array of shape {values.shape}"
                )
            assoc = matches[0]
        if values.ndim not in (1, 2):
            raise ValidationError(
                f"scalars must be one value or one row per {assoc}, got an array of shape {values.shape}"
            )
        direct = self.rgb
        if direct is None:
            named_rgb = name is not None and name.endswith(("_rgb", "_rgba"))
            direct = values.ndim == 2 and (named_rgb or values.dtype == np.uint8)
        if direct:
            return assoc, direct_rgb(values)
        if values.dtype == np.bool_:
            values = values.astype(np.float64)
        if values.ndim == 2:
            values = np.linalg.norm(values, axis=1)  # PyVista and VTK colour vectors by magnitude
        return assoc, map_scalars(values, self.cmap, self.clim)


def _check_texture(texture: Any, n_points: int, assoc: str) -> ColorTexture:
    """Check a :class:`ColorTexture` against the mesh as given and the association of the scalars."""
    if not isinstance(texture, ColorTexture):
        raise ValidationError(f"color_texture must be a shadekit ColorTexture, got {v.short(texture)}")
    if assoc != "point":
        raise ValidationError("color_texture colours point scalars; these scalars are cell data")
    s = v.finite_array("color_texture s", texture.s, (n_points,))
    table = v.finite_array("color_texture table", texture.table, (None, 3))
    if table.shape[0] == 0 or np.any(table < 0) or np.any(table > 1) or np.any(s < 0) or np.any(s > 1):
        raise ValidationError("color_texture needs s in [0, 1] and a non-empty table of colours in [0, 1]")
    return ColorTexture(s, table)
