"""Compiled kernels of the bottleneck report: saddles of the clearance along the axis, extents.

The only module of :mod:`clearnav.grid.passages` importing numba; the inputs are
validated there. With ``NUMBA_DISABLE_JIT=1`` the same code runs as plain Python.
"""

from __future__ import annotations

import heapq

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["farthest", "saddles"]

_DX = np.array([-1, 0, 1, -1, 1, -1, 0, 1], dtype=np.int64)
_DY = np.array([-1, -1, -1, 0, 0, 1, 1, 1], dtype=np.int64)


@njit(cache=True)
def _find(parent: NDArray[np.int64], i: int) -> int:
    root = i
    while parent[root] != root:
        root = parent[root]
    while parent[i] != root:
        parent[i], i = root, parent[i]
    return root


@njit(cache=True)
def saddles(
    order: NDArray[np.int64],
    sections: NDArray[np.int32],
    n_sections: int,
    contacts: NDArray[np.int32],
    n_contacts: int,
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Where each narrow section joins two of its ends, adding its cells widest first.

    A union-find over the section cells and the contact clusters (the wider axis
    cells next to a section, one node per cluster, each an *end*). Cells are added
    in ``order``; a cell that joins two groups which both hold an end is a saddle
    of the clearance along the axis, the narrowest point of the best route between
    those ends. The last such cell of a section (the lowest saddle) is where some
    route between two of its ends must pass narrowest.

    Parameters
    ----------
    order : (N,) int64
        Flat indices ``y * W + x`` of every section cell, widest (largest body
        clearance) first, ties in a fixed order.
    sections : (H, W) int32
        1..n_sections on section cells, 0 elsewhere.
    n_sections : int
        Number of sections.
    contacts : (H, W) int32
        1..n_contacts on contact cells, 0 elsewhere; no cell is both.
    n_contacts : int
        Number of contact clusters.

    Returns
    -------
    joins : (n_sections + 1,) int64
        Saddles found per section (index 0 unused); 0 for a dead end.
    cell : (n_sections + 1,) int64
        Flat index of the last saddle per section, -1 when there is none.
    """
    H, W = sections.shape
    n = order.shape[0]
    # Nodes: 0..n_contacts-1 the clusters, then one per section cell in `order`.
    parent = np.arange(n_contacts + n, dtype=np.int64)
    has_end = np.zeros(n_contacts + n, dtype=np.bool_)
    has_end[:n_contacts] = True
    node = np.full(H * W, -1, dtype=np.int64)
    joins = np.zeros(n_sections + 1, dtype=np.int64)
    cell = np.full(n_sections + 1, -1, dtype=np.int64)
    for k in range(n):
        i = order[k]
        y = i // W
        x = i - y * W
        me = n_contacts + k
        node[i] = me
        s = sections[y, x]
        for d in range(8):
            nx = x + _DX[d]
            ny = y + _DY[d]
            if nx < 0 or ny < 0 or nx >= W or ny >= H:
                continue
            c = contacts[ny, nx]
            if c > 0:
                other = c - 1
            else:
                other = node[ny * W + nx]
                if other < 0:
                    continue
            ra = _find(parent, me)
            rb = _find(parent, other)
            if ra == rb:
                continue
            if has_end[ra] and has_end[rb]:
                joins[s] += 1
                cell[s] = i
            parent[rb] = ra
            has_end[ra] = has_end[ra] or has_end[rb]
    return joins, cell


@njit(cache=True)
def farthest(mask: NDArray[np.bool_], sx: int, sy: int) -> tuple[int, int, float]:
    """The cell of ``mask`` farthest from ``(sx, sy)`` along 8-connected steps inside it.

    Dijkstra with steps of 1 and sqrt(2) cells. Returns ``(x, y, distance)``; ties
    go to the cell settled first.
    """
    H, W = mask.shape
    dist = np.full(H * W, np.inf)
    start = sy * W + sx
    dist[start] = 0.0
    heap = [(0.0, start)]
    best = start
    best_d = 0.0
    diagonal = np.sqrt(2.0)
    while heap:
        d, i = heapq.heappop(heap)
        if d > dist[i]:
            continue
        if d > best_d:
            best, best_d = i, d
        y = i // W
        x = i - y * W
        for k in range(8):
            nx = x + _DX[k]
            ny = y + _DY[k]
            if nx < 0 or ny < 0 or nx >= W or ny >= H or not mask[ny, nx]:
                continue
            j = ny * W + nx
            nd = d + (1.0 if _DX[k] == 0 or _DY[k] == 0 else diagonal)
            if nd < dist[j]:
                dist[j] = nd
                heapq.heappush(heap, (nd, j))
    by = best // W
    return best - by * W, by, best_d
