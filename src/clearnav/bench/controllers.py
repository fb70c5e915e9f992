"""Planners × controllers over the built-in scenarios: does the robot keep the plan's clearance?

The paper's limitation (PAPER.md §1): a fixed-lookahead follower cuts corners and
can spoil a safe plan. Each row plans with A* or Clearance A* (both keeping the
robot's disc clear, on the navigation map whose map edge is a wall), then follows the plan in the
simulator with one controller from the path's first cell, facing along the path.
Runs are deterministic: the same inputs give the same rows.

The default scenarios are Open World and the five clearance scenarios: the
paper's other three start in the map's corner cell (0, 0), where a 0.2 m robot
overlaps the map edge at 0.2 m per cell; asked for, they give ``start_blocked`` rows.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, cast

from clearnav import _validate
from clearnav._progress import ProgressCallback
from clearnav._records import record
from clearnav.control import CONTROLLERS, make_controller
from clearnav.errors import CellBlockedError, ParameterError, RequestError
from clearnav.grid.navmap import ClearanceParams, NavigationMap, navigation_map
from clearnav.maps.scenarios import (
    CLEARANCE_SCENARIOS,
    get_scenario,
    scenario_names,
)
from clearnav.planning import (
    PLANNERS,
    PenaltyParams,
    PlannerName,
    SearchParams,
    TieBreak,
    path_metrics,
    plan,
)
from clearnav.robot import RobotParams, RobotState
from clearnav.sim import SimParams, SimResult, SimTrace, simulate

__all__ = ["ControllerRow", "controller_table"]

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
        """The JSON record: the attributes, ``weight`` last and named ``lambda``."""
        return record(self, drop=("weight",), extra={"lambda": self.weight})


def controller_table(
    scenarios: Sequence[str] | None = None,
    *,
    planners: Sequence[str] = PLANNER_NAMES,
    weight: float = PenaltyParams().weight,
    tie_break: TieBreak = SearchParams.tie_break,
    controllers: Sequence[str] | None = None,
    robot_radius_m: float | None = None,
    clearance: ClearanceParams | None = None,
    sim: SimParams | None = None,
    controller_params: Mapping[str, Mapping[str, Any]] | None = None,
    traces: dict[tuple[str, str, str], SimTrace] | None = None,
    progress: ProgressCallback | None = None,
) -> tuple[ControllerRow, ...]:
    """Every scenario × planner × controller, as rows (see the module docstring).

    Parameters
    ----------
    scenarios : sequence of str, optional
        Built-in scenarios, with or without the ``scenario:`` prefix; None or empty
        (the default) for Open World and the five clearance scenarios.
    planners : sequence of str, default ("astar", "clearance-astar")
        Names from :data:`~clearnav.planning.PLANNERS`.
    weight : float, default 8.0
        λ of the planners that take a penalty (the path penalty), 0 to 1e6.
    tie_break : {"clearance", "none"}, default "clearance"
        A*'s choice among equally short paths (:class:`~clearnav.planning.SearchParams`).
    controllers : sequence of str, optional
        Names from :data:`~clearnav.control.CONTROLLERS`; None or empty (the
        default) for all four.
    robot_radius_m : float, optional
        Robot radius, metres: sizes the planners' floor, the controllers'
        collision check and the simulated footprint alike. None (the default) or 0
        takes each scenario's own robot, else the default robot (0.2 m).
    clearance : ClearanceParams, optional
        The navigation map's policy; default :class:`~clearnav.grid.ClearanceParams`.
    sim : SimParams, optional
        The simulation's settings; default :class:`~clearnav.sim.SimParams`.
    controller_params : mapping of str to mapping, optional
        A controller's name → keyword parameters of
        :func:`~clearnav.control.make_controller` (default: the controller's
        defaults; its ``goal_tolerance_m`` also decides when a run is reached).
        Entries of controllers not run are ignored.
    traces : dict, optional
        When given, each run's :class:`~clearnav.sim.SimTrace` is stored in it
        under ``(scenario, planner, controller)`` (for figures).
    progress : callable, optional
        ``progress(done, total)`` with the runs done, after each plan's runs.

    Returns
    -------
    tuple of ControllerRow
        Scenario-major, then planner, then controller, in the orders given. When
        the robot does not fit at the start or the goal, each controller gets a
        ``start_blocked`` row; a plan that finds no path gives no rows.

    Raises
    ------
    ParameterError
        An unknown scenario, planner or controller, a controller parameter that it
        does not take or that breaks its rule, ``weight`` outside its range, or a
        negative ``robot_radius_m``.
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
    chosen_planners: list[PlannerName] = []
    for p in planners:
        _validate.choice("planner", p, tuple(PLANNERS))
        chosen_planners.append(cast(PlannerName, p))
    chosen = tuple(controllers) if controllers else tuple(CONTROLLERS)
    for c in chosen:
        _validate.choice("controller", c, tuple(CONTROLLERS))
    settings = {c: dict((controller_params or {}).get(c, {})) for c in chosen}
    penalty = PenaltyParams(weight=weight)
    params = SimParams() if sim is None else sim
    rows: list[ControllerRow] = []
    total, done = len(names) * len(chosen_planners) * len(chosen), 0
    for name in names:
        s = get_scenario(name)
        radius = robot_radius_m or s.robot_radius_m or RobotParams().robot_radius_m
        nav = navigation_map(s.grid, clearance, robot_radius_m=radius)
        for planner in chosen_planners:
            search = SearchParams(planner=planner, tie_break=tie_break)
            rows += _planner_rows(nav, name, search, penalty, settings, params, traces)
            done += len(chosen)
            if progress is not None:
                progress(done, total)
    return tuple(rows)


