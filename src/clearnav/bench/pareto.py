"""Which cost model buys the most clearance per metre: sweeps, Pareto fronts and a verdict.

One map, seeded query pairs at one robot radius, and every method's knobs swept
fairly: A*; Clearance A* with the path penalty and with the paper's priority
penalty (λ sweeps); Nav2's inflation cost as Smac 2D plans on it (inflation radius
× cost scaling factor × travel multiplier, with Nav2's shipped defaults marked);
each path as planned and, for the variants where a choice is made (each method's
Pareto front of grid paths, A* and Nav2's defaults), smoothed
(:mod:`clearnav.planning.smoothing`). Every
path is measured the same way, as a polyline on the navigation map's exact
clearance to obstacle edges: length, minimum and arc-length mean clearance,
Safe% (share of the length where the robot's disc keeps the Safe% margin) and
curvature.

A *method* is a cost model with a smoothing mode ("path penalty + elastic"); a
*variant* one point of its sweep ("path λ=8 + elastic"). Extra length is against
A*'s grid path on the same pair. At each length budget (+2 %, +5 %, +10 %) the
verdict takes each method's variant with the most clearance whose mean extra
length is within the budget, ranks the methods, and tests the leader against the
runner-up with a paired bootstrap over the query pairs (95 % interval of the
mean difference; "a tie" when it covers 0). The leaders at +5 % are then followed
in closed loop by the four controllers.

Each verdict also says how much room is left above its leader: the *best pick*
takes, pair by pair and in hindsight, whichever of all the planned paths (every
variant, every smoothing) gives the most clearance while the mean extra length
stays within the budget (:func:`best_pick`, an exact multiple-choice knapsack).
No method that chooses among these paths can do better; when the best pick is
not itself significantly ahead of the leader, no method can lead it
significantly, and the cell is *saturated*.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav._progress import ProgressCallback
from clearnav.bench.pairs import PlanningPair, sample_pairs
from clearnav.control import CONTROLLERS, make_controller
from clearnav.errors import CellBlockedError, ParameterError
from clearnav.grid.continuous import ClearanceField
from clearnav.grid.navmap import ClearanceParams, NavigationMap
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.grid.zones import Zones
from clearnav.planning import (
    GridPlanner,
    PathShape,
    PenaltyParams,
    PlanResult,
    SearchParams,
    SmoothingParams,
    SmoothMode,
    path_shape,
    seeks_clearance,
    smooth_path,
    warm_up,
)
from clearnav.planning.metrics import MetricsParams
from clearnav.robot import RobotState
from clearnav.sim import SimParams, SimResult, simulate

__all__ = ["FAMILIES", "BudgetVerdict", "ClosedLoopRow", "Family", "ParetoConfig",
           "ParetoRecord", "ParetoReport", "Variant", "VariantSummary", "best_pick",
           "default_variants", "paired_bootstrap", "pareto_front", "run_pareto"]  # fmt: skip

Family = Literal["astar", "path", "priority", "inflation", "band", "centre", "voronoi"]
FAMILIES: dict[Family, str] = {
    "astar": "A*",
    "path": "path penalty",
    "priority": "priority penalty (the paper)",
    "inflation": "inflation cost (Nav2/Smac 2D)",
    "band": "preferred-clearance band",
    "centre": "width-aware centring",
    "voronoi": "Voronoi field (Dolgov 2010)",
}

# The sweeps, wide enough that neither family's front is cut short by its last knob
# on the shared maps (λ = 64 and a 2 m radius both still had length to spend there).
# λ from the paper's range and beyond; the inflation grid around Nav2's
# shipped values (its InflationLayer's code defaults 0.55 m / 10, nav2_params.yaml's
# 0.7 m / 3; Smac 2D's cost_travel_multiplier 2).
LAMBDAS = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, 256.0)
INFLATION_RADII_M = (0.55, 0.7, 1.0, 2.0, 3.0)
COST_SCALING_FACTORS = (1.0, 3.0, 5.0, 10.0)
TRAVEL_MULTIPLIERS = (1.0, 2.0, 4.0, 8.0)
SHIPPED = {
    (0.55, 10.0, 2.0): "Nav2 code defaults (InflationLayer 0.55 m, 10; Smac 2D 2)",
    (0.7, 3.0, 2.0): "nav2_params.yaml (0.7 m, 3; Smac 2D 2)",
}
# The band: the preferred clearance P (from just above the 0.3 m floor of a 0.2 m
# robot to beyond the 2-3 m the widest inflation radii reach), its weight λ at the
# floor and the shape p. A wide P with a weak λ is what spends a small budget best
# in large rooms: the best pick of the paths (each verdict's headroom) showed the
# sweep cut short at P = 3 m, λ = 2 on collection1 at +2 % (P = 4.5 m, λ = 1 there:
# +50 mm of mean clearance over the path penalty, where the band had tied it).
BAND_PREFERRED_M = (0.4, 0.6, 0.8, 1.2, 2.0, 3.0, 4.5)
BAND_LAMBDAS = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0)
BAND_EXPONENTS = (1.0, 2.0, 4.0)
# Width-aware centring: its weight λ at the robot's floor and the shape p.
CENTRE_LAMBDAS = (1.0, 4.0, 16.0, 64.0)
CENTRE_EXPONENTS = (1.0, 2.0, 4.0)
# Dolgov et al.'s Voronoi field as written: α, d_max and λ.
VORONOI_ALPHAS_M = (0.2, 1.0)
VORONOI_MAX_M = (0.8, 2.0)
VORONOI_LAMBDAS = (4.0, 16.0, 64.0)
BUDGETS_PCT = (2.0, 5.0, 10.0)
# Clearance differences below this are called a tie whatever the bootstrap says.
_PRACTICAL_M = 0.001
# The best pick's length grid: extra lengths are rounded up to this (%), so the pick
# never exceeds its budget and can fall short of the exact optimum by one step per pair.
_PICK_STEP_PCT = 0.01


@dataclass(frozen=True)
class Variant:
    """One point of a method's sweep.

    Attributes
    ----------
    family : {"astar", "path", "priority", "inflation", "band", "centre", "voronoi"}
        The cost model.
    label : str
        Its knobs in words, ``"λ=8"``, ``"r=0.7 k=3 c=2"`` ("" for A*).
    search, penalty : SearchParams, PenaltyParams or None
        What :meth:`GridPlanner.from_params` is given.
    shipped : str
        Which Nav2 default it is ("" for none).
    """

    family: Family
    label: str
    search: SearchParams
    penalty: PenaltyParams | None
    shipped: str = ""

    @property
    def name(self) -> str:
        """``"path λ=8"``, ``"A*"``."""
        return FAMILIES[self.family].split(" (")[0] + (f" {self.label}" if self.label else "")


def default_variants() -> tuple[Variant, ...]:
    """A*, both λ sweeps and the grids of inflation (5×4×4), band (7×9×3), centring (4×3), Voronoi (2×2×3).

    Nav2's defaults are marked. A band whose preferred clearance does not exceed
    a map's floor is left out on that map (:func:`run_pareto`).

    Returns
    -------
    tuple of Variant
        314 variants: A*, 10 path-penalty λ, 10 priority λ, 80 inflation settings,
        189 bands, 12 centrings, 12 Voronoi fields.
    """
    out = [Variant("astar", "", SearchParams(planner="astar"), None)]
    clr = SearchParams(planner="clearance-astar")
    for mode in ("path", "priority"):
        out += [Variant(mode, f"λ={lam:g}", clr, PenaltyParams(weight=lam, penalty=mode))
                for lam in LAMBDAS]  # fmt: skip
    for r in INFLATION_RADII_M:
        for k in COST_SCALING_FACTORS:
            for c in TRAVEL_MULTIPLIERS:
                pen = PenaltyParams(penalty="inflation", inflation_radius=r,
                                    cost_scaling_factor=k, cost_travel_multiplier=c)  # fmt: skip
                out.append(Variant("inflation", f"r={r:g} k={k:g} c={c:g}", clr, pen,
                                   SHIPPED.get((r, k, c), "")))  # fmt: skip
    for pref in BAND_PREFERRED_M:
        for lam in BAND_LAMBDAS:
            for p in BAND_EXPONENTS:
                pen = PenaltyParams(penalty="band", weight=lam, preferred_clearance=pref,
                                    penalty_exponent=p)  # fmt: skip
                out.append(Variant("band", f"P={pref:g} λ={lam:g} p={p:g}", clr, pen))
    for lam in CENTRE_LAMBDAS:
        for p in CENTRE_EXPONENTS:
            pen = PenaltyParams(penalty="centre", weight=lam, penalty_exponent=p)
            out.append(Variant("centre", f"λ={lam:g} p={p:g}", clr, pen))
    for alpha in VORONOI_ALPHAS_M:
        for d_max in VORONOI_MAX_M:
            for lam in VORONOI_LAMBDAS:
                pen = PenaltyParams(penalty="voronoi", weight=lam, voronoi_alpha=alpha,
                                    preferred_clearance=d_max)  # fmt: skip
                out.append(Variant("voronoi", f"α={alpha:g} dmax={d_max:g} λ={lam:g}", clr, pen))
    return tuple(out)


@dataclass(frozen=True, kw_only=True)
class ParetoConfig:
    """What ``run_pareto`` sweeps and how (defaults: the ``bench pareto`` command's)."""

    pairs: int = 40
    seed: int = 33
    min_distance_m: float = 3.0
    robot_radius_m: float = 0.2
    clearance: ClearanceParams = field(default_factory=ClearanceParams)
    metrics: MetricsParams = field(default_factory=MetricsParams)
    smoothing: tuple[SmoothMode, ...] = ("none", "shortcut", "elastic")
    variants: tuple[Variant, ...] = field(default_factory=default_variants)
    budgets_pct: tuple[float, ...] = BUDGETS_PCT
    bootstrap: int = 2000
    closed_loop_pairs: int = 5
    controllers: tuple[str, ...] = tuple(CONTROLLERS)
    sim: SimParams = field(default_factory=SimParams)
    # Mean clearance and Safe% sample every cell of arc (None: one cell): on the shared
    # maps the means move by at most 1.3 mm against quarter-cell samples, at 1/4 the cost.
    sample_spacing_m: float | None = None
    # Keep-out and speed zones in the map's frame: keep-out is blocked for every method
    # (and for the pairs), speed caps bind in the closed loop.
    zones: Zones | None = None

    def __post_init__(self) -> None:
        if not self.variants or self.variants[0].family != "astar":
            raise ParameterError("variants must start with A* (the length baseline)")
        for mode in self.smoothing:
            SmoothingParams(smooth=mode)
        if "none" not in self.smoothing:
            raise ParameterError("smoothing must include 'none' (the grid paths)")
        for c in self.controllers:
            if c not in CONTROLLERS:
                raise ParameterError(f"unknown controller {c!r}; valid: {', '.join(CONTROLLERS)}")
        if self.bootstrap < 100:
            raise ParameterError(f"bootstrap must be >= 100 resamples, got {self.bootstrap}")
        if self.closed_loop_pairs < 0:
            raise ParameterError(f"closed_loop_pairs must be >= 0, got {self.closed_loop_pairs}")


@dataclass(frozen=True)
class ParetoRecord:
    """One variant's path on one pair, smoothed or not (metres, radians, ms)."""

    variant: str
    family: Family
    smooth: SmoothMode
    pair: int
    found: bool
    length_m: float
    min_clearance_m: float
    mean_clearance_m: float
    safe_pct: float
    max_curvature_per_m: float
    mean_curvature_per_m: float
    time_ms: float


@dataclass(frozen=True)
class VariantSummary:
    """One variant × smoothing over all pairs (means over pairs unless named otherwise).

    ``min_clearance_m`` is the mean of each path's own minimum, ``worst_clearance_m``
    the least of them; ``time_ms`` the median plan (+ smoothing) time; the ``front_*``
    flags say whether it is on its method's Pareto front of length against mean
    or minimum clearance.
    """

    variant: str
    family: Family
    smooth: SmoothMode
    shipped: str
    label: str
    extra_length_pct: float
    mean_clearance_m: float
    min_clearance_m: float
    worst_clearance_m: float
    safe_pct: float
    mean_curvature_per_m: float
    max_curvature_per_m: float
    time_ms: float
    front_mean: bool = False
    front_min: bool = False

    @property
    def method(self) -> str:
        """The cost model and the smoothing, ``"path penalty + elastic"``."""
        return method_name(self.family, self.smooth)


@dataclass(frozen=True)
class BudgetVerdict:
    """At one length budget and one clearance measure, who gives the most clearance."""

    budget_pct: float
    measure: Literal["mean", "min"]
    ranking: tuple[tuple[str, str, float, float], ...]  # (method, variant, clearance, extra %)
    difference_m: float
    ci_low_m: float
    ci_high_m: float
    words: str
    best_pick_m: float = math.nan
    headroom_m: float = math.nan
    headroom_ci_low_m: float = math.nan
    headroom_ci_high_m: float = math.nan

    @property
    def significant(self) -> bool:
        """Whether the leader leads by 1 mm or more with a 95 % interval above 0."""
        return self.ci_low_m > 0.0 and self.difference_m >= _PRACTICAL_M

    @property
    def saturated(self) -> bool:
        """Whether even the best pick of the planned paths fails to lead the leader significantly."""
        return not (self.headroom_ci_low_m > 0.0 and self.headroom_m >= _PRACTICAL_M)

    @property
    def headroom_words(self) -> str:
        """The room above the leader, in words ("" when there is no leader to measure)."""
        if math.isnan(self.headroom_m):
            return ""
        call = ("saturated: no method can lead it significantly" if self.saturated
                else "room for a method to lead it")  # fmt: skip
        return (f"the best pick of all paths pair by pair (in hindsight, within the budget) "
                f"keeps {self.best_pick_m:.3f} m, {self.headroom_m:+.4f} m over the leader "
                f"(95 % interval {self.headroom_ci_low_m:+.4f}..{self.headroom_ci_high_m:+.4f} m): "
                f"{call}")  # fmt: skip


@dataclass(frozen=True)
class ClosedLoopRow:
    """A method's leading variant (at +5 %) followed by one controller over the first pairs."""

    method: str
    variant: str
    controller: str
    runs: int
    reached: int
    contacts: int
    time_s: float
    cross_track_mean_m: float
    cross_track_max_m: float
    min_margin_m: float


@dataclass(frozen=True)
class ParetoReport:
    """Everything ``bench pareto`` measured on one map."""

    map_name: str
    resolution_m: float
    robot_radius_m: float
    floor_m: float
    safe_clearance_m: float
    pairs: tuple[PlanningPair, ...]
    records: tuple[ParetoRecord, ...]
    summary: tuple[VariantSummary, ...]
    verdicts: tuple[BudgetVerdict, ...]
    shipped: tuple[str, ...]
    closed_loop: tuple[ClosedLoopRow, ...]
    wall_s: float


def method_name(family: Family, smooth: SmoothMode) -> str:
    """``"path penalty + elastic"``; the smoothing is omitted for ``none``."""
    base = FAMILIES[family]
    return base if smooth == "none" else f"{base} + {smooth}"


def pareto_front(lengths: Sequence[float], clearances: Sequence[float]) -> NDArray[np.bool_]:
    """Which points no other point beats on both: no longer and with at least the clearance.

    Parameters
    ----------
    lengths, clearances : sequence of float
        One entry per point (shorter and more clearance are better); ``nan``
        points are never on the front.

    Returns
    -------
    (N,) bool
        True for the non-dominated points (ties are all kept).

    Examples
    --------
    >>> pareto_front([0.0, 1.0, 2.0, 1.5], [0.3, 0.5, 0.6, 0.4]).tolist()
    [True, True, True, False]
    """
    x = np.asarray(lengths, dtype=np.float64)
    y = np.asarray(clearances, dtype=np.float64)
    ok = np.isfinite(x) & np.isfinite(y)
    out = np.zeros(len(x), dtype=bool)
    for i in np.flatnonzero(ok):
        beaten = ok & (x <= x[i]) & (y >= y[i]) & ((x < x[i]) | (y > y[i]))
        out[i] = not beaten.any()
    return out


def paired_bootstrap(
    a: ArrayLike, b: ArrayLike, *, resamples: int = 2000, seed: int = 0
) -> tuple[float, float, float]:
    """Mean of ``a - b`` over paired samples and its 95 % percentile bootstrap interval.

    Parameters
    ----------
    a, b : (N,) float arrays
        Paired measurements (same length, the same query pair at each index).
    resamples : int
        Bootstrap resamples of the pairs (with replacement).
    seed : int
        Seed of the resampling.

    Returns
    -------
    (float, float, float)
        The mean difference and the 2.5 % and 97.5 % quantiles of its resampled
        means.

    Examples
    --------
    >>> d, lo, hi = paired_bootstrap([1.0, 2.0, 3.0, 4.0], [0.5, 1.5, 2.5, 3.5])
    >>> d, lo, hi
    (0.5, 0.5, 0.5)
    """
    d = np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64)
    if d.ndim != 1 or len(d) == 0:
        raise ParameterError("paired samples must be two equal, non-empty sequences")
    rng = np.random.default_rng(seed)
    means = d[rng.integers(0, len(d), size=(resamples, len(d)))].mean(axis=1)
    lo, hi = np.quantile(means, [0.025, 0.975])
    return float(d.mean()), float(lo), float(hi)


