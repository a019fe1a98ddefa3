"""scene.ovtigre: the render settings, in Cycles' conventions, made from core.settings.SETTINGS."""
import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty

from ..core.settings import SETTINGS, RenderSettings, blender_settings, core_fields

_PROPERTY = {bool: BoolProperty, int: IntProperty, float: FloatProperty}
_OPTIONS = ("min", "max", "soft_min", "soft_max", "unit", "subtype")


def blender_property(setting):
    """The bpy property declaring ``setting``: its type, default, range, label and description."""
    default = setting.default if setting.blender_default is None else setting.blender_default
    kwargs = {"name": setting.label, "default": default}
    if setting.description:
        kwargs["description"] = setting.description
    if setting.items:
        return EnumProperty(items=[tuple(i) for i in setting.items], **kwargs)
    kwargs.update({k: getattr(setting, k) for k in _OPTIONS if getattr(setting, k) is not None})
    return _PROPERTY[type(setting.default)](**kwargs)


def make_property_group(table=SETTINGS, name="OvtigreSettings"):
    """A PropertyGroup with a property per Blender setting of ``table``."""
    annotations = {s.name: blender_property(s) for s in blender_settings(table)}
    return type(name, (bpy.types.PropertyGroup,), {"__annotations__": annotations, "__module__": __name__})


OvtigreSettings = make_property_group()


def register():
    bpy.utils.register_class(OvtigreSettings)
    bpy.types.Scene.ovtigre = PointerProperty(type=OvtigreSettings)


def unregister():
    del bpy.types.Scene.ovtigre
    bpy.utils.unregister_class(OvtigreSettings)


def set_bounce_passes(props, k):
    """Bounce passes 0..K (K >= 0) or none (K < 0) on scene.ovtigre: the inverse of the core's field."""
    props.bounce_passes = k >= 0
    props.bounce_pass_count = max(k, 0)


def core_settings(props, table=SETTINGS, settings_class=RenderSettings, **overrides):
    """The core's settings from scene.ovtigre (``props``), ``overrides`` replacing any of them."""
    values = {s.name: s.from_blender(props) if s.from_blender else getattr(props, s.name)
              for s in core_fields(table) if s.blender or s.from_blender}
    values.update(overrides)
    return settings_class(**values)


def viewport_settings(props):
    """The core's settings for the 3D view's Rendered mode: the Viewport panel's samples and adaptive
    sampling, and launches a quarter of the final render's, so a newer change waits less for the one
    in flight."""
    return core_settings(props, samples=props.viewport_samples,
                         use_adaptive_sampling=props.viewport_use_adaptive_sampling,
                         adaptive_threshold=props.viewport_adaptive_threshold, adaptive_min_samples=0,
                         wave_size=1 << 15)
