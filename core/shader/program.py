"""One material's shader program, written node by node (the translator in addon/sync/materials.py
drives it; tests drive it directly).

Values live in registers: a value of width 1 (a float) or 3 (a colour or vector) at consecutive
indices. A register is a constant (its initial value, never written), or an instruction's output.
The builder tracks which values vary over the surface (read the shading point's context, directly
or through other values): a program whose closures do not vary is evaluated once, at sync."""
from dataclasses import dataclass, field

import numpy as np

from ..kernel.shader import ops as O

# What each context slot needs exported per corner (none: computed at the hit).
_CONTEXT_NEEDS = {O.CTX_UV: "uv", O.CTX_GENERATED: "generated", O.CTX_OBJECT: "object",
                  O.CTX_TANGENT: "tangent", O.CTX_TANGENT_SIGN: "tangent"}


@dataclass
class ShaderProgram:
    code: np.ndarray                 # (n, ops.WIDTH) int64
    registers: np.ndarray            # (R,) the register file's initial values
    library: object                  # the ShaderLibrary its texture ids and table offsets refer to
    varying: bool = False            # the closures or the shading normal vary over the surface
    emission_varying: bool = False   # the emission varies (over the surface, or the world's directions)
    needs: frozenset = field(default_factory=frozenset)   # per-corner attributes it reads

    def may_add(self, bit):
        """Whether some instruction adds lobe ``bit`` (closure/layout.py), whatever its weight here."""
        return bool(np.any((self.code[:, 0] == O.OP_LOBE) & (self.code[:, 1] == bit)))


