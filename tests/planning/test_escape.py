"""Start and goal escape: the nearest reachable cell where the robot fits, or the reason."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.errors import (
    CellBlockedError,
    InsufficientClearanceError,
    OutOfBoundsError,
    ParameterError,
)
from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
from clearnav.grid.navmap import NavigationMap
from clearnav.planning.escape import escape_cell
from tests.support.oracles import brute_force_escape


def _brute(nav: NavigationMap, x: int, y: int, bound_m: float) -> tuple[int, int] | None:
    return brute_force_escape(nav.blocked, nav.floor_distance, nav.min_clearance_cells,
                              nav.grid.resolution_m, (x, y), bound_m)  # fmt: skip


@settings(max_examples=150, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([0.15, 0.25, 0.4]), st.sampled_from([0.3, 0.8]))
def test_the_escape_is_the_nearest_reachable_cell_a_brute_force_search_finds(
    seed: int, radius_m: float, bound_m: float
) -> None:
    rng = np.random.default_rng(seed)
    h, w = rng.integers(6, 22, 2)
    occ = rng.random((h, w)) < rng.uniform(0.02, 0.25)
    nav = navigation_map(OccupancyGrid(occ, resolution_m=0.1), robot_radius_m=radius_m)
    for _ in range(6):
        x, y = int(rng.integers(0, w)), int(rng.integers(0, h))
        if nav.blocked[y, x]:
            with pytest.raises(CellBlockedError, match="is an obstacle"):
                escape_cell(nav, (x, y), bound_m)
            continue
        want = (x, y) if nav.passable[y, x] else _brute(nav, x, y, bound_m)
        if want is None:
            with pytest.raises(InsufficientClearanceError, match=f"no cell within {bound_m:g} m"):
                escape_cell(nav, (x, y), bound_m)
            continue
        got = escape_cell(nav, (x, y), bound_m)
        assert got.cell == want and got.original == (x, y)
        assert nav.passable[got.cell[1], got.cell[0]]
        assert got.moved_m == pytest.approx(math.hypot(want[0] - x, want[1] - y) * 0.1)
        assert got.moved == (want != (x, y)) and bool(got.reason) == got.moved


def test_a_start_against_a_wall_moves_out_of_the_floor_and_never_through_the_wall() -> None:
    occ = np.zeros((30, 40), dtype=bool)
    occ[:, 20] = True  # a wall; the room on the right is nearer for some cells
    nav = navigation_map(OccupancyGrid(occ, resolution_m=0.05),
                         ClearanceParams(safety_margin_m=0.0), robot_radius_m=0.2)  # fmt: skip
    # Cell 18's centre is 1.5 cells from the wall's edge; the floor is 4 cells: x <= 15.
    e = escape_cell(nav, (18, 15), 1.0)
    assert e.moved and e.cell == (15, 15) and e.moved_m == pytest.approx(0.15)
    assert "start cell (18, 15) has clearance 0.075 m" in e.reason
    assert e.reason.endswith("below the robot's floor of 0.2 m") and e.moved_m == pytest.approx(
        0.15
    )
    # Right beside the wall on its right side: it moves right (x >= 25), not across.
    e = escape_cell(nav, (21, 15), 1.0, name="goal")
    assert e.cell == (25, 15) and e.reason.startswith("goal cell (21, 15)")
    assert escape_cell(nav, (10, 15), 1.0).moved_m == 0.0


def test_no_room_within_the_bound_and_bad_requests_are_refused_with_the_rule() -> None:
    occ = np.ones((20, 20), dtype=bool)
    occ[8:12, 8:12] = False  # a closet smaller than the robot
    nav = navigation_map(OccupancyGrid(occ, resolution_m=0.1), robot_radius_m=0.3)
    with pytest.raises(
        InsufficientClearanceError,
        match=r"no cell within 0.5 m where the robot fits can be reached",
    ):
        escape_cell(nav, (9, 9), 0.5)
    with pytest.raises(CellBlockedError, match=r"start cell \(0, 0\) is an obstacle"):
        escape_cell(nav, (0, 0), 0.5)
    with pytest.raises(OutOfBoundsError, match=r"start cell \(20, 3\) is outside the 20x20 map"):
        escape_cell(nav, (20, 3), 0.5)
    with pytest.raises(ParameterError, match="max_distance_m"):
        escape_cell(nav, (9, 9), math.nan)
    with pytest.raises(ParameterError, match="start must be an"):
        escape_cell(nav, (9.5, 9), 0.5)


def test_a_cell_across_a_wall_is_never_the_escape() -> None:
    occ = np.zeros((30, 40), dtype=bool)
    occ[:, 20] = True
    occ[:, 26:] = True  # a slot 5 cells wide behind the wall: the robot fits nowhere in it
    nav = navigation_map(OccupancyGrid(occ, resolution_m=0.05),
                         ClearanceParams(safety_margin_m=0.0), robot_radius_m=0.2)  # fmt: skip
    assert not nav.passable[:, 21:26].any()
    # (15, 15), 0.3 m away on the other side of the wall, is within the bound but not reachable.
    with pytest.raises(InsufficientClearanceError, match="can be reached from it through free"):
        escape_cell(nav, (21, 15), 0.5)
