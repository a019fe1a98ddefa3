"""Spy on the passes the engine writes into Blender's render result: {pass name: (pixels, channels)}."""
import numpy as np


def spy_passes(monkeypatch):
    seen = {}
    from ovtigre.addon import passes
    orig = passes.write_passes

    def spy(result, film, written, denoised=None):
        orig(result, film, written, denoised)
        for p in result.layers[0].passes:
            a = np.empty(len(p.rect) * p.channels, np.float32)
            p.rect.foreach_get(a)
            seen[p.name] = a.reshape(-1, p.channels)
    monkeypatch.setattr(passes, "write_passes", spy)
    return seen
