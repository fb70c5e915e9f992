"""Differential-drive simulation: kinematics, footprint collision, closed-loop runs."""

from clearnav.sim.footprint import (
    FOOTPRINT_MODELS,
    ExactFootprint,
    Footprint,
    FootprintModel,
    SampledFootprint,
    make_footprint,
)
from clearnav.sim.kinematics import DiffDriveLimits, step, wrap_angle
from clearnav.sim.run import SimOutcome, SimParams, SimResult, cross_track_errors, simulate
from clearnav.sim.state import RobotState, SimTrace, VelocityCommand

__all__ = [
    "FOOTPRINT_MODELS",
    "DiffDriveLimits",
    "ExactFootprint",
    "Footprint",
    "FootprintModel",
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
