"""numba for shadekit's kernels: their on-disk cache and their threads, set up for shadekit alone.

Every compiled module of shadekit decorates its kernels with :func:`jit`; importing this module
changes nothing that other code in the process sees:

- **The cache.** Compiled kernels are cached on disk in :func:`cache_dir`
  (``$SHADEKIT_CACHE_DIR/numba``, else ``$XDG_CACHE_HOME/shadekit/numba``, by default
  ``~/.cache/shadekit/numba``), not in the
  installed package: files written there at run time would outlive ``pip uninstall`` and turn the
  leftover folder into a namespace package that shadows a later (editable) install. A cache
  locator that answers only for shadekit's own source files does this; numba's global
  ``CACHE_DIR`` is left alone, and a user's ``NUMBA_CACHE_DIR`` wins.
- **A corrupt cache.** A cache file that cannot be read back (truncated, overwritten, from a
  crashed writer) is a cache miss: the kernel is compiled again and the entry written anew,
  instead of numba's ``UnpicklingError`` (see :class:`_TolerantCacheFile`).
- **Processes that start together** (pytest-xdist workers, parallel CI jobs sharing the
  folder): a kernel is compiled and saved under a file lock of its own, and the cache is
  read again once the lock is held, so that no process compiles what another has just
  written, and no two processes rewrite one kernel's index at once (see :class:`_Dispatcher`).
- **One compile per kernel.** numba compiles a kernel called from another kernel once per
  *literal* value of a constant argument (``_load_rgb(s, 28, ...)`` and ``_load_rgb(s, 31, ...)``
  would be two compiles); here such calls are typed by the argument's plain type, so each
  kernel is compiled once per combination of array types.
- **Kernels that only kernels call** (``jit(inner=True)``) are compiled without the wrappers that
  let Python call them and are not cached on their own: their callers' cache entries hold their
  code, and a caller loaded from the cache never compiles them. Without the wrappers and the
  entries, the reflection kernel's first compile (with its 15 callees) takes a sixth to a third
  less time: 4.1-5.7 s against 5.1-7.4 s, in pairs of processes run side by side.
- **The threads.** The kernels are compiled serially (numba's ``parallel=True`` kernels of a
  first ``shadekit compare`` took 13 s to compile, these take 5) and run in parallel by
  :func:`parallel_for`: a kernel takes the range of items it works on, cut into contiguous
  parts that a pool of Python threads takes in turn, each running the compiled code without
  Python's lock (``nogil``). numba's own thread pool is never started,
  so shadekit sets no threading layer and no OpenMP, and leaves numba's settings alone.
  :func:`threads` says how many (``NUMBA_NUM_THREADS`` when set, else one under a
  pytest-xdist worker, else the CPUs this process may use); :func:`set_threads` changes it.
  Every kernel's result is the same bit for bit on any thread count.
"""

from __future__ import annotations

import itertools
import os
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor, wait
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numba
import numpy as np
from llvmlite import ir
from numba.core import caching, cgutils, sigutils, types
from numba.core.compiler_lock import global_compiler_lock
from numba.core.registry import CPUDispatcher
from numba.core.runtime import rtsys
from numba.extending import intrinsic

from .errors import ValidationError

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows: no file lock; numba's own atomic writes remain
    fcntl = None  # type: ignore[assignment]

PACKAGE_DIR = Path(__file__).resolve().parent
_config: Any = numba.config  # numba's settings are set from the environment at import: untyped
# numba 0.61 made these two names public; older releases have them with a leading underscore
_caching: Any = caching
_CacheImpl: Any = getattr(_caching, "CacheImpl", None) or _caching._CacheImpl
_UserProvidedCacheLocator: Any = (
    getattr(_caching, "UserProvidedCacheLocator", None) or _caching._UserProvidedCacheLocator
)


#: The environment variable that moves all of shadekit's caches (compiled kernels and meshes read before).
CACHE_ENV = "SHADEKIT_CACHE_DIR"


def cache_root() -> Path:
    """The folder of shadekit's caches: ``$SHADEKIT_CACHE_DIR``, else ``$XDG_CACHE_HOME/shadekit`` (``~/.cache/shadekit``).

    Examples
    --------
    >>> cache_root().is_absolute()
    True
    """
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV]).absolute()
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "shadekit"


