"""shadekit's sphinx-gallery scraper: called as sphinx-gallery calls it, and in a real Sphinx build.

The tests that need sphinx-gallery (or Sphinx) skip, saying so, where the docs requirements
(``docs/requirements.txt``) are not installed; ``.ci/run`` installs them, so CI runs them all.
"""

from __future__ import annotations

import re
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv
from PIL import Image

import shadekit as sk
from shadekit.scraper import Scraper, comparison_png, plotter_shadings

ROOT = Path(__file__).resolve().parents[1]


def _plotter(**mesh_kwargs) -> pv.Plotter:
    pl = pv.Plotter(off_screen=True, window_size=(96, 72))
    pl.add_mesh(pv.Sphere(), color="tan", specular=0.5, specular_power=20, **mesh_kwargs)
    return pl


def _varies(path: Path, colours: int = 50) -> bool:
    """Whether a PNG is a picture: more than ``colours`` distinct colours, not one flat fill."""
    pixels = np.asarray(Image.open(path).convert("RGB")).reshape(-1, 3)
    return len(np.unique(pixels, axis=0)) > colours and pixels.std() > 10


@pytest.fixture(autouse=True)
def _no_plotter_left_open():
    """The scraper takes every open plotter: close those other tests of this process left open."""
    pv.close_all()


@pytest.fixture
def sphinx_gallery():
    return pytest.importorskip(
        "sphinx_gallery.scrapers",
        reason="the docs requirements (docs/requirements.txt) are not installed: pip install -r docs/requirements.txt",
    )


def _call(scraper, tmp_path, scrapers, sg):
    """Call ``scraper`` as sphinx-gallery's save_figures does, after a block of example plot_a.py."""
    images = tmp_path / "images"
    images.mkdir(exist_ok=True)
    block_vars = {"image_path_iterator": sg.ImagePathIterator(images / "sphx_glr_plot_a_{0:03}.png")}
    gallery_conf = {"src_dir": str(tmp_path), "image_scrapers": scrapers}
    return scraper(None, block_vars, gallery_conf), block_vars["image_path_iterator"].paths


def test_plotter_shadings_follow_the_actors_interpolation():
    pl = _plotter(smooth_shading=True)
    assert plotter_shadings(pl) == ("phong",)
    pl.add_mesh(pv.Cube(center=(2, 0, 0)))
    assert plotter_shadings(pl) == ("flat", "phong")
    pl.close()


def test_the_figure_shows_vtk_shadekit_and_the_heat_map_per_shading(tmp_path):
    report = sk.crosscheck(sk.default_scene(window_size=(80, 60)), shadings=("flat", "phong"))
    path = tmp_path / "figure.png"
    path.write_bytes(comparison_png(report))
    image = Image.open(path)
    assert image.width >= 3 * 80 and image.height > 2 * (60 + 40)  # three panels wide, two shadings high
    assert _varies(path)
    with pytest.raises(sk.ValidationError, match="check must be one of"):
        comparison_png(report, "lit_gouraud")


def test_the_scraper_writes_the_figure_and_leaves_the_plotter_to_pyvista(tmp_path, sphinx_gallery):
    pl = _plotter(smooth_shading=True)
    rst, paths = _call(Scraper(), tmp_path, ("shadekit", "pyvista"), sphinx_gallery)
    assert len(paths) == 1 and _varies(Path(paths[0]))
    assert ".. image-sg:: /images/sphx_glr_plot_a_001.png" in rst
    assert ".. list-table:: shadekit vs VTK at 96x72 px: every threshold passed" in rst
    assert "   * - phong\n     - raster\n     - 0." in rst  # the numbers under the figure, check by check
    assert not pl._closed  # PyVista's scraper, next in the tuple, screenshots and closes it
    pl.close()


def test_the_scraper_alone_closes_the_plotters(tmp_path, sphinx_gallery):
    pl = _plotter()
    rst, paths = _call(Scraper(max_width=64), tmp_path, [Scraper(max_width=64)], sphinx_gallery)
    assert len(paths) == 1 and "shadekit vs VTK at 64x48 px: every" in rst and "* - flat" in rst
    assert pl._closed
    assert _call(Scraper(), tmp_path, ("shadekit",), sphinx_gallery) == ("", [])  # nothing open any more


def test_after_pyvistas_scraper_it_says_to_swap_them(tmp_path, sphinx_gallery):
    pl = _plotter()
    with pytest.raises(sk.ValidationError, match=r'must come before PyVista.*\("shadekit", "pyvista"\)'):
        _call(Scraper(), tmp_path, ("pyvista", "shadekit"), sphinx_gallery)
    pl.close()


def test_what_a_scene_leaves_out_gets_a_note(tmp_path, sphinx_gallery):
    pl = _plotter(show_edges=True)
    rst, paths = _call(Scraper(), tmp_path, ("shadekit", "pyvista"), sphinx_gallery)
    assert len(paths) == 1 and ".. note::" in rst and "left these out" in rst and "show\\_edges=True" in rst
    pl.close()


def test_a_plotter_it_cannot_represent_gets_a_note(tmp_path, sphinx_gallery):
    pl = pv.Plotter(off_screen=True, window_size=(80, 60))
    pl.add_mesh(pv.Sphere(), opacity=0.5)
    rst, paths = _call(Scraper(), tmp_path, ("shadekit", "pyvista"), sphinx_gallery)
    assert paths == [] and ".. note::" in rst and "opacity 0.5" in rst
    pl.close()


