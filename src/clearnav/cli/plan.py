"""``clearnav plan``: one planning query on a map file or a built-in scenario.

The flag names and the JSON keys are a contract that scripts depend on.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from clearnav._memory import check_memory, plan_estimate
from clearnav._progress import ProgressCallback, Stages
from clearnav.cli._common import (
    EXIT_NO_PATH,
    EXIT_OK,
    UsageError,
    add_map_flags,
    add_memory_flags,
    add_quiet_flag,
    add_zone_flags,
    load_map_of,
    memory_policy,
    output_file,
    plan_stages,
    print_json,
    stage_callback,
    zones_json,
    zones_of,
    zones_text,
)
from clearnav.cli._flags import (
    add_params_file,
    add_schema_flags,
    explicit,
    given_value,
    mark_parser,
    resolve,
)
from clearnav.errors import InsufficientClearanceError, RequestError
from clearnav.grid.navmap import ClearanceParams, NavigationMap, navigation_map
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.grid.passages import DEFAULT_WIDTH_FACTOR, PathBottlenecks, plan_bottlenecks
from clearnav.grid.zones import Zones
from clearnav.params import specs
from clearnav.planning import (
    PAPER_SAFE_CELLS,
    PLANNERS,
    Escape,
    EscapeParams,
    InflationFit,
    MetricsParams,
    PathMetrics,
    PenaltyParams,
    PlanResult,
    SearchParams,
    escape_cell,
    fit_inflation,
    path_metrics,
    plan,
    warm_up,
)
from clearnav.planning.cache import PlannerCache
from clearnav.planning.search import CancelEvent
from clearnav.planning.smoothing import (
    PathShape,
    SmoothedPath,
    SmoothingParams,
    seeks_clearance,
    smooth_path,
)
from clearnav.robot.params import DiffDriveLimits, RobotParams

# The parameter objects a planning command reads, in the order of its --help.
PLAN_PARAMS: tuple[type, ...] = (SearchParams, PenaltyParams, ClearanceParams, RobotParams)


# The base's limits matter to the simulator only, not to a planning command.
LIMIT_NAMES = tuple(s.public for s in specs(DiffDriveLimits))


def add_planner_options(p: argparse.ArgumentParser, *, robot: bool = True) -> None:
    """Planner flags shared by ``plan`` and the commands that plan (simulate, bench)."""
    add_schema_flags(p, (SearchParams,), title="search")
    add_schema_flags(p, (PenaltyParams,), title="clearance penalty (clearance-astar)")
    add_schema_flags(p, (ClearanceParams,), title="clearance model")
    if robot:
        add_schema_flags(p, (RobotParams,), title="robot", skip=LIMIT_NAMES)
    add_schema_flags(p, (SmoothingParams,), title="smoothing")
    add_schema_flags(p, (MetricsParams,), title="path metrics")


def register(sub: Any) -> None:
    p = sub.add_parser(
        "plan",
        help="plan a path on a map",
        description="Plan one path. MAP is a map_server YAML, a MovingAI .map, an image, "
        "a .npy bool array or scenario:NAME (clearnav scenarios lists them). Row 0 of a YAML "
        "map or an image is the top of the map (the highest y); row 0 of a .npy or a MovingAI "
        ".map is y = 0. Every planner keeps the robot's whole disc "
        "(--robot-radius, measured to obstacle edges) clear of obstacles; --d-min CELLS "
        "instead sets the paper's literal floor on the centre-to-centre clearance.",
    )
    p.add_argument("map", metavar="MAP", help="map file or scenario:NAME (formats above)")
    p.add_argument("--start", nargs=2, type=float, required=True, metavar=("X", "Y"),
                   help="start: a cell (column, row; integers) or, with --world, metres")  # fmt: skip
    p.add_argument("--goal", nargs=2, type=float, required=True, metavar=("X", "Y"),
                   help="goal: a cell, or metres with --world")  # fmt: skip
    p.add_argument("--world", action="store_true", help="X Y are metres in the map frame")
    add_map_flags(p)
    add_planner_options(p)
    add_schema_flags(p, (EscapeParams,), title="start and goal escape")
    add_zone_flags(p)
    add_params_file(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", type=Path, default=None, metavar="FILE.png",
                   help="write a figure of the map, its clearance and the path")  # fmt: skip
    # The medial axis costs more than the search on a large map the first time (0.25 s on
    # a 1169 x 1026 SLAM map, against 0.19 s for its distance maps and A*): a script
    # running many one-shot plans may skip it.
    p.add_argument("--no-bottlenecks", dest="bottlenecks", action="store_false",
                   help="skip the report of the narrow passages the path goes through (the "
                   "medial axis of the map; JSON bottlenecks: null)")  # fmt: skip
    add_memory_flags(p)
    add_quiet_flag(p)
    mark_parser(p)
    p.set_defaults(run=run)


@dataclass(frozen=True)
class PlanConfig:
    """The parameter objects of one planning command."""

    search: SearchParams
    penalty: PenaltyParams
    clearance: ClearanceParams
    robot: RobotParams
    metrics: MetricsParams = field(default_factory=MetricsParams)
    smoothing: SmoothingParams = field(default_factory=SmoothingParams)
    escape: EscapeParams = field(default_factory=EscapeParams)


@dataclass(frozen=True)
class PlanOutcome:
    """A query's result with the navigation map used to plan and judge it."""

    nav: NavigationMap
    config: PlanConfig
    start: tuple[int, int]
    goal: tuple[int, int]
    result: PlanResult
    resolution_source: str = ""
    smoothed: SmoothedPath | None = None
    # The endpoints that were moved out of the floor, by name ("start", "goal"); the
    # cells above (``start``, ``goal``) are the ones planned between.
    escapes: dict[str, Escape] = field(default_factory=dict)
    # The passages the found path goes through and its tightest point (None: no path).
    bottlenecks: PathBottlenecks | None = None
    # The Nav2 inflation parameters closest to a --penalty band (None for other costs).
    nav2_fit: InflationFit | None = None

    @property
    def grid(self) -> OccupancyGrid:
        """The map planned on."""
        return self.nav.grid

    @property
    def weight(self) -> float | None:
        """λ when the planner has a penalty that reads it (not inflation), else None."""
        p = self.penalty
        return None if p is None or p.penalty == "inflation" else p.weight

    @property
    def penalty_label(self) -> str:
        """After the planner's name: " λ=8", " inflation (Nav2 cost ×2)" or nothing."""
        p = self.penalty
        if p is not None and p.penalty == "inflation":
            return f" inflation (Nav2 cost ×{p.cost_travel_multiplier:g})"
        if p is not None and p.penalty == "band":
            return f" λ={p.weight:g} band below {p.preferred_clearance:g} m"
        if p is not None and p.penalty == "centre":
            return f" λ={p.weight:g} centred"
        if p is not None and p.penalty == "voronoi":
            return (
                f" λ={p.weight:g} Voronoi field (α {p.voronoi_alpha:g} m, d_max "
                f"{p.preferred_clearance:g} m)"
            )
        return "" if self.weight is None else f" λ={self.weight:g}"

    @property
    def penalty(self) -> PenaltyParams | None:
        """The penalty when the planner has one, else None."""
        return self.config.penalty if PLANNERS[self.config.search.planner].penalty else None