def cache_dir() -> Path:
    """The folder of shadekit's compiled-kernel cache: ``cache_root() / "numba"`` (``$NUMBA_CACHE_DIR`` when set).

    Examples
    --------
    >>> cache_dir().is_absolute()
    True
    """
    if _config.CACHE_DIR:
        return Path(_config.CACHE_DIR)
    return cache_root() / "numba"


class _ShadekitCacheLocator(_UserProvidedCacheLocator):
    """Caches the kernels of shadekit's own source files in :func:`cache_dir`, and nothing else."""

    def __init__(self, py_func: Any, py_file: str) -> None:
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        self._cache_path = str(cache_dir() / self.get_suitable_cache_subpath(py_file))

    @classmethod
    def from_function(cls, py_func: Any, py_file: str) -> Any:
        if _config.CACHE_DIR or not Path(py_file).resolve().is_relative_to(PACKAGE_DIR):
            return None  # the user's NUMBA_CACHE_DIR, or not shadekit's code: numba's own locators decide
        # numba's check that the folder can be made and written (None when not: numba falls back)
        return super(_UserProvidedCacheLocator, cls).from_function(py_func, py_file)


class _TolerantCacheFile(caching.IndexDataCacheFile):
    """numba's index and data files of one kernel, where a file that cannot be unpickled is a miss.

    numba reads a missing or stale file as a miss but lets any other failure of
    ``pickle.loads`` through. Here an unreadable index reads as empty (the next save writes a
    fresh one over it) and an unreadable data file as absent (it is compiled and written again).
    """

    def _load_index(self) -> dict:
        try:
            return super()._load_index()
        except Exception:  # a corrupt pickle can raise almost anything: UnpicklingError, EOFError, ValueError...
            return {}

    def _load_data(self, name: str) -> Any:
        try:
            return super()._load_data(name)
        except OSError:
            raise  # numba's own handling: the file was removed under the index
        except Exception:
            return None


class _TolerantFunctionCache(caching.FunctionCache):
    """numba's cache of a compiled function, reading its files with :class:`_TolerantCacheFile`.

    numba refreshes its compiler's registries before it loads a cached kernel: 0.24 s of imports
    (numba's implementations of Python and numpy) in every new process, which only compiling needs
    (numba's compiler refreshes them itself before it compiles). Loading needs numba's runtime, whose
    functions the cached code calls: :meth:`load_overload` starts that alone. It calls numba's
    private loading steps; a numba without them loads as numba does.
    """

    def __init__(self, py_func: Any) -> None:
        super().__init__(py_func)
        self._cache_file = _TolerantCacheFile(
            cache_path=self._cache_path,
            filename_base=self._impl.filename_base,
            source_stamp=self._impl.locator.get_source_stamp(),
        )

    def load_overload(self, sig: Any, target_context: Any) -> Any:
        try:
            load, guard = self._load_overload, self._guard_against_spurious_io_errors
        except AttributeError:  # a numba whose cache loads otherwise: its own way, registries refreshed
            return super().load_overload(sig, target_context)
        rtsys.initialize(target_context)
        with guard():
            return load(sig, target_context)


if _ShadekitCacheLocator not in _CacheImpl._locator_classes:
    _CacheImpl._locator_classes.insert(0, _ShadekitCacheLocator)


def _default_threads() -> int:
    """``NUMBA_NUM_THREADS`` when set; else 1 in a pytest-xdist worker (the workers share the cores); else the CPUs."""
    if os.environ.get("NUMBA_NUM_THREADS"):
        return max(1, int(_config.NUMBA_NUM_THREADS))
    if os.environ.get("PYTEST_XDIST_WORKER"):
        return 1
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


_threads = _default_threads()
_pool: ThreadPoolExecutor | None = None
_pool_size = 0
_pool_lock = threading.Lock()


def threads() -> int:
    """The number of threads shadekit's kernels run on (see :func:`set_threads`).

    Examples
    --------
    >>> import shadekit as sk
    >>> sk.threads() >= 1
    True
    """
    return _threads


def set_threads(n: int) -> int:
    """Run shadekit's kernels on ``n`` threads from now on (1: in the calling thread only); returns the previous count.

    The results do not depend on it, bit for bit. The default is ``NUMBA_NUM_THREADS``
    when set, else one thread in a pytest-xdist worker, else one per CPU.

    Examples
    --------
    >>> import shadekit as sk
    >>> before = sk.set_threads(1)
    >>> sk.threads()
    1
    >>> _ = sk.set_threads(before)
    """
    global _threads
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValidationError(f"the number of threads must be a whole number >= 1, got {n!r}")
    before, _threads = _threads, int(n)
    return before


