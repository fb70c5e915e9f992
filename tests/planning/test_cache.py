"""PlannerCache: planners kept per map and configuration, lent to one thread at a time."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from clearnav.errors import ParameterError
from clearnav.grid import OccupancyGrid, navigation_map
from clearnav.planning import PenaltyParams, PlanStatus, SearchParams
from clearnav.planning.cache import PlannerCache


def _nav(seed: int = 0) -> object:
    occ = np.zeros((30, 40), dtype=bool)
    occ[5:25, 20 + seed] = True
    return navigation_map(OccupancyGrid(occ, resolution_m=0.1), robot_radius_m=0.0)


def test_the_same_map_and_configuration_get_the_same_planner_whatever_the_budget() -> None:
    cache = PlannerCache()
    nav = _nav()
    with cache.lease(nav, SearchParams(), PenaltyParams()) as a:  # type: ignore[arg-type]
        pass
    with cache.lease(nav, SearchParams(max_expansions=10), PenaltyParams()) as b:  # type: ignore[arg-type]
        pass
    with cache.lease(nav, SearchParams(), PenaltyParams(weight=2.0)) as c:  # type: ignore[arg-type]
        pass
    assert a is b and c is not a
    assert (cache.hits, cache.misses, len(cache)) == (1, 2, 2)


def test_the_least_recently_used_planner_is_dropped() -> None:
    cache = PlannerCache(max_planners=2)
    navs = [_nav(k) for k in range(3)]
    planners = []
    for nav in navs:
        with cache.lease(nav, SearchParams(), PenaltyParams()) as p:  # type: ignore[arg-type]
            planners.append(p)
    assert len(cache) == 2
    with cache.lease(navs[0], SearchParams(), PenaltyParams()) as again:  # type: ignore[arg-type]
        assert again is not planners[0]  # dropped, built anew
    with cache.lease(navs[2], SearchParams(), PenaltyParams()) as kept:  # type: ignore[arg-type]
        assert kept is planners[2]


def test_a_planner_in_use_is_not_lent_twice() -> None:
    cache = PlannerCache()
    nav = _nav()
    inside = threading.Event()
    release = threading.Event()
    seen: list[object] = []

    def hold() -> None:
        with cache.lease(nav, SearchParams(), PenaltyParams()) as p:  # type: ignore[arg-type]
            seen.append(p)
            inside.set()
            release.wait(10)

    t = threading.Thread(target=hold)
    t.start()
    try:
        assert inside.wait(10)
        with cache.lease(nav, SearchParams(), PenaltyParams()) as other:  # type: ignore[arg-type]
            assert other is not seen[0]
            assert other.plan((2, 2), (35, 25)).found
    finally:
        release.set()
        t.join(10)
    with cache.lease(nav, SearchParams(), PenaltyParams()) as p:  # type: ignore[arg-type]
        assert p is seen[0]


def test_a_bad_size_is_refused() -> None:
    with pytest.raises(ParameterError, match="max_planners must be an integer >= 1, got 0"):
        PlannerCache(max_planners=0)
    with pytest.raises(ParameterError, match=r"max_cells must be an integer >= 1, got 1\.5"):
        PlannerCache(max_cells=1.5)  # type: ignore[arg-type]


def test_the_cells_bound_drops_planners_and_keeps_none_larger_than_it() -> None:
    cache = PlannerCache(max_planners=8, max_cells=2 * 30 * 40)
    navs = [_nav(k) for k in range(3)]
    for nav in navs:
        with cache.lease(nav, SearchParams(), PenaltyParams()):  # type: ignore[arg-type]
            pass
    assert len(cache) == 2
    kept = len(cache)
    huge = navigation_map(OccupancyGrid(np.zeros((60, 60), dtype=bool)))
    with cache.lease(huge, SearchParams(), PenaltyParams()) as p:  # type: ignore[arg-type]
        assert p.plan((2, 2), (55, 55)).found
    assert len(cache) == kept  # lent, not kept, and nothing dropped for it


def test_the_same_query_again_gets_the_same_answer_and_a_new_start_walks_the_field() -> None:
    cache = PlannerCache()
    occ = np.zeros((30, 40), dtype=bool)  # open: many equally short paths
    nav = navigation_map(OccupancyGrid(occ), robot_radius_m=0.0)
    search = SearchParams(planner="astar")
    first = cache.plan(nav, search, PenaltyParams(), (2, 2), (35, 25))  # type: ignore[arg-type]
    again = cache.plan(nav, search, PenaltyParams(), (2, 2), (35, 25))  # type: ignore[arg-type]
    assert again is first
    built = cache.plan(nav, search, PenaltyParams(), (3, 2), (35, 25))  # type: ignore[arg-type]
    walked = cache.plan(nav, search, PenaltyParams(), (2, 3), (35, 25))  # type: ignore[arg-type]
    assert built.expansions >= int(np.count_nonzero(nav.passable)) - 1
    assert walked.expansions == len(walked.path_cells) - 1
    # A budget-stopped answer is not kept: the next one searches again.
    tight = SearchParams(max_expansions=2)  # Clearance A*: cell by cell
    a = cache.plan(nav, tight, PenaltyParams(), (2, 2), (35, 25))  # type: ignore[arg-type]
    b = cache.plan(nav, tight, PenaltyParams(), (2, 2), (35, 25))  # type: ignore[arg-type]
    assert a.status is b.status is PlanStatus.EXPANSION_LIMIT and a is not b
