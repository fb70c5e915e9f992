"""Grid path planners: A*, Clearance A*, Dijkstra, BFS, greedy best-first, and the paper's mode.

Every planner takes ``(grid, start, goal, **options)`` and returns a
:class:`PlanResult`; ``grid`` is best a :class:`~clearnav.grid.NavigationMap`,
which carries the robot's clearance floor. :data:`PLANNERS` is the registry by
CLI name (what each planner takes); :func:`plan` runs any of them from the
parameter objects :class:`SearchParams` and :class:`PenaltyParams`.
"""

from clearnav.planning.escape import Escape, EscapeParams, escape_cell
from clearnav.planning.heuristics import (
    CONNECTIVITIES,
    HEURISTICS,
    Connectivity,
    HeuristicName,
    default_heuristic,
    is_admissible,
)
from clearnav.planning.inflation_fit import InflationFit, fit_inflation
from clearnav.planning.metrics import PAPER_SAFE_CELLS, MetricsParams, PathMetrics, path_metrics
from clearnav.planning.params import (
    PENALTY_MODES,
    PLANNER_NAMES,
    TIE_BREAKS,
    PenaltyMode,
    PenaltyParams,
    PlannerName,
    SearchParams,
    TieBreak,
)
from clearnav.planning.registry import PLANNERS, GridPlanner, PlannerInfo, plan
from clearnav.planning.replan import PathKeeper, ReplanDecision, ReplanParams
from clearnav.planning.result import PlanResult, PlanStatus
from clearnav.planning.search import (
    MapUpdate,
    astar,
    bfs,
    clearance_astar,
    dijkstra,
    greedy_best_first,
    warm_up,
)
from clearnav.planning.seed import seed_clearance_astar, seed_clearance_map
from clearnav.planning.smoothing import (
    SMOOTH_MODES,
    PathShape,
    SmoothedPath,
    SmoothingParams,
    SmoothMode,
    path_shape,
    seeks_clearance,
    smooth_path,
)

__all__ = [
    "CONNECTIVITIES",
    "HEURISTICS",
    "PAPER_SAFE_CELLS",
    "PENALTY_MODES",
    "PLANNERS",
    "PLANNER_NAMES",
    "SMOOTH_MODES",
    "TIE_BREAKS",
    "Connectivity",
    "Escape",
    "EscapeParams",
    "GridPlanner",
    "HeuristicName",
    "InflationFit",
    "MapUpdate",
    "MetricsParams",
    "PathKeeper",
    "PathMetrics",
    "PathShape",
    "PenaltyMode",
    "PenaltyParams",
    "PlanResult",
    "PlanStatus",
    "PlannerInfo",
    "PlannerName",
    "ReplanDecision",
    "ReplanParams",
    "SearchParams",
    "SmoothMode",
    "SmoothedPath",
    "SmoothingParams",
    "TieBreak",
    "astar",
    "bfs",
    "clearance_astar",
    "default_heuristic",
    "dijkstra",
    "escape_cell",
    "fit_inflation",
    "greedy_best_first",
    "is_admissible",
    "path_metrics",
    "path_shape",
    "plan",
    "seed_clearance_astar",
    "seed_clearance_map",
    "seeks_clearance",
    "smooth_path",
    "warm_up",
]
