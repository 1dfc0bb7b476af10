"""The reflection model: arrays in, arrays out (no VTK, no meshes).

``I = I_a + sum over lights (I_d + I_s)``, per RGB channel, in three flavours:

``"phong"``
    The lecture's model: ``I_a = k_a L_a``, ``I_d = k_d (l.n) L_d``,
    ``I_s = k_s (r.v)^alpha L_s``; no diffuse or specular from a light behind the surface.
``"blinn-phong"``
    As ``"phong"`` with ``(n.h)^alpha`` for the specular term, ``h`` the unit half-vector of ``l`` and ``v``.
``"vtk"``
    VTK's OpenGL2 polydata shader: ``sf = sign(df) * max(1e-5, r.v)^alpha``, so a lit point
    whose reflected ray points away from the eye still gets ``1e-5^alpha``; and when the
    only light is a :class:`~shadekit.Headlight`, VTK's shortcut ``df = max(1e-6, n_z)``,
    ``sf = df^alpha`` with ``n_z`` the normal's component towards the viewer; ``v`` points
    to the camera position even in parallel projection (pass a Camera); and with no
    light at all VTK draws unlit, ``I = I_a + k_d * color``.

Light attenuation ``1 / (c + l d + q d^2)`` and spot cones (``cos^exponent`` inside,
0 outside) belong to the lights and apply in every model.

Symbols: ``l`` the unit vector from the point to the light, ``n`` the unit normal,
``v`` the unit vector from the point to the eye, ``r = 2 (l.n) n - l`` the reflected ray.

:func:`illuminate` runs the compiled kernel of :mod:`shadekit._reflection_kernel`
(numba, threaded over blocks of points); :func:`illuminate_reference` is the same
formula in plain numpy, light by light, kept as the reference the tests compare the
kernel with (they agree to rounding). Both read the lights packed by
:func:`shadekit.pack_lights`; :func:`light_rays` is the lights' geometry seen from
the surface points.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from . import _validate as v
from ._arrays import row_norm, unit_rows
from ._reflection_kernel import FLOAT_MAX, VTK_HEADLIGHT_FLOOR, reflect
from ._typing import ArrayLike, VectorLike
from .camera import Camera
from .light_packing import NO_CONE, PackedLights, pack_lights
from .lights import Light
from .material import Material, PointMaterial, point_material

#: The reflection models: the lecture's, its half-vector variant, and an exact model of VTK's shader.
MODELS = ("phong", "blinn-phong", "vtk")
#: VTK's floor on ``r.v`` before the specular power (``max(1e-5, dot(r, v))``). Its floor on ``n_z`` in the
#: single-headlight shortcut, :data:`VTK_HEADLIGHT_FLOOR`, is compiled into the kernel, which defines it.
VTK_SPECULAR_FLOOR = 1e-5


class Illumination(NamedTuple):
    """The result of :func:`illuminate`: the three terms and their sum, each ``(N, 3)``.

    Attributes
    ----------
    ambient, diffuse, specular : numpy.ndarray
        ``I_a``, ``sum I_d`` and ``sum I_s`` per point and channel, never clamped.
    total : numpy.ndarray
        ``I_a + I_d + I_s``, clamped to [0, 1] when asked (the default).
    overflow : int
        How many channel values of the sum exceeded 1 ("beware of overflows").
    """

    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    total: np.ndarray
    overflow: int


class _Terms(NamedTuple):
    """How a model departs from the lecture's Phong formula (read by both the kernel and the reference)."""

    half_vector: bool  #: specular base ``n.h`` (Blinn-Phong) instead of ``r.v``
    specular_floor: float  #: lower bound of the specular base: 0, or VTK's 1e-5
    headlight_shortcut: bool  #: VTK's single-headlight formula ``df = max(1e-6, n_z)``, ``sf = df^alpha``
    unlit: bool  #: VTK without any light: ``I_d = k_d * color``


def _model_terms(model: str, packed: PackedLights) -> _Terms:
    """The departures of ``model`` from the lecture's formula, for these lights."""
    vtk = model == "vtk"
    return _Terms(
        half_vector=model == "blinn-phong",
        specular_floor=VTK_SPECULAR_FLOOR if vtk else 0.0,
        headlight_shortcut=vtk and packed.headlight_only,
        unlit=vtk and packed.positional.shape[0] == 0,
    )


