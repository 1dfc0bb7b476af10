"""shadekit._jit: the kernel cache shared by processes that start together, and one compile per kernel."""

from __future__ import annotations

import fcntl
import itertools
import json
import os
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from numba.core.registry import CPUDispatcher

import shadekit as sk
from shadekit import _jit

ROOT = Path(__file__).resolve().parents[1]

# A child that waits for the start file, then runs one small kernel and prints how many times it compiled it.
_CHILD = textwrap.dedent(
    """
    import json, os, sys, time
    import numpy as np
    from numba.core import event
    from shadekit.raster.shaders import _compose_part, compose

    compiles = []
    class Count(event.Listener):
        def on_start(self, ev):
            if ev.data["dispatcher"] is _compose_part:
                compiles.append(1)
        def on_end(self, ev):
            pass
    event.register("numba:compile", Count())
    while not os.path.exists(sys.argv[1]):
        time.sleep(0.005)
    out = np.empty((4, 3))
    out[:] = 0.0
    compose(np.array([1, 2]), np.full((2, 3), 0.5), out)
    print(json.dumps({"compiles": len(compiles), "out": out.tolist()}))
    """
)


def test_processes_that_start_together_compile_a_kernel_once(tmp_path):
    """Two processes call one kernel at the same moment on an empty cache: one compiles it, the other reads it."""
    cache, start = tmp_path / "cache", tmp_path / "start"
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(ROOT))
    children = [
        subprocess.Popen(
            [sys.executable, "-c", _CHILD, str(start)],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for _ in range(2)
    ]
    time.sleep(3)  # both imported and waiting (the start file lets them go together)
    start.touch()
    results = []
    for child in children:
        out, err = child.communicate(timeout=600)
        assert child.returncode == 0, err
        results.append(json.loads(out))
    assert sorted(r["compiles"] for r in results) == [0, 1]
    expected = [[0.0, 0.0, 0.0], [0.5, 0.5, 0.5], [0.5, 0.5, 0.5], [0.0, 0.0, 0.0]]
    assert all(r["out"] == expected for r in results)


def test_a_lock_held_elsewhere_past_the_timeout_lets_the_work_go_ahead(tmp_path):
    path = str(tmp_path / "k.lock")
    fd = os.open(path, os.O_RDWR | os.O_CREAT)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)  # another open file: flock locks are per open file, as another process's
        t0 = time.monotonic()
        with _jit._file_lock(path, timeout=0.1) as held:
            assert held is False
        assert time.monotonic() - t0 >= 0.1
    finally:
        os.close(fd)
    with _jit._file_lock(path) as held:  # released: taken at once
        assert held is True


def test_a_lock_in_a_folder_that_cannot_be_written_is_not_taken_and_not_fatal(tmp_path):
    with _jit._file_lock(str(tmp_path / "missing" / "k.lock")) as held:
        assert held is False


@pytest.mark.slow
def test_constant_arguments_do_not_compile_a_kernel_once_per_value(tmp_path):
    """``_load_rgb`` is called with three constant rows (28, 31, 34): one signature, not three (on an empty cache)."""
    code = textwrap.dedent(
        """
        import json
        import shadekit as sk
        from shadekit import _reflection_kernel as k
        out = sk.illuminate([[0, 0, 0]], [[0, 0, 1]], (0, 0, 5), sk.DirectionalLight((0, 0, -1)))
        print(json.dumps([out.diffuse.tolist()] + [len(f.signatures) for f in (k._load_rgb, k._store_rgb, k._power)]))
        """
    )
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path), PYTHONPATH=str(ROOT))
    run = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout) == [[[1.0, 1.0, 1.0]], 1, 1, 1]


# The start of a child that lists in ``compiled`` the kernels it compiles (its code goes on after it).
_COUNT_COMPILES = textwrap.dedent(
    """
    import json, sys
    from numba.core import event
    compiled = []
    class Count(event.Listener):
        def on_start(self, ev):
            compiled.append(ev.data["dispatcher"].py_func.__qualname__)
        def on_end(self, ev):
            pass
    event.register("numba:compile", Count())
    """
)


def _child_json(code: str, arg: str, env: dict) -> dict:
    """Run ``code`` in a child process with the argument ``arg``; the JSON of the last line it prints."""
    run = subprocess.run([sys.executable, "-c", code, arg], env=env, capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout.strip().splitlines()[-1])


