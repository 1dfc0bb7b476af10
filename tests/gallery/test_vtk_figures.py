"""The VTK comparison figures (shadekit.gallery.vtk_figures): shadekit's renders next to VTK's offscreen ones."""

from __future__ import annotations

import numpy as np
import pytest

from shadekit import gallery

SIZE = (120, 120)


@pytest.mark.slow
def test_vtk_vs_textbook(tmp_path, check_png):
    fig = gallery.vtk_vs_textbook(out=tmp_path / "vtk.png", window_size=SIZE)
    check_png(fig)
    own = fig["|vtk model - VTK|"].image
    lecture = fig["|lecture - VTK|"].image
    assert own.count() > 0.9 * fig["shadekit: model='vtk'"].image.gbuffer.mask.sum()
    assert own.max() <= 1.0  # shadekit's model of VTK: within one level of VTK on every compared pixel
    assert lecture.mean() > 5.0  # the lecture's model is not VTK's (the single-headlight shortcut)


@pytest.mark.slow
def test_vtk_gouraud(tmp_path, levels, check_png):
    fig = gallery.vtk_gouraud(out=tmp_path / "vtk_gouraud.png", window_size=SIZE)
    check_png(fig)
    ours = fig["shadekit Gouraud"].image
    label = gallery._vtk_label()
    interpolated = fig[f"{label}: vertex colours"].image
    lit = fig[f"{label}: lit 'Gouraud'"].image
    both = ours.gbuffer.mask & (interpolated != levels(gallery.BACKGROUND)).any(axis=2)
    assert np.abs(interpolated.astype(int) - levels(ours))[both].max() <= 1
    assert lit.min(axis=2).max() > 0.9 * 255  # VTK lights per fragment: a white highlight
    assert np.asarray(ours).min(axis=2).max() < 0.2  # the lecture's Gouraud: none
