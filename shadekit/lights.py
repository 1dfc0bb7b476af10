"""Light sources, as the lecture lists them: ambient, directional, point, spot and area.

All lights carry a ``color`` (linear RGB in [0, 1]) and an ``intensity`` (>= 0); the
light's radiance is ``color * intensity`` (the lecture's L_a, L_d and L_s, which VTK
and shadekit take to be the same colour for diffuse and specular).

Positions and directions are world coordinates, except for lights with
``frame="camera"``: those are given in VTK's camera-light frame (camera at (0, 0, 1)
looking at the origin, up (0, 1, 0), one unit = the camera distance) and follow the
camera, as a ``vtkLight`` of type CameraLight does. :class:`Headlight` always shines
from the camera along its view direction.

``light.to_vtk()`` gives the ``vtkLight`` and :meth:`Light.from_vtk` reads one back.
VTK has no ambient or area light: an :class:`AmbientLight` has no ``vtkLight`` (VTK's
ambient term is the property's ``ambient * ambient_color`` alone), and an
:class:`AreaLight` goes to VTK as its point-light samples.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace
from typing import Any, cast

import numpy as np

from . import _validate as v
from ._arrays import unit_rows
from .camera import Camera
from .errors import ValidationError

_FRAMES = ("world", "camera")
#: The largest spot ``exponent`` a ``vtkLight`` holds (it clamps to [0, 128]).
VTK_MAX_EXPONENT = 128.0
#: The most lights (an area light counting its samples) shadekit hands to VTK in one render. VTK writes each
#: light into its fragment shader as 7 uniforms (colour, direction, position, attenuation, cone angle, exponent,
#: positional); Mesa's llvmpipe takes 4096 uniform vectors (16384 components) per fragment shader, so 585 lights
#: fit even with every uniform in a vector of its own, and beyond that the shader may fail to link (the issue saw
#: it from about 2,000 lights). Compiling is slow well before: here 100 lights took 52 s. Other OpenGL drivers
#: may take fewer. :class:`shadekit.VTKPipeline` (and so :func:`shadekit.render_vtk` and ``compare``) refuses more.
VTK_MAX_LIGHTS = 512


class Light:
    """Base class of every shadekit light; :meth:`from_vtk` reads any ``vtkLight``."""

    @staticmethod
    def from_vtk(vtk_light: Any, camera: Camera | Any = None) -> Light:
        """Read a ``vtkLight`` or ``pyvista.Light`` into a shadekit light.

        Headlights become :class:`Headlight`; camera lights keep ``frame="camera"`` (their
        VTK coordinates), so they follow whatever camera the scene has. A positional light
        with a cone angle below 90 degrees is a :class:`SpotLight`, otherwise a
        :class:`PointLight` (VTK ignores the cone from 90 degrees on); a non-positional
        light is a :class:`DirectionalLight` travelling from its position to its focal
        point. The light's colour is its diffuse colour, the one VTK's shader uses. A scene
        light with a ``TransformMatrix`` is read at its transformed position and focal point,
        where VTK renders it.

        Parameters
        ----------
        vtk_light : vtkLight or pyvista.Light
            Any light type: scene light, camera light or headlight.
        camera : Camera, vtkCamera or pyvista.Camera, optional
            With a camera, camera lights and headlights come back placed in the world
            (as VTK places them when it renders with that camera); without, they stay
            in their camera frame.

        Raises
        ------
        ValidationError
            For something that is not a ``vtkLight``, a light that is switched off (VTK
            ignores it: leave it out), or values a shadekit light refuses.

        Examples
        --------
        >>> import pyvista as pv, shadekit as sk
        >>> head = pv.Light(light_type="headlight")
        >>> sk.Light.from_vtk(head)
        Headlight(color=(1.0, 1.0, 1.0), intensity=1.0)
        >>> sk.Light.from_vtk(head, sk.Camera(position=(0, 0, 5))).direction
        (0.0, 0.0, -1.0)
        """
        light = _read_vtk_light(vtk_light)
        if camera is None:
            return light
        if not isinstance(camera, Camera):
            camera = Camera.from_vtk(camera)
        return light.in_world(camera)

    def in_world(self, camera: Camera | None = None) -> Light:
        """Return this light in world coordinates (placed with ``camera`` where it follows the camera)."""
        raise NotImplementedError  # every light type says where it is

    def to_vtk(self) -> Any:
        """Build the ``vtkLight`` of this light (or refuse, for a light VTK has no counterpart of)."""
        raise NotImplementedError  # every light type says what VTK makes of it


def _base(light: Any) -> None:
    object.__setattr__(light, "color", v.rgb(f"{type(light).__name__} color", light.color))
    object.__setattr__(light, "intensity", v.non_negative(f"{type(light).__name__} intensity", light.intensity))


def _attenuation(name: str, value: Any) -> tuple[float, float, float]:
    att = v.vector3(f"{name} attenuation", value)
    if min(att) < 0 or max(att) == 0:
        raise ValidationError(
            f"{name} attenuation must be (constant, linear, quadratic), each >= 0 and not all zero; got {v.short(value)}"
        )
    return att


def _frame(name: str, value: Any) -> str:
    return v.choice(f"{name} frame", value, _FRAMES)


def _to_world(camera: Camera | None, name: str, *points: tuple[float, float, float]) -> list[np.ndarray]:
    if camera is None:
        raise ValidationError(f"{name} with frame='camera' needs a Camera to be placed in the world")
    m = camera.camera_light_transform()
    return [(m @ np.append(p, 1.0))[:3] for p in points]


@dataclass(frozen=True)
class AmbientLight(Light):
    """Background light that comes equally from all directions: the L_a of ``I_a = k_a L_a``.

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.AmbientLight(color=(1, 1, 1), intensity=0.2).radiance
    (0.2, 0.2, 0.2)
    """

    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0

    def __post_init__(self) -> None:
        _base(self)

    @property
    def radiance(self) -> tuple[float, float, float]:
        """``color * intensity``."""
        return tuple(c * self.intensity for c in self.color)  # type: ignore[return-value]

    def in_world(self, camera: Camera | None = None) -> AmbientLight:
        """Return the light itself: ambient light has no position."""
        return self

    def to_vtk(self) -> Any:
        """Refuse: VTK has no ambient light.

        VTK's OpenGL2 shader's ambient term is the property's ``ambient * ambient_color``
        alone; a light's or the renderer's ambient colour does not enter it.
        """
        raise ValidationError(
            "an AmbientLight has no vtkLight: VTK's ambient term is the property's ambient x ambient_color "
            "alone (see the 'vtk' reflection model)"
        )


@dataclass(frozen=True)
class DirectionalLight(Light):
    """A parallel source: all rays travel along ``direction`` (a point source at infinity).

    Parameters
    ----------
    direction : 3-vector
        The way the light travels, from the light towards the scene (VTK's position
        to focal point); normalised on entry.
    color, intensity
        Colour (RGB in [0, 1]) and intensity (>= 0).
    frame : {"world", "camera"}
        Coordinates of ``direction``.

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.DirectionalLight(direction=(0, 0, -2)).direction
    (0.0, 0.0, -1.0)
    """

    direction: tuple[float, float, float] = (0.0, 0.0, -1.0)
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    frame: str = "world"

    def __post_init__(self) -> None:
        _base(self)
        object.__setattr__(self, "direction", v.unit_vector3("DirectionalLight direction", self.direction))
        _frame("DirectionalLight", self.frame)

    def in_world(self, camera: Camera | None = None) -> DirectionalLight:
        """Return this light with its direction in world coordinates (placed with ``camera`` when ``frame="camera"``)."""
        if self.frame == "world":
            return self
        origin, tip = _to_world(camera, "DirectionalLight", (0.0, 0.0, 0.0), self.direction)
        return replace(self, direction=tuple(tip - origin), frame="world")

    def to_vtk(self) -> Any:
        """Build the ``vtkLight`` of this light (a scene or camera light, not positional)."""
        return _vtk_light(self, np.negative(self.direction), (0.0, 0.0, 0.0), positional=False)


@dataclass(frozen=True)
class Headlight(Light):
    """A directional light at the camera, shining along the view direction (VTK's Headlight).

    Examples
    --------
    >>> import shadekit as sk
    >>> cam = sk.Camera(position=(0, 0, 5))
    >>> sk.Headlight().in_world(cam).direction
    (0.0, 0.0, -1.0)
    """

    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0

    def __post_init__(self) -> None:
        _base(self)

    def in_world(self, camera: Camera | None = None) -> DirectionalLight:
        """Return the directional light this headlight is for ``camera``."""
        if camera is None:
            raise ValidationError("a Headlight needs a Camera to know where it shines")
        return DirectionalLight(camera.direction_of_projection, self.color, self.intensity)

    def to_vtk(self) -> Any:
        """Build the ``vtkLight`` of type Headlight."""
        light = _vtk_light(self, (0.0, 0.0, 1.0), (0.0, 0.0, 0.0), positional=False)
        light.SetLightTypeToHeadlight()
        return light


@dataclass(frozen=True)
class PointLight(Light):
    """All light originates at ``position`` and spreads in every direction.

    Parameters
    ----------
    position : 3-vector
        Where the light is.
    attenuation : (constant, linear, quadratic)
        The radiance is divided by ``c + l d + q d^2`` at distance ``d`` (VTK's
        attenuation values; the default (1, 0, 0) means no fall-off).
    color, intensity, frame
        As for :class:`DirectionalLight`.

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.PointLight(position=(0, 0, 3), attenuation=(1, 0, 1)).attenuation
    (1.0, 0.0, 1.0)
    """

    position: tuple[float, float, float] = (0.0, 0.0, 1.0)
    attenuation: tuple[float, float, float] = (1.0, 0.0, 0.0)
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    frame: str = "world"

    def __post_init__(self) -> None:
        _base(self)
        object.__setattr__(self, "position", v.vector3("PointLight position", self.position))
        object.__setattr__(self, "attenuation", _attenuation("PointLight", self.attenuation))
        _frame("PointLight", self.frame)

    def in_world(self, camera: Camera | None = None) -> PointLight:
        """Return this light with its position in world coordinates (placed with ``camera`` when ``frame="camera"``)."""
        if self.frame == "world":
            return self
        (pos,) = _to_world(camera, "PointLight", self.position)
        return replace(self, position=tuple(pos), frame="world")

    def to_vtk(self) -> Any:
        """Build a positional ``vtkLight`` with a cone angle of 180 degrees (no cone)."""
        light = _vtk_light(self, self.position, np.add(self.position, (0.0, 0.0, -1.0)), positional=True)
        light.SetConeAngle(180.0)
        light.SetAttenuationValues(*self.attenuation)
        return light


@dataclass(frozen=True)
class SpotLight(Light):
    """A point light restricted to a cone around the axis from ``position`` to ``focal_point``.

    Inside the cone the radiance is multiplied by ``cos(angle to axis) ** exponent``;
    outside it is 0 (VTK's positional light with a cone angle below 90 degrees).

    Parameters
    ----------
    position, focal_point : 3-vectors
        Apex and aim of the cone; they must differ.
    cone_angle : float
        Half-angle of the cone in degrees, in (0, 90). VTK treats 90 and more as no
        cone at all: use :class:`PointLight` for that.
    exponent : float
        Fall-off towards the cone's edge (>= 0).
    attenuation, color, intensity, frame
        As for :class:`PointLight`.

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.SpotLight(position=(0, 0, 2), focal_point=(0, 0, 0), cone_angle=20).direction
    (0.0, 0.0, -1.0)
    """

    position: tuple[float, float, float] = (0.0, 0.0, 1.0)
    focal_point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    cone_angle: float = 30.0
    exponent: float = 1.0
    attenuation: tuple[float, float, float] = (1.0, 0.0, 0.0)
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    frame: str = "world"

    def __post_init__(self) -> None:
        _base(self)
        object.__setattr__(self, "position", v.vector3("SpotLight position", self.position))
        object.__setattr__(self, "focal_point", v.vector3("SpotLight focal_point", self.focal_point))
        v.distinct_points("SpotLight", self.position, self.focal_point)
        angle = v.positive("SpotLight cone_angle", self.cone_angle)
        if not angle < 90:
            raise ValidationError(
                f"SpotLight cone_angle must be in (0, 90) degrees, got {v.short(self.cone_angle)}; "
                "VTK treats 90 and more as no cone: use PointLight"
            )
        object.__setattr__(self, "cone_angle", angle)
        object.__setattr__(self, "exponent", v.non_negative("SpotLight exponent", self.exponent))
        object.__setattr__(self, "attenuation", _attenuation("SpotLight", self.attenuation))
        _frame("SpotLight", self.frame)

    @property
    def direction(self) -> tuple[float, float, float]:
        """Unit axis of the cone, from ``position`` towards ``focal_point``."""
        axis = unit_rows(np.subtract(self.focal_point, self.position)[None])[0]
        return (float(axis[0]), float(axis[1]), float(axis[2]))

    def in_world(self, camera: Camera | None = None) -> SpotLight:
        """Return this light with its position and focal point in world coordinates (placed with ``camera`` when ``frame="camera"``)."""
        if self.frame == "world":
            return self
        pos, fp = _to_world(camera, "SpotLight", self.position, self.focal_point)
        return replace(self, position=tuple(pos), focal_point=tuple(fp), frame="world")

    def to_vtk(self) -> Any:
        """Build a positional ``vtkLight`` with this cone.

        Raises
        ------
        ValidationError
            When ``exponent`` exceeds 128, which ``vtkLight`` would clamp.
        """
        if self.exponent > VTK_MAX_EXPONENT:
            raise ValidationError(
                f"SpotLight exponent={v.short(self.exponent)} cannot go to VTK: vtkLight clamps it to [0, {VTK_MAX_EXPONENT:g}]"
            )
        light = _vtk_light(self, self.position, self.focal_point, positional=True)
        light.SetConeAngle(self.cone_angle)
        light.SetExponent(self.exponent)
        light.SetAttenuationValues(*self.attenuation)
        return light


#: The most samples (point lights) of one :class:`AreaLight`, ``samples[0] * samples[1]``.
MAX_AREA_LIGHT_SAMPLES = 4096


@dataclass(frozen=True)
class AreaLight(Light):
    """A rectangle of light, "in between the point and parallel sources".

    The rectangle is ``center + s * edge1 + t * edge2`` for ``s, t`` in [-1/2, 1/2]. It
    is evaluated as a deterministic stratified grid of point lights (one at the centre
    of each of ``samples[0] x samples[1]`` equal cells, ``samples[0]`` along ``edge1``)
    whose intensities sum to ``intensity``; :meth:`sample` returns them, so VTK can be
    given the same lights (``[p.to_vtk() for p in area.sample()]``). Like any point
    light, each sample shines to both sides of the rectangle. Area lights are always
    in world coordinates.

    Parameters
    ----------
    center, edge1, edge2 : 3-vectors
        Centre and the two (non-parallel) edges of the rectangle.
    samples : (int, int)
        Grid of samples along ``edge1`` and ``edge2``, each >= 1, at most
        :data:`MAX_AREA_LIGHT_SAMPLES` in all (each sample is a point light; VTK takes
        fewer: :data:`VTK_MAX_LIGHTS`).
    attenuation, color, intensity
        As for :class:`PointLight`; ``intensity`` is the total of all samples.

    Examples
    --------
    >>> import shadekit as sk
    >>> area = sk.AreaLight(center=(0, 0, 2), edge1=(1, 0, 0), edge2=(0, 1, 0), samples=(2, 2))
    >>> [p.position for p in area.sample()][:2]
    [(-0.25, -0.25, 2.0), (-0.25, 0.25, 2.0)]
    >>> sum(p.intensity for p in area.sample())
    1.0
    """

    center: tuple[float, float, float] = (0.0, 0.0, 1.0)
    edge1: tuple[float, float, float] = (1.0, 0.0, 0.0)
    edge2: tuple[float, float, float] = (0.0, 1.0, 0.0)
    samples: tuple[int, int] = (4, 4)
    attenuation: tuple[float, float, float] = (1.0, 0.0, 0.0)
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0

    def __post_init__(self) -> None:
        _base(self)
        object.__setattr__(self, "center", v.vector3("AreaLight center", self.center))
        object.__setattr__(self, "edge1", v.vector3("AreaLight edge1", self.edge1))
        object.__setattr__(self, "edge2", v.vector3("AreaLight edge2", self.edge2))
        if not np.linalg.norm(np.cross(self.edge1, self.edge2)) > 1e-12:
            raise ValidationError(
                f"AreaLight edge1 {self.edge1} and edge2 {self.edge2} must span a rectangle (non-parallel, non-zero)"
            )
        s = tuple(self.samples) if isinstance(self.samples, (tuple, list, np.ndarray)) else ()
        if len(s) != 2 or not all(v.is_integer(n) and n >= 1 for n in s):
            raise ValidationError(
                f"AreaLight samples must be two integers >= 1, such as (4, 4); got {v.short(self.samples)}"
            )
        if int(s[0]) * int(s[1]) > MAX_AREA_LIGHT_SAMPLES:
            raise ValidationError(
                f"AreaLight samples {int(s[0])}x{int(s[1])} make {int(s[0]) * int(s[1])} point lights; at most "
                f"{MAX_AREA_LIGHT_SAMPLES} in all are taken (such as (64, 64)), and VTK renders at most "
                f"{VTK_MAX_LIGHTS} lights in all"
            )
        object.__setattr__(self, "samples", (int(s[0]), int(s[1])))
        object.__setattr__(self, "attenuation", _attenuation("AreaLight", self.attenuation))

    def in_world(self, camera: Camera | None = None) -> AreaLight:
        """Return the light itself: area lights are always in world coordinates."""
        return self

    def to_vtk(self) -> Any:
        """Refuse: VTK has no area light; give VTK ``[p.to_vtk() for p in self.sample()]``."""
        raise ValidationError(
            "an AreaLight has no single vtkLight: give VTK its samples, [p.to_vtk() for p in light.sample()]"
        )

    def sample(self) -> list[PointLight]:
        """Sample this area light: the stratified point lights that stand for it, ``edge2`` varying fastest."""
        nu, nv = self.samples
        each = self.intensity / (nu * nv)
        c, e1, e2 = (np.asarray(x) for x in (self.center, self.edge1, self.edge2))
        lights = []
        for i in range(nu):
            for j in range(nv):
                p = c + ((i + 0.5) / nu - 0.5) * e1 + ((j + 0.5) / nv - 0.5) * e2
                lights.append(PointLight(tuple(p), self.attenuation, self.color, each))
        return lights


#: Every shadekit light class.
LIGHT_CLASSES = (AmbientLight, DirectionalLight, Headlight, PointLight, SpotLight, AreaLight)


def _vtk_light(light: Any, position: Any, focal_point: Any, positional: bool) -> Any:
    # vtkmodules, not ``vtk`` (which loads every VTK module: over a second); vtkRenderingOpenGL2
    # registers VTK's OpenGL classes, so that vtkLight() is the class VTK renders with
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    from vtkmodules.vtkRenderingCore import vtkLight

    out = vtkLight()
    if getattr(light, "frame", "world") == "camera":
        out.SetLightTypeToCameraLight()
    else:
        out.SetLightTypeToSceneLight()
    out.SetPosition(*map(float, position))
    out.SetFocalPoint(*map(float, focal_point))
    out.SetPositional(positional)
    out.SetColor(*light.color)
    out.SetIntensity(light.intensity)
    return out


def _read_vtk_light(vtk_light: Any) -> DirectionalLight | Headlight | PointLight | SpotLight:
    """The shadekit light of a ``vtkLight``, in its own frame (see :meth:`Light.from_vtk`)."""
    from vtkmodules.vtkRenderingCore import vtkLight

    if not isinstance(vtk_light, vtkLight):
        raise ValidationError(f"expected a vtkLight or pyvista.Light, got {type(vtk_light).__name__}")
    vtk_light = cast(Any, vtk_light)  # VTK's stubs type tuples loosely; the lights validate what they get
    if not vtk_light.GetSwitch():
        raise ValidationError("this vtkLight is switched off, so VTK does not use it: leave it out")
    color = vtk_light.GetDiffuseColor()
    intensity = vtk_light.GetIntensity()
    if vtk_light.LightTypeIsHeadlight():
        return Headlight(color, intensity)
    frame = "camera" if vtk_light.LightTypeIsCameraLight() else "world"
    if frame == "world" and vtk_light.GetTransformMatrix() is not None:
        pos, fp = vtk_light.GetTransformedPosition(), vtk_light.GetTransformedFocalPoint()
    else:  # a camera light's matrix is the camera's, which in_world applies
        pos, fp = vtk_light.GetPosition(), vtk_light.GetFocalPoint()
    if not vtk_light.GetPositional():
        return DirectionalLight(np.subtract(fp, pos), color, intensity, frame)
    att = tuple(vtk_light.GetAttenuationValues())
    if vtk_light.GetConeAngle() < 90:
        return SpotLight(pos, fp, vtk_light.GetConeAngle(), vtk_light.GetExponent(), att, color, intensity, frame)
    return PointLight(pos, att, color, intensity, frame)


def validate_lights(lights: Any) -> tuple[Light, ...]:
    """Check ``lights`` and return them as a tuple; raise a ValidationError naming what is not a light.

    Examples
    --------
    >>> import shadekit as sk
    >>> validate_lights(sk.Headlight())
    (Headlight(color=(1.0, 1.0, 1.0), intensity=1.0),)
    >>> validate_lights(["headlight"])
    Traceback (most recent call last):
    ...
    shadekit.errors.ValidationError: each light must be one of AmbientLight, DirectionalLight, Headlight, PointLight, SpotLight, AreaLight; got 'headlight'
    """
    if isinstance(lights, LIGHT_CLASSES):
        lights = (lights,)
    if isinstance(lights, (str, bytes)):
        raise ValidationError(f"lights must be a light or a sequence of lights, got {lights!r}")
    try:
        lights = tuple(lights)
    except TypeError:
        raise ValidationError(f"lights must be a light or a sequence of lights, got {lights!r}") from None
    for light in lights:
        if not isinstance(light, LIGHT_CLASSES):
            names = ", ".join(t.__name__ for t in LIGHT_CLASSES)
            raise ValidationError(f"each light must be one of {names}; got {light!r}")
    return lights


def light_from_vtk(vtk_light: Any) -> Light:
    """Read a ``vtkLight`` into a shadekit light: deprecated, call :meth:`Light.from_vtk`.

    .. deprecated:: 0.1.0
       Kept one release as an alias; it warns with a ``DeprecationWarning``.

    Examples
    --------
    >>> import warnings, pyvista as pv, shadekit as sk
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", DeprecationWarning)
    ...     sk.light_from_vtk(pv.Light(light_type="headlight"))
    Headlight(color=(1.0, 1.0, 1.0), intensity=1.0)
    """
    warnings.warn(
        "shadekit.light_from_vtk is deprecated: use shadekit.Light.from_vtk", DeprecationWarning, stacklevel=2
    )
    return Light.from_vtk(vtk_light)
