"""The camera: VTK's ``vtkCamera`` model (view transform, projection, clipping range, framing)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from . import _validate as v
from ._arrays import unit_rows
from ._typing import ArrayLike, VectorLike, WindowSize
from .errors import ValidationError

#: VTK's ``vtkRenderer`` default for ``ClippingRangeExpansion``.
CLIPPING_RANGE_EXPANSION = 0.5
#: VTK's near-plane tolerance for a depth buffer deeper than 16 bits.
NEAR_CLIPPING_PLANE_TOLERANCE = 0.001
#: The widest ``view_angle`` a ``vtkCamera`` holds (it clamps larger ones to this).
MAX_VIEW_ANGLE = 179.0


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
        Vertical field of view in degrees, in (0, 179] (``vtkCamera`` clamps wider angles to 179).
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
        v.distinct_points("Camera", self.position, self.focal_point)
        if not np.all(np.isfinite(d)):
            raise ValidationError(
                f"Camera position {self.position} and focal_point {self.focal_point} are too far apart for float64"
            )
        d = unit_rows(d[None])[0]
        if abs(float(np.dot(d, self.view_up))) > 0.999:
            raise ValidationError(
                f"Camera view_up {self.view_up} must not be parallel to the view direction {tuple(d)}"
            )
        angle = v.positive("Camera view_angle", self.view_angle)
        if angle > MAX_VIEW_ANGLE:
            raise ValidationError(
                f"Camera view_angle must be in (0, {MAX_VIEW_ANGLE:g}] degrees (vtkCamera clamps wider angles), "
                f"got {v.short(self.view_angle)}"
            )
        set_(self, "view_angle", angle)
        set_(self, "parallel_projection", bool(self.parallel_projection))
        set_(self, "parallel_scale", v.positive("Camera parallel_scale", self.parallel_scale))
        if self.clipping_range is not None:
            near, far = v.finite_array("Camera clipping_range", self.clipping_range, (2,))
            if not 0 < near < far:
                raise ValidationError(
                    f"Camera clipping_range must be (near, far) with 0 < near < far, got {v.short(self.clipping_range)}"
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
        """Compute the 4x4 world-to-view matrix (VTK's ``GetViewTransformMatrix``, a look-at)."""
        forward = np.asarray(self.direction_of_projection)
        right = np.cross(forward, self.view_up)
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = right, up, -forward
        m[:3, 3] = -m[:3, :3] @ np.asarray(self.position)
        return m

    def projection_matrix(self, aspect: float, clipping_range: tuple[float, float] | None = None) -> np.ndarray:
        """Compute the 4x4 view-to-clip matrix (VTK's ``GetProjectionTransformMatrix(aspect, -1, 1)``).

        Parameters
        ----------
        aspect : float
            Width / height of the viewport.
        clipping_range : (near, far), optional
            Overrides the camera's own clipping range (required when that is ``None``).

        Examples
        --------
        >>> import shadekit as sk
        >>> m = sk.Camera(position=(0, 0, 5), clipping_range=(1, 10)).projection_matrix(1.0)
        >>> round(float(m[1, 1]), 4), float(m[3, 2])  # 1 / tan(15 degrees); w = -z
        (3.7321, -1.0)
        """
        aspect = v.positive("aspect", aspect)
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
        """Compute the 4x4 matrix taking VTK camera-light coordinates to world coordinates.

        In that frame the camera sits at (0, 0, 1) looking at the origin with up (0, 1, 0),
        and one unit is the camera distance (VTK's ``GetCameraLightTransformMatrix``).
        """
        scale = np.diag([self.distance, self.distance, self.distance, 1.0])
        shift = np.eye(4)
        shift[2, 3] = -1.0
        return np.linalg.inv(self.view_matrix()) @ scale @ shift

    def _range(self, clipping_range: tuple[float, float] | None) -> tuple[float, float]:
        if clipping_range is not None:
            return replace(self, clipping_range=clipping_range).clipping_range  # type: ignore[return-value]
        if self.clipping_range is None:
            raise ValidationError(
                "this Camera has no clipping_range: pass one, call reset_clipping_range(bounds), or use Scene.camera"
            )
        return self.clipping_range

    # -- framing, as vtkRenderer ---------------------------------------------------
    def reset_clipping_range(self, bounds: ArrayLike) -> Camera:
        """Return a copy whose clipping range just contains ``bounds``, as VTK's ``ResetCameraClippingRange``.

        The steps are VTK's (``vtkRenderer::ResetCameraClippingRange``): the nearest and
        farthest box corner along the view direction; a gap of at least
        ``0.2 tan(view_angle / 2) far`` (``0.1 parallel_scale`` for parallel projection)
        so flat boxes keep some depth; nothing behind the camera; the range widened by
        ``ClippingRangeExpansion`` (0.5); and near at least
        ``NearClippingPlaneTolerance`` (0.001, VTK's value for a depth buffer of more
        than 16 bits) times far.

        Parameters
        ----------
        bounds : (xmin, xmax, ymin, ymax, zmin, zmax)
            The box to contain.

        Examples
        --------
        >>> import shadekit as sk
        >>> cam = sk.Camera(position=(0, 0, 10)).reset_clipping_range((-1, 1, -1, 1, -1, 1))
        >>> [round(x, 3) for x in cam.clipping_range]
        [7.91, 12.655]
        """
        b = v.finite_array("bounds", bounds, (6,))
        if np.any(b[0::2] > b[1::2]):
            raise ValidationError(
                f"bounds must be (xmin, xmax, ymin, ymax, zmin, zmax) with min <= max, got {b.tolist()}"
            )
        a = self.direction_of_projection  # -(view plane normal)
        pos = self.position
        d = -(a[0] * pos[0] + a[1] * pos[1] + a[2] * pos[2])
        near = a[0] * b[0] + a[1] * b[2] + a[2] * b[4] + d
        far = 1e-18
        for z in b[4:6]:
            for y in b[2:4]:
                for x in b[0:2]:
                    dist = a[0] * x + a[1] * y + a[2] * z + d
                    near, far = min(near, dist), max(far, dist)
        if self.parallel_projection:
            min_gap = 0.1 * self.parallel_scale
        else:
            min_gap = 0.2 * math.tan(math.radians(self.view_angle) / 2.0) * far
        if far - near < min_gap:
            min_gap = min_gap - far + near
            far += min_gap / 2.0
            near -= min_gap / 2.0
        near = max(near, 0.0)
        near = 0.99 * near - (far - near) * CLIPPING_RANGE_EXPANSION
        far = 1.01 * far + (far - near) * CLIPPING_RANGE_EXPANSION  # VTK uses the new near here
        if near >= far:
            near = 0.01 * far
        near = max(near, NEAR_CLIPPING_PLANE_TOLERANCE * far)
        return replace(self, clipping_range=(float(near), float(far)))

    @classmethod
    def framing(
        cls,
        bounds: ArrayLike,
        window_size: WindowSize = (800, 600),
        direction: VectorLike = (-1.0, -1.0, -1.0),
        view_up: VectorLike = (0.0, 0.0, 1.0),
        view_angle: float = 30.0,
        parallel_projection: bool = False,
    ) -> Camera:
        """Build a camera that frames ``bounds`` as ``vtkRenderer.ResetCamera`` (and ``Plotter.reset_camera``) does.

        The default direction looks along (-1, -1, -1) with z up: PyVista's default
        isometric view. The camera looks at the centre of the box from the distance at
        which the box's bounding sphere fills the view angle (the horizontal one for a
        portrait window); ``parallel_scale`` is the sphere's radius (divided by the
        aspect for a portrait window); the clipping range is
        :meth:`reset_clipping_range`'s.

        Parameters
        ----------
        bounds : (xmin, xmax, ymin, ymax, zmin, zmax)
            The box to frame.
        window_size : (width, height)
            Pixels; only the aspect matters.
        direction : 3-vector
            Direction of projection, from the camera towards the box.
        view_up : 3-vector
            Up; replaced by ``(-up_z, up_x, up_y)`` when parallel to ``direction``, as VTK does.
        view_angle : float
            Vertical view angle in degrees.
        parallel_projection : bool
            Whether the camera projects in parallel.

        Examples
        --------
        >>> import shadekit as sk
        >>> cam = sk.Camera.framing((-1, 1, -1, 1, -1, 1), direction=(0, 0, -1), view_up=(0, 1, 0))
        >>> cam.focal_point, round(cam.position[2], 4)
        ((0.0, 0.0, 0.0), 6.6921)
        """
        b = v.finite_array("bounds", bounds, (6,))
        width, height = v.window_size("window_size", window_size)
        dop = np.asarray(v.unit_vector3("direction", direction))
        up = np.asarray(v.unit_vector3("view_up", view_up))
        center = (b[0::2] + b[1::2]) / 2
        radius = float(np.sum((b[1::2] - b[0::2]) ** 2))
        radius = math.sqrt(radius if radius > 0 else 1.0) * 0.5
        angle = math.radians(view_angle)
        aspect = width / height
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
    def from_vtk(cls, cam: Any) -> Camera:
        """Read a ``vtkCamera`` (or ``pyvista.Camera``), clipping range included.

        Examples
        --------
        >>> import vtk, shadekit as sk
        >>> sk.Camera.from_vtk(vtk.vtkCamera()).position
        (0.0, 0.0, 1.0)
        """
        from vtkmodules.vtkRenderingCore import vtkCamera

        if not isinstance(cam, vtkCamera):
            raise ValidationError(f"Camera.from_vtk needs a vtkCamera or pyvista.Camera, got {type(cam).__name__}")
        unsupported = {
            "UseHorizontalViewAngle on": cam.GetUseHorizontalViewAngle(),
            "UseOffAxisProjection on": cam.GetUseOffAxisProjection(),
            f"WindowCenter {cam.GetWindowCenter()}": tuple(cam.GetWindowCenter()) != (0.0, 0.0),
            f"ViewShear {cam.GetViewShear()}": tuple(cam.GetViewShear()) != (0.0, 0.0, 1.0),
            "a ModelTransformMatrix": not cam.GetModelTransformMatrix().IsIdentity(),
        }
        found = [what for what, on in unsupported.items() if on]
        if found:
            raise ValidationError(
                f"Camera.from_vtk reads plain vtkCameras; this one has {', '.join(found)}, which shadekit does not model"
            )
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
        """Build a new ``vtkCamera`` with these parameters.

        Examples
        --------
        >>> import shadekit as sk
        >>> sk.Camera(position=(0, 0, 5)).to_vtk().GetPosition()
        (0.0, 0.0, 5.0)
        """
        # vtkmodules, not ``vtk`` (which loads every VTK module: over a second); vtkRenderingOpenGL2
        # registers VTK's OpenGL classes, so that vtkCamera() is the class VTK renders with
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
        from vtkmodules.vtkRenderingCore import vtkCamera

        cam = vtkCamera()
        cam.SetPosition(*self.position)
        cam.SetFocalPoint(*self.focal_point)
        cam.SetViewUp(*self.view_up)
        cam.SetViewAngle(self.view_angle)
        cam.SetParallelProjection(self.parallel_projection)
        cam.SetParallelScale(self.parallel_scale)
        if self.clipping_range is not None:
            cam.SetClippingRange(*self.clipping_range)
        return cam
