"""The planning kernels run unchanged as plain Python (NUMBA_DISABLE_JIT=1) and agree."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np

from clearnav.planning import astar, bfs, clearance_astar, greedy_best_first, seed_clearance_astar

SCRIPT = """
import json
import numpy as np
from clearnav.planning import _kernels, astar, bfs, clearance_astar, greedy_best_first
from clearnav.planning import seed_clearance_astar
assert not hasattr(_kernels.best_first_search, "py_func")
grid = np.random.default_rng(3).random((12, 15)) < 0.25
grid[0, 0] = grid[11, 14] = False
out = {}
for name, f in [("astar", astar), ("bfs", bfs), ("gbfs", greedy_best_first),
                ("clr", clearance_astar), ("seed", seed_clearance_astar)]:
    r = f(grid, (0, 0), (14, 11))
    out[name] = [r.status.value, r.path_cells.tolist(), r.cost, r.expansions]
print(json.dumps(out))
"""


def test_pure_python_kernels_agree_with_the_compiled_ones() -> None:
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    proc = subprocess.run(
        [sys.executable, "-c", SCRIPT],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    pure = json.loads(proc.stdout)
    grid = np.random.default_rng(3).random((12, 15)) < 0.25
    grid[0, 0] = grid[11, 14] = False
    planners = {
        "astar": astar,
        "bfs": bfs,
        "gbfs": greedy_best_first,
        "clr": clearance_astar,
        "seed": seed_clearance_astar,
    }
    for name, f in planners.items():
        r = f(grid, (0, 0), (14, 11))
        assert pure[name] == [r.status.value, r.path_cells.tolist(), r.cost, r.expansions], name
