"""Hand-drawn grids with their expected paths, statuses and request errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from clearnav.errors import (
    CellBlockedError,
    InsufficientClearanceError,
    OutOfBoundsError,
    ParameterError,
)
from clearnav.grid import OccupancyGrid, clearance_map
from clearnav.planning import (
    PLANNERS,
    PlanStatus,
    astar,
    bfs,
    clearance_astar,
    dijkstra,
    greedy_best_first,
)

SQRT2 = math.sqrt(2.0)


def draw(rows: list[str]) -> np.ndarray:
    """Grid from text, first line = row y = 0; '#' blocked, '.' free."""
    return np.array([[c == "#" for c in row] for row in rows], dtype=bool)


WALL = draw(
    [
        ".....",
        "..#..",
        "..#..",
        "..#..",
        ".....",
    ]
)


def test_astar_goes_round_the_wall_without_cutting_corners() -> None:
    r = astar(WALL, (0, 2), (4, 2), jump_points="off")
    assert r.status is PlanStatus.FOUND
    # Diagonals past the wall's ends are refused; ties go the deterministic way.
    assert r.path_cells.tolist() == [[0, 2], [1, 3], [1, 4], [2, 4], [3, 4], [4, 3], [4, 2]]
    assert r.cost == pytest.approx(4 + 2 * SQRT2)
    assert r.optimal


def test_corner_cutting_allowed_shortens_the_path() -> None:
    r = astar(WALL, (0, 2), (4, 2), corner_cutting=True)
    assert r.cost == pytest.approx(4 * SQRT2)
    assert r.path_cells.tolist() in (
        [[0, 2], [1, 1], [2, 0], [3, 1], [4, 2]],
        [[0, 2], [1, 3], [2, 4], [3, 3], [4, 2]],
    )


def test_diagonal_squeeze_between_two_blocks_is_refused() -> None:
    grid = draw(
        [
            ".#",
            "#.",
        ]
    )
    assert astar(grid, (0, 0), (1, 1)).status is PlanStatus.NO_PATH
    assert astar(grid, (0, 0), (1, 1), corner_cutting=True).cost == pytest.approx(SQRT2)


def test_four_connected_path_and_heuristic_default() -> None:
    r = astar(np.zeros((3, 4), bool), (0, 0), (3, 2), connectivity=4)
    assert r.cost == 5.0
    steps = np.abs(np.diff(r.path_cells, axis=0)).sum(axis=1)
    assert set(steps.tolist()) == {1}


def test_manhattan_on_8_connected_is_refused_unless_allowed() -> None:
    grid = np.zeros((4, 4), bool)
    with pytest.raises(ParameterError, match="overestimates"):
        astar(grid, (0, 0), (3, 3), heuristic="manhattan")
    r = astar(grid, (0, 0), (3, 3), heuristic="manhattan", allow_inadmissible=True)
    assert r.found and not r.optimal


@pytest.mark.parametrize("heuristic", ["zero", "euclidean", "octile", "chebyshev"])
def test_every_admissible_heuristic_gives_the_same_cost(heuristic: str) -> None:
    grid = draw(
        [
            "........",
            ".######.",
            "......#.",
            "#####.#.",
            "........",
        ]
    )
    r = astar(grid, (0, 0), (0, 4), heuristic=heuristic)  # type: ignore[arg-type]
    assert r.cost == pytest.approx(dijkstra(grid, (0, 0), (0, 4)).cost)


def test_no_path_is_a_status_not_an_error() -> None:
    grid = draw(
        [
            "..#..",
            "..#..",
            "..#..",
        ]
    )
    for name, info in PLANNERS.items():
        planner = info.function
        r = planner(grid, (0, 0), (4, 2))
        assert r.status is PlanStatus.NO_PATH, name
        assert r.path_cells.shape == (0, 2)
        assert math.isinf(r.cost)
        assert not r.optimal


def test_expansion_budget_stops_the_search() -> None:
    grid = np.zeros((50, 50), bool)
    r = dijkstra(grid, (0, 0), (49, 49), max_expansions=10, jump_points="off")
    assert r.status is PlanStatus.EXPANSION_LIMIT
    assert r.expansions == 10
    assert bfs(grid, (0, 0), (49, 49), max_expansions=5).status is PlanStatus.EXPANSION_LIMIT


@pytest.mark.parametrize("bad", [0, -1, 2.5, "10", True])
def test_bad_budget(bad: object) -> None:
    with pytest.raises(ParameterError, match="max_expansions"):
        astar(np.zeros((3, 3), bool), (0, 0), (2, 2), max_expansions=bad)  # type: ignore[arg-type]


def test_start_equals_goal_is_a_one_cell_path() -> None:
    for info in PLANNERS.values():
        planner = info.function
        r = planner(np.zeros((3, 3), bool), (1, 1), (1, 1))
        assert r.found
        assert r.path_cells.tolist() == [[1, 1]]
        assert r.length_cells == 0.0
        assert r.cost == 0.0


def test_one_by_one_map() -> None:
    r = astar(np.zeros((1, 1), bool), (0, 0), (0, 0))
    assert r.found and r.path_cells.tolist() == [[0, 0]]
    with pytest.raises(OutOfBoundsError, match=r"1x1 map"):
        astar(np.zeros((1, 1), bool), (0, 0), (1, 0))


@pytest.mark.parametrize("planner", sorted(PLANNERS))
@pytest.mark.parametrize("cell", [(-1, 0), (0, -1), (5, 0), (0, 3), (99, 99)])
def test_endpoint_outside_the_map(planner: str, cell: tuple[int, int]) -> None:
    grid = np.zeros((3, 5), bool)
    with pytest.raises(OutOfBoundsError, match=r"start cell .* outside the 5x3 map"):
        PLANNERS[planner].function(grid, cell, (0, 0))
    with pytest.raises(OutOfBoundsError, match="goal cell"):
        PLANNERS[planner].function(grid, (0, 0), cell)


@pytest.mark.parametrize("planner", sorted(PLANNERS))
def test_endpoint_on_an_obstacle(planner: str) -> None:
    with pytest.raises(CellBlockedError, match=r"goal cell \(2, 1\) is an occupied cell"):
        PLANNERS[planner].function(WALL, (0, 0), (2, 1))
    with pytest.raises(CellBlockedError, match="start cell"):
        PLANNERS[planner].function(WALL, (2, 3), (0, 0))


def test_unknown_cells_follow_the_policy() -> None:
    occupied = np.zeros((1, 5), bool)
    unknown = np.zeros((1, 5), bool)
    unknown[0, 2] = True
    grid = OccupancyGrid(occupied, unknown=unknown)
    assert astar(grid, (0, 0), (4, 0)).status is PlanStatus.NO_PATH
    assert astar(grid, (0, 0), (4, 0), unknown="free").cost == 4.0
    with pytest.raises(CellBlockedError, match="unknown cell"):
        astar(grid, (2, 0), (4, 0))


@pytest.mark.parametrize(
    "bad", [(0,), (0, 0, 0), (0.5, 0), (math.nan, 0), "ab", None, (True, 0), 3]
)
def test_malformed_cells(bad: object) -> None:
    with pytest.raises(ParameterError, match="start must be an"):
        astar(np.zeros((3, 3), bool), bad, (0, 0))  # type: ignore[arg-type]


def test_numpy_and_float_integral_cells_are_accepted() -> None:
    r = astar(np.zeros((3, 3), bool), np.array([0, 0]), (2.0, 2.0))  # type: ignore[arg-type]
    assert r.found


@pytest.mark.parametrize("conn", [0, 6, "8", True])
def test_bad_connectivity(conn: object) -> None:
    with pytest.raises(ParameterError, match="connectivity"):
        astar(np.zeros((3, 3), bool), (0, 0), (2, 2), connectivity=conn)  # type: ignore[arg-type]


def test_bfs_finds_fewest_steps_not_shortest() -> None:
    r = bfs(np.zeros((3, 6), bool), (0, 0), (5, 2))
    assert len(r.path_cells) == 6  # 5 steps, the fewest possible
    assert r.cost == pytest.approx(r.length_cells)
    assert not r.optimal
    assert bfs(np.zeros((3, 6), bool), (0, 0), (5, 2), connectivity=4).optimal


def test_greedy_is_not_optimal_and_refuses_zero_heuristic() -> None:
    r = greedy_best_first(WALL, (0, 2), (4, 2))
    assert r.found and not r.optimal
    with pytest.raises(ParameterError, match="no direction"):
        greedy_best_first(WALL, (0, 2), (4, 2), heuristic="zero")


CORRIDOR = draw(
    [
        "##########",
        "..........",
        "..........",
        "..........",
        "..........",
        "..........",
        "##########",
    ]
)


def test_clearance_astar_centres_the_path_in_a_corridor() -> None:
    plain = astar(CORRIDOR, (0, 1), (9, 1))
    safe = clearance_astar(CORRIDOR, (0, 1), (9, 1), weight=8)
    assert plain.path_cells[:, 1].tolist() == [1] * 10  # hugs the wall
    assert safe.path_cells[:, 1].max() == 3  # the centre row
    assert safe.length_cells > plain.length_cells
    assert safe.cost > safe.length_cells  # the penalty is part of the cost
    assert safe.optimal


def test_clearance_astar_min_clearance_blocks_the_wall_rows() -> None:
    r = clearance_astar(CORRIDOR, (0, 3), (9, 3), weight=0, min_clearance=3,
                        border_is_obstacle=False)  # fmt: skip
    assert r.path_cells[:, 1].tolist() == [3] * 10
    with pytest.raises(InsufficientClearanceError, match=r"start cell \(0, 1\) has clearance 1"):
        clearance_astar(CORRIDOR, (0, 1), (9, 3), min_clearance=2)
    with pytest.raises(InsufficientClearanceError, match=r"less than d_min \(3\.5 cells\)"):
        clearance_astar(CORRIDOR, (0, 3), (9, 3), min_clearance=3.5, border_is_obstacle=False)
    # By default the map edge is a wall (unknown space), so the end columns have clearance 1.
    with pytest.raises(InsufficientClearanceError, match=r"start cell \(0, 3\) has clearance 1"):
        clearance_astar(CORRIDOR, (0, 3), (9, 3), weight=0, min_clearance=3)


def test_min_clearance_closes_a_narrow_door() -> None:
    rooms = draw(
        [
            ".........#.........",
            ".........#.........",
            ".........#.........",
            "...................",
            ".........#.........",
            ".........#.........",
            ".........#.........",
        ]
    )
    assert clearance_astar(rooms, (2, 3), (16, 3), min_clearance=1).found
    r = clearance_astar(rooms, (2, 3), (16, 3), min_clearance=1.5)
    assert r.status is PlanStatus.NO_PATH


def test_priority_penalty_is_labelled_and_costs_only_length() -> None:
    r = clearance_astar(CORRIDOR, (0, 1), (9, 1), weight=8, penalty="priority")
    assert r.found and not r.optimal
    assert r.cost == pytest.approx(r.length_cells)


def test_weight_zero_equals_astar() -> None:
    a = astar(CORRIDOR, (0, 1), (9, 5))
    c = clearance_astar(CORRIDOR, (0, 1), (9, 5), weight=0)
    assert c.path_cells.tolist() == a.path_cells.tolist()
    assert c.cost == a.cost


@pytest.mark.parametrize(
    ("field", "kwargs"),
    [
        ("weight", {"weight": math.nan}),
        ("weight", {"weight": -1.0}),
        ("weight", {"weight": math.inf}),
        ("min_clearance", {"min_clearance": -0.5}),
        ("min_clearance", {"min_clearance": math.nan}),
        ("penalty", {"penalty": "both"}),
        ("metric", {"metric": "hamming"}),
    ],
)
def test_clearance_astar_bad_parameters(field: str, kwargs: dict[str, object]) -> None:
    with pytest.raises(ParameterError, match=field):
        clearance_astar(CORRIDOR, (0, 1), (9, 1), **kwargs)  # type: ignore[arg-type]


def test_precomputed_clearance_must_match_the_grid() -> None:
    other = clearance_map(np.zeros((3, 3), bool))
    with pytest.raises(ParameterError, match="shape"):
        clearance_astar(CORRIDOR, (0, 1), (9, 1), clearance=other)
    own = clearance_map(CORRIDOR)
    r = clearance_astar(CORRIDOR, (0, 1), (9, 1), clearance=own)
    assert r.clearance_ms == 0.0


def test_world_points_are_cell_centres() -> None:
    grid = OccupancyGrid(np.zeros((2, 3), bool), resolution_m=0.5, origin_x_m=-1.0, origin_y_m=2.0)
    r = astar(grid, (0, 0), (2, 1))
    assert r.path_world_m[0].tolist() == [-0.75, 2.25]
    assert r.path_world_m[-1].tolist() == [0.25, 2.75]
    assert r.length_m == pytest.approx(r.length_cells * 0.5)


def test_result_arrays_are_read_only() -> None:
    r = astar(np.zeros((3, 3), bool), (0, 0), (2, 2))
    with pytest.raises(ValueError, match="read-only"):
        r.path_cells[0, 0] = 5


def test_golden_expansions_are_stable() -> None:
    # Deterministic tie-breaking: these numbers change only if the search order does.
    rng = np.random.default_rng(7)
    grid = rng.random((64, 64)) < 0.25
    grid[0, 0] = grid[63, 63] = False
    r = astar(grid, (0, 0), (63, 63), jump_points="off", tie_break="none")
    d = dijkstra(grid, (0, 0), (63, 63), jump_points="off", tie_break="none")
    assert r.cost == pytest.approx(d.cost)
    assert (r.expansions, len(r.path_cells)) == GOLDEN_ASTAR
    assert r.expansions < d.expansions
    jps = astar(grid, (0, 0), (63, 63), jump_points="on", tie_break="none")
    assert jps.cost == pytest.approx(r.cost) and (jps.expansions, len(jps.path_cells)) == (558, 92)


GOLDEN_ASTAR = (1278, 92)


def test_maps_beyond_int32_indices_are_refused() -> None:
    from clearnav.errors import MapError
    from clearnav.planning._prepare import check_index_range

    check_index_range(46_000, 46_000)  # 2.1e9 padded cells: still fits
    with pytest.raises(MapError, match=r"too large to plan on"):
        check_index_range(46_400, 46_400)
