"""Seeded start/goal pairs where the robot fits, always connected.

Connectivity: the passable cells of a navigation map are the known-free cells
where the robot's floor holds. 8-connected moves without corner cutting reach
exactly the 4-connected components of that mask (a legal diagonal step has both
orthogonal cells passable, so it can be replaced by two straight steps), so a
pair is drawn inside one 4-connected component
(:func:`~clearnav.grid.components.label_components`); no search is wasted on
disconnected pairs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from clearnav import _validate
from clearnav.errors import NoFreePairError
from clearnav.grid.components import label_components
from clearnav.grid.navmap import NavigationMap

__all__ = ["PlanningPair", "passable_known_free", "sample_pairs"]

# Random goals tried inside a component before listing every far-enough cell.
_GOAL_DRAWS = 32


@dataclass(frozen=True)
class PlanningPair:
    """A start/goal query.

    Attributes
    ----------
    index : int
        Position in the drawn sequence, from 0.
    start, goal : tuple of int
        Cells ``(x, y)`` = (column, row).
    distance_m : float
        Straight-line distance between the cell centres, metres.
    """

    index: int
    start: tuple[int, int]
    goal: tuple[int, int]
    distance_m: float


def passable_known_free(nav: NavigationMap) -> NDArray[np.bool_]:
    """(H, W) bool: known-free cells (never unknown, whatever the policy) where the robot fits."""
    out: NDArray[np.bool_] = nav.grid.free & nav.passable
    return out


def sample_pairs(
    nav: NavigationMap,
    *,
    count: int,
    seed: int,
    min_distance_m: float,
) -> tuple[PlanningPair, ...]:
    """Draw ``count`` connected start/goal pairs where the robot fits.

    Both cells are known free and passable on ``nav`` (the robot's floor holds),
    lie in the same 4-connected component of such cells, differ, and are at least
    ``min_distance_m`` apart (straight line between centres). The start is drawn
    uniformly among the cells that have such a partner, the goal uniformly among
    its partners. Pairs may repeat on a map with few of them.

    Raises
    ------
    NoFreePairError
        No such pair exists (the map is too small, too cluttered or all occupied).

    Examples
    --------
    >>> from clearnav.grid import OccupancyGrid, navigation_map
    >>> grid = OccupancyGrid(np.zeros((6, 40), dtype=bool), resolution_m=0.1)
    >>> nav = navigation_map(grid, robot_radius_m=0.1)
    >>> pairs = sample_pairs(nav, count=2, seed=1, min_distance_m=3.0)
    >>> all(p.distance_m >= 3.0 for p in pairs), len(pairs)
    (True, 2)
    """
    grid = nav.grid
    floor = nav.min_clearance_cells
    what = "to obstacle edges" if nav.floor_to == "edges" else "between centres"
    n = _validate.count("count", count)
    min_dist = _validate.non_negative("min_distance_m", min_distance_m)
    res = grid.resolution_m
    passable = passable_known_free(nav)
    labels, n_comp = label_components(passable)
    where = f"map {grid.name or '(unnamed)'} ({grid.width}x{grid.height} cells, {res:g} m/cell)"
    rule = (
        f"two known-free cells with clearance >= {floor:.3g} cells {what}, connected and at least "
        f"{min_dist:g} m apart"
    )
    if n_comp == 0:
        raise NoFreePairError(
            f"{where} has no free cell with clearance >= {floor:.3g} cells {what} "
            f"({int(grid.free.sum())} known-free cells in all); need {rule}"
        )
    ys, xs = np.nonzero(passable)
    comp = labels[ys, xs]
    order = np.argsort(comp, kind="stable")
    xs_sorted, ys_sorted, comp_sorted = xs[order], ys[order], comp[order]
    bounds = np.searchsorted(comp_sorted, np.arange(1, n_comp + 2))
    first, last = bounds[:-1], bounds[1:]
    x_lo = np.minimum.reduceat(xs_sorted, first)
    x_hi = np.maximum.reduceat(xs_sorted, first)
    y_lo = np.minimum.reduceat(ys_sorted, first)
    y_hi = np.maximum.reduceat(ys_sorted, first)
    extent_m = np.hypot(x_hi - x_lo, y_hi - y_lo) * res
    # Necessary for a far-enough pair in a component; checked exactly per start below.
    eligible = (last - first >= 2) & (extent_m >= min_dist)
    if not eligible.any():
        raise NoFreePairError(
            f"{where}: no {rule}; the widest connected free region spans "
            f"{float(extent_m.max()):.2f} m"
        )
    candidates = np.nonzero(eligible[comp - 1])[0]  # indices into xs/ys, row-major
    rng = np.random.default_rng(seed)
    pairs: list[PlanningPair] = []
    max_starts = 1000 + 100 * n
    tries = 0
    while len(pairs) < n and tries < max_starts:
        tries += 1
        i = int(candidates[rng.integers(len(candidates))])
        sx, sy = int(xs[i]), int(ys[i])
        c = int(comp[i]) - 1
        lo, hi = int(first[c]), int(last[c])
        goal = None
        for _ in range(_GOAL_DRAWS):
            j = int(rng.integers(lo, hi))
            d = math.hypot(int(xs_sorted[j]) - sx, int(ys_sorted[j]) - sy) * res
            if d >= min_dist and d > 0:
                goal = j
                break
        if goal is None:
            gx, gy = xs_sorted[lo:hi], ys_sorted[lo:hi]
            dist = np.hypot(gx - sx, gy - sy) * res
            far = np.nonzero((dist >= min_dist) & (dist > 0))[0]
            if far.size == 0:
                continue
            goal = lo + int(far[rng.integers(far.size)])
        gx_, gy_ = int(xs_sorted[goal]), int(ys_sorted[goal])
        pairs.append(
            PlanningPair(
                index=len(pairs),
                start=(sx, sy),
                goal=(gx_, gy_),
                distance_m=math.hypot(gx_ - sx, gy_ - sy) * res,
            )
        )
    if not pairs:
        raise NoFreePairError(f"{where}: no {rule} (tried {tries} start cells)")
    if len(pairs) < n:
        raise NoFreePairError(
            f"{where}: found only {len(pairs)} of {n} pairs ({rule}) after trying {tries} "
            f"start cells; lower --min-distance-m or --robot-radius"
        )
    return tuple(pairs)
