"""Occupancy grids and clearance (distance-to-obstacle) maps."""

from clearnav.grid.occupancy import UNKNOWN_POLICIES, OccupancyGrid, UnknownPolicy

__all__ = ["UNKNOWN_POLICIES", "OccupancyGrid", "UnknownPolicy"]
