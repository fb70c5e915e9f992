"""Golden results of every planner, pinned by hash: a kernel refactor must not move one.

Every planner configuration below (each kernel, each cost model, both penalty
modes, the paper's seed mode, budgets that run out) is run on seeded random grids
(5 to 200 cells a side, 0 to 40 % blocked, random endpoints) and on every built-in
scenario. Each outcome is reduced to ``(status, path cells, cost as float.hex,
expansions)`` and hashed per configuration (random grids) or per scenario and
configuration, so the golden file stays small while one changed expansion count
anywhere fails the test. Every option is passed explicitly, so a change of a
planner's defaults does not touch this file; the clearance maps come from
:mod:`clearnav.grid`, so a change there that moves a distance moves digests too.

After an *intended* change of search results, regenerate the file and say why in
the commit; ``--dump FILE`` writes every outcome, one per line, to diff two trees::

    .venv/bin/python -m tests.planning.test_kernel_golden --write
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from clearnav.errors import ClearnavError
from clearnav.grid.clearance import clearance_map
from clearnav.maps import get_scenario, scenario_names
from clearnav.planning import (
    PlanResult,
    astar,
    bfs,
    clearance_astar,
    dijkstra,
    greedy_best_first,
    seed_clearance_astar,
    seed_clearance_map,
)

GOLDEN = Path(__file__).with_name("kernel_golden.json")
N_RANDOM = 300

Cell = tuple[int, int]
Planner = Callable[[np.ndarray, Cell, Cell], PlanResult]


def _configs(grid: np.ndarray) -> dict[str, Planner]:
    """Every planner configuration by label; clearance maps are built once per grid."""
    clr = clearance_map(grid, metric="euclidean", unknown="obstacle", border_is_obstacle=False)
    seed_clr = seed_clearance_map(grid)

    def with_options(planner: Callable[..., PlanResult], **options: object) -> Planner:
        return lambda g, s, t: planner(g, s, t, **options)

    def a(**kw: object) -> Planner:
        options = {"tie_break": "none", **kw}  # any shortest path, unless a config asks
        return with_options(astar, unknown="obstacle", corner_cutting=False, **options)

    def a_cells(**kw: object) -> Planner:  # every cell expanded: the radix-heap kernel
        return a(jump_points="off", **kw)

    def ca(**kw: object) -> Planner:
        return with_options(clearance_astar, clearance=clr, unknown="obstacle", **kw)

    def sd(**kw: object) -> Planner:
        return with_options(seed_clearance_astar, clearance=seed_clr, **kw)

    plain = {"unknown": "obstacle", "corner_cutting": False}
    cells = {**plain, "jump_points": "off"}
    return {
        "astar8": a_cells(connectivity=8, heuristic="octile"),
        "astar8_jps": a(connectivity=8, heuristic="octile", jump_points="on"),
        "astar8_jps_euclid": a(connectivity=8, heuristic="euclidean", jump_points="on"),
        "astar8_jps_budget": a(
            connectivity=8, heuristic="octile", max_expansions=10, jump_points="on"
        ),
        "dijkstra8_jps": with_options(
            dijkstra, connectivity=8, jump_points="on", tie_break="none", **plain
        ),
        "astar8_cut": with_options(
            astar,
            connectivity=8,
            corner_cutting=True,
            heuristic="octile",
            unknown="obstacle",
            tie_break="none",
        ),
        "astar8_euclid": a_cells(connectivity=8, heuristic="euclidean"),
        "astar4": a(connectivity=4, heuristic="manhattan"),
        # An inadmissible heuristic runs on the binary-heap kernel with g_weight 1.
        "astar8_manhattan": a(connectivity=8, heuristic="manhattan", allow_inadmissible=True),
        "astar8_budget": a_cells(connectivity=8, heuristic="octile", max_expansions=40),
        "dijkstra8": with_options(dijkstra, connectivity=8, tie_break="none", **cells),
        "dijkstra4": with_options(dijkstra, connectivity=4, tie_break="none", **plain),
        # The clearance tie-break (the default of A* and Dijkstra): exact lengths, tie cost.
        "astar8_tie": a(connectivity=8, heuristic="octile", tie_break="clearance"),
        "astar8_tie_euclid": a(connectivity=8, heuristic="euclidean", tie_break="clearance"),
        "astar4_tie": a(connectivity=4, heuristic="manhattan", tie_break="clearance"),
        "astar8_tie_budget": a(
            connectivity=8, heuristic="octile", max_expansions=40, tie_break="clearance"
        ),
        "dijkstra8_tie": with_options(dijkstra, connectivity=8, tie_break="clearance", **plain),
        "clr_lambda0_tie": ca(
            weight=0.0, penalty="path", heuristic="octile", tie_break="clearance"
        ),
        "bfs8": with_options(bfs, connectivity=8, **plain),
        "bfs4": with_options(bfs, connectivity=4, **plain),
        "gbfs8": with_options(greedy_best_first, connectivity=8, heuristic="octile", **plain),
        "gbfs4_budget": with_options(
            greedy_best_first, connectivity=4, heuristic="manhattan", max_expansions=25, **plain
        ),
        "clr_path8": ca(weight=8.0, penalty="path", connectivity=8, heuristic="octile"),
        "clr_path4": ca(weight=2.0, penalty="path", connectivity=4, heuristic="manhattan"),
        "clr_path8_floor": ca(weight=8.0, penalty="path", min_clearance=1.5, heuristic="octile"),
        "clr_prio8": ca(weight=8.0, penalty="priority", connectivity=8, heuristic="octile"),
        # The band in metres at 1 m/cell: P = 3 cells above a floor of 0.
        "clr_band8": ca(weight=8.0, penalty="band", preferred_clearance=3.0, heuristic="octile"),
        "clr_prio8_euclid": ca(weight=2.0, penalty="priority", heuristic="euclidean"),
        "clr_prio8_budget": ca(
            weight=8.0, penalty="priority", heuristic="octile", max_expansions=60
        ),
        "seed0": sd(weight=0.0),
        "seed2": sd(weight=2.0),
        "seed8": sd(weight=8.0),
        "seed10": sd(weight=10.0),
        "seed8_floor": sd(weight=8.0, min_clearance=1.0),
        "seed6_budget": sd(weight=6.0, max_expansions=50),
    }


def _outcome(planner: Planner, grid: np.ndarray, start: Cell, goal: Cell) -> list[object]:
    try:
        r = planner(grid, start, goal)
    except ClearnavError as e:  # a floor that excludes an endpoint: a typed refusal
        return ["error", type(e).__name__]
    return [r.status.value, r.path_cells.tolist(), float(r.cost).hex(), r.expansions]


def random_cases(n: int = N_RANDOM) -> Iterator[tuple[np.ndarray, Cell, Cell]]:
    """``n`` seeded random grids (True = blocked) with two distinct free endpoints."""
    for seed in range(n):
        rng = np.random.default_rng([20261216, seed])
        h, w = (int(v) for v in rng.integers(5, 201, size=2))
        grid = rng.random((h, w)) < rng.uniform(0.0, 0.4)
        free = np.flatnonzero(~grid)
        if free.size < 2:
            grid[:] = False
            free = np.arange(grid.size)
        s, t = rng.choice(free, size=2, replace=False)
        yield grid, (int(s % w), int(s // w)), (int(t % w), int(t // w))


def scenario_cases() -> Iterator[tuple[str, np.ndarray, Cell, Cell]]:
    for name in scenario_names():
        sc = get_scenario(name)
        yield name, sc.grid.blocked(unknown="obstacle"), sc.start_cell, sc.goal_cell


def outcomes(n_random: int = N_RANDOM) -> Iterator[tuple[str, str, list[object]]]:
    """(group, configuration, outcome) for every case: group ``random`` or a scenario."""
    for grid, s, t in random_cases(n_random):
        for label, planner in _configs(grid).items():
            yield "random", label, _outcome(planner, grid, s, t)
    for name, grid, s, t in scenario_cases():
        for label, planner in _configs(grid).items():
            yield name, label, _outcome(planner, grid, s, t)


def digests(n_random: int = N_RANDOM) -> dict[str, dict[str, str]]:
    """Per group and configuration, a SHA-256 (16 hex digits) over its outcomes in order."""
    lines: dict[str, dict[str, list[str]]] = {}
    for group, label, out in outcomes(n_random):
        lines.setdefault(group, {}).setdefault(label, []).append(json.dumps(out))
    return {
        group: {k: hashlib.sha256("\n".join(v).encode()).hexdigest()[:16] for k, v in d.items()}
        for group, d in lines.items()
    }


def test_every_planner_matches_its_golden_results() -> None:
    golden = json.loads(GOLDEN.read_text())
    got = digests(golden["n_random"])
    moved = [
        f"{group}/{label}"
        for group, labels in golden["digests"].items()
        for label, want in labels.items()
        if got.get(group, {}).get(label) != want
    ]
    assert not moved, f"search results moved: {', '.join(moved)}"
    assert got.keys() == golden["digests"].keys()
    assert all(got[g].keys() == golden["digests"][g].keys() for g in got)


if __name__ == "__main__":
    if sys.argv[1:] == ["--write"]:
        GOLDEN.write_text(
            json.dumps({"n_random": N_RANDOM, "digests": digests()}, indent=1, sort_keys=True)
            + "\n"
        )
    elif len(sys.argv) == 3 and sys.argv[1] == "--dump":
        Path(sys.argv[2]).write_text(
            "\n".join(json.dumps([g, k, o]) for g, k, o in outcomes()) + "\n"
        )
    else:
        sys.exit("usage: python -m tests.planning.test_kernel_golden --write | --dump FILE")
