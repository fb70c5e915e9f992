"""Planners × controllers over the built-in scenarios: does the robot keep the plan's clearance?

The paper's limitation (PAPER.md §1): a fixed-lookahead follower cuts corners and
can spoil a safe plan. Each row plans with A* or Clearance A* (both at the robot's
d_min, on a clearance map whose map edge is a wall), then follows the plan in the
simulator with one controller from the path's first cell, facing along the path.
Runs are deterministic: the same inputs give the same rows.

The default scenarios are Open World and the five clearance scenarios: the
paper's other three start in the map's corner cell (0, 0), where a 0.2 m robot
overlaps the map edge at 0.2 m per cell; asked for, they give ``start_blocked`` rows.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

from clearnav import _validate
from clearnav.control import CONTROLLERS, make_controller
from clearnav.errors import CellBlockedError, ParameterError
from clearnav.grid.clearance import clearance_map, d_min_from_radius
from clearnav.maps.scenarios import (
    CLEARANCE_SCENARIOS,
    get_scenario,
    scenario_names,
)
from clearnav.planning import clearance_astar, path_metrics
from clearnav.robot import FootprintModel, RobotState
from clearnav.sim import SimParams, SimTrace, simulate

__all__ = ["DEFAULT_RADIUS_M", "ControllerRow", "controller_table"]

DEFAULT_RADIUS_M = 0.2  # the robot of the paper's scenarios (the clearance ones carry their own)
PLANNER_NAMES = ("astar", "clearance-astar")


@dataclass(frozen=True)
class ControllerRow:
    """One closed-loop run; lengths and clearances in metres, times in seconds."""

    scenario: str
    planner: str
    weight: float | None
    controller: str
    outcome: str
    time_s: float
    length_m: float
    contacts: int
    contact_time_s: float
    min_clearance_m: float
    mean_clearance_m: float
    min_margin_m: float
    cross_track_mean_m: float
    cross_track_max_m: float
    plan_length_m: float
    plan_min_clearance_m: float
    robot_radius_m: float

    def as_dict(self) -> dict[str, object]:
        out = asdict(self)
        out["lambda"] = out.pop("weight")
        return out


def _blocked_row(
    scenario: str,
    planner: str,
    weight: float,
    controller: str,
    plan_length_m: float,
    plan_min_clearance_m: float,
    radius: float,
) -> ControllerRow:
    nan = math.nan
    return ControllerRow(
        scenario=scenario, planner=planner, weight=None if planner == "astar" else weight,
        controller=controller, outcome="start_blocked", time_s=nan, length_m=nan, contacts=0,
        contact_time_s=nan, min_clearance_m=nan, mean_clearance_m=nan, min_margin_m=nan,
        cross_track_mean_m=nan, cross_track_max_m=nan, plan_length_m=plan_length_m,
        plan_min_clearance_m=plan_min_clearance_m, robot_radius_m=radius,
    )  # fmt: skip


def controller_table(
    scenarios: Sequence[str] | None = None,
    *,
    planners: Sequence[str] = PLANNER_NAMES,
    weight: float = 8.0,
    controllers: Sequence[str] | None = None,
    footprint: FootprintModel = "exact",
    max_time_s: float = 120.0,
    traces: dict[tuple[str, str, str], SimTrace] | None = None,
) -> tuple[ControllerRow, ...]:
    """Every scenario × planner × controller, as rows (see the module docstring).

    When ``traces`` is given, each run's :class:`~clearnav.sim.SimTrace` is stored
    in it under ``(scenario, planner, controller)`` (for figures).
    """
    names = (
        tuple(n.removeprefix("scenario:") for n in scenarios)
        if scenarios
        else ("open-world", *CLEARANCE_SCENARIOS)
    )
    for n in names:
        if n not in scenario_names():
            raise ParameterError(
                f"unknown scenario {n!r}; valid names are {', '.join(scenario_names())}"
            )
    for p in planners:
        _validate.choice("planner", p, PLANNER_NAMES)
    chosen = tuple(controllers) if controllers else tuple(CONTROLLERS)
    for c in chosen:
        _validate.choice("controller", c, tuple(CONTROLLERS))
    lam = _validate.non_negative("weight", weight)
    rows = []
    for name in names:
        s = get_scenario(name)
        g = s.grid
        radius = s.robot_radius_m or DEFAULT_RADIUS_M
        d_min = d_min_from_radius(radius, g.resolution_m)
        cmap = clearance_map(g, border_is_obstacle=True)
        params = SimParams(robot_radius_m=radius, footprint=footprint, max_time_s=max_time_s)
        for planner in planners:
            w = 0.0 if planner == "astar" else lam
            plan = clearance_astar(
                g, s.start_cell, s.goal_cell, weight=w, min_clearance=d_min, clearance=cmap
            )
            if not plan.found:
                continue
            path = plan.path_world_m
            pm = path_metrics(plan.path_cells, cmap)
            dx, dy = path[min(2, len(path) - 1)] - path[0]
            start = RobotState(x_m=path[0, 0], y_m=path[0, 1], yaw_rad=math.atan2(dy, dx))
            for controller_name in chosen:
                controller = make_controller(controller_name, grid=g, clearance=cmap)
                try:
                    r = simulate(g, path, controller, start, params=params, clearance=cmap)
                    if traces is not None:
                        traces[(name, planner, controller_name)] = r.trace
                except CellBlockedError:
                    rows.append(_blocked_row(name, planner, w, controller_name, plan.length_m,
                                             pm.min_clearance * g.resolution_m, radius))  # fmt: skip
                    continue
                rows.append(
                    ControllerRow(
                        scenario=name,
                        planner=planner,
                        weight=None if planner == "astar" else lam,
                        controller=controller_name,
                        outcome=r.outcome.value,
                        time_s=r.time_s,
                        length_m=r.length_m,
                        contacts=r.contacts,
                        contact_time_s=r.contact_time_s,
                        min_clearance_m=r.min_clearance_m,
                        mean_clearance_m=r.mean_clearance_m,
                        min_margin_m=r.min_margin_m,
                        cross_track_mean_m=r.cross_track_mean_m,
                        cross_track_max_m=r.cross_track_max_m,
                        plan_length_m=plan.length_m,
                        plan_min_clearance_m=pm.min_clearance * g.resolution_m,
                        robot_radius_m=radius,
                    )
                )
    return tuple(rows)
