"""Jump point search against clearnav's cell-by-cell A* and pyastar2d, per query, in one process.

Run::

    .venv/bin/python benchmarks/bench_jps.py [--data ../shared/data/movingai] [--rows 200]

On each MovingAI suite (``.map`` + ``.scen``; skipped with a message when the
data is absent) up to ``--rows`` evenly spaced scenario rows are planned by:

- **auto**: ``GridPlanner(grid, "astar")``, the default: jump point search unless
  the blocked cells lie scattered as random clutter, then the cell-by-cell kernel;
  from its second query with the precomputed jump distances (JPS+: their build
  time and memory are reported per map);
- **jps**: ``jump_points="on", jump_table=False``: jump point search scanning the
  grid, as a one-shot call runs it;
- **cells**: ``jump_points="off"``, every cell expanded (A* before issue 12);

all without the cost-to-go cache (``cache_goal=False``), which would otherwise
answer the repeated rounds of a query by walking its field;
- **pyastar2d** (its own model: every step costs 1 whether straight or diagonal,
  and corners may be cut; reported as such, its lengths are not compared);
- **tcod** (``CustomGraph`` A*, clearnav's model in integer costs 100000/141421,
  no corner cutting; the graph is built once per map, outside the timer) and
  **scipy** ``csgraph.dijkstra`` (clearnav's model on a CSR graph built once per
  map; Dijkstra with no goal test, ``limit`` set just above the row's cost, so
  it is given the answer's size), as ``bench_astar_peers`` sets them up.

Each contender plans all the rows in one loop per round (as a program serving
queries would, its own data warm in the caches), ``--repeats`` rounds with the
contenders in rotating order (so a noisy neighbour slows all alike); a query's
time is its median over the rounds, wall clock around the call (validation and
result included, as a user sees it). Reported:
the median per-query time per map and the ratios, and a check that jps and cells
return the same cost and that both equal the row's optimal length. Then the
2048² random map of ``bench_astar_peers``: jps against cells on its far query.
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyastar2d
import tcod.path
from scipy.sparse.csgraph import dijkstra

from _common import Check, far_apart_query, print_report, random_grid
from bench_astar_peers import csr_grid_graph, tcod_graph
from clearnav.maps import find_map_for_scen, read_movingai_map, read_scen
from clearnav.planning import GridPlanner, warm_up

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "movingai"


@dataclass(frozen=True, kw_only=True)
class JpsConfig:
    """Parameters of the comparison and its targets (issue 12)."""

    data: Path = DATA
    rows: int = 200
    repeats: int = 4
    min_speedup_vs_cells: float = 3.0
    min_speedup_vs_pyastar2d: float = 2.0
    random_size_cells: int = 2048
    random_repeats: int = 5


def _median_ms(values: list[float]) -> float:
    return statistics.median(values) * 1e3


def _suite(scen: Path, cfg: JpsConfig) -> dict[str, Any]:
    grid = read_movingai_map(find_map_for_scen(scen))
    rows = read_scen(scen, grid=grid)
    step = max(1, len(rows) // cfg.rows)
    rows = rows[::step][: cfg.rows]
    planners = {"auto": GridPlanner(grid, "astar", cache_goal=False, tie_break="none"),
                "jps": GridPlanner(grid, "astar", jump_points="on", cache_goal=False, tie_break="none",
                                   jump_table=False),
                "cells": GridPlanner(grid, "astar", jump_points="off", cache_goal=False,
                                     tie_break="none")}  # fmt: skip
    blocked = grid.blocked("obstacle")
    weights = np.where(blocked, np.inf, 1.0).astype(np.float32)
    t0 = time.perf_counter()
    graph = tcod_graph(~blocked, 100_000, 141_421)
    csr = csr_grid_graph(~blocked)
    peers_build_ms = (time.perf_counter() - t0) * 1e3
    width = grid.width
    per: dict[str, list[float]] = {"auto": [], "jps": [], "cells": [], "pyastar2d": [],
                                   "tcod": [], "scipy": []}  # fmt: skip
    expansions = {"jps": 0, "cells": 0}
    cost_err = 0.0
    optimal_err = 0.0

    def query(name: str, row: Any) -> Any:
        if name == "pyastar2d":  # (row, column) order; its own cost model
            return pyastar2d.astar_path(weights, (row.start[1], row.start[0]),
                                        (row.goal[1], row.goal[0]), allow_diagonal=True)  # fmt: skip
        if name == "tcod":
            pf = tcod.path.Pathfinder(graph)
            pf.add_root((row.start[1], row.start[0]))
            return pf.path_to((row.goal[1], row.goal[0]))
        if name == "scipy":
            return dijkstra(csr, directed=True, indices=row.start[1] * width + row.start[0],
                            limit=row.optimal_length + row.tolerance() + 1e-6)  # fmt: skip
        return planners[name].plan(row.start, row.goal)

    # Each contender plans every row in one loop, as a program serving queries
    # would (its own data warm in the caches); the rounds rotate which contender
    # goes first, and a row's time is its median over the rounds.
    times: dict[str, list[list[float]]] = {k: [[] for _ in rows] for k in per}
    results: dict[str, list[Any]] = {}
    names = list(per)
    for k in range(cfg.repeats):
        for name in names[k % len(names) :] + names[: k % len(names)]:
            got = []
            for i, row in enumerate(rows):
                t0 = time.perf_counter()
                got.append(query(name, row))
                times[name][i].append(time.perf_counter() - t0)
            results[name] = got
    for name in per:
        per[name] = [statistics.median(t) for t in times[name]]
    for i, row in enumerate(rows):
        a, b, c = results["jps"][i], results["cells"][i], results["auto"][i]
        expansions["jps"] += a.expansions
        expansions["cells"] += b.expansions
        cost_err = max(cost_err, abs(a.cost - b.cost), abs(c.cost - b.cost))
        # The files' lengths are printed rounded (and some summed with √2 ≈ 1.4142):
        # in units of the row's own tolerance.
        optimal_err = max(optimal_err, abs(a.length_cells - row.optimal_length) / row.tolerance())
    return {
        "map": grid.name, "cells": f"{grid.width}x{grid.height}", "rows": len(rows),
        "kernel": planners["auto"]._prepared.kernel,
        "auto_ms": _median_ms(per["auto"]), "jps_ms": _median_ms(per["jps"]),
        "cells_ms": _median_ms(per["cells"]), "pyastar2d_ms": _median_ms(per["pyastar2d"]),
        "tcod_ms": _median_ms(per["tcod"]), "scipy_ms": _median_ms(per["scipy"]),
        "speedup_vs_tcod": statistics.median(per["tcod"]) / statistics.median(per["auto"]),
        "speedup_vs_scipy": statistics.median(per["scipy"]) / statistics.median(per["auto"]),
        "speedup_vs_scanning_jps": statistics.median(per["jps"])
        / statistics.median(per["auto"]),
        "jump_table_ms": planners["auto"].jump_table_s * 1e3,
        "jump_table_bytes_per_cell": (planners["auto"]._prepared.jump_table.nbytes
                                      / max(1, planners["auto"]._prepared.passable.shape[0])),
        "peers_graph_build_ms": peers_build_ms,
        "speedup_vs_cells": statistics.median(per["cells"]) / statistics.median(per["auto"]),
        "speedup_vs_pyastar2d": statistics.median(per["pyastar2d"])
        / statistics.median(per["auto"]),
        "jps_speedup_vs_cells": statistics.median(per["cells"]) / statistics.median(per["jps"]),
        "mean_expansions_jps": expansions["jps"] / len(rows),
        "mean_expansions_cells": expansions["cells"] / len(rows),
        "max_cost_difference": cost_err,
        "max_optimal_length_difference": optimal_err,
    }  # fmt: skip


def _random(cfg: JpsConfig) -> dict[str, Any]:
    blocked = random_grid(cfg.random_size_cells, 0.2, 2024)
    q = far_apart_query(blocked)
    planners = {"auto": GridPlanner(blocked, "astar", cache_goal=False, tie_break="none"),
                "jps": GridPlanner(blocked, "astar", jump_points="on", cache_goal=False, tie_break="none",
                                   jump_table=False),
                "cells": GridPlanner(blocked, "astar", jump_points="off", cache_goal=False,
                                     tie_break="none")}  # fmt: skip
    times: dict[str, list[float]] = {k: [] for k in planners}
    out: dict[str, Any] = {}
    for k in range(cfg.random_repeats + 1):
        names = list(planners)
        for name in names[k % len(names) :] + names[: k % len(names)]:
            p = planners[name]
            t0 = time.perf_counter()
            out[name] = p.plan(q.start, q.goal)
            times[name].append(time.perf_counter() - t0)
    times = {k: v[1:] for k, v in times.items()}  # the first round warms the caches
    return {
        "kernel": planners["auto"]._prepared.kernel,
        "auto_ms": _median_ms(times["auto"]), "jps_ms": _median_ms(times["jps"]),
        "cells_ms": _median_ms(times["cells"]),
        "ratio_auto_over_cells": statistics.median(times["auto"])
        / statistics.median(times["cells"]),
        "ratio_jps_over_cells": statistics.median(times["jps"]) / statistics.median(times["cells"]),
        "expansions_jps": out["jps"].expansions, "expansions_cells": out["cells"].expansions,
        "cost_difference": abs(out["jps"].cost - out["cells"].cost),
    }  # fmt: skip


def run(config: JpsConfig | None = None) -> dict[str, Any]:
    """Every suite found, then the random map; returns rows, totals and the checks."""
    cfg = config or JpsConfig()
    warm_up()
    scens = sorted(cfg.data.glob("*.scen")) if cfg.data.is_dir() else []
    suites = [_suite(s, cfg) for s in scens]
    random = _random(cfg)
    checks: list[Check] = []
    if suites:
        vs_cells = statistics.median(s["speedup_vs_cells"] for s in suites)
        vs_py = statistics.median(s["speedup_vs_pyastar2d"] for s in suites)
        checks += [
            Check(target="median over suites: A* (auto) speed-up over cell-by-cell A*",
                  value=vs_cells,
                  unit="x", op=">=", threshold=cfg.min_speedup_vs_cells),
            Check(target="median over suites: A* (auto) speed-up over pyastar2d (its own model)",
                  value=vs_py, unit="x", op=">=", threshold=cfg.min_speedup_vs_pyastar2d),
            Check(target="slowest suite: A* (auto) speed-up over tcod (same model)", unit="x",
                  op=">=", threshold=1.0, value=min(s["speedup_vs_tcod"] for s in suites)),
            Check(target="slowest suite: A* (auto) speed-up over scipy csgraph (same model)",
                  unit="x", op=">=", threshold=1.0,
                  value=min(s["speedup_vs_scipy"] for s in suites)),
            Check(target="largest |jps cost - cells cost|",
                  value=max(s["max_cost_difference"] for s in suites), unit="cells", op="<=",
                  threshold=1e-9),
            Check(target="largest |jps length - .scen optimal length| / the row's tolerance",
                  value=max(s["max_optimal_length_difference"] for s in suites), unit="",
                  op="<=", threshold=1.0),
        ]  # fmt: skip
    checks.append(Check(target="2048² random: A* (auto) time / cell-by-cell time", unit="x",
                        op="<=", value=random["ratio_auto_over_cells"], threshold=1.05))  # fmt: skip
    return {"suites": suites, "random": random, "checks": [c.as_dict() for c in checks],
            "data": str(cfg.data) if suites else f"absent: {cfg.data}"}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=DATA)
    parser.add_argument("--rows", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=4)
    args = parser.parse_args()
    result = run(JpsConfig(data=args.data, rows=args.rows, repeats=args.repeats))
    if not result["suites"]:
        print(f"MovingAI data absent ({args.data}): only the random map is measured")
    for s in result["suites"]:
        print(f"{s['map']:<24} {s['cells']:>8} {s['rows']:>4} rows {s['kernel']:>8}: auto "
              f"{s['auto_ms']:7.3f} ms  jps {s['jps_ms']:7.3f} ms  "
              f"cells {s['cells_ms']:7.3f} ms  pyastar2d {s['pyastar2d_ms']:7.3f} ms  "
              f"x{s['speedup_vs_cells']:5.2f} vs cells  x{s['speedup_vs_pyastar2d']:5.2f} vs "
              f"pyastar2d  expansions {s['mean_expansions_jps']:8.1f} / "
              f"{s['mean_expansions_cells']:8.1f}")  # fmt: skip
    r = result["random"]
    print(f"2048² random 20 % ({r['kernel']}): auto {r['auto_ms']:.1f} ms, jps {r['jps_ms']:.1f} "
          f"ms, cells {r['cells_ms']:.1f} ms (jps/cells {r['ratio_jps_over_cells']:.2f}), "
          f"expansions {r['expansions_jps']} / "
          f"{r['expansions_cells']}")  # fmt: skip
    print_report("jump point search", result)


if __name__ == "__main__":
    main()