def best_pick(extra_pct: ArrayLike, clearance_m: ArrayLike, budget_pct: float) -> NDArray[np.intp]:
    """Which path to take on each pair for the most mean clearance within a mean length budget.

    A multiple-choice knapsack, solved exactly by dynamic programming over the
    total extra length on a 0.01 % grid (each path's extra length rounded up, so
    the pick's mean extra length never exceeds the budget). Each pair's dominated
    paths (no shorter and no clearer than another) are dropped first.

    Parameters
    ----------
    extra_pct, clearance_m : (P, N) float arrays
        Each of P candidate paths on each of N pairs: extra length against the
        shortest path (%) and clearance (m); ``nan`` where that path is missing.
    budget_pct : float
        The budget on the mean extra length over the pairs (%).

    Returns
    -------
    (N,) intp
        The candidate taken on each pair; -1 on a pair with no candidate (it is
        left out of the mean).

    Raises
    ------
    ParameterError
        The arrays differ in shape or are not 2-D, the budget is negative or not
        finite, or no choice of one candidate per pair fits the budget.

    Examples
    --------
    Two pairs, budget +5 % on average: the detour that buys more goes to the pair
    where it buys more.

    >>> best_pick([[0.0, 0.0], [10.0, 10.0]], [[0.5, 0.5], [0.6, 0.9]], 5.0).tolist()
    [0, 1]
    """
    x = np.asarray(extra_pct, dtype=np.float64)
    y = np.asarray(clearance_m, dtype=np.float64)
    if x.ndim != 2 or x.shape != y.shape:
        raise ParameterError(f"extra_pct and clearance_m must be two (P, N) arrays of one shape, "
                             f"got {x.shape} and {y.shape}")  # fmt: skip
    if not math.isfinite(budget_pct) or budget_pct < 0.0:
        raise ParameterError(f"budget_pct must be finite and >= 0, got {budget_pct}")
    ok = np.isfinite(x) & np.isfinite(y)
    pairs = np.flatnonzero(ok.any(axis=0))
    fronts: list[tuple[NDArray[np.intp], NDArray[np.int64], NDArray[np.float64]]] = []
    for j in pairs:
        idx = np.flatnonzero(ok[:, j])
        steps = np.ceil(x[idx, j] / _PICK_STEP_PCT - 1e-9).astype(np.int64)
        order = np.lexsort((-y[idx, j], steps))  # shortest first, clearest first among equals
        keep = []
        best = -math.inf
        for o in order:
            if y[idx[o], j] > best:
                keep.append(o)
                best = y[idx[o], j]
        front = np.asarray(keep, dtype=np.intp)
        fronts.append((idx[front], steps[front], y[idx[front], j]))
    # Steps are counted above each pair's shortest candidate, so that smoothed paths
    # shorter than the baseline (negative extra length) need no special case.
    base = sum(int(f[1][0]) for f in fronts)
    cap = math.floor(len(pairs) * budget_pct / _PICK_STEP_PCT + 1e-9) - base
    if cap < 0:
        raise ParameterError(f"no choice of one path per pair keeps the mean extra length "
                             f"within +{budget_pct:g} %")  # fmt: skip
    value = np.full(cap + 1, -np.inf)
    value[0] = 0.0
    taken = np.zeros((len(fronts), cap + 1), dtype=np.int16)
    for i, (_, steps, gain) in enumerate(fronts):
        new = np.full(cap + 1, -np.inf)
        for c, (w, g) in enumerate(zip(steps - steps[0], gain, strict=True)):
            if w > cap:
                break
            cand = value[: cap + 1 - w] + g
            better = cand > new[w:]
            new[w:][better] = cand[better]
            taken[i, w:][better] = c
        value = new
    out = np.full(x.shape[1], -1, dtype=np.intp)
    used = int(np.argmax(value))
    for i in range(len(fronts) - 1, -1, -1):
        idx, steps, _ = fronts[i]
        k = int(taken[i, used])
        out[pairs[i]] = idx[k]
        used -= int(steps[k] - steps[0])
    return out