def to_cell(grid: OccupancyGrid, xy: list[float], world: bool, name: str) -> tuple[int, int]:
    """A --start/--goal pair as a cell; metres when ``world``."""
    x, y = xy
    if not all(math.isfinite(v) for v in (x, y)):
        raise UsageError(f"--{name} {x:g} {y:g}: coordinates must be finite numbers")
    if world:
        return grid.world_to_cell(x, y)
    if not all(math.isfinite(v) and v == int(v) for v in (x, y)):
        raise UsageError(f"--{name} {x:g} {y:g}: cells must be integers (or pass --world)")
    return (int(x), int(y))


# What --compat seed fixes, as (public name, the only value it allows).
_SEED_FIXED = {"penalty": "priority", "clearance": "manhattan", "unknown": "free",
               "border": "open", "connectivity": 8, "corner_cutting": False,
               "heuristic": "euclidean"}  # fmt: skip


# The flags only --penalty inflation reads; only band; band and centre.
_INFLATION = ("inflation_radius", "cost_scaling_factor", "cost_travel_multiplier")
_BAND = ("preferred_clearance",)
_VORONOI = ("voronoi_alpha",)
_SHAPED = ("penalty_exponent",)
# The flags only --smooth elastic reads.
_ELASTIC = tuple(s.public for s in specs(SmoothingParams) if s.public != "smooth")


