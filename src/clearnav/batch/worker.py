"""What a Dask worker runs: one task's queries, written as one Parquet partition.

A worker keeps the maps, navigation maps and planners of its recent tasks
(:data:`CACHE_SIZE` of them, least recently used dropped), so a map is loaded and
its clearance computed once per worker, not per task; the numba kernels compile
once per process and are then loaded from their on-disk cache. A partition is
written under a temporary name and renamed into place (atomic on one file
system), so a killed worker leaves no half partition (the client removes the
temporary file it was writing), and a task run twice (its worker died after
writing) writes the same rows to the same name.
"""

from __future__ import annotations

import math
import os
import threading
import time
import uuid
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from clearnav.batch.spec import Configuration, MapRef, Query, RandomQueries, Task
from clearnav.errors import ClearnavError, RequestError

__all__ = ["CACHE_SIZE", "SCHEMA_FIELDS", "TaskDone", "run_task", "warm_worker"]

CACHE_SIZE = 4

# Row columns, in order (pyarrow types by name; see _schema).
SCHEMA_FIELDS: tuple[tuple[str, str], ...] = (
    ("map", "string"), ("query_id", "string"), ("config_id", "string"),
    ("status", "string"), ("reason", "string"),
    ("start_x", "int32"), ("start_y", "int32"), ("goal_x", "int32"), ("goal_y", "int32"),
    ("optimal_length", "float64"), ("length_cells", "float64"), ("length_m", "float64"),
    ("cost", "float64"), ("min_clearance_m", "float64"), ("mean_clearance_m", "float64"),
    ("safe_pct", "float64"),
    ("expansions", "int64"), ("time_ms", "float64"),
)  # fmt: skip
# Paths, when the spec asks for them: the cells' x and y as two list columns.
PATH_FIELDS: tuple[tuple[str, str], ...] = (("path_x", "list<int32>"), ("path_y", "list<int32>"))


@dataclass(frozen=True)
class TaskDone:
    """What a finished task reports to the client (the rows are in its partition)."""

    key: str
    rows: int
    found: int
    errors: int
    seconds: float
    worker: str


class _Loaded:
    """A map's navigation map and planner for one configuration, or why there is none."""

    def __init__(self, nav: Any = None, planner: Any = None, error: str = "",
                 safe_margin_m: float = 0.0, escape: Any = None) -> None:  # fmt: skip
        self.nav = nav
        self.planner = planner
        self.error = error
        self.safe_margin_m = safe_margin_m
        self.escape = escape  # EscapeParams, or None: no endpoint is moved


_grids: OrderedDict[str, Any] = OrderedDict()  # source -> OccupancyGrid
_cache: OrderedDict[tuple[str, str], _Loaded] = OrderedDict()
_pairs: OrderedDict[tuple[str, RandomQueries], list[Query] | str] = OrderedDict()
_lock = threading.Lock()


def _remember(cache: OrderedDict[Any, Any], key: Any, value: Any) -> None:
    cache[key] = value
    cache.move_to_end(key)
    while len(cache) > CACHE_SIZE:
        cache.popitem(last=False)


def _grid(source: str) -> Any:
    """The map read from ``source``, once per worker: the navigation maps built from the
    same grid object and parameters are then shared (:func:`navigation_map` caches per
    grid), by the configurations that share a clearance policy and robot and by the
    random pairs."""
    from clearnav.maps import load_map

    with _lock:
        hit = _grids.get(source)
    if hit is None:
        hit = load_map(source)
        with _lock:
            _remember(_grids, source, hit)
    return hit


