"""``clearnav bench``: the benchmark commands (paper, scenarios, movingai, rosmap)."""

from __future__ import annotations

from typing import Any

from clearnav.cli import (
    bench_controllers,
    bench_movingai,
    bench_paper,
    bench_pareto,
    bench_replan,
    bench_rosmap,
)


def register(sub: Any) -> None:
    p = sub.add_parser(
        "bench",
        help="run a benchmark",
        description="Benchmarks: the paper's table, clearance scenarios, MovingAI suites, ROS maps, "
        "controllers, cost models against each other (pareto), and replanning stability (replan).",
    )
    bench_sub = p.add_subparsers(dest="bench_command", required=True, metavar="BENCHMARK")
    bench_paper.register(bench_sub)
    bench_movingai.register(bench_sub)
    bench_rosmap.register(bench_sub)
    bench_controllers.register(bench_sub)
    bench_pareto.register(bench_sub)
    bench_replan.register(bench_sub)
