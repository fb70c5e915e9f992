"""Compiled search kernels. The only planning module that imports numba.

Every kernel works on a *padded* flat grid: the map gets a one-cell ring of
blocked cells, so a neighbour index ``node + offsets[k]`` is always valid and
the inner loop needs no bounds checks. Cell ``(x, y)`` of the map is flat index
``(y + 1) * width_p + (x + 1)`` with ``width_p = W + 2``.

Kernels take flat contiguous arrays, an offset table and scalars, fill
preallocated output arrays and return a status code. Ties are broken
deterministically so golden results stay stable.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

STATUS_FOUND = 0
STATUS_NO_PATH = 1
STATUS_EXPANSION_LIMIT = 2

UNSEEN = -1
CLOSED = -2

_SQRT2 = math.sqrt(2.0)


@njit(cache=True, inline="always")
def _heuristic(kind: int, dx: int, dy: int) -> float:
    dx = abs(dx)
    dy = abs(dy)
    if kind == 0:
        return 0.0
    if kind == 1:
        return float(dx + dy)
    if kind == 2:
        return math.sqrt(float(dx * dx + dy * dy))
    if kind == 3:
        if dx > dy:
            return dx + (_SQRT2 - 1.0) * dy
        return dy + (_SQRT2 - 1.0) * dx
    return float(max(dx, dy))


@njit(cache=True)
def _grown(values: np.ndarray, used: int, capacity: int) -> np.ndarray:
    """A larger copy of a growable queue array: its first ``used`` entries, ``capacity`` slots."""
    out = np.empty(capacity, values.dtype)
    out[:used] = values[:used]
    return out


@njit(cache=True, inline="always")
def _before(fa: float, ha: float, fb: float, hb: float) -> bool:
    # Order of the open list: smaller f first, then smaller h (deeper node).
    # Bitwise operators keep it free of branches.
    return (fa < fb) | ((fa == fb) & (ha < hb))


@njit(cache=True)
def best_first_search(
    passable: np.ndarray,
    step_mult: np.ndarray,
    prio_add: np.ndarray,
    width_p: int,
    start: int,
    goal: int,
    offsets: np.ndarray,
    move_dx: np.ndarray,
    move_dy: np.ndarray,
    step_len: np.ndarray,
    corner_a: np.ndarray,
    corner_b: np.ndarray,
    h_kind: int,
    h_scale: float,
    g_weight: float,
    max_expansions: int,
    g: np.ndarray,
    parent: np.ndarray,
    pos: np.ndarray,
) -> tuple[int, int]:
    """Best-first graph search with an indexed binary heap (decrease-key).

    Priority of a node: ``g_weight * g + h_scale * h + prio_add[node]``; entering
    ``nb`` costs ``step_len[k] * step_mult[nb]`` (``step_mult`` of length 0 means
    1 everywhere, ``prio_add`` of length 0 means 0). ``g_weight = 1`` gives A* or
    Dijkstra (``h_kind = 0``), ``g_weight = 0`` greedy best-first.

    ``corner_a[k], corner_b[k]`` are the offsets of the two orthogonal cells a
    diagonal move ``k`` passes; 0 disables the check. ``pos`` must be filled with
    UNSEEN; on return it marks CLOSED nodes. ``g`` and ``parent`` need no
    initialisation: they are only read for nodes already seen.

    Returns (status, expansions).
    """
    cap = 1024
    heap_node = np.empty(cap, np.int32)
    heap_f = np.empty(cap, np.float64)
    heap_h = np.empty(cap, np.float64)
    size = 0
    goal_x = goal % width_p
    goal_y = goal // width_p
    n_off = offsets.shape[0]
    use_mult = step_mult.shape[0] > 0
    use_prio = prio_add.shape[0] > 0

    g[start] = 0.0
    parent[start] = -1
    h0 = h_scale * _heuristic(h_kind, start % width_p - goal_x, start // width_p - goal_y)
    heap_node[0] = start
    heap_f[0] = h0 + (prio_add[start] if use_prio else 0.0)
    heap_h[0] = h0
    pos[start] = 0
    size = 1
    expansions = 0

    while size > 0:
        node = heap_node[0]
        # Pop the root. Bottom-up: walk the hole down to a leaf along the smaller
        # child (one branch-free comparison per level), then sift the former last
        # entry up from there; it usually belongs near the bottom.
        size -= 1
        if size > 0:
            ln = heap_node[size]
            lf = heap_f[size]
            lh = heap_h[size]
            i = 0
            while True:
                c = 2 * i + 1
                if c + 1 < size:
                    c += _before(heap_f[c + 1], heap_h[c + 1], heap_f[c], heap_h[c])
                elif c >= size:
                    break
                moved = heap_node[c]
                heap_node[i] = moved
                heap_f[i] = heap_f[c]
                heap_h[i] = heap_h[c]
                pos[moved] = i
                i = c
            while i > 0:
                up = (i - 1) >> 1
                if _before(lf, lh, heap_f[up], heap_h[up]):
                    moved = heap_node[up]
                    heap_node[i] = moved
                    heap_f[i] = heap_f[up]
                    heap_h[i] = heap_h[up]
                    pos[moved] = i
                    i = up
                else:
                    break
            heap_node[i] = ln
            heap_f[i] = lf
            heap_h[i] = lh
            pos[ln] = i
        pos[node] = CLOSED
        if node == goal:
            return STATUS_FOUND, expansions
        if expansions >= max_expansions:
            return STATUS_EXPANSION_LIMIT, expansions
        expansions += 1
        g_node = g[node]
        # Offset of this node from the goal; neighbours add (move_dx, move_dy).
        rel_x = node % width_p - goal_x
        rel_y = node // width_p - goal_y

        for k in range(n_off):
            nb = node + offsets[k]
            if passable[nb] == 0:
                continue
            p = pos[nb]
            if p == CLOSED:
                continue
            ca = corner_a[k]
            if ca != 0 and (passable[node + ca] == 0 or passable[node + corner_b[k]] == 0):
                continue
            cost = step_len[k] * step_mult[nb] if use_mult else step_len[k]
            tg = g_node + cost
            if p == UNSEEN:
                g[nb] = tg
                parent[nb] = node
                h = h_scale * _heuristic(h_kind, rel_x + move_dx[k], rel_y + move_dy[k])
                f = g_weight * tg + h
                if use_prio:
                    f += prio_add[nb]
                if size == cap:
                    cap *= 2
                    heap_node = _grown(heap_node, size, cap)
                    heap_f = _grown(heap_f, size, cap)
                    heap_h = _grown(heap_h, size, cap)
                i = size
                size += 1
            elif tg < g[nb]:
                g[nb] = tg
                parent[nb] = node
                i = p
                h = heap_h[i]
                f = g_weight * tg + h
                if use_prio:
                    f += prio_add[nb]
            else:
                continue
            # Sift up from slot i.
            while i > 0:
                up = (i - 1) >> 1
                if _before(f, h, heap_f[up], heap_h[up]):
                    heap_node[i] = heap_node[up]
                    heap_f[i] = heap_f[up]
                    heap_h[i] = heap_h[up]
                    pos[heap_node[i]] = i
                    i = up
                else:
                    break
            heap_node[i] = nb
            heap_f[i] = f
            heap_h[i] = h
            pos[nb] = i
    return STATUS_NO_PATH, expansions


@njit(cache=True, inline="always")
def _bit_length(x: np.uint64, scratch_f: np.ndarray, scratch_u: np.ndarray) -> int:
    """Exact bit length of ``x``: the exponent of a double that holds it exactly."""
    if x == 0:
        return 0
    shift = 0
    if x >= np.uint64(1 << 53):
        x = x >> np.uint64(11)
        shift = 11
    scratch_f[0] = float(x)
    return int((scratch_u[0] >> np.uint64(52)) - np.uint64(1022)) + shift


@njit(cache=True)
def monotone_search(
    passable: np.ndarray,
    width_p: int,
    start: int,
    goal: int,
    offsets: np.ndarray,
    move_dx: np.ndarray,
    move_dy: np.ndarray,
    step_len: np.ndarray,
    corner_a: np.ndarray,
    corner_b: np.ndarray,
    h_kind: int,
    max_expansions: int,
    g: np.ndarray,
    parent: np.ndarray,
    closed: np.ndarray,
) -> tuple[int, int]:
    """A* (or Dijkstra, ``h_kind = 0``) with a consistent heuristic, on a radix heap.

    With a consistent heuristic the popped priorities never decrease, which is
    what a radix heap (Ahuja, Mehlhorn, Orlin, Tarjan 1990) needs. Keys are the
    IEEE bit patterns of the non-negative float64 priorities, which order like the
    numbers; an item sits in the bucket given by the highest bit where its key
    differs from the last popped one. Bucket 0 (keys equal to the last popped) is
    a LIFO stack, the deterministic tie-break. Uniform step costs make many exact
    ties, which this handles in O(1); rounding can put a new key an ulp below the
    last popped one, and such keys are clamped to it.

    Entries are never moved inside the queue: improving a node pushes a new entry
    and the stale one is skipped when popped (``closed``). ``g`` must be filled
    with +inf and ``closed`` with 0. Returns (status, expansions).
    """
    cap = 4096
    item_key = np.empty(cap, np.uint64)
    item_node = np.empty(cap, np.int32)
    item_next = np.empty(cap, np.int32)
    free = -1
    used = 0
    head = np.full(65, -1, np.int32)
    key_f = np.empty(1, np.float64)
    key_u = key_f.view(np.uint64)
    scratch_f = np.empty(1, np.float64)
    scratch_u = scratch_f.view(np.uint64)
    goal_x = goal % width_p
    goal_y = goal // width_p
    n_off = offsets.shape[0]

    g[start] = 0.0
    parent[start] = -1
    key_f[0] = _heuristic(h_kind, start % width_p - goal_x, start // width_p - goal_y)
    last = key_u[0]
    item_key[0] = last
    item_node[0] = start
    item_next[0] = -1
    used = 1
    head[0] = 0
    count = 1
    expansions = 0
    while count > 0:
        if head[0] == -1:
            # Refill bucket 0: the smallest key of the lowest non-empty bucket
            # becomes the new reference, and that bucket's items move down.
            b = 1
            while head[b] == -1:
                b += 1
            it = head[b]
            smallest = item_key[it]
            while it != -1:
                if item_key[it] < smallest:
                    smallest = item_key[it]
                it = item_next[it]
            last = smallest
            it = head[b]
            head[b] = -1
            while it != -1:
                following = item_next[it]
                bucket = _bit_length(item_key[it] ^ last, scratch_f, scratch_u)
                item_next[it] = head[bucket]
                head[bucket] = it
                it = following
        it = head[0]
        head[0] = item_next[it]
        node = item_node[it]
        item_next[it] = free
        free = it
        count -= 1
        if closed[node] != 0:
            continue
        closed[node] = 1
        if node == goal:
            return STATUS_FOUND, expansions
        if expansions >= max_expansions:
            return STATUS_EXPANSION_LIMIT, expansions
        expansions += 1
        g_node = g[node]
        rel_x = node % width_p - goal_x
        rel_y = node // width_p - goal_y
        for k in range(n_off):
            nb = node + offsets[k]
            if passable[nb] == 0 or closed[nb] != 0:
                continue
            ca = corner_a[k]
            if ca != 0 and (passable[node + ca] == 0 or passable[node + corner_b[k]] == 0):
                continue
            tg = g_node + step_len[k]
            if tg >= g[nb]:
                continue
            g[nb] = tg
            parent[nb] = node
            key_f[0] = tg + _heuristic(h_kind, rel_x + move_dx[k], rel_y + move_dy[k])
            key = key_u[0]
            if key < last:
                key = last
            if free != -1:
                it = free
                free = item_next[it]
            else:
                if used == cap:
                    cap *= 2
                    item_key = _grown(item_key, used, cap)
                    item_node = _grown(item_node, used, cap)
                    item_next = _grown(item_next, used, cap)
                it = used
                used += 1
            item_key[it] = key
            item_node[it] = nb
            bucket = _bit_length(key ^ last, scratch_f, scratch_u)
            item_next[it] = head[bucket]
            head[bucket] = it
            count += 1
    return STATUS_NO_PATH, expansions


@njit(cache=True)
def breadth_first_search(
    passable: np.ndarray,
    start: int,
    goal: int,
    offsets: np.ndarray,
    corner_a: np.ndarray,
    corner_b: np.ndarray,
    max_expansions: int,
    parent: np.ndarray,
    pos: np.ndarray,
) -> tuple[int, int]:
    """FIFO breadth-first search: fewest steps. ``pos`` filled with UNSEEN on entry.

    Returns (status, expansions).
    """
    queue = np.empty(passable.shape[0], np.int32)
    head = 0
    tail = 1
    queue[0] = start
    pos[start] = 0
    parent[start] = -1
    n_off = offsets.shape[0]
    expansions = 0
    while head < tail:
        node = queue[head]
        head += 1
        if node == goal:
            return STATUS_FOUND, expansions
        if expansions >= max_expansions:
            return STATUS_EXPANSION_LIMIT, expansions
        expansions += 1
        for k in range(n_off):
            nb = node + offsets[k]
            if passable[nb] == 0 or pos[nb] != UNSEEN:
                continue
            ca = corner_a[k]
            if ca != 0 and (passable[node + ca] == 0 or passable[node + corner_b[k]] == 0):
                continue
            pos[nb] = 0
            parent[nb] = node
            queue[tail] = nb
            tail += 1
    return STATUS_NO_PATH, expansions


@njit(cache=True)
def seed_search(
    occupied: np.ndarray,
    passable: np.ndarray,
    penalty: np.ndarray,
    width_p: int,
    height_p: int,
    start: int,
    goal: int,
    offsets: np.ndarray,
    step_len: np.ndarray,
    corner_a: np.ndarray,
    corner_b: np.ndarray,
    max_expansions: int,
    g: np.ndarray,
    parent: np.ndarray,
    closed: np.ndarray,
) -> tuple[int, int]:
    """The paper's search, bit for bit (see :mod:`clearnav.planning.seed`).

    Open list: a lazy binary heap ordered by (f, x, y) with duplicates; a popped
    closed node is skipped. The relax test ignores the closed set, so a closed
    node can be re-parented (and re-pushed) but is never expanded again.
    ``f = g + euclid(node, goal) + penalty[node]``, g accumulated step by step.
    ``occupied`` decides corner cutting, ``passable`` (not occupied and clearance
    ≥ d_min) decides entry. ``g`` must be filled with +inf, ``closed`` with 0.
    """
    cap = 1024
    heap_f = np.empty(cap, np.float64)
    heap_k = np.empty(cap, np.int64)
    heap_n = np.empty(cap, np.int32)
    goal_x = goal % width_p
    goal_y = goal // width_p
    g[start] = 0.0
    parent[start] = -1
    heap_f[0] = 0.0
    heap_k[0] = (start % width_p) * height_p + start // width_p
    heap_n[0] = start
    size = 1
    expansions = 0
    n_off = offsets.shape[0]
    while size > 0:
        node = heap_n[0]
        size -= 1
        if size > 0:
            lf = heap_f[size]
            lk = heap_k[size]
            ln = heap_n[size]
            i = 0
            while True:
                c = 2 * i + 1
                if c >= size:
                    break
                if c + 1 < size and (
                    heap_f[c + 1] < heap_f[c]
                    or (heap_f[c + 1] == heap_f[c] and heap_k[c + 1] < heap_k[c])
                ):
                    c += 1
                if heap_f[c] < lf or (heap_f[c] == lf and heap_k[c] < lk):
                    heap_f[i] = heap_f[c]
                    heap_k[i] = heap_k[c]
                    heap_n[i] = heap_n[c]
                    i = c
                else:
                    break
            heap_f[i] = lf
            heap_k[i] = lk
            heap_n[i] = ln
        if closed[node] != 0:
            continue
        if node == goal:
            return STATUS_FOUND, expansions
        if expansions >= max_expansions:
            return STATUS_EXPANSION_LIMIT, expansions
        closed[node] = 1
        expansions += 1
        g_node = g[node]
        for k in range(n_off):
            nb = node + offsets[k]
            if passable[nb] == 0:
                continue
            ca = corner_a[k]
            if ca != 0 and (occupied[node + ca] != 0 or occupied[node + corner_b[k]] != 0):
                continue
            tg = g_node + step_len[k]
            if tg < g[nb]:
                g[nb] = tg
                parent[nb] = node
                dx = nb % width_p - goal_x
                dy = nb // width_p - goal_y
                f = tg + math.sqrt(float(dx * dx + dy * dy)) + penalty[nb]
                key = (nb % width_p) * height_p + nb // width_p
                if size == cap:
                    cap *= 2
                    heap_f = _grown(heap_f, size, cap)
                    heap_k = _grown(heap_k, size, cap)
                    heap_n = _grown(heap_n, size, cap)
                i = size
                size += 1
                while i > 0:
                    up = (i - 1) >> 1
                    if f < heap_f[up] or (f == heap_f[up] and key < heap_k[up]):
                        heap_f[i] = heap_f[up]
                        heap_k[i] = heap_k[up]
                        heap_n[i] = heap_n[up]
                        i = up
                    else:
                        break
                heap_f[i] = f
                heap_k[i] = key
                heap_n[i] = nb
    return STATUS_NO_PATH, expansions


@njit(cache=True)
def trace_path(parent: np.ndarray, goal: int, width_p: int) -> np.ndarray:
    """(N, 2) int64 cells [x, y] (unpadded) from the start to ``goal``."""
    n = 1
    node = goal
    while parent[node] != -1:
        node = parent[node]
        n += 1
    out = np.empty((n, 2), np.int64)
    node = goal
    for i in range(n - 1, -1, -1):
        out[i, 0] = node % width_p - 1
        out[i, 1] = node // width_p - 1
        node = parent[node]
    return out