def _helpers(count: int) -> ThreadPoolExecutor:
    """The pool of helper threads, with at least ``count`` of them.

    A smaller pool is replaced, not shut down: a caller in another thread may still hand it
    work; its threads end once it is no longer referenced and idle.
    """
    global _pool, _pool_size
    with _pool_lock:
        if _pool is None or _pool_size < count:
            _pool, _pool_size = ThreadPoolExecutor(count, thread_name_prefix="shadekit-kernel"), count
        return _pool


def _forget_pool() -> None:
    """In a forked child: the parent's helper threads are not there."""
    global _pool, _pool_size, _pool_lock
    _pool, _pool_size, _pool_lock = None, 0, threading.Lock()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_pool)


@intrinsic
def nonnegative(typingctx: Any, index: Any) -> Any:  # pragma: no cover - compiled
    """``index`` itself, in a kernel, with the promise that it is not negative (``llvm.assume``).

    numba reads a negative array index from the end, as Python does, which costs a test on
    every access and keeps LLVM from vectorizing a loop over ``range(lo, hi)`` (a loop of a
    :func:`parallel_for` kernel: ``lo`` could be negative as far as LLVM knows; numba's
    ``prange`` knew better). ``i = nonnegative(i)`` at the top of such a loop lets LLVM
    drop the test: a streaming loop ran 5x faster.
    """
    if not isinstance(index, types.Integer):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        (value,) = args
        assume = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.VoidType(), [ir.IntType(1)]), "llvm.assume"
        )
        builder.call(assume, [builder.icmp_signed(">=", value, ir.Constant(value.type, 0))])
        return value

    return index(index), codegen


#: The least work, in nanoseconds on one thread, that :func:`parallel_for` shares with other threads, and the least
#: work of a part. Handing out parts costs 40-130 µs a call here (a helper thread woken, futures waited on) and 5-15
#: µs a part (the kernel called from Python with its arguments): the interpolation of 20,000 fragments, 0.2-0.3 ms,
#: took as long on two threads as on one, and a compose of 20,000 fragments, 0.05 ms, two to three times as long.
PARALLEL_MIN_NS = 250_000
PART_MIN_NS = 50_000


