"""The clearance tie-break of A* (issue 14, item 0): clearance gained, length kept, time paid.

Run::

    .venv/bin/python benchmarks/bench_tie_break.py [--pairs 100] [--rows 100]

A* by default returns, of the equally short paths, the one with the least
Σ length/(d + 1) (``tie_break="clearance"``); ``tie_break="none"`` returns any
shortest path (jump point search, with its jump table: JPS+). Both plan the same
queries on:

- the shared ROS maps (``../shared/data/rosmaps``), a 0.2 m robot, ``--pairs``
  seeded pairs drawn as ``clearnav bench rosmap`` draws them (its seed 33, 3 m
  apart): mean and minimum centre clearance of each path (metres, as ``bench
  rosmap`` reports them), the length, and the time per query;
- the MovingAI suites (``../shared/data/movingai``), a point robot, ``--rows``
  rows spread over each ``.scen``: clearance in cells, length, time;
- the 2048² random map of ``bench_astar_peers``, its far query: time.

Each contender plans its queries in one loop per round, ``--repeats`` rounds in
rotating order; a query's time is its median over the rounds. Maps that are
absent are skipped with a message. The checks: no path gets longer (relative
length difference ≤ 1e-12, the exact pairs make it 0), and the mean clearance
does not drop on any map.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

from _common import Check, far_apart_query, print_report, random_grid
from clearnav.bench.pairs import sample_pairs
from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
from clearnav.maps import find_map_for_scen, load_map, read_movingai_map, read_scen
from clearnav.planning import GridPlanner, warm_up
from clearnav.planning.metrics import path_metrics

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data"
ROSMAPS = ("turtlebot3_world", "willow-2010-02-18-0.10", "collection1-cropped")
CONTENDERS = {"clearance": {}, "none": {"tie_break": "none"},
              "none_cells": {"tie_break": "none", "jump_points": "off"}}  # fmt: skip


def _compare(world: Any, queries: list[tuple[Any, Any]], repeats: int) -> dict[str, Any]:
    planners = {k: GridPlanner(world, "astar", cache_goal=False, **v)  # type: ignore[arg-type]
                for k, v in CONTENDERS.items()}  # fmt: skip
    for p in planners.values():  # the jump table of JPS+ is built at the second query
        p.plan(*queries[0])
        p.plan(*queries[0])
    times: dict[str, list[list[float]]] = {k: [[] for _ in queries] for k in planners}
    results: dict[str, list[Any]] = {k: [None] * len(queries) for k in planners}
    names = list(planners)
    for r in range(repeats):
        for name in names[r % len(names) :] + names[: r % len(names)]:
            planner = planners[name]
            for i, (s, g) in enumerate(queries):
                t = time.perf_counter()
                results[name][i] = planner.plan(s, g)
                times[name][i].append(time.perf_counter() - t)
    per = {k: [statistics.median(v) for v in vs] for k, vs in times.items()}
    found = [i for i, r in enumerate(results["none"]) if r.found]
    length_diff = max((abs(results["clearance"][i].cost - results["none"][i].cost)
                       / max(results["none"][i].cost, 1.0) for i in found), default=0.0)  # fmt: skip
    out: dict[str, Any] = {"queries": len(queries), "found": len(found),
                           "max_rel_length_difference": length_diff}  # fmt: skip
    for name in ("clearance", "none"):
        ms = [path_metrics(results[name][i].path_cells, world) for i in found]
        out[name] = {
            "mean_clearance": float(np.mean([m.mean_clearance_m for m in ms])) if ms else 0.0,
            "min_clearance": float(np.mean([m.min_clearance_m for m in ms])) if ms else 0.0,
            "median_ms": statistics.median(per[name]) * 1e3,
        }
    gains = [path_metrics(results["clearance"][i].path_cells, world).mean_clearance_m
             - path_metrics(results["none"][i].path_cells, world).mean_clearance_m
             for i in found]  # fmt: skip
    out["none_cells"] = {"median_ms": statistics.median(per["none_cells"]) * 1e3}
    out["mean_clearance_gain"] = out["clearance"]["mean_clearance"] - out["none"]["mean_clearance"]
    out["min_clearance_gain"] = out["clearance"]["min_clearance"] - out["none"]["min_clearance"]
    out["paths_with_more_clearance"] = sum(g > 1e-12 for g in gains)
    out["paths_with_less_clearance"] = sum(g < -1e-12 for g in gains)
    out["time_over_none"] = out["clearance"]["median_ms"] / out["none"]["median_ms"]
    out["time_over_none_cells"] = out["clearance"]["median_ms"] / out["none_cells"]["median_ms"]
    return out


def run(pairs: int = 100, rows: int = 100, repeats: int = 3) -> dict[str, Any]:
    """Every map; returns the comparisons and the checks."""
    warm_up()
    out: dict[str, Any] = {}
    for name in ROSMAPS:
        path = SHARED / "rosmaps" / f"{name}.yaml"
        if not path.exists():
            out[name] = f"absent: {path}"
            continue
        nav = navigation_map(load_map(path), robot_radius_m=0.2)
        drawn = sample_pairs(nav, count=pairs, seed=33, min_distance_m=3.0)
        out[name] = {"unit": "m", **_compare(nav, [(p.start, p.goal) for p in drawn], repeats)}
    scens = sorted((SHARED / "movingai").glob("**/*.scen"))
    if not scens:
        out["movingai"] = f"absent: {SHARED / 'movingai'}"
    for scen in scens:
        grid = read_movingai_map(find_map_for_scen(scen))
        entries = read_scen(scen, grid=grid)
        step = max(1, len(entries) // rows)
        nav = navigation_map(grid, ClearanceParams(safety_margin_m=0.0), robot_radius_m=0.0)
        queries = [(e.start, e.goal) for e in entries[::step][:rows]]
        out[f"movingai/{scen.stem}"] = {"unit": "cells", **_compare(nav, queries, repeats)}
    blocked = random_grid(2048, 0.2, 2024)
    q = far_apart_query(blocked)
    nav = navigation_map(OccupancyGrid(blocked), ClearanceParams(safety_margin_m=0.0),
                         robot_radius_m=0.0)  # fmt: skip
    out["random-2048"] = {"unit": "cells", **_compare(nav, [(q.start, q.goal)], repeats)}
    done = {k: v for k, v in out.items() if isinstance(v, dict)}
    checks = [
        Check(target="tie-break: path length vs any shortest path (relative, worst)", unit="",
              op="<=", value=max(r["max_rel_length_difference"] for r in done.values()),
              threshold=1e-12),
        Check(target="tie-break: mean clearance gain, worst map (m or cells)", unit="",
              op=">=", value=min(r["mean_clearance_gain"] for r in done.values()),
              threshold=0.0),
    ]  # fmt: skip
    return {"results": out, "checks": [c.as_dict() for c in checks]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=100)
    parser.add_argument("--rows", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print_report("the clearance tie-break of A*", run(args.pairs, args.rows, args.repeats))


if __name__ == "__main__":
    main()
