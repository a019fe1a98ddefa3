"""What the kernels get for shader programs (plain Python, no numba).

``Shaders``: every programmed material's instructions (``code``, int64, ops.WIDTH per instruction,
from ``code_start[m]``, ``code_count[m]`` of them), its register file's initial values
(``registers`` from ``register_start[m]``), the baked ramps and curves (``tables``), the textures
(``tex_info`` rows of ops.TEX_*, pixels in ``tex_bytes``/``tex_floats``), the closure row's defaults
and, per material, ``programmed[m]`` (evaluate at each hit; otherwise the material's constant row
holds) and the layers' Fresnel-blend curves over roughness (``layer_blend``: (M, 2, n_roughness,
n_mu), the specular layer's then the coat's, zeros where unused). ``space``: the origin shift the
scene's positions are relative to (3), then the camera's parameters (integrator/params.CAM_*), which
the renderer writes at each launch (camera coordinates follow the camera it renders from).

``Shading``: one launch's scratch: the context row, the registers, the evaluation state and a
one-row closure table the BSDF kernels read.
"""
from collections import namedtuple

Shaders = namedtuple("Shaders", "programmed code code_start code_count registers register_start register_count "
                                "tables tex_info tex_bytes tex_floats defaults layer_blend space")
SPACE_CAMERA = 3            # where the camera's parameters start in Shaders.space
Shading = namedtuple("Shading", "ctx reg state closures")
