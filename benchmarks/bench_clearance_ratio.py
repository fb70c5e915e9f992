"""What Clearance A* (penalty="path", λ = 8) costs over plain A* on the same query.

Run::

    .venv/bin/python benchmarks/bench_clearance_ratio.py [--size 2048] [--repeats 5]

Same seeded 2048² map and far-apart query as the peer benchmark. The Euclidean
clearance map is computed once and passed in, so the search times compare the
searches alone; the map's own time (median of ``repeats``) is reported
separately. Each step of Clearance A* costs ``length * (1 + λ/(d + 1))``, so it
optimises a different cost and usually expands more nodes: both the time ratio
and the expansion ratio are reported.
"""

from __future__ import annotations

import argparse
from dataclasses import asdict, dataclass
from typing import Any

from _common import Check, far_apart_query, median_ms, print_report, random_grid, time_interleaved
from clearnav.grid.clearance import clearance_map
from clearnav.planning import astar, clearance_astar, warm_up


@dataclass(frozen=True, kw_only=True)
class ClearanceRatioConfig:
    """Parameters of the Clearance A* / A* comparison."""

    size_cells: int = 2048
    density: float = 0.2
    seed: int = 2024
    repeats: int = 5
    weight: float = 8.0
    max_time_ratio: float = 2.5


def run(config: ClearanceRatioConfig | None = None) -> dict[str, Any]:
    """Time A*, Clearance A* and the clearance map; returns results and checks."""
    cfg = config or ClearanceRatioConfig()
    blocked = random_grid(cfg.size_cells, cfg.density, cfg.seed)
    query = far_apart_query(blocked)
    warm_up()
    out: dict[str, Any] = {}

    def run_edt() -> None:
        out["clearance"] = clearance_map(blocked, metric="euclidean")

    edt_times = time_interleaved({"edt": run_edt}, cfg.repeats)["edt"]
    clearance = out["clearance"]

    def run_astar() -> None:
        out["astar"] = astar(blocked, query.start, query.goal, tie_break="none")

    def run_clearance_astar() -> None:
        out["castar"] = clearance_astar(
            blocked,
            query.start,
            query.goal,
            weight=cfg.weight,
            penalty="path",
            clearance=clearance,
        )

    times = time_interleaved(
        {"astar": run_astar, "clearance_astar": run_clearance_astar}, cfg.repeats
    )
    ms = {name: median_ms(t) for name, t in times.items()}
    plain, castar = out["astar"], out["castar"]
    time_ratio = ms["clearance_astar"] / ms["astar"]
    checks = [
        Check(
            target=f"Clearance A* (path, λ={cfg.weight:g}) / A* time, {cfg.size_cells}²",
            value=time_ratio,
            unit="x",
            op="<=",
            threshold=cfg.max_time_ratio,
        )
    ]
    return {
        "config": asdict(cfg),
        "query": asdict(query),
        "clearance_map_ms": median_ms(edt_times),
        "astar": {
            "median_ms": ms["astar"],
            "expansions": plain.expansions,
            "length_cells": plain.length_cells,
            "expansions_per_s": plain.expansions / (ms["astar"] / 1e3),
        },
        "clearance_astar": {
            "median_ms": ms["clearance_astar"],
            "expansions": castar.expansions,
            "cost": castar.cost,
            "length_cells": castar.length_cells,
            "expansions_per_s": castar.expansions / (ms["clearance_astar"] / 1e3),
        },
        "time_ratio": time_ratio,
        "expansion_ratio": castar.expansions / plain.expansions,
        "time_per_expansion_ratio": time_ratio / (castar.expansions / plain.expansions),
        "times_ms": {name: [t * 1e3 for t in ts] for name, ts in times.items()},
        "checks": [c.as_dict() for c in checks],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=ClearanceRatioConfig.size_cells)
    parser.add_argument("--repeats", type=int, default=ClearanceRatioConfig.repeats)
    parser.add_argument("--seed", type=int, default=ClearanceRatioConfig.seed)
    args = parser.parse_args()
    config = ClearanceRatioConfig(size_cells=args.size, repeats=args.repeats, seed=args.seed)
    print_report("Clearance A* vs A*", run(config))


if __name__ == "__main__":
    main()