def _inputs(
    points: ArrayLike,
    normals: ArrayLike,
    eye: Camera | VectorLike,
    lights: Sequence[Light] | Light | PackedLights,
    material: Material | PointMaterial,
    model: str,
    parallel: bool,
    check_values: bool = True,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool, PackedLights, PointMaterial, str]:
    """Validate and convert the arguments shared by :func:`illuminate` and :func:`illuminate_reference`.

    With ``check_values=False`` the points, normals and material arrays are only
    shape-checked: the kernel tests their values itself, on the way, and a failed test
    comes back here with ``check_values=True`` for the error message.
    """
    as_array = v.finite_array if check_values else v.float_array
    points = np.ascontiguousarray(as_array("points", points, (None, 3)))
    normals = np.ascontiguousarray(as_array("normals", normals, (points.shape[0], 3)))
    model = v.choice("model", model, MODELS)
    camera = eye if isinstance(eye, Camera) else None
    if camera is not None:
        # VTK's shader takes v = normalize(-vertexVC), towards the camera position, in parallel projection too
        parallel = camera.parallel_projection and model != "vtk"
        eye_vec = np.asarray(camera.direction_of_projection if parallel else camera.position)
    else:
        eye_vec = np.asarray(v.unit_vector3("eye (view direction)", eye) if parallel else v.vector3("eye", eye))
    packed = lights if isinstance(lights, PackedLights) else pack_lights(lights, camera)
    material = point_material(material, points.shape[0], check_values)
    return points, normals, eye_vec, bool(parallel), packed, material, model


def illuminate(
    points: ArrayLike,
    normals: ArrayLike,
    eye: Camera | VectorLike,
    lights: Sequence[Light] | Light | PackedLights,
    material: Material | PointMaterial = Material(),
    model: str = "phong",
    *,
    parallel: bool = False,
    clamp: bool = True,
    terms: bool = True,
) -> Illumination:
    """Evaluate the reflection model at N surface points.

    Parameters
    ----------
    points : (N, 3) array
        Surface positions, world coordinates.
    normals : (N, 3) array
        Unit surface normals (not renormalised here; a zero normal is unlit).
    eye : Camera or 3-vector
        A :class:`~shadekit.Camera` (needed for camera lights and headlights), or the
        eye position, or with ``parallel=True`` the view direction (from the eye into
        the scene).
    lights : Light, sequence of Light, or PackedLights
        Any mix of shadekit lights (:func:`pack_lights` once for many calls).
    material : Material or PointMaterial
        One material for all points, or per-point values (each array with 1 or N rows).
    model : {"phong", "blinn-phong", "vtk"}
        Which reflection model (see the module docstring).
    parallel : bool
        Parallel projection: ``v`` is the same for every point (ignored with a Camera,
        which says so itself).
    clamp : bool
        Clamp the total to [0, 1] as the framebuffer does; ``overflow`` counts the
        values above 1 either way.
    terms : bool
        Return the three terms; ``False``: only the total (``ambient``, ``diffuse`` and
        ``specular`` are then ``(0, 3)`` arrays), what a renderer needs, with less memory.

    Returns
    -------
    Illumination
        ``ambient``, ``diffuse``, ``specular`` and ``total``, each ``(N, 3)`` float64, and ``overflow``.

    Raises
    ------
    ValidationError
        Arrays of the wrong shape, NaN or inf, an unknown model, material arrays whose
        rows match neither 1 nor N or whose values are negative (a specular power <= 0),
        or camera lights or a headlight without a Camera.

    Notes
    -----
    Each point is computed on its own, in blocks of a fixed size, so the result is the
    same bit for bit whatever the number of threads (:func:`shadekit.set_threads`). The
    kernel is compiled once and cached on disk; ``benchmarks/reflection.py`` measures
    its speed (see ``docs/theory.md``).

    Examples
    --------
    A point lit head-on by a white directional light, seen head-on:

    >>> import shadekit as sk
    >>> m = sk.Material(ambient=0.1, diffuse=0.6, specular=0.3, specular_power=10)
    >>> lights = [sk.AmbientLight(intensity=1.0), sk.DirectionalLight(direction=(0, 0, -1))]
    >>> out = sk.illuminate([[0, 0, 0]], [[0, 0, 1]], (0, 0, 5), lights, m)
    >>> out.total.round(6).tolist(), out.overflow
    ([[1.0, 1.0, 1.0]], 0)
    """
    checked = _inputs(points, normals, eye, lights, material, model, parallel, check_values=False)
    pts, nrm, eye_vec, parallel, packed, mat, model = checked
    amb, dif, spe, total, overflow, bad = reflect(
        pts, nrm, eye_vec, parallel, packed, _model_terms(model, packed), mat, clamp, terms
    )
    if bad:  # the kernel met a bad value: check again, for the usual error
        _inputs(pts, nrm, eye_vec, packed, mat, model, parallel)
    return Illumination(amb, dif, spe, total, overflow)


