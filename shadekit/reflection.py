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

The hot loop is compiled with numba (:func:`illuminate`); :func:`illuminate_reference`
is the same formula in plain numpy, kept as the reference the tests compare it with.
"""

from __future__ import annotations

from typing import Any, NamedTuple, Sequence

import numba
import numpy as np

from . import _validate as v
from .camera import Camera
from .errors import ValidationError
from .lights import AmbientLight, AreaLight, Headlight, Light, SpotLight, validate_lights
from .material import Material, PointMaterial

MODELS = ("phong", "blinn-phong", "vtk")
_MODEL_CODE = {"phong": 0, "blinn-phong": 1, "vtk": 2}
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


def _inputs(points, normals, eye, lights, material, model, parallel):
    points = v.finite_array("points", points, (None, 3))
    normals = v.finite_array("normals", normals, (points.shape[0], 3))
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
    if isinstance(material, Material):
        material = material.per_point()
    if not isinstance(material, PointMaterial):
        raise ValidationError(f"material must be a Material or a PointMaterial, got {material!r}")
    for name, arr in zip(PointMaterial._fields, material):
        if arr.shape[0] not in (1, points.shape[0]):
            raise ValidationError(
                f"material {name} must have 1 or {points.shape[0]} rows (one per point), got {arr.shape[0]}"
            )
    return points, normals, eye_vec, bool(parallel), packed, material, model


def _finish(amb: np.ndarray, dif: np.ndarray, spe: np.ndarray, clamp: bool) -> Illumination:
    total = amb + dif + spe
    overflow = int(np.count_nonzero(total > 1.0))
    if clamp:
        np.clip(total, 0.0, 1.0, out=total)
    return Illumination(amb, dif, spe, total, overflow)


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
        Unit surface normals (not renormalised here).
    eye : Camera or 3-vector
        A :class:`~shadekit.Camera` (needed for camera lights and headlights), or the
        eye position, or with ``parallel=True`` the view direction (from the eye into
        the scene).
    lights : light, sequence of lights, or PackedLights
        Any mix of shadekit lights.
    material : Material or PointMaterial
        One material for all points, or per-point values.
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
        ``ambient``, ``diffuse``, ``specular`` and ``total``, each ``(N, 3)``, and ``overflow``.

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
    points, normals, eye_vec, parallel, packed, mat, model = _inputs(
        points, normals, eye, lights, material, model, parallel
    )
    n = points.shape[0]
    amb = np.empty((n, 3))
    dif = np.empty((n, 3))
    spe = np.empty((n, 3))
    _kernel(
        np.ascontiguousarray(points), np.ascontiguousarray(normals), eye_vec, parallel,
        packed.positional, packed.position, packed.direction, packed.radiance, packed.attenuation,
        packed.cos_cone, packed.exponent, packed.ambient,
        model == "vtk" and packed.headlight_only, _MODEL_CODE[model],
        *(np.ascontiguousarray(a) for a in mat), amb, dif, spe,
    )
    return _finish(amb, dif, spe, clamp)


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

    Same parameters and result as :func:`illuminate`.

    Examples
    --------
    >>> import shadekit as sk
    >>> out = sk.illuminate_reference([[0, 0, 0]], [[0, 0, 1]], (0, 0, 5), sk.DirectionalLight((0, 0, -1)))
    >>> out.diffuse.tolist()
    [[1.0, 1.0, 1.0]]
    """
    p, nrm, eye_vec, parallel, packed, mat, model = _inputs(points, normals, eye, lights, material, model, parallel)
    if parallel:
        view = np.broadcast_to(-eye_vec, p.shape)
    else:
        view = eye_vec - p
        view = view / np.linalg.norm(view, axis=1, keepdims=True)
    n = p.shape[0]
    amb = np.broadcast_to(mat.ambient * packed.ambient, (n, 3)).copy()
    dif = np.zeros((n, 3))
    spe = np.zeros((n, 3))
    power = mat.specular_power[:, None]
    for k in range(packed.positional.shape[0]):
        if packed.positional[k]:
            to_point = p - packed.position[k]
            dist = np.linalg.norm(to_point, axis=1, keepdims=True)
            to_point = to_point / dist
            to_light = -to_point
            att = 1.0 / (packed.attenuation[k, 0] + packed.attenuation[k, 1] * dist
                         + packed.attenuation[k, 2] * dist * dist)
            if packed.cos_cone[k] != _NO_CONE:
                cone_dot = to_point @ packed.direction[k]
                inside = cone_dot >= packed.cos_cone[k]
                att = att * np.where(inside, np.maximum(cone_dot, 0.0) ** packed.exponent[k], 0.0)[:, None]
        else:
            to_light = np.broadcast_to(-packed.direction[k], p.shape)
            att = np.ones((n, 1))
        if model == "vtk" and packed.headlight_only:
            df = np.maximum(VTK_HEADLIGHT_FLOOR, np.sum(nrm * -packed.direction[k], axis=1, keepdims=True))
            sf = df**power
        else:
            ndotl = np.sum(nrm * to_light, axis=1, keepdims=True)
            df = np.maximum(0.0, ndotl)
            if model == "blinn-phong":
                half = to_light + view
                half = half / np.maximum(np.linalg.norm(half, axis=1, keepdims=True), 1e-300)
                base = np.maximum(0.0, np.sum(nrm * half, axis=1, keepdims=True))
            else:
                reflected = 2.0 * ndotl * nrm - to_light
                rv = np.sum(reflected * view, axis=1, keepdims=True)
                base = np.maximum(VTK_SPECULAR_FLOOR, rv) if model == "vtk" else np.maximum(0.0, rv)
            sf = np.where(df > 0, base**power, 0.0)
        light = packed.radiance[k] * att
        dif += mat.diffuse * df * light
        spe += mat.specular * sf * light
    if model == "vtk" and packed.positional.shape[0] == 0:
        dif += mat.diffuse  # VTK draws unlit without lights: ambient + diffuse colour
    return _finish(amb, dif, spe, clamp)


