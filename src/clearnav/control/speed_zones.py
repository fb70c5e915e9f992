"""Speed zones applied to a controller's command: one limiter for the simulator and the follower.

A controller plans its speed from the path and the map; a speed zone is a rule of
the place, so it is applied after the controller, to whatever it commands, the
way Nav2's speed filter lowers the controller's speed limit. The command is
scaled as a whole (linear speed and yaw rate by the same factor), which keeps the
controller's curvature: the robot follows the same arc, more slowly.
"""

from __future__ import annotations

import math

from clearnav import _validate
from clearnav.errors import ParameterError
from clearnav.grid.zones import Zones, speed_cap_at
from clearnav.robot.state import VelocityCommand

__all__ = ["ZoneSpeedLimit", "cap_command"]


def cap_command(command: VelocityCommand, cap_m_s: float) -> VelocityCommand:
    """``command`` scaled so that its linear speed is at most ``cap_m_s``.

    Parameters
    ----------
    command : VelocityCommand
        The controller's command (m/s, rad/s).
    cap_m_s : float
        The cap, m/s (> 0; ``inf`` for none).

    Returns
    -------
    VelocityCommand
        ``command`` itself when ``|v| <= cap``; else both components times
        ``cap / |v|``, so the curvature ``ω / v`` is kept.

    Raises
    ------
    ParameterError
        ``cap_m_s`` is not > 0 (NaN included).

    Examples
    --------
    >>> cap_command(VelocityCommand(0.5, 1.0), 0.25)
    VelocityCommand(v_mps=0.25, omega_radps=0.5)
    """
    if not cap_m_s > 0.0:
        raise ParameterError(f"cap_m_s must be > 0 (inf for none), got {cap_m_s!r}")
    speed = abs(command.v_mps)
    if speed <= cap_m_s:
        return command
    scale = cap_m_s / speed
    return VelocityCommand(command.v_mps * scale, command.omega_radps * scale)


class ZoneSpeedLimit:
    """The speed zones' cap at a position, and a command kept under it.

    Parameters
    ----------
    zones : Zones or None
        The zones; only speed zones and capped mask cells matter (None: no cap).
    max_speed_m_s : float
        The robot's top speed, m/s (> 0), which a percent cap is a share of.
    """

    def __init__(self, zones: Zones | None, max_speed_m_s: float) -> None:
        if zones is not None and not isinstance(zones, Zones):
            raise ParameterError(f"zones must be Zones or None, got {type(zones).__name__}")
        capped = zones is not None and (
            bool(zones.speed) or any(m.has_speed_caps for m in zones.masks)
        )
        self.zones = zones if capped else None
        self.max_speed_m_s = _validate.positive("max_speed_m_s", max_speed_m_s)

    @property
    def active(self) -> bool:
        """Whether any zone caps the speed."""
        return self.zones is not None

    def cap_at(self, x_m: float, y_m: float) -> float:
        """The cap at ``(x_m, y_m)`` (map frame), m/s; ``inf`` outside every speed zone."""
        if self.zones is None:
            return math.inf
        return speed_cap_at(self.zones, x_m, y_m, max_speed_m_s=self.max_speed_m_s)

    def limit(self, command: VelocityCommand, x_m: float, y_m: float) -> VelocityCommand:
        """``command`` under the cap at the robot's position (:func:`cap_command`)."""
        return cap_command(command, self.cap_at(x_m, y_m))
