"""Panels for the settings, and Blender's own panels opened to the OVTIGRE engine."""
import bpy

from ..core.settings import SETTINGS, panel_rows

ENGINE = "OVTIGRE"

# Blender's panels that read data we support, shown for our engine as the template does.
_COMPAT_PANELS = (
    "RENDER_PT_format", "RENDER_PT_format_presets", "RENDER_PT_output", "RENDER_PT_encoding",
    "DATA_PT_lens", "DATA_PT_camera", "DATA_PT_camera_display", "DATA_PT_camera_dof",
    "DATA_PT_camera_dof_aperture", "DATA_PT_context_light", "DATA_PT_light", "DATA_PT_EEVEE_light",
    "DATA_PT_area", "WORLD_PT_context_world", "EEVEE_WORLD_PT_surface", "MATERIAL_PT_preview",
    "EEVEE_MATERIAL_PT_context_material", "EEVEE_MATERIAL_PT_surface", "VIEWLAYER_PT_layer_passes",
)


class _RenderPanel:
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {ENGINE}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES


def draw_rows(layout, props, panel, table=SETTINGS):
    """The rows of ``panel`` as core.settings.SETTINGS declares them: one per setting, a separator between
    sections, settings of one heading on one row."""
    layout.use_property_split = True
    col = layout.column()
    section = heading = line = None
    for s in panel_rows(panel, table):
        if s.shown is not None and not s.shown(props):
            continue
        if section is not None and s.panel[1] != section:
            col.separator()
        section = s.panel[1]
        if s.heading != heading:
            heading = s.heading
            line = None if heading is None else col.row(heading=heading)
        target = col if line is None else line
        if s.active is not None:
            target = target.column() if line is None else target.row()
            target.active = s.active(props)
        target.prop(props, s.name, **({} if s.text is None else {"text": s.text}))
    return col


class OVTIGRE_PT_sampling(_RenderPanel, bpy.types.Panel):
    bl_label = "Sampling"

    def draw(self, context):
        col = draw_rows(self.layout, context.scene.ovtigre, "SAMPLING")
        col.separator()
        col.operator("ovtigre.compare_with_cycles", icon="IMAGE_REFERENCE")


class OVTIGRE_PT_sampling_viewport(_RenderPanel, bpy.types.Panel):
    """The 3D view's Rendered mode (Cycles' Sampling > Viewport)."""
    bl_label = "Viewport"
    bl_parent_id = "OVTIGRE_PT_sampling"

    def draw(self, context):
        draw_rows(self.layout, context.scene.ovtigre, "VIEWPORT")


class OVTIGRE_PT_film(_RenderPanel, bpy.types.Panel):
    bl_label = "Film"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(context.scene.render, "film_transparent", text="Transparent")   # Blender's own, as Cycles'
        cycles = getattr(context.scene, "cycles", None)        # Cycles' own Transparent Glass, where it is on
        if cycles is not None and hasattr(cycles, "film_transparent_glass"):
            col = layout.column(heading="Transparent Glass")
            col.active = context.scene.render.film_transparent
            col.prop(cycles, "film_transparent_glass", text="")
            sub = col.column()
            sub.active = context.scene.render.film_transparent and cycles.film_transparent_glass
            sub.prop(cycles, "film_transparent_roughness", text="Roughness Threshold")


class OVTIGRE_PT_film_pixel_filter(_RenderPanel, bpy.types.Panel):
    """Cycles' Pixel Filter panel: a box is always one pixel wide, so it has no width."""
    bl_label = "Pixel Filter"
    bl_parent_id = "OVTIGRE_PT_film"

    def draw(self, context):
        draw_rows(self.layout, context.scene.ovtigre, "PIXEL_FILTER")


_PANELS = (OVTIGRE_PT_sampling, OVTIGRE_PT_sampling_viewport, OVTIGRE_PT_film, OVTIGRE_PT_film_pixel_filter)


def _compat_panels():
    for name in _COMPAT_PANELS:
        panel = getattr(bpy.types, name, None)
        if panel is not None and hasattr(panel, "COMPAT_ENGINES"):
            yield panel


def _render_menu(self, context):
    """In the Render menu, which also puts the operator in F3 search."""
    if context.engine == ENGINE:
        self.layout.operator("ovtigre.compare_with_cycles", icon="IMAGE_REFERENCE")


def register():
    for panel in _PANELS:
        bpy.utils.register_class(panel)
    for panel in _compat_panels():
        panel.COMPAT_ENGINES.add(ENGINE)
    bpy.types.TOPBAR_MT_render.append(_render_menu)


def unregister():
    bpy.types.TOPBAR_MT_render.remove(_render_menu)
    for panel in _compat_panels():
        panel.COMPAT_ENGINES.discard(ENGINE)
    for panel in reversed(_PANELS):
        bpy.utils.unregister_class(panel)
