"""Compiled kernels for exact clearance of points and segments off the cell centres.

Coordinates are in cells with cell ``(i, j)``'s centre at ``(i, j)``: its square
spans ``[i - 0.5, i + 0.5] × [j - 0.5, j + 0.5]``. The inputs, checked by
:mod:`clearnav.grid.continuous`:

- ``blocked_pad``: (H + 2, W + 2) bool, the blocked cells padded by one ring that
  is blocked when the map edge is an obstacle (``blocked_pad[j + 1, i + 1]`` is
  cell ``(i, j)``);
- ``centre_value``: (H, W) float64, the exact value at every cell centre: the
  distance to the nearest blocked square (``edges``) or blocked centre (not
  ``edges``), ring included; ``inf`` when nothing is blocked.

Every value is exact; the lookups only decide where exact work is needed. The
distance to a closed set is 1-Lipschitz, so the value at a point ``p`` whose
nearest cell centre is ``c`` lies in ``centre_value[c] ± |p - c|``; along a piece
of length ``l`` whose ends have lower bounds ``a`` and ``b`` it is at least
``(a + b - l) / 2``. Pieces whose bound clears the threshold are skipped; the
others are measured exactly against the blocked squares (or centres) near them.
The distance between a segment and a square is 0 when they meet (Liang-Barsky
clipping), else the least of its ends to the square and the square's corners to
the segment: for disjoint convex polygons the minimum joins a vertex to an edge.

Points outside the map (beyond the outer edges of its border cells) are invalid:
their value is -1.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["point_value", "polyline_samples", "segment_min"]

# Length of the pieces a segment is cut into, cells: short enough that a piece's
# Lipschitz bound is close to its exact minimum, so few pieces need exact work.
_PIECE = 0.5
# Half a cell diagonal: a square whose centre is farther than r + this from a point
# is farther than r from it.
_HALF_DIAG = 0.7071067811865476


@njit(cache=True, nogil=True)
def _nearest_centre(px: float, py: float, w: int, h: int) -> tuple[int, int]:
    cx = min(max(math.floor(px + 0.5), 0), w - 1)
    cy = min(max(math.floor(py + 0.5), 0), h - 1)
    return cx, cy


@njit(cache=True, nogil=True)
def _inside(px: float, py: float, w: int, h: int) -> bool:
    return -0.5 <= px <= w - 0.5 and -0.5 <= py <= h - 0.5


@njit(cache=True, nogil=True)
def _point_segment(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    dx = bx - ax
    dy = by - ay
    ll = dx * dx + dy * dy
    t = 0.0
    if ll > 0.0:
        t = min(max(((px - ax) * dx + (py - ay) * dy) / ll, 0.0), 1.0)
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy))


@njit(cache=True, nogil=True)
def _point_square(px: float, py: float, i: int, j: int) -> float:
    dx = max(abs(px - i) - 0.5, 0.0)
    dy = max(abs(py - j) - 0.5, 0.0)
    return math.hypot(dx, dy)


@njit(cache=True, nogil=True)
def _meets_square(ax: float, ay: float, bx: float, by: float, i: int, j: int) -> bool:
    """Whether the segment meets the closed square of cell (i, j) (Liang-Barsky)."""
    dx = bx - ax
    dy = by - ay
    t0 = 0.0
    t1 = 1.0
    for k in range(4):
        if k == 0:
            p, q = -dx, ax - (i - 0.5)
        elif k == 1:
            p, q = dx, (i + 0.5) - ax
        elif k == 2:
            p, q = -dy, ay - (j - 0.5)
        else:
            p, q = dy, (j + 0.5) - ay
        if p == 0.0:
            if q < 0.0:
                return False
        else:
            r = q / p
            if p < 0.0:
                t0 = max(t0, r)
            else:
                t1 = min(t1, r)
            if t0 > t1:
                return False
    return True


@njit(cache=True, nogil=True)
def _segment_square(ax: float, ay: float, bx: float, by: float, i: int, j: int) -> float:
    if _meets_square(ax, ay, bx, by, i, j):
        return 0.0
    d = min(_point_square(ax, ay, i, j), _point_square(bx, by, i, j))
    for sx in (-0.5, 0.5):
        for sy in (-0.5, 0.5):
            d = min(d, _point_segment(i + sx, j + sy, ax, ay, bx, by))
    return d


@njit(cache=True, nogil=True)
def _window_min(
    ax: float,
    ay: float,
    bx: float,
    by: float,
    reach: float,
    best: float,
    blocked_pad: NDArray[np.bool_],
    edges: bool,
) -> float:
    """Least distance from the segment to the blocked squares (centres) within ``reach``
    of its midpoint, or ``best`` when none is nearer."""
    h = blocked_pad.shape[0] - 2
    w = blocked_pad.shape[1] - 2
    mx = 0.5 * (ax + bx)
    my = 0.5 * (ay + by)
    i0 = max(math.floor(mx - reach), -1)
    i1 = min(math.ceil(mx + reach), w)
    j0 = max(math.floor(my - reach), -1)
    j1 = min(math.ceil(my + reach), h)
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            if not blocked_pad[j + 1, i + 1]:
                continue
            if edges:
                d = _segment_square(ax, ay, bx, by, i, j)
            else:
                d = _point_segment(float(i), float(j), ax, ay, bx, by)
            if d < best:
                best = d
    return best


@njit(cache=True, nogil=True)
def point_value(
    px: float, py: float, blocked_pad: NDArray[np.bool_], centre_value: NDArray[np.float64],
    edges: bool, below: float,
) -> float:  # fmt: skip
    """Exact value at a point if it is < ``below``, else a number >= ``below``; -1 outside."""
    h, w = centre_value.shape
    if not _inside(px, py, w, h):
        return -1.0
    cx, cy = _nearest_centre(px, py, w, h)
    base = centre_value[cy, cx]
    if base == np.inf:
        return min(below, np.inf)
    off = math.hypot(px - cx, py - cy)
    if base - off >= below:  # the Lipschitz bound already clears it
        return below
    best = min(base + off, below)
    return _window_min(px, py, px, py, best + _HALF_DIAG, best, blocked_pad, edges)


@njit(cache=True, nogil=True)
def _lower(px: float, py: float, centre_value: NDArray[np.float64]) -> float:
    h, w = centre_value.shape
    cx, cy = _nearest_centre(px, py, w, h)
    return float(centre_value[cy, cx]) - math.hypot(px - cx, py - cy)


@njit(cache=True, nogil=True)
def _upper(px: float, py: float, centre_value: NDArray[np.float64]) -> float:
    h, w = centre_value.shape
    cx, cy = _nearest_centre(px, py, w, h)
    return float(centre_value[cy, cx]) + math.hypot(px - cx, py - cy)


@njit(cache=True, nogil=True)
def segment_min(
    ax: float,
    ay: float,
    bx: float,
    by: float,
    blocked_pad: NDArray[np.bool_],
    centre_value: NDArray[np.float64],
    edges: bool,
    below: float,
    stop: float,
) -> float:
    """Exact least value along the segment a-b if it is < ``below``, else a number >= ``below``.

    Returns as soon as a value < ``stop`` is found (a check that has already
    failed); -1 when an end lies outside the map (the map is convex, so a segment
    between two inside points stays inside).
    """
    h, w = centre_value.shape
    if not (_inside(ax, ay, w, h) and _inside(bx, by, w, h)):
        return -1.0
    length = math.hypot(bx - ax, by - ay)
    n = max(1, math.ceil(length / _PIECE))
    step_x = (bx - ax) / n
    step_y = (by - ay) / n
    piece = length / n
    best = below
    for k in range(n + 1):
        best = min(best, _upper(ax + k * step_x, ay + k * step_y, centre_value))
    low0 = _lower(ax, ay, centre_value)
    for k in range(n):
        x0 = ax + k * step_x
        y0 = ay + k * step_y
        x1 = ax + (k + 1) * step_x
        y1 = ay + (k + 1) * step_y
        low1 = _lower(x1, y1, centre_value)
        bound = 0.5 * (low0 + low1 - piece)
        low0 = low1
        if bound >= best:
            continue
        mx = 0.5 * (x0 + x1)
        my = 0.5 * (y0 + y1)
        near = min(best, _upper(mx, my, centre_value))
        reach = near + 0.5 * piece + (_HALF_DIAG if edges else 0.0)
        best = _window_min(x0, y0, x1, y1, reach, best, blocked_pad, edges)
        if best < stop:
            return best
    return best


@njit(cache=True, nogil=True)
def polyline_samples(
    xs: NDArray[np.float64],
    ys: NDArray[np.float64],
    blocked_pad: NDArray[np.bool_],
    centre_value: NDArray[np.float64],
    edges: bool,
    spacing: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Exact values at evenly spaced points of a polyline, with trapezoid arc-length weights.

    Each segment of length l is sampled at ``ceil(l / spacing) + 1`` evenly spaced
    points (shared ends counted once); ``sum(values · weights) / sum(weights)`` is
    the trapezoid-rule mean over arc length. A polyline of zero length gives its
    first point with weight 1.
    """
    n = xs.shape[0]
    counts = np.zeros(n, dtype=np.int64)
    total = 1
    for s in range(n - 1):
        seg = math.hypot(xs[s + 1] - xs[s], ys[s + 1] - ys[s])
        if seg > 0.0:
            counts[s] = max(1, math.ceil(seg / spacing))
            total += counts[s]
    values = np.empty(total)
    weights = np.zeros(total)
    values[0] = point_value(xs[0], ys[0], blocked_pad, centre_value, edges, np.inf)
    k = 0
    for s in range(n - 1):
        m = counts[s]
        if m == 0:
            continue
        seg = math.hypot(xs[s + 1] - xs[s], ys[s + 1] - ys[s])
        h = seg / m
        for q in range(1, m + 1):
            t = q / m
            values[k + 1] = point_value(xs[s] + t * (xs[s + 1] - xs[s]),
                                        ys[s] + t * (ys[s + 1] - ys[s]),
                                        blocked_pad, centre_value, edges, np.inf)  # fmt: skip
            weights[k] += 0.5 * h
            weights[k + 1] += 0.5 * h
            k += 1
    if k == 0:
        weights[0] = 1.0
    return values, weights
