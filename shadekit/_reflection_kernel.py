"""The reflection model compiled with numba: :func:`shadekit.illuminate`'s kernel.

The kernel takes the points in blocks of :data:`BLOCK` and holds each block as a
structure of arrays: row r of the scratch array ``s`` is one quantity (a coordinate, a
factor, a channel sum) for every point of the block. Each step is then a plain loop over
the block that the compiler turns into SIMD code, and light-independent work (loading,
the view vector, the material) is done once per block. Blocks are independent and
always cut at the same points, so threads change nothing in the result.

Compilation flags: ``error_model="numpy"`` lets divisions vectorise (IEEE results, no
ZeroDivisionError checks); fastmath ``"contract"`` allows fused multiply-adds only (no
reassociation, no approximate functions, NaN tests keep their meaning).

:func:`shadekit.illuminate_reference` is the same formula in plain numpy, the reference
the tests compare this kernel with.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._jit import jit, nonnegative, parallel_for
from .light_packing import NO_CONE, PackedLights
from .material import PointMaterial

#: VTK's floor on ``n_z`` in its single-headlight shortcut (``max(0.000001, normal.z)``).
VTK_HEADLIGHT_FLOOR = 1e-6

#: The largest float64: where sums of lights overflow, the terms and total saturate here (counted as overflow).
FLOAT_MAX = float(np.finfo(np.float64).max)

BLOCK = 128  # 37 rows x 128 points x 8 bytes: the scratch array fits the 48 KiB L1 cache
_JIT: dict[str, Any] = dict(nogil=True, error_model="numpy", fastmath={"contract"})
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


@jit(inner=True, **_JIT)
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


@jit(inner=True, **_JIT)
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
        probe += (
            points[j, 0] * 0.0
            + points[j, 1] * 0.0
            + points[j, 2] * 0.0
            + normals[j, 0] * 0.0
            + normals[j, 1] * 0.0
            + normals[j, 2] * 0.0
        )
    return probe != 0.0


@jit(inline="always", **_JIT)
def _towards(s, j, qx, qy, qz):  # pragma: no cover - compiled
    """The unit vector from point ``j`` of the block to ``(qx, qy, qz)`` and its distance (zero at the point)."""
    x = qx - s[_PX, j]
    y = qy - s[_PY, j]
    z = qz - s[_PZ, j]
    dist = np.sqrt(x * x + y * y + z * z)
    inv = 1.0 / dist if dist > 0.0 else 0.0
    return x * inv, y * inv, z * inv, dist


@jit(inner=True, **_JIT)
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
        s[_VX, j], s[_VY, j], s[_VZ, j], _ = _towards(s, j, ex, ey, ez)


@jit(inner=True, **_JIT)
def _directional_rays(s, m, dx, dy, dz):  # pragma: no cover - compiled
    """``l = -direction`` everywhere, no attenuation."""
    for j in range(m):
        s[_LX, j] = -dx
        s[_LY, j] = -dy
        s[_LZ, j] = -dz
        s[_ATT, j] = 1.0


@jit(inner=True, **_JIT)
def _positional_rays(s, m, qx, qy, qz, constant, linear, quadratic):  # pragma: no cover - compiled
    """``l`` towards the light at ``(qx, qy, qz)`` and the attenuation ``1 / (c + l d + q d^2)``, at most FLOAT_MAX.

    A denominator below ``1 / FLOAT_MAX`` (or 0, on the light with ``c = 0``) would make the
    attenuation infinite, and infinity times a factor of exactly 0 NaN: it saturates instead.
    """
    for j in range(m):
        s[_LX, j], s[_LY, j], s[_LZ, j], dist = _towards(s, j, qx, qy, qz)
        s[_ATT, j] = min(1.0 / (constant + linear * dist + quadratic * dist * dist), FLOAT_MAX)


@jit(inner=True, **_JIT)
def _spot_cone(s, m, ax, ay, az, cos_cone, exponent):  # pragma: no cover - compiled
    """Multiply the attenuation by ``(cos)^exponent`` inside the cone around the axis, 0 outside."""
    for j in range(m):
        cos = -(s[_LX, j] * ax + s[_LY, j] * ay + s[_LZ, j] * az)
        s[_DF, j] = cos
        s[_BASE, j] = max(cos, 0.0)
    _power(s, _BASE, _SF, exponent, m)
    for j in range(m):
        s[_ATT, j] = s[_ATT, j] * s[_SF, j] if s[_DF, j] >= cos_cone else 0.0


@jit(inner=True, **_JIT)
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


@jit(inner=True, **_JIT)
def _blinn_factors(s, m):  # pragma: no cover - compiled
    """``df = max(0, l.n)`` and the base ``max(0, n.h)`` (capped at 1) with ``h`` the unit half-vector of ``l`` and ``v``."""
    for j in range(m):
        nx, ny, nz = s[_NX, j], s[_NY, j], s[_NZ, j]
        lx, ly, lz = s[_LX, j], s[_LY, j], s[_LZ, j]
        hx, hy, hz = lx + s[_VX, j], ly + s[_VY, j], lz + s[_VZ, j]
        length = max(np.sqrt(hx * hx + hy * hy + hz * hz), 1e-300)
        s[_DF, j] = max(0.0, nx * lx + ny * ly + nz * lz)
        s[_BASE, j] = min(1.0, max(0.0, (nx * hx + ny * hy + nz * hz) / length))


@jit(inner=True, **_JIT)
def _headlight_factors(s, m, dx, dy, dz):  # pragma: no cover - compiled
    """VTK's single-headlight shortcut: ``df = max(1e-6, n_z)`` with ``n_z = -n.direction``, base ``df`` (capped at 1)."""
    for j in range(m):
        df = max(VTK_HEADLIGHT_FLOOR, -(s[_NX, j] * dx + s[_NY, j] * dy + s[_NZ, j] * dz))
        s[_DF, j] = df
        s[_BASE, j] = min(1.0, df)


