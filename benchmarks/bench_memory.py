"""Peak memory of one large A* plan, in bytes per grid cell, measured in a fresh subprocess.

Run::

    .venv/bin/python benchmarks/bench_memory.py [--size 4096]

The parent builds the seeded 20 % map and a far-apart connected query, and
saves the map to a temporary ``.npy`` file. A fresh Python process imports
clearnav, warms the kernels up on a tiny grid and loads the map (so the map
itself, 1 B/cell, is held before the first reading and excluded), then:

1. resident memory: reads its current RSS, resets the kernel's peak-RSS mark
   (``echo 5 > /proc/self/clear_refs``), plans once, and reads the peak
   (``VmHWM``). The growth counts every allocation, including the arrays
   numba's runtime allocates inside the kernel (the heap). Plain
   ``ru_maxrss`` before/after is also recorded, but it cannot be reset and, in a
   child started by a big parent, already holds the parent's pre-``exec`` peak,
   so its growth under-reports; it is kept only for reference.
2. ``tracemalloc``: plans again under it; its peak counts numpy's allocations
   (numpy reports them to tracemalloc) but not numba's runtime allocations.

The target is judged on (1), the more complete figure.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import textwrap
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from _common import Check, far_apart_query, print_report, random_grid

_CHILD = textwrap.dedent(
    """
    import json, resource, sys, tracemalloc
    import numpy as np
    from clearnav.planning import astar, warm_up

    def status_bytes(field):
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(field + ":"):
                    return int(line.split()[1]) * 1024
        raise KeyError(field)

    path, sx, sy, gx, gy = sys.argv[1], *map(int, sys.argv[2:6])
    warm_up()
    grid = np.load(path)
    maxrss_before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    rss_before = status_bytes("VmRSS")
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    result = astar(grid, (sx, sy), (gx, gy))
    hwm_after = status_bytes("VmHWM")
    maxrss_after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    tracemalloc.start()
    again = astar(grid, (sx, sy), (gx, gy))
    _, traced_peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    print(json.dumps({
        "rss_before_bytes": rss_before,
        "peak_rss_after_bytes": hwm_after,
        "ru_maxrss_before_bytes": maxrss_before,
        "ru_maxrss_after_bytes": maxrss_after,
        "tracemalloc_peak_bytes": traced_peak,
        "status": result.status.value,
        "expansions": result.expansions,
        "cost": result.cost,
        "same_cost_twice": again.cost == result.cost,
    }))
    """
)


@dataclass(frozen=True, kw_only=True)
class MemoryConfig:
    """Parameters of the memory benchmark."""

    size_cells: int = 4096
    density: float = 0.2
    seed: int = 2024
    max_bytes_per_cell: float = 40.0


def run(config: MemoryConfig | None = None) -> dict[str, Any]:
    """Measure one plan's peak memory in a fresh subprocess; returns results and checks."""
    cfg = config or MemoryConfig()
    blocked = random_grid(cfg.size_cells, cfg.density, cfg.seed)
    query = far_apart_query(blocked)
    with tempfile.TemporaryDirectory(prefix="clearnav-bench-mem-") as tmp:
        grid_path = Path(tmp) / "grid.npy"
        np.save(grid_path, blocked)
        del blocked
        args = [str(grid_path), *map(str, (*query.start, *query.goal))]
        proc = subprocess.run(
            [sys.executable, "-c", _CHILD, *args], capture_output=True, text=True, check=True
        )
    child = json.loads(proc.stdout.strip().splitlines()[-1])
    cells = cfg.size_cells**2
    rss_growth = child["peak_rss_after_bytes"] - child["rss_before_bytes"]
    per_cell = rss_growth / cells
    checks = [
        Check(
            target=f"A* {cfg.size_cells}² peak memory (peak RSS growth, grid excluded)",
            value=per_cell,
            unit="B/cell",
            op="<=",
            threshold=cfg.max_bytes_per_cell,
        )
    ]
    return {
        "config": asdict(cfg),
        "query": asdict(query),
        "cells": cells,
        "child": child,
        "rss_growth_bytes": rss_growth,
        "rss_bytes_per_cell": per_cell,
        "tracemalloc_bytes_per_cell": child["tracemalloc_peak_bytes"] / cells,
        "ru_maxrss_growth_bytes_per_cell": (
            child["ru_maxrss_after_bytes"] - child["ru_maxrss_before_bytes"]
        )
        / cells,
        "checks": [c.as_dict() for c in checks],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=MemoryConfig.size_cells)
    parser.add_argument("--seed", type=int, default=MemoryConfig.seed)
    args = parser.parse_args()
    print_report("Peak memory", run(MemoryConfig(size_cells=args.size, seed=args.seed)))


if __name__ == "__main__":
    main()
