"""The camera: VTK's ``vtkCamera`` model (view transform, projection, clipping range, framing)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from . import _validate as v
from .errors import ValidationError

#: VTK's ``vtkRenderer`` default for ``ClippingRangeExpansion``.
CLIPPING_RANGE_EXPANSION = 0.5
#: VTK's near-plane tolerance for a depth buffer deeper than 16 bits.
NEAR_CLIPPING_PLANE_TOLERANCE = 0.001


@dataclass(frozen=True)
class Camera:
    """A pinhole (or parallel) camera with the parameters of ``vtkCamera``.

    Parameters
    ----------
    position, focal_point : 3-vectors
        Eye position and the point looked at (world coordinates).
    view_up : 3-vector
        Up direction; normalised on entry. Must not be parallel to the view direction.
    view_angle : float
        Vertical field of view in degrees, in (0, 180).
    parallel_projection : bool
        Orthographic projection with half-height ``parallel_scale``.
    parallel_scale : float
        Half the height of the view in world units (parallel projection only).
    clipping_range : (near, far) or None
        Distances of the clipping planes along the view direction. ``None`` lets the
        scene compute them from the bounds of its meshes, as VTK's
        ``ResetCameraClippingRange`` does.

    Examples
    --------
    >>> import shadekit as sk
    >>> cam = sk.Camera(position=(0, 0, 5), focal_point=(0, 0, 0), view_up=(0, 1, 0))
    >>> cam.direction_of_projection
    (0.0, 0.0, -1.0)
    >>> cam.distance
    5.0
    """

    position: tuple[float, float, float] = (0.0, 0.0, 1.0)
    focal_point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    view_up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    view_angle: float = 30.0
    parallel_projection: bool = False
    parallel_scale: float = 1.0
    clipping_range: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "position", v.vector3("Camera position", self.position))
        set_(self, "focal_point", v.vector3("Camera focal_point", self.focal_point))
        set_(self, "view_up", v.unit_vector3("Camera view_up", self.view_up))
        d = np.subtract(self.focal_point, self.position)
        if not np.linalg.norm(d) > 1e-12:
            raise ValidationError(
                f"Camera position and focal_point must differ, both are {self.position}"
            )
        d = d / np.linalg.norm(d)
        if abs(float(np.dot(d, self.view_up))) > 0.999:
            raise ValidationError(
                f"Camera view_up {self.view_up} must not be parallel to the view direction {tuple(d)}"
            )
        angle = v.positive("Camera view_angle", self.view_angle)
        if angle >= 180:
            raise ValidationError(f"Camera view_angle must be in (0, 180) degrees, got {self.view_angle!r}")
        set_(self, "view_angle", angle)
        set_(self, "parallel_projection", bool(self.parallel_projection))
        set_(self, "parallel_scale", v.positive("Camera parallel_scale", self.parallel_scale))
        if self.clipping_range is not None:
            near, far = v.finite_array("Camera clipping_range", self.clipping_range, (2,))
            if not 0 < near < far:
                raise ValidationError(
                    f"Camera clipping_range must be (near, far) with 0 < near < far, got {self.clipping_range!r}"
                )
            set_(self, "clipping_range", (float(near), float(far)))

    # -- derived geometry ---------------------------------------------------------
    @property
    def distance(self) -> float:
        """Distance from the position to the focal point."""
        return float(np.linalg.norm(np.subtract(self.focal_point, self.position)))

    @property
    def direction_of_projection(self) -> tuple[float, float, float]:
        """Unit vector from the position towards the focal point."""
        d = np.subtract(self.focal_point, self.position) / self.distance
        return (float(d[0]), float(d[1]), float(d[2]))

    def view_matrix(self) -> np.ndarray:
        """The 4x4 world-to-view matrix (VTK's ``GetViewTransformMatrix``, a look-at)."""
        forward = np.asarray(self.direction_of_projection)
        right = np.cross(forward, self.view_up)
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = right, up, -forward
        m[:3, 3] = -m[:3, :3] @ np.asarray(self.position)
        return m

    def projection_matrix(self, aspect: float, clipping_range: tuple[float, float] | None = None) -> np.ndarray:
        """The 4x4 view-to-clip matrix (VTK's ``GetProjectionTransformMatrix(aspect, -1, 1)``).

        Parameters
        ----------
        aspect : float
            Width / height of the viewport.
        clipping_range : (near, far), optional
            Overrides the camera's own clipping range (required when that is ``None``).
        """
        near, far = self._range(clipping_range)
        if self.parallel_projection:
            h = self.parallel_scale
            w = h * aspect
            m = np.zeros((4, 4))
            m[0, 0], m[1, 1], m[2, 2] = 1 / w, 1 / h, -2 / (far - near)
            m[2, 3] = -(far + near) / (far - near)
            m[3, 3] = 1.0
            return m
        h = near * math.tan(math.radians(self.view_angle) / 2)
        w = h * aspect
        m = np.zeros((4, 4))
        m[0, 0], m[1, 1] = near / w, near / h
        m[2, 2] = -(far + near) / (far - near)
        m[2, 3] = -2 * far * near / (far - near)
        m[3, 2] = -1.0
        return m

    def camera_light_transform(self) -> np.ndarray:
        """The 4x4 matrix taking VTK camera-light coordinates to world coordinates.

        In that frame the camera sits at (0, 0, 1) looking at the origin with up (0, 1, 0),
        and one unit is the camera distance (VTK's ``GetCameraLightTransformMatrix``).
        """
        scale = np.diag([self.distance, self.distance, self.distance, 1.0])
        shift = np.eye(4)
        shift[2, 3] = -1.0
        return np.linalg.inv(self.view_matrix()) @ scale @ shift

    def _range(self, clipping_range: tuple[float, float] | None) -> tuple[float, float]:
        rng = clipping_range if clipping_range is not None else self.clipping_range
        if rng is None:
            raise ValidationError("this camera has no clipping_range; give one or use Scene.camera")
        return float(rng[0]), float(rng[1])

    # -- framing, as vtkRenderer ---------------------------------------------------
    def reset_clipping_range(self, bounds: Any) -> "Camera":
        """A copy whose clipping range just contains ``bounds``, as VTK's ``ResetCameraClippingRange``.

        Examples
        --------
        >>> import shadekit as sk
        >>> cam = sk.Camera(position=(0, 0, 10)).reset_clipping_range((-1, 1, -1, 1, -1, 1))
        >>> [round(x, 3) for x in cam.clipping_range]
        [7.91, 12.11]
        """
        b = v.finite_array("bounds", bounds, (6,))
        vn = -np.asarray(self.direction_of_projection)
        a = -vn
        d = -float(a @ np.asarray(self.position))
        corners = np.array([[x, y, z] for x in b[0:2] for y in b[2:4] for z in b[4:6]])
        dist = corners @ a + d
        lo = min(float(dist.min()), float(a @ b[[0, 2, 4]] + d))
        hi = max(1e-18, float(dist.max()))
        lo = max(lo, 0.0)
        lo = 0.99 * lo - (hi - lo) * CLIPPING_RANGE_EXPANSION
        hi = 1.01 * hi + (hi - lo) * CLIPPING_RANGE_EXPANSION
        if lo >= hi:
            lo = 0.01 * hi
        lo = max(lo, NEAR_CLIPPING_PLANE_TOLERANCE * hi)
        return replace(self, clipping_range=(lo, hi))

    @classmethod
    def framing(
        cls,
        bounds: Any,
        window_size: tuple[int, int] = (800, 600),
        direction: Any = (-1.0, -1.0, -1.0),
        view_up: Any = (0.0, 0.0, 1.0),
        view_angle: float = 30.0,
        parallel_projection: bool = False,
    ) -> "Camera":
        """A camera that frames ``bounds`` as ``vtkRenderer.ResetCamera`` (and ``Plotter.reset_camera``) does.

        The default direction looks along (-1, -1, -1) with z up: PyVista's default
        isometric view.

        Examples
        --------
        >>> import shadekit as sk
        >>> cam = sk.Camera.framing((-1, 1, -1, 1, -1, 1), direction=(0, 0, -1), view_up=(0, 1, 0))
        >>> cam.focal_point, round(cam.position[2], 4)
        ((0.0, 0.0, 0.0), 6.6921)
        """
        b = v.finite_array("bounds", bounds, (6,))
        dop = np.asarray(v.unit_vector3("direction", direction))
        up = np.asarray(v.unit_vector3("view_up", view_up))
        center = (b[0::2] + b[1::2]) / 2
        radius = float(np.sum((b[1::2] - b[0::2]) ** 2))
        radius = math.sqrt(radius if radius > 0 else 1.0) * 0.5
        angle = math.radians(view_angle)
        aspect = window_size[0] / window_size[1]
        scale = radius
        if aspect < 1.0:
            angle = 2.0 * math.atan(math.tan(angle * 0.5) * aspect)
            scale = scale / aspect
        distance = radius / math.sin(angle * 0.5)
        if abs(float(up @ dop)) > 0.999:
            up = np.array([-up[2], up[0], up[1]])
        cam = cls(
            position=tuple(center - distance * dop),
            focal_point=tuple(center),
            view_up=tuple(up),
            view_angle=view_angle,
            parallel_projection=parallel_projection,
            parallel_scale=scale,
        )
        return cam.reset_clipping_range(b)

    # -- VTK -------------------------------------------------------------------------
    @classmethod
    def from_vtk(cls, cam: Any) -> "Camera":
        """Read a ``vtkCamera`` (or ``pyvista.Camera``), clipping range included.

        Examples
        --------
        >>> import vtk, shadekit as sk
        >>> sk.Camera.from_vtk(vtk.vtkCamera()).position
        (0.0, 0.0, 1.0)
        """
        if cam.GetUseHorizontalViewAngle():
            raise ValidationError("cameras with UseHorizontalViewAngle on are not supported; turn it off")
        return cls(
            position=cam.GetPosition(),
            focal_point=cam.GetFocalPoint(),
            view_up=cam.GetViewUp(),
            view_angle=cam.GetViewAngle(),
            parallel_projection=bool(cam.GetParallelProjection()),
            parallel_scale=cam.GetParallelScale(),
            clipping_range=cam.GetClippingRange(),
        )

    def to_vtk(self) -> Any:
        """A new ``vtkCamera`` with these parameters."""
        import vtk

        cam = vtk.vtkCamera()
        cam.SetPosition(*self.position)
        cam.SetFocalPoint(*self.focal_point)
        cam.SetViewUp(*self.view_up)
        cam.SetViewAngle(self.view_angle)
        cam.SetParallelProjection(self.parallel_projection)
        cam.SetParallelScale(self.parallel_scale)
        if self.clipping_range is not None:
            cam.SetClippingRange(*self.clipping_range)
        return cam
