"""numba's ``inline="always"``, without rebuilding a callee at every call site.

numba inlines a call before type inference by translating the callee from its bytecode (which
inlines the callee's own inlinable calls the same way) and splicing a copy of the result in. Two
costs grow faster than the code:

- it translates the callee afresh at every call site, so each function is translated once per path
  down the call tree to it, not once;
- it copies the callee twice, block by block, and each block's copy copies the function's whole
  variable table with it (the blocks and variables refer to their scope), so one copy of a function
  with b blocks and v variables costs b * v. The megakernel's trace_path has about 1,000 blocks and
  22,000 variables once its callees are in.

The two were 55% of the megakernel's cold compile; with this module the demo's cold compile took
7 min 21 s (425 s of CPU, 3.0 GB at most) against 16-18 min (8-9 GB), and the kernels' machine code
is the same.

``install()`` keeps the first translation of each of this package's kernels and hands it out
again: the untyped pipeline depends only on the function (its bytecode and globals, frozen at
compile time) and the pipeline's flags, and numba copies the callee's IR before changing it, so the
kept IR is never changed; the kept translations are dropped when the outermost compile ends. The
kept IR's scope copies its variable table by reference (the splice reads the names and locations,
and adds the renamed variables to a table of its own). numba's own inlined overloads are left
alone (their IR is typed in place). OVTIGRE_PLAIN_INLINER=1 turns this off, to rule it out when a
kernel fails to compile.
"""
import os
from collections import Counter, defaultdict

_KERNELS = __name__.rpartition(".")[0]      # ovtigre.core.kernel, or the installed extension's
_TESTED_NUMBA = ("0.68.",)                  # the versions whose inliner this was checked against
_kept = {}
_state = {"installed": False}
counts = Counter()                          # "translated" and "reused" call sites, for the tests


def install(numba):
    """Route numba's inliner through the kept translations (once per process; a numba version
    this was not checked against compiles as before)."""
    if (_state["installed"] or not numba.__version__.startswith(_TESTED_NUMBA)
            or os.environ.get("OVTIGRE_PLAIN_INLINER") == "1"):
        return
    from numba.core import event, ir
    from numba.core.inline_closurecall import InlineWorker
    _state["installed"] = True
    translate = InlineWorker.run_untyped_passes
    kept_scope = _kept_scope_class(ir)
    event.register("numba:compile", _forget_after_compiling(event)())

    def run_untyped_passes(self, func, enable_ssa=False):
        if func.__closure__ is not None or not (func.__module__ or "").startswith(_KERNELS):
            return translate(self, func, enable_ssa)
        key = (func, enable_ssa, bool(self.flags.no_rewrites), self._compiler_pipeline)
        found = _kept.get(key)
        if found is None:
            counts["translated"] += 1
            found = _kept[key] = translate(self, func, enable_ssa)
            for block in found.blocks.values():
                if type(block.scope) is ir.Scope:
                    block.scope.__class__ = kept_scope
        else:
            counts["reused"] += 1
            self.flags.enable_ssa = enable_ssa      # as numba's translation leaves the flags
        return found

    InlineWorker.run_untyped_passes = run_untyped_passes


def _forget_after_compiling(event):
    class ForgetAfterCompiling(event.Listener):
        """Drops the kept translations when the outermost compile ends (they held 114 MB after
        trace_path's); numba broadcasts compiles inside its compiler lock, so they nest."""
        depth = 0

        def on_start(self, _event):
            self.depth += 1

        def on_end(self, _event):
            self.depth -= 1
            if self.depth == 0:
                _kept.clear()
    return ForgetAfterCompiling


def _kept_scope_class(ir):
    class KeptScope(ir.Scope):
        """A kept translation's scope, and its copies: a deep copy has its own tables of the same
        variables (numba copies the callee's IR twice before it changes one copy)."""

        def __deepcopy__(self, memo):
            out = KeptScope.__new__(KeptScope)
            memo[id(self)] = out
            out.parent, out.loc = self.parent, self.loc
            out.localvars = ir.VarMap()
            out.localvars._con = dict(self.localvars._con)
            out.redefined = defaultdict(int, self.redefined)
            out.var_redefinitions = defaultdict(set, {k: set(v) for k, v in self.var_redefinitions.items()})
            return out
    return KeptScope
