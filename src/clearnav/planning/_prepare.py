"""Shared plumbing of the public planners: validation, padding, offset tables, results.

Nothing here is public; :mod:`clearnav.planning.search` and
:mod:`clearnav.planning.seed` are the entry points.
"""

from __future__ import annotations

import math
import operator
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav import _validate
from clearnav.errors import (
    CellBlockedError,
    InsufficientClearanceError,
    MapError,
    OutOfBoundsError,
    ParameterError,
)
from clearnav.grid.navmap import NavigationMap
from clearnav.grid.occupancy import OccupancyGrid, UnknownPolicy
from clearnav.planning import _kernels
from clearnav.planning.heuristics import CONNECTIVITIES, Connectivity
from clearnav.planning.result import PlanResult, PlanStatus

Cell = tuple[int, int]
NO_LIMIT = np.iinfo(np.int64).max
SQRT2 = math.sqrt(2.0)

_STATUS = {
    _kernels.STATUS_FOUND: PlanStatus.FOUND,
    _kernels.STATUS_NO_PATH: PlanStatus.NO_PATH,
    _kernels.STATUS_EXPANSION_LIMIT: PlanStatus.EXPANSION_LIMIT,
    _kernels.STATUS_CANCELLED: PlanStatus.CANCELLED,
}

# The paper's neighbour order, as (dx, dy): straight moves first, then diagonals.
_ORDER_8: tuple[Cell, ...] = ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))


# The kernels index cells and heap slots with int32.
MAX_PADDED_CELLS = 2**31 - 1


def check_index_range(height: int, width: int) -> None:
    """Refuse maps whose padded cell count does not fit the kernels' int32 indices."""
    if (height + 2) * (width + 2) > MAX_PADDED_CELLS:
        raise MapError(
            f"a {width}x{height} map is too large to plan on: (W + 2)(H + 2) must be at most "
            f"{MAX_PADDED_CELLS} cells (int32 indices); crop or downsample it"
        )


def as_grid(grid: OccupancyGrid | ArrayLike) -> OccupancyGrid:
    """An OccupancyGrid as is; a 2-D bool array (True = blocked) as a 1 m/cell grid."""
    out = grid if isinstance(grid, OccupancyGrid) else OccupancyGrid(np.asarray(grid))
    check_index_range(out.height, out.width)
    return out


def as_cell(name: str, value: object) -> Cell:
    """Validate an ``(x, y)`` pair of integers."""
    if type(value) is tuple and len(value) == 2 and type(value[0]) is int and type(value[1]) is int:
        return (value[0], value[1])  # the common case, without the general checks below
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | np.ndarray):
        raise ParameterError(f"{name} must be an (x, y) pair of integers, got {value!r}")
    items = list(value)
    if len(items) != 2:
        raise ParameterError(f"{name} must be an (x, y) pair of integers, got {value!r}")
    out: list[int] = []
    for item in items:
        if isinstance(item, bool):
            raise ParameterError(f"{name} must be an (x, y) pair of integers, got {value!r}")
        try:
            out.append(operator.index(item))
            continue
        except TypeError:
            pass
        if isinstance(item, float | np.floating) and math.isfinite(item) and item == int(item):
            out.append(int(item))
        else:
            raise ParameterError(f"{name} must be an (x, y) pair of integers, got {value!r}")
    return (out[0], out[1])


def check_endpoint(
    name: str,
    cell: Cell,
    grid: OccupancyGrid,
    blocked: NDArray[np.bool_],
    clearance: NDArray[np.float64] | None = None,
    min_clearance: float = 0.0,
    floor_label: str = "clearance, less than d_min",
    nav: NavigationMap | None = None,
) -> None:
    """Raise the typed error a bad start or goal deserves.

    ``floor_label`` says which distance ``clearance`` is and what the floor
    stands for ("clearance to the nearest obstacle edge, less than the robot
    radius 0.2 m"); ``nav``, the navigation map planned on, names the keep-out
    zone a blocked endpoint lies in.
    """
    x, y = cell
    if not grid.contains_cell(x, y):
        raise OutOfBoundsError(
            f"{name} cell ({x}, {y}) is outside the {grid.width}x{grid.height} map "
            f"(valid x 0..{grid.width - 1}, y 0..{grid.height - 1})"
        )
    if blocked[y, x]:
        if nav is not None:
            why = nav.describe_blocked(x, y)
        elif grid.occupied[y, x]:
            why = "an occupied cell"
        else:
            why = "an unknown cell (unknown='obstacle')"
        raise CellBlockedError(f"{name} cell ({x}, {y}) is {why}")
    if clearance is not None and min_clearance > 0.0 and clearance[y, x] < min_clearance:
        head, _, tail = floor_label.partition(", ")
        raise InsufficientClearanceError(
            f"{name} cell ({x}, {y}) has {head} {clearance[y, x]:.4g} cells, {tail} "
            f"({min_clearance:.4g} cells)"
        )


def check_connectivity(connectivity: object) -> Connectivity:
    if connectivity not in CONNECTIVITIES or isinstance(connectivity, bool):
        raise ParameterError(f"connectivity must be 4 or 8, got {connectivity!r}")
    return 8 if connectivity == 8 else 4


def check_budget(max_expansions: int | None) -> int:
    out = _validate.positive_int("max_expansions", max_expansions, allow_none=True)
    return NO_LIMIT if out is None else out


