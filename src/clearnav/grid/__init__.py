"""Occupancy grids, clearance (distance-to-obstacle) maps and the navigation map.

:class:`NavigationMap` is the world as the robot sees it (blocked cells, both
clearance maps, the robot's clearance floor), built once and shared by planners,
controllers, the simulator and the benchmarks. :class:`Zones` are keep-out and
speed zones in the map frame (:func:`keepout_mask`, :func:`speed_limit_map`).
"""

from clearnav.grid.clearance import (
    METRICS,
    ClearanceMap,
    Metric,
    clearance_map,
    d_min_from_radius,
    edge_clearance_map,
    euclidean_distance_transform,
)
from clearnav.grid.components import label_components
from clearnav.grid.continuous import ClearanceField, MeasureTo
from clearnav.grid.medial import MedialAxis, medial_axis
from clearnav.grid.navmap import (
    BORDER_POLICIES,
    BorderPolicy,
    ClearanceParams,
    NavigationMap,
    navigation_map,
)
from clearnav.grid.occupancy import UNKNOWN_POLICIES, OccupancyGrid, UnknownPolicy
from clearnav.grid.passages import (
    DEFAULT_WIDTH_FACTOR,
    Passage,
    PassageCrossing,
    PathBottlenecks,
    bottlenecks,
    plan_bottlenecks,
)
from clearnav.grid.zones import (
    KeepoutZone,
    Polygon,
    SpeedZone,
    ZoneMask,
    Zones,
    keepout_mask,
    path_enters_keepout,
    segment_enters_polygon,
    speed_cap_at,
    speed_limit_map,
)

__all__ = [
    "BORDER_POLICIES",
    "DEFAULT_WIDTH_FACTOR",
    "METRICS",
    "UNKNOWN_POLICIES",
    "BorderPolicy",
    "ClearanceField",
    "ClearanceMap",
    "ClearanceParams",
    "KeepoutZone",
    "MeasureTo",
    "MedialAxis",
    "Metric",
    "NavigationMap",
    "OccupancyGrid",
    "Passage",
    "PassageCrossing",
    "PathBottlenecks",
    "Polygon",
    "SpeedZone",
    "UnknownPolicy",
    "ZoneMask",
    "Zones",
    "bottlenecks",
    "clearance_map",
    "d_min_from_radius",
    "edge_clearance_map",
    "euclidean_distance_transform",
    "keepout_mask",
    "label_components",
    "medial_axis",
    "navigation_map",
    "path_enters_keepout",
    "plan_bottlenecks",
    "segment_enters_polygon",
    "speed_cap_at",
    "speed_limit_map",
]
