"""Batch throughput: the Dask path with 1 and 2 workers against the in-process loop.

Run::

    .venv/bin/python benchmarks/bench_batch.py [--pairs 600] [--chunk 50] [--rounds 3]

The workload: seeded random pairs (0.2 m robot, 3 m apart) on the shared ROS
maps (the built-in clearance scenarios when the data is absent), planned with A*
and Clearance A* (path penalty, λ = 8), chunks of ``--chunk`` queries per task.
Three ways, each writing its own Parquet partitions:

- **in-process**: this process runs every task with the workers' own function,
  one after another (its caches emptied first, so it loads and builds each map
  as a worker does);
- **dask, 1 worker** and **dask, 2 workers**: ``run_batch`` on a LocalCluster of
  that many single-threaded worker processes on 127.0.0.1.

Reported: queries per second while planning (cluster start-up and the workers'
kernel loading apart, both reported), the 2-worker speed-up over the in-process
loop (target ≥ 1.7×) and the 1-worker overhead per query over it (target ≤ 10 %),
each the median over ``--rounds`` rounds of the three runs in turn. Every run's
rows must agree (same statuses and lengths).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from _common import Check, print_report
from clearnav.batch import read_rows, run_batch, spec_of
from clearnav.batch import worker as batch_worker
from clearnav.planning import warm_up

ROSMAPS = Path(__file__).resolve().parents[2] / "shared" / "data" / "rosmaps"
SCENARIOS = ["scenario:corridor", "scenario:doorway", "scenario:warehouse", "scenario:u-trap"]


def _spec(pairs: int, chunk: int, base: Path) -> Any:
    maps = sorted(str(p) for p in ROSMAPS.glob("*.yaml")) if ROSMAPS.is_dir() else []
    return spec_of({
        "maps": maps or SCENARIOS,
        "queries": {"random": {"count": pairs, "seed": 33, "min_distance_m": 3.0}},
        "configurations": [{"id": "astar", "planner": "astar"},
                           {"id": "clr8", "planner": "clearance-astar", "lambda": 8}],
        "chunk_size": chunk,
    }, base=base)  # fmt: skip


def _in_process(spec: Any, out: Path) -> float:
    batch_worker.warm_worker()  # as each worker does before its first task
    batch_worker._cache.clear()
    batch_worker._grids.clear()
    batch_worker._pairs.clear()
    t0 = time.perf_counter()
    for task in spec.tasks():
        batch_worker.run_task(task, str(out))
    return time.perf_counter() - t0


def _rows(out: Path) -> list[tuple[Any, ...]]:
    t = read_rows(out)
    cols = [t.column(c).to_pylist() for c in ("map", "query_id", "config_id", "status",
                                             "length_cells")]  # fmt: skip
    return sorted(zip(*cols, strict=True))


def run(pairs: int = 600, chunk: int = 50, rounds: int = 3) -> dict[str, Any]:
    """The three runs of the same spec, ``rounds`` times in turn; figures and the checks.

    The machine is shared and its speed drifts by tens of percent over a minute, so
    each round runs all three one after another and the ratios are medians of the
    per-round ratios (their spread is reported).
    """
    warm_up()
    per_round: list[dict[str, Any]] = []
    same = True
    with tempfile.TemporaryDirectory(prefix="clearnav-bench-batch-") as tmp:
        base = Path(tmp)
        spec = _spec(pairs, chunk, base)
        queries = spec.total_queries
        for k in range(rounds):
            loop_s = _in_process(spec, base / f"loop{k}")
            got: dict[str, Any] = {"loop_s": loop_s}
            for n in (1, 2):
                t0 = time.perf_counter()
                report = run_batch(spec, base / f"dask{n}-{k}", workers=n, timeout_s=1800)
                got[f"dask_{n}"] = {
                    "compute_s": report.compute_s, "warmup_s": report.warmup_s,
                    "startup_s": report.wall_s - report.compute_s - report.warmup_s,
                    "total_s": time.perf_counter() - t0,
                }  # fmt: skip
            same = same and (_rows(base / f"loop{k}") == _rows(base / f"dask1-{k}")
                             == _rows(base / f"dask2-{k}"))  # fmt: skip
            got["speedup_2_workers"] = loop_s / got["dask_2"]["compute_s"]
            got["overhead_1_worker"] = got["dask_1"]["compute_s"] / loop_s - 1.0
            per_round.append(got)
    speedups = [r["speedup_2_workers"] for r in per_round]
    overheads = [r["overhead_1_worker"] for r in per_round]
    speedup, overhead = statistics.median(speedups), statistics.median(overheads)
    loop_qps = queries / statistics.median(r["loop_s"] for r in per_round)
    checks = [
        Check(target="batch: 2 workers / in-process loop, queries per second (median of "
              f"{rounds} rounds)", unit="x", op=">=", value=speedup, threshold=1.7),
        Check(target="batch: 1 worker's time per query over the in-process loop's (median)",
              unit="", op="<=", value=overhead, threshold=0.10),
        Check(target="batch: the three runs' rows agree (1 = yes)", unit="", op=">=",
              value=float(same), threshold=1.0),
    ]  # fmt: skip
    return {
        "maps": [m.source for m in spec.maps], "queries": queries, "tasks": len(spec.tasks()),
        "in_process_queries_per_s": loop_qps,
        "dask_1_queries_per_s": queries / statistics.median(
            r["dask_1"]["compute_s"] for r in per_round),
        "dask_2_queries_per_s": queries / statistics.median(
            r["dask_2"]["compute_s"] for r in per_round),
        "speedup_2_workers": speedup, "speedup_range": [min(speedups), max(speedups)],
        "overhead_1_worker": overhead, "overhead_range": [min(overheads), max(overheads)],
        "rounds": per_round, "checks": [c.as_dict() for c in checks],
    }  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=600)
    parser.add_argument("--chunk", type=int, default=50)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    print_report("batch throughput", run(args.pairs, args.chunk, args.rounds))


if __name__ == "__main__":
    main()
