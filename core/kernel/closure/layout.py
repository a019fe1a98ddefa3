"""The closure table: one row of float64 per material, each lobe's parameters at fixed columns,
and a lobe mask (int64 bits) per material saying which lobes carry weight. Plain Python (importing
it does not import numba).

``LOBE_PARAMS`` names each lobe's parameters with their defaults, in column order; the column
constants below are what kernels read (numba folds module-level ints into the code).
"""
from collections import namedtuple

DIFFUSE, CONDUCTOR, SPECULAR, GLASS = 1, 2, 4, 8
# Transparent BSDF (and Principled Alpha): light passes straight through with this weight. It is no
# BSDF lobe: the path tracer passes through it (a transparent bounce) and shadow rays carry it, so the
# BSDF kernels read a mask without it (BSDF_LOBES).
TRANSPARENT = 16
# The Principled BSDF's coat: a clear GGX dielectric over every other lobe of the material, which
# it dims by its albedo and tints by Beer's law along the refracted outgoing direction (closure/coat.py).
COAT = 32
# The Translucent BSDF: Lambertian transmission, cosine-weighted on the other side (closure/translucent.py).
TRANSLUCENT = 64
# The Holdout shader: no BSDF either. A camera path that may still show a transparent background
# (integrator/megakernel.py) loses this much of its alpha there; what it covers scatters nothing.
HOLDOUT = 128
# Microfiber sheen (closure/sheen.py): a diffuse-kind lobe; the Principled BSDF's is also a layer
# over all its other lobes and its emission, which it dims by its albedo.
SHEEN = 256
BSDF_LOBES = DIFFUSE | CONDUCTOR | SPECULAR | GLASS | COAT | TRANSLUCENT | SHEEN
DIFFUSE_KINDS = DIFFUSE | TRANSLUCENT | SHEEN      # Cycles' diffuse closures: ray visibility, Light Path, bounces
LAYERS = COAT | SHEEN                              # the lobes that lie over the others
LOBE_BITS = {"diffuse": DIFFUSE, "conductor": CONDUCTOR, "specular": SPECULAR, "glass": GLASS,
             "transparent": TRANSPARENT, "coat": COAT, "translucent": TRANSLUCENT, "holdout": HOLDOUT,
             "sheen": SHEEN}

LOBE_PARAMS = {
    "diffuse": {"weight": (0.0, 0.0, 0.0), "roughness": (0.0,),     # Oren-Nayar above 1e-5
                "color": (0.0, 0.0, 0.0)},                          # its multiple-scattering albedo
    # aspect: alpha_x = alpha aspect along the shading tangent, alpha_y = alpha / aspect across it
    # (1: isotropic; the tangent is the program's, integrator/shade_surface.py).
    # beckmann: 1 for the Beckmann distribution (single scatter), 0 for GGX.
    # film_thickness (nm) and film_ior: a thin film over the lobe (closure/thin_film.py; none at 0).
    "conductor": {"weight": (0.0, 0.0, 0.0), "roughness": (0.5,), "aspect": (1.0,), "f0": (1.0, 1.0, 1.0),
                  "f82": (1.0, 1.0, 1.0), "schlick": (1.0,), "multiscatter": (1.0,), "beckmann": (0.0,),
                  "film_thickness": (0.0,), "film_ior": (1.33,)},
    "specular": {"weight": (0.0, 0.0, 0.0), "roughness": (0.5,), "aspect": (1.0,), "eta": (1.5,),
                 "tint": (1.0, 1.0, 1.0), "multiscatter": (1.0,), "film_thickness": (0.0,), "film_ior": (1.33,)},
    "glass": {"weight": (0.0, 0.0, 0.0), "roughness": (0.0,), "eta": (1.45,), "refract_only": (0.0,),
              "tint_reflection": (1.0,),          # 0: the weight tints refraction only (Principled)
              "multiscatter": (0.0,), "multiscatter_color": (1.0, 1.0, 1.0), "beckmann": (0.0,),
              "f0_tint": (1.0, 1.0, 1.0),         # F0's colour (the Principled Specular Tint)
              "film_thickness": (0.0,), "film_ior": (1.33,)},
    "transparent": {"weight": (0.0, 0.0, 0.0)},
    # amount: how much of the layers below it covers (the Principled Coat Weight; weight is that
    # times the Mix Shaders' weight); tint: their colour at normal incidence through it.
    "coat": {"weight": (0.0, 0.0, 0.0), "roughness": (0.03,), "eta": (1.5,), "tint": (1.0, 1.0, 1.0),
             "amount": (1.0,), "multiscatter": (1.0,)},
    "translucent": {"weight": (0.0, 0.0, 0.0)},
    "holdout": {"weight": (0.0, 0.0, 0.0)},
    # cover: how much of the lobes below it covers (Principled: Sheen Weight x Sheen Tint; 0 for the
    # Sheen BSDF, which is no layer); weight is that times the Mix Shaders' weight.
    "sheen": {"weight": (0.0, 0.0, 0.0), "roughness": (0.5,), "cover": (0.0, 0.0, 0.0)},
}


