"""Test scenes built with bpy; each is compared with a cached Cycles reference.

Every builder starts from an empty factory scene and returns it. Resolution is
small on purpose: the comparison works on 4x4 block means.
"""
import math

import bpy
from mathutils import Euler, Matrix

from ovtigre.addon.demo_scene import add_mesh, black_world, build_cornell_box, diffuse_material, node_material

RES = (48, 48)
MAX_BOUNCES = 12


def _empty():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    return bpy.context.scene


def _camera(scene, location, rotation_deg, lens=35.0, ortho_scale=None):
    cam = bpy.data.cameras.new("Camera")
    cam.lens = lens
    if ortho_scale is not None:
        cam.type, cam.ortho_scale = "ORTHO", ortho_scale
    obj = bpy.data.objects.new("Camera", cam)
    obj.location = location
    obj.rotation_euler = Euler([math.radians(a) for a in rotation_deg])
    scene.collection.objects.link(obj)
    scene.camera = obj
    scene.render.resolution_x, scene.render.resolution_y = RES
    scene.render.resolution_percentage = 100
    return obj


def _plane(scene, size=20.0, color=(0.8, 0.8, 0.8)):
    h = size / 2
    return add_mesh(scene, "Plane", [(-h, -h, 0), (h, -h, 0), (h, h, 0), (-h, h, 0)], [(0, 1, 2, 3)],
                    diffuse_material("Ground", color))


def _cube_mesh(name, size):
    h = size / 2
    v = [(x, y, z) for z in (-h, h) for y in (-h, h) for x in (-h, h)]
    f = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(v, [], f)
    mesh.update()
    return mesh


def _cube(scene, name, size, location, color):
    cube = bpy.data.objects.new(name, _cube_mesh(name, size))
    cube.location = location
    cube.data.materials.append(diffuse_material(name + "Mat", color))
    scene.collection.objects.link(cube)
    return cube


def _light(scene, name, kind, location=(0, 0, 0), rotation_deg=(0, 0, 0), **props):
    light = bpy.data.lights.new(name, kind)
    for key, value in props.items():
        setattr(light, key, value)
    obj = bpy.data.objects.new(name, light)
    obj.location = location
    obj.rotation_euler = Euler([math.radians(a) for a in rotation_deg])
    scene.collection.objects.link(obj)
    return obj


def save_without_camera(path):
    """The Cornell box with its camera unset, saved as a .blend (for bad-input tests)."""
    scene = cornell()
    scene.camera = None
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    return path


def cornell():
    return build_cornell_box(_empty(), RES)


def cornell_emissive():
    scene = cornell()
    light = bpy.data.objects["Light"]
    size = light.data.size
    z = light.matrix_world.translation.z
    bpy.data.objects.remove(light)
    mat = node_material("Lamp", "ShaderNodeEmission", Strength=40.0 / (math.pi * size * size))
    h = size / 2
    add_mesh(scene, "LampMesh", [(-h, -h, z), (h, -h, z), (h, h, z), (-h, h, z)], [(0, 1, 2, 3)], mat)
    # Mesh emission is two-sided: a black cap keeps the upper side from lighting the ceiling
    # through a 2 cm slit, a path only BSDF sampling finds (heavy-tailed for any renderer).
    c = h * 1.05
    add_mesh(scene, "LampCap", [(-c, -c, z + 0.005), (c, -c, z + 0.005), (c, c, z + 0.005), (-c, c, z + 0.005)],
             [(0, 1, 2, 3)], diffuse_material("Black", (0.0, 0.0, 0.0)))
    return scene


def sun_plane():
    scene = _empty()
    _plane(scene)
    _cube(scene, "Cube", 1.0, (0, 0, 0.5), (0.3, 0.5, 0.8))
    _light(scene, "Sun", "SUN", rotation_deg=(55, 0, 30), energy=3.0, angle=math.radians(5.0))  # 35 deg elevation
    black_world(scene)
    _camera(scene, (4.0, -4.0, 3.0), (60, 0, 45))
    return scene


def uniform_world():
    scene = _empty()
    _plane(scene)
    bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=0.7, location=(0, 0, 0.7))
    sphere = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    sphere.data.materials.append(diffuse_material("SphereMat", (0.8, 0.3, 0.2)))
    world = black_world(scene)
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.5, 0.6, 0.8, 1.0)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.5
    _camera(scene, (3.0, -3.0, 2.0), (65, 0, 45))
    return scene


def depth_of_field():
    scene = cornell()
    cam = scene.camera.data
    cam.dof.use_dof = True
    cam.dof.focus_distance = 4.2
    cam.dof.aperture_fstop = 0.35
    return scene


def orthographic():
    scene = cornell()
    cam = scene.camera.data
    cam.type, cam.ortho_scale = "ORTHO", 2.3
    return scene


def instances():
    scene = _empty()
    _plane(scene)
    coll = bpy.data.collections.new("Blocks")
    block = bpy.data.objects.new("Block", _cube_mesh("Block", 0.6))
    block.location = (0, 0, 0.3)
    block.data.materials.append(diffuse_material("BlockMat", (0.7, 0.7, 0.2)))
    coll.objects.link(block)
    for i, (x, y, rz) in enumerate(((-1.2, 0.0, 0.0), (0.0, 0.8, 0.5), (1.2, -0.2, 1.0))):
        inst = bpy.data.objects.new(f"Instance{i}", None)
        inst.instance_type, inst.instance_collection = "COLLECTION", coll
        inst.location, inst.rotation_euler = (x, y, 0), (0, 0, rz)
        scene.collection.objects.link(inst)
    _light(scene, "Area", "AREA", (0.5, -0.5, 3.0), shape="RECTANGLE", size=2.0, size_y=1.0, energy=300.0)
    black_world(scene)
    _camera(scene, (0.0, -5.0, 3.0), (60, 0, 0))
    return scene


