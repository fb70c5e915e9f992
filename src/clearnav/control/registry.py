"""Controllers by name: :data:`CONTROLLERS` and :func:`make_controller`."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

from clearnav.control.adaptive import AdaptiveParams, AdaptivePurePursuit
from clearnav.control.base import Controller
from clearnav.control.paper import PaperFollower, PaperFollowerParams
from clearnav.control.pure_pursuit import PurePursuit, PurePursuitParams
from clearnav.control.regulated import RegulatedParams, RegulatedPurePursuit
from clearnav.errors import ParameterError
from clearnav.grid.clearance import ClearanceMap
from clearnav.grid.occupancy import OccupancyGrid

__all__ = ["CONTROLLERS", "CONTROLLER_PARAMS", "make_controller"]

Factory = Callable[[OccupancyGrid | None, ClearanceMap | None, dict[str, Any]], Controller]


def _paper(_g: OccupancyGrid | None, _c: ClearanceMap | None, kw: dict[str, Any]) -> Controller:
    return PaperFollower(PaperFollowerParams(**kw))


def _pure(_g: OccupancyGrid | None, _c: ClearanceMap | None, kw: dict[str, Any]) -> Controller:
    return PurePursuit(PurePursuitParams(**kw))


def _adaptive(_g: OccupancyGrid | None, _c: ClearanceMap | None, kw: dict[str, Any]) -> Controller:
    return AdaptivePurePursuit(AdaptiveParams(**kw))


def _regulated(g: OccupancyGrid | None, c: ClearanceMap | None, kw: dict[str, Any]) -> Controller:
    if g is None:
        raise ParameterError("controller 'regulated' needs the map: pass grid=OccupancyGrid(...)")
    return RegulatedPurePursuit(g, RegulatedParams(**kw), clearance=c)


CONTROLLERS: dict[str, Factory] = {
    "paper": _paper,
    "pure-pursuit": _pure,
    "adaptive": _adaptive,
    "regulated": _regulated,
}

CONTROLLER_PARAMS: dict[str, type[Any]] = {
    "paper": PaperFollowerParams,
    "pure-pursuit": PurePursuitParams,
    "adaptive": AdaptiveParams,
    "regulated": RegulatedParams,
}


def make_controller(
    name: str,
    *,
    grid: OccupancyGrid | None = None,
    clearance: ClearanceMap | None = None,
    **params: Any,
) -> Controller:
    """A controller by name, with its parameters given as keywords.

    Parameters
    ----------
    name : {"paper", "pure-pursuit", "adaptive", "regulated"}
        Which controller.
    grid : OccupancyGrid, optional
        The map; required by ``regulated`` (proximity regulation, collision check).
    clearance : ClearanceMap, optional
        Euclidean clearance map of ``grid``, to share one already computed.
    **params
        Fields of the controller's parameter dataclass (:data:`CONTROLLER_PARAMS`).

    Raises
    ------
    ParameterError
        Unknown name or parameter, a parameter breaking its rule, or ``regulated``
        without a grid.

    Examples
    --------
    >>> make_controller("paper", lookahead_m=0.8).params.lookahead_m
    0.8
    """
    if name not in CONTROLLERS:
        raise ParameterError(
            f"unknown controller {name!r}; valid names are {', '.join(CONTROLLERS)}"
        )
    fields = [f.name for f in dataclasses.fields(CONTROLLER_PARAMS[name])]
    unknown = sorted(set(params) - set(fields))
    if unknown:
        raise ParameterError(
            f"controller {name!r} has no parameter {', '.join(unknown)}; valid ones are "
            f"{', '.join(fields)}"
        )
    return CONTROLLERS[name](grid, clearance, params)
