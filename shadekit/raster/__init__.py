"""shadekit's own software rasterizer: OpenGL's (Mesa llvmpipe's) coverage, depth and interpolation.

:func:`rasterize` gives a :class:`GBuffer` (visibility and per-pixel attributes);
:func:`render` shades it flat, Gouraud or Phong into an image; :func:`save_image`
writes PNG files.
"""

from ..shading import SHADINGS
from .fragments import Fragments
from .gbuffer import GBuffer, coverage_count, rasterize
from .image import save_image
from .shaders import RenderedImage, render, shade

__all__ = ["Fragments", "GBuffer", "RenderedImage", "SHADINGS", "coverage_count", "rasterize", "render",
           "save_image", "shade"]