def _sphere_row(scene, materials):
    for i, mat in enumerate(materials):
        bpy.ops.mesh.primitive_uv_sphere_add(segments=48, ring_count=24, radius=0.45,
                                             location=(1.0 * (i - (len(materials) - 1) / 2), 0, 0.45))
        obj = bpy.context.active_object
        bpy.ops.object.shade_smooth()
        obj.data.materials.append(mat)


def collection_instances(scene, obj, name, placements):
    """Move ``obj`` into a new collection ``name`` (out of the scene) and instance it by one empty
    per (location, rotation in radians) of ``placements``, as Blender's collection instances."""
    source = bpy.data.collections.new(name)
    for c in obj.users_collection:
        c.objects.unlink(obj)
    source.objects.link(obj)
    for i, (location, rotation) in enumerate(placements):
        empty = bpy.data.objects.new(f"{name}{i}", None)
        empty.instance_type, empty.instance_collection = "COLLECTION", source
        empty.location, empty.rotation_euler = location, rotation
        scene.collection.objects.link(empty)
    return source


def _studio(scene, world_color=(0.15, 0.17, 0.2)):
    _plane(scene, color=(0.5, 0.5, 0.5))
    _light(scene, "Key", "AREA", (-1.0, -1.5, 2.5), (40, 0, -30), shape="RECTANGLE", size=1.5, size_y=0.8,
           energy=150.0)
    world = black_world(scene)
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (*world_color, 1.0)
    _camera(scene, (0.0, -3.6, 1.4), (75, 0, 0), lens=40)


def glossy_spheres():
    scene = _empty()
    _studio(scene)
    _sphere_row(scene, [
        node_material("Glossy02", "ShaderNodeBsdfGlossy", Color=(0.8, 0.8, 0.8, 1), Roughness=0.2),
        node_material("Glossy05", "ShaderNodeBsdfGlossy", Color=(0.9, 0.6, 0.3, 1), Roughness=0.5),
        node_material("GlossySS", "ShaderNodeBsdfGlossy", Color=(0.8, 0.8, 0.8, 1), Roughness=0.7,
                       distribution="GGX"),
        node_material("Gold", "ShaderNodeBsdfMetallic", **{"Base Color": (1.0, 0.78, 0.34, 1), "Roughness": 0.3})])
    return scene


def low_poly_gloss():
    """Coarse smooth-shaded spheres (12 x 6 faces, as an artist's low-poly prop), a glossy chrome and a
    varnished Principled one, on the studio floor under a bright overcast world (no lamp, so no sharp
    caustics): near their rims the shading normal's mirror direction of the view falls below the
    facet, where Cycles turns the glossy lobes' normal towards the facet's (ensure_valid_specular_reflection)."""
    scene = _empty()
    _studio(scene, world_color=(0.6, 0.65, 0.7))
    bpy.data.objects.remove(scene.objects["Key"])
    materials = [node_material("Chrome", "ShaderNodeBsdfGlossy", Color=(0.9, 0.9, 0.9, 1), Roughness=0.15),
                 node_material("Varnish", "ShaderNodeBsdfPrincipled",
                               **{"Base Color": (0.5, 0.1, 0.05, 1), "Roughness": 0.15})]
    for i, mat in enumerate(materials):
        bpy.ops.mesh.primitive_uv_sphere_add(segments=12, ring_count=6, radius=0.6,
                                             location=(1.3 * (i - 0.5), 0.3, 0.6))
        obj = bpy.context.active_object
        bpy.ops.object.shade_smooth()
        obj.data.materials.append(mat)
    return scene


def principled_spheres():
    scene = _empty()
    _studio(scene)
    p = "ShaderNodeBsdfPrincipled"
    _sphere_row(scene, [
        node_material("Plastic", p, **{"Base Color": (0.7, 0.1, 0.1, 1), "Roughness": 0.3}),
        node_material("Rough", p, **{"Base Color": (0.2, 0.5, 0.8, 1), "Roughness": 0.8, "IOR": 1.8}),
        node_material("Copper", p, **{"Base Color": (0.95, 0.64, 0.54, 1), "Metallic": 1.0, "Roughness": 0.4}),
        node_material("Half", p, **{"Base Color": (0.8, 0.8, 0.3, 1), "Metallic": 0.5, "Roughness": 0.25,
                                     "Specular IOR Level": 0.8})])
    return scene


def material_preview():
    """Like Blender's material preview: a Principled sphere on a checkered floor under two soft lamps
    and a grey sky, 96 x 96, as the Material tab's preview renders it (bl_use_preview)."""
    scene = _empty()
    floor = _plane(scene, size=8.0)
    tree = floor.data.materials[0].node_tree
    checker = tree.nodes.new("ShaderNodeTexChecker")
    checker.inputs["Scale"].default_value = 8.0
    checker.inputs["Color1"].default_value = (0.8, 0.8, 0.8, 1)
    checker.inputs["Color2"].default_value = (0.2, 0.2, 0.2, 1)
    tree.links.new(checker.outputs["Color"], tree.nodes["Diffuse BSDF"].inputs["Color"])
    _sphere_row(scene, [node_material("Preview", "ShaderNodeBsdfPrincipled",
                                      **{"Base Color": (0.8, 0.3, 0.1, 1), "Roughness": 0.35})])
    _light(scene, "Key", "AREA", (-2.0, -2.0, 3.0), (40, 0, -45), size=2.0, energy=300.0)
    _light(scene, "Fill", "AREA", (2.5, -1.0, 1.5), (70, 0, 60), size=3.0, energy=80.0)
    world = black_world(scene)
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.05, 0.05, 0.05, 1.0)
    _camera(scene, (0.0, -2.6, 1.1), (78, 0, 0), lens=50)
    scene.render.resolution_x = scene.render.resolution_y = 96
    return scene


