"""Every planner's path keeps the robot's exact disc clear, swept along every segment.

The claim of the navigation map: with the floor measured to obstacle edges, a
path through passable cells is collision-free for the disc of the robot radius
at every point of every step, not just at the cell centres. Checked here by an
independent sampler (tests.support.swept_disc) on the clearance scenarios and the
shared ROS maps, for every planner and radii 0.1–0.4 m, with no safety margin
(the bare guarantee) and with the default one (which it must add on top).
"""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np
import pytest

from clearnav.bench.pairs import sample_pairs
from clearnav.errors import NoFreePairError, RequestError
from clearnav.grid import ClearanceParams, NavigationMap, navigation_map
from clearnav.maps import CLEARANCE_SCENARIOS, get_scenario, read_rosmap
from clearnav.planning import PLANNERS, PlannerName, SearchParams, plan
from tests.support.swept_disc import swept_disc_margin_m

RADII_M = (0.1, 0.2, 0.3, 0.4)
BARE = ClearanceParams(safety_margin_m=0.0)


def check_plans(nav: NavigationMap, queries: list[tuple[tuple[int, int], tuple[int, int]]]) -> int:
    """Plan every query with every planner; return how many paths were checked."""
    checked = 0
    margin_m = nav.params.safety_margin_m
    for start, goal in queries:
        for name in PLANNERS:
            planner: PlannerName = name
            try:
                r = plan(nav, start, goal, search=SearchParams(planner=planner))
            except RequestError:
                continue  # the robot does not fit at this start or goal
            if not r.found:
                continue
            worst = swept_disc_margin_m(nav.grid, nav.blocked, r.path_world_m, nav.robot_radius_m)
            assert worst >= margin_m - 1e-9, (nav, name, start, goal, worst)
            checked += 1
    return checked


@pytest.mark.parametrize("radius_m", RADII_M)
@pytest.mark.parametrize("scenario", CLEARANCE_SCENARIOS)
def test_clearance_scenarios(scenario: str, radius_m: float) -> None:
    s = get_scenario(scenario)
    checked = 0
    for policy in (BARE, ClearanceParams()):
        nav = navigation_map(s.grid, policy, robot_radius_m=radius_m)
        queries = [(s.start_cell, s.goal_cell)]
        with contextlib.suppress(NoFreePairError):  # the robot may fit nowhere at this radius
            queries += [(p.start, p.goal) for p in sample_pairs(nav, count=4, seed=5,
                                                                  min_distance_m=1.0)]  # fmt: skip
        checked += check_plans(nav, queries)
    if radius_m <= 0.2:
        assert checked > 0  # the scenarios are built for a 0.2 m robot


@pytest.mark.parametrize("radius_m", RADII_M)
def test_shared_ros_maps(rosmaps_dir: Path, radius_m: float) -> None:
    maps = sorted(rosmaps_dir.glob("*.yaml"))
    assert maps, f"no map_server YAML in {rosmaps_dir}"
    checked = 0
    for path in maps:
        grid = read_rosmap(path)
        nav = navigation_map(grid, BARE, robot_radius_m=radius_m)
        try:
            pairs = sample_pairs(nav, count=3, seed=11, min_distance_m=2.0)
        except NoFreePairError:
            continue  # a small map where a robot this wide cannot travel 2 m
        n = check_plans(nav, [(p.start, p.goal) for p in pairs])
        assert n == 3 * len(PLANNERS), path.name  # connected pairs: every planner finds one
        checked += n
    assert checked > 0


def test_the_check_fails_where_the_floor_is_measured_between_centres() -> None:
    # The same query on a map whose floor is d_min = radius / resolution (centres):
    # the bare-A* path comes closer than the radius, and the sampler sees it.
    s = get_scenario("doorway")
    r_m = 0.2
    nav = NavigationMap.build(s.grid, ClearanceParams(d_min=r_m / s.grid.resolution_m),
                              robot_radius_m=r_m)  # fmt: skip
    path = plan(nav, s.start_cell, s.goal_cell, search=SearchParams(planner="astar"))
    assert swept_disc_margin_m(nav.grid, nav.blocked, path.path_world_m, r_m) < -0.01
    assert np.all(nav.floor_distance[path.path_cells[:, 1], path.path_cells[:, 0]] >= 4.0 - 1e-9)
