"""Grid path planners: A*, Clearance A*, Dijkstra, BFS, greedy best-first, and the paper's mode.

Every planner takes ``(grid, start, goal, **options)`` and returns a
:class:`PlanResult`; :data:`PLANNERS` maps the CLI names to them.
"""

from collections.abc import Callable

from clearnav.planning.heuristics import (
    CONNECTIVITIES,
    HEURISTICS,
    Connectivity,
    HeuristicName,
    default_heuristic,
    is_admissible,
)
from clearnav.planning.metrics import PathMetrics, path_metrics
from clearnav.planning.result import PlanResult, PlanStatus
from clearnav.planning.search import (
    PENALTY_MODES,
    GridPlanner,
    PenaltyMode,
    astar,
    bfs,
    clearance_astar,
    dijkstra,
    greedy_best_first,
    warm_up,
)
from clearnav.planning.seed import seed_clearance_astar, seed_clearance_map

PLANNERS: dict[str, Callable[..., PlanResult]] = {
    "astar": astar,
    "clearance-astar": clearance_astar,
    "dijkstra": dijkstra,
    "bfs": bfs,
    "gbfs": greedy_best_first,
}

__all__ = [
    "CONNECTIVITIES",
    "HEURISTICS",
    "PENALTY_MODES",
    "PLANNERS",
    "Connectivity",
    "GridPlanner",
    "HeuristicName",
    "PathMetrics",
    "PenaltyMode",
    "PlanResult",
    "PlanStatus",
    "astar",
    "bfs",
    "clearance_astar",
    "default_heuristic",
    "dijkstra",
    "greedy_best_first",
    "is_admissible",
    "path_metrics",
    "seed_clearance_astar",
    "seed_clearance_map",
    "warm_up",
]