def plan_config(args: argparse.Namespace) -> PlanConfig:
    """The parameter objects from the flags and the --params file; refuses flags that do not apply."""
    search = resolve(args, SearchParams)
    info = PLANNERS[search.planner]
    given = explicit(args)
    if not info.penalty:
        stray = [f"--{n.replace('_', '-')}" for n in ("lambda", "penalty", *_INFLATION, *_BAND,
                                                      *_SHAPED, *_VORONOI) if n in given]  # fmt: skip
        if stray:
            raise UsageError(
                f"{', '.join(stray)} applies to --planner clearance-astar only (every planner "
                "keeps the robot's clearance floor; --lambda 0 gives plain A* costs)"
            )
    elif given_value(args, "penalty") == "inflation":
        if "lambda" in given:
            raise UsageError(
                "--lambda does not apply to --penalty inflation (its weight is "
                "--cost-travel-multiplier)"
            )
    else:
        stray = [f"--{n.replace('_', '-')}" for n in _INFLATION if n in given]
        if stray:
            raise UsageError(f"{', '.join(stray)} applies to --penalty inflation only")
    if info.penalty:
        mode = given_value(args, "penalty") if "penalty" in given else None
        mode = mode or resolve(args, PenaltyParams).penalty
        stray = [f"--{n.replace('_', '-')}" for n in _BAND
                 if n in given and mode not in ("band", "voronoi")]  # fmt: skip
        stray += [f"--{n.replace('_', '-')}" for n in _VORONOI
                  if n in given and mode != "voronoi"]  # fmt: skip
        stray += [f"--{n.replace('_', '-')}" for n in _SHAPED
                  if n in given and mode not in ("band", "centre")]  # fmt: skip
        if stray:
            raise UsageError(f"{', '.join(stray)} applies to --penalty band (and "
                             "--penalty-exponent to centre too, --preferred-clearance to "
                             "voronoi, --voronoi-alpha to voronoi alone) only")  # fmt: skip
    if not info.heuristic and "heuristic" in given:
        raise UsageError(f"--heuristic does not apply to --planner {search.planner}")
    if search.compat == "seed":
        if search.planner not in ("astar", "clearance-astar"):
            raise UsageError("--compat seed reproduces astar and clearance-astar only")
        bad = [f"--{n.replace('_', '-')}" for n, fixed in _SEED_FIXED.items()
               if n in given and given_value(args, n) != fixed]  # fmt: skip
        if "safe_margin" in given:
            bad.append("--safe-margin (Safe% is the paper's, >= 3 cells between centres)")
        if bad:
            raise UsageError(
                "--compat seed fixes the paper's semantics; it cannot be combined with "
                f"{', '.join(bad)}"
            )
        # The paper's planner: d_min 0 (its class default, as its benchmark ran) unless a
        # floor is asked for; a robot radius becomes the paper's radius / resolution.
        floor = {} if given & {"d_min", "robot_radius"} else {"d_min": 0.0}
        clearance = resolve(args, ClearanceParams, clearance="manhattan", unknown="free",
                            border="open", **floor)  # fmt: skip
        penalty = resolve(args, PenaltyParams, penalty="priority")
    else:
        clearance = resolve(args, ClearanceParams)
        penalty = resolve(args, PenaltyParams)
    smoothing = resolve(args, SmoothingParams)
    if smoothing.smooth != "elastic":
        stray = [f"--{n.replace('_', '-')}" for n in _ELASTIC if n in given]
        if stray:
            raise UsageError(f"{', '.join(stray)} applies to --smooth elastic only")
    return PlanConfig(search, penalty, clearance, resolve(args, RobotParams),
                      resolve(args, MetricsParams), smoothing,
                      resolve(args, EscapeParams))  # fmt: skip


