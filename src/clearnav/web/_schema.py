"""``GET /api/schema``: the page's controls, generated from the parameter dataclasses.

Nothing here lists a parameter by hand: the groups are the dataclasses the commands
read, each entry a :class:`~clearnav.params.ParamSpec`; the planners and the
controllers come from their registries.
"""

from __future__ import annotations

from typing import Any

from clearnav.cli._common import json_safe
from clearnav.control import CONTROLLER_FLAGS, ControllerChoice
from clearnav.grid.navmap import ClearanceParams
from clearnav.params import ParamSpec, specs
from clearnav.planning import (
    PLANNERS,
    EscapeParams,
    MetricsParams,
    PenaltyParams,
    SearchParams,
    SmoothingParams,
)
from clearnav.robot.params import RobotParams
from clearnav.sim import SimParams
from clearnav.web._queries import schema_names

__all__ = ["GROUPS", "schema"]

GROUPS: dict[str, type] = {
    "search": SearchParams,
    "penalty": PenaltyParams,
    "smoothing": SmoothingParams,
    "clearance": ClearanceParams,
    "robot": RobotParams,
    "metrics": MetricsParams,
    "escape": EscapeParams,
    "controller": ControllerChoice,
    "simulation": SimParams,
}


def _entry(spec: ParamSpec, endpoints: dict[str, frozenset[str]]) -> dict[str, Any]:
    lo = spec.ge if spec.ge is not None else spec.gt
    hi = spec.le if spec.le is not None else spec.lt
    return {
        "name": spec.public,
        "kind": spec.kind,
        "default": spec.default,
        "unit": spec.unit,
        "help": spec.help,
        "describe": spec.describe(),
        "min": lo,
        "max": hi,
        "min_exclusive": spec.gt is not None and spec.ge is None,
        "max_exclusive": spec.lt is not None and spec.le is None,
        "choices": None if spec.choices is None else list(spec.choices),
        "nullable": spec.nullable,
        "none_means": spec.none_means,
        "endpoints": [e for e, names in endpoints.items() if spec.public in names],
    }


def schema() -> dict[str, Any]:
    """The groups of parameters, the planners and the controllers, as JSON."""
    endpoints = {e: schema_names(e) for e in ("plan", "simulate")}
    groups = {g: [_entry(s, endpoints) for s in specs(cls)] for g, cls in GROUPS.items()}
    planners = [
        {
            "name": p.name,
            "summary": p.summary,
            "penalty": p.penalty,
            "heuristic": p.heuristic,
            "optimal": p.optimal,
        }
        for p in PLANNERS.values()
    ]
    controllers = [
        {"name": name, "params": [_entry(s, endpoints) for s in specs(cls)]}
        for name, cls in CONTROLLER_FLAGS.items()
    ]
    result: dict[str, Any] = json_safe({"groups": groups, "planners": planners,
                                        "controllers": controllers})  # fmt: skip
    return result