def glass_spheres():
    scene = _empty()
    _studio(scene)
    _sphere_row(scene, [
        node_material("Clear", "ShaderNodeBsdfGlass", Color=(1, 1, 1, 1), Roughness=0.0, IOR=1.45),
        node_material("Tinted", "ShaderNodeBsdfGlass", Color=(0.6, 0.9, 0.7, 1), Roughness=0.0, IOR=1.8),
        node_material("Frosted", "ShaderNodeBsdfGlass", Color=(1, 1, 1, 1), Roughness=0.15, IOR=1.45,
                       distribution="GGX"),
        node_material("PrincipledGlass", "ShaderNodeBsdfPrincipled",
                       **{"Base Color": (0.9, 0.9, 1.0, 1), "Transmission Weight": 1.0, "Roughness": 0.0,
                          "IOR": 1.5})])
    return scene


def point_lights():
    """Point lights three ways: soft falloff (Cycles' facing disk), a hard sphere, and radius 0."""
    scene = _empty()
    _plane(scene)
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=0.6, location=(0, 0.3, 0.6))
    bpy.ops.object.shade_smooth()
    bpy.context.active_object.data.materials.append(diffuse_material("Ball", (0.7, 0.6, 0.5)))
    for name, loc, radius, soft, energy in (("Soft", (-1.2, -0.6, 1.2), 0.4, True, 120.0),
                                            ("Sphere", (1.3, -0.4, 1.0), 0.25, False, 80.0),
                                            ("Tiny", (0.2, 1.6, 1.8), 0.0, False, 60.0)):
        _light(scene, name, "POINT", loc, energy=energy, shadow_soft_size=radius, use_soft_falloff=soft)
    black_world(scene)
    _camera(scene, (0.0, -4.0, 2.5), (62, 0, 0))
    return scene


def spot_lights():
    """Spots: a hard cone, a blended one with a soft radius, tilted; over a plane with a cube."""
    scene = _empty()
    _plane(scene)
    _cube(scene, "Cube", 0.8, (0.4, 0.5, 0.4), (0.6, 0.7, 0.8))
    for name, loc, rot, size, blend, radius in (("Hard", (-1.0, 0.0, 2.5), (20, 0, 0), 50, 0.0, 0.0),
                                                ("Blended", (1.2, -0.5, 2.2), (-15, 25, 0), 70, 0.5, 0.2)):
        _light(scene, name, "SPOT", loc, rot, energy=300.0, spot_size=math.radians(size), spot_blend=blend,
               shadow_soft_size=radius)
    black_world(scene)
    _camera(scene, (0.0, -4.5, 3.0), (58, 0, 0))
    return scene


def disk_lamps():
    """A disk lamp and a tilted ellipse lamp, one of them scaled, over a plane with a cube."""
    scene = _empty()
    _plane(scene)
    _cube(scene, "Cube", 0.8, (0.4, 0.5, 0.4), (0.6, 0.7, 0.8))
    _light(scene, "Disk", "AREA", (-1.0, -0.3, 2.2), (15, -10, 0), shape="DISK", size=1.0, energy=120.0)
    ellipse = _light(scene, "Ellipse", "AREA", (1.1, 0.4, 1.8), (-20, 35, 30), shape="ELLIPSE", size=1.2,
                     size_y=0.4, energy=90.0, color=(1.0, 0.8, 0.6))
    ellipse.scale = (1.0, 1.5, 1.0)
    black_world(scene)
    _camera(scene, (0.0, -4.5, 3.0), (58, 0, 0))
    return scene


def cornell_clamped():
    """The Cornell box with both sample clamps on (see CLAMPS): both engines must clamp alike."""
    scene = cornell()
    scene["ovtigre_test_scene"] = "cornell_clamped"
    return scene


def cornell_direct():
    """The Cornell box at max bounces 0 (Cycles) against Ovtigre's DIRECT method: local illumination."""
    scene = cornell()
    scene["ovtigre_test_scene"] = "cornell_direct"
    return scene


def _emission_material(name, strength, color=(1.0, 1.0, 1.0)):
    return node_material(name, "ShaderNodeEmission", Color=(*color, 1.0), Strength=strength)


def emissive_sphere_wall():
    """A 1 cm, very bright emissive sphere 2 cm in front of a diffuse wall: next-event estimation at
    short range (shadow rays must not stop on the emitter they aim at). Nothing else reflects light
    back onto the wall, so the image is direct light only."""
    scene = _empty()
    add_mesh(scene, "Wall", [(-3, 1, -2), (3, 1, -2), (3, 1, 3), (-3, 1, 3)], [(0, 1, 2, 3)],
             diffuse_material("WallMat", (0.8, 0.8, 0.8)))
    bpy.ops.mesh.primitive_uv_sphere_add(segments=16, ring_count=8, radius=0.01, location=(0.0, 0.97, 0.6))
    bpy.context.active_object.data.materials.append(_emission_material("Bulb", 2000.0))
    black_world(scene)
    _camera(scene, (0.05, 0.5, 0.65), (90, 0, 0), lens=30)
    return scene


def ceiling_panel():
    """The Cornell box lit by a two-sided emissive quad 5 cm below the ceiling, with no cap: the way
    people model a ceiling panel. Its upper side lights the ceiling above it, which lights the room
    through the gap."""
    scene = cornell()
    light = bpy.data.objects["Light"]
    size = light.data.size
    bpy.data.objects.remove(light)
    h, z = size / 2, 1.95
    add_mesh(scene, "Panel", [(-h, -h, z), (h, -h, z), (h, h, z), (-h, h, z)], [(0, 1, 2, 3)],
             _emission_material("PanelMat", 40.0 / (math.pi * size * size)))
    return scene


