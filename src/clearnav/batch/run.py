"""Run a batch spec on a Dask cluster: submit the tasks, follow them, summarise the rows.

Without a scheduler address a :class:`distributed.LocalCluster` of worker
processes is started on this machine; its scheduler, workers and dashboard
listen on 127.0.0.1 only. With one, the run connects to that scheduler (started
with ``dask scheduler`` and ``dask worker ADDRESS``, or a Kubernetes deployment)
and every worker must see the output folder and the maps at the same paths.

The output folder holds ``parts/map=ID/config=ID/part-NNNNN.parquet`` (one per
task, written by the workers) and ``manifest.json`` (the spec's digest, the
tasks and which are done), rewritten atomically by the client as tasks finish.
``resume`` skips the tasks whose partition exists, so a run killed at any point
finishes with every row exactly once.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from clearnav.batch.spec import BatchSpec, Task
from clearnav.batch.worker import TaskDone, run_task, warm_worker
from clearnav.errors import ParameterError

__all__ = ["BatchReport", "GroupSummary", "read_rows", "run_batch"]

MANIFEST = "manifest.json"
MANIFEST_EVERY_S = 1.0
# What the summary reads back (never the path columns).
SUMMARY_COLUMNS = ["map", "config_id", "status", "length_m", "min_clearance_m",
                   "mean_clearance_m", "time_ms"]  # fmt: skip
# A task whose worker died is run again by the scheduler up to this many times.
RETRIES = 3


@dataclass(frozen=True)
class GroupSummary:
    """The rows of one map and configuration, summarised."""

    map: str
    config_id: str
    queries: int
    solved_pct: float
    errors: int
    mean_length_m: float
    mean_min_clearance_m: float
    mean_clearance_m: float
    median_time_ms: float

    def as_dict(self) -> dict[str, object]:
        return dict(self.__dict__)


@dataclass(frozen=True)
class BatchReport:
    """A finished (or resumed) run."""

    out: Path
    tasks: int
    tasks_run: int
    tasks_skipped: int
    rows: int
    wall_s: float
    warmup_s: float
    compute_s: float
    queries_per_s: float
    busy_s: dict[str, float]
    workers: int
    scheduler: str
    dashboard: str
    summary: tuple[GroupSummary, ...]

    def as_dict(self) -> dict[str, object]:
        d = {k: v for k, v in self.__dict__.items() if k != "summary"}
        d["out"] = str(self.out)
        d["summary"] = [s.as_dict() for s in self.summary]
        return d


def _write_json(path: Path, obj: Any) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(obj, indent=1), encoding="utf-8")
    os.replace(tmp, path)


def _prepare_out(spec: BatchSpec, out: Path, resume: bool) -> dict[str, Any]:
    """Check the output folder against the spec; remove half files; the manifest to keep."""
    path = out / MANIFEST
    if path.exists():
        try:
            manifest = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise ParameterError(f"--out {str(out)!r}: unreadable {MANIFEST}: {exc}") from None
        if not resume:
            raise ParameterError(f"--out {str(out)!r} already holds a batch run; pass --resume "
                                 "to finish it, or choose another folder")  # fmt: skip
        if manifest.get("digest") != spec.digest:
            raise ParameterError(f"--out {str(out)!r} holds the results of another spec (digest "
                                 f"{manifest.get('digest')}, this one {spec.digest}); choose "
                                 "another folder")  # fmt: skip
    out.mkdir(parents=True, exist_ok=True)
    _remove_strays(out)
    manifest = {"digest": spec.digest, "tasks": len(spec.tasks()), "done": []}
    _write_json(path, manifest)
    return manifest


def _remove_strays(out: Path) -> None:
    """Delete the temporary files of partitions that killed workers did not finish."""
    for stray in (out / "parts").rglob(".*.tmp") if (out / "parts").exists() else ():
        stray.unlink(missing_ok=True)


def _connect(scheduler: str | None, workers: int) -> tuple[Any, Any]:
    from distributed import Client, LocalCluster

    if scheduler is not None:
        return None, Client(scheduler, timeout="30s")
    # The distance transforms run numba threads, as many as cores by default: with
    # several workers on one machine that oversubscribes it, so each worker gets
    # its share of the cores.
    # The workers' statistical profiler (a stack sample every 10 ms, under the GIL)
    # is off: a batch run is watched by its progress, not by flame graphs.
    threads = max(1, (os.cpu_count() or 1) // workers)
    env = {"NUMBA_NUM_THREADS": str(threads), "DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED": "False"}
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address="127.0.0.1:0",
                           silence_logs=40, env=env)  # fmt: skip
    return cluster, Client(cluster)


def run_batch(
    spec: BatchSpec,
    out: str | os.PathLike[str],
    *,
    scheduler: str | None = None,
    workers: int = 2,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
    on_start: Callable[[Any], None] | None = None,
    timeout_s: float | None = None,
) -> BatchReport:
    """Plan every task of ``spec`` on a cluster, write the rows under ``out``, summarise them.

    Parameters
    ----------
    spec : BatchSpec
        From :func:`~clearnav.batch.spec.load_spec`.
    out : path-like
        The output folder (created).
    scheduler : str, optional
        A Dask scheduler's address (``tcp://host:8786``); None starts a local
        cluster of ``workers`` processes on 127.0.0.1.
    workers : int, default 2
        Worker processes of the local cluster (one thread each).
    resume : bool
        Finish the run already in ``out`` (same spec): tasks whose partition
        exists are skipped.
    progress : callable, optional
        ``progress(rows_done, rows_total)`` as tasks finish.
    on_start : callable, optional
        Called with the Dask client once connected (the CLI prints the dashboard
        link; tests find the worker processes).
    timeout_s : float, optional
        Give up (``TimeoutError``, the cluster shut down, finished partitions
        kept for ``resume``) when the tasks are not all done this long after
        they were submitted.

    Raises
    ------
    ParameterError
        ``out`` holds another run (without ``resume``) or another spec's results,
        or ``workers`` is not a positive integer.
    """
    from distributed import as_completed

    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ParameterError(f"workers must be an integer >= 1, got {workers!r}")
    out_dir = Path(out)
    started = time.perf_counter()
    manifest = _prepare_out(spec, out_dir, resume)
    tasks = spec.tasks()
    todo = [t for t in tasks if not (out_dir / "parts" / t.key).exists()]
    todo_keys = {t.key for t in todo}
    skipped = len(tasks) - len(todo)
    total_rows = sum(t.size for t in tasks)
    done_rows = sum(t.size for t in tasks if t.key not in todo_keys)
    manifest["done"] = sorted(t.key for t in tasks if t.key not in todo_keys)
    _write_json(out_dir / MANIFEST, manifest)
    if progress is not None:
        progress(done_rows, total_rows)
    cluster, client = _connect(scheduler, workers)
    try:
        if on_start is not None:
            on_start(client)
        n_workers = len(client.scheduler_info().get("workers", {}))
        t_warm = time.perf_counter()
        if todo:
            client.run(warm_worker)  # kernels loaded once per worker, before any task
        t_submit = time.perf_counter()
        by_key: dict[str, Task] = {t.key: t for t in todo}
        busy: dict[str, float] = {}
        # No worker affinity per map: tried (loose restrictions, an idle worker
        # stealing), it left one worker with the heavy maps, 1.42x against 1.75x
        # here (benchmarks/bench_batch.py); each worker builds a map at most once.
        futures = [client.submit(run_task, t, str(out_dir.resolve()), key=f"batch-{t.key}",
                                 pure=False, retries=RETRIES) for t in todo]  # fmt: skip
        last_write = time.perf_counter()
        for future in as_completed(futures, timeout=timeout_s):
            result: TaskDone = future.result()
            busy[result.worker] = busy.get(result.worker, 0.0) + result.seconds
            done_rows += by_key[result.key].size
            manifest["done"].append(result.key)
            # At most once a second: rewriting it per task would cost O(tasks²) on
            # a big run. The partitions, not the manifest, say what is done.
            if time.perf_counter() - last_write >= MANIFEST_EVERY_S:
                _write_json(out_dir / MANIFEST, manifest)
                last_write = time.perf_counter()
            if progress is not None:
                progress(done_rows, total_rows)
        _write_json(out_dir / MANIFEST, manifest)
        t_done = time.perf_counter()
        dashboard = getattr(client, "dashboard_link", "") or ""
        address = client.scheduler.address if client.scheduler is not None else str(scheduler)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    _remove_strays(out_dir)  # every task is done: nothing is writing any more
    wall = time.perf_counter() - started
    rows = read_rows(out_dir, columns=SUMMARY_COLUMNS)
    ran = sum(t.size for t in todo)
    compute = t_done - t_submit
    return BatchReport(
        out=out_dir, tasks=len(tasks), tasks_run=len(todo), tasks_skipped=skipped,
        rows=rows.num_rows, wall_s=wall, warmup_s=t_submit - t_warm, compute_s=compute,
        queries_per_s=ran / compute if compute > 0 else math.nan, busy_s=busy, workers=n_workers,
        scheduler=address, dashboard=dashboard, summary=summarise(rows),
    )  # fmt: skip


def read_rows(out: str | os.PathLike[str], columns: list[str] | None = None) -> Any:
    """Every row of a run's partitions, as one pyarrow Table (``columns``: only those)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    files = sorted((Path(out) / "parts").rglob("part-*.parquet"))
    if not files:
        return pa.table({})
    return pa.concat_tables([pq.read_table(f, columns=columns) for f in files])


