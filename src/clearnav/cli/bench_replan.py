"""``clearnav bench replan``: path flips as a robot replans its way, with and without hysteresis.

Exit codes: 0 the run completed, 2 bad input (unreadable map, no free pair, bad
flags). The JSON keys are a contract that scripts depend on.
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Any

from clearnav._progress import Progress
from clearnav.bench.replan import (
    HYSTERESES,
    ReplanBenchConfig,
    ReplanReport,
    check_hystereses,
    run_replan_bench,
    summary_rows,
)
from clearnav.cli._common import (
    EXIT_OK,
    UsageError,
    add_map_flags,
    add_quiet_flag,
    add_zone_flags,
    load_named_map,
    print_json,
    single_map_zones,
    zones_json,
)
from clearnav.cli._flags import add_schema_flags, mark_parser, resolve
from clearnav.cli.plan import LIMIT_NAMES
from clearnav.errors import ParameterError
from clearnav.grid.navmap import ClearanceParams, navigation_map
from clearnav.planning import PenaltyParams, SearchParams
from clearnav.planning.replan import ReplanParams
from clearnav.robot.params import RobotParams


def register(sub: Any) -> None:
    p = sub.add_parser(
        "replan",
        help="replanning stability: path flips as a robot moves, with and without hysteresis",
        description="On each map, seeded start/goal pairs where the robot fits; a robot walks "
        "each pair's path replanning at every tick while it lands a little off its path and "
        "obstacles appear beside its route and go. Every hysteresis setting meets the same "
        "world. Reported per setting: path replacements and flips (a new route farther than "
        "--flip-distance from the old one; optional ones are the flips taken only because "
        "the new plan was cheaper), the distance between successive paths, the distance "
        "travelled, goals reached, and kept paths that were illegal (always 0).",
    )
    p.add_argument("maps", nargs="+", metavar="MAP",
                   help="map_server YAML, MovingAI .map, image, .npy or scenario:NAME")  # fmt: skip
    p.add_argument("--pairs", type=int, default=20, metavar="N", help="pairs per map (default 20)")
    p.add_argument("--seed", type=int, default=33, help="pair and world seed (default 33)")
    p.add_argument("--min-distance-m", type=float, default=3.0, metavar="M",
                   help="least start-goal distance, metres (default 3.0)")  # fmt: skip
    p.add_argument("--hysteresis", default=",".join(f"{h:g}" for h in HYSTERESES),
                   metavar="LIST", help="hysteresis settings to compare, fractions in [0, 1) "
                   f"(default {','.join(f'{h:g}' for h in HYSTERESES)}; 0: always take the "
                   "new plan)")  # fmt: skip
    p.add_argument("--advance-m", type=float, default=0.25, metavar="M",
                   help="how far the robot moves along its path per tick (default 0.25)")  # fmt: skip
    p.add_argument("--jitter-m", type=float, default=0.1, metavar="M",
                   help="how far off its path it may land each tick (default 0.1)")  # fmt: skip
    p.add_argument("--obstacle-every", type=int, default=4, metavar="N",
                   help="ticks between obstacle moves (default 4)")  # fmt: skip
    add_map_flags(p)
    add_schema_flags(p, (SearchParams,), title="planner", skip=("compat", "max_expansions"))
    add_schema_flags(p, (PenaltyParams,), title="clearance penalty")
    add_schema_flags(p, (ReplanParams,), title="replanning", skip=("replan_hysteresis",))
    add_schema_flags(p, (RobotParams,), title="robot", skip=LIMIT_NAMES)
    add_schema_flags(p, (ClearanceParams,), title="clearance model", skip=("d_min",))
    p.add_argument("--json", action="store_true", help='print {"maps": [...]}')
    add_zone_flags(p)
    add_quiet_flag(p)
    mark_parser(p)
    p.set_defaults(run=run)


def config_from_args(args: argparse.Namespace) -> ReplanBenchConfig:
    """The run the flags describe; bad values raise UsageError naming the flag."""
    for flag, value, low in (("--pairs", args.pairs, 1), ("--seed", args.seed, 0),
                             ("--obstacle-every", args.obstacle_every, 1)):  # fmt: skip
        if value < low:
            raise UsageError(f"{flag} must be an integer >= {low}, got {value}")
    for flag, value in (("--min-distance-m", args.min_distance_m), ("--jitter-m", args.jitter_m)):
        if not (math.isfinite(value) and value >= 0):
            raise UsageError(f"{flag} must be a finite number >= 0, got {value}")
    if not (math.isfinite(args.advance_m) and args.advance_m > 0):
        raise UsageError(f"--advance-m must be a finite number > 0, got {args.advance_m}")
    try:
        values = [float(v) for v in args.hysteresis.split(",") if v.strip()]
        hystereses = check_hystereses(values)
    except ValueError:
        raise UsageError(f"--hysteresis {args.hysteresis!r}: a comma-separated list of "
                         "numbers in [0, 1)") from None  # fmt: skip
    except ParameterError as exc:
        raise UsageError(f"--hysteresis: {exc}") from None
    search = resolve(args, SearchParams)
    if search.planner == "bfs":
        raise UsageError("--planner bfs has no cost to compare a kept path with; choose another")
    try:
        return ReplanBenchConfig(
            pairs=args.pairs, seed=args.seed, min_distance_m=args.min_distance_m,
            hystereses=hystereses, advance_m=args.advance_m, jitter_m=args.jitter_m,
            obstacle_every=args.obstacle_every, search=search,
            penalty=resolve(args, PenaltyParams), replan=resolve(args, ReplanParams),
        )  # fmt: skip
    except ParameterError as exc:
        raise UsageError(str(exc)) from None


def report_json(r: ReplanReport) -> dict[str, Any]:
    return {"map": r.map_name, "pairs": len(r.pairs), "summary": summary_rows(r),
            "flip_reduction": r.flip_reduction}  # fmt: skip


def report_text(r: ReplanReport) -> str:
    cfg = r.config
    lines = [
        f"{r.map_name}: {len(r.pairs)} pairs, {cfg.search.planner}, a tick every "
        f"{cfg.advance_m:g} m, jitter {cfg.jitter_m:g} m, an obstacle move every "
        f"{cfg.obstacle_every} ticks; a flip: a new route over {cfg.replan.flip_distance:g} m "
        "from the old",
        f"{'hysteresis':>10}  {'reached':>7}  {'replans':>7}  {'replaced':>8}  {'flips':>6}  "
        f"{'optional':>8}  {'path Δ m':>8}  {'travelled m':>11}  {'bad kept':>8}",
    ]
    for s in r.summary:
        lines.append(
            f"{s.hysteresis:>10g}  {s.reached:>4}/{s.pairs:<2}  {s.replans:>7.1f}  "
            f"{s.replacements:>8.1f}  {s.flips:>6.2f}  {s.optional_flips:>8.2f}  "
            f"{s.mean_distance_m:>8.3f}  {s.travelled_m:>11.2f}  {s.invalid_kept:>8}"
        )
    lines.append("(per pair: replans, replacements, flips; path Δ: mean Hausdorff distance "
                 "between successive paths)")  # fmt: skip
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    config = config_from_args(args)
    robot = resolve(args, RobotParams)
    clearance = resolve(args, ClearanceParams)
    # A bad map fails before any work.
    zones = single_map_zones(args)
    navs = [navigation_map(load_named_map(str(spec), args), clearance,
                           robot_radius_m=robot.robot_radius_m, zones=zones)
            for spec in args.maps]  # fmt: skip
    t0 = time.perf_counter()
    reports = []
    for nav in navs:
        with Progress(f"replan {nav.grid.name}", "runs", quiet=args.quiet) as progress:
            reports.append(run_replan_bench(nav, config, map_name=nav.grid.name,
                                            progress=progress))  # fmt: skip
    if args.json:
        print_json({"maps": [report_json(r) for r in reports], "wall_s": time.perf_counter() - t0,
                    "zones": zones_json(zones)})  # fmt: skip
    else:
        print("\n\n".join(report_text(r) for r in reports))
        print(f"\nwall time {time.perf_counter() - t0:.1f} s")
    return EXIT_OK
