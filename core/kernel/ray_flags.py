"""What kind of ray reaches a point, as Cycles' Light Path node and ray visibility read it (plain
Python: the host imports it; ray_kind.py holds the kernels' functions over it).

A ray is described by a tuple (is camera, depth, flags, diffuse depth, glossy depth, transmission
depth, transparent depth): the flags are the last scattering's, as Cycles labels it (a reflection or a transmission;
diffuse, glossy, or singular, which also counts as glossy), and each depth counts the bounces of its
kind before the ray (diffuse and glossy reflections, transmissions of any roughness), and the
transparent depth the transparent surfaces it passed through (no bounces). Light samples
(next-event estimation) evaluate what they find with no flags, as Cycles' emission rays; a shadow
ray's SHADOW flag is what a surface it crosses sees (Light Path's Is Shadow Ray).

A visibility is a pair of masks: the kinds of ray that see a light (CAMERA, DIFFUSE, GLOSSY and
TRANSMIT bits, as Blender's Ray Visibility checkboxes) and the closure lobes its light samples reach.
"""
from .closure.layout import COAT, CONDUCTOR, DIFFUSE_KINDS, GLASS, SPECULAR

DIFFUSE = 1
GLOSSY = 2
SINGULAR = 4
REFLECT = 8
TRANSMIT = 16
CAMERA = 32        # in visibility masks only: camera rays see it
SHADOW = 64        # a shadow ray, at the transparent surfaces it crosses
ALL_RAYS = CAMERA | DIFFUSE | GLOSSY | TRANSMIT

IS_CAMERA = 0
DEPTH = 1
FLAGS = 2
DIFFUSE_DEPTH = 3
GLOSSY_DEPTH = 4
TRANSMISSION_DEPTH = 5
TRANSPARENT_DEPTH = 6

RAY_VISIBILITY = ("camera", "diffuse", "glossy", "transmission")


def visibility_masks(visible_to):
    """(rays, lobes) for the names of RAY_VISIBILITY that see a light: as Cycles, diffuse visibility
    covers the diffuse lobes (reflection, the translucent one and the sheen), glossy the glossy
    reflection lobes (conductor, dielectric layer, coat); the glass lobe, glossy and transmissive at
    once, is left out only when both are off (Cycles leaves a refraction-only closure out with
    Transmission alone; here it is the glass lobe's too)."""
    rays = 0
    for name, ray in (("camera", CAMERA), ("diffuse", DIFFUSE), ("glossy", GLOSSY), ("transmission", TRANSMIT)):
        if name in visible_to:
            rays |= ray
    return rays, lobes_seen(rays)


def lobes_seen(rays):
    """The closure lobes a light reaches whose ray visibility is ``rays`` (CAMERA, DIFFUSE, GLOSSY,
    TRANSMIT bits; an int or an integer array)."""
    lobes = 0
    for ray, lobe in ((DIFFUSE, DIFFUSE_KINDS), (GLOSSY, CONDUCTOR | SPECULAR | GLASS | COAT), (TRANSMIT, GLASS)):
        lobes = lobes | ((rays & ray) != 0) * lobe
    return lobes
