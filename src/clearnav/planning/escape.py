"""Start and goal escape: the nearest cell where the robot fits, for an endpoint that does not.

A robot that drifted into its own clearance floor (Nav2's inflation) is still
there and must be able to leave; a goal clicked a little too close to a wall
means the place next to it. :func:`escape_cell` finds the nearest passable cell
(straight-line distance between cell centres, metres) within a bound that the
robot can reach from the endpoint through free cells (axis steps, no obstacle
crossed, inside the bound's square around the endpoint), and says why and how far
it moved. An occupied endpoint is not escaped:
the robot cannot be inside an obstacle, so that stays an error.

An endpoint inside a keep-out zone (:attr:`NavigationMap.keepout`) *is* escaped:
a zone may be drawn around where the robot stands, and the way out is the way to
leave it. The move may cross keep-out cells (only real obstacles and unknown
cells bar it) and ends on a passable cell, which lies outside every keep-out zone
by the robot's floor. The reason names the zone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from clearnav import _validate
from clearnav.errors import CellBlockedError, InsufficientClearanceError, OutOfBoundsError
from clearnav.grid.components import label_components
from clearnav.grid.navmap import NavigationMap
from clearnav.params import check, param
from clearnav.planning._prepare import as_cell

__all__ = ["DEFAULT_ESCAPE_DISTANCE_M", "Escape", "EscapeParams", "escape_cell"]

# Half a metre: more than the default floor (robot radius 0.2 m + safety margin 0.1 m),
# so a robot anywhere inside its floor beside a straight wall gets out, and room to spare
# in a corner (where the way out is diagonal, 0.3 * sqrt(2) = 0.42 m); short enough
# that a goal stays where it was clicked (the move never crosses a wall in any case: it
# is through free cells). Nav2's default inflation radius, 0.55 m, is the same order.
DEFAULT_ESCAPE_DISTANCE_M = 0.5


@dataclass(frozen=True, kw_only=True)
class EscapeParams:
    """Whether a start or goal inside the clearance floor is moved, and how far it may go.

    >>> EscapeParams(escape_distance_m=0.0)
    Traceback (most recent call last):
    ...
    clearnav.errors.ParameterError: escape_distance (escape_distance_m) must be > 0, got 0.0
    """

    escape_start: bool = param(
        False, help="move a start inside the robot's clearance floor to the nearest cell where "
        "it fits (within --escape-distance)",
    )  # fmt: skip
    escape_goal: bool = param(
        False, help="move a goal inside the robot's clearance floor to the nearest cell where "
        "it fits (within --escape-distance)",
    )  # fmt: skip
    escape_distance_m: float = param(
        DEFAULT_ESCAPE_DISTANCE_M, unit="m", gt=0.0, public="escape_distance",
        help="the farthest an escaped start or goal may move, between cell centres",
    )  # fmt: skip

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True)
class Escape:
    """Where an endpoint ends up.

    Attributes
    ----------
    cell : (int, int)
        The cell to plan from (or to): the endpoint itself when it was passable.
    original : (int, int)
        The endpoint asked for.
    moved_m : float
        Distance between the two cell centres, metres (0 when not moved).
    reason : str
        Why it had to move (its clearance and the floor it was below), empty when it
        did not; where it went is ``cell`` and ``moved_m``.
    """

    cell: tuple[int, int]
    original: tuple[int, int]
    moved_m: float
    reason: str

    @property
    def moved(self) -> bool:
        """Whether the endpoint was moved."""
        return self.cell != self.original


def escape_cell(
    nav: NavigationMap, cell: object, max_distance_m: float, *, name: str = "start"
) -> Escape:
    """The nearest cell the robot fits in, reachable from ``cell`` through free cells.

    Parameters
    ----------
    nav : NavigationMap
        The world and the robot's floor.
    cell : (int, int)
        The endpoint ``(x, y)``.
    max_distance_m : float
        The farthest it may move, metres (>= 0, finite), between cell centres.
    name : str
        ``"start"`` or ``"goal"``, for the messages.

    Returns
    -------
    Escape
        The endpoint itself when it is passable; else the passable cell nearest to
        it (ties: the lowest ``y``, then ``x``) among those reachable from it by
        axis steps through free cells (keep-out cells count as free for the move),
        with the distance and the reason.

    Raises
    ------
    ParameterError
        ``cell`` is not an ``(x, y)`` pair of integers, or ``max_distance_m`` is
        negative or not finite.
    OutOfBoundsError
        ``cell`` lies outside the map.
    CellBlockedError
        ``cell`` is occupied (or unknown where unknown cells are obstacles); a
        cell inside a keep-out zone is escaped instead.
    InsufficientClearanceError
        ``cell`` is below the floor or inside a keep-out zone and no cell within ``max_distance_m`` is both
        passable and reachable; the message says so and names the bound.
    """
    x, y = as_cell(name, cell)
    bound_m = _validate.non_negative("max_distance_m", max_distance_m)
    grid = nav.grid
    if not grid.contains_cell(x, y):
        raise OutOfBoundsError(f"{name} cell ({x}, {y}) is outside the {grid.width}x{grid.height} "
                               "map")  # fmt: skip
    # Real obstacles bar the way out; keep-out cells do not.
    barrier = nav.grid.blocked(nav.params.unknown) if nav.keepout.any() else nav.blocked
    if barrier[y, x]:
        raise CellBlockedError(f"{name} cell ({x}, {y}) is an obstacle: it cannot be escaped")
    distance = nav.floor_distance
    in_keepout = bool(nav.keepout[y, x])
    if not in_keepout and (nav.min_clearance_cells <= 0.0
                           or distance[y, x] >= nav.min_clearance_cells):  # fmt: skip
        return Escape((x, y), (x, y), 0.0, "")
    res = grid.resolution_m
    r = math.floor(bound_m / res + 1e-9)
    y0, y1 = max(0, y - r), min(grid.height, y + r + 1)
    x0, x1 = max(0, x - r), min(grid.width, x + r + 1)
    free = ~barrier[y0:y1, x0:x1]
    labels, _ = label_components(free)
    reachable = labels == labels[y - y0, x - x0]
    fits = (
        reachable & ~nav.blocked[y0:y1, x0:x1] & (distance[y0:y1, x0:x1] >= nav.min_clearance_cells)
    )
    ys, xs = np.nonzero(fits)
    d_cells = np.hypot(xs + x0 - x, ys + y0 - y)
    near = d_cells * res <= bound_m + 1e-9
    if in_keepout:
        why = f"{name} cell ({x}, {y}) is {nav.describe_blocked(x, y)}"
    else:
        why = (f"{name} cell ({x}, {y}) has clearance {distance[y, x] * res:.3g} m to the "
               f"nearest obstacle, below the robot's floor of "
               f"{nav.min_clearance_cells * res:.3g} m")  # fmt: skip
    if not np.any(near):
        raise InsufficientClearanceError(
            f"{why}, and no cell within {bound_m:g} m where the robot fits can be reached from "
            "it through free cells"
        )
    ys, xs, d_cells = ys[near], xs[near], d_cells[near]
    best = int(np.lexsort((xs, ys, d_cells))[0])
    to = (int(xs[best] + x0), int(ys[best] + y0))
    return Escape(to, (x, y), float(d_cells[best] * res), why)
