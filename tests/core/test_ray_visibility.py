"""Ray visibility masks as Cycles reads Blender's checkboxes (kernel/ray_flags.py): which rays see a
light, and which closures its light samples reach."""
import numpy as np

from ovtigre.core import Camera, Material, RenderSettings, Scene, render
from ovtigre.core.device import light_table
from ovtigre.core.kernel.closure.layout import COAT, CONDUCTOR, DIFFUSE, GLASS, SHEEN, SPECULAR, TRANSLUCENT
from ovtigre.core.kernel.ray_flags import CAMERA, GLOSSY, RAY_VISIBILITY, SHADOW, TRANSMIT, visibility_masks
from ovtigre.core.kernel.ray_flags import DIFFUSE as DIFFUSE_RAYS
from ovtigre.core.materials import MaterialTable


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


def _panel_over_floor(panel_rays):
    """A Lambertian floor lit by an emissive panel whose Object > Visibility is ``panel_rays``
    (kernel/ray_flags.py bits), the camera looking down at the floor; a black world."""
    floor = [[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0.0]]
    panel = [[-0.5, -0.5, 1.0], [0.5, -0.5, 1.0], [0.5, 0.5, 1.0], [-0.5, 0.5, 1.0]]
    white = Material("White", diffuse=(0.8, 0.8, 0.8))
    glow = Material("Glow", diffuse=(0.0, 0.0, 0.0), emission=(4.0, 4.0, 4.0))
    cam = np.eye(4)
    cam[:3, 3] = (0.0, 0.0, 3.0)
    everything = CAMERA | DIFFUSE_RAYS | GLOSSY | TRANSMIT | SHADOW
    return Scene(np.array(floor + panel, float), np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]),
                 np.array([0, 0, 1, 1]), [white, glow], camera=Camera(cam, fov=np.radians(70)),
                 ray_visibility=[everything, everything, panel_rays, panel_rays])


def _render(scene, mode="MIS"):
    return render(scene, RenderSettings(samples=8, seed=3, light_sampling=mode, max_bounces=2), 12, 12).mean()


def test_an_emitters_own_visibility_limits_its_light_samples():
    """As Cycles ORs an emissive object's visibility into its light samples: a panel the diffuse rays
    do not see lights a Lambertian floor by neither strategy (black), and one the glossy rays do not
    see lights it exactly as a panel every ray sees (the same samples: a diffuse floor has no glossy
    lobe to leave out). The camera does not see the panel in either."""
    rest = DIFFUSE_RAYS | GLOSSY | TRANSMIT | SHADOW
    for mode in ("MIS", "LIGHTS"):
        assert _render(_panel_over_floor(rest & ~DIFFUSE_RAYS), mode).max() == 0.0
        seen = _render(_panel_over_floor(rest), mode)
        assert seen.mean() > 0.01
        assert np.array_equal(_render(_panel_over_floor(rest & ~GLOSSY), mode), seen)


def test_an_emitter_no_bsdf_ray_sees_is_no_light():
    """Cycles leaves such an object out of its lights (Object::usable_as_light): only the camera sees it."""
    for rays, lit in ((CAMERA, False), (CAMERA | TRANSMIT, True)):
        scene = _panel_over_floor(rays)
        table = light_table.build(scene, (0.0, 0.0, 0.0), MaterialTable(scene.materials))
        assert ("triangles" in table.names) == lit
