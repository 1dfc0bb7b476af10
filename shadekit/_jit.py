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
- **The threads.** numba starts its worker threads once per process. When shadekit is the first
  to start them (and the user chose no threading layer), it starts them with OpenMP, passively
  waiting: pymeshlab bundles a TBB too old for numba (a warning on every parallel start), and
  spinning OpenMP threads take the cores from VTK's CPU renderer in the same process. The
  environment variable and numba's layer priority are restored right after, so child processes
  and numba's later settings are as the user left them. This is the one process-wide effect:
  numba's thread pool is one per process by design. In a pytest-xdist worker the kernels run
  on one thread (:func:`_one_thread_per_worker`).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numba
from numba.core import caching, sigutils, types
from numba.core.compiler_lock import global_compiler_lock
from numba.core.registry import CPUDispatcher
from numba.np.ufunc import parallel as _parallel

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
    """numba's cache of a compiled function, reading its files with :class:`_TolerantCacheFile`."""

    def __init__(self, py_func: Any) -> None:
        super().__init__(py_func)
        self._cache_file = _TolerantCacheFile(
            cache_path=self._cache_path,
            filename_base=self._impl.filename_base,
            source_stamp=self._impl.locator.get_source_stamp(),
        )


if _ShadekitCacheLocator not in _CacheImpl._locator_classes:
    _CacheImpl._locator_classes.insert(0, _ShadekitCacheLocator)


def _start_threads() -> None:
    """Start numba's thread pool with passive OpenMP threads, unless the user or other code chose first."""
    if _parallel._is_initialized or {"NUMBA_THREADING_LAYER", "NUMBA_THREADING_LAYER_PRIORITY"} & set(os.environ):
        return
    saved_priority = _config.THREADING_LAYER_PRIORITY
    saved_policy = os.environ.get("OMP_WAIT_POLICY")
    _config.THREADING_LAYER_PRIORITY = ["omp", "workqueue", "tbb"]
    if saved_policy is None:
        os.environ["OMP_WAIT_POLICY"] = "PASSIVE"  # libgomp reads it once, when numba's OpenMP layer loads it
    try:
        _parallel._launch_threads()
    finally:
        _config.THREADING_LAYER_PRIORITY = saved_priority
        if saved_policy is None:
            del os.environ["OMP_WAIT_POLICY"]


_start_threads()


def _one_thread_per_worker() -> None:
    """Under pytest-xdist, run the kernels on one thread: the workers already share the cores between them.

    Two workers on two cores, each running kernels on two threads beside llvmpipe's own,
    oversubscribe the machine; one numba thread per worker keeps each worker on its core.
    Applies to the importing thread (numba's thread count is per thread) and only when the
    user set no ``NUMBA_NUM_THREADS``; results are the same on any thread count.
    """
    if os.environ.get("PYTEST_XDIST_WORKER") and "NUMBA_NUM_THREADS" not in os.environ:
        numba.set_num_threads(1)


_one_thread_per_worker()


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


def jit(**options: Any) -> Callable[[Callable[..., Any]], Any]:
    """``numba.njit`` with shadekit's on-disk cache: the decorator of every shadekit kernel.

    Kernels must live in shadekit's own source files (the cache is keyed by them). The cache
    is numba's, reading its files with :class:`_TolerantCacheFile` (set where numba's
    ``Dispatcher.enable_caching`` sets its own, the dispatcher's one cache attribute), and
    compiling through :class:`_Dispatcher`. Nothing is compiled until a kernel's first call.

    Examples
    --------
    >>> decorate = jit(parallel=True, nogil=True)  # then ``@decorate`` on a function of a shadekit module
    >>> callable(decorate)
    True
    """

    def decorate(func: Callable[..., Any]) -> Any:
        dispatcher = _Dispatcher(
            py_func=func, locals={}, targetoptions={**options, "nopython": True, "boundscheck": None}
        )
        dispatcher._cache = _TolerantFunctionCache(dispatcher.py_func)
        return dispatcher

    return decorate
