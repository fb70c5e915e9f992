"""Slow, obviously correct distance oracles for the compiled kernels."""

from __future__ import annotations

import math
from collections import deque

import numpy as np
from numpy.typing import NDArray


def brute_force_euclidean(blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    """min over blocked cells of the centre-to-centre distance; inf if none. O(cells²)."""
    h, w = blocked.shape
    out = np.full((h, w), math.inf)
    sources = [(int(x), int(y)) for y, x in zip(*np.nonzero(blocked), strict=True)]
    for y in range(h):
        for x in range(w):
            for sx, sy in sources:
                out[y, x] = min(out[y, x], math.hypot(x - sx, y - sy))
    return out


def brute_force_squared_euclidean(blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Like :func:`brute_force_euclidean`, squared and exact in integers."""
    h, w = blocked.shape
    out = np.full((h, w), math.inf)
    sources = [(int(x), int(y)) for y, x in zip(*np.nonzero(blocked), strict=True)]
    for y in range(h):
        for x in range(w):
            for sx, sy in sources:
                out[y, x] = min(out[y, x], (x - sx) ** 2 + (y - sy) ** 2)
    return out


def bfs_steps(blocked: NDArray[np.bool_], connectivity: int) -> NDArray[np.float64]:
    """Textbook multi-source BFS with a deque; inf where no blocked cell is reachable."""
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
    """Distance of each cell to the ring just outside an empty (H, W) map, any metric."""
    ys, xs = np.mgrid[0:h, 0:w]
    out: NDArray[np.float64] = np.minimum.reduce([xs + 1, ys + 1, w - xs, h - ys]).astype(
        np.float64
    )
    return out
