"""
Three renders of one bunny: the lecture, shadekit's model of VTK, and VTK
=========================================================================

VTK's OpenGL shader is a Phong model with a few departures from the lecture (listed on
the page "VTK's lighting vs the lecture: every departure, measured"). shadekit has both:
``model="phong"``, the lecture, and ``model="vtk"``, an exact model of VTK 9.7's shader. Here the bunny is lit by a
single headlight, where VTK takes a shortcut: its specular term is
:math:`(n_z)^\\alpha`, with :math:`n_z` the normal's component towards the viewer,
instead of :math:`(\\mathbf{r}\\cdot\\mathbf{v})^\\alpha`, so its highlights are broader.

Top: shadekit's rasterizer with each model, and VTK's own offscreen render. Bottom: how
far each shadekit image is from VTK's, in 8-bit levels, on the pixels where both show
the same cell of the mesh, and the pixel categories of that comparison.
"""

import shadekit as sk
from shadekit import gallery

# %%
scene = gallery.bunny_scene(
    material=sk.Material(color=(0.85, 0.7, 0.5), ambient=0.2, diffuse=0.7, specular=0.6, specular_power=20),
    lights=[sk.AmbientLight(intensity=1.0), sk.Headlight()],
)
fig = gallery.vtk_vs_textbook(scene, shading="phong", show=True)

# %%
# The numbers behind the difference maps.
for label in ("|lecture - VTK|", "|vtk model - VTK|"):
    print(f"{label:18s} {fig[label].note}")
print("OpenGL:", sk.gl_info()["renderer"])

fig.show()  # run as a script, it also writes the figure next to the script
