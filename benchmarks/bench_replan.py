"""Replanning to the same goal: a GridPlanner's cost-to-go field against fresh searches.

Run::

    .venv/bin/python benchmarks/bench_replan.py [--size 2048] [--replans 20]

On the seeded 2048² random map (20 % obstacles) of ``bench_astar_peers``, for A*
and for Clearance A* (path penalty, λ = 8): one planner plans the far query, then
the same goal again (which builds the field: one backward Dijkstra over the map),
then ``--replans`` starts along the first path (a robot moving towards the goal),
each timed; a second planner without the cache plans the same queries fresh. The
costs must agree (checked); the target is replans ≤ 1 ms after the first.
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

from _common import Check, far_apart_query, print_report, random_grid
from clearnav.grid import clearance_map
from clearnav.planning import GridPlanner, warm_up


def _timed(planner: GridPlanner, start: tuple[int, int], goal: tuple[int, int]) -> Any:
    t0 = time.perf_counter()
    r = planner.plan(start, goal)
    return r, (time.perf_counter() - t0) * 1e3


def run(size_cells: int = 2048, replans: int = 20) -> dict[str, Any]:
    """Both planners' first plan, field build and replans; returns results and checks."""
    warm_up()
    blocked = random_grid(size_cells, 0.2, 2024)
    q = far_apart_query(blocked)
    clr = clearance_map(blocked, metric="euclidean", unknown="obstacle", border_is_obstacle=True)
    out: dict[str, Any] = {}
    checks = []
    for label, options in (("astar", {}), ("clearance-astar λ=8", {"weight": 8.0,
                                                                   "clearance": clr})):  # fmt: skip
        name = label.split()[0]
        cached = GridPlanner(blocked, name, **options)  # type: ignore[arg-type]
        fresh = GridPlanner(blocked, name, cache_goal=False, **options)  # type: ignore[arg-type]
        first, first_ms = _timed(cached, q.start, q.goal)
        _, build_ms = _timed(cached, q.start, q.goal)
        path = first.path_cells
        starts = [tuple(int(v) for v in path[k]) for k in
                  range(0, len(path) - 1, max(1, len(path) // replans))][:replans]  # fmt: skip
        replan_ms, fresh_ms, worst = [], [], 0.0
        for s in starts:
            a, ms = _timed(cached, s, q.goal)
            b, ms_fresh = _timed(fresh, s, q.goal)
            replan_ms.append(ms)
            fresh_ms.append(ms_fresh)
            worst = max(worst, abs(a.cost - b.cost) / max(b.cost, 1.0))
        out[label] = {
            "first_plan_ms": first_ms, "field_build_ms": build_ms,
            "replan_median_ms": statistics.median(replan_ms), "replan_max_ms": max(replan_ms),
            "fresh_median_ms": statistics.median(fresh_ms),
            "speedup_median": statistics.median(fresh_ms) / statistics.median(replan_ms),
            "max_rel_cost_difference": worst, "replans": len(starts),
        }  # fmt: skip
        checks += [
            Check(target=f"{label}: replan to the same goal, 2048², slowest", unit="ms", op="<=",
                  value=max(replan_ms), threshold=1.0),
            Check(target=f"{label}: replanned cost vs fresh plan (relative)", unit="", op="<=",
                  value=worst, threshold=1e-12),
        ]  # fmt: skip
    return {"results": out, "checks": [c.as_dict() for c in checks]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=2048)
    parser.add_argument("--replans", type=int, default=20)
    args = parser.parse_args()
    print_report("replanning to the same goal", run(args.size, args.replans))


if __name__ == "__main__":
    main()