def run_pareto(
    grid: OccupancyGrid,
    config: ParetoConfig | None = None,
    *,
    progress: ProgressCallback | None = None,
) -> ParetoReport:
    """Sweep every variant and smoothing on seeded pairs of one map; fronts, verdict, closed loop.

    Parameters
    ----------
    grid : OccupancyGrid
        The map.
    config : ParetoConfig, optional
        The sweep; default :class:`ParetoConfig` (40 pairs 3 m apart, robot 0.2 m,
        314 variants × 3 smoothings, budgets +2/+5/+10 %, 5 closed-loop pairs).
    progress : callable, optional
        ``progress(done, total)`` after each pair's planning, again after its
        smoothing, then once per closed-loop pair.

    Returns
    -------
    ParetoReport
        The records, the per-variant summary with the fronts marked, the verdicts,
        the shipped defaults in words and the closed-loop rows.

    Raises
    ------
    ParameterError
        ``grid`` is not an :class:`OccupancyGrid`.
    NoFreePairError
        The map holds no pair as asked.
    MemoryLimitError
        The navigation map would not fit the memory limit.
    """
    if not isinstance(grid, OccupancyGrid):
        raise ParameterError(f"grid must be an OccupancyGrid, got {type(grid).__name__}")
    cfg = ParetoConfig() if config is None else config
    t0 = time.perf_counter()
    warm_up()
    nav = NavigationMap.build(grid, cfg.clearance, robot_radius_m=cfg.robot_radius_m,
                              zones=cfg.zones)  # fmt: skip
    # A band rises from its preferred clearance down to the floor: one at or below
    # this map's floor has nothing to rise over.
    floor_m = nav.min_clearance_cells * grid.resolution_m
    cfg = replace(cfg, variants=tuple(v for v in cfg.variants if v.penalty is None
                                      or v.penalty.penalty != "band"
                                      or v.penalty.preferred_clearance > floor_m))  # fmt: skip
    field_ = ClearanceField(nav)
    pairs = sample_pairs(nav, count=cfg.pairs, seed=cfg.seed, min_distance_m=cfg.min_distance_m)
    safe_m = nav.robot_radius_m + cfg.metrics.safe_margin_m
    # Every pair is a search (a goal drawn twice in a row is not a replan here).
    planners = [GridPlanner.from_params(nav, v.search, v.penalty, cache_goal=False)
                for v in cfg.variants]  # fmt: skip
    records: list[ParetoRecord] = []
    paths: dict[tuple[int, SmoothMode, int], NDArray[np.float64]] = {}
    grids: dict[tuple[int, int], tuple[PlanResult, PathShape]] = {}
    spacing = grid.resolution_m if cfg.sample_spacing_m is None else cfg.sample_spacing_m
    total = 2 * len(pairs) + min(cfg.closed_loop_pairs, len(pairs))
    for k, pair in enumerate(pairs):
        for vi, (v, planner) in enumerate(zip(cfg.variants, planners, strict=True)):
            result = planner.plan(pair.start, pair.goal)
            if not result.found:
                records.append(_missing(v, "none", pair.index, result.time_ms))
                continue
            shape = path_shape(result.path_world_m, field_, safe_clearance_m=safe_m,
                               spacing_m=spacing)  # fmt: skip
            grids[(vi, pair.index)] = (result, shape)
            paths[(vi, "none", pair.index)] = result.path_world_m
            records.append(_record(v, "none", pair.index, shape, result.time_ms))
        if progress is not None:
            progress(k + 1, total)
    # Smoothing is measured where a choice is made: each method's grid-path front
    # points (length against mean or minimum clearance), A* and Nav2's defaults.
    grid_summary = _summarise(cfg, records, len(pairs))
    chosen = {r.variant for r in grid_summary if r.front_mean or r.front_min or r.shipped
              or r.family == "astar"}  # fmt: skip
    smoothers = [m for m in cfg.smoothing if m != "none"]
    for k, pair in enumerate(pairs):
        for vi, v in enumerate(cfg.variants):
            if v.name not in chosen:
                continue
            found = grids.get((vi, pair.index))
            for mode in smoothers:
                if found is None:
                    records.append(_missing(v, mode, pair.index, math.nan))
                    continue
                result, shape = found
                t_smooth = time.perf_counter()
                sm = smooth_path(result, nav, SmoothingParams(smooth=mode),
                                 keep_min_clearance=seeks_clearance(v.search, v.penalty),
                                 field=field_, safe_clearance_m=safe_m, spacing_m=spacing,
                                 grid_shape=shape)  # fmt: skip
                ms = result.time_ms + (time.perf_counter() - t_smooth) * 1e3
                paths[(vi, mode, pair.index)] = sm.path_world_m
                records.append(_record(v, mode, pair.index, sm.shape, ms))
        if progress is not None:
            progress(len(pairs) + k + 1, total)
    summary = _summarise(cfg, records, len(pairs))
    candidates = _candidates(cfg, records, len(pairs))
    verdicts = tuple(
        _verdict(cfg, summary, records, budget, measure, candidates)
        for measure in ("mean", "min")
        for budget in cfg.budgets_pct
    )
    shipped = _shipped_words(cfg, summary, records)
    loop = _closed_loop(nav, cfg, summary, pairs, paths, progress, 2 * len(pairs), total)
    return ParetoReport(
        map_name=grid.name,
        resolution_m=grid.resolution_m,
        robot_radius_m=nav.robot_radius_m,
        floor_m=field_.floor_m,
        safe_clearance_m=safe_m,
        pairs=pairs,
        records=tuple(records),
        summary=summary,
        verdicts=verdicts,
        shipped=shipped,
        closed_loop=loop,
        wall_s=time.perf_counter() - t0,
    )