@jit(inner=True, **_JIT)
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


@jit(inner=True, **_JIT)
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


@jit(inner=True, **_JIT)
def _bad_powers(powers, m):  # pragma: no cover - compiled
    """True if any specular power is NaN, inf or <= 0."""
    probe = 0.0
    not_positive = 0
    for j in range(m):
        probe += powers[j] * 0.0
        not_positive += powers[j] <= 0.0
    return probe != 0.0 or not_positive > 0


@jit(inner=True, **_JIT)
def _term(k, light):  # pragma: no cover - compiled
    """``k * light`` for ``k, light >= 0``: 0 where ``k = 0`` (even for an infinite sum), at most :data:`FLOAT_MAX`."""
    return min(k * light, FLOAT_MAX) if k > 0.0 else 0.0


@jit(inner=True, **_JIT)
def _combine(s, m, ambient, clamp):  # pragma: no cover - compiled
    """The terms ``I_a = k_a L_a``, ``I_d = k_d sum``, ``I_s = k_s sum`` and their total; returns the overflow count.

    Sums of lights that overflow float64 (to inf) give terms of :data:`FLOAT_MAX`, and
    totals above 1, so they count as overflows; no output is NaN or inf.
    """
    overflow = 0
    for c in range(3):
        la = ambient[c]
        for j in range(m):
            a = _term(s[_KA + c, j], la)
            d = _term(s[_KD + c, j], s[_DIF + c, j])
            e = _term(s[_KS + c, j], s[_SPE + c, j])
            total = min(a + d + e, FLOAT_MAX)
            overflow += total > 1.0
            s[_AMB + c, j] = a
            s[_DIF + c, j] = d
            s[_SPE + c, j] = e
            s[_TOT + c, j] = min(max(total, 0.0), 1.0) if clamp else total
    return overflow


