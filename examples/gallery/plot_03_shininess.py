"""
Shininess: the specular exponent
================================

Most surfaces are not ideal mirrors: they also reflect in the vicinity of the mirror
direction :math:`\\mathbf{r}`. Phong approximates the fall-off by
:math:`\\cos^\\alpha\\varphi = (\\mathbf{r}\\cdot\\mathbf{v})^\\alpha`, "no physical basis,
but looks good". The exponent :math:`\\alpha` (``Material(specular_power=...)``, VTK's
and PyVista's name) controls how fast it decays: the larger, the smaller and sharper
the highlight.
"""

from shadekit import gallery

# %%
# One blue sphere, four exponents. The last panel plots the decay factor itself.
fig = gallery.specular_power_sweep(powers=(4, 16, 64, 256), show=True)

# %%
# The highlight's size: pixels brighter than 0.5 in all of R, G and B.
for panel in fig.panels[:-1]:
    print(f"{panel.label:12s} {panel.note}")

fig.show()  # run as a script, it also writes the figure next to the script
