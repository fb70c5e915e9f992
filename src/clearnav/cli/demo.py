"""``clearnav demo``: A* against Clearance A* on the paper's Open World, with a figure."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from clearnav.cli._common import EXIT_OK, UsageError
from clearnav.grid.navmap import navigation_map
from clearnav.maps import get_scenario
from clearnav.planning import astar, clearance_astar, path_metrics, warm_up
from clearnav.robot.params import RobotParams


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
    # The default world: unknown space and the map edge are obstacles, and every
    # planner keeps the default robot's disc clear of them.
    robot = RobotParams()
    nav = navigation_map(grid, robot_radius_m=robot.robot_radius_m)
    start, goal = scenario.start_cell, scenario.goal_cell
    res = grid.resolution_m
    print(
        f"Open World: {grid.width}x{grid.height} cells at {res:g} m/cell, "
        f"start {start} -> goal {goal}, robot radius {robot.robot_radius_m:g} m + safety margin "
        f"{nav.params.safety_margin_m:g} m kept clear of obstacle edges by every planner, exact "
        "Euclidean clearance, map edge as a wall"
    )
    header = f"{'planner':<30}{'length m':>10}{'min clr m':>11}{'mean clr m':>12}{'safe %':>8}"
    print(header + f"{'expansions':>12}{'search ms':>11}")
    # Any shortest path (what a plain A* returns), then clearnav's A*: the same length,
    # the clearest of the shortest paths; then the penalty, which pays length for clearance.
    rows = {"A* (any shortest path)": astar(nav, start, goal, tie_break="none"),
            "A* (clearest shortest)": astar(nav, start, goal)}  # fmt: skip
    for weight in args.weights:
        rows[f"Clearance A* (λ={weight:g}, path)"] = clearance_astar(
            nav, start, goal, weight=weight
        )
    for label, r in rows.items():
        m = path_metrics(r, nav)
        print(
            f"{label:<30}{r.length_m:>10.2f}{m.min_clearance_m:>11.2f}"
            f"{m.mean_clearance_m:>12.2f}{m.safe_pct:>8.1f}"
            f"{r.expansions:>12d}{r.time_ms:>11.3f}"
        )
    from clearnav.viz import plot_plan

    figure = plot_plan(
        nav,
        rows,
        out / "open_world.png",
        title="Open World: any shortest path grazes the robot's floor; the clearest one and "
        "Clearance A* keep clear",
        start_cell=start,
        goal_cell=goal,
    )
    print(f"safe % = share of path cells where the {path_metrics([], nav).safe_rule}")
    print(f"figure written to {figure}")
    return EXIT_OK
