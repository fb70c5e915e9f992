"""The robot's parameters: its size and what its base can do, each default written once."""

from __future__ import annotations

from dataclasses import dataclass, field

from clearnav.params import check, param

__all__ = ["DiffDriveLimits", "RobotParams"]


@dataclass(frozen=True, kw_only=True)
class DiffDriveLimits:
    """Velocity and acceleration limits of a differential-drive base."""

    max_speed_mps: float = param(1.0, unit="m/s", gt=0.0, help="largest forward speed")
    max_reverse_speed_mps: float = param(
        0.0, unit="m/s", ge=0.0, help="largest backward speed, as a magnitude (0 = no reversing)"
    )
    max_omega_radps: float = param(2.0, unit="rad/s", gt=0.0, help="largest yaw rate magnitude")
    max_accel_mps2: float = param(2.0, unit="m/s²", gt=0.0, help="largest change of speed per s")
    max_alpha_radps2: float = param(
        4.0, unit="rad/s²", gt=0.0, help="largest change of yaw rate per second"
    )

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, kw_only=True)
class RobotParams:
    """A circular differential-drive robot.

    ``robot_radius_m`` sizes the footprint the simulator checks, the controllers' collision
    checks and the planners' clearance floor (through the navigation map): one
    radius for the whole stack. The default is the paper's robot (0.20 m).
    """

    robot_radius_m: float = param(
        0.2,
        public="robot_radius",
        unit="m",
        ge=0.0,
        le=1e3,
        metavar="M",
        help="robot radius; planners keep the whole disc clear of obstacles (measured to "
        "obstacle edges) unless --d-min is given",
    )
    limits: DiffDriveLimits = field(default_factory=DiffDriveLimits)

    def __post_init__(self) -> None:
        check(self)
