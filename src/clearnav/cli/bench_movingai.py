"""``clearnav bench movingai``: A* on MovingAI ``.scen`` suites, checked against the optimal lengths.

Exit codes: 0 every row matched, 1 some row did not (each named on stderr), 2 bad
input (missing path, folder without ``.scen``, empty ``.scen``, missing ``.map``,
unusable ``--plot`` folder). The JSON keys are a contract that scripts depend on.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from clearnav._progress import Progress
from clearnav.bench.movingai import MovingAIReport, run_movingai
from clearnav.cli._common import (
    EXIT_NO_PATH,
    EXIT_OK,
    UsageError,
    add_cluster_flags,
    add_memory_flags,
    add_quiet_flag,
    cluster_of,
    memory_policy,
    plot_dir,
    print_json,
)
from clearnav.cli._flags import add_params_file, add_schema_flags, mark_parser, resolve
from clearnav.params import specs
from clearnav.planning.params import SearchParams

EXIT_MISMATCH = EXIT_NO_PATH  # exit 1: the run worked, some row disagrees

PLOT_NAME = "movingai_summary.png"


# MovingAI lengths assume 8-connected moves without corner cutting: only the heuristic
# of A* may change.
_ALL_BUT_HEURISTIC = tuple(s.public for s in specs(SearchParams) if s.public != "heuristic")


def register(sub: Any) -> None:
    p = sub.add_parser(
        "movingai",
        help="A* on MovingAI .scen files, checked against their optimal lengths",
        description="Solve every row of MovingAI .scen files with A* (8-connected, no corner "
        "cutting, octile: the MovingAI convention) and compare each length with the row's "
        "optimal length. Exit 1 when a row does not match.",
    )
    p.add_argument(
        "paths",
        nargs="+",
        metavar="PATH",
        help=".scen file, or folder searched recursively for *.scen; the map is the .map "
        "named in the rows, next to the .scen",
    )
    p.add_argument("--limit", type=int, default=None, metavar="N", help="first N rows per file")
    add_cluster_flags(p)
    add_schema_flags(p, (SearchParams,), skip=_ALL_BUT_HEURISTIC)
    add_params_file(p)
    p.add_argument("--json", action="store_true", help='print {"rows": [...], "maps": [...]}')
    add_quiet_flag(p)
    add_memory_flags(p)
    p.add_argument(
        "--plot",
        type=Path,
        default=None,
        metavar="DIR",
        help=f"write {PLOT_NAME} (time and expansion rate per map) into DIR",
    )
    mark_parser(p)
    p.set_defaults(run=run)


def report_text(report: MovingAIReport, wall_s: float) -> str:
    """The per-map table and a total line."""
    header = (
        f"{'scenario file':<34} {'map':<28} {'rows':>6} {'solved':>6} {'matched':>7} "
        f"{'worst err':>9} {'med ms':>8} {'p95 ms':>8} {'Mexp/s':>7}"
    )
    lines = [header, "-" * len(header)]
    for m in report.maps:
        lines.append(
            f"{m.label:<34} {m.map:<28} {m.rows:>6} {m.solved:>6} {m.matched:>7} "
            f"{m.worst_error:>9.2e} {m.median_time_ms:>8.3f} {m.p95_time_ms:>8.3f} "
            f"{m.expansions_per_s / 1e6:>7.2f}"
        )
    n = len(report.rows)
    matched = n - len(report.mismatches)
    lines.append("-" * len(header))
    verdict = "all matched" if matched == n else f"{n - matched} MISMATCHED"
    lines.append(
        f"{n} rows in {len(report.maps)} files: {matched} matched ({verdict}); "
        f"search {report.total_time_ms / 1e3:.2f} s, wall {wall_s:.2f} s"
    )
    return "\n".join(lines)


def _report_mismatches(report: MovingAIReport) -> None:
    for r in report.mismatches:
        got = f"{r.length:.8g}" if r.length != float("inf") else "no path"
        print(
            f"clearnav: mismatch: {r.scen} row {r.index}: start {r.start} goal {r.goal}: "
            f"expected {r.optimal:.8g}, got {got} (tolerance {r.tolerance:.2g})",
            file=sys.stderr,
        )


def run(args: argparse.Namespace) -> int:
    if args.limit is not None and args.limit <= 0:
        raise UsageError(f"--limit must be a positive integer, got {args.limit}")
    folder = plot_dir(args.plot)
    progress = Progress("movingai rows", "rows", quiet=args.quiet)
    t0 = time.perf_counter()
    try:
        with memory_policy(args):
            cluster = cluster_of(args)
            solve = None
            if cluster is not None:
                from clearnav.batch.benches import movingai_on_cluster

                solve = movingai_on_cluster(**cluster)
            report = run_movingai(args.paths, limit=args.limit,
                                  heuristic=resolve(args, SearchParams).heuristic,
                                  progress=progress, solve=solve)  # fmt: skip
    finally:
        progress.close()
    wall_s = time.perf_counter() - t0
    if args.json:
        print_json(report.as_dict())
    else:
        print(report_text(report, wall_s))
    if folder is not None:
        from clearnav.viz.movingai_summary import plot_movingai_summary

        out = plot_movingai_summary(report, folder / PLOT_NAME)
        print(f"clearnav: wrote {out}", file=sys.stderr)
    _report_mismatches(report)
    return EXIT_MISMATCH if report.mismatches else EXIT_OK
