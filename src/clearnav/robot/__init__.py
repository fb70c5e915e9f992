"""The robot: its parameters, its state, its commands and its footprint against the map.

Below both :mod:`clearnav.control` (which reads states and writes commands) and
:mod:`clearnav.sim` (which moves the robot), so neither depends on the other's insides.
"""

from clearnav.robot.footprint import (
    FOOTPRINT_MODELS,
    ExactFootprint,
    Footprint,
    FootprintModel,
    SampledFootprint,
    make_footprint,
)
from clearnav.robot.params import DiffDriveLimits, RobotParams
from clearnav.robot.state import RobotState, VelocityCommand, wrap_angle

__all__ = [
    "FOOTPRINT_MODELS",
    "DiffDriveLimits",
    "ExactFootprint",
    "Footprint",
    "FootprintModel",
    "RobotParams",
    "RobotState",
    "SampledFootprint",
    "VelocityCommand",
    "make_footprint",
    "wrap_angle",
]