def _columns():
    out, col = {}, 0
    for lobe, params in LOBE_PARAMS.items():
        out[lobe] = {}
        for key, default in params.items():
            out[lobe][key] = col
            col += len(default)
    return out, col


COLUMNS, N_COLUMNS = _columns()

D_WEIGHT = COLUMNS["diffuse"]["weight"]
D_ROUGHNESS = COLUMNS["diffuse"]["roughness"]
D_COLOR = COLUMNS["diffuse"]["color"]
C_WEIGHT = COLUMNS["conductor"]["weight"]
C_ROUGHNESS = COLUMNS["conductor"]["roughness"]
C_ASPECT = COLUMNS["conductor"]["aspect"]
C_F0 = COLUMNS["conductor"]["f0"]
C_F82 = COLUMNS["conductor"]["f82"]
C_SCHLICK = COLUMNS["conductor"]["schlick"]
C_MULTISCATTER = COLUMNS["conductor"]["multiscatter"]
C_BECKMANN = COLUMNS["conductor"]["beckmann"]
C_FILM = COLUMNS["conductor"]["film_thickness"]          # thickness, then IOR
S_WEIGHT = COLUMNS["specular"]["weight"]
S_ROUGHNESS = COLUMNS["specular"]["roughness"]
S_ASPECT = COLUMNS["specular"]["aspect"]
S_ETA = COLUMNS["specular"]["eta"]
S_TINT = COLUMNS["specular"]["tint"]
S_MULTISCATTER = COLUMNS["specular"]["multiscatter"]
S_FILM = COLUMNS["specular"]["film_thickness"]           # thickness, then IOR
G_WEIGHT = COLUMNS["glass"]["weight"]
G_ROUGHNESS = COLUMNS["glass"]["roughness"]
G_ETA = COLUMNS["glass"]["eta"]
G_REFRACT_ONLY = COLUMNS["glass"]["refract_only"]
G_TINT_REFLECTION = COLUMNS["glass"]["tint_reflection"]
G_MULTISCATTER = COLUMNS["glass"]["multiscatter"]
G_MULTISCATTER_COLOR = COLUMNS["glass"]["multiscatter_color"]
G_BECKMANN = COLUMNS["glass"]["beckmann"]
G_F0_TINT = COLUMNS["glass"]["f0_tint"]
G_FILM = COLUMNS["glass"]["film_thickness"]              # thickness, then IOR (relative to the front side)
T_WEIGHT = COLUMNS["transparent"]["weight"]
K_WEIGHT = COLUMNS["coat"]["weight"]
K_ROUGHNESS = COLUMNS["coat"]["roughness"]
K_ETA = COLUMNS["coat"]["eta"]
K_TINT = COLUMNS["coat"]["tint"]
K_AMOUNT = COLUMNS["coat"]["amount"]
K_MULTISCATTER = COLUMNS["coat"]["multiscatter"]
L_WEIGHT = COLUMNS["translucent"]["weight"]
H_WEIGHT = COLUMNS["holdout"]["weight"]
SH_WEIGHT = COLUMNS["sheen"]["weight"]
SH_ROUGHNESS = COLUMNS["sheen"]["roughness"]
SH_COVER = COLUMNS["sheen"]["cover"]
# The colour-weight columns of the BSDF lobes (what a transparent surface's pass probability weighs).
BSDF_WEIGHTS = tuple(COLUMNS[name]["weight"] for name, bit in LOBE_BITS.items() if bit & BSDF_LOBES)

# What the kernels get: the table, the masks, each layered material's Fresnel-blend curves over mu
# (M, 2, n_mu: the specular layer's, then the coat's; zeros where there is none) and the microfacet
# albedo tables:
# ggx_e (mu, roughness) and its average over mu ggx_e_avg (roughness,), on uniform grids over [0, 1];
# glass_e (side, roughness, mu, F0^(1/4)) and glass_e_avg (side, roughness, F0^(1/4)), side 1 leaving;
# the sheen's LTC table sheen_ltc (a, b, albedo; roughness, mu); thin-film interference's colour
# table thin_film (materials/thin_film.py).
Closures = namedtuple("Closures", "params lobes layer_blend ggx_e ggx_e_avg glass_e glass_e_avg sheen_ltc thin_film")

LAYER_SPECULAR, LAYER_COAT = 0, 1          # layer_blend's second index

# The batch kernel's operations (bsdf.bsdf_batch).
OP_EVAL, OP_EVAL_LOBES, OP_SAMPLE, OP_LOBE_WEIGHT, OP_ALBEDO = 0, 1, 2, 3, 4
