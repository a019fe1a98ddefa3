"""Test scenes lit by world node graphs, built as artists build them: an HDRI on an Environment
Texture turned by a Mapping node, and a world that shows one backdrop to the camera and lights the
scene with another (Light Path > Is Camera Ray into a Mix Shader).

The environment images are made here (a sky with a sun and a warm window, as radiance) and packed
into the .blend, so the scenes need no files on disk."""
import math

import bpy
import numpy as np

from . import blender_scenes as bs
from .shader_scenes import _image, _link, _material, _node, _principled

HDRI_SIZE = (256, 128)


def sky_radiance(d):
    """The test environment's radiance along unit directions d (..., 3): a blue sky brightening to
    the horizon, a brown ground, a soft sun (15 W/m^2/sr, 0.12 rad) and a warm window near the horizon."""
    z = np.clip(d[..., 2], -1.0, 1.0)
    up = np.clip(z, 0.0, 1.0)[..., None]
    sky = (1.0 - up) * np.array([0.9, 0.95, 1.0]) + up * np.array([0.25, 0.45, 0.95])
    ground = np.array([0.18, 0.13, 0.09])
    out = np.where((z >= 0.0)[..., None], sky, ground)
    sun = np.array([math.cos(math.radians(30)) * math.cos(math.radians(-50)),
                    math.cos(math.radians(30)) * math.sin(math.radians(-50)), math.sin(math.radians(30))])
    angle = np.arccos(np.clip(d @ sun, -1.0, 1.0))
    out = out + (angle < 0.12)[..., None] * np.array([15.0, 14.0, 12.0])
    azimuth = np.arctan2(d[..., 1], d[..., 0])
    window = (np.abs(azimuth - math.radians(120)) < 0.25) & (z > 0.05) & (z < 0.3)
    return out + window[..., None] * np.array([3.0, 1.6, 0.6])


def _equirect_pixels(w, h):
    """Texel centres of an equirectangular image as Cycles maps it (u = 0.5 - azimuth / 2 pi,
    v = 1 - polar / pi; rows from the bottom)."""
    v, u = (np.mgrid[0:h, 0:w] + 0.5) / np.array([h, w])[:, None, None]
    phi, theta = math.pi * (1.0 - 2.0 * u), math.pi * (1.0 - v)
    d = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)], axis=-1)
    return d


def _mirror_ball_pixels(size):
    """Directions a mirror ball photographed along +Y reflects at each texel (Cycles' mapping); texels
    outside the ball get the direction straight behind it."""
    v, u = (np.mgrid[0:size, 0:size] + 0.5) / size
    x, z = 2.0 * u - 1.0, 2.0 * v - 1.0
    inside = x * x + z * z <= 1.0
    y = -np.sqrt(np.maximum(1.0 - x * x - z * z, 0.0))
    n = np.stack([x, y, z], axis=-1)
    i = np.array([0.0, -1.0, 0.0])
    d = 2.0 * (n @ i)[..., None] * n - i
    d[~inside] = (0.0, 1.0, 0.0)
    return d


def _hdri(name, directions):
    rgb = sky_radiance(directions)
    rgba = np.concatenate([rgb, np.ones(rgb.shape[:-1] + (1,))], axis=-1)
    return _image(name, rgba, colorspace="Linear Rec.709", float_buffer=True)


def _world(scene, name):
    world = bpy.data.worlds.new(name)
    tree = world.node_tree
    tree.nodes.clear()
    out = tree.nodes.new("ShaderNodeOutputWorld")
    scene.world = world
    return world, tree, out


def _spheres_on_ground(scene):
    bs._plane(scene, size=8.0, color=(0.5, 0.5, 0.5))
    diffuse, tree, out = _material("Matte")
    _principled(tree, out, **{"Base Color": (0.8, 0.8, 0.8, 1), "Roughness": 1.0, "Specular IOR Level": 0.0})
    rough, tree, out = _material("BrushedGold")
    _principled(tree, out, **{"Base Color": (0.95, 0.7, 0.35, 1), "Metallic": 1.0, "Roughness": 0.3})
    mirror, tree, out = _material("Mirror")
    _principled(tree, out, **{"Base Color": (0.9, 0.9, 0.9, 1), "Metallic": 1.0, "Roughness": 0.0})
    plastic, tree, out = _material("RedPlastic")
    _principled(tree, out, **{"Base Color": (0.7, 0.1, 0.08, 1), "Roughness": 0.15})
    bs._sphere_row(scene, [diffuse, rough, mirror, plastic])
    bs._camera(scene, (0.0, -3.8, 1.1), (82, 0, 0), lens=35)


