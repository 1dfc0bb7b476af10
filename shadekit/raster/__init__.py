"""shadekit's own software rasterizer: OpenGL's (Mesa llvmpipe's) coverage, depth and interpolation.

:func:`rasterize` gives a :class:`GBuffer` (visibility and per-pixel attributes);
:func:`render` shades it flat, Gouraud or Phong into an image (multisampled as
llvmpipe's anti-aliasing with ``multisamples=``, :func:`render_multisampled`); :func:`save_image`
writes PNG files; :func:`rasterize_reference` is a slow rasterizer to read, equal to
:func:`rasterize` bit for bit.
"""

from ..shading import SHADINGS
from .fragments import Fragments
from .gbuffer import GBuffer, coverage_count, rasterize
from .image import save_image
from .multisample import MultisampledImage, render, render_multisampled
from .reference import rasterize_reference
from .shaders import RenderedImage, shade

__all__ = [
    "SHADINGS",
    "Fragments",
    "GBuffer",
    "MultisampledImage",
    "RenderedImage",
    "coverage_count",
    "rasterize",
    "rasterize_reference",
    "render",
    "render_multisampled",
    "save_image",
    "shade",
]
