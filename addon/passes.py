"""The render passes: one table of what the engine registers and what it writes from the film."""
import numpy as np

from ..core.film import bounce_pass_names, light_group_pass_name


def render_passes(scene, view_layer):
    """(name, channels, chanid, type) of every pass the engine writes."""
    out = [("Combined", 4, "RGBA", "COLOR")]
    if view_layer.use_pass_z:
        out.append(("Depth", 1, "Z", "VALUE"))
    if view_layer.use_pass_normal:
        out.append(("Normal", 3, "XYZ", "VECTOR"))
    if scene.ovtigre.variance_pass:
        out.append(("Variance", 3, "RGB", "COLOR"))
    if scene.ovtigre.denoising_passes:
        out.append(("Denoising Normal", 3, "XYZ", "VECTOR"))
        out.append(("Denoising Albedo", 3, "RGB", "COLOR"))
    if scene.ovtigre.sample_count_pass:
        out.append(("Sample Count", 1, "X", "VALUE"))
    if scene.ovtigre.use_denoising:
        out.append(("Noisy Image", 4, "RGBA", "COLOR"))
    if scene.ovtigre.bounce_passes:
        out += [(name, 3, "RGB", "COLOR") for name in bounce_pass_names(scene.ovtigre.bounce_pass_count)]
    out += [(light_group_pass_name(g.name), 3, "RGB", "COLOR") for g in getattr(view_layer, "lightgroups", ())]
    return out


def write_passes(result, film, passes, denoised=None):
    """Copy the film's mean and AOVs into the passes of Blender's render ``result``; with ``denoised``
    ((H, W, 3)), Combined is that and the Noisy Image pass the film's mean."""
    layer = result.layers[0]
    mean = film.rgba().reshape(-1, 4)
    values = {"Combined": mean, "Noisy Image": mean}
    if denoised is not None:
        values["Combined"] = np.concatenate([denoised.reshape(-1, 3), mean[:, 3:]], 1)
    names = {p[0] for p in passes}
    if "Sample Count" in names:
        values["Sample Count"] = film.count.reshape(-1, 1)
    if "Depth" in names:
        values["Depth"] = film.aov("depth").reshape(-1, 1)
    if "Normal" in names or "Denoising Normal" in names:
        values["Normal"] = values["Denoising Normal"] = film.aov("normal").reshape(-1, 3)
    if "Variance" in names:
        values["Variance"] = film.variance_of_mean().reshape(-1, 3)
    if "Denoising Albedo" in names:
        values["Denoising Albedo"] = film.aov("albedo").reshape(-1, 3)
    for name, image in film.split_passes().items():
        values[name] = image.reshape(-1, 3)
    for name in names:
        p = layer.passes.find_by_name(name, "")
        if p is not None:
            p.rect.foreach_set(np.ascontiguousarray(values[name], np.float32).ravel()) \
                if hasattr(p.rect, "foreach_set") else setattr(p, "rect", values[name].astype(np.float32))
