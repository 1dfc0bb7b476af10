"""
Ambient, diffuse and specular reflection
========================================

The Phong reflection model sums three terms at every surface point:

* ambient, :math:`I_a = k_a L_a`: the same everywhere, so ambient light alone "looks like
  a silhouette";
* diffuse (Lambertian), :math:`I_d = k_d\\,(\\mathbf{l}\\cdot\\mathbf{n})\\,L_d`: dull
  surfaces reflect equally in all directions, dimmer as the light's angle to the normal
  grows;
* specular, :math:`I_s = k_s\\,(\\mathbf{r}\\cdot\\mathbf{v})^\\alpha L_s`: shiny surfaces
  reflect around the mirror direction :math:`\\mathbf{r}`, seen where it points at the eye.

Each panel is a real render with the other two coefficients set to zero; the last is
the full material: "Ambient + Diffuse + Specular = Phong Reflection".
"""

import numpy as np

import shadekit as sk
from shadekit import gallery

# %%
# The scene: the bunny (tan, ``ambient=0.35``, ``diffuse=0.65``, ``specular=0.5``,
# ``specular_power=30``) under an ambient light of intensity 0.8 and one directional light.
scene = gallery.bunny_scene(
    material=sk.Material(color=(0.85, 0.7, 0.5), ambient=0.35, diffuse=0.65, specular=0.5, specular_power=30),
    lights=[sk.AmbientLight(intensity=0.8), sk.DirectionalLight(direction=(0.7, -0.6, -0.8))],
)
fig = gallery.reflection_terms(scene, show=True)

# %%
# The terms add up: where nothing overflows, the three images sum to the total exactly.
ambient, diffuse, specular, total = (np.asarray(p.image) for p in fig.panels)
covered = fig["total"].image.gbuffer.mask
print("ambient colours on the bunny:", np.unique(ambient[covered].round(6), axis=0))  # k_a L_a color
fine = covered & (total < 1).all(axis=2)
print("largest |I_a + I_d + I_s - I| where I < 1:", np.abs(ambient + diffuse + specular - total)[fine].max())

fig.show()  # run as a script, it also writes the figure next to the script
