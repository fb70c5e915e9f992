"""Jump point search: the same optimal cost as A* and the Dijkstra oracle, every step legal.

Jump points apply to any shortest path (``tie_break="none"``); the default
clearance tie-break expands cell by cell (tests/planning/test_tie_break.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.errors import ParameterError, RequestError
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
    jps = astar(grid, start, goal, heuristic=heuristic, jump_points="on", tie_break="none")  # type: ignore[arg-type]
    cells = astar(grid, start, goal, heuristic=heuristic, jump_points="off", tie_break="none")  # type: ignore[arg-type]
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
    dij = plan(
        nav,
        start,
        goal,
        search=SearchParams(planner="dijkstra", jump_points="on", tie_break="none"),
    )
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
    kernel = lambda **kw: GridPlanner(grid, tie_break="none", **kw)._prepared.kernel  # noqa: E731
    assert kernel(planner="astar") == "jps"
    assert kernel(planner="dijkstra") == "jps"
    assert kernel(planner="clearance-astar", weight=0.0) == "jps"
    assert kernel(planner="astar", jump_points="off") == "monotone"
    assert kernel(planner="astar", connectivity=4) == "monotone"
    assert kernel(planner="astar", corner_cutting=True) == "monotone"
    assert kernel(planner="clearance-astar", weight=8.0) == "best_first"
    # auto leaves random clutter (free runs of ~5 cells) to the cell-by-cell kernel.
    clutter = np.random.default_rng(3).random((200, 200)) < 0.2
    assert GridPlanner(clutter, "astar", tie_break="none")._prepared.kernel == "monotone"
    assert GridPlanner(clutter, "astar", jump_points="on",
                       tie_break="none")._prepared.kernel == "jps"  # fmt: skip
    # The default tie-break needs every equally short path: no jumps.
    assert GridPlanner(grid, "astar")._prepared.kernel == "tie_break"
    assert GridPlanner(grid, "astar", jump_points="on")._prepared.kernel == "tie_break"
    with pytest.raises(ParameterError, match="jump_points"):
        GridPlanner(grid, "astar", jump_points=True)  # type: ignore[arg-type]
    a = astar(grid, (0, 15), (29, 15), tie_break="none")
    b = astar(grid, (0, 15), (29, 15), jump_points="off", tie_break="none")
    assert a.cost == pytest.approx(b.cost, abs=1e-9) and a.expansions < b.expansions / 5


def test_jps_path_is_every_cell_and_the_budget_is_a_status() -> None:
    grid = np.zeros((40, 60), dtype=bool)
    grid[10:30, 20] = grid[10:30, 40] = True
    r = astar(grid, (0, 20), (59, 20), tie_break="none")
    steps = np.abs(np.diff(r.path_cells, axis=0))
    assert (steps.max(axis=1) == 1).all()  # one cell per step, no jumps left in
    short = astar(grid, (0, 20), (59, 20), max_expansions=2, tie_break="none")
    assert short.status is PlanStatus.EXPANSION_LIMIT and short.expansions == 2


# -- JPS+ (precomputed jump distances) ----------------------------------------------


def _brute_table(passable: np.ndarray, width_p: int) -> np.ndarray:
    """The oracle: every cell's jump distances by stepping cell by cell with the JPS rules."""
    from clearnav.planning import _kernels

    n = passable.shape[0]
    out = np.zeros((n, 8), np.int64)
    for cell in np.flatnonzero(passable):
        for d, (dx, dy) in enumerate(_kernels.JPS_DIRS):
            step = int(dy) * width_p + int(dx)
            c, k, hit = int(cell), 0, False
            while not hit:
                if dx and dy and (not passable[c + dx] or not passable[c + dy * width_p]):
                    break  # the diagonal step would cut a corner
                if not passable[c + step]:
                    break
                back, c, k = c, c + step, k + 1
                if dx and dy:  # a diagonal stops where a straight jump finds a jump point
                    scan = np.zeros(1, np.int64)
                    hit = (_kernels._jps_straight(passable, width_p, c, int(dx), 0, -1, scan) != -1
                           or _kernels._jps_straight(passable, width_p, c, 0, int(dy), -1, scan)
                           != -1)  # fmt: skip
                else:  # a straight way stops beside a blocked cell behind a free one
                    side = int(dx) * width_p + int(dy)
                    hit = bool((passable[c + side] and not passable[back + side])
                               or (passable[c - side] and not passable[back - side]))  # fmt: skip
            out[cell, d] = k if hit else -k
    return out


