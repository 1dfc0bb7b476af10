"""
Gouraud vs Phong: the lost highlight
====================================

"Can Gouraud shading support specular lighting?" Only where a vertex sees the highlight.
Gouraud shading evaluates the model at the vertices and interpolates the intensities,
so a highlight that falls inside a large triangle, far from its vertices, is lost.
Phong shading interpolates the normal and evaluates the model at every pixel: the
highlight stays.

The coarse sphere has 144 triangles; the light is placed so that the mirror direction
of the view about the normal at the centre of one large triangle points at it
(:func:`shadekit.gallery.highlight_scene`).
"""

import numpy as np

from shadekit import gallery

# %%
scene = gallery.highlight_scene(resolution=(12, 8), specular_power=60)
fig = gallery.gouraud_highlight(scene, show=True)

# %%
# The brightest pixel of each.
for label in ("Gouraud", "Phong"):
    image = np.asarray(fig[label].image)
    print(f"{label:8s} peak {image.max():.3f}, brightest white (min of R, G, B) {image.min(axis=2).max():.3f}")

fig.show()  # run as a script, it also writes the figure next to the script