def _missing(v: Variant, mode: SmoothMode, pair: int, time_ms: float) -> ParetoRecord:
    nan = math.nan
    return ParetoRecord(v.name, v.family, mode, pair, False, nan, nan, nan, nan, nan, nan, time_ms)


def _record(v: Variant, mode: SmoothMode, pair: int, shape: PathShape, ms: float) -> ParetoRecord:
    return ParetoRecord(v.name, v.family, mode, pair, True, shape.length_m, shape.min_clearance_m,
                        shape.mean_clearance_m, shape.safe_pct, shape.max_curvature_per_m,
                        shape.mean_curvature_per_m, ms)  # fmt: skip


_Index = dict[tuple[str, str], list[ParetoRecord]]


def _index(records: Sequence[ParetoRecord]) -> _Index:
    """The found records by (variant, smoothing), so each column is read without a scan."""
    out: _Index = {}
    for r in records:
        if r.found:
            out.setdefault((r.variant, r.smooth), []).append(r)
    return out


def _per_pair(
    index: _Index, variant: str, smooth: str, n_pairs: int, what: str
) -> NDArray[np.float64]:
    """A variant's figure on every pair (nan where it found no path)."""
    out = np.full(n_pairs, np.nan)
    for r in index.get((variant, smooth), ()):
        out[r.pair] = getattr(r, what)
    return out


