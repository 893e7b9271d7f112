"""Progress of a long run on stderr: a live bar on a terminal, a few plain lines in a log.

On a terminal the bar is tqdm's, fitted to the terminal's width. Written to a file
or a pipe, there are no carriage returns: one line at the start, one at each tenth
done (at most every ``every_log`` seconds) and one at the end.
"""
import sys
import time


class Progress:
    """``update(n)`` after each n finished items; ``close()`` (or the end) finishes it.

    Parameters
    ----------
    total : int
        Items to do (0 is allowed: a resumed run with nothing left says so once).
    label : str
        What is being done, shown before the count.
    stream : file, optional
        Where to write (default ``sys.stderr``).
    unit : str
        The items' name, for the rate.
    every_log : float
        Least time between two plain lines when ``stream`` is not a terminal [s].
    """

    def __init__(self, total, label="", stream=None, unit="runs", every_log=10.0):
        self.total, self.label, self.unit, self.every_log = int(total), label, unit, every_log
        self.stream = sys.stderr if stream is None else stream
        self.done = 0
        self._start = time.perf_counter()
        self._closed = False
        isatty = getattr(self.stream, "isatty", None)
        if isatty is not None and isatty():
            # tqdm only for a terminal: a log needs none of it
            from tqdm import tqdm
            self._bar = tqdm(total=self.total, desc=label, unit=unit, file=self.stream,
                             dynamic_ncols=True, leave=True)
        else:
            self._bar = None
            self._logged_tenth, self._logged_at = 0, self._start
            self._line(f"{self.total} {unit} to do")
        if self.total == 0:
            self.close()

    def update(self, n=1):
        self.done += n
        if self._bar is not None:
            self._bar.update(n)
        else:
            tenth = 10 * self.done // max(self.total, 1)
            now = time.perf_counter()
            if tenth > self._logged_tenth and now - self._logged_at >= self.every_log:
                self._logged_tenth, self._logged_at = tenth, now
                self._line(f"{self.done}/{self.total} {self.unit}, {self._rate()}")
        if self.done >= self.total:
            self.close()

    def close(self):
        """Finish the bar (or write the closing line); later calls do nothing."""
        if self._closed:
            return
        self._closed = True
        if self._bar is not None:
            self._bar.close()
        else:
            self._line(f"done: {self.done}/{self.total} {self.unit} in "
                       f"{time.perf_counter() - self._start:.1f} s")

    def _rate(self):
        elapsed = time.perf_counter() - self._start
        return f"{self.done / elapsed:.1f} {self.unit}/s" if elapsed > 0 else "-"

    def _line(self, text):
        self.stream.write(f"{self.label}: {text}\n" if self.label else f"{text}\n")
        self.stream.flush()