def light_groups():
    """Light groups as a lighting artist sets them up: the studio's key area lamp and a glowing
    panel in "key", a warm rim point lamp in "rim", the world in "ambient", a fill spot in no group,
    and a group nothing is in ("spare"); two diffuse spheres and a rough Principled one to light
    (no sharp glossy lobe: a small lamp's caustics would make the passes' estimators heavy-tailed)."""
    scene = _empty()
    _studio(scene)
    layer = scene.view_layers[0]
    for name in ("key", "rim", "ambient", "spare"):
        layer.lightgroups.add(name=name)
    scene.objects["Key"].lightgroup = "key"
    scene.world.lightgroup = "ambient"
    rim = _light(scene, "Rim", "POINT", (1.6, 1.4, 1.3), energy=120.0, shadow_soft_size=0.4,
                 color=(1.0, 0.7, 0.45))
    rim.lightgroup = "rim"
    _light(scene, "Fill", "SPOT", (1.8, -2.0, 2.0), (55, 0, 40), energy=200.0, spot_size=math.radians(50),
           shadow_soft_size=0.2)
    bpy.ops.mesh.primitive_plane_add(size=0.6, location=(-1.4, 0.8, 0.6), rotation=(math.radians(90), 0,
                                                                                   math.radians(35)))
    panel = bpy.context.active_object
    panel.name, panel.lightgroup = "Panel", "key"
    panel.data.materials.append(_emission_material("PanelGlow", 6.0))
    _sphere_row(scene, [diffuse_material("White", (0.8, 0.8, 0.8)), diffuse_material("Red", (0.7, 0.15, 0.1)),
                        node_material("Plastic", "ShaderNodeBsdfPrincipled",
                                      **{"Base Color": (0.2, 0.4, 0.8, 1), "Roughness": 0.6})])
    return scene


def mirrored_glass_cylinder():
    """A smooth glass cylinder mirrored by scale z = -1 (as Blender's Mirror tools leave it), standing
    2 cm above the ground: a cap lying in the ground's plane would make the first hit there a tie."""
    scene = _empty()
    _studio(scene)
    bpy.ops.mesh.primitive_cylinder_add(vertices=32, radius=0.6, depth=1.2, location=(0.0, 0.0, 0.62))
    obj = bpy.context.active_object
    obj.scale = (1.0, 1.0, -1.0)
    obj.data.materials.append(node_material("CylGlass", "ShaderNodeBsdfGlass", Color=(1, 1, 1, 1),
                                             Roughness=0.0, IOR=1.45))
    return scene


def principled_cube():
    """A white Principled cube at roughness 0.5 under a point light: the dielectric layer over diffuse."""
    scene = _empty()
    _plane(scene, color=(0.5, 0.5, 0.5))
    cube = bpy.data.objects.new("Cube", _cube_mesh("Cube", 1.0))
    cube.location, cube.rotation_euler = (0.0, 0.0, 0.5), (0.0, 0.0, math.radians(30))
    cube.data.materials.append(node_material("WhitePrincipled", "ShaderNodeBsdfPrincipled",
                                              **{"Base Color": (1, 1, 1, 1), "Roughness": 0.5}))
    scene.collection.objects.link(cube)
    _light(scene, "Point", "POINT", (1.2, -1.6, 2.4), energy=300.0, shadow_soft_size=0.1)
    black_world(scene)
    _camera(scene, (0.0, -3.5, 2.2), (65, 0, 0), lens=35)
    return scene


def transparent_film():
    """Three spheres on a floor in a blue world under a key light, with Film > Transparent: the world
    lights the scene and is hidden from the camera (alpha 0 beyond the floor)."""
    scene = _empty()
    _studio(scene, world_color=(0.3, 0.5, 0.8))
    _sphere_row(scene, [
        node_material("Matte", "ShaderNodeBsdfDiffuse", Color=(0.8, 0.6, 0.4, 1)),
        node_material("Shiny", "ShaderNodeBsdfGlossy", Color=(0.8, 0.8, 0.8, 1), Roughness=0.3),
        node_material("Plastic", "ShaderNodeBsdfPrincipled", **{"Base Color": (0.2, 0.5, 0.3, 1), "Roughness": 0.4})])
    scene.render.film_transparent = True
    return scene


def transparent_glass():
    """Film > Transparent with Cycles' Transparent Glass, as for compositing a product over a plate:
    a smooth glass sphere (the background through it is transparent), a frosted one (roughness 0.5,
    above the 0.1 threshold: it stays opaque; a sharper lobe makes the lights-only invariant's
    estimate through it heavy-tailed) and a matte one, floating in a blue world under a key
    light, before a backdrop card that covers the lower half of the view: the glass refracts the card
    below and the transparent background above."""
    scene = _empty()
    add_mesh(scene, "Card", [(-3, 1.5, -2.5), (3, 1.5, -2.5), (3, 1.5, 0.45), (-3, 1.5, 0.45)], [(0, 1, 2, 3)],
             diffuse_material("CardGrey", (0.6, 0.6, 0.6)))
    p = "ShaderNodeBsdfPrincipled"
    _sphere_row(scene, [
        node_material("ClearGlass", p, **{"Roughness": 0.0, "Transmission Weight": 1.0, "IOR": 1.5}),
        node_material("FrostedGlass", p, **{"Roughness": 0.5, "Transmission Weight": 1.0, "IOR": 1.5}),
        node_material("Matte", "ShaderNodeBsdfDiffuse", Color=(0.8, 0.6, 0.4, 1))])
    # A broad key: a small lamp's grazing reflections off the glass silhouettes are rare bright paths.
    _light(scene, "Key", "AREA", (-1.0, -1.5, 2.5), (40, 0, -30), size=4.0, energy=300.0)
    world = black_world(scene)
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.3, 0.5, 0.8, 1.0)
    _camera(scene, (0.0, -3.0, 0.45), (90, 0, 0), lens=40)
    scene.render.film_transparent = True
    scene.cycles.film_transparent_glass = True
    scene.cycles.film_transparent_roughness = 0.1
    return scene


ROOM = (2.0, 2.0, 2.5)          # half width, half depth, height of the rooms below


