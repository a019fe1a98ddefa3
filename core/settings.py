"""Render settings, in Cycles' conventions where Cycles has the setting, each declared once in ``SETTINGS``.

A ``Setting`` names its type (that of its default), range, label, description and the panel row that
shows it. From the table come the core's ``RenderSettings`` (the fields and their checks), the Blender
properties of ``scene.ovtigre`` (addon/properties.py), the panel rows (addon/ui.py) and the command line's
flags (tools/ovtigre_cli.py). Adding a setting is adding one ``Setting`` here.
"""
from dataclasses import dataclass, field, make_dataclass
from typing import Any, Callable

MAX_BOUNCE_PASSES = 16        # each adds a float64 RGB image to the film and to every wave
MAX_FORM_FACTOR_RAYS = 1 << 26  # patch sides x rays per side: bounds the form-factor memory (~1 GiB)

# Where a setting's row is drawn: (panel, section). Sections of one panel are drawn in table order, with a
# separator between them.
SAMPLING_METHOD = ("SAMPLING", "method")
SAMPLING = ("SAMPLING", "sampling")
SAMPLING_DENOISE = ("SAMPLING", "denoise")
SAMPLING_CLAMP = ("SAMPLING", "clamp")
SAMPLING_OUTPUT = ("SAMPLING", "output")
PIXEL_FILTER = ("PIXEL_FILTER", "filter")
VIEWPORT = ("VIEWPORT", "viewport")      # Sampling > Viewport: the 3D view's Rendered mode


def _cycles(props, name, default):
    """A Cycles scene property (scene.cycles.<name>), or ``default`` where the Cycles add-on is off."""
    return getattr(getattr(props.id_data, "cycles", None), name, default)


@dataclass(frozen=True)
class Setting:
    name: str
    default: Any                  # its type (bool, int, float, str) is the setting's type
    label: str = ""
    description: str = ""
    items: tuple = ()             # an enum's (identifier, label, description)
    min: float | None = None      # hard limits: Blender's and the core's check
    max: float | None = None
    soft_min: float | None = None  # the UI slider's limits only
    soft_max: float | None = None
    unit: str | None = None       # Blender's unit / subtype of the property
    subtype: str | None = None
    blender: bool = True          # a property of scene.ovtigre
    core: bool = True             # a field of RenderSettings
    from_blender: Callable | None = None   # the core value from scene.ovtigre, where not the property itself
    panel: tuple | None = None    # (panel, section) of its row; None: no row
    text: str | None = None       # the row's label where not ``label``
    heading: str | None = None    # rows of one heading share a line
    shown: Callable | None = None   # props -> whether the row is drawn
    active: Callable | None = None  # props -> whether the row is editable (greyed out when not)
    cli: bool = False             # a flag --name of ``ovtigre_cli.py render`` and ``demo``
    blender_default: Any = None   # the property's default where Blender's differs from the core's

    @property
    def choices(self):
        return tuple(i[0] for i in self.items)

    def check(self, value):
        """Raise ValueError unless ``value`` is in the setting's choices and range."""
        if self.items and value not in self.choices:
            raise ValueError(f"{self.name} must be one of {self.choices}, not {value!r}")
        # A bound read back from Blender's float32 property is the bound (0.01 -> 0.0099999998).
        slack = 1e-6 if isinstance(value, float) else 0
        if self.min is not None and value < self.min - slack * abs(self.min):
            raise ValueError(f"{self.name} must be at least {self.min}, not {value!r}")
        if self.max is not None and value > self.max + slack * abs(self.max):
            raise ValueError(f"{self.name} must be at most {self.max}, not {value!r}")


def _not_direct_or_radiosity(props):
    return props.method not in ("DIRECT", "RADIOSITY")


def _radiosity(props):
    return props.method == "RADIOSITY"