def build_navmap(
    grid: OccupancyGrid,
    config: PlanConfig,
    progress: ProgressCallback | None = None,
    zones: Zones | None = None,
) -> NavigationMap:
    """The navigation map of a command: its policy, the robot's radius (or the seed's floor),
    and the zones of ``--zones``."""
    clearance = config.clearance
    if config.search.compat == "seed" and clearance.d_min is None:
        # The paper's d_min = radius / resolution, on its centre-to-centre Manhattan map.
        d_min = config.robot.robot_radius_m / grid.resolution_m
        clearance = ClearanceParams(metric=clearance.metric, unknown=clearance.unknown,
                                    border=clearance.border, d_min=d_min)  # fmt: skip
    return navigation_map(grid, clearance, robot_radius_m=config.robot.robot_radius_m,
                          progress=progress, zones=zones)  # fmt: skip


def plan_from_args(
    args: argparse.Namespace,
    grid: OccupancyGrid,
    resolution_source: str = "",
    stages: Stages | None = None,
    cancel: CancelEvent | None = None,
    planners: PlannerCache | None = None,
) -> PlanOutcome:
    """Run the query the planner flags describe; validation errors propagate.

    ``resolution_source`` says where the map's resolution came from (for the output).
    The whole plan's memory is estimated before any map is built (``--max-memory``,
    ``--no-memory-check``); the search draws a progress line on a terminal after a
    second (``--quiet``); ``stages`` continues the command's progress lines (default:
    new ones). ``cancel`` (a ``threading.Event``), set, stops the search with status
    cancelled (the web server's time limit). ``planners`` (a server's
    :class:`~clearnav.planning.cache.PlannerCache`) lends a kept planner, so a
    query to the goal of the one before walks its cost-to-go field.
    """
    config = plan_config(args)
    start = to_cell(grid, args.start, args.world, "start")
    goal = to_cell(grid, args.goal, args.world, "goal")
    warm_up()  # before the maps are built, so their time is not the kernels' loading
    nav: NavigationMap | None = None
    try:
        with memory_policy(args), stages or plan_stages(args) as lines:
            check_memory(plan_estimate(grid.shape, config.search.planner))
            zones = zones_of(args)
            nav = build_navmap(grid, config, stage_callback(lines, "distance maps", "lines"),
                               zones)  # fmt: skip
            escapes = escape_endpoints(nav, config.escape, start, goal)
            start = escapes["start"].cell if "start" in escapes else start
            goal = escapes["goal"].cell if "goal" in escapes else goal
            progress = stage_callback(lines, "search", "expansions")
            if planners is not None and config.search.compat is None:
                result = planners.plan(nav, config.search, config.penalty, start, goal,
                                       progress=progress, cancel=cancel)  # fmt: skip
            else:
                result = plan(nav, start, goal, search=config.search, penalty=config.penalty,
                              progress=progress, cancel=cancel)  # fmt: skip
            smoothed = None
            if result.found and config.smoothing.smooth != "none":
                with lines.waiting(f"smoothing ({config.smoothing.smooth})"):
                    smoothed = smooth_path(result, nav, config.smoothing,
                                           keep_min_clearance=seeks_clearance(config.search, config.penalty))  # fmt: skip
            report = None
            if result.found and getattr(args, "bottlenecks", True):
                with lines.waiting("bottlenecks (medial axis)"):
                    report = plan_bottlenecks(nav, result.path_cells,
                                              max_width_m=bottleneck_width_m(nav))  # fmt: skip
    except RequestError as exc:
        raise UsageError(_refusal(exc, args, nav, config.escape)) from None
    fit = None
    pen = config.penalty
    if PLANNERS[config.search.planner].penalty and pen.penalty == "band":
        fit = fit_inflation(nav, pen)
    return PlanOutcome(nav, config, start, goal, result, resolution_source, smoothed,
                       escapes, report, fit)  # fmt: skip