def _room(scene, wall, floor, window=None):
    """A closed room x in [-2, 2], y in [-2, 2], z in [0, 2.5], each wall running 5 cm past its
    neighbours as a modeller closes a room; ``window`` (x0, x1, z0, z1) cuts a hole in the wall at y = +2."""
    x, y, z = ROOM
    e = 0.05

    def quad(name, corners, mat):
        add_mesh(scene, name, corners, [(0, 1, 2, 3)], mat)

    quad("Floor", [(-x - e, -y - e, 0), (x + e, -y - e, 0), (x + e, y + e, 0), (-x - e, y + e, 0)], floor)
    quad("Ceiling", [(-x - e, -y - e, z), (-x - e, y + e, z), (x + e, y + e, z), (x + e, -y - e, z)], wall)
    quad("Back", [(-x - e, -y, -e), (-x - e, -y, z + e), (x + e, -y, z + e), (x + e, -y, -e)], wall)
    quad("Left", [(-x, -y - e, -e), (-x, y + e, -e), (-x, y + e, z + e), (-x, -y - e, z + e)], wall)
    quad("Right", [(x, -y - e, -e), (x, -y - e, z + e), (x, y + e, z + e), (x, y + e, -e)], wall)
    if window is None:
        quad("Front", [(-x - e, y, -e), (x + e, y, -e), (x + e, y, z + e), (-x - e, y, z + e)], wall)
        return
    wx0, wx1, wz0, wz1 = window
    for name, (a0, a1, b0, b1) in {"WallL": (-x - e, wx0, -e, z + e), "WallR": (wx1, x + e, -e, z + e),
                                   "Sill": (wx0, wx1, -e, wz0), "Lintel": (wx0, wx1, wz1, z + e)}.items():
        quad(name, [(a0, y, b0), (a1, y, b0), (a1, y, b1), (a0, y, b1)], wall)


def window_room():
    """A dim room lit through a window by the sky and a 10-degree sun, with a glossy floor: very uneven
    noise (the sky seen through the window converges at once, the sunlit patch soon; the floor's
    reflection of the window and the walls lit by bounced light slowly), the scene adaptive sampling is
    for. The sun is wide enough for BSDF sampling alone to find it, as the invariant tests need."""
    scene = _empty()
    floor = node_material("Varnish", "ShaderNodeBsdfPrincipled",
                          **{"Base Color": (0.35, 0.22, 0.12, 1), "Roughness": 0.15})
    _room(scene, diffuse_material("Plaster", (0.7, 0.7, 0.68)), floor, window=(-0.6, 0.6, 0.8, 1.8))
    _light(scene, "Sun", "SUN", rotation_deg=(60, 0, 170), energy=4.0, angle=math.radians(10.0))
    world = black_world(scene)
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.55, 0.7, 1.0, 1.0)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 3.0
    _camera(scene, (1.3, -1.8, 1.3), (85, 0, 22), lens=22)
    return scene


def lamp_room(count=1000, seed=7):
    """A closed room lit by ``count`` small lamps of many colours and powers: 60% spheres (radius 3 cm)
    hanging in its upper half, 40% square area lamps (8 cm) on the ceiling facing down; a cube on the
    floor casts their shadows. The scene the light tree is for: each point sees a few lamps that matter
    among a thousand."""
    import numpy as np
    rng = np.random.default_rng(seed)
    scene = _empty()
    _room(scene, diffuse_material("Walls", (0.6, 0.6, 0.6)), diffuse_material("Boards", (0.5, 0.4, 0.3)))
    _cube(scene, "Block", 0.8, (0.3, 0.4, 0.4), (0.7, 0.3, 0.2))
    x, y, z = ROOM
    for i in range(count):
        color = tuple(0.4 + 0.6 * rng.random(3))
        energy = float(10 ** rng.uniform(-1.0, 0.5))            # 0.1 to 3 W
        if i % 5 < 3:
            loc = (rng.uniform(-x + 0.2, x - 0.2), rng.uniform(-y + 0.2, y - 0.2), rng.uniform(1.3, z - 0.15))
            _light(scene, f"Bulb{i:04d}", "POINT", loc, color=color, energy=energy, shadow_soft_size=0.03)
        else:
            loc = (rng.uniform(-x + 0.1, x - 0.1), rng.uniform(-y + 0.1, y - 0.1), z - 0.01)
            _light(scene, f"Panel{i:04d}", "AREA", loc, color=color, energy=energy, size=0.08)
    black_world(scene)
    _camera(scene, (1.6, -1.7, 1.2), (80, 0, 40), lens=20)
    return scene


def lamp_options():
    """Cycles' per-lamp options on a cube on a floor: a key area lamp that casts no shadow (its light
    passes through the cube), a sphere lamp with Multiple Importance off (found by light samples only),
    and a fill lamp whose Spread narrows it to a 50-degree beam."""
    scene = _empty()
    _plane(scene, color=(0.6, 0.6, 0.6))
    _cube(scene, "Cube", 1.0, (0.0, 0.0, 0.5), (0.3, 0.5, 0.8))
    key = _light(scene, "Key", "AREA", (-1.2, -0.8, 2.6), (25, -25, 0), size=1.0, energy=120.0)
    key.data.use_shadow = False
    bulb = _light(scene, "Bulb", "POINT", (1.3, 0.9, 1.6), energy=150.0, shadow_soft_size=0.25)
    bulb.data.cycles.use_multiple_importance_sampling = False
    _light(scene, "Fill", "AREA", (1.5, -1.5, 2.0), (40, 30, 20), size=0.6, energy=40.0, spread=math.radians(50))
    black_world(scene)
    _camera(scene, (3.2, -3.6, 2.8), (62, 0, 42))
    return scene