def summarise(rows: Any) -> tuple[GroupSummary, ...]:
    """Per map and configuration: solved %, errors, mean length and clearances, median time.

    Computed in pyarrow and numpy (a run can hold millions of rows), groups in the
    order of their first row.
    """
    import numpy as np
    import pyarrow as pa
    import pyarrow.compute as pc

    if rows.num_rows == 0:
        return ()
    found = pc.equal(rows.column("status"), "found")
    table = pa.table({
        "map": rows.column("map"), "config_id": rows.column("config_id"),
        "row": pa.array(np.arange(rows.num_rows)),
        "found": pc.cast(found, pa.int64()),
        "error": pc.cast(pc.is_in(rows.column("status"),
                                  value_set=pa.array(["map_error", "invalid_query"])), pa.int64()),
        **{c: pc.if_else(found, rows.column(c), None)
           for c in ("length_m", "min_clearance_m", "mean_clearance_m")},
        "time_ms": rows.column("time_ms"),
    })  # fmt: skip
    g = table.group_by(["map", "config_id"], use_threads=False).aggregate([
        ("row", "min"), ("row", "count"), ("found", "sum"), ("error", "sum"),
        ("length_m", "mean"), ("min_clearance_m", "mean"), ("mean_clearance_m", "mean"),
        ("time_ms", "list"),
    ]).sort_by("row_min")  # fmt: skip
    out = []
    for r, times in zip(g.drop_columns(["time_ms_list"]).to_pylist(),
                        g.column("time_ms_list").to_pylist(), strict=True):  # fmt: skip
        t = np.asarray(times, dtype=np.float64)
        t = t[~np.isnan(t)]
        out.append(GroupSummary(
            map=r["map"], config_id=r["config_id"], queries=r["row_count"],
            solved_pct=100.0 * r["found_sum"] / r["row_count"], errors=r["error_sum"],
            mean_length_m=_nan(r["length_m_mean"]),
            mean_min_clearance_m=_nan(r["min_clearance_m_mean"]),
            mean_clearance_m=_nan(r["mean_clearance_m_mean"]),
            median_time_ms=float(np.median(t)) if t.size else math.nan,
        ))  # fmt: skip
    return tuple(out)


def _nan(value: float | None) -> float:
    return math.nan if value is None else float(value)