SETTINGS = (
    Setting("method", "PATH", "Method",
            "How the rendering equation is solved: each is a truncation or estimate of the Neumann series "
            "L = sum T^i Le",
            # Ways of solving L = Le + T L (the seed's solution methods); PATH is the full random walk.
            items=(("PATH", "Path Tracing", "Kajiya 1986: the full random walk (the default)"),
                   ("DIRECT", "Direct", "Local illumination: emission plus one bounce of light (Max Bounces 0)"),
                   ("WHITTED", "Whitted", "Whitted 1980: lamps as points with hard shadows, recursion through "
                                          "mirrors and smooth glass only"),
                   ("DISTRIBUTED", "Distributed", "Cook 1984: soft shadows, recursion through glossy lobes, "
                                                  "depth of field; no diffuse inter-reflection"),
                   ("RADIOSITY", "Radiosity", "Goral 1984: diffuse patches, form factors by ray casting, "
                                              "Gauss-Seidel solve")),
            panel=SAMPLING_METHOD, cli=True),
    Setting("radiosity_display", "GATHER", "Display",
            items=(("GATHER", "Final Gather", "Shade each pixel's hit point with exact direct light and one "
                                              "bounce into the patches"),
                   ("PATCHES", "Patches", "Show the piecewise-constant patch radiosities themselves"),
                   ("SMOOTH", "Interpolated", "Show the patch radiosities interpolated over each triangle "
                                              "(continuous across triangles of one plane)")),
            panel=SAMPLING_METHOD, shown=_radiosity),
    Setting("radiosity_patch_size", 0.25, "Patch Size", "Longest edge of a radiosity patch",
            min=1e-4, soft_min=0.01, unit="LENGTH", panel=SAMPLING_METHOD, shown=_radiosity),   # metres
    Setting("radiosity_rays", 256, "Form Factor Rays", "Rays cast from each patch side", min=1, soft_max=4096,
            panel=SAMPLING_METHOD, shown=_radiosity),
    Setting("radiosity_tolerance", 1e-4, "Tolerance",
            "Stop the solve when the largest residual is below this fraction of the largest radiance",
            min=1e-12, max=1.0, panel=SAMPLING_METHOD, shown=_radiosity),
    Setting("radiosity_max_patches", 20000, "Patch Budget",
            "Most patch sides radiosity accepts (memory and time grow with sides x rays)", min=1,
            panel=SAMPLING_METHOD, shown=_radiosity),
    Setting("samples", 64, "Samples", "Samples per pixel (with adaptive sampling, the most a pixel takes)",
            min=1, soft_max=4096, panel=SAMPLING, cli=True),
    # Cycles' adaptive sampling (core/adaptive.py), on in new Blender scenes as in Cycles; off for scripts
    # driving the core, whose tests count on every pixel taking every sample.
    Setting("use_adaptive_sampling", False, "Adaptive Sampling",
            "Stop sampling each pixel once its noise is below the Noise Threshold (Cycles' rule)",
            blender_default=True, panel=SAMPLING, text="", heading="Noise Threshold", cli=True),
    Setting("adaptive_threshold", 0.01, "Noise Threshold",
            "Cycles' noise threshold: lower is less noise and more samples (0 = automatic, from the samples)",
            min=0.0, max=1.0, soft_min=0.001, panel=SAMPLING, text="", heading="Noise Threshold",
            active=lambda props: props.use_adaptive_sampling, cli=True),
    Setting("adaptive_min_samples", 0, "Min Samples",
            "Samples every pixel takes before the noise test (0 = automatic from the threshold: 64 at 0.01)",
            min=0, max=4096, panel=SAMPLING, active=lambda props: props.use_adaptive_sampling),
    Setting("time_limit", 0.0, "Time Limit", "Stop after this many seconds (0 = no limit)", min=0.0,
            unit="TIME_ABSOLUTE", core=False, panel=SAMPLING),
    Setting("seed", 0, "Seed", "Seed of the random sequences; the same seed gives the same image", min=0,
            panel=SAMPLING, cli=True),
    Setting("sampler", "sobol", "Pattern",
            items=(("sobol", "Sobol", "Owen-scrambled Sobol (low discrepancy)"),
                   ("random", "Random", "Independent uniform random numbers")), panel=SAMPLING),
    Setting("light_sampling", "MIS", "Light Sampling",
            items=(("MIS", "MIS", "Combine light and BSDF sampling (power heuristic)"),
                   ("BSDF", "BSDF Only", "Sample directions from the BSDF only (angular form)"),
                   ("LIGHTS", "Lights Only", "Sample lights only (area form); emitters are found by NEE")),
            panel=SAMPLING),
    Setting("use_light_tree", True, "Light Tree",
            "Pick among many lights (65 or more) by Cycles' light tree: their power, bounds and orientation at "
            "each shading point (off: uniformly)", panel=SAMPLING),
    Setting("max_bounces", 12, "Max Bounces", "Cycles' convention: N keeps light that scattered up to N+1 times",
            min=0, soft_max=1024, panel=SAMPLING, active=_not_direct_or_radiosity),
    Setting("transparent_max_bounces", 8, "Transparent Max Bounces",
            "Cycles' Transparent: the transparent surfaces (Transparent BSDF, Principled Alpha) a path or a "
            "shadow ray passes through; at the next surface the path ends and the shadow is opaque", min=0,
            soft_max=1024, panel=SAMPLING),
    Setting("clamp_direct", 0.0, "Clamp Direct",
            "Cycles' Clamp Direct: the largest mean of |RGB| of a sample's direct light (0 = off)", min=0.0,
            panel=SAMPLING_CLAMP),
    Setting("clamp_indirect", 0.0, "Clamp Indirect",
            "Cycles' Clamp Indirect: the largest mean of |RGB| of a sample's indirect light (0 = off)", min=0.0,
            panel=SAMPLING_CLAMP),
    Setting("use_denoising", False, "Denoise",
            "Denoise the final render with Open Image Denoise (the library Blender ships), guided by the "
            "albedo and normal passes; the noisy image is kept as the Noisy Image pass",
            core=False, panel=SAMPLING_DENOISE, cli=True),
    Setting("viewport_samples", 1024, "Max Samples",
            "Samples per pixel the viewport's Rendered mode accumulates before it stops (Cycles' Viewport Samples)",
            min=1, soft_max=4096, core=False, panel=VIEWPORT),
    Setting("viewport_use_adaptive_sampling", False, "Adaptive Sampling",
            "Stop sampling each pixel of the viewport once its noise is below the Noise Threshold (Cycles' "
            "viewport default: off)", core=False, panel=VIEWPORT, text="", heading="Noise Threshold"),
    Setting("viewport_adaptive_threshold", 0.1, "Noise Threshold",
            "The viewport's noise threshold (Cycles' viewport default 0.1; 0 = automatic, from the samples)",
            min=0.0, max=1.0, soft_min=0.001, core=False, panel=VIEWPORT, text="", heading="Noise Threshold",
            active=lambda props: props.viewport_use_adaptive_sampling),
    Setting("viewport_time_limit", 0.0, "Time Limit",
            "Stop refining the viewport after this many seconds (0 = no limit)", min=0.0, unit="TIME_ABSOLUTE",
            core=False, panel=VIEWPORT),
    Setting("viewport_coarse_scale", 8, "Coarse Pass Scale",
            "After a change, a first quick image at 1/this of the viewport's resolution per axis (1 = none)",
            min=1, max=64, core=False, panel=VIEWPORT),
    Setting("viewport_denoise", False, "Denoise",
            "Denoise the viewport's image with Open Image Denoise once it stops refining (Max Samples or Time "
            "Limit reached)", core=False, panel=VIEWPORT),
    Setting("threads", 0, "Threads", "Ray-casting threads (0 = all cores)", min=0, panel=SAMPLING_OUTPUT),
    Setting("denoising_passes", False, "Denoising Data",
            "Write Denoising Albedo and Denoising Normal passes for the compositor's Denoise node",
            core=False, panel=SAMPLING_OUTPUT),
    Setting("variance_pass", False, "Variance",
            "Write a Variance pass: the estimated variance of each pixel's mean, from the sum of squared samples",
            core=False, panel=SAMPLING_OUTPUT),
    Setting("sample_count_pass", False, "Sample Count",
            "Write a Sample Count pass: the samples each pixel took (where adaptive sampling spent them)",
            core=False, panel=SAMPLING_OUTPUT),
    Setting("bounce_passes", False, "Bounce Passes",
            "Write passes Bounce 0 ... Bounce K and Bounce >K: the light that scattered exactly i times (the "
            "terms of the Neumann series); they sum to Combined",
            core=False, panel=SAMPLING_OUTPUT, text="", heading="Bounce Passes"),
    Setting("bounce_pass_count", 3, "Last Bounce Pass", "K: the last bounce with a pass of its own",
            min=0, max=MAX_BOUNCE_PASSES, core=False, panel=SAMPLING_OUTPUT, text="K", heading="Bounce Passes",
            active=lambda props: props.bounce_passes),
    # The core's one field for both: K >= 0 writes passes Bounce 0..K and Bounce >K (the Neumann terms).
    Setting("bounce_passes", -1, description="The last bounce pass K; -1 = off", min=-1, max=MAX_BOUNCE_PASSES,
            blender=False, from_blender=lambda props: props.bounce_pass_count if props.bounce_passes else -1),
    Setting("filter_type", "BLACKMAN_HARRIS", "Pixel Filter", "Pixel filter type (Cycles' filters)",
            items=(("BOX", "Box", "Box filter, one pixel wide (as Blender's Cycles)"),     # Cycles' pixel_filter_type
                   ("GAUSSIAN", "Gaussian", "Gaussian filter"),
                   ("BLACKMAN_HARRIS", "Blackman-Harris", "Blackman-Harris filter")),
            panel=PIXEL_FILTER, text="Type"),
    # Pixels, within Cycles' limits. As in Cycles, the support is this (BOX), 2x (BLACKMAN_HARRIS) or 3x
    # (GAUSSIAN, sigma = width/4); Blender's Cycles renders a box one pixel wide whatever the width says.
    Setting("filter_width", 1.5, "Width", "Pixel filter width", min=0.01, max=10.0, subtype="PIXEL",
            from_blender=lambda props: 1.0 if props.filter_type == "BOX" else props.filter_width,
            panel=PIXEL_FILTER, text="Width", shown=lambda props: props.filter_type != "BOX"),
    # Blender's Film > Transparent (scene.render.film_transparent, as Cycles reads it).
    Setting("film_transparent", False, description="Camera rays that leave the scene give alpha 0 and no world "
                                                   "colour (the world still lights the scene)",
            blender=False, from_blender=lambda props: bool(props.id_data.render.film_transparent)),
    # Cycles' Film > Transparent > Transparent Glass and its Roughness Threshold (scene.cycles', so a
    # scene set up for Cycles renders the same).
    Setting("film_transparent_glass", False, description="With Film > Transparent, glass refracting the "
                                                          "background shows it as transparent",
            blender=False, from_blender=lambda props: bool(_cycles(props, "film_transparent_glass", False))),
    Setting("film_transparent_roughness", 0.1, description="Glass up to this roughness is transparent glass",
            min=0.0, max=1.0, blender=False,
            from_blender=lambda props: float(_cycles(props, "film_transparent_roughness", 0.1))),
    # Cycles' Light Paths > Min Light Bounces, as the first vertex (0: the camera ray's hit) at
    # which Russian roulette may end a path.
    Setting("rr_min_bounces", 2, description="Russian roulette at the surface hits from this path vertex on "
                                             "(Cycles: Min Light Bounces + 2)", min=0, blender=False,
            from_blender=lambda props: int(_cycles(props, "min_light_bounces", 0)) + 2),
    Setting("wave_size", 1 << 17, description="Paths in flight; bounds memory", min=1, blender=False),
)


def blender_settings(table=SETTINGS):
    """The settings that are properties of scene.ovtigre, in table order."""
    return [s for s in table if s.blender]


def core_fields(table=SETTINGS):
    """The settings that are fields of RenderSettings, in table order."""
    return [s for s in table if s.core]


def panel_rows(panel, table=SETTINGS):
    """The settings drawn in ``panel``, in table order."""
    return [s for s in table if s.blender and s.panel is not None and s.panel[0] == panel]


def make_render_settings(table=SETTINGS, name="RenderSettings"):
    """A dataclass with a field per core setting, checked against its declared range and choices."""
    checks = {s.name: s for s in core_fields(table)}

    def __post_init__(self):
        for n, s in checks.items():
            s.check(getattr(self, n))

    return make_dataclass(name, [(s.name, type(s.default), field(default=s.default)) for s in checks.values()],
                          namespace={"__post_init__": __post_init__, "__module__": __name__,
                                     "__doc__": "The core's settings; see SETTINGS for each one's meaning."})


RenderSettings = make_render_settings()


def _choices(name):
    return next(s for s in SETTINGS if s.name == name and s.core).choices


METHODS = _choices("method")
FILTER_TYPES = _choices("filter_type")