def _summarise(
    cfg: ParetoConfig, records: Sequence[ParetoRecord], n_pairs: int
) -> tuple[VariantSummary, ...]:
    index = _index(records)
    base = _per_pair(index, cfg.variants[0].name, "none", n_pairs, "length_m")
    rows = []
    for v in cfg.variants:
        for mode in cfg.smoothing:

            def col(what: str, v: Variant = v, mode: str = mode) -> NDArray[np.float64]:
                return _per_pair(index, v.name, mode, n_pairs, what)

            ok = np.isfinite(col("length_m")) & np.isfinite(base)
            if not ok.any():
                continue
            times = col("time_ms")
            rows.append(VariantSummary(
                variant=v.name, family=v.family, smooth=mode, shipped=v.shipped,
                label=v.label or "—",
                extra_length_pct=float(np.mean(100.0 * (col("length_m")[ok] / base[ok] - 1.0))),
                mean_clearance_m=float(np.mean(col("mean_clearance_m")[ok])),
                min_clearance_m=float(np.mean(col("min_clearance_m")[ok])),
                worst_clearance_m=float(np.min(col("min_clearance_m")[ok])),
                safe_pct=float(np.mean(col("safe_pct")[ok])),
                mean_curvature_per_m=float(np.mean(col("mean_curvature_per_m")[ok])),
                max_curvature_per_m=float(np.mean(col("max_curvature_per_m")[ok])),
                time_ms=float(np.median(times[np.isfinite(times)])),
            ))  # fmt: skip
    out = []
    for fam_mode in {(r.family, r.smooth) for r in rows}:
        group = [r for r in rows if (r.family, r.smooth) == fam_mode]
        mean_front = pareto_front([r.extra_length_pct for r in group],
                                  [r.mean_clearance_m for r in group])  # fmt: skip
        min_front = pareto_front([r.extra_length_pct for r in group],
                                 [r.min_clearance_m for r in group])  # fmt: skip
        out += [replace(r, front_mean=bool(a), front_min=bool(b))
                for r, a, b in zip(group, mean_front, min_front, strict=True)]  # fmt: skip
    order = {(r.variant, r.smooth): i for i, r in enumerate(rows)}
    return tuple(sorted(out, key=lambda r: order[(r.variant, r.smooth)]))


