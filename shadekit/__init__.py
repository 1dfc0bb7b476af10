"""shadekit: the Phong illumination model and flat, Gouraud and Phong shading on PyVista/VTK meshes.

>>> import shadekit as sk
>>> sk.Material(specular=0.5).specular
0.5
"""

import os as _os

# OpenMP threads that spin-wait after each parallel loop (libgomp's default) take the cores from VTK's
# llvmpipe threads in the same process and from other processes: a cross-check ran 1.5-2x slower on
# 2 busy cores. Let them sleep instead; libgomp reads this when it loads (user settings win).
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numba as _numba

if "NUMBA_THREADING_LAYER" not in _os.environ and "NUMBA_THREADING_LAYER_PRIORITY" not in _os.environ:
    # pymeshlab bundles a TBB too old for numba, which then warns on every parallel start;
    # prefer OpenMP (deterministic results do not depend on the layer: each pixel/point is independent).
    _numba.config.THREADING_LAYER_PRIORITY = ["omp", "workqueue", "tbb"]

if "NUMBA_CACHE_DIR" not in _os.environ:
    # numba's on-disk cache goes to the user's cache folder, not into the installed package: files
    # written there at run time outlive `pip uninstall` and turn the leftover folder into a namespace
    # package that shadows a later (editable) install. Set before the compiled modules are imported.
    _cache = _os.path.join(_os.environ.get("XDG_CACHE_HOME") or _os.path.expanduser("~/.cache"), "shadekit", "numba")
    try:
        _os.makedirs(_cache, exist_ok=True)
    except OSError:
        pass  # not writable: numba's own fallbacks apply
    else:
        _numba.config.CACHE_DIR = _cache

from .camera import Camera
from .discontinuity import near_discontinuity
from .colors import colormap_table, direct_rgb, map_scalars, rgb_to_uint8
from .compare import (
    Bar,
    CrossCheckReport,
    DifferenceMetrics,
    Measurement,
    crosscheck,
    measure,
    coverage_agreement,
    difference_map,
    difference_metrics,
    id_agreement,
    silhouette_mask,
    to_levels,
)
from .errors import MeshError, RenderError, ShadekitError, ValidationError
from .lights import (
    AmbientLight,
    AreaLight,
    DirectionalLight,
    Headlight,
    Light,
    PointLight,
    SpotLight,
    light_from_vtk,
)
from .io import DATA_DIR, DEFAULT_SCENE, default_scene, read_mesh, read_scene, scene_from_dict
from .material import Material, PointMaterial
from .normals import WEIGHTINGS, GeometryWarning, cell_normals, point_cloud_normals, point_normals, split_sharp_edges
from .raster import (Fragments, GBuffer, RenderedImage, coverage_count, rasterize, rasterize_reference, render,
                     save_image)
from .reflection import MODELS, Illumination, PackedLights, illuminate, illuminate_reference, pack_lights
from .scene import MeshActor, Scene
from .shading import cell_illumination, point_illumination, shade_cells, shade_points
from .surface import Surface
from .plotter_import import scene_from_plotter
from .vtk_bridge import SHADINGS, VTKGBuffer, VTKPipeline, gl_info, render_vtk, render_vtk_colors, vtk_gbuffer
from . import testing  # noqa: F401  (sk.testing.assert_lighting_matches_vtk without a second import)

__version__ = "0.1.0"

__all__ = [
    "DATA_DIR", "DEFAULT_SCENE", "DifferenceMetrics", "coverage_agreement", "default_scene", "difference_map",
    "difference_metrics", "id_agreement", "read_mesh", "read_scene", "scene_from_dict", "silhouette_mask",
    "to_levels", "Bar", "CrossCheckReport", "Measurement", "crosscheck", "measure",
    "AmbientLight", "AreaLight", "Camera", "DirectionalLight", "GeometryWarning", "Headlight",
    "Illumination", "Light", "MODELS", "Material", "MeshActor", "MeshError", "PackedLights",
    "PointLight", "PointMaterial", "RenderError", "Scene", "ShadekitError", "SpotLight", "Surface",
    "ValidationError", "WEIGHTINGS", "cell_normals", "colormap_table", "direct_rgb", "illuminate",
    "illuminate_reference", "light_from_vtk", "map_scalars", "pack_lights", "point_normals",
    "point_cloud_normals", "split_sharp_edges",
    "cell_illumination", "point_illumination", "shade_cells", "shade_points", "rgb_to_uint8", "near_discontinuity",
    "Fragments", "GBuffer", "RenderedImage", "coverage_count", "rasterize", "rasterize_reference", "render",
    "save_image",
    "SHADINGS", "VTKGBuffer", "VTKPipeline", "gl_info", "render_vtk", "render_vtk_colors", "vtk_gbuffer",
    "scene_from_plotter",
]
