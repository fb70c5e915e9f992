"""The grid planners: one public function per search strategy.

All five share one cost model (straight step 1 cell, diagonal √2) and one
request vocabulary:

- ``grid``: an :class:`~clearnav.grid.OccupancyGrid`, or a (H, W) bool array with
  True = blocked (taken as a 1 m/cell grid);
- ``start``, ``goal``: cells ``(x, y)`` = (column, row);
- ``connectivity``: 4 or 8; with 8, ``corner_cutting=False`` (default) refuses a
  diagonal step when either orthogonal cell beside it is blocked, the MovingAI
  and paper convention;
- ``unknown``: ``"obstacle"`` (default, safe) or ``"free"`` (the paper);
- ``max_expansions``: a search budget; running out is a status, not an error.

Bad requests raise (:mod:`clearnav.errors`); search outcomes come back in the
:class:`~clearnav.planning.PlanResult` status.
"""

from __future__ import annotations

import math
import time
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from clearnav import _validate
from clearnav.errors import ParameterError
from clearnav.grid.clearance import ClearanceMap, Metric, clearance_map
from clearnav.grid.occupancy import OccupancyGrid, UnknownPolicy
from clearnav.planning import _kernels
from clearnav.planning._prepare import (
    as_grid,
    check_connectivity,
    flat,
    make_result,
    neighbourhood,
    pad,
    validate_request,
)
from clearnav.planning.heuristics import (
    Connectivity,
    HeuristicName,
    default_heuristic,
    heuristic_code,
    is_admissible,
)
from clearnav.planning.result import PlanResult

__all__ = [
    "PENALTY_MODES",
    "PenaltyMode",
    "astar",
    "bfs",
    "clearance_astar",
    "dijkstra",
    "greedy_best_first",
    "warm_up",
]

PenaltyMode = Literal["path", "priority"]
PENALTY_MODES: tuple[PenaltyMode, ...] = ("path", "priority")

_EMPTY = np.empty(0, dtype=np.float64)