def leaders(
    summary: Sequence[VariantSummary], budget_pct: float, measure: Literal["mean", "min"]
) -> list[VariantSummary]:
    """Each method's variant with the most clearance within the budget, best first."""
    key = "mean_clearance_m" if measure == "mean" else "min_clearance_m"
    best: dict[str, VariantSummary] = {}
    for r in summary:
        if r.extra_length_pct > budget_pct + 1e-12:
            continue
        cur = best.get(r.method)
        if cur is None or getattr(r, key) > getattr(cur, key):
            best[r.method] = r
    return sorted(best.values(), key=lambda r: -getattr(r, key))


def _candidates(
    cfg: ParetoConfig, records: Sequence[ParetoRecord], n_pairs: int
) -> dict[str, NDArray[np.float64]]:
    """Every planned path (variant × smoothing) on every pair: extra length, mean and min clearance."""
    index = _index(records)
    base = _per_pair(index, cfg.variants[0].name, "none", n_pairs, "length_m")
    keys = sorted(index)
    length = np.array([_per_pair(index, v, m, n_pairs, "length_m") for v, m in keys])
    return {
        "extra": 100.0 * (length / base - 1.0),  # nan where A* (the baseline) found none
        "mean": np.array([_per_pair(index, v, m, n_pairs, "mean_clearance_m") for v, m in keys]),
        "min": np.array([_per_pair(index, v, m, n_pairs, "min_clearance_m") for v, m in keys]),
    }


