"""Compiled kernels for zone polygons: exact rasterisation and segment tests.

Coordinates are in *cell units* with cell ``(i, j)``'s square spanning
``[i, i + 1] × [j, j + 1]`` (the world frame shifted by the grid origin and
divided by the resolution; :mod:`clearnav.grid.zones` converts and validates). A
polygon arrives as flat float64 arrays ``xs``, ``ys`` of every ring's vertices one
after the other (no closing vertex) and an int64 offset table ``ring_start`` of
length ``rings + 1``: ring ``r`` is ``ring_start[r]:ring_start[r + 1]``. The
region is the even-odd interior of all rings (outer ring and holes), which the
caller has checked to be simple and pairwise disjoint.

A cell is marked when its *open* square meets the polygon's interior, i.e. when
they overlap with positive area. For a region that is the closure of its interior
this holds exactly when a ring edge passes through the open square (a boundary
point always has interior points arbitrarily close) or, failing that, when the
square's centre lies inside (the open square then lies wholly inside or wholly
outside). Values within ``SNAP`` cells of a grid line count as on it, so edges
written on cell boundaries in metres do not spill into the next cell.

With ``NUMBA_DISABLE_JIT=1`` the same code runs as plain Python; the tests check
both paths against an exact rational oracle.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = [
    "mark_polygon",
    "point_in_rings",
    "segment_enters_rings",
    "segment_hits_cells",
]

# A coordinate this close (relative, in cells) to an integer is that integer; the
# same tolerance as OccupancyGrid.world_to_cell.
SNAP = 1e-9
# Parameters along a segment closer than this are one point (the same crossing seen
# through two edges that meet at a vertex).
_T_MERGE = 1e-12


@njit(cache=True, nogil=True)
def _snap(v: float) -> float:
    r = math.floor(v + 0.5)
    if abs(v - r) <= SNAP * max(1.0, abs(v)):
        return r
    return v


@njit(cache=True, nogil=True)
def _column_range(x0: float, x1: float, w: int) -> tuple[int, int]:
    """Columns whose open span meets the segment's x-range ``[x0, x1]`` (``x0 <= x1``)."""
    if x0 == x1:
        if x0 == math.floor(x0):
            return 0, -1  # on a column line: touches squares' sides only
        i = math.floor(x0)
        return max(i, 0), min(i, w - 1)
    return max(math.floor(x0), 0), min(math.ceil(x1) - 1, w - 1)


@njit(cache=True, nogil=True)
def _row_span(x0: float, y0: float, x1: float, y1: float, i: int, h: int) -> tuple[int, int]:
    """Rows of column ``i`` whose open square the closed segment meets (``x0 <= x1``)."""
    if x0 == x1:
        lo = min(y0, y1)
        hi = max(y0, y1)
        if lo == hi:
            return 0, -1  # a point meets no open square unless inside one (caller's job)
        ja = math.floor(lo)
        jb = math.ceil(hi) - 1
    elif y0 == y1:
        if y0 == math.floor(y0):
            return 0, -1  # on a row line
        ja = math.floor(y0)
        jb = ja
    else:
        slope = (y1 - y0) / (x1 - x0)
        xl = max(x0, float(i))
        xr = min(x1, float(i + 1))
        ya = y0 if xl == x0 else _snap(y0 + (xl - x0) * slope)
        yb = y1 if xr == x1 else _snap(y0 + (xr - x0) * slope)
        ja = math.floor(min(ya, yb))
        jb = math.ceil(max(ya, yb)) - 1
    return max(ja, 0), min(jb, h - 1)


@njit(cache=True, nogil=True)
def _mark_segment(x0: float, y0: float, x1: float, y1: float, out: NDArray[np.bool_]) -> None:
    """Mark the cells of ``out`` whose open square the closed segment meets."""
    h, w = out.shape
    if x0 > x1:
        x0, x1, y0, y1 = x1, x0, y1, y0
    i0, i1 = _column_range(x0, x1, w)
    for i in range(i0, i1 + 1):
        ja, jb = _row_span(x0, y0, x1, y1, i, h)
        for j in range(ja, jb + 1):
            out[j, i] = True


