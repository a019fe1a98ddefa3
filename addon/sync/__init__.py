"""Depsgraph -> core.Scene, one module per kind of Blender data."""
from ...core import Scene
from .camera import sync_camera
from .lights import sync_light
from .log import SyncError, SyncLog
from .materials import MaterialCache
from .mesh import MeshCollector
from .world import sync_world


def sync_scene(depsgraph, width, height, log=None):
    """Translate the evaluated depsgraph; warnings go to ``log``.

    Raises SyncError for what makes a render impossible (no camera).
    """
    log = log or SyncLog()
    scene = depsgraph.scene_eval if hasattr(depsgraph, "scene_eval") else depsgraph.scene
    camera = sync_camera(scene, width, height, log)
    materials = MaterialCache(log)
    meshes = MeshCollector(materials, log)
    lights = []
    for inst in depsgraph.object_instances:
        obj = inst.object
        if obj.type == "LIGHT":
            light = sync_light(obj, inst.matrix_world, log)
            if light is not None:
                lights.append(light)
        elif obj.type in MeshCollector.TYPES:
            meshes.add(inst)
    world = sync_world(scene.world, log, materials.library)
    arrays = meshes.arrays()
    core_scene = Scene(arrays["vertices"], arrays["triangles"], arrays["material_ids"], materials.table,
                       normals=arrays["normals"], uvs=arrays["uvs"], lights=lights, world=world,
                       camera=camera, camera_visible=arrays["camera_visible"], attributes=arrays["attributes"])
    for message in core_scene.report.messages:
        log.warn("Scene", message)
    return core_scene, log


__all__ = ["sync_scene", "SyncLog", "SyncError"]
