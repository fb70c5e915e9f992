"""Zones on the navigation map: keep-out blocked before the clearance transforms, caps kept."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.errors import CellBlockedError, InsufficientClearanceError
from clearnav.grid import (
    ClearanceParams,
    KeepoutZone,
    NavigationMap,
    OccupancyGrid,
    SpeedZone,
    Zones,
    keepout_mask,
    navigation_map,
    path_enters_keepout,
)
from clearnav.grid.clearance import edge_clearance_map
from clearnav.planning import astar
from clearnav.planning.escape import escape_cell
from tests.support.oracles import brute_force_escape

RES = 0.1


def _room(h: int = 20, w: int = 30) -> OccupancyGrid:
    return OccupancyGrid(np.zeros((h, w), dtype=bool), resolution_m=RES)


DOCK = Zones(keepout=(KeepoutZone([[1.0, 0.5], [1.6, 0.5], [1.6, 1.5], [1.0, 1.5]], name="dock"),))


def test_keepout_cells_are_blocked_before_the_transforms_like_walls() -> None:
    grid = _room()
    nav = NavigationMap.build(grid, robot_radius_m=0.2, zones=DOCK)
    keep = keepout_mask(DOCK, grid)
    assert np.array_equal(nav.keepout, keep) and not nav.keepout.flags.writeable
    assert np.array_equal(nav.blocked, keep)
    assert not nav.grid.occupied.any()  # the map itself is untouched: figures tell them apart
    # The floor distance is the one of a map whose keep-out cells were walls.
    walls = OccupancyGrid(keep, resolution_m=RES)
    want = edge_clearance_map(walls, unknown="obstacle", border_is_obstacle=True)
    assert np.array_equal(nav.body_clearance.distance_cells, want.distance_cells)
    # So the disc plus the margin stays out: every passable cell is >= 0.3 m from the zone.
    assert nav.passable.any()
    assert np.all(nav.floor_distance[nav.passable] * RES >= 0.3 - 1e-12)


def test_with_radius_the_cache_and_an_empty_map_keep_the_zones() -> None:
    grid = _room()
    nav = navigation_map(grid, robot_radius_m=0.2, zones=DOCK)
    assert navigation_map(grid, robot_radius_m=0.2, zones=DOCK) is nav
    plain = navigation_map(grid, robot_radius_m=0.2)
    assert plain is not nav and plain.zones is None and not plain.keepout.any()
    wider = navigation_map(grid, robot_radius_m=0.3, zones=DOCK)
    assert wider.zones is DOCK and wider.keepout is nav.keepout
    assert wider.blocked is nav.blocked


def test_speed_caps_are_computed_once_per_maximum_speed() -> None:
    zones = Zones(speed=(SpeedZone([[0, 0], [1, 0], [1, 1], [0, 1]], speed_percent=50),))
    nav = NavigationMap.build(_room(), zones=zones)
    caps = nav.speed_limit_m_s(0.8)
    assert caps is nav.speed_limit_m_s(0.8) and not caps.flags.writeable
    assert caps[5, 5] == pytest.approx(0.4) and math.isinf(caps[15, 25])
    assert not nav.blocked.any()  # a speed zone blocks nothing
    assert np.all(np.isinf(NavigationMap.build(_room()).speed_limit_m_s(1.0)))


def test_an_endpoint_in_keepout_names_the_zone_and_an_obstacle_stays_occupied() -> None:
    occ = np.zeros((20, 30), dtype=bool)
    occ[0, 0] = True
    nav = NavigationMap.build(OccupancyGrid(occ, resolution_m=RES), ClearanceParams(),
                              robot_radius_m=0.0, zones=DOCK)  # fmt: skip
    with pytest.raises(
        CellBlockedError, match="start cell \\(12, 10\\) is inside keep-out zone 'dock'"
    ):
        astar(nav, (12, 10), (25, 15))
    with pytest.raises(CellBlockedError, match="goal cell \\(0, 0\\) is an occupied cell"):
        astar(nav, (25, 15), (0, 0))


def test_a_start_inside_keepout_escapes_to_the_nearest_cell_outside_it() -> None:
    nav = NavigationMap.build(_room(), ClearanceParams(safety_margin_m=0.0), robot_radius_m=0.1,
                              zones=DOCK)  # fmt: skip
    e = escape_cell(nav, (11, 10), 1.0)
    assert e.moved and "inside keep-out zone 'dock'" in e.reason
    assert nav.passable[e.cell[1], e.cell[0]] and not nav.keepout[e.cell[1], e.cell[0]]
    with pytest.raises(InsufficientClearanceError, match="inside keep-out zone 'dock'"):
        escape_cell(nav, (13, 10), 0.2)  # the middle of the zone: 0.3 m from the nearest fit


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([0.1, 0.2]), st.sampled_from([0.4, 0.8]))
def test_keepout_escape_matches_a_brute_force_search(
    seed: int, radius_m: float, bound_m: float
) -> None:
    rng = np.random.default_rng(seed)
    h, w = (int(v) for v in rng.integers(8, 22, 2))
    occ = rng.random((h, w)) < rng.uniform(0.0, 0.15)
    x0, y0 = rng.uniform(0, w * RES * 0.7), rng.uniform(0, h * RES * 0.7)
    dx, dy = rng.uniform(0.15, 0.6, 2)
    zones = Zones(keepout=(KeepoutZone([[x0, y0], [x0 + dx, y0], [x0 + dx / 2, y0 + dy]]),))
    nav = NavigationMap.build(OccupancyGrid(occ, resolution_m=RES), robot_radius_m=radius_m,
                              zones=zones)  # fmt: skip
    barrier = nav.grid.blocked("obstacle")
    for y, x in np.argwhere(nav.keepout & ~barrier)[:5]:
        want = brute_force_escape(barrier, nav.floor_distance, nav.min_clearance_cells, RES,
                                  (int(x), int(y)), bound_m)  # fmt: skip
        if want is None:
            with pytest.raises(InsufficientClearanceError, match="keep-out"):
                escape_cell(nav, (int(x), int(y)), bound_m)
            continue
        got = escape_cell(nav, (int(x), int(y)), bound_m)
        assert got.cell == want and nav.passable[want[1], want[0]]


def test_a_planner_updated_with_a_new_grid_keeps_the_zones() -> None:
    from clearnav.planning import GridPlanner

    nav = NavigationMap.build(_room(), robot_radius_m=0.1, zones=DOCK)
    planner = GridPlanner(nav, "astar")
    occ = np.zeros((20, 30), dtype=bool)
    occ[18, 0] = True
    planner.update_map(OccupancyGrid(occ, resolution_m=RES))
    result = planner.plan((5, 10), (25, 10))
    assert result.found and not path_enters_keepout(DOCK, result.path_world_m)
    assert not NavigationMap.build(_room()).keepout.any()  # no zones: an all-False view
