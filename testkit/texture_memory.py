"""What an image file costs each engine in memory: Cycles' cost is the growth of its reported peak
memory when an n x n image replaces a 1 x 1 image of the same kind on the same textured plane;
ours is the bytes the shader library stores for it. Cycles reports whole MiB, so its figure is
within 1 MiB of the truth. Used by the texture-memory test and by the bench (`make bench`)."""
import re

import bpy
import numpy as np

from . import blender_scenes as bs

# (file format, colour mode, bit depth) of each kind of image file an artist uses; the grey EXR is
# one Y channel of halves (Blender saves EXRs as RGB at least, so OpenEXR writes it)
KINDS = {"8-bit RGBA PNG": ("PNG", "RGBA", "8"), "8-bit grey PNG": ("PNG", "BW", "8"),
         "float RGBA EXR": ("OPEN_EXR", "RGBA", "32"), "half RGBA EXR": ("OPEN_EXR", "RGBA", "16"),
         "half grey EXR": ("OPEN_EXR", "Y", "16")}


def image_file(directory, kind, n):
    """An n x n image file of this kind with noise in every channel, loaded as Blender loads a file."""
    file_format, mode, depth = KINDS[kind]
    noise = np.random.default_rng(n).random(n * n * 4).astype(np.float32)
    path = directory / f"{kind.replace(' ', '_')}_{n}.{'exr' if file_format == 'OPEN_EXR' else 'png'}"
    if mode == "Y":
        import OpenEXR
        header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
        with OpenEXR.File(header, {"Y": noise[:n * n].reshape(n, n).astype(np.float16)}) as f:
            f.write(str(path))
    else:
        scratch = bpy.data.images.new("scratch", n, n, alpha=True, float_buffer=file_format == "OPEN_EXR")
        scratch.pixels.foreach_set(noise)
        settings = bpy.context.scene.render.image_settings
        if hasattr(settings, "media_type"):         # Blender 5.x
            settings.media_type = "IMAGE"
        settings.file_format, settings.color_mode, settings.color_depth = file_format, mode, depth
        scratch.save_render(str(path))
        bpy.data.images.remove(scratch)
    image = bpy.data.images.load(str(path))
    if file_format == "OPEN_EXR":
        image.colorspace_settings.name = "Non-Color"
    return image


def textured_plane(image):
    """The current scene (an empty one) given a plane whose Principled Base Color is ``image``, a
    camera, and Cycles at 1 spp."""
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_plane_add(size=2)
    material = bpy.data.materials.new("textured")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    material.node_tree.links.new(tex.outputs["Color"], nodes["Principled BSDF"].inputs["Base Color"])
    bpy.context.active_object.data.materials.append(material)
    bs._camera(scene, (0.0, 0.0, 3.0), (0, 0, 0))
    scene.render.resolution_x = scene.render.resolution_y = 16
    bs.configure_cycles(scene, 1, 0)
    return scene


def cycles_peak_mib(scene, path):
    """Cycles' largest memory figure over one render of ``scene`` (its status lines' "Mem: 17M":
    whole MiB in Blender 5)."""
    peaks = []

    def stats(*args):
        m = re.search(r"(?:Peak|Mem):?\s*([\d.]+)\s*M", str(args[0]))
        if m:
            peaks.append(float(m.group(1)))
    bpy.app.handlers.render_stats.append(stats)
    try:
        bs.render_exr(scene, path)
    finally:
        bpy.app.handlers.render_stats.remove(stats)
    if not peaks:
        raise RuntimeError("Cycles reported no peak memory")
    return max(peaks)


def costs(directory, kind, n=2048):
    """(Cycles' MiB, ours MiB) of an n x n image of this kind."""
    from ..addon.sync.export import SceneExport
    from ..addon.sync.log import SyncLog
    peak, ours = {}, {}
    for size in (1, n):
        bs._empty()
        scene = textured_plane(image_file(directory, kind, size))
        peak[size] = cycles_peak_mib(scene, directory / f"cycles_{size}.exr")
        export = SceneExport(SyncLog())
        export.build(bpy.context.evaluated_depsgraph_get(), 16, 16)
        ours[size] = export.materials.library.texture_bytes / 2 ** 20
    return peak[n] - peak[1], ours[n] - ours[1]
