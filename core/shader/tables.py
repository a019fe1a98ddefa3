"""Shader programs -> the kernels' Shaders table, and a program's value where nothing varies.

A program is evaluated once on the host at a neutral shading point (the kernel's own evaluator):
that gives the material's constant closure row, its emission, and for a programmed material the row
that host code (radiosity, the albedo of a material) reads in place of a per-hit evaluation."""
import numpy as np

from ..kernel.closure.layout import (
    COAT,
    COLUMNS,
    K_ETA,
    LAYER_COAT,
    LAYER_SPECULAR,
    LOBE_BITS,
    LOBE_PARAMS,
    N_COLUMNS,
    S_ETA,
    SPECULAR,
)
from ..kernel.integrator.params import N_CAMERA
from ..kernel.shader import ops as O
from ..kernel.shader.layout import SPACE_CAMERA, Shaders, Shading
from .library import ShaderLibrary


def defaults_row():
    row = np.zeros(N_COLUMNS)
    for lobe, params in LOBE_PARAMS.items():
        for key, default in params.items():
            row[COLUMNS[lobe][key]:COLUMNS[lobe][key] + len(default)] = default
    return row


def neutral_context():
    ctx = np.zeros(O.N_CTX)
    for slot in (O.CTX_N, O.CTX_NG, O.CTX_I):
        ctx[slot + 2] = 1.0
    ctx[O.CTX_TANGENT] = 1.0
    ctx[O.CTX_TANGENT_SIGN] = 1.0
    return ctx


def table(programs, library=None, shift=(0.0, 0.0, 0.0), layer_blend=True):
    """The Shaders tuple of a scene's materials: ``programs`` has one entry per material, the
    program of those evaluated per hit and None for the others."""
    library = library or ShaderLibrary()
    m = len(programs)
    programmed = np.array([p is not None for p in programs], np.bool_).reshape(m)
    code, registers = [np.zeros(0, np.int64)], [np.zeros(0)]
    code_start, code_count = np.zeros(m, np.int64), np.zeros(m, np.int64)
    reg_start, reg_count = np.zeros(m, np.int64), np.zeros(m, np.int64)
    n_code = n_reg = 0
    for i, p in enumerate(programs):
        if p is None:
            continue
        if p.library is not library:
            raise ValueError("a scene's shader programs must share one ShaderLibrary")
        code_start[i], code_count[i] = n_code, len(p.code)
        reg_start[i], reg_count[i] = n_reg, len(p.registers)
        code.append(p.code.reshape(-1))
        registers.append(p.registers)
        n_code += p.code.size
        n_reg += len(p.registers)
    info, tex_bytes, tex_floats, tables = library.arrays()
    blend = _layer_blend(programs) if layer_blend else np.zeros((m, 2, 1, 1))
    space = np.zeros(SPACE_CAMERA + N_CAMERA)
    space[:3] = np.asarray(shift, np.float64).reshape(3)
    return Shaders(programmed, np.concatenate(code), code_start, code_count, np.concatenate(registers), reg_start,
                   reg_count, tables, info, tex_bytes, tex_floats, defaults_row(), blend, space)


def set_camera(shaders, camera_params):
    """Camera coordinates (Texture Coordinate Camera and Window, Camera Data, Vector Transform) from
    this camera's parameters (core/device/tables.camera)."""
    shaders.space[SPACE_CAMERA:] = camera_params


def scratch(shaders, closures=None):
    """One launch's Shading scratch, its one-row closure table sharing ``closures``' albedo tables
    (a MaterialTable's; without one, the albedo tables themselves: for the world, which has no BSDF)."""
    size = max(int(shaders.register_count.max()) if len(shaders.register_count) else 0, 1)
    from ..kernel.shader.svm import N_STATE
    if closures is None:
        from ..kernel.closure.layout import Closures
        from ..materials import shared_tables
        closures = Closures(np.zeros((1, N_COLUMNS)), np.zeros(1, np.int64), np.zeros((1, 2, 1)), *shared_tables())
    row = closures._replace(params=np.zeros((1, N_COLUMNS)), lobes=np.zeros(1, np.int64),
                            layer_blend=np.zeros((1, 2, closures.layer_blend.shape[2])))
    return Shading(neutral_context(), np.zeros(size), np.zeros(N_STATE), row)


def _layer_blend(programs):
    """Per programmed material that can have a specular layer or a coat, each one's Fresnel-blend
    curve at each roughness node, for its IOR where nothing varies."""
    from ..materials.microfacet import BLEND_ROUGHNESS_NODES, blend_mu_nodes, fresnel_blend_curves
    out = np.zeros((len(programs), 2, BLEND_ROUGHNESS_NODES if any(programs) else 1, len(blend_mu_nodes())))
    for i, p in enumerate(programs):
        layers = [] if p is None else [(lay, col) for lay, bit, col in ((LAYER_SPECULAR, SPECULAR, S_ETA),
                                                                      (LAYER_COAT, COAT, K_ETA)) if p.may_add(bit)]
        if not layers:
            continue
        row, _, _ = evaluate(p)
        for layer, col in layers:
            out[i, layer] = fresnel_blend_curves(float(row[col]))
    return out


def evaluate(program, ctx=None):
    """(closure row, lobe mask, emission) of ``program`` at ``ctx`` (a neutral point by default)."""
    from ..kernel.shader.svm import N_STATE, ST_EMISSION
    from ..kernel.shader.svm import evaluate as run
    sh = table([program], program.library, layer_blend=False)
    row = np.zeros((1, N_COLUMNS))
    state = np.zeros(N_STATE)
    reg = np.zeros(max(len(program.registers), 1))
    mask = run(sh, 0, neutral_context() if ctx is None else np.asarray(ctx, np.float64), reg, state, row)
    return row[0], int(mask), state[ST_EMISSION:ST_EMISSION + 3].copy()


def row_to_lobes(row, mask):
    """(diffuse, lobes dict) of a closure row: what core.Material holds (the diffuse lobe's
    parameters other than its weight, where it has any, under lobes["diffuse"])."""
    lobes = {}
    for name, bit in LOBE_BITS.items():
        if not mask & bit:
            continue
        lobes[name] = {key: row[COLUMNS[name][key]:COLUMNS[name][key] + len(d)].copy()
                       for key, d in LOBE_PARAMS[name].items() if not (name == "diffuse" and key == "weight")}
    d = COLUMNS["diffuse"]["weight"]
    return tuple(row[d:d + 3]), lobes
