"""The depsgraph translated per datablock and kept: the final render translates everything once, the
viewport keeps a ``SceneExport`` between edits and re-translates only what ``depsgraph.updates``
names (as BlendLuxCore's exporter keeps its cache with a change mask).

- a material edit re-translates that material into its table slot (its program is recompiled);
- a lamp or world edit re-translates the lamps or the world;
- a transform re-places the cached object-space meshes; only an object whose geometry changed is
  converted to a mesh again;
- a camera or view change translates nothing (the viewport passes its view to the renderer).

``update`` returns the change mask; ``exports`` counts the translations of each kind, for the
viewport's tests and stats.
"""
from collections import Counter

from ...core import Scene
from .camera import sync_camera
from .lights import sync_light
from .log import SyncLog
from .materials import MaterialCache
from .mesh import MeshCollector
from .world import sync_world

GEOMETRY = 1       # triangles moved, appeared or changed: the accelerator is rebuilt
MATERIALS = 2
LIGHTS = 4
WORLD = 8
CAMERA = 16        # the scene camera (the viewport's camera view follows it)
INSTANCES = 32     # asked of the depsgraph: which objects are there (a scene or collection update)


def _kind(idb):
    """The export a changed datablock calls for (None: nothing of ours reads it)."""
    import bpy
    if isinstance(idb, bpy.types.Material):
        return MATERIALS
    if isinstance(idb, bpy.types.Light):
        return LIGHTS
    if isinstance(idb, bpy.types.World):
        return WORLD
    if isinstance(idb, bpy.types.NodeTree) and idb.is_embedded_data:  # a material's own tree: its update follows
        return None
    if isinstance(idb, (bpy.types.Image, bpy.types.NodeTree)):      # a texture or a node group: its users
        return MATERIALS | WORLD
    if isinstance(idb, (bpy.types.Scene, bpy.types.Collection)):     # perhaps objects added, removed or hidden
        return INSTANCES
    return None


