"""numba's set-up in one place: the on-disk kernel cache, the threading layer, the inliner
(inliner.py, installed with the threading layer), and launches.

- ``configure(cache_dir)`` points numba's cache at ``<dir>/<tag>``, where the tag hashes the kernel
  sources (numba keys a cache on the decorated function's own file only, so an edit to a callee in
  another file would otherwise load stale code). It falls back to the user cache directory, then to
  a temporary one, then disables caching with a console note; it never raises. Call it before any
  kernel module is imported; kernels decorated earlier through ``njit`` are re-pointed.
- ``njit`` is numba.njit with ``cache`` on when a cache directory is usable. Kernels use it, not
  numba.njit, so the cache set-up applies to them.
- ``parallel_launch(threads)`` serialises parallel launches (two concurrent launches on numba's
  ``workqueue`` layer kill the process) and sets the launching thread's thread count.

This module imports numba only when a kernel is decorated or launched: register() stays cheap.
"""
import contextlib
import hashlib
import importlib.metadata
import os
import sys
import tempfile
import threading
from pathlib import Path

_CORE = Path(__file__).resolve().parent.parent
_TAGGED_SOURCES = ("kernel", "device/embree.py")     # what compiled kernels are made of, under core/

_LAUNCH_LOCK = threading.RLock()
_state = {"configured": False, "cache_dir": None, "layer": None}
_dispatchers = []
_user_cache_env = os.environ.get("NUMBA_CACHE_DIR") or None


def _note(message):
    print(f"Ovtigre: {message}", file=sys.stderr)


def user_cache_dir():
    """The per-user cache directory for Ovtigre's kernels on this platform."""
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA") or os.path.join(os.path.expanduser("~"), "AppData", "Local")
    elif sys.platform == "darwin":
        base = os.path.join(os.path.expanduser("~"), "Library", "Caches")
    else:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "ovtigre", "numba")


def cache_tag():
    """A short hash of the kernel sources and the embreex version they are compiled against."""
    h = hashlib.sha1()
    for name in _TAGGED_SOURCES:
        root = _CORE / name
        files = sorted(root.rglob("*.py")) if root.is_dir() else [root]
        for f in files:
            h.update(f.relative_to(_CORE).as_posix().encode())
            h.update(f.read_bytes())
    try:
        h.update(importlib.metadata.version("embreex").encode())
    except importlib.metadata.PackageNotFoundError:
        pass
    return "k-" + h.hexdigest()[:12]


