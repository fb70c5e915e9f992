"""The clearance tie-break of A* and Dijkstra: a shortest path, and of those the clearest.

The oracle is a plain lexicographic Dijkstra over (straight steps, diagonal
steps) pairs and the tie cost Σ length/(d + 1), written here without the kernels'
packing or heap.
"""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
from clearnav.grid.clearance import clearance_map
from clearnav.planning import GridPlanner, SearchParams, astar, clearance_astar, dijkstra, plan
from tests.support.oracles import moves, path_is_legal
from tests.support.strategies import grids_with_endpoints

SQRT2 = math.sqrt(2.0)
Cell = tuple[int, int]


def _weights(grid: np.ndarray) -> np.ndarray:
    """1/(d + 1) of a plain grid's default clearance (Euclidean, the map edge an obstacle)."""
    d = clearance_map(grid, metric="euclidean", unknown="obstacle",
                      border_is_obstacle=True).distance_cells  # fmt: skip
    with np.errstate(divide="ignore"):
        return np.where(np.isfinite(d), 1.0 / (d + 1.0), 0.0)


def _key(a: int, b: int) -> float:
    return a + b * SQRT2


def lexicographic_oracle(
    grid: np.ndarray, start: Cell, goal: Cell, weights: np.ndarray, connectivity: int = 8
) -> tuple[tuple[int, int], float] | None:
    """The least ((straight, diagonal), tie cost) from start to goal, or None."""
    best: dict[Cell, tuple[tuple[int, int], float]] = {start: ((0, 0), 0.0)}
    heap = [(0.0, 0.0, start)]
    done: set[Cell] = set()
    while heap:
        _, _, cell = heapq.heappop(heap)
        if cell in done:
            continue
        done.add(cell)
        if cell == goal:
            return best[cell]
        (a, b), t = best[cell]
        for nb, length in moves(grid, cell, connectivity, False):
            pair = (a, b + 1) if length > 1 else (a + 1, b)
            tie = t + length * weights[nb[1], nb[0]]
            old = best.get(nb)
            better = (
                old is None
                or _key(*pair) < _key(*old[0]) - 1e-9
                or (pair == old[0] and tie < old[1] - 1e-12)
            )
            if better and nb not in done:
                best[nb] = (pair, tie)
                heapq.heappush(heap, (round(_key(*pair), 9), tie, nb))
    return None


def tie_cost(path: np.ndarray, weights: np.ndarray) -> float:
    total = 0.0
    for (x0, y0), (x1, y1) in itertools.pairwise(path):
        step = SQRT2 if x0 != x1 and y0 != y1 else 1.0
        total += step * weights[y1, x1]
    return total


@settings(max_examples=150, deadline=None)
@given(case=grids_with_endpoints(max_side=16, max_density=0.35),
       connectivity=st.sampled_from([4, 8]))  # fmt: skip
def test_astar_and_dijkstra_return_the_clearest_shortest_path(
    case: tuple[np.ndarray, Cell, Cell], connectivity: int
) -> None:
    grid, start, goal = case
    weights = _weights(grid)
    expected = lexicographic_oracle(grid, start, goal, weights, connectivity)
    plain = astar(grid, start, goal, connectivity=connectivity, tie_break="none")
    for result in (
        astar(grid, start, goal, connectivity=connectivity),
        dijkstra(grid, start, goal, connectivity=connectivity),
        clearance_astar(grid, start, goal, weight=0.0, connectivity=connectivity),
    ):
        if expected is None:
            assert not result.found
            continue
        assert result.found and result.optimal
        assert path_is_legal(grid, result.path_cells, connectivity)
        (a, b), tie = expected
        # The same length as any shortest path, exactly as the pair gives it.
        assert result.cost == pytest.approx(_key(a, b), abs=1e-12)
        assert result.cost == pytest.approx(plain.cost, abs=1e-12)
        assert tie_cost(result.path_cells, weights) == pytest.approx(tie, abs=1e-9)
        assert tie_cost(result.path_cells, weights) <= tie_cost(plain.path_cells, weights) + 1e-9


