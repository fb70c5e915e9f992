"""The grid planners: one public function per search strategy.

All five share one cost model (straight step 1 cell, diagonal √2) and one
request vocabulary:

- ``grid``: a :class:`~clearnav.grid.NavigationMap` (the world as the robot sees
  it: blocked mask, clearance maps and the robot's clearance floor, shared with
  the simulator), an :class:`~clearnav.grid.OccupancyGrid`, or a (H, W) bool array
  with True = blocked (taken as a 1 m/cell grid);
- ``start``, ``goal``: cells ``(x, y)`` = (column, row);
- ``connectivity``: 4 or 8; with 8, ``corner_cutting=False`` (default) refuses a
  diagonal step when either orthogonal cell beside it is blocked, the MovingAI
  and paper convention. With a robot-radius floor the cells beside a diagonal are
  always checked, so no step cuts into the robot's clearance band;
- ``min_clearance`` (d_min, cells): a floor on the centre clearance, for plain
  grids; a NavigationMap carries its own floor instead;
- ``unknown``: ``"obstacle"`` (default, safe) or ``"free"`` (the paper);
- ``max_expansions``: a search budget; running out is a status, not an error.

Bad requests raise (:mod:`clearnav.errors`); search outcomes come back in the
:class:`~clearnav.planning.PlanResult` status.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav import _validate
from clearnav._memory import (
    PASSABLE_BYTES_PER_CELL,
    MemoryEstimate,
    check_memory,
    search_bytes_per_cell,
)
from clearnav._progress import ProgressCallback
from clearnav.errors import ParameterError
from clearnav.grid.clearance import ClearanceMap, Metric, clearance_map
from clearnav.grid.components import label_components
from clearnav.grid.medial import medial_axis
from clearnav.grid.navmap import ClearanceParams, NavigationMap
from clearnav.grid.occupancy import UNKNOWN_POLICIES, OccupancyGrid, UnknownPolicy
from clearnav.planning import _kernels
from clearnav.planning._prepare import (
    SQRT2,
    Neighbourhood,
    as_cell,
    as_grid,
    check_budget,
    check_connectivity,
    check_endpoint,
    flat,
    interior,
    make_result,
    neighbourhood,
    padded_full,
)
from clearnav.planning.heuristics import (
    Connectivity,
    HeuristicName,
    default_heuristic,
    heuristic_code,
    is_admissible,
)
from clearnav.planning.params import (
    JUMP_POINTS,
    TIE_BREAKS,
    JumpPoints,
    PenaltyMode,
    PenaltyParams,
    SearchParams,
    TieBreak,
)
from clearnav.planning.result import PlanResult

__all__ = [
    "GridInput",
    "astar",
    "band_multiplier",
    "bfs",
    "centre_multiplier",
    "clearance_astar",
    "dijkstra",
    "greedy_best_first",
    "inflation_cost",
    "voronoi_field",
    "warm_up",
]

GridInput = NavigationMap | OccupancyGrid | ArrayLike

_EMPTY = np.empty(0, dtype=np.float64)
_NO_TABLE = np.empty((0, 8), dtype=np.int16)

Kernel = Literal["monotone", "best_first", "bfs", "jps", "tie_break"]


@dataclass(frozen=True, eq=False)
class World:
    """The map side of a search: blocked cells, distances and the floor (private).

    ``passable`` is the padded flat uint8 mask the kernels read (1 = passable,
    the ring 0), built once; :func:`interior` gives its (H, W) bool inside.
    """

    grid: OccupancyGrid
    blocked: NDArray[np.bool_]
    passable: NDArray[np.uint8]
    penalty_clearance: ClearanceMap | None
    floor_distance: NDArray[np.float64] | None
    min_clearance: float
    floor_label: str
    guard_corners: bool
    clearance_ms: float
    robot_radius_m: float = 0.0
    navigation_map: NavigationMap | None = None


def world_of(
    grid_in: GridInput,
    *,
    unknown: UnknownPolicy | None = None,
    min_clearance: float | None = None,
    clearance: ClearanceMap | None = None,
    metric: Metric | None = None,
    border_is_obstacle: bool | None = None,
    needs_clearance: bool = False,
) -> World:
    """Normalise the map argument of a planner (see the module docstring)."""
    if isinstance(grid_in, NavigationMap):
        nav = grid_in
        given = {"min_clearance": min_clearance, "clearance": clearance, "metric": metric,
                 "border_is_obstacle": border_is_obstacle}  # fmt: skip
        clash = [k for k, v in given.items() if v is not None]
        if clash:
            raise ParameterError(
                f"{', '.join(clash)} cannot be combined with a NavigationMap, which carries "
                "its own clearance policy and floor; build the NavigationMap with them"
            )
        if unknown is not None and unknown != nav.params.unknown:
            raise ParameterError(
                f"unknown={unknown!r} differs from the NavigationMap's policy "
                f"{nav.params.unknown!r}"
            )
        as_grid(nav.grid)  # the index-range check
        if nav.floor_to == "edges":
            label = (
                f"clearance to the nearest obstacle edge, less than the robot radius "
                f"{nav.robot_radius_m:g} m + safety margin {nav.params.safety_margin_m:g} m"
            )
        else:
            label = "clearance, less than d_min"
        check_memory(_passable_estimate(nav.grid))
        passable = padded_full(nav.grid.shape, 0, np.uint8)
        nav.passable_into(interior(passable, nav.grid.shape).view(np.bool_))
        return World(
            grid=nav.grid,
            blocked=nav.blocked,
            passable=passable,
            penalty_clearance=nav.clearance,
            floor_distance=nav.floor_distance,
            min_clearance=nav.min_clearance_cells,
            floor_label=label,
            guard_corners=nav.floor_to == "edges" and nav.min_clearance_cells > 0.0,
            clearance_ms=nav.build_ms,
            robot_radius_m=nav.robot_radius_m,
            navigation_map=nav,
        )
    grid = as_grid(grid_in)
    policy: UnknownPolicy = ClearanceParams.unknown if unknown is None else unknown
    _validate.choice("unknown", policy, UNKNOWN_POLICIES)
    d_min = 0.0 if min_clearance is None else _validate.non_negative("min_clearance",
                                                                      min_clearance)  # fmt: skip
    clearance_ms = 0.0
    if clearance is not None:
        if not isinstance(clearance, ClearanceMap) or clearance.shape != grid.shape:
            shape = getattr(getattr(clearance, "distance_cells", None), "shape", None)
            raise ParameterError(
                f"clearance must be a ClearanceMap of the grid's shape {grid.shape}, got {shape}"
            )
    elif needs_clearance or d_min > 0.0:
        t0 = time.perf_counter()
        border = policy == "obstacle" if border_is_obstacle is None else border_is_obstacle
        clearance = clearance_map(grid, metric=metric or ClearanceParams.metric, unknown=policy,
                                  border_is_obstacle=border)  # fmt: skip
        clearance_ms = (time.perf_counter() - t0) * 1e3
    check_memory(_passable_estimate(grid, plain_grid=True))
    blocked = grid.blocked(policy)
    passable = padded_full(grid.shape, 0, np.uint8)
    free = interior(passable, grid.shape).view(np.bool_)
    np.logical_not(blocked, out=free)
    if clearance is not None and d_min > 0.0:
        free &= clearance.distance_cells >= d_min
    return World(
        grid=grid,
        blocked=blocked,
        passable=passable,
        penalty_clearance=clearance,
        floor_distance=None if clearance is None else clearance.distance_cells,
        min_clearance=d_min,
        floor_label="clearance, less than d_min",
        guard_corners=False,
        clearance_ms=clearance_ms,
    )


def _passable_estimate(grid: OccupancyGrid, *, plain_grid: bool = False) -> MemoryEstimate:
    """The padded mask, plus the blocked mask a plain grid's planner builds (1 B/cell)."""
    n = grid.height * grid.width
    per_cell = PASSABLE_BYTES_PER_CELL + (1 if plain_grid else 0)
    return MemoryEstimate(f"the passable mask of a {grid.width}x{grid.height} grid", n,
                          per_cell * n)  # fmt: skip


class _Workspace:
    """The per-query search arrays of a padded grid of ``n`` cells (see ``_Prepared.run``).

    Each array is allocated when a kernel first asks for it: A* on the radix heap
    never needs ``pos``, the best-first kernel never needs ``closed``, BFS no ``g``.
    """

    def __init__(self, n: int) -> None:
        self.n = n
        # True when every ``pos`` entry is UNSEEN (jump point search resets what it
        # touched); the other kernels fill it themselves and leave it dirty.
        self.pos_clean = False

    @cached_property
    def g(self) -> NDArray[np.float64]:
        return np.empty(self.n, dtype=np.float64)

    @cached_property
    def parent(self) -> NDArray[np.int32]:
        return np.empty(self.n, dtype=np.int32)

    @cached_property
    def pos(self) -> NDArray[np.int32]:
        return np.empty(self.n, dtype=np.int32)

    @cached_property
    def closed(self) -> NDArray[np.uint8]:
        return np.empty(self.n, dtype=np.uint8)

    @cached_property
    def length_pair(self) -> NDArray[np.int64]:
        """The tie-breaking search's exact lengths (packed pairs, see ``_kernels.pair_length``)."""
        return np.empty(self.n, dtype=np.int64)

    @cached_property
    def tie_cost(self) -> NDArray[np.float64]:
        return np.empty(self.n, dtype=np.float64)