def lamp_visibility():
    """Per-lamp Ray Visibility as a product shot uses it: a key lamp that lights the surfaces but
    leaves no highlight (Glossy off), a rim lamp that only draws highlights (Diffuse off), and a sun
    whose light does not pass through glass (Transmission off), over a coated red sphere, rough
    gold, glass and a matte sphere on a grey floor."""
    scene = _empty()
    _plane(scene, color=(0.5, 0.5, 0.5))
    p = "ShaderNodeBsdfPrincipled"
    _sphere_row(scene, [
        node_material("Coated", p, **{"Base Color": (0.7, 0.1, 0.1, 1), "Roughness": 0.2}),
        node_material("Gold", p, **{"Base Color": (0.95, 0.7, 0.35, 1), "Metallic": 1.0, "Roughness": 0.3}),
        node_material("Glass", p, **{"Roughness": 0.0, "Transmission Weight": 1.0, "IOR": 1.45}),
        node_material("Matte", p, **{"Base Color": (0.8, 0.8, 0.8, 1), "Roughness": 1.0,
                                     "Specular IOR Level": 0.0})])
    key = _light(scene, "Key", "AREA", (-1.0, -1.5, 2.5), (40, 0, -30), size=1.5, energy=150.0)
    key.visible_glossy = False
    rim = _light(scene, "Rim", "AREA", (1.5, 1.5, 1.5), (-60, 0, 135), size=1.0, energy=120.0)
    rim.visible_diffuse = False
    sun = _light(scene, "Sun", "SUN", rotation_deg=(35, 0, 60), energy=2.0, angle=0.1)
    sun.visible_transmission = False
    world = black_world(scene)
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.05, 0.05, 0.06, 1.0)
    _camera(scene, (0.0, -3.6, 1.4), (75, 0, 0), lens=40)
    return scene


def beckmann_spheres():
    """Beckmann reflection, as Blender's Glossy and Metallic BSDFs offer it: a satin and a rough
    Glossy BSDF, and a brushed (anisotropic) Metallic one, with a GGX Glossy sphere to set them
    against, in the studio."""
    scene = _empty()
    _studio(scene)
    g, m = "ShaderNodeBsdfGlossy", "ShaderNodeBsdfMetallic"
    _sphere_row(scene, [
        node_material("BeckmannSatin", g, Color=(0.9, 0.75, 0.5, 1), Roughness=0.3, distribution="BECKMANN"),
        node_material("BeckmannRough", g, Color=(0.8, 0.8, 0.8, 1), Roughness=0.7, distribution="BECKMANN"),
        node_material("BeckmannBrushed", m, **{"Base Color": (0.95, 0.64, 0.54, 1), "Roughness": 0.4,
                                              "Anisotropy": 0.7}, distribution="BECKMANN"),
        node_material("GGXSatin", g, Color=(0.9, 0.75, 0.5, 1), Roughness=0.3, distribution="GGX")])
    return scene


def beckmann_glass():
    """Beckmann microfacets on glass, as the Glass and Refraction BSDFs offer them: a frosted Glass
    BSDF, a Refraction BSDF added to a dim Glossy one (a rough window pane's look), and a GGX Glass
    BSDF of the same roughness to set them against, in the studio."""
    scene = _empty()
    _studio(scene)
    mixed = bpy.data.materials.new("BeckmannRefraction")
    mixed.use_nodes = True
    tree = mixed.node_tree
    tree.nodes.clear()
    refraction = tree.nodes.new("ShaderNodeBsdfRefraction")
    refraction.distribution = "BECKMANN"
    for name, value in (("Color", (0.85, 0.95, 0.9, 1)), ("Roughness", 0.4), ("IOR", 1.33)):
        refraction.inputs[name].default_value = value
    glossy = tree.nodes.new("ShaderNodeBsdfGlossy")
    glossy.inputs["Color"].default_value = (0.1, 0.1, 0.1, 1)
    glossy.inputs["Roughness"].default_value = 0.4
    add = tree.nodes.new("ShaderNodeAddShader")
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    tree.links.new(refraction.outputs[0], add.inputs[0])
    tree.links.new(glossy.outputs[0], add.inputs[1])
    tree.links.new(add.outputs[0], out.inputs["Surface"])
    g = "ShaderNodeBsdfGlass"
    _sphere_row(scene, [
        node_material("BeckmannFrost", g, Color=(0.95, 0.9, 0.85, 1), Roughness=0.3, IOR=1.5, distribution="BECKMANN"),
        mixed,
        node_material("GGXFrost", g, Color=(0.95, 0.9, 0.85, 1), Roughness=0.3, IOR=1.5, distribution="GGX")])
    return scene


def object_visibility():
    """Object > Visibility as artists use it, in the studio around a satin chrome sphere: a sphere
    hidden from the camera (seen in the chrome, casting its shadow), a cube that casts no shadow, a
    sphere missing from reflections (Glossy off) and a bright card that bounces no light (Diffuse
    off), all on the floor."""
    scene = _empty()
    _studio(scene)
    _sphere_row(scene, [diffuse_material("GhostRed", (0.7, 0.1, 0.1)),
                        node_material("Chrome", "ShaderNodeBsdfMetallic",
                                      **{"Base Color": (0.9, 0.9, 0.9, 1), "Roughness": 0.3}),
                        diffuse_material("Unreflected", (0.1, 0.3, 0.7))])
    ghost, _, unreflected = (scene.objects[n] for n in ("Sphere", "Sphere.001", "Sphere.002"))
    ghost.visible_camera = False
    unreflected.visible_glossy = False
    cube = bpy.data.objects.new("Shadowless", _cube_mesh("Shadowless", 0.5))
    cube.location, cube.rotation_euler = (-0.3, -0.9, 0.25), (0.0, 0.0, math.radians(25))
    cube.data.materials.append(diffuse_material("CubeMat", (0.8, 0.7, 0.3)))
    cube.visible_shadow = False
    scene.collection.objects.link(cube)
    card = add_mesh(scene, "Card", [(0.6, 0.9, 0.0), (1.6, 0.6, 0.0), (1.6, 0.6, 1.0), (0.6, 0.9, 1.0)],
                    [(0, 1, 2, 3)], diffuse_material("CardMat", (0.95, 0.95, 0.95)))
    card.visible_diffuse = False
    return scene


