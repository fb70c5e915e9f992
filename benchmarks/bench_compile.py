"""Kernel compile time, cold and from numba's on-disk cache, each in a fresh subprocess.

Run::

    .venv/bin/python benchmarks/bench_compile.py

Both subprocesses get ``NUMBA_CACHE_DIR`` pointing at one new temporary folder.
The first finds it empty, so ``warm_up()`` really compiles every kernel (cold);
the second loads them from that cache (warm). Each child reports its own
import, ``warm_up()`` and first-plan times; the parent also times the whole
child process from launch to exit (interpreter start-up included). The target
is judged on that outer wall time of the warm child: import + warm_up + one plan
(Clearance A* on the Open World scenario, clearance map included).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import textwrap
import time
from dataclasses import asdict, dataclass
from typing import Any

from _common import Check, print_report

_CHILD = textwrap.dedent(
    """
    import time
    t0 = time.perf_counter()
    import json
    from clearnav.maps.scenarios import get_scenario
    from clearnav.planning import clearance_astar, warm_up
    t1 = time.perf_counter()
    warm_s = warm_up()
    t2 = time.perf_counter()
    scenario = get_scenario("open-world")
    t3 = time.perf_counter()
    result = clearance_astar(scenario.grid, scenario.start_cell, scenario.goal_cell)
    t4 = time.perf_counter()
    print(json.dumps({
        "import_s": t1 - t0,
        "warm_up_s": warm_s,
        "first_plan_s": t4 - t3,
        "in_process_total_s": (t2 - t0) + (t4 - t3),
        "status": result.status.value,
    }))
    """
)


@dataclass(frozen=True, kw_only=True)
class CompileConfig:
    """Parameters of the compile-time benchmark."""

    max_warm_first_plan_s: float = 2.0


def _child(cache_dir: str) -> dict[str, Any]:
    """Run the child with ``NUMBA_CACHE_DIR=cache_dir``; its timings plus the outer wall time."""
    env = {**os.environ, "NUMBA_CACHE_DIR": cache_dir}
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-c", _CHILD], capture_output=True, text=True, check=True, env=env
    )
    wall = time.perf_counter() - t0
    return {**json.loads(proc.stdout.strip().splitlines()[-1]), "process_wall_s": wall}


def run(config: CompileConfig | None = None) -> dict[str, Any]:
    """Run the cold and the warm-cache child; returns their timings and the check."""
    cfg = config or CompileConfig()
    with tempfile.TemporaryDirectory(prefix="clearnav-bench-numba-") as cache_dir:
        cold = _child(cache_dir)
        warm = _child(cache_dir)
        cache_files = sum(len(files) for _, _, files in os.walk(cache_dir))
    checks = [
        Check(
            target="warm-cache process: import + warm_up + first plan",
            value=warm["process_wall_s"],
            unit="s",
            op="<=",
            threshold=cfg.max_warm_first_plan_s,
        )
    ]
    return {
        "config": asdict(cfg),
        "cold": cold,
        "warm_cache": warm,
        "cache_files": cache_files,
        "checks": [c.as_dict() for c in checks],
    }


def main() -> None:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    print_report("Compile time", run())


if __name__ == "__main__":
    main()
