"""``clearnav plan``: one planning query on a map file or a built-in scenario.

The flag names and the JSON keys are a contract that scripts depend on.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from clearnav.cli._common import EXIT_NO_PATH, EXIT_OK, UsageError, print_json
from clearnav.grid.clearance import (
    METRICS,
    ClearanceMap,
    Metric,
    clearance_map,
    d_min_from_radius,
)
from clearnav.grid.occupancy import UNKNOWN_POLICIES, OccupancyGrid, UnknownPolicy
from clearnav.maps import load_map
from clearnav.planning import (
    HEURISTICS,
    PENALTY_MODES,
    PLANNERS,
    PlanResult,
    path_metrics,
    seed_clearance_astar,
    seed_clearance_map,
    warm_up,
)

DEFAULT_LAMBDA = 8.0  # the paper's recommended λ


def add_planner_options(p: argparse.ArgumentParser) -> None:
    """Planner flags shared by ``plan`` and the commands that plan (simulate, bench)."""
    p.add_argument("--planner", choices=sorted(PLANNERS), default="clearance-astar")
    p.add_argument(
        "--lambda",
        dest="weight",
        type=float,
        default=None,
        metavar="L",
        help=f"Clearance A* penalty weight λ (default {DEFAULT_LAMBDA:g})",
    )
    group = p.add_mutually_exclusive_group()
    group.add_argument(
        "--d-min",
        dest="d_min",
        type=float,
        default=None,
        metavar="CELLS",
        help="minimum clearance in cells: closer cells are impassable (default 0)",
    )
    group.add_argument(
        "--robot-radius",
        dest="robot_radius",
        type=float,
        default=None,
        metavar="M",
        help="robot radius in metres; sets d-min = radius / resolution",
    )
    p.add_argument("--penalty", choices=PENALTY_MODES, default=None)
    p.add_argument("--clearance", choices=METRICS, default=None, help="distance metric")
    p.add_argument("--border-obstacle", action="store_true", help="treat the map edge as a wall")
    p.add_argument("--connectivity", type=int, choices=(4, 8), default=8)
    p.add_argument("--corner-cutting", action="store_true", help="allow diagonals past corners")
    p.add_argument("--heuristic", choices=HEURISTICS, default=None)
    p.add_argument("--unknown", choices=UNKNOWN_POLICIES, default=None)
    p.add_argument("--max-expansions", type=int, default=None, metavar="N")
    p.add_argument(
        "--compat",
        choices=("seed",),
        default=None,
        help="reproduce the paper's planner bit for bit (Manhattan clearance, f-only penalty)",
    )


def register(sub: Any) -> None:
    p = sub.add_parser(
        "plan",
        help="plan a path on a map",
        description="Plan one path. MAP is a map_server YAML, a MovingAI .map, an image, "
        "a .npy bool array or scenario:NAME.",
    )
    p.add_argument("map", metavar="MAP")
    p.add_argument("--start", nargs=2, type=float, required=True, metavar=("X", "Y"))
    p.add_argument("--goal", nargs=2, type=float, required=True, metavar=("X", "Y"))
    p.add_argument("--world", action="store_true", help="X Y are metres in the map frame")
    add_planner_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", type=Path, default=None, metavar="FILE.png")
    p.set_defaults(run=run)


@dataclass(frozen=True)
class PlanOutcome:
    """A query's result with the clearance map used to judge it."""

    grid: OccupancyGrid
    start: tuple[int, int]
    goal: tuple[int, int]
    result: PlanResult
    clearance: ClearanceMap
    clearance_ms: float
    weight: float | None
    d_min: float


def to_cell(grid: OccupancyGrid, xy: list[float], world: bool, name: str) -> tuple[int, int]:
    """A --start/--goal pair as a cell; metres when ``world``."""
    x, y = xy
    if world:
        return grid.world_to_cell(x, y)
    if not all(math.isfinite(v) and v == int(v) for v in (x, y)):
        raise UsageError(f"--{name} {x:g} {y:g}: cells must be integers (or pass --world)")
    return (int(x), int(y))


def plan_from_args(args: argparse.Namespace, grid: OccupancyGrid) -> PlanOutcome:
    """Run the query the planner flags describe; validation errors propagate."""
    start = to_cell(grid, args.start, args.world, "start")
    goal = to_cell(grid, args.goal, args.world, "goal")
    clearance_planner = args.planner == "clearance-astar"
    if not clearance_planner:
        for flag, value in (
            ("--lambda", args.weight),
            ("--d-min", args.d_min),
            ("--robot-radius", args.robot_radius),
            ("--penalty", args.penalty),
        ):
            if value is not None:
                raise UsageError(
                    f"{flag} applies to --planner clearance-astar only "
                    f"(use it with --lambda 0 for plain A* with a clearance limit)"
                )
    d_min = 0.0
    if args.d_min is not None:
        d_min = args.d_min
    elif args.robot_radius is not None:
        d_min = d_min_from_radius(args.robot_radius, grid.resolution_m)
    weight = (DEFAULT_LAMBDA if args.weight is None else args.weight) if clearance_planner else None

    if args.compat == "seed":
        return _plan_seed(args, grid, start, goal, weight, d_min)

    unknown: UnknownPolicy = args.unknown or "obstacle"
    metric: Metric = args.clearance or "euclidean"
    warm_up()
    t0 = time.perf_counter()
    cmap = clearance_map(
        grid, metric=metric, unknown=unknown, border_is_obstacle=args.border_obstacle
    )
    clearance_ms = (time.perf_counter() - t0) * 1e3
    common: dict[str, Any] = {
        "connectivity": args.connectivity,
        "corner_cutting": args.corner_cutting,
        "unknown": unknown,
        "max_expansions": args.max_expansions,
    }
    if args.planner not in ("dijkstra", "bfs"):
        common["heuristic"] = args.heuristic
    elif args.heuristic is not None:
        raise UsageError(f"--heuristic does not apply to --planner {args.planner}")
    if clearance_planner:
        result = PLANNERS[args.planner](
            grid,
            start,
            goal,
            weight=weight,
            min_clearance=d_min,
            penalty=args.penalty or "path",
            clearance=cmap,
            **common,
        )
    else:
        result = PLANNERS[args.planner](grid, start, goal, **common)
    return PlanOutcome(grid, start, goal, result, cmap, clearance_ms, weight, d_min)