@numba.njit(parallel=True, cache=True, nogil=True)
def _kernel(points, normals, eye, parallel, positional, lpos, ldir, lrad, latt, lcos, lexp, ambient,
            headlight_only, model, m_amb, m_dif, m_spe, m_pow, out_amb, out_dif, out_spe):  # pragma: no cover
    n = points.shape[0]
    n_lights = positional.shape[0]
    # 1 where the material has a row per point, 0 where one row serves all
    per_a = min(m_amb.shape[0] - 1, 1)
    per_d = min(m_dif.shape[0] - 1, 1)
    per_s = min(m_spe.shape[0] - 1, 1)
    per_p = min(m_pow.shape[0] - 1, 1)
    for i in numba.prange(n):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        if parallel:
            vx, vy, vz = -eye[0], -eye[1], -eye[2]
        else:
            vx, vy, vz = eye[0] - px, eye[1] - py, eye[2] - pz
            inv = 1.0 / np.sqrt(vx * vx + vy * vy + vz * vz)
            vx, vy, vz = vx * inv, vy * inv, vz * inv
        ia = i * per_a
        id_ = i * per_d
        is_ = i * per_s
        power = m_pow[i * per_p]
        dr = dg = db = 1.0 if model == 2 and n_lights == 0 else 0.0  # VTK draws unlit without lights
        sr = sg = sb = 0.0
        for k in range(n_lights):
            att = 1.0
            if positional[k]:
                tx, ty, tz = px - lpos[k, 0], py - lpos[k, 1], pz - lpos[k, 2]
                dist = np.sqrt(tx * tx + ty * ty + tz * tz)
                tx, ty, tz = tx / dist, ty / dist, tz / dist
                lx, ly, lz = -tx, -ty, -tz
                att = 1.0 / (latt[k, 0] + latt[k, 1] * dist + latt[k, 2] * dist * dist)
                if lcos[k] != -2.0:
                    cone_dot = tx * ldir[k, 0] + ty * ldir[k, 1] + tz * ldir[k, 2]
                    if cone_dot >= lcos[k]:
                        att *= max(cone_dot, 0.0) ** lexp[k]
                    else:
                        att = 0.0
            else:
                lx, ly, lz = -ldir[k, 0], -ldir[k, 1], -ldir[k, 2]
            if headlight_only:
                df = max(1e-6, -(nx * ldir[k, 0] + ny * ldir[k, 1] + nz * ldir[k, 2]))
                sf = df**power
            else:
                ndotl = nx * lx + ny * ly + nz * lz
                df = max(0.0, ndotl)
                sf = 0.0
                if df > 0.0:
                    if model == 1:
                        hx, hy, hz = lx + vx, ly + vy, lz + vz
                        hn = np.sqrt(hx * hx + hy * hy + hz * hz)
                        hn = max(hn, 1e-300)
                        base = max(0.0, (nx * hx + ny * hy + nz * hz) / hn)
                    else:
                        rv = (2.0 * ndotl * nx - lx) * vx + (2.0 * ndotl * ny - ly) * vy + (2.0 * ndotl * nz - lz) * vz
                        base = max(1e-5, rv) if model == 2 else max(0.0, rv)
                    sf = base**power
            wd = df * att
            ws = sf * att
            dr += wd * lrad[k, 0]
            dg += wd * lrad[k, 1]
            db += wd * lrad[k, 2]
            sr += ws * lrad[k, 0]
            sg += ws * lrad[k, 1]
            sb += ws * lrad[k, 2]
        out_amb[i, 0] = m_amb[ia, 0] * ambient[0]
        out_amb[i, 1] = m_amb[ia, 1] * ambient[1]
        out_amb[i, 2] = m_amb[ia, 2] * ambient[2]
        out_dif[i, 0] = m_dif[id_, 0] * dr
        out_dif[i, 1] = m_dif[id_, 1] * dg
        out_dif[i, 2] = m_dif[id_, 2] * db
        out_spe[i, 0] = m_spe[is_, 0] * sr
        out_spe[i, 1] = m_spe[is_, 1] * sg
        out_spe[i, 2] = m_spe[is_, 2] * sb