def bottleneck_width_m(nav: NavigationMap) -> float:
    """The width below which a passage along a plan is reported, metres.

    Two robot widths, as ``clearnav bottlenecks`` reports by default; for a point robot
    (radius 0, or the paper's ``d_min`` floor) two widths of the floor's disc instead.
    """
    radius_m = nav.robot_radius_m
    if radius_m <= 0.0:
        radius_m = nav.min_clearance_cells * nav.grid.resolution_m
    return DEFAULT_WIDTH_FACTOR * 2.0 * radius_m


def escape_endpoints(
    nav: NavigationMap, params: EscapeParams, start: tuple[int, int], goal: tuple[int, int]
) -> dict[str, Escape]:
    """The endpoints ``params`` lets escape that had to move, by name ("start", "goal").

    An endpoint that fits stays (and is not listed); one that cannot escape raises as
    :func:`~clearnav.planning.escape_cell` does (occupied, nothing within the bound).
    """
    out: dict[str, Escape] = {}
    for name, cell, wanted in (("start", start, params.escape_start),
                               ("goal", goal, params.escape_goal)):  # fmt: skip
        if wanted:
            e = escape_cell(nav, cell, params.escape_distance_m, name=name)
            if e.moved:
                out[name] = e
    return out


def _refusal(
    exc: RequestError, args: argparse.Namespace, nav: NavigationMap | None, escape: EscapeParams
) -> str:
    """The message of a refused query, with the flags that would get it through."""
    message = _with_world(str(exc), args) if args.world else str(exc)
    if not isinstance(exc, InsufficientClearanceError) or nav is None:
        return message
    name = "goal" if str(exc).startswith("goal") else "start"
    if "no cell within" in message:  # escape_cell's refusal: it was on
        return f"{message} (--escape-distance M allows a longer move)"
    hints = []
    if not (escape.escape_goal if name == "goal" else escape.escape_start):
        hints.append(f"--escape-{name} moves it to the nearest cell where the robot fits")
    if nav.floor_to == "edges":
        hints.append("--robot-radius 0 --safety-margin 0 plans for a point, --border open "
                     "treats the map edge as open space")  # fmt: skip
    return f"{message}; the robot does not fit there ({'; '.join(hints)})" if hints else message


def _with_world(message: str, args: argparse.Namespace) -> str:
    """Say which metres a cell in ``message`` came from (``--world`` queries)."""
    for name in ("start", "goal"):
        if message.startswith(f"{name} cell"):
            x, y = getattr(args, name)[:2]
            return f"--{name} {x:g} {y:g} (metres, --world): {message}"
    return message


def outcome_metrics(o: PlanOutcome) -> PathMetrics:
    """The path's figures, Safe% by the paper's rule under ``--compat seed``, else in metres."""
    if o.config.search.compat == "seed":
        return path_metrics(o.result, o.nav.clearance, safe_clearance=PAPER_SAFE_CELLS)
    return path_metrics(o.result, o.nav, safe_margin_m=o.config.metrics.safe_margin_m)


def _inflation_json(o: PlanOutcome) -> dict[str, Any]:
    """Nav2's cost-model knobs with --penalty inflation; the band's and its Nav2 fit with band."""
    p = o.penalty
    if p is not None and p.penalty == "band":
        return {"preferred_clearance_m": p.preferred_clearance,
                "penalty_exponent": p.penalty_exponent,
                "nav2_fit": None if o.nav2_fit is None else o.nav2_fit.as_dict()}  # fmt: skip
    if p is not None and p.penalty == "centre":
        return {"penalty_exponent": p.penalty_exponent}
    if p is not None and p.penalty == "voronoi":
        return {"voronoi_alpha_m": p.voronoi_alpha, "voronoi_max_m": p.preferred_clearance}
    if p is None or p.penalty != "inflation":
        return {}
    return {"inflation_radius_m": p.inflation_radius, "cost_scaling_factor":
            p.cost_scaling_factor, "cost_travel_multiplier": p.cost_travel_multiplier}  # fmt: skip