def _best_first(
    grid_in: OccupancyGrid | ArrayLike,
    start: object,
    goal: object,
    *,
    planner: str,
    connectivity: object,
    corner_cutting: bool,
    heuristic: HeuristicName | None,
    unknown: UnknownPolicy,
    max_expansions: int | None,
    g_weight: float,
    allow_inadmissible: bool,
    clearance: ClearanceMap | None = None,
    weight: float = 0.0,
    min_clearance: float = 0.0,
    penalty: PenaltyMode = "path",
    clearance_ms: float = 0.0,
) -> PlanResult:
    grid = as_grid(grid_in)
    conn = check_connectivity(connectivity)
    h_name: HeuristicName = default_heuristic(conn) if heuristic is None else heuristic
    h_code = heuristic_code(h_name)
    admissible = is_admissible(h_name, conn)
    if g_weight > 0 and not admissible and not allow_inadmissible:
        raise ParameterError(
            f"heuristic {h_name!r} overestimates on a {conn}-connected grid (a diagonal step "
            "costs √2 < 2), so the path would not be optimal; use 'octile' or 'euclidean', "
            "or pass allow_inadmissible=True to accept a suboptimal path"
        )
    distance = None if clearance is None else clearance.distance_cells
    req = validate_request(
        grid,
        start,
        goal,
        unknown=unknown,
        max_expansions=max_expansions,
        clearance=distance,
        min_clearance=min_clearance,
    )
    blocked, s, t, budget = req.blocked, req.start, req.goal, req.budget

    started = time.perf_counter()
    free = ~blocked
    step_mult = _EMPTY
    prio_add = _EMPTY
    h_scale = 1.0
    optimal = admissible and g_weight > 0
    if distance is not None:
        if min_clearance > 0:
            free &= distance >= min_clearance
        if weight > 0:
            factor = weight / (distance + 1.0)  # 0 where the clearance is +inf
            if penalty == "path":
                step_mult = pad(1.0 + factor, 1.0, np.float64)
                # Every step costs at least its length times the smallest multiplier,
                # so scaling an admissible heuristic by it keeps it admissible.
                finite = distance[free & np.isfinite(distance)]
                h_scale = 1.0 + weight / (float(finite.max()) + 1.0) if finite.size else 1.0
            else:
                prio_add = pad(factor, 0.0, np.float64)
                optimal = False
    passable = pad(free, 0, np.uint8)
    width_p = grid.width + 2
    nb = neighbourhood(width_p, conn, corner_cutting)
    n = passable.shape[0]
    s_flat, t_flat = flat(s, width_p), flat(t, width_p)
    parent = np.empty(n, dtype=np.int32)
    if g_weight == 1.0 and admissible and step_mult.size == 0 and prio_add.size == 0:
        # Uniform step costs with a consistent heuristic (every admissible one here
        # is): priorities never decrease, and the radix-heap kernel is faster.
        g = np.full(n, math.inf, dtype=np.float64)
        closed = np.zeros(n, dtype=np.uint8)
        status, expansions = _kernels.monotone_search(
            passable,
            width_p,
            s_flat,
            t_flat,
            nb.offsets,
            nb.move_dx,
            nb.move_dy,
            nb.step_len,
            nb.corner_a,
            nb.corner_b,
            h_code,
            budget,
            g,
            parent,
            closed,
        )
    else:
        g = np.empty(n, dtype=np.float64)
        pos = np.full(n, _kernels.UNSEEN, dtype=np.int32)
        status, expansions = _kernels.best_first_search(
            passable,
            step_mult,
            prio_add,
            width_p,
            s_flat,
            t_flat,
            nb.offsets,
            nb.move_dx,
            nb.move_dy,
            nb.step_len,
            nb.corner_a,
            nb.corner_b,
            h_code,
            h_scale,
            g_weight,
            budget,
            g,
            parent,
            pos,
        )
    cost = float(g[t_flat]) if status == _kernels.STATUS_FOUND else math.inf
    return make_result(
        grid=grid,
        planner=planner,
        status_code=status,
        expansions=expansions,
        parent=parent,
        goal_flat=t_flat,
        width_p=width_p,
        cost=cost,
        started=started,
        clearance_ms=clearance_ms,
        optimal=optimal,
    )


def astar(
    grid: OccupancyGrid | ArrayLike,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    connectivity: Connectivity = 8,
    corner_cutting: bool = False,
    heuristic: HeuristicName | None = None,
    unknown: UnknownPolicy = "obstacle",
    max_expansions: int | None = None,
    allow_inadmissible: bool = False,
) -> PlanResult:
    """Shortest path by A* (straight step 1, diagonal √2).

    ``heuristic`` defaults to octile (8-connected) or manhattan (4-connected),
    exact on an empty grid. An inadmissible choice (manhattan on 8) is refused
    unless ``allow_inadmissible=True``; the result then says ``optimal=False``.

    Examples
    --------
    >>> grid = np.zeros((5, 5), dtype=bool)
    >>> grid[1:4, 2] = True  # a wall in column 2, rows 1..3
    >>> result = astar(grid, (0, 2), (4, 2))
    >>> result.status.value, round(result.length_cells, 4)
    ('found', 6.8284)
    >>> result.path_cells.tolist()  # no corner cutting past the wall's ends
    [[0, 2], [1, 3], [1, 4], [2, 4], [3, 4], [4, 3], [4, 2]]
    """
    return _best_first(
        grid,
        start,
        goal,
        planner="astar",
        connectivity=connectivity,
        corner_cutting=corner_cutting,
        heuristic=heuristic,
        unknown=unknown,
        max_expansions=max_expansions,
        g_weight=1.0,
        allow_inadmissible=allow_inadmissible,
    )


