"""Changing the map under a GridPlanner: the repaired cost-to-go equals a fresh one."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.errors import MapError, OutOfBoundsError, ParameterError, RequestError
from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
from clearnav.planning import GridPlanner, _kernels, search
from tests.support.strategies import grids_with_endpoints

CONFIGS = [
    dict(planner="astar"),
    dict(planner="dijkstra"),
    dict(planner="clearance-astar", weight=8.0),
    dict(planner="clearance-astar", weight=2.0, penalty="inflation"),
    dict(planner="astar", connectivity=4),
    dict(planner="clearance-astar", weight=30.0, min_clearance=1.0),
]


def _fresh_field(planner: GridPlanner, goal_flat: int) -> np.ndarray:
    """The oracle: a backward Dijkstra on the planner's current map, from nothing."""
    p = planner._prepared
    dist = np.full(p.passable.shape[0], math.inf)
    _kernels.cost_to_go(p.passable, p.step_mult, goal_flat, p.nb.offsets, p.nb.step_len,
                        p.nb.corner_a, p.nb.corner_b, dist, np.zeros(2, np.int64),
                        np.empty(0, np.int32))  # fmt: skip
    return dist


def _assert_same_field(got: np.ndarray, want: np.ndarray) -> None:
    reach = np.isfinite(want)
    np.testing.assert_array_equal(np.isfinite(got), reach)
    np.testing.assert_allclose(got[reach], want[reach], rtol=1e-12, atol=0)


def _cells(rng: np.random.Generator, shape: tuple[int, int], count: int) -> np.ndarray:
    return np.stack([rng.integers(0, shape[1], count), rng.integers(0, shape[0], count)], 1)


@settings(max_examples=120, deadline=None)
@given(grids_with_endpoints(max_side=18, max_density=0.3), st.sampled_from(range(len(CONFIGS))),
       st.integers(0, 2**32 - 1))  # fmt: skip
def test_a_repaired_field_equals_the_field_computed_afresh(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], which: int, seed: int
) -> None:
    grid, start, goal = case
    options = CONFIGS[which]
    planner = GridPlanner(grid, **options)  # type: ignore[arg-type]
    try:
        planner.plan(start, goal)
        planner.plan(start, goal)  # builds the field
    except RequestError:  # endpoints below the floor: nothing cached to repair
        return
    field = planner._field
    assert field is not None
    if field.dist is None:
        return
    rng = np.random.default_rng(seed)
    for _ in range(4):
        blocked = _cells(rng, grid.shape, int(rng.integers(1, 6)))
        free = _cells(rng, grid.shape, int(rng.integers(0, 6)))
        update = planner.mark_cells(blocked=blocked, free=free if rng.random() < 0.5 else None)
        if update.field == "dropped":
            assert field.dist is None
            return
        assert update.field in ("kept", "repaired", "recomputed")
        assert field.dist is not None
        _assert_same_field(field.dist, _fresh_field(planner, field.goal))
        # A replan from the old start walks the repaired field to a fresh plan's cost.
        fresh = GridPlanner(planner.grid.occupied, cache_goal=False, **options)  # type: ignore[arg-type]
        try:
            a, b = planner.plan(start, goal), fresh.plan(start, goal)
        except RequestError:  # the start or goal was built over
            continue
        assert a.status is b.status
        if b.found:
            assert a.cost == pytest.approx(b.cost, rel=1e-12)


def test_blocking_a_corridor_reroutes_and_freeing_it_restores_the_path() -> None:
    occ = np.zeros((40, 60), dtype=bool)
    occ[10, :50] = True  # a wall across the map with a gap at x = 50..51
    occ[10, 52:] = True
    nav = navigation_map(OccupancyGrid(occ, resolution_m=0.1),
                         ClearanceParams(safety_margin_m=0.0), robot_radius_m=0.0)  # fmt: skip
    p = GridPlanner(nav, "clearance-astar", weight=8.0)
    start, goal = (5, 35), (5, 2)
    p.plan(start, goal)
    before = p.plan(start, goal)  # the field
    assert before.found
    shut = p.mark_cells(blocked=[(50, 10), (51, 10)])
    # Every cell beyond the wall loses its path: more than REPAIR_MAX_CLEARED of the map.
    assert shut.field == "recomputed" and shut.cells_changed > 0
    after = p.plan(start, goal)
    assert not after.found  # the wall is whole now
    opened = p.mark_cells(free=[(50, 10), (51, 10)])
    assert opened.field == "repaired" and opened.cells_cleared == 0
    again = p.plan(start, goal)
    assert again.found and again.cost == pytest.approx(before.cost, rel=1e-12)
    np.testing.assert_array_equal(again.path_cells, before.path_cells)
    _assert_same_field(p._field.dist, _fresh_field(p, p._field.goal))  # type: ignore[union-attr, arg-type]