def outcome_json(o: PlanOutcome) -> dict[str, Any]:
    r = o.result
    m = outcome_metrics(o)
    res = o.grid.resolution_m
    return {
        "status": r.status.value,
        "planner": r.planner,
        "lambda": o.weight,
        "penalty": None if o.penalty is None else o.penalty.penalty,
        **_inflation_json(o),
        "d_min": o.nav.min_clearance_cells,
        "d_min_m": o.nav.min_clearance_cells * res,
        "floor_to": o.nav.floor_to,
        "robot_radius_m": o.nav.robot_radius_m,
        "safety_margin_m": o.nav.params.safety_margin_m,
        "border": "obstacle" if o.nav.border_is_obstacle else "open",
        "start": list(o.start),
        "goal": list(o.goal),
        "start_world": list(o.grid.cell_to_world(*o.start)),
        "goal_world": list(o.grid.cell_to_world(*o.goal)),
        "path": r.path_cells.tolist(),
        "path_world": [[round(x, 6), round(y, 6)] for x, y in r.path_world_m.tolist()],
        "length": r.length_cells,
        "length_m": r.length_m,
        "cost": r.cost,
        "optimal": r.optimal,
        "expansions": r.expansions,
        "time_ms": r.time_ms,
        "clearance_ms": o.nav.build_ms,
        "clearance_metric": o.nav.clearance.metric,
        "min_clearance": m.min_clearance,
        "mean_clearance": m.mean_clearance,
        "min_clearance_m": m.min_clearance_m,
        "mean_clearance_m": m.mean_clearance_m,
        "safe_pct": m.safe_pct,
        "safe_rule": m.safe_rule,
        "smooth": o.config.smoothing.smooth,
        **_smoothed_json(o.smoothed),
        "escape": {name: _escape_json(o.grid, e) for name, e in o.escapes.items()},
        "zones": zones_json(o.nav.zones),
        "bottlenecks": None if o.bottlenecks is None else _bottlenecks_json(o),
        "map": {
            "name": o.grid.name,
            "width": o.grid.width,
            "height": o.grid.height,
            "resolution_m": res,
            "resolution_source": o.resolution_source,
            "origin_m": [o.grid.origin_x_m, o.grid.origin_y_m],
        },
    }


def _escape_json(grid: OccupancyGrid, e: Escape) -> dict[str, Any]:
    """A moved endpoint: where it was asked for, where it was planned from, why."""
    return {
        "original": list(e.original),
        "original_world": list(grid.cell_to_world(*e.original)),
        "cell": list(e.cell),
        "world": list(grid.cell_to_world(*e.cell)),
        "moved_m": e.moved_m,
        "reason": e.reason,
    }


def _bottlenecks_json(o: PlanOutcome) -> dict[str, Any]:
    """The passages the path goes through (narrowest first) and its tightest point."""
    b = o.bottlenecks
    assert b is not None  # the caller checks
    crossings = [
        {
            "number": k,
            "cell": list(c.passage.cell),
            "world": list(c.passage.world_m),
            "width_m": c.passage.width_m,
            "fits": c.passage.fits,
            "path_clearance_m": c.path_clearance_m,
            "offset_m": c.offset_m,
            "path_index": c.path_index,
            "path_cell": list(c.path_cell),
        }
        for k, c in enumerate(b.crossings, start=1)
    ]
    return {
        "max_width_m": bottleneck_width_m(o.nav),
        "crossings": crossings,
        "tightest": {
            "path_index": b.tightest_index,
            "cell": list(b.tightest_cell),
            "world": list(b.tightest_world_m),
            "clearance_m": b.tightest_clearance_m,
        },
    }


def _escape_text(o: PlanOutcome) -> list[str]:
    g = o.grid
    return [f"  {name} moved {e.moved_m:.2f} m from {_xy(g, e.original)} to {_xy(g, e.cell)}: "
            f"{e.reason}" for name, e in o.escapes.items()]  # fmt: skip


