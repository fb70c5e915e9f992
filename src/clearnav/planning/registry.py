"""The planners by name: what each one takes, and one way to run any of them.

:data:`PLANNERS` is read by the command line (which flags a planner accepts), by
:class:`GridPlanner` and by the benchmarks, so no caller decides that by hand.
Every planner keeps the clearance floor of the map it is given: on a
:class:`~clearnav.grid.NavigationMap` built for a robot radius, A* plans are as
legal for the robot as Clearance A*'s.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav._progress import ProgressCallback
from clearnav.errors import MapError, OutOfBoundsError, ParameterError
from clearnav.grid.clearance import ClearanceMap, Metric
from clearnav.grid.navmap import NavigationMap
from clearnav.grid.occupancy import OccupancyGrid, UnknownPolicy
from clearnav.planning.heuristics import Connectivity, HeuristicName
from clearnav.planning.params import (
    JumpPoints,
    PenaltyMode,
    PenaltyParams,
    PlannerName,
    SearchParams,
    TieBreak,
)
from clearnav.planning.result import PlanResult
from clearnav.planning.search import (
    CancelEvent,
    FieldFate,
    GoalField,
    GridInput,
    MapUpdate,
    _Prepared,
    _Workspace,
    astar,
    bfs,
    changed_cells,
    clearance_astar,
    dijkstra,
    greedy_best_first,
    prepare,
    repair_field,
    world_of,
)

__all__ = ["PLANNERS", "GridPlanner", "PlannerInfo", "plan"]


@dataclass(frozen=True)
class PlannerInfo:
    """What a planner is and which options it takes.

    Attributes
    ----------
    name : str
        The name on the command line and in results.
    function : callable
        The one-shot function ``f(grid, start, goal, **options) -> PlanResult``.
    summary : str
        One line for ``--help``.
    heuristic : bool
        Takes a ``heuristic`` (A*, greedy best-first).
    penalty : bool
        Takes the clearance penalty (λ and its mode).
    optimal : str
        When its paths are optimal for its cost.
    tie_break : bool
        Its uniform step costs take the clearance tie-break between equally
        short paths (``SearchParams.tie_break``; Clearance A* does at λ = 0).
    """

    name: PlannerName
    function: Callable[..., PlanResult]
    summary: str
    heuristic: bool
    penalty: bool
    optimal: str
    g_weight: float = 1.0
    bfs: bool = False
    allow_inadmissible: bool = False
    tie_break: bool = False

    @property
    def clearance_floor(self) -> bool:
        """Every planner keeps the map's clearance floor (the robot's, on a NavigationMap)."""
        return True


PLANNERS: Mapping[PlannerName, PlannerInfo] = MappingProxyType(
    {
        "clearance-astar": PlannerInfo(
            "clearance-astar",
            clearance_astar,
            "A* with the clearance penalty λ/(d+1): keeps away from obstacles",
            heuristic=True,
            penalty=True,
            optimal="for its penalised cost (penalty=path)",
        ),
        "astar": PlannerInfo(
            "astar",
            astar,
            "shortest path, A*",
            heuristic=True,
            penalty=False,
            optimal="with an admissible heuristic",
            tie_break=True,
        ),
        "dijkstra": PlannerInfo(
            "dijkstra",
            dijkstra,
            "shortest path, uniform-cost search",
            heuristic=False,
            penalty=False,
            optimal="always",
            tie_break=True,
        ),
        "bfs": PlannerInfo(
            "bfs",
            bfs,
            "fewest steps, breadth-first",
            heuristic=False,
            penalty=False,
            optimal="4-connected only",
            bfs=True,
        ),
        "gbfs": PlannerInfo(
            "gbfs",
            greedy_best_first,
            "greedy best-first: fast, not shortest",
            heuristic=True,
            penalty=False,
            optimal="never",
            g_weight=0.0,
            allow_inadmissible=True,
        ),
    }
)


def planner_info(name: str) -> PlannerInfo:
    """The registry entry of ``name``, or ParameterError listing the valid names."""
    if name not in PLANNERS:
        raise ParameterError(f"planner must be one of {', '.join(PLANNERS)}; got {name!r}")
    return PLANNERS[name]  # type: ignore[index]  # checked just above


class GridPlanner:
    """Plans many queries on one map: the map-dependent work is done once.

    ``GridPlanner(nav, "clearance-astar", weight=8)`` builds the padded cost
    arrays once; :meth:`plan` then runs one query. Each result equals the one-shot
    function's, with ``time_ms`` counting the query alone (``prep_ms`` holds the
    rest). Options a planner does not take (``weight`` for A*) are refused.

    Replanning to the same goal is cheap: the second query to a goal computes its
    exact cost-to-go once (a backward Dijkstra, 8 bytes per cell, one goal kept),
    and every later query to it, from any start, walks down that field in
    O(path length) with the same optimal cost (``cache_goal=False`` turns it off;
    the priority penalty never uses it, nor a query whose ``max_expansions`` is
    smaller than the map's passable cells).
    :meth:`update_map` and :meth:`mark_cells` change the map under the planner and
    repair the field in place.

    ``landmarks=K`` (Clearance A* with the path or inflation penalty) places K
    landmarks farthest-first and computes the exact costs to and from each (2K
    Dijkstras over the map, 16·K bytes per cell, ``landmark_s`` seconds): every
    query's heuristic is then also at least the ALT bound (Goldberg & Harrelson
    2005), admissible and consistent for the directed penalised costs, so paths
    stay optimal with fewer expansions. Ignored where it does not apply.
    ``jump_table`` (default True): where the planner runs jump point search, its
    second query first precomputes every cell's jump distances (JPS+, Rabin &
    Silva 2015: 16 bytes per cell, ``jump_table_s`` seconds, O(8 N)); every jump
    is then a lookup, with the same jump points and paths: 1.1-13x faster per
    query on the MovingAI maps (benchmarks/bench_jps.py).
    ``tie_break`` (default ``"clearance"``): A* and Dijkstra return, of the
    equally short paths, the one with the most clearance (see :func:`astar`);
    ``"none"`` any of them, with jump points where they apply.
    ``inflation_radius``, ``cost_scaling_factor`` and ``cost_travel_multiplier``
    (default: :class:`~clearnav.planning.PenaltyParams`'s, Nav2's) are read by
    ``penalty="inflation"`` only, ``preferred_clearance`` and ``penalty_exponent``
    by ``penalty="band"`` only.

    >>> import numpy as np
    >>> corridor = np.zeros((5, 7), dtype=bool)
    >>> corridor[0, :] = corridor[4, :] = True
    >>> planner = GridPlanner(corridor, "clearance-astar", weight=8)
    >>> planner.plan((0, 1), (6, 1)).path_cells[:, 1].tolist()
    [1, 2, 2, 2, 2, 2, 1]
    >>> planner.plan((0, 3), (6, 3)).path_cells[:, 1].tolist()
    [3, 2, 2, 2, 2, 2, 3]
    """

    def __init__(
        self,
        grid: GridInput,
        planner: str = "clearance-astar",
        *,
        weight: float | None = None,
        penalty: PenaltyMode | None = None,
        inflation_radius: float | None = None,
        cost_scaling_factor: float | None = None,
        cost_travel_multiplier: float | None = None,
        preferred_clearance: float | None = None,
        penalty_exponent: float | None = None,
        voronoi_alpha: float | None = None,
        min_clearance: float | None = None,
        clearance: ClearanceMap | None = None,
        metric: Metric | None = None,
        border_is_obstacle: bool | None = None,
        connectivity: Connectivity = SearchParams.connectivity,
        corner_cutting: bool = SearchParams.corner_cutting,
        heuristic: HeuristicName | None = None,
        unknown: UnknownPolicy | None = None,
        allow_inadmissible: bool = False,
        jump_points: JumpPoints = SearchParams.jump_points,
        cache_goal: bool = True,
        landmarks: int = 0,
        jump_table: bool = True,
        tie_break: TieBreak = SearchParams.tie_break,
    ) -> None:
        info = planner_info(planner)
        if not isinstance(jump_table, bool):
            raise ParameterError(f"jump_table must be True or False, got {jump_table!r}")
        if (
            isinstance(landmarks, bool)
            or not isinstance(landmarks, int)
            or not 0 <= landmarks <= 64
        ):
            raise ParameterError(f"landmarks must be an integer in [0, 64], got {landmarks!r}")
        pen: PenaltyParams | None = None
        if info.penalty:
            default = PenaltyParams()
            given = {"inflation_radius": inflation_radius,
                     "cost_scaling_factor": cost_scaling_factor,
                     "cost_travel_multiplier": cost_travel_multiplier,
                     "preferred_clearance": preferred_clearance,
                     "penalty_exponent": penalty_exponent,
                     "voronoi_alpha": voronoi_alpha}  # fmt: skip
            pen = PenaltyParams(
                weight=default.weight if weight is None else weight,
                penalty=default.penalty if penalty is None else penalty,
                **{k: v for k, v in given.items() if v is not None},
            )
        else:
            _refuse(info, weight=weight, penalty=penalty, clearance=clearance, metric=metric,
                    border_is_obstacle=border_is_obstacle, inflation_radius=inflation_radius,
                    cost_scaling_factor=cost_scaling_factor,
                    cost_travel_multiplier=cost_travel_multiplier,
                    preferred_clearance=preferred_clearance,
                    penalty_exponent=penalty_exponent, voronoi_alpha=voronoi_alpha)  # fmt: skip
        if not info.heuristic:
            _refuse(info, heuristic=heuristic)
        if allow_inadmissible and info.name != "astar":
            _refuse(info, allow_inadmissible=allow_inadmissible)
        if info.name == "gbfs" and heuristic == "zero":
            raise ParameterError("heuristic 'zero' gives greedy best-first search no direction")
        # The tie-break needs the clearance map where it can apply (uniform costs).
        needs_clearance = info.penalty or (tie_break == "clearance" and info.tie_break)
        world = world_of(grid, unknown=unknown, min_clearance=min_clearance, clearance=clearance,
                         metric=metric, border_is_obstacle=border_is_obstacle,
                         needs_clearance=needs_clearance)  # fmt: skip
        # What update_map needs to build the same world and search on another map.
        self._nav = grid if isinstance(grid, NavigationMap) else None
        self._world_args: dict[str, object] = {
            "unknown": unknown, "min_clearance": min_clearance,
            "metric": clearance.metric if clearance is not None else metric,
            "border_is_obstacle": (clearance.border_is_obstacle if clearance is not None
                                   else border_is_obstacle),
            "needs_clearance": needs_clearance,
        }  # fmt: skip
        self._prepare_args: dict[str, object] = {
            "planner": info.name, "connectivity": connectivity,
            "corner_cutting": corner_cutting,
            "heuristic": heuristic if info.heuristic else "zero",
            "g_weight": info.g_weight,
            "allow_inadmissible": allow_inadmissible or info.allow_inadmissible,
            "penalty": pen, "bfs": info.bfs, "jump_points": jump_points,
            "tie_break": tie_break,
        }  # fmt: skip
        self._prepared: _Prepared = prepare(world, **self._prepare_args)  # type: ignore[arg-type]
        self.landmark_s = 0.0
        self._landmarks = landmarks
        if landmarks and self._prepared.landmarks_apply():
            self._prepared, self.landmark_s = self._prepared.with_landmarks(landmarks)
        self._workspace = _Workspace(self._prepared.passable.shape[0])
        self._field = GoalField() if cache_goal else None
        self._jump_table = jump_table
        self._queries = 0
        self.jump_table_s = 0.0
        self._penalty = pen
        self.planner = info.name

    @classmethod
    def from_params(
        cls,
        nav: NavigationMap,
        search: SearchParams | None = None,
        penalty: PenaltyParams | None = None,
        *,
        cache_goal: bool = True,
    ) -> GridPlanner:
        """A planner on a navigation map from the parameter objects (the CLI's path).

        Parameters
        ----------
        nav : NavigationMap
            The world and the robot's floor.
        search : SearchParams, optional
            The planner, neighbourhood and heuristic (its ``max_expansions`` is
            for :meth:`plan`); default :class:`~clearnav.planning.SearchParams`,
            Clearance A* on 8 neighbours.
        penalty : PenaltyParams, optional
            λ and the penalty mode, for planners that take them (default λ = 8,
            ``"path"``); ignored by the others.
        cache_goal : bool, default True
            Keep the last goal's cost-to-go for replanning to it (see the class).

        Returns
        -------
        GridPlanner
            Ready for :meth:`plan`.

        Raises
        ------
        ParameterError
            ``search.compat`` is set (use :func:`plan` for the paper's planner),
            or the heuristic is inadmissible for A* or ``zero`` for greedy
            best-first.
        MapError
            The map is too large for the kernels' int32 indices.
        MemoryLimitError
            The search arrays would need more memory than the limit
            (:mod:`clearnav.memory`).
        """
        s = SearchParams() if search is None else search
        if s.compat is not None:
            raise ParameterError("GridPlanner does not run --compat seed; use plan()")
        info = planner_info(s.planner)
        p = PenaltyParams() if penalty is None else penalty
        return cls(
            nav,
            s.planner,
            weight=p.weight if info.penalty else None,
            penalty=p.penalty if info.penalty else None,
            inflation_radius=p.inflation_radius if info.penalty else None,
            cost_scaling_factor=p.cost_scaling_factor if info.penalty else None,
            cost_travel_multiplier=p.cost_travel_multiplier if info.penalty else None,
            preferred_clearance=p.preferred_clearance if info.penalty else None,
            penalty_exponent=p.penalty_exponent if info.penalty else None,
            voronoi_alpha=p.voronoi_alpha if info.penalty else None,
            connectivity=s.connectivity,
            corner_cutting=s.corner_cutting,
            heuristic=s.heuristic if info.heuristic else None,
            jump_points=s.jump_points,
            cache_goal=cache_goal,
            tie_break=s.tie_break,
        )

    @property
    def grid(self) -> OccupancyGrid:
        """The occupancy grid planned on."""
        return self._prepared.world.grid

    @property
    def prep_ms(self) -> float:
        """Time spent building the map-dependent arrays (clearance map apart), ms."""
        return self._prepared.prep_ms

    def __repr__(self) -> str:
        w = self._prepared.world
        g = w.grid
        pen = self._penalty
        if pen is None:
            lam = ""
        elif pen.penalty == "inflation":
            lam = f", inflation ×{pen.cost_travel_multiplier:g}"
        elif pen.penalty == "band":
            lam = f", λ={pen.weight:g} band below {pen.preferred_clearance:g} m"
        else:
            lam = f", λ={pen.weight:g} ({pen.penalty})"
        return (
            f"GridPlanner({self.planner}{lam} on {g.name or 'map'} {g.width}x{g.height} at "
            f"{g.resolution_m:g} m/cell, floor {w.min_clearance:g} cells, "
            f"{self._prepared.nb.offsets.size}-connected)"
        )

    def update_map(self, grid: GridInput) -> MapUpdate:
        """Plan on a changed map from now on, repairing the cached cost-to-go in place.

        The new map must have the old one's shape; it is built into the same
        world as the planner's first (a navigation map's policy and robot, a
        plain grid's options), and the cells whose passability or step cost
        changed are found by comparing the two. A cached goal field is then
        repaired (:func:`~clearnav.planning._kernels.repair_cost_to_go`,
        exact: it equals the field computed afresh on the new map), kept when
        nothing it depends on changed, or dropped when its goal is now blocked.
        Landmarks are recomputed when any cost changed.

        Parameters
        ----------
        grid : NavigationMap, OccupancyGrid or (H, W) bool array
            The new map. For a planner built on a navigation map, an
            :class:`~clearnav.grid.OccupancyGrid` (or a bool array, given the
            old grid's resolution and origin) is built into one with the old
            map's policy, robot radius and zones.

        Returns
        -------
        MapUpdate
            What changed and what the repair cost.

        Raises
        ------
        MapError
            The new map's shape differs from the old one's.
        ParameterError, MemoryLimitError
            As for the constructor.
        """
        t0 = time.perf_counter()
        old = self._prepared
        if isinstance(grid, NavigationMap):
            shape = grid.grid.shape
        elif isinstance(grid, OccupancyGrid):
            shape = grid.shape
        else:
            shape = np.asarray(grid).shape
        if tuple(shape) != old.world.grid.shape:
            raise MapError(
                f"update_map needs a map of the planner's shape {old.world.grid.shape} (H, W), "
                f"got {tuple(shape)}; build a new GridPlanner for another map"
            )
        new_grid = grid
        if self._nav is not None and not isinstance(grid, NavigationMap):
            occ = (
                grid
                if isinstance(grid, OccupancyGrid)
                else replace(old.world.grid, occupied=np.asarray(grid, dtype=bool), unknown=None)
            )
            new_grid = NavigationMap.build(occ, self._nav.params,
                                           robot_radius_m=self._nav.robot_radius_m,
                                           zones=self._nav.zones)  # fmt: skip
        world = world_of(new_grid, **self._world_args)  # type: ignore[arg-type]
        new = prepare(world, **self._prepare_args)  # type: ignore[arg-type]
        changed = changed_cells(old, new)
        landmark_s = 0.0
        if old.lm_to.shape[0] and changed.shape[0]:
            new, landmark_s = new.with_landmarks(self._landmarks)
        elif old.lm_to.shape[0]:
            new = replace(new, kernel=old.kernel, lm_to=old.lm_to, lm_from=old.lm_from)
        if old.jump_table.shape[0] and new.kernel == "jps":
            if changed.shape[0]:
                new, self.jump_table_s = new.with_jump_table()
            else:
                new = replace(new, jump_table=old.jump_table)
        t1 = time.perf_counter()
        fate: FieldFate = "none"
        cleared = settled = 0
        if self._field is not None:
            fate, cleared, settled = repair_field(old, new, changed, self._field)
        t2 = time.perf_counter()
        self._prepared = new
        if isinstance(new_grid, NavigationMap):
            self._nav = new_grid
        self.landmark_s = landmark_s or self.landmark_s
        return MapUpdate(cells_changed=int(changed.shape[0]), field=fate, cells_cleared=cleared,
                         cells_settled=settled, map_ms=(t1 - t0) * 1e3 - landmark_s * 1e3,
                         repair_ms=(t2 - t1) * 1e3, landmark_s=landmark_s)  # fmt: skip

    def mark_cells(
        self, *, blocked: ArrayLike | None = None, free: ArrayLike | None = None
    ) -> MapUpdate:
        """Mark cells occupied or free and plan on the result (see :meth:`update_map`).

        Parameters
        ----------
        blocked, free : (N, 2) int array-like of ``[x, y]``, optional
            Cells to make occupied, and cells to make free (known and unoccupied);
            a cell in both ends up free.

        Returns
        -------
        MapUpdate
            As :meth:`update_map`'s.

        Raises
        ------
        ParameterError
            A cell list is not (N, 2) integers.
        OutOfBoundsError
            A cell lies outside the map.
        """
        grid = self._prepared.world.grid
        occupied = np.array(grid.occupied)
        unknown = np.array(grid.unknown)
        for name, cells, value in (("blocked", blocked, True), ("free", free, False)):
            if cells is None:
                continue
            xy = _cells_of(name, cells, grid)
            occupied[xy[:, 1], xy[:, 0]] = value
            if not value:
                unknown[xy[:, 1], xy[:, 0]] = False
        return self.update_map(replace(grid, occupied=occupied, unknown=unknown))

    def path_cost(self, path_cells: ArrayLike) -> float:
        """What a path of cells costs on this planner's map and cost model; +inf if illegal.

        The cost the planner's own results report: each step its length (1 or
        √2) × the multiplier of the cell it enters (the penalty's; 1 for uniform
        costs, the priority penalty and the tie-break, whose second cost breaks
        ties only). A path is illegal when a cell is not passable (blocked, below
        the floor, outside the map), a step is not one move of the planner's
        neighbourhood, or a diagonal step passes a cell it may not (no corner
        cutting); it then costs +inf, so a replan can tell a path that has
        become invalid (:class:`~clearnav.planning.replan.PathKeeper`).

        Parameters
        ----------
        path_cells : (N, 2) int array-like
            ``[x, y]`` cells, start first (N >= 1; one cell costs 0).

        Returns
        -------
        float
            The cost, or +inf.

        Raises
        ------
        ParameterError
            ``path_cells`` is not (N, 2) integers, or empty.

        Examples
        --------
        >>> planner = GridPlanner(np.zeros((3, 3), dtype=bool), "astar")
        >>> round(planner.path_cost([[0, 0], [1, 1], [2, 1]]), 4), planner.path_cost([[0, 0], [2, 0]])
        (2.4142, inf)
        """
        p = self._prepared
        arr = np.asarray(path_cells)
        if (arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] == 0
                or not np.issubdtype(arr.dtype, np.integer)):  # fmt: skip
            raise ParameterError(
                f"path_cells must be (N, 2) integer cells [x, y] with N >= 1, got shape "
                f"{arr.shape} of {arr.dtype}"
            )
        xy = arr.astype(np.int64)
        width, height = p.size
        inside = (xy[:, 0] >= 0) & (xy[:, 0] < width) & (xy[:, 1] >= 0) & (xy[:, 1] < height)
        if not inside.all():
            return math.inf
        width_p = width + 2
        cells = (xy[:, 1] + 1) * width_p + (xy[:, 0] + 1)
        if not p.passable[cells].all():
            return math.inf
        if cells.shape[0] == 1:
            return 0.0
        step = np.diff(xy, axis=0)
        if np.abs(step).max() > 1:
            return math.inf
        # Each move of the neighbourhood by its (dx + 1) * 3 + (dy + 1); -1 for none.
        move_of = np.full(9, -1, dtype=np.int64)
        move_of[(p.nb.move_dx + 1) * 3 + (p.nb.move_dy + 1)] = np.arange(p.nb.move_dx.shape[0])
        k = move_of[(step[:, 0] + 1) * 3 + (step[:, 1] + 1)]
        if (k < 0).any():
            return math.inf
        frm = cells[:-1]
        ca, cb = p.nb.corner_a[k], p.nb.corner_b[k]
        guarded = ca != 0
        if guarded.any() and not (p.passable[frm[guarded] + ca[guarded]].all()
                                  and p.passable[frm[guarded] + cb[guarded]].all()):  # fmt: skip
            return math.inf
        mult = p.step_mult[cells[1:]] if p.step_mult.shape[0] else 1.0
        return float(np.sum(p.nb.step_len[k] * mult))

    def plan(
        self,
        start: tuple[int, int],
        goal: tuple[int, int],
        *,
        max_expansions: int | None = None,
        progress: ProgressCallback | None = None,
        cancel: CancelEvent | None = None,
    ) -> PlanResult:
        """One query; raises the same typed errors as the one-shot functions.

        The planner reuses its search arrays between queries: use one planner per
        thread.

        Parameters
        ----------
        start, goal : (int, int)
            Cells ``(x, y)`` = (column, row).
        max_expansions : int, optional
            Stop with ``PlanStatus.EXPANSION_LIMIT`` after this many expansions
            (> 0); None (the default) for no limit.
        progress : callable, optional
            ``progress(expansions, 0)``, called about every 0.1 s while the search
            runs, from a helper thread, and once at the end (0: the total is not
            known in advance).
        cancel : threading.Event or any object with ``is_set()``, optional
            Set from another thread to stop the search: a helper thread looks
            at it every 0.01 s and the kernel within 4096 expansions
            (``PROGRESS_EVERY``) of that, so a search shorter than that always
            finishes. Already set before the call, the search stops at its
            first check.

        Returns
        -------
        PlanResult
            As the one-shot function's, with ``time_ms`` counting this query
            alone (:attr:`prep_ms` holds the preparation). No path, the
            expansion limit and ``PlanStatus.CANCELLED`` (no path, the
            expansions done so far) are statuses, not errors.

        Raises
        ------
        ParameterError
            ``start`` or ``goal`` is not an ``(x, y)`` pair of integers, or
            ``max_expansions`` is not a positive integer.
        OutOfBoundsError
            ``start`` or ``goal`` lies outside the map.
        CellBlockedError
            ``start`` or ``goal`` is blocked (occupied, or unknown where unknown
            cells are obstacles).
        InsufficientClearanceError
            ``start`` or ``goal`` is below the clearance floor.
        """
        p = self._prepared
        if self._jump_table and p.kernel == "jps" and p.jump_table.shape[0] == 0:
            self._queries += 1
            if self._queries >= 2:  # a planner that serves many queries: JPS+
                self._prepared, self.jump_table_s = p.with_jump_table()
        return self._prepared.run(start, goal, max_expansions, 0.0, self._workspace, progress,
                                  cancel, self._field)  # fmt: skip


def _cells_of(name: str, cells: ArrayLike, grid: OccupancyGrid) -> NDArray[np.int64]:
    """``cells`` as an (N, 2) int64 array of in-map ``[x, y]``, or a typed error naming it."""
    arr = np.asarray(cells)
    if arr.size == 0:
        return np.empty((0, 2), np.int64)
    if arr.ndim == 1 and arr.shape[0] == 2:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 2 or not np.issubdtype(arr.dtype, np.integer):
        raise ParameterError(
            f"{name} must be (N, 2) integer cells [x, y], got shape {arr.shape} of {arr.dtype}"
        )
    out = arr.astype(np.int64)
    bad = (out[:, 0] < 0) | (out[:, 0] >= grid.width) | (out[:, 1] < 0) | (out[:, 1] >= grid.height)
    if np.any(bad):
        x, y = out[int(np.argmax(bad))]
        raise OutOfBoundsError(
            f"{name} cell ({x}, {y}) lies outside the {grid.width}x{grid.height} map"
        )
    return out


def _refuse(info: PlannerInfo, **given: object) -> None:
    bad = [k for k, v in given.items() if v is not None and v is not False]
    if bad:
        raise ParameterError(
            f"planner {info.name!r} takes no {', '.join(bad)} (the clearance penalty belongs "
            "to clearance-astar, heuristics to astar and gbfs)"
        )


def plan(
    nav: NavigationMap,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    search: SearchParams | None = None,
    penalty: PenaltyParams | None = None,
    progress: ProgressCallback | None = None,
    cancel: CancelEvent | None = None,
) -> PlanResult:
    """One query on a navigation map, any planner, from the parameter objects.

    ``search.compat == "seed"`` runs the paper's planner on the map's grid with
    the map's floor (the navigation map should then use the seed policy:
    Manhattan, unknown free, open border).

    Parameters
    ----------
    nav : NavigationMap
        The world and the robot's floor.
    start, goal : (int, int)
        Cells ``(x, y)`` = (column, row).
    search : SearchParams, optional
        The planner, neighbourhood, heuristic, budget and ``compat``; default
        :class:`~clearnav.planning.SearchParams` (Clearance A*, 8 neighbours, no
        corner cutting, no budget).
    penalty : PenaltyParams, optional
        λ and the penalty mode, for the planners that take them (default λ = 8,
        ``"path"``); ignored by the others. The seed planner uses only λ.
    progress : callable, optional
        As for :meth:`GridPlanner.plan` (the seed planner reports once, at the end).
    cancel : threading.Event or any object with ``is_set()``, optional
        As for :meth:`GridPlanner.plan`: set, it stops the search with status
        cancelled. The seed planner cannot be stopped: it runs to its end.

    Returns
    -------
    PlanResult
        The path, its figures and the status; ``time_ms`` includes the planner's
        preparation. No path, the expansion limit and cancelled are statuses,
        not errors.

    Raises
    ------
    ParameterError
        ``compat="seed"`` with a planner other than astar or clearance-astar, an
        inadmissible heuristic for A*, heuristic ``zero`` for greedy best-first,
        or ``start`` or ``goal`` not an ``(x, y)`` pair of integers.
    OutOfBoundsError
        ``start`` or ``goal`` lies outside the map.
    CellBlockedError
        ``start`` or ``goal`` is blocked (occupied, or unknown where unknown
        cells are obstacles).
    InsufficientClearanceError
        ``start`` or ``goal`` is below the clearance floor.
    MapError
        The map is too large for the kernels' int32 indices.
    MemoryLimitError
        The search arrays would need more memory than the limit
        (:mod:`clearnav.memory`).
    """
    s = SearchParams() if search is None else search
    p = PenaltyParams() if penalty is None else penalty
    if s.compat == "seed":
        from clearnav.planning.seed import seed_clearance_astar

        if s.planner not in ("astar", "clearance-astar"):
            raise ParameterError("compat='seed' reproduces astar and clearance-astar only")
        result = seed_clearance_astar(
            nav.grid,
            start,
            goal,
            weight=p.weight if s.planner == "clearance-astar" else 0.0,
            min_clearance=nav.min_clearance_cells,
            clearance=nav.clearance,
            max_expansions=s.max_expansions,
        )
        if progress is not None:
            progress(result.expansions, 0)
        return result
    planner = GridPlanner.from_params(nav, s, p)
    return planner.plan(start, goal, max_expansions=s.max_expansions, progress=progress,
                        cancel=cancel)  # fmt: skip
