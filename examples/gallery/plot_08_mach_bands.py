"""
Mach bands of flat shading
==========================

Flat shading "looks non-smooth (worsened by the Mach band effect)". Each facet of a
coarse cylinder is one uniform intensity, so the intensity along a row is a staircase
(the row marked in red, plotted on the right); at every step the eye sees a bright band
on the bright side and a dark band on the dark side that are not in the image.
Gouraud shading of the same facets is continuous; only its slope breaks at the edges.
"""

from shadekit import gallery

# %%
fig = gallery.mach_bands(resolution=14, show=True)

# %%
# The staircase, step by step (mean of R, G and B along the marked row).
_, columns, values = fig["intensity along the row"].curves[0]
steps = [(int(columns[0]), round(float(values[0]), 3))]
for col, value in zip(columns[1:], values[1:]):
    if round(float(value), 3) != steps[-1][1]:
        steps.append((int(col), round(float(value), 3)))
print("flat: (first column, intensity) of each step:", steps)

fig.show()  # run as a script, it also writes the figure next to the script
