"""Stable replanning: keep the current path unless it broke or a new one is clearly cheaper.

A robot that replans as it goes (a new map, a new pose) and always takes the
newest optimal path flips between routes of nearly equal cost: round one side
of an obstacle, then the other, as its pose jitters or a person walks by. A
:class:`PathKeeper` holds the path being followed and, at each replan, keeps it
when the rest of it (from the robot's cell, joined to the path by a short
straight bridge) is still legal on the current map and the new plan is not
cheaper than it by more than ``replan_hysteresis`` (a fraction of the rest's
cost, on the planner's own cost model). An invalid path is never kept: a cell
that became blocked or fell below the floor, a robot that left its path by more
than ``rejoin_distance``, or a new goal always take the new plan.

Every replacement is counted, and a replacement whose path runs farther than
``flip_distance`` from the rest of the old one (the discrete Hausdorff distance
between their cells) counts as a *flip*: a change of route the robot would
visibly make. ``replan_hysteresis=0`` takes every new plan (what a planner without
memory does), the baseline ``clearnav bench replan`` measures against.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from clearnav.errors import ParameterError
from clearnav.params import check, param
from clearnav.planning._prepare import as_cell
from clearnav.planning.registry import GridPlanner
from clearnav.planning.result import PlanResult

__all__ = ["PathKeeper", "ReplanDecision", "ReplanParams", "hausdorff_cells"]

Reason = Literal["first", "goal", "invalid", "left", "cheaper", "kept", "no-path"]


@dataclass(frozen=True, kw_only=True)
class ReplanParams:
    """When a replan replaces the path being followed (see :mod:`clearnav.planning.replan`)."""

    replan_hysteresis: float = param(
        0.05,
        ge=0.0,
        lt=1.0,
        metavar="H",
        help="keep the current path unless the new one is cheaper by this fraction of the "
        "rest of the current one's cost (0: always take the new plan); an invalid path is "
        "always replaced",
    )
    rejoin_distance: float = param(
        0.3,
        unit="m",
        ge=0.0,
        le=1e6,
        metavar="M",
        help="the robot is still on its path within this distance of it (a straight "
        "bridge joins it back); farther, the path is replaced",
    )
    flip_distance: float = param(
        0.5,
        unit="m",
        gt=0.0,
        le=1e6,
        metavar="M",
        help="a replacement counts as a path flip when the new path runs farther than this "
        "from the rest of the old one (Hausdorff distance)",
    )

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True)
class ReplanDecision:
    """What one :meth:`PathKeeper.update` did.

    Attributes
    ----------
    path_cells : (N, 2) int64
        The path to follow from the robot's cell, ``[x, y]`` (empty: none).
    replaced : bool
        Whether it is the new plan (False: the rest of the current one).
    reason : {"first", "goal", "invalid", "left", "cheaper", "kept", "no-path"}
        Why: no path yet, a new goal, the current one became illegal, the robot
        left it, the new one is cheaper by more than the hysteresis, kept, or the
        search found nothing (then an empty path unless the current one still holds).
    flip : bool
        A replacement farther than ``flip_distance`` from the old route.
    distance_m : float
        Hausdorff distance between the new plan and the rest of the current path,
        metres (0 with nothing to compare).
    new_cost, kept_cost : float
        The new plan's cost and the rest of the current path's (+inf: invalid or none).
    result : PlanResult
        The new plan.
    """

    path_cells: NDArray[np.int64]
    replaced: bool
    reason: Reason
    flip: bool
    distance_m: float
    new_cost: float
    kept_cost: float
    result: PlanResult


def hausdorff_cells(a: NDArray[np.int64], b: NDArray[np.int64]) -> float:
    """The discrete Hausdorff distance between two cell paths, cells (0 if either is empty).

    >>> hausdorff_cells(np.array([[0, 0], [1, 0], [2, 0]]), np.array([[0, 0], [1, 2], [2, 0]]))
    2.0
    """
    if a.shape[0] == 0 or b.shape[0] == 0:
        return 0.0
    worst = 0.0
    fb = b.astype(np.float64)
    for x, y in ((a, fb), (b, a.astype(np.float64))):
        fx = x.astype(np.float64)
        for i in range(0, fx.shape[0], 1024):  # bounded memory: 1024 × len(y) distances
            d2 = ((fx[i : i + 1024, None, :] - y[None, :, :]) ** 2).sum(axis=2)
            worst = max(worst, float(np.sqrt(d2.min(axis=1).max())))
    return worst


def _bridge(frm: tuple[int, int], to: tuple[int, int]) -> NDArray[np.int64]:
    """Cells of a straight 8-connected line from ``frm`` to ``to``, both included."""
    (x0, y0), (x1, y1) = frm, to
    n = max(abs(x1 - x0), abs(y1 - y0))
    if n == 0:
        return np.array([frm], dtype=np.int64)
    t = np.arange(n + 1) / n
    xs = np.rint(x0 + (x1 - x0) * t).astype(np.int64)
    ys = np.rint(y0 + (y1 - y0) * t).astype(np.int64)
    return np.column_stack([xs, ys])


class PathKeeper:
    """The path a robot follows, replaced only when it must be or a new one is clearly cheaper.

    Parameters
    ----------
    planner : GridPlanner
        Plans each replan and prices the current path (:meth:`GridPlanner.path_cost`);
        its map may change between updates (:meth:`GridPlanner.update_map`).
    params : ReplanParams, optional
        The hysteresis, rejoin and flip distances (default :class:`ReplanParams`).

    Attributes
    ----------
    replans, replacements, flips, optional_flips : int
        Updates made, the ones that took the new plan over an existing path (a
        first plan or a new goal excluded), the replacements that were flips, and
        the flips taken only because the new plan was cheaper (the others were
        forced: the path broke or the robot left it).
    distances_m : list of float
        The Hausdorff distance of each update with a path to compare, metres
        (0 when kept).

    Examples
    --------
    >>> grid = np.zeros((9, 30), dtype=bool); grid[3:6, 10:20] = True
    >>> keeper = PathKeeper(GridPlanner(grid, "astar"))
    >>> first = keeper.update((0, 4), (29, 4))
    >>> first.reason, keeper.update(tuple(first.path_cells[3]), (29, 4)).reason
    ('first', 'kept')
    """

    def __init__(self, planner: GridPlanner, params: ReplanParams | None = None) -> None:
        if not isinstance(planner, GridPlanner):
            raise ParameterError(f"planner must be a GridPlanner, got {type(planner).__name__}")
        self.planner = planner
        self.params = ReplanParams() if params is None else params
        self._path: NDArray[np.int64] = np.empty((0, 2), dtype=np.int64)
        self._goal: tuple[int, int] | None = None
        self._index = 0
        self.replans = 0
        self.replacements = 0
        self.flips = 0
        # Flips taken because the new plan was cheaper (the ones hysteresis can avoid);
        # the others were forced: the path broke or the robot left it.
        self.optional_flips = 0
        self.distances_m: list[float] = []

    @property
    def path_cells(self) -> NDArray[np.int64]:
        """The path being followed (the last decision's), ``[x, y]``."""
        return self._path

    def _rest(self, start: tuple[int, int]) -> NDArray[np.int64] | None:
        """The current path from the robot on (bridged to it), or None if the robot left it.

        The robot left it when no cell of it ahead lies within ``rejoin_distance``
        (a neighbouring cell always counts). Of the cells ahead within that
        distance of the robot, or of its nearest one, the bridge joins the one
        that makes the whole rest shortest (octile bridge + the path from there):
        a robot knocked a cell sideways rejoins ahead, as a fresh plan would,
        not back at the nearest cell.
        """
        tail = self._path[self._index :]
        rel = np.abs(tail - np.asarray(start, dtype=np.int64)).astype(np.float64)
        dist = np.hypot(rel[:, 0], rel[:, 1])
        near = float(dist.min())
        res = self.planner.grid.resolution_m
        reach = self.params.rejoin_distance / res
        if near > reach + 1e-9 and near > math.sqrt(2.0) + 1e-9:
            return None
        lo, hi = rel.min(axis=1), rel.max(axis=1)
        octile = (hi - lo) + lo * math.sqrt(2.0)
        steps = np.abs(np.diff(tail, axis=0))
        ahead = np.concatenate([[0.0], np.cumsum(np.where(steps.sum(axis=1) == 2,
                                                          math.sqrt(2.0), 1.0))])  # fmt: skip
        ok = dist <= max(reach, near) + 1e-9
        j = int(np.argmin(np.where(ok, octile - ahead, np.inf)))
        self._index += j
        path = self._path
        bridge = _bridge(start, (int(path[self._index, 0]), int(path[self._index, 1])))
        return np.concatenate([bridge[:-1], path[self._index :]])

    def update(
        self, start: object, goal: object, *, result: PlanResult | None = None
    ) -> ReplanDecision:
        """Plan from ``start`` to ``goal`` and decide which path to follow.

        Parameters
        ----------
        start, goal : (int, int)
            The robot's cell and the goal cell ``(x, y)``.
        result : PlanResult, optional
            The new plan, when the caller has already made it (with this
            keeper's planner, from ``start`` to ``goal``); planned here otherwise.

        Returns
        -------
        ReplanDecision
            The path to follow and why.

        Raises
        ------
        ParameterError, OutOfBoundsError, CellBlockedError, InsufficientClearanceError
            As :meth:`GridPlanner.plan` (a start or goal the planner refuses).
        """
        s = as_cell("start", start)
        t = as_cell("goal", goal)
        if result is None:
            result = self.planner.plan(s, t)
        self.replans += 1
        new = result.path_cells if result.found else np.empty((0, 2), dtype=np.int64)
        if self._goal != t or self._path.shape[0] == 0:
            reason: Reason = "first" if self._goal is None or self._path.shape[0] == 0 else "goal"
            if reason == "first" and self._goal == t and not result.found:
                reason = "no-path"
            return self._adopt(result, new, t, reason, False, 0.0, math.inf)
        rest = self._rest(s)
        if rest is None:
            return self._replace(result, new, t, "left", None, math.inf)
        kept_cost = self.planner.path_cost(rest)
        if not math.isfinite(kept_cost):
            return self._replace(result, new, t, "invalid", rest, kept_cost)
        if not result.found:
            return self._keep(result, rest, "kept", kept_cost)
        h = self.params.replan_hysteresis
        if h == 0.0 or result.cost < kept_cost * (1.0 - h):
            return self._replace(result, new, t, "cheaper", rest, kept_cost)
        self.distances_m.append(0.0)
        return self._keep(result, rest, "kept", kept_cost)

    def _keep(
        self, result: PlanResult, rest: NDArray[np.int64], reason: Reason, kept_cost: float
    ) -> ReplanDecision:
        self._path = rest
        self._index = 0
        return ReplanDecision(rest, False, reason, False, 0.0, result.cost, kept_cost, result)

    def _replace(
        self,
        result: PlanResult,
        new: NDArray[np.int64],
        goal: tuple[int, int],
        reason: Reason,
        rest: NDArray[np.int64] | None,
        kept_cost: float,
    ) -> ReplanDecision:
        if not result.found:
            reason = "no-path"
        old = self._path[self._index :] if rest is None else rest
        distance_m = hausdorff_cells(new, old) * self.planner.grid.resolution_m
        self.replacements += 1
        flip = result.found and distance_m > self.params.flip_distance
        self.flips += int(flip)
        self.optional_flips += int(flip and reason == "cheaper")
        self.distances_m.append(distance_m)
        return self._adopt(result, new, goal, reason, flip, distance_m, kept_cost)

    def _adopt(
        self,
        result: PlanResult,
        new: NDArray[np.int64],
        goal: tuple[int, int],
        reason: Reason,
        flip: bool,
        distance_m: float,
        kept_cost: float,
    ) -> ReplanDecision:
        self._path = new
        self._goal = goal
        self._index = 0
        return ReplanDecision(new, True, reason, flip, distance_m, result.cost, kept_cost, result)
