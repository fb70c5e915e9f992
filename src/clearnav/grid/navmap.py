"""The navigation map: the world as the robot sees it, built once and shared.

One :class:`NavigationMap` holds the occupancy grid, the policy that says what is
blocked (unknown cells, the space beyond the map edge), the clearance map of that
policy and the robot's clearance floor. Planners, controllers, the simulator,
figures, bags and benchmarks all take it, so none of them can see a different
world from the others (a planner that thought the map edge was open once sent the
robot along column 0 into what the simulator rightly treats as a wall).

Two distances, two questions:

- ``clearance`` (the policy's metric, measured between cell *centres*, the
  paper's quantity) drives the penalty and the reported metrics;
- ``body_clearance`` (exact Euclidean distance from a cell centre to the nearest
  blocked cell *square*, i.e. to the obstacle's edge) decides where a disc robot
  of radius R fits: a cell is passable when it is ≥ R / resolution. Because grid
  steps join cell centres and the planners check both cells beside a diagonal
  step, every point of every step then keeps the exact disc clear (the minimum
  distance along a step is reached at an endpoint or at the shared corner, and
  the corner is no closer than the nearest of the four cells around it).

``d_min`` (cells) instead sets a literal floor on the centre clearance, the
paper's meaning, with no such guarantee.
"""

from __future__ import annotations

import time
import weakref
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from clearnav import _validate
from clearnav._memory import MemoryEstimate, check_memory, clearance_estimate
from clearnav._progress import ProgressCallback
from clearnav.errors import ParameterError
from clearnav.grid.clearance import ClearanceMap, Metric, clearance_map, edge_clearance_map
from clearnav.grid.occupancy import OccupancyGrid, UnknownPolicy
from clearnav.grid.zones import Zones, keepout_mask, speed_limit_map
from clearnav.params import check, param

__all__ = [
    "BORDER_POLICIES",
    "BorderPolicy",
    "ClearanceParams",
    "NavigationMap",
    "navigation_map",
]

BorderPolicy = Literal["open", "obstacle"]
BORDER_POLICIES: tuple[BorderPolicy, ...] = ("open", "obstacle")
_NO_KEEPOUT: NDArray[np.bool_] = np.zeros((0, 0), dtype=np.bool_)


@dataclass(frozen=True, kw_only=True)
class ClearanceParams:
    """What counts as blocked and how clearance is measured."""

    metric: Metric = param(
        "euclidean",
        public="clearance",
        help="clearance metric: exact Euclidean, or the paper's Manhattan BFS, or chessboard",
    )
    unknown: UnknownPolicy = param(
        "obstacle", help="unknown cells are obstacles (safe) or free (the paper)"
    )
    border: BorderPolicy | None = param(
        None,
        help="the space beyond the map edge: an obstacle, or open (the paper)",
        none_means="as --unknown (outside the map is unknown space)",
    )
    # 0.1 m: the smallest margin at which all four controllers follow A* plans on the
    # built-in scenarios without a contact (their cross-track error reaches 0.15 m at
    # the staircase corners of grid paths); 0.05 m leaves 4 of 48 runs colliding.
    safety_margin_m: float = param(
        0.1,
        public="safety_margin",
        unit="m",
        ge=0.0,
        le=1e3,
        metavar="M",
        help="extra distance kept beyond the robot radius for tracking and localisation error "
        "(like Nav2's footprint_padding)",
    )
    d_min: float | None = param(
        None,
        unit="cells",
        ge=0.0,
        metavar="CELLS",
        help="literal floor on the centre-to-centre clearance; overrides the robot radius "
        "(no footprint guarantee)",
        none_means="from the robot radius, measured to obstacle edges",
    )

    def __post_init__(self) -> None:
        check(self)

    @property
    def border_is_obstacle(self) -> bool:
        """Whether the ring just outside the map counts as an obstacle."""
        if self.border is None:
            return self.unknown == "obstacle"
        return self.border == "obstacle"


