"""The paper's Open World scenario (100×100) end to end, warm, and in the paper's seed mode.

Run::

    .venv/bin/python benchmarks/bench_open_world.py [--repeats 500]

End to end = exact Euclidean clearance map + ``clearance_astar`` (penalty="path",
λ = 8), timed together around both calls, median over ``repeats`` warm runs.
Seed mode = the paper's planner reproduced (:func:`seed_clearance_astar` on
:func:`seed_clearance_map`), at the paper's λ values 0, 2, 6, 10 and at 8; the
paper timed the search alone, once and cold (21–33 ms on its machine), so the
search-only median is reported beside the end-to-end one.

The clearance map and the search are also timed alone, and the end-to-end run
is repeated with numba limited to one thread (the Euclidean transform's kernels
are ``parallel=True``; on a small map, waking worker threads on a busy shared
machine can cost more than the work).
"""

from __future__ import annotations

import argparse
from dataclasses import asdict, dataclass
from typing import Any

import numba
import numpy as np

from _common import Check, median_ms, print_report, time_interleaved
from clearnav.grid.clearance import clearance_map
from clearnav.maps.scenarios import get_scenario
from clearnav.planning import clearance_astar, seed_clearance_astar, seed_clearance_map, warm_up

# The paper's search times on Open World, ms (PAPER.md §2), by λ.
PAPER_OPEN_WORLD_MS = {0.0: 21.51, 2.0: 23.49, 6.0: 29.17, 10.0: 32.93}


@dataclass(frozen=True, kw_only=True)
class OpenWorldConfig:
    """Parameters of the Open World benchmark."""

    repeats: int = 500
    weight: float = 8.0
    seed_weights: tuple[float, ...] = (0.0, 2.0, 6.0, 8.0, 10.0)
    max_median_ms: float = 0.5


def run(config: OpenWorldConfig | None = None) -> dict[str, Any]:
    """Time Open World end to end and in seed mode; returns results and checks."""
    cfg = config or OpenWorldConfig()
    scenario = get_scenario("open-world")
    grid, start, goal = scenario.grid, scenario.start_cell, scenario.goal_cell
    warm_up()
    out: dict[str, Any] = {}

    threads = numba.get_num_threads()

    def end_to_end() -> None:
        clearance = clearance_map(grid, metric="euclidean")
        out["plan"] = clearance_astar(
            grid, start, goal, weight=cfg.weight, penalty="path", clearance=clearance
        )

    def end_to_end_one_thread() -> None:
        numba.set_num_threads(1)
        try:
            end_to_end()
        finally:
            numba.set_num_threads(threads)

    def end_to_end_priority() -> None:
        # The paper's formulation (penalty in f only) on clearnav's exact clearance map.
        clearance = clearance_map(grid, metric="euclidean")
        out["priority"] = clearance_astar(
            grid, start, goal, weight=cfg.weight, penalty="priority", clearance=clearance
        )

    def map_only() -> None:
        out["clearance"] = clearance_map(grid, metric="euclidean")

    def search_only() -> None:
        clearance_astar(
            grid, start, goal, weight=cfg.weight, penalty="path", clearance=out["clearance"]
        )

    map_only()
    e2e_times = time_interleaved(
        {
            "e2e": end_to_end,
            "e2e_1_thread": end_to_end_one_thread,
            "e2e_priority": end_to_end_priority,
            "map": map_only,
            "search": search_only,
        },
        cfg.repeats,
    )
    e2e_ms = median_ms(e2e_times["e2e"])
    plan = out["plan"]
    seed_map = seed_clearance_map(grid)
    seed_rows = []
    for lam in cfg.seed_weights:

        def seed_end_to_end(lam: float = lam) -> None:
            out["seed"] = seed_clearance_astar(
                grid, start, goal, weight=lam, clearance=seed_clearance_map(grid)
            )

        def seed_search(lam: float = lam) -> None:
            out["seed_search"] = seed_clearance_astar(
                grid, start, goal, weight=lam, clearance=seed_map
            )

        times = time_interleaved({"e2e": seed_end_to_end, "search": seed_search}, cfg.repeats)
        result = out["seed_search"]
        seed_rows.append(
            {
                "weight": lam,
                "end_to_end_median_ms": median_ms(times["e2e"]),
                "search_median_ms": median_ms(times["search"]),
                "search_time_ms_reported_median": result.time_ms,
                "length_cells": result.length_cells,
                "expansions": result.expansions,
                "paper_ms": PAPER_OPEN_WORLD_MS.get(lam),
            }
        )
    checks = [
        Check(
            target=f"Open World clearance map + Clearance A* (λ={cfg.weight:g}, path) median",
            value=e2e_ms,
            unit="ms",
            op="<=",
            threshold=cfg.max_median_ms,
        ),
        Check(
            target=f"Open World clearance map + Clearance A* (λ={cfg.weight:g}, priority) median",
            value=median_ms(e2e_times["e2e_priority"]),
            unit="ms",
            op="<=",
            threshold=cfg.max_median_ms,
        ),
    ]
    return {
        "config": asdict(cfg),
        "scenario": {"name": scenario.name, "shape": grid.shape, "start": start, "goal": goal},
        "end_to_end_median_ms": e2e_ms,
        "end_to_end_p90_ms": float(np.percentile(e2e_times["e2e"], 90) * 1e3),
        "end_to_end_one_numba_thread_median_ms": median_ms(e2e_times["e2e_1_thread"]),
        "end_to_end_priority_median_ms": median_ms(e2e_times["e2e_priority"]),
        "priority_plan": {
            "length_cells": out["priority"].length_cells,
            "expansions": out["priority"].expansions,
        },
        "clearance_map_median_ms": median_ms(e2e_times["map"]),
        "clearance_astar_median_ms": median_ms(e2e_times["search"]),
        "numba_threads": threads,
        "plan": {
            "length_cells": plan.length_cells,
            "cost": plan.cost,
            "expansions": plan.expansions,
            "path_cells": len(plan.path_cells),
        },
        "seed_mode": seed_rows,
        "checks": [c.as_dict() for c in checks],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=OpenWorldConfig.repeats)
    args = parser.parse_args()
    print_report("Open World", run(OpenWorldConfig(repeats=args.repeats)))


if __name__ == "__main__":
    main()
