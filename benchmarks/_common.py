"""Shared helpers of the planner benchmarks: seeded maps, far-apart cells, timing, checks.

Cells are ``(x, y)`` = (column, row) and arrays are indexed ``[y, x]``, as in
clearnav. Nothing here is timed itself; every benchmark times its own calls.
"""

from __future__ import annotations

import json
import math
import os
import platform
import statistics
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from importlib import metadata
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

Cell = tuple[int, int]
REPO_ROOT = Path(__file__).resolve().parents[1]
SQRT2 = math.sqrt(2.0)


def random_grid(size_cells: int, density: float, seed: int) -> NDArray[np.bool_]:
    """(size, size) bool, True = blocked, each cell blocked with probability ``density``.

    Uses ``numpy.random.default_rng(seed).random((size, size)) < density``, so the
    map is reproducible from ``(size_cells, density, seed)`` alone.
    """
    return np.random.default_rng(seed).random((size_cells, size_cells)) < density


@dataclass(frozen=True, kw_only=True)
class Query:
    """A start and goal far apart and connected on a grid.

    ``component_share`` is the fraction of all cells in the free component that
    holds both (the largest one).
    """

    start: Cell
    goal: Cell
    component_share: float


def far_apart_query(blocked: NDArray[np.bool_]) -> Query:
    """Cells of the largest free component nearest the two opposite corners (0, 0), (W-1, H-1).

    Components are 4-connected, which is exactly reachability for an
    8-connected planner without corner cutting (a diagonal step is allowed only
    when both orthogonal cells are free, so it can always be replaced by two
    straight steps). "Nearest" means smallest ``x + y`` resp. largest ``x + y``,
    ties broken by row-major order.
    """
    labels, count = ndimage.label(~blocked)
    if count == 0:
        raise ValueError("the grid has no free cell")
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    biggest = int(sizes.argmax())
    ys, xs = np.nonzero(labels == biggest)
    diagonal_rank = xs + ys
    i, j = int(diagonal_rank.argmin()), int(diagonal_rank.argmax())
    return Query(
        start=(int(xs[i]), int(ys[i])),
        goal=(int(xs[j]), int(ys[j])),
        component_share=float(sizes[biggest]) / blocked.size,
    )


def path_length_cells(path_xy: NDArray[np.integer[Any]]) -> float:
    """Sum of Euclidean step lengths of an (N, 2) path of 8-connected cells, in cells."""
    if len(path_xy) < 2:
        return 0.0
    steps = np.abs(np.diff(np.asarray(path_xy, dtype=np.int64), axis=0)).sum(axis=1)
    if np.any((steps < 1) | (steps > 2)):
        raise ValueError("path has a step that is not one 8-connected move")
    diagonal = int(np.count_nonzero(steps == 2))
    return (len(steps) - diagonal) + diagonal * SQRT2


def relative_difference(a: float, b: float) -> float:
    """|a - b| / max(|a|, |b|), 0.0 when both are 0."""
    scale = max(abs(a), abs(b))
    return abs(a - b) / scale if scale else 0.0


def time_interleaved(
    contenders: Mapping[str, Callable[[], object]], repeats: int
) -> dict[str, list[float]]:
    """Wall times (s) of each contender: one untimed warm-up each, then ``repeats`` rounds.

    Each round runs every contender once, in order, so a noisy neighbour on a
    shared machine slows all of them alike and the ratios stay meaningful.
    """
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    for fn in contenders.values():
        fn()
    times: dict[str, list[float]] = {name: [] for name in contenders}
    for _ in range(repeats):
        for name, fn in contenders.items():
            t0 = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t0)
    return times


def median_ms(times_s: list[float]) -> float:
    """Median of wall times given in seconds, in milliseconds."""
    return statistics.median(times_s) * 1e3


@dataclass(frozen=True, kw_only=True)
class Check:
    """One benchmark target: ``value op threshold`` decides PASS or MISS."""

    target: str
    value: float
    unit: str
    op: Literal[">=", "<="]
    threshold: float

    @property
    def passed(self) -> bool:
        """True when the measured value meets the target."""
        if self.op == ">=":
            return self.value >= self.threshold
        return self.value <= self.threshold

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready fields plus ``passed``."""
        return {**asdict(self), "passed": self.passed}


def format_value(value: float, unit: str) -> str:
    """A compact human-readable number with its unit."""
    if unit == "exp/s":
        return f"{value / 1e6:.2f} M exp/s"
    if unit == "B/cell":
        return f"{value:.1f} B/cell"
    if unit == "x":
        return f"{value:.2f}x"
    return f"{value:.3g} {unit}"


def checks_table(checks: list[dict[str, Any]]) -> str:
    """Markdown table of checks (dicts from :meth:`Check.as_dict`)."""
    lines = ["| target | measured | result |", "|---|---|---|"]
    for c in checks:
        wanted = f"{c['op']} {format_value(c['threshold'], c['unit'])}"
        verdict = "PASS" if c["passed"] else "MISS"
        lines.append(
            f"| {c['target']} ({wanted}) | {format_value(c['value'], c['unit'])} | {verdict} |"
        )
    return "\n".join(lines)


def machine_info() -> dict[str, Any]:
    """Facts about the machine and the library versions the numbers depend on."""
    cpu = platform.processor() or "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    versions = {}
    for package in ("clearnav", "numpy", "numba", "scipy", "scikit-image", "tcod", "pyastar2d"):
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            versions[package] = "not installed"
    return {
        "nproc": os.cpu_count(),
        "cpu_model": cpu,
        "python": platform.python_version(),
        "platform": platform.platform(),
        "load_average_1m": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
        "versions": versions,
    }


def print_report(title: str, result: Mapping[str, Any]) -> None:
    """Print a benchmark's results as JSON, then its checks as a markdown table."""
    shown = {k: v for k, v in result.items() if k != "checks"}
    print(f"## {title}\n")
    print(json.dumps(shown, indent=2, default=str))
    print()
    print(checks_table(list(result["checks"])))
