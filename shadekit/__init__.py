"""shadekit: the Phong illumination model and flat, Gouraud and Phong shading on PyVista/VTK meshes.

Everything is available flat here (``import shadekit as sk``), grouped as the API reference
(``docs/api.rst``) groups it; the submodules organise the code. Importing shadekit loads
neither VTK's OpenGL renderer (that happens at the first VTK render) nor changes any setting
of the process (see :mod:`shadekit._jit` for numba's).

>>> import shadekit as sk
>>> sk.Material(specular=0.5).specular
0.5
"""

from typing import Any

from . import testing as testing  # sk.testing.assert_lighting_matches_vtk without a second import
from ._jit import set_threads, threads
from .batch import crosscheck_many
from .camera import Camera
from .colors import colormap_table, direct_rgb, map_scalars, rgb_to_uint8
from .crosscheck import crosscheck
from .datasets import DATA_DIR, DEFAULT_SCENE, bunny, default_scene
from .discontinuity import near_discontinuity
from .errors import MeshError, RenderError, ShadekitError, ValidationError
from .io import read_mesh, read_scene, scene_from_dict
from .light_packing import PackedLights, pack_lights
from .lights import AmbientLight, AreaLight, DirectionalLight, Headlight, Light, PointLight, SpotLight, light_from_vtk
from .material import Material, PointMaterial
from .measurement import Measurement, Threshold, measure
from .mesh_actor import MeshActor
from .metrics import (
    DifferenceMetrics,
    coverage_agreement,
    difference_map,
    difference_metrics,
    id_agreement,
    silhouette_mask,
    to_levels,
)
from .normals import WEIGHTINGS, GeometryWarning, cell_normals, point_cloud_normals, point_normals, split_sharp_edges
from .raster import (
    Fragments,
    GBuffer,
    MultisampledImage,
    RenderedImage,
    coverage_count,
    rasterize,
    rasterize_reference,
    render,
    render_multisampled,
    save_image,
)
from .reflection import MODELS, Illumination, illuminate, illuminate_reference
from .report import CrossCheckReport
from .rig import default_lights
from .scene import Scene, scene_from_plotter
from .shading import SHADINGS, cell_illumination, point_illumination, shade_cells, shade_points
from .surface import Surface
from .vtk_bridge import VTKPipeline, gl_info, render_vtk, render_vtk_colors, vtk_gbuffer
from .vtk_pixels import VTKGBuffer

__version__ = "0.1.0"

__all__ = [
    # the scene model
    "Scene", "MeshActor", "Material", "PointMaterial", "Camera",
    # lights
    "Light", "AmbientLight", "DirectionalLight", "Headlight", "PointLight", "SpotLight", "AreaLight",
    "default_lights",
    # the reflection model
    "illuminate", "illuminate_reference", "Illumination", "pack_lights", "PackedLights", "MODELS",
    "near_discontinuity",
    # normals
    "cell_normals", "point_normals", "point_cloud_normals", "split_sharp_edges", "WEIGHTINGS", "GeometryWarning",
    "Surface",
    # shaded meshes
    "shade_cells", "shade_points", "cell_illumination", "point_illumination",
    # colours
    "map_scalars", "colormap_table", "direct_rgb", "rgb_to_uint8",
    # images: shadekit's rasterizer
    "render", "RenderedImage", "render_multisampled", "MultisampledImage", "rasterize", "GBuffer", "Fragments",
    "coverage_count", "rasterize_reference", "save_image", "SHADINGS",
    # VTK
    "render_vtk", "render_vtk_colors", "vtk_gbuffer", "VTKGBuffer", "VTKPipeline", "gl_info",
    # comparing with VTK
    "crosscheck", "crosscheck_many", "CrossCheckReport", "Measurement", "Threshold", "measure", "DifferenceMetrics",
    "difference_metrics", "difference_map", "to_levels", "silhouette_mask", "coverage_agreement", "id_agreement",
    # files
    "read_mesh", "read_scene", "scene_from_dict",
    # shipped data
    "bunny", "default_scene", "DATA_DIR", "DEFAULT_SCENE",
    # threads
    "threads", "set_threads",
    # errors
    "ShadekitError", "ValidationError", "MeshError", "RenderError",
    # deprecated aliases (one release)
    "light_from_vtk", "scene_from_plotter",
]  # fmt: skip


def __getattr__(name: str) -> Any:
    """``sk.Bar``: the deprecated name of :class:`Threshold` (warns when used)."""
    if name == "Bar":
        import warnings

        warnings.warn("shadekit.Bar is deprecated: it is now shadekit.Threshold", DeprecationWarning, stacklevel=2)
        return Threshold
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _get_sg_image_scraper() -> Any:
    """Return sphinx-gallery's scraper for ``"shadekit"`` in ``image_scrapers``: :class:`shadekit.scraper.Scraper`.

    sphinx-gallery resolves a scraper's name by importing that module and calling this.

    Examples
    --------
    >>> import shadekit
    >>> shadekit._get_sg_image_scraper()
    <shadekit.scraper.Scraper check='raster' max_width=400>
    """
    from .scraper import Scraper

    return Scraper()
