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


def register(sub: Any) -> None:
    p = sub.add_parser("demo", help="A* vs Clearance A* on the built-in Open World scenario")
    p.add_argument("--out", type=Path, default=Path("out/demo"), help="output folder")
    p.add_argument("--lambda", dest="weight", type=float, default=8.0, metavar="L")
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
    cmap = clearance_map(grid)
    d_min = d_min_from_radius(ROBOT_RADIUS_M, grid.resolution_m)
    plain = astar(grid, scenario.start_cell, scenario.goal_cell)
    safe = clearance_astar(
        grid,
        scenario.start_cell,
        scenario.goal_cell,
        weight=args.weight,
        min_clearance=d_min,
        clearance=cmap,
    )
    res = grid.resolution_m
    print(
        f"Open World: {grid.width}x{grid.height} cells at {res:g} m/cell, "
        f"start {scenario.start_cell} -> goal {scenario.goal_cell}, robot radius "
        f"{ROBOT_RADIUS_M:g} m (d_min {d_min:g} cells), exact Euclidean clearance"
    )
    header = f"{'planner':<28}{'length m':>10}{'min clr m':>11}{'mean clr m':>12}{'safe %':>8}"
    print(header + f"{'expansions':>12}{'search ms':>11}")
    rows = {
        "A*": plain,
        f"Clearance A* (λ={args.weight:g}, path)": safe,
    }
    for label, r in rows.items():
        m = path_metrics(r.path_cells, cmap)
        print(
            f"{label:<28}{r.length_m:>10.2f}{m.min_clearance * res:>11.2f}"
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
        start_cell=scenario.start_cell,
        goal_cell=scenario.goal_cell,
    )
    print(f"figure written to {figure}")
    return EXIT_OK
