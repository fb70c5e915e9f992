"""``bench movingai`` and ``bench rosmap`` on a Dask cluster: their queries as batch tasks.

Each returns the function the bench takes to plan elsewhere
(:data:`~clearnav.bench.movingai.RowSolver`,
:data:`~clearnav.bench.rosmap.PairPlanner`); the bench draws its queries and checks
and summarises the rows as in-process, so the reports differ only in the times,
which each worker measures for its own searches.
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Sequence
from pathlib import Path

from clearnav._progress import ProgressCallback
from clearnav.batch.run import read_rows, run_batch
from clearnav.batch.spec import Configuration, MapRef, Query, make_spec
from clearnav.bench.movingai import RowSolver, ScenSuite
from clearnav.bench.pairs import PlanningPair
from clearnav.bench.rosmap import PairPlanner, PairResult, RosmapBenchConfig
from clearnav.grid.navmap import NavigationMap
from clearnav.params import to_mapping
from clearnav.planning import HeuristicName

__all__ = ["movingai_on_cluster", "rosmap_on_cluster"]


def movingai_on_cluster(scheduler: str | None = None, workers: int | None = None) -> RowSolver:
    """``bench movingai``'s rows planned by :func:`run_batch` (a local cluster by default)."""

    def solve(
        suites: Sequence[ScenSuite], heuristic: HeuristicName | None,
        progress: ProgressCallback | None,
    ) -> list[list[tuple[bool, float, float, int]]]:  # fmt: skip
        maps: dict[Path, MapRef] = {}
        queries: dict[str, list[Query]] = {}
        for suite in suites:
            path = suite.map_path.resolve()
            ref = maps.setdefault(path, MapRef(f"m{len(maps)}", str(path)))
            stem = suite.scen.name.removesuffix(".scen")
            queries.setdefault(ref.id, []).extend(
                Query(f"{stem}:{e.index}", e.start, e.goal, e.optimal_length) for e in suite.entries
            )
        # The MovingAI convention on the map as it is: a point robot, no margin.
        # MovingAI scores lengths only: any shortest path, as in-process.
        params: dict[str, object] = {"planner": "astar", "robot_radius": 0.0,
                                     "safety_margin": 0.0, "tie_break": "none"}  # fmt: skip
        if heuristic is not None:
            params["heuristic"] = heuristic
        spec = make_spec(list(maps.values()), [Configuration("astar", params)], queries,
                         chunk_size=500)  # fmt: skip
        with tempfile.TemporaryDirectory(prefix="clearnav-movingai-") as tmp:
            run_batch(spec, tmp, scheduler=scheduler, workers=workers or 2, progress=progress)
            table = read_rows(tmp)
        cols = [table.column(c).to_pylist() for c in
                ("map", "query_id", "status", "length_cells", "time_ms", "expansions")]  # fmt: skip
        got = {(m, q): (s == "found", length, t, e)
               for m, q, s, length, t, e in zip(*cols, strict=True)}  # fmt: skip
        out = []
        for suite in suites:
            ref = maps[suite.map_path.resolve()]
            stem = suite.scen.name.removesuffix(".scen")
            out.append([got[(ref.id, f"{stem}:{e.index}")] for e in suite.entries])
        return out

    return solve


def rosmap_on_cluster(
    source: str, scheduler: str | None = None, workers: int | None = None
) -> PairPlanner:
    """``bench rosmap``'s pairs planned by :func:`run_batch`; ``source``: the map's file."""

    def plan_pairs(
        nav: NavigationMap, cfg: RosmapBenchConfig, pairs: Sequence[PlanningPair],
        progress: ProgressCallback | None,
    ) -> tuple[PairResult, ...]:  # fmt: skip
        base = {"robot_radius": cfg.robot_radius_m, "safe_margin": cfg.safe_margin_m,
                **to_mapping(cfg.clearance)}  # fmt: skip
        configs = []
        for k, (name, lam) in enumerate(cfg.runs()):
            params: dict[str, object] = {**base, "planner": name}
            if lam is not None:
                params.update({"lambda": lam, "penalty": cfg.penalty})
            configs.append(Configuration(f"run{k}", params))
        queries = [Query(str(i), p.start, p.goal) for i, p in enumerate(pairs)]
        spec = make_spec([MapRef("map", source)], configs, {"map": queries}, chunk_size=50)
        with tempfile.TemporaryDirectory(prefix="clearnav-rosmap-") as tmp:
            run_batch(spec, tmp, scheduler=scheduler, workers=workers or 2, progress=progress)
            table = read_rows(tmp)
        rows = {(r["config_id"], r["query_id"]): r for r in table.to_pylist()}
        nan = math.nan
        out: list[PairResult] = []
        for i, pair in enumerate(pairs):
            for k, (name, lam) in enumerate(cfg.runs()):
                r = rows[(f"run{k}", str(i))]
                found = r["status"] == "found"
                out.append(PairResult(
                    pair=pair, planner=name, lambda_=lam, status=r["status"],
                    length_m=r["length_m"] if found else nan,
                    min_clearance_m=r["min_clearance_m"] if found else nan,
                    mean_clearance_m=r["mean_clearance_m"] if found else nan,
                    safe_pct=r["safe_pct"] if found else nan,
                    cost=r["cost"] if found else math.inf, time_ms=r["time_ms"],
                    expansions=r["expansions"],
                ))  # fmt: skip
        return tuple(out)

    return plan_pairs
