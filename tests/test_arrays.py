"""shadekit._arrays: the row helpers give numpy's own bits, column by column; arrays made on demand."""

from __future__ import annotations

import os
import pickle

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from shadekit._arrays import (
    power_of_two_scale,
    private_mapping,
    row_dot,
    row_max,
    row_norm,
    unit_rows,
    zeros_on_demand,
)

FLOATS = st.floats(-1e300, 1e300, allow_nan=False, allow_infinity=False)


@given(
    a=arrays(np.float64, st.tuples(st.integers(0, 40), st.integers(1, 9)), elements=FLOATS),
    seed=st.integers(0, 2**32 - 1),
)
def test_row_helpers_give_numpys_bits(a, seed):
    b = np.random.default_rng(seed).normal(size=a.shape) * 1e-3
    with np.errstate(over="ignore", invalid="ignore"):
        assert np.array_equal(row_dot(a, b), np.sum(a * b, axis=1), equal_nan=True)
        assert np.array_equal(row_norm(b), np.linalg.norm(b, axis=1))
    if a.shape[0]:
        assert np.array_equal(row_max(a), a.max(axis=1))
    largest = np.max(np.abs(a), axis=1, keepdims=True) if a.size else np.zeros((a.shape[0], 1))
    _, exponent = np.frexp(largest)
    assert np.array_equal(power_of_two_scale(a, axis=1), np.where(largest > 0, np.ldexp(1.0, exponent - 1), 1.0))
    scaled = a / power_of_two_scale(a, axis=1)
    lengths = np.linalg.norm(scaled, axis=1, keepdims=True)
    assert np.array_equal(unit_rows(a), np.divide(scaled, lengths, out=np.zeros_like(scaled), where=lengths > 0))


def test_zeros_on_demand_is_an_ordinary_zeroed_array_that_outlives_its_maker() -> None:
    """The image render returns on a black background: zeros, writable, pickled and viewed as numpy's own."""
    image = zeros_on_demand((300, 400, 3))
    assert image.shape == (300, 400, 3) and image.dtype == np.float64 and image.flags.c_contiguous
    assert not image.any()
    image[10, 20] = (0.25, 0.5, 1.0)
    view = image[5:15, 15:25]
    del image  # the view keeps the memory
    assert view[5, 5].tolist() == [0.25, 0.5, 1.0] and float(view.sum()) == 1.75
    assert pickle.loads(pickle.dumps(view)).tolist() == view.tolist()
    assert zeros_on_demand((0, 3)).shape == (0, 3)
    assert zeros_on_demand((2, 2), np.uint8).dtype == np.uint8


@pytest.mark.skipif(not hasattr(os, "fork"), reason="no fork on this system")
def test_zeros_on_demand_is_this_process_own():
    """A forked child that writes into a render's image writes into its own copy (the memory is private)."""
    image = zeros_on_demand((64, 48, 3))
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        image[:] = 1.0
        os._exit(0)
    os.waitpid(pid, 0)
    assert not image.any()


@pytest.mark.skipif(
    not (os.path.exists("/proc/self/smaps") and os.path.exists("/sys/kernel/mm/transparent_hugepage")),
    reason="no transparent huge pages, or no /proc/self/smaps, on this system",
)
def test_private_mappings_ask_for_small_pages():
    """Memory written in part (the on-demand image, setup's sparse bin entries) is marked no-huge-pages
    (``nh`` in the kernel's flags of the mapping): a system that makes huge pages of every mapping zeroes 2 MiB
    at each first write."""
    memory = private_mapping(8 * 2**20)
    start = np.frombuffer(memory, np.uint8).ctypes.data
    flags = None
    with open("/proc/self/smaps") as smaps:
        for line in smaps:
            first = line.split()[0]
            if "-" in first and ":" not in first:
                low, high = (int(x, 16) for x in first.split("-"))
                inside = low <= start < high
            elif inside and first == "VmFlags:":
                flags = line.split()[1:]
                break
    assert flags is not None and "nh" in flags
