"""The planning kernels run unchanged as plain Python (NUMBA_DISABLE_JIT=1) and agree."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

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


SMOOTH_SCRIPT = """
import json
import numpy as np
from clearnav.grid import OccupancyGrid, navigation_map
from clearnav.planning import SmoothingParams, plan, smooth_path
from clearnav.planning import _smooth_kernels
occ = np.zeros((16, 20), dtype=bool)
occ[4:10, 6:9] = True
nav = navigation_map(OccupancyGrid(occ, resolution_m=0.1), robot_radius_m=0.1)
r = plan(nav, (2, 2), (17, 12))
out = {"jit": hasattr(_smooth_kernels.elastic, "py_func")}
for mode in ("shortcut", "elastic"):
    s = smooth_path(r, nav, SmoothingParams(smooth=mode), keep_min_clearance=True)
    out[mode] = [s.path_world_m.tolist(), s.shape.min_clearance_m, s.shape.mean_clearance_m]
print(json.dumps(out))
"""


def test_pure_python_smoothing_agrees_with_the_compiled_kernels() -> None:
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    proc = subprocess.run([sys.executable, "-c", SMOOTH_SCRIPT], env=env, capture_output=True,
                          text=True, timeout=300, check=False)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    pure = json.loads(proc.stdout)
    compiled = subprocess.run([sys.executable, "-c", SMOOTH_SCRIPT], capture_output=True,
                              text=True, timeout=300, check=True)  # fmt: skip
    jit = json.loads(compiled.stdout)
    assert not pure["jit"] and jit["jit"]
    for mode in ("shortcut", "elastic"):
        np.testing.assert_allclose(np.array(pure[mode][0]), np.array(jit[mode][0]), atol=1e-9)
        assert pure[mode][1:] == pytest.approx(jit[mode][1:], abs=1e-9)
