"""Ray visibility masks as Cycles reads Blender's checkboxes (kernel/ray_flags.py): which rays see a
light, and which closures its light samples reach."""
from ovtigre.core.kernel.closure.layout import COAT, CONDUCTOR, DIFFUSE, GLASS, SHEEN, SPECULAR, TRANSLUCENT
from ovtigre.core.kernel.ray_flags import CAMERA, GLOSSY, RAY_VISIBILITY, TRANSMIT, visibility_masks
from ovtigre.core.kernel.ray_flags import DIFFUSE as DIFFUSE_RAYS


def test_every_checkbox_on_reaches_every_ray_and_lobe():
    assert visibility_masks(RAY_VISIBILITY) == (CAMERA | DIFFUSE_RAYS | GLOSSY | TRANSMIT,
                                                DIFFUSE | TRANSLUCENT | SHEEN | CONDUCTOR | SPECULAR | GLASS | COAT)


def test_glass_is_left_out_only_when_glossy_and_transmission_both_are():
    """Cycles: glass closures are glossy and transmissive at once; the translucent and sheen ones are diffuse."""
    diffuse = DIFFUSE | TRANSLUCENT | SHEEN
    assert visibility_masks(("diffuse", "transmission"))[1] == diffuse | GLASS
    assert visibility_masks(("diffuse", "glossy"))[1] == diffuse | CONDUCTOR | SPECULAR | GLASS | COAT
    assert visibility_masks(("diffuse",))[1] == diffuse
    assert visibility_masks(("camera",)) == (CAMERA, 0)
