"""Replanning to the same goal: the cost-to-go field gives fresh plans' costs, in O(path)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.grid import OccupancyGrid, navigation_map
from clearnav.planning import GridPlanner, PlanStatus
from tests.support.oracles import path_is_legal
from tests.support.strategies import grids_with_endpoints

CONFIGS = [
    dict(planner="astar"),
    dict(planner="astar", jump_points="off"),
    dict(planner="dijkstra"),
    dict(planner="clearance-astar", weight=8.0),
    dict(planner="clearance-astar", weight=2.0, penalty="inflation"),
    dict(planner="astar", connectivity=4),
]


@settings(max_examples=150, deadline=None)
@given(grids_with_endpoints(max_side=20, max_density=0.35), st.sampled_from(range(len(CONFIGS))),
       st.integers(0, 2**32 - 1))  # fmt: skip
def test_replans_equal_fresh_plans_in_cost(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], which: int, seed: int
) -> None:
    grid, start, goal = case
    options = CONFIGS[which]
    cached = GridPlanner(grid, **options)  # type: ignore[arg-type]
    fresh = GridPlanner(grid, cache_goal=False, **options)  # type: ignore[arg-type]
    free = np.argwhere(~grid)
    rng = np.random.default_rng(seed)
    starts = [start] + [tuple(int(v) for v in free[rng.integers(len(free))][::-1])
                        for _ in range(4)]  # fmt: skip
    conn = options.get("connectivity", 8)
    for s in starts:
        a = cached.plan(s, goal)
        b = fresh.plan(s, goal)
        assert a.status is b.status
        if a.found:
            assert a.cost == pytest.approx(b.cost, rel=1e-12, abs=1e-9)
            assert tuple(a.path_cells[0]) == s and tuple(a.path_cells[-1]) == goal
            assert path_is_legal(grid, a.path_cells, conn, False)


def test_the_field_is_built_on_the_second_query_and_walked_after() -> None:
    occ = np.zeros((120, 160), dtype=bool)
    occ[20:100, 80] = True
    nav = navigation_map(OccupancyGrid(occ, resolution_m=0.05), robot_radius_m=0.2)
    p = GridPlanner(nav, "clearance-astar", weight=8.0)
    goal = (150, 60)
    first = p.plan((10, 60), goal)
    second = p.plan((12, 58), goal)  # computes the field: it settles the whole map
    third = p.plan((30, 30), goal)  # walks down it
    assert first.found and second.found and third.found
    reachable = int(np.count_nonzero(nav.passable))
    assert second.expansions >= reachable - 10
    assert third.expansions == len(third.path_cells) - 1  # steps walked
    fresh = GridPlanner(nav, "clearance-astar", weight=8.0, cache_goal=False).plan((30, 30), goal)
    assert third.cost == pytest.approx(fresh.cost, rel=1e-12)
    # A new goal drops the field; a budget bypasses it.
    assert (
        p.plan((30, 30), (150, 100)).expansions
        == GridPlanner(nav, "clearance-astar", weight=8.0, cache_goal=False)
        .plan((30, 30), (150, 100))
        .expansions
    )
    limited = p.plan((30, 30), (150, 100), max_expansions=5)
    assert limited.status is PlanStatus.EXPANSION_LIMIT


def test_the_priority_penalty_and_an_unreachable_start_never_use_a_wrong_field() -> None:
    occ = np.zeros((30, 30), dtype=bool)
    occ[:, 15] = True  # two halves
    p = GridPlanner(occ, "clearance-astar", weight=8.0, penalty="priority")
    for _ in range(3):
        assert p.plan((2, 2), (5, 20)).found
    assert p._field is not None and p._field.dist is None  # not optimal: searched each time
    q = GridPlanner(occ, "astar")
    for _ in range(3):
        assert q.plan((2, 2), (20, 20)).status is PlanStatus.NO_PATH
    assert q._field is not None and q._field.dist is not None  # built, and +inf at the start


def test_a_budget_that_covers_the_map_uses_the_field_and_a_smaller_one_searches() -> None:
    occ = np.zeros((40, 50), dtype=bool)
    occ[5:35, 25] = True
    p = GridPlanner(occ, "clearance-astar", weight=8.0)
    goal = (45, 20)
    cells = int(np.count_nonzero(~occ))
    p.plan((2, 20), goal, max_expansions=cells)
    built = p.plan((3, 20), goal, max_expansions=cells)  # settles every cell: within the budget
    assert built.found and built.expansions == cells
    walked = p.plan((2, 2), goal, max_expansions=cells)
    assert walked.found and walked.expansions == len(walked.path_cells) - 1
    # A smaller budget means a search of that size, field or not.
    assert p.plan((2, 2), goal, max_expansions=5).status is PlanStatus.EXPANSION_LIMIT
    fresh = GridPlanner(occ, "clearance-astar", weight=8.0, cache_goal=False).plan((2, 2), goal)
    assert walked.cost == pytest.approx(fresh.cost, rel=1e-12)
    # A budget short of the map never builds it.
    q = GridPlanner(occ, "clearance-astar", weight=8.0)
    q.plan((2, 20), goal, max_expansions=cells - 1)
    q.plan((3, 20), goal, max_expansions=cells - 1)
    assert q._field is not None and q._field.dist is None