@dataclass(frozen=True)
class Request:
    """A validated query: the grid, its blocked mask, the endpoints and the budget."""

    grid: OccupancyGrid
    blocked: NDArray[np.bool_]
    start: Cell
    goal: Cell
    budget: int


def validate_request(
    grid_in: OccupancyGrid | ArrayLike,
    start: object,
    goal: object,
    *,
    unknown: UnknownPolicy,
    max_expansions: int | None,
    clearance: NDArray[np.float64] | None = None,
    min_clearance: float = 0.0,
) -> Request:
    """Check every part of a query once, raising the typed error each deserves."""
    grid = as_grid(grid_in)
    budget = check_budget(max_expansions)
    s = as_cell("start", start)
    t = as_cell("goal", goal)
    blocked = grid.blocked(unknown)
    check_endpoint("start", s, grid, blocked, clearance, min_clearance)
    check_endpoint("goal", t, grid, blocked, clearance, min_clearance)
    return Request(grid, blocked, s, t, budget)


@dataclass(frozen=True)
class Neighbourhood:
    """Offset tables of one connectivity on a padded grid of width ``width_p``."""

    offsets: NDArray[np.int64]
    move_dx: NDArray[np.int64]
    move_dy: NDArray[np.int64]
    step_len: NDArray[np.float64]
    corner_a: NDArray[np.int64]
    corner_b: NDArray[np.int64]


def neighbourhood(width_p: int, connectivity: Connectivity, corner_cutting: bool) -> Neighbourhood:
    moves = _ORDER_8 if connectivity == 8 else _ORDER_8[:4]
    offsets = np.array([dy * width_p + dx for dx, dy in moves], dtype=np.int64)
    step_len = np.array([SQRT2 if dx and dy else 1.0 for dx, dy in moves], dtype=np.float64)
    corner_a = np.zeros(len(moves), dtype=np.int64)
    corner_b = np.zeros(len(moves), dtype=np.int64)
    if not corner_cutting:
        for k, (dx, dy) in enumerate(moves):
            if dx and dy:
                corner_a[k] = dx
                corner_b[k] = dy * width_p
    move_dx = np.array([dx for dx, _ in moves], dtype=np.int64)
    move_dy = np.array([dy for _, dy in moves], dtype=np.int64)
    return Neighbourhood(offsets, move_dx, move_dy, step_len, corner_a, corner_b)


def pad(values: NDArray[Any], fill: float, dtype: type[np.generic]) -> NDArray[Any]:
    """Flat copy of a (H, W) array with a one-cell ring of ``fill``."""
    out = padded_full(values.shape, fill, dtype)
    interior(out, values.shape)[...] = values
    return out


def padded_full(shape: tuple[int, ...], fill: float, dtype: type[np.generic]) -> NDArray[Any]:
    """Flat ``(H + 2) * (W + 2)`` array of ``fill``, the padded layout of a (H, W) grid."""
    h, w = shape
    if fill == 0:
        # calloc'd: pages the caller never writes (the ring) cost nothing.
        return np.zeros((h + 2) * (w + 2), dtype=dtype)
    return np.full((h + 2) * (w + 2), fill, dtype=dtype)


def interior(padded: NDArray[Any], shape: tuple[int, ...]) -> NDArray[Any]:
    """The (H, W) view of the map's cells inside a flat padded array."""
    h, w = shape
    return padded.reshape(h + 2, w + 2)[1:-1, 1:-1]


def flat(cell: Cell, width_p: int) -> int:
    return (cell[1] + 1) * width_p + (cell[0] + 1)


def path_length_cells(path: NDArray[np.int64]) -> float:
    """Sum of Euclidean step lengths of an (N, 2) cell path, in cells."""
    if len(path) < 2:
        return 0.0
    steps = np.abs(np.diff(path, axis=0))
    diagonal = int(np.count_nonzero(steps.sum(axis=1) == 2))
    straight = len(steps) - diagonal
    return straight + diagonal * SQRT2


def make_result(
    *,
    grid: OccupancyGrid,
    planner: str,
    status_code: int,
    expansions: int,
    parent: NDArray[np.int32],
    goal_flat: int,
    width_p: int,
    cost: float,
    started: float,
    clearance_ms: float,
    optimal: bool,
    extra_ms: float = 0.0,
) -> PlanResult:
    status = _STATUS[status_code]
    if status is PlanStatus.FOUND:
        path, world, diagonal = _kernels.trace_path_world(
            parent, goal_flat, width_p, grid.origin_x_m, grid.origin_y_m, grid.resolution_m
        )
        # As path_length_cells counts it: straight steps + diagonal ones × √2.
        length = (len(path) - 1 - diagonal) + diagonal * SQRT2
    else:
        path = np.empty((0, 2), dtype=np.int64)
        world = np.empty((0, 2), dtype=np.float64)
        cost = math.inf
        length = math.inf
    time_ms = (time.perf_counter() - started) * 1e3 + extra_ms
    path.setflags(write=False)
    world.setflags(write=False)
    return PlanResult(
        status=status,
        path_cells=path,
        path_world_m=world,
        cost=float(cost),
        length_cells=length,
        length_m=length * grid.resolution_m,
        expansions=int(expansions),
        time_ms=time_ms,
        clearance_ms=clearance_ms,
        planner=planner,
        optimal=optimal and status is PlanStatus.FOUND,
    )