@jit(inner=True, **_JIT)
def _store_rgb(s, row, out, m):  # pragma: no cover - compiled
    """Three rows into the ``(m, 3)`` output block."""
    for j in range(m):
        for c in range(3):
            out[j, c] = s[row + c, j]


@jit(**_JIT)
def _kernel(
    lo,
    hi,
    points,
    normals,
    eye,
    parallel,
    positional,
    lpos,
    ldir,
    lrad,
    latt,
    lcos,
    lexp,
    ambient,
    half_vector,
    specular_floor,
    headlight_shortcut,
    unlit,
    m_amb,
    m_dif,
    m_spe,
    m_pow,
    clamp,
    out_amb,
    out_dif,
    out_spe,
    out_tot,
    counts,
):  # pragma: no cover - compiled
    """Fill the four outputs of the blocks ``lo .. hi - 1`` (the total only when the three terms have no rows); ``counts[b]`` = (overflows, any bad input value) of block ``b``."""
    n = points.shape[0]
    terms = out_amb.shape[0] > 0
    per_a, per_d, per_s, per_p = m_amb.shape[0] > 1, m_dif.shape[0] > 1, m_spe.shape[0] > 1, m_pow.shape[0] > 1
    for b in range(lo, hi):
        b = nonnegative(b)
        i0 = b * BLOCK
        i1 = min(i0 + BLOCK, n)
        m = i1 - i0
        s = np.empty((_ROWS, BLOCK))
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
                if lcos[k] != NO_CONE:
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
        if terms:
            _store_rgb(s, _AMB, out_amb[i0:i1], m)
            _store_rgb(s, _DIF, out_dif[i0:i1], m)
            _store_rgb(s, _SPE, out_spe[i0:i1], m)
        _store_rgb(s, _TOT, out_tot[i0:i1], m)


def reflect(
    points: np.ndarray,
    normals: np.ndarray,
    eye: np.ndarray,
    parallel: bool,
    packed: PackedLights,
    terms: tuple[bool, float, bool, bool],
    material: PointMaterial,
    clamp: bool,
    with_terms: bool = True,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int, bool]:
    """Run the kernel: ``(ambient, diffuse, specular, total, overflow, bad)`` for shape-checked inputs.

    Without ``with_terms`` the three terms are not stored: they come back as ``(0, 3)``
    arrays, and only the total is written.

    ``points``, ``normals`` and the material's arrays must be C-contiguous float64 of the
    shapes :func:`shadekit.illuminate` checks; ``terms`` are the model's
    ``(half_vector, specular_floor, headlight_shortcut, unlit)``. The values are tested
    on the way: ``bad`` is true when one was NaN or inf, a material value negative or a
    specular power not positive (the outputs are then meaningless).

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> one = np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]])
    >>> packed = sk.pack_lights(sk.DirectionalLight((0, 0, -1)))
    >>> out = reflect(*one, np.array([0.0, 0.0, 5.0]), False, packed, (False, 0.0, False, False),
    ...               sk.Material().per_point(), True)
    >>> out[1].tolist(), out[4:]
    ([[1.0, 1.0, 1.0]], (0, False))
    """
    n = points.shape[0]
    amb, dif, spe = (np.empty((n if with_terms else 0, 3)) for _ in range(3))
    total = np.empty((n, 3))
    counts = np.zeros((-(-n // BLOCK), 2), dtype=np.int64)
    parallel_for(
        _kernel,
        counts.shape[0],
        points,
        normals,
        eye,
        parallel,
        packed.positional,
        packed.position,
        packed.direction,
        packed.radiance,
        packed.attenuation,
        packed.cos_cone,
        packed.exponent,
        packed.ambient,
        *terms,
        *material,
        bool(clamp),
        amb,
        dif,
        spe,
        total,
        counts,
        item_ns=2400,  # a block of BLOCK points: 2.2-2.5 µs under 1 to 3 lights
    )
    return amb, dif, spe, total, int(counts[:, 0].sum()), bool(counts[:, 1].any())
