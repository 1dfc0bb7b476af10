"""Sphinx configuration of shadekit's documentation: the theory, the gallery and the API reference.

Build (from the repository root)::

    pip install -r docs/requirements.txt .
    sphinx-build -b html docs docs/_build/html

The gallery (``examples/gallery/plot_*.py``) is run by sphinx-gallery during the build,
headless: shadekit renders with its own rasterizer, and the VTK examples offscreen. For
each PyVista plotter an example leaves open, shadekit's own scraper (:mod:`shadekit.scraper`)
embeds its cross-check against VTK, before PyVista's scraper embeds (and closes) the plotter.
"""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")
os.environ.setdefault("PYVISTA_BUILDING_GALLERY", "true")  # PyVista's scraper asks for it (parallel workers too)

import shadekit

project = "shadekit"
author = "the shadekit authors"
copyright = "the shadekit authors; Stanford bunny: Stanford Computer Graphics Laboratory"
version = release = shadekit.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "auto_examples/*.ipynb", "auto_examples/*.py", "auto_examples/*.zip"]

# numpydoc-style docstrings, read by napoleon
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_typehints_description_target = "documented"

# Markdown pages (theory.md, vtk_departures.md)
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3

sphinx_gallery_conf = {
    "examples_dirs": "../examples/gallery",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "image_scrapers": ("matplotlib", "shadekit", "pyvista"),  # shadekit's before PyVista's, which closes plotters
    "reset_modules": ("matplotlib",),
    "download_all_examples": False,
    "write_computation_times": False,
    "remove_config_comments": True,
}

html_theme = "alabaster"
html_title = f"shadekit {release}"
html_theme_options = {
    "description": "Phong illumination and flat, Gouraud and Phong shading on PyVista/VTK meshes",
    "page_width": "1180px",
    "sidebar_width": "220px",
}
