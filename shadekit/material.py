"""Surface materials: the reflection coefficients of the Phong model.

The names follow VTK's ``vtkProperty`` and PyVista's ``add_mesh`` keywords; the
lecture's symbols map onto them as

=================  =====================  ===============================
lecture            shadekit / VTK         meaning
=================  =====================  ===============================
k_a                ``ambient``            fraction of ambient light reflected
k_d                ``diffuse``            fraction of diffuse light reflected
k_s                ``specular``           fraction of specular light reflected
alpha              ``specular_power``     shininess exponent
(surface colour)   ``color``              diffuse colour (and ambient colour by default)
=================  =====================  ===============================

VTK's ``vtkProperty`` holds the same values with two limits: it clamps ``ambient``,
``diffuse`` and ``specular`` to [0, 1] and ``specular_power`` to [0, 128]. A Material
beyond them is valid in shadekit, but :meth:`Material.to_vtk` refuses it rather than
let VTK clamp it silently.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from . import _validate as v
from ._typing import ArrayLike
from .errors import ValidationError

Coefficient = float | tuple[float, float, float]


class PointMaterial(NamedTuple):
    """Material values per surface point, as the reflection model consumes them.

    Each colour array is ``(N, 3)`` or ``(1, 3)`` (one value for all points) and
    already holds coefficient x colour, so that ``I_a = ambient * L_a`` and so on.

    Attributes
    ----------
    ambient : numpy.ndarray
        ``k_a * ambient_color`` per point.
    diffuse : numpy.ndarray
        ``k_d * color`` per point.
    specular : numpy.ndarray
        ``k_s * specular_color`` per point.
    specular_power : numpy.ndarray
        Shininess ``alpha`` per point, shape ``(N,)`` or ``(1,)``.
    """

    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    specular_power: np.ndarray


@dataclass(frozen=True)
class Material:
    """The reflective properties of a surface, as VTK's ``vtkProperty``.

    Parameters
    ----------
    color : RGB triple or colour name
        Base (diffuse) colour, linear RGB in [0, 1].
    ambient, diffuse, specular : float or RGB triple
        The lecture's k_a, k_d and k_s, each >= 0. An RGB triple gives each
        channel its own coefficient ("different coefficients for RGB components").
    specular_color : RGB triple or colour name
        Colour of the highlight.
    specular_power : float
        The shininess exponent alpha, > 0.
    ambient_color : RGB triple, colour name or None
        Colour of the ambient reflection; ``None`` means ``color``, as in VTK. A value
        equal to ``color`` is stored as ``None`` (the same material).

    Notes
    -----
    VTK's ``vtkProperty.SetColor`` (which PyVista's ``add_mesh(color=...)`` calls) sets
    the ambient, diffuse *and specular* colour. shadekit's ``specular_color`` is white
    unless given, the default of a fresh ``vtkProperty``; :meth:`from_vtk` reads
    whatever specular colour the property holds.

    Examples
    --------
    >>> import shadekit as sk
    >>> m = sk.Material(color="tomato", ambient=0.1, specular=0.5, specular_power=20)
    >>> m.specular_power
    20.0
    >>> sk.Material.from_vtk(m.to_vtk()) == m
    True
    """

    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    ambient: Coefficient = 0.0
    diffuse: Coefficient = 1.0
    specular: Coefficient = 0.0
    specular_color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    specular_power: float = 1.0
    ambient_color: tuple[float, float, float] | None = field(default=None)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "color", v.rgb("Material color", self.color))
        set_(self, "specular_color", v.rgb("Material specular_color", self.specular_color))
        if self.ambient_color is not None:
            ambient_color = v.rgb("Material ambient_color", self.ambient_color)
            set_(self, "ambient_color", None if ambient_color == self.color else ambient_color)
        for name in ("ambient", "diffuse", "specular"):
            set_(self, name, v.coefficient(f"Material {name}", getattr(self, name)))
        set_(self, "specular_power", v.positive("Material specular_power", self.specular_power))

    @property
    def effective_ambient_color(self) -> tuple[float, float, float]:
        """The ambient colour in use: ``ambient_color``, or ``color`` when that is ``None``."""
        return self.color if self.ambient_color is None else self.ambient_color

    def per_point(
        self, n_points: int = 1, colors: ArrayLike | None = None, *, in_unit_range: bool = True
    ) -> PointMaterial:
        """Expand to the per-point arrays of :class:`PointMaterial`.

        Parameters
        ----------
        n_points : int
            Number of points (only used when ``colors`` is given).
        colors : numpy.ndarray, optional
            ``(N, 3)`` per-point base colours (from scalars or an RGB array). As in
            VTK's default scalar material mode, they replace both the diffuse and
            the ambient colour.
        in_unit_range : bool
            Refuse colours outside [0, 1] (the default). ``False`` accepts any finite
            non-negative colours: vertex colours interpolated at a pixel centre outside
            their triangle (a multisampled edge pixel) leave [0, 1], as OpenGL's do.

        Examples
        --------
        >>> import shadekit as sk
        >>> sk.Material(color=(1, 0, 0), diffuse=0.5).per_point().diffuse
        array([[0.5, 0. , 0. ]])
        """
        ka = np.asarray(self.ambient, dtype=np.float64)
        kd = np.asarray(self.diffuse, dtype=np.float64)
        ks = np.asarray(self.specular, dtype=np.float64)
        if colors is None:
            ambient = (ka * np.asarray(self.effective_ambient_color))[None, :]
            diffuse = (kd * np.asarray(self.color))[None, :]
        else:
            colors = v.finite_array("per-point colors", colors, (n_points, 3))
            if np.any(colors < 0) or (in_unit_range and np.any(colors > 1)):
                raise ValidationError(
                    f"per-point colors must be RGB values in [0, 1], got values in [{colors.min():g}, {colors.max():g}]"
                )
            ambient = ka * colors
            diffuse = kd * colors
        specular = (ks * np.asarray(self.specular_color))[None, :]
        power = np.array([self.specular_power])
        return PointMaterial(ambient, diffuse, specular, power)

    @classmethod
    def from_vtk(cls, prop: Any) -> Material:
        """Read a ``vtkProperty`` (or ``pyvista.Property``, e.g. ``actor.prop``) into a Material.

        The property's ambient, diffuse and specular colours and coefficients and its
        specular power are read as they are; its interpolation, opacity and edge
        settings are not part of a Material.

        Raises
        ------
        ValidationError
            For something that is not a ``vtkProperty``, a physically based (PBR)
            property, or values a Material does not accept (a specular power of 0,
            colours outside [0, 1]).

        Examples
        --------
        >>> import vtk, shadekit as sk
        >>> prop = vtk.vtkProperty()
        >>> prop.SetSpecular(0.4)
        >>> sk.Material.from_vtk(prop).specular
        0.4
        """
        from vtkmodules.vtkRenderingCore import VTK_PBR, vtkProperty

        if not isinstance(prop, vtkProperty):
            raise ValidationError(
                f"Material.from_vtk needs a vtkProperty or pyvista.Property, got {type(prop).__name__}"
            )
        if prop.GetInterpolation() == VTK_PBR:
            raise ValidationError(
                "Material.from_vtk reads Phong-model properties; this vtkProperty uses PBR interpolation"
            )
        return cls(
            color=prop.GetDiffuseColor(),
            ambient=prop.GetAmbient(),
            diffuse=prop.GetDiffuse(),
            specular=prop.GetSpecular(),
            specular_color=prop.GetSpecularColor(),
            specular_power=prop.GetSpecularPower(),
            ambient_color=prop.GetAmbientColor(),
        )

    def to_vtk(self) -> Any:
        """A new ``vtkProperty`` with this material.

        With scalar coefficients ``Material.from_vtk(m.to_vtk()) == m`` exactly. VTK's
        coefficients are scalars, so an RGB coefficient ``k`` is folded into its colour
        ``c``: VTK gets the coefficient 1 and the colour ``k * c`` (each channel <= 1),
        the very product its shader and :meth:`per_point` use. Reading that property
        back gives a Material with coefficient 1 and colour ``k * c``: a different
        Material with the same :meth:`per_point` values (a scalar-coloured mesh, whose
        colours replace the property's, loses the per-channel coefficient in VTK).

        Raises
        ------
        ValidationError
            When a coefficient exceeds 1 or ``specular_power`` exceeds 128, which
            ``vtkProperty`` would clamp.

        Examples
        --------
        >>> import shadekit as sk
        >>> prop = sk.Material(color=(1, 0.5, 0), diffuse=(0.5, 1, 1)).to_vtk()
        >>> prop.GetDiffuse(), prop.GetDiffuseColor()
        (1.0, (0.5, 0.5, 0.0))
        """
        # vtkmodules, not ``vtk`` (which loads every VTK module: over a second); vtkRenderingOpenGL2
        # registers VTK's OpenGL classes, so that vtkProperty() is the class VTK renders with
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
        from vtkmodules.vtkRenderingCore import vtkProperty

        for name in ("ambient", "diffuse", "specular"):
            if np.max(getattr(self, name)) > 1:
                raise ValidationError(
                    f"Material {name}={getattr(self, name)!r} cannot go to VTK: vtkProperty clamps coefficients to [0, 1]"
                )
        if self.specular_power > VTK_MAX_SPECULAR_POWER:
            raise ValidationError(
                f"Material specular_power={self.specular_power!r} cannot go to VTK: "
                f"vtkProperty clamps it to [0, {VTK_MAX_SPECULAR_POWER:g}]"
            )
        prop = vtkProperty()
        for coeff, colour, set_coeff, set_colour in (
            (self.ambient, self.effective_ambient_color, prop.SetAmbient, prop.SetAmbientColor),
            (self.diffuse, self.color, prop.SetDiffuse, prop.SetDiffuseColor),
            (self.specular, self.specular_color, prop.SetSpecular, prop.SetSpecularColor),
        ):
            if isinstance(coeff, tuple):  # fold: VTK coefficient 1, colour k * c
                coeff, colour = 1.0, tuple(k * c for k, c in zip(coeff, colour))  # type: ignore[call-overload]
            set_coeff(coeff)
            set_colour(*colour)
        prop.SetSpecularPower(self.specular_power)
        return prop


def point_material(material: Material | PointMaterial, n_points: int, check_values: bool = True) -> PointMaterial:
    """Check ``material`` and return it as C-contiguous float64 per-point arrays with 1 or ``n_points`` rows.

    A :class:`Material` is expanded with :meth:`Material.per_point`; a
    :class:`PointMaterial` is checked as it is. With ``check_values=False`` only types
    and shapes are checked (the reflection kernel tests the values, NaN and inf and
    signs, itself).

    Raises
    ------
    ValidationError
        Something that is no material, arrays of the wrong shape or with rows matching
        neither 1 nor ``n_points``, and (with ``check_values``) NaN, inf, negative values
        or a specular power <= 0.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> point_material(sk.Material(diffuse=0.5), 10).diffuse
    array([[0.5, 0.5, 0.5]])
    >>> point_material(sk.PointMaterial(np.zeros((2, 3)), np.ones((1, 3)), np.zeros((1, 3)), np.ones(1)), 3)
    Traceback (most recent call last):
    ...
    shadekit.errors.ValidationError: material ambient must have 1 or 3 rows (one per point), got 2
    """
    if isinstance(material, Material):
        material = material.per_point()
    if not isinstance(material, PointMaterial):
        raise ValidationError(f"material must be a Material or a PointMaterial, got {material!r}")
    arrays = []
    for name, arr in zip(PointMaterial._fields, material):
        power = name == "specular_power"
        as_array = v.finite_array if check_values else v.float_array
        arr = as_array(f"material {name}", arr, (None,) if power else (None, 3))
        if arr.shape[0] not in (1, n_points):
            raise ValidationError(f"material {name} must have 1 or {n_points} rows (one per point), got {arr.shape[0]}")
        if check_values and ((power and not np.all(arr > 0)) or np.any(arr < 0)):
            raise ValidationError(f"material {name} must be {'> 0' if power else '>= 0'}, got {v.short(arr)}")
        arrays.append(np.ascontiguousarray(arr))
    return PointMaterial(*arrays)


#: The largest ``specular_power`` a ``vtkProperty`` holds (it clamps to [0, 128]).
VTK_MAX_SPECULAR_POWER = 128.0
