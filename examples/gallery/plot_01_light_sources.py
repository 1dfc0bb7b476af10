"""
Light sources
=============

The lecture lists four kinds of light:

* **point**: all light comes from one point, so its rays meet a plane at angles that
  vary from place to place;
* **directional** (parallel): all rays are parallel, a point source at infinity, so
  they meet a plane at one angle everywhere;
* **area** (distributed): light from a rectangle, "in between the point and parallel
  sources"; shadekit evaluates it as a grid of point lights whose intensities sum to
  the light's (:meth:`shadekit.AreaLight.sample`);
* **ambient**: background light from all directions: every point receives the same.

Below, the scanned bunny on a matte floor under each light alone, with Phong shading.
shadekit's model is *local*: nothing casts a shadow.
"""

import numpy as np

import shadekit as sk
from shadekit import gallery

# %%
# The four lights. The point light and the area light sit at the same place, in front of
# the bunny and to its left; the area light is a 0.7 x 0.7 square of 6 x 6 samples.
scene = gallery.ground_scene(lights=())
x0, _, y0, _, z0, z1 = scene.actors[1].mesh.bounds
above = (x0 + 0.05, y0 + 0.45, (z0 + z1) / 2 + 0.3)
lights = {
    "point": [sk.PointLight(position=above)],
    "directional": [sk.DirectionalLight(direction=(0.35, -1.0, -0.45))],
    "area": [sk.AreaLight(center=above, edge1=(0.7, 0, 0), edge2=(0, 0, 0.7), samples=(6, 6))],
    "ambient": [sk.AmbientLight(intensity=1.0)],
}
fig = gallery.light_types(lights, show=True)

# %%
# The floor in numbers: the directional light gives it one intensity, the point light a
# range, and the area light (same total intensity) a lower, wider peak. Ambient light
# alone leaves one colour per mesh: a silhouette.
for label in lights:
    image = fig[label].image
    floor = np.asarray(image)[image.gbuffer.actor == 0].max(axis=1)
    print(f"{label:12s} floor intensity {floor.min():.3f} .. {floor.max():.3f}")

fig.show()  # run as a script, it also writes the figure next to the script
