"""clearnav.viz leaves matplotlib's global state alone: no backend switch, no pyplot."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

# Imports every viz module, then draws a plan figure and a short animation (the
# blitting path) with the caller's backend set to svg, a non-Agg backend that
# needs no display.
_DRAW = textwrap.dedent(
    """
    import json, sys
    from pathlib import Path

    import matplotlib
    import numpy as np

    before = matplotlib.get_backend()
    import clearnav.viz
    import clearnav.viz.animation, clearnav.viz.movingai_summary, clearnav.viz.runs
    from clearnav.grid import OccupancyGrid, navigation_map
    from clearnav.planning import astar
    from clearnav.sim import SimTrace
    from clearnav.viz import plot_plan
    from clearnav.viz.animation import animate_run

    out = Path(sys.argv[1])
    grid = OccupancyGrid(np.eye(5, dtype=bool)[::-1], resolution_m=0.5)
    clearance = navigation_map(grid)
    plot_plan(clearance, {"A*": astar(grid, (0, 0), (4, 4))}, out / "plan.png")
    n = 4
    x = np.linspace(0.2, 2.2, n)
    y = np.full(n, 0.3)
    trace = SimTrace(
        t_s=np.arange(n) * 0.1, x_m=x, y_m=y, yaw_rad=np.zeros(n), v_mps=np.ones(n),
        omega_radps=np.zeros(n), cmd_v_mps=np.ones(n), cmd_omega_radps=np.zeros(n),
        contact=np.zeros(n, dtype=bool), lookahead_m=np.column_stack([x, y]),
        path_world_m=np.column_stack([x, y]), dt_s=0.1,
    )
    animate_run(clearance, trace, out / "run.gif", robot_radius_m=0.2, max_pixels=160)
    print(json.dumps({
        "before": before,
        "after": matplotlib.get_backend(),
        "pyplot": "matplotlib.pyplot" in sys.modules,
    }))
    """
)


def test_importing_and_drawing_keeps_the_callers_backend(tmp_path: Path) -> None:
    env = {**os.environ, "MPLBACKEND": "svg"}
    done = subprocess.run(
        [sys.executable, "-c", _DRAW, str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    if done.returncode != 0:
        pytest.fail(f"drawing failed:\n{done.stderr}")
    state = json.loads(done.stdout.strip().splitlines()[-1])
    assert state == {"before": "svg", "after": "svg", "pyplot": False}
    assert (tmp_path / "plan.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "run.gif").read_bytes()[:4] == b"GIF8"
