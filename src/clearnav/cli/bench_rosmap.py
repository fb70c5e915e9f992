"""``clearnav bench rosmap``: planners on random connected pairs of a ROS map_server map.

Exit codes: 0 the run completed (whatever the planners found), 2 bad input
(unreadable map, no free pair, unknown planner, bad λ list, non-positive pairs).
The JSON keys are a contract that scripts depend on.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path
from typing import Any

from clearnav._progress import Progress
from clearnav.bench.rosmap import (
    CLEARANCE_PLANNER,
    REFERENCE_PLANNER,
    RosmapBenchConfig,
    RosmapReport,
    run_rosmap_bench,
)
from clearnav.cli._common import (
    EXIT_OK,
    UsageError,
    add_cluster_flags,
    add_memory_flags,
    add_quiet_flag,
    cluster_of,
    memory_policy,
    print_json,
)
from clearnav.cli._flags import add_params_file, add_schema_flags, mark_parser, resolve
from clearnav.cli.plan import LIMIT_NAMES
from clearnav.errors import ParameterError
from clearnav.grid.navmap import ClearanceParams
from clearnav.maps import read_rosmap
from clearnav.planning import PLANNERS, MetricsParams, PenaltyParams
from clearnav.robot.params import RobotParams


def register(sub: Any) -> None:
    p = sub.add_parser(
        "rosmap",
        help="planners on random connected pairs of a ROS map (Nav2 planner benchmark style)",
        description="Draw seeded random start/goal pairs in known-free space where the robot "
        "fits (connected, at least --min-distance-m apart), plan each with every planner and "
        "λ on one navigation map (each keeps the robot's disc plus the safety margin clear "
        "of obstacle edges), and compare length and clearance.",
    )
    p.add_argument("map", metavar="MAP.yaml", type=Path, help="map_server YAML file")
    p.add_argument("--pairs", type=int, default=100, metavar="N", help="pairs (default 100)")
    p.add_argument("--seed", type=int, default=33, help="pair generator seed (default 33)")
    p.add_argument(
        "--min-distance-m",
        type=float,
        default=3.0,
        metavar="M",
        help="least start-goal distance, metres (default 3.0)",
    )
    p.add_argument(
        "--planners",
        default=f"{REFERENCE_PLANNER},{CLEARANCE_PLANNER}",
        metavar="LIST",
        help=f"comma-separated, from {', '.join(PLANNERS)} (default astar,clearance-astar)",
    )
    p.add_argument(
        "--lambdas",
        default="8",
        metavar="LIST",
        help="comma-separated λ >= 0 for clearance-astar (default 8)",
    )
    add_schema_flags(p, (PenaltyParams,), title="clearance penalty",
                     skip=("lambda", "inflation_radius", "cost_scaling_factor",
                           "cost_travel_multiplier"))  # fmt: skip
    add_schema_flags(p, (RobotParams,), title="robot", skip=LIMIT_NAMES)
    add_schema_flags(p, (ClearanceParams,), title="clearance model")
    add_schema_flags(p, (MetricsParams,), title="path metrics")
    add_params_file(p)
    add_cluster_flags(p)
    p.add_argument("--json", action="store_true", help='print {"pairs": [...], "summary": [...]}')
    add_quiet_flag(p)
    add_memory_flags(p)
    mark_parser(p)
    p.set_defaults(run=run)


def _split(flag: str, text: str) -> list[str]:
    items = [item.strip() for item in text.split(",")]
    if not text.strip() or any(not item for item in items):
        raise UsageError(f"{flag} {text!r}: expected a comma-separated list without empty items")
    return items


def parse_planners(text: str) -> tuple[str, ...]:
    """``"astar,clearance-astar"`` as a tuple of known planner names."""
    names = _split("--planners", text)
    unknown = [n for n in names if n not in PLANNERS]
    if unknown:
        raise UsageError(
            f"--planners: unknown planner {', '.join(repr(n) for n in unknown)}; "
            f"choose from {', '.join(PLANNERS)}"
        )
    if len(set(names)) != len(names):
        raise UsageError(f"--planners {text!r}: a planner is listed twice")
    return tuple(names)


def parse_lambdas(text: str) -> tuple[float, ...]:
    """``"2,8"`` as a tuple of finite λ >= 0."""
    out = []
    for item in _split("--lambdas", text):
        try:
            value = float(item)
        except ValueError:
            raise UsageError(f"--lambdas {text!r}: {item!r} is not a number") from None
        if not math.isfinite(value) or value < 0:
            raise UsageError(f"--lambdas {text!r}: λ must be a finite number >= 0, got {item}")
        out.append(value)
    if len(set(out)) != len(out):
        raise UsageError(f"--lambdas {text!r}: a value is listed twice")
    return tuple(out)


def config_from_args(args: argparse.Namespace) -> RosmapBenchConfig:
    """The benchmark configuration the flags describe; bad values raise UsageError."""
    if args.pairs <= 0:
        raise UsageError(f"--pairs must be a positive integer, got {args.pairs}")
    if args.seed < 0:
        raise UsageError(f"--seed must be >= 0, got {args.seed}")
    planners = parse_planners(args.planners)
    lambdas = parse_lambdas(args.lambdas)
    try:
        return RosmapBenchConfig(
            pairs=args.pairs,
            seed=args.seed,
            min_distance_m=args.min_distance_m,
            robot_radius_m=resolve(args, RobotParams).robot_radius_m,
            safe_margin_m=resolve(args, MetricsParams).safe_margin_m,
            planners=planners,
            lambdas=lambdas,
            penalty=resolve(args, PenaltyParams).penalty,
            clearance=resolve(args, ClearanceParams),
        )
    except ParameterError as exc:
        flags = {
            "min_distance_m": "--min-distance-m",
            "robot_radius_m": "--robot-radius",
        }
        message = str(exc)
        for name, flag in flags.items():
            message = message.replace(name, flag)
        raise UsageError(message) from None


def _num(value: float, fmt: str) -> str:
    return "—" if math.isnan(value) else format(value, fmt)


def _signed(value: float, fmt: str) -> str:
    return "n/a" if math.isnan(value) else format(value, "+" + fmt)


def report_text(report: RosmapReport, wall_s: float) -> str:
    """Header, the per-planner table, and the plain-words comparison with A*."""
    cfg = report.config
    lines = [
        f"rosmap benchmark on {report.map_name} ({report.width}x{report.height} cells, "
        f"{report.resolution_m:g} m/cell): {len(report.pairs)} pairs (seed {cfg.seed}, "
        f">= {cfg.min_distance_m:g} m apart), robot radius {cfg.robot_radius_m:g} m + margin "
        f"{cfg.clearance.safety_margin_m:g} m ({report.d_min_cells:.2f} cells to obstacle edges), "
        f"Safe% = path cells where the robot disc keeps >= {cfg.safe_margin_m:g} m to obstacle "
        f"edges (centre >= {report.safe_clearance_m:g} m), "
        f"penalty {cfg.penalty}",
        f"  {report.passable_cells} of {report.free_cells} known-free cells fit the robot; "
        f"clearance map {report.clearance_ms:.1f} ms",
        "",
    ]
    header = (
        f"{'planner':<22} {'success':>7} {'length m':>9} {'min clr m':>9} {'mean clr m':>10} "
        f"{'Safe%':>6} {'med ms':>8} {'mean exp':>9}"
    )
    lines += [header, "-" * len(header)]
    for s in report.summary:
        lines.append(
            f"{s.label:<22} {100 * s.success_rate:>6.1f}% {_num(s.mean_length_m, '9.2f')} "
            f"{_num(s.mean_min_clearance_m, '9.3f')} {_num(s.mean_clearance_m, '10.3f')} "
            f"{_num(s.mean_safe_pct, '6.1f')} {s.median_time_ms:>8.2f} {s.mean_expansions:>9.0f}"
        )
    lines.append("")
    if not report.comparisons:
        lines.append(
            f"(no comparison: it needs both {REFERENCE_PLANNER} and {CLEARANCE_PLANNER} "
            f"in --planners)"
        )
    for c in report.comparisons:
        who = f"{CLEARANCE_PLANNER} λ={c.lambda_:g}"
        if c.common_pairs == 0:
            lines.append(f"{who} vs {REFERENCE_PLANNER}: no pair solved by both.")
            continue
        if math.isfinite(c.clearance_gain_m):
            direction = "farther from" if c.clearance_gain_m >= 0 else "closer to"
            clearance = (
                f"paths keep on average {abs(c.clearance_gain_m):.3f} m "
                f"({_signed(c.clearance_gain_pct, '.1f')}%) {direction} obstacles "
                f"(mean clearance {c.mean_clearance_m:.3f} m vs "
                f"{c.astar_mean_clearance_m:.3f} m; mean minimum "
                f"{c.mean_min_clearance_m:.3f} m vs {c.astar_mean_min_clearance_m:.3f} m)"
            )
        else:
            clearance = "clearance cannot be compared (no obstacle on the map: it is infinite)"
        lines.append(
            f"{who} vs {REFERENCE_PLANNER}, over the {c.common_pairs} pairs both solved: "
            f"{clearance} and are {_signed(c.length_cost_m, '.3f')} m "
            f"({_signed(c.length_cost_pct, '.2f')}%) longer "
            f"({c.mean_length_m:.2f} m vs {c.astar_mean_length_m:.2f} m)."
        )
    lines.append(f"wall time {wall_s:.2f} s")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    config = config_from_args(args)
    t0 = time.perf_counter()
    with memory_policy(args):
        grid = read_rosmap(args.map)
        with Progress(f"rosmap {grid.name} queries", "queries", quiet=args.quiet) as progress:
            cluster = cluster_of(args)
            plan_pairs = None
            if cluster is not None:
                from clearnav.batch.benches import rosmap_on_cluster

                plan_pairs = rosmap_on_cluster(str(args.map), **cluster)
            report = run_rosmap_bench(grid, config, progress=progress, plan_pairs=plan_pairs)
    wall_s = time.perf_counter() - t0
    if args.json:
        print_json(report.as_dict())
    else:
        print(report_text(report, wall_s))
    return EXIT_OK
