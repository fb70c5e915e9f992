"""``clearnav simulate``: plan, follow the plan in the simulator, report the outcome.

Flags and JSON keys are a contract: ``outcome``, ``time_s``, ``length_m``,
``contacts``, ``min_clearance_m``, ``mean_clearance_m``, ``cross_track_mean_m``,
``cross_track_max_m`` (and more). Exit code 0 when the goal is reached, 1 for any
other outcome (no path, collided, timed out, stuck), 2 for bad input.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

import numpy as np

from clearnav.cli._common import EXIT_NO_PATH, EXIT_OK, UsageError, print_json
from clearnav.cli.plan import add_planner_options, outcome_json, plan_from_args
from clearnav.control import CONTROLLERS, make_controller
from clearnav.grid.clearance import ClearanceMap, clearance_map
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.maps import load_map
from clearnav.robot import ExactFootprint, RobotState
from clearnav.sim import SimParams, SimResult, simulate

DEFAULT_RADIUS_M = 0.2  # the paper's robot


def register(sub: Any) -> None:
    p = sub.add_parser(
        "simulate",
        help="plan and follow the path with a differential-drive robot",
        description="Plan a path, follow it in the simulator with a controller, report the "
        "outcome. MAP as for plan.",
    )
    p.add_argument("map", metavar="MAP")
    p.add_argument("--start", nargs="+", type=float, required=True, metavar="X Y [YAW]",
                   help="start position (and heading in radians; default along the path)")  # fmt: skip
    p.add_argument("--goal", nargs=2, type=float, required=True, metavar=("X", "Y"))
    p.add_argument("--world", action="store_true", help="X Y are metres in the map frame")
    add_planner_options(p)
    p.add_argument("--controller", choices=sorted(CONTROLLERS), default="regulated")
    p.add_argument("--footprint", choices=("exact", "sampled"), default="exact")
    p.add_argument("--max-time", dest="max_time_s", type=float, default=120.0, metavar="S")
    p.add_argument("--dt", dest="dt_s", type=float, default=0.05, metavar="S",
                   help="simulation step, seconds (default 0.05 = 20 Hz)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", type=Path, default=None, metavar="FILE.png")
    p.add_argument("--animate", type=Path, default=None, metavar="FILE.gif|.mp4")
    p.add_argument("--bag", type=Path, default=None, metavar="DIR", help="write a rosbag2 (MCAP)")
    p.set_defaults(run=run)


def _check_outputs(args: argparse.Namespace) -> None:
    for flag, path in (("--plot", args.plot), ("--animate", args.animate), ("--bag", args.bag)):
        if path is not None and not path.parent.is_dir():
            raise UsageError(f"{flag} folder {str(path.parent)!r} does not exist")
    if args.animate is not None and args.animate.suffix.lower() not in (".gif", ".mp4"):
        raise UsageError(f"--animate must name a .gif or .mp4 file, got {str(args.animate)!r}")
    if args.bag is not None and args.bag.exists():
        raise UsageError(
            f"--bag folder {str(args.bag)!r} already exists (rosbag2 will not overwrite)"
        )


def _start_yaw(args: argparse.Namespace, path: np.ndarray) -> float:
    if len(args.start) == 3:
        yaw = args.start[2]
        if not math.isfinite(yaw):
            raise UsageError(f"--start yaw must be a finite angle in radians, got {yaw!r}")
        return float(yaw)
    if len(path) >= 2:
        dx, dy = path[min(2, len(path) - 1)] - path[0]
        return math.atan2(dy, dx)
    return 0.0


def _start_point(
    grid: OccupancyGrid, args: argparse.Namespace, path: np.ndarray
) -> tuple[float, float]:
    if args.world:
        return float(args.start[0]), float(args.start[1])
    return float(path[0, 0]), float(path[0, 1])


def run(args: argparse.Namespace) -> int:
    if len(args.start) not in (2, 3):
        raise UsageError(f"--start takes X Y or X Y YAW, got {len(args.start)} numbers")
    _check_outputs(args)
    grid = load_map(args.map)
    if args.d_min is None and args.robot_radius is None:
        args.robot_radius = DEFAULT_RADIUS_M
    radius = DEFAULT_RADIUS_M if args.robot_radius is None else args.robot_radius
    plan_args = argparse.Namespace(**{**vars(args), "start": args.start[:2]})
    if args.planner != "clearance-astar":
        # Plain planners take no clearance flags; the robot radius still sizes the footprint.
        plan_args.robot_radius = None
        plan_args.d_min = None
    planned = plan_from_args(plan_args, grid)
    params = SimParams(
        dt_s=args.dt_s,
        max_time_s=args.max_time_s,
        robot_radius_m=radius,
        footprint=args.footprint,
    )
    result: SimResult | None = None
    if planned.result.found:
        path = planned.result.path_world_m
        x_m, y_m = _start_point(grid, args, path)
        start = RobotState(x_m=x_m, y_m=y_m, yaw_rad=_start_yaw(args, path))
        cmap = clearance_map(grid, unknown=args.unknown or "obstacle",
                             border_is_obstacle=args.border_obstacle)  # fmt: skip
        controller = make_controller(args.controller, grid=grid, clearance=cmap)
        result = simulate(grid, path, controller, start, params=params, clearance=cmap)
    report = _report(args, planned, result, radius)
    if args.json:
        print_json(report)
    else:
        print(_text(report))
    if result is not None:
        _write_outputs(args, grid, result, radius, cmap)
    return EXIT_OK if report["outcome"] == "reached" else EXIT_NO_PATH


def _report(
    args: argparse.Namespace, planned: Any, result: SimResult | None, radius: float
) -> dict[str, Any]:
    plan = outcome_json(planned)
    plan.pop("path_world", None)
    base: dict[str, Any] = {
        "controller": args.controller,
        "robot_radius_m": radius,
        "footprint": args.footprint,
        "dt_s": args.dt_s,
        "plan": plan,
    }
    if result is None:
        nan = math.nan
        return {
            "outcome": "no_path" if planned.result.status.value == "no_path" else planned.result.status.value,
            "time_s": nan, "length_m": nan, "contacts": 0, "contact_time_s": nan,
            "min_clearance_m": nan, "mean_clearance_m": nan, "min_margin_m": nan,
            "mean_margin_m": nan, "cross_track_mean_m": nan, "cross_track_max_m": nan, **base,
        }  # fmt: skip
    return {**result.summary(), **base}


def _text(r: dict[str, Any]) -> str:
    plan = r["plan"]
    lines = [
        f"{r['controller']} following {plan['planner']} on {plan['map']['name'] or 'map'}: "
        f"{r['outcome']}",
        f"  plan: {plan['status']}, {plan['length_m']:.2f} m" if plan["status"] == "found" else
        f"  plan: {plan['status']}",
    ]  # fmt: skip
    if r["outcome"] not in ("no_path", "expansion_limit"):
        lines += [
            f"  time {r['time_s']:.2f} s, executed {r['length_m']:.2f} m, contacts "
            f"{r['contacts']} ({r['contact_time_s']:.2f} s)",
            f"  clearance of the robot centre: min {r['min_clearance_m']:.3f} m, mean "
            f"{r['mean_clearance_m']:.3f} m (radius {r['robot_radius_m']:g} m; edge margin min "
            f"{r['min_margin_m']:.3f} m)",
            f"  cross-track error: mean {r['cross_track_mean_m']:.3f} m, max "
            f"{r['cross_track_max_m']:.3f} m",
        ]
    return "\n".join(lines)


def _write_outputs(
    args: argparse.Namespace,
    grid: OccupancyGrid,
    result: SimResult,
    radius: float,
    cmap: ClearanceMap,
) -> None:
    trace = result.trace
    if args.plot is not None or args.animate is not None:
        from clearnav.viz.animation import animate_run, plot_run

        title = f"{args.controller}: {result.outcome.value} in {result.time_s:.1f} s"
        if args.plot is not None:
            exact = ExactFootprint(grid, radius, clearance=cmap)
            clear = np.array([exact.clearance_m(float(x), float(y))
                              for x, y in zip(trace.x_m, trace.y_m, strict=True)])  # fmt: skip
            plot_run(grid, cmap, trace, args.plot, robot_radius_m=radius,
                     executed_clearance_m=clear, title=title)  # fmt: skip
        if args.animate is not None:
            animate_run(grid, cmap, trace, args.animate, robot_radius_m=radius, title=title)
    if args.bag is not None:
        from clearnav.record import write_rosbag

        write_rosbag(args.bag, grid, trace, robot_radius_m=radius)