def _plan_seed(
    args: argparse.Namespace,
    grid: OccupancyGrid,
    start: tuple[int, int],
    goal: tuple[int, int],
    weight: float | None,
    d_min: float,
) -> PlanOutcome:
    if args.planner not in ("astar", "clearance-astar"):
        raise UsageError("--compat seed reproduces astar and clearance-astar only")
    conflicts = {
        "--penalty": args.penalty not in (None, "priority"),
        "--clearance": args.clearance not in (None, "manhattan"),
        "--unknown": args.unknown not in (None, "free"),
        "--connectivity": args.connectivity != 8,
        "--corner-cutting": args.corner_cutting,
        "--heuristic": args.heuristic not in (None, "euclidean"),
        "--border-obstacle": args.border_obstacle,
    }
    bad = [flag for flag, clash in conflicts.items() if clash]
    if bad:
        raise UsageError(
            f"--compat seed fixes the paper's semantics; it cannot be combined with {', '.join(bad)}"
        )
    warm_up()
    t0 = time.perf_counter()
    cmap = seed_clearance_map(grid)
    clearance_ms = (time.perf_counter() - t0) * 1e3
    result = seed_clearance_astar(
        grid,
        start,
        goal,
        weight=weight or 0.0,
        min_clearance=d_min,
        clearance=cmap,
        max_expansions=args.max_expansions,
    )
    return PlanOutcome(grid, start, goal, result, cmap, clearance_ms, weight, d_min)


def outcome_json(o: PlanOutcome) -> dict[str, Any]:
    r = o.result
    m = path_metrics(r.path_cells, o.clearance)
    res = o.grid.resolution_m
    return {
        "status": r.status.value,
        "planner": r.planner,
        "lambda": o.weight,
        "d_min": o.d_min,
        "start": list(o.start),
        "goal": list(o.goal),
        "path": r.path_cells.tolist(),
        "path_world": [[round(x, 6), round(y, 6)] for x, y in r.path_world_m.tolist()],
        "length": r.length_cells,
        "length_m": r.length_m,
        "cost": r.cost,
        "optimal": r.optimal,
        "expansions": r.expansions,
        "time_ms": r.time_ms,
        "clearance_ms": o.clearance_ms,
        "clearance_metric": o.clearance.metric,
        "min_clearance": m.min_clearance,
        "mean_clearance": m.mean_clearance,
        "min_clearance_m": m.min_clearance * res,
        "mean_clearance_m": m.mean_clearance * res,
        "map": {
            "name": o.grid.name,
            "width": o.grid.width,
            "height": o.grid.height,
            "resolution_m": res,
            "origin_m": [o.grid.origin_x_m, o.grid.origin_y_m],
        },
    }


def outcome_text(o: PlanOutcome) -> str:
    r = o.result
    m = path_metrics(r.path_cells, o.clearance)
    lam = "" if o.weight is None else f" λ={o.weight:g}"
    lines = [
        f"{r.planner}{lam} on {o.grid.name or 'map'} ({o.grid.width}x{o.grid.height}, "
        f"{o.grid.resolution_m:g} m/cell): {r.status.value}",
        f"  start {o.start} -> goal {o.goal}",
    ]
    if r.found:
        lines += [
            f"  length {r.length_cells:.2f} cells = {r.length_m:.2f} m, cost {r.cost:.2f}, "
            f"{len(r.path_cells)} cells",
            f"  clearance ({o.clearance.metric}) min {m.min_clearance:.2f} mean "
            f"{m.mean_clearance:.2f} cells, safe (>= 3 cells) {100 * m.safe_fraction:.1f}%",
        ]
    lines.append(
        f"  {r.expansions} expansions, search {r.time_ms:.3f} ms, "
        f"distance map {o.clearance_ms:.3f} ms"
    )
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    grid = load_map(args.map)
    if args.plot is not None and not args.plot.parent.is_dir():
        raise UsageError(f"--plot folder {str(args.plot.parent)!r} does not exist")
    outcome = plan_from_args(args, grid)
    if args.json:
        print_json(outcome_json(outcome))
    else:
        print(outcome_text(outcome))
    if args.plot is not None:
        from clearnav.viz import plot_plan

        label = outcome.result.planner + (
            "" if outcome.weight is None else f" λ={outcome.weight:g}"
        )
        plot_plan(
            grid,
            outcome.clearance,
            {label: outcome.result},
            args.plot,
            start_cell=outcome.start,
            goal_cell=outcome.goal,
        )
    return EXIT_OK if outcome.result.found else EXIT_NO_PATH
