"""Figures of a path against a clearance map (the paper's table columns and more)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from clearnav.errors import ParameterError
from clearnav.grid.clearance import ClearanceMap
from clearnav.grid.navmap import NavigationMap
from clearnav.planning._prepare import path_length_cells
from clearnav.planning.result import PlanResult

__all__ = ["PathMetrics", "path_metrics"]


@dataclass(frozen=True)
class PathMetrics:
    """Clearance figures over every path cell, start and goal included.

    Attributes
    ----------
    length_cells : float
        Sum of Euclidean step lengths, cells.
    min_clearance, mean_clearance : float
        Minimum and mean clearance of the path cells, cells (``nan`` for an empty path).
    safe_fraction : float
        Share of path cells with clearance ≥ ``safe_clearance`` (0..1).
    safe_clearance : float
        The threshold used for ``safe_fraction``, cells (the paper uses 3).
    """

    length_cells: float
    min_clearance: float
    mean_clearance: float
    safe_fraction: float
    safe_clearance: float


def path_metrics(
    path_cells: ArrayLike | PlanResult,
    clearance: ClearanceMap | NavigationMap,
    *,
    safe_clearance: float = 3.0,
) -> PathMetrics:
    """Length and clearance statistics of an (N, 2) ``[x, y]`` cell path.

    Parameters
    ----------
    path_cells : (N, 2) int array or PlanResult
        The path's cells ``[x, y]`` (a result's ``path_cells``).
    clearance : ClearanceMap or NavigationMap
        The clearance to judge it by, cells (a navigation map's ``clearance``).
    safe_clearance : float
        Threshold of ``safe_fraction``, cells (the paper's 3).

    >>> from clearnav.grid import clearance_map
    >>> grid = np.zeros((3, 4), dtype=bool); grid[0, :] = True
    >>> m = path_metrics([[0, 2], [1, 2], [2, 1]], clearance_map(grid))
    >>> round(m.length_cells, 4), m.min_clearance, round(m.mean_clearance, 4)
    (2.4142, 1.0, 1.6667)
    """
    if isinstance(path_cells, PlanResult):
        path_cells = path_cells.path_cells
    if isinstance(clearance, NavigationMap):
        clearance = clearance.clearance
    path = np.asarray(path_cells, dtype=np.int64).reshape(-1, 2)
    if not math.isfinite(safe_clearance):
        raise ParameterError(f"safe_clearance must be finite, got {safe_clearance!r}")
    if len(path) == 0:
        nan = math.nan
        return PathMetrics(0.0, nan, nan, nan, safe_clearance)
    h, w = clearance.distance_cells.shape
    xs, ys = path[:, 0], path[:, 1]
    if np.any((xs < 0) | (xs >= w) | (ys < 0) | (ys >= h)):
        raise ParameterError(f"path has cells outside the {w}x{h} clearance map")
    d = clearance.distance_cells[ys, xs]
    return PathMetrics(
        length_cells=path_length_cells(path),
        min_clearance=float(d.min()),
        mean_clearance=float(d.mean()),
        safe_fraction=float(np.count_nonzero(d >= safe_clearance) / len(d)),
        safe_clearance=float(safe_clearance),
    )
