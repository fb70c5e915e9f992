"""``clearnav demo``: A* against Clearance A* on the paper's Open World, with a figure."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from clearnav.cli._common import EXIT_OK, UsageError
from clearnav.grid.clearance import clearance_map, d_min_from_radius
from clearnav.maps import get_scenario
from clearnav.planning import astar, clearance_astar, path_metrics, warm_up

ROBOT_RADIUS_M = 0.2  # the paper's robot
SAFE_CELLS = 3.0  # the paper's Safe% threshold


def register(sub: Any) -> None:
    p = sub.add_parser("demo", help="A* vs Clearance A* on the built-in Open World scenario")
    p.add_argument("--out", type=Path, default=Path("out/demo"), help="output folder")
    p.add_argument(
        "--lambda",
        dest="weights",
        type=float,
        nargs="+",
        default=[2.0, 8.0],
        metavar="L",
        help="Clearance A* weights to compare with A* (default 2 8)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    out: Path = args.out
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot create output folder {str(out)!r}: {exc.strerror}") from None
    scenario = get_scenario("open-world")
    grid = scenario.grid
    warm_up()
    # The map edge counts as a wall here: with the paper's open border the
    # clearance grows towards the edge and a clearance-seeking path runs along it.
    cmap = clearance_map(grid, border_is_obstacle=True)
    d_min = d_min_from_radius(ROBOT_RADIUS_M, grid.resolution_m)
    start, goal = scenario.start_cell, scenario.goal_cell
    res = grid.resolution_m
    print(
        f"Open World: {grid.width}x{grid.height} cells at {res:g} m/cell, "
        f"start {start} -> goal {goal}, robot radius {ROBOT_RADIUS_M:g} m "
        f"(d_min {d_min:g} cells), exact Euclidean clearance, map edge as a wall"
    )
    header = f"{'planner':<30}{'length m':>10}{'min clr m':>11}{'mean clr m':>12}{'safe %':>8}"
    print(header + f"{'expansions':>12}{'search ms':>11}")
    rows = {"A*": astar(grid, start, goal)}
    for weight in args.weights:
        rows[f"Clearance A* (λ={weight:g}, path)"] = clearance_astar(
            grid, start, goal, weight=weight, min_clearance=d_min, clearance=cmap
        )
    for label, r in rows.items():
        m = path_metrics(r.path_cells, cmap, safe_clearance=SAFE_CELLS)
        print(
            f"{label:<30}{r.length_m:>10.2f}{m.min_clearance * res:>11.2f}"
            f"{m.mean_clearance * res:>12.2f}{100 * m.safe_fraction:>8.1f}"
            f"{r.expansions:>12d}{r.time_ms:>11.3f}"
        )
    from clearnav.viz import plot_plan

    figure = plot_plan(
        grid,
        cmap,
        rows,
        out / "open_world.png",
        title="Open World: A* hugs obstacles, Clearance A* keeps clear",
        start_cell=start,
        goal_cell=goal,
    )
    print(
        f"safe % = share of path cells at least {SAFE_CELLS:g} cells (paper's Safe%) from obstacles"
    )
    print(f"figure written to {figure}")
    return EXIT_OK
