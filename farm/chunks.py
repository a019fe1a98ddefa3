"""Chunks of a still: ranges of sample indices, and the ordered merge of their films.

A chunk is the sample indices [start, end) of every pixel, never a seed: the sampler keys each
sample by pixel and index, so the chunks together draw exactly the samples of one render and a
Sobol sequence stays stratified across them. Films are float64 sums; merging them always in
chunk order fixes the order of the additions, so the merged film does not depend on which chunk
finished first.
"""
from dataclasses import dataclass, field

from ..core.film import Film


def sample_ranges(total, chunk_samples):
    """[(start, end)] covering sample indices 0..total-1 in chunks of ``chunk_samples``."""
    if total < 1 or chunk_samples < 1:
        raise ValueError("samples and chunk size must be positive")
    return [(s, min(s + chunk_samples, total)) for s in range(0, total, chunk_samples)]


@dataclass
class WorkerTally:
    tasks: int = 0              # chunks, or frames
    samples: int = 0            # pixel samples
    render_seconds: float = 0.0
    load_seconds: float = 0.0   # opening the .blend, sync and build, when the worker had to

    def count(self, film, render_seconds, load_seconds):
        """One more task's film, from this worker."""
        self.tasks += 1
        self.samples += int(film.count.sum())
        self.render_seconds += render_seconds
        self.load_seconds += load_seconds

    @property
    def samples_per_second(self):
        return self.samples / self.render_seconds if self.render_seconds > 0 else 0.0


@dataclass
class ChunkLedger:
    """Collects chunk films as they arrive and merges them in chunk order, each chunk once.

    A chunk whose result comes twice (a retry and a late original) is counted the first time
    only; the second is recorded in ``duplicates`` and dropped.
    """
    ranges: list
    film: Film = None                   # made like chunk 0's film when that arrives
    merged: int = 0                     # chunks 0..merged-1 are in ``film``
    pending: dict = field(default_factory=dict)
    received: set = field(default_factory=set)
    duplicates: list = field(default_factory=list)
    workers: dict = field(default_factory=dict)

    def add(self, index, film, worker="?", render_seconds=0.0, load_seconds=0.0):
        """Take chunk ``index``'s film; returns False (and merges nothing) if it was already taken."""
        if not 0 <= index < len(self.ranges):
            raise ValueError(f"no chunk {index}: the job has {len(self.ranges)}")
        if index in self.received:
            self.duplicates.append((index, worker))
            return False
        start, end = self.ranges[index]
        expected = float(end - start)
        if film.count.size and not (film.count == expected).all():
            raise ValueError(f"chunk {index} holds {film.samples_per_pixel:g} samples per pixel, not {expected:g}")
        self.received.add(index)
        self.pending[index] = film
        self.workers.setdefault(worker, WorkerTally()).count(film, render_seconds, load_seconds)
        while self.merged in self.pending:
            f = self.pending.pop(self.merged)
            if self.film is None:
                self.film = Film(f.width, f.height, f.bounce_passes, f.light_groups)
            self.film.merge(f)
            self.merged += 1
        return True

    @property
    def done(self):
        return self.merged == len(self.ranges)

    @property
    def samples_done(self):
        """Samples per pixel received so far (merged or waiting for an earlier chunk)."""
        return sum(self.ranges[i][1] - self.ranges[i][0] for i in self.received)