def emitter_visibility():
    """Emissive panels whose Object > Visibility an artist has trimmed, in the studio around a
    satin chrome sphere and a matte one: a warm panel that lights nothing diffusely (Diffuse off:
    seen in the chrome only), a cool one missing from reflections (Glossy off: it lights the floor
    and the matte sphere), and a sign that only the camera sees (Diffuse, Glossy and Transmission
    off: it glows and lights nothing)."""
    scene = _empty()
    _studio(scene, world_color=(0.05, 0.05, 0.06))
    _sphere_row(scene, [node_material("Chrome", "ShaderNodeBsdfMetallic",
                                      **{"Base Color": (0.9, 0.9, 0.9, 1), "Roughness": 0.3}),
                        diffuse_material("Matte", (0.8, 0.8, 0.8))])
    warm = add_mesh(scene, "WarmPanel", [(-1.6, -0.3, 0.2), (-1.1, 0.4, 0.2), (-1.1, 0.4, 1.2), (-1.6, -0.3, 1.2)],
                    [(0, 1, 2, 3)], _emission_material("Warm", 6.0, (1.0, 0.6, 0.3)))
    warm.visible_diffuse = False
    cool = add_mesh(scene, "CoolPanel", [(1.1, 0.4, 0.2), (1.6, -0.3, 0.2), (1.6, -0.3, 1.2), (1.1, 0.4, 1.2)],
                    [(0, 1, 2, 3)], _emission_material("Cool", 6.0, (0.3, 0.6, 1.0)))
    cool.visible_glossy = False
    sign = add_mesh(scene, "Sign", [(-0.4, 0.9, 1.1), (0.4, 0.9, 1.1), (0.4, 0.9, 1.4), (-0.4, 0.9, 1.4)],
                    [(0, 1, 2, 3)], _emission_material("Neon", 20.0, (1.0, 0.2, 0.6)))
    sign.visible_diffuse = sign.visible_glossy = sign.visible_transmission = False
    return scene


def camera_lamps():
    """Lamps the camera sees (Object > Visibility > Camera on, as artists show a softbox or a bulb
    in frame), over a floor with two matte spheres: a rectangular softbox with a 70-degree
    Spread turned towards the camera, a disk whose Multiple Importance is off (Cycles still shows it
    to the camera), a soft-falloff bulb, a spot's globe and a low sun of 8 degrees ahead; and an area
    lamp in frame that the camera must not see (its default)."""
    scene = _empty()
    _plane(scene, color=(0.5, 0.5, 0.5))
    black_world(scene).node_tree.nodes["Background"].inputs["Color"].default_value = (0.03, 0.03, 0.035, 1.0)
    # No chrome: a glossy sphere's silhouette reflecting the small, MIS-off disk at grazing angles
    # differs from Cycles' (noted in the README), which is not what this scene is about.
    _sphere_row(scene, [diffuse_material("Matte", (0.8, 0.8, 0.8)), diffuse_material("Terracotta", (0.7, 0.35, 0.2))])
    shown = [_light(scene, "Softbox", "AREA", (-1.3, 1.0, 1.4), (70, 0, 200), shape="RECTANGLE", size=0.8,
                    size_y=0.5, energy=60.0, spread=math.radians(70)),
             _light(scene, "Disk", "AREA", (1.2, 1.2, 1.5), (-75, 0, 20), shape="DISK", size=0.5, energy=40.0),
             _light(scene, "Bulb", "POINT", (0.0, 1.4, 1.1), shadow_soft_size=0.12, energy=30.0,
                    use_soft_falloff=True),
             _light(scene, "SpotGlobe", "SPOT", (-0.6, 1.8, 0.5), (100, 0, 180), shadow_soft_size=0.1, energy=80.0,
                    spot_size=math.radians(100), spot_blend=0.3),
             _light(scene, "Sun", "SUN", rotation_deg=(-80, 0, 0), angle=math.radians(8), energy=1.5)]
    for obj in shown:
        obj.visible_camera = True
    shown[1].data.cycles.use_multiple_importance_sampling = False
    _light(scene, "Hidden", "AREA", (0.6, 1.6, 0.9), (-90, 0, 0), size=0.4, energy=20.0)
    _camera(scene, (0.0, -3.6, 1.2), (84, 0, 0), lens=32)
    return scene


PHYSICAL_SKIES = ("MULTIPLE_SCATTERING", "SINGLE_SCATTERING", "NISHITA")     # NISHITA: Blender 4's


def _sky_suns(scene):
    """The world's Sky Texture nodes that draw a sun disc (the physical models)."""
    tree = scene.world.node_tree if scene.world is not None else None
    return [n for n in (tree.nodes if tree is not None else ()) if n.bl_idname == "ShaderNodeTexSky"
            and n.sky_type in PHYSICAL_SKIES and n.sun_disc]


def has_delta_lights(scene):
    """Lamps that only a light sample can reach: points and spots of radius 0, suns of angle 0, and
    lamps whose Multiple Importance is off; and a sky's sun disc (half a degree wide: a BSDF sample
    of a diffuse surface finds it once in some 10^4, too seldom to estimate the image)."""
    for obj in scene.objects:
        light = obj.data if obj.type == "LIGHT" else None
        if light is not None and (light.type in ("POINT", "SPOT") and light.shadow_soft_size == 0
                                  or light.type == "SUN" and light.angle == 0
                                  or not light.cycles.use_multiple_importance_sampling):
            return True
    return bool(_sky_suns(scene))