class GoalField:
    """The exact cost-to-go of a planner's last goal, kept for replanning to it.

    Set up empty; a query to a new goal only remembers the goal, a second query
    to it computes ``dist`` (float64 per padded cell, +inf where the goal cannot be
    reached), later ones walk down it. One goal at a time, so its memory is
    bounded by 12 bytes per cell (the field and its shortest-path tree, which lets
    :meth:`GridPlanner.update_map` repair it when cells change).
    """

    def __init__(self) -> None:
        self.goal = -1
        self.dist: NDArray[np.float64] | None = None
        # Each cell's next cell on its optimal path (-1: none), for repairs.
        self.succ: NDArray[np.int32] | None = None

    def reset(self, goal: int) -> None:
        """Forget the field; ``goal`` is the one asked for now."""
        self.goal = goal
        self.dist = None
        self.succ = None


FieldFate = Literal["none", "kept", "repaired", "recomputed", "dropped"]
# A repair that would clear more than this share of the passable cells recomputes
# the field instead: a cleared cell costs 5x (A*) to 10x (Clearance A*) a cell of
# a fresh backward Dijkstra (benchmarks/bench_replan.py, 2048²: 1.7 and 4 µs
# against 0.33-0.37 µs), so the break-even lies near a tenth of the map.
REPAIR_MAX_CLEARED = 0.1


@dataclass(frozen=True)
class MapUpdate:
    """What :meth:`GridPlanner.update_map` did.

    Attributes
    ----------
    cells_changed : int
        Cells whose passability or step cost changed (after the clearance floor
        and the penalty: one new obstacle changes the cells around it too).
    field : {"none", "kept", "repaired", "recomputed", "dropped"}
        The cached cost-to-go of the last goal: there was none, nothing it
        depends on changed, it was repaired in place (exact for the new map),
        recomputed (the change reached more than :data:`REPAIR_MAX_CLEARED` of
        the map, where a fresh field is cheaper), or dropped because its goal is
        no longer passable.
    cells_cleared, cells_settled : int
        The repair's work: cells whose cost-to-go was cleared because their path
        ran through a dearer move, and cells settled again (both phases).
    map_ms : float
        Rebuilding the map side (clearance maps, floor, penalty arrays), ms.
    repair_ms : float
        Repairing the field, ms.
    landmark_s : float
        Recomputing the landmarks (0 without them, or when no cost changed), s.
    """

    cells_changed: int
    field: FieldFate
    cells_cleared: int
    cells_settled: int
    map_ms: float
    repair_ms: float
    landmark_s: float


def changed_cells(old: _Prepared, new: _Prepared) -> NDArray[np.int64]:
    """Padded flat indices of the cells whose passability or multiplier differs."""
    diff = old.passable != new.passable
    if old.step_mult.shape[0] or new.step_mult.shape[0]:
        n = new.passable.shape[0]
        a = old.step_mult if old.step_mult.shape[0] else np.ones(n)
        b = new.step_mult if new.step_mult.shape[0] else np.ones(n)
        diff |= a != b
    if old.tie_weight.shape[0] and new.tie_weight.shape[0]:
        diff |= old.tie_weight != new.tie_weight
    return np.flatnonzero(diff)


def repair_field(
    old: _Prepared, new: _Prepared, changed: NDArray[np.int64], field: GoalField
) -> tuple[FieldFate, int, int]:
    """Bring ``field`` (computed on ``old``) up to ``new``'s costs: (fate, cleared, settled)."""
    if field.dist is None or field.succ is None:
        return "none", 0, 0
    if changed.shape[0] == 0:
        return "kept", 0, 0
    if new.passable[field.goal] == 0:
        field.reset(-1)
        return "dropped", 0, 0
    if new.kernel == "tie_break":
        # The lexicographic field has no repair kernel: compute it afresh.
        field.dist.fill(math.inf)
        field.succ.fill(-1)
        return "recomputed", 0, new.fill_field(field.goal, field.dist, field.succ)[1]
    n = new.passable.shape[0]
    if old.step_mult.shape[0] or new.step_mult.shape[0]:
        a = old.step_mult if old.step_mult.shape[0] else np.ones(n)
        b = new.step_mult if new.step_mult.shape[0] else np.ones(n)
        mid_mult = np.maximum(a, b)
        new_mult = b
    else:
        mid_mult = new_mult = _EMPTY
    nb = new.nb
    passable_cells = int(np.count_nonzero(new.passable))
    cleared, settled = _kernels.repair_cost_to_go(
        passable_mid=old.passable & new.passable, mult_mid=mid_mult,
        passable_new=new.passable, mult_new=new_mult, changed=changed.astype(np.int32),
        offsets=nb.offsets, step_len=nb.step_len, corner_a=nb.corner_a,
        corner_b=nb.corner_b, dist=field.dist, succ=field.succ,
        max_cleared=max(1, int(REPAIR_MAX_CLEARED * passable_cells)),
    )  # fmt: skip
    if cleared >= 0:
        return "repaired", int(cleared), int(settled)
    field.dist.fill(math.inf)
    field.succ.fill(-1)
    return "recomputed", 0, new.fill_field(field.goal, field.dist, field.succ)[1]


