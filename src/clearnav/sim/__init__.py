"""Differential-drive simulation: kinematics, closed-loop runs, the recorded trace.

Re-exports the robot types of :mod:`clearnav.robot` for convenience.
"""

from clearnav.robot import (
    FOOTPRINT_MODELS,
    ExactFootprint,
    Footprint,
    FootprintModel,
    RobotState,
    SampledFootprint,
    VelocityCommand,
    make_footprint,
    wrap_angle,
)
from clearnav.sim.kinematics import DiffDriveLimits, step
from clearnav.sim.run import (
    Replanner,
    SimOutcome,
    SimParams,
    SimResult,
    cross_track_errors,
    simulate,
)
from clearnav.sim.trace import SimTrace

__all__ = [
    "FOOTPRINT_MODELS",
    "DiffDriveLimits",
    "ExactFootprint",
    "Footprint",
    "FootprintModel",
    "Replanner",
    "RobotState",
    "SampledFootprint",
    "SimOutcome",
    "SimParams",
    "SimResult",
    "SimTrace",
    "VelocityCommand",
    "cross_track_errors",
    "make_footprint",
    "simulate",
    "step",
    "wrap_angle",
]