def hdri_spheres():
    """Four spheres (matte, rough gold, mirror, red plastic) on a grey ground under an HDRI: an
    equirectangular Environment Texture, turned 40 degrees about Z by a Mapping node on the Generated
    coordinates. The camera sees the sky above the horizon."""
    scene = bs._empty()
    _spheres_on_ground(scene)
    world, tree, out = _world(scene, "HDRI")
    coord = _node(tree, "ShaderNodeTexCoord")
    mapping = _node(tree, "ShaderNodeMapping")
    mapping.inputs["Rotation"].default_value = (0.0, 0.0, math.radians(40))
    env = _node(tree, "ShaderNodeTexEnvironment")
    env.image = _hdri("sky", _equirect_pixels(*HDRI_SIZE))
    bg = _node(tree, "ShaderNodeBackground", in_1=1.5)
    _link(tree, coord.outputs["Generated"], mapping.inputs["Vector"])
    _link(tree, mapping.outputs["Vector"], env.inputs["Vector"])
    _link(tree, env.outputs["Color"], bg.inputs["Color"])
    _link(tree, bg.outputs[0], out.inputs["Surface"])
    return scene


def camera_backdrop():
    """The spheres lit by a mirror-ball environment (an Environment Texture, Mirror Ball projection,
    no vector: the ray's direction), while the camera sees a plain grey backdrop: a Mix Shader of the
    two Backgrounds by Light Path > Is Camera Ray."""
    scene = bs._empty()
    _spheres_on_ground(scene)
    world, tree, out = _world(scene, "Backdrop")
    env = _node(tree, "ShaderNodeTexEnvironment", projection="MIRROR_BALL")
    env.image = _hdri("ball", _mirror_ball_pixels(192))
    light = _node(tree, "ShaderNodeBackground")
    backdrop = _node(tree, "ShaderNodeBackground", in_1=1.0)
    backdrop.inputs["Color"].default_value = (0.6, 0.6, 0.62, 1.0)
    path = _node(tree, "ShaderNodeLightPath")
    mix = _node(tree, "ShaderNodeMixShader")
    _link(tree, env.outputs["Color"], light.inputs["Color"])
    _link(tree, path.outputs["Is Camera Ray"], mix.inputs["Fac"])
    _link(tree, light.outputs[0], mix.inputs[1])
    _link(tree, backdrop.outputs[0], mix.inputs[2])
    _link(tree, mix.outputs[0], out.inputs["Surface"])
    return scene


def _hdri_world(scene, name, strength=1.5):
    world, tree, out = _world(scene, name)
    env = _node(tree, "ShaderNodeTexEnvironment")
    env.image = _hdri("sky", _equirect_pixels(*HDRI_SIZE))
    bg = _node(tree, "ShaderNodeBackground", in_1=strength)
    _link(tree, env.outputs["Color"], bg.inputs["Color"])
    _link(tree, bg.outputs[0], out.inputs["Surface"])
    return world


def world_visibility():
    """The four spheres under the HDRI with the world's ray visibility as an artist sets it to light a
    product without showing the sky: Camera and Glossy off (World > Settings > Ray Visibility). The
    camera sees black behind, the gold and mirror spheres and the plastic's coat reflect no sky
    (only the lit ground and each other), while diffuse surfaces are still lit by it."""
    scene = bs._empty()
    _spheres_on_ground(scene)
    world = _hdri_world(scene, "Studio")
    world.cycles_visibility.camera = False
    world.cycles_visibility.glossy = False
    return scene


def _ground_by_ray_kind(scene):
    """A ground whose colour depends on who looks: grey to the camera, red to glossy reflections,
    blue through transmission, green to diffuse bounces (Light Path into Mix Color nodes)."""
    ground = bs._plane(scene, size=8.0)
    mat, tree, out = _material("RayColours")
    path = _node(tree, "ShaderNodeLightPath")
    color = (0.5, 0.5, 0.5, 1.0)
    last = None
    for output, tint in (("Is Diffuse Ray", (0.1, 0.6, 0.1, 1.0)), ("Is Glossy Ray", (0.7, 0.1, 0.1, 1.0)),
                         ("Is Transmission Ray", (0.1, 0.2, 0.8, 1.0))):
        mix = _node(tree, "ShaderNodeMix", data_type="RGBA")
        mix.inputs[6].default_value, mix.inputs[7].default_value = color, tint
        if last is not None:
            _link(tree, last.outputs[2], mix.inputs[6])
        _link(tree, path.outputs[output], mix.inputs[0])
        last = mix
    diffuse = _node(tree, "ShaderNodeBsdfDiffuse")
    _link(tree, last.outputs[2], diffuse.inputs["Color"])
    _link(tree, diffuse.outputs[0], out.inputs["Surface"])
    ground.data.materials[0] = mat
    return ground


