"""Vertex processing: projected records, and the pieces of clipped triangles inside the view volume."""

from __future__ import annotations

import numpy as np

from shadekit.raster.clip import CODE, FIXED_ONE, SX, SY, XW, YW, clip_triangles, project


def test_inside_points_are_snapped_window_positions_and_outside_ones_have_outcodes():
    rng = np.random.default_rng(7)
    points = rng.uniform(-1.5, 1.5, (200, 3))
    projected = project(points, np.diag([1.0, 1.0, 1.0, 1.0]), 40, 30)  # clip coordinates (x, y, z, 1)
    inside = np.all(np.abs(points) <= 1, axis=1)
    assert np.array_equal(projected.screen[:, CODE] == 0, inside)
    assert np.allclose(projected.clip, np.column_stack([points, np.ones(200)]))
    window = projected.screen_f[inside][:, [XW, YW]]
    assert np.allclose(window, (points[inside, :2] + 1) * [20, 15], atol=1e-5)
    assert np.array_equal(projected.screen[inside][:, [SX, SY]], np.rint((window - 0.5) * FIXED_ONE))
    assert not projected.screen[~inside][:, [SX, SY]].any()


def test_a_reused_projection_is_the_same_record_in_the_same_memory():
    """A frame's projection in the thread's scratch memory: the next one under the name writes over it, bit for bit
    what a fresh projection holds (but the two padding columns)."""
    rng = np.random.default_rng(3)
    first, second = rng.uniform(-1.5, 1.5, (300, 3)), rng.uniform(-1.5, 1.5, (200, 3))
    eye = np.diag([1.0, 1.0, 1.0, 1.0])
    a = project(first, eye, 40, 30, reuse="test mesh")
    np.testing.assert_array_equal(a.screen[:, : CODE + 1], project(first, eye, 40, 30).screen[:, : CODE + 1])
    b = project(second, eye, 40, 30, reuse="test mesh")
    fresh = project(second, eye, 40, 30)
    assert np.shares_memory(a.screen, b.screen) and np.shares_memory(a.clip, b.clip)
    np.testing.assert_array_equal(b.screen[:, : CODE + 1], fresh.screen[:, : CODE + 1])
    np.testing.assert_array_equal(b.clip, fresh.clip)
    assert not np.shares_memory(project(second, eye, 40, 30, reuse="another mesh").screen, b.screen)


def test_clipped_pieces_lie_inside_the_view_volume_and_keep_their_source():
    rng = np.random.default_rng(11)
    clip = np.column_stack([rng.uniform(-3, 3, (60, 3)), rng.uniform(-0.5, 2, 60)])
    triangles = np.arange(60, dtype=np.int32).reshape(20, 3)
    candidates = np.arange(20)
    source, pieces, vertices = clip_triangles(candidates, triangles, clip, 40, 30)
    assert source.size > 0 and np.all(np.diff(source) >= 0) and np.isin(source, candidates).all()
    c = vertices.clip[pieces.ravel()]
    w = c[:, 3:]
    assert np.all(w > 0) and np.all(np.abs(c[:, :3]) <= w * (1 + 1e-12))
    assert vertices.screen_f.base is not None and np.shares_memory(vertices.screen, vertices.screen_f)
    assert not vertices.screen[:, CODE].any()
