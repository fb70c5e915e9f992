"""Differential-drive kinematics: velocity limits and one integration step.

The paper's odom node integrates with the midpoint rule,
``x += v·dt·cos(yaw + ω·dt/2)``. For a constant ``(v, ω)`` this moves along the
exact chord direction of the arc but with length ``v·dt`` instead of the chord
``2(v/ω)·sin(ω·dt/2)``, so successive poses lie exactly on a circle whose radius
is larger than ``v/ω`` by the factor ``(ω·dt/2) / sin(ω·dt/2) ≈ 1 + (ω·dt)²/24``
(1e-4 relative at ω = 1 rad/s, dt = 0.05 s). Headings are exact.
"""

from __future__ import annotations

import math

from clearnav import _validate
from clearnav.robot.params import DiffDriveLimits
from clearnav.robot.state import RobotState, VelocityCommand, wrap_angle

__all__ = ["DiffDriveLimits", "step", "wrap_angle"]


def _clamp(value: float, low: float, high: float) -> float:
    return low if value < low else high if value > high else value


def step(
    state: RobotState, command: VelocityCommand, dt_s: float, limits: DiffDriveLimits
) -> RobotState:
    """Advance a differential-drive robot by one time step.

    The command is clamped to the speed limits, the body velocity moves towards it
    by at most ``max_accel_mps2·dt`` (and ``max_alpha_radps2·dt``), and the pose is
    integrated with the midpoint rule using the new velocity (see the module note
    on its accuracy). A pure function.

    Parameters
    ----------
    state : RobotState
        Pose (m, rad) and body velocity (m/s, rad/s) at time t.
    command : VelocityCommand
        Requested forward speed (m/s) and yaw rate (rad/s).
    dt_s : float
        Step length, seconds (finite, > 0).
    limits : DiffDriveLimits
        Speed and acceleration limits.

    Returns
    -------
    RobotState
        The state at t + dt, yaw wrapped to ``(−π, π]``.

    Raises
    ------
    ParameterError
        ``dt_s`` is not a finite number > 0.

    Examples
    --------
    >>> s = step(RobotState(x_m=0.0, y_m=0.0, yaw_rad=0.0, v_mps=0.5),
    ...          VelocityCommand(0.5, 0.0), 0.1, DiffDriveLimits())
    >>> round(s.x_m, 6), s.y_m, s.v_mps
    (0.05, 0.0, 0.5)
    """
    dt = _validate.positive("dt_s", dt_s)
    v_cmd = _clamp(command.v_mps, -limits.max_reverse_speed_mps, limits.max_speed_mps)
    w_cmd = _clamp(command.omega_radps, -limits.max_omega_radps, limits.max_omega_radps)
    dv = limits.max_accel_mps2 * dt
    dw = limits.max_alpha_radps2 * dt
    v = _clamp(state.v_mps + _clamp(v_cmd - state.v_mps, -dv, dv),
               -limits.max_reverse_speed_mps, limits.max_speed_mps)  # fmt: skip
    w = _clamp(state.omega_radps + _clamp(w_cmd - state.omega_radps, -dw, dw),
               -limits.max_omega_radps, limits.max_omega_radps)  # fmt: skip
    heading = state.yaw_rad + 0.5 * w * dt
    return RobotState(
        x_m=state.x_m + v * dt * math.cos(heading),
        y_m=state.y_m + v * dt * math.sin(heading),
        yaw_rad=wrap_angle(state.yaw_rad + w * dt),
        v_mps=v,
        omega_radps=w,
    )
