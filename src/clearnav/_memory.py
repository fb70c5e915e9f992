"""The memory guard's implementation; the public face is :mod:`clearnav.memory`.

How much memory a plan or a clearance map needs, checked before it is allocated.

A plan on a 20000x20000 map needs about 18 GB: every cell holds two float64
clearance maps, the search's cost and parent arrays and the penalty multiplier.
Rather than let the operating system kill the process minutes in, the functions
that allocate per-cell arrays (:func:`~clearnav.grid.clearance_map`, the
navigation map, every planner) estimate what they will add and raise
:class:`~clearnav.errors.MemoryLimitError` up front when it exceeds the limit.

The limit is, by default, the memory the machine has available now
(``MemAvailable`` of ``/proc/meminfo``, capped by a cgroup v2 ``memory.max``;
``sysconf`` where there is no ``/proc``; no check where neither exists). Work
estimated under 64 MiB is never checked, so small maps pay nothing. Change it
for a block of code with :func:`memory_limit`::

    with memory_limit(30e9):     # allow up to 30 GB (swap, or an estimate you distrust)
        nav = navigation_map(grid)
    with memory_limit(None):     # no check at all
        ...

The policy is a :class:`contextvars.ContextVar`, so it is scoped to the block
and to the thread or task that set it (a new thread starts with the default).

The estimates are per cell, written beside the arrays they count; the memory
benchmark (``benchmarks/bench_memory.py --mode cli``) prints estimate and
measurement side by side.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from clearnav.errors import MemoryLimitError, ParameterError

__all__ = [
    "PASSABLE_BYTES_PER_CELL",
    "PYTHON_OVERRIDE",
    "MemoryEstimate",
    "MemoryLimit",
    "available_memory",
    "check_memory",
    "clearance_estimate",
    "format_bytes",
    "memory_limit",
    "plan_estimate",
    "search_bytes_per_cell",
]

MemoryLimit = float | None | Literal["available"]
"""Bytes; ``None`` for no check; ``"available"`` for what the machine has now."""

_LIMIT: ContextVar[MemoryLimit] = ContextVar("clearnav_memory_limit", default="available")

# Below this an estimate is not checked against the machine: reading /proc/meminfo
# costs tens of microseconds, which a 100x100 plan (0.4 ms) would notice.
CHECK_FROM_BYTES = 64 * 2**20

# How the message tells a Python caller to override; the CLI swaps in its flags.
PYTHON_OVERRIDE = "clearnav.memory.memory_limit(BYTES), or memory_limit(None) to skip the check"

# Bytes per cell of the arrays each step allocates (B/cell), beside what they are.
# One clearance map: the caller's private blocked mask (1), the float64 result (8);
# with the border an obstacle, a padded mask (1) and a padded result cropped into a
# fresh array (8 more) while the transform runs.
_MAP_PEAK = {True: 1 + 1 + 8 + 8, False: 1 + 8}
_MAP_KEPT = 8
# The navigation map's own blocked mask, kept beside its two maps (shared with the
# grid when no unknown cell counts, but counted).
_NAV_BLOCKED = 1
# A search: the padded uint8 passable mask (1, and 1 for the floor comparison while
# it is written); the penalty multiplier or priority term, float64 (8); the
# per-query arrays of the kernel that runs; the open list, which on the maps
# measured stays under 1 B/cell and is counted as 2.
PASSABLE_BYTES_PER_CELL = 1 + 1
_PENALTY = 8
_OPEN_LIST = 2
_KERNEL = {
    "monotone": 8 + 4 + 1,  # g float64, parent int32, closed uint8
    "best_first": 8 + 4 + 4,  # g float64, parent int32, heap position int32
    "bfs": 4 + 4 + 4,  # parent, seen mark and FIFO queue, int32
    "jps": 8 + 4 + 4,  # g float64, parent int32, heap position int32 (jump points only)
    # exact length int64, tie cost float64, parent int32, heap position int32
    "tie_break": 8 + 8 + 4 + 4,
}
Kernel = Literal["monotone", "best_first", "bfs", "jps", "tie_break"]

# Which kernel each planner runs with its defaults (see planning.search.prepare),
# and whether it has a per-cell penalty array.
_PLANNERS: dict[str, tuple[Kernel, bool]] = {
    "clearance-astar": ("best_first", True),
    # The tie weight 1/(d + 1) is a per-cell array like the penalty's.
    "astar": ("tie_break", True),
    "dijkstra": ("tie_break", True),
    "gbfs": ("best_first", False),
    "bfs": ("bfs", False),
}


@dataclass(frozen=True)
class MemoryEstimate:
    """What a piece of work will add to the process's memory at its peak.

    Attributes
    ----------
    what : str
        The work, for messages (``"a 20000x20000 plan (clearance-astar)"``).
    cells : int
        Cells of the map.
    peak_bytes : int
        Estimated peak growth, bytes (the map already loaded excluded).
    """

    what: str
    cells: int
    peak_bytes: int

    @property
    def bytes_per_cell(self) -> float:
        """``peak_bytes / cells``."""
        return self.peak_bytes / self.cells if self.cells else 0.0


def _cells(shape: tuple[int, int]) -> tuple[int, int, int]:
    h, w = (int(v) for v in shape)
    if h < 0 or w < 0:
        raise ParameterError(f"shape must be (height, width) >= 0, got {shape!r}")
    return h, w, h * w


def clearance_estimate(
    shape: tuple[int, int], *, maps: int = 1, border_is_obstacle: bool = True
) -> MemoryEstimate:
    """Peak memory of computing ``maps`` clearance maps of a (H, W) grid one after another.

    The earlier maps are kept while the last one is computed (a navigation map
    keeps both of its own).

    >>> clearance_estimate((1000, 1000), maps=2).peak_bytes
    26000000
    """
    h, w, n = _cells(shape)
    per_cell = (maps - 1) * _MAP_KEPT + _MAP_PEAK[bool(border_is_obstacle)]
    what = f"a {w}x{h} clearance map" if maps == 1 else f"the {maps} clearance maps of {w}x{h}"
    return MemoryEstimate(what, n, per_cell * n)


def search_bytes_per_cell(kernel: Kernel, *, penalty: bool, plain_grid: bool = False) -> int:
    """Bytes per cell one search adds on a map whose clearance maps exist.

    ``plain_grid``: the planner builds its own blocked mask (1 B/cell) from an
    occupancy grid rather than using a navigation map's.
    """
    return (
        PASSABLE_BYTES_PER_CELL
        + (_PENALTY if penalty else 0)
        + _KERNEL[kernel]
        + _OPEN_LIST
        + (1 if plain_grid else 0)
    )


def plan_estimate(
    shape: tuple[int, int], planner: str = "clearance-astar", *, navigation_map: bool = True
) -> MemoryEstimate:
    """Peak memory of one plan on a (H, W) map with ``planner``'s defaults.

    With ``navigation_map`` (the command line's path) it includes building the
    navigation map's two clearance maps, which the search then keeps beside its
    own arrays.

    >>> e = plan_estimate((20000, 20000))
    >>> e.what, round(e.bytes_per_cell)
    ('a 20000x20000 plan (clearance-astar)', 45)
    """
    if planner not in _PLANNERS:
        raise ParameterError(f"planner must be one of {', '.join(_PLANNERS)}; got {planner!r}")
    kernel, penalty = _PLANNERS[planner]
    h, w, n = _cells(shape)
    search = search_bytes_per_cell(kernel, penalty=penalty)
    if navigation_map:
        build = clearance_estimate(shape, maps=2).bytes_per_cell
        kept = 2 * _MAP_KEPT + _NAV_BLOCKED
        per_cell = max(build, kept + search)
    else:
        per_cell = search
    return MemoryEstimate(f"a {w}x{h} plan ({planner})", n, round(per_cell * n))


def available_memory() -> tuple[int, str] | None:
    """Bytes the process can still allocate without swapping, and where that figure came from.

    ``MemAvailable`` of ``/proc/meminfo`` (Linux), lowered to a cgroup v2
    limit's headroom (``memory.max - memory.current``) inside a container;
    otherwise ``sysconf`` available pages times the page size; ``None`` when the
    platform tells neither.
    """
    found = _meminfo_available()
    cgroup = _cgroup_headroom()
    if cgroup is not None and (found is None or cgroup[0] < found[0]):
        return cgroup
    if found is not None:
        return found
    try:
        pages = os.sysconf("SC_AVPHYS_PAGES")
        page = os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None
    if pages <= 0 or page <= 0:
        return None
    return pages * page, "available physical pages (sysconf)"


def _meminfo_available() -> tuple[int, str] | None:
    try:
        text = Path("/proc/meminfo").read_text()
    except OSError:
        return None
    for line in text.splitlines():
        if line.startswith("MemAvailable:"):
            parts = line.split()
            if len(parts) >= 2 and parts[1].isdigit():
                return int(parts[1]) * 1024, "MemAvailable in /proc/meminfo"
    return None


def _cgroup_headroom() -> tuple[int, str] | None:
    root = Path("/sys/fs/cgroup")
    try:
        limit = (root / "memory.max").read_text().strip()
        current = (root / "memory.current").read_text().strip()
    except OSError:
        return None
    if not (limit.isdigit() and current.isdigit()):
        return None  # "max": no limit
    return max(int(limit) - int(current), 0), "the cgroup's memory.max"


def format_bytes(n: float) -> str:
    """``1.5 GB``, ``820 MB``: decimal units, as ``--max-memory`` takes them."""
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if abs(n) >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} B"


@contextmanager
def memory_limit(limit_bytes: MemoryLimit) -> Iterator[None]:
    """Use another memory limit inside the block (see the module docstring).

    Parameters
    ----------
    limit_bytes : float, None or "available"
        A number of bytes (> 0); ``None`` to check nothing; ``"available"`` (the
        default policy) for what the machine has available at each check.

    >>> with memory_limit(1e6):
    ...     check_memory(MemoryEstimate("a test", 10**6, 10**7))
    Traceback (most recent call last):
    ...
    clearnav.errors.MemoryLimitError: a test needs about 10 MB (10 B/cell) but the limit is 1 MB ...
    """
    if limit_bytes is not None and limit_bytes != "available":
        if isinstance(limit_bytes, bool) or not isinstance(limit_bytes, int | float):
            raise ParameterError(
                f"limit_bytes must be a number of bytes, None or 'available', got {limit_bytes!r}"
            )
        if not limit_bytes > 0:
            raise ParameterError(f"limit_bytes must be > 0, got {limit_bytes!r}")
    token = _LIMIT.set(limit_bytes)
    try:
        yield
    finally:
        _LIMIT.reset(token)


def check_memory(estimate: MemoryEstimate) -> None:
    """Raise :class:`~clearnav.errors.MemoryLimitError` if ``estimate`` exceeds the limit."""
    policy = _LIMIT.get()
    if policy is None:
        return
    if policy == "available":
        if estimate.peak_bytes < CHECK_FROM_BYTES:
            return
        found = available_memory()
        if found is None:
            return
        limit, source = found
    else:
        limit, source = int(policy), "memory_limit"
    if estimate.peak_bytes <= limit:
        return
    room = (
        f"only {format_bytes(limit)} is available"
        if policy == "available"
        else f"the limit is {format_bytes(limit)}"
    )
    raise MemoryLimitError(
        f"{estimate.what} needs about {format_bytes(estimate.peak_bytes)} "
        f"({estimate.bytes_per_cell:.0f} B/cell) but {room} ({source}); crop or downsample "
        f"the map, free memory, or override: {PYTHON_OVERRIDE}",
        needed_bytes=estimate.peak_bytes,
        limit_bytes=limit,
    )
