"""Properties of the planners against the slow oracles, on random grids."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from clearnav.grid import clearance_map
from clearnav.planning import (
    PlanStatus,
    astar,
    bfs,
    clearance_astar,
    dijkstra,
    greedy_best_first,
)
from tests.support.oracles import bfs_path_steps, dijkstra_cost, path_is_legal
from tests.support.strategies import grids_with_endpoints


@given(grids_with_endpoints(), st.sampled_from([4, 8]), st.booleans())
def test_astar_cost_equals_the_oracle_and_every_step_is_legal(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], conn: int, cut: bool
) -> None:
    grid, start, goal = case
    r = astar(grid, start, goal, connectivity=conn, corner_cutting=cut)  # type: ignore[arg-type]
    expected = dijkstra_cost(grid, start, goal, connectivity=conn, corner_cutting=cut)
    if math.isinf(expected):
        assert r.status is PlanStatus.NO_PATH
        return
    assert r.found
    assert r.cost == pytest.approx(expected, abs=1e-9)
    assert r.length_cells == pytest.approx(r.cost, abs=1e-9)
    assert path_is_legal(grid, r.path_cells, conn, cut)
    assert tuple(r.path_cells[0]) == start and tuple(r.path_cells[-1]) == goal


@given(grids_with_endpoints())
def test_astar_dijkstra_and_reversal_agree(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]],
) -> None:
    grid, start, goal = case
    a = astar(grid, start, goal)
    d = dijkstra(grid, start, goal)
    back = astar(grid, goal, start)
    assert a.status == d.status == back.status
    if a.found:
        assert a.cost == pytest.approx(d.cost, abs=1e-9)
        assert a.cost == pytest.approx(back.cost, abs=1e-9)
        assert a.expansions <= d.expansions


@given(grids_with_endpoints(), st.sampled_from(["euclidean", "octile", "chebyshev", "zero"]))
def test_every_admissible_heuristic_is_optimal(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], heuristic: str
) -> None:
    grid, start, goal = case
    r = astar(grid, start, goal, heuristic=heuristic)  # type: ignore[arg-type]
    expected = dijkstra_cost(grid, start, goal)
    assert r.cost == pytest.approx(expected, abs=1e-9) if r.found else math.isinf(expected)


@given(grids_with_endpoints(), st.sampled_from([4, 8]))
def test_bfs_takes_the_fewest_steps_and_greedy_finds_a_legal_path(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], conn: int
) -> None:
    grid, start, goal = case
    steps = bfs_path_steps(grid, start, goal, conn)
    b = bfs(grid, start, goal, connectivity=conn)  # type: ignore[arg-type]
    g = greedy_best_first(grid, start, goal, connectivity=conn)  # type: ignore[arg-type]
    if math.isinf(steps):
        assert b.status is PlanStatus.NO_PATH and g.status is PlanStatus.NO_PATH
        return
    assert len(b.path_cells) - 1 == steps
    assert path_is_legal(grid, b.path_cells, conn)
    assert g.found and path_is_legal(grid, g.path_cells, conn)
    assert g.cost >= dijkstra_cost(grid, start, goal, connectivity=conn) - 1e-9


@given(
    grids_with_endpoints(),
    st.floats(0.0, 16.0),
    st.sampled_from(["euclidean", "manhattan", "chessboard"]),
    st.sampled_from([4, 8]),
)
def test_path_penalty_is_optimal_under_its_own_cost(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]],
    weight: float,
    metric: str,
    conn: int,
) -> None:
    grid, start, goal = case
    cmap = clearance_map(grid, metric=metric)  # type: ignore[arg-type]
    d = cmap.distance_cells
    r = clearance_astar(
        grid,
        start,
        goal,
        weight=weight,
        clearance=cmap,
        connectivity=conn,  # type: ignore[arg-type]
    )
    expected = dijkstra_cost(
        grid,
        start,
        goal,
        connectivity=conn,
        cell_multiplier=lambda c: 1.0 + weight / (d[c[1], c[0]] + 1.0),
    )
    if math.isinf(expected):
        assert r.status is PlanStatus.NO_PATH
        return
    assert r.cost == pytest.approx(expected, rel=1e-9, abs=1e-9)
    assert path_is_legal(grid, r.path_cells, conn)


@given(grids_with_endpoints(max_density=0.3), st.floats(0.0, 3.0))
def test_min_clearance_is_respected_on_every_cell(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], d_min: float
) -> None:
    grid, start, goal = case
    cmap = clearance_map(grid)
    d = cmap.distance_cells
    if d[start[1], start[0]] < d_min or d[goal[1], goal[0]] < d_min:
        return
    r = clearance_astar(grid, start, goal, weight=2.0, min_clearance=d_min, clearance=cmap)
    if r.found:
        assert np.all(d[r.path_cells[:, 1], r.path_cells[:, 0]] >= d_min)
        assert path_is_legal(grid | (d < d_min), r.path_cells)
    else:
        blocked = grid | (d < d_min)
        assert math.isinf(dijkstra_cost(blocked, start, goal))


@given(grids_with_endpoints())
def test_weight_zero_is_plain_astar(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]],
) -> None:
    grid, start, goal = case
    a = astar(grid, start, goal)
    for penalty in ("path", "priority"):
        c = clearance_astar(grid, start, goal, weight=0.0, penalty=penalty)  # type: ignore[arg-type]
        assert c.status == a.status
        assert c.path_cells.tolist() == a.path_cells.tolist()
        assert c.expansions == a.expansions


@given(st.integers(0, 12), st.integers(0, 12), st.sampled_from([4, 8]))
def test_admissibility_table_against_the_empty_grid_distance(dx: int, dy: int, conn: int) -> None:
    from clearnav.planning.heuristics import HEURISTICS, heuristic_value, is_admissible

    grid = np.zeros((13, 13), dtype=bool)
    exact = dijkstra_cost(grid, (0, 0), (dx, dy), connectivity=conn)
    for name in HEURISTICS:
        h = heuristic_value(name, dx, dy)
        if is_admissible(name, conn):
            assert h <= exact + 1e-12, (name, conn)
    if conn == 8 and min(dx, dy) > 0:
        assert heuristic_value("manhattan", dx, dy) > exact  # why it is refused on 8