@dataclass(frozen=True, eq=False)
class _Prepared:
    """Everything a search needs that depends on the map and options, not the query."""

    world: World
    planner: str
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
    # Landmarks' exact costs to and from every padded cell, (K, N); K = 0 for none.
    lm_to: NDArray[np.float64] = field(default_factory=lambda: np.empty((0, 0)))
    lm_from: NDArray[np.float64] = field(default_factory=lambda: np.empty((0, 0)))
    # JPS+'s jump distances, (N, 8) int16 (int32 on maps over 32 766 cells a side);
    # no rows: the jumps scan the grid.
    jump_table: NDArray[np.integer] = field(default_factory=lambda: _NO_TABLE)
    # The tie-breaking search's weight 1/(d + 1) per padded cell, and the smallest
    # one on a passable cell (the scale of its tie heuristic); empty otherwise.
    tie_weight: NDArray[np.float64] = field(default_factory=lambda: _EMPTY)
    tie_h_scale: float = 0.0

    def with_jump_table(self) -> tuple[_Prepared, float]:
        """A copy whose jump point search reads precomputed jump distances (JPS+), and the seconds.

        16 bytes per cell (32 on maps wider or taller than 32 766 cells), one pass
        over the map per direction; the same jump points, so the same paths.
        """
        t0 = time.perf_counter()
        n = self.passable.shape[0]
        g = self.world.grid
        dtype = np.int16 if max(g.width, g.height) < 32_766 else np.int32
        size = np.dtype(dtype).itemsize
        check_memory(MemoryEstimate(f"the jump distances of a {g.width}x{g.height} map", n,
                                    8 * size * n))  # fmt: skip
        table = np.empty((n, 8), dtype=dtype)
        _kernels.jump_table(self.passable, g.width + 2, table)
        return replace(self, jump_table=table), time.perf_counter() - t0

    @cached_property
    def size(self) -> tuple[int, int]:
        """(width, height) of the map, cells."""
        return self.world.grid.width, self.world.grid.height

    @cached_property
    def passable_cells(self) -> int:
        """How many cells the search may enter."""
        return int(np.count_nonzero(self.passable))

    def landmarks_apply(self) -> bool:
        """Whether landmarks can sharpen this configuration's heuristic (optimal best-first)."""
        return self.kernel == "best_first" and self.optimal and self.g_weight == 1.0

    def with_landmarks(self, count: int) -> tuple[_Prepared, float]:
        """A copy with ``count`` landmarks placed farthest-first, and the seconds it took.

        Each landmark costs one forward and one backward Dijkstra over the map and
        16 bytes per cell. The first is the cell farthest from a cell of the largest
        4-connected region of passable cells (a SLAM map's first free cell can be a
        speck of known space no query ever reaches), each next the cell farthest
        from all chosen, by cost from them.
        """
        t0 = time.perf_counter()
        n = self.passable.shape[0]
        check_memory(MemoryEstimate(f"{count} landmarks on a {self.world.grid.width}x"
                                    f"{self.world.grid.height} map", n, 16 * count * n))  # fmt: skip
        shape = self.world.grid.shape
        labels, regions = label_components(interior(self.passable, shape).view(np.bool_))
        if regions == 0 or count == 0:
            return replace(self, lm_to=np.empty((0, n)), lm_from=np.empty((0, n))), 0.0
        lm_to = np.full((count, n), math.inf)
        lm_from = np.full((count, n), math.inf)
        counter = np.zeros(2, dtype=np.int64)
        nb = self.nb
        no_tree = np.empty(0, np.int32)

        def field_from(source: int, forward: bool, out: NDArray[np.float64]) -> None:
            _kernels.cost_to_go(passable=self.passable, step_mult=self.step_mult, goal=source,
                                offsets=nb.offsets, step_len=nb.step_len,
                                corner_a=nb.corner_a, corner_b=nb.corner_b, dist=out,
                                counter=counter, succ=no_tree, forward=forward)  # fmt: skip

        sizes = np.bincount(labels.ravel())
        sizes[0] = 0
        y, x = np.argwhere(labels == int(np.argmax(sizes)))[0]
        probe = np.full(n, math.inf)
        field_from(int((y + 1) * (shape[1] + 2) + x + 1), True, probe)
        nearest = np.full(n, math.inf)  # cost from the nearest chosen landmark
        source = int(np.argmax(np.where(np.isfinite(probe), probe, -1.0)))
        for i in range(count):
            field_from(source, True, lm_from[i])
            field_from(source, False, lm_to[i])
            np.minimum(nearest, lm_from[i], out=nearest)
            source = int(np.argmax(np.where(np.isfinite(nearest), nearest, -1.0)))
        return replace(self, lm_to=lm_to, lm_from=lm_from), time.perf_counter() - t0

    def run(
        self,
        start: object,
        goal: object,
        max_expansions: int | None,
        extra_ms: float,
        workspace: _Workspace | None = None,
        progress: ProgressCallback | None = None,
        cancel: CancelEvent | None = None,
        field: GoalField | None = None,
    ) -> PlanResult:
        """One query; ``extra_ms`` (the preparation, for one-shot calls) is added to time_ms.

        ``field`` (a planner's :class:`GoalField`) reuses the exact cost-to-go of a
        goal asked for again: the second query to the same goal computes it once
        (a backward Dijkstra over the map), every later one walks down it in
        O(path length); on an optimal cost model, and with ``max_expansions`` only
        when the map's passable cells fit within it.

        ``workspace`` lends the search arrays (reused between a planner's queries, so
        their pages are not faulted in again); without one they are allocated here.
        ``progress(expansions, 0)`` is called from a helper thread while the search
        runs (0: no total known in advance) and once more at the end. ``cancel``
        set (before or during the search) stops it within ``PROGRESS_EVERY``
        expansions of the watcher seeing it, with status cancelled.
        """
        w = self.world
        budget = check_budget(max_expansions)
        s = as_cell("start", start)
        t = as_cell("goal", goal)
        width, height = self.size
        width_p = width + 2
        s_flat, t_flat = flat(s, width_p), flat(t, width_p)
        for name, cell, cell_flat in (("start", s, s_flat), ("goal", t, t_flat)):
            # A passable cell inside the map is a good endpoint; any other gets its error.
            if not (0 <= cell[0] < width and 0 <= cell[1] < height and self.passable[cell_flat]):
                check_endpoint(name, cell, w.grid, w.blocked, w.floor_distance,
                               w.min_clearance, w.floor_label, w.navigation_map)  # fmt: skip
        started = time.perf_counter()
        ws = workspace if workspace is not None else _Workspace(self.passable.shape[0])
        # [0]: expansions so far, written by the kernel; [1]: 1 asks it to stop.
        counter = np.zeros(2, dtype=np.int64)
        use_field = (field is not None and self.optimal and self.prio_add.shape[0] == 0
                     and self.kernel != "bfs")  # fmt: skip
        if use_field and field is not None and field.goal != t_flat:
            field.reset(t_flat)
            use_field = False
        if use_field and max_expansions is not None:
            # Building the field settles every reachable cell: a budget that covers
            # them all lets the query use it (a search within the budget could not
            # settle more), a smaller one keeps its meaning: a search of that size.
            use_field = self.passable_cells <= budget
        search = self._follow if use_field else self._search
        if progress is None and cancel is None:
            status, expansions, cost = search(ws, s_flat, t_flat, budget, counter, field)
        else:
            with _Watcher(counter, progress, cancel):
                status, expansions, cost = search(ws, s_flat, t_flat, budget, counter, field)
            if progress is not None:
                progress(expansions, 0)
        result = make_result(
            grid=w.grid,
            planner=self.planner,
            status_code=status,
            expansions=expansions,
            parent=ws.parent,
            goal_flat=t_flat,
            width_p=width_p,
            cost=cost,
            started=started,
            clearance_ms=w.clearance_ms,
            optimal=self.optimal,
            extra_ms=extra_ms,
        )
        if self.kernel == "bfs" and result.found:
            # BFS has no cost of its own: report the geometric length, as for the others.
            return replace(result, cost=result.length_cells)
        return result

    def fill_field(
        self,
        goal: int,
        dist: NDArray[np.float64],
        succ: NDArray[np.int32],
        counter: NDArray[np.int64] | None = None,
    ) -> tuple[int, int]:
        """Compute ``goal``'s exact cost-to-go into ``dist`` (+inf filled) and ``succ``.

        The tie-breaking configuration's field follows its lexicographic cost, so
        walking it gives the path a search would. Returns (status, cells settled).
        """
        nb = self.nb
        c = np.zeros(2, dtype=np.int64) if counter is None else counter
        if self.kernel == "tie_break":
            status = _kernels.tie_break_cost_to_go(
                self.passable, self.tie_weight, goal, nb.offsets, nb.step_len, nb.corner_a,
                nb.corner_b, dist, c, succ,
            )  # fmt: skip
        else:
            status = _kernels.cost_to_go(
                passable=self.passable, step_mult=self.step_mult, goal=goal, offsets=nb.offsets,
                step_len=nb.step_len, corner_a=nb.corner_a, corner_b=nb.corner_b, dist=dist,
                counter=c, succ=succ,
            )  # fmt: skip
        return status, int(c[0])

    def _follow(
        self,
        ws: _Workspace,
        s_flat: int,
        t_flat: int,
        budget: int,
        counter: NDArray[np.int64],
        field: GoalField | None,
    ) -> tuple[int, int, float]:
        """The query from the goal's cost-to-go field, computing the field first if need be.

        ``expansions`` is the cells settled when the field was computed in this
        query, else the steps walked.
        """
        if field is None:  # run() calls it with a field only
            return self._search(ws, s_flat, t_flat, budget, counter)
        settled = 0
        if field.dist is None:
            n = self.passable.shape[0]
            check_memory(MemoryEstimate(f"the cost-to-go field of a {self.world.grid.width}x"
                                        f"{self.world.grid.height} map", n, 12 * n))  # fmt: skip
            dist = np.full(n, math.inf)
            succ = np.full(n, -1, np.int32)
            status, settled = self.fill_field(t_flat, dist, succ, counter)
            if status != _kernels.STATUS_FOUND:
                return status, settled, math.inf
            field.dist = dist
            field.succ = succ
        cost = float(field.dist[s_flat])
        if field.succ is None or not math.isfinite(cost):
            return _kernels.STATUS_NO_PATH, settled, math.inf
        status, steps = _kernels.follow_tree(field.succ, s_flat, t_flat, ws.parent)
        return status, settled or steps, cost if status == _kernels.STATUS_FOUND else math.inf

    def _search(
        self,
        ws: _Workspace,
        s_flat: int,
        t_flat: int,
        budget: int,
        counter: NDArray[np.int64],
        field: GoalField | None = None,
    ) -> tuple[int, int, float]:
        """Run the kernel of this configuration: (status code, expansions, cost)."""
        width_p = self.world.grid.width + 2
        nb = self.nb
        if self.kernel == "bfs":
            ws.pos_clean = False
            ws.pos.fill(_kernels.UNSEEN)
            status, expansions = _kernels.breadth_first_search(
                passable=self.passable, start=s_flat, goal=t_flat, offsets=nb.offsets,
                corner_a=nb.corner_a, corner_b=nb.corner_b, max_expansions=budget,
                parent=ws.parent, pos=ws.pos, counter=counter,
            )  # fmt: skip
            return status, expansions, 0.0
        if self.kernel == "monotone":
            ws.g.fill(math.inf)
            ws.closed.fill(0)
            status, expansions = _kernels.monotone_search(
                passable=self.passable, width_p=width_p, start=s_flat, goal=t_flat,
                offsets=nb.offsets, move_dx=nb.move_dx, move_dy=nb.move_dy,
                step_len=nb.step_len, corner_a=nb.corner_a, corner_b=nb.corner_b,
                h_kind=self.h_code, max_expansions=budget, g=ws.g, parent=ws.parent,
                closed=ws.closed, counter=counter,
            )  # fmt: skip
            return status, expansions, float(ws.g[t_flat])
        if self.kernel == "jps":
            if not ws.pos_clean:
                ws.pos.fill(_kernels.UNSEEN)
            # Positional: numba resolves keyword arguments in Python, per call.
            status, expansions = _kernels.jump_point_search(
                self.passable, width_p, s_flat, t_flat, self.h_code, budget, ws.g, ws.parent,
                ws.pos, counter, self.jump_table,
            )  # fmt: skip
            cost = float(ws.g[t_flat]) if status == _kernels.STATUS_FOUND else math.inf
            # It resets only the jump points it touched: a 2048² fill costs ~1 ms.
            ws.pos_clean = True
            return status, expansions, cost
        ws.pos_clean = False
        ws.pos.fill(_kernels.UNSEEN)
        if self.kernel == "tie_break":
            length = ws.length_pair
            status, expansions = _kernels.tie_break_search(
                self.passable, self.tie_weight, width_p, s_flat, t_flat, nb.offsets, nb.move_dx,
                nb.move_dy, nb.step_len, nb.corner_a, nb.corner_b, self.h_code,
                self.tie_h_scale, budget, length, ws.tie_cost, ws.parent, ws.pos, counter,
            )  # fmt: skip
            if status != _kernels.STATUS_FOUND:
                return status, expansions, math.inf
            pair = int(length[t_flat])
            # As _kernels.pair_length computes it: the same float operations.
            return status, expansions, float(pair >> 32) + float(pair & 0xFFFFFFFF) * SQRT2
        status, expansions = _kernels.best_first_search(
            passable=self.passable, step_mult=self.step_mult, prio_add=self.prio_add,
            width_p=width_p, start=s_flat, goal=t_flat, offsets=nb.offsets,
            move_dx=nb.move_dx, move_dy=nb.move_dy, step_len=nb.step_len,
            corner_a=nb.corner_a, corner_b=nb.corner_b, h_kind=self.h_code,
            h_scale=self.h_scale, g_weight=self.g_weight, max_expansions=budget, g=ws.g,
            parent=ws.parent, pos=ws.pos, counter=counter, lm_to=self.lm_to,
            lm_from=self.lm_from,
        )  # fmt: skip
        cost = float(ws.g[t_flat]) if status == _kernels.STATUS_FOUND else math.inf
        return status, expansions, cost


# How often the watcher thread reports the kernel's expansion count, seconds.
TICK_S = 0.1
# How often it looks at a cancel event, seconds: a cancelled search stops about
# this long (plus up to PROGRESS_EVERY expansions) after the event is set.
CANCEL_POLL_S = 0.01


