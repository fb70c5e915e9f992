"""Plan and simulate requests, answered by the command line's own code.

A request body becomes the ``argparse.Namespace`` that ``clearnav plan`` (or
``simulate``) would have parsed, with the request's ``params`` in place of flags;
:func:`~clearnav.cli.plan.plan_from_args` and
:func:`~clearnav.cli.plan.outcome_json` then answer it, so the JSON, the defaults
and every refusal's wording are the command's own.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import re
import tempfile
import threading
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

from clearnav.cli import plan as plan_cmd
from clearnav.cli import simulate as simulate_cmd
from clearnav.cli._common import JSON_DIGITS, UsageError, json_safe
from clearnav.cli._controllers import chosen_controller
from clearnav.cli._flags import resolve
from clearnav.cli.plan import PlanOutcome, outcome_json, plan_from_args
from clearnav.control import make_controller
from clearnav.errors import ClearnavError, MemoryLimitError
from clearnav.grid.zones import Zones
from clearnav.maps.zones import load_zones
from clearnav.planning.cache import PlannerCache
from clearnav.planning.replan import ReplanParams
from clearnav.robot import RobotState
from clearnav.sim import SimParams, SimResult, simulate
from clearnav.web._errors import WebError
from clearnav.web._limits import Limits
from clearnav.web._maps import MapEntry, MapStore

__all__ = ["Query", "bag_zip", "path_csv", "plan_json", "query_of", "schema_names",
           "simulate_json"]  # fmt: skip

_SCHEMA_NAMES = "_schema_names"


@cache
def _template(command: str) -> argparse.Namespace:
    """The namespace ``clearnav COMMAND`` parses from no options at all."""
    parser = argparse.ArgumentParser(prog="clearnav")
    sub = parser.add_subparsers(dest="command")
    plan_cmd.register(sub)
    simulate_cmd.register(sub)
    return parser.parse_args([command, "map", "--start", "0", "0", "--goal", "0", "0", "--quiet"])


def schema_names(command: str) -> frozenset[str]:
    """The public parameter names ``command`` (plan, simulate) takes in ``params``."""
    return frozenset(getattr(_template(command), _SCHEMA_NAMES))


@dataclass(frozen=True)
class Query:
    """A plan or simulate request, checked: its map and its command-line namespace.

    ``cancel``, set from another thread, stops the request's search (status
    cancelled); the server sets it when the time limit passes or the client leaves.
    ``planners`` is the server's :class:`~clearnav.planning.cache.PlannerCache`:
    a request to the goal of an earlier one walks its cost-to-go field.
    """

    entry: MapEntry
    args: argparse.Namespace
    cancel: threading.Event = field(default_factory=threading.Event, compare=False)
    planners: PlannerCache | None = field(default=None, compare=False)


def _pair(name: str, value: Any, sizes: tuple[int, ...]) -> list[float]:
    ok = isinstance(value, list | tuple) and len(value) in sizes
    if ok and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
        numbers = [float(v) for v in value]
        if all(math.isfinite(v) for v in numbers):
            return numbers
        raise WebError(400, f"{name} {value!r}: coordinates must be finite numbers")
    what = " or ".join(f"{n} numbers" for n in sizes)
    raise WebError(400, f"{name} must be a list of {what}, got {value!r}")


def query_of(
    body: Any, command: str, maps: MapStore, limits: Limits, planners: PlannerCache | None = None
) -> Query:
    """Check a request body and build ``clearnav COMMAND``'s namespace from it.

    ``params`` keys are the public names (``lambda``, ``robot_radius``, as in a
    ``--params`` file); a value of null leaves the default. ``max_expansions`` is
    set to the server's budget unless the request asks for less.
    """
    if not isinstance(body, Mapping):
        raise WebError(400, f"the request body must be a JSON object, got {type(body).__name__}")
    known_keys = {"map", "start", "goal", "cells", "params", "zones"}
    stray = sorted(set(body) - known_keys)
    if stray:
        raise WebError(400, f"unknown key {', '.join(map(repr, stray))}; a request has "
                            f"{', '.join(sorted(known_keys))}")  # fmt: skip
    entry = maps.get(body.get("map"))
    start = _pair("start", body.get("start"), (2, 3) if command == "simulate" else (2,))
    goal = _pair("goal", body.get("goal"), (2,))
    cells = body.get("cells", False)
    if not isinstance(cells, bool):
        raise WebError(400, f"cells must be true or false, got {cells!r}")
    params = body.get("params") or {}
    if not isinstance(params, Mapping) or not all(isinstance(k, str) for k in params):
        raise WebError(
            400, f"params must be an object of parameter names to values, got {params!r}"
        )
    known = schema_names(command)
    unknown = sorted(set(params) - known)
    if unknown:
        raise WebError(
            400,
            f"params: unknown parameter {', '.join(map(repr, unknown))} for {command}; valid "
            f"ones are {', '.join(sorted(known))}",
        )
    args = argparse.Namespace(**vars(_template(command)))
    for name, value in params.items():
        if value is not None:
            setattr(args, name, value)
    budget = args.max_expansions
    if budget is None:
        args.max_expansions = limits.max_expansions
    elif (
        not isinstance(budget, bool)
        and isinstance(budget, int | float)
        and budget > limits.max_expansions
    ):
        raise WebError(400, f"max_expansions {budget!r}: this server allows at most "
                            f"{limits.max_expansions}")  # fmt: skip
    args.map = entry.id
    args.start, args.goal, args.world = start, goal, not cells
    if body.get("zones") is not None:
        args.zone_layers = (_zones_of(body["zones"]),)
    return Query(entry, args, planners=planners)


def _zones_of(value: Any) -> Zones:
    """A request's ``zones``: a GeoJSON FeatureCollection or a zone layer, as a JSON object.

    Read by :func:`~clearnav.maps.load_zones` from a private temporary file, so the
    rules and their wording are the command line's (the file is called ``zones``).
    """
    if not isinstance(value, Mapping):
        raise WebError(400, "zones must be a JSON object: a GeoJSON FeatureCollection, or a zone "
                            f"layer with keepout and speed lists; got {type(value).__name__}")  # fmt: skip
    suffix = ".geojson" if value.get("type") == "FeatureCollection" else ".yaml"
    with tempfile.TemporaryDirectory(prefix="clearnav-zones-") as folder:
        file = Path(folder) / f"zones{suffix}"
        file.write_text(json.dumps(value), encoding="utf-8")  # JSON is YAML too
        try:
            return load_zones(file)
        except ClearnavError as exc:
            raise WebError(400, str(exc).replace(str(file), "zones")) from None


def _answer(fn: Any, *args: Any) -> Any:
    """``fn(*args)``, the command's refusals as a 400 (memory refusals as a 413)."""
    try:
        return fn(*args)
    except MemoryLimitError as exc:
        raise WebError(413, str(exc)) from None
    except (UsageError, ClearnavError) as exc:
        raise WebError(400, _plain(str(exc))) from None


