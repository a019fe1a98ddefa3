"""The lobes a material can carry, as data: each lobe's parameters with their defaults (in the
closure table's column order, core/kernel/closure/layout.py) and its bit in a material's lobe mask.
Their math is in core/kernel/closure/."""
from dataclasses import dataclass

from ..kernel.closure.layout import LOBE_BITS, LOBE_PARAMS


@dataclass(frozen=True)
class Lobe:
    name: str
    PARAMS: dict
    bit: int


LOBES = {name: Lobe(name, params, LOBE_BITS[name]) for name, params in LOBE_PARAMS.items()}
