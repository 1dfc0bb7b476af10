"""numba for shadekit's kernels: their on-disk cache and their threads, set up for shadekit alone.

Every compiled module of shadekit decorates its kernels with :func:`jit`; importing this module
changes nothing that other code in the process sees:

- **The cache.** Compiled kernels are cached on disk in :func:`cache_dir`
  (``$XDG_CACHE_HOME/shadekit/numba``, by default ``~/.cache/shadekit/numba``), not in the
  installed package: files written there at run time would outlive ``pip uninstall`` and turn the
  leftover folder into a namespace package that shadows a later (editable) install. A cache
  locator that answers only for shadekit's own source files does this; numba's global
  ``CACHE_DIR`` is left alone, and a user's ``NUMBA_CACHE_DIR`` wins.
- **A corrupt cache.** A cache file that cannot be read back (truncated, overwritten, from a
  crashed writer) is a cache miss: the kernel is compiled again and the entry written anew,
  instead of numba's ``UnpicklingError`` (see :class:`_TolerantCacheFile`).
- **The threads.** numba starts its worker threads once per process. When shadekit is the first
  to start them (and the user chose no threading layer), it starts them with OpenMP, passively
  waiting: pymeshlab bundles a TBB too old for numba (a warning on every parallel start), and
  spinning OpenMP threads take the cores from VTK's CPU renderer in the same process. The
  environment variable and numba's layer priority are restored right after, so child processes
  and numba's later settings are as the user left them. This is the one process-wide effect:
  numba's thread pool is one per process by design.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba
from numba.core import caching
from numba.np.ufunc import parallel as _parallel

PACKAGE_DIR = Path(__file__).resolve().parent
_config: Any = numba.config  # numba's settings are set from the environment at import: untyped
# numba 0.61 made these two names public; older releases have them with a leading underscore
_caching: Any = caching
_CacheImpl: Any = getattr(_caching, "CacheImpl", None) or _caching._CacheImpl
_UserProvidedCacheLocator: Any = (
    getattr(_caching, "UserProvidedCacheLocator", None) or _caching._UserProvidedCacheLocator
)


def cache_dir() -> Path:
    """The folder of shadekit's compiled-kernel cache (``$NUMBA_CACHE_DIR`` when the user set it).

    Examples
    --------
    >>> cache_dir().is_absolute()
    True
    """
    if _config.CACHE_DIR:
        return Path(_config.CACHE_DIR)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "shadekit" / "numba"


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


def jit(**options: Any) -> Callable[[Callable[..., Any]], Any]:
    """``numba.njit`` with shadekit's on-disk cache: the decorator of every shadekit kernel.

    Kernels must live in shadekit's own source files (the cache is keyed by them). The cache
    is numba's, reading its files with :class:`_TolerantCacheFile` (set where numba's
    ``Dispatcher.enable_caching`` sets its own, the dispatcher's one cache attribute).

    Examples
    --------
    >>> decorate = jit(parallel=True, nogil=True)  # then ``@decorate`` on a function of a shadekit module
    >>> callable(decorate)
    True
    """

    def decorate(func: Callable[..., Any]) -> Any:
        dispatcher = numba.njit(**options)(func)
        dispatcher._cache = _TolerantFunctionCache(dispatcher.py_func)
        return dispatcher

    return decorate
