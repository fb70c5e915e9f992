"""Differential-drive simulation: kinematics, footprint collision, closed-loop runs."""

from clearnav.sim.state import RobotState, SimTrace, VelocityCommand

__all__ = ["RobotState", "SimTrace", "VelocityCommand"]
