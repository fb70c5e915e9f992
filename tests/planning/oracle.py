"""Slow, obviously correct reference searches for the planning kernels."""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Callable, Iterator

import numpy as np

SQRT2 = math.sqrt(2.0)
Cell = tuple[int, int]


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


def bfs_steps(grid: np.ndarray, start: Cell, goal: Cell, connectivity: int = 8) -> float:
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
