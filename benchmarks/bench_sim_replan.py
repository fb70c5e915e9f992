"""Replanning in the simulated closed loop (issue 14, item 6): churn and flips, with and without hysteresis.

Run::

    .venv/bin/python benchmarks/bench_sim_replan.py [--pairs 6] [--period 1]

On the first ``--pairs`` seeded pairs (3 m apart, a 0.2 m robot, drawn as
``clearnav bench rosmap`` draws them) of ``scenario:warehouse`` and the shared ROS
maps willow and turtlebot3_world (skipped when ``../shared/data`` is absent),
``clearnav simulate MAP --start .. --goal .. --replan-period P --replan-hysteresis
H --max-time 600 --json`` runs in this process with Regulated Pure Pursuit at
H = 0 and at the default 0.05. Per map and H: replans, paths replaced (and of
them the forced ones: the path broke under the robot or the robot left it),
path flips, replans made from an escaped cell (the robot inside its floor),
goals reached and distance driven. The checks: hysteresis never adds a flip or
loses a goal, and it cuts the optional replacements at least fivefold on every
map.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
from pathlib import Path
from typing import Any

from _common import REPO_ROOT, Check, print_report
from clearnav.bench.pairs import sample_pairs
from clearnav.cli.main import main
from clearnav.grid import ClearanceParams, navigation_map
from clearnav.maps import load_map

ROSMAPS = REPO_ROOT.parent / "shared" / "data" / "rosmaps"
MAPS = ("scenario:warehouse", str(ROSMAPS / "willow-2010-02-18-0.10.yaml"),
        str(ROSMAPS / "turtlebot3_world.yaml"))  # fmt: skip
HYSTERESES = ("0", "0.05")


def _simulate(spec: str, start: tuple[int, int], goal: tuple[int, int], period: float,
              hysteresis: str) -> dict[str, Any]:  # fmt: skip
    argv = ["simulate", spec, "--start", str(start[0]), str(start[1]), "--goal", str(goal[0]),
            str(goal[1]), "--controller", "regulated", "--replan-period", f"{period:g}",
            "--replan-hysteresis", hysteresis, "--max-time", "600", "--json", "--quiet"]  # fmt: skip
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        main(argv)
    data: dict[str, Any] = json.loads(out.getvalue())
    return data


def run(pairs: int = 6, period: float = 1.0) -> dict[str, Any]:
    """Every map × hysteresis: the summed counts over the pairs, and the checks."""
    rows: dict[str, dict[str, dict[str, float]]] = {}
    checks: list[dict[str, Any]] = []
    for spec in MAPS:
        if not spec.startswith("scenario:") and not Path(spec).exists():
            print(f"skipped {spec}: not found (the shared data is absent)")
            continue
        grid = load_map(spec)
        nav = navigation_map(grid, ClearanceParams(), robot_radius_m=0.2)
        name = grid.name
        rows[name] = {}
        for h in HYSTERESES:
            total = {"replans": 0.0, "replacements": 0.0, "forced": 0.0, "flips": 0.0,
                     "escaped": 0.0, "reached": 0.0, "driven_m": 0.0}  # fmt: skip
            for pair in sample_pairs(nav, count=pairs, seed=33, min_distance_m=3.0):
                data = _simulate(spec, pair.start, pair.goal, period, h)
                rp = data["replanning"]
                for key in ("replans", "replacements", "forced", "flips", "escaped"):
                    total[key] += rp[key]
                total["reached"] += data["outcome"] == "reached"
                total["driven_m"] += data["length_m"]
            rows[name][h] = total
        none, kept = rows[name]["0"], rows[name]["0.05"]
        checks += [
            Check(target=f"{name}: flips with hysteresis <= without", value=kept["flips"],
                  unit="flips", op="<=", threshold=none["flips"]).as_dict(),
            Check(target=f"{name}: goals reached with hysteresis >= without",
                  value=kept["reached"], unit="goals", op=">=",
                  threshold=none["reached"]).as_dict(),
            # Hysteresis decides the optional replacements only: a path that broke under
            # the robot (it cut into its floor) or that it left is replaced either way.
            Check(target=f"{name}: optional replacements cut fivefold by hysteresis",
                  value=kept["replacements"] - kept["forced"], unit="paths", op="<=",
                  threshold=(none["replacements"] - none["forced"]) / 5.0).as_dict(),
        ]  # fmt: skip
    return {"config": {"pairs": pairs, "period_s": period, "controller": "regulated",
                       "hystereses": list(HYSTERESES)}, "maps": rows, "checks": checks}  # fmt: skip


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=6)
    parser.add_argument("--period", type=float, default=1.0)
    args = parser.parse_args()
    print_report("replanning in the simulated closed loop", run(args.pairs, args.period))
