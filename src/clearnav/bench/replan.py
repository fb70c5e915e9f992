"""Replanning stability: path flips as a robot moves, with and without hysteresis.

On one map, seeded start/goal pairs where the robot fits; for each pair a robot
walks its path, replanning at every tick (:class:`~clearnav.planning.replan.PathKeeper`
on the configured planner), while the world moves under it:

- it advances ``advance_m`` along the path it follows, then lands up to
  ``jitter_m`` off it (tracking error: a random passable cell within that radius);
- every ``obstacle_every`` ticks an obstacle (a ``obstacle_m`` square, a person or
  a cart) appears at the next of a seeded list of places drawn 0.5-1.5 m from
  the pair's first path (beside it, mostly: it changes what the cells near the
  route cost more often than it blocks the way), and the previous one goes (:meth:`GridPlanner.mark_cells`); one
  that would cover the robot's or the goal's cell is skipped. While an obstacle
  closes the only way, the robot waits where it is.

The random draws depend on the pair and the tick only, so every hysteresis
setting meets the same obstacles at the same ticks. Reported per setting:
replacements and flips (replacements farther than ``flip_distance`` from the old
route) per pair, and of those the optional ones (taken only because the new
plan was cheaper: the flips hysteresis can avoid; the others are forced, the
path broke), the mean Hausdorff distance between successive paths, the
distance travelled, the goals reached, and a count of kept paths that were
illegal on the map of their tick (always 0: :class:`PathKeeper` never keeps one;
checked on every decision).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from clearnav import _validate
from clearnav._progress import ProgressCallback
from clearnav.bench.pairs import PlanningPair, passable_known_free, sample_pairs
from clearnav.errors import ClearnavError, ParameterError
from clearnav.grid.navmap import NavigationMap
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.planning import GridPlanner, PenaltyParams, SearchParams
from clearnav.planning.replan import PathKeeper, ReplanParams

__all__ = ["ReplanBenchConfig", "ReplanReport", "ReplanSummary", "run_replan_bench"]

HYSTERESES = (0.0, 0.02, 0.05, 0.1)


@dataclass(frozen=True, kw_only=True)
class ReplanBenchConfig:
    """What ``bench replan`` runs (defaults: the command's)."""

    pairs: int = 20
    seed: int = 33
    min_distance_m: float = 3.0
    hystereses: tuple[float, ...] = HYSTERESES
    advance_m: float = 0.25
    jitter_m: float = 0.1
    obstacle_every: int = 4
    obstacle_m: float = 0.3
    obstacle_near_m: float = 0.5
    obstacle_far_m: float = 1.5
    max_ticks: int = 400
    search: SearchParams = field(default_factory=SearchParams)
    penalty: PenaltyParams = field(default_factory=PenaltyParams)
    replan: ReplanParams = field(default_factory=ReplanParams)

    def __post_init__(self) -> None:
        _validate.positive_int("pairs", self.pairs)
        _validate.count("seed", self.seed, minimum=0)
        _validate.positive_int("obstacle_every", self.obstacle_every)
        _validate.positive_int("max_ticks", self.max_ticks)
        for name in ("min_distance_m", "jitter_m", "obstacle_m", "obstacle_near_m"):
            _validate.non_negative(name, getattr(self, name))
        if not self.obstacle_far_m >= self.obstacle_near_m:
            raise ParameterError(
                f"obstacle_far_m must be >= obstacle_near_m ({self.obstacle_near_m:g}), got "
                f"{self.obstacle_far_m!r}"
            )
        if not (math.isfinite(self.advance_m) and self.advance_m > 0.0):
            raise ParameterError(f"advance_m must be > 0, got {self.advance_m!r}")
        if not self.hystereses:
            raise ParameterError("hystereses must list at least one value")
        for h in self.hystereses:
            ReplanParams(replan_hysteresis=h)


@dataclass(frozen=True)
class ReplanSummary:
    """One hysteresis setting over every pair (means per pair unless said)."""

    hysteresis: float
    pairs: int
    reached: int
    replans: float
    replacements: float
    flips: float
    optional_flips: float
    mean_distance_m: float
    travelled_m: float
    invalid_kept: int


@dataclass(frozen=True)
class ReplanReport:
    """Everything one ``bench replan`` run measured on one map."""

    map_name: str
    config: ReplanBenchConfig
    pairs: tuple[PlanningPair, ...]
    summary: tuple[ReplanSummary, ...]

    @property
    def flip_reduction(self) -> float:
        """Flips per pair without hysteresis over those at the largest setting (inf: none left)."""
        by = {s.hysteresis: s for s in self.summary}
        if 0.0 not in by or len(by) < 2:
            return math.nan
        top = by[max(by)]
        return math.inf if top.flips == 0 else by[0.0].flips / top.flips


def _square(cell: tuple[int, int], side: int, shape: tuple[int, int]) -> NDArray[np.int64]:
    h, w = shape
    x0, y0 = cell[0] - side // 2, cell[1] - side // 2
    xs, ys = np.meshgrid(np.arange(x0, x0 + side), np.arange(y0, y0 + side))
    cells = np.column_stack([xs.ravel(), ys.ravel()]).astype(np.int64)
    keep = (cells[:, 0] >= 0) & (cells[:, 0] < w) & (cells[:, 1] >= 0) & (cells[:, 1] < h)
    return cells[keep]


def _with_obstacle(grid: OccupancyGrid, cells: NDArray[np.int64] | None) -> OccupancyGrid:
    """``grid`` with ``cells`` occupied (the map's own obstacles kept)."""
    occupied = np.array(grid.occupied)
    if cells is not None:
        occupied[cells[:, 1], cells[:, 0]] = True
    return replace(grid, occupied=occupied)


def _places(
    nav: NavigationMap, path: NDArray[np.int64], rng: np.random.Generator, count: int,
    near_m: tuple[float, float],
) -> list[tuple[int, int]]:  # fmt: skip
    """Obstacle places: known-free cells ``near_m`` (min, max) metres from a cell of the first path.

    Beside the route rather than on it, mostly: they change what nearby cells
    cost (the choice hysteresis is about) more often than they block the way.
    """
    free = passable_known_free(nav)
    res = nav.grid.resolution_m
    out = []
    for _ in range(count):
        x, y = path[int(rng.integers(0, path.shape[0]))]
        r = rng.uniform(*near_m) / res
        a = rng.uniform(0.0, 2.0 * math.pi)
        cx = min(max(round(int(x) + r * math.cos(a)), 0), nav.grid.width - 1)
        cy = min(max(round(int(y) + r * math.sin(a)), 0), nav.grid.height - 1)
        if free[cy, cx]:
            out.append((cx, cy))
    return out


@dataclass(frozen=True)
class _Run:
    """One robot's walk: its keeper holds the replans, replacements, flips and distances."""

    reached: bool
    keeper: PathKeeper | None  # None: the pair had no path to begin with
    travelled_m: float
    invalid_kept: int


def _walk(
    nav: NavigationMap, cfg: ReplanBenchConfig, pair: PlanningPair, hysteresis: float
) -> _Run:
    """One robot run from the pair's start, replanning every tick."""
    planner = GridPlanner.from_params(nav, cfg.search, cfg.penalty)
    keeper = PathKeeper(planner, replace(cfg.replan, replan_hysteresis=hysteresis))
    res = nav.grid.resolution_m
    rng = np.random.default_rng([cfg.seed, pair.index])
    first = planner.plan(pair.start, pair.goal)
    if not first.found:
        return _Run(False, None, 0.0, 0)
    places = _places(nav, first.path_cells, rng, cfg.max_ticks // cfg.obstacle_every + 1,
                     (cfg.obstacle_near_m, cfg.obstacle_far_m))  # fmt: skip
    jitter = np.random.default_rng([cfg.seed, pair.index, 1]).random((cfg.max_ticks, 2))
    side = max(1, round(cfg.obstacle_m / res))
    advance = max(1, round(cfg.advance_m / res))
    reach = max(1, round(cfg.jitter_m / res))
    robot = pair.start
    base = nav.grid
    shown: NDArray[np.int64] | None = None
    travelled = 0.0
    bad = 0
    for tick in range(cfg.max_ticks):
        if tick % cfg.obstacle_every == 0 and places:
            place = places[(tick // cfg.obstacle_every) % len(places)]
            cells = _square(place, side, nav.grid.shape)
            planner.update_map(_with_obstacle(base, cells))
            if planner.path_cost([robot]) == 0.0 and planner.path_cost([pair.goal]) == 0.0:
                shown = cells
            else:  # it would cover the robot or the goal: the previous one stays
                planner.update_map(_with_obstacle(base, shown))
        try:
            decision = keeper.update(robot, pair.goal)
        except ClearnavError:
            break
        path = decision.path_cells
        if path.shape[0] == 0:
            continue  # blocked for now (an obstacle closes the way): wait for it to move
        if not math.isfinite(planner.path_cost(path)):
            bad += 1
        step = min(advance, path.shape[0] - 1)
        target = path[step]
        travelled += float(np.sum(np.hypot(*np.diff(path[: step + 1], axis=0).T))) * res
        if step == path.shape[0] - 1:
            robot = (int(target[0]), int(target[1]))
            break
        # Land up to ``reach`` cells off the path, on a cell the robot fits in.
        off = np.rint((jitter[tick] * 2.0 - 1.0) * reach).astype(np.int64)
        landed = (int(target[0] + off[0]), int(target[1] + off[1]))
        robot = landed if planner.path_cost([landed]) == 0.0 else (int(target[0]),
                                                                    int(target[1]))  # fmt: skip
    reached = robot == pair.goal
    return _Run(reached, keeper, travelled, bad)


def run_replan_bench(
    nav: NavigationMap,
    config: ReplanBenchConfig | None = None,
    *,
    map_name: str = "",
    progress: ProgressCallback | None = None,
) -> ReplanReport:
    """Every pair walked under every hysteresis setting of ``config``.

    Parameters
    ----------
    nav : NavigationMap
        The map and robot.
    config : ReplanBenchConfig, optional
        Pairs, settings and the world's motion (default: the command's).
    map_name : str
        For the report.
    progress : callable, optional
        ``progress(done, total)`` after each run of a pair under one setting.

    Returns
    -------
    ReplanReport
        One summary per hysteresis setting, in the config's order.

    Raises
    ------
    NoFreePairError
        The map holds no pair as asked.
    ParameterError
        A bad configuration.
    """
    cfg = ReplanBenchConfig() if config is None else config
    pairs = tuple(sample_pairs(nav, count=cfg.pairs, seed=cfg.seed,
                               min_distance_m=cfg.min_distance_m))  # fmt: skip
    total = len(pairs) * len(cfg.hystereses)
    done = 0
    summary = []
    for h in cfg.hystereses:
        runs = []
        for pair in pairs:
            runs.append(_walk(nav, cfg, pair, h))
            done += 1
            if progress is not None:
                progress(done, total)
        n = max(1, len(runs))
        keepers = [r.keeper for r in runs if r.keeper is not None]
        distances = [d for k in keepers for d in k.distances_m]

        summary.append(ReplanSummary(
            hysteresis=h, pairs=len(runs), reached=sum(r.reached for r in runs),
            replans=sum(k.replans for k in keepers) / n,
            replacements=sum(k.replacements for k in keepers) / n,
            flips=sum(k.flips for k in keepers) / n,
            optional_flips=sum(k.optional_flips for k in keepers) / n,
            mean_distance_m=float(np.mean(distances)) if distances else 0.0,
            travelled_m=sum(r.travelled_m for r in runs) / n,
            invalid_kept=sum(r.invalid_kept for r in runs),
        ))  # fmt: skip
    return ReplanReport(map_name, cfg, pairs, tuple(summary))


def summary_rows(report: ReplanReport) -> list[dict[str, float | int]]:
    """The summary as JSON rows."""
    return [
        {"hysteresis": s.hysteresis, "pairs": s.pairs, "reached": s.reached,
         "replans_per_pair": s.replans, "replacements_per_pair": s.replacements,
         "flips_per_pair": s.flips, "optional_flips_per_pair": s.optional_flips,
         "mean_path_distance_m": s.mean_distance_m,
         "travelled_m": s.travelled_m, "invalid_kept": s.invalid_kept}
        for s in report.summary
    ]  # fmt: skip


def check_hystereses(values: Sequence[float]) -> tuple[float, ...]:
    """Validated hysteresis values for the command line."""
    out = []
    for v in values:
        ReplanParams(replan_hysteresis=v)
        out.append(float(v))
    if not out:
        raise ParameterError("--hysteresis must list at least one value")
    return tuple(out)
