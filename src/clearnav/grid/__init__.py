"""Occupancy grids and clearance (distance-to-obstacle) maps."""

from clearnav.grid.clearance import (
    METRICS,
    ClearanceMap,
    Metric,
    clearance_map,
    d_min_from_radius,
    edge_clearance_map,
    euclidean_distance_transform,
)
from clearnav.grid.occupancy import UNKNOWN_POLICIES, OccupancyGrid, UnknownPolicy

__all__ = [
    "METRICS",
    "UNKNOWN_POLICIES",
    "ClearanceMap",
    "Metric",
    "OccupancyGrid",
    "UnknownPolicy",
    "clearance_map",
    "d_min_from_radius",
    "edge_clearance_map",
    "euclidean_distance_transform",
]
