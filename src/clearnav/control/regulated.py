"""Regulated Pure Pursuit, after Nav2's ``nav2_regulated_pure_pursuit_controller``.

S. Macenski, S. Singh, F. Martín, J. Ginés, "Regulated Pure Pursuit for Robot
Path Tracking", Autonomous Robots, 2023. The behaviour, per step:

1. lookahead ``L = clamp(|v|·lookahead_time, min, max)`` (velocity-scaled, ``v`` the
   measured speed); carrot = where the path ahead leaves the circle of radius L;
   ``κ = 2y/d²`` to the carrot (robot frame, ``d`` its distance);
2. if the carrot lies more than ``rotate_to_heading_min_angle`` off the heading,
   rotate in place at ``±rotate_to_heading_angular_vel``;
3. otherwise ``v = desired_linear_vel`` regulated by
   curvature (radius ``1/|κ|`` below ``regulated_linear_scaling_min_radius`` scales
   ``v`` by ``radius / min_radius``) and by proximity (clearance ``d_o`` of the
   robot's cell below ``cost_scaling_dist`` scales ``v`` by
   ``cost_scaling_gain·d_o/cost_scaling_dist``); the lower of the two, not below
   ``regulated_linear_scaling_min_speed``; then slowed on approach to the goal
   (remaining path < ``approach_velocity_scaling_dist``: scale by distance to goal /
   that distance, not below ``min_approach_linear_velocity``); ``ω = v·κ``;
4. collision check: the command's arc is projected in steps of one cell for up to
   ``max_allowed_time_to_collision_up_to_carrot`` seconds, never past the carrot;
   if the footprint would hit, the robot stops (Nav2 aborts the action instead).

Defaults are Nav2's, from ``nav2_regulated_pure_pursuit_controller``'s
``parameter_handler.cpp`` (the README's table describes them), with two
deliberate differences: the velocity-scaled lookahead is on (Nav2 ships
``use_velocity_scaled_lookahead_dist: false``), and ``inflation_cost_scaling_factor``
(3.0 in Nav2) is absent — Nav2 needs it only to turn an inflation cost back into
a distance, while here the distance comes straight from the clearance map. Nav2's
``max_angular_accel`` (3.2) is left to the robot's limits
(:class:`~clearnav.sim.DiffDriveLimits`), and ``goal_tolerance_m`` is Nav2's goal
checker ``xy_goal_tolerance`` (0.25). There is no goal heading to rotate to: the
path carries positions only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numpy.typing import ArrayLike

from clearnav import _validate
from clearnav.control._path import PathTracker, carrot_on_circle, distance_to_goal, to_robot_frame
from clearnav.control.base import STOP, ControlOutput, point_tuple
from clearnav.control.pure_pursuit import pursuit_curvature
from clearnav.errors import MapError, ParameterError
from clearnav.grid.clearance import ClearanceMap, clearance_map
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.robot.footprint import ExactFootprint
from clearnav.robot.state import RobotState, VelocityCommand

__all__ = ["RegulatedParams", "RegulatedPurePursuit"]


@dataclass(frozen=True, kw_only=True)
class RegulatedParams:
    """Regulated Pure Pursuit parameters; names follow Nav2's, with units appended.

    Attributes
    ----------
    desired_linear_vel_mps : float
        Cruise speed, m/s (Nav2 0.5).
    lookahead_time_s : float
        Lookahead = measured speed × this, seconds (Nav2 1.5).
    min_lookahead_dist_m, max_lookahead_dist_m : float
        Clamp of the lookahead, metres (Nav2 0.3, 0.9).
    regulated_linear_scaling_min_radius_m : float
        Turning radius below which speed is scaled down, metres (Nav2 0.9).
    regulated_linear_scaling_min_speed_mps : float
        Floor of the curvature- and proximity-regulated speed, m/s (Nav2 0.25).
    use_regulated_linear_velocity_scaling : bool
        Curvature regulation on (Nav2 true).
    use_cost_regulated_linear_velocity_scaling : bool
        Proximity regulation on (Nav2 true).
    cost_scaling_dist_m : float
        Clearance below which speed is scaled down, metres (Nav2 0.6).
    cost_scaling_gain : float
        Gain of the proximity scaling, in (0, 1] (Nav2 1.0).
    approach_velocity_scaling_dist_m : float
        Remaining path length at which the approach slow-down starts, metres (Nav2 0.6).
    min_approach_linear_velocity_mps : float
        Floor of the approach speed, m/s (Nav2 0.05).
    use_rotate_to_heading : bool
        Rotate in place when the carrot is far off the heading (Nav2 true).
    rotate_to_heading_min_angle_rad : float
        Carrot bearing that triggers rotation in place, rad (Nav2 0.785).
    rotate_to_heading_angular_vel_radps : float
        Yaw rate of the rotation in place, rad/s (Nav2 1.8).
    use_collision_detection : bool
        Forward collision check on (Nav2 true).
    max_allowed_time_to_collision_up_to_carrot_s : float
        Horizon of the forward collision check, seconds (Nav2 1.0).
    robot_radius_m : float
        Radius of the circular footprint used by the collision check, metres.
    goal_tolerance_m : float
        Distance to the last path point at which the goal counts as reached, metres
        (Nav2's goal checker ``xy_goal_tolerance``, 0.25).
    """

    desired_linear_vel_mps: float = 0.5
    lookahead_time_s: float = 1.5
    min_lookahead_dist_m: float = 0.3
    max_lookahead_dist_m: float = 0.9
    regulated_linear_scaling_min_radius_m: float = 0.9
    regulated_linear_scaling_min_speed_mps: float = 0.25
    use_regulated_linear_velocity_scaling: bool = True
    use_cost_regulated_linear_velocity_scaling: bool = True
    cost_scaling_dist_m: float = 0.6
    cost_scaling_gain: float = 1.0
    approach_velocity_scaling_dist_m: float = 0.6
    min_approach_linear_velocity_mps: float = 0.05
    use_rotate_to_heading: bool = True
    rotate_to_heading_min_angle_rad: float = 0.785
    rotate_to_heading_angular_vel_radps: float = 1.8
    use_collision_detection: bool = True
    max_allowed_time_to_collision_up_to_carrot_s: float = 1.0
    robot_radius_m: float = 0.2
    goal_tolerance_m: float = 0.25

    def __post_init__(self) -> None:
        positive = (
            "desired_linear_vel_mps", "lookahead_time_s", "min_lookahead_dist_m",
            "max_lookahead_dist_m", "regulated_linear_scaling_min_radius_m",
            "cost_scaling_dist_m", "cost_scaling_gain", "approach_velocity_scaling_dist_m",
            "min_approach_linear_velocity_mps", "rotate_to_heading_min_angle_rad",
            "rotate_to_heading_angular_vel_radps",
            "max_allowed_time_to_collision_up_to_carrot_s", "robot_radius_m", "goal_tolerance_m",
        )  # fmt: skip
        for name in positive:
            object.__setattr__(self, name, _validate.positive(name, getattr(self, name)))
        object.__setattr__(
            self,
            "regulated_linear_scaling_min_speed_mps",
            _validate.non_negative(
                "regulated_linear_scaling_min_speed_mps",
                self.regulated_linear_scaling_min_speed_mps,
            ),
        )
        for name in ("use_regulated_linear_velocity_scaling",
                     "use_cost_regulated_linear_velocity_scaling", "use_rotate_to_heading",
                     "use_collision_detection"):  # fmt: skip
            if not isinstance(getattr(self, name), bool):
                raise ParameterError(f"{name} must be a bool, got {getattr(self, name)!r}")
        if self.min_lookahead_dist_m > self.max_lookahead_dist_m:
            raise ParameterError(
                f"min_lookahead_dist_m ({self.min_lookahead_dist_m!r}) must be <= "
                f"max_lookahead_dist_m ({self.max_lookahead_dist_m!r})"
            )
        if self.cost_scaling_gain > 1.0:
            raise ParameterError(
                f"cost_scaling_gain must be in (0, 1], got {self.cost_scaling_gain!r}"
            )
        if self.rotate_to_heading_min_angle_rad >= math.pi:
            raise ParameterError(
                f"rotate_to_heading_min_angle_rad must be < π, got "
                f"{self.rotate_to_heading_min_angle_rad!r}"
            )


class RegulatedPurePursuit:
    """Nav2-style Regulated Pure Pursuit (``regulated``); see the module docstring.

    Parameters
    ----------
    grid : OccupancyGrid
        The map, for the proximity regulation and the collision check.
    params : RegulatedParams, optional
        Defaults to Nav2's values.
    clearance : ClearanceMap, optional
        Euclidean clearance map of ``grid`` (unknown counted as obstacle); computed
        once when omitted.
    """

    def __init__(
        self,
        grid: OccupancyGrid,
        params: RegulatedParams | None = None,
        *,
        clearance: ClearanceMap | None = None,
    ) -> None:
        if not isinstance(grid, OccupancyGrid):
            raise MapError(
                f"the regulated controller needs an OccupancyGrid (grid=...), got {grid!r}"
            )
        self.params = RegulatedParams() if params is None else params
        if clearance is None:
            clearance = clearance_map(grid, metric="euclidean", unknown="obstacle")
        self._footprint = ExactFootprint(grid, self.params.robot_radius_m, clearance=clearance)
        self._clearance_m = clearance.distance_cells * grid.resolution_m
        self._grid = grid
        self._tracker = PathTracker()

    def reset(self) -> None:
        """Forget the progress along the path."""
        self._tracker.reset()

    def _obstacle_distance_m(self, x_m: float, y_m: float) -> float:
        """Clearance of the robot's cell (centre to nearest blocked cell centre), metres."""
        g = self._grid
        i, j = g.world_to_cell(x_m, y_m)
        if not g.contains_cell(i, j):
            return 0.0
        return float(self._clearance_m[j, i])

    def _collision_ahead(self, state: RobotState, v: float, w: float, carrot_dist_m: float) -> bool:
        """Would the footprint hit within the horizon, driving ``(v, w)`` from ``state``?"""
        p = self.params
        if abs(v) < 1e-3:
            return False  # a disc turning in place sweeps nothing new
        dt = self._grid.resolution_m / abs(v)  # one cell of travel per projected step
        x, y, yaw = state.x_m, state.y_m, state.yaw_rad
        t = dt
        while t <= p.max_allowed_time_to_collision_up_to_carrot_s:
            x += dt * v * math.cos(yaw)
            y += dt * v * math.sin(yaw)
            yaw += dt * w
            if math.hypot(x - state.x_m, y - state.y_m) > carrot_dist_m:
                break
            if self._footprint.collides(x, y, yaw):
                return True
            t += dt
        return False

    def compute(self, state: RobotState, path_world_m: ArrayLike) -> ControlOutput:
        """The command for ``state`` following the (N, 2) path in metres."""
        p = self.params
        path, s, proj = self._tracker.locate(state, path_world_m)
        goal_dist = distance_to_goal(state, path)
        if goal_dist < p.goal_tolerance_m:
            return ControlOutput(STOP, point_tuple(path[-1]), goal_reached=True)
        lookahead = min(max(abs(state.v_mps) * p.lookahead_time_s, p.min_lookahead_dist_m),
                        p.max_lookahead_dist_m)  # fmt: skip
        carrot = carrot_on_circle(path, proj, state.x_m, state.y_m, lookahead)
        x_c, y_c = to_robot_frame(state, carrot)
        kappa = pursuit_curvature(x_c, y_c)
        bearing = math.atan2(y_c, x_c)
        if p.use_rotate_to_heading and abs(bearing) > p.rotate_to_heading_min_angle_rad:
            v = 0.0
            w = math.copysign(p.rotate_to_heading_angular_vel_radps, bearing)
        else:
            v = self._regulated_speed(state, kappa, remaining_m=float(s[-1]) - proj.s_m,
                                      goal_dist_m=goal_dist)  # fmt: skip
            w = v * kappa
        if p.use_collision_detection and self._collision_ahead(state, v, w, math.hypot(x_c, y_c)):
            return ControlOutput(STOP, point_tuple(carrot))
        return ControlOutput(VelocityCommand(v, w), point_tuple(carrot))

    def _regulated_speed(
        self, state: RobotState, kappa: float, *, remaining_m: float, goal_dist_m: float
    ) -> float:
        p = self.params
        v = p.desired_linear_vel_mps
        v_curv = v_cost = v
        if p.use_regulated_linear_velocity_scaling and kappa != 0.0:
            radius = 1.0 / abs(kappa)
            if radius < p.regulated_linear_scaling_min_radius_m:
                v_curv = v * radius / p.regulated_linear_scaling_min_radius_m
        if p.use_cost_regulated_linear_velocity_scaling:
            d_o = self._obstacle_distance_m(state.x_m, state.y_m)
            if d_o < p.cost_scaling_dist_m:
                v_cost = v * p.cost_scaling_gain * d_o / p.cost_scaling_dist_m
        v = max(min(v_curv, v_cost), p.regulated_linear_scaling_min_speed_mps)
        if remaining_m < p.approach_velocity_scaling_dist_m:
            v_approach = v * goal_dist_m / p.approach_velocity_scaling_dist_m
            v = min(v, max(v_approach, p.min_approach_linear_velocity_mps))
        return min(max(v, 0.0), p.desired_linear_vel_mps)
