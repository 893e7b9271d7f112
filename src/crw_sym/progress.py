"""A progress bar on stderr: count, rate and time left (no dependency)."""
import sys
import time


class Progress:
    """``update(n)`` after each n finished items; redraws at most every ``every`` seconds."""

    def __init__(self, total, label="", stream=None, every=0.2, width=30, unit="runs"):
        self.total, self.label, self.every, self.width = total, label, every, width
        self.unit = unit
        self.stream = sys.stderr if stream is None else stream
        self.done = 0
        self._start = self._drawn = time.perf_counter()
        self._draw(force=True)

    def update(self, n=1):
        self.done += n
        self._draw(force=self.done >= self.total)

    def _draw(self, force=False):
        now = time.perf_counter()
        if not force and now - self._drawn < self.every:
            return
        self._drawn = now
        elapsed = now - self._start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else float("nan")
        filled = self.width * self.done // max(self.total, 1)
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (self.width - filled)}] "
                          f"{self.done}/{self.total}  {rate:7.1f} {self.unit}/s  "
                          f"{left:6.1f} s left ")
        if self.done >= self.total:
            self.stream.write("\n")
        self.stream.flush()