def _load(m: MapRef, config: Configuration) -> _Loaded:
    """The map built for ``config`` (cached per worker), or the reason it cannot be."""
    from clearnav.grid.navmap import navigation_map
    from clearnav.planning.registry import GridPlanner

    key = (m.source, config.id)
    with _lock:
        hit = _cache.get(key)
        if hit is not None:
            _cache.move_to_end(key)
            return hit
    search, penalty, clearance, robot, metrics, escape = config.groups()
    try:
        nav = navigation_map(_grid(m.source), clearance, robot_radius_m=robot.robot_radius_m)
        # Every query is a search: a repeated goal must not be answered from a field.
        loaded = _Loaded(nav, GridPlanner.from_params(nav, search, penalty, cache_goal=False),
                         safe_margin_m=metrics.safe_margin_m, escape=escape)  # fmt: skip
    except (ClearnavError, OSError, ValueError) as exc:
        loaded = _Loaded(error=f"{type(exc).__name__}: {exc}")
    with _lock:
        _remember(_cache, key, loaded)
    return loaded


def _random_queries(m: MapRef, spec: RandomQueries) -> list[Query] | str:
    """The seeded pairs of a map (the same on every worker), or why there are none."""
    from clearnav.bench.pairs import sample_pairs
    from clearnav.grid.navmap import ClearanceParams, navigation_map

    key = (m.source, spec)
    with _lock:
        hit = _pairs.get(key)
    if hit is not None:
        return hit
    try:
        nav = navigation_map(_grid(m.source), ClearanceParams(),
                             robot_radius_m=spec.robot_radius_m)  # fmt: skip
        pairs = sample_pairs(nav, count=spec.count, seed=spec.seed,
                             min_distance_m=spec.min_distance_m)  # fmt: skip
        out: list[Query] | str = [Query(f"random:{spec.seed}:{i}", p.start, p.goal)
                                  for i, p in enumerate(pairs)]  # fmt: skip
    except (ClearnavError, OSError, ValueError) as exc:
        out = f"{type(exc).__name__}: {exc}"
    with _lock:
        _remember(_pairs, key, out)
    return out


def _rows(task: Task) -> list[dict[str, Any]]:
    from clearnav.planning.metrics import path_metrics

    queries: list[Query]
    error = ""
    if task.random is not None:
        drawn = _random_queries(task.map, task.random)
        if isinstance(drawn, str):
            error = drawn
            queries = [Query(f"random:{task.random.seed}:{i}", (-1, -1), (-1, -1))
                       for i in range(task.first, task.first + task.count)]  # fmt: skip
        else:
            queries = drawn[task.first : task.first + task.count]
    else:
        queries = list(task.queries)
    loaded = _Loaded(error=error) if error else _load(task.map, task.config)
    out: list[dict[str, Any]] = []
    nan = math.nan
    for q in queries:
        row: dict[str, Any] = {
            "map": task.map.id, "query_id": q.id, "config_id": task.config.id,
            "status": "", "reason": "", "start_x": q.start[0], "start_y": q.start[1],
            "goal_x": q.goal[0], "goal_y": q.goal[1], "optimal_length": q.optimal_length,
            "length_cells": nan, "length_m": nan, "cost": nan, "min_clearance_m": nan,
            "mean_clearance_m": nan, "safe_pct": nan, "expansions": 0, "time_ms": nan,
        }  # fmt: skip
        if task.paths:
            row["path_x"], row["path_y"] = [], []
        if loaded.error:
            row["status"], row["reason"] = "map_error", loaded.error
            out.append(row)
            continue
        try:
            start, goal, moved = _escaped(loaded, q)
            r = loaded.planner.plan(start, goal)
            row["reason"] = moved
        except RequestError as exc:  # outside the map, blocked, below the floor
            row["status"], row["reason"] = "invalid_query", str(exc)
            out.append(row)
            continue
        row.update(status=r.status.value, cost=r.cost, expansions=r.expansions,
                   time_ms=r.time_ms)  # fmt: skip
        if r.found:
            res = loaded.nav.grid.resolution_m
            m = path_metrics(r.path_cells, loaded.nav, safe_margin_m=loaded.safe_margin_m)
            row.update(length_cells=r.length_cells, length_m=r.length_m,
                       min_clearance_m=m.min_clearance * res,
                       mean_clearance_m=m.mean_clearance * res,
                       safe_pct=100.0 * m.safe_fraction)  # fmt: skip
            if task.paths:
                row["path_x"] = r.path_cells[:, 0].astype("int32").tolist()
                row["path_y"] = r.path_cells[:, 1].astype("int32").tolist()
        out.append(row)
    return out


