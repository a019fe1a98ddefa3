"""Render settings, in Cycles' conventions where Cycles has the setting."""
from dataclasses import dataclass

LIGHT_SAMPLING = ("MIS", "BSDF", "LIGHTS")


@dataclass
class RenderSettings:
    samples: int = 64
    seed: int = 0
    max_bounces: int = 12          # N keeps Neumann terms up to rho^(N+1), as Cycles
    light_sampling: str = "MIS"    # MIS | BSDF (angular form only) | LIGHTS (area form only)
    clamp_direct: float = 0.0      # 0 = off
    clamp_indirect: float = 0.0    # 0 = off
    rr_min_bounces: int = 1        # Russian roulette from this path vertex on (Cycles: after the first hit)
    sampler: str = "sobol"         # sobol | random
    filter_width: float = 1.5      # Blackman-Harris, pixels
    wave_size: int = 1 << 17       # paths in flight; bounds memory
    threads: int = 0               # 0 = all cores

    def __post_init__(self):
        if self.light_sampling not in LIGHT_SAMPLING:
            raise ValueError(f"light_sampling must be one of {LIGHT_SAMPLING}, not {self.light_sampling!r}")
        if self.samples < 1:
            raise ValueError("samples must be at least 1")
        if self.max_bounces < 0:
            raise ValueError("max_bounces must be non-negative")
        if self.wave_size < 1:
            raise ValueError("wave_size must be positive")
