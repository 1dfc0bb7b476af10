"""
Flat, Gouraud and Phong shading
===============================

Given the lights and materials, how is the colour of a point inside a triangle found?

* **flat** shading (per polygon): one intensity per polygon, from its normal;
* **Gouraud** shading (per vertex): the model at the vertices, with vertex normals, and
  the intensities linearly interpolated over the triangle (perspective-correct, as
  OpenGL interpolates vertex colours);
* **Phong** shading (per pixel): the normals interpolated instead, renormalised, and the
  model evaluated at every pixel with its own normal.

The bunny is decimated to 1,500 triangles here so that its polygons show.
"""

import numpy as np

from shadekit import gallery

# %%
scene = gallery.bunny_scene(faces=1500)
fig = gallery.shading_comparison(scene, show=True)

# %%
# Flat shading shows one colour per visible polygon; the others vary inside them.
for panel in fig.panels:
    image = panel.image
    cells = image.gbuffer.cell[image.gbuffer.mask]
    colours = np.unique(np.asarray(image)[image.gbuffer.mask].round(6), axis=0).shape[0]
    print(f"{panel.label:8s} {np.unique(cells).size} polygons visible, {colours} colours")

fig.show()  # run as a script, it also writes the figure next to the script
