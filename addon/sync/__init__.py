"""Depsgraph -> core.Scene, one module per kind of Blender data; export.py keeps them between edits."""
from .camera import sync_camera
from .export import SceneExport
from .log import SyncError, SyncLog


def sync_scene(depsgraph, width, height, log=None):
    """Translate the evaluated depsgraph; warnings go to ``log``.

    Raises SyncError for what makes a render impossible (no camera).
    """
    log = log or SyncLog()
    return SceneExport(log).build(depsgraph, width, height), log


__all__ = ["sync_scene", "sync_camera", "SceneExport", "SyncLog", "SyncError"]
