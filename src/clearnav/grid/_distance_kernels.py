"""Compiled distance-transform kernels; the only module of :mod:`clearnav.grid` importing numba.

The kernels trust their input: a C-contiguous ``(H, W)`` bool array, True on
blocked cells, already validated by :mod:`clearnav.grid.clearance`. They return
float64 distances in cells from each cell centre, 0 on blocked cells and ``+inf``
everywhere when no cell is blocked: to the nearest blocked cell centre, or for
:func:`euclidean_edge_distance` to the nearest point of a blocked cell's square.

With ``NUMBA_DISABLE_JIT=1`` numba's decorators return the plain Python
functions and ``prange`` is ``range``, so the same code runs (slowly) in the
interpreter; the test suite checks that both paths agree.

References
----------
P. F. Felzenszwalb and D. P. Huttenlocher, "Distance Transforms of Sampled
Functions", Theory of Computing 8(19), 2012. https://doi.org/10.4086/toc.2012.v008a019
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from clearnav._progress import ProgressCallback

__all__ = [
    "bfs_distance",
    "euclidean_distance",
    "euclidean_edge_distance",
    "neighbour_offsets",
]

# Column blocks handled by one task of the column pass: 256 float64 = 2 KiB per
# row, long enough for contiguous vector loads, and 4096 columns still give 16
# tasks to share between threads.
_COLUMN_BLOCK = 256
# Rows handled by one task of the row pass; each task allocates its own envelope
# buffers once, so they are not reallocated per row.
_ROW_BLOCK = 16


@njit(cache=True, parallel=True)
def _column_pass(
    blocked: NDArray[np.bool_], out: NDArray[np.float64], first_block: int, end_block: int
) -> None:
    """First FH pass: distance in cells along y to the nearest blocked cell of the same column.

    Over column blocks ``first_block`` to ``end_block - 1`` (of ``_COLUMN_BLOCK``
    columns each), so that a caller can run the pass in pieces and report
    progress between them.

    This is the exact 1-D transform of the 0/inf function; for a binary input it
    reduces to two linear sweeps. Sweeping whole rows of a column block (over x
    inside, y outside) keeps every memory access contiguous in the ``[y, x]``
    layout, where walking one column at a time would stride by ``W``. Both
    transforms start from it: the row pass turns it into the squared gap it needs.
    """
    H, W = blocked.shape
    for b in prange(first_block, end_block):
        x0 = b * _COLUMN_BLOCK
        x1 = min(x0 + _COLUMN_BLOCK, W)
        for x in range(x0, x1):
            out[0, x] = 0.0 if blocked[0, x] else np.inf
        for y in range(1, H):
            for x in range(x0, x1):
                # inf + 1 stays inf: columns without an obstacle stay unreachable.
                out[y, x] = 0.0 if blocked[y, x] else out[y - 1, x] + 1.0
        for y in range(H - 2, -1, -1):
            for x in range(x0, x1):
                below = out[y + 1, x] + 1.0
                if below < out[y, x]:
                    out[y, x] = below


@njit(cache=True, inline="always")
def lower_envelope(f: NDArray[np.float64], v: NDArray[np.int32], z: NDArray[np.float64]) -> int:
    """The lower envelope of the parabolas ``(u - p)^2 + f[p]``: the index of its last one.

    On return ``v[0..k]`` are the apexes of the parabolas on the envelope, left to
    right, and ``z[0..k+1]`` its breakpoints (``z[0] = -inf``, ``z[k+1] = inf``), so
    parabola ``v[j]`` is lowest for ``z[j] <= u <= z[j+1]``; the one met first from
    the left wins a tie. Samples with ``f[p] = inf`` are skipped (``inf - inf`` has
    no meaning in the intersection formula). Returns k, or -1 when every sample is
    inf. ``v`` (int32, >= m) and ``z`` (float64, >= m + 1) are written.
    """
    m = f.shape[0]
    k = -1
    s = 0.0
    for p in range(m):
        fp = f[p]
        if fp == np.inf:
            continue
        if k < 0:
            k = 0
            v[0] = p
            z[0] = -np.inf
            continue
        # z[0] = -inf, so the loop never pops the first parabola: k stays >= 0.
        while True:
            a = v[k]
            s = ((fp + p * p) - (f[a] + a * a)) / (2.0 * (p - a))
            if s <= z[k]:
                k -= 1
            else:
                break
        k += 1
        v[k] = p
        z[k] = s
    if k >= 0:
        z[k + 1] = np.inf
    return k


@njit(cache=True)
def _lower_envelope(
    f: NDArray[np.float64],
    offset: float,
    v: NDArray[np.int32],
    z: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """1-D FH transform ``out[q] = min_p (q + offset - p)^2 + f[p]``, squared.

    The lower envelope of one parabola per sample ``p`` of ``f`` (length m), apex
    at ``p`` and height ``f[p]``, read at ``q + offset`` for each ``q`` of ``out``
    (length n). Samples with ``f[p] = inf`` are skipped because ``inf - inf`` has
    no meaning in the intersection formula; ``out`` is ``inf`` everywhere when all
    are. With heights in multiples of 1/4 and an offset of 0 or 1/2, every sum and
    square is exact in float64. ``v`` (int32, >= m) and ``z`` (float64, >= m + 1)
    are scratch space for the parabola apexes and the envelope breakpoints; ``out``
    must not alias ``f``.
    """
    if lower_envelope(f, v, z) < 0:
        for q in range(out.shape[0]):
            out[q] = np.inf
        return
    j = 0
    for q in range(out.shape[0]):
        u = q + offset
        while z[j + 1] < u:
            j += 1
        du = u - v[j]
        out[q] = du * du + f[v[j]]


@njit(cache=True)
def _centre_row(
    row: NDArray[np.float64], f: NDArray[np.float64], v: NDArray[np.int32], z: NDArray[np.float64]
) -> None:
    """One row, in place: column distances along y to distances to the nearest blocked centre.

    Each column's squared distance ``f`` (length n) is a parabola with its apex on
    the cell centre, read at the centres. ``v`` (>= n) and ``z`` (>= n + 1) are
    scratch space.
    """
    n = row.shape[0]
    for x in range(n):
        f[x] = row[x] * row[x]
    _lower_envelope(f, 0.0, v, z, row)
    for x in range(n):
        row[x] = np.sqrt(row[x])


@njit(cache=True)
def _edge_row(
    row: NDArray[np.float64],
    g: NDArray[np.float64],
    h: NDArray[np.float64],
    v: NDArray[np.int32],
    z: NDArray[np.float64],
) -> None:
    """One row, in place: column distances along y to distances to the nearest blocked square.

    A square ``d`` cells away along y has its near edge ``d - 1/2`` away, so each
    column's squared y-gap ``g[x]`` (length n) is ``max(d - 1/2, 0)^2``, 0 on the
    blocked cell itself. The nearest point of a square in another column lies on
    its near vertical edge; edge ``p`` (at ``x = p - 1/2``, shared by columns
    ``p - 1`` and ``p``) carries ``h[p] = min(g[p - 1], g[p])`` (length n + 1), and
    a square in the query's own column is ``g[q]`` away. Hence
    ``row[q] = sqrt(min(g[q], min_p (q + 1/2 - p)^2 + h[p]))``: the lower envelope
    of parabolas on the edges read at the centres. Every squared gap is a multiple
    of 1/4, so the result is exact. ``v`` (>= n + 1) and ``z`` (>= n + 2) are
    scratch space.
    """
    n = row.shape[0]
    for x in range(n):
        gap = max(row[x] - 0.5, 0.0)
        g[x] = gap * gap
    h[0] = g[0]
    h[n] = g[n - 1]
    for p in range(1, n):
        h[p] = min(g[p - 1], g[p])
    _lower_envelope(h, 0.5, v, z, row)
    for x in range(n):
        row[x] = np.sqrt(min(g[x], row[x]))


@njit(cache=True, parallel=True)
def _row_pass(out: NDArray[np.float64], to_edges: bool, first_block: int, end_block: int) -> None:
    """Second FH pass, in place: each row of column distances to distances in cells.

    To the nearest blocked cell square if ``to_edges`` (:func:`_edge_row`), else to
    the nearest blocked cell centre (:func:`_centre_row`). Over row blocks
    ``first_block`` to ``end_block - 1`` (of ``_ROW_BLOCK`` rows each).
    """
    H, W = out.shape
    # One parabola per cell centre, or one per vertical cell edge.
    m = W + 1 if to_edges else W
    for b in prange(first_block, end_block):
        f = np.empty(m, dtype=np.float64)
        v = np.empty(m, dtype=np.int32)
        z = np.empty(m + 1, dtype=np.float64)
        g = np.empty(W, dtype=np.float64)
        for y in range(b * _ROW_BLOCK, min((b + 1) * _ROW_BLOCK, H)):
            if to_edges:
                _edge_row(out[y], g, f, v, z)
            else:
                _centre_row(out[y], f, v, z)


# The same passes compiled without threads: on small maps starting the thread
# pool costs more than the work, and on a busy machine a parallel region can wait
# a scheduler slice (milliseconds) for its second thread.
# (Under NUMBA_DISABLE_JIT the decorated names are the plain functions already.)
_column_pass_serial = njit(cache=True)(getattr(_column_pass, "py_func", _column_pass))
_row_pass_serial = njit(cache=True)(getattr(_row_pass, "py_func", _row_pass))

# Maps smaller than this many cells use the serial passes.
PARALLEL_MIN_CELLS = 512 * 512

# With a progress callback, each pass runs in pieces of about this many cells (a
# 20000x20000 map: ~100 pieces per pass); a piece costs one parallel-region start,
# tens of microseconds against milliseconds of work. Maps of fewer cells run whole.
PROGRESS_CHUNK_CELLS = 1 << 22


def _two_passes(
    blocked: NDArray[np.bool_], to_edges: bool, progress: ProgressCallback | None = None
) -> NDArray[np.float64]:
    """Both FH passes, threaded on large maps; see :func:`_row_pass` for ``to_edges``.

    With ``progress``, each pass runs in pieces of about ``PROGRESS_CHUNK_CELLS``
    cells and ``progress(lines done, H + W)`` is called after each; the result is
    the same, every line being computed by the same code either way.
    """
    H, W = blocked.shape
    out = np.empty(blocked.shape, dtype=np.float64)
    parallel = blocked.size >= PARALLEL_MIN_CELLS
    column_pass = _column_pass if parallel else _column_pass_serial
    row_pass = _row_pass if parallel else _row_pass_serial
    n_cols = (W + _COLUMN_BLOCK - 1) // _COLUMN_BLOCK
    n_rows = (H + _ROW_BLOCK - 1) // _ROW_BLOCK
    if progress is None:
        column_pass(blocked, out, 0, n_cols)
        row_pass(out, to_edges, 0, n_rows)
        return out
    total = H + W
    step = max(1, PROGRESS_CHUNK_CELLS // max(1, H * _COLUMN_BLOCK))
    for b in range(0, n_cols, step):
        column_pass(blocked, out, b, min(b + step, n_cols))
        progress(min((b + step) * _COLUMN_BLOCK, W), total)
    step = max(1, PROGRESS_CHUNK_CELLS // max(1, W * _ROW_BLOCK))
    for b in range(0, n_rows, step):
        row_pass(out, to_edges, b, min(b + step, n_rows))
        progress(W + min((b + step) * _ROW_BLOCK, H), total)
    return out


def euclidean_distance(
    blocked: NDArray[np.bool_], progress: ProgressCallback | None = None
) -> NDArray[np.float64]:
    """Exact Euclidean distance transform (Felzenszwalb-Huttenlocher 2012).

    Parameters
    ----------
    blocked : (H, W) bool, C-contiguous
        True on blocked cells.
    progress : callable, optional
        ``progress(done, total)`` between pieces of the work, in lines (W columns,
        then H rows).

    Returns
    -------
    (H, W) float64
        Distance in cells from each cell centre to the nearest blocked cell centre.
    """
    return _two_passes(blocked, False, progress)


def euclidean_edge_distance(
    blocked: NDArray[np.bool_], progress: ProgressCallback | None = None
) -> NDArray[np.float64]:
    """Exact Euclidean distance from each cell centre to the nearest blocked cell square.

    The same two FH passes as :func:`euclidean_distance`, on the same ``blocked``
    mask, with the row pass's parabolas on the vertical cell edges and the gaps
    measured to the squares' edges rather than between centres. ``progress`` as
    for :func:`euclidean_distance`.

    Returns
    -------
    (H, W) float64
        Distance in cells from each cell centre to the nearest point of a blocked
        cell, the unit square around its centre: 0 on blocked cells, 0.5 beside one
        along an axis, ``inf`` everywhere when no cell is blocked.
    """
    return _two_passes(blocked, True, progress)


def neighbour_offsets(width: int, connectivity: int) -> NDArray[np.int64]:
    """Flat index offsets of the 4 or 8 neighbours on a grid padded to ``width`` columns."""
    side = [-1, 1, -width, width]
    diagonal = [-width - 1, -width + 1, width - 1, width + 1]
    return np.array(side if connectivity == 4 else side + diagonal, dtype=np.int64)


@njit(cache=True)
def _bfs_padded(
    blocked: NDArray[np.bool_], offsets: NDArray[np.int64], out: NDArray[np.float64]
) -> None:
    """Multi-source BFS from every blocked cell on a grid padded by one ring.

    The ring is marked visited before the search so the neighbour loop needs no
    bounds checks. ``dist`` holds integer steps, -1 for not yet reached.
    """
    H, W = blocked.shape
    Wp = W + 2
    dist = np.full((H + 2) * Wp, -1, dtype=np.int32)
    queue = np.empty(H * W, dtype=np.int32)
    for x in range(Wp):
        dist[x] = 0
        dist[(H + 1) * Wp + x] = 0
    for y in range(1, H + 1):
        dist[y * Wp] = 0
        dist[y * Wp + W + 1] = 0
    tail = 0
    for y in range(H):
        for x in range(W):
            if blocked[y, x]:
                i = (y + 1) * Wp + x + 1
                dist[i] = 0
                queue[tail] = i
                tail += 1
    head = 0
    n_offsets = offsets.shape[0]
    while head < tail:
        i = queue[head]
        head += 1
        step = dist[i] + 1
        for k in range(n_offsets):
            j = i + offsets[k]
            if dist[j] < 0:
                dist[j] = step
                queue[tail] = j
                tail += 1
    for y in range(H):
        for x in range(W):
            d = dist[(y + 1) * Wp + x + 1]
            out[y, x] = np.inf if d < 0 else float(d)


def bfs_distance(blocked: NDArray[np.bool_], connectivity: int) -> NDArray[np.float64]:
    """Integer-step distance to the nearest blocked cell by multi-source BFS.

    Parameters
    ----------
    blocked : (H, W) bool, C-contiguous
        True on blocked cells. ``(H + 2) * (W + 2)`` must fit in int32.
    connectivity : {4, 8}
        4 gives the Manhattan (L1) distance, the paper's map; 8 gives the
        chessboard (L-infinity) distance.

    Returns
    -------
    (H, W) float64
        Steps in cells; ``inf`` where no blocked cell is reachable, i.e. everywhere
        when no cell is blocked.
    """
    out = np.empty(blocked.shape, dtype=np.float64)
    _bfs_padded(blocked, neighbour_offsets(blocked.shape[1] + 2, connectivity), out)
    return out