def _escaped(loaded: _Loaded, q: Query) -> tuple[tuple[int, int], tuple[int, int], str]:
    """The query's endpoints after the configuration's escape, and what moved (the row's reason).

    The row keeps the cells asked for; a moved endpoint is said in ``reason``
    ("start moved 0.14 m to (12, 40): ..."). Raises as :func:`escape_cell` does.
    """
    from clearnav.planning.escape import escape_cell

    e = loaded.escape
    cells = {"start": q.start, "goal": q.goal}
    notes = []
    if e is not None:
        for name, wanted in (("start", e.escape_start), ("goal", e.escape_goal)):
            if not wanted:
                continue
            got = escape_cell(loaded.nav, cells[name], e.escape_distance_m, name=name)
            if got.moved:
                cells[name] = got.cell
                notes.append(f"{name} moved {got.moved_m:.3g} m to {got.cell}: {got.reason}")
    return cells["start"], cells["goal"], "; ".join(notes)


def warm_worker() -> float:
    """Load everything a task runs before the first one; seconds.

    A tiny task end to end, in memory: a navigation map, random pairs, A* (twice,
    so its jump table is built) and Clearance A*, the path metrics and a Parquet
    table. Each numba kernel is then loaded from its on-disk cache (or compiled
    once into it), and pyarrow is imported, before any task is timed.
    """
    import io

    import numpy as np
    import pyarrow as pa
    import pyarrow.parquet as pq

    from clearnav.bench.pairs import sample_pairs
    from clearnav.grid.navmap import ClearanceParams, NavigationMap
    from clearnav.grid.occupancy import OccupancyGrid
    from clearnav.planning import GridPlanner, warm_up
    from clearnav.planning.metrics import path_metrics

    t0 = time.perf_counter()
    warm_up()
    occ = np.zeros((24, 32), dtype=bool)
    occ[4:20, 16] = True
    nav = NavigationMap.build(OccupancyGrid(occ, resolution_m=0.1), ClearanceParams(),
                              robot_radius_m=0.1)  # fmt: skip
    pairs = sample_pairs(nav, count=2, seed=0, min_distance_m=0.5)
    for name in ("astar", "clearance-astar"):
        planner = GridPlanner(nav, name, cache_goal=False)
        for p in (*pairs, *pairs):
            r = planner.plan(p.start, p.goal)
            if r.found:
                path_metrics(r.path_cells, nav, safe_margin_m=0.3)
    pq.write_table(pa.table({"x": [1]}), io.BytesIO())
    return time.perf_counter() - t0


def schema(paths: bool) -> Any:
    """The partitions' pyarrow schema."""
    import pyarrow as pa

    types = {"string": pa.string(), "int32": pa.int32(), "int64": pa.int64(),
             "float64": pa.float64(), "list<int32>": pa.list_(pa.int32())}  # fmt: skip
    fields = SCHEMA_FIELDS + (PATH_FIELDS if paths else ())
    return pa.schema([(name, types[kind]) for name, kind in fields])


def run_task(task: Task, out_dir: str) -> TaskDone:
    """Plan the task's queries and write its partition atomically; what was written."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    t0 = time.perf_counter()
    rows = _rows(task)
    table = pa.Table.from_pylist(rows, schema=schema(task.paths))
    final = Path(out_dir) / "parts" / task.key
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = final.with_name(f".{final.name}.{uuid.uuid4().hex}.tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, final)
    found = sum(1 for r in rows if r["status"] == "found")
    errors = sum(1 for r in rows if r["status"] in ("map_error", "invalid_query"))
    return TaskDone(task.key, len(rows), found, errors, time.perf_counter() - t0,
                    f"pid {os.getpid()}")  # fmt: skip
