"""The progress line of compute_trajectory(..., progress=...): the line gran-sim and gran-analyze
print with --progress (docs/analyses.md), on sys.stderr."""

import math
import sys
import time

DEFAULT_SECONDS = 10.0  # gran-analyze --progress's default


def _interval(progress):
    """Seconds between plain lines for a progress= argument: True is --progress's default, a
    number is --progress SECONDS; False or None: no progress."""
    if progress is None or progress is False:
        return None
    if progress is True:
        return DEFAULT_SECONDS
    try:
        seconds = float(progress)
    except (TypeError, ValueError):
        seconds = math.nan
    if not (math.isfinite(seconds) and seconds >= 0):
        raise ValueError(f"progress: expected True, False or a number of seconds >= 0, found "
                         f"{progress!r}")
    return seconds


def eta_text(seconds):
    """'ETA 19 s', 'ETA 3 min 10 s', 'ETA 2 h 5 min', or 'ETA ?'."""
    if not (math.isfinite(seconds) and seconds >= 0):
        return "ETA ?"
    s = round(seconds)
    if s < 60:
        return f"ETA {s} s"
    if s < 3600:
        return f"ETA {s // 60} min {s % 60} s"
    return f"ETA {s // 3600} h {s // 60 % 60} min"


class Progress:
    """'PATH: frame 40 of 100, 3.1 frames/s, ETA 19 s' on sys.stderr: redrawn in place on a
    terminal (at least once a second), else one line every `seconds` (0: every frame)."""

    def __init__(self, progress, prefix, total):
        self.seconds = _interval(progress)
        self.prefix, self.total, self.done = prefix, total, 0
        self.stream = sys.stderr
        self.terminal = self.seconds is not None and self.stream.isatty()
        if self.terminal:
            self.seconds = min(self.seconds, 1.0)
        self.start = self.last = time.monotonic()
        self.drawn = False

    def step(self):
        self.done += 1
        if self.seconds is None:
            return
        now = time.monotonic()
        if now - self.last < self.seconds:
            return
        self.last = now
        elapsed = now - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else math.nan
        line = (f"{self.prefix}frame {self.done} of {self.total}, {rate:.3g} frames/s, "
                f"{eta_text(left)}")
        if self.terminal:
            self.stream.write("\r\x1b[K" + line)
            self.drawn = True
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.drawn:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
        return False
