"""What runs on a Dask worker: open the .blend, sync it with the add-on, render a sample range.

The task functions take plain data (a ``SceneSpec``, which travels as a dict: see client._portable,
and sample indices) and return the core Film, which pickles as its numpy arrays. A worker keeps the
last scene it synced, so the chunks of one job after its first cost no .blend load, sync or BVH
build. bpy is imported here only, lazily, and all work on a worker is serialised by a lock: bpy is
not thread-safe.
"""
import hashlib
import os
import socket
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, replace
from pathlib import Path

_LOCK = threading.Lock()
_CACHE = {"key": None, "renderer": None}


class FarmWorkerError(RuntimeError):
    """A worker could not do its task; the message names the worker."""


@dataclass(frozen=True)
class SceneSpec:
    """The scene a task renders: the .blend as the worker opens it, the frame and CLI overrides."""
    blend: str                      # path on the worker (a shared path), or the name shown when shipped
    frame: int = None               # None: the file's current frame
    settings: tuple = ()            # (name, value) pairs set in scene.ovtigre (the command line's overrides)
    bounce_passes: int = None       # -1 off, K >= 0 passes 0..K; None: the scene's
    threads: int = 0                # embree threads per worker (0: the scene's setting)
    blend_sha256: str = None        # set when the .blend's bytes are shipped with the task

    def at_frame(self, frame):
        return replace(self, frame=frame)

    @property
    def samples(self):
        """The samples the command line asks for; None: the scene's."""
        return dict(self.settings).get("samples")


@dataclass
class TaskResult:
    film: object
    worker: str                     # the worker's address
    render_seconds: float
    load_seconds: float             # .blend load + sync + build (0 when the worker had the scene)


def worker_name():
    try:
        from distributed import get_worker
        return get_worker().address
    except (ImportError, ValueError):
        return f"local process {os.getpid()}"


def _fail(message):
    raise FarmWorkerError(f"worker {worker_name()} on {socket.gethostname()}: {message}")


def _drop_blender_script_paths():
    """A worker process spawned by a parent that had imported bpy inherits Blender's script folders
    (.../bpy/5.x/scripts/modules, ...) on sys.path ahead of the bpy module, and 'import bpy' would find
    Blender's internal package there. bpy puts them back when it loads."""
    if "bpy" in sys.modules:
        return
    def blender_scripts(entry):
        parts = Path(entry).parts
        return "bpy" in parts and "scripts" in parts[parts.index("bpy"):]
    sys.path[:] = [p for p in sys.path if not blender_scripts(p)]


def _import_bpy():
    """bpy with the add-on registered. (A worker without the add-on cannot import this module at all:
    the client's task wrapper reports that.)"""
    _drop_blender_script_paths()
    try:
        import bpy
    except ImportError as e:
        _fail(f"has no bpy module ({e}); install the pinned requirements (README: Render farms)")
    import ovtigre
    if not hasattr(bpy.types.Scene, "ovtigre"):
        ovtigre.register()
    return bpy


def _local_blend(spec, blend_bytes):
    if blend_bytes is None:
        path = Path(spec.blend)
        if not path.is_file():
            _fail(f"cannot open '{spec.blend}': no such file here; put the .blend on a path every worker "
                  "shares, or ship it (--ship-blend)")
        return path
    if hashlib.sha256(blend_bytes).hexdigest() != spec.blend_sha256:
        _fail(f"received a corrupt copy of '{spec.blend}'")
    folder = Path(tempfile.gettempdir()) / "ovtigre-farm"
    folder.mkdir(exist_ok=True)
    path = folder / f"{spec.blend_sha256}.blend"
    if not path.is_file():
        tmp = path.with_suffix(f".{os.getpid()}.part")
        tmp.write_bytes(blend_bytes)
        tmp.replace(path)
    return path


def _apply_overrides(props, spec):
    for name, value in spec.settings:
        setattr(props, name, value)
    if spec.bounce_passes is not None:
        from ovtigre.addon.properties import set_bounce_passes
        set_bounce_passes(props, spec.bounce_passes)


def sync_renderer(bpy, spec, path):
    """Open ``path`` and return a core Renderer for the spec's frame and overrides."""
    from ovtigre.addon.final_render import render_size, render_window
    from ovtigre.addon.properties import core_settings
    from ovtigre.addon.sync import SyncLog, sync_scene
    from ovtigre.core import Renderer
    try:
        bpy.ops.wm.open_mainfile(filepath=str(path))
    except RuntimeError as e:
        _fail(f"cannot open '{spec.blend}': {e}")
    scene = bpy.context.scene
    if scene.camera is None:
        _fail(f"scene '{scene.name}' in '{spec.blend}' has no camera")
    if spec.frame is not None:
        scene.frame_set(spec.frame)
    props = scene.ovtigre
    _apply_overrides(props, spec)
    width, height = render_size(scene)
    core_scene, _ = sync_scene(bpy.context.evaluated_depsgraph_get(), width, height, SyncLog())
    overrides = {"threads": spec.threads} if spec.threads else {}
    return Renderer(core_scene, core_settings(props, **overrides), width, height,
                    render_window(scene, width, height))


def _renderer(spec, blend_bytes):
    """The worker's renderer for ``spec`` (cached) and the seconds spent making it."""
    path = _local_blend(spec, blend_bytes)
    st = path.stat()
    key = (spec, str(path), st.st_mtime_ns, st.st_size)
    if _CACHE["key"] == key:
        return _CACHE["renderer"], 0.0
    if _CACHE["renderer"] is not None:
        _CACHE["renderer"].close()
        _CACHE.update(key=None, renderer=None)
    bpy = _import_bpy()
    t0 = time.perf_counter()
    renderer = sync_renderer(bpy, spec, path)
    _CACHE.update(key=key, renderer=renderer)
    return renderer, time.perf_counter() - t0


def render_chunk(spec, start, end, blend_bytes=None):
    """Task: the film of sample indices [start, end) of the spec's frame (``end`` None: all its samples)."""
    with _LOCK:
        renderer, load = _renderer(spec, blend_bytes)
        t0 = time.perf_counter()
        film, _ = renderer.render_range(start, renderer.settings.samples if end is None else end)
        return TaskResult(film, worker_name(), time.perf_counter() - t0, load)


def render_frame(spec, blend_bytes=None):
    """Task: the whole of one frame, all its samples."""
    return render_chunk(spec, 0, None, blend_bytes)


def scene_samples(spec, blend_bytes=None):
    """Task: the number of samples the scene asks for (when the command line gives none)."""
    with _LOCK:
        return _renderer(spec, blend_bytes)[0].settings.samples
