"""Discontinuities of the reflection model: surface points within rounding of one.

The reflection model is discontinuous in two places:

* the edge of a spot light's cone: inside, the light counts with ``cos^exponent``; a hair
  outside, not at all;
* the terminator ``n.l = 0`` of a light, where the specular term switches on with
  ``sign(df)`` (or ``n.l > 0``) at a value that need not be 0.

And VTK's colouring of scalars interpolated before mapping jumps from one texel of its
colour texture to the next (:class:`~shadekit.mesh_actor.ColorTexture`).

VTK evaluates its shader in float32 and shadekit in float64, so a pixel whose surface point
lies within float32 rounding of one of these can come out on the other side in VTK: both
answers are right, and they differ by the step of the discontinuity. The cross-check counts such
pixels apart (never silently dropping them) instead of failing on them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from . import _validate as v
from ._arrays import row_dot, row_max, unit_rows
from ._typing import ArrayLike, VectorLike
from .camera import Camera
from .errors import ValidationError
from .light_packing import PackedLights, pack_lights
from .lights import Light
from .material import Material, PointMaterial
from .reflection import light_rays

#: How close (in cosine) to a discontinuity a point must be to count as "at" it: some
#: hundred float32 epsilons, well above what VTK's float32 view-space arithmetic moves a
#: dot product of unit vectors, and far below anything a real lighting bug would hide in.
TOLERANCE = 1e-5
#: How close (in texels) to the border of two texels of a colour texture a fragment's coordinate must be to
#: count as "at" it: VTK interpolates the coordinate in float32 (relative error some 1e-7, times a texture of
#: 258 texels), with a margin of ten.
TEXEL_TOLERANCE = 1e-3
#: A step smaller than half an 8-bit level cannot change a pixel.
_HALF_LEVEL = 0.5 / 255


def near_discontinuity(
    points: ArrayLike,
    normals: ArrayLike,
    eye: Camera | VectorLike,
    lights: Sequence[Light] | Light | PackedLights,
    material: Material | PointMaterial,
    tolerance: float = TOLERANCE,
) -> np.ndarray:
    """Find the points within ``tolerance`` of a discontinuity of the reflection model whose step is worth half a level.

    Parameters
    ----------
    points, normals : (N, 3) arrays
        Surface positions and the (unit) normals they are lit with.
    eye : Camera or 3-vector
        The camera or the eye position (the specular step depends on the view).
    lights : Light, sequence of Light, or PackedLights
        As for :func:`shadekit.illuminate`.
    material : Material or PointMaterial
        The steps are weighed with the material's diffuse and specular colours.
    tolerance : float
        Distance, in cosine, from a cone edge or a terminator.

    Returns
    -------
    (N,) bool

    Examples
    --------
    A point exactly on the edge of a 30-degree cone, and one well inside it:

    >>> import numpy as np, shadekit as sk
    >>> spot = sk.SpotLight(position=(0, 0, 1), focal_point=(0, 0, 0), cone_angle=30)
    >>> edge = np.tan(np.radians(30))
    >>> sk.near_discontinuity([[edge, 0, 0], [0.1, 0, 0]], [[0, 0, 1], [0, 0, 1]], (0, 0, 5), spot,
    ...                       sk.Material()).tolist()
    [True, False]
    """
    points = v.finite_array("points", points, (None, 3))
    normals = v.finite_array("normals", normals, (points.shape[0], 3))
    camera = eye if isinstance(eye, Camera) else None
    eye_pos = np.asarray(camera.position if camera is not None else v.vector3("eye", eye))
    tolerance = v.positive("tolerance", tolerance)
    if not isinstance(material, (Material, PointMaterial)):
        raise ValidationError(f"material must be a shadekit Material or PointMaterial, got {type(material).__name__}")
    packed = lights if isinstance(lights, PackedLights) else pack_lights(lights, camera)
    mat = material.per_point() if isinstance(material, Material) else material
    diffuse, specular = row_max(mat.diffuse), row_max(mat.specular)
    near = np.zeros(points.shape[0], dtype=bool)
    # the steps are weighed only at the few points near a discontinuity (the same values, element by element)
    for k in range(packed.positional.shape[0]):
        radiance = packed.radiance[k].max()
        to_light, att, cone_dot = light_rays(points, packed, k)
        att = att[:, 0]
        n_dot_l = row_dot(normals, to_light)
        if cone_dot is not None:
            at = np.flatnonzero(np.abs(cone_dot - packed.cos_cone[k]) < tolerance)  # at the cone's edge
            lit = np.maximum(0.0, n_dot_l[at])
            cone = max(packed.cos_cone[k], 0.0) ** packed.exponent[k]
            step = (_at(diffuse, at) * lit + _at(specular, at)) * radiance * att[at] * cone
            near[at[step > _HALF_LEVEL]] = True
            att = att * (cone_dot >= packed.cos_cone[k] - tolerance)
        at = np.flatnonzero(np.abs(n_dot_l) < tolerance)  # at the terminator
        # at n.l = 0 the reflected ray is -l: the specular term steps by k_s L (max(r.v, 0))^alpha
        view = unit_rows(eye_pos - points[at])
        rv = np.maximum(0.0, -row_dot(to_light[at], view))
        step = _at(specular, at) * radiance * att[at] * rv ** _at(mat.specular_power, at)
        near[at[step > _HALF_LEVEL]] = True
    return near


def _at(values: np.ndarray, index: np.ndarray) -> np.ndarray:
    """``values`` at ``index``: per-point values picked, one value for all points kept."""
    return values if values.shape[0] == 1 else values[index]


def fragment_discontinuity(gbuffer: Any, scene: Any, shadings: str | Sequence[str]) -> np.ndarray:
    """(H, W) bool: the pixels whose fragment lies within rounding of a discontinuity (see the module docstring).

    Each mesh is lit as its shading lights it (one shading for all, or one per mesh):
    a spot's cone edge or a light's terminator, and for a mesh with a colour texture, the
    border between two texels.

    Examples
    --------
    >>> import pyvista as pv, shadekit as sk
    >>> scene = sk.Scene(pv.Sphere(), lights=[sk.DirectionalLight((0, 0, -1))], window_size=(40, 30))
    >>> fragment_discontinuity(sk.rasterize(scene), scene, "phong").shape
    (30, 40)
    """
    from .raster.fragments import interpolated
    from .raster.shaders import fragment_surface, shadings_per_actor

    per_actor = shadings_per_actor(shadings, len(scene.actors))
    frag = gbuffer.fragments
    w, h = gbuffer.window_size
    out = np.zeros(h * w, dtype=bool)
    lights = pack_lights(scene.lights, scene.camera)
    for k, actor in enumerate(scene.actors):
        part = frag.subset(np.flatnonzero(frag.actor == k))
        if part.index.size == 0:
            continue
        at = fragment_surface(actor, part, per_actor[k])  # what the shaders light it with
        near = near_discontinuity(at.position, at.normal, scene.camera, lights, at.material)
        texture = actor.texture()
        if texture is not None:
            texels = interpolated(part, actor.surface().triangles, texture.s[:, None])[:, 0] * texture.table.shape[0]
            near |= np.abs(texels - np.round(texels)) < TEXEL_TOLERANCE
        out[part.index] = near
    return out.reshape(h, w)