def mirror_x(scene):
    """Mirror the whole scene in x: every object scaled by -1 about the YZ plane, the camera mirrored to
    match (kept a proper rotation, its lens shift reversed, so its image is the original flipped left to
    right)."""
    flip = Matrix.Diagonal((-1.0, 1.0, 1.0, 1.0))
    bpy.context.view_layer.update()          # matrix_world from the objects' location/rotation/scale
    for obj in [o for o in scene.objects if o.parent is None]:
        m = flip @ obj.matrix_world
        obj.matrix_world = m @ flip if obj.type == "CAMERA" else m
        if obj.type == "CAMERA":
            obj.data.shift_x = -obj.data.shift_x
    _mirror_world_x(scene)
    return scene


def _mirror_world_x(scene):
    """Mirror the world's directions in x with the objects: every direction its graph reads (the
    Texture Coordinate node's outputs, an Environment or Sky Texture's unlinked Vector, which is the
    ray's direction) passes through a Vector Math that multiplies it by (-1, 1, 1). The physical skies
    have no Vector input (Blender hides it): their sun's rotation is negated, their sky being
    symmetric about the sun's azimuth."""
    tree = scene.world.node_tree if scene.world is not None else None
    if tree is None:
        return

    def flipped(socket):
        flip = tree.nodes.new("ShaderNodeVectorMath")
        flip.operation = "MULTIPLY"
        flip.inputs[1].default_value = (-1.0, 1.0, 1.0)
        tree.links.new(socket, flip.inputs[0])
        return flip.outputs[0]

    for link in [lk for lk in tree.links if lk.from_node.bl_idname == "ShaderNodeTexCoord"]:
        source, target = link.from_socket, link.to_socket
        tree.links.remove(link)
        tree.links.new(flipped(source), target)
    for env in [n for n in tree.nodes if n.bl_idname in ("ShaderNodeTexEnvironment", "ShaderNodeTexSky")
                and n.inputs[0].enabled and not n.inputs[0].is_linked]:
        tree.links.new(flipped(tree.nodes.new("ShaderNodeTexCoord").outputs["Generated"]), env.inputs[0])
    for sky in [n for n in tree.nodes if n.bl_idname == "ShaderNodeTexSky" and n.sky_type in PHYSICAL_SKIES]:
        sky.sun_rotation = -sky.sun_rotation        # no Vector input: the sun turned the other way round


SCENES = {f.__name__: f for f in (cornell, cornell_emissive, sun_plane, uniform_world, depth_of_field,
                                  orthographic, instances, glossy_spheres, low_poly_gloss, principled_spheres,
                                  glass_spheres,
                                  cornell_clamped, point_lights, spot_lights, cornell_direct,
                                  emissive_sphere_wall, ceiling_panel, mirrored_glass_cylinder, principled_cube,
                                  transparent_film, disk_lamps, window_room, lamp_room, lamp_options,
                                  lamp_visibility, transparent_glass, light_groups, object_visibility,
                                  beckmann_spheres, beckmann_glass, emitter_visibility, camera_lamps)}

from . import shader_scenes  # noqa: E402  (its scenes use the helpers above)

SCENES.update(shader_scenes.SCENES)

from . import noise_scenes, world_scenes  # noqa: E402

SCENES.update(noise_scenes.SCENES)
SCENES.update(world_scenes.SCENES)
CLAMPS = {"cornell_clamped": (3.0, 0.25)}        # scene -> (direct, indirect), on both engines
BOUNCES = {"cornell_direct": 0}                  # scene -> max bounces, on both engines (default MAX_BOUNCES)


def max_bounces(scene):
    return BOUNCES.get(_scene_name(scene), MAX_BOUNCES)


def _scene_name(scene):
    return scene.get("ovtigre_test_scene", "")


def configure_cycles(scene, samples, seed):
    """Cycles as the reference: no adaptive sampling, denoising, clamps, light threshold or glossy blur."""
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = samples
    c.seed = seed
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.sample_clamp_direct, c.sample_clamp_indirect = CLAMPS.get(_scene_name(scene), (0.0, 0.0))
    c.light_sampling_threshold = 0.0
    c.blur_glossy = 0.0
    c.max_bounces = max_bounces(scene)
    c.transparent_max_bounces = MAX_BOUNCES
    for kind in ("diffuse", "glossy", "transmission", "volume"):
        setattr(c, f"{kind}_bounces", max_bounces(scene))
    c.caustics_reflective = c.caustics_refractive = True
    c.pixel_filter_type = "BLACKMAN_HARRIS"
    c.filter_width = 1.5


def configure_ovtigre(scene, samples, seed, sampler="random"):
    """Random numbers by default: the two-seed variance is then an honest estimate of the error
    of the mean, which Sobol's (non-iid, much smaller) error is not at silhouettes."""
    scene.render.engine = "OVTIGRE"
    o = scene.ovtigre
    o.sampler = sampler
    o.variance_pass = True
    o.samples, o.seed, o.max_bounces = samples, seed, max_bounces(scene)
    o.transparent_max_bounces = MAX_BOUNCES       # as configure_cycles sets Cycles'
    o.use_adaptive_sampling = False         # every pixel takes every sample: the variance test's premise
    o.clamp_direct, o.clamp_indirect = CLAMPS.get(_scene_name(scene), (0.0, 0.0))
    o.light_sampling = "MIS"


def render_exr(scene, path, multilayer=False):
    s = scene.render.image_settings
    if hasattr(s, "media_type"):            # Blender 5.x: multilayer is a media type
        s.media_type = "MULTI_LAYER_IMAGE" if multilayer else "IMAGE"
        s.file_format = "OPEN_EXR_MULTILAYER" if multilayer else "OPEN_EXR"
    else:
        s.file_format = "OPEN_EXR_MULTILAYER" if multilayer else "OPEN_EXR"
    s.color_depth = "32"
    scene.render.filepath = str(path)
    scene.render.use_file_extension = False
    bpy.ops.render.render(write_still=True)
    return path
