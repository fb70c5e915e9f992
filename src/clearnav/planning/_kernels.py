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
from collections.abc import Callable
from typing import TypeVar

import numpy as np
from numba import njit

STATUS_FOUND = 0
STATUS_NO_PATH = 1
STATUS_EXPANSION_LIMIT = 2
STATUS_CANCELLED = 3

UNSEEN = -1
CLOSED = -2

# The search kernels release the GIL and store their expansion count in
# ``counter[0]`` every this many expansions (a power of two: one AND and a branch
# per expansion), so that a Python thread can report progress while they run. At
# the same point they read ``counter[1]``: a Python thread sets it to 1 to ask the
# search to stop, and it returns STATUS_CANCELLED (compiled code cannot be
# interrupted otherwise). So a cancel is seen within PROGRESS_EVERY expansions.
PROGRESS_EVERY = 1 << 12
_PROGRESS_MASK = PROGRESS_EVERY - 1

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
    # Strict lexicographic order (fa, ha) < (fb, hb) of the binary heaps:
    # best_first_search orders by (f, h), smaller h (deeper node) first;
    # seed_search by (f, x * height_p + y). Bitwise operators keep it free of branches.
    return (fa < fb) | ((fa == fb) & (ha < hb))


# Binary min-heaps in parallel arrays: slot i holds (nodes[i], keys[i], ties[i]),
# ordered by _before(key, tie); the children of slot i are 2i + 1 and 2i + 2.
# ``pos`` is the position index of an indexed heap (pos[node] = its slot, kept up
# to date by every move, which is what decrease-key needs); a heap that allows
# duplicates passes an empty array and gets no index. Capacity is the caller's:
# push only when size < nodes.shape[0] (see _heap_grown).
#
# The helpers are inlined by LLVM (forceinline), not at the Numba IR level
# (inline="always"): IR-level inlining makes every array argument a new
# reference, and the incref/decref pairs it adds around each push and pop are
# not pruned inside the search loop (the kernels ran 1.1-2.0x slower, measured).
# They allocate nothing, so they are compiled without reference counting
# (_nrt=False); inlined, they cost what the code written out in each kernel did.
# One set of types (int32 nodes, float64 keys and ties, int32 pos) serves every
# kernel, so each helper is compiled once.

_F = TypeVar("_F", bound=Callable[..., object])


def _heap_helper(func: _F) -> _F:
    """``njit`` for the heap helpers: cached, inlined by LLVM, no reference counting."""
    # _nrt is a private numba option, so numba's type stubs do not list it.
    jit = njit(cache=True, forceinline=True, _nrt=False)  # type: ignore[call-overload]
    out: _F = jit(func)
    return out


