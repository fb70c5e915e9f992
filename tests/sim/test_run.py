"""Closed-loop runs: the contact rule, outcomes, figures and bad input."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
from numpy.typing import ArrayLike

from clearnav.control import ControlOutput
from clearnav.errors import CellBlockedError, OutOfBoundsError, ParameterError
from clearnav.grid import OccupancyGrid, navigation_map
from clearnav.robot import RobotParams
from clearnav.sim import (
    DiffDriveLimits,
    Replanner,
    RobotState,
    SimOutcome,
    SimParams,
    VelocityCommand,
    cross_track_errors,
    simulate,
)


class Scripted:
    """A controller that always sends the same command."""

    def __init__(self, v: float, w: float, goal_tolerance_m: float = 0.25) -> None:
        self.command = VelocityCommand(v, w)
        self.goal_tolerance_m = goal_tolerance_m
        self.resets = 0

    def reset(self) -> None:
        self.resets += 1

    def compute(self, state: RobotState, path_world_m: ArrayLike) -> ControlOutput:
        return ControlOutput(self.command, None)


def walled(res: float = 0.05) -> OccupancyGrid:
    occ = np.zeros((80, 80), dtype=bool)
    occ[:, 60] = True  # wall face at x = 3.0 m
    return OccupancyGrid(occ, resolution_m=res)


FAR_GOAL = np.array([[1.0, 2.0], [3.9, 2.0]])  # behind the wall: never reached


@pytest.mark.parametrize("model", ["exact", "sampled"])
def test_driving_at_a_wall_stops_at_it_turns_and_counts_the_contact(model: str) -> None:
    ctrl = Scripted(0.5, 0.3)
    start = RobotState(x_m=1.8, y_m=2.0, yaw_rad=-0.3)
    params = SimParams(footprint=model, max_time_s=8.0, max_contact_time_s=5.0,  # type: ignore[arg-type]
                       stuck_time_s=6.0)  # fmt: skip
    res = simulate(walled(), FAR_GOAL, ctrl, start, params=params)
    tr = res.trace
    assert ctrl.resets == 1
    assert res.contacts >= 1 and res.contact_time_s > 0
    hit = np.nonzero(tr.contact)[0]
    assert hit.size > 0
    k = int(hit[0])
    # Translation zeroed at the rejected step, heading still updated.
    assert (tr.x_m[k], tr.y_m[k]) == (tr.x_m[k - 1], tr.y_m[k - 1])
    assert tr.yaw_rad[k] != tr.yaw_rad[k - 1]
    assert tr.v_mps[k] == 0.0
    # It stopped at the wall: never past x = 3.0 - radius, and within one step of it.
    assert np.all(tr.x_m + 0.2 <= 3.0 + 1e-9) or model == "sampled"
    assert 3.0 - 0.2 - tr.x_m[k] < 0.5 * 0.05 + 0.01
    assert res.min_margin_m >= -1e-9 or model == "sampled"


def test_continuous_contact_ends_as_collided() -> None:
    res = simulate(walled(), FAR_GOAL, Scripted(0.5, 0.0), RobotState(x_m=2.0, y_m=2.0, yaw_rad=0.0),
                   params=SimParams(max_contact_time_s=1.0))  # fmt: skip
    assert res.outcome is SimOutcome.COLLIDED
    assert res.contacts == 1
    assert res.contact_time_s == pytest.approx(1.05)
    assert res.trace.cmd_v_mps[-1] == 0.0


def test_no_motion_is_stuck_and_budget_is_timed_out() -> None:
    start = RobotState(x_m=1.0, y_m=2.0, yaw_rad=0.0)
    res = simulate(
        walled(), FAR_GOAL, Scripted(0.0, 1.0), start, params=SimParams(stuck_time_s=2.0)
    )
    assert res.outcome is SimOutcome.STUCK
    assert res.time_s == pytest.approx(2.0)
    res = simulate(walled(), FAR_GOAL, Scripted(0.05, 0.5), start, params=SimParams(max_time_s=3.0))
    assert res.outcome is SimOutcome.TIMED_OUT
    assert res.time_s == pytest.approx(3.0)
    assert len(res.trace) == 61


def test_reached_within_tolerance_and_figures() -> None:
    path = np.array([[1.0, 2.0], [2.0, 2.0]])
    res = simulate(
        walled(), path, Scripted(0.5, 0.0), RobotState(x_m=1.0, y_m=2.0, yaw_rad=0.0, v_mps=0.5)
    )
    assert res.outcome is SimOutcome.REACHED and res.goal_tolerance_m == 0.25
    assert 2.0 - 0.25 < res.trace.x_m[-1] < 2.0 - 0.25 + 0.5 * 0.05  # the first step inside
    assert res.length_m == pytest.approx(res.trace.x_m[-1] - 1.0)
    assert res.cross_track_max_m == pytest.approx(0.0, abs=1e-12)
    assert res.contacts == 0 and res.contact_time_s == 0.0
    # Clearance: the map edge x = 0 is 1.0 m from the start, the wall face x = 3.0
    # 1.225 m from the end, the edges y = 0 and y = 4 2.0 m away.
    assert res.min_clearance_m == pytest.approx(1.0)
    assert res.min_margin_m == pytest.approx(res.min_clearance_m - 0.2)
    assert res.summary()["outcome"] == "reached"
    assert np.isnan(res.trace.lookahead_m).all()


def test_the_goal_tolerance_is_the_controllers() -> None:
    path = np.array([[1.0, 2.0], [2.0, 2.0]])
    start = RobotState(x_m=1.0, y_m=2.0, yaw_rad=0.0, v_mps=0.5)
    for tolerance in (0.1, 0.6):
        res = simulate(walled(), path, Scripted(0.5, 0.0, tolerance), start)
        assert res.outcome is SimOutcome.REACHED and res.goal_tolerance_m == tolerance
        assert 2.0 - tolerance < res.trace.x_m[-1] < 2.0 - tolerance + 0.5 * 0.05
    # The simulator has no tolerance of its own to disagree with the controller's.
    assert "goal_tolerance_m" not in {f.name for f in dataclasses.fields(SimParams)}


@pytest.mark.parametrize("tolerance", [None, 0.0, -0.1, math.nan, True])
def test_a_controller_without_a_usable_goal_tolerance_is_refused(tolerance: object) -> None:
    ctrl = Scripted(0.5, 0.0)
    if tolerance is None:
        del ctrl.goal_tolerance_m
    else:
        ctrl.goal_tolerance_m = tolerance  # type: ignore[assignment]
    with pytest.raises(ParameterError, match="goal_tolerance_m"):
        simulate(walled(), FAR_GOAL, ctrl, RobotState(x_m=1.0, y_m=2.0, yaw_rad=0.0))


def test_cross_track_errors_against_brute_force() -> None:
    rng = np.random.default_rng(3)
    path = rng.random((7, 2)) * 4
    pts = rng.random((300, 2)) * 4
    got = cross_track_errors(pts, path, chunk=64)
    dense = np.concatenate([a + np.linspace(0, 1, 4001)[:, None] * (b - a)
                            for a, b in itertools.pairwise(path)])  # fmt: skip
    want = np.min(
        np.hypot(pts[:, None, 0] - dense[None, :, 0], pts[:, None, 1] - dense[None, :, 1]), axis=1
    )
    assert np.all(got <= want + 1e-12) and np.all(want - got < 2e-3)


def test_bad_input() -> None:
    grid = walled()
    ok = RobotState(x_m=1.0, y_m=2.0, yaw_rad=0.0)
    ctrl = Scripted(0.0, 0.0)
    with pytest.raises(ParameterError, match="empty"):
        simulate(grid, np.empty((0, 2)), ctrl, ok)
    with pytest.raises(ParameterError, match=r"\(N, 2\)"):
        simulate(grid, [1.0, 2.0], ctrl, ok)
    with pytest.raises(ParameterError, match="NaN"):
        simulate(grid, [[1.0, math.nan]], ctrl, ok)
    with pytest.raises(CellBlockedError, match=r"start pose \(3.02 m, 2 m.*inside an obstacle"):
        simulate(grid, FAR_GOAL, ctrl, RobotState(x_m=3.02, y_m=2.0, yaw_rad=0.0))
    with pytest.raises(CellBlockedError, match="overlapping"):
        simulate(grid, FAR_GOAL, ctrl, RobotState(x_m=2.9, y_m=2.0, yaw_rad=0.0))
    with pytest.raises(OutOfBoundsError, match="outside the map"):
        simulate(grid, FAR_GOAL, ctrl, RobotState(x_m=-1.0, y_m=2.0, yaw_rad=0.0))
    with pytest.raises(ParameterError, match="params"):
        simulate(grid, FAR_GOAL, ctrl, ok, params=DiffDriveLimits())  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("field", "value"),
    [("dt_s", 0.0), ("dt_s", -0.05), ("dt_s", math.nan), ("max_time_s", 0.0),
     ("stuck_time_s", 0.0), ("max_contact_time_s", -1.0),
     ("footprint", "square"), ("rim_points", 0)],
)  # fmt: skip
def test_bad_sim_params_name_the_field(field: str, value: object) -> None:
    with pytest.raises(ParameterError, match=field):
        SimParams(**{field: value})  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("field", "value"), [("robot_radius_m", -0.2), ("robot_radius_m", math.nan), ("limits", 3.0)]
)
def test_bad_robot_params_name_the_field(field: str, value: object) -> None:
    with pytest.raises(ParameterError, match=field):
        RobotParams(**{field: value})  # type: ignore[arg-type]


def test_the_robot_must_be_the_navigation_maps() -> None:
    nav = navigation_map(walled(), robot_radius_m=0.2)
    start = RobotState(x_m=1.0, y_m=2.0, yaw_rad=0.0)
    with pytest.raises(ParameterError, match=r"built for a robot of radius 0\.2 m"):
        simulate(nav, FAR_GOAL, Scripted(0.0, 0.0), start, robot=RobotParams(robot_radius_m=0.3))
    with pytest.raises(ParameterError, match="radius > 0"):
        simulate(navigation_map(walled()), FAR_GOAL, Scripted(0.0, 0.0), start)


def test_runs_too_long_to_record_are_refused() -> None:
    from clearnav.sim.run import MAX_STEPS

    with pytest.raises(ParameterError, match="exceeds the limit"):
        SimParams(dt_s=1e-6, max_time_s=120.0)
    SimParams(dt_s=0.05, max_time_s=0.05 * MAX_STEPS)  # exactly at the limit is fine


def test_a_replanner_is_asked_every_period_and_its_paths_are_followed() -> None:
    start = RobotState(x_m=1.0, y_m=2.0, yaw_rad=0.0, v_mps=0.5)
    path = np.array([[1.0, 2.0], [2.5, 2.0]])
    asked: list[float] = []

    def never(state: RobotState, time_s: float) -> None:
        asked.append(time_s)

    plain = simulate(walled(), path, Scripted(0.5, 0.0), start)
    kept = simulate(walled(), path, Scripted(0.5, 0.0), start,
                    replanner=Replanner(never, period_s=0.5))  # fmt: skip
    # A replanner that keeps the path changes nothing but the counts.
    assert np.array_equal(kept.trace.x_m, plain.trace.x_m) and kept.outcome is plain.outcome
    assert kept.replans == len(asked) == int(plain.time_s / 0.5 + 1e-9)
    assert asked == pytest.approx([0.5 * (i + 1) for i in range(len(asked))])
    assert kept.path_swaps == 0 and kept.swapped_paths == ()
    # At 1 s the robot (x = 1.5 m) is given a path 0.2 m to its side: the controller
    # is reset, the goal is the new path's end, and the cross-track error of every
    # pose after the swap is to the new path.
    side = np.array([[1.0, 2.2], [2.5, 2.2]])
    controller = Scripted(0.5, 0.0)

    def once(state: RobotState, time_s: float) -> np.ndarray | None:
        return side if time_s == pytest.approx(1.0) else None

    swapped = simulate(walled(), path, controller, start, replanner=Replanner(once, 0.5))
    assert swapped.path_swaps == 1 and controller.resets == 2
    ((t_swap, taken),) = swapped.swapped_paths
    assert t_swap == pytest.approx(1.0) and np.array_equal(taken, side)
    assert np.array_equal(swapped.trace.path_world_m, path)  # the trace keeps the plan
    # Reached at the side path's end, 0.2 m off the line the robot drives on.
    assert swapped.outcome is SimOutcome.REACHED
    assert math.hypot(swapped.trace.x_m[-1] - 2.5, 0.2) < 0.25 < math.hypot(
        swapped.trace.x_m[-2] - 2.5, 0.2)  # fmt: skip
    assert swapped.cross_track_max_m == pytest.approx(0.2)
    assert swapped.cross_track_mean_m > 0.1


@pytest.mark.parametrize("period", [0.0, -1.0, math.nan, math.inf, True, "1"])
def test_a_replanner_needs_a_positive_period_and_a_callable(period: object) -> None:
    with pytest.raises(ParameterError, match="period_s"):
        Replanner(lambda s, t: None, period)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="callable"):
        Replanner(42, 1.0)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="Replanner"):
        simulate(walled(), FAR_GOAL, Scripted(0.5, 0.0), RobotState(x_m=1.0, y_m=2.0, yaw_rad=0.0),
                 replanner=lambda s, t: None)  # type: ignore[arg-type]  # fmt: skip
