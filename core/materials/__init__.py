"""Materials: a material is a weighted sum of lobes plus an emission term.

``Material`` is what a scene holds; ``MaterialTable`` turns a list of them into the closure table
the kernels read (core/kernel/closure/layout.py: one row of lobe parameters and a lobe mask per
material, the Fresnel-blend curve of each layered material, the microfacet albedo tables). The
kernels dispatch on each material's lobe mask, so a scene runs only the lobe code its materials have;
``features`` lists the lobes in use.
"""
from dataclasses import dataclass, field

import numpy as np

from ..kernel.closure.layout import COLUMNS, LAYER_COAT, LAYER_SPECULAR, N_COLUMNS, OP_ALBEDO, Closures
from . import sheen, thin_film
from .bsdf import BSDF, launch
from .lobe import LOBES, Lobe
from .microfacet import AlbedoTable, GlassAlbedoTable, fresnel_blend_curve

_BLEND_NODES = 64          # fresnel_blend_curve's default n_mu


@dataclass
class Material:
    """``diffuse`` is a Lambertian albedo; ``lobes`` adds others by name with their parameters,
    e.g. {"conductor": {"weight": (1, 1, 1), "roughness": 0.3, "f0": (0.9, 0.6, 0.3)}}. A
    "specular" lobe is a dielectric layer over the diffuse: the diffuse is attenuated by the layer's
    albedo (of its tinted Fresnel; ``weight`` only scales how much of the surface it covers). A
    "coat" lies over every other lobe, its "amount" of them dimmed by its albedo and tinted."""
    name: str = "Material"
    diffuse: tuple = (0.8, 0.8, 0.8)
    emission: tuple = (0.0, 0.0, 0.0)     # emitted radiance, W/(m^2 sr), both sides
    lobes: dict = field(default_factory=dict)
    program: object = None                # a core.shader.ShaderProgram evaluated at each hit

    @classmethod
    def from_program(cls, name, program):
        """A node-graph material: its closures where nothing varies (all of it, for a constant
        program), and the program kept for per-hit evaluation where something does."""
        from ..shader.tables import evaluate, row_to_lobes
        row, mask, emission = evaluate(program)
        diffuse, lobes = row_to_lobes(row, mask)
        return cls(name, diffuse=diffuse, emission=tuple(np.maximum(emission, 0.0)), lobes=lobes,
                   program=program if program.varying or program.emission_varying else None)

    @property
    def emission_varying(self):
        """Its emission varies over the surface (evaluated per hit, and at each light sample)."""
        return self.program is not None and self.program.emission_varying

    @property
    def is_lambertian(self):
        """No lobe beyond a smooth diffuse one carries weight (and no texture varies it)."""
        rough = float(np.max(self.lobes.get("diffuse", {}).get("roughness", 0.0))) >= 1e-5
        others = any(np.max(p.get("weight", 0.0)) > 0 for n, p in self.lobes.items() if n != "diffuse")
        return self.program is None and not rough and not others

    def lobe_params(self):
        out = dict(self.lobes)
        out["diffuse"] = {**self.lobes.get("diffuse", {}), "weight": self.diffuse}
        return out


DEFAULT_MATERIAL = Material("Default")


def shared_tables():
    """The closure tables' fields every material shares: the microfacet albedo tables, the sheen's and
    the thin film's."""
    return (AlbedoTable.table(), AlbedoTable.average(), *GlassAlbedoTable.tables(), sheen.ltc_table(),
            thin_film.colour_table())


def _closure_rows(materials):
    """(M, N_COLUMNS) lobe parameters (defaults where a material leaves one out; weights >= 0) and
    the (M,) lobe masks."""
    params = np.zeros((len(materials), N_COLUMNS))
    masks = np.zeros(len(materials), np.int64)
    for i, m in enumerate(materials):
        given = m.lobe_params()
        for name, lobe in LOBES.items():
            for key, default in lobe.PARAMS.items():
                col = COLUMNS[name][key]
                value = np.broadcast_to(np.asarray(given.get(name, {}).get(key, default), np.float64), (len(default),))
                params[i, col:col + len(default)] = np.clip(value, 0.0, None) if key == "weight" else value
            if params[i, COLUMNS[name]["weight"]:COLUMNS[name]["weight"] + 3].max() > 0:
                masks[i] |= lobe.bit
    return params, masks


