"""``clearnav bench pareto``: which cost model buys the most clearance per metre, map by map.

Exit codes: 0 the run completed, 2 bad input (unreadable map, no free pair, bad
flags). The JSON keys are a contract that scripts depend on.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from clearnav._progress import Progress
from clearnav.bench.pareto import (
    FAMILIES,
    ParetoConfig,
    ParetoReport,
    VariantSummary,
    default_variants,
    run_pareto,
)
from clearnav.cli._common import (
    EXIT_OK,
    UsageError,
    add_map_flags,
    add_quiet_flag,
    add_zone_flags,
    load_named_map,
    plot_dir,
    print_json,
    single_map_zones,
    zones_json,
)
from clearnav.cli._flags import add_schema_flags, mark_parser, resolve
from clearnav.cli.plan import LIMIT_NAMES
from clearnav.errors import ParameterError
from clearnav.grid.navmap import ClearanceParams
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.planning import SMOOTH_MODES, MetricsParams
from clearnav.robot.params import RobotParams


def register(sub: Any) -> None:
    p = sub.add_parser(
        "pareto",
        help="cost models against each other: Pareto fronts of length vs clearance, a verdict",
        description="On each map, draw seeded start/goal pairs where the robot fits and plan "
        "each with A*, Clearance A* (path penalty and the paper's priority penalty, λ swept) "
        "and Nav2's inflation cost as Smac 2D plans on it (inflation radius × cost scaling "
        "factor × travel multiplier swept, Nav2's shipped defaults marked), each as planned "
        "and smoothed. Every path is measured on the exact clearance to obstacle edges along "
        "its whole length. Prints each method's Pareto front, a verdict at +2/+5/+10 %% extra "
        "length with a paired bootstrap over the pairs, and the leaders followed in closed "
        "loop by the four controllers.",
    )
    p.add_argument("maps", nargs="+", metavar="MAP",
                   help="map_server YAML, MovingAI .map, image, .npy or scenario:NAME")  # fmt: skip
    p.add_argument("--pairs", type=int, default=40, metavar="N", help="pairs per map (default 40)")
    p.add_argument("--seed", type=int, default=33, help="pair and bootstrap seed (default 33)")
    p.add_argument("--min-distance-m", type=float, default=3.0, metavar="M",
                   help="least start-goal distance, metres (default 3.0)")  # fmt: skip
    p.add_argument("--smooth", default=",".join(SMOOTH_MODES), metavar="LIST",
                   help="smoothings to compare, from none,shortcut,elastic; none is always "
                   "included (default all three)")  # fmt: skip
    p.add_argument("--closed-loop-pairs", type=int, default=5, metavar="N",
                   help="pairs the leading variants are followed on by the four controllers "
                   "(0 for none; default 5)")  # fmt: skip
    p.add_argument("--bootstrap", type=int, default=2000, metavar="N",
                   help="bootstrap resamples of the pairs (default 2000)")  # fmt: skip
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="maps run in parallel processes (default: one per core, at most one "
                   "per map)")  # fmt: skip
    add_map_flags(p)
    add_schema_flags(p, (RobotParams,), title="robot", skip=LIMIT_NAMES)
    add_schema_flags(p, (ClearanceParams,), title="clearance model", skip=("d_min",))
    add_schema_flags(p, (MetricsParams,), title="path metrics")
    p.add_argument("--json", action="store_true", help='print {"maps": [...]}')
    p.add_argument("--plot", type=Path, default=None, metavar="DIR",
                   help="write one fronts figure per map, pareto-NAME.png")  # fmt: skip
    add_zone_flags(p)
    add_quiet_flag(p)
    mark_parser(p)
    p.set_defaults(run=run)


def config_from_args(args: argparse.Namespace) -> ParetoConfig:
    """The sweep the flags describe; bad values raise UsageError."""
    for flag, value, low in (("--pairs", args.pairs, 1), ("--seed", args.seed, 0),
                             ("--closed-loop-pairs", args.closed_loop_pairs, 0),
                             ("--bootstrap", args.bootstrap, 100)):  # fmt: skip
        if value < low:
            raise UsageError(f"{flag} must be an integer >= {low}, got {value}")
    if not (math.isfinite(args.min_distance_m) and args.min_distance_m >= 0):
        raise UsageError(
            f"--min-distance-m must be a finite number >= 0, got {args.min_distance_m}"
        )
    modes = [m.strip() for m in args.smooth.split(",")]
    bad = [m for m in modes if m not in SMOOTH_MODES]
    if bad or not modes:
        raise UsageError(f"--smooth {args.smooth!r}: choose from {', '.join(SMOOTH_MODES)}")
    smoothing = tuple(dict.fromkeys(["none", *modes]))
    try:
        return ParetoConfig(
            pairs=args.pairs, seed=args.seed, min_distance_m=args.min_distance_m,
            robot_radius_m=resolve(args, RobotParams).robot_radius_m,
            clearance=resolve(args, ClearanceParams), metrics=resolve(args, MetricsParams),
            smoothing=smoothing,
            bootstrap=args.bootstrap, closed_loop_pairs=args.closed_loop_pairs,
            zones=single_map_zones(args),
        )  # fmt: skip
    except ParameterError as exc:
        raise UsageError(str(exc)) from None


def _same(a: VariantSummary, b: VariantSummary) -> bool:
    """Two variants of one method with the same figures (usually the same paths)."""
    return a.method == b.method and all(
        abs(getattr(a, k) - getattr(b, k)) < 1e-9
        for k in ("extra_length_pct", "mean_clearance_m", "min_clearance_m")
    )


def _num(value: float, fmt: str) -> str:
    return "—" if math.isnan(value) else format(value, fmt)


def report_text(r: ParetoReport) -> str:
    """The fronts, the verdict, Nav2's defaults and the closed loop, for one map."""
    smoothed = {s.variant for s in r.summary if s.smooth != "none"}
    lines = [
        f"pareto benchmark on {r.map_name} ({r.resolution_m:g} m/cell): {len(r.pairs)} pairs, "
        f"robot radius {r.robot_radius_m:g} m, floor {r.floor_m:g} m to obstacle edges; "
        f"{len({s.variant for s in r.summary})} variants planned, {len(smoothed)} of them "
        f"(each method's front, A*, Nav2's defaults) also smoothed; {r.wall_s:.1f} s",
        "  clearance = exact distance from the robot centre to obstacle edges along the whole "
        f"path; Safe% = share of the length keeping >= {r.safe_clearance_m:g} m",
        "",
        "Pareto fronts (a variant is listed when no other variant of its method is both "
        "shorter and clearer, by mean or by minimum clearance):",
    ]
    header = (f"  {'method':<44} {'variant':<19} {'extra %':>7} {'mean m':>7} {'min m':>6} "
              f"{'worst m':>7} {'Safe%':>6} {'curv/m':>6} {'ms':>6}")  # fmt: skip
    lines += [header, "  " + "-" * (len(header) - 2)]
    shown: list[tuple[VariantSummary, int]] = []  # a front row, how many equal ones it stands for
    for s in sorted(r.summary, key=lambda s: (s.method, s.extra_length_pct, s.variant)):
        if not (s.front_mean or s.front_min):
            continue
        if shown and _same(shown[-1][0], s):
            first, n = shown[-1]
            # A shipped default stands for its equals, so it stays visible.
            shown[-1] = (s if s.shipped and not first.shipped else first, n + 1)
            continue
        shown.append((s, 1))
    for s, n in shown:
        label = s.label + ("*" if s.shipped else "") + (f" +{n - 1}" if n > 1 else "")
        lines.append(
            f"  {s.method:<44} {label:<19} {s.extra_length_pct:>+7.2f} "
            f"{s.mean_clearance_m:>7.3f} {s.min_clearance_m:>6.3f} {s.worst_clearance_m:>7.3f} "
            f"{_num(s.safe_pct, '6.1f')} {s.mean_curvature_per_m:>6.2f} {s.time_ms:>6.1f}"
        )
    lines += [
        "  (* a Nav2 shipped default; +N: N more variants of the method give the same figures)",
        "",
        "Verdict (the paired bootstrap is over the pairs):",
    ]
    for v in r.verdicts:
        lines.append(f"  {v.words}")
        if v.headroom_words:
            lines.append(f"    {v.headroom_words}")
    lines += ["", "Nav2 as shipped, against the path penalty at no more length:"]
    lines += [f"  {w}" for w in r.shipped] or ["  (no shipped default in the sweep)"]
    if r.closed_loop:
        pairs = max(c.runs for c in r.closed_loop)
        lines += ["", f"Closed loop: each method's leader at +5 % followed on the first {pairs} "
                  "pairs by each controller:"]  # fmt: skip
        head = (f"  {'method':<44} {'controller':<13} {'reached':>7} {'contacts':>8} "
                f"{'time s':>7} {'xtrack m':>8} {'max m':>6} {'margin m':>8}")  # fmt: skip
        lines += [head, "  " + "-" * (len(head) - 2)]
        for c in r.closed_loop:
            lines.append(
                f"  {c.method:<44} {c.controller:<13} {c.reached:>3}/{c.runs:<3} {c.contacts:>8} "
                f"{c.time_s:>7.2f} {c.cross_track_mean_m:>8.3f} {c.cross_track_max_m:>6.3f} "
                f"{c.min_margin_m:>8.3f}"
            )
    return "\n".join(lines)