@pytest.mark.slow
def test_warmup_fills_what_compare_and_a_plotter_check_use(tmp_path):
    """After ``shadekit warmup`` on an empty cache, ``compare`` and a plotter's cross-check compile nothing."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(ROOT))
    warm = subprocess.run(
        [sys.executable, "-m", "shadekit.cli", "warmup"], env=env, capture_output=True, text=True, timeout=900
    )
    assert warm.returncode == 0, warm.stderr
    code = _COUNT_COMPILES + textwrap.dedent(
        """
        import pyvista as pv
        import shadekit as sk
        from shadekit.cli import main
        status = main(["compare", "--out", sys.argv[1]])
        plotter = pv.Plotter(off_screen=True, window_size=(60, 45))
        plotter.add_mesh(pv.Sphere(), color="tan", smooth_shading=True)
        plotter.add_mesh(pv.Cube(center=(1, 0, 0)), scalars=list(range(6)), specular=0.3)
        sk.crosscheck(plotter)
        print(json.dumps({"status": status, "compiled": compiled}))
        """
    )
    assert _child_json(code, str(tmp_path / "out"), env) == {"status": 0, "compiled": []}


# A child that renders the shadings named in argv[1] and prints which kernels it compiled and the images' sums.
_RENDERS = _COUNT_COMPILES + textwrap.dedent(
    """
    import numpy as np
    import shadekit as sk
    scene = sk.Scene(sk.bunny(), window_size=(64, 48))
    sums = {s: float(np.asarray(sk.render(scene, shading=s)).sum()) for s in sys.argv[1].split(",")}
    print(json.dumps({"compiled": compiled, "sums": sums}))
    """
)


@pytest.mark.slow
def test_a_partly_warm_cache_loads_some_kernels_compiles_the_rest_and_draws_the_same(tmp_path):
    """Loading skips numba's registry refresh: a process that loads kernels and then compiles others still works."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(ROOT))
    flat = _child_json(_RENDERS, "flat", env)  # an empty cache: the rasterizer's kernels and flat shading's
    both = _child_json(_RENDERS, "flat,phong", env)  # loads those, then compiles Phong shading's
    again = _child_json(_RENDERS, "flat,phong", env)  # loads everything
    assert "_raster_part" in flat["compiled"] and "_raster_part" not in both["compiled"]
    assert "_interpolate_surface_part" in both["compiled"] and again["compiled"] == []
    scene = sk.Scene(sk.bunny(), window_size=(64, 48))
    here = {s: float(np.asarray(sk.render(scene, shading=s)).sum()) for s in ("flat", "phong")}
    assert flat["sums"]["flat"] == both["sums"]["flat"] == again["sums"]["flat"] == here["flat"]
    assert both["sums"]["phong"] == again["sums"]["phong"] == here["phong"]


@pytest.mark.slow
def test_the_compiling_child_compiles_the_shaders_kernels_without_the_rasterizers(tmp_path):
    """compare's child shades the reference rasterizer's fragments: after it, a render compiles the rasterizer alone."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(ROOT))
    code = _COUNT_COMPILES + textwrap.dedent(
        """
        from shadekit.kernel_cache import _warm_shaders
        _warm_shaders()
        print(json.dumps({"compiled": compiled}))
        """
    )
    shaders = {"_kernel", "_interpolate_part", "_interpolate_surface_part", "_compose_part"}
    compiled = set(_child_json(code, "", env)["compiled"])
    assert shaders <= compiled and not {"_setup_part", "_raster_part", "_resolve_part"} & compiled
    rendered = _child_json(_RENDERS, "flat,gouraud,phong", env)  # the same types: read from the cache
    assert "_raster_part" in rendered["compiled"] and not shaders & set(rendered["compiled"])


# A child that removes the cache index of each kernel of raster.scan named in argv[1], reports that module's
# kernel cache, then renders as _RENDERS does.
_WITHOUT_INDEX = _COUNT_COMPILES + textwrap.dedent(
    """
    import os
    from shadekit.kernel_cache import kernel_cache
    from shadekit.raster import scan
    for name in filter(None, sys.argv[1].split(",")):
        os.remove(getattr(scan, name)._cache._cache_file._index_path)
    cache = kernel_cache(("shadekit.raster.scan",))
    import numpy as np
    import shadekit as sk
    sk.render(sk.Scene(sk.bunny(), window_size=(64, 48)), shading="flat")
    print(json.dumps({"cold": cache["cold"], "compiled": compiled}))
    """
)


@pytest.mark.slow
def test_the_kernel_cache_counts_the_kernels_python_calls_not_those_compiled_into_them(tmp_path):
    """A kernel that only another kernel calls is compiled into its caller's entry and has none of its own."""
    cache = tmp_path / "cache"
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(ROOT))
    _child_json(_RENDERS, "flat", env)  # an empty cache: the rasterizer's kernels and flat shading's
    entries = {p.name.split("-")[0] for p in cache.rglob("*.nbi")}
    assert "scan._setup_part" in entries and "_reflection_kernel._kernel" in entries
    assert not entries & {"scan._classify", "scan._gather_corners", "_reflection_kernel._power"}
    assert _child_json(_WITHOUT_INDEX, "", env) == {"cold": [], "compiled": []}
    # _setup_part calls _classify and _gather_corners: compiling it again compiles them with it
    after = _child_json(_WITHOUT_INDEX, "_setup_part", env)
    assert after["cold"] == ["shadekit.raster.scan._setup_part"]
    assert {"_setup_part", "_classify", "_gather_corners"} <= set(after["compiled"])


