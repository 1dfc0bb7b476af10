"""
The lecture's Gouraud shading and VTK's
=======================================

VTK's "Gouraud" interpolation is not the lecture's Gouraud shading: VTK 9.7 lights
every fragment with the interpolated normal, so it keeps the highlight that Gouraud
shading loses (its Gouraud and Phong renders are identical). The lecture's Gouraud
shading *can* be done by VTK: give it the vertex intensities as colours and turn its
lighting off, and its rasterizer interpolates them (:func:`shadekit.render_vtk_colors`).

From left to right: shadekit's Gouraud render, VTK interpolating shadekit's vertex
colours (within one 8-bit level of it), VTK's lit "Gouraud", and how far that is from
the lecture's. All use ``model="vtk"``, so only the interpolation differs.
"""

from shadekit import gallery

# %%
fig = gallery.vtk_gouraud(gallery.highlight_scene(), show=True)

# %%
for panel in fig.panels:
    print(f"{panel.label:28s} {panel.note}")

fig.show()  # run as a script, it also writes the figure next to the script