def dijkstra(
    grid: OccupancyGrid | ArrayLike,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    connectivity: Connectivity = 8,
    corner_cutting: bool = False,
    unknown: UnknownPolicy = "obstacle",
    max_expansions: int | None = None,
) -> PlanResult:
    """Shortest path by Dijkstra's algorithm (uniform-cost search, no heuristic).

    >>> dijkstra(np.zeros((5, 5), dtype=bool), (0, 0), (4, 2)).path_cells.tolist()
    [[0, 0], [1, 0], [2, 0], [3, 1], [4, 2]]
    """
    return _best_first(
        grid,
        start,
        goal,
        planner="dijkstra",
        connectivity=connectivity,
        corner_cutting=corner_cutting,
        heuristic="zero",
        unknown=unknown,
        max_expansions=max_expansions,
        g_weight=1.0,
        allow_inadmissible=False,
    )


def greedy_best_first(
    grid: OccupancyGrid | ArrayLike,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    connectivity: Connectivity = 8,
    corner_cutting: bool = False,
    heuristic: HeuristicName | None = None,
    unknown: UnknownPolicy = "obstacle",
    max_expansions: int | None = None,
) -> PlanResult:
    """Greedy best-first search: expands the node nearest the goal by ``heuristic``.

    Fast and complete on a finite grid, never guaranteed shortest (``optimal`` is
    False). ``heuristic`` defaults as for :func:`astar`; ``zero`` is refused
    because it gives no direction at all.
    """
    if heuristic == "zero":
        raise ParameterError("heuristic 'zero' gives greedy best-first search no direction")
    return _best_first(
        grid,
        start,
        goal,
        planner="gbfs",
        connectivity=connectivity,
        corner_cutting=corner_cutting,
        heuristic=heuristic,
        unknown=unknown,
        max_expansions=max_expansions,
        g_weight=0.0,
        allow_inadmissible=True,
    )


def bfs(
    grid: OccupancyGrid | ArrayLike,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    connectivity: Connectivity = 8,
    corner_cutting: bool = False,
    unknown: UnknownPolicy = "obstacle",
    max_expansions: int | None = None,
) -> PlanResult:
    """Breadth-first search: the path with the fewest steps (not the shortest one).

    ``cost`` is the path's geometric length; ``optimal`` is True only for a
    4-connected grid, where fewest steps and shortest coincide.

    >>> r = bfs(np.zeros((3, 5), dtype=bool), (0, 0), (4, 0), connectivity=4)
    >>> len(r.path_cells), r.cost
    (5, 4.0)
    """
    conn = check_connectivity(connectivity)
    req = validate_request(grid, start, goal, unknown=unknown, max_expansions=max_expansions)
    g, blocked, s, t, budget = req.grid, req.blocked, req.start, req.goal, req.budget
    started = time.perf_counter()
    passable = pad(~blocked, 0, np.uint8)
    width_p = g.width + 2
    nb = neighbourhood(width_p, conn, corner_cutting)
    n = passable.shape[0]
    parent = np.empty(n, dtype=np.int32)
    pos = np.full(n, _kernels.UNSEEN, dtype=np.int32)
    t_flat = flat(t, width_p)
    status, expansions = _kernels.breadth_first_search(
        passable,
        flat(s, width_p),
        t_flat,
        nb.offsets,
        nb.corner_a,
        nb.corner_b,
        budget,
        parent,
        pos,
    )
    result = make_result(
        grid=g,
        planner="bfs",
        status_code=status,
        expansions=expansions,
        parent=parent,
        goal_flat=t_flat,
        width_p=width_p,
        cost=0.0,
        started=started,
        clearance_ms=0.0,
        optimal=conn == 4,
    )
    if not result.found:
        return result
    # BFS has no cost of its own: report the geometric length, as for the others.
    return PlanResult(**{**result.__dict__, "cost": result.length_cells})


