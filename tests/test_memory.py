"""The memory guard: estimates, the limit policy, and refusals before anything large is allocated."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from clearnav import _memory as memory
from clearnav._memory import (
    MemoryEstimate,
    available_memory,
    check_memory,
    clearance_estimate,
    memory_limit,
    plan_estimate,
)
from clearnav.errors import ClearnavError, MemoryLimitError, ParameterError
from clearnav.grid import ClearanceParams, OccupancyGrid, clearance_map
from clearnav.grid.navmap import NavigationMap
from clearnav.planning import GridPlanner, astar, clearance_astar

SIDE = 3000


@pytest.fixture
def little_memory(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """The machine reports 50 MB available; returns a list counting the look-ups."""
    calls: list[int] = []

    def fake() -> tuple[int, str]:
        calls.append(1)
        return 50_000_000, "MemAvailable in /proc/meminfo"

    monkeypatch.setattr(memory, "available_memory", fake)
    return calls


def _grid(side: int = SIDE) -> OccupancyGrid:
    occ = np.zeros((side, side), dtype=bool)
    occ[side // 2, : side // 2] = True
    return OccupancyGrid(occ)


def test_the_plan_estimate_counts_the_maps_and_the_search() -> None:
    e = plan_estimate((SIDE, SIDE))
    # Two float64 clearance maps and a mask kept (17), then the search: mask (2),
    # multiplier (8), g + parent + heap position (16), open list (2).
    assert e.peak_bytes == 45 * SIDE * SIDE
    assert e.what == f"a {SIDE}x{SIDE} plan (clearance-astar)"
    # A* runs the clearance tie-break: its weight per cell (8), the exact length and the
    # tie cost (8 + 8), parent and heap position (4 + 4).
    assert plan_estimate((SIDE, SIDE), "astar").bytes_per_cell == 17 + 2 + 8 + 24 + 2
    assert plan_estimate((SIDE, SIDE), "bfs", navigation_map=False).bytes_per_cell == 2 + 12 + 2
    assert clearance_estimate((10, 10), border_is_obstacle=False).peak_bytes == 900
    with pytest.raises(ParameterError, match="planner must be one of"):
        plan_estimate((5, 5), "rrt")


def test_a_navigation_map_too_big_for_the_machine_is_refused_before_it_is_built(
    little_memory: list[int],
) -> None:
    with pytest.raises(MemoryLimitError) as info:
        NavigationMap.build(_grid(), ClearanceParams())
    message = str(info.value)
    assert f"{SIDE}x{SIDE}" in message
    assert "needs about 234 MB (26 B/cell)" in message
    assert "only 50 MB is available (MemAvailable in /proc/meminfo)" in message
    assert "memory_limit(None)" in message
    assert info.value.needed_bytes == 26 * SIDE * SIDE
    assert info.value.limit_bytes == 50_000_000
    assert isinstance(info.value, ClearnavError) and isinstance(info.value, MemoryError)


def test_every_allocating_entry_point_checks(little_memory: list[int]) -> None:
    grid = _grid()
    with pytest.raises(MemoryLimitError, match="clearance map"):
        clearance_map(grid)
    with pytest.raises(MemoryLimitError, match="plan \\(astar\\)"):
        astar(grid.occupied, (0, 0), (SIDE - 1, SIDE - 1), tie_break="none")
    with pytest.raises(MemoryLimitError, match="clearance map"):  # the tie-break's
        astar(grid.occupied, (0, 0), (SIDE - 1, SIDE - 1))
    with pytest.raises(MemoryLimitError):
        clearance_astar(grid, (0, 0), (SIDE - 1, SIDE - 1))


def test_the_override_lets_it_through_and_a_limit_of_bytes_refuses(
    little_memory: list[int],
) -> None:
    grid = _grid()
    with memory_limit(None):
        nav = NavigationMap.build(grid, ClearanceParams())
        planner = GridPlanner(nav, "astar")
    assert planner.plan((0, 0), (SIDE - 1, SIDE - 1)).found
    assert little_memory == []  # no look-up at all under memory_limit(None)
    with memory_limit(5e9):
        assert clearance_map(grid).shape == (SIDE, SIDE)
    with memory_limit(1e4), pytest.raises(MemoryLimitError, match="the limit is 10 kB"):
        clearance_map(np.zeros((100, 100), dtype=bool))
    # The block ended: the default policy (the machine's memory) is back.
    with pytest.raises(MemoryLimitError, match="is available"):
        clearance_map(grid)


def test_small_work_is_not_checked(little_memory: list[int]) -> None:
    grid = _grid(200)
    clearance_astar(NavigationMap.build(grid, ClearanceParams()), (0, 0), (199, 199))
    assert little_memory == []


def test_the_policy_belongs_to_the_thread_that_set_it(little_memory: list[int]) -> None:
    seen: list[BaseException | None] = []

    def other() -> None:
        try:
            check_memory(plan_estimate((SIDE, SIDE)))
            seen.append(None)
        except MemoryLimitError as exc:
            seen.append(exc)

    with memory_limit(None):
        thread = threading.Thread(target=other)
        thread.start()
        thread.join()
    assert isinstance(seen[0], MemoryLimitError)


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), "lots", True])
def test_bad_limits_are_refused(bad: object) -> None:
    with pytest.raises(ParameterError, match="limit_bytes"), memory_limit(bad):  # type: ignore[arg-type]  # the wrong types are the point
        pass


def test_the_machine_reports_its_memory() -> None:
    found = available_memory()
    if found is None:
        pytest.skip("this platform reports no available memory")
    available, source = found
    assert available > 0
    assert source


def test_an_estimate_reports_bytes_per_cell() -> None:
    assert MemoryEstimate("x", 4, 100).bytes_per_cell == 25.0
    assert memory.format_bytes(14.7e9) == "14.7 GB"
    assert memory.format_bytes(512) == "512 B"