def report_json(r: ParetoReport) -> dict[str, Any]:
    """One map's report as plain data."""

    def rows(items: Any) -> list[dict[str, Any]]:
        return [dataclasses.asdict(i) for i in items]

    summary = [{**dataclasses.asdict(s), "method": s.method} for s in r.summary]
    verdicts = [{**dataclasses.asdict(v), "significant": v.significant, "saturated": v.saturated,
                 "ranking": [dict(zip(("method", "variant", "clearance_m", "extra_length_pct"), x,
                                      strict=True)) for x in v.ranking]}
                for v in r.verdicts]  # fmt: skip
    return {
        "map": r.map_name, "resolution_m": r.resolution_m, "robot_radius_m": r.robot_radius_m,
        "floor_m": r.floor_m, "safe_clearance_m": r.safe_clearance_m, "wall_s": r.wall_s,
        "families": FAMILIES, "pairs": rows(r.pairs), "summary": summary, "verdicts": verdicts,
        "shipped": list(r.shipped), "closed_loop": rows(r.closed_loop), "records": rows(r.records),
    }  # fmt: skip


def run(args: argparse.Namespace) -> int:
    config = config_from_args(args)
    folder = plot_dir(args.plot)
    grids: list[OccupancyGrid] = [
        load_named_map(str(m), args) for m in args.maps
    ]  # a bad map fails before any work
    jobs = args.jobs if args.jobs is not None else min(len(grids), os.cpu_count() or 1)
    if jobs < 1:
        raise UsageError(f"--jobs must be an integer >= 1, got {jobs}")
    t0 = time.perf_counter()
    reports: list[ParetoReport] = []
    if jobs == 1 or len(grids) == 1:
        for grid in grids:
            with Progress(f"pareto {grid.name}", "steps", quiet=args.quiet) as progress:
                reports.append(run_pareto(grid, config, progress=progress))
    else:
        with Progress("pareto maps", "maps", quiet=args.quiet) as progress, \
                ProcessPoolExecutor(max_workers=jobs) as pool:  # fmt: skip
            futures = [pool.submit(run_pareto, grid, config) for grid in grids]
            for k, future in enumerate(futures):
                reports.append(future.result())
                progress(k + 1, len(futures))
    if folder is not None:
        from clearnav.viz.pareto import plot_pareto

        for r in reports:
            plot_pareto(r, folder / f"pareto-{r.map_name or 'map'}.png")
    if args.json:
        print_json({"maps": [report_json(r) for r in reports],
                    "wall_s": time.perf_counter() - t0,
                    "variants": len(default_variants()),
                    "zones": zones_json(config.zones)})  # fmt: skip
    else:
        print("\n\n".join(report_text(r) for r in reports))
        print(f"\nwall time {time.perf_counter() - t0:.1f} s")
    return EXIT_OK
