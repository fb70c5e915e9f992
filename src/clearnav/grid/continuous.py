"""Exact clearance anywhere in the map frame: at a point, along a segment, along a path.

A grid planner's path joins cell centres, but a smoothed path, a shortcut or a
robot's trajectory does not. :class:`ClearanceField` answers OMPL's
``clearance()`` question for any point of a :class:`~clearnav.grid.NavigationMap`,
exactly, in metres, with the distance its floor is measured by:

- ``"edges"`` (a robot radius): from the point to the nearest blocked cell's
  *square* (and to the map edge when the border is an obstacle) — the body
  clearance, what decides whether a disc robot fits;
- ``"centres"`` (a literal ``d_min``): from the point to the nearest blocked cell's
  *centre*, Euclidean, the continuous form of the paper's clearance.

Segment minima are exact too (see :mod:`clearnav.grid._segment_kernels`): every
point of a segment is accounted for, not samples of it, so "the segment keeps
the floor" is a guarantee, not a sampling claim.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav.errors import ParameterError
from clearnav.grid import _segment_kernels as _k
from clearnav.grid.clearance import euclidean_distance_transform
from clearnav.grid.navmap import NavigationMap

__all__ = ["ClearanceField", "MeasureTo"]

MeasureTo = Literal["edges", "centres"]


class ClearanceField:
    """Exact clearance of points, segments and polylines of one navigation map, metres.

    Parameters
    ----------
    nav : NavigationMap
        The world: its blocked cells, its border policy and its floor.
    to : {"edges", "centres"}, optional
        What the distance is measured to: blocked squares, or blocked centres;
        default the map's own ``floor_to`` (edges for a robot radius).

    Attributes
    ----------
    floor_m : float
        The map's clearance floor in metres on this measure (robot radius + safety
        margin, or ``d_min`` × resolution); a path that keeps it is passable.

    Examples
    --------
    >>> from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
    >>> occ = np.zeros((5, 5), dtype=bool); occ[2, 2] = True   # square [2, 3) m
    >>> nav = navigation_map(OccupancyGrid(occ), ClearanceParams(border="open"))
    >>> field = ClearanceField(nav)
    >>> field.at(1.5, 2.5), field.at(1.0, 1.0)
    (0.5, 1.4142135623730951)
    >>> field.segment_min((0.5, 1.5), (4.5, 1.5))   # passes 0.5 m below the square
    0.5
    """

    def __init__(self, nav: NavigationMap, to: MeasureTo | None = None) -> None:
        if not isinstance(nav, NavigationMap):
            raise ParameterError(f"nav must be a NavigationMap, got {type(nav).__name__}")
        measure = nav.floor_to if to is None else to
        if measure not in ("edges", "centres"):
            raise ParameterError(f"to must be 'edges' or 'centres', got {to!r}")
        self.nav = nav
        self.to: MeasureTo = measure
        grid = nav.grid
        pad = np.full((grid.height + 2, grid.width + 2), nav.border_is_obstacle, dtype=np.bool_)
        pad[1:-1, 1:-1] = nav.blocked
        self._pad = pad
        self._edges = measure == "edges"
        if self._edges:
            value = nav.body_clearance.distance_cells
        else:
            value = euclidean_distance_transform(pad)[1:-1, 1:-1]
        self._value: NDArray[np.float64] = np.ascontiguousarray(value, dtype=np.float64)
        self._res = grid.resolution_m
        self._ox = grid.origin_x_m
        self._oy = grid.origin_y_m
        if measure == nav.floor_to:
            self.floor_m = nav.min_clearance_cells * self._res
        else:
            self.floor_m = 0.0

    @property
    def kernel_inputs(self) -> tuple[NDArray[np.bool_], NDArray[np.float64], bool]:
        """``(blocked_pad, centre_value, edges)`` as the kernels take them."""
        return self._pad, self._value, self._edges

    def to_cells(self, points_m: ArrayLike) -> NDArray[np.float64]:
        """(N, 2) metres in the map frame as the kernels' cell coordinates (centre (i, j) at (i, j))."""
        p = np.asarray(points_m, dtype=np.float64).reshape(-1, 2)
        if not np.all(np.isfinite(p)):
            raise ParameterError("points must be finite numbers (metres)")
        out = np.empty_like(p)
        out[:, 0] = (p[:, 0] - self._ox) / self._res - 0.5
        out[:, 1] = (p[:, 1] - self._oy) / self._res - 0.5
        return out

    def to_metres(self, cells: ArrayLike) -> NDArray[np.float64]:
        """The inverse of :meth:`to_cells` (the grid's own cell-to-world map, off-centre too)."""
        return self.nav.grid.cells_to_world(cells)

    def at(self, x_m: float, y_m: float) -> float:
        """Exact clearance of one point, metres (0 inside a blocked cell, ``inf`` with none).

        Raises ParameterError for a point outside the map.
        """
        (u, v), = self.to_cells([[x_m, y_m]])  # fmt: skip
        value = _k.point_value(u, v, self._pad, self._value, self._edges, math.inf)
        return self._metres(value, f"({x_m:g}, {y_m:g})")

    def segment_min(self, a_m: ArrayLike, b_m: ArrayLike) -> float:
        """Exact least clearance over every point of the segment from ``a_m`` to ``b_m``, metres."""
        ends = np.vstack([np.asarray(a_m, dtype=np.float64), np.asarray(b_m, dtype=np.float64)])
        (ax, ay), (bx, by) = self.to_cells(ends)
        value = _k.segment_min(ax, ay, bx, by, self._pad, self._value, self._edges, math.inf,
                               -math.inf)  # fmt: skip
        return self._metres(value, "segment")

    def polyline_min(self, points_m: ArrayLike) -> float:
        """Exact least clearance along an (N, 2) polyline in metres (N >= 1), metres."""
        c = self._polyline(points_m)
        if len(c) == 1:
            return self.at(*self.to_metres(c)[0])
        best = math.inf
        for k in range(len(c) - 1):
            value = _k.segment_min(c[k, 0], c[k, 1], c[k + 1, 0], c[k + 1, 1], self._pad,
                                   self._value, self._edges, best, -math.inf)  # fmt: skip
            best = min(best, self._metres(value, f"segment {k}") / self._res)
        return best * self._res

    def polyline_mean(self, points_m: ArrayLike, spacing_m: float | None = None) -> float:
        """Arc-length mean clearance along an (N, 2) polyline, metres.

        Sampled every ``spacing_m`` (default a quarter cell) with exact values,
        trapezoid rule; a polyline of one point (or of zero length) gives its value.
        """
        values, weights = self.profile(points_m, spacing_m)
        return float(np.dot(values, weights) / weights.sum())

    def profile(
        self, points_m: ArrayLike, spacing_m: float | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Exact clearance (m) at evenly spaced points of a polyline, and their arc weights (m).

        Each segment is sampled at most ``spacing_m`` apart (default a quarter
        cell), ends included; the weights are the trapezoid rule's, summing to the
        polyline's length (1 for a polyline of zero length). Raises ParameterError
        for a point outside the map.
        """
        c = self._polyline(points_m)
        spacing = 0.25 if spacing_m is None else spacing_m / self._res
        if not (math.isfinite(spacing) and spacing > 0.0):
            raise ParameterError(f"spacing_m must be a positive number, got {spacing_m!r}")
        values, weights = _k.polyline_samples(np.ascontiguousarray(c[:, 0]),
                                              np.ascontiguousarray(c[:, 1]), self._pad,
                                              self._value, self._edges, spacing)  # fmt: skip
        if values.min() < 0.0:
            raise ParameterError("polyline lies outside the map")
        if len(values) > 1:  # else one point of weight 1
            weights = weights * self._res
        return values * self._res, weights

    def keeps(self, points_m: ArrayLike, floor_m: float | None = None) -> bool:
        """Whether every point of the polyline keeps at least ``floor_m`` (default :attr:`floor_m`).

        Exact up to 1e-9 cells of rounding.
        """
        floor = self.floor_m if floor_m is None else floor_m
        c = self._polyline(points_m)
        limit = floor / self._res - 1e-9
        if len(c) == 1:
            pad, value, edges = self.kernel_inputs
            return bool(_k.point_value(c[0, 0], c[0, 1], pad, value, edges, math.inf) >= limit)
        for k in range(len(c) - 1):
            value_k = _k.segment_min(c[k, 0], c[k, 1], c[k + 1, 0], c[k + 1, 1], self._pad,
                                     self._value, self._edges, limit + 1e-9, limit)  # fmt: skip
            if value_k < limit:
                return False
        return True

    def _polyline(self, points_m: ArrayLike) -> NDArray[np.float64]:
        c = self.to_cells(points_m)
        if len(c) == 0:
            raise ParameterError("a polyline needs at least one point")
        return c

    def _metres(self, value: float, what: str) -> float:
        if value < 0.0:
            raise ParameterError(f"{what} lies outside the map")
        return float(value) * self._res

    def __repr__(self) -> str:
        return f"ClearanceField(to {self.to}, floor {self.floor_m:g} m, {self.nav.grid.name!r})"