@njit(cache=True)
def _heap_grown(
    nodes: np.ndarray, keys: np.ndarray, ties: np.ndarray, size: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The heap's arrays with twice the capacity and the first ``size`` entries kept."""
    cap = 2 * nodes.shape[0]
    return _grown(nodes, size, cap), _grown(keys, size, cap), _grown(ties, size, cap)


@_heap_helper
def _heap_sift_up(
    nodes: np.ndarray,
    keys: np.ndarray,
    ties: np.ndarray,
    pos: np.ndarray,
    i: int,
    node: int,
    key: float,
    tie: float,
) -> None:
    """Put (node, key, tie) into the hole at slot ``i``, moving it up while it comes first.

    Entries it passes move down one level; an equal entry stays above (strict order).
    """
    indexed = pos.shape[0] > 0
    while i > 0:
        up = (i - 1) >> 1
        if not _before(key, tie, keys[up], ties[up]):
            break
        moved = nodes[up]
        nodes[i] = moved
        keys[i] = keys[up]
        ties[i] = ties[up]
        if indexed:
            pos[moved] = i
        i = up
    nodes[i] = node
    keys[i] = key
    ties[i] = tie
    if indexed:
        pos[node] = i


@_heap_helper
def _heap_push(
    nodes: np.ndarray,
    keys: np.ndarray,
    ties: np.ndarray,
    pos: np.ndarray,
    size: int,
    node: int,
    key: float,
    tie: float,
) -> None:
    """Add an entry to a heap of ``size`` entries (the caller counts it and checks capacity)."""
    _heap_sift_up(nodes, keys, ties, pos, size, node, key, tie)


@_heap_helper
def _heap_decrease_key(
    nodes: np.ndarray,
    keys: np.ndarray,
    ties: np.ndarray,
    pos: np.ndarray,
    node: int,
    key: float,
    tie: float,
) -> None:
    """Give ``node``, found through the index ``pos``, a key that does not come later."""
    _heap_sift_up(nodes, keys, ties, pos, pos[node], node, key, tie)


@_heap_helper
def _heap_pop(
    nodes: np.ndarray, keys: np.ndarray, ties: np.ndarray, pos: np.ndarray, size: int
) -> int:
    """Remove the root of a heap of ``size + 1`` entries and return its node.

    Bottom-up: walk the hole down to a leaf along the child that comes first (one
    branch-free comparison per level), then sift the former last entry up from
    there; it usually belongs near the bottom. The root's own ``pos`` is left to
    the caller.
    """
    root: int = nodes[0]
    if size > 0:
        indexed = pos.shape[0] > 0
        i = 0
        while True:
            c = 2 * i + 1
            if c + 1 < size:
                c += _before(keys[c + 1], ties[c + 1], keys[c], ties[c])
            elif c >= size:
                break
            moved = nodes[c]
            nodes[i] = moved
            keys[i] = keys[c]
            ties[i] = ties[c]
            if indexed:
                pos[moved] = i
            i = c
        _heap_sift_up(nodes, keys, ties, pos, i, nodes[size], keys[size], ties[size])
    return root


@njit(cache=True, inline="always")
def _landmark_bound(
    node: int, lm_to: np.ndarray, lm_from: np.ndarray, goal_to: np.ndarray,
    goal_from: np.ndarray,
) -> float:  # fmt: skip
    """ALT lower bound on the cost from ``node`` to the goal (Goldberg & Harrelson 2005).

    By the triangle inequality on directed costs, d(n, t) >= d(n, L) - d(t, L) and
    d(n, t) >= d(L, t) - d(L, n) for every landmark L; a term with an infinite
    distance says nothing and is skipped. 0 when no term applies.
    """
    best = 0.0
    for i in range(lm_to.shape[0]):
        a = lm_to[i, node]
        b = goal_to[i]
        if a != np.inf and b != np.inf and a - b > best:
            best = a - b
        c = goal_from[i]
        e = lm_from[i, node]
        if c != np.inf and e != np.inf and c - e > best:
            best = c - e
    return best


@njit(cache=True, nogil=True)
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
    counter: np.ndarray,
    lm_to: np.ndarray,
    lm_from: np.ndarray,
) -> tuple[int, int]:
    """Best-first graph search with an indexed binary heap (decrease-key).

    ``lm_to[i]`` and ``lm_from[i]`` (K, N), when K > 0, are the exact costs to and
    from landmark i (:func:`cost_to_go`); each node's h is then also at least the
    ALT bound (:func:`_landmark_bound`), which is admissible and consistent for
    the directed costs, so an A* configuration stays optimal.

    Priority of a node: ``g_weight * g + h_scale * h + prio_add[node]``; entering
    ``nb`` costs ``step_len[k] * step_mult[nb]`` (``step_mult`` of length 0 means
    1 everywhere, ``prio_add`` of length 0 means 0). ``g_weight = 1`` gives A* or
    Dijkstra (``h_kind = 0``), ``g_weight = 0`` greedy best-first.

    ``corner_a[k], corner_b[k]`` are the offsets of the two orthogonal cells a
    diagonal move ``k`` passes; 0 disables the check. ``pos`` must be filled with
    UNSEEN; on return it marks CLOSED nodes. ``g`` and ``parent`` need no
    initialisation: they are only read for nodes already seen. ``counter`` is
    an int64 array of length 2: ``counter[0]`` receives the expansions so far
    every ``PROGRESS_EVERY`` expansions, and at that point a non-zero
    ``counter[1]`` (set by another thread) stops the search with
    ``STATUS_CANCELLED`` (see :data:`PROGRESS_EVERY`).

    Returns (status, expansions).
    """
    # The open list: an indexed heap ordered by (f, h), see _heap_sift_up.
    heap_node = np.empty(1024, np.int32)
    heap_f = np.empty(1024, np.float64)
    heap_h = np.empty(1024, np.float64)
    goal_x = goal % width_p
    goal_y = goal // width_p
    n_off = offsets.shape[0]
    use_mult = step_mult.shape[0] > 0
    use_prio = prio_add.shape[0] > 0

    n_lm = lm_to.shape[0]
    goal_to = np.empty(n_lm)
    goal_from = np.empty(n_lm)
    for i in range(n_lm):
        goal_to[i] = lm_to[i, goal]
        goal_from[i] = lm_from[i, goal]

    g[start] = 0.0
    parent[start] = -1
    h0 = h_scale * _heuristic(h_kind, start % width_p - goal_x, start // width_p - goal_y)
    if n_lm > 0:
        h0 = max(h0, _landmark_bound(start, lm_to, lm_from, goal_to, goal_from))
    f0 = h0 + (prio_add[start] if use_prio else 0.0)
    _heap_push(heap_node, heap_f, heap_h, pos, 0, start, f0, h0)
    size = 1
    expansions = 0

    while size > 0:
        size -= 1
        node = _heap_pop(heap_node, heap_f, heap_h, pos, size)
        pos[node] = CLOSED
        if node == goal:
            return STATUS_FOUND, expansions
        if expansions >= max_expansions:
            return STATUS_EXPANSION_LIMIT, expansions
        expansions += 1
        if (expansions & _PROGRESS_MASK) == 0:
            counter[0] = expansions
            if counter[1] != 0:
                return STATUS_CANCELLED, expansions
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
                if n_lm > 0:
                    h = max(h, _landmark_bound(nb, lm_to, lm_from, goal_to, goal_from))
                f = g_weight * tg + h
                if use_prio:
                    f += prio_add[nb]
                if size == heap_node.shape[0]:
                    heap_node, heap_f, heap_h = _heap_grown(heap_node, heap_f, heap_h, size)
                _heap_push(heap_node, heap_f, heap_h, pos, size, nb, f, h)
                size += 1
            elif tg < g[nb]:
                g[nb] = tg
                parent[nb] = node
                h = heap_h[p]
                f = g_weight * tg + h
                if use_prio:
                    f += prio_add[nb]
                _heap_decrease_key(heap_node, heap_f, heap_h, pos, nb, f, h)
    return STATUS_NO_PATH, expansions


# Lengths of the tie-breaking search as exact integer pairs (straight steps a,
# diagonal steps b), packed a << 32 | b in one int64: a step adds 1 << 32 or 1,
# equal lengths are equal integers, and the float a + b·√2 of a pair is the same
# bits however the pair was reached.
_PAIR_SHIFT = 32
_PAIR_LOW = (1 << 32) - 1
PAIR_STRAIGHT = 1 << 32
PAIR_DIAGONAL = 1


@njit(cache=True, inline="always")
def pair_length(p: int) -> float:
    """The length a + b·√2 of a packed pair, cells."""
    return float(p >> _PAIR_SHIFT) + float(p & _PAIR_LOW) * _SQRT2


@njit(cache=True, inline="always")
def _pair_less(p: int, q: int) -> bool:
    """Whether length p < length q, exactly (integer arithmetic, no rounding).

    With a = Δstraight and b = Δdiagonal, p - q = a + b·√2: its sign is plain
    when a and b agree, else that of a² - 2b² (a² = 2b² has no integer solution
    but 0, 0).
    """
    a = (p >> _PAIR_SHIFT) - (q >> _PAIR_SHIFT)
    b = (p & _PAIR_LOW) - (q & _PAIR_LOW)
    if a >= 0 and b >= 0:
        return False
    if a <= 0 and b <= 0:
        return True  # not both 0: that case returned above
    if a > 0:
        return a * a < 2 * b * b
    return a * a > 2 * b * b


@njit(cache=True, inline="always")
def _heuristic_pair(kind: int, dx: int, dy: int) -> int:
    """The heuristic as a packed pair (kinds 0, 1, 3, 4; the euclidean kind 2 has none: 0)."""
    dx = abs(dx)
    dy = abs(dy)
    if kind == 1:
        return (dx + dy) << _PAIR_SHIFT
    if kind == 3:
        lo = min(dx, dy)
        return ((max(dx, dy) - lo) << _PAIR_SHIFT) | lo
    if kind == 4:
        return max(dx, dy) << _PAIR_SHIFT
    return 0


@njit(cache=True, nogil=True)
def tie_break_search(
    passable: np.ndarray,
    tie_weight: np.ndarray,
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
    tie_h_scale: float,
    max_expansions: int,
    gp: np.ndarray,
    g2: np.ndarray,
    parent: np.ndarray,
    pos: np.ndarray,
    counter: np.ndarray,
) -> tuple[int, int]:
    """Shortest paths with the most clearance: A* on lexicographic (length, tie cost).

    The length is exact (``gp``: packed pairs, see :func:`pair_length`), so
    equally short paths tie exactly and the second cost decides between them:
    entering cell v adds ``step_len[k] * tie_weight[v]`` to ``g2`` (the caller's
    weight is 1/(d + 1) of v's clearance d). Lexicographic costs add like numbers,
    so Dijkstra's argument holds for the pair order, and a heuristic
    (h, ``tie_h_scale`` · h) with h consistent for the length and ``tie_h_scale``
    no larger than the smallest weight is consistent for the pair: the path
    returned is a shortest one, and among shortest ones it has the least tie
    cost. The heap orders by (f, g2 + h2), f the float of the exact pair f = g + h
    (kinds 0, 1, 3, 4); with the euclidean kind 2, f = length + h in floats, so
    rounding may split a tie between two equally short paths (never the length).

    Other arguments, ``pos``, ``counter`` and the return value as for
    :func:`best_first_search`; ``gp``, ``g2`` and ``parent`` need no initialisation.
    """
    heap_node = np.empty(1024, np.int32)
    heap_f = np.empty(1024, np.float64)
    heap_t = np.empty(1024, np.float64)
    goal_x = goal % width_p
    goal_y = goal // width_p
    n_off = offsets.shape[0]
    step_pair = np.empty(n_off, np.int64)
    for k in range(n_off):
        step_pair[k] = PAIR_DIAGONAL if move_dx[k] != 0 and move_dy[k] != 0 else PAIR_STRAIGHT
    exact = h_kind != 2

    gp[start] = 0
    g2[start] = 0.0
    parent[start] = -1
    dx0 = start % width_p - goal_x
    dy0 = start // width_p - goal_y
    hf = _heuristic(h_kind, dx0, dy0)
    f0 = pair_length(_heuristic_pair(h_kind, dx0, dy0)) if exact else hf
    _heap_push(heap_node, heap_f, heap_t, pos, 0, start, f0, tie_h_scale * hf)
    size = 1
    expansions = 0

    while size > 0:
        size -= 1
        node = _heap_pop(heap_node, heap_f, heap_t, pos, size)
        pos[node] = CLOSED
        if node == goal:
            return STATUS_FOUND, expansions
        if expansions >= max_expansions:
            return STATUS_EXPANSION_LIMIT, expansions
        expansions += 1
        if (expansions & _PROGRESS_MASK) == 0:
            counter[0] = expansions
            if counter[1] != 0:
                return STATUS_CANCELLED, expansions
        gp_node = gp[node]
        g2_node = g2[node]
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
            tp = gp_node + step_pair[k]
            t2 = g2_node + step_len[k] * tie_weight[nb]
            if p != UNSEEN:
                old = gp[nb]
                if tp == old:
                    if not t2 < g2[nb]:
                        continue
                elif not _pair_less(tp, old):
                    continue
            gp[nb] = tp
            g2[nb] = t2
            parent[nb] = node
            dx = rel_x + move_dx[k]
            dy = rel_y + move_dy[k]
            hf = _heuristic(h_kind, dx, dy)
            f = pair_length(tp + _heuristic_pair(h_kind, dx, dy)) if exact else pair_length(tp) + hf
            tie = t2 + tie_h_scale * hf
            if p == UNSEEN:
                if size == heap_node.shape[0]:
                    heap_node, heap_f, heap_t = _heap_grown(heap_node, heap_f, heap_t, size)
                _heap_push(heap_node, heap_f, heap_t, pos, size, nb, f, tie)
                size += 1
            else:
                _heap_decrease_key(heap_node, heap_f, heap_t, pos, nb, f, tie)
    return STATUS_NO_PATH, expansions


@njit(cache=True, nogil=True)
def tie_break_cost_to_go(
    passable: np.ndarray,
    tie_weight: np.ndarray,
    goal: int,
    offsets: np.ndarray,
    step_len: np.ndarray,
    corner_a: np.ndarray,
    corner_b: np.ndarray,
    dist: np.ndarray,
    counter: np.ndarray,
    succ: np.ndarray,
) -> int:
    """:func:`cost_to_go` for the tie-breaking cost: every cell's shortest path with the most clearance.

    Dijkstra backwards on the lexicographic (length, tie cost) of
    :func:`tie_break_search`; ``dist`` (filled with +inf) receives each cell's
    length to ``goal`` and ``succ`` its next cell on that path, so walking
    ``succ`` from any start gives the path :func:`tie_break_search` returns
    (up to ties in the tie cost). ``counter`` and the return value as for
    :func:`cost_to_go`.
    """
    n = passable.shape[0]
    n_off = offsets.shape[0]
    step_pair = np.empty(n_off, np.int64)
    for k in range(n_off):
        step_pair[k] = PAIR_DIAGONAL if step_len[k] > 1.0 else PAIR_STRAIGHT
    big = np.int64(1) << 62
    dp = np.full(n, big, np.int64)
    d2 = np.empty(n, np.float64)
    heap_node = np.empty(1024, np.int32)
    heap_key = np.empty(1024, np.float64)
    heap_tie = np.empty(1024, np.float64)
    no_index = np.empty(0, np.int32)
    dp[goal] = 0
    d2[goal] = 0.0
    succ[goal] = -1
    _heap_push(heap_node, heap_key, heap_tie, no_index, 0, goal, 0.0, 0.0)
    size = 1
    settled = 0
    while size > 0:
        size -= 1
        key = heap_key[0]
        tie = heap_tie[0]
        v = _heap_pop(heap_node, heap_key, heap_tie, no_index, size)
        length = pair_length(dp[v])
        if key > length or (key == length and tie > d2[v]):
            continue  # a stale entry
        settled += 1
        if (settled & _PROGRESS_MASK) == 0:
            counter[0] = settled
            if counter[1] != 0:
                return STATUS_CANCELLED
        dist[v] = length
        for k in range(n_off):
            u = v - offsets[k]  # the move k from u lands on v
            if passable[u] == 0:
                continue
            ca = corner_a[k]
            if ca != 0 and (passable[u + ca] == 0 or passable[u + corner_b[k]] == 0):
                continue
            tp = dp[v] + step_pair[k]
            t2 = d2[v] + step_len[k] * tie_weight[v]
            old = dp[u]
            if old != big:
                if tp == old:
                    if not t2 < d2[u]:
                        continue
                elif not _pair_less(tp, old):
                    continue
            dp[u] = tp
            d2[u] = t2
            succ[u] = v
            if size == heap_node.shape[0]:
                heap_node, heap_key, heap_tie = _heap_grown(heap_node, heap_key, heap_tie, size)
            _heap_push(heap_node, heap_key, heap_tie, no_index, size, u, pair_length(tp), t2)
            size += 1
    counter[0] = settled
    return STATUS_FOUND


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


@njit(cache=True, nogil=True)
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
    counter: np.ndarray,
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
    with +inf and ``closed`` with 0; ``counter`` as for :func:`best_first_search`.
    Returns (status, expansions).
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
        if (expansions & _PROGRESS_MASK) == 0:
            counter[0] = expansions
            if counter[1] != 0:
                return STATUS_CANCELLED, expansions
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


@njit(cache=True, nogil=True)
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
    counter: np.ndarray,
) -> tuple[int, int]:
    """FIFO breadth-first search: fewest steps. ``pos`` filled with UNSEEN on entry.

    ``counter`` as for :func:`best_first_search`.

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
        if (expansions & _PROGRESS_MASK) == 0:
            counter[0] = expansions
            if counter[1] != 0:
                return STATUS_CANCELLED, expansions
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
    # The open list: a heap ordered by (f, key) with key = x * height_p + y, which
    # is the paper's (f, x, y) order. The key is held as a float64 (exact below
    # 2**53) so this heap and best_first_search's share one compiled set of heap
    # helpers. Duplicates are allowed, so it has no index. Equal (f, key) pairs
    # are copies of one entry (the key names the cell), so the order is total and
    # any correct binary heap pops the same sequence as the paper's heapq.
    heap_n = np.empty(1024, np.int32)
    heap_f = np.empty(1024, np.float64)
    heap_k = np.empty(1024, np.float64)
    no_index = np.empty(0, np.int32)
    goal_x = goal % width_p
    goal_y = goal // width_p
    g[start] = 0.0
    parent[start] = -1
    key0 = float((start % width_p) * height_p + start // width_p)
    _heap_push(heap_n, heap_f, heap_k, no_index, 0, start, 0.0, key0)
    size = 1
    expansions = 0
    n_off = offsets.shape[0]
    while size > 0:
        size -= 1
        node = _heap_pop(heap_n, heap_f, heap_k, no_index, size)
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
                key = float((nb % width_p) * height_p + nb // width_p)
                if size == heap_n.shape[0]:
                    heap_n, heap_f, heap_k = _heap_grown(heap_n, heap_f, heap_k, size)
                _heap_push(heap_n, heap_f, heap_k, no_index, size, nb, f, key)
                size += 1
    return STATUS_NO_PATH, expansions


@njit(cache=True)
def trace_path_world(
    parent: np.ndarray, goal: int, width_p: int, origin_x: float, origin_y: float, res: float
) -> tuple[np.ndarray, np.ndarray, int]:
    """:func:`trace_path`, the cells' centres in metres and the number of diagonal steps.

    One pass instead of three NumPy ones: a short query on a small map spent more
    time building its result than searching.
    """
    path = trace_path(parent, goal, width_p)
    n = path.shape[0]
    world = np.empty((n, 2), np.float64)
    diagonal = 0
    for i in range(n):
        world[i, 0] = origin_x + (path[i, 0] + 0.5) * res
        world[i, 1] = origin_y + (path[i, 1] + 0.5) * res
        if i > 0 and path[i, 0] != path[i - 1, 0] and path[i, 1] != path[i - 1, 1]:
            diagonal += 1
    return path, world, diagonal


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


# -- Jump point search -------------------------------------------------------------
#
# Harabor & Grastien, "Online Graph Pruning for Pathfinding on Grid Maps" (AAAI
# 2011), on 8-connected grids where a diagonal step needs both cells beside it
# (no corner cutting, the rule of "Improving Jump Point Search", ICAPS 2014).
# With that rule a diagonal move has no forced neighbours (the two cells behind it
# are free by construction), and a straight move has one on a side whose cell
# behind (beside the previous cell) is blocked while the side cell is free: the
# robot may turn there (the side cell and the diagonal forward on that side).


# A jump scans many cells per expansion: the search also publishes its count and
# reads the stop flag after every this many scanned cells.
_SCAN_EVERY = 1 << 16


@njit(cache=True, inline="always")
def _jps_straight(passable: np.ndarray, width_p: int, node: int, dx: int, dy: int,
                  goal: int, scan: np.ndarray) -> int:  # fmt: skip
    """The first jump point from ``node`` along a straight direction, or -1.

    ``scan[0]`` counts the cells looked at.
    """
    step = dy * width_p + dx
    side = dx * width_p + dy  # the perpendicular offset (either sign is checked)
    n = node
    while True:
        scan[0] += 1
        n += step
        if passable[n] == 0:
            return -1
        if n == goal:
            return n
        back = n - step
        if (passable[n + side] != 0 and passable[back + side] == 0) or (
            passable[n - side] != 0 and passable[back - side] == 0
        ):
            return n


@njit(cache=True, inline="always")
def _jps_diagonal(passable: np.ndarray, width_p: int, node: int, dx: int, dy: int,
                  goal: int, scan: np.ndarray) -> int:  # fmt: skip
    """The first jump point from ``node`` along a diagonal, or -1 (``scan`` as above)."""
    n = node
    while True:
        scan[0] += 1
        if passable[n + dx] == 0 or passable[n + dy * width_p] == 0:
            return -1  # the step would cut a corner
        n += dy * width_p + dx
        if passable[n] == 0:
            return -1
        if n == goal:
            return n
        if (_jps_straight(passable, width_p, n, dx, 0, goal, scan) != -1
                or _jps_straight(passable, width_p, n, 0, dy, goal, scan) != -1):  # fmt: skip
            return n


@njit(cache=True, inline="always")
def _sign(v: int) -> int:
    return int(v > 0) - int(v < 0)


@njit(cache=True, inline="always")
def _reset(pos: np.ndarray, touched: np.ndarray, n_touched: int) -> None:
    for i in range(n_touched):
        pos[touched[i]] = UNSEEN


@njit(cache=True, nogil=True)
def jump_point_search(
    passable: np.ndarray,
    width_p: int,
    start: int,
    goal: int,
    h_kind: int,
    max_expansions: int,
    g: np.ndarray,
    parent: np.ndarray,
    pos: np.ndarray,
    counter: np.ndarray,
    table: np.ndarray,
) -> tuple[int, int]:
    """A* (Dijkstra with ``h_kind = 0``) over jump points, uniform costs, no corner cutting.

    ``table`` (N, 8), when it has rows, is the map's :func:`jump_table`: every jump
    is then a lookup (JPS+), with the same jump points, so the same path; with
    zero rows the jumps scan the grid.

    Same optimal cost as :func:`best_first_search` on the 8-neighbourhood without
    corner cutting and unit step multipliers; ``expansions`` counts jump points.
    On success the cells between consecutive jump points are linked in
    ``parent`` too, so :func:`trace_path` returns every cell. ``pos`` must be filled
    with UNSEEN; ``g``, ``parent`` and ``counter`` as for :func:`best_first_search`,
    except that the count is published and the stop flag read also after every
    ``_SCAN_EVERY`` cells scanned by the jumps (one expansion can scan a whole row).
    Returns (status, expansions), with every ``pos`` entry the search changed set
    back to UNSEEN (those alone, not the whole grid), ready for the next query.
    """
    heap_node = np.empty(1024, np.int32)
    heap_f = np.empty(1024, np.float64)
    heap_h = np.empty(1024, np.float64)
    goal_x = goal % width_p
    goal_y = goal // width_p
    dirs_x = np.empty(8, np.int64)
    dirs_y = np.empty(8, np.int64)
    scan = np.zeros(1, np.int64)
    next_check = _SCAN_EVERY
    touched = np.empty(1024, np.int32)
    touched[0] = start
    n_touched = 1
    use_table = table.shape[0] > 0

    g[start] = 0.0
    parent[start] = -1
    h0 = _heuristic(h_kind, start % width_p - goal_x, start // width_p - goal_y)
    _heap_push(heap_node, heap_f, heap_h, pos, 0, start, h0, h0)
    size = 1
    expansions = 0
    while size > 0:
        size -= 1
        node = _heap_pop(heap_node, heap_f, heap_h, pos, size)
        pos[node] = CLOSED
        if node == goal:
            _link_cells(parent, goal, width_p)
            _reset(pos, touched, n_touched)
            return STATUS_FOUND, expansions
        if expansions >= max_expansions:
            _reset(pos, touched, n_touched)
            return STATUS_EXPANSION_LIMIT, expansions
        expansions += 1
        if (expansions & _PROGRESS_MASK) == 0 or scan[0] >= next_check:
            next_check = scan[0] + _SCAN_EVERY
            counter[0] = expansions
            if counter[1] != 0:
                _reset(pos, touched, n_touched)
                return STATUS_CANCELLED, expansions
        x = node % width_p
        y = node // width_p
        # The directions to jump in: all eight from the start, else the pruned set.
        n_dirs = 0
        p = parent[node]
        if p == -1:
            for ddx in (-1, 0, 1):
                for ddy in (-1, 0, 1):
                    if ddx != 0 or ddy != 0:
                        dirs_x[n_dirs] = ddx
                        dirs_y[n_dirs] = ddy
                        n_dirs += 1
        else:
            dx = _sign(x - p % width_p)
            dy = _sign(y - p // width_p)
            dirs_x[0] = dx
            dirs_y[0] = dy
            n_dirs = 1
            if dx != 0 and dy != 0:
                dirs_x[1], dirs_y[1] = dx, 0
                dirs_x[2], dirs_y[2] = 0, dy
                n_dirs = 3
            else:
                side = dx * width_p + dy
                back = node - (dy * width_p + dx)
                for s in (1, -1):
                    if passable[node + s * side] != 0 and passable[back + s * side] == 0:
                        # Turn towards the side: the side cell, and the diagonal forward.
                        sx = s * dy  # the side's (x, y) direction: (dy, dx) turned
                        sy = s * dx
                        dirs_x[n_dirs], dirs_y[n_dirs] = sx, sy
                        dirs_x[n_dirs + 1], dirs_y[n_dirs + 1] = dx + sx, dy + sy
                        n_dirs += 2
        g_node = g[node]
        for k in range(n_dirs):
            ddx = dirs_x[k]
            ddy = dirs_y[k]
            if use_table:
                if ddx != 0 and ddy != 0:
                    jp = _plus_diagonal(table, width_p, node, ddx, ddy, goal)
                else:
                    jp = _plus_straight(table, width_p, node, ddx, ddy, goal)
            elif ddx != 0 and ddy != 0:
                jp = _jps_diagonal(passable, width_p, node, ddx, ddy, goal, scan)
            else:
                jp = _jps_straight(passable, width_p, node, ddx, ddy, goal, scan)
            if jp == -1:
                continue
            q = pos[jp]
            if q == CLOSED:
                continue
            steps = max(abs(jp % width_p - x), abs(jp // width_p - y))
            tg = g_node + (steps * _SQRT2 if ddx != 0 and ddy != 0 else float(steps))
            if q == UNSEEN:
                g[jp] = tg
                parent[jp] = node
                h = _heuristic(h_kind, jp % width_p - goal_x, jp // width_p - goal_y)
                if size == heap_node.shape[0]:
                    heap_node, heap_f, heap_h = _heap_grown(heap_node, heap_f, heap_h, size)
                _heap_push(heap_node, heap_f, heap_h, pos, size, jp, tg + h, h)
                size += 1
                if n_touched == touched.shape[0]:
                    touched = _grown(touched, n_touched, 2 * n_touched)
                touched[n_touched] = jp
                n_touched += 1
            elif tg < g[jp]:
                g[jp] = tg
                parent[jp] = node
                h = heap_h[q]
                _heap_decrease_key(heap_node, heap_f, heap_h, pos, jp, tg + h, h)
    _reset(pos, touched, n_touched)
    return STATUS_NO_PATH, expansions


# -- JPS+: jump distances precomputed (Rabin & Silva, "JPS+: An Extreme A* Speed
# Optimization for Static Uniform Cost Grids", Game AI Pro 2, 2015) ---------------
#
# ``table[n, d]`` for direction d of ``JPS_DIRS`` is k > 0 when the first jump
# point from n that way (as _jps_straight / _jps_diagonal find it, the goal apart)
# is k steps away, else -w, w >= 0 the legal steps before the way is blocked. A
# query then jumps in O(1): the goal only adds the rows and columns it lies on.

JPS_DIRS = np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1]],
                    dtype=np.int64)  # fmt: skip


@njit(cache=True, inline="always")
def _dir_index(dx: int, dy: int) -> int:
    """The row of ``JPS_DIRS`` holding (dx, dy)."""
    if dy == 0:
        return 0 if dx > 0 else 1
    if dx == 0:
        return 2 if dy > 0 else 3
    if dx > 0:
        return 4 if dy > 0 else 5
    return 6 if dy > 0 else 7


@njit(cache=True, nogil=True)
def jump_table(passable: np.ndarray, width_p: int, table: np.ndarray) -> None:
    """Fill ``table`` (N, 8), int16 or int32, with every passable cell's jump distances.

    One pass per direction, each cell from the one a step ahead of it (so the
    cells ahead are done first): O(8 N), straight directions before diagonals,
    which stop where a straight jump from the cell they reach would find one.
    """
    height_p = passable.shape[0] // width_p
    for d in range(8):
        dx = JPS_DIRS[d, 0]
        dy = JPS_DIRS[d, 1]
        step = dy * width_p + dx
        side = dx * width_p + dy
        y0, y1, ys = (height_p - 2, 0, -1) if dy > 0 else (1, height_p - 1, 1)
        x0, x1, xs = (width_p - 2, 0, -1) if dx > 0 else (1, width_p - 1, 1)
        dh = _dir_index(dx, 0) if dx != 0 else 0
        dv = _dir_index(0, dy) if dy != 0 else 0
        for y in range(y0, y1, ys):
            for x in range(x0, x1, xs):
                n = y * width_p + x
                if passable[n] == 0:
                    table[n, d] = 0
                    continue
                m = n + step
                if dx != 0 and dy != 0:
                    if passable[n + dx] == 0 or passable[n + dy * width_p] == 0 or passable[m] == 0:
                        table[n, d] = 0
                        continue
                    jumps = table[m, dh] > 0 or table[m, dv] > 0
                else:
                    if passable[m] == 0:
                        table[n, d] = 0
                        continue
                    jumps = (passable[m + side] != 0 and passable[n + side] == 0) or (
                        passable[m - side] != 0 and passable[n - side] == 0
                    )
                if jumps:
                    table[n, d] = 1
                else:
                    t = table[m, d]
                    table[n, d] = t + 1 if t > 0 else t - 1


@njit(cache=True, inline="always")
def _plus_straight(table: np.ndarray, width_p: int, node: int, dx: int, dy: int,
                   goal: int) -> int:  # fmt: skip
    """:func:`_jps_straight` from the table: the jump point, the goal on the way, or -1."""
    t = int(table[node, _dir_index(dx, dy)])
    reach = t if t > 0 else -t
    x = node % width_p
    y = node // width_p
    gx = goal % width_p
    gy = goal // width_p
    if dy == 0:
        if gy == y and (gx - x) * dx > 0 and abs(gx - x) <= reach:
            return goal
    elif gx == x and (gy - y) * dy > 0 and abs(gy - y) <= reach:
        return goal
    if t > 0:
        return node + t * (dy * width_p + dx)
    return -1


@njit(cache=True, inline="always")
def _plus_diagonal(table: np.ndarray, width_p: int, node: int, dx: int, dy: int,
                   goal: int) -> int:  # fmt: skip
    """:func:`_jps_diagonal` from the table (see :func:`_plus_straight`)."""
    t = int(table[node, _dir_index(dx, dy)])
    reach = t if t > 0 else -t
    best = t if t > 0 else reach + 1
    x = node % width_p
    y = node // width_p
    gx = goal % width_p
    gy = goal // width_p
    diag = dy * width_p + dx
    i = (gy - y) * dy  # steps to the goal's row, where the way may turn to it
    if 1 <= i < best:
        m = node + i * diag
        ahead = (gx - (x + i * dx)) * dx
        if ahead == 0 or (ahead > 0 and ahead <= abs(int(table[m, _dir_index(dx, 0)]))):
            best = i
    i = (gx - x) * dx  # steps to the goal's column
    if 1 <= i < best:
        m = node + i * diag
        ahead = (gy - (y + i * dy)) * dy
        if ahead == 0 or (ahead > 0 and ahead <= abs(int(table[m, _dir_index(0, dy)]))):
            best = i
    if best <= reach:
        return node + best * diag
    return -1


@njit(cache=True, nogil=True)
def _link_cells(parent: np.ndarray, goal: int, width_p: int) -> None:
    """Point every cell between consecutive jump points of the goal's path at the previous one."""
    node = goal
    while parent[node] != -1:
        p = parent[node]
        step = _sign(node // width_p - p // width_p) * width_p + _sign(node % width_p - p % width_p)
        c = node - step
        while c != p:
            parent[node] = c
            node = c
            c -= step
        parent[node] = p
        node = p


# -- Cost-to-go fields (replanning to the same goal) --------------------------------


@njit(cache=True, nogil=True)
def cost_to_go(
    passable: np.ndarray,
    step_mult: np.ndarray,
    goal: int,
    offsets: np.ndarray,
    step_len: np.ndarray,
    corner_a: np.ndarray,
    corner_b: np.ndarray,
    dist: np.ndarray,
    counter: np.ndarray,
    succ: np.ndarray,
    forward: bool = False,
) -> int:
    """Exact cost from every cell to ``goal``: Dijkstra backwards over the reversed moves.

    A move from u into v costs ``step_len[k] * step_mult[v]`` (the cell entered;
    ``step_mult`` of length 0 means 1), so the costs are directed and the search
    relaxes u from v with v's multiplier. With ``forward`` it is the cost from
    ``goal`` (then a source) to every cell instead. ``dist`` must be filled with
    +inf; cells that cannot reach the goal (or be reached) keep it. ``succ`` (length
    0: not kept), backwards only, receives each cell's next cell on its optimal path
    (the shortest-path tree :func:`repair_cost_to_go` needs). A binary heap with
    duplicate entries (stale ones skipped). ``counter`` as for :func:`best_first_search` (its stop flag ends
    the field early, returning STATUS_CANCELLED). Returns a status code.
    """
    heap_node = np.empty(1024, np.int32)
    heap_key = np.empty(1024, np.float64)
    heap_tie = np.empty(1024, np.float64)
    no_index = np.empty(0, np.int32)
    n_off = offsets.shape[0]
    use_mult = step_mult.shape[0] > 0
    keep_succ = succ.shape[0] > 0 and not forward
    dist[goal] = 0.0
    if keep_succ:
        succ[goal] = -1
    _heap_push(heap_node, heap_key, heap_tie, no_index, 0, goal, 0.0, 0.0)
    size = 1
    settled = 0
    while size > 0:
        size -= 1
        d = heap_key[0]
        v = _heap_pop(heap_node, heap_key, heap_tie, no_index, size)
        if d > dist[v]:
            continue  # a stale entry
        settled += 1
        if (settled & _PROGRESS_MASK) == 0:
            counter[0] = settled
            if counter[1] != 0:
                return STATUS_CANCELLED
        enter = step_mult[v] if use_mult else 1.0
        for k in range(n_off):
            if forward:
                u = v + offsets[k]  # the move k from v lands on u
                if passable[u] == 0:
                    continue
                ca = corner_a[k]
                if ca != 0 and (passable[v + ca] == 0 or passable[v + corner_b[k]] == 0):
                    continue
                nd = d + step_len[k] * (step_mult[u] if use_mult else 1.0)
                if nd < dist[u]:
                    dist[u] = nd
                    if size == heap_node.shape[0]:
                        heap_node, heap_key, heap_tie = _heap_grown(heap_node, heap_key,
                                                                    heap_tie, size)  # fmt: skip
                    _heap_push(heap_node, heap_key, heap_tie, no_index, size, u, nd, 0.0)
                    size += 1
                continue
            u = v - offsets[k]  # the move k from u lands on v
            if passable[u] == 0:
                continue
            ca = corner_a[k]
            if ca != 0 and (passable[u + ca] == 0 or passable[u + corner_b[k]] == 0):
                continue
            nd = d + step_len[k] * enter
            if nd < dist[u]:
                dist[u] = nd
                if keep_succ:
                    succ[u] = v
                if size == heap_node.shape[0]:
                    heap_node, heap_key, heap_tie = _heap_grown(heap_node, heap_key, heap_tie, size)
                _heap_push(heap_node, heap_key, heap_tie, no_index, size, u, nd, 0.0)
                size += 1
    counter[0] = settled
    return STATUS_FOUND


@njit(cache=True, inline="always")
def _move_cost(
    passable: np.ndarray, step_mult: np.ndarray, u: int, k: int, offsets: np.ndarray,
    step_len: np.ndarray, corner_a: np.ndarray, corner_b: np.ndarray,
) -> float:  # fmt: skip
    """Cost of move ``k`` from ``u`` (into the cell it lands on), +inf where it is illegal."""
    v = u + offsets[k]
    if passable[u] == 0 or passable[v] == 0:
        return np.inf
    ca = corner_a[k]
    if ca != 0 and (passable[u + ca] == 0 or passable[u + corner_b[k]] == 0):
        return np.inf
    return float(step_len[k] * (step_mult[v] if step_mult.shape[0] > 0 else 1.0))


@njit(cache=True)
def _settle_backwards(
    passable: np.ndarray, step_mult: np.ndarray, offsets: np.ndarray, step_len: np.ndarray,
    corner_a: np.ndarray, corner_b: np.ndarray, dist: np.ndarray, succ: np.ndarray,
    heap_node: np.ndarray, heap_key: np.ndarray, heap_tie: np.ndarray, size: int,
) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """Dijkstra backwards from the queued cells, lowering ``dist`` where it can; (settled, heap)."""
    no_index = np.empty(0, np.int32)
    n_off = offsets.shape[0]
    settled = 0
    while size > 0:
        size -= 1
        d = heap_key[0]
        v = _heap_pop(heap_node, heap_key, heap_tie, no_index, size)
        if d > dist[v]:
            continue
        settled += 1
        for k in range(n_off):
            u = v - offsets[k]
            c = _move_cost(passable, step_mult, u, k, offsets, step_len, corner_a, corner_b)
            nd = d + c
            if nd < dist[u]:
                dist[u] = nd
                succ[u] = v
                if size == heap_node.shape[0]:
                    heap_node, heap_key, heap_tie = _heap_grown(heap_node, heap_key, heap_tie, size)
                _heap_push(heap_node, heap_key, heap_tie, no_index, size, u, nd, 0.0)
                size += 1
    return settled, heap_node, heap_key, heap_tie


@njit(cache=True, nogil=True)
def repair_cost_to_go(
    passable_mid: np.ndarray,
    mult_mid: np.ndarray,
    passable_new: np.ndarray,
    mult_new: np.ndarray,
    changed: np.ndarray,
    offsets: np.ndarray,
    step_len: np.ndarray,
    corner_a: np.ndarray,
    corner_b: np.ndarray,
    dist: np.ndarray,
    succ: np.ndarray,
    max_cleared: int,
) -> tuple[int, int]:
    """Bring a :func:`cost_to_go` field (``dist`` and its tree ``succ``) up to changed costs.

    ``changed`` lists the cells whose passability or multiplier changed. The
    ``*_mid`` map is the old and new one's worse case per cell (passable in both,
    the larger multiplier): every move costs there at least what it did before
    and at least what it does now. Two phases, each exact (Ramalingam and Reps
    1996, the propagation D* Lite does incrementally):

    1. costs that rose: every cell left with no neighbour that still gives it
       its value on the mid map (its optimal paths all run through a move that
       became dearer or illegal) is cleared to +inf; the cleared cells are
       settled again by Dijkstra from their neighbours that kept their value,
       which are still exact (their paths cost what they did and no cost fell),
       giving the exact field of the mid map;
    2. costs that fell: every cell a cheaper or new move leaves from is relaxed,
       and the drops are propagated backwards by Dijkstra over the new map.

    Returns (cells cleared in phase 1, cells settled in both phases), or (-1, 0)
    with ``dist`` untouched (``succ`` still a valid tree for it) when phase 1
    would clear more than ``max_cleared`` cells: recomputing is then cheaper.
    """
    n_off = offsets.shape[0]
    n = dist.shape[0]
    cleared = np.empty(1024, np.int32)
    n_cleared = 0
    mark = np.zeros(n, np.uint8) if changed.shape[0] > 0 else np.zeros(0, np.uint8)
    heap_node = np.empty(1024, np.int32)
    heap_key = np.empty(1024, np.float64)
    heap_tie = np.empty(1024, np.float64)
    no_index = np.empty(0, np.int32)
    size = 0
    # Phase 1: the candidates are the changed cells and their neighbours (whose
    # moves into, past or out of them may have got dearer), taken in order of
    # their old cost-to-go, so every cell a candidate could lean on is decided
    # before it. A candidate keeps its value if some neighbour not cleared still
    # gives it on the mid map (it then leans on that one); else it is cleared and
    # the cells whose path ran through it become candidates.
    for i in range(changed.shape[0]):
        c = changed[i]
        for k in range(n_off + 1):
            u = c if k == n_off else c - offsets[k]
            if dist[u] == np.inf or mark[u] != 0:
                continue
            mark[u] = 2  # queued
            if size == heap_node.shape[0]:
                heap_node, heap_key, heap_tie = _heap_grown(heap_node, heap_key, heap_tie, size)
            _heap_push(heap_node, heap_key, heap_tie, no_index, size, u, dist[u], 0.0)
            size += 1
    while size > 0:
        size -= 1
        u = _heap_pop(heap_node, heap_key, heap_tie, no_index, size)
        if mark[u] != 2:
            continue
        mark[u] = 0
        if succ[u] < 0:
            continue  # the goal
        held = False
        if passable_mid[u] != 0:
            for k in range(n_off):
                x = u + offsets[k]
                if mark[x] == 1 or dist[x] == np.inf:
                    continue
                if dist[x] + _move_cost(passable_mid, mult_mid, u, k, offsets, step_len,
                                        corner_a, corner_b) <= dist[u]:  # fmt: skip
                    succ[u] = x
                    held = True
                    break
        if held:
            continue
        mark[u] = 1
        if n_cleared == max_cleared:
            return -1, 0
        if n_cleared == cleared.shape[0]:
            cleared = _grown(cleared, n_cleared, 2 * n_cleared)
        cleared[n_cleared] = u
        n_cleared += 1
        for k in range(n_off):
            w = u - offsets[k]
            if mark[w] == 0 and dist[w] != np.inf and succ[w] == u:
                mark[w] = 2
                if size == heap_node.shape[0]:
                    heap_node, heap_key, heap_tie = _heap_grown(heap_node, heap_key, heap_tie,
                                                                size)  # fmt: skip
                _heap_push(heap_node, heap_key, heap_tie, no_index, size, w, dist[w], 0.0)
                size += 1
    for i in range(n_cleared):
        dist[cleared[i]] = np.inf
        succ[cleared[i]] = -1
    for i in range(n_cleared):
        u = cleared[i]
        if passable_mid[u] == 0:
            continue
        for k in range(n_off):
            v = u + offsets[k]
            if dist[v] == np.inf:
                continue
            nd = dist[v] + _move_cost(passable_mid, mult_mid, u, k, offsets, step_len, corner_a,
                                      corner_b)  # fmt: skip
            if nd < dist[u]:
                dist[u] = nd
                succ[u] = v
        if dist[u] != np.inf:
            if size == heap_node.shape[0]:
                heap_node, heap_key, heap_tie = _heap_grown(heap_node, heap_key, heap_tie, size)
            _heap_push(heap_node, heap_key, heap_tie, no_index, size, u, dist[u], 0.0)
            size += 1
    settled, heap_node, heap_key, heap_tie = _settle_backwards(
        passable_mid, mult_mid, offsets, step_len, corner_a, corner_b, dist, succ, heap_node,
        heap_key, heap_tie, size,
    )  # fmt: skip
    # Phase 2: cells a changed cell lets leave more cheaply (entering it, passing its
    # corner, or leaving from it) are relaxed, then the drops spread backwards.
    size = 0
    for i in range(changed.shape[0]):
        c = changed[i]
        for k in range(n_off + 1):
            u = c if k == n_off else c - offsets[k]
            if passable_new[u] == 0:
                continue
            for j in range(n_off):
                v = u + offsets[j]
                if dist[v] == np.inf:
                    continue
                nd = dist[v] + _move_cost(passable_new, mult_new, u, j, offsets, step_len,
                                          corner_a, corner_b)  # fmt: skip
                if nd < dist[u]:
                    dist[u] = nd
                    succ[u] = v
                    if size == heap_node.shape[0]:
                        heap_node, heap_key, heap_tie = _heap_grown(heap_node, heap_key,
                                                                    heap_tie, size)  # fmt: skip
                    _heap_push(heap_node, heap_key, heap_tie, no_index, size, u, nd, 0.0)
                    size += 1
    more, heap_node, heap_key, heap_tie = _settle_backwards(
        passable_new, mult_new, offsets, step_len, corner_a, corner_b, dist, succ, heap_node,
        heap_key, heap_tie, size,
    )  # fmt: skip
    return n_cleared, settled + more


@njit(cache=True, nogil=True)
def follow_tree(succ: np.ndarray, start: int, goal: int, parent: np.ndarray) -> tuple[int, int]:
    """Walk from ``start`` along a cost-to-go field's tree ``succ`` to its goal, linking ``parent``.

    One read per step, so a walk over a field that has left the processor's caches
    costs a cache miss per step, where choosing the best neighbour from the field
    would read three arrays around every cell (each tree move is optimal: the
    cost is the field's value at ``start``). Returns (status, steps).
    """
    parent[start] = -1
    node = start
    steps = 0
    limit = succ.shape[0]
    while node != goal:
        nxt = succ[node]
        if nxt < 0 or steps >= limit:
            return STATUS_NO_PATH, steps
        parent[nxt] = node
        node = nxt
        steps += 1
    return STATUS_FOUND, steps
