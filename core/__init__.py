"""Ovtigre's core: a Monte Carlo path tracer, a numba megakernel on Embree's C API, with numpy host code.
No bpy here."""
from .camera import Camera
from .film import Film
from .imageio import read_exr_rgb, write_png
from .materials import Material
from .render import Renderer, render
from .scene import AreaLight, PointLight, Scene, SunLight
from .settings import RenderSettings

__all__ = ["Camera", "Film", "Material", "Renderer", "render", "Scene", "PointLight", "SunLight",
           "AreaLight", "RenderSettings", "read_exr_rgb", "write_png"]
