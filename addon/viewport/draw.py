"""The one part of the viewport that needs a GPU context: a Frame as a float texture, drawn through
the view's colour management (RenderEngine.bind_display_space_shader). Kept this small because
headless Blender cannot run it; session.py does everything else."""


class FrameTexture:
    """The newest Frame uploaded once, and drawn at every view_draw."""

    def __init__(self):
        self.key = None
        self.texture = None

    def draw(self, engine, scene, frame):
        import gpu
        from gpu_extras.presets import draw_texture_2d
        h, w = frame.pixels.shape[:2]
        key = (frame.generation, frame.samples, frame.denoised, w, h)
        if key != self.key:
            data = gpu.types.Buffer("FLOAT", w * h * 4, frame.pixels.ravel())
            self.texture = gpu.types.GPUTexture((w, h), format="RGBA16F", data=data)
            self.key = key
        gpu.state.blend_set("ALPHA_PREMULT")
        engine.bind_display_space_shader(scene)
        draw_texture_2d(self.texture, (0, 0), w, h)
        engine.unbind_display_space_shader()
        gpu.state.blend_set("NONE")