def _kernels_called(kernel):
    """The kernels that ``kernel``'s source names (its globals that are numba dispatchers)."""
    names = set()
    codes = [kernel.py_func.__code__]
    while codes:  # the code of the function and of any function nested in it
        code = codes.pop()
        names.update(code.co_names)
        codes.extend(c for c in code.co_consts if hasattr(c, "co_names"))
    found = (kernel.py_func.__globals__.get(name) for name in names)
    return [obj for obj in found if isinstance(obj, CPUDispatcher) and obj is not kernel]


def test_every_kernel_that_a_kernel_calls_is_inner_and_every_other_is_cached():
    """``jit(inner=True)`` (or ``inline="always"``) exactly on the kernels that other kernels call."""
    from shadekit import raster, reflection  # noqa: F401 (every kernel module loaded)

    every = [
        obj
        for name, module in list(sys.modules.items())
        if name.startswith("shadekit") and module is not None
        for obj in vars(module).values()
        if isinstance(obj, CPUDispatcher) and obj.py_func.__module__ == name
    ]
    called = {id(callee) for kernel in every for callee in _kernels_called(kernel)}
    assert len(every) > 40 and len(called) > 20
    for kernel in every:
        assert _jit.is_inner(kernel) == (id(kernel) in called), kernel.py_func.__qualname__
        assert isinstance(kernel._cache, _jit._TolerantFunctionCache) != _jit.is_inner(kernel)


def test_parallel_for_covers_every_item_once_in_order_on_any_thread_count():
    before = sk.set_threads(3)
    try:
        for n in (0, 1, 2, 5, 24, 1001):
            seen = np.zeros(n, np.int64)
            parts = []

            def mark(lo, hi, seen=seen, parts=parts):
                seen[lo:hi] += 1
                parts.append((lo, hi))

            _jit.parallel_for(mark, n, parts_per_thread=4)
            assert np.all(seen == 1), n
            if n:  # contiguous parts of (nearly) equal length, covering 0 .. n
                bounds = sorted(parts)
                assert bounds[0][0] == 0 and bounds[-1][1] == n
                assert all(a[1] == b[0] for a, b in itertools.pairwise(bounds))
                assert max(hi - lo for lo, hi in bounds) - min(hi - lo for lo, hi in bounds) <= 1
    finally:
        sk.set_threads(before)


def test_little_work_runs_on_the_calling_thread_and_no_part_is_cut_below_the_least_work():
    """``item_ns``: under PARALLEL_MIN_NS of work in all, one part on the calling thread; else parts of PART_MIN_NS at least."""
    before = sk.set_threads(2)
    try:
        for item_ns, expected in [
            (None, 16),  # every item worth a part: 8 parts a thread, as before
            (_jit.PARALLEL_MIN_NS / 1000 - 1e-6, 1),  # just under the threshold, in all
            (_jit.PARALLEL_MIN_NS / 1000, _jit.PARALLEL_MIN_NS // _jit.PART_MIN_NS),  # 5 parts of the least work
            (10 * _jit.PART_MIN_NS / 1000, 10),
            (1e6, 16),
        ]:
            parts, where = [], set()

            def record(lo, hi, parts=parts, where=where):
                parts.append((lo, hi))
                where.add(threading.get_ident())

            _jit.parallel_for(record, 1000, item_ns=item_ns)
            assert len(parts) == expected, item_ns
            assert sorted(parts)[0][0] == 0 and sorted(parts)[-1][1] == 1000
            if expected == 1:
                assert where == {threading.get_ident()}
    finally:
        sk.set_threads(before)


def test_an_error_in_a_part_is_raised_once_the_parts_under_way_have_ended():
    running, ended = [], []

    def fail_first(lo, hi):
        running.append(lo)
        time.sleep(0.02)
        ended.append(lo)
        if lo == 0:
            raise ArithmeticError("part 0")

    before = sk.set_threads(2)
    try:
        with pytest.raises(ArithmeticError, match="part 0"):
            _jit.parallel_for(fail_first, 80, parts_per_thread=20)
        assert sorted(running) == sorted(ended)  # nothing still running when the error came back
        assert len(ended) < 40  # the other parts were not handed out after the error
        out = np.zeros(4)
        _jit.parallel_for(lambda lo, hi: out.__setitem__(slice(lo, hi), 1.0), 4)  # the pool works on
        assert out.tolist() == [1.0] * 4
    finally:
        sk.set_threads(before)


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "2"])
def test_set_threads_refuses_what_is_not_a_count(bad):
    with pytest.raises(sk.ValidationError, match="number of threads"):
        sk.set_threads(bad)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_a_forked_child_runs_the_kernels_on_threads_of_its_own():
    """The parent's helper threads are not in a forked child: it starts its own pool (no hang)."""
    import multiprocessing

    import pyvista as pv

    scene = sk.Scene(pv.Sphere(), window_size=(64, 48))
    before = sk.set_threads(2)
    try:
        expected = np.asarray(sk.render(scene))  # the parent's pool is started
        with multiprocessing.get_context("fork").Pool(1) as pool:
            child = pool.apply_async(_render_sum, (scene,)).get(timeout=120)
    finally:
        sk.set_threads(before)
    assert child == float(expected.sum())


def _render_sum(scene) -> float:
    return float(np.asarray(sk.render(scene)).sum())
