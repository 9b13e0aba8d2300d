"""Where a grading's time goes: named wall-clock spans, for the benchmark's breakdown."""

from __future__ import annotations

import contextlib
import threading
import time


class Timings:
    """Seconds by stage; safe to add to from the pipeline's threads."""

    def __init__(self):
        self.seconds: dict[str, float] = {}
        self._lock = threading.Lock()

    @contextlib.contextmanager
    def span(self, name: str):
        """Time the block under ``name`` (added to what is there)."""
        start = time.perf_counter()
        try:
            yield
        finally:
            self.add(name, time.perf_counter() - start)

    def add(self, name: str, seconds: float) -> None:
        """Add a span measured elsewhere (a job's child, timed by the harness)."""
        with self._lock:
            self.seconds[name] = self.seconds.get(name, 0.0) + seconds