@njit(cache=True, nogil=True)
def mark_polygon(
    xs: NDArray[np.float64],
    ys: NDArray[np.float64],
    ring_start: NDArray[np.int64],
    out: NDArray[np.bool_],
) -> None:
    """OR into ``out`` (window (H, W) bool, cell (i, j) at ``out[j, i]``) every cell whose
    open square meets the polygon's interior. Coordinates are relative to the window."""
    h, w = out.shape
    rings = ring_start.shape[0] - 1
    # 1. Cells crossed by an edge.
    for r in range(rings):
        s = ring_start[r]
        e = ring_start[r + 1]
        for k in range(s, e):
            n = k + 1 if k + 1 < e else s
            _mark_segment(xs[k], ys[k], xs[n], ys[n], out)
    # 2. Cells whose centre is inside (even-odd), row by row.
    ymin = np.inf
    ymax = -np.inf
    for k in range(xs.shape[0]):
        ymin = min(ymin, ys[k])
        ymax = max(ymax, ys[k])
    j0 = max(math.floor(ymin), 0)
    j1 = min(math.ceil(ymax) - 1, h - 1)
    toggles = np.zeros(w + 1, dtype=np.int8)
    for j in range(j0, j1 + 1):
        yc = j + 0.5
        toggles[:] = 0
        any_crossing = False
        for r in range(rings):
            s = ring_start[r]
            e = ring_start[r + 1]
            for k in range(s, e):
                n = k + 1 if k + 1 < e else s
                ya = ys[k]
                yb = ys[n]
                if (ya <= yc) != (yb <= yc):
                    xc = xs[k] + (yc - ya) * (xs[n] - xs[k]) / (yb - ya)
                    # Centres i + 0.5 > xc see this crossing on their left.
                    first = math.floor(xc + 0.5)
                    if first < 0:
                        first = 0
                    if first <= w:
                        toggles[first] ^= 1
                        any_crossing = True
        if not any_crossing:
            continue
        parity = 0
        for i in range(w):
            parity ^= toggles[i]
            if parity:
                out[j, i] = True


@njit(cache=True, nogil=True)
def segment_hits_cells(
    x0: float, y0: float, x1: float, y1: float, cells: NDArray[np.bool_]
) -> bool:
    """Whether the closed segment meets the open square of a True cell of ``cells``
    ((H, W) bool, cell (i, j) at ``cells[j, i]``). A zero-length segment is a point:
    it hits when it lies strictly inside a True cell's square."""
    h, w = cells.shape
    if x0 == x1 and y0 == y1:
        if x0 == math.floor(x0) or y0 == math.floor(y0):
            return False
        i = math.floor(x0)
        j = math.floor(y0)
        return 0 <= i < w and 0 <= j < h and bool(cells[j, i])
    if x0 > x1:
        x0, x1, y0, y1 = x1, x0, y1, y0
    i0, i1 = _column_range(x0, x1, w)
    for i in range(i0, i1 + 1):
        ja, jb = _row_span(x0, y0, x1, y1, i, h)
        for j in range(ja, jb + 1):
            if cells[j, i]:
                return True
    return False


