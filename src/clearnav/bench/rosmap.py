"""Planners on a ROS ``map_server`` map, Nav2-planner-benchmark style.

Random start/goal pairs are drawn (seeded) in known-free space where a robot of
the given radius fits, at least ``min_distance_m`` apart and always connected;
every planner (and every λ of Clearance A*) plans each pair on one navigation
map, keeping the robot's disc clear of every obstacle edge, and the paths are
judged against its exact Euclidean clearance map. Unknown cells and the map edge
are obstacles throughout. The pairs come from :mod:`clearnav.bench.pairs`.

Nothing here prints: progress goes to an optional callback.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from clearnav import _validate
from clearnav._progress import ProgressCallback
from clearnav._records import record
from clearnav.bench.pairs import PlanningPair, passable_known_free, sample_pairs
from clearnav.errors import NoFreePairError, ParameterError
from clearnav.grid.navmap import ClearanceParams, NavigationMap
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.params import to_mapping
from clearnav.planning import (
    PENALTY_MODES,
    PLANNERS,
    GridPlanner,
    MetricsParams,
    PenaltyMode,
    PenaltyParams,
    path_metrics,
    warm_up,
)
from clearnav.robot.params import RobotParams

__all__ = [
    "ComparisonToAstar",
    "NoFreePairError",
    "PairPlanner",
    "PairResult",
    "PlannerSummary",
    "PlanningPair",
    "RosmapBenchConfig",
    "RosmapReport",
    "run_rosmap_bench",
    "sample_pairs",
]

CLEARANCE_PLANNER = "clearance-astar"
REFERENCE_PLANNER = "astar"

# The JSON key order of a pair's record, and the keys of the report's "map" object in theirs.
_PAIR_KEYS = ("pair", "planner", "lambda", "status", "start", "goal", "distance_m")
_MAP_KEYS = ("name", "width", "height", "resolution_m", "free_cells", "passable_cells",
             "d_min_cells", "safe_clearance_m", "clearance_ms")  # fmt: skip


# plan_pairs(nav, config, pairs, progress) -> every pair with every run, pair-major.
PairPlanner = Callable[
    [NavigationMap, "RosmapBenchConfig", Sequence[PlanningPair], "ProgressCallback | None"],
    tuple["PairResult", ...],
]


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
        Robot radius, metres (>= 0): every planner keeps the disc (plus the
        clearance model's safety margin) clear of obstacle edges.
    safe_margin_m : float
        A path cell is *safe* when the robot's disc there keeps this gap to every
        obstacle edge, metres (>= 0; :class:`~clearnav.planning.MetricsParams`).
    planners : tuple of str
        Names from :data:`clearnav.planning.PLANNERS`, without repeats.
    lambdas : tuple of float
        Penalty weights λ (>= 0) of ``clearance-astar``, without repeats; ignored
        by the other planners.
    penalty : {"path", "priority"}
        How ``clearance-astar`` applies the penalty (see
        :func:`clearnav.planning.clearance_astar`).
    clearance : ClearanceParams
        The clearance model of the navigation map (metric, unknown, border,
        safety margin).
    """

    pairs: int = 100
    seed: int = 33
    min_distance_m: float = 3.0
    robot_radius_m: float = RobotParams().robot_radius_m
    safe_margin_m: float = MetricsParams.safe_margin_m
    planners: tuple[str, ...] = (REFERENCE_PLANNER, CLEARANCE_PLANNER)
    lambdas: tuple[float, ...] = (PenaltyParams().weight,)
    penalty: PenaltyMode = PenaltyParams().penalty
    clearance: ClearanceParams = field(default_factory=ClearanceParams)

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
        if not isinstance(self.clearance, ClearanceParams):
            raise ParameterError(f"clearance must be a ClearanceParams, got {self.clearance!r}")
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
        """The JSON record: the attributes, then the clearance model's flat public names."""
        return record(self, drop=("clearance",), extra=to_mapping(self.clearance))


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
        """The JSON record, the pair's fields flattened in (``lambda`` null when unused)."""
        pair = record(self.pair, rename={"index": "pair"})
        return record(
            self, drop=("pair",), rename={"lambda_": "lambda"}, extra=pair, order=_PAIR_KEYS
        )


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
        """The JSON record, ``lambda_`` named ``lambda``."""
        return record(self, rename={"lambda_": "lambda"})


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
        """The JSON record: which planner against which, then the attributes."""
        names = {"planner": CLEARANCE_PLANNER, "versus": REFERENCE_PLANNER}
        order = ("planner", "lambda", "versus")
        return record(self, rename={"lambda_": "lambda"}, extra=names, order=order)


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
        """The JSON output: ``map``, ``config``, ``pairs``, ``summary``, ``comparison``.

        The map's figures are grouped under ``map``; ``pairs`` holds the results
        (each carries its pair), ``comparison`` the comparisons.
        """
        rename = {"map_name": "name", "results": "pairs", "comparisons": "comparison"}
        out = record(self, drop=("pairs",), rename=rename)
        return {"map": {key: out.pop(key) for key in _MAP_KEYS}, **out}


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
    plan_pairs: PairPlanner | None = None,
) -> RosmapReport:
    """Plan seeded random pairs on a map with every configured planner and λ.

    Parameters
    ----------
    grid : OccupancyGrid
        The map (any resolution); under the default clearance model unknown cells
        and the map edge are obstacles.
    config : RosmapBenchConfig, optional
        Defaults: 100 pairs, seed 33, 3 m apart, robot radius 0.2 m, the default
        :class:`~clearnav.grid.ClearanceParams` (safety margin 0.1 m), Safe% margin
        0.3 m, ``astar`` and ``clearance-astar`` at λ = 8 with the path penalty.
    progress : callable, optional
        ``progress(done, total)`` after every planned query,
        ``total = pairs × len(config.runs())`` (after every task on a cluster).
    plan_pairs : callable, optional
        ``plan_pairs(nav, config, pairs, progress)`` plans every pair with every
        run elsewhere and returns their :class:`PairResult` s, pair-major
        (:func:`clearnav.batch.benches.rosmap_on_cluster` runs them on a Dask
        cluster). The pairs are drawn here, so they are the same ones. None
        (the default) plans them in this process.

    Returns
    -------
    RosmapReport
        The map's figures, the config, the pairs, one :class:`PairResult` per pair
        and run (pair-major; lengths and clearances in metres, ``nan`` when no path
        was found), one :class:`PlannerSummary` per run and, when both ``astar``
        and ``clearance-astar`` ran, one :class:`ComparisonToAstar` per λ. A failed
        query is data (its ``status``), not an error.

    Raises
    ------
    ParameterError
        ``grid`` is not an :class:`OccupancyGrid`.
    NoFreePairError
        The map holds no pair as asked (see :func:`~clearnav.bench.pairs.sample_pairs`).
    MemoryLimitError
        The navigation map would need more memory than the limit
        (:mod:`clearnav.memory`).

    Notes
    -----
    One navigation map serves every planner: each keeps the robot's floor (the
    disc of the robot radius clear of every obstacle edge) and the paths are
    judged on its exact Euclidean clearance.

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
    # Load the distance kernels from numba's cache first, so clearance_ms is the map's own.
    NavigationMap.build(OccupancyGrid(np.eye(2, dtype=bool)))
    nav = NavigationMap.build(grid, cfg.clearance, robot_radius_m=cfg.robot_radius_m)
    pairs = sample_pairs(nav, count=cfg.pairs, seed=cfg.seed, min_distance_m=cfg.min_distance_m)
    if plan_pairs is not None:
        return _report(nav, cfg, pairs, plan_pairs(nav, cfg, pairs, progress))
    warm_up()
    planners = _planners(nav, cfg)
    results = _plan_pairs(nav, cfg, planners, pairs, progress)
    return _report(nav, cfg, pairs, results)


def _planners(
    nav: NavigationMap, cfg: RosmapBenchConfig
) -> dict[tuple[str, float | None], GridPlanner]:
    """One planner per (planner, λ): the map-dependent arrays are built once."""
    out: dict[tuple[str, float | None], GridPlanner] = {}
    for name, lam in cfg.runs():
        if PLANNERS[name].penalty:  # type: ignore[index]  # names validated by the config
            # cache_goal=False: every pair is a search, even when a goal repeats.
            out[(name, lam)] = GridPlanner(nav, name, weight=lam, penalty=cfg.penalty,
                                           cache_goal=False)  # fmt: skip
        else:
            out[(name, lam)] = GridPlanner(nav, name, cache_goal=False)
    return out


def _plan_pairs(
    nav: NavigationMap,
    cfg: RosmapBenchConfig,
    planners: dict[tuple[str, float | None], GridPlanner],
    pairs: Sequence[PlanningPair],
    progress: ProgressCallback | None,
) -> tuple[PairResult, ...]:
    """Every pair with every planner, judged on the navigation map's clearance."""
    res = nav.grid.resolution_m
    total = len(pairs) * len(planners)
    results: list[PairResult] = []
    nan = math.nan
    for pair in pairs:
        for (name, lam), planner in planners.items():
            r = planner.plan(pair.start, pair.goal)
            length_m = min_clr = mean_clr = safe_pct = nan
            if r.found:
                m = path_metrics(r.path_cells, nav, safe_margin_m=cfg.safe_margin_m)
                length_m = r.length_m
                min_clr, mean_clr = m.min_clearance * res, m.mean_clearance * res
                safe_pct = 100.0 * m.safe_fraction
            results.append(PairResult(
                pair=pair, planner=name, lambda_=lam, status=r.status.value,
                length_m=length_m, min_clearance_m=min_clr, mean_clearance_m=mean_clr,
                safe_pct=safe_pct, cost=r.cost, time_ms=r.time_ms, expansions=r.expansions,
            ))  # fmt: skip
            if progress is not None:
                progress(len(results), total)
    return tuple(results)