def clearance_astar(
    grid: OccupancyGrid | ArrayLike,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    weight: float = 8.0,
    min_clearance: float = 0.0,
    penalty: PenaltyMode = "path",
    clearance: ClearanceMap | None = None,
    metric: Metric = "euclidean",
    border_is_obstacle: bool = False,
    connectivity: Connectivity = 8,
    corner_cutting: bool = False,
    heuristic: HeuristicName | None = None,
    unknown: UnknownPolicy = "obstacle",
    max_expansions: int | None = None,
) -> PlanResult:
    """Clearance A*: A* that keeps away from obstacles.

    Parameters
    ----------
    weight : float
        λ ≥ 0, the penalty weight. The penalty of a cell with clearance d (cells)
        is λ/(d + 1).
    min_clearance : float
        d_min ≥ 0 in cells: cells with clearance below it are impassable (use
        :func:`clearnav.grid.d_min_from_radius` for a robot radius).
    penalty : {"path", "priority"}
        ``"path"`` (default): the penalty is part of the path cost, each step
        costing ``step_length * (1 + λ/(d + 1))`` with d the clearance of the cell
        entered, so the result is optimal for that cost (the costmap approach of
        Nav2's planners); the heuristic is scaled by the smallest multiplier on the
        map so it stays admissible. ``"priority"``: the paper's formula, the penalty
        added to the open-list priority f only; it reorders the search among
        near-equal paths and guarantees nothing (``optimal`` is False).
    clearance : ClearanceMap, optional
        A precomputed clearance map of the same grid; computed from ``metric``,
        ``unknown`` and ``border_is_obstacle`` when omitted (its time is reported
        as ``clearance_ms``).

    With ``weight=0`` and ``min_clearance=0`` the result is plain :func:`astar`'s.
    ``result.cost`` is the penalised cost for ``penalty="path"`` and the length
    for ``penalty="priority"``.

    Examples
    --------
    >>> grid = np.zeros((5, 7), dtype=bool)
    >>> grid[0, :] = grid[4, :] = True  # a corridor three cells wide
    >>> clearance_astar(grid, (0, 1), (6, 1), weight=8).path_cells[:, 1].tolist()
    [1, 2, 2, 2, 2, 2, 1]
    """
    lam = _validate.non_negative("weight", weight)
    d_min = _validate.non_negative("min_clearance", min_clearance)
    _validate.choice("penalty", penalty, PENALTY_MODES)
    g = as_grid(grid)
    clearance_ms = 0.0
    if clearance is None:
        t0 = time.perf_counter()
        clearance = clearance_map(
            g, metric=metric, unknown=unknown, border_is_obstacle=border_is_obstacle
        )
        clearance_ms = (time.perf_counter() - t0) * 1e3
    elif not isinstance(clearance, ClearanceMap) or clearance.distance_cells.shape != g.shape:
        shape = getattr(getattr(clearance, "distance_cells", None), "shape", None)
        raise ParameterError(
            f"clearance must be a ClearanceMap of the grid's shape {g.shape}, got {shape}"
        )
    return _best_first(
        g,
        start,
        goal,
        planner="clearance-astar",
        connectivity=connectivity,
        corner_cutting=corner_cutting,
        heuristic=heuristic,
        unknown=unknown,
        max_expansions=max_expansions,
        g_weight=1.0,
        allow_inadmissible=False,
        clearance=clearance,
        weight=lam,
        min_clearance=d_min,
        penalty=penalty,
        clearance_ms=clearance_ms,
    )


def warm_up() -> float:
    """Compile (or load from the on-disk cache) every search kernel; returns seconds.

    Call it before timing a first query so that ``time_ms`` measures the search,
    not the compiler. A second process with a warm cache spends milliseconds here.
    """
    from clearnav.planning.seed import seed_clearance_astar

    t0 = time.perf_counter()
    tiny = np.zeros((3, 3), dtype=bool)
    tiny[1, 1] = True
    for planner in (astar, dijkstra, greedy_best_first, bfs, clearance_astar):
        planner(tiny, (0, 0), (2, 2))
    clearance_astar(tiny, (0, 0), (2, 2), penalty="priority")
    seed_clearance_astar(tiny, (0, 0), (2, 2), weight=1.0)
    return time.perf_counter() - t0
