"""The renderer: a scene, settings and a film window, rendered progressively in waves."""
import time

from .accel import Accelerator
from .adaptive import AdaptiveSampling
from .device import embree
from .film import Film
from .integrators import PathTracer
from .integrators.methods import method_for
from .radiosity import non_diffuse_materials
from .radiosity import solve as solve_radiosity
from .settings import RenderSettings


class Renderer:
    """Renders ``scene`` at ``width`` x ``height``; ``window`` = (x0, y0, w, h) crops the film.

    ``add_samples(k)`` adds the next k sample indices to every pixel of the window
    (with ``use_adaptive_sampling``, to the pixels still sampling: core/adaptive.py);
    it can be called repeatedly (progressive rendering) and stops early, between kernel
    launches, when ``should_stop()`` returns True. RADIOSITY solves its patches when the
    renderer is built: ``should_stop`` and ``progress(fraction, stage)`` given
    here reach that solve (it raises RadiosityCancelled when stopped).

    A stop is honoured once every pixel has a sample; with ``stop_anywhere`` (the viewport, which
    throws away a pass that a newer change stopped) after any launch. ``restart``, ``resize`` and
    ``refresh`` serve interactive rendering: a new view, a new size, or edited materials and lights.
    """

    def __init__(self, scene, settings=None, width=64, height=64, window=None, should_stop=None, progress=None,
                 stop_anywhere=False):
        self.scene = scene
        self.settings = settings or RenderSettings()
        self.width, self.height = int(width), int(height)
        x0, y0, w, h = window if window is not None else (0, 0, self.width, self.height)
        self.window = (int(x0), int(y0), int(w), int(h))
        self.warnings = []
        flattened = non_diffuse_materials(self.scene.materials) if self.settings.method == "RADIOSITY" else []
        if flattened:
            self.warnings.append("radiosity treats glossy and transmissive materials as diffuse of their "
                                 "albedo: " + ", ".join(sorted(set(flattened))))
        self.restart()                      # the film, sample 0 and adaptive sampling's state
        self.radiosity = None
        self._should_stop, self._progress = should_stop, progress
        self.stop_anywhere = stop_anywhere
        self._revision = None
        self.embree_scene = None
        self.seconds = 0.0
        self.build_seconds = 0.0
        try:
            self._build()
        except BaseException:
            self.close()            # a refused or cancelled radiosity solve leaves no embree scene behind
            raise

    def _build(self):
        start = time.perf_counter()
        self.close()
        shift = self.scene.camera.position
        if self.settings.method == "RADIOSITY":
            # The form factors trace big batches: embreex's batch API is the natural tool there.
            accel = Accelerator(self.scene.vertices - shift, self.settings.threads, self.scene.triangles)
            try:
                self.radiosity = solve_radiosity(self.scene, self.settings, accel, shift,
                                                 self._should_stop, self._progress)
            finally:
                accel.close()
            if not self.radiosity.stats["converged"]:
                self.warnings.append(f"radiosity stopped after {self.radiosity.stats['iterations']} sweeps at a "
                                     f"residual of {self.radiosity.stats['residual']:.2e}")
        self.embree_scene = embree.Scene(self.scene.vertices, self.scene.triangles, origin=shift)
        self._shift = shift
        self._make_integrator()
        self._revision = self.scene.geometry_revision
        self.build_seconds += time.perf_counter() - start

    def _film(self, width, height):
        return Film(width, height, self.settings.bounce_passes, self.scene.light_groups)

    def _make_integrator(self):
        method = method_for(self.settings, self.radiosity)
        self.integrator = PathTracer(self.scene, self.settings, self.embree_scene, self._shift, method)

    def restart(self, camera=None):
        """Drop every sample and start again from sample 0, seen through ``camera`` where one is given
        (the integrator reads the camera at each launch: nothing is rebuilt)."""
        if camera is not None:
            self.scene.camera = camera
        self.film = self._film(self.window[2], self.window[3])
        self.next_sample = 0
        self.adaptive = (AdaptiveSampling(self.settings.adaptive_threshold, self.settings.adaptive_min_samples,
                                          self.settings.samples) if self.settings.use_adaptive_sampling else None)

    def resize(self, width, height):
        """Render the whole image at a new size, from sample 0."""
        self.width, self.height = int(width), int(height)
        self.window = (0, 0, self.width, self.height)
        self.restart()

    def refresh(self, settings=None):
        """Take up edits of the scene's materials, lights or world (and new ``settings``), and restart.
        The accelerator is rebuilt only where the geometry changed (or a radiosity solve depends on
        the edit)."""
        start = time.perf_counter()
        if settings is not None:
            self.settings = settings
        if (self.embree_scene is None or self.scene.geometry_revision != self._revision
                or self.settings.method == "RADIOSITY"):
            self._build()
        else:
            self._make_integrator()
            self.build_seconds += time.perf_counter() - start
        self.restart()

    def coarse_film(self, width, height, should_stop=None):
        """One sample per pixel of the whole image at another (smaller) size, in a film of its own: the
        viewport's quick first look. Returns (film, finished)."""
        film = self._film(width, height)
        start = time.perf_counter()
        finished = self.integrator.trace((0, 0, width, height), width, height, 0, 1, film, should_stop,
                                         stop_anywhere=self.stop_anywhere)
        self.seconds += time.perf_counter() - start
        return film, finished

    @property
    def features(self):
        return self.integrator.features

    def add_samples(self, count, should_stop=None):
        """Add the next ``count`` sample indices; returns False if stopped early."""
        if self.adaptive is None:
            finished = self._trace_range(self.next_sample, count, self.film, should_stop)
            self.next_sample += count
            return finished
        end = self.next_sample + count
        while self.next_sample < end:
            # Between checks the set of pixels sampled is fixed: trace up to the next boundary at once.
            stop = min(end, self.adaptive.next_boundary(self.next_sample))
            mask = self.adaptive.pixels_to_sample(self.film, self.next_sample)
            finished = self._trace_range(self.next_sample, stop - self.next_sample, self.film, should_stop, mask)
            self.next_sample = stop
            if not finished:
                return False
            if self.adaptive.is_check(stop):
                self.adaptive.check(self.film)
        return True

    @property
    def converged(self):
        """True when adaptive sampling has stopped every pixel for the rest of the render."""
        return self.adaptive is not None and self.adaptive.done(self.film)

    def render_range(self, start, end, should_stop=None):
        """A new film holding sample indices [start, end) of every pixel of the window.

        These are the samples a full render draws there (the sampler keys each by pixel and
        index), so films of consecutive ranges, merged in range order, make the full render.
        Every pixel takes every sample of the range: adaptive sampling needs the whole film.
        ``self.film`` is left alone. Returns (film, finished).
        """
        if not 0 <= start <= end:
            raise ValueError(f"sample range [{start}, {end}) is not a range of sample indices")
        film = self._film(self.window[2], self.window[3])
        return film, self._trace_range(start, end - start, film, should_stop)

    def _trace_range(self, first_sample, count, film, should_stop, mask=None):
        if self.embree_scene is None or self.scene.geometry_revision != self._revision:   # closed or edited
            self._build()
        start = time.perf_counter()
        finished = self.integrator.trace(self.window, self.width, self.height, first_sample, count, film,
                                         should_stop, mask, self.stop_anywhere)
        self.seconds += time.perf_counter() - start
        return finished

    def render(self, samples=None, should_stop=None):
        self.add_samples(samples or self.settings.samples, should_stop)
        return self.film

    @property
    def stats(self):
        return {"samples_per_pixel": self.film.samples_per_pixel,
                **({"active_pixels": self.adaptive.active_count,
                    "noise_threshold": self.adaptive.threshold,
                    "min_samples": self.adaptive.min_samples} if self.adaptive is not None else {}),
                "rays": self.integrator.rays_cast,
                "shadow_rays": self.integrator.shadow_rays_cast,
                "seconds": self.seconds,
                "build_seconds": self.build_seconds,
                "mrays_per_second": self.integrator.rays_cast / self.seconds / 1e6 if self.seconds > 0 else 0.0,
                "features": list(self.features),
                **({"radiosity": dict(self.radiosity.stats)} if self.radiosity is not None else {})}

    def close(self):
        if self.embree_scene is not None:
            self.embree_scene.close()
            self.embree_scene = None


def render(scene, settings=None, width=64, height=64):
    """Render a scene in one call and return its film."""
    r = Renderer(scene, settings, width, height)
    try:
        return r.render()
    finally:
        r.close()
