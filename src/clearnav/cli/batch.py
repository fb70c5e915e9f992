"""``clearnav batch SPEC.yaml``: many maps × queries × configurations on a Dask cluster.

Exit codes: 0 the run completed (error rows included: a map that does not load
and a query outside its map are rows with a status and a reason), 2 bad input
(an unreadable or malformed spec, a configuration the schema refuses, an output
folder holding another run, the batch extra not installed).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from clearnav._progress import Progress
from clearnav.cli._common import EXIT_OK, UsageError, add_quiet_flag, plot_dir, print_json
from clearnav.errors import ParameterError


def register(sub: Any) -> None:
    p = sub.add_parser(
        "batch",
        help="plan many maps × queries × configurations on a Dask cluster, rows as Parquet",
        description="Plan every query of a spec (maps, MovingAI .scen rows / a CSV or Parquet "
        "table / seeded random pairs, and a list of planner configurations) on a Dask cluster: "
        "a local one on 127.0.0.1 by default, or the scheduler given. Each task (a map, a "
        "configuration, a chunk of queries) is written by its worker as one Parquet partition "
        "under --out; --resume finishes an interrupted run with every row exactly once.",
    )
    p.add_argument("spec", metavar="SPEC.yaml", type=Path, help="the batch spec (see docs)")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="a running Dask scheduler (tcp://host:8786); default: a local cluster "
                   "on 127.0.0.1")  # fmt: skip
    p.add_argument("--workers", type=int, default=2, metavar="N",
                   help="worker processes of the local cluster (default 2)")  # fmt: skip
    p.add_argument("--out", type=Path, default=Path("out/batch"), metavar="DIR",
                   help="output folder (default out/batch)")  # fmt: skip
    p.add_argument("--resume", action="store_true",
                   help="finish the run in --out: skip the tasks already written")  # fmt: skip
    p.add_argument("--plot", type=Path, default=None, metavar="DIR",
                   help="write summary figures (solved %%, clearance, time) into DIR")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    add_quiet_flag(p)
    p.set_defaults(run=run)


def _fmt(v: float, digits: int = 3) -> str:
    return "—" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}"


def run(args: argparse.Namespace) -> int:
    try:
        from clearnav.batch import load_spec, run_batch
    except ImportError as exc:  # pragma: no cover - the extra is part of every install here
        raise UsageError(f"clearnav batch needs the batch extra (pip install clearnav[batch]): "
                         f"{exc}") from None  # fmt: skip
    plots = plot_dir(args.plot)
    try:
        spec = load_spec(args.spec)
    except ParameterError as exc:
        raise UsageError(str(exc)) from None
    bar = Progress("batch", "queries", quiet=args.quiet)

    def started(client: Any) -> None:
        link = getattr(client, "dashboard_link", None)
        if link and not args.quiet and not args.json:
            print(f"Dask dashboard: {link}", file=sys.stderr)

    try:
        report = run_batch(spec, args.out, scheduler=args.scheduler, workers=args.workers,
                           resume=args.resume, progress=bar, on_start=started)  # fmt: skip
    except ParameterError as exc:
        raise UsageError(str(exc)) from None
    finally:
        bar.close()
    if plots is not None:
        from clearnav.viz.batch import plot_batch

        plot_batch(report, plots)
    if args.json:
        print_json(report.as_dict())
        return EXIT_OK
    print(f"{report.rows} rows in {report.out / 'parts'} ({report.tasks_run} tasks run, "
          f"{report.tasks_skipped} already done) on {report.workers} workers, "
          f"{report.wall_s:.1f} s in all, {report.queries_per_s:.0f} queries/s while planning")  # fmt: skip
    print()
    print(
        "| map | configuration | queries | solved % | errors | mean length m | "
        "mean min clearance m | mean clearance m | median time ms |"
    )
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for s in report.summary:
        print(f"| {s.map} | {s.config_id} | {s.queries} | {s.solved_pct:.1f} | {s.errors} | "
              f"{_fmt(s.mean_length_m, 2)} | {_fmt(s.mean_min_clearance_m)} | "
              f"{_fmt(s.mean_clearance_m)} | {_fmt(s.median_time_ms, 4)} |")  # fmt: skip
    return EXIT_OK