def test_a_wide_corridor_is_crossed_along_its_middle_at_no_extra_length() -> None:
    # 9 rows free between two walls; from row 1 to row 7 over 40 columns: many
    # shortest paths, the tie-break takes the one nearest the centre line.
    grid = np.zeros((11, 41), dtype=bool)
    grid[0, :] = grid[10, :] = True
    plain = astar(grid, (0, 1), (40, 9), tie_break="none")
    clear = astar(grid, (0, 1), (40, 9))
    assert clear.cost == plain.cost
    rows = clear.path_cells[:, 1]
    # Diagonals are spent on reaching the middle first, and straight runs in it.
    assert np.count_nonzero(rows == 5) > 25
    d = clearance_map(grid, metric="euclidean", unknown="obstacle",
                      border_is_obstacle=True).distance_cells  # fmt: skip
    mean = float(np.mean(d[rows, clear.path_cells[:, 0]]))
    mean_plain = float(np.mean(d[plain.path_cells[:, 1], plain.path_cells[:, 0]]))
    assert mean > mean_plain + 1.0


def test_the_tie_break_is_the_limit_of_the_path_penalty_as_lambda_goes_to_zero() -> None:
    rng = np.random.default_rng(7)
    grid = rng.random((30, 30)) < 0.2
    grid[0, 0] = grid[29, 29] = False
    clear = astar(grid, (0, 0), (29, 29))
    tiny = clearance_astar(grid, (0, 0), (29, 29), weight=1e-9)
    assert clear.found and tiny.found
    assert tiny.path_cells.tolist() == clear.path_cells.tolist()


@pytest.mark.parametrize("planner", ["astar", "dijkstra"])
def test_replans_walk_a_tie_broken_field_to_the_same_path(planner: str) -> None:
    rng = np.random.default_rng(3)
    grid = rng.random((40, 50)) < 0.25
    free = np.argwhere(~grid)
    gp = GridPlanner(grid, planner)
    goal = (int(free[-1][1]), int(free[-1][0]))
    for k in range(0, len(free), 97):
        start = (int(free[k][1]), int(free[k][0]))
        fresh = GridPlanner(grid, planner, cache_goal=False).plan(start, goal)
        got = gp.plan(start, goal)
        assert got.status == fresh.status
        if fresh.found:
            assert got.cost == pytest.approx(fresh.cost, abs=1e-12)
            w = _weights(grid)
            assert tie_cost(got.path_cells, w) == pytest.approx(tie_cost(fresh.path_cells, w),
                                                                abs=1e-9)  # fmt: skip


def test_a_map_update_recomputes_the_tie_broken_field() -> None:
    grid = np.zeros((20, 30), dtype=bool)
    gp = GridPlanner(grid, "astar")
    gp.plan((0, 0), (29, 19))
    gp.plan((1, 0), (29, 19))  # the field now exists
    grid2 = grid.copy()
    grid2[5:15, 15] = True
    update = gp.mark_cells(blocked=np.argwhere(grid2)[:, ::-1])
    assert update.field == "recomputed"
    got = gp.plan((0, 10), (29, 19))
    fresh = astar(grid2, (0, 10), (29, 19))
    assert got.cost == pytest.approx(fresh.cost, abs=1e-12)
    w = _weights(grid2)
    assert tie_cost(got.path_cells, w) == pytest.approx(tie_cost(fresh.path_cells, w), abs=1e-9)


def test_none_keeps_jump_points_and_the_tie_break_expands_cells() -> None:
    grid = np.zeros((60, 60), dtype=bool)
    grid[10:50, 30] = True
    fast = astar(grid, (0, 0), (59, 59), tie_break="none", jump_points="on")
    clear = astar(grid, (0, 0), (59, 59), jump_points="on")
    assert fast.cost == pytest.approx(clear.cost, abs=1e-12)
    assert fast.expansions < clear.expansions


def test_the_schema_and_the_navigation_map_path() -> None:
    occ = np.zeros((9, 30), dtype=bool)
    occ[0, :] = occ[8, :] = True
    nav = NavigationMap.build(OccupancyGrid(occ, resolution_m=0.1),
                              ClearanceParams(safety_margin_m=0.0), robot_radius_m=0.1)  # fmt: skip
    clear = plan(nav, (1, 2), (28, 6), search=SearchParams(planner="astar"))
    plain = plan(nav, (1, 2), (28, 6), search=SearchParams(planner="astar", tie_break="none"))
    assert clear.cost == pytest.approx(plain.cost, abs=1e-12)
    rows = clear.path_cells[:, 1]
    assert np.count_nonzero(rows == 4) >= np.count_nonzero(plain.path_cells[:, 1] == 4)
    with pytest.raises(Exception, match="tie_break"):
        SearchParams(tie_break="widest")  # type: ignore[arg-type]
