"""Jump point search: the same optimal cost as A* and the Dijkstra oracle, every step legal."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
from clearnav.planning import GridPlanner, PlanStatus, SearchParams, astar, plan
from tests.support.oracles import dijkstra_cost, path_is_legal
from tests.support.strategies import grids_with_endpoints


@settings(max_examples=300, deadline=None)
@given(grids_with_endpoints(max_side=24, max_density=0.5), st.sampled_from(["octile", "euclidean",
                                                                             "zero"]))  # fmt: skip
def test_jps_cost_equals_astar_and_the_oracle(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], heuristic: str
) -> None:
    grid, start, goal = case
    jps = astar(grid, start, goal, heuristic=heuristic, jump_points="on")  # type: ignore[arg-type]
    cells = astar(grid, start, goal, heuristic=heuristic, jump_points="off")  # type: ignore[arg-type]
    expected = dijkstra_cost(grid, start, goal, connectivity=8, corner_cutting=False)
    if math.isinf(expected):
        assert jps.status is cells.status is PlanStatus.NO_PATH
        return
    assert jps.found and jps.optimal
    assert jps.cost == pytest.approx(expected, abs=1e-9)
    assert jps.cost == pytest.approx(cells.cost, abs=1e-9)
    assert jps.length_cells == pytest.approx(jps.cost, abs=1e-9)
    assert path_is_legal(grid, jps.path_cells, 8, False)
    assert tuple(jps.path_cells[0]) == start and tuple(jps.path_cells[-1]) == goal


@settings(max_examples=150, deadline=None)
@given(grids_with_endpoints(max_side=24, max_density=0.3), st.sampled_from([1.0, 1.5, 2.0, 2.5]))
def test_jps_keeps_a_clearance_floor_with_the_same_cost(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], d_min: float
) -> None:
    grid, start, goal = case
    nav = navigation_map(OccupancyGrid(grid), ClearanceParams(d_min=d_min, border="open"))
    passable = nav.passable
    if not (passable[start[1], start[0]] and passable[goal[1], goal[0]]):
        return
    jps = plan(nav, start, goal, search=SearchParams(planner="astar", jump_points="on"))
    cells = plan(nav, start, goal, search=SearchParams(planner="astar", jump_points="off"))
    dij = plan(nav, start, goal, search=SearchParams(planner="dijkstra", jump_points="on"))
    expected = dijkstra_cost(~passable, start, goal, connectivity=8, corner_cutting=False)
    assert jps.status is cells.status is dij.status
    if math.isinf(expected):
        assert not jps.found
        return
    assert jps.cost == pytest.approx(expected, abs=1e-9) and dij.cost == pytest.approx(expected)
    assert cells.cost == pytest.approx(expected, abs=1e-9)
    assert passable[jps.path_cells[:, 1], jps.path_cells[:, 0]].all()
    assert path_is_legal(~passable, jps.path_cells, 8, False)


def test_jps_is_chosen_where_it_applies_and_can_be_turned_off() -> None:
    grid = np.zeros((30, 30), dtype=bool)
    grid[5:25, 15] = True
    kernel = lambda **kw: GridPlanner(grid, **kw)._prepared.kernel  # noqa: E731
    assert kernel(planner="astar") == "jps"
    assert kernel(planner="dijkstra") == "jps"
    assert kernel(planner="clearance-astar", weight=0.0) == "jps"
    assert kernel(planner="astar", jump_points="off") == "monotone"
    assert kernel(planner="astar", connectivity=4) == "monotone"
    assert kernel(planner="astar", corner_cutting=True) == "monotone"
    assert kernel(planner="clearance-astar", weight=8.0) == "monotone"
    # auto leaves random clutter (free runs of ~5 cells) to the cell-by-cell kernel.
    clutter = np.random.default_rng(3).random((200, 200)) < 0.2
    assert GridPlanner(clutter, "astar")._prepared.kernel == "monotone"
    assert GridPlanner(clutter, "astar", jump_points="on")._prepared.kernel == "jps"
    with pytest.raises(ParameterError, match="jump_points"):
        GridPlanner(grid, "astar", jump_points=True)  # type: ignore[arg-type]
    a = astar(grid, (0, 15), (29, 15))
    b = astar(grid, (0, 15), (29, 15), jump_points="off")
    assert a.cost == pytest.approx(b.cost, abs=1e-9) and a.expansions < b.expansions / 5


def test_jps_path_is_every_cell_and_the_budget_is_a_status() -> None:
    grid = np.zeros((40, 60), dtype=bool)
    grid[10:30, 20] = grid[10:30, 40] = True
    r = astar(grid, (0, 20), (59, 20))
    steps = np.abs(np.diff(r.path_cells, axis=0))
    assert (steps.max(axis=1) == 1).all()  # one cell per step, no jumps left in
    short = astar(grid, (0, 20), (59, 20), max_expansions=2)
    assert short.status is PlanStatus.EXPANSION_LIMIT and short.expansions == 2
