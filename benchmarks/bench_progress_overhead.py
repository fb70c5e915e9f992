"""What progress reporting costs: chunked distance transforms and the kernels' expansion counter.

Run::

    .venv/bin/python benchmarks/bench_progress_overhead.py [--size 1000] [--repeats 21]

Three ratios, each of medians timed round-robin in this process (``time_interleaved``):

1. ``edt_chunked / edt_whole``: both FH transforms of a navigation map with a no-op
   ``progress`` callback against none; the pieces are forced down to 2^18 cells so
   that the 1000² map is cut too (the library's default, 2^22, leaves it whole);
2. ``kernel_new / kernel_old``: the search kernels of ``planning/_kernels.py`` as of
   the commit before the counter (loaded from git into a temporary module) against
   today's, the same arrays, Clearance A* (best-first) and A* (radix heap);
3. ``plan_progress / plan_plain``: ``GridPlanner.plan`` with a no-op callback (the
   ticker thread runs) against none.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from _common import REPO_ROOT, far_apart_query, median_ms, random_grid, time_interleaved
from clearnav.grid import ClearanceParams, OccupancyGrid
from clearnav.grid import _distance_kernels as dk
from clearnav.grid.navmap import NavigationMap
from clearnav.planning import GridPlanner, warm_up
from clearnav.planning import _kernels as new

OLD_COMMIT = "72ecd3d~1"


def _old_kernels() -> Any:
    source = subprocess.run(
        ["git", "show", f"{OLD_COMMIT}:src/clearnav/planning/_kernels.py"],
        cwd=REPO_ROOT, capture_output=True, text=True, check=True,
    ).stdout  # fmt: skip
    path = Path(tempfile.mkdtemp(prefix="clearnav-old-kernels-")) / "old_kernels.py"
    path.write_text(source.replace("cache=True", "cache=False"))
    spec = importlib.util.spec_from_file_location("old_kernels", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _kernel_call(kernels: Any, planner: GridPlanner, s: int, t: int, counter: bool) -> Any:
    p = planner._prepared
    nb = p.nb
    width_p = p.world.grid.width + 2
    n = p.passable.shape[0]
    g = np.empty(n)
    parent = np.empty(n, np.int32)
    extra = {"counter": np.zeros(2, np.int64)} if counter else {}
    if p.kernel == "monotone":
        closed = np.empty(n, np.uint8)

        def run() -> object:
            g.fill(np.inf)
            closed.fill(0)
            return kernels.monotone_search(
                p.passable, width_p, s, t, nb.offsets, nb.move_dx, nb.move_dy, nb.step_len,
                nb.corner_a, nb.corner_b, p.h_code, 2**62, g, parent, closed, **extra,
            )  # fmt: skip

        return run
    pos = np.empty(n, np.int32)

    # Today's kernel also takes the landmark arrays (none here); the old one did not.
    if counter:
        extra = {**extra, "lm_to": np.empty((0, 0)), "lm_from": np.empty((0, 0))}

    def run_bf() -> object:
        pos.fill(new.UNSEEN)
        return kernels.best_first_search(
            p.passable, p.step_mult, p.prio_add, width_p, s, t, nb.offsets, nb.move_dx,
            nb.move_dy, nb.step_len, nb.corner_a, nb.corner_b, p.h_code, p.h_scale,
            p.g_weight, 2**62, g, parent, pos, **extra,
        )  # fmt: skip

    return run_bf


def run(size: int = 1000, repeats: int = 21) -> dict[str, Any]:
    warm_up()
    blocked = random_grid(size, 0.2, 2024)
    query = far_apart_query(blocked)
    grid = OccupancyGrid(blocked)
    params = ClearanceParams()
    out: dict[str, Any] = {"size": size, "repeats": repeats, "query": [query.start, query.goal]}

    def noop(done: int, total: int) -> None:
        pass

    default_chunk = dk.PROGRESS_CHUNK_CELLS
    dk.PROGRESS_CHUNK_CELLS = 1 << 18
    try:
        times = time_interleaved(
            {
                "whole": lambda: NavigationMap.build(grid, params),
                "chunked": lambda: NavigationMap.build(grid, params, progress=noop),
            },
            repeats,
        )
    finally:
        dk.PROGRESS_CHUNK_CELLS = default_chunk
    out["edt_ms"] = {k: median_ms(v) for k, v in times.items()}
    out["edt_chunked_over_whole"] = out["edt_ms"]["chunked"] / out["edt_ms"]["whole"]

    nav = NavigationMap.build(grid, params, robot_radius_m=0.2)
    old = _old_kernels()
    width_p = size + 2
    s = (query.start[1] + 1) * width_p + query.start[0] + 1
    t = (query.goal[1] + 1) * width_p + query.goal[0] + 1
    for name in ("clearance-astar", "astar"):
        # The radix-heap kernel for A*: the one this comparison measured.
        planner = GridPlanner(nav, name, jump_points="off", cache_goal=False)
        old_run = _kernel_call(old, planner, s, t, counter=False)
        new_run = _kernel_call(new, planner, s, t, counter=True)
        assert old_run() == new_run()  # same status and expansions
        times = time_interleaved({"old": old_run, "new": new_run}, repeats)
        ms = {k: median_ms(v) for k, v in times.items()}
        out[f"kernel_{name}_ms"] = ms
        out[f"kernel_{name}_new_over_old"] = ms["new"] / ms["old"]
        times = time_interleaved(
            {
                "plain": lambda p=planner: p.plan(query.start, query.goal),
                "progress": lambda p=planner: p.plan(query.start, query.goal, progress=noop),
            },
            repeats,
        )
        ms = {k: median_ms(v) for k, v in times.items()}
        out[f"plan_{name}_ms"] = ms
        out[f"plan_{name}_progress_over_plain"] = ms["progress"] / ms["plain"]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args()
    print(json.dumps(run(args.size, args.repeats), indent=2, default=str))


if __name__ == "__main__":
    sys.exit(main())
