"""Honest timing: warm up, repeat, report the median and the count."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

from clearnav import _validate
from clearnav._records import record

__all__ = ["Timing", "time_repeated"]

T = TypeVar("T")


@dataclass(frozen=True)
class Timing:
    """Wall times of repeated warm runs of one call, milliseconds."""

    median_ms: float
    min_ms: float
    max_ms: float
    repeats: int
    warmup: int

    def as_dict(self) -> dict[str, object]:
        """The JSON record, keys as the attribute names."""
        return record(self)


def time_repeated(fn: Callable[[], T], *, repeats: int = 21, warmup: int = 2) -> tuple[T, Timing]:
    """Call ``fn`` ``warmup`` times untimed, then ``repeats`` times timed.

    Returns the last result and the timing (median, min, max in ms).
    """
    n = _validate.count("repeats", repeats)
    w = _validate.count("warmup", warmup, minimum=0)
    result = fn()
    for _ in range(w - 1):
        result = fn()
    samples = []
    for _ in range(n):
        t0 = time.perf_counter()
        result = fn()
        samples.append((time.perf_counter() - t0) * 1e3)
    return result, Timing(
        median_ms=statistics.median(samples),
        min_ms=min(samples),
        max_ms=max(samples),
        repeats=n,
        warmup=max(w, 1),
    )
