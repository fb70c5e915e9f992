"""Planners on a ROS ``map_server`` map, Nav2-planner-benchmark style.

Random start/goal pairs are drawn (seeded) in known-free space where a robot of
the given radius fits, at least ``min_distance_m`` apart and always connected;
every planner (and every λ of Clearance A*) plans each pair with the same
minimum clearance d_min, and the paths are judged against one exact Euclidean
clearance map. Unknown cells are obstacles throughout.

Connectivity: the passable cells are those known free with clearance ≥ d_min.
8-connected moves without corner cutting reach exactly the 4-connected
components of that mask (a legal diagonal step has both orthogonal cells
passable, so it can be replaced by two straight steps), so a pair is drawn
inside one 4-connected component, labelled by :func:`label_components`; no
search is wasted on disconnected pairs.

Nothing here prints: progress goes to an optional callback.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav import _validate
from clearnav.errors import NoFreePairError, ParameterError
from clearnav.grid.clearance import ClearanceMap, clearance_map, d_min_from_radius
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.planning import PENALTY_MODES, PLANNERS, PenaltyMode, PlanResult, path_metrics
from clearnav.planning.search import GridPlanner, warm_up

__all__ = [
    "ComparisonToAstar",
    "NoFreePairError",
    "PairResult",
    "PlannerSummary",
    "PlanningPair",
    "RosmapBenchConfig",
    "RosmapReport",
    "label_components",
    "run_rosmap_bench",
    "sample_pairs",
]

ProgressCallback = Callable[[int, int], None]

CLEARANCE_PLANNER = "clearance-astar"
REFERENCE_PLANNER = "astar"

# Random goals tried inside a component before listing every far-enough cell.
_GOAL_DRAWS = 32


@dataclass(frozen=True, kw_only=True)
class RosmapBenchConfig:
    """What ``clearnav bench rosmap`` runs.

    Parameters
    ----------
    pairs : int
        Number of start/goal pairs (> 0).
    seed : int
        Seed of the pair generator (>= 0); the same seed gives the same pairs.
    min_distance_m : float
        Least straight-line distance between start and goal, metres (>= 0; the
        goal always differs from the start).
    robot_radius_m : float
        Robot radius, metres (>= 0); d_min = radius / resolution cells.
    safe_margin_m : float
        A path cell is *safe* when its clearance is at least radius + margin, metres (>= 0).
    planners : tuple of str
        Names from :data:`clearnav.planning.PLANNERS`, without repeats.
    lambdas : tuple of float
        Penalty weights λ (>= 0) of ``clearance-astar``, without repeats; ignored
        by the other planners.
    penalty : {"path", "priority"}
        How ``clearance-astar`` applies the penalty (see
        :func:`clearnav.planning.clearance_astar`).
    """

    pairs: int = 100
    seed: int = 33
    min_distance_m: float = 3.0
    robot_radius_m: float = 0.2
    safe_margin_m: float = 0.1
    planners: tuple[str, ...] = (REFERENCE_PLANNER, CLEARANCE_PLANNER)
    lambdas: tuple[float, ...] = (8.0,)
    penalty: PenaltyMode = "path"

    def __post_init__(self) -> None:
        _validate.positive_int("pairs", self.pairs)
        _validate.count("seed", self.seed, minimum=0)
        object.__setattr__(
            self, "min_distance_m", _validate.non_negative("min_distance_m", self.min_distance_m)
        )
        object.__setattr__(
            self, "robot_radius_m", _validate.non_negative("robot_radius_m", self.robot_radius_m)
        )
        object.__setattr__(
            self, "safe_margin_m", _validate.non_negative("safe_margin_m", self.safe_margin_m)
        )
        planners = tuple(self.planners)
        if not planners:
            raise ParameterError("planners must name at least one planner")
        for name in planners:
            _validate.choice("planners", name, tuple(PLANNERS))
        if len(set(planners)) != len(planners):
            raise ParameterError(f"planners must not repeat a name, got {list(planners)}")
        lambdas = tuple(_validate.non_negative("lambdas", lam) for lam in self.lambdas)
        if not lambdas:
            raise ParameterError("lambdas must hold at least one weight")
        if len(set(lambdas)) != len(lambdas):
            raise ParameterError(f"lambdas must not repeat a value, got {list(lambdas)}")
        _validate.choice("penalty", self.penalty, PENALTY_MODES)
        object.__setattr__(self, "planners", planners)
        object.__setattr__(self, "lambdas", lambdas)

    def runs(self) -> tuple[tuple[str, float | None], ...]:
        """``(planner, λ)`` in report order; λ is None for planners without one."""
        out: list[tuple[str, float | None]] = []
        for name in self.planners:
            if name == CLEARANCE_PLANNER:
                out += [(name, lam) for lam in self.lambdas]
            else:
                out.append((name, None))
        return tuple(out)

    def as_dict(self) -> dict[str, object]:
        return {
            "pairs": self.pairs,
            "seed": self.seed,
            "min_distance_m": self.min_distance_m,
            "robot_radius_m": self.robot_radius_m,
            "safe_margin_m": self.safe_margin_m,
            "planners": list(self.planners),
            "lambdas": list(self.lambdas),
            "penalty": self.penalty,
        }


@dataclass(frozen=True)
class PlanningPair:
    """A start/goal query.

    Attributes
    ----------
    index : int
        Position in the drawn sequence, from 0.
    start, goal : tuple of int
        Cells ``(x, y)`` = (column, row).
    distance_m : float
        Straight-line distance between the cell centres, metres.
    """

    index: int
    start: tuple[int, int]
    goal: tuple[int, int]
    distance_m: float


@dataclass(frozen=True)
class PairResult:
    """One planner (and λ) on one pair.

    Attributes
    ----------
    pair : PlanningPair
        The query.
    planner : str
        Planner name (``astar`` is Clearance A* with λ = 0 and the same d_min).
    lambda_ : float or None
        λ for ``clearance-astar``, None otherwise.
    status : str
        ``found``, ``no_path`` or ``expansion_limit``.
    length_m : float
        Path length, metres (``nan`` unless found).
    min_clearance_m, mean_clearance_m : float
        Minimum and mean clearance over the path cells (start and goal included),
        exact Euclidean, metres (``nan`` unless found).
    safe_pct : float
        Share of path cells with clearance ≥ radius + margin, percent (``nan`` unless found).
    cost : float
        The planner's own path cost, cells (the penalised cost for ``penalty="path"``;
        ``inf`` unless found).
    time_ms : float
        Search time, milliseconds (the clearance map is computed once, outside).
    expansions : int
        Nodes expanded.
    """

    pair: PlanningPair
    planner: str
    lambda_: float | None
    status: str
    length_m: float
    min_clearance_m: float
    mean_clearance_m: float
    safe_pct: float
    cost: float
    time_ms: float
    expansions: int

    @property
    def found(self) -> bool:
        return self.status == "found"

    def as_dict(self) -> dict[str, object]:
        """The JSON record (``lambda`` is null for planners without one)."""
        return {
            "pair": self.pair.index,
            "planner": self.planner,
            "lambda": self.lambda_,
            "status": self.status,
            "start": list(self.pair.start),
            "goal": list(self.pair.goal),
            "distance_m": self.pair.distance_m,
            "length_m": self.length_m,
            "min_clearance_m": self.min_clearance_m,
            "mean_clearance_m": self.mean_clearance_m,
            "safe_pct": self.safe_pct,
            "cost": self.cost,
            "time_ms": self.time_ms,
            "expansions": self.expansions,
        }


@dataclass(frozen=True)
class PlannerSummary:
    """One planner (and λ) over all pairs; means are over the solved pairs.

    Attributes
    ----------
    planner : str
    lambda_ : float or None
    pairs, solved : int
        Pairs planned and pairs with a path.
    success_rate : float
        ``solved / pairs`` (0..1).
    mean_length_m, mean_min_clearance_m, mean_clearance_m : float
        Means of the per-path length, minimum clearance and mean clearance, metres.
    median_time_ms : float
        Median search time over all pairs, milliseconds.
    mean_safe_pct : float
        Mean of the per-path Safe%, percent.
    mean_expansions : float
        Mean nodes expanded over all pairs.
    """

    planner: str
    lambda_: float | None
    pairs: int
    solved: int
    success_rate: float
    mean_length_m: float
    mean_min_clearance_m: float
    mean_clearance_m: float
    median_time_ms: float
    mean_safe_pct: float
    mean_expansions: float

    @property
    def label(self) -> str:
        """``astar`` or ``clearance-astar λ=8``."""
        return self.planner if self.lambda_ is None else f"{self.planner} λ={self.lambda_:g}"

    def as_dict(self) -> dict[str, object]:
        return {
            "planner": self.planner,
            "lambda": self.lambda_,
            "pairs": self.pairs,
            "solved": self.solved,
            "success_rate": self.success_rate,
            "mean_length_m": self.mean_length_m,
            "mean_min_clearance_m": self.mean_min_clearance_m,
            "mean_clearance_m": self.mean_clearance_m,
            "median_time_ms": self.median_time_ms,
            "mean_safe_pct": self.mean_safe_pct,
            "mean_expansions": self.mean_expansions,
        }


@dataclass(frozen=True)
class ComparisonToAstar:
    """``clearance-astar`` at one λ against ``astar``, over the pairs both solved.

    Attributes
    ----------
    lambda_ : float
    common_pairs : int
        Pairs solved by both.
    astar_mean_clearance_m, mean_clearance_m : float
        Mean over those pairs of the per-path mean clearance, metres.
    clearance_gain_m, clearance_gain_pct : float
        ``mean_clearance_m - astar_mean_clearance_m``, and relative to A*'s, percent.
    astar_mean_min_clearance_m, mean_min_clearance_m : float
        Mean of the per-path minimum clearance, metres.
    astar_mean_length_m, mean_length_m : float
        Mean path length, metres.
    length_cost_m, length_cost_pct : float
        ``mean_length_m - astar_mean_length_m``, and relative to A*'s, percent.
    """

    lambda_: float
    common_pairs: int
    astar_mean_clearance_m: float
    mean_clearance_m: float
    clearance_gain_m: float
    clearance_gain_pct: float
    astar_mean_min_clearance_m: float
    mean_min_clearance_m: float
    astar_mean_length_m: float
    mean_length_m: float
    length_cost_m: float
    length_cost_pct: float

    def as_dict(self) -> dict[str, object]:
        return {
            "planner": CLEARANCE_PLANNER,
            "lambda": self.lambda_,
            "versus": REFERENCE_PLANNER,
            "common_pairs": self.common_pairs,
            "astar_mean_clearance_m": self.astar_mean_clearance_m,
            "mean_clearance_m": self.mean_clearance_m,
            "clearance_gain_m": self.clearance_gain_m,
            "clearance_gain_pct": self.clearance_gain_pct,
            "astar_mean_min_clearance_m": self.astar_mean_min_clearance_m,
            "mean_min_clearance_m": self.mean_min_clearance_m,
            "astar_mean_length_m": self.astar_mean_length_m,
            "mean_length_m": self.mean_length_m,
            "length_cost_m": self.length_cost_m,
            "length_cost_pct": self.length_cost_pct,
        }


@dataclass(frozen=True, eq=False)
class RosmapReport:
    """Everything one run produced.

    Attributes
    ----------
    map_name : str
    width, height : int
        Map size, cells.
    resolution_m : float
        Metres per cell.
    d_min_cells : float
        Minimum clearance every planner kept, cells.
    safe_clearance_m : float
        Radius + margin, the Safe% threshold, metres.
    free_cells, passable_cells : int
        Known-free cells, and those with clearance ≥ d_min.
    clearance_ms : float
        Time of the one Euclidean clearance map, milliseconds.
    config : RosmapBenchConfig
    pairs : tuple of PlanningPair
    results : tuple of PairResult
        Pair-major: every run of pair 0, then pair 1...
    summary : tuple of PlannerSummary
        One per ``config.runs()``, in that order.
    comparisons : tuple of ComparisonToAstar
        One per λ when both ``astar`` and ``clearance-astar`` ran, else empty.
    """

    map_name: str
    width: int
    height: int
    resolution_m: float
    d_min_cells: float
    safe_clearance_m: float
    free_cells: int
    passable_cells: int
    clearance_ms: float
    config: RosmapBenchConfig
    pairs: tuple[PlanningPair, ...]
    results: tuple[PairResult, ...]
    summary: tuple[PlannerSummary, ...]
    comparisons: tuple[ComparisonToAstar, ...] = field(default=())

    def as_dict(self) -> dict[str, object]:
        """The JSON output: ``map``, ``config``, ``pairs``, ``summary``, ``comparison``."""
        return {
            "map": {
                "name": self.map_name,
                "width": self.width,
                "height": self.height,
                "resolution_m": self.resolution_m,
                "free_cells": self.free_cells,
                "passable_cells": self.passable_cells,
                "d_min_cells": self.d_min_cells,
                "safe_clearance_m": self.safe_clearance_m,
                "clearance_ms": self.clearance_ms,
            },
            "config": self.config.as_dict(),
            "pairs": [r.as_dict() for r in self.results],
            "summary": [s.as_dict() for s in self.summary],
            "comparison": [c.as_dict() for c in self.comparisons],
        }


# -- connected components --------------------------------------------------------------
def label_components(passable: ArrayLike) -> tuple[NDArray[np.int32], int]:
    """4-connected components of a (H, W) bool mask.

    Union-find over horizontal runs: each row's runs of True cells are nodes,
    runs that touch vertically are joined. Pure numpy plus a Python loop over the
    distinct touching run pairs (far fewer than cells).

    Returns
    -------
    labels : (H, W) int32
        0 on False cells, 1..n on True cells, numbered in row-major order of each
        component's first cell.
    n : int
        Number of components.

    Examples
    --------
    >>> mask = np.array([[1, 1, 0, 1],
    ...                  [0, 1, 0, 1],
    ...                  [1, 0, 0, 1]], dtype=bool)
    >>> labels, n = label_components(mask)
    >>> n
    3
    >>> labels.tolist()
    [[1, 1, 0, 2], [0, 1, 0, 2], [3, 0, 0, 2]]
    """
    mask = np.asarray(passable, dtype=bool)
    if mask.ndim != 2:
        raise ParameterError(f"passable must be a 2-D array indexed [y, x], got {mask.shape}")
    h, w = mask.shape
    # A False column after each row keeps runs from wrapping onto the next row.
    padded = np.zeros((h, w + 1), dtype=bool)
    padded[:, :w] = mask
    cells = padded.ravel()
    begins = cells.copy()
    begins[1:] &= ~cells[:-1]
    run_of = (np.cumsum(begins) * cells).reshape(h, w + 1)[:, :w]  # 0 = none, 1..R
    n_runs = int(begins.sum())
    if n_runs == 0:
        return np.zeros((h, w), dtype=np.int32), 0
    upper, lower = run_of[:-1], run_of[1:]
    touch = (upper > 0) & (lower > 0)
    keys = np.unique(upper[touch].astype(np.int64) * (n_runs + 1) + lower[touch])
    parent = list(range(n_runs + 1))

    def find(i: int) -> int:
        root = i
        while parent[root] != root:
            root = parent[root]
        while parent[i] != root:
            parent[i], i = root, parent[i]
        return root

    for a, b in zip((keys // (n_runs + 1)).tolist(), (keys % (n_runs + 1)).tolist(), strict=True):
        ra, rb = find(a), find(b)
        if ra != rb:
            # The smaller run id wins, so the numbering follows row-major order.
            if ra < rb:
                parent[rb] = ra
            else:
                parent[ra] = rb
    roots = np.array([find(i) for i in range(n_runs + 1)], dtype=np.int64)
    # Roots are the smallest run id of their component: rank them 1..n in order.
    distinct, rank = np.unique(roots[1:], return_inverse=True)
    relabel = np.zeros(n_runs + 1, dtype=np.int32)
    relabel[1:] = rank.astype(np.int32) + 1
    return relabel[run_of], int(distinct.size)


# -- pairs ----------------------------------------------------------------------------
def _passable(grid: OccupancyGrid, clearance: ClearanceMap, d_min: float) -> NDArray[np.bool_]:
    # Known free explicitly: with d_min = 0 the clearance test alone would admit
    # unknown cells if the map was built with unknown = free.
    out: NDArray[np.bool_] = grid.free & (clearance.distance_cells >= d_min)
    return out


def sample_pairs(
    grid: OccupancyGrid,
    clearance: ClearanceMap,
    *,
    count: int,
    seed: int,
    min_distance_m: float,
    d_min: float,
) -> tuple[PlanningPair, ...]:
    """Draw ``count`` connected start/goal pairs where the robot fits.

    Both cells are known free with clearance ≥ ``d_min`` (cells), lie in the same
    4-connected component of such cells, differ, and are at least
    ``min_distance_m`` apart (straight line between centres). The start is drawn
    uniformly among the cells that have such a partner, the goal uniformly among
    its partners. Pairs may repeat on a map with few of them.

    Raises
    ------
    NoFreePairError
        No such pair exists (the map is too small, too cluttered or all occupied).

    Examples
    --------
    >>> grid = OccupancyGrid(np.zeros((4, 40), dtype=bool), resolution_m=0.1)
    >>> cmap = clearance_map(grid, border_is_obstacle=True)
    >>> pairs = sample_pairs(grid, cmap, count=2, seed=1, min_distance_m=3.0, d_min=1.0)
    >>> all(p.distance_m >= 3.0 for p in pairs), len(pairs)
    (True, 2)
    """
    n = _validate.count("count", count)
    min_dist = _validate.non_negative("min_distance_m", min_distance_m)
    res = grid.resolution_m
    passable = _passable(grid, clearance, d_min)
    labels, n_comp = label_components(passable)
    where = f"map {grid.name or '(unnamed)'} ({grid.width}x{grid.height} cells, {res:g} m/cell)"
    rule = (
        f"two known-free cells with clearance >= {d_min:g} cells, connected and at least "
        f"{min_dist:g} m apart"
    )
    if n_comp == 0:
        raise NoFreePairError(
            f"{where} has no free cell with clearance >= {d_min:g} cells "
            f"({int(grid.free.sum())} known-free cells in all); need {rule}"
        )
    ys, xs = np.nonzero(passable)
    comp = labels[ys, xs]
    order = np.argsort(comp, kind="stable")
    xs_sorted, ys_sorted, comp_sorted = xs[order], ys[order], comp[order]
    bounds = np.searchsorted(comp_sorted, np.arange(1, n_comp + 2))
    first, last = bounds[:-1], bounds[1:]
    x_lo = np.minimum.reduceat(xs_sorted, first)
    x_hi = np.maximum.reduceat(xs_sorted, first)
    y_lo = np.minimum.reduceat(ys_sorted, first)
    y_hi = np.maximum.reduceat(ys_sorted, first)
    extent_m = np.hypot(x_hi - x_lo, y_hi - y_lo) * res
    # Necessary for a far-enough pair in a component; checked exactly per start below.
    eligible = (last - first >= 2) & (extent_m >= min_dist)
    if not eligible.any():
        raise NoFreePairError(
            f"{where}: no {rule}; the widest connected free region spans "
            f"{float(extent_m.max()):.2f} m"
        )
    candidates = np.nonzero(eligible[comp - 1])[0]  # indices into xs/ys, row-major
    rng = np.random.default_rng(seed)
    pairs: list[PlanningPair] = []
    max_starts = 1000 + 100 * n
    tries = 0
    while len(pairs) < n and tries < max_starts:
        tries += 1
        i = int(candidates[rng.integers(len(candidates))])
        sx, sy = int(xs[i]), int(ys[i])
        c = int(comp[i]) - 1
        lo, hi = int(first[c]), int(last[c])
        goal = None
        for _ in range(_GOAL_DRAWS):
            j = int(rng.integers(lo, hi))
            d = math.hypot(int(xs_sorted[j]) - sx, int(ys_sorted[j]) - sy) * res
            if d >= min_dist and d > 0:
                goal = j
                break
        if goal is None:
            gx, gy = xs_sorted[lo:hi], ys_sorted[lo:hi]
            dist = np.hypot(gx - sx, gy - sy) * res
            far = np.nonzero((dist >= min_dist) & (dist > 0))[0]
            if far.size == 0:
                continue
            goal = lo + int(far[rng.integers(far.size)])
        gx_, gy_ = int(xs_sorted[goal]), int(ys_sorted[goal])
        pairs.append(
            PlanningPair(
                index=len(pairs),
                start=(sx, sy),
                goal=(gx_, gy_),
                distance_m=math.hypot(gx_ - sx, gy_ - sy) * res,
            )
        )
    if not pairs:
        raise NoFreePairError(f"{where}: no {rule} (tried {tries} start cells)")
    if len(pairs) < n:
        raise NoFreePairError(
            f"{where}: found only {len(pairs)} of {n} pairs ({rule}) after trying {tries} "
            f"start cells; lower --min-distance-m or --robot-radius"
        )
    return tuple(pairs)


# -- the run --------------------------------------------------------------------------
def _nanmean(values: Sequence[float]) -> float:
    finite = [v for v in values if not math.isnan(v)]
    return math.fsum(finite) / len(finite) if finite else math.nan


def _summarise(planner: str, lam: float | None, results: Sequence[PairResult]) -> PlannerSummary:
    solved = [r for r in results if r.found]
    n = len(results)
    return PlannerSummary(
        planner=planner,
        lambda_=lam,
        pairs=n,
        solved=len(solved),
        success_rate=len(solved) / n if n else math.nan,
        mean_length_m=_nanmean([r.length_m for r in solved]),
        mean_min_clearance_m=_nanmean([r.min_clearance_m for r in solved]),
        mean_clearance_m=_nanmean([r.mean_clearance_m for r in solved]),
        median_time_ms=statistics.median([r.time_ms for r in results]) if n else math.nan,
        mean_safe_pct=_nanmean([r.safe_pct for r in solved]),
        mean_expansions=math.fsum(r.expansions for r in results) / n if n else math.nan,
    )


def _pct(delta: float, base: float) -> float:
    return 100.0 * delta / base if base > 0 else math.nan


def _compare(
    lam: float, reference: Sequence[PairResult], other: Sequence[PairResult]
) -> ComparisonToAstar:
    both = [(a, b) for a, b in zip(reference, other, strict=True) if a.found and b.found]
    a_clr = _nanmean([a.mean_clearance_m for a, _ in both])
    b_clr = _nanmean([b.mean_clearance_m for _, b in both])
    a_len = _nanmean([a.length_m for a, _ in both])
    b_len = _nanmean([b.length_m for _, b in both])
    return ComparisonToAstar(
        lambda_=lam,
        common_pairs=len(both),
        astar_mean_clearance_m=a_clr,
        mean_clearance_m=b_clr,
        clearance_gain_m=b_clr - a_clr,
        clearance_gain_pct=_pct(b_clr - a_clr, a_clr),
        astar_mean_min_clearance_m=_nanmean([a.min_clearance_m for a, _ in both]),
        mean_min_clearance_m=_nanmean([b.min_clearance_m for _, b in both]),
        astar_mean_length_m=a_len,
        mean_length_m=b_len,
        length_cost_m=b_len - a_len,
        length_cost_pct=_pct(b_len - a_len, a_len),
    )


def run_rosmap_bench(
    grid: OccupancyGrid,
    config: RosmapBenchConfig | None = None,
    *,
    progress: ProgressCallback | None = None,
) -> RosmapReport:
    """Plan seeded random pairs on a map with every configured planner and λ.

    Parameters
    ----------
    grid : OccupancyGrid
        The map (any resolution); unknown cells are obstacles.
    config : RosmapBenchConfig, optional
        Defaults: 100 pairs, seed 33, 3 m apart, radius 0.2 m, margin 0.1 m,
        ``astar`` and ``clearance-astar`` at λ = 8 with the path penalty.
    progress : callable, optional
        ``progress(done, total)`` after every planned query.

    Returns
    -------
    RosmapReport

    Raises
    ------
    NoFreePairError
        The map holds no pair as asked (see :func:`sample_pairs`).

    Notes
    -----
    One exact Euclidean clearance map (unknown = obstacle) serves every planner,
    both as the d_min mask and to judge the paths. ``astar`` is Clearance A* with
    λ = 0 at the same d_min; ``dijkstra``, ``bfs`` and ``gbfs`` plan on the grid
    with every cell of clearance < d_min blocked, which is the same constraint.

    Examples
    --------
    >>> occupied = np.zeros((20, 60), dtype=bool)
    >>> occupied[[0, -1], :] = occupied[:, [0, -1]] = True
    >>> grid = OccupancyGrid(occupied, resolution_m=0.1)
    >>> report = run_rosmap_bench(grid, RosmapBenchConfig(pairs=3, min_distance_m=2.0))
    >>> [s.success_rate for s in report.summary]
    [1.0, 1.0]
    """
    cfg = RosmapBenchConfig() if config is None else config
    res = grid.resolution_m
    d_min = d_min_from_radius(cfg.robot_radius_m, res)
    # Load the distance kernel from numba's cache first, so clearance_ms is the map's own.
    clearance_map(np.eye(2, dtype=bool))
    t0 = time.perf_counter()
    cmap = clearance_map(grid, metric="euclidean", unknown="obstacle")
    clearance_ms = (time.perf_counter() - t0) * 1e3
    pairs = sample_pairs(
        grid, cmap, count=cfg.pairs, seed=cfg.seed, min_distance_m=cfg.min_distance_m, d_min=d_min
    )
    safe_cells = (cfg.robot_radius_m + cfg.safe_margin_m) / res
    runs = cfg.runs()
    warm_up()

    # One planner per (planner, λ): the map-dependent arrays are built once.
    planners: dict[tuple[str, float | None], GridPlanner] = {}
    for name, lam in runs:
        if name in (REFERENCE_PLANNER, CLEARANCE_PLANNER):
            planners[(name, lam)] = GridPlanner(
                grid,
                "clearance-astar",
                weight=0.0 if lam is None else lam,
                min_clearance=d_min,
                penalty=cfg.penalty,
                clearance=cmap,
            )
        else:
            # Planners without a clearance rule run on the grid with cells below d_min blocked.
            inflated = OccupancyGrid(
                grid.blocked("obstacle") | (cmap.distance_cells < d_min),
                resolution_m=res,
                origin_x_m=grid.origin_x_m,
                origin_y_m=grid.origin_y_m,
                name=grid.name,
            )
            planners[(name, lam)] = GridPlanner(inflated, name)

    def plan(name: str, lam: float | None, pair: PlanningPair) -> PlanResult:
        return planners[(name, lam)].plan(pair.start, pair.goal)

    total = len(pairs) * len(runs)
    by_run: dict[tuple[str, float | None], list[PairResult]] = {run: [] for run in runs}
    results: list[PairResult] = []
    nan = math.nan
    for pair in pairs:
        for name, lam in runs:
            r = plan(name, lam, pair)
            length_m = min_clr = mean_clr = safe_pct = nan
            if r.found:
                m = path_metrics(r.path_cells, cmap, safe_clearance=safe_cells)
                length_m = r.length_m
                min_clr, mean_clr = m.min_clearance * res, m.mean_clearance * res
                safe_pct = 100.0 * m.safe_fraction
            record = PairResult(
                pair=pair,
                planner=name,
                lambda_=lam,
                status=r.status.value,
                length_m=length_m,
                min_clearance_m=min_clr,
                mean_clearance_m=mean_clr,
                safe_pct=safe_pct,
                cost=r.cost,
                time_ms=r.time_ms,
                expansions=r.expansions,
            )
            results.append(record)
            by_run[(name, lam)].append(record)
            if progress is not None:
                progress(len(results), total)
    summary = tuple(_summarise(name, lam, by_run[(name, lam)]) for name, lam in runs)
    comparisons: tuple[ComparisonToAstar, ...] = ()
    if REFERENCE_PLANNER in cfg.planners and CLEARANCE_PLANNER in cfg.planners:
        reference = by_run[(REFERENCE_PLANNER, None)]
        comparisons = tuple(
            _compare(lam, reference, by_run[(CLEARANCE_PLANNER, lam)]) for lam in cfg.lambdas
        )
    return RosmapReport(
        map_name=grid.name,
        width=grid.width,
        height=grid.height,
        resolution_m=res,
        d_min_cells=d_min,
        safe_clearance_m=cfg.robot_radius_m + cfg.safe_margin_m,
        free_cells=int(grid.free.sum()),
        passable_cells=int(np.count_nonzero(_passable(grid, cmap, d_min))),
        clearance_ms=clearance_ms,
        config=cfg,
        pairs=pairs,
        results=tuple(results),
        summary=summary,
        comparisons=comparisons,
    )