def _bottlenecks_text(o: PlanOutcome) -> list[str]:
    b = o.bottlenecks
    if b is None:
        return []
    width = bottleneck_width_m(o.nav)
    if not b.crossings:
        lines = [f"  bottlenecks: the path goes through no passage narrower than {width:.2f} m"]
    else:
        lines = [f"  bottlenecks: {len(b.crossings)} passage"
                 f"{'' if len(b.crossings) == 1 else 's'} narrower than {width:.2f} m on the "
                 "path, narrowest first"]  # fmt: skip
    for k, c in enumerate(b.crossings, start=1):
        p = c.passage
        lines.append(
            f"    {k}. width {p.width_m:.2f} m at {_xy(o.grid, p.cell)} (cell {p.cell}, robot "
            f"{'fits' if p.fits else 'does not fit'}): the path keeps {c.path_clearance_m:.3f} m, "
            f"{c.offset_m:.2f} m off its middle"
        )
    lines.append(
        f"  tightest point: {b.tightest_clearance_m:.3f} m to obstacle edges at "
        f"{_xy(o.grid, b.tightest_cell)} (cell {b.tightest_cell})"
    )
    return lines


def _shape_json(s: PathShape) -> dict[str, float]:
    return {
        "length_m": s.length_m,
        "min_clearance_m": s.min_clearance_m,
        "mean_clearance_m": s.mean_clearance_m,
        "max_curvature_per_m": s.max_curvature_per_m,
        "mean_curvature_per_m": s.mean_curvature_per_m,
        "max_heading_change_rad": s.max_heading_change_rad,
        "total_heading_change_rad": s.total_heading_change_rad,
    }


def _smoothed_json(s: SmoothedPath | None) -> dict[str, Any]:
    """The smoothed path and its figures beside the grid path's, measured alike."""
    if s is None:
        return {}
    return {
        "smoothed": {
            "path_world": [[round(x, 6), round(y, 6)] for x, y in s.path_world_m.tolist()],
            **_shape_json(s.shape),
            "corners": s.corners,
            "floor_m": s.floor_m,
            "measured_to": "obstacle edges" if s.floor_to == "edges" else "obstacle centres",
            "sweeps": s.sweeps,
            "curvature_limit_met": s.curvature_limit_met,
            "time_ms": s.time_ms,
            "note": s.note,
            "grid": _shape_json(s.grid_shape),
        }
    }


def _smoothed_text(s: SmoothedPath) -> list[str]:
    a, g = s.shape, s.grid_shape
    limit = {None: "", True: "; turning limit met", False: "; turning limit NOT met where the "
             "floor allows no wider turn"}[s.curvature_limit_met]  # fmt: skip
    lines = [
        f"  smoothed ({s.mode}, {len(s.path_world_m)} points"
        + (f", {s.corners} corners" if s.mode == "shortcut" else "")
        + f", keeps >= {s.floor_m:.3f} m along every segment{limit}): length {a.length_m:.2f} m (grid {g.length_m:.2f} m)",
        f"    exact clearance to obstacle {'edges' if s.floor_to == 'edges' else 'centres'}: min "
        f"{a.min_clearance_m:.3f} m (grid {g.min_clearance_m:.3f}), mean {a.mean_clearance_m:.3f} "
        f"m (grid {g.mean_clearance_m:.3f})",
        f"    curvature max {a.max_curvature_per_m:.2f} /m, mean {a.mean_curvature_per_m:.2f} /m "
        f"(grid {g.max_curvature_per_m:.2f}, {g.mean_curvature_per_m:.2f}); heading change total "
        f"{a.total_heading_change_rad:.2f} rad, largest {a.max_heading_change_rad:.2f} rad (grid "
        f"{g.total_heading_change_rad:.2f}, {g.max_heading_change_rad:.2f})",
    ]
    if s.note:
        lines.append(f"    note: {s.note}")
    return lines