def _headroom(
    cfg: ParetoConfig,
    candidates: dict[str, NDArray[np.float64]],
    leader: NDArray[np.float64],
    budget: float,
    measure: Literal["mean", "min"],
) -> tuple[float, float, float, float]:
    """The best pick's mean clearance, and its lead over the leader with the 95 % interval."""
    values = candidates[measure]
    pick = best_pick(candidates["extra"], values, budget)
    got = np.flatnonzero(pick >= 0)
    best = np.full(len(pick), np.nan)
    best[got] = values[pick[got], got]
    ok = np.isfinite(best) & np.isfinite(leader)
    d, lo, hi = paired_bootstrap(best[ok], leader[ok], resamples=cfg.bootstrap, seed=cfg.seed)
    return float(np.nanmean(best)), d, lo, hi


def _verdict(
    cfg: ParetoConfig,
    summary: Sequence[VariantSummary],
    records: Sequence[ParetoRecord],
    budget: float,
    measure: Literal["mean", "min"],
    candidates: dict[str, NDArray[np.float64]],
) -> BudgetVerdict:
    key = "mean_clearance_m" if measure == "mean" else "min_clearance_m"
    ranked = leaders(summary, budget, measure)
    ranking = tuple((r.method, r.variant, getattr(r, key), r.extra_length_pct) for r in ranked)
    what = "mean clearance" if measure == "mean" else "minimum clearance (mean over paths)"
    if len(ranked) < 2:
        only = ranked[0].method if ranked else "no method"
        return BudgetVerdict(budget, measure, ranking, math.nan, math.nan, math.nan,
                             f"at +{budget:g} % length only {only} fits the budget")  # fmt: skip
    first, second = ranked[0], ranked[1]
    n = len({r.pair for r in records})
    index = _index(records)
    a = _per_pair(index, first.variant, first.smooth, n, key)
    b = _per_pair(index, second.variant, second.smooth, n, key)
    ok = np.isfinite(a) & np.isfinite(b)
    d, lo, hi = paired_bootstrap(a[ok], b[ok], resamples=cfg.bootstrap, seed=cfg.seed)
    interval = f"95 % interval {lo:+.4f}..{hi:+.4f} m"
    if abs(d) < _PRACTICAL_M:
        call = f"a tie in practice (under 1 mm; {interval})"
    elif lo > 0.0:
        call = f"a lead ({interval})"
    else:
        call = f"a tie ({interval} covers 0)"
    pick, room, room_lo, room_hi = _headroom(cfg, candidates, a, budget, measure)
    words = (f"at +{budget:g} % length, {first.method} ({first.label}, "
             f"{first.extra_length_pct:+.1f} %) keeps the most {what}, {getattr(first, key):.3f} m; "
             f"next {second.method} ({second.label}, {second.extra_length_pct:+.1f} %) "
             f"{getattr(second, key):.3f} m: {d:+.4f} m, {call}")  # fmt: skip
    return BudgetVerdict(budget, measure, ranking, d, lo, hi, words, pick, room, room_lo, room_hi)