class CancelEvent(Protocol):
    """What ``cancel=`` takes: anything with ``is_set()``, such as a ``threading.Event``."""

    def is_set(self) -> bool: ...


class _Watcher:
    """A thread beside the search while the block runs: progress ticks and the cancel flag.

    The search kernels release the GIL, so the thread runs beside them; they store
    their count in ``counter[0]`` every ``_kernels.PROGRESS_EVERY`` expansions
    (counts only grow) and stop when they find ``counter[1]`` set there. Every
    ``TICK_S`` it calls ``progress(counter[0], 0)``; every ``CANCEL_POLL_S`` it
    copies ``cancel.is_set()`` into ``counter[1]`` (already before the search
    starts, so a cancel set in advance is seen at the kernel's first check).
    """

    def __init__(
        self,
        counter: NDArray[np.int64],
        progress: ProgressCallback | None,
        cancel: CancelEvent | None,
    ) -> None:
        self._counter = counter
        self._progress = progress
        self._cancel = cancel
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="clearnav-progress", daemon=True)

    def _check_cancel(self) -> None:
        if self._cancel is not None and self._cancel.is_set():
            self._counter[1] = 1

    def _run(self) -> None:
        last = -1
        period = TICK_S if self._cancel is None else CANCEL_POLL_S
        polls_per_tick = max(1, round(TICK_S / period))
        polls = 0
        while not self._stop.wait(period):
            self._check_cancel()
            polls += 1
            if self._progress is None or polls % polls_per_tick != 0:
                continue
            done = int(self._counter[0])
            if done > last:
                last = done
                self._progress(done, 0)

    def __enter__(self) -> _Watcher:
        self._check_cancel()
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()


# "auto" runs jump point search unless the blocked cells (after the clearance
# floor) lie scattered: their runs along rows and columns averaging under this many
# cells is random clutter, where a jump stops every few cells and the radix-heap
# kernel wins. Measured (benchmarks/bench_jps.py, per query): random 5-40 %
# clutter has runs of 1.05-1.67 cells and jump point search loses up to 1.3x
# there (2048², 20 %); every MovingAI suite (mazes, rooms, warehouse, game maps:
# runs of 1.9-58 cells) gains 1.1-14x.
JPS_MIN_BLOCKED_RUN = 1.5


