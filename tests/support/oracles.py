"""Slow, obviously correct oracles for the compiled kernels.

Two families: distance fields for the ``clearnav.grid`` kernels (every cell's
distance to the nearest blocked cell) and reference searches for the
``clearnav.planning`` kernels (one start, one goal). Grids are (H, W) bool
arrays indexed ``[y, x]``, True = blocked; cells are (x, y).
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections import deque
from collections.abc import Callable, Iterator

import numpy as np
from numpy.typing import NDArray

SQRT2 = math.sqrt(2.0)
Cell = tuple[int, int]

# --- distance fields (clearnav.grid) ---------------------------------------------------


def _min_over_blocked(
    blocked: NDArray[np.bool_],
    distance: Callable[[NDArray[np.int64], NDArray[np.int64]], NDArray[np.floating | np.integer]],
) -> NDArray[np.float64]:
    """min over blocked cells (sx, sy) of ``distance(x - sx, y - sy)`` at every cell (x, y).

    inf where no cell is blocked. O(cells²): one whole-grid evaluation per blocked cell.
    """
    h, w = blocked.shape
    ys, xs = np.mgrid[0:h, 0:w]
    out = np.full((h, w), math.inf)
    for sy, sx in zip(*np.nonzero(blocked), strict=True):
        np.minimum(out, distance(xs - sx, ys - sy), out=out)
    return out


def brute_force_euclidean(blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Centre-to-centre distance to the nearest blocked cell; inf if none. O(cells²)."""
    return _min_over_blocked(blocked, np.hypot)