def _shipped_words(
    cfg: ParetoConfig, summary: Sequence[VariantSummary], records: Sequence[ParetoRecord]
) -> tuple[str, ...]:
    """Each Nav2 default against the best path-penalty variant no longer than it."""
    out = []
    n = len({r.pair for r in records})
    index = _index(records)
    for s in summary:
        if not s.shipped or s.smooth != "none":
            continue
        peers = [r for r in summary if r.family == "path" and r.smooth == "none"
                 and r.extra_length_pct <= s.extra_length_pct + 1e-12]  # fmt: skip
        if not peers:
            out.append(f"{s.shipped}: {s.extra_length_pct:+.1f} % length, mean clearance "
                       f"{s.mean_clearance_m:.3f} m (no path-penalty variant is as short)")  # fmt: skip
            continue
        peer = max(peers, key=lambda r: r.mean_clearance_m)
        a = _per_pair(index, peer.variant, "none", n, "mean_clearance_m")
        b = _per_pair(index, s.variant, "none", n, "mean_clearance_m")
        ok = np.isfinite(a) & np.isfinite(b)
        d, lo, hi = paired_bootstrap(a[ok], b[ok], resamples=cfg.bootstrap, seed=cfg.seed)
        out.append(f"{s.shipped}: {s.extra_length_pct:+.1f} % length, mean clearance "
                   f"{s.mean_clearance_m:.3f} m; the path penalty at {peer.label} "
                   f"({peer.extra_length_pct:+.1f} %) keeps {d:+.3f} m more "
                   f"(95 % interval {lo:+.3f}..{hi:+.3f} m)")  # fmt: skip
    return tuple(out)


def _closed_loop(
    nav: NavigationMap,
    cfg: ParetoConfig,
    summary: Sequence[VariantSummary],
    pairs: Sequence[PlanningPair],
    paths: dict[tuple[int, SmoothMode, int], NDArray[np.float64]],
    progress: ProgressCallback | None,
    done: int,
    total: int,
) -> tuple[ClosedLoopRow, ...]:
    if cfg.closed_loop_pairs == 0 or not cfg.controllers:
        return ()
    chosen = leaders(summary, 5.0 if 5.0 in cfg.budgets_pct else max(cfg.budgets_pct), "mean")
    index = {v.name: i for i, v in enumerate(cfg.variants)}
    controllers = {c: make_controller(c, world=nav) for c in cfg.controllers}
    runs: dict[tuple[str, str], list[SimResult]] = {}
    for k, pair in enumerate(pairs[: cfg.closed_loop_pairs]):
        for lead in chosen:
            path = paths.get((index[lead.variant], lead.smooth, pair.index))
            if path is None:
                continue
            dx, dy = path[min(2, len(path) - 1)] - path[0]
            start = RobotState(x_m=path[0, 0], y_m=path[0, 1], yaw_rad=math.atan2(dy, dx))
            # Long paths get the time they need (6 s per metre, 0.17 m/s on average),
            # so that a run ends by reaching, colliding or sticking, not by the budget.
            length_m = float(np.hypot(*np.diff(path, axis=0).T).sum()) if len(path) > 1 else 0.0
            sim = replace(cfg.sim, max_time_s=max(cfg.sim.max_time_s, 6.0 * length_m))
            for name, controller in controllers.items():
                try:
                    run = simulate(nav, path, controller, start, params=sim)
                except CellBlockedError:
                    continue
                runs.setdefault((lead.method, name), []).append(run)
        if progress is not None:
            progress(done + k + 1, total)
    rows = []
    for lead in chosen:
        for name in cfg.controllers:
            done_runs = runs.get((lead.method, name), [])
            if not done_runs:
                continue
            rows.append(ClosedLoopRow(
                method=lead.method, variant=lead.variant, controller=name, runs=len(done_runs),
                reached=sum(r.outcome.value == "reached" for r in done_runs),
                contacts=sum(r.contacts for r in done_runs),
                time_s=float(np.mean([r.time_s for r in done_runs])),
                cross_track_mean_m=float(np.mean([r.cross_track_mean_m for r in done_runs])),
                cross_track_max_m=float(np.max([r.cross_track_max_m for r in done_runs])),
                min_margin_m=float(np.min([r.min_margin_m for r in done_runs])),
            ))  # fmt: skip
    return tuple(rows)
