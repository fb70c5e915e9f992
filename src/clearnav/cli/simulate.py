"""``clearnav simulate``: plan, follow the plan in the simulator, report the outcome.

Flags and JSON keys are a contract: ``outcome``, ``time_s``, ``length_m``,
``contacts``, ``min_clearance_m``, ``mean_clearance_m``, ``cross_track_mean_m``,
``cross_track_max_m`` (and more). Exit code 0 when the goal is reached, 1 for any
other outcome (no path, collided, timed out, stuck), 2 for bad input.

``--replan-period S`` closes the loop over the planner too: every S seconds of
simulated time the robot replans from its pose, and a
:class:`~clearnav.planning.replan.PathKeeper` decides whether the controller gets
the new path (the ``replanning`` key counts the replacements and the path flips).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

import numpy as np

from clearnav.cli._common import (
    EXIT_NO_PATH,
    EXIT_OK,
    UsageError,
    add_map_flags,
    add_memory_flags,
    add_quiet_flag,
    add_zone_flags,
    output_file,
    plan_stages,
    print_json,
)
from clearnav.cli._controllers import add_controller_param_flags, chosen_controller
from clearnav.cli._flags import (
    Formatter,
    add_params_file,
    add_schema_flags,
    mark_parser,
    resolve,
    verbatim_metavar,
)
from clearnav.cli.plan import (
    PlanOutcome,
    add_planner_options,
    load_with_progress,
    outcome_json,
    plan_from_args,
)
from clearnav.control import ControllerChoice, make_controller
from clearnav.errors import ClearnavError
from clearnav.grid.navmap import NavigationMap
from clearnav.planning import GridPlanner, seeks_clearance, smooth_path
from clearnav.planning.escape import escape_cell
from clearnav.planning.replan import PathKeeper, ReplanParams
from clearnav.robot import RobotParams, RobotState
from clearnav.sim import Replanner, SimParams, SimResult, simulate


def register(sub: Any) -> None:
    p = sub.add_parser(
        "simulate",
        formatter_class=Formatter,
        help="plan and follow the path with a differential-drive robot",
        description="Plan a path, follow it in the simulator with a controller, report the "
        "outcome. MAP as for plan. The planner, the controller and the simulator share one "
        "navigation map and one robot radius.",
    )
    p.add_argument("map", metavar="MAP", help="map file or scenario:NAME, as for plan")
    verbatim_metavar(p.add_argument(
        "--start", nargs="+", type=float, required=True, metavar="X Y [YAW]",
        help="start: a cell, or metres with --world, and optionally the heading [rad] "
        "(default: along the path)",
    ))  # fmt: skip
    p.add_argument("--goal", nargs=2, type=float, required=True, metavar=("X", "Y"),
                   help="goal: a cell, or metres with --world")  # fmt: skip
    p.add_argument("--world", action="store_true", help="X Y are metres in the map frame")
    add_map_flags(p)
    add_planner_options(p, robot=False)
    add_schema_flags(p, (RobotParams,), title="robot")
    add_schema_flags(p, (ControllerChoice,), title="controller")
    add_schema_flags(p, (SimParams,), title="simulation")

    def period(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected a number of seconds, got {text!r}"
            ) from None
        if not (math.isfinite(value) and value >= 0.0):
            raise argparse.ArgumentTypeError(f"must be a finite number >= 0 s, got {text!r}")
        return value

    replan = p.add_argument_group("replanning")
    replan.add_argument("--replan-period", type=period, default=0.0, metavar="S",
                        help="replan from the robot's pose every S seconds of simulated time and "
                        "let the path keeper decide whether the controller gets the new path "
                        "(default 0: plan once)")  # fmt: skip
    add_schema_flags(p, (ReplanParams,), group=replan)
    add_controller_param_flags(p)
    add_zone_flags(p)
    add_params_file(p)
    add_memory_flags(p)
    add_quiet_flag(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", type=Path, default=None, metavar="FILE.png",
                   help="write a figure of the planned and the executed path")  # fmt: skip
    p.add_argument("--animate", type=Path, default=None, metavar="FILE.gif|.mp4",
                   help="write an animation of the run (.mp4 needs the video extra)")  # fmt: skip

    def speed(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not (math.isfinite(value) and value > 0.0):
            raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
        return value

    p.add_argument("--speed", type=speed, default=1.0, metavar="X",
                   help="with --animate: playback speed, a multiple of real time (default 1: "
                   "real time; a long run is drawn with frames skipped and stays at this "
                   "speed, which the animation states)")  # fmt: skip
    p.add_argument("--bag", type=Path, default=None, metavar="DIR", help="write a rosbag2 (MCAP)")
    p.add_argument("--trajectory", action="store_true",
                   help="with --json: add the executed trajectory (t, x, y, yaw, v, omega, "
                   "contact per step)")  # fmt: skip
    mark_parser(p)
    p.set_defaults(run=run)


def _check_outputs(args: argparse.Namespace) -> None:
    for flag, path in (("--plot", args.plot), ("--animate", args.animate), ("--bag", args.bag)):
        output_file(flag, path)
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


def followed_path(planned: PlanOutcome) -> np.ndarray:
    """The path the robot follows: the smoothed one with --smooth (it keeps the same floor)."""
    smoothed = planned.smoothed
    return planned.result.path_world_m if smoothed is None else smoothed.path_world_m


def _start_point(args: argparse.Namespace, path: np.ndarray) -> tuple[float, float]:
    if args.world:
        return float(args.start[0]), float(args.start[1])
    return float(path[0, 0]), float(path[0, 1])


def run(args: argparse.Namespace) -> int:
    if len(args.start) not in (2, 3):
        raise UsageError(f"--start takes X Y or X Y YAW, got {len(args.start)} numbers")
    _check_outputs(args)
    sim_params = resolve(args, SimParams)
    controller_name, controller_params = chosen_controller(args)
    with plan_stages(args) as stages:
        grid, source = load_with_progress(args, stages)
        planned = plan_from_args(argparse.Namespace(**{**vars(args), "start": args.start[:2]}),
                                 grid, source, stages)  # fmt: skip
        nav = planned.nav
        robot = planned.config.robot
        result: SimResult | None = None
        if planned.result.found:
            path = followed_path(planned)
            x_m, y_m = _start_point(args, path)
            start = RobotState(x_m=x_m, y_m=y_m, yaw_rad=_start_yaw(args, path))
            controller = make_controller(controller_name, world=nav, **controller_params)
            loop = _ReplanLoop(planned, resolve(args, ReplanParams), args.replan_period)
            with stages.waiting(f"simulating ({controller_name})"):
                result = simulate(nav, path, controller, start, robot=robot, params=sim_params,
                                  replanner=loop.replanner)  # fmt: skip
    report = _report(controller_name, sim_params, planned, result)
    if result is not None:
        report["replanning"] = loop.report(result)
    if args.trajectory and result is not None:
        report["trajectory"] = _trajectory(result)
    if args.json:
        print_json(report)
    else:
        print(_text(report))
    if result is not None:
        _write_outputs(args, nav, result, controller_name)
    return EXIT_OK if report["outcome"] == "reached" else EXIT_NO_PATH


class _ReplanLoop:
    """Replanning in the simulated loop: a PathKeeper on the command's planner."""

    def __init__(self, planned: PlanOutcome, params: ReplanParams, period_s: float) -> None:
        self.planned = planned
        self.period_s = period_s
        self.params = params
        self.refused = 0
        self.escaped = 0
        # Each update's reason ("kept", "cheaper", "invalid", "left", ...), counted.
        self.reasons: dict[str, int] = {}
        self.keeper: PathKeeper | None = None
        if period_s > 0.0:
            cfg = planned.config
            if cfg.search.compat is not None:
                raise UsageError(f"--replan-period cannot be used with --compat {cfg.search.compat}: "
                                 "the paper's planner plans once")  # fmt: skip
            self.keeper = PathKeeper(GridPlanner.from_params(planned.nav, cfg.search, cfg.penalty),
                                     params)  # fmt: skip
            self.keeper.update(planned.start, planned.goal, result=planned.result)

    @property
    def replanner(self) -> Replanner | None:
        return None if self.keeper is None else Replanner(self.update, self.period_s)

    def update(self, state: RobotState, time_s: float) -> np.ndarray | None:
        """The new path to follow, or None to keep the current one."""
        assert self.keeper is not None
        nav, cfg = self.planned.nav, self.planned.config
        cell = nav.grid.world_to_cell(state.x_m, state.y_m)
        try:
            # A robot that drifted into its clearance floor replans from the nearest
            # cell it fits in, as the ROS planner does (within --escape-distance).
            start = escape_cell(nav, cell, cfg.escape.escape_distance_m).cell
            decision = self.keeper.update(start, self.planned.goal)
        except ClearnavError:
            # Nowhere to replan from (no safe cell near enough): follow on.
            self.refused += 1
            return None
        self.escaped += int(start != cell)
        self.reasons[decision.reason] = self.reasons.get(decision.reason, 0) + 1
        if not decision.replaced or not decision.result.found:
            return None
        if cfg.smoothing.smooth == "none":
            return decision.result.path_world_m
        smoothed = smooth_path(decision.result, nav, cfg.smoothing,
                               keep_min_clearance=seeks_clearance(cfg.search, cfg.penalty))  # fmt: skip
        return smoothed.path_world_m

    def report(self, result: SimResult) -> dict[str, Any] | None:
        """The replanning figures of the run (None when it planned once)."""
        k = self.keeper
        if k is None:
            return None
        return {
            "period_s": self.period_s, "replan_hysteresis": self.params.replan_hysteresis,
            "replans": result.replans, "escaped": self.escaped, "refused": self.refused,
            "replacements": k.replacements, "flips": k.flips, "optional_flips": k.optional_flips,
            "path_swaps": result.path_swaps, "reasons": dict(sorted(self.reasons.items())),
            # Replacements the path forced (it broke under the robot, or the robot left it).
            "forced": sum(n for r, n in self.reasons.items() if r in ("invalid", "left")),
            "mean_distance_m": float(np.mean(k.distances_m)) if k.distances_m else 0.0,
        }  # fmt: skip


