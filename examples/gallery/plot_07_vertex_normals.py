"""
Normal per vertex
=================

Gouraud and Phong shading need a normal at every vertex. "If a polyhedron is an
approximation of a smooth surface, assign to each vertex the normal of the original
surface at that point; if the surface is not available, use an estimated normal (e.g.
the average of the neighbouring faces)."

Top: a coarse sphere, flat-shaded with its polygon normals, then Phong-shaded with the
sphere's exact normals and with two estimates (pymeshlab's ``"average"`` of the faces,
and faces weighted by their angle at the vertex). Bottom: a triangulated cube with each
of :func:`shadekit.point_normals`'s weightings. A cube approximates no smooth surface,
and where a corner has two triangles on one face and one on another, the plain average
and the area weighting lean its normal to one side.
"""

import pyvista as pv

import shadekit as sk
from shadekit import gallery

# %%
fig = gallery.normals_comparison(show=True)

# %%
# The corner normal at (0.5, -0.5, 0.5) under each weighting. By hand, the average of its
# faces' normals is (2 (1, 0, 0) + (0, -1, 0) + 2 (0, 0, 1)) / 3 = (0.67, -0.33, 0.67).
cube = pv.Cube(clean=True).triangulate()
corner = 7
print("corner", cube.points[corner])
for weighting in sk.WEIGHTINGS:
    print(f"{weighting:8s}", sk.point_normals(cube, weighting=weighting)[corner].round(3))

fig.show()  # run as a script, it also writes the figure next to the script
