"""Every controller in closed loop on the paper's Open World and the clearance scenarios.

Paths come from Clearance A* (λ = 8, path penalty) on the navigation map of the
robot (its disc kept clear of obstacle edges; the map border is an obstacle). The
robot starts at the path start, facing along it; the footprint is exact.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
from numpy.typing import NDArray

from clearnav.control import CONTROLLERS, make_controller
from clearnav.grid import NavigationMap, OccupancyGrid, navigation_map
from clearnav.maps import CLEARANCE_SCENARIOS, get_scenario
from clearnav.planning import clearance_astar
from clearnav.sim import RobotState, SimOutcome, SimParams, SimResult, simulate

PAPER_ROBOT_RADIUS_M = 0.2


@cache
def planned(name: str) -> tuple[NavigationMap, NDArray[np.float64]]:
    sc = get_scenario(name)
    nav = navigation_map(sc.grid, robot_radius_m=sc.robot_radius_m or PAPER_ROBOT_RADIUS_M)
    plan = clearance_astar(nav, sc.start_cell, sc.goal_cell)
    assert plan.found, name
    return nav, plan.path_world_m


def run(name: str, controller: str) -> SimResult:
    nav, path = planned(name)
    k = min(5, len(path) - 1)
    yaw = math.atan2(path[k, 1] - path[0, 1], path[k, 0] - path[0, 0])
    ctrl = make_controller(controller, world=nav)
    start = RobotState(x_m=float(path[0, 0]), y_m=float(path[0, 1]), yaw_rad=yaw)
    return simulate(nav, path, ctrl, start, params=SimParams())


@pytest.mark.parametrize("controller", list(CONTROLLERS))
@pytest.mark.parametrize("scenario", ["open-world", *CLEARANCE_SCENARIOS])
def test_reaches_the_goal_without_contact(scenario: str, controller: str) -> None:
    res = run(scenario, controller)
    assert res.outcome is SimOutcome.REACHED, res.summary()
    assert res.contacts == 0 and res.contact_time_s == 0.0
    assert res.min_margin_m > 0.05  # every run keeps at least 5 cm between robot and obstacle
    assert res.cross_track_max_m < 0.2
    assert len(res.trace) == round(res.time_s / 0.05) + 1


def corner_path() -> NDArray[np.float64]:
    """4 m east then 4 m north, points every 5 cm: one 90° corner at (5, 1)."""
    east = np.column_stack([np.linspace(1.0, 5.0, 81), np.full(81, 1.0)])
    north = np.column_stack([np.full(80, 5.0), np.linspace(1.05, 5.0, 80)])
    return np.vstack([east, north])


@cache
def corner_runs() -> dict[str, SimResult]:
    grid = OccupancyGrid(np.zeros((130, 130), dtype=bool), resolution_m=0.05)
    start = RobotState(x_m=1.0, y_m=1.0, yaw_rad=0.0)
    return {
        name: simulate(
            grid,
            corner_path(),
            make_controller(name, world=navigation_map(grid, robot_radius_m=0.2)),
            start,
        )
        for name in CONTROLLERS
    }


def test_paper_follower_cuts_the_corner_more_than_the_adaptive() -> None:
    runs = corner_runs()
    assert all(r.outcome is SimOutcome.REACHED for r in runs.values())
    paper = runs["paper"].cross_track_max_m
    # The paper's fixed 0.6 m carrot starts the turn 0.6 m early; the adaptive
    # lookahead shrinks to its 0.3 m minimum there and cuts half as deep.
    assert paper > 0.14
    assert runs["adaptive"].cross_track_max_m < 0.6 * paper


def test_regulated_at_nav2_defaults_cuts_deeper_than_the_paper() -> None:
    """Not the ordering one might expect, and a faithful Nav2 behaviour.

    With the curvature regulation, v = v_des·r/r_min for a radius r < r_min, so
    ω = v·κ = v_des/r_min = 0.5/0.9 ≈ 0.56 rad/s whatever the curvature: the turn
    is capped at a radius of about 0.6 m at 0.34 m/s. The velocity-scaled carrot
    (0.5 to 0.75 m) never gets 45° off the heading, so rotate-to-heading does not
    step in. The paper's follower turns at up to 1.2 rad/s and cuts less.
    """
    runs = corner_runs()
    regulated = runs["regulated"]
    assert regulated.trace.cmd_omega_radps.max() == pytest.approx(0.5 / 0.9, rel=1e-6)
    assert regulated.cross_track_max_m > runs["paper"].cross_track_max_m


# The paper's follower aims at a path *point* (the first vertex past its lookahead,
# as the paper's node does), so it needs a dense path; the others walk segments.
@pytest.mark.parametrize("name", sorted(set(CONTROLLERS) - {"paper"}))
def test_a_sparse_path_of_long_segments_is_followed_round_its_corners(name: str) -> None:
    # Three long segments. The tracker once searched only the segment it was on when
    # that segment was longer than its search window, pinned the robot to its end
    # and sent it off the path after the corner.
    occ = np.zeros((120, 160), dtype=bool)
    nav = navigation_map(OccupancyGrid(occ, resolution_m=0.05), robot_radius_m=0.2)
    path = np.array([[0.5, 0.5], [6.0, 0.5], [6.0, 5.0], [1.0, 5.5]])
    start = RobotState(x_m=0.5, y_m=0.5, yaw_rad=0.0)
    run = simulate(nav, path, make_controller(name, world=nav), start,
                   params=SimParams(max_time_s=200.0))  # fmt: skip
    assert run.outcome.value == "reached", (run.outcome, run.cross_track_max_m)
    assert run.cross_track_max_m < 0.5
