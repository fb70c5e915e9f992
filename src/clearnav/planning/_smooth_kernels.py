"""Compiled path smoothers: line-of-sight shortcuts and a clearance-constrained elastic band.

Coordinates are cells (cell ``(i, j)``'s centre at ``(i, j)``); the map comes as
the inputs of :mod:`clearnav.grid._segment_kernels`. Every change a smoother makes
is checked there exactly: a point or segment is accepted only when all of it keeps
``floor - _EPS`` cells, so the floor holds along the whole smoothed path up to
float rounding, whatever the smoothing weights.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from clearnav.grid._segment_kernels import point_value, segment_min

__all__ = ["elastic", "shortcut"]

# Rounding allowance on the floor, cells: the grid path's cells sit exactly on it.
_EPS = 1e-9
# Sweeps without a 1 % drop in the summed moves after which the band has settled.
_STALL = 20
# Step halvings tried when a proposed move would break the floor.
_BACKTRACKS = 2


@njit(cache=True, nogil=True)
def _clear(ax: float, ay: float, bx: float, by: float, pad: NDArray[np.bool_],
           value: NDArray[np.float64], edges: bool, floor: float) -> bool:  # fmt: skip
    limit = floor - _EPS
    return segment_min(ax, ay, bx, by, pad, value, edges, floor, limit) >= limit


@njit(cache=True, nogil=True)
def shortcut(
    xs: NDArray[np.float64],
    ys: NDArray[np.float64],
    pad: NDArray[np.bool_],
    value: NDArray[np.float64],
    edges: bool,
    floor: float,
) -> NDArray[np.int64]:
    """Indices of the vertices kept by greedy line-of-sight shortcutting.

    From each kept vertex the farthest later vertex that a straight segment reaches
    while keeping ``floor`` is found by galloping (1, 2, 4... ahead) then bisecting
    between the last reach and the first miss; the next vertex is always kept, so
    the result is a sub-sequence of the input with the same ends.
    """
    n = xs.shape[0]
    out = np.empty(n, dtype=np.int64)
    out[0] = 0
    m = 1
    i = 0
    while i < n - 1:
        good = i + 1
        step = 1
        bad = n
        while True:
            k = i + 1 + step
            if k >= n:
                k = n - 1
            if k <= good:
                break
            if _clear(xs[i], ys[i], xs[k], ys[k], pad, value, edges, floor):
                good = k
                if k == n - 1:
                    break
                step *= 2
            else:
                bad = k
                break
        while bad - good > 1:
            mid = (good + bad) // 2
            if _clear(xs[i], ys[i], xs[mid], ys[mid], pad, value, edges, floor):
                good = mid
            else:
                bad = mid
        out[m] = good
        m += 1
        i = good
    return out[:m]


@njit(cache=True, nogil=True)
def _interpolated(px: float, py: float, value: NDArray[np.float64]) -> tuple[float, float, float]:
    """Bilinear clearance at a point from the exact values at the cell centres, and its gradient.

    Drives the clearance term only (the floor is checked exactly elsewhere); -1
    where a surrounding centre has no finite value (nothing blocked) or lies off
    the map.
    """
    h, w = value.shape
    i = math.floor(px)
    j = math.floor(py)
    if i < 0 or j < 0 or i + 1 >= w or j + 1 >= h:
        return -1.0, 0.0, 0.0
    fx = px - i
    fy = py - j
    v00 = value[j, i]
    v10 = value[j, i + 1]
    v01 = value[j + 1, i]
    v11 = value[j + 1, i + 1]
    if max(v00, v10, v01, v11) == np.inf:
        return -1.0, 0.0, 0.0
    v = (v00 * (1 - fx) + v10 * fx) * (1 - fy) + (v01 * (1 - fx) + v11 * fx) * fy
    gx = (v10 - v00) * (1 - fy) + (v11 - v01) * fy
    gy = (v01 - v00) * (1 - fx) + (v11 - v10) * fx
    return v, gx, gy


@njit(cache=True, nogil=True)
def _move(
    x: NDArray[np.float64],
    y: NDArray[np.float64],
    i: int,
    gx: float,
    gy: float,
    pad: NDArray[np.bool_],
    value: NDArray[np.float64],
    edges: bool,
    floor: float,
) -> float:
    """Move point i by (gx, gy), halving the step until the point and both its segments
    keep the floor; the squared distance moved (0 when no step fits)."""
    limit = floor - _EPS
    for _ in range(_BACKTRACKS + 1):
        nx = x[i] + gx
        ny = y[i] + gy
        if (point_value(nx, ny, pad, value, edges, floor) >= limit
                and _clear(x[i - 1], y[i - 1], nx, ny, pad, value, edges, floor)
                and _clear(nx, ny, x[i + 1], y[i + 1], pad, value, edges, floor)):  # fmt: skip
            x[i] = nx
            y[i] = ny
            return gx * gx + gy * gy
        gx *= 0.5
        gy *= 0.5
    return 0.0


@njit(cache=True, nogil=True)
def turning_curvature(x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
    """Curvature at each interior vertex: turning angle / mean length of its two segments.

    Length n (0 at the ends and where a segment has zero length), 1/cells.
    """
    n = x.shape[0]
    out = np.zeros(n)
    for i in range(1, n - 1):
        ax = x[i] - x[i - 1]
        ay = y[i] - y[i - 1]
        bx = x[i + 1] - x[i]
        by = y[i + 1] - y[i]
        la = math.hypot(ax, ay)
        lb = math.hypot(bx, by)
        if la == 0.0 or lb == 0.0:
            continue
        angle = abs(math.atan2(ax * by - ay * bx, ax * bx + ay * by))
        out[i] = angle / (0.5 * (la + lb))
    return out


@njit(cache=True, nogil=True)
def elastic(
    data_x: NDArray[np.float64],
    data_y: NDArray[np.float64],
    target: NDArray[np.float64],
    pad: NDArray[np.bool_],
    value: NDArray[np.float64],
    edges: bool,
    floor: float,
    w_data: float,
    w_smooth: float,
    w_clearance: float,
    max_iterations: int,
    tolerance: float,
    max_curvature: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    """Smooth a polyline in place of Nav2's Simple Smoother, under the exact clearance floor.

    Gauss-Seidel sweeps over the interior points: each moves by
    ``w_data·(data - x) + w_smooth·(prev + next - 2x)`` plus, where its clearance has
    fallen below ``target`` (the clearance of its grid cell), ``w_clearance·(target
    - clearance)`` up the clearance gradient (both interpolated bilinearly from the
    exact values at the cell centres: this term only steers). A move that would bring the point or
    either of its segments below ``floor`` is halved up to twice, then dropped.
    Sweeps stop when the summed squared moves fall below ``tolerance`` (cells²),
    have not shrunk for 20 sweeps, or after ``max_iterations``. With ``max_curvature`` > 0, points still turning
    sharper than it (1/cells) get up to ``max_iterations`` further sweeps of the
    smoothness term alone over their neighbourhood, which straightens them as far
    as the floor allows. Returns the smoothed x, y and the sweeps done.
    """
    n = data_x.shape[0]
    x = data_x.copy()
    y = data_y.copy()
    sweeps = 0
    if n < 3:
        return x, y, sweeps
    best = np.inf
    stale = 0
    for _ in range(max_iterations):
        sweeps += 1
        change = 0.0
        for i in range(1, n - 1):
            gx = w_data * (data_x[i] - x[i]) + w_smooth * (x[i - 1] + x[i + 1] - 2.0 * x[i])
            gy = w_data * (data_y[i] - y[i]) + w_smooth * (y[i - 1] + y[i + 1] - 2.0 * y[i])
            if w_clearance > 0.0:
                v, dx, dy = _interpolated(x[i], y[i], value)
                if 0.0 <= v < target[i]:
                    gx += w_clearance * (target[i] - v) * dx
                    gy += w_clearance * (target[i] - v) * dy
            if gx * gx + gy * gy < 1e-24:
                continue
            change += _move(x, y, i, gx, gy, pad, value, edges, floor)
        if change < tolerance:
            break
        # Where the clearance term meets a ridge of the clearance map, points can
        # settle into a small cycle instead of a fixed point: stop once the moves
        # have not shrunk by 1 % in _STALL sweeps.
        if change < 0.99 * best:
            best = change
            stale = 0
        else:
            stale += 1
            if stale >= _STALL:
                break
    if max_curvature > 0.0:
        for _ in range(max_iterations):
            kappa = turning_curvature(x, y)
            worst = 0.0
            for i in range(n):
                worst = max(worst, kappa[i])
            if worst <= max_curvature:
                break
            sweeps += 1
            change = 0.0
            for i in range(1, n - 1):
                lo = max(i - 2, 1)
                hi = min(i + 2, n - 2)
                sharp = False
                for k in range(lo, hi + 1):
                    if kappa[k] > max_curvature:
                        sharp = True
                if not sharp:
                    continue
                gx = w_smooth * (x[i - 1] + x[i + 1] - 2.0 * x[i])
                gy = w_smooth * (y[i - 1] + y[i + 1] - 2.0 * y[i])
                change += _move(x, y, i, gx, gy, pad, value, edges, floor)
            if change < tolerance:
                break
    return x, y, sweeps
