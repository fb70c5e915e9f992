"""Stable replanning: the kept path is never illegal, and hysteresis stops route flips."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.errors import ParameterError
from clearnav.grid import OccupancyGrid
from clearnav.planning import GridPlanner
from clearnav.planning.replan import PathKeeper, ReplanParams, hausdorff_cells


def pillar() -> np.ndarray:
    """A hall with a square pillar in the middle: two routes of the same cost round it."""
    grid = np.zeros((41, 61), dtype=bool)
    grid[15:26, 25:36] = True
    return grid


def _flips(hysteresis: float) -> tuple[int, int]:
    grid = OccupancyGrid(pillar(), resolution_m=0.1)  # the robot stays within 0.3 m: on its path
    keeper = PathKeeper(GridPlanner(grid, "clearance-astar", weight=8.0),
                        ReplanParams(replan_hysteresis=hysteresis, flip_distance=0.3))  # fmt: skip
    # The robot jitters up and down across the pillar's axis while it waits to set off.
    for k in range(40):
        keeper.update((2, 20 + (1 if k % 2 else -1)), (58, 20))
    return keeper.flips, keeper.optional_flips


def test_without_hysteresis_the_route_flips_round_the_pillar_and_with_it_it_does_not() -> None:
    flips, optional = _flips(0.0)
    assert flips >= 30 and optional == flips  # every tick: the other side is cheaper
    assert _flips(0.05) == (0, 0)


def test_a_path_that_became_blocked_is_replaced_at_once() -> None:
    grid = pillar()
    planner = GridPlanner(grid, "astar")
    keeper = PathKeeper(planner, ReplanParams(replan_hysteresis=0.5))
    first = keeper.update((2, 20), (58, 20))
    cut = first.path_cells[len(first.path_cells) // 2]
    planner.mark_cells(blocked=[cut])
    d = keeper.update((2, 20), (58, 20))
    assert d.replaced and d.reason == "invalid"
    assert math.isfinite(planner.path_cost(d.path_cells))
    assert not (d.path_cells == cut).all(axis=1).any()


def test_a_new_goal_and_a_robot_far_off_its_path_take_the_new_plan() -> None:
    keeper = PathKeeper(GridPlanner(pillar(), "astar"))
    assert keeper.update((2, 20), (58, 20)).reason == "first"
    assert keeper.update((2, 20), (58, 2)).reason == "goal"
    assert keeper.update((2, 38), (58, 2)).reason == "left"
    kept = keeper.update((3, 38), (58, 2))
    assert kept.reason == "kept" and not kept.replaced and kept.distance_m == 0.0
    assert keeper.replans == 4 and keeper.replacements == 1


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), hysteresis=st.sampled_from([0.0, 0.05, 0.3]))
def test_the_path_followed_is_always_legal_on_the_map_of_its_tick(
    seed: int, hysteresis: float
) -> None:
    rng = np.random.default_rng(seed)
    grid = rng.random((24, 24)) < 0.15
    grid[0, 0] = grid[23, 23] = False
    planner = GridPlanner(grid, "clearance-astar", weight=4.0)
    keeper = PathKeeper(planner, ReplanParams(replan_hysteresis=hysteresis))
    robot = (0, 0)
    for _ in range(30):
        d = keeper.update(robot, (23, 23))
        if d.path_cells.shape[0] == 0:
            break
        assert math.isfinite(planner.path_cost(d.path_cells))
        assert tuple(d.path_cells[0]) == robot and tuple(d.path_cells[-1]) == (23, 23)
        if d.path_cells.shape[0] == 1:
            break
        robot = (int(d.path_cells[1][0]), int(d.path_cells[1][1]))
        # Something moves: a random cell off the robot and the goal closes or opens.
        cell = (int(rng.integers(0, 24)), int(rng.integers(0, 24)))
        if cell not in (robot, (23, 23)):
            if rng.random() < 0.7:
                planner.mark_cells(blocked=[cell])
            else:
                planner.mark_cells(free=[cell])


def test_hausdorff_and_the_parameters() -> None:
    a = np.array([[0, 0], [5, 0]])
    assert hausdorff_cells(a, np.array([[0, 0], [5, 3]])) == 3.0
    assert hausdorff_cells(a, np.empty((0, 2), dtype=np.int64)) == 0.0
    with pytest.raises(ParameterError, match="replan_hysteresis"):
        ReplanParams(replan_hysteresis=1.0)
    with pytest.raises(ParameterError, match="flip_distance"):
        ReplanParams(flip_distance=0.0)
    with pytest.raises(ParameterError, match="planner must be a GridPlanner"):
        PathKeeper(pillar())  # type: ignore[arg-type]