def light_path_rays():
    """Light Path's ray-kind outputs as artists use them to cheat a look: the ground above (its
    colour by Is Diffuse / Is Glossy / Is Transmission Ray), seen by a matte sphere that is white
    to the camera and orange once a ray has been reflected glossily (its colour mixed by Glossy
    Depth), a rough gold sphere, a glass sphere and a mirror (a singular reflection is glossy), lit
    by a constant world (no lamp: a small one's caustics through the glass are fireflies that the
    comparison would have to outlast)."""
    scene = bs._empty()
    _ground_by_ray_kind(scene)
    matte, tree, out = _material("OrangeInReflections")
    path = _node(tree, "ShaderNodeLightPath")
    mix = _node(tree, "ShaderNodeMix", data_type="RGBA")
    mix.inputs[6].default_value, mix.inputs[7].default_value = (0.8, 0.8, 0.8, 1.0), (0.9, 0.4, 0.05, 1.0)
    _link(tree, path.outputs["Glossy Depth"], mix.inputs[0])
    bsdf = _principled(tree, out, **{"Roughness": 1.0, "Specular IOR Level": 0.0})
    _link(tree, mix.outputs[2], bsdf.inputs["Base Color"])
    gold, tree, out = _material("Gold")
    _principled(tree, out, **{"Base Color": (0.95, 0.7, 0.35, 1), "Metallic": 1.0, "Roughness": 0.3})
    glass, tree, out = _material("Glass")
    _principled(tree, out, **{"Base Color": (1, 1, 1, 1), "Roughness": 0.0, "Transmission Weight": 1.0,
                              "IOR": 1.45})
    mirror, tree, out = _material("Mirror")
    _principled(tree, out, **{"Base Color": (0.9, 0.9, 0.9, 1), "Metallic": 1.0, "Roughness": 0.0})
    bs._sphere_row(scene, [matte, gold, glass, mirror])
    world, tree, out = _world(scene, "Grey")
    bg = _node(tree, "ShaderNodeBackground", in_1=1.0)
    bg.inputs["Color"].default_value = (0.8, 0.82, 0.85, 1.0)
    _link(tree, bg.outputs[0], out.inputs["Surface"])
    bs._camera(scene, (0.0, -3.8, 1.1), (82, 0, 0), lens=35)
    return scene


def _spheres_in_daylight(scene):
    """Matte, rough gold, red plastic and a satin white on a grey ground: no perfect mirror, whose
    ground caustic of a sun 0.5 degrees wide only BSDF samples could find."""
    bs._plane(scene, size=8.0, color=(0.5, 0.5, 0.5))
    materials = []
    for name, settings in (("Matte", {"Base Color": (0.8, 0.8, 0.8, 1), "Roughness": 1.0, "Specular IOR Level": 0.0}),
                           ("BrushedGold", {"Base Color": (0.95, 0.7, 0.35, 1), "Metallic": 1.0, "Roughness": 0.3}),
                           ("RedPlastic", {"Base Color": (0.7, 0.1, 0.08, 1), "Roughness": 0.15}),
                           ("Satin", {"Base Color": (0.9, 0.88, 0.85, 1), "Roughness": 0.5})):
        mat, tree, out = _material(name)
        _principled(tree, out, **settings)
        materials.append(mat)
    bs._sphere_row(scene, materials)
    bs._camera(scene, (0.0, -3.8, 1.1), (82, 0, 0), lens=35)


def _sky_scene(name, strength, **settings):
    """The daylight spheres under a Sky Texture of ``settings`` on a Background of ``strength`` (the
    physical skies are in W/(m^2 sr): artists turn them down, or the exposure)."""
    scene = bs._empty()
    _spheres_in_daylight(scene)
    world, tree, out = _world(scene, name)
    sky = _node(tree, "ShaderNodeTexSky")
    for key, value in settings.items():
        setattr(sky, key, value)
    bg = _node(tree, "ShaderNodeBackground", in_1=strength)
    _link(tree, sky.outputs["Color"], bg.inputs["Color"])
    _link(tree, bg.outputs[0], out.inputs["Surface"])
    return scene


def sky_noon():
    """Blender's default sky model (Multiple Scattering) with the sun high (60 degrees) and turned
    35 degrees: short shadows, a bright sun disc the light samples must find."""
    return _sky_scene("Noon", 0.02, sky_type="MULTIPLE_SCATTERING", sun_elevation=math.radians(60),
                      sun_rotation=math.radians(35))


def sky_low_sun():
    """Single Scattering (Nishita) at sunset: the sun 6 degrees up, off to the left, seen from 500 m
    through a hazier, ozone-rich air; long warm shadows."""
    return _sky_scene("Sunset", 0.15, sky_type="SINGLE_SCATTERING", sun_elevation=math.radians(6),
                      sun_rotation=math.radians(-60), altitude=500.0, aerosol_density=2.0, ozone_density=2.0,
                      sun_size=math.radians(1.0))


def sky_hosek():
    """Hosek-Wilkie at turbidity 4 over a 0.3 albedo ground, the sun 25 degrees up (the analytic
    models have no sun disc: the sky's bright circumsolar region lights the scene)."""
    e, a = math.radians(25), math.radians(-20)
    return _sky_scene("Hosek", 4.0, sky_type="HOSEK_WILKIE", turbidity=4.0, ground_albedo=0.3,
                      sun_direction=(math.cos(e) * math.sin(a), math.cos(e) * math.cos(a), math.sin(e)))


def sky_preetham():
    """Preetham's sky at turbidity 3, the sun 45 degrees up behind the camera."""
    e = math.radians(45)
    return _sky_scene("Preetham", 1.0, sky_type="PREETHAM", turbidity=3.0,
                      sun_direction=(0.3 * math.cos(e), -math.cos(e), math.sin(e)))


SCENES = {f.__name__: f for f in (hdri_spheres, camera_backdrop, world_visibility, light_path_rays, sky_noon,
                                  sky_low_sun, sky_hosek, sky_preetham)}
