"""A one-line progress counter for long runs: on stderr, only when it is a terminal."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """A ``done/total`` counter on one stderr line, redrawn with ``\\r``; silent unless a TTY.

    Parameters
    ----------
    label : str
        Shown before the counter.
    stream : text stream, optional
        Defaults to ``sys.stderr`` at construction.
    min_interval_s : float
        Least time between two redraws, seconds (the last one is always drawn).
    """

    def __init__(self, label: str, stream: TextIO | None = None, min_interval_s: float = 0.1):
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.min_interval_s = min_interval_s
        self._last = 0.0
        self._drawn = False

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if done < total and now - self._last < self.min_interval_s:
            return
        self._last = now
        self._drawn = True
        self.stream.write(f"\r{self.label} {done}/{total}")
        self.stream.flush()

    def close(self) -> None:
        """End the counter line (only if one was drawn)."""
        if self._drawn:
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False