def test_a_navigation_map_update_keeps_the_robot_floor() -> None:
    occ = np.zeros((60, 80), dtype=bool)
    nav = navigation_map(OccupancyGrid(occ, resolution_m=0.05), robot_radius_m=0.2)
    p = GridPlanner(nav, "astar")
    goal = (68, 30)
    p.plan((10, 30), goal)
    p.plan((10, 30), goal)
    update = p.mark_cells(blocked=[(40, 30)])
    # One occupied cell takes the robot's disc (0.3 m = 6 cells with the margin) with it.
    assert update.cells_changed > 100
    assert p._nav is not None and p._nav.robot_radius_m == pytest.approx(0.2)
    r = p.plan((10, 30), goal)
    assert r.found
    d = np.hypot(r.path_cells[:, 0] - 40, r.path_cells[:, 1] - 30)
    assert d.min() * 0.05 >= 0.2  # the disc clears the new obstacle's centre
    _assert_same_field(p._field.dist, _fresh_field(p, p._field.goal))  # type: ignore[union-attr, arg-type]


def test_nothing_changed_keeps_the_field_and_a_blocked_goal_drops_it() -> None:
    occ = np.zeros((20, 20), dtype=bool)
    p = GridPlanner(occ, "astar")
    assert p.mark_cells(blocked=[(3, 3)]).field == "none"  # no field yet
    p.plan((0, 0), (15, 15))
    p.plan((0, 0), (15, 15))
    same = p.update_map(p.grid)
    assert same.field == "kept" and same.cells_changed == 0
    gone = p.mark_cells(blocked=[(15, 15)])
    assert gone.field == "dropped" and p._field is not None and p._field.dist is None


def test_a_change_reaching_most_of_the_map_recomputes_the_field() -> None:
    occ = np.zeros((30, 30), dtype=bool)
    p = GridPlanner(occ, "astar")
    p.plan((0, 0), (29, 29))
    p.plan((0, 0), (29, 29))
    # A wall across the map in front of the goal: nearly every cell's path changes.
    update = p.mark_cells(blocked=[(x, 27) for x in range(1, 30)])
    assert update.field == "recomputed"
    _assert_same_field(p._field.dist, _fresh_field(p, p._field.goal))  # type: ignore[union-attr, arg-type]


def test_landmarks_are_recomputed_after_a_change() -> None:
    occ = np.zeros((40, 40), dtype=bool)
    occ[20, 5:35] = True
    p = GridPlanner(occ, "clearance-astar", weight=8.0, landmarks=4, cache_goal=False)
    before = p._prepared.lm_to.copy()
    update = p.mark_cells(blocked=[(20, 10)])
    assert update.landmark_s > 0 and p._prepared.lm_to.shape == before.shape
    assert not np.array_equal(p._prepared.lm_to, before)
    fresh = GridPlanner(p.grid.occupied, "clearance-astar", weight=8.0, cache_goal=False)
    for s, g in (((0, 0), (39, 39)), ((5, 30), (30, 5))):
        assert p.plan(s, g).cost == pytest.approx(fresh.plan(s, g).cost, rel=1e-12)
    kept = p.update_map(p.grid)
    assert kept.landmark_s == 0.0 and kept.cells_changed == 0


def test_bad_updates_are_refused_with_the_rule() -> None:
    p = GridPlanner(np.zeros((10, 12), dtype=bool), "astar")
    with pytest.raises(OutOfBoundsError, match=r"blocked cell \(12, 0\) lies outside the 12x10"):
        p.mark_cells(blocked=[(12, 0)])
    with pytest.raises(ParameterError, match=r"free must be \(N, 2\) integer cells"):
        p.mark_cells(free=[(1.5, 2.0)])
    with pytest.raises(MapError, match=r"shape \(10, 12\).*got \(11, 12\)"):
        p.update_map(np.zeros((11, 12), dtype=bool))


def test_the_repair_kernel_leaves_an_unchanged_field_alone() -> None:
    occ = np.zeros((15, 15), dtype=bool)
    occ[7, 2:13] = True
    p = GridPlanner(occ, "clearance-astar", weight=8.0)
    p.plan((0, 0), (14, 14))
    p.plan((0, 0), (14, 14))
    field = p._field
    assert field is not None and field.dist is not None
    before = field.dist.copy()
    fate, cleared, settled = search.repair_field(p._prepared, p._prepared,
                                                 np.empty(0, np.int64), field)  # fmt: skip
    assert (fate, cleared, settled) == ("kept", 0, 0)
    np.testing.assert_array_equal(field.dist, before)
