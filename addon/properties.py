"""scene.ovtigre: the render settings, in Cycles' conventions."""
import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty


class OvtigreSettings(bpy.types.PropertyGroup):
    samples: IntProperty(name="Samples", description="Samples per pixel", default=64, min=1, soft_max=4096)
    seed: IntProperty(name="Seed", description="Seed of the random sequences; the same seed gives the same image",
                      default=0, min=0)
    max_bounces: IntProperty(name="Max Bounces",
                             description="Cycles' convention: N keeps light that scattered up to N+1 times",
                             default=12, min=0, soft_max=1024)
    light_sampling: EnumProperty(
        name="Light Sampling",
        items=[("MIS", "MIS", "Combine light and BSDF sampling (power heuristic)"),
               ("BSDF", "BSDF Only", "Sample directions from the BSDF only (angular form)"),
               ("LIGHTS", "Lights Only", "Sample lights only (area form); emitters are found by NEE")],
        default="MIS")
    clamp_direct: FloatProperty(name="Clamp Direct", description="Largest direct contribution (0 = off)",
                                default=0.0, min=0.0)
    clamp_indirect: FloatProperty(name="Clamp Indirect", description="Largest indirect contribution (0 = off)",
                                  default=0.0, min=0.0)
    threads: IntProperty(name="Threads", description="Ray-casting threads (0 = all cores)", default=0, min=0)
    time_limit: FloatProperty(name="Time Limit", description="Stop after this many seconds (0 = no limit)",
                              default=0.0, min=0.0, unit="TIME_ABSOLUTE")
    sampler: EnumProperty(name="Pattern",
                          items=[("sobol", "Sobol", "Owen-scrambled Sobol (low discrepancy)"),
                                 ("random", "Random", "Independent uniform random numbers")],
                          default="sobol")
    variance_pass: BoolProperty(name="Variance",
                                description="Write a Variance pass: the estimated variance of each pixel's mean, "
                                            "from the sum of squared samples",
                                default=False)
    denoising_passes: BoolProperty(name="Denoising Data",
                                   description="Write Denoising Albedo and Denoising Normal passes for the "
                                               "compositor's Denoise node",
                                   default=False)


def register():
    bpy.utils.register_class(OvtigreSettings)
    bpy.types.Scene.ovtigre = PointerProperty(type=OvtigreSettings)


def unregister():
    del bpy.types.Scene.ovtigre
    bpy.utils.unregister_class(OvtigreSettings)


def core_settings(props, **overrides):
    from ..core import RenderSettings
    values = dict(samples=props.samples, seed=props.seed, max_bounces=props.max_bounces,
                  light_sampling=props.light_sampling, clamp_direct=props.clamp_direct,
                  clamp_indirect=props.clamp_indirect, threads=props.threads, sampler=props.sampler)
    values.update(overrides)
    return RenderSettings(**values)