def mean_blocked_run(passable: NDArray[np.uint8], width_p: int) -> float:
    """Mean length of the runs of blocked cells along the rows and columns of a map.

    ``passable`` is the padded flat mask (its ring is left out). Sampled on at most
    about 256 rows and 256 columns, so it costs well under the search it decides
    about. ``inf`` when nothing is blocked.
    """
    grid = passable.reshape(-1, width_p)[1:-1, 1:-1] == 0
    rows = grid[:: max(1, grid.shape[0] // 256)]
    cols = grid[:, :: max(1, grid.shape[1] // 256)].T
    blocked = 0
    starts = 0
    for lines in (rows, cols):
        blocked += int(np.count_nonzero(lines))
        starts += int(np.count_nonzero(lines[:, 0])) + int(
            np.count_nonzero(lines[:, 1:] & ~lines[:, :-1])
        )
    return blocked / starts if starts else math.inf


def prepare(
    world: World,
    *,
    planner: str,
    connectivity: object,
    corner_cutting: bool,
    heuristic: HeuristicName | None,
    g_weight: float,
    allow_inadmissible: bool,
    penalty: PenaltyParams | None = None,
    bfs: bool = False,
    jump_points: JumpPoints = SearchParams.jump_points,
    tie_break: TieBreak = "none",
) -> _Prepared:
    """Build the padded search arrays of one planner configuration on one world.

    ``tie_break="clearance"`` turns a uniform-cost optimal search (the radix-heap
    or jump point kernel) into the tie-breaking one, when the world has a
    clearance map: the same length, the equally short path with the most
    clearance (:func:`_kernels.tie_break_search`).
    """
    started = time.perf_counter()
    conn = check_connectivity(connectivity)
    if not isinstance(corner_cutting, bool):
        raise ParameterError(f"corner_cutting must be True or False, got {corner_cutting!r}")
    _validate.choice("jump_points", jump_points, JUMP_POINTS)
    _validate.choice("tie_break", tie_break, TIE_BREAKS)
    h_name: HeuristicName = default_heuristic(conn) if heuristic is None else heuristic
    h_code = heuristic_code(h_name)
    admissible = is_admissible(h_name, conn)
    if g_weight > 0 and not admissible and not allow_inadmissible:
        raise ParameterError(
            f"heuristic {h_name!r} overestimates on a {conn}-connected grid (a diagonal step "
            "costs √2 < 2), so the path would not be optimal; use 'octile' or 'euclidean', "
            "or pass allow_inadmissible=True to accept a suboptimal path"
        )
    shape = world.grid.shape
    step_mult = _EMPTY
    prio_add = _EMPTY
    h_scale = 1.0
    optimal = (conn == 4) if bfs else (admissible and g_weight > 0)
    lam = 0.0 if penalty is None else penalty.weight
    if penalty is not None and penalty.penalty == "inflation":
        lam = penalty.cost_travel_multiplier
    penalised = lam > 0 and world.penalty_clearance is not None and penalty is not None
    kernel: Kernel
    if bfs:
        kernel = "bfs"
    elif g_weight == 1.0 and admissible and not penalised:
        # Uniform step costs with a consistent heuristic (every admissible one here
        # is): priorities never decrease, and the radix-heap kernel is faster. The
        # penalised costs stay on the binary heap: their keys are all distinct, so
        # radix-heap entries are redistributed many times, 1.30-1.41x slower on
        # Open World and the shared ROS maps (5-8 % faster on 2048² random only).
        kernel = "monotone"
    else:
        kernel = "best_first"
    tie_weight = _EMPTY
    tie_h_scale = 0.0
    if kernel == "monotone" and tie_break == "clearance" and world.penalty_clearance is not None:
        kernel = "tie_break"
    cut = corner_cutting and not world.guard_corners
    applies = kernel == "monotone" and jump_points != "off" and conn == 8 and not cut
    width_p = world.grid.width + 2
    if applies and (
        jump_points == "on" or mean_blocked_run(world.passable, width_p) >= JPS_MIN_BLOCKED_RUN
    ):
        # The same optimal cost from far fewer expansions: only jump points are queued.
        kernel = "jps"
    n = shape[0] * shape[1]
    per_cell = (search_bytes_per_cell(kernel, penalty=penalised or kernel == "tie_break")
                - PASSABLE_BYTES_PER_CELL)  # fmt: skip
    check_memory(MemoryEstimate(f"a {shape[1]}x{shape[0]} plan ({planner})", n, per_cell * n))
    if kernel == "tie_break" and world.penalty_clearance is not None:
        tie_weight = _penalty_array(world.penalty_clearance.distance_cells, 1.0, 0.0)
        free = interior(world.passable, shape).view(np.bool_)
        smallest = float(np.min(interior(tie_weight, shape), where=free, initial=math.inf))
        tie_h_scale = smallest if math.isfinite(smallest) else 0.0
    if penalised and world.penalty_clearance is not None and penalty is not None:
        distance = world.penalty_clearance.distance_cells
        if penalty.penalty == "inflation":
            cost = inflation_cost(
                distance * world.penalty_clearance.resolution_m,
                inscribed_radius=world.robot_radius_m,
                inflation_radius=penalty.inflation_radius,
                cost_scaling_factor=penalty.cost_scaling_factor,
            )
            step_mult = padded_full(distance.shape, 1.0, np.float64)
            inside = interior(step_mult, distance.shape)
            np.multiply(cost, lam / 252.0, out=inside)
            inside += 1.0
            # Every factor is >= 1, so the unscaled heuristic stays admissible; the
            # smallest factor on a passable cell scales it as for the path penalty.
            free = interior(world.passable, shape).view(np.bool_)
            smallest = float(np.min(inside, where=free, initial=math.inf))
            h_scale = smallest if math.isfinite(smallest) else 1.0
        elif penalty.penalty == "band":
            step_mult, h_scale = _band_array(world, penalty)
        elif penalty.penalty == "centre":
            step_mult, h_scale = _centre_array(world, penalty)
        elif penalty.penalty == "voronoi":
            step_mult, h_scale = _voronoi_array(world, penalty)
        elif penalty.penalty == "path":
            step_mult = _penalty_array(distance, lam, 1.0)
            # Every step costs at least its length times the smallest multiplier,
            # so scaling an admissible heuristic by it keeps it admissible.
            free = interior(world.passable, shape).view(np.bool_)
            largest = float(np.max(distance, where=free & np.isfinite(distance),
                                   initial=-math.inf))  # fmt: skip
            h_scale = 1.0 + lam / (largest + 1.0) if largest > -math.inf else 1.0
        else:
            prio_add = _penalty_array(distance, lam, 0.0)
            optimal = False
    return _Prepared(
        world=world,
        planner=planner,
        passable=world.passable,
        step_mult=step_mult,
        prio_add=prio_add,
        nb=neighbourhood(world.grid.width + 2, conn, cut),
        h_code=h_code,
        h_scale=h_scale,
        g_weight=g_weight,
        optimal=optimal,
        kernel=kernel,
        prep_ms=(time.perf_counter() - started) * 1e3,
        tie_weight=tie_weight,
        tie_h_scale=tie_h_scale,
    )


def inflation_cost(
    distance_m: NDArray[np.float64] | float,
    *,
    inscribed_radius: float,
    inflation_radius: float,
    cost_scaling_factor: float,
) -> NDArray[np.float64]:
    """Nav2's InflationLayer cost of a cell at centre clearance ``distance_m`` (metres).

    As nav2_costmap_2d's ``InflationLayer::computeCost``
    (nav2_costmap_2d/include/nav2_costmap_2d/inflation_layer.hpp): 254 (lethal)
    at distance 0, 253 (inscribed) for d ≤ ``inscribed_radius``, else
    252·exp(−``cost_scaling_factor``·(d − ``inscribed_radius``)) truncated to an
    integer (its cast to ``unsigned char``), and 0 (free) beyond
    ``inflation_radius``, the cells ``InflationLayer::enqueue`` never reaches
    (nav2_costmap_2d/plugins/inflation_layer.cpp; Nav2 compares cell distances
    with the radius in whole cells, clearnav the exact distance in metres). Nav2
    measures centre to centre between cells, as the navigation map's centre
    clearance does. Smac 2D then charges a step its length × (1 +
    cost_travel_multiplier · cost/252) (``Node2D::getTraversalCost``,
    nav2_smac_planner/src/node_2d.cpp).

    >>> inflation_cost(np.array([0.0, 0.2, 0.3, 1.0]), inscribed_radius=0.2,
    ...                inflation_radius=0.7, cost_scaling_factor=3.0).tolist()
    [254.0, 253.0, 186.0, 0.0]
    """
    d = np.asarray(distance_m, dtype=np.float64)
    decay = np.floor(252.0 * np.exp(-cost_scaling_factor * np.maximum(d - inscribed_radius, 0.0)))
    cost = np.where(d <= inscribed_radius, 253.0, decay)
    cost = np.where(d <= inflation_radius, cost, 0.0)
    return np.where(d == 0.0, 254.0, cost)


def band_multiplier(
    distance_cells: NDArray[np.float64] | float,
    *,
    floor_cells: float,
    preferred_cells: float,
    weight: float,
    exponent: float,
) -> NDArray[np.float64]:
    """The step-cost factor of ``penalty="band"`` at clearance ``distance_cells``.

    1 + ``weight``·((P − d)/(P − F))^``exponent`` for d < P (the base clipped to
    [0, 1], so cells below the floor F, which no plan enters, cost 1 + ``weight``),
    and 1 from P on (+inf clearance included).

    >>> band_multiplier(np.array([2.0, 3.0, 4.0, 6.0, np.inf]), floor_cells=2.0,
    ...                 preferred_cells=6.0, weight=8.0, exponent=2.0).tolist()
    [9.0, 5.5, 3.0, 1.0, 1.0]
    """
    d = np.asarray(distance_cells, dtype=np.float64)
    base = np.clip((preferred_cells - d) / (preferred_cells - floor_cells), 0.0, 1.0)
    return 1.0 + weight * base**exponent


# The band's tie-break between equally cheap paths (see _band_array): small enough that
# it changes no cost by more than this fraction, large enough against float rounding.
BAND_TIE_WEIGHT = 1e-6


def _band_array(world: World, penalty: PenaltyParams) -> tuple[NDArray[np.float64], float]:
    """Padded flat band multipliers of a world, and the smallest on a passable cell."""
    res = world.grid.resolution_m
    preferred = penalty.preferred_clearance / res
    floor = world.min_clearance
    if preferred <= floor:
        raise ParameterError(
            f"preferred_clearance {penalty.preferred_clearance:g} m must exceed the robot's "
            f"floor {floor * res:.4g} m (robot radius + safety margin): the band rises "
            "from the preferred clearance down to the floor"
        )
    distance = world.floor_distance
    if distance is None:  # no clearance map: nothing is near an obstacle
        return _EMPTY, 1.0
    out = padded_full(distance.shape, 1.0, np.float64)
    inside = interior(out, distance.shape)
    inside[...] = band_multiplier(distance, floor_cells=floor, preferred_cells=preferred,
                                  weight=penalty.weight, exponent=penalty.penalty_exponent)  # fmt: skip
    if world.penalty_clearance is not None:
        # Above P every cell costs its length alone, so many paths cost the same: a
        # path penalty of weight BAND_TIE_WEIGHT picks the clearest of them, as A*'s
        # tie-break does, for at most a millionth of the cost.
        centre = world.penalty_clearance.distance_cells
        with np.errstate(divide="ignore"):
            inside += np.where(np.isfinite(centre), BAND_TIE_WEIGHT / (centre + 1.0), 0.0)
    free = interior(world.passable, distance.shape).view(np.bool_)
    smallest = float(np.min(inside, where=free, initial=math.inf))
    return out, smallest if math.isfinite(smallest) else 1.0


def centre_multiplier(
    above_floor_cells: NDArray[np.float64],
    to_axis_cells: NDArray[np.float64],
    *,
    weight: float,
    exponent: float,
) -> NDArray[np.float64]:
    """The step-cost factor of ``penalty="centre"``: 1 + ``weight``·t^``exponent``.

    t = e/(d + e) with d the clearance above the floor and e the distance to the
    medial axis (cells, clipped at 0): 0 on the axis, 1 at the floor, the same
    at the same relative position across a passage of any width; 0 where both
    are 0 (an axis cell on the floor: a doorway just wide enough) and where the
    axis is infinitely far (no wall anywhere).

    >>> centre_multiplier(np.array([0.0, 1.0, 3.0, 0.0]), np.array([3.0, 1.0, 0.0, 0.0]),
    ...                   weight=8.0, exponent=2.0).tolist()
    [9.0, 3.0, 1.0, 1.0]
    """
    d = np.maximum(np.asarray(above_floor_cells, dtype=np.float64), 0.0)
    e = np.maximum(np.asarray(to_axis_cells, dtype=np.float64), 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(np.isfinite(e) & (d + e > 0.0), e / (d + e), 0.0)
    return 1.0 + weight * np.clip(t, 0.0, 1.0) ** exponent


def _centre_array(world: World, penalty: PenaltyParams) -> tuple[NDArray[np.float64], float]:
    """Padded flat centring multipliers of a world on a navigation map, and 1 (the least)."""
    nav = world.navigation_map
    distance = world.floor_distance
    if nav is None or distance is None:
        raise ParameterError(
            "penalty 'centre' needs a NavigationMap (its medial axis and the robot's floor); "
            "build one with clearnav.grid.navigation_map"
        )
    axis = medial_axis(nav)
    out = padded_full(distance.shape, 1.0, np.float64)
    interior(out, distance.shape)[...] = centre_multiplier(
        distance - world.min_clearance, axis.distance_to_axis_cells,
        weight=penalty.weight, exponent=penalty.penalty_exponent,
    )  # fmt: skip
    # Cells on the axis cost their length alone, so the unscaled heuristic is tight.
    return out, 1.0


def voronoi_field(
    clearance_m: NDArray[np.float64],
    to_axis_m: NDArray[np.float64],
    *,
    alpha_m: float,
    max_m: float,
) -> NDArray[np.float64]:
    """Dolgov et al.'s Voronoi field ρ in [0, 1] (IJRR 2010, eq. 4), as they wrote it.

    ρ = α/(α + d) · e/(d + e) · ((d − d_max)/d_max)² for d < d_max, else 0; d the
    distance to the nearest obstacle, e the distance to the nearest edge of the
    generalized Voronoi diagram (the medial axis), metres. 0 on the axis; where d
    and e are both 0 (an axis cell on an obstacle) 0.

    >>> voronoi_field(np.array([0.0, 0.5, 0.5, 2.0]), np.array([1.0, 0.5, 0.0, 1.0]),
    ...               alpha_m=0.5, max_m=1.0).round(4).tolist()
    [1.0, 0.0625, 0.0, 0.0]
    """
    d = np.maximum(np.asarray(clearance_m, dtype=np.float64), 0.0)
    e = np.maximum(np.asarray(to_axis_m, dtype=np.float64), 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        share = np.where(np.isfinite(e) & (d + e > 0.0), e / (d + e), 0.0)
    decay = alpha_m / (alpha_m + d) * ((d - max_m) / max_m) ** 2
    return np.where(d < max_m, decay * np.clip(share, 0.0, 1.0), 0.0)


def _voronoi_array(world: World, penalty: PenaltyParams) -> tuple[NDArray[np.float64], float]:
    """Padded flat 1 + λ·ρ of Dolgov's Voronoi field on a navigation map, and 1 (the least)."""
    nav = world.navigation_map
    distance = world.floor_distance
    if nav is None or distance is None:
        raise ParameterError(
            "penalty 'voronoi' needs a NavigationMap (its medial axis); build one with "
            "clearnav.grid.navigation_map"
        )
    res = world.grid.resolution_m
    axis = medial_axis(nav)
    out = padded_full(distance.shape, 1.0, np.float64)
    rho = voronoi_field(distance * res, axis.distance_to_axis_cells * res,
                        alpha_m=penalty.voronoi_alpha, max_m=penalty.preferred_clearance)  # fmt: skip
    interior(out, distance.shape)[...] = 1.0 + penalty.weight * rho
    return out, 1.0


def _penalty_array(distance: NDArray[np.float64], lam: float, base: float) -> NDArray[np.float64]:
    """Padded flat ``base + lam / (distance + 1)`` (0 added where the clearance is +inf).

    Computed in place in the padded array (ring ``base``), the same float64
    operations in the same order as the expression, so no (H, W) temporary.
    """
    out = padded_full(distance.shape, base, np.float64)
    inside = interior(out, distance.shape)
    np.add(distance, 1.0, out=inside)
    np.divide(lam, inside, out=inside)
    if base != 0.0:
        np.add(base, inside, out=inside)
    return out


def _once(prepared: _Prepared, start: object, goal: object, budget: int | None) -> PlanResult:
    return prepared.run(start, goal, budget, prepared.prep_ms)


def astar(
    grid: GridInput,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    connectivity: Connectivity = SearchParams.connectivity,
    corner_cutting: bool = SearchParams.corner_cutting,
    heuristic: HeuristicName | None = None,
    unknown: UnknownPolicy | None = None,
    min_clearance: float | None = None,
    max_expansions: int | None = None,
    allow_inadmissible: bool = False,
    jump_points: JumpPoints = SearchParams.jump_points,
    tie_break: TieBreak = SearchParams.tie_break,
) -> PlanResult:
    """Shortest path by A* (straight step 1, diagonal √2).

    ``heuristic`` defaults to octile (8-connected) or manhattan (4-connected),
    exact on an empty grid. An inadmissible choice (manhattan on 8) is refused
    unless ``allow_inadmissible=True``; the result then says ``optimal=False``.
    On a :class:`~clearnav.grid.NavigationMap` the path keeps the robot's floor.

    Parameters
    ----------
    grid : NavigationMap, OccupancyGrid or (H, W) bool array
        The world. A :class:`~clearnav.grid.NavigationMap` brings its blocked
        mask and the robot's clearance floor; a plain array is indexed ``[y, x]``,
        True (or nonzero) = blocked, at 1 m/cell.
    start, goal : (int, int)
        Cells ``(x, y)`` = (column, row).
    connectivity : {4, 8}, default 8
        Neighbours per cell.
    corner_cutting : bool, default False
        With 8 neighbours, allow a diagonal step past a blocked cell beside it
        (never on a navigation map with a robot floor, whose cells beside a
        diagonal are always checked).
    heuristic : {"zero", "manhattan", "euclidean", "octile", "chebyshev"}, optional
        Default octile (8-connected) or manhattan (4-connected), exact on an
        empty grid.
    unknown : {"obstacle", "free"}, optional
        Whether unknown cells are blocked. Default ``"obstacle"`` on a plain grid;
        on a navigation map None (the default) or the map's own policy, which it
        fixes.
    min_clearance : float, optional
        d_min, cells (>= 0), plain grids only: cells whose centre clearance is
        below it are not entered, the clearance measured by the exact Euclidean
        transform (the map edge an obstacle when unknown cells are) and its time
        reported as ``clearance_ms``. Default 0; a navigation map carries its own
        floor instead.
    max_expansions : int, optional
        Stop with ``PlanStatus.EXPANSION_LIMIT`` after this many expansions (> 0);
        None (the default) for no limit.
    allow_inadmissible : bool, default False
        Accept an inadmissible heuristic (manhattan on 8 neighbours), giving up
        the shortest-path guarantee.
    jump_points : {"auto", "on", "off"}, default "auto"
        Search over jump points (Harabor and Grastien 2011) where that gives the same
        optimal cost: uniform step costs on 8 neighbours without corner cutting.
        ``"auto"`` does so where it pays off (everywhere but on random clutter, whose
        blocked cells lie scattered and where the cell-by-cell kernel is faster),
        ``"on"`` wherever it applies, ``"off"`` never. Ties between equally short
        paths may then fall another way; ``expansions`` counts jump points.

    tie_break : {"clearance", "none"}, default "clearance"
        ``"clearance"``: of the equally short paths, the one with the least tie
        cost Σ step length/(d + 1) (d the centre clearance of each cell entered,
        cells), found exactly (lengths compared as integer pairs of straight and
        diagonal steps) at no extra length: the limit of the path penalty as
        λ → 0. It needs the clearance map (computed for a plain grid, its time
        in ``clearance_ms``) and expands cell by cell, so jump points do not
        apply. ``"none"``: any shortest path, the fastest (with jump points).
    Returns
    -------
    PlanResult
        ``path_cells`` is (N, 2) int64 ``[x, y]`` from start to goal inclusive,
        (0, 2) unless found; ``cost`` and ``length_cells`` are the path's
        length in cells; ``optimal`` is True when found with an admissible
        heuristic.
        No path and the expansion limit are statuses, not errors; ``time_ms``
        includes building the search arrays.

    Raises
    ------
    ParameterError
        An option breaks its rule (unknown name, wrong type, negative
        ``min_clearance``, ``max_expansions`` not a positive integer), ``start`` or
        ``goal`` is not an ``(x, y)`` pair of integers, or ``min_clearance`` or an
        ``unknown`` policy other than its own is given with a navigation map.
    OutOfBoundsError
        ``start`` or ``goal`` lies outside the map.
    CellBlockedError
        ``start`` or ``goal`` is blocked (occupied, or unknown under
        ``unknown="obstacle"``).
    InsufficientClearanceError
        ``start`` or ``goal`` is below the clearance floor (``min_clearance`` or
        the navigation map's).
    MapError
        A plain array is not a usable 2-D grid, or the map is too large for the
        kernels' int32 indices.
    MemoryLimitError
        The search arrays would need more memory than the limit
        (:mod:`clearnav.memory`).

    Examples
    --------
    >>> grid = np.zeros((5, 5), dtype=bool)
    >>> grid[1:4, 2] = True  # a wall in column 2, rows 1..3
    >>> result = astar(grid, (0, 2), (4, 2), tie_break="none")  # jump points
    >>> result.status.value, round(result.length_cells, 4)
    ('found', 6.8284)
    >>> result.path_cells.tolist()  # no corner cutting past the wall's ends
    [[0, 2], [1, 1], [1, 0], [2, 0], [3, 0], [4, 1], [4, 2]]
    >>> cells = astar(grid, (0, 2), (4, 2), jump_points="off", tie_break="none")
    >>> round(cells.cost, 4), result.expansions, cells.expansions  # every cell expanded
    (6.8284, 7, 14)

    In a corridor (walls on rows 0 and 6), the default tie-break spends the
    diagonal steps first and runs along the middle, where any shortest path may
    hug a wall:

    >>> corridor = np.zeros((7, 12), dtype=bool)
    >>> corridor[0, :] = corridor[6, :] = True
    >>> astar(corridor, (0, 1), (11, 5)).path_cells[:, 1].tolist()
    [1, 2, 3, 3, 3, 3, 3, 3, 3, 3, 4, 5]
    >>> astar(corridor, (0, 1), (11, 5), tie_break="none").path_cells[:, 1].tolist()
    [1, 2, 3, 4, 5, 5, 5, 5, 5, 5, 5, 5]
    """
    world = world_of(grid, unknown=unknown, min_clearance=min_clearance,
                     needs_clearance=tie_break == "clearance")  # fmt: skip
    prepared = prepare(world, planner="astar", connectivity=connectivity,
                       corner_cutting=corner_cutting, heuristic=heuristic, g_weight=1.0,
                       allow_inadmissible=allow_inadmissible, jump_points=jump_points,
                       tie_break=tie_break)  # fmt: skip
    return _once(prepared, start, goal, max_expansions)


def dijkstra(
    grid: GridInput,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    connectivity: Connectivity = SearchParams.connectivity,
    corner_cutting: bool = SearchParams.corner_cutting,
    unknown: UnknownPolicy | None = None,
    min_clearance: float | None = None,
    max_expansions: int | None = None,
    jump_points: JumpPoints = SearchParams.jump_points,
    tie_break: TieBreak = SearchParams.tie_break,
) -> PlanResult:
    """Shortest path by Dijkstra's algorithm (uniform-cost search, no heuristic).

    Parameters
    ----------
    grid : NavigationMap, OccupancyGrid or (H, W) bool array
        The world. A :class:`~clearnav.grid.NavigationMap` brings its blocked
        mask and the robot's clearance floor; a plain array is indexed ``[y, x]``,
        True (or nonzero) = blocked, at 1 m/cell.
    start, goal : (int, int)
        Cells ``(x, y)`` = (column, row).
    connectivity : {4, 8}, default 8
        Neighbours per cell.
    corner_cutting : bool, default False
        With 8 neighbours, allow a diagonal step past a blocked cell beside it
        (never on a navigation map with a robot floor, whose cells beside a
        diagonal are always checked).
    unknown : {"obstacle", "free"}, optional
        Whether unknown cells are blocked. Default ``"obstacle"`` on a plain grid;
        on a navigation map None (the default) or the map's own policy, which it
        fixes.
    min_clearance : float, optional
        d_min, cells (>= 0), plain grids only: cells whose centre clearance is
        below it are not entered, the clearance measured by the exact Euclidean
        transform (the map edge an obstacle when unknown cells are) and its time
        reported as ``clearance_ms``. Default 0; a navigation map carries its own
        floor instead.
    max_expansions : int, optional
        Stop with ``PlanStatus.EXPANSION_LIMIT`` after this many expansions (> 0);
        None (the default) for no limit.

    jump_points : {"auto", "on", "off"}, default "auto"
        Search over jump points (Harabor and Grastien 2011) where that gives the same
        optimal cost: uniform step costs on 8 neighbours without corner cutting.
        ``"auto"`` does so where it pays off (everywhere but on random clutter, whose
        blocked cells lie scattered and where the cell-by-cell kernel is faster),
        ``"on"`` wherever it applies, ``"off"`` never. Ties between equally short
        paths may then fall another way; ``expansions`` counts jump points.
    tie_break : {"clearance", "none"}, default "clearance"
        ``"clearance"``: of the equally short paths, the one with the least tie
        cost Σ step length/(d + 1) (d the centre clearance of each cell entered,
        cells), found exactly (lengths compared as integer pairs of straight and
        diagonal steps) at no extra length: the limit of the path penalty as
        λ → 0. It needs the clearance map (computed for a plain grid, its time
        in ``clearance_ms``) and expands cell by cell, so jump points do not
        apply. ``"none"``: any shortest path, the fastest (with jump points).
    Returns
    -------
    PlanResult
        ``path_cells`` is (N, 2) int64 ``[x, y]`` from start to goal inclusive,
        (0, 2) unless found; ``cost`` and ``length_cells`` are the path's
        length in cells; ``optimal`` is True when found.
        No path and the expansion limit are statuses, not errors; ``time_ms``
        includes building the search arrays.

    Raises
    ------
    ParameterError
        An option breaks its rule (unknown name, wrong type, negative
        ``min_clearance``, ``max_expansions`` not a positive integer), ``start`` or
        ``goal`` is not an ``(x, y)`` pair of integers, or ``min_clearance`` or an
        ``unknown`` policy other than its own is given with a navigation map.
    OutOfBoundsError
        ``start`` or ``goal`` lies outside the map.
    CellBlockedError
        ``start`` or ``goal`` is blocked (occupied, or unknown under
        ``unknown="obstacle"``).
    InsufficientClearanceError
        ``start`` or ``goal`` is below the clearance floor (``min_clearance`` or
        the navigation map's).
    MapError
        A plain array is not a usable 2-D grid, or the map is too large for the
        kernels' int32 indices.
    MemoryLimitError
        The search arrays would need more memory than the limit
        (:mod:`clearnav.memory`).

    Examples
    --------
    >>> dijkstra(np.zeros((5, 5), dtype=bool), (0, 0), (4, 2)).path_cells.tolist()
    [[0, 0], [1, 1], [2, 2], [3, 2], [4, 2]]
    """
    world = world_of(grid, unknown=unknown, min_clearance=min_clearance,
                     needs_clearance=tie_break == "clearance")  # fmt: skip
    prepared = prepare(world, planner="dijkstra", connectivity=connectivity,
                       corner_cutting=corner_cutting, heuristic="zero", g_weight=1.0,
                       allow_inadmissible=False, jump_points=jump_points,
                       tie_break=tie_break)  # fmt: skip
    return _once(prepared, start, goal, max_expansions)


def greedy_best_first(
    grid: GridInput,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    connectivity: Connectivity = SearchParams.connectivity,
    corner_cutting: bool = SearchParams.corner_cutting,
    heuristic: HeuristicName | None = None,
    unknown: UnknownPolicy | None = None,
    min_clearance: float | None = None,
    max_expansions: int | None = None,
) -> PlanResult:
    """Greedy best-first search: expands the node nearest the goal by ``heuristic``.

    Fast and complete on a finite grid, never guaranteed shortest (``optimal`` is
    False). ``heuristic`` defaults as for :func:`astar`; ``zero`` is refused
    because it gives no direction at all.

    Parameters
    ----------
    grid : NavigationMap, OccupancyGrid or (H, W) bool array
        The world. A :class:`~clearnav.grid.NavigationMap` brings its blocked
        mask and the robot's clearance floor; a plain array is indexed ``[y, x]``,
        True (or nonzero) = blocked, at 1 m/cell.
    start, goal : (int, int)
        Cells ``(x, y)`` = (column, row).
    connectivity : {4, 8}, default 8
        Neighbours per cell.
    corner_cutting : bool, default False
        With 8 neighbours, allow a diagonal step past a blocked cell beside it
        (never on a navigation map with a robot floor, whose cells beside a
        diagonal are always checked).
    heuristic : {"manhattan", "euclidean", "octile", "chebyshev"}, optional
        Default octile (8-connected) or manhattan (4-connected); admissibility
        does not matter here.
    unknown : {"obstacle", "free"}, optional
        Whether unknown cells are blocked. Default ``"obstacle"`` on a plain grid;
        on a navigation map None (the default) or the map's own policy, which it
        fixes.
    min_clearance : float, optional
        d_min, cells (>= 0), plain grids only: cells whose centre clearance is
        below it are not entered, the clearance measured by the exact Euclidean
        transform (the map edge an obstacle when unknown cells are) and its time
        reported as ``clearance_ms``. Default 0; a navigation map carries its own
        floor instead.
    max_expansions : int, optional
        Stop with ``PlanStatus.EXPANSION_LIMIT`` after this many expansions (> 0);
        None (the default) for no limit.

    Returns
    -------
    PlanResult
        ``path_cells`` is (N, 2) int64 ``[x, y]`` from start to goal inclusive,
        (0, 2) unless found; ``cost`` and ``length_cells`` are the path's
        length in cells; ``optimal`` is always False.
        No path and the expansion limit are statuses, not errors; ``time_ms``
        includes building the search arrays.

    Raises
    ------
    ParameterError
        An option breaks its rule (unknown name, heuristic ``zero``, wrong type, negative
        ``min_clearance``, ``max_expansions`` not a positive integer), ``start`` or
        ``goal`` is not an ``(x, y)`` pair of integers, or ``min_clearance`` or an
        ``unknown`` policy other than its own is given with a navigation map.
    OutOfBoundsError
        ``start`` or ``goal`` lies outside the map.
    CellBlockedError
        ``start`` or ``goal`` is blocked (occupied, or unknown under
        ``unknown="obstacle"``).
    InsufficientClearanceError
        ``start`` or ``goal`` is below the clearance floor (``min_clearance`` or
        the navigation map's).
    MapError
        A plain array is not a usable 2-D grid, or the map is too large for the
        kernels' int32 indices.
    MemoryLimitError
        The search arrays would need more memory than the limit
        (:mod:`clearnav.memory`).

    Examples
    --------
    >>> greedy_best_first(np.zeros((3, 5), dtype=bool), (0, 0), (4, 2)).path_cells.tolist()
    [[0, 0], [1, 1], [2, 2], [3, 2], [4, 2]]
    """
    if heuristic == "zero":
        raise ParameterError("heuristic 'zero' gives greedy best-first search no direction")
    world = world_of(grid, unknown=unknown, min_clearance=min_clearance)
    prepared = prepare(world, planner="gbfs", connectivity=connectivity,
                       corner_cutting=corner_cutting, heuristic=heuristic, g_weight=0.0,
                       allow_inadmissible=True)  # fmt: skip
    return _once(prepared, start, goal, max_expansions)


def bfs(
    grid: GridInput,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    connectivity: Connectivity = SearchParams.connectivity,
    corner_cutting: bool = SearchParams.corner_cutting,
    unknown: UnknownPolicy | None = None,
    min_clearance: float | None = None,
    max_expansions: int | None = None,
) -> PlanResult:
    """Breadth-first search: the path with the fewest steps (not the shortest one).

    ``cost`` is the path's geometric length; ``optimal`` is True only for a
    4-connected grid, where fewest steps and shortest coincide.

    Parameters
    ----------
    grid : NavigationMap, OccupancyGrid or (H, W) bool array
        The world. A :class:`~clearnav.grid.NavigationMap` brings its blocked
        mask and the robot's clearance floor; a plain array is indexed ``[y, x]``,
        True (or nonzero) = blocked, at 1 m/cell.
    start, goal : (int, int)
        Cells ``(x, y)`` = (column, row).
    connectivity : {4, 8}, default 8
        Neighbours per cell.
    corner_cutting : bool, default False
        With 8 neighbours, allow a diagonal step past a blocked cell beside it
        (never on a navigation map with a robot floor, whose cells beside a
        diagonal are always checked).
    unknown : {"obstacle", "free"}, optional
        Whether unknown cells are blocked. Default ``"obstacle"`` on a plain grid;
        on a navigation map None (the default) or the map's own policy, which it
        fixes.
    min_clearance : float, optional
        d_min, cells (>= 0), plain grids only: cells whose centre clearance is
        below it are not entered, the clearance measured by the exact Euclidean
        transform (the map edge an obstacle when unknown cells are) and its time
        reported as ``clearance_ms``. Default 0; a navigation map carries its own
        floor instead.
    max_expansions : int, optional
        Stop with ``PlanStatus.EXPANSION_LIMIT`` after this many expansions (> 0);
        None (the default) for no limit.

    Returns
    -------
    PlanResult
        ``path_cells`` is (N, 2) int64 ``[x, y]`` from start to goal inclusive,
        (0, 2) unless found; ``cost`` and ``length_cells`` are the path's
        length in cells (diagonal steps √2); ``optimal`` is True when found on a
        4-connected grid.
        No path and the expansion limit are statuses, not errors; ``time_ms``
        includes building the search arrays.

    Raises
    ------
    ParameterError
        An option breaks its rule (unknown name, wrong type, negative
        ``min_clearance``, ``max_expansions`` not a positive integer), ``start`` or
        ``goal`` is not an ``(x, y)`` pair of integers, or ``min_clearance`` or an
        ``unknown`` policy other than its own is given with a navigation map.
    OutOfBoundsError
        ``start`` or ``goal`` lies outside the map.
    CellBlockedError
        ``start`` or ``goal`` is blocked (occupied, or unknown under
        ``unknown="obstacle"``).
    InsufficientClearanceError
        ``start`` or ``goal`` is below the clearance floor (``min_clearance`` or
        the navigation map's).
    MapError
        A plain array is not a usable 2-D grid, or the map is too large for the
        kernels' int32 indices.
    MemoryLimitError
        The search arrays would need more memory than the limit
        (:mod:`clearnav.memory`).

    Examples
    --------
    >>> r = bfs(np.zeros((3, 5), dtype=bool), (0, 0), (4, 0), connectivity=4)
    >>> len(r.path_cells), r.cost
    (5, 4.0)
    """
    world = world_of(grid, unknown=unknown, min_clearance=min_clearance)
    prepared = prepare(world, planner="bfs", connectivity=connectivity,
                       corner_cutting=corner_cutting, heuristic="zero", g_weight=1.0,
                       allow_inadmissible=False, bfs=True)  # fmt: skip
    return _once(prepared, start, goal, max_expansions)


def clearance_astar(
    grid: GridInput,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    weight: float = PenaltyParams.weight,
    min_clearance: float | None = None,
    penalty: PenaltyMode = PenaltyParams.penalty,
    preferred_clearance: float = PenaltyParams.preferred_clearance,
    penalty_exponent: float = PenaltyParams.penalty_exponent,
    clearance: ClearanceMap | None = None,
    metric: Metric | None = None,
    border_is_obstacle: bool | None = None,
    connectivity: Connectivity = SearchParams.connectivity,
    corner_cutting: bool = SearchParams.corner_cutting,
    heuristic: HeuristicName | None = None,
    unknown: UnknownPolicy | None = None,
    max_expansions: int | None = None,
    jump_points: JumpPoints = SearchParams.jump_points,
    tie_break: TieBreak = SearchParams.tie_break,
) -> PlanResult:
    """Clearance A*: A* that keeps away from obstacles.

    Parameters
    ----------
    grid : NavigationMap, OccupancyGrid or (H, W) bool array
        The world. A :class:`~clearnav.grid.NavigationMap` brings its blocked
        mask, its centre clearance (the penalty's d) and the robot's clearance
        floor; a plain array is indexed ``[y, x]``, True (or nonzero) = blocked,
        at 1 m/cell.
    start, goal : (int, int)
        Cells ``(x, y)`` = (column, row).
    weight : float, default 8.0
        λ, the penalty weight (0 to 1e6; the paper recommends 8). The penalty of a
        cell with clearance d (cells) is λ/(d + 1).
    min_clearance : float, optional
        d_min ≥ 0 in cells on a plain grid: cells with centre clearance below it
        are impassable. A :class:`~clearnav.grid.NavigationMap` carries the robot's
        floor instead (measured to obstacle edges, so the swept disc stays clear).
    penalty : {"path", "priority", "inflation", "band", "centre"}
        ``"path"`` (default): the penalty is part of the path cost, each step
        costing ``step_length * (1 + λ/(d + 1))`` with d the clearance of the cell
        entered, so the result is optimal for that cost (the costmap approach of
        Nav2's planners); the heuristic is scaled by the smallest multiplier on the
        map so it stays admissible. ``"priority"``: the paper's formula, the penalty
        added to the open-list priority f only; it reorders the search among
        near-equal paths and guarantees nothing (``optimal`` is False).
        ``"inflation"``: Nav2's cost model at its defaults (:func:`inflation_cost`,
        :class:`~clearnav.planning.PenaltyParams`), λ ignored; each step costs
        ``step_length * (1 + cost_travel_multiplier * cost(d)/252)``, d in metres,
        every factor >= 1, so the search is exact for that cost as with ``"path"``.
        ``"band"``: clearance in metres below ``preferred_clearance``
        (:func:`band_multiplier`); ``"centre"``: width-aware centring on a
        navigation map's medial axis (:func:`centre_multiplier`); both exact for
        their cost (:class:`~clearnav.planning.PenaltyParams`).
    preferred_clearance : float, default 0.6
        ``penalty="band"``: the clearance P (metres, to obstacle edges) above which
        a cell costs its length alone; it must exceed the floor.
    penalty_exponent : float, default 2.0
        ``penalty="band"`` and ``"centre"``: the shape p of the rise (1 to 16).
    clearance : ClearanceMap, optional
        A precomputed clearance map of a plain grid, of its shape; computed from
        ``metric`` (default Euclidean), ``unknown`` and ``border_is_obstacle``
        (default: the border is an obstacle when unknown cells are) when omitted,
        its time reported as ``clearance_ms``.
    metric : {"euclidean", "manhattan", "chessboard"}, optional
        The metric of the clearance map computed for a plain grid (default
        ``"euclidean"``); ignored when ``clearance`` is given.
    border_is_obstacle : bool, optional
        Whether the ring just outside a plain grid counts as an obstacle in the
        computed clearance map (default: as unknown cells); ignored when
        ``clearance`` is given.
    connectivity : {4, 8}, default 8
        Neighbours per cell.
    corner_cutting : bool, default False
        With 8 neighbours, allow a diagonal step past a blocked cell beside it
        (never on a navigation map with a robot floor).
    heuristic : {"zero", "manhattan", "euclidean", "octile", "chebyshev"}, optional
        Default octile (8-connected) or manhattan (4-connected); an inadmissible
        one (manhattan on 8) is refused.
    unknown : {"obstacle", "free"}, optional
        Whether unknown cells are blocked. Default ``"obstacle"`` on a plain grid;
        on a navigation map None (the default) or the map's own policy.
    max_expansions : int, optional
        Stop with ``PlanStatus.EXPANSION_LIMIT`` after this many expansions (> 0);
        None (the default) for no limit.

    ``min_clearance``, ``clearance``, ``metric`` and ``border_is_obstacle`` describe
    a plain grid's world; a navigation map already fixes them, so giving any of
    them with one is an error.

    jump_points : {"auto", "on", "off"}, default "auto"
        Search over jump points (Harabor and Grastien 2011) where that gives the same
        optimal cost: uniform step costs on 8 neighbours without corner cutting (here: λ = 0).
        ``"auto"`` does so where it pays off (everywhere but on random clutter, whose
        blocked cells lie scattered and where the cell-by-cell kernel is faster),
        ``"on"`` wherever it applies, ``"off"`` never. Ties between equally short
        paths may then fall another way; ``expansions`` counts jump points.
    tie_break : {"clearance", "none"}, default "clearance"
        At ``weight=0`` (uniform step costs), as for :func:`astar`: the equally
        short path with the most clearance, or any with ``"none"``.
    Returns
    -------
    PlanResult
        ``path_cells`` is (N, 2) int64 ``[x, y]`` from start to goal inclusive,
        (0, 2) unless found; ``cost`` is the penalised cost for ``penalty="path"``
        and the length in cells for ``penalty="priority"``; ``optimal`` is True
        when found with ``penalty="path"`` (or ``weight=0``). With ``weight=0`` the
        path is plain :func:`astar`'s. No path and the expansion limit are
        statuses, not errors. ``time_ms`` includes building the search arrays.

    Raises
    ------
    ParameterError
        ``weight`` outside 0..1e6 or not finite, an unknown ``penalty``,
        ``metric``, ``heuristic`` or ``unknown``, an inadmissible heuristic,
        ``clearance`` of another shape, a negative ``min_clearance``,
        ``max_expansions`` not a positive integer, ``start`` or ``goal`` not an
        ``(x, y)`` pair of integers, or a plain-grid option given with a
        navigation map.
    OutOfBoundsError
        ``start`` or ``goal`` lies outside the map.
    CellBlockedError
        ``start`` or ``goal`` is blocked (occupied, or unknown under
        ``unknown="obstacle"``).
    InsufficientClearanceError
        ``start`` or ``goal`` is below the clearance floor (``min_clearance`` or
        the navigation map's).
    MapError
        A plain array is not a usable 2-D grid, or the map is too large for the
        kernels' int32 indices.
    MemoryLimitError
        The clearance map or the search arrays would need more memory than the
        limit (:mod:`clearnav.memory`).

    Examples
    --------
    >>> grid = np.zeros((5, 7), dtype=bool)
    >>> grid[0, :] = grid[4, :] = True  # a corridor three cells wide
    >>> clearance_astar(grid, (0, 1), (6, 1), weight=8).path_cells[:, 1].tolist()
    [1, 2, 2, 2, 2, 2, 1]
    """
    pen = PenaltyParams(weight=weight, penalty=penalty, preferred_clearance=preferred_clearance,
                        penalty_exponent=penalty_exponent)  # fmt: skip
    world = world_of(grid, unknown=unknown, min_clearance=min_clearance, clearance=clearance,
                     metric=metric, border_is_obstacle=border_is_obstacle,
                     needs_clearance=True)  # fmt: skip
    prepared = prepare(world, planner="clearance-astar", connectivity=connectivity,
                       corner_cutting=corner_cutting, heuristic=heuristic, g_weight=1.0,
                       allow_inadmissible=False, penalty=pen, jump_points=jump_points,
                       tie_break=tie_break)  # fmt: skip
    return _once(prepared, start, goal, max_expansions)


def warm_up() -> float:
    """Compile (or load from the on-disk cache) every search kernel; returns seconds.

    Call it before timing a first query so that ``time_ms`` measures the search,
    not the compiler. A second process with a warm cache spends milliseconds here.

    Returns
    -------
    float
        Wall time spent, seconds: one tiny query of every planner (both penalty
        modes of Clearance A*, and the paper's seed planner), and a replan of A*
        with and without the clearance tie-break.
    """
    from clearnav.planning.seed import seed_clearance_astar

    t0 = time.perf_counter()
    tiny = np.zeros((3, 3), dtype=bool)
    tiny[1, 1] = True
    for planner in (astar, dijkstra, greedy_best_first, bfs, clearance_astar):
        planner(tiny, (0, 0), (2, 2))
    astar(tiny, (0, 0), (2, 2), jump_points="on", tie_break="none")
    astar(tiny, (0, 0), (2, 2), jump_points="off", tie_break="none")
    clearance_astar(tiny, (0, 0), (2, 2), penalty="priority")
    from clearnav.planning.registry import GridPlanner  # registry imports this module

    for tie_break in TIE_BREAKS:  # a replan: each cost-to-go kernel, and the jump table
        replanner = GridPlanner(tiny, "astar", tie_break=tie_break, jump_points="on")
        for _ in range(2):
            replanner.plan((0, 0), (2, 2))
    seed_clearance_astar(tiny, (0, 0), (2, 2), weight=1.0)
    return time.perf_counter() - t0
