"""crosscheck_many: many scenes in this process or on a process pool, reports in the scenes' order."""

from __future__ import annotations

import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import shadekit as sk
from shadekit.batch import run_tasks

SMALL = (64, 48)


def _scenes():
    return [sk.default_scene(window_size=SMALL), sk.default_scene(window_size=(48, 64))]


def _numbers(report):
    return [(m.shading, m.check, m.metrics.max_abs, m.metrics.pixels) for m in report.measurements]


def test_a_scene_pickles_and_renders_the_same():
    scene = sk.default_scene(window_size=SMALL)
    again = pickle.loads(pickle.dumps(scene))
    assert np.array_equal(np.asarray(sk.render(again)), np.asarray(sk.render(scene)))


def test_in_this_process_the_reports_come_in_order_and_scene_files_are_read():
    done = []
    reports = sk.crosscheck_many([*_scenes(), sk.DEFAULT_SCENE], shadings="flat", on_done=lambda i, r: done.append(i))
    assert [r.scene["window_size"] for r in reports] == [[64, 48], [48, 64], [400, 300]]
    assert done == [0, 1, 2] and all(r.passed for r in reports) and reports[0].shadings == ("flat",)


@pytest.mark.slow
def test_a_process_pool_gives_the_same_reports():
    scenes = _scenes()
    here = sk.crosscheck_many(scenes, shadings=("flat", "phong"))
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        done = []
        there = sk.crosscheck_many(
            scenes, executor=pool, shadings=("flat", "phong"), on_done=lambda i, r: done.append(i)
        )
    assert sorted(done) == [0, 1]
    assert [_numbers(r) for r in there] == [_numbers(r) for r in here]


@pytest.mark.parametrize(
    "scenes, shadings, message",
    [
        ([42], "flat", "scenes\\[0\\] must be a shadekit Scene"),
        ([sk.DEFAULT_SCENE], "toon", "'toon'"),
        ([sk.DEFAULT_SCENE], (), "at least one"),
    ],
)
def test_bad_input_is_refused_before_any_render(scenes, shadings, message):
    with pytest.raises(sk.ValidationError, match=message):
        sk.crosscheck_many(scenes, shadings=shadings)


def test_a_missing_scene_file_is_the_readers_error():
    with pytest.raises(sk.ShadekitError, match=r"no-such\.toml"):
        sk.crosscheck_many(["no-such.toml"])


def test_run_tasks_raises_the_first_error_of_a_pool():
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(2) as pool:
        assert run_tasks(abs, [-1, 2, -3], pool) == [1, 2, 3]
        with pytest.raises(TypeError):
            run_tasks(abs, [-1, "x"], pool)
