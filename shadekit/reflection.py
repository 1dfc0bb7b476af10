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

:func:`illuminate` runs a compiled kernel (numba, threaded over blocks of points);
:func:`illuminate_reference` is the same formula in plain numpy, light by light, kept
as the reference the tests compare the kernel with (they agree to about 1e-15).
"""

from __future__ import annotations

from typing import Any, NamedTuple, Sequence

import numba
import numpy as np

from . import _validate as v
from .camera import Camera
from ._arrays import unit_rows
from .errors import ValidationError
from .lights import AmbientLight, AreaLight, Headlight, Light, SpotLight, validate_lights
from .material import Material, PointMaterial

MODELS = ("phong", "blinn-phong", "vtk")
#: VTK's floor on ``r.v`` before the specular power (``max(1e-5, dot(r, v))``).
VTK_SPECULAR_FLOOR = 1e-5
#: VTK's floor on ``n_z`` in its single-headlight shortcut (``max(0.000001, normal.z)``).
VTK_HEADLIGHT_FLOOR = 1e-6
_NO_CONE = -2.0


class PackedLights(NamedTuple):
    """Lights in world coordinates as flat arrays, the form the kernels read.

    ``positional[k]`` is 0 for a directional light (``direction`` is the way it
    travels) and 1 for a point or spot light (``direction`` is the spot axis);
    ``cos_cone[k]`` is -2 where there is no cone. ``ambient`` is the summed L_a.
    ``headlight_only`` is true when VTK would take its single-headlight shortcut.
    """

    positional: np.ndarray
    position: np.ndarray
    direction: np.ndarray
    radiance: np.ndarray
    attenuation: np.ndarray
    cos_cone: np.ndarray
    exponent: np.ndarray
    ambient: np.ndarray
    headlight_only: bool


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


def pack_lights(lights: Sequence[Light] | Light, camera: Camera | None = None) -> PackedLights:
    """Place every light in the world and pack them into :class:`PackedLights`.

    Area lights become their point-light samples; camera lights and headlights are
    placed with ``camera``.

    Examples
    --------
    >>> import shadekit as sk
    >>> packed = sk.pack_lights([sk.AmbientLight(intensity=0.5), sk.DirectionalLight((0, 0, -1))])
    >>> packed.ambient, packed.positional
    (array([0.5, 0.5, 0.5]), array([0], dtype=int8))
    """
    lights = validate_lights(lights)
    ambient = np.zeros(3)
    rows: list[tuple] = []
    active = [lt for lt in lights if not isinstance(lt, AmbientLight)]  # VTK counts zero-intensity lights too
    headlight_only = len(active) == 1 and isinstance(active[0], Headlight)
    for light in lights:
        if isinstance(light, AmbientLight):
            ambient += light.radiance
            continue
        for lt in light.sample() if isinstance(light, AreaLight) else (light.in_world(camera),):
            radiance = tuple(c * lt.intensity for c in lt.color)
            if hasattr(lt, "position"):
                is_spot = isinstance(lt, SpotLight)
                rows.append((1, lt.position, lt.direction if is_spot else (0.0, 0.0, -1.0), radiance,
                             lt.attenuation, np.cos(np.radians(lt.cone_angle)) if is_spot else _NO_CONE,
                             lt.exponent if is_spot else 0.0))
            else:
                rows.append((0, (0.0, 0.0, 0.0), lt.direction, radiance, (1.0, 0.0, 0.0), _NO_CONE, 0.0))
    cols = list(zip(*rows)) if rows else [()] * 7
    as3 = lambda c: np.array(c, dtype=np.float64).reshape(-1, 3)  # noqa: E731
    return PackedLights(
        positional=np.array(cols[0], dtype=np.int8),
        position=as3(cols[1]),
        direction=as3(cols[2]),
        radiance=as3(cols[3]),
        attenuation=as3(cols[4]),
        cos_cone=np.array(cols[5], dtype=np.float64),
        exponent=np.array(cols[6], dtype=np.float64),
        ambient=ambient,
        headlight_only=headlight_only,
    )


class _Terms(NamedTuple):
    """How a model departs from the lecture's Phong formula (read by both the kernel and the reference)."""

    half_vector: bool  #: specular base ``n.h`` (Blinn-Phong) instead of ``r.v``
    specular_floor: float  #: lower bound of the specular base: 0, or VTK's 1e-5
    headlight_shortcut: bool  #: VTK's single-headlight formula ``df = max(1e-6, n_z)``, ``sf = df^alpha``
    unlit: bool  #: VTK without any light: ``I_d = k_d * color``


