"""clearnav A* against tcod, scipy.sparse.csgraph, scikit-image and pyastar2d, in one process.

Run::

    .venv/bin/python benchmarks/bench_astar_peers.py [--size 2048] [--repeats 5]

One seeded random grid (20 % obstacles by default) and one far-apart query in
its largest free component. Every planner gets an untimed warm-up, then the
planners run round-robin ``repeats`` times and the median wall time of each is
reported, with ratios to clearnav measured in the same process.

Cost models (straight step 1, diagonal √2 and no corner cutting is clearnav's):

- **tcod** ``CustomGraph``: the same model in integers. Edge costs are
  ``cardinal`` and ``diagonal`` (default 100000 and 141421, i.e. √2 rounded to
  6 digits); a diagonal edge exists only where a ``condition`` array says both
  orthogonal cells are free, which refuses corner cutting as clearnav does
  (tcod's ``SimpleGraph`` has no such rule and cuts corners). A* with
  ``set_heuristic(cardinal, diagonal)``.
- **scipy.sparse.csgraph** ``dijkstra``: the same model on a CSR graph of the
  grid (built outside the timer; build time reported), single source, ``limit``
  set just above the known cost. It is Dijkstra: no goal test, no heuristic.
- **scikit-image** ``MCP_Geometric`` (different model): a step of length L
  between cells a and b costs ``L * (c[a] + c[b]) / 2``; with cost 1 on free
  cells that is the length, but diagonals may cut corners. Dijkstra, stops at
  the goal.
- **pyastar2d** (different model): every step, straight or diagonal, costs the
  weight of the cell entered (1 here), corners may be cut; A*.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pyastar2d
import tcod.path
from numpy.typing import NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from skimage.graph import MCP_Geometric

from _common import (
    SQRT2,
    Check,
    Query,
    far_apart_query,
    median_ms,
    path_length_cells,
    print_report,
    random_grid,
    relative_difference,
    time_interleaved,
)
from clearnav.planning import astar, warm_up

# The 8 moves as (dx, dy).
_MOVES = tuple((dx, dy) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dx or dy)


@dataclass(frozen=True, kw_only=True)
class PeersConfig:
    """Parameters of the peer comparison."""

    size_cells: int = 2048
    density: float = 0.2
    seed: int = 2024
    repeats: int = 5
    tcod_cardinal: int = 100_000
    tcod_diagonal: int = 141_421
    min_expansion_rate_per_s: float = 5e6
    min_speedup: float = 2.0
    cost_rel_tolerance: float = 1e-6


def _shifted(free: NDArray[np.bool_], dx: int, dy: int) -> NDArray[np.bool_]:
    """``out[y, x] = free[y + dy, x + dx]``, False outside the map."""
    h, w = free.shape
    padded = np.pad(free, 1, constant_values=False)
    return padded[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w]


def _move_allowed(free: NDArray[np.bool_], dx: int, dy: int) -> NDArray[np.bool_]:
    """(H, W) bool: the move (dx, dy) from each cell is legal without corner cutting."""
    ok = free & _shifted(free, dx, dy)
    if dx and dy:
        ok &= _shifted(free, dx, 0) & _shifted(free, 0, dy)
    return ok


def tcod_graph(free: NDArray[np.bool_], cardinal: int, diagonal: int) -> tcod.path.CustomGraph:
    """tcod graph with integer edge costs and no corner cutting (index order ``[y, x]``)."""
    graph = tcod.path.CustomGraph(free.shape)
    cost = free.astype(np.int8)
    for dx, dy in _MOVES:
        if dx and dy:
            # condition is read at the source cell: both orthogonal cells must be free.
            condition = (_shifted(free, dx, 0) & _shifted(free, 0, dy)).astype(np.int8)
            graph.add_edge((dy, dx), diagonal, cost=cost, condition=condition)
        else:
            graph.add_edge((dy, dx), cardinal, cost=cost)
    graph.set_heuristic(cardinal=cardinal, diagonal=diagonal)
    return graph


def csr_grid_graph(free: NDArray[np.bool_]) -> csr_matrix:
    """Directed CSR graph of the grid: node ``y * W + x``, weights 1 and √2, no corner cutting."""
    h, w = free.shape
    rows, cols, weights = [], [], []
    for dx, dy in _MOVES:
        ys, xs = np.nonzero(_move_allowed(free, dx, dy))
        rows.append(ys * w + xs)
        cols.append((ys + dy) * w + xs + dx)
        weights.append(np.full(len(ys), SQRT2 if dx and dy else 1.0))
    n = h * w
    return csr_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    )


def _predecessor_path(pred: NDArray[np.int32], goal: int, width: int) -> NDArray[np.int64]:
    """(N, 2) cells [x, y] from csgraph predecessors (-9999 marks the source)."""
    nodes = [goal]
    while pred[nodes[-1]] >= 0:
        nodes.append(int(pred[nodes[-1]]))
    flat = np.array(nodes[::-1], dtype=np.int64)
    return np.stack([flat % width, flat // width], axis=1)


def corner_cutting_probe() -> dict[str, bool]:
    """Whether each planner cuts a corner on a 2x2 map with cell (1, 0) blocked.

    True means it steps (0, 0) → (1, 1) diagonally past the blocked cell.
    """
    blocked = np.array([[False, True], [False, False]])
    free = ~blocked
    cut = {"clearnav": len(astar(blocked, (0, 0), (1, 1), tie_break="none").path_cells) == 2}
    pf = tcod.path.Pathfinder(tcod_graph(free, 2, 3))
    pf.add_root((0, 0))
    cut["tcod CustomGraph (condition)"] = len(pf.path_to((1, 1))) == 2
    simple = tcod.path.Pathfinder(
        tcod.path.SimpleGraph(cost=free.astype(np.int8), cardinal=2, diagonal=3)
    )
    simple.add_root((0, 0))
    cut["tcod SimpleGraph"] = len(simple.path_to((1, 1))) == 2
    dist = dijkstra(csr_grid_graph(free), indices=0)
    cut["scipy csgraph"] = bool(np.isclose(dist[3], SQRT2))
    mcp = MCP_Geometric(np.where(free, 1.0, np.inf), fully_connected=True)
    mcp.find_costs([(0, 0)], [(1, 1)])
    cut["skimage MCP_Geometric"] = len(mcp.traceback((1, 1))) == 2
    weights = np.where(free, 1.0, np.inf).astype(np.float32)
    path = pyastar2d.astar_path(weights, (0, 0), (1, 1), allow_diagonal=True)
    cut["pyastar2d"] = len(path) == 2
    return cut


def run(config: PeersConfig | None = None) -> dict[str, Any]:
    """Time every planner on one query; returns results, ratios and checks."""
    cfg = config or PeersConfig()
    blocked = random_grid(cfg.size_cells, cfg.density, cfg.seed)
    free = ~blocked
    query: Query = far_apart_query(blocked)
    (sx, sy), (gx, gy) = query.start, query.goal
    width = cfg.size_cells
    compile_s = warm_up()

    t0 = time.perf_counter()
    graph = tcod_graph(free, cfg.tcod_cardinal, cfg.tcod_diagonal)
    tcod_build_ms = (time.perf_counter() - t0) * 1e3
    t0 = time.perf_counter()
    csr = csr_grid_graph(free)
    csr_build_ms = (time.perf_counter() - t0) * 1e3
    mcp_costs = np.where(free, 1.0, np.inf)
    weights32 = np.where(free, 1.0, np.inf).astype(np.float32)

    out: dict[str, Any] = {}

    def run_clearnav() -> None:
        out["clearnav"] = astar(blocked, query.start, query.goal, tie_break="none")

    def run_tcod() -> None:
        pf = tcod.path.Pathfinder(graph)
        pf.add_root((sy, sx))
        out["tcod_path"] = pf.path_to((gy, gx))
        out["tcod_distance"] = int(pf.distance[gy, gx])
        out["tcod_reached"] = pf.distance

    limit = [np.inf]

    def run_csgraph() -> None:
        dist, pred = dijkstra(
            csr, directed=True, indices=sy * width + sx, return_predecessors=True, limit=limit[0]
        )
        out["cs_dist"] = dist
        out["cs_path"] = _predecessor_path(pred, gy * width + gx, width)

    def run_mcp() -> None:
        mcp = MCP_Geometric(mcp_costs, fully_connected=True)
        cumulative, _ = mcp.find_costs([(sy, sx)], [(gy, gx)])
        out["mcp_cost"] = float(cumulative[gy, gx])
        out["mcp_reached"] = int(np.count_nonzero(np.isfinite(cumulative)))
        out["mcp_path"] = np.array(mcp.traceback((gy, gx)))[:, ::-1]

    def run_pyastar2d() -> None:
        path = pyastar2d.astar_path(weights32, (sy, sx), (gy, gx), allow_diagonal=True)
        out["pyastar_path"] = path[:, ::-1]

    # csgraph has no goal test: bound it just above the cost clearnav finds.
    run_clearnav()
    limit[0] = out["clearnav"].cost * (1 + 1e-9)
    times = time_interleaved(
        {
            "clearnav": run_clearnav,
            "tcod": run_tcod,
            "csgraph": run_csgraph,
            "skimage_mcp": run_mcp,
            "pyastar2d": run_pyastar2d,
        },
        cfg.repeats,
    )
    ms = {name: median_ms(t) for name, t in times.items()}
    plan = out["clearnav"]
    cost = plan.cost
    tcod_length = path_length_cells(out["tcod_path"][:, ::-1])
    cs_cost = float(out["cs_dist"][gy * width + gx])
    peers: dict[str, dict[str, Any]] = {
        "tcod": {
            "cost_model": "same, integer edge costs "
            f"{cfg.tcod_cardinal}/{cfg.tcod_diagonal}, A*, no corner cutting via condition",
            "median_ms": ms["tcod"],
            "integer_cost_scaled": out["tcod_distance"] / cfg.tcod_cardinal,
            "path_length_cells": tcod_length,
            "rel_diff_path_length": relative_difference(tcod_length, cost),
            "rel_diff_integer_cost": relative_difference(
                out["tcod_distance"] / cfg.tcod_cardinal, cost
            ),
            "nodes_reached": int(np.count_nonzero(out["tcod_reached"] < np.iinfo(np.int32).max)),
            "build_ms": tcod_build_ms,
        },
        "csgraph": {
            "cost_model": "same, float64 CSR, Dijkstra (no heuristic, no goal stop), limit",
            "median_ms": ms["csgraph"],
            "cost": cs_cost,
            "path_length_cells": path_length_cells(out["cs_path"]),
            "rel_diff_cost": relative_difference(cs_cost, cost),
            "nodes_reached": int(np.count_nonzero(np.isfinite(out["cs_dist"]))),
            "build_ms": csr_build_ms,
            "edges": int(csr.nnz),
        },
        "skimage_mcp": {
            "cost_model": "different: length x mean cell cost, corner cutting, Dijkstra",
            "median_ms": ms["skimage_mcp"],
            "cost": out["mcp_cost"],
            "path_length_cells": path_length_cells(out["mcp_path"]),
            "nodes_reached": out["mcp_reached"],
        },
        "pyastar2d": {
            "cost_model": "different: weight of entered cell per step (diagonal = 1), "
            "corner cutting, A*",
            "median_ms": ms["pyastar2d"],
            "steps": len(out["pyastar_path"]) - 1,
            "path_length_cells": path_length_cells(out["pyastar_path"]),
        },
    }
    for peer in peers.values():
        peer["ratio_to_clearnav"] = peer["median_ms"] / ms["clearnav"]
    rate = plan.expansions / (ms["clearnav"] / 1e3)
    checks = [
        Check(
            target=f"A* {cfg.size_cells}² expansions/s",
            value=rate,
            unit="exp/s",
            op=">=",
            threshold=cfg.min_expansion_rate_per_s,
        ),
    ]
    for name in ("tcod", "csgraph"):
        checks.append(
            Check(
                target=f"A* {cfg.size_cells}² speed-up vs {name}",
                value=peers[name]["ratio_to_clearnav"],
                unit="x",
                op=">=",
                threshold=cfg.min_speedup,
            )
        )
    same_cost = max(peers["tcod"]["rel_diff_path_length"], peers["csgraph"]["rel_diff_cost"])
    checks.append(
        Check(
            target="same-cost peers agree on the path cost (max rel. diff)",
            value=same_cost,
            unit="",
            op="<=",
            threshold=cfg.cost_rel_tolerance,
        )
    )
    return {
        "config": asdict(cfg),
        "query": asdict(query),
        "warm_up_s": compile_s,
        "clearnav": {
            "median_ms": ms["clearnav"],
            "search_time_ms_reported": plan.time_ms,
            "cost": cost,
            "length_cells": plan.length_cells,
            "path_cells": len(plan.path_cells),
            "expansions": plan.expansions,
            "expansions_per_s": rate,
            "us_per_expansion": ms["clearnav"] * 1e3 / plan.expansions,
        },
        "peers": peers,
        "corner_cutting": corner_cutting_probe(),
        "times_ms": {name: [t * 1e3 for t in ts] for name, ts in times.items()},
        "checks": [c.as_dict() for c in checks],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=PeersConfig.size_cells)
    parser.add_argument("--repeats", type=int, default=PeersConfig.repeats)
    parser.add_argument("--seed", type=int, default=PeersConfig.seed)
    args = parser.parse_args()
    config = PeersConfig(size_cells=args.size, repeats=args.repeats, seed=args.seed)
    print_report("A* vs peers", run(config))


if __name__ == "__main__":
    main()