# The CLI says which flag a --world point came from ("--goal 2 3 (metres, --world): goal cell
# ..."); a page has no flags: say the point in metres instead.
_WORLD_FLAG = re.compile(r"^--(start|goal) (\S+) (\S+) \(metres, --world\): ")


def _plain(message: str) -> str:
    """``message`` without command-line flag names where the page has none."""
    return _WORLD_FLAG.sub(lambda m: f"{m[1]} ({m[2]}, {m[3]}) m: ", message)


def _plan(q: Query) -> PlanOutcome:
    outcome: PlanOutcome = _answer(plan_from_args, q.args, q.entry.grid, q.entry.resolution_source,
                                   None, q.cancel, q.planners)  # fmt: skip
    return outcome


def plan_json(q: Query) -> dict[str, Any]:
    """``clearnav plan --json``'s object for the query (floats to 12 digits, inf as null)."""
    result: dict[str, Any] = json_safe(outcome_json(_plan(q)), JSON_DIGITS)
    return result


def path_csv(plan: Mapping[str, Any]) -> str:
    """A found plan's path as CSV: ``x_m,y_m,cell_x,cell_y``, one row per path cell."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["x_m", "y_m", "cell_x", "cell_y"])
    for (x, y), (cx, cy) in zip(plan["path_world"], plan["path"], strict=True):
        writer.writerow([repr(float(x)), repr(float(y)), int(cx), int(cy)])
    return out.getvalue()


def _simulate(q: Query) -> tuple[dict[str, Any], SimResult | None, PlanOutcome]:
    """``clearnav simulate``'s run: plan, then follow the plan (its report and result)."""
    args = q.args
    sim_params = _answer(resolve, args, SimParams)
    name, controller_params = _answer(chosen_controller, args)
    planned = _answer(plan_from_args, argparse.Namespace(**{**vars(args), "start": args.start[:2]}),
                      q.entry.grid, q.entry.resolution_source, None, q.cancel,
                      q.planners)  # fmt: skip
    result = None
    if planned.result.found:
        path = simulate_cmd.followed_path(planned)
        x_m, y_m = simulate_cmd._start_point(args, path)
        yaw = simulate_cmd._start_yaw(args, path)
        start = RobotState(x_m=x_m, y_m=y_m, yaw_rad=yaw)
        controller = _answer(lambda: make_controller(name, world=planned.nav, **controller_params))
        loop = _answer(lambda: simulate_cmd._ReplanLoop(
            planned, resolve(args, ReplanParams), args.replan_period))  # fmt: skip
        result = _answer(
            lambda: simulate(
                planned.nav,
                path,
                controller,
                start,
                robot=planned.config.robot,
                params=sim_params,
                replanner=loop.replanner,
            )
        )
    report = simulate_cmd._report(name, sim_params, planned, result)
    if result is not None:
        report["replanning"] = loop.report(result)
        report["trajectory"] = simulate_cmd._trajectory(result)
    return report, result, planned


def simulate_json(q: Query) -> dict[str, Any]:
    """``clearnav simulate --json --trajectory``'s object for the query."""
    report: dict[str, Any] = json_safe(_simulate(q)[0], JSON_DIGITS)
    return report


def bag_zip(q: Query) -> bytes:
    """The run as a rosbag2 (MCAP) folder, zipped; a 404 when no path was found."""
    from clearnav.record import write_rosbag

    report, result, planned = _simulate(q)
    if result is None:
        raise WebError(404, f"no run to record: the plan's status is {report['outcome']}")
    with tempfile.TemporaryDirectory(prefix="clearnav-bag-") as folder:
        bag = Path(folder) / "clearnav_run"
        write_rosbag(bag, planned.nav, result.trace)
        out = io.BytesIO()
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
            for f in sorted(bag.rglob("*")):
                if f.is_file():
                    z.write(f, f.relative_to(bag.parent).as_posix())
    return out.getvalue()
