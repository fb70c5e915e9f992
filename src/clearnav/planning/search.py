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
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav import _validate
from clearnav.errors import ParameterError
from clearnav.grid.clearance import ClearanceMap, Metric, clearance_map
from clearnav.grid.occupancy import OccupancyGrid, UnknownPolicy
from clearnav.planning import _kernels
from clearnav.planning._prepare import (
    Neighbourhood,
    as_cell,
    as_grid,
    check_budget,
    check_connectivity,
    check_endpoint,
    flat,
    make_result,
    neighbourhood,
    pad,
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
    "GridPlanner",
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


Kernel = Literal["monotone", "best_first", "bfs"]


class _Workspace:
    """The per-query search arrays of a padded grid of ``n`` cells (see ``_Prepared.run``)."""

    def __init__(self, n: int) -> None:
        self.g = np.empty(n, dtype=np.float64)
        self.parent = np.empty(n, dtype=np.int32)
        self.pos = np.empty(n, dtype=np.int32)
        self.closed = np.empty(n, dtype=np.uint8)


@dataclass(frozen=True, eq=False)
class _Prepared:
    """Everything a search needs that depends on the map and options, not the query."""

    grid: OccupancyGrid
    planner: str
    blocked: NDArray[np.bool_]
    distance: NDArray[np.float64] | None
    min_clearance: float
    passable: NDArray[np.uint8]
    step_mult: NDArray[np.float64]
    prio_add: NDArray[np.float64]
    nb: Neighbourhood
    h_code: int
    h_scale: float
    g_weight: float
    optimal: bool
    kernel: Kernel
    prep_ms: float
    clearance_ms: float

    def run(
        self,
        start: object,
        goal: object,
        max_expansions: int | None,
        extra_ms: float,
        workspace: _Workspace | None = None,
    ) -> PlanResult:
        """One query; ``extra_ms`` (the preparation, for one-shot calls) is added to time_ms.

        ``workspace`` lends the search arrays (reused between a planner's queries, so
        their pages are not faulted in again); without one they are allocated here.
        """
        budget = check_budget(max_expansions)
        s = as_cell("start", start)
        t = as_cell("goal", goal)
        check_endpoint("start", s, self.grid, self.blocked, self.distance, self.min_clearance)
        check_endpoint("goal", t, self.grid, self.blocked, self.distance, self.min_clearance)
        started = time.perf_counter()
        width_p = self.grid.width + 2
        n = self.passable.shape[0]
        nb = self.nb
        s_flat, t_flat = flat(s, width_p), flat(t, width_p)
        ws = workspace if workspace is not None else _Workspace(n)
        parent = ws.parent
        if self.kernel == "bfs":
            pos = ws.pos
            pos.fill(_kernels.UNSEEN)
            status, expansions = _kernels.breadth_first_search(
                self.passable, s_flat, t_flat, nb.offsets, nb.corner_a, nb.corner_b, budget,
                parent, pos,
            )  # fmt: skip
            cost = 0.0
        elif self.kernel == "monotone":
            g = ws.g
            g.fill(math.inf)
            closed = ws.closed
            closed.fill(0)
            status, expansions = _kernels.monotone_search(
                self.passable, width_p, s_flat, t_flat, nb.offsets, nb.move_dx, nb.move_dy,
                nb.step_len, nb.corner_a, nb.corner_b, self.h_code, budget, g, parent, closed,
            )  # fmt: skip
            cost = float(g[t_flat])
        else:
            g = ws.g
            pos = ws.pos
            pos.fill(_kernels.UNSEEN)
            status, expansions = _kernels.best_first_search(
                self.passable, self.step_mult, self.prio_add, width_p, s_flat, t_flat,
                nb.offsets, nb.move_dx, nb.move_dy, nb.step_len, nb.corner_a, nb.corner_b,
                self.h_code, self.h_scale, self.g_weight, budget, g, parent, pos,
            )  # fmt: skip
            cost = float(g[t_flat]) if status == _kernels.STATUS_FOUND else math.inf
        result = make_result(
            grid=self.grid,
            planner=self.planner,
            status_code=status,
            expansions=expansions,
            parent=parent,
            goal_flat=t_flat,
            width_p=width_p,
            cost=cost,
            started=started,
            clearance_ms=self.clearance_ms,
            optimal=self.optimal,
            extra_ms=extra_ms,
        )
        if self.kernel == "bfs" and result.found:
            # BFS has no cost of its own: report the geometric length, as for the others.
            return PlanResult(**{**result.__dict__, "cost": result.length_cells})
        return result


def _prepare(
    grid_in: OccupancyGrid | ArrayLike,
    *,
    planner: str,
    connectivity: object,
    corner_cutting: bool,
    heuristic: HeuristicName | None,
    unknown: UnknownPolicy,
    g_weight: float,
    allow_inadmissible: bool,
    clearance: ClearanceMap | None = None,
    weight: float = 0.0,
    min_clearance: float = 0.0,
    penalty: PenaltyMode = "path",
    clearance_ms: float = 0.0,
    bfs: bool = False,
) -> _Prepared:
    started = time.perf_counter()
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
    blocked = grid.blocked(unknown)
    distance = None if clearance is None else clearance.distance_cells
    free = ~blocked
    step_mult = _EMPTY
    prio_add = _EMPTY
    h_scale = 1.0
    optimal = (conn == 4) if bfs else (admissible and g_weight > 0)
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
    kernel: Kernel
    if bfs:
        kernel = "bfs"
    elif g_weight == 1.0 and admissible and step_mult.size == 0 and prio_add.size == 0:
        # Uniform step costs with a consistent heuristic (every admissible one here
        # is): priorities never decrease, and the radix-heap kernel is faster.
        kernel = "monotone"
    else:
        kernel = "best_first"
    passable = pad(free, 0, np.uint8)
    return _Prepared(
        grid=grid,
        planner=planner,
        blocked=blocked,
        distance=distance,
        min_clearance=min_clearance,
        passable=passable,
        step_mult=step_mult,
        prio_add=prio_add,
        nb=neighbourhood(grid.width + 2, conn, corner_cutting),
        h_code=h_code,
        h_scale=h_scale,
        g_weight=g_weight,
        optimal=optimal,
        kernel=kernel,
        prep_ms=(time.perf_counter() - started) * 1e3,
        clearance_ms=clearance_ms,
    )


def _best_first(
    start: object, goal: object, *, max_expansions: int | None, **options: Any
) -> PlanResult:
    """One query: prepare (``options`` from a ``_*_options`` builder), then run."""
    prepared = _prepare(**options)
    return prepared.run(start, goal, max_expansions, prepared.prep_ms)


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
        start,
        goal,
        max_expansions=max_expansions,
        **_astar_options(
            grid,
            connectivity=connectivity,
            corner_cutting=corner_cutting,
            heuristic=heuristic,
            unknown=unknown,
            allow_inadmissible=allow_inadmissible,
        ),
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
        start,
        goal,
        max_expansions=max_expansions,
        **_dijkstra_options(
            grid, connectivity=connectivity, corner_cutting=corner_cutting, unknown=unknown
        ),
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
    return _best_first(
        start,
        goal,
        max_expansions=max_expansions,
        **_gbfs_options(
            grid,
            connectivity=connectivity,
            corner_cutting=corner_cutting,
            heuristic=heuristic,
            unknown=unknown,
        ),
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
    return _best_first(
        start,
        goal,
        max_expansions=max_expansions,
        **_bfs_options(
            grid, connectivity=connectivity, corner_cutting=corner_cutting, unknown=unknown
        ),
    )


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
    return _best_first(
        start,
        goal,
        max_expansions=max_expansions,
        **_clearance_options(
            grid,
            weight=weight,
            min_clearance=min_clearance,
            penalty=penalty,
            clearance=clearance,
            metric=metric,
            border_is_obstacle=border_is_obstacle,
            connectivity=connectivity,
            corner_cutting=corner_cutting,
            heuristic=heuristic,
            unknown=unknown,
        ),
    )


def _clearance_options(
    grid: OccupancyGrid | ArrayLike,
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
) -> dict[str, Any]:
    """Validated options of :func:`clearance_astar`, its clearance map computed if needed."""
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
    return {
        "grid_in": g,
        "planner": "clearance-astar",
        "connectivity": connectivity,
        "corner_cutting": corner_cutting,
        "heuristic": heuristic,
        "unknown": unknown,
        "g_weight": 1.0,
        "allow_inadmissible": False,
        "clearance": clearance,
        "weight": lam,
        "min_clearance": d_min,
        "penalty": penalty,
        "clearance_ms": clearance_ms,
    }


def _astar_options(
    grid: OccupancyGrid | ArrayLike,
    *,
    connectivity: Connectivity = 8,
    corner_cutting: bool = False,
    heuristic: HeuristicName | None = None,
    unknown: UnknownPolicy = "obstacle",
    allow_inadmissible: bool = False,
) -> dict[str, Any]:
    return {"grid_in": grid, "planner": "astar", "connectivity": connectivity,
            "corner_cutting": corner_cutting, "heuristic": heuristic, "unknown": unknown,
            "g_weight": 1.0, "allow_inadmissible": allow_inadmissible}  # fmt: skip


def _dijkstra_options(
    grid: OccupancyGrid | ArrayLike,
    *,
    connectivity: Connectivity = 8,
    corner_cutting: bool = False,
    unknown: UnknownPolicy = "obstacle",
) -> dict[str, Any]:
    return {"grid_in": grid, "planner": "dijkstra", "connectivity": connectivity,
            "corner_cutting": corner_cutting, "heuristic": "zero", "unknown": unknown,
            "g_weight": 1.0, "allow_inadmissible": False}  # fmt: skip


def _gbfs_options(
    grid: OccupancyGrid | ArrayLike,
    *,
    connectivity: Connectivity = 8,
    corner_cutting: bool = False,
    heuristic: HeuristicName | None = None,
    unknown: UnknownPolicy = "obstacle",
) -> dict[str, Any]:
    if heuristic == "zero":
        raise ParameterError("heuristic 'zero' gives greedy best-first search no direction")
    return {"grid_in": grid, "planner": "gbfs", "connectivity": connectivity,
            "corner_cutting": corner_cutting, "heuristic": heuristic, "unknown": unknown,
            "g_weight": 0.0, "allow_inadmissible": True}  # fmt: skip


def _bfs_options(
    grid: OccupancyGrid | ArrayLike,
    *,
    connectivity: Connectivity = 8,
    corner_cutting: bool = False,
    unknown: UnknownPolicy = "obstacle",
) -> dict[str, Any]:
    return {"grid_in": grid, "planner": "bfs", "connectivity": connectivity,
            "corner_cutting": corner_cutting, "heuristic": "zero", "unknown": unknown,
            "g_weight": 1.0, "allow_inadmissible": False, "bfs": True}  # fmt: skip


_OPTIONS: dict[str, Callable[..., dict[str, Any]]] = {
    "astar": _astar_options,
    "clearance-astar": _clearance_options,
    "dijkstra": _dijkstra_options,
    "gbfs": _gbfs_options,
    "bfs": _bfs_options,
}


class GridPlanner:
    """Plans many queries on one map: the map-dependent work is done once.

    ``GridPlanner(grid, "clearance-astar", weight=8, min_clearance=4)`` takes the
    keyword options of the planner's function (:func:`clearance_astar`,
    :func:`astar`, :func:`dijkstra`, :func:`greedy_best_first`, :func:`bfs`) and
    builds the blocked mask, the clearance map and the padded cost arrays once;
    :meth:`plan` then runs one query. Each result equals the one-shot function's,
    with ``time_ms`` counting the query alone (``prep_ms`` holds the rest).

    >>> corridor = np.zeros((5, 7), dtype=bool)
    >>> corridor[0, :] = corridor[4, :] = True
    >>> planner = GridPlanner(corridor, "clearance-astar", weight=8)
    >>> planner.plan((0, 1), (6, 1)).path_cells[:, 1].tolist()
    [1, 2, 2, 2, 2, 2, 1]
    >>> planner.plan((0, 3), (6, 3)).path_cells[:, 1].tolist()
    [3, 2, 2, 2, 2, 2, 3]
    """

    def __init__(
        self, grid: OccupancyGrid | ArrayLike, planner: str = "clearance-astar", **options: Any
    ):
        if planner not in _OPTIONS:
            raise ParameterError(
                f"planner must be one of {', '.join(sorted(_OPTIONS))}; got {planner!r}"
            )
        try:
            opts = _OPTIONS[planner](grid, **options)
        except TypeError as exc:
            raise ParameterError(f"{planner}: {exc}") from None
        self._prepared = _prepare(**opts)
        self._workspace = _Workspace(self._prepared.passable.shape[0])
        self.planner = planner

    @property
    def grid(self) -> OccupancyGrid:
        return self._prepared.grid

    @property
    def prep_ms(self) -> float:
        """Time spent building the map-dependent arrays (clearance map apart), ms."""
        return self._prepared.prep_ms

    def plan(
        self, start: tuple[int, int], goal: tuple[int, int], *, max_expansions: int | None = None
    ) -> PlanResult:
        """One query; raises the same typed errors as the one-shot functions.

        The planner reuses its search arrays between queries: use one planner per
        thread.
        """
        return self._prepared.run(start, goal, max_expansions, 0.0, self._workspace)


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