class SceneExport:
    """The translated scene: its meshes (object space), materials, lamps and world, and the core Scene
    made of them."""

    def __init__(self, log=None):
        self.log = log or SyncLog()
        self.materials = MaterialCache(self.log)
        self.meshes = MeshCollector(self.materials, self.log)
        self.exports = Counter()
        self.scene = None
        self._instances = None

    # -- translation of each kind ---------------------------------------------------------------------
    @staticmethod
    def _instance_key(depsgraph):
        return tuple((i.object.name_full, i.object.type, i.is_instance) for i in depsgraph.object_instances)

    def _geometry(self, depsgraph):
        """The instances' meshes, placed (each converted only where not cached)."""
        self._instances = self._instance_key(depsgraph)
        self.meshes.view_layer, self.meshes.scene = depsgraph.view_layer_eval, depsgraph.scene_eval
        self.meshes.light_groups = light_groups(depsgraph)
        self.meshes.begin()
        for inst in depsgraph.object_instances:
            if inst.object.type in MeshCollector.TYPES:
                self.meshes.add(inst)
        self.exports["mesh"] = self.meshes.conversions
        return self.meshes.arrays()

    def _lights(self, depsgraph):
        self.exports["lights"] += 1
        groups = light_groups(depsgraph)
        return [light for inst in depsgraph.object_instances if inst.object.type == "LIGHT"
                for light in [sync_light(inst.object, inst.matrix_world, self.log, groups, self.materials.library)]
                if light is not None]

    def _world(self, scene, depsgraph):
        self.exports["world"] += 1
        return sync_world(scene.world, self.log, self.materials.library, light_groups(depsgraph), depsgraph.view_layer,
                          scene)

    def build(self, depsgraph, width, height, camera=None):
        """Translate everything; the core Scene, seen through ``camera`` (a core Camera), else through
        the scene camera. Raises SyncError where no render is possible (no camera)."""
        scene = _scene(depsgraph)
        camera = camera if camera is not None else sync_camera(scene, width, height, self.log)
        arrays, lights = self._geometry(depsgraph), self._lights(depsgraph)
        world = self._world(scene, depsgraph)
        self.scene = Scene(arrays["vertices"], arrays["triangles"], arrays["material_ids"], self.materials.table,
                           normals=arrays["normals"], uvs=arrays["uvs"], lights=lights, world=world,
                           camera=camera, ray_visibility=arrays["ray_visibility"], attributes=arrays["attributes"],
                           light_groups=tuple(light_groups(depsgraph)), triangle_groups=arrays["triangle_groups"])
        for message in self.scene.report.messages:
            self.log.warn("Scene", message)
        return self.scene

    def update(self, depsgraph, width=None, height=None):
        """Take up ``depsgraph.updates`` (read them inside view_update or a depsgraph handler, before
        Blender clears them); returns the change mask, 0 when nothing we render changed."""
        changed = self.changes(depsgraph)
        self.apply(depsgraph, changed, width, height)
        return changed

    def changes(self, depsgraph):
        """The change mask of ``depsgraph.updates``. Edited materials are translated again here (into
        the material cache only); the core Scene is left alone until ``apply``."""
        changed = 0
        updates = list(depsgraph.updates)
        # A material edit also flags its users' objects as changed geometry, while their mesh data
        # reports a shading change only: such an object is not converted again.
        shading_only = {_key(u.id) for u in updates if not hasattr(u.id, "matrix_world") and not u.is_updated_geometry}
        for u in updates:
            idb = u.id
            if getattr(idb, "type", None) is not None and hasattr(idb, "matrix_world"):     # an object
                changed |= self._object_change(idb, u, shading_only)
                continue
            kind = _kind(idb)
            if kind is None:
                continue
            if kind & MATERIALS:
                changed |= self._retranslate(idb)
            changed |= kind & ~MATERIALS
        if changed & INSTANCES:
            changed &= ~INSTANCES
            if self._instance_key(depsgraph) != self._instances:
                changed |= GEOMETRY | LIGHTS | CAMERA
        return changed

    def _object_change(self, obj, u, shading_only):
        if obj.type == "LIGHT":
            return LIGHTS if (u.is_updated_transform or u.is_updated_geometry or u.is_updated_shading) else 0
        if obj.type == "CAMERA":
            return CAMERA
        if obj.type not in MeshCollector.TYPES:      # an empty instancing a collection, say: its instances move
            return GEOMETRY | LIGHTS if (u.is_updated_transform or u.is_updated_geometry) else 0
        data = getattr(_original(obj), "data", None)
        if u.is_updated_geometry and (data is None or _key(data) not in shading_only):
            self.meshes.forget(obj.name_full)         # modifiers, mesh edits, material slots
            return GEOMETRY
        return GEOMETRY if u.is_updated_transform else 0

    def _retranslate(self, idb):
        """Material ``idb`` (or, for a texture or node group, every material) translated again into
        its slot; a world edit is the world's."""
        import bpy
        if isinstance(idb, bpy.types.Material):
            names = [idb.name_full]
        else:
            names = list(self.materials.names)
        before = self.materials.needs(range(len(self.materials.table)))
        touched = [n for n in names if self.materials.retranslate(n, bpy.data.materials.get(n))]
        self.exports["material"] += len(touched)
        if self.materials.needs(range(len(self.materials.table))) - before:
            self.meshes.forget_all()     # a material reads an attribute no mesh exported yet
            return MATERIALS | GEOMETRY
        return MATERIALS if touched else 0

    def apply(self, depsgraph, changed, width=None, height=None):
        """Bring the core Scene up to date with the change mask ``changed``."""
        if self.scene is None or not changed:
            return
        scene = _scene(depsgraph)
        if changed & GEOMETRY:
            arrays = self._geometry(depsgraph)       # may add slots to the material table: set it first
            self.scene.set_materials(self.materials.table)
            self.scene.set_geometry(arrays["vertices"], arrays["triangles"], arrays["material_ids"],
                                    arrays["normals"], arrays["uvs"], None, arrays["attributes"],
                                    arrays["triangle_groups"], arrays["ray_visibility"])
        elif changed & MATERIALS:
            self.scene.set_materials(self.materials.table)
        if changed & LIGHTS:
            self.scene.set_lights(self._lights(depsgraph))
        if changed & WORLD:
            self.scene.set_world(self._world(scene, depsgraph))
        if changed & CAMERA and width is not None and scene.camera is not None:
            self.scene.camera = sync_camera(scene, width, height, self.log)


def light_groups(depsgraph):
    """{name: index} of the view layer's light groups (Cycles' Combined_<name> passes)."""
    return {g.name: i for i, g in enumerate(getattr(depsgraph.view_layer_eval, "lightgroups", ()))}


def _original(idb):
    return getattr(idb, "original", None) or idb


def _key(idb):
    """A datablock's identity across kinds: a mesh and a material may share a name."""
    idb = _original(idb)
    return type(idb).__name__, idb.name_full


def _scene(depsgraph):
    return depsgraph.scene_eval if hasattr(depsgraph, "scene_eval") else depsgraph.scene
