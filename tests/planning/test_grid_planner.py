"""GridPlanner: the map-dependent work done once, every query as the one-shot function's."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from clearnav.errors import CellBlockedError, ParameterError
from clearnav.planning import (
    GridPlanner,
    PlanStatus,
    astar,
    bfs,
    clearance_astar,
    dijkstra,
    greedy_best_first,
)
from tests.support.strategies import grids_with_endpoints

ONE_SHOT = {
    "astar": astar,
    "dijkstra": dijkstra,
    "bfs": bfs,
    "gbfs": greedy_best_first,
    "clearance-astar": clearance_astar,
}


@given(grids_with_endpoints(), st.sampled_from(sorted(ONE_SHOT)), st.sampled_from([4, 8]))
def test_every_query_equals_the_one_shot_function(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], planner: str, conn: int
) -> None:
    grid, start, goal = case
    one = ONE_SHOT[planner](grid, start, goal, connectivity=conn)
    many = GridPlanner(grid, planner, connectivity=conn).plan(start, goal)
    assert many.status == one.status
    assert many.path_cells.tolist() == one.path_cells.tolist()
    assert many.cost == one.cost and many.expansions == one.expansions
    assert many.optimal == one.optimal


def test_repeated_queries_and_options() -> None:
    grid = np.zeros((30, 40), dtype=bool)
    grid[10:20, 15] = True
    planner = GridPlanner(grid, "clearance-astar", weight=4.0, min_clearance=1.5,
                          penalty="priority")  # fmt: skip
    assert planner.prep_ms >= 0.0 and planner.grid.shape == (30, 40)
    for start, goal in (((2, 2), (37, 27)), ((5, 15), (30, 15)), ((37, 2), (2, 27))):
        r = planner.plan(start, goal)
        ref = clearance_astar(grid, start, goal, weight=4.0, min_clearance=1.5, penalty="priority")
        assert r.path_cells.tolist() == ref.path_cells.tolist()
    assert planner.plan((2, 2), (37, 27), max_expansions=2).status is PlanStatus.EXPANSION_LIMIT
    with pytest.raises(CellBlockedError):
        planner.plan((15, 12), (0, 0))


@pytest.mark.parametrize(
    ("planner", "options", "fragment"),
    [
        ("rrt", {}, "planner must be one of"),
        ("astar", {"weight": 2.0}, "planner 'astar' takes no weight"),
        ("dijkstra", {"heuristic": "octile"}, "takes no heuristic"),
        ("clearance-astar", {"weight": -1.0}, "weight"),
        ("gbfs", {"heuristic": "zero"}, "no direction"),
    ],
)
def test_bad_configuration(planner: str, options: dict[str, object], fragment: str) -> None:
    with pytest.raises(ParameterError, match=fragment):
        GridPlanner(np.zeros((3, 3), dtype=bool), planner, **options)
