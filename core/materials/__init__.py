"""Materials: a material is a weighted sum of lobes plus an emission term.

``Material`` is what a scene holds; ``MaterialTable`` turns a list of them into
per-lobe weight arrays and knows which lobes any material uses, so a scene only
runs the lobe code it needs.
"""
from dataclasses import dataclass

import numpy as np

from .bsdf import BSDF
from .diffuse import Lambertian
from .lobe import Lobe

LOBES = {"diffuse": Lambertian()}


@dataclass
class Material:
    name: str = "Material"
    diffuse: tuple = (0.8, 0.8, 0.8)      # Lambertian albedo
    emission: tuple = (0.0, 0.0, 0.0)     # emitted radiance, W/(m^2 sr), both sides

    def lobe_weights(self):
        return {"diffuse": self.diffuse}


DEFAULT_MATERIAL = Material("Default")


class MaterialTable:
    def __init__(self, materials):
        self.names = [m.name for m in materials]
        self.emission = np.array([m.emission for m in materials], np.float64).reshape(-1, 3)
        weights = {name: [] for name in LOBES}
        for m in materials:
            w = m.lobe_weights()
            for name in LOBES:
                weights[name].append(w.get(name, (0.0, 0.0, 0.0)))
        self.weights = {n: np.clip(np.array(w, np.float64).reshape(-1, 3), 0.0, None) for n, w in weights.items()}
        self.lobes = {n: LOBES[n] for n, w in self.weights.items() if w.max() > 0}
        self.has_emission = bool(self.emission.max() > 0) if len(self.emission) else False

    def bsdf(self, material_ids):
        """The BSDF at shading points with these material ids."""
        return BSDF({n: (lobe, self.weights[n][material_ids]) for n, lobe in self.lobes.items()})

    def albedo(self, material_ids):
        a = np.zeros((len(material_ids), 3))
        for n in self.lobes:
            a += self.weights[n][material_ids]
        return np.clip(a, 0.0, 1.0)

    @property
    def features(self):
        f = [f"lobe:{n}" for n in self.lobes]
        if self.has_emission:
            f.append("emission")
        return f


__all__ = ["Material", "MaterialTable", "DEFAULT_MATERIAL", "Lobe", "LOBES", "BSDF"]
