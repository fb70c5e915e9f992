"""``clearnav bottlenecks``: the narrow passages of a map, as a table, JSON and a figure."""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path
from typing import Any

from clearnav.cli._common import (
    EXIT_OK,
    JSON_DIGITS,
    UsageError,
    add_map_flags,
    add_memory_flags,
    add_quiet_flag,
    add_zone_flags,
    json_safe,
    memory_policy,
    output_file,
    plan_stages,
    print_json,
    zones_of,
)
from clearnav.cli._flags import add_params_file, add_schema_flags, mark_parser, resolve
from clearnav.cli.plan import LIMIT_NAMES, load_with_progress
from clearnav.grid.medial import medial_axis
from clearnav.grid.navmap import ClearanceParams, NavigationMap, navigation_map
from clearnav.grid.passages import DEFAULT_WIDTH_FACTOR, Passage, bottlenecks
from clearnav.robot.params import RobotParams


def _number(flag: str, *, positive: bool) -> Any:
    rule = "> 0" if positive else ">= 0"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{flag} takes a number, got {text!r}") from None
        if not math.isfinite(value) or value < 0.0 or (positive and value == 0.0):
            raise argparse.ArgumentTypeError(f"{flag} must be a finite number {rule}, got {text}")
        return value

    return parse


def register(sub: Any) -> None:
    p = sub.add_parser(
        "bottlenecks",
        help="list the narrow passages of a map (doorways, gaps), with a figure",
        description="Every passage of MAP narrower than K times the robot's width (2 x "
        "--robot-radius), narrowest first: where its narrowest point is, how wide it is, the "
        "clearance a robot keeps there, whether the robot (radius + safety margin) fits "
        "through, and how long the narrow stretch is. Passages are found on the medial axis "
        "of the free space; dead ends (room corners, niches) are not passages. MAP is any map "
        "clearnav plan reads, or scenario:NAME.",
    )
    p.add_argument("map", metavar="MAP", help="map file or scenario:NAME (as for clearnav plan)")
    add_map_flags(p)
    add_schema_flags(p, (ClearanceParams,), title="clearance model")
    add_schema_flags(p, (RobotParams,), title="robot", skip=LIMIT_NAMES)
    add_zone_flags(p)
    threshold = p.add_mutually_exclusive_group()
    threshold.add_argument(
        "--width-factor", type=_number("--width-factor", positive=True), default=None,
        metavar="K", help="report passages narrower than K robot widths (2 x --robot-radius) "
        f"(default: {DEFAULT_WIDTH_FACTOR:g}: two robots cannot pass each other)",
    )  # fmt: skip
    threshold.add_argument(
        "--max-width", type=_number("--max-width", positive=False), default=None,
        metavar="M", help="report passages narrower than M [m], instead of --width-factor",
    )  # fmt: skip
    p.add_argument(
        "--min-width", type=_number("--min-width", positive=False), default=0.0, metavar="M",
        help="leave out gaps narrower than M, such as cracks in a SLAM map's walls [m] "
        "(default: 0, every passage)",
    )  # fmt: skip
    add_params_file(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", type=Path, default=None, metavar="FILE.png",
                   help="write a figure of the map, its medial axis and the numbered passages")  # fmt: skip
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="also write bottlenecks.json and bottlenecks.png into DIR (created; its "
                   "parent must exist)")  # fmt: skip
    add_memory_flags(p)
    add_quiet_flag(p)
    mark_parser(p)
    p.set_defaults(run=run)


def _threshold_m(nav: NavigationMap, args: argparse.Namespace) -> tuple[float | None, float]:
    """(width factor or None, threshold in metres) of the flags."""
    if args.max_width is not None:
        return None, float(args.max_width)
    factor = DEFAULT_WIDTH_FACTOR if args.width_factor is None else float(args.width_factor)
    if nav.robot_radius_m <= 0.0:
        raise UsageError(
            "--width-factor multiplies the robot's width, but --robot-radius is 0: give "
            "--max-width M instead"
        )
    return factor, factor * 2.0 * nav.robot_radius_m


def _out_dir(path: Path | None) -> Path | None:
    if path is None:
        return None
    if not path.parent.is_dir():
        raise UsageError(f"--out: the folder {str(path.parent)!r} to create it in does not exist")
    try:
        path.mkdir(exist_ok=True)
    except OSError as exc:
        raise UsageError(f"--out: cannot create {str(path)!r}: {exc.strerror}") from None
    return path