def test_the_name_shadekit_is_the_scraper(sphinx_gallery):
    from sphinx_gallery.gen_rst import _get_callables  # how sphinx-gallery resolves image_scrapers

    scrapers = _get_callables({"image_scrapers": ("shadekit", "pyvista")}, "image_scrapers")
    assert isinstance(scrapers[0], Scraper)


def test_bad_options_are_refused():
    with pytest.raises(sk.ValidationError, match="check must be"):
        Scraper(check="nope")
    with pytest.raises(sk.ValidationError, match="max_width must be an integer >= 16"):
        Scraper(max_width=3)


_EXAMPLE = '''\
"""
A sphere and a cube
===================

One plotter, left open for the scrapers.
"""

import pyvista as pv

pl = pv.Plotter(window_size=(120, 90))
pl.add_mesh(pv.Sphere(), color="tan", specular=0.5, smooth_shading=True)
pl.add_mesh(pv.Cube(center=(1.2, 0, 0), x_length=0.6, y_length=0.6, z_length=0.6), color="steelblue")
'''


_SECOND = '''\
"""
A flat cube
===========

A second example, so that the parallel build scrapes in two processes.
"""

import pyvista as pv

pl = pv.Plotter(window_size=(100, 80))
pl.add_mesh(pv.Cube(), color="olive", specular=0.3)
'''


def _project(tmp_path: Path, scrapers: str, parallel: int = 1) -> Path:
    src = tmp_path / "src"
    (src / "examples").mkdir(parents=True)
    (src / "conf.py").write_text(
        textwrap.dedent(f"""\
        import os
        os.environ["PYVISTA_OFF_SCREEN"] = "true"  # in the parallel build's workers too
        os.environ["PYVISTA_BUILDING_GALLERY"] = "true"
        project = "scraped"
        extensions = ["sphinx_gallery.gen_gallery"]
        exclude_patterns = ["_build", "examples"]
        sphinx_gallery_conf = {{"examples_dirs": "examples", "gallery_dirs": "auto_examples",
                               "image_scrapers": {scrapers}, "download_all_examples": False,
                               "write_computation_times": False, "parallel": {parallel}}}
        """)
    )
    (src / "index.rst").write_text("Scraped\n=======\n\n.. toctree::\n\n   auto_examples/index\n")
    (src / "examples" / "README.rst").write_text("Examples\n========\n")
    (src / "examples" / "plot_sphere.py").write_text(_EXAMPLE)
    (src / "examples" / "plot_cube.py").write_text(_SECOND)
    return src


def _build(src: Path, out: Path) -> subprocess.CompletedProcess:
    for module in ("sphinx_gallery", "joblib"):
        pytest.importorskip(
            module,
            reason="the docs requirements (docs/requirements.txt) are not installed: "
            "pip install -r docs/requirements.txt",
        )
    return subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "-q", "-b", "html", str(src), str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )


@pytest.mark.slow
def test_a_sphinx_build_embeds_the_comparison_and_pyvistas_picture(tmp_path):
    """In sphinx-gallery's parallel build (two worker processes), with warnings as errors."""
    src, out = _project(tmp_path, '("shadekit", "pyvista")', parallel=2), tmp_path / "html"
    done = _build(src, out)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    pages = {name: (out / "auto_examples" / f"{name}.html").read_text() for name in ("plot_sphere", "plot_cube")}
    sphere, cube = pages["plot_sphere"], pages["plot_cube"]
    assert "shadekit vs VTK at 120x90 px (each shading renders every mesh): every threshold passed" in sphere
    assert re.search(r"<td><p>phong</p></td>\s*<td><p>raster</p></td>", sphere)  # the numbers
    assert "shadekit vs VTK at 100x80 px: every threshold passed" in cube
    for name, html in pages.items():
        images = re.findall(r'<img[^>]+src="([^"]+\.png)"', html)
        # shadekit's comparison, then PyVista's own picture, named per example and figure
        assert [Path(i).name for i in images] == [f"sphx_glr_{name}_001.png", f"sphx_glr_{name}_002.png"]
        shadekit_png, pyvista_png = ((out / "auto_examples" / i).resolve() for i in images)
        assert _varies(shadekit_png) and _varies(pyvista_png, colours=3)  # a flat cube has few colours
        assert Image.open(shadekit_png).width > 3 * Image.open(pyvista_png).width  # VTK | shadekit | heat map


@pytest.mark.slow
def test_a_sphinx_build_with_pyvista_first_fails_saying_why(tmp_path):
    done = _build(_project(tmp_path, '("pyvista", "shadekit")'), tmp_path / "html")
    assert done.returncode != 0
    assert "shadekit's scraper must come before PyVista's" in done.stdout + done.stderr


@pytest.mark.slow
def test_the_plotter_example_run_as_a_script_writes_its_comparison_figure(tmp_path):
    """``python plot_12_crosscheck_a_plotter.py`` outside sphinx-gallery writes the scraper's figure next to it."""
    import os
    import shutil

    source = Path(__file__).parents[1] / "examples" / "gallery" / "plot_12_crosscheck_a_plotter.py"
    script = tmp_path / source.name
    shutil.copy(source, script)
    env = {k: v for k, v in os.environ.items() if k != "PYVISTA_BUILDING_GALLERY"}
    done = subprocess.run(
        [sys.executable, script.name], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr[-2000:]
    with Image.open(script.with_suffix(".png")) as im:
        pixels = np.asarray(im.convert("RGB")).reshape(-1, 3)
    assert len(np.unique(pixels, axis=0)) > 100  # VTK | shadekit | heat map, not a blank image
