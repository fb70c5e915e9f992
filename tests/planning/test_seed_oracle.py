"""The seed kernel against a plain heapq transcription of the paper's algorithm.

The oracle below is written from the description in PAPER.md §2 (it is not the
paper's code): tuples ``(f, (x, y))`` in :mod:`heapq`, dict g-scores, a closed set
with lazy deletion and a relax test that ignores the closed set.
"""

from __future__ import annotations

import heapq
import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from clearnav.planning import seed_clearance_astar, seed_clearance_map
from tests.support.strategies import grids_with_endpoints

ORDER = ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))


def paper_style_search(
    grid: np.ndarray, dist: np.ndarray, start: tuple[int, int], goal: tuple[int, int], lam: float
) -> list[tuple[int, int]] | None:
    h, w = grid.shape
    g = {start: 0.0}
    parent: dict[tuple[int, int], tuple[int, int]] = {}
    closed: set[tuple[int, int]] = set()
    heap = [(0.0, start)]
    while heap:
        _, cur = heapq.heappop(heap)
        if cur in closed:
            continue
        if cur == goal:
            path = [cur]
            while path[-1] in parent:
                path.append(parent[path[-1]])
            return path[::-1]
        closed.add(cur)
        x, y = cur
        for dx, dy in ORDER:
            nx, ny = x + dx, y + dy
            if not (0 <= nx < w and 0 <= ny < h) or grid[ny, nx]:
                continue
            if dx and dy and (grid[y, nx] or grid[ny, x]):
                continue
            tentative = g[cur] + (math.sqrt(2) if dx and dy else 1.0)
            if tentative < g.get((nx, ny), math.inf):
                g[(nx, ny)] = tentative
                parent[(nx, ny)] = cur
                f = tentative + math.sqrt((nx - goal[0]) ** 2 + (ny - goal[1]) ** 2)
                f += lam / (dist[ny, nx] + 1)
                heapq.heappush(heap, (f, (nx, ny)))
    return None


@given(grids_with_endpoints(max_side=16), st.sampled_from([0.0, 2.0, 6.0, 10.0]))
def test_seed_kernel_matches_the_paper_style_oracle(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], lam: float
) -> None:
    grid, start, goal = case
    cmap = seed_clearance_map(grid)
    expected = paper_style_search(grid, cmap.distance_cells, start, goal, lam)
    r = seed_clearance_astar(grid, start, goal, weight=lam, clearance=cmap)
    if expected is None:
        assert not r.found
    else:
        assert [tuple(c) for c in r.path_cells.tolist()] == expected
