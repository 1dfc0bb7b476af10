"""Shared fixtures: offscreen PyVista plotters and small meshes built fresh for each test."""

from __future__ import annotations

import pytest
import pyvista as pv

pv.OFF_SCREEN = True


@pytest.fixture
def make_plotter():
    """A factory of offscreen ``pyvista.Plotter`` objects, all closed after the test.

    >>> def test_x(make_plotter):
    ...     pl = make_plotter(window_size=(64, 48))
    """
    made: list[pv.Plotter] = []

    def make(**kwargs) -> pv.Plotter:
        kwargs.setdefault("off_screen", True)
        pl = pv.Plotter(**kwargs)
        made.append(pl)
        return pl

    yield make
    for pl in made:
        pl.close()


@pytest.fixture
def split_kernels(monkeypatch):
    """Every compiled kernel cut into parts for every thread, however little its work (``parallel_for``'s thresholds
    at 0), so that a test of results on any thread count takes the parts apart on a small scene too."""
    from shadekit import _jit

    monkeypatch.setattr(_jit, "PARALLEL_MIN_NS", 0)
    monkeypatch.setattr(_jit, "PART_MIN_NS", 0)


@pytest.fixture
def cube() -> pv.PolyData:
    """The unit cube centred at the origin: 6 quads with outward normals along the axes."""
    return pv.Cube()


@pytest.fixture
def sphere() -> pv.PolyData:
    """A unit-radius triangulated sphere (theta/phi resolution 60)."""
    return pv.Sphere(radius=1.0, theta_resolution=60, phi_resolution=60)
