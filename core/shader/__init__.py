"""Shader programs: a material's node graph compiled to instructions the kernels evaluate at each
shading point (core/kernel/shader/svm.py). ``ProgramBuilder`` writes one program; a scene's
programs share one ``ShaderLibrary`` of textures and baked tables."""
from .library import ShaderLibrary
from .program import ProgramBuilder, ShaderProgram

__all__ = ["ProgramBuilder", "ShaderLibrary", "ShaderProgram"]
