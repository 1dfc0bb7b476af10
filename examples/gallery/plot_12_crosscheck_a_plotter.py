"""
Cross-checking a PyVista plotter in your own gallery
====================================================

This example is an ordinary PyVista script: it builds a plotter and leaves it open.
shadekit's sphinx-gallery scraper (:mod:`shadekit.scraper`) then cross-checks it
(:func:`shadekit.crosscheck` on the plotter's meshes, lights and camera) and embeds the
first figure below: VTK | shadekit | the difference heat map, with the numbers of every
check under it, for the shading the plotter uses (here ``smooth_shading=True``, so
``"phong"``). PyVista's own scraper embeds the second, the plotter's picture. The two
lines of ``conf.py`` that do it::

    os.environ["PYVISTA_BUILDING_GALLERY"] = "true"  # before importing pyvista
    sphinx_gallery_conf["image_scrapers"] = ("shadekit", "pyvista")

shadekit's scraper comes first: PyVista's closes the plotters.
"""

import pyvista as pv

import shadekit as sk

# %%
# The bunny under a warm key light and a cool fill light, smooth shaded, with a highlight.
pl = pv.Plotter(window_size=(400, 300))
pl.background_color = (0.12, 0.12, 0.14)
pl.add_mesh(
    sk.bunny(), color=(0.85, 0.7, 0.5), ambient=0.15, diffuse=0.75, specular=0.5, specular_power=25, smooth_shading=True
)
pl.remove_all_lights()
key = pv.Light(position=(1, 1, 1), color=(1.0, 0.95, 0.85), light_type="scene light")
fill = pv.Light(position=(-1, 0.2, 0.5), color=(0.35, 0.4, 0.55), intensity=0.6, light_type="scene light")
pl.add_light(key)
pl.add_light(fill)
pl.camera_position = "xy"
pl.camera.azimuth = 20
# sphinx_gallery_thumbnail_number = 2

# %%
# Run as a script (outside a docs build), the example shows the figure the scraper embeds.
if not pv.BUILDING_GALLERY:
    # run as a script: the same comparison figure, written next to this file (as the scraper writes it)
    from pathlib import Path

    from shadekit.scraper import comparison_png, plotter_shadings

    report = sk.crosscheck(pl, shadings=plotter_shadings(pl), source="scene")  # the scraper's check
    print(report.table())
    figure = Path(__file__).with_suffix(".png")
    figure.write_bytes(comparison_png(report))
    print(f"wrote {figure}")
    pl.close()