def _model_terms(model: str, packed: PackedLights) -> _Terms:
    vtk = model == "vtk"
    return _Terms(
        half_vector=model == "blinn-phong",
        specular_floor=VTK_SPECULAR_FLOOR if vtk else 0.0,
        headlight_shortcut=vtk and packed.headlight_only,
        unlit=vtk and packed.positional.shape[0] == 0,
    )


def _point_material(material: Material | PointMaterial, n_points: int, check_values: bool = True) -> PointMaterial:
    """``material`` as C-contiguous float64 per-point arrays with 1 or ``n_points`` rows.

    With ``check_values=False`` only types and shapes are checked (the kernel tests the
    values, NaN and inf and signs, itself).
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
            raise ValidationError(
                f"material {name} must have 1 or {n_points} rows (one per point), got {arr.shape[0]}"
            )
        if check_values and ((power and not np.all(arr > 0)) or np.any(arr < 0)):
            raise ValidationError(f"material {name} must be {'> 0' if power else '>= 0'}, got {v.short(arr)}")
        arrays.append(np.ascontiguousarray(arr))
    return PointMaterial(*arrays)


def _inputs(points, normals, eye, lights, material, model, parallel, check_values=True):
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
        eye_vec = np.asarray(
            v.unit_vector3("eye (view direction)", eye) if parallel else v.vector3("eye", eye)
        )
    packed = lights if isinstance(lights, PackedLights) else pack_lights(lights, camera)
    material = _point_material(material, points.shape[0], check_values)
    return points, normals, eye_vec, bool(parallel), packed, material, model


def illuminate(
    points: Any,
    normals: Any,
    eye: Camera | Any,
    lights: Sequence[Light] | Light | PackedLights,
    material: Material | PointMaterial = Material(),
    model: str = "phong",
    *,
    parallel: bool = False,
    clamp: bool = True,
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
    lights : light, sequence of lights, or PackedLights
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
    same bit for bit whatever the number of threads (``numba.set_num_threads``). The
    kernel is compiled once and cached on disk; ``benchmarks/reflection.py`` measures
    it at about 200 million point-light evaluations per second on 2 cores.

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
    points, normals, eye_vec, parallel, packed, mat, model = checked
    terms = _model_terms(model, packed)
    n = points.shape[0]
    amb, dif, spe, total = (np.empty((n, 3)) for _ in range(4))
    counts = np.zeros((-(-n // _BLOCK), 2), dtype=np.int64)
    _kernel(
        points, normals, eye_vec, parallel,
        packed.positional, packed.position, packed.direction, packed.radiance, packed.attenuation,
        packed.cos_cone, packed.exponent, packed.ambient, *terms, *mat, bool(clamp),
        amb, dif, spe, total, counts,
    )
    if counts[:, 1].any():  # the kernel met a bad value: check again, for the usual error
        _inputs(points, normals, eye_vec, packed, mat, model, parallel)
    return Illumination(amb, dif, spe, total, int(counts[:, 0].sum()))


def illuminate_reference(
    points: Any,
    normals: Any,
    eye: Camera | Any,
    lights: Sequence[Light] | Light | PackedLights,
    material: Material | PointMaterial = Material(),
    model: str = "phong",
    *,
    parallel: bool = False,
    clamp: bool = True,
) -> Illumination:
    """:func:`illuminate` in plain numpy, light by light: the reference for the compiled kernel.

    Same parameters and result as :func:`illuminate` (to rounding: the two agree to
    about 1e-15), about 10 to 30 times slower.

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
    amb = np.broadcast_to(mat.ambient * packed.ambient, (n, 3)).copy()
    dif = np.broadcast_to(mat.diffuse, (n, 3)).copy() if terms.unlit else np.zeros((n, 3))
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
        dif += mat.diffuse * df * light
        spe += mat.specular * base**power * light
    total = amb + dif + spe
    overflow = int(np.count_nonzero(total > 1.0))
    if clamp:
        np.clip(total, 0.0, 1.0, out=total)
    return Illumination(amb, dif, spe, total, overflow)