class ProgramBuilder:
    def __init__(self, library):
        self.library = library
        self._values, self._varying, self._written = [], [], set()
        self._code, self._reads, self._writes = [], [], []
        self.needs = set()
        self.varying = False
        self.emission_varying = False

    # -- registers ---------------------------------------------------------------------------
    def const(self, *values):
        """A constant of width len(values)."""
        r = len(self._values)
        for v in values:
            self._values.append(float(v))
            self._varying.append(False)
        return r

    def temp(self, width):
        return self.const(*([0.0] * width))

    def is_varying(self, reg, width=1):
        return any(self._varying[reg:reg + width])

    def constant_value(self, reg, width=1):
        """The value of a register that no instruction writes, else None."""
        if any(r in self._written for r in range(reg, reg + width)):
            return None
        v = self._values[reg:reg + width]
        return v[0] if width == 1 else tuple(v)

    # -- instructions ------------------------------------------------------------------------
    def emit(self, op, args, ins=(), outs=(), reads_context=False):
        """An instruction; ``ins`` and ``outs`` are (register, width) pairs (outs inherit varying)."""
        args = [int(a) for a in args]
        if len(args) > O.WIDTH - 1:
            raise ValueError("too many instruction arguments")
        self._code.append([op] + args + [0] * (O.WIDTH - 1 - len(args)))
        self._reads.append({k for r, w in ins for k in range(r, r + w)})
        self._writes.append({k for r, w in outs for k in range(r, r + w)})
        vary = reads_context or any(self.is_varying(r, w) for r, w in ins)
        for r, w in outs:
            for k in range(r, r + w):
                self._varying[k] = vary
                self._written.add(k)
        return vary

    def context(self, slot, width):
        if slot in _CONTEXT_NEEDS:
            self.needs.add(_CONTEXT_NEEDS[slot])
        out = self.temp(width)
        self.emit(O.OP_CONTEXT, (slot, width, out), outs=[(out, width)], reads_context=True)
        return out

    def copy(self, src, width):
        out = self.temp(width)
        self.emit(O.OP_COPY, (src, width, out), ins=[(src, width)], outs=[(out, width)])
        return out

    def block(self, parts):
        """Consecutive registers holding ``parts``, (register, width) each: constants are placed,
        computed values copied in; parts that already lie one after another are themselves the block."""
        if all(r == parts[0][0] + sum(w for _, w in parts[:k]) for k, (r, _) in enumerate(parts)):
            return parts[0][0]
        start = len(self._values)
        copies = []
        for reg, width in parts:
            value = self.constant_value(reg, width)
            if value is None:
                copies.append((reg, width, self.temp(width)))
            else:
                self.const(*(value if width > 1 else (value,)))
        for src, width, dst in copies:
            self.emit(O.OP_COPY, (src, width, dst), ins=[(src, width)], outs=[(dst, width)])
        return start

    def math(self, name, a, b=None, c=None, clamp=False):
        zero = None
        if b is None or c is None:
            zero = self.const(0.0)
        b = zero if b is None else b
        c = zero if c is None else c
        out = self.temp(1)
        self.emit(O.OP_MATH, (O.MATH[name], a, b, c, out, 1 if clamp else 0), ins=[(a, 1), (b, 1), (c, 1)],
                  outs=[(out, 1)])
        return out

    def vector_math(self, name, a, b=None, c=None, scale=None):
        """(vector, value) registers of the Vector Math operation ``name`` (inputs b, c default to a,
        which the operation then ignores; scale to 1)."""
        b = a if b is None else b
        c = a if c is None else c
        scale = self.const(1.0) if scale is None else scale
        return self.scalar_op(O.OP_VECTOR_MATH, (O.VMATH[name], a, b, c, scale),
                              ins=[(a, 3), (b, 3), (c, 3), (scale, 1)], n_out=2)

    def scalar_op(self, op, args, ins, out_width=3, n_out=1, reads_context=False, after=()):
        """An instruction whose outputs follow ``args`` (``n_out`` of them, allocated here: the first of
        width ``out_width``, the others floats), then the options ``after`` (enum values, flags)."""
        outs = [self.temp(out_width if k == 0 else 1) for k in range(n_out)]
        self.emit(op, list(args) + outs + list(after), ins=ins,
                  outs=[(o, out_width if k == 0 else 1) for k, o in enumerate(outs)], reads_context=reads_context)
        return outs[0] if n_out == 1 else tuple(outs)

    # -- closures ----------------------------------------------------------------------------
    def lobe(self, bit, first_column, params, weight):
        """Add a lobe: ``params`` the (register, width) of each of its columns in layout order,
        weight first; ``weight`` the mix weight (a float register)."""
        weight_reg, weight_width = params[0]
        fixed = self.constant_value(weight_reg, weight_width)
        if fixed is not None and max(np.atleast_1d(fixed)) <= 0.0:
            return                           # never present: the kernel adds max(weight, 0)
        block = self.block(params)
        ncols = sum(w for _, w in params)
        vary = self.emit(O.OP_LOBE, (bit, first_column, block, ncols, weight),
                         ins=[(block, ncols), (weight, 1)])
        self.varying |= vary

    def emission(self, color, strength, weight):
        self.emission_varying |= self.emit(O.OP_EMIT, (color, strength, weight),
                                           ins=[(color, 3), (strength, 1), (weight, 1)])

    def tangent(self, kind):
        """Cycles' Tangent node of kind ops.TANGENT_* (the Geometry node's Tangent: radial about Z)."""
        self.needs.add("tangent" if kind == O.TANGENT_UV else "radial")
        return self.scalar_op(O.OP_TANGENT, (kind,), ins=[], reads_context=True)

    def set_tangent(self, tangent):
        """The anisotropic lobes' tangent (per hit, like the normal)."""
        self.emit(O.OP_SET_TANGENT, (tangent,), ins=[(tangent, 3)])
        self.varying = True

    def set_normal(self, normal, coat=False):
        """The shading normal, or the coat's (always per hit: the constant rows hold no normal)."""
        self.emit(O.OP_SET_NORMAL, (normal, O.NORMAL_COAT if coat else O.NORMAL_SHADING), ins=[(normal, 3)])
        self.varying = True

    def build(self):
        """The program, less the instructions whose outputs nothing kept reads (instructions without
        outputs act on the closure row, the emission, the normal or the bump tap, and stay)."""
        live, kept = set(), []
        for i in reversed(range(len(self._code))):
            if not self._writes[i] or self._writes[i] & live:
                kept.append(self._code[i])
                live |= self._reads[i]
        code = np.array(kept[::-1], np.int64).reshape(-1, O.WIDTH)
        return ShaderProgram(code, np.array(self._values, np.float64), self.library, self.varying,
                             self.emission_varying, frozenset(self.needs))
