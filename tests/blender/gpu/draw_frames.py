"""Run by test_viewport.py in a process of its own (the gpu module is initialised here, headless, on
whatever OpenGL the machine has, e.g. Mesa's llvmpipe): draws two Frames through draw.FrameTexture
into a float offscreen framebuffer, in the pixel-space projection view_draw has, and prints the
largest difference between each drawn image and its Frame as JSON. The display-space shader needs a
RenderEngine inside Blender's draw loop, so a stand-in binds nothing here (the IMAGE shader draws)."""
import json
import sys

import bpy  # noqa: F401  (Blender's gpu module needs bpy loaded)
import gpu
import numpy as np
from mathutils import Matrix

sys.path.insert(0, sys.argv[1])
import checkout  # noqa: E402,F401

from ovtigre.addon.viewport.draw import FrameTexture  # noqa: E402
from ovtigre.addon.viewport.session import Frame  # noqa: E402


class NoDisplayTransform:
    def bind_display_space_shader(self, scene):
        pass

    def unbind_display_space_shader(self):
        pass


def main():
    try:
        gpu.init()
        offscreen = gpu.types.GPUOffScreen(16, 8, format="RGBA32F")
    except Exception as e:
        print(json.dumps({"skip": f"{type(e).__name__}: {e}"}))
        return
    h, w = 8, 16
    rng = np.random.default_rng(1)
    texture, diffs = FrameTexture(), []
    for generation in (1, 2):
        pixels = rng.uniform(0.0, 1.0, (h, w, 4)).astype(np.float32)
        pixels[..., 3] = 1.0
        with offscreen.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 0.0))
            with gpu.matrix.push_pop():
                gpu.matrix.load_matrix(Matrix.Identity(4))
                gpu.matrix.load_projection_matrix(Matrix(((2 / w, 0, 0, -1), (0, 2 / h, 0, -1), (0, 0, 1, 0),
                                                          (0, 0, 0, 1))))
                texture.draw(NoDisplayTransform(), None, Frame(pixels, 1, generation, 0.0))
            drawn = np.array(fb.read_color(0, 0, w, h, 4, 0, "FLOAT").to_list(), np.float32).reshape(h, w, 4)
        diffs.append(float(np.abs(drawn - pixels).max()))
    print(json.dumps({"diffs": diffs, "backend": gpu.platform.backend_type_get(),
                      "renderer": gpu.platform.renderer_get()}))


main()
