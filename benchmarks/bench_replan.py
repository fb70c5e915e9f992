"""Replanning to the same goal: a GridPlanner's cost-to-go field against fresh searches.

Run::

    .venv/bin/python benchmarks/bench_replan.py [--size 2048] [--replans 20]

On the seeded 2048² random map (20 % obstacles) of ``bench_astar_peers``, for A*
and for Clearance A* (path penalty, λ = 8): one planner plans the far query, then
the same goal again (which builds the field: one backward Dijkstra over the map),
then ``--replans`` starts along the first path (a robot moving towards the goal),
each timed; a second planner without the cache plans the same queries fresh. The
costs must agree (checked); the target is replans ≤ 1 ms after the first.

Then the map changes under the cached field: ``GridPlanner.mark_cells`` blocks 1,
16 and 256 cells on the middle of the first path (a person, a pallet, a closed
aisle), then frees them again. Each update rebuilds the map side (``map_ms``:
the clearance map and penalty arrays) and repairs the field in place
(``repair_ms``), against recomputing the field from scratch on the new map
(``recompute_ms``, one backward Dijkstra); the repaired field must equal the
recomputed one (checked, relative 1e-12).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from typing import Any

import numpy as np

from _common import Check, far_apart_query, print_report, random_grid
from clearnav.grid import clearance_map
from clearnav.planning import GridPlanner, _kernels, warm_up

EDIT_SIZES = (1, 16, 256)


def _timed(planner: GridPlanner, start: tuple[int, int], goal: tuple[int, int]) -> Any:
    t0 = time.perf_counter()
    r = planner.plan(start, goal)
    return r, (time.perf_counter() - t0) * 1e3


def _recompute_ms(planner: GridPlanner, goal_flat: int) -> tuple[float, np.ndarray]:
    """A fresh cost-to-go field of ``goal_flat`` on the planner's current map, timed."""
    p = planner._prepared
    dist = np.full(p.passable.shape[0], math.inf)
    succ = np.full(p.passable.shape[0], -1, np.int32)
    t0 = time.perf_counter()
    _kernels.cost_to_go(p.passable, p.step_mult, goal_flat, p.nb.offsets, p.nb.step_len,
                        p.nb.corner_a, p.nb.corner_b, dist, np.zeros(2, np.int64), succ)  # fmt: skip
    return (time.perf_counter() - t0) * 1e3, dist


def _repairs(planner: GridPlanner, path: np.ndarray) -> tuple[list[dict[str, Any]], float]:
    """Block then free cells on the middle of ``path``; each update against a recompute."""
    rows, worst = [], 0.0
    field = planner._field
    assert field is not None
    for count in EDIT_SIZES:
        mid = len(path) // 2
        # A square patch of about ``count`` cells centred on the path's middle cell.
        side = max(1, round(math.sqrt(count)))
        cx, cy = (int(v) for v in path[mid])
        xs, ys = np.meshgrid(np.arange(side) + cx - side // 2, np.arange(side) + cy - side // 2)
        cells = np.stack([xs.ravel(), ys.ravel()], 1)
        for action in ("block", "free"):
            update = (planner.mark_cells(blocked=cells) if action == "block"
                      else planner.mark_cells(free=cells))  # fmt: skip
            recompute_ms, exact = _recompute_ms(planner, field.goal)
            got = field.dist
            assert got is not None
            finite = np.isfinite(exact)
            same = np.array_equal(finite, np.isfinite(got))
            rel = float(np.max(np.abs(got[finite] - exact[finite]) / np.maximum(exact[finite], 1)))
            worst = max(worst, rel if same else math.inf)
            rows.append({"cells": int(cells.shape[0]), "action": action,
                         "cells_changed": update.cells_changed, "field": update.field,
                         "cells_cleared": update.cells_cleared,
                         "cells_settled": update.cells_settled, "map_ms": update.map_ms,
                         "repair_ms": update.repair_ms, "recompute_ms": recompute_ms,
                         "repair_speedup": recompute_ms / max(update.repair_ms, 1e-6)})  # fmt: skip
    return rows, worst


def run(size_cells: int = 2048, replans: int = 20) -> dict[str, Any]:
    """Both planners' first plan, field build and replans; returns results and checks."""
    warm_up()
    blocked = random_grid(size_cells, 0.2, 2024)
    q = far_apart_query(blocked)
    clr = clearance_map(blocked, metric="euclidean", unknown="obstacle", border_is_obstacle=True)
    out: dict[str, Any] = {}
    checks = []
    # A* as issue 12's targets were set, any shortest path: the clearance tie-break's
    # field has no repair (it is recomputed), measured in bench_tie_break.py.
    for label, options in (("astar", {"tie_break": "none"}),
                           ("clearance-astar λ=8", {"weight": 8.0, "clearance": clr})):  # fmt: skip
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
        repairs, repair_worst = _repairs(cached, path)
        out[label] = {
            "repairs": repairs, "repair_max_rel_difference": repair_worst,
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
            Check(target=f"{label}: repaired field vs recomputed (relative)", unit="", op="<=",
                  value=repair_worst, threshold=1e-12),
            Check(target=f"{label}: field repair speed-up over recomputing, 16 cells blocked",
                  unit="x", op=">=", threshold=1.0,
                  value=next(r["repair_speedup"] for r in repairs
                             if r["cells"] == 16 and r["action"] == "block")),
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