@dataclass(frozen=True, eq=False)
class NavigationMap:
    """A grid with its blocked mask, clearance maps and the robot's clearance floor.

    Build it with :meth:`build` (or :func:`navigation_map`, which caches). All
    arrays are (H, W), indexed ``[y, x]``, read-only.

    Attributes
    ----------
    grid : OccupancyGrid
        The map.
    params : ClearanceParams
        The policy it was built with.
    robot_radius_m : float
        Radius of the robot the floor is for, metres (0 = a point).
    blocked : (H, W) bool
        Occupied cells, plus unknown ones when ``params.unknown == "obstacle"``.
    clearance : ClearanceMap
        Centre-to-centre clearance in the policy's metric, cells.
    body_clearance : ClearanceMap
        Exact distance from each cell centre to the nearest blocked square (and to
        the map edge when the border is an obstacle), cells.
    min_clearance_cells : float
        The floor: a cell is passable when it is free and its floor distance
        (``body_clearance`` for a radius, ``clearance`` for ``d_min``) is >= this:
        ``(robot_radius_m + params.safety_margin_m) / resolution``, or ``d_min``.
    floor_to : {"edges", "centres"}
        Which distance the floor applies to.
    build_ms : float
        Time spent computing the clearance maps, milliseconds.
    zones : Zones or None
        The keep-out and speed zones the map was built with.
    keepout : (H, W) bool
        Cells in a keep-out zone (:func:`~clearnav.grid.keepout_mask`), all False
        without zones. They are part of ``blocked`` and were blocked *before*
        the clearance transforms, so the floor keeps the robot's disc plus the
        safety margin out of every keep-out zone, as Nav2 inflates keep-out cells.

    Examples
    --------
    >>> occ = np.zeros((5, 5), dtype=bool); occ[2, 2] = True
    >>> policy = ClearanceParams(safety_margin_m=0.0)
    >>> nav = NavigationMap.build(OccupancyGrid(occ), policy, robot_radius_m=0.6)
    >>> nav.passable.astype(int)
    array([[0, 0, 0, 0, 0],
           [0, 1, 0, 1, 0],
           [0, 0, 0, 0, 0],
           [0, 1, 0, 1, 0],
           [0, 0, 0, 0, 0]])
    """

    grid: OccupancyGrid
    params: ClearanceParams
    robot_radius_m: float
    blocked: NDArray[np.bool_]
    clearance: ClearanceMap
    body_clearance: ClearanceMap
    min_clearance_cells: float
    floor_to: Literal["edges", "centres"]
    build_ms: float
    zones: Zones | None = None
    keepout: NDArray[np.bool_] = field(default_factory=lambda: _NO_KEEPOUT)
    _speed_maps: dict[float | None, NDArray[np.float64]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        if self.keepout.shape != self.blocked.shape:
            object.__setattr__(self, "keepout", _none_kept_out(self.blocked.shape))

    @classmethod
    def build(
        cls,
        grid: OccupancyGrid,
        params: ClearanceParams | None = None,
        *,
        robot_radius_m: float = 0.0,
        progress: ProgressCallback | None = None,
        zones: Zones | None = None,
    ) -> NavigationMap:
        """Compute the clearance maps of ``grid`` under ``params`` for a robot of that radius.

        Parameters
        ----------
        grid : OccupancyGrid
            The map.
        params : ClearanceParams, optional
            What is blocked (unknown cells, the border) and how clearance is
            measured, the safety margin and an optional literal ``d_min``; default
            :class:`ClearanceParams` (Euclidean, unknown and border obstacles,
            0.1 m margin).
        robot_radius_m : float, default 0.0
            Robot radius, metres (>= 0, finite; 0 = a point). With ``params.d_min``
            unset the floor is ``(robot_radius_m + safety_margin_m) / resolution``
            cells to obstacle edges.
        progress : callable, optional
            ``progress(done, total)`` as the two distance transforms advance,
            counting the lines (columns, then rows) of both.
        zones : Zones, optional
            Keep-out and speed zones in the map frame. Keep-out cells are blocked
            before the clearance transforms (so the floor keeps the robot out of
            them); speed caps are read with :meth:`speed_limit_m_s`.

        Returns
        -------
        NavigationMap
            A new map (not cached: see :func:`navigation_map`); ``build_ms`` is the
            time of the two clearance maps.

        Raises
        ------
        ParameterError
            ``grid`` is not an :class:`OccupancyGrid`, ``params`` not a
            :class:`ClearanceParams`, ``zones`` not :class:`Zones`, or
            ``robot_radius_m`` negative or not finite.
        MapError
            A BFS metric (manhattan, chessboard) on a map too large for its int32
            indices.
        MemoryLimitError
            The maps would not fit the memory limit (:mod:`clearnav.memory`);
            raised before computing anything.
        """
        if not isinstance(grid, OccupancyGrid):
            raise ParameterError(f"grid must be an OccupancyGrid, got {type(grid).__name__}")
        p = ClearanceParams() if params is None else params
        if not isinstance(p, ClearanceParams):
            raise ParameterError(f"params must be a ClearanceParams, got {p!r}")
        radius = _radius(robot_radius_m)
        if zones is not None and not isinstance(zones, Zones):
            raise ParameterError(f"zones must be Zones or None, got {type(zones).__name__}")
        border = p.border_is_obstacle
        maps = clearance_estimate(grid.shape, maps=2, border_is_obstacle=border)
        # Zones add the keep-out mask and the occupied mask the transforms see: 2 B/cell.
        extra = 0 if zones is None else 2 * grid.width * grid.height
        check_memory(MemoryEstimate(f"the navigation map of a {grid.width}x{grid.height} grid",
                                    maps.cells, maps.peak_bytes + extra))  # fmt: skip
        first, second = _halves(progress, grid.height + grid.width + (4 if border else 0))
        keep, seen = _keepout(zones, grid)
        t0 = time.perf_counter()
        centre = clearance_map(seen, metric=p.metric, unknown=p.unknown, border_is_obstacle=border,
                               progress=first)  # fmt: skip
        body = edge_clearance_map(seen, unknown=p.unknown, border_is_obstacle=border,
                                  progress=second)  # fmt: skip
        build_ms = (time.perf_counter() - t0) * 1e3
        blocked = _blocked_mask(seen, p.unknown)
        if p.d_min is not None:
            floor, floor_to = float(p.d_min), "centres"
        else:
            floor, floor_to = _floor_cells(radius, p.safety_margin_m, grid.resolution_m), "edges"
        return cls(
            grid=grid,
            params=p,
            robot_radius_m=radius,
            blocked=blocked,
            clearance=centre,
            body_clearance=body,
            min_clearance_cells=floor,
            floor_to=floor_to,  # type: ignore[arg-type]  # one of the two literals above
            build_ms=build_ms,
            zones=zones,
            keepout=keep,
        )

    @property
    def border_is_obstacle(self) -> bool:
        """Whether the map edge counts as an obstacle edge."""
        return self.params.border_is_obstacle

    @property
    def floor_distance(self) -> NDArray[np.float64]:
        """(H, W) float64 cells: the distance the floor is compared with."""
        source = self.body_clearance if self.floor_to == "edges" else self.clearance
        return source.distance_cells

    @property
    def passable(self) -> NDArray[np.bool_]:
        """(H, W) bool: free cells whose floor distance is at least the floor."""
        out = np.empty(self.blocked.shape, dtype=np.bool_)
        self.passable_into(out)
        return out

    def passable_into(self, out: NDArray[np.bool_]) -> None:
        """Write :attr:`passable` into ``out``, a writable (H, W) bool array or view.

        The planners write it straight into the inside of their padded mask, so
        the map's rule is applied once with no (H, W) copy.

        Parameters
        ----------
        out : (H, W) bool array
            Overwritten, indexed ``[y, x]``: True on free cells whose floor
            distance is at least :attr:`min_clearance_cells`. It must be writable
            and of the map's shape; nothing is checked here.
        """
        np.logical_not(self.blocked, out=out)
        if self.min_clearance_cells > 0.0:
            out &= self.floor_distance >= self.min_clearance_cells

    @property
    def guarantees_footprint(self) -> bool:
        """True when a path through passable cells keeps the robot's disc clear."""
        return self.floor_to == "edges"

    def with_radius(self, robot_radius_m: float) -> NavigationMap:
        """The same map and policy for another robot radius (the clearance maps are shared).

        Parameters
        ----------
        robot_radius_m : float
            The new robot radius, metres (>= 0, finite).

        Returns
        -------
        NavigationMap
            The floor recomputed for the radius when it is measured to edges; a
            literal ``d_min`` floor (to centres) is kept as it is. ``build_ms``
            stays the time the shared maps took to compute.

        Raises
        ------
        ParameterError
            ``robot_radius_m`` is negative or not finite.
        """
        radius = _radius(robot_radius_m)
        floor = (
            _floor_cells(radius, self.params.safety_margin_m, self.grid.resolution_m)
            if self.floor_to == "edges"
            else self.min_clearance_cells
        )
        return NavigationMap(
            grid=self.grid, params=self.params, robot_radius_m=radius, blocked=self.blocked,
            clearance=self.clearance, body_clearance=self.body_clearance,
            min_clearance_cells=floor, floor_to=self.floor_to, build_ms=self.build_ms,
            zones=self.zones, keepout=self.keepout,
        )  # fmt: skip

    def speed_limit_m_s(self, max_speed_m_s: float | None = None) -> NDArray[np.float64]:
        """(H, W) float64 m/s: each cell's lowest speed cap, ``inf`` where none.

        :func:`~clearnav.grid.speed_limit_map` of the map's zones, computed on first
        use and kept (read-only) per ``max_speed_m_s``.

        Parameters
        ----------
        max_speed_m_s : float, optional
            The robot's maximum speed, m/s; needed when a zone caps in percent.

        Returns
        -------
        (H, W) float64
            Read-only, indexed ``[y, x]``, m/s.

        Raises
        ------
        ParameterError
            A zone caps in percent and ``max_speed_m_s`` is None or not > 0.
        """
        caps = self._speed_maps.get(max_speed_m_s)
        if caps is None:
            if self.zones is None:
                caps = np.full(self.blocked.shape, np.inf)
            else:
                caps = np.ascontiguousarray(speed_limit_map(self.zones, self.grid,
                                                            max_speed_m_s=max_speed_m_s))  # fmt: skip
            caps.setflags(write=False)
            self._speed_maps[max_speed_m_s] = caps
        return caps

    def keepout_at(self, x: int, y: int) -> str | None:
        """The name of the keep-out zone that cell ``(x, y)`` lies in, or None.

        Parameters
        ----------
        x, y : int
            A cell inside the map.

        Returns
        -------
        str or None
            The first zone (polygons, then masks) that covers the cell, ``""`` for
            an unnamed one; None when the cell is not keep-out.
        """
        if self.zones is None or not self.keepout[y, x]:
            return None
        g = self.grid
        cell = OccupancyGrid(np.zeros((1, 1), dtype=bool), resolution_m=g.resolution_m,
                             origin_x_m=g.origin_x_m + x * g.resolution_m,
                             origin_y_m=g.origin_y_m + y * g.resolution_m)  # fmt: skip
        for zone in self.zones.keepout:
            if keepout_mask(Zones(keepout=(zone,)), cell)[0, 0]:
                return zone.name
        for mask in self.zones.masks:
            if keepout_mask(Zones(masks=(mask,)), cell)[0, 0]:
                return mask.name
        return ""

    def describe_blocked(self, x: int, y: int) -> str:
        """Why cell ``(x, y)`` is blocked, for messages.

        Parameters
        ----------
        x, y : int
            A blocked cell inside the map.

        Returns
        -------
        str
            ``"an occupied cell"``, ``"inside keep-out zone 'NAME'"`` or ``"an
            unknown cell (unknown='obstacle')"``.
        """
        if self.grid.occupied[y, x]:
            return "an occupied cell"
        name = self.keepout_at(x, y)
        if name is not None:
            return f"inside keep-out zone {name!r}" if name else "inside a keep-out zone"
        return "an unknown cell (unknown='obstacle')"

    def __repr__(self) -> str:
        g = self.grid
        border = "obstacle" if self.border_is_obstacle else "open"
        return (
            f"NavigationMap({g.name or 'map'} {g.width}x{g.height} at {g.resolution_m:g} m/cell, "
            f"{self.params.metric}, unknown {self.params.unknown}, border {border}, robot "
            f"{self.robot_radius_m:g} m, floor {self.min_clearance_cells:g} cells to "
            f"{self.floor_to})"
        )


def _none_kept_out(shape: tuple[int, ...]) -> NDArray[np.bool_]:
    """A read-only all-False (H, W) mask that takes no memory (a broadcast scalar)."""
    return np.broadcast_to(np.False_, shape)


def _keepout(zones: Zones | None, grid: OccupancyGrid) -> tuple[NDArray[np.bool_], OccupancyGrid]:
    """The read-only keep-out mask and the grid the transforms see (keep-out occupied)."""
    if zones is None:
        return _none_kept_out(grid.shape), grid
    keep = np.ascontiguousarray(keepout_mask(zones, grid), dtype=np.bool_)
    keep.setflags(write=False)
    if not keep.any():
        return keep, grid
    occupied = grid.occupied | keep
    return keep, replace(grid, occupied=occupied)


def _halves(
    progress: ProgressCallback | None, lines: int
) -> tuple[ProgressCallback | None, ProgressCallback | None]:
    """Two callbacks reporting one transform of ``lines`` lines each as halves of ``progress``."""
    if progress is None:
        return None, None
    report = progress

    def first(done: int, _total: int) -> None:
        report(done, 2 * lines)

    def second(done: int, _total: int) -> None:
        report(lines + done, 2 * lines)

    return first, second


def _blocked_mask(grid: OccupancyGrid, unknown: UnknownPolicy) -> NDArray[np.bool_]:
    """The read-only blocked mask; the grid's own occupied array when no unknown cell counts.

    Sharing it saves a byte per cell on maps without unknown cells (.npy, MovingAI).
    """
    if unknown == "free" or not grid.unknown_mask.any():
        return grid.occupied
    blocked = np.ascontiguousarray(grid.blocked(unknown))
    blocked.setflags(write=False)
    return blocked


def _floor_cells(radius_m: float, margin_m: float, resolution_m: float) -> float:
    """(radius + margin) / resolution, rounded to 1e-9 cells.

    Metre inputs are decimal while the clearances are exact (square roots of
    quarter-integers): (0.2 + 0.1) / 0.2 is 1.5000000000000002 in floating point and
    would close every cell at exactly 1.5. The rounding moves the floor by at most
    5e-10 cells.
    """
    return round((radius_m + margin_m) / resolution_m, 9)


def _radius(value: float) -> float:
    return _validate.non_negative("robot_radius_m", value)


# Maps built per grid object, at most a few per grid: a CLI command, a bench or a
# server asks for the same map many times.
_Key = tuple[ClearanceParams, float, Zones | None]
_CACHE: weakref.WeakKeyDictionary[OccupancyGrid, dict[_Key, NavigationMap]]
_CACHE = weakref.WeakKeyDictionary()
_PER_GRID = 4


def navigation_map(
    grid: OccupancyGrid,
    params: ClearanceParams | None = None,
    *,
    robot_radius_m: float = 0.0,
    progress: ProgressCallback | None = None,
    zones: Zones | None = None,
) -> NavigationMap:
    """:meth:`NavigationMap.build`, cached per grid object (the grid is immutable).

    A second request for another robot radius under the same policy reuses the
    clearance maps (and calls ``progress`` only when it builds them).

    Parameters
    ----------
    grid : OccupancyGrid
        The map.
    params : ClearanceParams, optional
        What is blocked (unknown cells, the border) and how clearance is
        measured, the safety margin and an optional literal ``d_min``; default
        :class:`ClearanceParams` (Euclidean, unknown and border obstacles,
        0.1 m margin).
    robot_radius_m : float, default 0.0
        Robot radius, metres (>= 0, finite; 0 = a point). With ``params.d_min``
        unset the floor is ``(robot_radius_m + safety_margin_m) / resolution``
        cells to obstacle edges.
    progress : callable, optional
        ``progress(done, total)`` as the two distance transforms advance,
        counting the lines (columns, then rows) of both.
    zones : Zones, optional
        Keep-out and speed zones (as for :meth:`NavigationMap.build`); the cache
        tells zone collections apart by identity.

    Returns
    -------
    NavigationMap
        The cached map when the same grid object, policy, zones and radius were asked for
        before (a few are kept per grid), else a new one.

    Raises
    ------
    ParameterError
        ``robot_radius_m`` is negative or not finite, or (when a map is built)
        ``params`` is not a :class:`ClearanceParams`.
    MapError
        A new map with a BFS metric (manhattan, chessboard) on a map too large for
        its int32 indices.
    MemoryLimitError
        A new map would not fit the memory limit (:mod:`clearnav.memory`).
    """
    p = ClearanceParams() if params is None else params
    radius = _radius(robot_radius_m)
    entries = _CACHE.setdefault(grid, {})
    key = (p, radius, zones)
    if key in entries:
        return entries[key]
    same_policy = next((m for (q, _r, z), m in entries.items() if q == p and z is zones), None)
    extra: dict[str, object] = {} if zones is None else {"zones": zones}
    if same_policy is not None:
        nav = same_policy.with_radius(radius)
    elif progress is None:
        # No progress keyword unless one is asked for, so wrappers of build keep working.
        nav = NavigationMap.build(grid, p, robot_radius_m=radius, **extra)  # type: ignore[arg-type]
    else:
        nav = NavigationMap.build(grid, p, robot_radius_m=radius, progress=progress,
                                  **extra)  # type: ignore[arg-type]  # fmt: skip
    if len(entries) >= _PER_GRID:
        entries.pop(next(iter(entries)))
    entries[key] = nav
    return nav