@njit(cache=True, nogil=True)
def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@njit(cache=True, nogil=True)
def _on_edge(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> bool:
    if _orient(ax, ay, bx, by, px, py) != 0.0:
        return False
    return min(ax, bx) <= px <= max(ax, bx) and min(ay, by) <= py <= max(ay, by)


@njit(cache=True, nogil=True)
def point_in_rings(
    px: float,
    py: float,
    xs: NDArray[np.float64],
    ys: NDArray[np.float64],
    ring_start: NDArray[np.int64],
) -> int:
    """1 when the point is strictly inside (even-odd), 0 on a ring, -1 outside."""
    inside = False
    rings = ring_start.shape[0] - 1
    for r in range(rings):
        s = ring_start[r]
        e = ring_start[r + 1]
        for k in range(s, e):
            n = k + 1 if k + 1 < e else s
            ax = xs[k]
            ay = ys[k]
            bx = xs[n]
            by = ys[n]
            if _on_edge(px, py, ax, ay, bx, by):
                return 0
            if (ay <= py) != (by <= py):
                xc = ax + (py - ay) * (bx - ax) / (by - ay)
                if px < xc:
                    inside = not inside
    return 1 if inside else -1


@njit(cache=True, nogil=True)
def segment_enters_rings(
    ax: float,
    ay: float,
    bx: float,
    by: float,
    xs: NDArray[np.float64],
    ys: NDArray[np.float64],
    ring_start: NDArray[np.int64],
) -> bool:
    """Whether some point of the closed segment AB lies strictly inside the polygon.

    AB is cut at every point where it meets a ring (crossings, vertices it passes,
    the ends of stretches it runs along an edge); each open piece between two cuts
    then lies wholly inside, wholly outside or wholly on a ring, so its midpoint
    decides. A crossing at a vertex is measured by projecting the vertex, so the
    two edges meeting there report the same cut.
    """
    dx = bx - ax
    dy = by - ay
    length2 = dx * dx + dy * dy
    if length2 == 0.0:
        return point_in_rings(ax, ay, xs, ys, ring_start) == 1
    n_edges = xs.shape[0]
    cuts = np.empty(2 * n_edges + 2, dtype=np.float64)
    lo_on = np.empty(n_edges, dtype=np.float64)
    hi_on = np.empty(n_edges, dtype=np.float64)
    n_cuts = 0
    n_on = 0
    cuts[n_cuts] = 0.0
    n_cuts += 1
    cuts[n_cuts] = 1.0
    n_cuts += 1
    rings = ring_start.shape[0] - 1
    for r in range(rings):
        s = ring_start[r]
        e = ring_start[r + 1]
        for k in range(s, e):
            n = k + 1 if k + 1 < e else s
            cx = xs[k]
            cy = ys[k]
            ex = xs[n]
            ey = ys[n]
            d1 = _orient(ax, ay, bx, by, cx, cy)
            d2 = _orient(ax, ay, bx, by, ex, ey)
            if d1 == 0.0 and d2 == 0.0:
                tc = ((cx - ax) * dx + (cy - ay) * dy) / length2
                te = ((ex - ax) * dx + (ey - ay) * dy) / length2
                lo = max(0.0, min(tc, te))
                hi = min(1.0, max(tc, te))
                if lo <= hi:
                    cuts[n_cuts] = lo
                    cuts[n_cuts + 1] = hi
                    n_cuts += 2
                    lo_on[n_on] = lo
                    hi_on[n_on] = hi
                    n_on += 1
                continue
            if (d1 > 0.0 and d2 > 0.0) or (d1 < 0.0 and d2 < 0.0):
                continue
            d3 = _orient(cx, cy, ex, ey, ax, ay)
            d4 = _orient(cx, cy, ex, ey, bx, by)
            if (d3 > 0.0 and d4 > 0.0) or (d3 < 0.0 and d4 < 0.0):
                continue
            if d1 == 0.0:
                t = ((cx - ax) * dx + (cy - ay) * dy) / length2
            elif d2 == 0.0:
                t = ((ex - ax) * dx + (ey - ay) * dy) / length2
            else:
                t = d3 / (d3 - d4)
            cuts[n_cuts] = min(1.0, max(0.0, t))
            n_cuts += 1
    ts = np.sort(cuts[:n_cuts])
    for q in range(n_cuts - 1):
        t0 = ts[q]
        t1 = ts[q + 1]
        if t1 - t0 <= _T_MERGE:
            continue
        tm = 0.5 * (t0 + t1)
        on_ring = False
        for m in range(n_on):
            if lo_on[m] <= tm <= hi_on[m]:
                on_ring = True
                break
        if on_ring:
            continue
        if point_in_rings(ax + tm * dx, ay + tm * dy, xs, ys, ring_start) == 1:
            return True
    return False