def report_json(
    nav: NavigationMap,
    passages: tuple[Passage, ...],
    factor: float | None,
    threshold_m: float,
    min_width_m: float,
    axis_ms: float,
) -> dict[str, Any]:
    """The command's JSON object: the map, the robot, the threshold and the passages."""
    g = nav.grid
    return {
        "map": {"name": g.name, "width": g.width, "height": g.height,
                "resolution_m": g.resolution_m, "origin_m": [g.origin_x_m, g.origin_y_m]},
        "robot_radius_m": nav.robot_radius_m,
        "safety_margin_m": nav.params.safety_margin_m,
        "floor_m": nav.min_clearance_cells * g.resolution_m,
        "floor_to": nav.floor_to,
        "width_factor": factor,
        "max_width_m": threshold_m,
        "min_width_m": min_width_m,
        "medial_axis_cells": int(medial_axis(nav).mask.sum()),
        "time_ms": axis_ms,
        "passages": [
            {"number": k + 1, "cell": list(p.cell), "world_m": [round(v, 6) for v in p.world_m],
             "width_m": p.width_m, "clearance_m": p.clearance_m, "fits": p.fits,
             "length_m": p.length_m, "cells": p.cells.tolist()}
            for k, p in enumerate(passages)
        ],
    }  # fmt: skip


def report_text(
    nav: NavigationMap, passages: tuple[Passage, ...], factor: float | None, threshold_m: float
) -> str:
    """The table: number, where (metres and cell), width, clearance, fits, length."""
    g = nav.grid
    what = (f"{factor:g} x the robot's width (2 x {nav.robot_radius_m:g} m)"
            if factor is not None else "--max-width")  # fmt: skip
    floor = nav.min_clearance_cells * g.resolution_m
    lines = [
        f"bottlenecks of {g.name or 'map'} ({g.width}x{g.height} cells at {g.resolution_m:g} "
        f"m/cell): {len(passages)} {'passage' if len(passages) == 1 else 'passages'} narrower than {threshold_m:g} m ({what})",
        f"  fits: the robot's centre keeps {floor:g} m (robot radius {nav.robot_radius_m:g} m + "
        f"safety margin {nav.params.safety_margin_m:g} m) to obstacle "
        f"{'edges' if nav.floor_to == 'edges' else 'centres'} at the narrowest point",
    ]
    if not passages:
        return "\n".join(lines)
    lines.append(f"  {'#':>3} {'x m':>9} {'y m':>9} {'cell':>13} {'width m':>8} "
                 f"{'clear. m':>8} {'fits':>4} {'length m':>8}")  # fmt: skip
    for k, p in enumerate(passages, start=1):
        cell = f"({p.cell[0]}, {p.cell[1]})"
        lines.append(
            f"  {k:>3} {p.world_m[0]:>9.3f} {p.world_m[1]:>9.3f} {cell:>13} {p.width_m:>8.3f} "
            f"{p.clearance_m:>8.3f} {'yes' if p.fits else 'no':>4} {p.length_m:>8.2f}"
        )
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    output_file("--plot", args.plot)
    out_dir = _out_dir(args.out)
    clearance = resolve(args, ClearanceParams)
    robot = resolve(args, RobotParams)
    with plan_stages(args) as stages:
        grid, _source = load_with_progress(args, stages)
        with memory_policy(args), stages.waiting("medial axis and passages"):
            nav = navigation_map(grid, clearance, robot_radius_m=robot.robot_radius_m,
                                 zones=zones_of(args))  # fmt: skip
            factor, threshold_m = _threshold_m(nav, args)
            t0 = time.perf_counter()
            found = bottlenecks(nav, max_width_m=threshold_m)
            axis_ms = (time.perf_counter() - t0) * 1e3
    passages = tuple(p for p in found if p.width_m >= args.min_width)
    record = report_json(nav, passages, factor, threshold_m, args.min_width, axis_ms)
    if args.json:
        print_json(record)
    else:
        print(report_text(nav, passages, factor, threshold_m))
    figures = [f for f in (args.plot, None if out_dir is None else out_dir / "bottlenecks.png")
               if f is not None]  # fmt: skip
    if figures:
        from clearnav.viz.bottlenecks import plot_bottlenecks

        for figure in figures:
            plot_bottlenecks(nav, passages, figure)
    if out_dir is not None:
        text = json.dumps(json_safe(record, JSON_DIGITS), allow_nan=False)
        (out_dir / "bottlenecks.json").write_text(text + "\n", encoding="utf-8")
    return EXIT_OK
