"""shadekit.gallery: every figure of FIGURES is written, the example scripts run, and the names users call stay."""

from __future__ import annotations

import os
import runpy
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from PIL import Image

import shadekit as sk
from shadekit import gallery

#: The examples of the teaching figures (the plotter example for the scraper is tested in tests/test_scraper.py).
PLOTTER_EXAMPLE = "plot_12_crosscheck_a_plotter"
EXAMPLES = sorted(
    p for p in (Path(__file__).parents[2] / "examples" / "gallery").glob("plot_*.py") if p.stem != PLOTTER_EXAMPLE
)

#: The public names of ``shadekit/gallery.py`` before it became a package: users call them, they stay.
OLD_NAMES = (
    "BACKGROUND",
    "BUNNY_LIGHTS",
    "BUNNY_MATERIAL",
    "FIGURES",
    "FLOOR_MATERIAL",
    "GROUND_BUNNY_MATERIAL",
    "GalleryFigure",
    "HEADLIGHT_MATERIAL",
    "OVERFLOW_LIGHTS",
    "OVERFLOW_MATERIAL",
    "PANEL_SIZE",
    "Panel",
    "RGB_MATERIALS",
    "SPHERE_LIGHTS",
    "SWEEP_MATERIAL",
    "VTK_FIGURES",
    "build_all",
    "bunny",
    "bunny_scene",
    "compose",
    "gouraud_highlight",
    "ground_scene",
    "highlight_scene",
    "light_types",
    "mach_bands",
    "normals_comparison",
    "overflow",
    "reflection_terms",
    "rgb_coefficients",
    "shading_comparison",
    "specular_power_sweep",
    "sphere_scene",
    "vtk_gouraud",
    "vtk_vs_textbook",
)


def test_the_old_modules_names_stay():
    assert [name for name in OLD_NAMES if not hasattr(gallery, name)] == []
    assert sorted(gallery.__all__) == sorted((*OLD_NAMES, "figure_grid", "INDEX", "caption", "write_index"))
    assert gallery.bunny is sk.bunny


def test_figures_are_in_the_lecture_order_and_in_their_family_module():
    assert list(gallery.FIGURES)[:5] == [
        "light_types",
        "reflection_terms",
        "specular_power_sweep",
        "overflow",
        "rgb_coefficients",
    ]
    families = {name: make.__module__.rsplit(".", 1)[1] for name, make in gallery.FIGURES.items()}
    assert sorted(name for name, family in families.items() if family == "vtk_figures") == sorted(gallery.VTK_FIGURES)
    assert set(families.values()) == {"reflection_figures", "shading_figures", "vtk_figures"}
    assert all(name == make.__name__ for name, make in gallery.FIGURES.items())


@pytest.mark.slow
def test_build_all_writes_every_figure(tmp_path, check_png):
    out = tmp_path / "gallery"
    figures = gallery.build_all(out, window_size=(64, 64), vtk=False)
    assert sorted(figures) == sorted(set(gallery.FIGURES) - set(gallery.VTK_FIGURES))
    assert sorted(p.name for p in out.iterdir()) == sorted([f"{name}.png" for name in figures] + [gallery.INDEX])
    for fig in figures.values():
        check_png(fig)
    (tmp_path / "file").write_text("")
    with pytest.raises(sk.ValidationError, match="not a folder"):
        gallery.build_all(tmp_path / "file")


@pytest.mark.slow
@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_gallery_example_runs_and_writes_its_figure_next_to_it(script, tmp_path, monkeypatch):
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    copy = tmp_path / script.name  # run a copy: the figure goes next to it, not into the source tree
    shutil.copy(script, copy)
    monkeypatch.chdir(tmp_path)
    try:
        example = runpy.run_path(str(copy), run_name="__main__")
        assert plt.get_fignums(), f"{script.name} shows no figure"
    finally:
        plt.close("all")
    written = tmp_path / f"{script.stem}.png"
    with Image.open(written) as im:
        assert im.format == "PNG" and im.size == example["fig"].size
        assert len(np.unique(np.asarray(im.convert("RGB")).reshape(-1, 3), axis=0)) > 100  # not blank


@pytest.mark.slow
def test_an_example_run_as_a_script_writes_its_figure(tmp_path):
    """``python plot_03_shininess.py``, headless, in a child process: the PNG lies next to the script."""
    script = tmp_path / "plot_03_shininess.py"
    shutil.copy(EXAMPLES[0].parent / script.name, script)
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(Path(gallery.__file__).parents[2])}
    done = subprocess.run(
        [sys.executable, script.name], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    written = tmp_path / "plot_03_shininess.png"
    assert f": {written}" in done.stdout
    with Image.open(written) as im:
        assert im.format == "PNG" and im.size[0] > 1000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plot_03_shininess.png", "plot_03_shininess.py"]


def test_there_is_an_example_per_concept():
    assert len(EXAMPLES) >= 10
    for script in EXAMPLES:
        text = script.read_text()
        assert text.startswith('"""\n') and "\n===" in text.split('"""')[1], f"{script.name}: no title docstring"