def parallel_for(
    kernel: Callable[..., Any], n: int, *args: Any, item_ns: float | None = None, parts_per_thread: int = 8
) -> None:
    """Run ``kernel(lo, hi, *args)`` over the items ``0 .. n``, in contiguous parts, on :func:`threads` threads at once.

    ``kernel`` is a compiled ``nogil`` kernel that works on the items ``lo .. hi - 1``
    and writes nothing another part reads. The items are cut into ``parts_per_thread``
    parts per thread, of equal length and in order; the calling thread and helper threads
    take the next part as each finishes one, so that parts of uneven cost even out (the
    triangles of a mesh seen from one side: one half of them cover pixels, the other does
    not). A kernel whose parts are independent gives the same bits on any thread count. An
    error in a part stops the handing out of parts, and is raised here once the parts under
    way have ended.

    ``item_ns`` is the caller's estimate of one item's work on one thread, in
    nanoseconds (measured on the kernel): less than :data:`PARALLEL_MIN_NS` of work in
    all runs on the calling thread alone, and no part is cut smaller than
    :data:`PART_MIN_NS` unless that would leave a thread without one. ``None`` (the
    default): every item is worth a part of its own (a chunk of triangles, a band of rows).

    Examples
    --------
    >>> import numpy as np
    >>> out = np.zeros(5)
    >>> def fill(lo, hi, out):
    ...     out[lo:hi] = np.arange(lo, hi)
    >>> parallel_for(fill, 5, out)
    >>> out.tolist()
    [0.0, 1.0, 2.0, 3.0, 4.0]
    """
    workers = max(1, min(_threads, n))
    parts = min(n, workers * parts_per_thread)
    if item_ns is not None:
        total_ns = n * item_ns
        if total_ns < PARALLEL_MIN_NS:
            workers = 1
        elif total_ns < parts * PART_MIN_NS:
            parts = max(workers, int(total_ns // PART_MIN_NS))
    if workers == 1:
        kernel(0, n, *args)
        return
    bounds = [n * k // parts for k in range(parts + 1)]
    taken = itertools.count()  # the next part: next() of a count is atomic under Python's lock
    failed = threading.Event()

    def work() -> None:
        k = next(taken)
        while k < parts and not failed.is_set():
            try:
                kernel(bounds[k], bounds[k + 1], *args)
            except BaseException:
                failed.set()  # no part starts after an error
                raise
            k = next(taken)

    helpers = _helpers(workers - 1)
    others = [helpers.submit(work) for _ in range(workers - 1)]
    try:
        work()
    finally:
        wait(others)
    for helper in others:
        helper.result()


#: How long a process waits for another's compile of one kernel before it compiles the kernel itself.
LOCK_TIMEOUT_S = 600.0


@contextmanager
def _file_lock(path: str, timeout: float = LOCK_TIMEOUT_S) -> Iterator[bool]:
    """Hold an exclusive lock on ``path`` (created if missing) while inside; yields whether it is held.

    A lock that cannot be had (no ``fcntl``, a folder that cannot be written, or another
    process holding it past ``timeout``) yields ``False`` and the work goes ahead unlocked:
    the cache's files are written atomically, so the worst case is a compile done twice. A
    process that dies holding the lock releases it with its file descriptors.
    """
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644) if fcntl is not None else -1
    except OSError:
        fd = -1
    held = False
    try:
        deadline = time.monotonic() + timeout
        while fd >= 0 and not held:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                held = True
            except OSError:
                if time.monotonic() > deadline:
                    break
                time.sleep(0.02)
        yield held
    finally:
        if fd >= 0:
            os.close(fd)  # releases the lock


class _Dispatcher(CPUDispatcher):
    """numba's CPU dispatcher, compiling under a per-kernel file lock and with constants typed plainly.

    :meth:`compile` holds the kernel's lock file in the cache folder (after numba's own
    in-process compiler lock, so threads and processes take the locks in one order); numba's
    ``compile`` then loads the cache first, so that a kernel another process compiled while
    this one waited is read, not compiled again. :meth:`get_call_template` (a call from
    another kernel) drops the literal types of constant arguments.
    """

    _cache: Any  # numba's cache of the dispatcher (untyped in numba)

    def compile(self, sig: Any) -> Any:
        args, _ = sigutils.normalize_signature(sig)
        cache_path = getattr(self._cache, "_cache_path", None)
        if tuple(args) in self.overloads or cache_path is None:
            return super().compile(sig)
        lock = os.path.join(cache_path, f"{self._cache._impl.filename_base}.lock")
        with global_compiler_lock, _file_lock(lock):
            return super().compile(sig)

    def get_call_template(self, args: Any, kws: Any) -> Any:
        return super().get_call_template(
            tuple(types.unliteral(a) for a in args), {k: types.unliteral(a) for k, a in kws.items()}
        )


def jit(*, inner: bool = False, **options: Any) -> Callable[[Callable[..., Any]], Any]:
    """``numba.njit`` with shadekit's on-disk cache: the decorator of every shadekit kernel.

    Kernels must live in shadekit's own source files (the cache is keyed by them). The cache
    is numba's, reading its files with :class:`_TolerantCacheFile` (set where numba's
    ``Dispatcher.enable_caching`` sets its own, the dispatcher's one cache attribute), and
    compiling through :class:`_Dispatcher`. Nothing is compiled until a kernel's first call.

    ``inner=True`` marks a kernel that only other kernels call (and ``inline="always"`` one
    that is inlined into them): it has no wrapper for calls from Python and no cache entry of
    its own (:func:`is_inner`).

    Examples
    --------
    >>> decorate = jit(nogil=True)  # then ``@decorate`` on a function of a shadekit module
    >>> callable(decorate)
    True
    """
    if inner:
        options = {**options, "no_cpython_wrapper": True, "no_cfunc_wrapper": True}

    def decorate(func: Callable[..., Any]) -> Any:
        dispatcher = _Dispatcher(
            py_func=func, locals={}, targetoptions={**options, "nopython": True, "boundscheck": None}
        )
        if not is_inner(dispatcher):
            dispatcher._cache = _TolerantFunctionCache(dispatcher.py_func)
        return dispatcher

    return decorate


def is_inner(kernel: Any) -> bool:
    """Whether only other kernels call ``kernel``: ``jit(inner=True)`` or ``jit(inline="always")``.

    Such a kernel is compiled into its callers' code and cache entries; Python never calls it.

    Examples
    --------
    >>> from shadekit._reflection_kernel import _kernel, _power
    >>> is_inner(_kernel), is_inner(_power)
    (False, True)
    """
    return bool(kernel.targetoptions.get("no_cpython_wrapper")) or kernel.targetoptions.get("inline") == "always"
