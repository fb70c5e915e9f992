"""Every row of the shared MovingAI scenario files, solved by A* to its optimal length.

Octile cost, no corner cutting (SOURCES.md). Tolerances: 1e-4 for the 8-decimal
files, half a unit of the printed 6th digit (plus float32 slack) for %g files,
taken from :meth:`ScenarioEntry.tolerance`.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import pytest

from clearnav.grid import OccupancyGrid
from clearnav.maps import ScenarioEntry, find_map_for_scen, read_movingai_map, read_scen
from clearnav.planning import astar
from tests.support.data import shared_data_dir

# Rows per test, so that pytest-xdist can share the big files between workers.
CHUNK = 1000

SCEN_FILES = [
    "AR0011SR.map.scen",
    "arena2.map.scen",
    "den312d-random-1.scen",
    "lak303d-random-1.scen",
    "maze-32-32-2-even-1.scen",
    "maze-32-32-2-random-1.scen",
    "maze512-32-6.map.scen",
    "random-64-64-20-random-1.scen",
    "room-64-64-8-random-1.scen",
    "warehouse-10-20-10-2-1-random-1.scen",
]


def _chunks() -> list[tuple[str, int]]:
    """(file, first row) pairs; one unchunked entry per file when the data is absent."""
    data = shared_data_dir()
    out = []
    for name in SCEN_FILES:
        scen = None if data is None else data / "movingai" / name
        n_rows = 1
        if scen is not None and scen.is_file():
            lines = scen.read_text().splitlines()
            n_rows = sum(1 for line in lines[1:] if line.strip())  # after "version 1"
        out += [(name, first) for first in range(0, n_rows, CHUNK)]
    return out


@cache
def _load(scen: Path) -> tuple[OccupancyGrid, tuple[ScenarioEntry, ...]]:
    grid = read_movingai_map(find_map_for_scen(scen))
    return grid, tuple(read_scen(scen, grid=grid))


@pytest.mark.slow
@pytest.mark.parametrize(("scen_name", "first"), _chunks())
def test_every_row_matches_the_optimal_length(
    movingai_dir: Path, scen_name: str, first: int
) -> None:
    scen = movingai_dir / scen_name
    if not scen.is_file():
        pytest.skip(f"{scen} not in the shared data")
    grid, all_rows = _load(scen)
    assert all_rows
    rows = all_rows[first : first + CHUNK]
    assert rows, f"no rows from {first} in {scen_name}"
    failures = []
    for k, row in enumerate(rows):
        # Any shortest path (jump points) for every row; the default clearance tie-break
        # on every 25th, whose search expands cell by cell (its lengths are the same).
        r = astar(grid, row.start, row.goal, tie_break="none")
        if not r.found or abs(r.length_cells - row.optimal_length) > row.tolerance():
            failures.append((row.index, row.start, row.goal, row.optimal_length, r.length_cells))
        if k % 25 == 0:
            t = astar(grid, row.start, row.goal)
            if not t.found or abs(t.length_cells - row.optimal_length) > row.tolerance():
                failures.append((row.index, "tie-break", row.optimal_length, t.length_cells))
    assert not failures, f"{len(failures)} of {len(rows)} rows differ, first: {failures[:3]}"