def illuminate_reference(
    points: ArrayLike,
    normals: ArrayLike,
    eye: Camera | VectorLike,
    lights: Sequence[Light] | Light | PackedLights,
    material: Material | PointMaterial = Material(),
    model: str = "phong",
    *,
    parallel: bool = False,
    clamp: bool = True,
) -> Illumination:
    """Evaluate the reflection model in plain numpy, light by light: the reference for :func:`illuminate`'s kernel.

    Same parameters and result as :func:`illuminate`, to rounding; slower (see
    ``benchmarks/reflection.py``).

    Examples
    --------
    >>> import shadekit as sk
    >>> out = sk.illuminate_reference([[0, 0, 0]], [[0, 0, 1]], (0, 0, 5), sk.DirectionalLight((0, 0, -1)))
    >>> out.diffuse.tolist()
    [[1.0, 1.0, 1.0]]
    """
    p, nrm, eye_vec, parallel, packed, mat, model = _inputs(points, normals, eye, lights, material, model, parallel)
    terms = _model_terms(model, packed)
    n = p.shape[0]
    if parallel:
        view = np.broadcast_to(-eye_vec, p.shape)
    else:
        view = unit_rows(eye_vec - p)
    amb = np.broadcast_to(_term(mat.ambient, packed.ambient), (n, 3)).copy()
    dif = np.broadcast_to(1.0, (n, 3)).copy() if terms.unlit else np.zeros((n, 3))
    spe = np.zeros((n, 3))
    power = mat.specular_power[:, None]
    for k in range(packed.positional.shape[0]):
        to_light, att, cone_dot = light_rays(p, packed, k)
        if cone_dot is not None:
            inside = cone_dot >= packed.cos_cone[k]
            att = att * np.where(inside, np.maximum(cone_dot, 0.0) ** packed.exponent[k], 0.0)[:, None]
        if terms.headlight_shortcut:
            df = np.maximum(VTK_HEADLIGHT_FLOOR, np.sum(nrm * -packed.direction[k], axis=1, keepdims=True))
            base = np.minimum(df, 1.0)
        else:
            ndotl = np.sum(nrm * to_light, axis=1, keepdims=True)
            df = np.maximum(0.0, ndotl)
            if terms.half_vector:
                half = to_light + view
                half = unit_rows(half)
                base = np.clip(np.sum(nrm * half, axis=1, keepdims=True), 0.0, 1.0)
            else:
                reflected = 2.0 * ndotl * nrm - to_light
                base = np.clip(np.sum(reflected * view, axis=1, keepdims=True), terms.specular_floor, 1.0)
        light = packed.radiance[k] * np.where(df > 0, att, 0.0)  # nothing from behind the surface
        with np.errstate(over="ignore"):  # sums beyond float64 become inf, then FLOAT_MAX in _term
            dif += df * light
            spe += base**power * light
    dif, spe = _term(mat.diffuse, dif), _term(mat.specular, spe)
    with np.errstate(over="ignore"):
        total = np.minimum(amb + dif + spe, FLOAT_MAX)
    overflow = int(np.count_nonzero(total > 1.0))
    if clamp:
        np.clip(total, 0.0, 1.0, out=total)
    return Illumination(amb, dif, spe, total, overflow)


def _term(k: np.ndarray, light: np.ndarray) -> np.ndarray:
    """``k * light`` (both >= 0) as the kernel takes it: 0 where ``k = 0`` (even for an inf sum), <= ``FLOAT_MAX``."""
    with np.errstate(over="ignore", invalid="ignore"):
        return np.where(k > 0, np.minimum(k * light, FLOAT_MAX), 0.0)


def light_rays(points: np.ndarray, packed: PackedLights, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Trace light ``k`` of ``packed`` to each point, in numpy (the kernel has its own compiled steps).

    Returns the unit direction ``l`` towards the light ``(N, 3)`` (zero at the light itself),
    the distance attenuation ``1 / (c + l d + q d^2)`` ``(N, 1)`` (1 for a directional light),
    and for a spot light the cosine between the spot axis and the ray to each point ``(N,)``
    (``None`` without a cone).

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> packed = sk.pack_lights(sk.PointLight(position=(0, 0, 2), attenuation=(1, 0, 1)))
    >>> to_light, att, cone_dot = light_rays(np.zeros((1, 3)), packed, 0)
    >>> to_light.tolist(), att.tolist(), cone_dot
    ([[0.0, 0.0, 1.0]], [[0.2]], None)
    """
    if not packed.positional[k]:
        return np.broadcast_to(-packed.direction[k], points.shape), np.ones((points.shape[0], 1)), None
    to_light = packed.position[k] - points
    dist = row_norm(to_light)[:, None]
    to_light = unit_rows(to_light, dist)
    with np.errstate(divide="ignore"):  # a point on a light with c = 0: l = 0 there, so it adds no light
        att = 1.0 / (
            packed.attenuation[k, 0] + packed.attenuation[k, 1] * dist + packed.attenuation[k, 2] * dist * dist
        )
    att = np.minimum(att, FLOAT_MAX)  # as the kernel: an infinite attenuation times a factor of 0 would be NaN
    cone_dot = None if packed.cos_cone[k] == NO_CONE else -to_light @ packed.direction[k]
    return to_light, att, cone_dot