class MaterialTable:
    def __init__(self, materials, threads=0):
        self.materials = list(materials)
        self.emission = np.array([m.emission for m in materials], np.float64).reshape(-1, 3)
        params, masks = _closure_rows(materials)
        for i, m in enumerate(materials):
            # Shadow rays evaluate the programs that may be transparent somewhere (integrator/transparency.py).
            if m.program is not None and m.program.may_add(LOBES["transparent"].bit):
                masks[i] |= LOBES["transparent"].bit
        used = np.bitwise_or.reduce(masks) if len(masks) else 0
        self.lobes = tuple(n for n, lobe in LOBES.items() if used & lobe.bit)
        self.emission_varying = np.array([m.emission_varying for m in materials], np.bool_).reshape(-1)
        self.has_emission = bool(len(self.emission) and (self.emission.max() > 0 or self.emission_varying.any()))
        self.threads = threads
        self.closures = Closures(params, masks, self._layer_blend(params, masks), *shared_tables())
        programs = [m.program for m in materials]
        self.programs = [p for p in programs if p is not None]
        self.library = self.programs[0].library if self.programs else None

    def shaders(self, shift=(0.0, 0.0, 0.0), world=None, lamps=()):
        """The kernels' Shaders table (positions relative to ``shift``); a ``world`` program goes
        after the materials' (at index len(materials)), then the ``lamps``' node graph programs."""
        from ..shader import tables
        programs = [m.program for m in self.materials] + ([world] if world is not None else []) + list(lamps)
        library = self.library or next((p.library for p in programs[len(self.materials):]), None)
        return tables.table(programs, library, shift)

    @property
    def needs(self):
        """The per-corner attributes the programs read (uv, generated, object, tangent)."""
        return frozenset().union(*(p.needs for p in self.programs))

    @staticmethod
    def _layer_blend(params, masks):
        """Per material, fresnel_blend over mu of its specular layer over a diffuse base and of its
        coat, each for its roughness and IOR (once per pair); zeros where there is none."""
        blend = np.zeros((len(masks), 2, _BLEND_NODES))
        has = lambda name: (masks & LOBES[name].bit) != 0     # noqa: E731
        for layer, lobe, on in ((LAYER_SPECULAR, "specular", has("specular") & has("diffuse")),
                                (LAYER_COAT, "coat", has("coat"))):
            for i in np.flatnonzero(on):
                key = (float(params[i, COLUMNS[lobe]["roughness"]]), float(params[i, COLUMNS[lobe]["eta"]]))
                blend[i, layer] = fresnel_blend_curve(*key)[1]
        return blend

    def bsdf(self, material_ids, wo, entering=None):
        """The BSDF at shading points with these material ids, seen from local directions wo;
        ``entering`` (N,) tells refractive lobes which side the path arrives from (front if None)."""
        n = len(material_ids)
        entering = np.ones(n, np.bool_) if entering is None else np.ascontiguousarray(entering, np.bool_)
        return BSDF(self.closures, material_ids, wo, entering, self.threads)

    def albedo(self, material_ids):
        mid = np.ascontiguousarray(material_ids, np.int64)
        return launch(OP_ALBEDO, self.closures, mid, np.ones(len(mid), np.bool_), threads=self.threads)[0]

    @property
    def features(self):
        f = [f"lobe:{n}" for n in self.lobes]
        if self.programs:
            f.append(f"shader programs: {len(self.programs)}")
            if self.library.names:
                f.append(f"textures: {len(self.library.names)} ({self.library.texture_bytes / 2**20:.2f} MiB)")
        if self.has_emission:
            f.append("emission")
        if self.emission_varying.any():
            f.append("varying emission")
        return f


_ALBEDO_SAMPLES = 1 << 14


def hemispherical_albedo(materials, samples=_ALBEDO_SAMPLES, seed=0):
    """(M, 3) fraction of uniform diffuse light each material scatters (reflection plus transmission):
    the mean BSDF sample weight over cosine-distributed incident directions, from the front.
    Lambertian-only materials are exact; the others carry a Monte Carlo error of about 1/sqrt(samples)."""
    from .. import warp
    table = MaterialTable(materials)
    out = np.array([m.diffuse for m in materials], np.float64).reshape(-1, 3)
    layered = [i for i, m in enumerate(materials) if not m.is_lambertian]
    if layered:
        rng = np.random.default_rng(seed)
        mid = np.repeat(np.array(layered), samples)
        wo = warp.cosine_hemisphere(rng.random((len(mid), 2)))
        bsdf = table.bsdf(mid, wo, np.ones(len(mid), bool))
        _, weight, _, _ = bsdf.sample(wo, rng.random((len(mid), 3)))
        out[layered] = weight.reshape(len(layered), samples, 3).mean(axis=1)
    return np.clip(out, 0.0, 1.0)


def as_diffuse(materials):
    """Each material as a Lambertian of its hemispherical albedo, emission kept: how radiosity sees
    a scene."""
    albedo = hemispherical_albedo(materials)
    return [Material(m.name, diffuse=tuple(a), emission=m.emission) for m, a in zip(materials, albedo, strict=True)]


__all__ = ["as_diffuse", "Material", "MaterialTable", "DEFAULT_MATERIAL", "Lobe", "LOBES", "BSDF"]
