"""The navigation map: one policy, both clearance maps, the robot's floor, the cache."""

from __future__ import annotations

import numpy as np
import pytest

from clearnav.errors import ParameterError
from clearnav.grid import (
    ClearanceParams,
    NavigationMap,
    OccupancyGrid,
    clearance_map,
    edge_clearance_map,
    navigation_map,
)


def grid_with_post() -> OccupancyGrid:
    occ = np.zeros((9, 12), dtype=bool)
    occ[4, 6] = True
    unknown = np.zeros_like(occ)
    unknown[0, 0] = True
    return OccupancyGrid(occ, resolution_m=0.1, unknown=unknown)


def test_the_border_follows_the_unknown_policy_unless_set() -> None:
    assert ClearanceParams().border_is_obstacle
    assert not ClearanceParams(unknown="free").border_is_obstacle
    assert not ClearanceParams(border="open").border_is_obstacle
    assert ClearanceParams(unknown="free", border="obstacle").border_is_obstacle


def test_maps_are_the_policy_maps_and_the_floor_is_radius_plus_margin() -> None:
    g = grid_with_post()
    nav = NavigationMap.build(g, ClearanceParams(safety_margin_m=0.05), robot_radius_m=0.15)
    ref = clearance_map(g, border_is_obstacle=True)
    body = edge_clearance_map(g, border_is_obstacle=True)
    np.testing.assert_array_equal(nav.clearance.distance_cells, ref.distance_cells)
    np.testing.assert_array_equal(nav.body_clearance.distance_cells, body.distance_cells)
    assert nav.min_clearance_cells == pytest.approx(2.0) and nav.floor_to == "edges"
    np.testing.assert_array_equal(nav.passable, ~g.blocked() & (body.distance_cells >= 2.0))
    assert nav.guarantees_footprint


def test_d_min_is_a_literal_centre_floor() -> None:
    nav = NavigationMap.build(grid_with_post(), ClearanceParams(d_min=2.0), robot_radius_m=0.3)
    assert nav.min_clearance_cells == 2.0 and nav.floor_to == "centres"
    assert not nav.guarantees_footprint
    np.testing.assert_array_equal(nav.floor_distance, nav.clearance.distance_cells)


def test_unknown_free_unblocks_unknown_cells() -> None:
    g = grid_with_post()
    assert NavigationMap.build(g).blocked[0, 0]
    assert not NavigationMap.build(g, ClearanceParams(unknown="free")).blocked[0, 0]


@pytest.mark.parametrize("radii", [(0.1, 0.3), (0.3, 0.1), (0.0, 0.2)])
def test_the_cache_gives_what_a_fresh_build_gives(radii: tuple[float, float]) -> None:
    g = grid_with_post()
    first = navigation_map(g, robot_radius_m=radii[0])
    assert navigation_map(g, robot_radius_m=radii[0]) is first
    second = navigation_map(g, robot_radius_m=radii[1])
    fresh = NavigationMap.build(g, robot_radius_m=radii[1])
    assert second.clearance is first.clearance  # shared, not recomputed
    assert second.min_clearance_cells == fresh.min_clearance_cells
    np.testing.assert_array_equal(second.passable, fresh.passable)


def test_bad_input_is_refused_with_the_rule() -> None:
    with pytest.raises(ParameterError, match="robot_radius_m must be >= 0"):
        NavigationMap.build(grid_with_post(), robot_radius_m=-0.1)
    with pytest.raises(ParameterError, match="OccupancyGrid"):
        NavigationMap.build(np.zeros((3, 3), dtype=bool))  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="border must be one of"):
        ClearanceParams(border="wall")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="safety_margin"):
        ClearanceParams(safety_margin_m=float("nan"))