def _writable(path):
    try:
        os.makedirs(path, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
        return True
    except OSError:
        return False


def _prune_stale(base, keep, max_age_s=7 * 86400):
    """Remove caches of other kernel versions beside ``keep`` unused for a week (best effort; a
    week, not at once, so two checkouts or Blender versions in use do not evict each other)."""
    import shutil
    import time
    try:
        for entry in os.scandir(base):
            if (entry.is_dir() and entry.name.startswith("k-") and entry.name != keep
                    and time.time() - entry.stat().st_mtime > max_age_s):
                shutil.rmtree(entry.path, ignore_errors=True)
    except OSError:
        pass


def configure(cache_dir=None):
    """Choose the kernel cache directory: ``cache_dir``, else NUMBA_CACHE_DIR as the user set it,
    else ``user_cache_dir()``, else a temporary directory; the first writable one wins. Returns the
    directory used (``<base>/<cache_tag()>``), or None when caching is off. Never raises."""
    chosen = None
    try:
        tag = cache_tag()
        candidates = [c for c in (cache_dir, _user_cache_env, user_cache_dir(),
                                  os.path.join(tempfile.gettempdir(), "ovtigre-numba")) if c]
        for base in candidates:
            # A child process (a farm worker) inherits NUMBA_CACHE_DIR as its parent set it, tagged.
            path = base if os.path.basename(os.path.normpath(base)) == tag else os.path.join(base, tag)
            if _writable(path):
                chosen = path
                os.utime(path)                      # marks it in use for _prune_stale
                _prune_stale(os.path.dirname(path), tag)
                break
            _note(f"kernel cache directory {base} is not writable; trying the next one")
        else:
            _note("no writable kernel cache directory: kernels compile at every start")
    except Exception as exc:        # registering must never fail because of the cache
        _note(f"kernel cache disabled ({type(exc).__name__}: {exc})")
        chosen = None
    _apply_cache_dir(chosen)
    return chosen


def _apply_cache_dir(path):
    _state["configured"] = True
    _state["cache_dir"] = path
    if path:
        os.environ["NUMBA_CACHE_DIR"] = path
    else:
        os.environ.pop("NUMBA_CACHE_DIR", None)
    config = sys.modules.get("numba.core.config")
    if config is not None:
        config.CACHE_DIR = path or ""
    for dispatcher in _dispatchers:
        _set_caching(dispatcher)


def cache_dir():
    """The directory kernels are cached in (configuring the default one if nobody did), or None."""
    if not _state["configured"]:
        configure()
    return _state["cache_dir"]


def _set_caching(dispatcher):
    from numba.core.caching import NullCache
    if _state["cache_dir"]:
        try:
            dispatcher.enable_caching()
            return
        except RuntimeError as exc:          # numba found no usable locator after all
            _note(f"kernel {dispatcher.py_func.__qualname__} will not be cached: {exc}")
    dispatcher._cache = NullCache()


def numba_module():
    """numba, imported with the threading layer chosen (before the first parallel launch)."""
    import numba
    if _state["layer"] is None:
        _state["layer"] = choose_threading_layer(numba)
        from . import inliner
        inliner.install(numba)
    return numba


def _tbb_loads():
    try:
        from numba.np.ufunc import parallel
        parallel._check_tbb_version_compatible()
        from numba.np.ufunc import tbbpool  # noqa: F401  (needs a libtbb, e.g. Blender's, loaded or findable)
        return True
    except Exception:
        return False


def choose_threading_layer(numba):
    """tbb where a compatible TBB loads (inside Blender, whose TBB is already loaded), else
    workqueue, safe here because launches go through the launch lock; omp is avoided (its
    spin-waiting slowed embreex's thread pool 5x, and macOS wheels ship no libomp). A layer the user
    chose with NUMBA_THREADING_LAYER is kept, as is the one of an already started thread pool."""
    from numba.np.ufunc import parallel
    if parallel._is_initialized:
        return numba.threading_layer()
    if os.environ.get("NUMBA_THREADING_LAYER"):
        return numba.config.THREADING_LAYER
    layer = "tbb" if _tbb_loads() else "workqueue"
    numba.config.THREADING_LAYER = layer
    return layer


def njit(*args, allocates=False, **options):
    """numba.njit with ``cache=True`` by default when a cache directory is usable; as ``@njit`` or
    ``@njit(parallel=True, ...)``.

    Kernels compile without numba's reference counting: it puts an atomic increment and decrement
    around every array read from a table's named tuple and passed down a call chain, which cost the
    megakernel 2.8x its speed. Kernels read arrays that the host owns and keeps alive for the
    launch; a function that creates arrays (np.zeros) says ``allocates=True``."""
    if len(args) == 1 and callable(args[0]) and not options and not allocates:
        return njit(**options)(args[0])
    numba = numba_module()
    caching = options.pop("cache", True)
    cache_dir()

    def decorate(fn):
        dispatcher = numba.njit(*args, cache=False, _nrt=allocates, **{"error_model": "numpy", **options})(fn)
        if caching:
            _dispatchers.append(dispatcher)
            _set_caching(dispatcher)
        return dispatcher
    return decorate


def set_threads(threads=0):
    """Threads for the calling thread's next parallel launch: ``threads``, or all cores for 0 (as
    scene.ovtigre.threads). numba counts threads per launching thread. Returns the count set."""
    numba = numba_module()
    limit = numba.config.NUMBA_NUM_THREADS
    count = limit if threads <= 0 else min(int(threads), limit)
    numba.set_num_threads(count)
    return count


@contextlib.contextmanager
def parallel_launch(threads=0):
    """Hold the launch lock and set the thread count around a parallel kernel call."""
    with _LAUNCH_LOCK:
        yield set_threads(threads)
