"""The paper's path follower: a heading controller aimed at a carrot point.

PAPER.md §1 and §3.7: although the paper calls it pure pursuit, it steers the
heading error ``e`` to a path point straight into a yaw rate (``ω = 1.8·e``) and
slows down with ``|e|``; it is not geometric pure pursuit (``ω = v·2·sin(α)/L``).
With a fixed 0.6 m lookahead it cuts sharp corners, the limitation the paper names.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from clearnav import _validate
from clearnav.control._path import as_path, distance_to_goal
from clearnav.control.base import STOP, ControlOutput, point_tuple
from clearnav.errors import ParameterError
from clearnav.robot.state import RobotState, VelocityCommand, wrap_angle

__all__ = ["PaperFollower", "PaperFollowerParams"]


@dataclass(frozen=True, kw_only=True)
class PaperFollowerParams:
    """The paper's follower parameters (its ``path_follower_node`` values).

    Attributes
    ----------
    lookahead_m : float
        Carrot distance, metres: the first path point at least this far away.
    max_speed_mps : float
        ``v_max`` in ``v = v_max·(1 − speed_drop·|e|/π)``, m/s.
    speed_drop : float
        Fraction of ``v_max`` lost at a heading error of π (in [0, 1]).
    heading_gain_per_s : float
        ``k`` in ``ω = k·e``, 1/s.
    max_omega_radps : float
        Yaw-rate clamp, rad/s.
    goal_tolerance_m : float
        Distance to the last path point at which the goal counts as reached, metres.
    """

    lookahead_m: float = 0.6
    max_speed_mps: float = 0.6
    speed_drop: float = 0.6
    heading_gain_per_s: float = 1.8
    max_omega_radps: float = 1.2
    goal_tolerance_m: float = 0.35

    def __post_init__(self) -> None:
        for name in ("lookahead_m", "max_speed_mps", "heading_gain_per_s", "max_omega_radps",
                     "goal_tolerance_m"):  # fmt: skip
            object.__setattr__(self, name, _validate.positive(name, getattr(self, name)))
        drop = _validate.non_negative("speed_drop", self.speed_drop)
        if drop > 1.0:
            raise ParameterError(f"speed_drop must be in [0, 1], got {self.speed_drop!r}")
        object.__setattr__(self, "speed_drop", drop)


class PaperFollower:
    """The paper's follower (``paper`` in :data:`~clearnav.control.CONTROLLERS`).

    At each call: the closest path *point* to the robot (over the whole path, as
    the paper does); from there forward, the first point at least ``lookahead_m``
    away (the last point if none); ``e`` = heading error to it, wrapped to
    (−π, π]; ``v = v_max(1 − 0.6·|e|/π)``, ``ω = clamp(1.8·e, ±1.2)``. Within
    ``goal_tolerance_m`` of the last point it stops and reports the goal reached.
    Stateless: :meth:`reset` does nothing.
    """

    def __init__(self, params: PaperFollowerParams | None = None) -> None:
        self.params = PaperFollowerParams() if params is None else params

    def reset(self) -> None:
        """Nothing to forget: the paper's follower keeps no state."""

    def compute(self, state: RobotState, path_world_m: ArrayLike) -> ControlOutput:
        """The command for ``state`` following the (N, 2) path in metres."""
        p = self.params
        path = as_path(path_world_m)
        if distance_to_goal(state, path) < p.goal_tolerance_m:
            return ControlOutput(STOP, point_tuple(path[-1]), goal_reached=True)
        dist = np.hypot(path[:, 0] - state.x_m, path[:, 1] - state.y_m)
        closest = int(np.argmin(dist))
        far = np.nonzero(dist[closest:] >= p.lookahead_m)[0]
        target = path[closest + int(far[0])] if far.size else path[-1]
        bearing = math.atan2(float(target[1]) - state.y_m, float(target[0]) - state.x_m)
        e = wrap_angle(bearing - state.yaw_rad)
        v = p.max_speed_mps * (1.0 - p.speed_drop * abs(e) / math.pi)
        w = max(-p.max_omega_radps, min(p.max_omega_radps, p.heading_gain_per_s * e))
        return ControlOutput(VelocityCommand(v, w), point_tuple(target))