@settings(max_examples=80, deadline=None)
@given(grids_with_endpoints(max_side=16, max_density=0.45))
def test_the_jump_table_holds_the_first_jump_point_or_the_free_run(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]],
) -> None:
    grid, _start, _goal = case
    p = GridPlanner(grid, "astar", jump_points="on", cache_goal=False, tie_break="none")
    prep, _ = p._prepared.with_jump_table()
    width_p = grid.shape[1] + 2
    want = _brute_table(prep.passable, width_p)
    inside = np.flatnonzero(prep.passable)
    np.testing.assert_array_equal(prep.jump_table[inside].astype(np.int64), want[inside])


@settings(max_examples=200, deadline=None)
@given(grids_with_endpoints(max_side=24, max_density=0.5), st.integers(0, 2**32 - 1),
       st.sampled_from([0.0, 1.0, 1.5]))  # fmt: skip
def test_jps_plus_finds_the_same_jump_points_and_path_as_jps(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], seed: int, d_min: float
) -> None:
    grid, start, goal = case
    plain = GridPlanner(grid, "astar", jump_points="on", cache_goal=False, jump_table=False,
                        tie_break="none",
                        min_clearance=d_min)  # fmt: skip
    plus = GridPlanner(
        grid, "astar", jump_points="on", cache_goal=False, min_clearance=d_min, tie_break="none"
    )
    free = np.argwhere(plain._prepared.passable.reshape(grid.shape[0] + 2, -1)[1:-1, 1:-1] > 0)
    if len(free) == 0:
        return
    rng = np.random.default_rng(seed)
    queries = [(tuple(int(v) for v in free[rng.integers(len(free))][::-1]),
                tuple(int(v) for v in free[rng.integers(len(free))][::-1])) for _ in range(4)]  # fmt: skip
    for s, g in [(start, goal), *queries]:
        try:
            a = plain.plan(s, g)
        except RequestError:  # below the floor
            continue
        b = plus.plan(s, g)
        assert a.status is b.status and a.expansions == b.expansions
        np.testing.assert_array_equal(a.path_cells, b.path_cells)
    assert plus._prepared.jump_table.shape[0] > 0  # built at the second query
    assert plain._prepared.jump_table.shape[0] == 0


def test_the_jump_table_is_built_on_the_second_query_and_rebuilt_when_the_map_changes() -> None:
    occ = np.zeros((40, 60), dtype=bool)
    occ[10:30, 30] = True
    p = GridPlanner(occ, "astar", cache_goal=False, tie_break="none")
    assert p._prepared.kernel == "jps"
    p.plan((2, 20), (57, 20))
    assert p._prepared.jump_table.shape[0] == 0 and p.jump_table_s == 0.0
    p.plan((2, 21), (57, 20))
    table = p._prepared.jump_table
    assert table.shape == (42 * 62, 8) and table.dtype == np.int16 and p.jump_table_s > 0
    p.mark_cells(blocked=[(30, 5)])
    assert p._prepared.jump_table is not table  # rebuilt for the new map
    fresh = GridPlanner(
        p.grid.occupied, "astar", cache_goal=False, jump_table=False, tie_break="none"
    )
    a, b = p.plan((2, 5), (57, 5)), fresh.plan((2, 5), (57, 5))
    np.testing.assert_array_equal(a.path_cells, b.path_cells)
    same = p._prepared.jump_table
    p.update_map(p.grid)
    assert p._prepared.jump_table is same  # nothing changed: kept
    with pytest.raises(ParameterError, match="jump_table must be True or False, got 1"):
        GridPlanner(occ, "astar", jump_table=1)  # type: ignore[arg-type]
