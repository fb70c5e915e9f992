"""Landmark (ALT) heuristics for Clearance A* on a prepared GridPlanner, against A*.

Run::

    .venv/bin/python benchmarks/bench_landmarks.py

Clearance A* (path penalty, λ = 8) with 8 landmarks against itself without and
against A* (jump point search where it pays, the default, with its jump table from
the second query: JPS+), and against cell-by-cell A* (``jump_points="off"``, the
A* the issue's targets were set against), per query, on: the
2048² random map of ``bench_astar_peers`` (its far query), Open World (the
paper's query, point robot) and the shared ROS maps (40 seeded pairs, 0.2 m robot;
skipped with a message when the data is absent). Precompute time and memory (16
bytes per cell per landmark) are reported; costs must agree with the plain
search (checked).
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path
from typing import Any

from _common import Check, far_apart_query, print_report, random_grid
from clearnav.bench.pairs import sample_pairs
from clearnav.grid import ClearanceParams, clearance_map, navigation_map
from clearnav.maps import get_scenario, load_map
from clearnav.planning import GridPlanner, warm_up

ROSMAPS = Path(__file__).resolve().parents[2] / "shared" / "data" / "rosmaps"
LANDMARKS = 8


def _compare(world: Any, queries: list[tuple[Any, Any]], rounds: int, **clr: Any) -> dict[str, Any]:
    # A* as issue 12's targets were set: any shortest path (the fastest, jump points).
    planners = {"astar": GridPlanner(world, "astar", cache_goal=False, tie_break="none"),
                "astar_cells": GridPlanner(world, "astar", cache_goal=False, jump_points="off",
                                           tie_break="none"),
                "clr": GridPlanner(world, "clearance-astar", cache_goal=False, **clr)}  # fmt: skip
    t0 = time.perf_counter()
    planners["clr_lm"] = GridPlanner(world, "clearance-astar", cache_goal=False,
                                     landmarks=LANDMARKS, **clr)  # fmt: skip
    prep_s = time.perf_counter() - t0
    per: dict[str, list[float]] = {k: [] for k in planners}
    worst = 0.0
    expansions = {k: 0 for k in planners}
    for s, g in queries:
        times: dict[str, list[float]] = {k: [] for k in planners}
        results: dict[str, Any] = {}
        for k in range(rounds):
            names = list(planners)
            for name in names[k % len(names) :] + names[: k % len(names)]:
                t = time.perf_counter()
                results[name] = planners[name].plan(s, g)
                times[name].append(time.perf_counter() - t)
        for name in planners:
            per[name].append(statistics.median(times[name]))
            expansions[name] += results[name].expansions
        worst = max(worst, abs(results["clr"].cost - results["clr_lm"].cost)
                    / max(results["clr"].cost, 1.0))  # fmt: skip
    med = {k: statistics.median(v) * 1e3 for k, v in per.items()}
    return {
        "astar_ms": med["astar"], "clr_ms": med["clr"], "clr_landmarks_ms": med["clr_lm"],
        "astar_cells_ms": med["astar_cells"],
        "clr_over_astar": med["clr"] / med["astar"],
        "clr_landmarks_over_astar": med["clr_lm"] / med["astar"],
        "clr_landmarks_over_astar_cells": med["clr_lm"] / med["astar_cells"],
        "mean_expansions": {k: v / len(queries) for k, v in expansions.items()},
        "precompute_s": prep_s, "landmark_bytes_per_cell": 16 * LANDMARKS,
        "max_rel_cost_difference": worst, "queries": len(queries),
    }  # fmt: skip


def run() -> dict[str, Any]:
    """Every map; returns the comparisons and the checks of issue 12's targets."""
    warm_up()
    out: dict[str, Any] = {}
    blocked = random_grid(2048, 0.2, 2024)
    q = far_apart_query(blocked)
    clr = clearance_map(blocked, metric="euclidean", unknown="obstacle", border_is_obstacle=True)
    out["random-2048"] = _compare(blocked, [(q.start, q.goal)], 3, weight=8.0, clearance=clr)
    s = get_scenario("open-world")
    nav = navigation_map(s.grid, ClearanceParams(safety_margin_m=0.0), robot_radius_m=0.0)
    out["open-world"] = _compare(nav, [((5, 5), (95, 95))], 21, weight=8.0)
    for name in ("turtlebot3_world", "willow-2010-02-18-0.10", "collection1-cropped"):
        path = ROSMAPS / f"{name}.yaml"
        if not path.exists():
            out[name] = f"absent: {path}"
            continue
        nav = navigation_map(load_map(path), robot_radius_m=0.2)
        pairs = sample_pairs(nav, count=40, seed=33, min_distance_m=3.0)
        out[name] = _compare(nav, [(p.start, p.goal) for p in pairs], 3)
    checks = [Check(target="2048²: prepared Clearance A* (λ=8, 8 landmarks) / A* time", unit="x",
                    op="<=", value=out["random-2048"]["clr_landmarks_over_astar"],
                    threshold=1.2)]  # fmt: skip
    for name, r in out.items():
        if isinstance(r, dict) and name not in ("random-2048", "open-world"):
            checks.append(Check(target=f"{name}: prepared Clearance A* (8 landmarks) / A* time",
                                unit="x", op="<=", value=r["clr_landmarks_over_astar"],
                                threshold=1.2))  # fmt: skip
            checks.append(Check(target=f"{name}: the same / cell-by-cell A* time", unit="x",
                                op="<=", value=r["clr_landmarks_over_astar_cells"],
                                threshold=1.2))  # fmt: skip
    checks.append(Check(target="Open World: prepared Clearance A* (path, λ=8) query", unit="ms",
                        op="<=", value=out["open-world"]["clr_landmarks_ms"], threshold=0.5))  # fmt: skip
    checks.append(Check(target="landmark costs vs plain search (relative, worst)", unit="", op="<=",
                        value=max(r["max_rel_cost_difference"] for r in out.values()
                                  if isinstance(r, dict)), threshold=1e-9))  # fmt: skip
    return {"results": out, "checks": [c.as_dict() for c in checks]}


if __name__ == "__main__":
    print_report("landmark heuristics", run())