def light_rays(points: np.ndarray, packed: PackedLights, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Light ``k`` of ``packed`` seen from each point, in numpy (the kernel has its own compiled steps).

    Returns the unit direction ``l`` towards the light ``(N, 3)`` (zero at the light itself),
    the distance attenuation ``1 / (c + l d + q d^2)`` ``(N, 1)`` (1 for a directional light),
    and for a spot light the cosine between the spot axis and the ray to each point ``(N,)``
    (``None`` without a cone).
    """
    if not packed.positional[k]:
        return np.broadcast_to(-packed.direction[k], points.shape), np.ones((points.shape[0], 1)), None
    to_light = packed.position[k] - points
    dist = np.linalg.norm(to_light, axis=1, keepdims=True)
    to_light = unit_rows(to_light, dist)
    with np.errstate(divide="ignore"):  # a point on a light with c = 0: l = 0 there, so it adds no light
        att = 1.0 / (packed.attenuation[k, 0] + packed.attenuation[k, 1] * dist + packed.attenuation[k, 2] * dist * dist)
    cone_dot = None if packed.cos_cone[k] == _NO_CONE else -to_light @ packed.direction[k]
    return to_light, att, cone_dot


# -- the compiled kernel ---------------------------------------------------------------------------
#
# The kernel takes the points in blocks of _BLOCK and holds each block as a structure of
# arrays: row r of the scratch array ``s`` is one quantity (a coordinate, a factor, a
# channel sum) for every point of the block. Each step is then a plain loop over the
# block that the compiler turns into SIMD code, and light-independent work (loading,
# the view vector, the material) is done once per block. Blocks are independent and
# always cut at the same points, so threads change nothing in the result.
#
# Compilation flags: error_model="numpy" lets divisions vectorise (IEEE results, no
# ZeroDivisionError checks); fastmath "contract" allows fused multiply-adds only (no
# reassociation, no approximate functions, NaN tests keep their meaning).

_BLOCK = 128  # 37 rows x 128 points x 8 bytes: the scratch array fits the 48 KiB L1 cache
_JIT = dict(nogil=True, cache=True, error_model="numpy", fastmath={"contract"})
#: Exponents up to this that are whole numbers go by repeated squaring.
_MAX_SQUARING_EXPONENT = 2.0**31

# Rows of the scratch array.
_PX, _PY, _PZ = 0, 1, 2  # point
_NX, _NY, _NZ = 3, 4, 5  # normal n
_VX, _VY, _VZ = 6, 7, 8  # v, towards the eye
_LX, _LY, _LZ = 9, 10, 11  # l, towards the light being added
_ATT = 12  # its attenuation x spot factor
_DF = 13  # diffuse factor max(0, l.n) (spot cosine while the cone is evaluated)
_BASE = 14  # specular base, max(floor, r.v) or max(0, n.h)
_SF = 15  # specular factor base^alpha
_DIF, _SPE, _AMB, _TOT = 16, 19, 22, 25  # 3 rows each (R, G, B): the sums, then the terms
_KA, _KD, _KS = 28, 31, 34  # 3 rows each: the material
_ROWS = 37


@numba.njit(**_JIT)
def _power(s, src, dst, exponent, m):  # pragma: no cover - compiled
    """``s[dst] = s[src] ** exponent`` over the block (``s[src] >= 0``; it is used up).

    Whole exponents (specular powers, spot exponents) by repeated squaring, which
    vectorises and agrees with ``pow`` to a few ulp; any other exponent with ``pow``.
    """
    if exponent == np.floor(exponent) and exponent <= _MAX_SQUARING_EXPONENT:
        e = int(exponent)
        for j in range(m):
            s[dst, j] = 1.0
        while e > 0:
            if e & 1:
                for j in range(m):
                    s[dst, j] *= s[src, j]
            e >>= 1
            if e > 0:
                for j in range(m):
                    s[src, j] *= s[src, j]
    else:
        for j in range(m):
            s[dst, j] = s[src, j] ** exponent


@numba.njit(**_JIT)
def _load_geometry(s, points, normals, m):  # pragma: no cover - compiled
    """Points and normals into their rows; true if any value is NaN or inf."""
    probe = 0.0
    for j in range(m):
        s[_PX, j] = points[j, 0]
        s[_PY, j] = points[j, 1]
        s[_PZ, j] = points[j, 2]
        s[_NX, j] = normals[j, 0]
        s[_NY, j] = normals[j, 1]
        s[_NZ, j] = normals[j, 2]
        # 0 * x is 0 for finite x and NaN for NaN or inf, so probe stays 0 exactly when all are finite
        probe += (points[j, 0] * 0.0 + points[j, 1] * 0.0 + points[j, 2] * 0.0
                  + normals[j, 0] * 0.0 + normals[j, 1] * 0.0 + normals[j, 2] * 0.0)
    return probe != 0.0


@numba.njit(**_JIT)
def _view_rays(s, m, eye, parallel):  # pragma: no cover - compiled
    """``v``: towards the eye position, or against the view direction ``eye`` in parallel projection."""
    if parallel:
        for j in range(m):
            s[_VX, j] = -eye[0]
            s[_VY, j] = -eye[1]
            s[_VZ, j] = -eye[2]
        return
    ex, ey, ez = eye[0], eye[1], eye[2]
    for j in range(m):
        x = ex - s[_PX, j]
        y = ey - s[_PY, j]
        z = ez - s[_PZ, j]
        length = np.sqrt(x * x + y * y + z * z)
        inv = 1.0 / length if length > 0.0 else 0.0
        s[_VX, j] = x * inv
        s[_VY, j] = y * inv
        s[_VZ, j] = z * inv


@numba.njit(**_JIT)
def _directional_rays(s, m, dx, dy, dz):  # pragma: no cover - compiled
    """``l = -direction`` everywhere, no attenuation."""
    for j in range(m):
        s[_LX, j] = -dx
        s[_LY, j] = -dy
        s[_LZ, j] = -dz
        s[_ATT, j] = 1.0


@numba.njit(**_JIT)
def _positional_rays(s, m, qx, qy, qz, constant, linear, quadratic):  # pragma: no cover - compiled
    """``l`` towards the light at ``(qx, qy, qz)`` and the attenuation ``1 / (c + l d + q d^2)``."""
    for j in range(m):
        x = qx - s[_PX, j]
        y = qy - s[_PY, j]
        z = qz - s[_PZ, j]
        dist = np.sqrt(x * x + y * y + z * z)
        inv = 1.0 / dist if dist > 0.0 else 0.0
        s[_LX, j] = x * inv
        s[_LY, j] = y * inv
        s[_LZ, j] = z * inv
        s[_ATT, j] = 1.0 / (constant + linear * dist + quadratic * dist * dist)


@numba.njit(**_JIT)
def _spot_cone(s, m, ax, ay, az, cos_cone, exponent):  # pragma: no cover - compiled
    """Multiply the attenuation by ``(cos)^exponent`` inside the cone around the axis, 0 outside."""
    for j in range(m):
        cos = -(s[_LX, j] * ax + s[_LY, j] * ay + s[_LZ, j] * az)
        s[_DF, j] = cos
        s[_BASE, j] = max(cos, 0.0)
    _power(s, _BASE, _SF, exponent, m)
    for j in range(m):
        s[_ATT, j] = s[_ATT, j] * s[_SF, j] if s[_DF, j] >= cos_cone else 0.0


@numba.njit(**_JIT)
def _phong_factors(s, m, floor):  # pragma: no cover - compiled
    """``df = max(0, l.n)`` and the base ``max(floor, r.v)`` with ``r = 2 (l.n) n - l``.

    Bases are at most 1 for unit vectors; capping them at 1 keeps a normal that is not
    of unit length from overflowing the power (to inf, then NaN where ``k_s = 0``).
    """
    for j in range(m):
        nx, ny, nz = s[_NX, j], s[_NY, j], s[_NZ, j]
        lx, ly, lz = s[_LX, j], s[_LY, j], s[_LZ, j]
        ndotl = nx * lx + ny * ly + nz * lz
        twice = 2.0 * ndotl
        rv = (twice * nx - lx) * s[_VX, j] + (twice * ny - ly) * s[_VY, j] + (twice * nz - lz) * s[_VZ, j]
        s[_DF, j] = max(0.0, ndotl)
        s[_BASE, j] = min(1.0, max(floor, rv))


@numba.njit(**_JIT)
def _blinn_factors(s, m):  # pragma: no cover - compiled
    """``df = max(0, l.n)`` and the base ``max(0, n.h)`` (capped at 1) with ``h`` the unit half-vector of ``l`` and ``v``."""
    for j in range(m):
        nx, ny, nz = s[_NX, j], s[_NY, j], s[_NZ, j]
        lx, ly, lz = s[_LX, j], s[_LY, j], s[_LZ, j]
        hx, hy, hz = lx + s[_VX, j], ly + s[_VY, j], lz + s[_VZ, j]
        length = max(np.sqrt(hx * hx + hy * hy + hz * hz), 1e-300)
        s[_DF, j] = max(0.0, nx * lx + ny * ly + nz * lz)
        s[_BASE, j] = min(1.0, max(0.0, (nx * hx + ny * hy + nz * hz) / length))


@numba.njit(**_JIT)
def _headlight_factors(s, m, dx, dy, dz):  # pragma: no cover - compiled
    """VTK's single-headlight shortcut: ``df = max(1e-6, n_z)`` with ``n_z = -n.direction``, base ``df`` (capped at 1)."""
    for j in range(m):
        df = max(VTK_HEADLIGHT_FLOOR, -(s[_NX, j] * dx + s[_NY, j] * dy + s[_NZ, j] * dz))
        s[_DF, j] = df
        s[_BASE, j] = min(1.0, df)


@numba.njit(**_JIT)
def _add_light(s, m, r, g, b):  # pragma: no cover - compiled
    """Add this light's ``df * att * L`` and ``sf * att * L`` to the sums; nothing where ``df = 0``."""
    for j in range(m):
        df = s[_DF, j]
        weight = s[_ATT, j] if df > 0.0 else 0.0
        wd = df * weight
        ws = s[_SF, j] * weight
        s[_DIF, j] += wd * r
        s[_DIF + 1, j] += wd * g
        s[_DIF + 2, j] += wd * b
        s[_SPE, j] += ws * r
        s[_SPE + 1, j] += ws * g
        s[_SPE + 2, j] += ws * b


@numba.njit(**_JIT)
def _load_rgb(s, row, values, per_point, m):  # pragma: no cover - compiled
    """Three rows from ``values``: its first ``m`` rows, or its one row repeated; true if any is NaN, inf or < 0."""
    probe = 0.0
    negative = 0
    for c in range(3):
        if per_point:
            for j in range(m):
                value = values[j, c]
                s[row + c, j] = value
                probe += value * 0.0
                negative += value < 0.0
        else:
            value = values[0, c]
            probe += value * 0.0
            negative += value < 0.0
            for j in range(m):
                s[row + c, j] = value
    return probe != 0.0 or negative > 0


@numba.njit(**_JIT)
def _bad_powers(powers, m):  # pragma: no cover - compiled
    """True if any specular power is NaN, inf or <= 0."""
    probe = 0.0
    not_positive = 0
    for j in range(m):
        probe += powers[j] * 0.0
        not_positive += powers[j] <= 0.0
    return probe != 0.0 or not_positive > 0


@numba.njit(**_JIT)
def _combine(s, m, ambient, clamp):  # pragma: no cover - compiled
    """The terms ``I_a = k_a L_a``, ``I_d = k_d sum``, ``I_s = k_s sum`` and their total; returns the overflow count."""
    overflow = 0
    for c in range(3):
        la = ambient[c]
        for j in range(m):
            a = s[_KA + c, j] * la
            d = s[_KD + c, j] * s[_DIF + c, j]
            e = s[_KS + c, j] * s[_SPE + c, j]
            total = a + d + e
            overflow += total > 1.0
            s[_AMB + c, j] = a
            s[_DIF + c, j] = d
            s[_SPE + c, j] = e
            s[_TOT + c, j] = min(max(total, 0.0), 1.0) if clamp else total
    return overflow


@numba.njit(**_JIT)
def _store_rgb(s, row, out, m):  # pragma: no cover - compiled
    """Three rows into the ``(m, 3)`` output block."""
    for j in range(m):
        for c in range(3):
            out[j, c] = s[row + c, j]


@numba.njit(parallel=True, **_JIT)
def _kernel(points, normals, eye, parallel, positional, lpos, ldir, lrad, latt, lcos, lexp, ambient,
            half_vector, specular_floor, headlight_shortcut, unlit, m_amb, m_dif, m_spe, m_pow, clamp,
            out_amb, out_dif, out_spe, out_tot, counts):  # pragma: no cover - compiled
    """Fill the four outputs; ``counts[b]`` = (overflows, any bad input value) of block ``b``."""
    n = points.shape[0]
    per_a, per_d, per_s, per_p = m_amb.shape[0] > 1, m_dif.shape[0] > 1, m_spe.shape[0] > 1, m_pow.shape[0] > 1
    for b in numba.prange((n + _BLOCK - 1) // _BLOCK):
        i0 = b * _BLOCK
        i1 = min(i0 + _BLOCK, n)
        m = i1 - i0
        s = np.empty((_ROWS, _BLOCK))
        bad = _load_geometry(s, points[i0:i1], normals[i0:i1], m)
        _view_rays(s, m, eye, parallel)
        start = 1.0 if unlit else 0.0
        for c in range(3):
            for j in range(m):
                s[_DIF + c, j] = start
                s[_SPE + c, j] = 0.0
        powers = m_pow[i0:i1] if per_p else m_pow
        bad |= _bad_powers(powers, m if per_p else 1)
        for k in range(positional.shape[0]):
            if positional[k]:
                _positional_rays(s, m, lpos[k, 0], lpos[k, 1], lpos[k, 2], latt[k, 0], latt[k, 1], latt[k, 2])
                if lcos[k] != _NO_CONE:
                    _spot_cone(s, m, ldir[k, 0], ldir[k, 1], ldir[k, 2], lcos[k], lexp[k])
            else:
                _directional_rays(s, m, ldir[k, 0], ldir[k, 1], ldir[k, 2])
            if headlight_shortcut:
                _headlight_factors(s, m, ldir[k, 0], ldir[k, 1], ldir[k, 2])
            elif half_vector:
                _blinn_factors(s, m)
            else:
                _phong_factors(s, m, specular_floor)
            if per_p:
                for j in range(m):
                    s[_SF, j] = s[_BASE, j] ** powers[j]
            else:
                _power(s, _BASE, _SF, powers[0], m)
            _add_light(s, m, lrad[k, 0], lrad[k, 1], lrad[k, 2])
        bad |= _load_rgb(s, _KA, m_amb[i0:i1] if per_a else m_amb, per_a, m)
        bad |= _load_rgb(s, _KD, m_dif[i0:i1] if per_d else m_dif, per_d, m)
        bad |= _load_rgb(s, _KS, m_spe[i0:i1] if per_s else m_spe, per_s, m)
        counts[b, 0] = _combine(s, m, ambient, clamp)
        counts[b, 1] = bad
        _store_rgb(s, _AMB, out_amb[i0:i1], m)
        _store_rgb(s, _DIF, out_dif[i0:i1], m)
        _store_rgb(s, _SPE, out_spe[i0:i1], m)
        _store_rgb(s, _TOT, out_tot[i0:i1], m)