def _report(
    controller: str, p: SimParams, planned: PlanOutcome, result: SimResult | None
) -> dict[str, Any]:
    plan = outcome_json(planned)
    base: dict[str, Any] = {
        "controller": controller,
        "robot_radius_m": planned.nav.robot_radius_m,
        "footprint": p.footprint,
        "dt_s": p.dt_s,
        "followed": "grid" if planned.smoothed is None else f"smoothed ({planned.smoothed.mode})",
        "plan": plan,
        "zones": plan["zones"],
        "speed_caps": None if result is None else _speed_caps(result),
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


def _speed_caps(result: SimResult) -> dict[str, Any] | None:
    """How the run kept the speed zones' caps (None when no pose was in a speed zone)."""
    caps = result.speed_cap_m_s
    inside = np.isfinite(caps)
    if not inside.any():
        return None
    v = np.abs(result.trace.v_mps)
    return {
        "steps_in_zones": int(np.count_nonzero(inside)),
        "lowest_cap_m_s": float(caps[inside].min()),
        "max_speed_in_zones_m_s": float(v[inside].max()),
        "max_over_cap_m_s": result.speed_over_cap_m_s,
        "kept": result.speed_over_cap_m_s <= 1e-9,
    }


def _text(r: dict[str, Any]) -> str:
    plan = r["plan"]
    lines = [
        f"{r['controller']} following {plan['planner']}"
        + ("" if r["followed"] == "grid" else f" {r['followed']}") + f" on {plan['map']['name'] or 'map'}: "
        f"{r['outcome']}" + (f" (goal tolerance {r['goal_tolerance_m']:g} m)"
                             if "goal_tolerance_m" in r else ""),
        f"  plan: {plan['status']}, {plan['length_m']:.2f} m" if plan["status"] == "found" else
        f"  plan: {plan['status']}",
    ]  # fmt: skip
    if r["outcome"] not in ("no_path", "expansion_limit", "cancelled"):
        lines += [
            f"  time {r['time_s']:.2f} s, executed {r['length_m']:.2f} m, contacts "
            f"{r['contacts']} ({r['contact_time_s']:.2f} s)",
            f"  clearance of the robot centre: min {r['min_clearance_m']:.3f} m, mean "
            f"{r['mean_clearance_m']:.3f} m (radius {r['robot_radius_m']:g} m; edge margin min "
            f"{r['min_margin_m']:.3f} m)",
            f"  cross-track error: mean {r['cross_track_mean_m']:.3f} m, max "
            f"{r['cross_track_max_m']:.3f} m",
        ]
    rp = r.get("replanning")
    if rp is not None:
        lines.append(
            f"  replanning every {rp['period_s']:g} s (hysteresis {rp['replan_hysteresis']:g}): "
            f"{rp['replans']} replans, {rp['replacements']} paths replaced ({rp['forced']} "
            f"forced), {rp['flips']} flips ({rp['optional_flips']} optional)"
            + (f", {rp['escaped']} from the nearest safe cell (the robot inside its floor)"
               if rp["escaped"] else "")
            + (f", {rp['refused']} refused (no safe cell near enough)" if rp["refused"] else "")
        )  # fmt: skip
    caps = r.get("speed_caps")
    if caps is not None:
        kept = "kept" if caps["kept"] else f"exceeded by {caps['max_over_cap_m_s']:.3g} m/s"
        lines.append(
            f"  speed zones: {caps['steps_in_zones']} steps inside, lowest cap "
            f"{caps['lowest_cap_m_s']:.3g} m/s, top speed there "
            f"{caps['max_speed_in_zones_m_s']:.3g} m/s ({kept})"
        )
    if r["outcome"] == "collided":
        lines.append(
            "  collided: the robot stayed in contact too long; each step into an obstacle was "
            "refused (the paper's rule: no translation, rotation goes on), so the disc never "
            "overlapped it and the margin stays >= 0"
        )
    return "\n".join(lines)


def _trajectory(result: SimResult) -> dict[str, list[Any]]:
    """The executed run, one entry per step, rounded to 1e-6."""
    t = result.trace

    def col(values: Any) -> list[float]:
        return [round(float(v), 6) for v in values]

    return {
        "t_s": col(t.t_s), "x_m": col(t.x_m), "y_m": col(t.y_m), "yaw_rad": col(t.yaw_rad),
        "v_mps": col(t.v_mps), "omega_radps": col(t.omega_radps),
        "contact": [bool(c) for c in t.contact],
    }  # fmt: skip


def _write_outputs(
    args: argparse.Namespace, nav: NavigationMap, result: SimResult, controller: str
) -> None:
    trace = result.trace
    if args.plot is not None or args.animate is not None:
        from clearnav.viz.animation import animate_run, plot_run

        title = f"{controller}: {result.outcome.value} in {result.time_s:.1f} s"
        if args.plot is not None:
            plot_run(nav, trace, args.plot, executed_clearance_m=result.clearance_m, title=title,
                     speed_cap_m_s=result.speed_cap_m_s,
                     replanned_paths_m=[q for _, q in result.swapped_paths])  # fmt: skip
        if args.animate is not None:
            animate_run(nav, trace, args.animate, title=title, speed=args.speed)
    if args.bag is not None:
        from clearnav.record import write_rosbag

        write_rosbag(args.bag, nav, trace)