def brute_force_squared_euclidean(blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Like :func:`brute_force_euclidean`, squared and exact in integers."""
    return _min_over_blocked(blocked, lambda dx, dy: dx**2 + dy**2)


def point_to_squares(
    points: NDArray[np.float64], blocked: NDArray[np.bool_]
) -> NDArray[np.float64]:
    """Exact distance from each (x, y) point, shape (N, 2), to the union of blocked squares.

    Cell (x, y) is the closed unit square centred on (x, y); inf when none is blocked.
    """
    ys, xs = np.nonzero(blocked)
    out = np.full(points.shape[0], math.inf)
    if xs.size == 0:
        return out
    for start in range(0, points.shape[0], 4096):
        chunk = points[start : start + 4096]
        gap_x = np.maximum(np.abs(chunk[:, :1] - xs[None, :]) - 0.5, 0.0)
        gap_y = np.maximum(np.abs(chunk[:, 1:] - ys[None, :]) - 0.5, 0.0)
        out[start : start + 4096] = np.hypot(gap_x, gap_y).min(axis=1)
    return out


def brute_force_edge_distance(blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Distance from each cell centre to the nearest blocked cell's square; inf if none."""
    h, w = blocked.shape
    ys, xs = np.mgrid[0:h, 0:w]
    centres = np.stack([xs.ravel(), ys.ravel()], axis=1).astype(np.float64)
    return point_to_squares(centres, blocked).reshape(h, w)


def brute_force_squared_edge_half_cells(blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Like :func:`brute_force_edge_distance`, squared and in half cells: exact integers."""

    def squared_gap(dx: NDArray[np.int64], dy: NDArray[np.int64]) -> NDArray[np.int64]:
        # A square |d| cells away has its near edge 2|d| - 1 half cells away, 0 if d = 0.
        gap_x, gap_y = np.maximum(2 * np.abs(dx) - 1, 0), np.maximum(2 * np.abs(dy) - 1, 0)
        out: NDArray[np.int64] = gap_x**2 + gap_y**2
        return out

    return _min_over_blocked(blocked, squared_gap)


def bfs_obstacle_steps(blocked: NDArray[np.bool_], connectivity: int) -> NDArray[np.float64]:
    """Steps from each cell to the nearest blocked cell: textbook multi-source BFS with a deque.

    inf where no blocked cell is reachable.
    """
    h, w = blocked.shape
    steps = [(1, 0), (-1, 0), (0, 1), (0, -1)]
    if connectivity == 8:
        steps += [(1, 1), (1, -1), (-1, 1), (-1, -1)]
    out = np.full((h, w), math.inf)
    queue: deque[tuple[int, int]] = deque()
    for y, x in zip(*np.nonzero(blocked), strict=True):
        out[y, x] = 0.0
        queue.append((int(x), int(y)))
    while queue:
        x, y = queue.popleft()
        for dx, dy in steps:
            nx, ny = x + dx, y + dy
            if 0 <= nx < w and 0 <= ny < h and out[ny, nx] == math.inf:
                out[ny, nx] = out[y, x] + 1.0
                queue.append((nx, ny))
    return out


def border_distance(h: int, w: int) -> NDArray[np.float64]:
    """Distance of each cell to the ring just outside an empty (H, W) map, any metric.

    To the ring's squares (the edge distance) it is half a cell less.
    """
    ys, xs = np.mgrid[0:h, 0:w]
    out: NDArray[np.float64] = np.minimum.reduce([xs + 1, ys + 1, w - xs, h - ys]).astype(
        np.float64
    )
    return out


# --- searches (clearnav.planning) -------------------------------------------------------


def moves(
    grid: np.ndarray, cell: Cell, connectivity: int, corner_cutting: bool
) -> Iterator[tuple[Cell, float]]:
    """Legal moves out of ``cell`` with their lengths; ``grid`` True = blocked."""
    h, w = grid.shape
    x, y = cell
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            if (dx, dy) == (0, 0) or (connectivity == 4 and dx and dy):
                continue
            nx, ny = x + dx, y + dy
            if not (0 <= nx < w and 0 <= ny < h) or grid[ny, nx]:
                continue
            if dx and dy and not corner_cutting and (grid[y, nx] or grid[ny, x]):
                continue
            yield (nx, ny), (SQRT2 if dx and dy else 1.0)


def dijkstra_cost(
    grid: np.ndarray,
    start: Cell,
    goal: Cell,
    *,
    connectivity: int = 8,
    corner_cutting: bool = False,
    cell_multiplier: Callable[[Cell], float] | None = None,
) -> float:
    """Minimum path cost; entering cell c costs length × cell_multiplier(c)."""
    best = {start: 0.0}
    heap = [(0.0, start)]
    done: set[Cell] = set()
    while heap:
        d, cell = heapq.heappop(heap)
        if cell in done:
            continue
        if cell == goal:
            return d
        done.add(cell)
        for nb, length in moves(grid, cell, connectivity, corner_cutting):
            step = length * (cell_multiplier(nb) if cell_multiplier else 1.0)
            if d + step < best.get(nb, math.inf):
                best[nb] = d + step
                heapq.heappush(heap, (d + step, nb))
    return math.inf


def bfs_path_steps(grid: np.ndarray, start: Cell, goal: Cell, connectivity: int = 8) -> float:
    """Fewest steps from start to goal (no corner cutting), inf if unreachable."""
    frontier = [start]
    seen = {start}
    steps = 0
    while frontier:
        if goal in frontier:
            return float(steps)
        nxt = []
        for cell in frontier:
            for nb, _ in moves(grid, cell, connectivity, False):
                if nb not in seen:
                    seen.add(nb)
                    nxt.append(nb)
        frontier = nxt
        steps += 1
    return math.inf


def path_is_legal(
    grid: np.ndarray, path: np.ndarray, connectivity: int = 8, corner_cutting: bool = False
) -> bool:
    """Every step a legal move of the given connectivity, every cell free."""
    cells = [tuple(int(v) for v in c) for c in path]
    if any(grid[y, x] for x, y in cells):
        return False
    for a, b in itertools.pairwise(cells):
        if b not in {nb for nb, _ in moves(grid, a, connectivity, corner_cutting)}:
            return False
    return True


# --- start and goal escape (clearnav.planning.escape) ------------------------------------


def brute_force_escape(
    blocked: NDArray[np.bool_],
    floor_distance: NDArray[np.float64],
    floor_cells: float,
    resolution_m: float,
    cell: Cell,
    bound_m: float,
) -> Cell | None:
    """The nearest cell where the robot fits, reachable by axis steps over free cells.

    A BFS over the free cells of the bound's square around ``cell``, then the nearest of
    those with ``floor_distance >= floor_cells`` within ``bound_m`` (ties: lowest y, then
    x); None when there is none.
    """
    x, y = cell
    r = math.floor(bound_m / resolution_m + 1e-9)
    h, w = blocked.shape
    inside = {(cx, cy) for cx in range(max(0, x - r), min(w, x + r + 1))
              for cy in range(max(0, y - r), min(h, y + r + 1))}  # fmt: skip
    seen = {(x, y)}
    todo = deque([(x, y)])
    while todo:
        cx, cy = todo.popleft()
        for nx, ny in ((cx + 1, cy), (cx - 1, cy), (cx, cy + 1), (cx, cy - 1)):
            if (nx, ny) in inside and (nx, ny) not in seen and not blocked[ny, nx]:
                seen.add((nx, ny))
                todo.append((nx, ny))
    fits = [(math.hypot(cx - x, cy - y), cy, cx) for cx, cy in seen
            if floor_distance[cy, cx] >= floor_cells
            and math.hypot(cx - x, cy - y) * resolution_m <= bound_m + 1e-9]  # fmt: skip
    if not fits:
        return None
    _, cy, cx = min(fits)
    return cx, cy