def outcome_text(o: PlanOutcome) -> str:
    r = o.result
    m = outcome_metrics(o)
    g = o.grid
    lines = [
        f"{r.planner}{o.penalty_label} on {g.name or 'map'} ({g.width}x{g.height} cells at "
        f"{g.resolution_m:g} m/cell{_source(o)}): {r.status.value}",
        f"  start cell {o.start} at {_xy(g, o.start)} m -> goal cell {o.goal} at "
        f"{_xy(g, o.goal)} m",
        f"  floor: {_floor_text(o.nav)}",
        *([zones_text(o.nav.zones)] if o.nav.zones is not None else []),
        *_escape_text(o),
    ]
    if o.nav2_fit is not None and o.penalty is not None:
        lines.append(f"  {o.nav2_fit.describe(o.penalty.weight)}")
    if r.found:
        lines += [
            f"  length {r.length_m:.2f} m ({r.length_cells:.2f} cells, {len(r.path_cells)} path "
            f"cells), cost {r.cost:.2f}",
            f"  clearance ({o.nav.clearance.metric}, between cell centres): min "
            f"{m.min_clearance_m:.3f} m ({m.min_clearance:.2f} cells), mean "
            f"{m.mean_clearance_m:.3f} m ({m.mean_clearance:.2f} cells)",
            f"  safe {m.safe_pct:.1f}% of path cells: {m.safe_rule}",
        ]
        if o.smoothed is not None:
            lines += _smoothed_text(o.smoothed)
        lines += _bottlenecks_text(o)
    lines.append(
        f"  {r.expansions} expansions, search {r.time_ms:.3f} ms, "
        f"distance maps {o.nav.build_ms:.3f} ms"
    )
    return "\n".join(lines)


def _xy(grid: OccupancyGrid, cell: tuple[int, int]) -> str:
    x, y = grid.cell_to_world(*cell)
    return f"({x:.3f}, {y:.3f})"


def _source(o: PlanOutcome) -> str:
    return f", {o.resolution_source}" if o.resolution_source else ""


def _floor_text(nav: NavigationMap) -> str:
    """The clearance floor in metres and cells, and the map edge's policy."""
    border = "map edge is a wall" if nav.border_is_obstacle else "map edge is open"
    cells = nav.min_clearance_cells
    metres = f"{round(cells * nav.grid.resolution_m, 9):g} m"
    if nav.floor_to == "edges":
        return (f"robot radius {nav.robot_radius_m:g} m + safety margin "
                f"{nav.params.safety_margin_m:g} m = {metres} ({cells:.3g} cells) from the robot "
                f"centre to obstacle edges; {border}")  # fmt: skip
    return (f"d_min {cells:g} cells ({metres}) between cell centres (the paper's floor, no "
            f"footprint guarantee); {border}")  # fmt: skip


def load_with_progress(args: argparse.Namespace, stages: Stages) -> tuple[OccupancyGrid, str]:
    """``load_map_of`` as the command's first progress stage, under its memory limit."""
    with memory_policy(args), stages.waiting(f"loading {args.map}"):
        return load_map_of(args)


def run(args: argparse.Namespace) -> int:
    output_file("--plot", args.plot)
    with plan_stages(args) as stages:
        grid, source = load_with_progress(args, stages)
        outcome = plan_from_args(args, grid, source, stages)
    if args.json:
        print_json(outcome_json(outcome))
    else:
        print(outcome_text(outcome))
    if args.plot is not None:
        from clearnav.viz import plot_plan

        label = outcome.result.planner + outcome.penalty_label
        plot_plan(
            outcome.nav,
            {label: outcome.result},
            args.plot,
            start_cell=outcome.start,
            goal_cell=outcome.goal,
            smoothed=None
            if outcome.smoothed is None
            else {f"smoothed ({outcome.smoothed.mode})": outcome.smoothed.path_world_m},
            passages=()
            if outcome.bottlenecks is None
            else [c.passage for c in outcome.bottlenecks.crossings],
            moved_from=[e.original for e in outcome.escapes.values()],
        )
    return EXIT_OK if outcome.result.found else EXIT_NO_PATH
