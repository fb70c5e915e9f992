"""Smoothing keeps the clearance floor along every segment and never lengthens a path."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
from clearnav.grid.continuous import ClearanceField
from clearnav.planning import PenaltyParams, SearchParams, plan
from clearnav.planning.smoothing import SmoothingParams, path_shape, smooth_path
from tests.grid.test_continuous import _blocked_cells, oracle


@st.composite
def rooms(draw: st.DrawFn) -> tuple[OccupancyGrid, float, str]:
    """A grid of random boxes at 0.1 m/cell, a robot radius and a border policy."""
    h = draw(st.integers(6, 22))
    w = draw(st.integers(6, 22))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = np.zeros((h, w), dtype=bool)
    for _ in range(draw(st.integers(0, 6))):
        x, y = rng.integers(0, w), rng.integers(0, h)
        occ[y : y + rng.integers(1, 5), x : x + rng.integers(1, 5)] = True
    # A robot radius (floor to obstacle edges) or, as a negative number, a literal d_min
    # in cells (floor to obstacle centres).
    radius = draw(st.sampled_from([0.0, 0.1, 0.15, 0.2, -1.0, -2.0, -2.5]))
    border = draw(st.sampled_from(["open", "obstacle"]))
    return OccupancyGrid(occ, resolution_m=0.1), radius, border


PLANNERS = [
    (SearchParams(planner="astar"), None, False),
    (SearchParams(planner="clearance-astar"), PenaltyParams(), True),
    (SearchParams(planner="clearance-astar"), PenaltyParams(penalty="inflation"), True),
]


@settings(max_examples=60, deadline=None)
@given(rooms(), st.integers(0, 2**32 - 1), st.sampled_from(range(len(PLANNERS))),
       st.sampled_from(["shortcut", "elastic"]))  # fmt: skip
def test_smoothed_paths_keep_the_floor_everywhere_and_are_never_longer(
    room: tuple[OccupancyGrid, float, str], seed: int, which: int, mode: str
) -> None:
    grid, radius, border = room
    d_min = -radius if radius < 0 else None
    nav = navigation_map(grid, ClearanceParams(border=border, safety_margin_m=0.0, d_min=d_min),
                         robot_radius_m=max(radius, 0.0))  # fmt: skip
    free = np.argwhere(nav.passable)
    assume(len(free) >= 2)
    rng = np.random.default_rng(seed)
    a, b = free[rng.integers(len(free))], free[rng.integers(len(free))]
    search, penalty, seeks = PLANNERS[which]
    result = plan(nav, (int(a[1]), int(a[0])), (int(b[1]), int(b[0])), search=search,
                  penalty=penalty)  # fmt: skip
    assume(result.found and len(result.path_cells) >= 3)
    field = ClearanceField(nav)
    s = smooth_path(result, nav, SmoothingParams(smooth=mode), keep_min_clearance=seeks,
                    field=field)  # fmt: skip
    pts = s.path_world_m
    np.testing.assert_allclose(pts[0], result.path_world_m[0], atol=1e-12)
    np.testing.assert_allclose(pts[-1], result.path_world_m[-1], atol=1e-12)
    assert s.shape.length_m <= s.grid_shape.length_m + 1e-9
    assert s.grid_shape.length_m == pytest.approx(result.length_m, abs=1e-9)
    assert field.keeps(pts, s.floor_m)
    # An independent check: every segment, sampled every 0.01 cells, against brute force.
    cells = _blocked_cells(nav.blocked, nav.border_is_obstacle)
    c = pts / grid.resolution_m - 0.5
    for p, q in itertools.pairwise(c):
        n = max(2, math.ceil(np.hypot(*(q - p)) / 0.01) + 1)
        t = np.linspace(0.0, 1.0, n)[:, None]
        d = oracle(p + t * (q - p), cells, edges=nav.floor_to == "edges") * grid.resolution_m
        assert d.min() >= s.floor_m - 1e-6
    assert s.floor_m >= field.floor_m - 1e-12
    if seeks:
        assert s.shape.min_clearance_m >= s.grid_shape.min_clearance_m - 1e-9


def test_a_staircase_in_open_space_becomes_one_segment() -> None:
    nav = navigation_map(OccupancyGrid(np.zeros((4, 6), dtype=bool)),
                         ClearanceParams(border="open", safety_margin_m=0.0))  # fmt: skip
    stairs = [[0, 0], [1, 1], [2, 1], [3, 2], [4, 2], [5, 3]]
    s = smooth_path(stairs, nav, SmoothingParams(smooth="shortcut"))
    assert s.corners == 2 and s.path_world_m[[0, -1]].tolist() == [[0.5, 0.5], [5.5, 3.5]]
    steps = np.diff(s.path_world_m, axis=0)
    assert np.hypot(*steps.T).max() <= 1.0 + 1e-12  # dense: one cell apart at most
    assert np.allclose(steps[:, 1] * 5.0, steps[:, 0] * 3.0)  # all on the one segment
    assert s.shape.length_m == pytest.approx(math.hypot(5, 3))
    assert s.shape.total_heading_change_rad == pytest.approx(0.0, abs=1e-9)
    assert s.grid_shape.total_heading_change_rad == pytest.approx(4 * math.pi / 4)


def test_a_shortcut_does_not_cut_through_the_floor() -> None:
    # An L around a 3x3 block: the straight line from start to goal crosses it.
    occ = np.zeros((9, 9), dtype=bool)
    occ[3:6, 3:6] = True
    nav = navigation_map(OccupancyGrid(occ), ClearanceParams(border="open", safety_margin_m=0.0),
                         robot_radius_m=0.5)  # fmt: skip
    r = plan(nav, (0, 4), (5, 8), search=SearchParams(planner="astar"))
    assert r.found
    s = smooth_path(r, nav, SmoothingParams(smooth="shortcut"))
    field = ClearanceField(nav)
    assert s.corners >= 3  # it has to turn the corner
    assert field.polyline_min(s.path_world_m) >= 0.5 - 1e-9
    ends = s.path_world_m[[0, -1]]
    assert field.segment_min(*ends) < 0.5  # the straight line would have cut the floor
    assert s.shape.length_m <= s.grid_shape.length_m


def test_elastic_rounds_the_staircase_and_keeps_the_clearance_of_a_centred_path() -> None:
    occ = np.zeros((21, 40), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[8:13, 15:25] = True  # a block in the middle of a corridor
    nav = navigation_map(OccupancyGrid(occ, resolution_m=0.1), robot_radius_m=0.2)
    r = plan(nav, (5, 10), (34, 10), search=SearchParams(planner="clearance-astar"))
    grid_only = smooth_path(r, nav)
    s = smooth_path(r, nav, SmoothingParams(smooth="elastic"), keep_min_clearance=True)
    assert grid_only.mode == "none" and grid_only.shape == grid_only.grid_shape
    assert s.shape.mean_curvature_per_m < 0.7 * s.grid_shape.mean_curvature_per_m
    assert s.shape.max_heading_change_rad < s.grid_shape.max_heading_change_rad
    assert s.shape.min_clearance_m >= s.grid_shape.min_clearance_m - 1e-9
    assert s.shape.length_m <= s.grid_shape.length_m
    assert s.sweeps > 0 and s.curvature_limit_met is None


def test_the_turning_limit_is_reported_when_the_floor_forbids_it() -> None:
    occ = np.zeros((12, 12), dtype=bool)
    occ[:8, 4:8] = True  # a wall to go around: a U-turn in a 0.4 m gap
    nav = navigation_map(OccupancyGrid(occ, resolution_m=0.1), ClearanceParams(border="obstacle"),
                         robot_radius_m=0.05)  # fmt: skip
    r = plan(nav, (1, 1), (10, 1), search=SearchParams(planner="astar"))
    wide = smooth_path(r, nav, SmoothingParams(smooth="elastic", min_turning_radius_m=5.0))
    assert wide.curvature_limit_met is False
    gentle = smooth_path(r, nav, SmoothingParams(smooth="elastic", min_turning_radius_m=0.01))
    assert gentle.curvature_limit_met is True


def test_shape_figures_by_hand() -> None:
    occ = np.zeros((5, 5), dtype=bool)
    occ[4, :] = True
    field = ClearanceField(navigation_map(OccupancyGrid(occ), ClearanceParams(border="open")))
    s = path_shape([[0.5, 0.5], [2.5, 0.5], [2.5, 2.5]], field)
    assert s.length_m == 4.0
    assert s.min_clearance_m == 1.5 and s.max_heading_change_rad == pytest.approx(math.pi / 2)
    # Resampled every cell, the right angle is one 90° turn over 1 m of arc.
    assert s.max_curvature_per_m == pytest.approx(math.pi / 2)
    # Mean clearance: 3.5 m along the bottom leg, then 3.5 -> 1.5 m up the other.
    assert s.mean_clearance_m == pytest.approx((2 * 3.5 + 2 * 2.5) / 4, abs=1e-6)


def test_bad_requests_are_refused() -> None:
    nav = navigation_map(OccupancyGrid(np.zeros((4, 4), dtype=bool)))
    with pytest.raises(ParameterError, match="empty"):
        smooth_path(np.zeros((0, 2)), nav)
    with pytest.raises(ParameterError, match="outside"):
        smooth_path([[0, 0], [9, 0]], nav)
    blocked = np.ones((3, 3), dtype=bool)
    blocked[0, 0] = False
    none = plan(navigation_map(OccupancyGrid(blocked)), (0, 0), (0, 0))
    assert none.found
    with pytest.raises(ParameterError, match="w_smooth"):
        SmoothingParams(smooth_w_smooth=0.6)
    with pytest.raises(ParameterError, match="smooth"):
        SmoothingParams(smooth="spline")  # type: ignore[arg-type]
    other = navigation_map(OccupancyGrid(np.zeros((4, 4), dtype=bool)), robot_radius_m=0.5)
    with pytest.raises(ParameterError, match="field"):
        smooth_path([[1, 1]], nav, field=ClearanceField(other))
