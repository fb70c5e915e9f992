"""Compiled kernels of the medial axis: feature transform, axis marking, 8-connected labels.

The only module of :mod:`clearnav.grid.medial` and :mod:`clearnav.grid.passages`
importing numba. The kernels trust their input (C-contiguous arrays validated by
the public functions) and return fresh arrays.

With ``NUMBA_DISABLE_JIT=1`` the same code runs as plain Python; the tests check
both agree.

References
----------
P. F. Felzenszwalb and D. P. Huttenlocher, "Distance Transforms of Sampled
Functions", Theory of Computing 8(19), 2012 (the feature transform is their
transform keeping the argmin). W. H. Hesselink and J. B. T. M. Roerdink,
"Euclidean Skeletons of Digital Image and Volume Data in Linear Time by the
Integer Medial Axis Transform", IEEE TPAMI 30(12), 2008 (the marking rule).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from clearnav.grid._distance_kernels import lower_envelope

__all__ = ["feature_transform", "label8", "mark_axis"]


@njit(cache=True)
def _column_features(blocked: NDArray[np.bool_], fy: NDArray[np.int32]) -> None:
    """``fy[y, x]``: the row of the nearest blocked cell in column x (-1: none).

    Two sweeps per column; on a tie the lower row (found by the upward sweep) wins.
    """
    H, W = blocked.shape
    for x in range(W):
        last = -1
        for y in range(H):
            if blocked[y, x]:
                last = y
            fy[y, x] = last
        last = -1
        for y in range(H - 1, -1, -1):
            if blocked[y, x]:
                last = y
            if last >= 0 and (fy[y, x] < 0 or last - y < y - fy[y, x]):
                fy[y, x] = last


@njit(cache=True)
def _row_features(
    fx: NDArray[np.int32],
    fy: NDArray[np.int32],
    f: NDArray[np.float64],
    rows: NDArray[np.int32],
    v: NDArray[np.int32],
    z: NDArray[np.float64],
) -> None:
    """One row, in place: column features to the nearest blocked cell of the whole grid.

    ``fy`` (length n) holds, per column, the row of its nearest blocked cell (-1:
    none); on return ``fx``/``fy`` hold the column and row of the nearest blocked
    cell (-1 both when the grid has none). The lower envelope of the parabolas
    ``(q - p)^2 + f[p]`` (:func:`clearnav.grid._distance_kernels.lower_envelope`),
    keeping the apex ``p``; the parabola met first from the left wins a tie. ``f``,
    ``rows`` (n), ``v`` (n), ``z`` (n + 1) are scratch space; ``y`` is fixed by the
    caller through ``f``.
    """
    n = fy.shape[0]
    for p in range(n):
        rows[p] = fy[p]
    if lower_envelope(f, v, z) < 0:
        for q in range(n):
            fx[q] = -1
            fy[q] = -1
        return
    j = 0
    for q in range(n):
        while z[j + 1] < q:
            j += 1
        fx[q] = v[j]
        fy[q] = rows[v[j]]


@njit(cache=True)
def feature_transform(blocked: NDArray[np.bool_]) -> tuple[NDArray[np.int32], NDArray[np.int32]]:
    """Exact Euclidean feature transform: the nearest blocked cell centre of every cell.

    Parameters
    ----------
    blocked : (H, W) bool, C-contiguous
        True on blocked cells.

    Returns
    -------
    fx, fy : (H, W) int32
        Column and row of a nearest blocked cell (a blocked cell is its own); -1
        both when no cell is blocked. Ties are broken the same way on every run.
    """
    H, W = blocked.shape
    fx = np.empty((H, W), dtype=np.int32)
    fy = np.empty((H, W), dtype=np.int32)
    _column_features(blocked, fy)
    f = np.empty(W, dtype=np.float64)
    rows = np.empty(W, dtype=np.int32)
    v = np.empty(W, dtype=np.int32)
    z = np.empty(W + 1, dtype=np.float64)
    for y in range(H):
        for x in range(W):
            r = fy[y, x]
            f[x] = np.inf if r < 0 else float((y - r) * (y - r))
        _row_features(fx[y], fy[y], f, rows, v, z)
    return fx, fy


# Two obstacle cells at most this many cells apart on either axis are tested for
# being one wall (joined by blocked cells near them); farther apart they count as two.
JOIN_REACH = 12
# How far outside the two cells' bounding box the joining blocked cells may lie.
JOIN_MARGIN = 2


@njit(cache=True)
def _joined(
    blocked: NDArray[np.bool_],
    ax: int,
    ay: int,
    bx: int,
    by: int,
    visited: NDArray[np.bool_],
    stack: NDArray[np.int64],
) -> bool:
    """Whether blocked cells a and b are 8-connected through blocked cells near them.

    Near: inside their bounding box grown by ``JOIN_MARGIN`` cells. Cells more than
    ``JOIN_REACH`` apart on either axis are never joined. ``visited`` and ``stack``
    are scratch space of ``(JOIN_REACH + 2 * JOIN_MARGIN + 1) ** 2`` entries.
    """
    if abs(ax - bx) > JOIN_REACH or abs(ay - by) > JOIN_REACH:
        return False
    H, W = blocked.shape
    x0 = max(min(ax, bx) - JOIN_MARGIN, 0)
    y0 = max(min(ay, by) - JOIN_MARGIN, 0)
    x1 = min(max(ax, bx) + JOIN_MARGIN, W - 1)
    y1 = min(max(ay, by) + JOIN_MARGIN, H - 1)
    w = x1 - x0 + 1
    for i in range(w * (y1 - y0 + 1)):
        visited[i] = False
    visited[(ay - y0) * w + (ax - x0)] = True
    stack[0] = (ay - y0) * w + (ax - x0)
    top = 1
    target = (by - y0) * w + (bx - x0)
    while top > 0:
        top -= 1
        i = stack[top]
        if i == target:
            return True
        cy = i // w
        cx = i - cy * w
        for ny in range(max(cy - 1, 0), min(cy + 2, y1 - y0 + 1)):
            for nx in range(max(cx - 1, 0), min(cx + 2, w)):
                j = ny * w + nx
                if not visited[j] and blocked[y0 + ny, x0 + nx]:
                    visited[j] = True
                    stack[top] = j
                    top += 1
    return False


@njit(cache=True)
def _consider(
    blocked: NDArray[np.bool_],
    fx: NDArray[np.int32],
    fy: NDArray[np.int32],
    px: int,
    py: int,
    qx: int,
    qy: int,
    cos_max: float,
    mask: NDArray[np.bool_],
    gap2: NDArray[np.int64],
    visited: NDArray[np.bool_],
    stack: NDArray[np.int64],
) -> None:
    """Mark the cell(s) of the 4-adjacent pair p, q nearer the bisector of their features.

    The pair straddles the medial axis when their nearest obstacle cells a, b are
    more than one diagonal step apart and seen from the pair's midpoint m at an
    angle wider than ``acos(cos_max)``. Hesselink and Roerdink's rule then marks p
    when ``(a - b) . (a + b - p - q) >= 0`` and q when it is <= 0 (both on a tie),
    free cells only. ``gap2`` keeps, per marked cell, the smallest squared gap
    between the two obstacle squares it was marked between.
    """
    ax = fx[py, px]
    ay = fy[py, px]
    bx = fx[qy, qx]
    by = fy[qy, qx]
    dx = ax - bx
    dy = ay - by
    if dx * dx + dy * dy <= 2:
        return
    # Twice the vectors from the midpoint, in integers.
    ux = 2 * ax - px - qx
    uy = 2 * ay - py - qy
    vx = 2 * bx - px - qx
    vy = 2 * by - py - qy
    dot = float(ux * vx + uy * vy)
    norms = np.sqrt(float(ux * ux + uy * uy) * float(vx * vx + vy * vy))
    if dot >= cos_max * norms and _joined(blocked, ax, ay, bx, by, visited, stack):
        return
    crit = dx * (ax + bx - px - qx) + dy * (ay + by - py - qy)
    gx = max(abs(dx) - 1, 0)
    gy = max(abs(dy) - 1, 0)
    g = gx * gx + gy * gy
    if crit >= 0 and not blocked[py, px]:
        mask[py, px] = True
        if g < gap2[py, px]:
            gap2[py, px] = g
    if crit <= 0 and not blocked[qy, qx]:
        mask[qy, qx] = True
        if g < gap2[qy, qx]:
            gap2[qy, qx] = g


@njit(cache=True)
def mark_axis(
    blocked: NDArray[np.bool_], fx: NDArray[np.int32], fy: NDArray[np.int32], cos_max: float
) -> tuple[NDArray[np.bool_], NDArray[np.int64]]:
    """The medial-axis cells of the free space, from its feature transform.

    Parameters
    ----------
    blocked : (H, W) bool
        True on blocked cells; at least one is.
    fx, fy : (H, W) int32
        :func:`feature_transform` of ``blocked``.
    cos_max : float
        Cosine of the smallest angle between the two obstacle points, seen from the
        pair's midpoint, at which a pair is marked.

    Returns
    -------
    mask : (H, W) bool
        True on free medial-axis cells.
    gap2 : (H, W) int64
        Squared gap, in cells², between the two obstacle cell squares an axis cell
        lies between (the smallest over its pairs); -1 off the axis.
    """
    H, W = blocked.shape
    mask = np.zeros((H, W), dtype=np.bool_)
    big = np.iinfo(np.int64).max
    gap2 = np.full((H, W), big, dtype=np.int64)
    side = JOIN_REACH + 2 * JOIN_MARGIN + 1
    visited = np.zeros(side * side, dtype=np.bool_)
    stack = np.empty(side * side, dtype=np.int64)
    for y in range(H):
        for x in range(W):
            if x + 1 < W and not (blocked[y, x] and blocked[y, x + 1]):
                _consider(blocked, fx, fy, x, y, x + 1, y, cos_max, mask, gap2, visited, stack)
            if y + 1 < H and not (blocked[y, x] and blocked[y + 1, x]):
                _consider(blocked, fx, fy, x, y, x, y + 1, cos_max, mask, gap2, visited, stack)
    for y in range(H):
        for x in range(W):
            if gap2[y, x] == big:
                gap2[y, x] = -1
    return mask, gap2


@njit(cache=True)
def label8(mask: NDArray[np.bool_]) -> tuple[NDArray[np.int32], int]:
    """8-connected components of ``mask`` by breadth-first flood fill.

    Returns
    -------
    labels : (H, W) int32
        0 off the mask, 1..n on it, numbered in row-major order of each
        component's first cell.
    n : int
        Number of components.
    """
    H, W = mask.shape
    labels = np.zeros((H, W), dtype=np.int32)
    count = 0
    for y in range(H):
        for x in range(W):
            if mask[y, x]:
                count += 1
    queue = np.empty(count, dtype=np.int64)
    n = 0
    for y0 in range(H):
        for x0 in range(W):
            if not mask[y0, x0] or labels[y0, x0] != 0:
                continue
            n += 1
            labels[y0, x0] = n
            head = 0
            tail = 1
            queue[0] = y0 * W + x0
            while head < tail:
                i = queue[head]
                head += 1
                cy = i // W
                cx = i - cy * W
                for ny in range(max(cy - 1, 0), min(cy + 2, H)):
                    for nx in range(max(cx - 1, 0), min(cx + 2, W)):
                        if mask[ny, nx] and labels[ny, nx] == 0:
                            labels[ny, nx] = n
                            queue[tail] = ny * W + nx
                            tail += 1
    return labels, n
