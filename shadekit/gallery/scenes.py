"""The scenes of the gallery's figures, and the maps their panels show.

The default scenes of the figures: the shipped bunny (:func:`shadekit.bunny`) seen from
the front, the bunny on a floor, a unit sphere, and a coarse sphere with a highlight
inside one large triangle. All render at :data:`PANEL_SIZE` on :data:`BACKGROUND` unless
told otherwise.

Examples
--------
>>> from shadekit import gallery
>>> scene = gallery.bunny_scene(window_size=(64, 64))
>>> scene.background == gallery.BACKGROUND, scene.actors[0].material == gallery.BUNNY_MATERIAL
(True, True)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
import pyvista as pv

from .._typing import ArrayLike, WindowSize
from ..camera import Camera
from ..datasets import bunny
from ..lights import AmbientLight, DirectionalLight, Light
from ..material import Material
from ..metrics import difference_map
from ..scene import MeshActor, Scene

#: Default panel size (width, height) in pixels: every render of the gallery has this window size.
PANEL_SIZE = (260, 260)
#: Background of the renders: dark blue-grey, so that unlit surface (black) stands out from it.
BACKGROUND = (0.12, 0.13, 0.16)

#: The bunny's material in the gallery: tan, with a white highlight.
BUNNY_MATERIAL = Material(color=(0.85, 0.7, 0.5), ambient=0.35, diffuse=0.65, specular=0.5, specular_power=30)
#: The bunny's lights in the gallery: ambient, and a white key light from the upper left, in front.
BUNNY_LIGHTS = (AmbientLight(intensity=0.8), DirectionalLight(direction=(0.7, -0.6, -0.8)))


def bunny_scene(
    material: Material = BUNNY_MATERIAL,
    lights: Sequence[Light] | Light = BUNNY_LIGHTS,
    window_size: WindowSize = PANEL_SIZE,
    faces: int | None = None,
) -> Scene:
    """Build the bunny's scene: seen from the front, a little from above, framed as ``Plotter.reset_camera`` frames it.

    Parameters
    ----------
    material, lights
        The bunny's material and the lights.
    window_size : (width, height)
        Pixels.
    faces : int, optional
        Decimate the bunny to about this many triangles (:func:`shadekit.bunny`).

    Returns
    -------
    Scene

    Examples
    --------
    >>> from shadekit import gallery
    >>> gallery.bunny_scene(window_size=(64, 64)).window_size
    (64, 64)
    """
    mesh = bunny(faces)
    camera = Camera.framing(mesh.bounds, window_size, direction=(0.3, -0.35, -1.0), view_up=(0.0, 1.0, 0.0))
    return Scene(mesh, material, lights, camera, window_size, BACKGROUND)


def sphere_scene(
    material: Material,
    lights: Sequence[Light] | Light,
    window_size: WindowSize = PANEL_SIZE,
    resolution: tuple[int, int] = (80, 80),
    parallel_projection: bool = False,
    normals: str = "pymeshlab",
) -> Scene:
    """Build a unit sphere at the origin seen along -z from (0, 0, 4.2) (a camera light's frame is that view).

    Parameters
    ----------
    material, lights
        The sphere's material and the lights.
    window_size : (width, height)
        Pixels.
    resolution : (theta, phi)
        ``pyvista.Sphere``'s resolutions: low values give large triangles.
    parallel_projection : bool
        Project in parallel (the sphere then fills a disc of radius 1 / 1.1 of the half-height).
    normals : {"pymeshlab", "mesh"}
        Estimated point normals, or the sphere's exact ones (``pyvista.Sphere``'s ``Normals``).

    Returns
    -------
    Scene

    Examples
    --------
    >>> import shadekit as sk
    >>> from shadekit import gallery
    >>> scene = gallery.sphere_scene(sk.Material(), sk.Headlight(), (64, 64), resolution=(12, 8))
    >>> scene.actors[0].mesh.n_cells
    144
    """
    mesh = pv.Sphere(radius=1.0, theta_resolution=resolution[0], phi_resolution=resolution[1])
    camera = Camera(
        position=(0.0, 0.0, 4.2),
        focal_point=(0.0, 0.0, 0.0),
        view_up=(0.0, 1.0, 0.0),
        view_angle=36.0,
        parallel_projection=parallel_projection,
        parallel_scale=1.1,
    )
    return Scene(MeshActor(mesh, material, normals=normals), None, lights, camera, window_size, BACKGROUND)


#: Materials of :func:`ground_scene`: a matte grey floor and the tan bunny.
FLOOR_MATERIAL = Material(color=(0.85, 0.85, 0.85), ambient=0.45, diffuse=0.9)
GROUND_BUNNY_MATERIAL = Material(color=(0.85, 0.7, 0.5), ambient=0.7, diffuse=0.8, specular=0.3, specular_power=20)


def ground_scene(lights: Sequence[Light] | Light, window_size: WindowSize = PANEL_SIZE) -> Scene:
    """Build the bunny (mesh 1) on a square floor (mesh 0), seen from the front and above.

    Parameters
    ----------
    lights : Light or sequence of Light
        The lights.
    window_size : (width, height)
        Pixels.

    Returns
    -------
    Scene

    Examples
    --------
    >>> import shadekit as sk
    >>> from shadekit import gallery
    >>> [a.mesh.n_cells for a in gallery.ground_scene(sk.Headlight(), (64, 64)).actors]
    [400, 10000]
    """
    rabbit = bunny()
    x0, x1, y0, _, z0, z1 = rabbit.bounds
    floor = pv.Plane(
        center=((x0 + x1) / 2, y0, (z0 + z1) / 2),
        direction=(0.0, 1.0, 0.0),
        i_size=1.4,
        j_size=1.4,
        i_resolution=20,
        j_resolution=20,
    )
    actors = [MeshActor(floor, FLOOR_MATERIAL), MeshActor(rabbit, GROUND_BUNNY_MATERIAL)]
    # frame the middle of the floor (its corners may leave the picture): the bunny fills more of it
    c, half = np.array(floor.center), 0.42
    bounds = (c[0] - half, c[0] + half, c[1], c[1] + 0.5, c[2] - half, c[2] + half)
    camera = Camera.framing(bounds, window_size, direction=(0.25, -0.75, -1.0), view_up=(0.0, 1.0, 0.0))
    return Scene(actors, None, lights, camera, window_size, BACKGROUND)


#: Material of the shininess sweep: a blue diffuse sphere with a white highlight.
SWEEP_MATERIAL = Material(color=(0.2, 0.35, 0.8), ambient=0.2, diffuse=0.6, specular=0.8)
#: Lights of the sphere figures: ambient and a key light from the upper left, in front.
SPHERE_LIGHTS = (AmbientLight(intensity=0.3), DirectionalLight(direction=(0.45, -0.45, -1.0)))


def highlight_scene(
    window_size: WindowSize = PANEL_SIZE,
    resolution: tuple[int, int] = (12, 8),
    specular_power: float = 60.0,
) -> Scene:
    """Build a coarse sphere whose highlight falls in the middle of one large triangle.

    The directional light is placed so that the mirror direction of the view, about
    the normal at the centroid of the triangle nearest the upper right of the view,
    points at the light: Phong shading puts the highlight there, while the triangle's
    vertices, some 30 degrees of reflection away, see almost none of it.

    Parameters
    ----------
    window_size : (width, height)
        Pixels.
    resolution : (theta, phi)
        As :func:`sphere_scene`: low values give large triangles.
    specular_power : float
        The shininess alpha of the sphere's material (:data:`SWEEP_MATERIAL` otherwise).

    Returns
    -------
    Scene

    Examples
    --------
    >>> from shadekit import gallery
    >>> scene = gallery.highlight_scene((64, 64))
    >>> scene.actors[0].mesh.n_cells
    144
    """
    material = replace(SWEEP_MATERIAL, specular_power=specular_power)
    scene = sphere_scene(material, (), window_size, resolution)
    surf = scene.actors[0].surface()
    target = np.array([0.25, 0.3, 1.0]) / np.linalg.norm([0.25, 0.3, 1.0])
    centre = surf.cell_centers[int(np.argmax(surf.cell_centers @ target / np.linalg.norm(surf.cell_centers, axis=1)))]
    n = centre / np.linalg.norm(centre)
    view = np.asarray(scene.camera.position) - centre
    view /= np.linalg.norm(view)
    to_light = 2.0 * (n @ view) * n - view
    return scene.replace(lights=(AmbientLight(intensity=0.3), DirectionalLight(direction=tuple(-to_light))))


# -- maps of the panels ------------------------------------------------------------------------


def masked_difference(image_a: ArrayLike, image_b: ArrayLike, where: np.ndarray) -> np.ma.MaskedArray:
    """Map the largest channel difference of two images in 8-bit levels, shown only ``where``.

    Parameters
    ----------
    image_a, image_b : array
        ``(H, W, 3)`` images, floats in [0, 1] or uint8 levels (:func:`shadekit.difference_map`).
    where : (H, W) bool array
        The pixels the map shows; the others are masked (grey in a :class:`~shadekit.gallery.Panel`).

    Returns
    -------
    numpy.ma.MaskedArray
        ``(H, W)`` differences in 8-bit levels.

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.gallery.scenes import masked_difference
    >>> a, b = np.zeros((1, 2, 3)), np.full((1, 2, 3), 0.5)
    >>> masked_difference(a, b, np.array([[True, False]])).tolist()
    [[127.5, None]]
    """
    return np.ma.masked_array(difference_map(image_a, image_b), mask=~where)
