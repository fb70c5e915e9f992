"""``clearnav scenarios``: the built-in maps, with their size, resolution and a query to try."""

from __future__ import annotations

import argparse
from typing import Any

from clearnav.cli._common import EXIT_OK, print_json
from clearnav.maps import get_scenario, scenario_names


def register(sub: Any) -> None:
    p = sub.add_parser(
        "scenarios",
        help="list the built-in maps (scenario:NAME) with a suggested start and goal",
        description="The built-in maps usable as MAP (scenario:NAME): the paper's four and the "
        "clearance scenarios, with size, resolution, the robot each is made for, and its "
        "start and goal in cells and in metres (for --world).",
    )
    p.add_argument("--json", action="store_true", help="print one JSON list")
    p.set_defaults(run=run)


def rows() -> list[dict[str, Any]]:
    """One record per built-in scenario."""
    out = []
    for name in scenario_names():
        s = get_scenario(name)
        g = s.grid
        out.append({
            "name": f"scenario:{name}", "width": g.width, "height": g.height,
            "resolution_m": g.resolution_m, "origin_m": [g.origin_x_m, g.origin_y_m],
            "robot_radius_m": s.robot_radius_m, "start": list(s.start_cell),
            "goal": list(s.goal_cell),
            "start_world_m": [round(v, 6) for v in g.cell_to_world(*s.start_cell)],
            "goal_world_m": [round(v, 6) for v in g.cell_to_world(*s.goal_cell)],
            "description": s.description,
            "try": _try(name, s.start_cell, s.goal_cell, s.robot_radius_m),
        })  # fmt: skip
    return out


def _try(name: str, start: tuple[int, int], goal: tuple[int, int], radius_m: float | None) -> str:
    """A ``clearnav plan`` command for the scenario's own query and robot."""
    robot = " --robot-radius 0 --safety-margin 0" if radius_m is None else ""
    return (f"clearnav plan scenario:{name} --start {start[0]} {start[1]} --goal {goal[0]} "
            f"{goal[1]}{robot}")  # fmt: skip


def run(args: argparse.Namespace) -> int:
    records = rows()
    if args.json:
        print_json(records)
        return EXIT_OK
    for r in records:
        robot = (
            "a point robot (the paper's benchmark)"
            if r["robot_radius_m"] is None
            else f"a {r['robot_radius_m']:g} m robot"
        )
        print(
            f"{r['name']:<26} {r['width']}x{r['height']} cells at {r['resolution_m']:g} m/cell, "
            f"made for {robot}\n"
            f"    {r['description']}\n"
            f"    try: {r['try']}"
        )
    return EXIT_OK