def _report(
    nav: NavigationMap,
    cfg: RosmapBenchConfig,
    pairs: tuple[PlanningPair, ...],
    results: tuple[PairResult, ...],
) -> RosmapReport:
    """Summaries per run and the comparison of each λ with A*."""
    runs = cfg.runs()
    by_run: dict[tuple[str, float | None], list[PairResult]] = {run: [] for run in runs}
    for result in results:
        by_run[(result.planner, result.lambda_)].append(result)
    summary = tuple(_summarise(name, lam, by_run[(name, lam)]) for name, lam in runs)
    comparisons: tuple[ComparisonToAstar, ...] = ()
    if REFERENCE_PLANNER in cfg.planners and CLEARANCE_PLANNER in cfg.planners:
        reference = by_run[(REFERENCE_PLANNER, None)]
        comparisons = tuple(
            _compare(lam, reference, by_run[(CLEARANCE_PLANNER, lam)]) for lam in cfg.lambdas
        )
    grid = nav.grid
    return RosmapReport(
        map_name=grid.name,
        width=grid.width,
        height=grid.height,
        resolution_m=grid.resolution_m,
        d_min_cells=nav.min_clearance_cells,
        safe_clearance_m=round(cfg.robot_radius_m + cfg.safe_margin_m, 9),
        free_cells=int(grid.free.sum()),
        passable_cells=int(np.count_nonzero(passable_known_free(nav))),
        clearance_ms=nav.build_ms,
        config=cfg,
        pairs=pairs,
        results=results,
        summary=summary,
        comparisons=comparisons,
    )