@dataclass(frozen=True)
class _PlanFacts:
    """What every row of one plan shares."""

    scenario: str
    planner: str
    weight: float | None
    plan_length_m: float
    plan_min_clearance_m: float
    robot_radius_m: float

    def row(self, controller: str, run: SimResult | None) -> ControllerRow:
        """The row of one controller's run; ``None`` when the robot did not fit at the start."""
        nan = math.nan
        return ControllerRow(
            scenario=self.scenario, planner=self.planner, weight=self.weight,
            controller=controller,
            outcome="start_blocked" if run is None else run.outcome.value,
            time_s=nan if run is None else run.time_s,
            length_m=nan if run is None else run.length_m,
            contacts=0 if run is None else run.contacts,
            contact_time_s=nan if run is None else run.contact_time_s,
            min_clearance_m=nan if run is None else run.min_clearance_m,
            mean_clearance_m=nan if run is None else run.mean_clearance_m,
            min_margin_m=nan if run is None else run.min_margin_m,
            cross_track_mean_m=nan if run is None else run.cross_track_mean_m,
            cross_track_max_m=nan if run is None else run.cross_track_max_m,
            plan_length_m=self.plan_length_m, plan_min_clearance_m=self.plan_min_clearance_m,
            robot_radius_m=self.robot_radius_m,
        )  # fmt: skip


def _planner_rows(
    nav: NavigationMap,
    scenario: str,
    search: SearchParams,
    penalty: PenaltyParams,
    controllers: Mapping[str, Mapping[str, Any]],
    params: SimParams,
    traces: dict[tuple[str, str, str], SimTrace] | None,
) -> list[ControllerRow]:
    """One planner's plan on one scenario, followed by every controller."""
    planner = search.planner
    s = get_scenario(scenario)
    weight = penalty.weight if PLANNERS[planner].penalty else None
    nan = math.nan
    try:
        result = plan(nav, s.start_cell, s.goal_cell, search=search, penalty=penalty)
    except RequestError:
        # The robot does not fit at the start (or the goal): a row per controller says so.
        facts = _PlanFacts(scenario, planner, weight, nan, nan, nav.robot_radius_m)
        return [facts.row(c, None) for c in controllers]
    if not result.found:
        return []
    path = result.path_world_m
    pm = path_metrics(result.path_cells, nav.clearance)
    facts = _PlanFacts(scenario, planner, weight, result.length_m,
                       pm.min_clearance * nav.grid.resolution_m, nav.robot_radius_m)  # fmt: skip
    dx, dy = path[min(2, len(path) - 1)] - path[0]
    start = RobotState(x_m=path[0, 0], y_m=path[0, 1], yaw_rad=math.atan2(dy, dx))
    rows = []
    # Built before any run, so that a bad parameter fails before the work.
    built = {name: make_controller(name, world=nav, **kw) for name, kw in controllers.items()}
    for name, controller in built.items():
        try:
            run = simulate(nav, path, controller, start, params=params)
        except CellBlockedError:
            rows.append(facts.row(name, None))
            continue
        if traces is not None:
            traces[(scenario, planner, name)] = run.trace
        rows.append(facts.row(name, run))
    return rows
