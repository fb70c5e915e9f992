"""Run every planner benchmark of the core issue, print one PASS/MISS table, write JSON.

Run::

    make bench        # or: .venv/bin/python benchmarks/run_all.py [--out out/bench/core.json]

The benchmarks run one after another in this process (memory and compile time
each start their own fresh subprocess), so nothing competes for the two cores.
Ratios compare contenders timed round-robin in the same process.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import bench_astar_peers
import bench_batch
import bench_clearance_ratio
import bench_compile
import bench_heapq_baseline
import bench_jps
import bench_landmarks
import bench_memory
import bench_open_world
import bench_replan
import bench_tie_break
from _common import REPO_ROOT, checks_table, machine_info

BENCHMARKS: tuple[tuple[str, Callable[[], dict[str, Any]]], ...] = (
    ("astar_peers", bench_astar_peers.run),
    ("heapq_baseline", bench_heapq_baseline.run),
    ("jps", bench_jps.run),
    ("clearance_ratio", bench_clearance_ratio.run),
    ("landmarks", bench_landmarks.run),
    ("open_world", bench_open_world.run),
    ("replan", bench_replan.run),
    ("tie_break", bench_tie_break.run),
    ("batch", bench_batch.run),
    ("memory", bench_memory.run),
    ("compile", bench_compile.run),
)


def run_all() -> dict[str, Any]:
    """Run every benchmark with its default configuration; returns all results."""
    results: dict[str, Any] = {"machine": machine_info(), "benchmarks": {}}
    for name, bench in BENCHMARKS:
        t0 = time.perf_counter()
        print(f"running {name} ...", flush=True)
        result = bench()
        result["wall_s"] = time.perf_counter() - t0
        results["benchmarks"][name] = result
        print(f"  done in {result['wall_s']:.1f} s", flush=True)
    results["checks"] = [
        check for result in results["benchmarks"].values() for check in result["checks"]
    ]
    return results


def summary(results: dict[str, Any]) -> str:
    """Markdown: the checks table plus the headline counts behind it."""
    b = results["benchmarks"]
    peers, base = b["astar_peers"], b["heapq_baseline"]
    ratio, world = b["clearance_ratio"], b["open_world"]
    mem, comp = b["memory"], b["compile"]
    m = results["machine"]
    lines = [
        checks_table(results["checks"]),
        "",
        f"- machine: {m['nproc']} CPUs, {m['cpu_model']}, numba {m['versions']['numba']}, "
        f"numpy {m['versions']['numpy']}, load {m['load_average_1m']}",
        f"- A* {peers['config']['size_cells']}² query {peers['query']['start']} → "
        f"{peers['query']['goal']}: {peers['clearnav']['expansions']} expansions, "
        f"{peers['clearnav']['median_ms']:.1f} ms, cost {peers['clearnav']['cost']:.6f}",
    ]
    for name, peer in peers["peers"].items():
        lines.append(
            f"  - {name}: {peer['median_ms']:.1f} ms ({peer['ratio_to_clearnav']:.2f}x clearnav), "
            f"path length {peer['path_length_cells']:.6f}"
        )
    lines += [
        f"- heapq A* {base['config']['size_cells']}²: {base['heapq']['us_per_expansion']:.2f} "
        f"µs/exp vs clearnav {base['clearnav_euclidean']['us_per_expansion']:.3f} µs/exp "
        f"(euclidean h), {base['clearnav_octile']['us_per_expansion']:.3f} µs/exp (octile h)",
        f"- Clearance A* / A*: time {ratio['time_ratio']:.2f}x, expansions "
        f"{ratio['expansion_ratio']:.2f}x; clearance map {ratio['clearance_map_ms']:.1f} ms",
        f"- Open World end to end {world['end_to_end_median_ms']:.3f} ms (map "
        f"{world['clearance_map_median_ms']:.3f} ms + search "
        f"{world['clearance_astar_median_ms']:.3f} ms, {world['plan']['expansions']} expansions)",
        f"- memory 4096²: {mem['rss_bytes_per_cell']:.1f} B/cell RSS, "
        f"{mem['tracemalloc_bytes_per_cell']:.1f} B/cell tracemalloc",
        f"- compile: cold warm_up {comp['cold']['warm_up_s']:.2f} s, warm-cache warm_up "
        f"{comp['warm_cache']['warm_up_s']:.2f} s",
    ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--out", type=Path, default=REPO_ROOT / "out" / "bench" / "core.json", help="JSON path"
    )
    args = parser.parse_args()
    t0 = time.perf_counter()
    results = run_all()
    results["total_wall_s"] = time.perf_counter() - t0
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2, default=str) + "\n")
    print()
    print(summary(results))
    print(f"\ntotal {results['total_wall_s']:.0f} s; JSON written to {args.out}")


if __name__ == "__main__":
    main()
