"""The paper's results table, reproduced by the seed-compatible planner (PAPER.md §2).

All 16 rows, every column but Time, to the paper's two decimals, plus the
obstacle counts. dLen and dMinClr come from unrounded values (+0.59, not +0.58).
"""

from __future__ import annotations

import pytest

from clearnav.maps import get_scenario
from clearnav.planning import path_metrics, seed_clearance_astar, seed_clearance_map

# scenario: (obstacle cells, {λ: (Length, MinClr, AvgClr, Safe%, dLen, dMinClr)})
PAPER_TABLE = {
    "narrow-corridor": (
        1200,
        {lam: (12.73, 2.00, 11.00, 90.0, 0.00, 0.00) for lam in (0, 2, 6, 10)},
    ),
    "dense": (
        750,
        {
            0: (48.87, 1.00, 4.31, 45.2, 0.00, 0.00),
            2: (48.87, 1.00, 4.90, 64.3, 0.00, 0.00),
            6: (48.87, 1.00, 5.50, 88.1, 0.00, 0.00),
            10: (48.87, 1.00, 5.19, 64.3, 0.00, 0.00),
        },
    ),
    "u-trap": (
        400,
        {lam: (5.24, 23.00, 26.60, 100.0, 0.00, 0.00) for lam in (0, 2, 6, 10)},
    ),
    "open-world": (
        1776,
        {
            0: (136.07, 1.00, 7.06, 74.5, 0.00, 0.00),
            2: (136.07, 2.00, 7.21, 74.5, 0.00, 1.00),
            6: (136.65, 2.00, 7.91, 97.2, 0.59, 1.00),
            10: (137.82, 3.00, 8.51, 100.0, 1.76, 2.00),
        },
    ),
}


@pytest.mark.parametrize("name", sorted(PAPER_TABLE))
def test_paper_rows(name: str) -> None:
    cells, rows = PAPER_TABLE[name]
    scenario = get_scenario(name)
    assert int(scenario.grid.occupied.sum()) == cells
    clearance = seed_clearance_map(scenario.grid)
    base = None
    for lam, expected in rows.items():
        r = seed_clearance_astar(
            scenario.grid, scenario.start_cell, scenario.goal_cell, weight=lam, clearance=clearance
        )
        assert r.found
        m = path_metrics(r.path_cells, clearance, safe_clearance=3.0)
        base = base or m
        got = (
            round(m.length_cells, 2),
            round(m.min_clearance, 2),
            round(m.mean_clearance, 2),
            round(100 * m.safe_fraction, 1),
            round(m.length_cells - base.length_cells, 2),
            round(m.min_clearance - base.min_clearance, 2),
        )
        assert got == expected, f"{name} λ={lam}"


def test_paper_mode_differs_from_the_default_planner() -> None:
    # The f-only penalty barely moves the path: at λ=2 on Open World the paper's
    # length equals plain A*'s, while the path-cost penalty really detours.
    from clearnav.planning import clearance_astar

    s = get_scenario("open-world")
    seed = seed_clearance_astar(s.grid, s.start_cell, s.goal_cell, weight=2)
    ours = clearance_astar(s.grid, s.start_cell, s.goal_cell, weight=2)
    assert round(seed.length_cells, 2) == 136.07
    assert ours.length_cells > seed.length_cells + 1.0
