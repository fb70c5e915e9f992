"""A search stops when its ``cancel`` event is set: before it starts, or mid-search.

Each of the five kernels is covered: BFS, the clearance tie-break (``astar``,
``dijkstra`` at their defaults), jump point search (the same with
``tie_break="none"``), the radix-heap A* (and ``jump_points="off"``) and the
best-first heap (``clearance-astar``, ``gbfs``). The map is 3000² with a wall
across it and one gap at the far end, so a search from one side to the other has
millions of expansions to do; jump point search, which crosses open space in a
few expansions, gets the same map strewn with random blocks instead.
"""

from __future__ import annotations

import threading
import time
from functools import cache

import numpy as np
import pytest
from numpy.typing import NDArray

from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
from clearnav.planning import GridPlanner, PlanStatus, SearchParams, plan
from clearnav.planning._kernels import PROGRESS_EVERY

SIZE = 3000
START = (0, 0)
GOAL = (SIZE - 1, 0)

# planner name ("/jps": tie_break="none", "/cells": that and jump_points="off") -> the
# kernel it runs (checked, so each kernel stays covered)
KERNELS = {
    "bfs": "bfs",
    "astar": "tie_break",
    "dijkstra": "tie_break",
    "astar/jps": "jps",
    "dijkstra/jps": "jps",
    "astar/cells": "monotone",
    "dijkstra/cells": "monotone",
    "clearance-astar": "best_first",
    "gbfs": "best_first",
}


@cache
def walled() -> NDArray[np.bool_]:
    """Open, with a wall at x = SIZE // 2 whose only gap is the top row."""
    blocked = np.zeros((SIZE, SIZE), dtype=bool)
    blocked[: SIZE - 1, SIZE // 2] = True
    return blocked


@cache
def cluttered() -> NDArray[np.bool_]:
    """The walled map with 15 % of its cells blocked at random (corners kept free)."""
    blocked = walled() | (np.random.default_rng(7).random((SIZE, SIZE)) < 0.15)
    for x, y in (START, GOAL, (SIZE - 1, SIZE - 1)):
        blocked[y, x] = False
    return blocked


@cache
def planner(name: str) -> GridPlanner:
    base, _, variant = name.partition("/")
    # No cost-to-go cache: these tests ask for the same goal again and again, and
    # must reach the kernel each time.
    if variant == "cells":
        return GridPlanner(walled(), base, jump_points="off", cache_goal=False, tie_break="none")
    if KERNELS[name] == "jps":  # forced: auto leaves random clutter to the cell kernel
        return GridPlanner(cluttered(), base, jump_points="on", cache_goal=False,
                           tie_break="none")  # fmt: skip
    return GridPlanner(walled(), base, cache_goal=False)


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_each_planner_runs_the_kernel_named(name: str) -> None:
    assert planner(name)._prepared.kernel == KERNELS[name]


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_cancel_set_before_the_start_stops_at_the_first_check(name: str) -> None:
    cancel = threading.Event()
    cancel.set()
    r = planner(name).plan(START, GOAL, cancel=cancel)
    assert r.status is PlanStatus.CANCELLED and r.status.value == "cancelled"
    assert not r.found and not r.optimal
    assert 0 <= r.expansions <= PROGRESS_EVERY
    assert r.path_cells.shape == (0, 2) and r.cost == float("inf")


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_cancel_from_another_thread_stops_a_long_search(name: str) -> None:
    p = planner(name)
    full = p.plan(START, GOAL)
    assert full.found
    cancel = threading.Event()
    progress: list[int] = []

    def when_started(done: int, _total: int) -> None:
        # Set from the watcher thread once the kernel has reported a count.
        progress.append(done)
        cancel.set()

    # Only a cancel, no progress callback: the small watcher alone.
    timer = threading.Timer(0.02, cancel.set)
    timer.start()
    try:
        r = p.plan(START, GOAL, cancel=cancel)
    finally:
        timer.cancel()
    assert r.status is PlanStatus.CANCELLED
    assert 0 < r.expansions < full.expansions
    if KERNELS[name] != "jps":  # it also checks after every 65536 cells its jumps scan
        assert r.expansions % PROGRESS_EVERY == 0  # stopped at one of the kernel's checks

    # With a progress callback too: the ticker thread copies the event. A timer sets it
    # as well, so the test does not hang on the first tick coming after a fast search.
    cancel.clear()
    timer = threading.Timer(0.02, cancel.set)
    timer.start()
    try:
        r = p.plan(START, GOAL, progress=when_started, cancel=cancel)
    finally:
        timer.cancel()
    assert r.status is PlanStatus.CANCELLED
    assert 0 < r.expansions < full.expansions


def test_a_cancelled_search_returns_long_before_the_full_one() -> None:
    p = planner("dijkstra/cells")
    started = time.perf_counter()
    full = p.plan(START, GOAL)
    full_s = time.perf_counter() - started
    cancel = threading.Event()
    cancel.set()
    started = time.perf_counter()
    r = p.plan(START, GOAL, cancel=cancel)
    assert r.status is PlanStatus.CANCELLED and r.expansions < full.expansions
    # Generous: the full search takes a second or more, the cancelled one ~4096 expansions.
    assert time.perf_counter() - started < full_s / 2


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_an_unset_cancel_changes_nothing(name: str) -> None:
    p = planner(name)
    plain = p.plan(START, (SIZE - 1, SIZE - 1))
    watched = p.plan(START, (SIZE - 1, SIZE - 1), cancel=threading.Event())
    assert watched.status is plain.status is PlanStatus.FOUND
    assert watched.expansions == plain.expansions and watched.cost == plain.cost
    np.testing.assert_array_equal(watched.path_cells, plain.path_cells)


def test_plan_passes_cancel_on() -> None:
    nav = NavigationMap.build(OccupancyGrid(walled()), ClearanceParams(), robot_radius_m=0.0)
    cancel = threading.Event()
    cancel.set()
    r = plan(nav, START, GOAL, search=SearchParams(planner="astar"), cancel=cancel)
    assert r.status is PlanStatus.CANCELLED and r.expansions <= PROGRESS_EVERY
    assert plan(nav, START, GOAL, search=SearchParams(planner="astar")).found
