"""Controllers by name: :data:`CONTROLLERS`, :data:`CONTROLLER_PARAMS` and :func:`make_controller`."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

from clearnav.control.adaptive import AdaptiveParams, AdaptivePurePursuit
from clearnav.control.base import Controller
from clearnav.control.paper import PaperFollower, PaperFollowerParams
from clearnav.control.pure_pursuit import PurePursuit, PurePursuitParams
from clearnav.control.regulated import RegulatedParams, RegulatedPurePursuit
from clearnav.errors import ParameterError
from clearnav.grid.navmap import NavigationMap
from clearnav.params import check, param

__all__ = ["CONTROLLERS", "CONTROLLER_PARAMS", "ControllerChoice", "ControllerName",
           "make_controller"]  # fmt: skip

ControllerName = Literal["paper", "pure-pursuit", "adaptive", "regulated"]

Factory = Callable[[NavigationMap | None, Any], Controller]


def _regulated(world: NavigationMap | None, params: RegulatedParams) -> Controller:
    if world is None:
        raise ParameterError("controller 'regulated' needs the map: pass world=NavigationMap(...)")
    return RegulatedPurePursuit(world, params)


CONTROLLERS: dict[str, Factory] = {
    "paper": lambda _w, p: PaperFollower(p),
    "pure-pursuit": lambda _w, p: PurePursuit(p),
    "adaptive": lambda _w, p: AdaptivePurePursuit(p),
    "regulated": _regulated,
}

CONTROLLER_PARAMS: dict[str, type[Any]] = {
    "paper": PaperFollowerParams,
    "pure-pursuit": PurePursuitParams,
    "adaptive": AdaptiveParams,
    "regulated": RegulatedParams,
}


@dataclass(frozen=True, kw_only=True)
class ControllerChoice:
    """Which path follower drives the robot."""

    controller: ControllerName = param(
        "regulated",
        help="path follower: the paper's, geometric pure pursuit, adaptive lookahead, or "
        "Nav2's Regulated Pure Pursuit",
    )

    def __post_init__(self) -> None:
        check(self)


def make_controller(name: str, *, world: NavigationMap | None = None, **params: Any) -> Controller:
    """A controller by name, with its parameters given as keywords.

    Parameters
    ----------
    name : {"paper", "pure-pursuit", "adaptive", "regulated"}
        Which controller.
    world : NavigationMap, optional
        The world and the robot; required by ``regulated`` (proximity regulation and
        the collision check with the robot's radius).
    **params
        Fields of the controller's parameter dataclass (:data:`CONTROLLER_PARAMS`).

    Raises
    ------
    ParameterError
        Unknown name or parameter, a parameter breaking its rule, or ``regulated``
        without a world.

    Examples
    --------
    >>> make_controller("paper", lookahead_m=0.8).params.lookahead_m
    0.8
    """
    if name not in CONTROLLERS:
        raise ParameterError(
            f"unknown controller {name!r}; valid names are {', '.join(CONTROLLERS)}"
        )
    cls = CONTROLLER_PARAMS[name]
    fields = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(params) - set(fields))
    if unknown:
        raise ParameterError(
            f"controller {name!r} has no parameter {', '.join(unknown)}; valid ones are "
            f"{', '.join(fields)}"
        )
    return CONTROLLERS[name](world, cls(**params))
