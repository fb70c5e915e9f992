"""Keep-out and speed zones in the map frame, and their exact footprint on a grid.

A zone is a polygon in metres (an outer ring and optional holes, the even-odd
region they bound), or a cell of a raster mask (Nav2's costmap-filter masks, read
by :mod:`clearnav.maps.zones`). A :class:`Zones` collection holds both kinds:

* :class:`KeepoutZone` — the robot must not enter the polygon's interior;
* :class:`SpeedZone` — inside the polygon (boundary included) the speed is capped,
  in m/s and/or in percent of the robot's maximum (Nav2's speed filter has both:
  ``CostmapFilterInfo`` type 2 and type 1);
* :class:`ZoneMask` — a raster with its own resolution and origin: keep-out cells
  and per-cell caps.

On a grid, a cell counts as *in* a zone when its open square overlaps the zone
with positive area (exact geometry, not centre sampling; a square that only
touches a zone along an edge or at a corner is not in it):

* :func:`keepout_mask` marks every cell in a keep-out zone. A move between the
  centres of two unmarked cells, straight or diagonal with both side cells
  unmarked too (no corner cutting), then never meets a keep-out interior: the
  move lies in the closed squares of those cells, and an interior point on a
  shared edge or corner would have interior points inside one of the open squares.
* :func:`speed_limit_map` gives each cell the lowest cap of the zones it is in,
  which is the lowest cap :func:`speed_cap_at` gives anywhere inside the cell, so
  a controller that reads the map never exceeds a cap.
* :func:`speed_cap_at` is the exact cap at a continuous position (a point on a
  zone's boundary is in the zone) and :func:`path_enters_keepout` the exact check
  of a polyline against the keep-out interiors.

Polygons must be *simple*: no ring may cross or touch itself or another ring of
the same polygon, holes lie inside the outer ring and outside each other. A
self-intersecting outline is refused (:class:`~clearnav.errors.MapError` naming
the two edges) rather than read under a fill rule, because a bow-tie or a spike
drawn by mistake is far more likely than one meant; split it into simple
polygons instead. Separate zones may overlap freely.

Coordinates within 1e-9 cells of a grid line count as on it (as
:meth:`OccupancyGrid.world_to_cell` does), so a zone drawn on cell boundaries in
decimal metres covers exactly the cells it was drawn around.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav import _validate
from clearnav.errors import MapError, ParameterError
from clearnav.grid import _zones_kernels as kernels
from clearnav.grid.occupancy import OccupancyGrid

__all__ = [
    "KeepoutZone",
    "Polygon",
    "SpeedZone",
    "ZoneMask",
    "Zones",
    "keepout_mask",
    "path_enters_keepout",
    "segment_enters_polygon",
    "speed_cap_at",
    "speed_limit_map",
]

# Edge pairs tested at once when checking that rings are simple: 256 rows × E
# columns of float64 keeps each temporary under 25 MB for 10 000 edges.
_PAIR_CHUNK = 256


# -- polygons ------------------------------------------------------------------------
def _ring(label: str, value: ArrayLike) -> NDArray[np.float64]:
    """An (N, 2) float64 ring, closing and repeated vertices dropped, read-only."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise MapError(f"{label} must be a list of [x, y] points in metres") from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise MapError(
            f"{label} must be a list of [x, y] points in metres, got an array of shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise MapError(f"{label} has a NaN or infinite coordinate")
    if len(arr) > 1:
        keep = np.ones(len(arr), dtype=bool)
        keep[1:] = np.any(arr[1:] != arr[:-1], axis=1)
        arr = arr[keep]
    if len(arr) > 1 and np.array_equal(arr[0], arr[-1]):
        arr = arr[:-1]
    if len(arr) < 3:
        raise MapError(f"{label} needs at least 3 distinct vertices, got {len(arr)}")
    if _signed_area(arr) == 0.0:
        raise MapError(
            f"{label} encloses no area (its vertices are collinear, or it crosses itself and "
            "its lobes cancel)"
        )
    out = np.ascontiguousarray(arr)
    out.setflags(write=False)
    return out


def _signed_area(ring: NDArray[np.float64]) -> float:
    x = ring[:, 0]
    y = ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _edges(rings: Sequence[NDArray[np.float64]]) -> tuple[NDArray[np.float64], ...]:
    """(ax, ay, bx, by, ring id, index in ring, ring length) of every edge."""
    parts = []
    for r, ring in enumerate(rings):
        nxt = np.roll(ring, -1, axis=0)
        n = len(ring)
        parts.append(
            np.column_stack(
                [ring, nxt, np.full(n, r), np.arange(n, dtype=np.float64), np.full(n, n)]
            )
        )
    e = np.concatenate(parts)
    return tuple(e[:, k] for k in range(7))


def _orient(
    ax: NDArray[np.float64],
    ay: NDArray[np.float64],
    bx: NDArray[np.float64],
    by: NDArray[np.float64],
    cx: NDArray[np.float64],
    cy: NDArray[np.float64],
) -> NDArray[np.float64]:
    return np.sign((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))


def _check_simple(label: str, rings: Sequence[NDArray[np.float64]]) -> None:
    """Refuse crossing, touching or folded-back edges within and between the rings."""
    ax, ay, bx, by, rid, idx, rlen = _edges(rings)
    n = len(ax)
    # An edge folding back on its predecessor (a spike): the next vertex lies on the
    # line, on the side it came from.
    px = np.concatenate([np.roll(ring[:, 0], 1) for ring in rings])
    py = np.concatenate([np.roll(ring[:, 1], 1) for ring in rings])
    fold = (_orient(px, py, ax, ay, bx, by) == 0) & (
        (px - ax) * (bx - ax) + (py - ay) * (by - ay) > 0
    )
    if np.any(fold):
        k = int(np.flatnonzero(fold)[0])
        raise MapError(
            f"{label} is not simple: it doubles back on itself at vertex "
            f"({ax[k]:g}, {ay[k]:g}) (a spike of zero width); remove the vertex"
        )
    for start in range(0, n, _PAIR_CHUNK):
        rows = slice(start, min(n, start + _PAIR_CHUNK))
        a_x, a_y, b_x, b_y = (v[rows, None] for v in (ax, ay, bx, by))
        d1 = _orient(a_x, a_y, b_x, b_y, ax, ay)
        d2 = _orient(a_x, a_y, b_x, b_y, bx, by)
        d3 = _orient(ax, ay, bx, by, a_x, a_y)
        d4 = _orient(ax, ay, bx, by, b_x, b_y)
        meet = (d1 * d2 <= 0) & (d3 * d4 <= 0)
        collinear = (d1 == 0) & (d2 == 0)
        overlap_x = np.maximum(np.minimum(a_x, b_x), np.minimum(ax, bx)) <= np.minimum(
            np.maximum(a_x, b_x), np.maximum(ax, bx)
        )
        overlap_y = np.maximum(np.minimum(a_y, b_y), np.minimum(ay, by)) <= np.minimum(
            np.maximum(a_y, b_y), np.maximum(ay, by)
        )
        meet &= ~collinear | (overlap_x & overlap_y)
        i = np.arange(rows.start, rows.stop)[:, None]
        j = np.arange(n)[None, :]
        same = rid[rows, None] == rid[None, :]
        gap = np.abs(idx[rows, None] - idx[None, :])
        adjacent = same & ((gap == 1) | (gap == rlen[None, :] - 1))
        bad = meet & (j > i) & ~adjacent
        if np.any(bad):
            p, q = np.argwhere(bad)[0]
            p += rows.start
            what = "crosses or touches itself" if rid[p] == rid[q] else "has rings that meet"
            raise MapError(
                f"{label} is not simple: it {what} (edge ({ax[p]:g}, {ay[p]:g})-"
                f"({bx[p]:g}, {by[p]:g}) meets edge ({ax[q]:g}, {ay[q]:g})-"
                f"({bx[q]:g}, {by[q]:g})); split it into simple polygons"
            )


def _flat(rings: Sequence[NDArray[np.float64]]) -> tuple[NDArray[np.float64], ...]:
    xs = np.ascontiguousarray(np.concatenate([r[:, 0] for r in rings]))
    ys = np.ascontiguousarray(np.concatenate([r[:, 1] for r in rings]))
    return xs, ys


@dataclass(frozen=True, eq=False)
class Polygon:
    """A simple polygon with optional holes, in the map frame (metres).

    Parameters
    ----------
    exterior : (N, 2) array-like of float
        The outer ring's vertices ``[x, y]``, metres, in either winding; a closing
        vertex equal to the first and repeated consecutive vertices are dropped.
        At least 3 distinct vertices, finite, enclosing an area.
    holes : sequence of (M, 2) array-like, optional
        Inner rings, same rules; each lies inside the outer ring and outside the
        other holes.

    The region is closed: it includes its boundary. No ring may cross or touch
    itself or another ring (see the module docstring); every rule broken raises
    :class:`~clearnav.errors.MapError` naming the ring.

    Examples
    --------
    >>> square = Polygon([[0, 0], [4, 0], [4, 4], [0, 4]], holes=[[[1, 1], [1, 3], [3, 3], [3, 1]]])
    >>> square.area_m2
    12.0
    >>> square.contains(0.5, 0.5), square.contains(2.0, 2.0), square.contains(4.0, 2.0)
    (True, False, True)
    """

    exterior: NDArray[np.float64]
    holes: tuple[NDArray[np.float64], ...] = ()
    _xs: NDArray[np.float64] = field(init=False, repr=False)
    _ys: NDArray[np.float64] = field(init=False, repr=False)
    _ring_start: NDArray[np.int64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        outer = _ring("the outer ring", self.exterior)
        given: object = self.holes
        if isinstance(given, str | bytes) or not isinstance(given, Iterable):
            raise MapError(f"holes must be a list of rings, got {given!r}")
        holes = tuple(_ring(f"hole {k}", h) for k, h in enumerate(given))
        rings = (outer, *holes)
        _check_simple("the polygon", rings)
        ox, oy = _flat([outer])
        outer_start = np.array([0, len(outer)], dtype=np.int64)
        for k, hole in enumerate(holes):
            if kernels.point_in_rings(hole[0, 0], hole[0, 1], ox, oy, outer_start) != 1:
                raise MapError(f"hole {k} does not lie inside the outer ring")
            for m, other in enumerate(holes):
                if m == k:
                    continue
                hx, hy = _flat([other])
                start = np.array([0, len(other)], dtype=np.int64)
                if kernels.point_in_rings(hole[0, 0], hole[0, 1], hx, hy, start) == 1:
                    raise MapError(f"hole {k} lies inside hole {m}; holes must not nest")
        xs, ys = _flat(rings)
        starts = np.cumsum([0, *(len(r) for r in rings)]).astype(np.int64)
        for arr in (xs, ys, starts):
            arr.setflags(write=False)
        object.__setattr__(self, "exterior", outer)
        object.__setattr__(self, "holes", holes)
        object.__setattr__(self, "_xs", xs)
        object.__setattr__(self, "_ys", ys)
        object.__setattr__(self, "_ring_start", starts)

    @property
    def rings(self) -> tuple[NDArray[np.float64], ...]:
        """The outer ring, then the holes; each (N, 2) float64 metres."""
        return (self.exterior, *self.holes)

    @property
    def area_m2(self) -> float:
        """Area of the region, square metres (the outer ring's less the holes')."""
        return abs(_signed_area(self.exterior)) - sum(abs(_signed_area(h)) for h in self.holes)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(x_min, y_min, x_max, y_max)`` of the outer ring, metres."""
        lo = self.exterior.min(axis=0)
        hi = self.exterior.max(axis=0)
        return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))

    def contains(self, x_m: float, y_m: float) -> bool:
        """Whether the point lies in the closed region (boundary included)."""
        x = _validate.finite("x_m", x_m)
        y = _validate.finite("y_m", y_m)
        return bool(kernels.point_in_rings(x, y, self._xs, self._ys, self._ring_start) >= 0)

    def __repr__(self) -> str:
        return (
            f"Polygon({len(self.exterior)} vertices, {len(self.holes)} holes, {self.area_m2:g} m^2)"
        )


def _polygon(label: str, value: object) -> Polygon:
    if isinstance(value, Polygon):
        return value
    try:
        return Polygon(np.asarray(value, dtype=np.float64))
    except (TypeError, ValueError) as exc:
        if isinstance(exc, MapError):
            raise MapError(f"{label}: {exc}") from None
        raise MapError(f"{label} must be a Polygon or a list of [x, y] points") from None


def _name(value: object) -> str:
    if not isinstance(value, str):
        raise MapError(f"a zone's name must be a string, got {value!r}")
    return value


# -- zones ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class KeepoutZone:
    """A polygon the robot must not enter.

    Parameters
    ----------
    polygon : Polygon or (N, 2) array-like
        The zone, metres in the map frame (a plain vertex list becomes a
        :class:`Polygon` without holes).
    name : str
        Free-form label for messages and figures.
    """

    polygon: Polygon
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "polygon", _polygon("keep-out zone", self.polygon))
        object.__setattr__(self, "name", _name(self.name))


@dataclass(frozen=True, eq=False)
class SpeedZone:
    """A polygon inside which the robot's speed is capped.

    Parameters
    ----------
    polygon : Polygon or (N, 2) array-like
        The zone, metres in the map frame.
    max_speed_m_s : float, optional
        Absolute cap, m/s (> 0, finite): Nav2's speed filter type 2.
    speed_percent : float, optional
        Cap in percent of the robot's maximum speed, in (0, 100]: Nav2's type 1.
    name : str
        Free-form label.

    At least one cap is required; with both, the lower applies.
    """

    polygon: Polygon
    max_speed_m_s: float | None = None
    speed_percent: float | None = None
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "polygon", _polygon("speed zone", self.polygon))
        object.__setattr__(self, "name", _name(self.name))
        if self.max_speed_m_s is None and self.speed_percent is None:
            raise MapError("a speed zone needs max_speed_m_s or speed_percent (or both)")
        try:
            if self.max_speed_m_s is not None:
                cap = _validate.positive("max_speed_m_s", self.max_speed_m_s)
                object.__setattr__(self, "max_speed_m_s", cap)
            if self.speed_percent is not None:
                pct = _validate.positive("speed_percent", self.speed_percent)
                if pct > 100.0:
                    raise ParameterError(f"speed_percent must be <= 100, got {pct!r}")
                object.__setattr__(self, "speed_percent", pct)
        except ParameterError as exc:
            raise MapError(str(exc)) from None

    def cap_m_s(self, max_speed_m_s: float | None) -> float:
        """The cap in m/s for a robot whose maximum speed is ``max_speed_m_s``.

        Parameters
        ----------
        max_speed_m_s : float or None
            The robot's maximum speed, m/s (> 0); needed only for a percent cap.

        Returns
        -------
        float
            The lower of the absolute cap and ``speed_percent / 100 · max_speed_m_s``.

        Raises
        ------
        ParameterError
            The zone has a percent cap and ``max_speed_m_s`` is None or not > 0.
        """
        cap = math.inf if self.max_speed_m_s is None else self.max_speed_m_s
        if self.speed_percent is not None:
            what = f"speed zone {self.name!r}" if self.name else "a speed zone"
            top = _max_speed(max_speed_m_s, what)
            cap = min(cap, self.speed_percent / 100.0 * top)
        return cap


def _max_speed(max_speed_m_s: float | None, what: str) -> float:
    if max_speed_m_s is None:
        raise ParameterError(
            f"{what} caps the speed in percent of the robot's maximum: pass max_speed_m_s"
        )
    return _validate.positive("max_speed_m_s", max_speed_m_s)


def _raster(name: str, value: ArrayLike, dtype: type) -> NDArray[Any]:
    arr = np.asarray(value)
    if arr.ndim != 2 or arr.size == 0:
        raise MapError(f"{name} must be a non-empty 2-D array indexed [y, x], got {arr.shape}")
    out: NDArray[Any] = np.ascontiguousarray(arr, dtype=dtype).copy()
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class ZoneMask:
    """A raster zone layer with its own geometry (a Nav2 costmap-filter mask).

    Parameters
    ----------
    keepout : (H, W) bool
        True on keep-out cells (a cell is its closed square, like a polygon).
    speed_cap_m_s : (H, W) float64, optional
        Absolute cap per cell, m/s; ``inf`` where none. Default: no caps.
    speed_cap_percent : (H, W) float64, optional
        Cap in percent of the robot's maximum, in (0, 100]; ``inf`` where none.
    resolution_m : float
        Cell edge, metres (> 0).
    origin_x_m, origin_y_m : float
        World position of the outer corner of cell (0, 0), metres. Like an
        :class:`OccupancyGrid`, row ``y = 0`` is nearest the origin.
    name : str
        Free-form label (the mask file's stem).

    Outside the raster nothing is capped or kept out, as in Nav2's filters.
    """

    keepout: NDArray[np.bool_]
    speed_cap_m_s: NDArray[np.float64] | None = None
    speed_cap_percent: NDArray[np.float64] | None = None
    resolution_m: float = 1.0
    origin_x_m: float = 0.0
    origin_y_m: float = 0.0
    name: str = ""
    # What the arrays hold, found once: controllers look caps up at every step.
    _has_keepout: bool = field(init=False, repr=False)
    _has_m_s: bool = field(init=False, repr=False)
    _has_percent: bool = field(init=False, repr=False)

    def __post_init__(self) -> None:
        keep = _raster("keepout", self.keepout, np.bool_)
        shape = keep.shape
        for field_name, upper in (("speed_cap_m_s", math.inf), ("speed_cap_percent", 100.0)):
            value = getattr(self, field_name)
            caps = np.full(shape, np.inf) if value is None else _raster(field_name, value, float)
            if caps.shape != shape:
                raise MapError(f"{field_name} has shape {caps.shape}, keepout has {shape}")
            finite = caps[np.isfinite(caps)]
            if np.any(np.isnan(caps)) or np.any(caps <= 0) or np.any(finite > upper):
                raise MapError(
                    f"{field_name} must hold caps > 0"
                    + (" and <= 100" if upper < math.inf else "")
                    + " or inf for none; NaN is not a cap"
                )
            caps.setflags(write=False)
            object.__setattr__(self, field_name, caps)
        try:
            res = _validate.positive("resolution_m", self.resolution_m)
            ox = _validate.finite("origin_x_m", self.origin_x_m)
            oy = _validate.finite("origin_y_m", self.origin_y_m)
        except ParameterError as exc:
            raise MapError(str(exc)) from None
        object.__setattr__(self, "keepout", keep)
        object.__setattr__(self, "_has_keepout", bool(keep.any()))
        object.__setattr__(self, "_has_m_s", bool(np.isfinite(self._caps_m_s_or_none()).any()))
        object.__setattr__(self, "_has_percent", bool(np.isfinite(self._percent()).any()))
        object.__setattr__(self, "resolution_m", res)
        object.__setattr__(self, "origin_x_m", ox)
        object.__setattr__(self, "origin_y_m", oy)
        object.__setattr__(self, "name", _name(self.name))

    @property
    def shape(self) -> tuple[int, int]:
        """``(height, width)`` of the raster."""
        return (int(self.keepout.shape[0]), int(self.keepout.shape[1]))

    @property
    def has_keepout(self) -> bool:
        """Whether any cell is keep-out."""
        return self._has_keepout

    @property
    def has_speed_caps(self) -> bool:
        """Whether any cell carries a cap."""
        return self._has_m_s or self._has_percent

    def _caps_m_s_or_none(self) -> NDArray[np.float64]:
        return cast("NDArray[np.float64]", self.speed_cap_m_s)  # never None after __post_init__

    def _percent(self) -> NDArray[np.float64]:
        return cast("NDArray[np.float64]", self.speed_cap_percent)  # never None after __post_init__

    def caps_m_s(
        self, max_speed_m_s: float | None, cells: tuple[slice, slice] | None = None
    ) -> NDArray[np.float64]:
        """Cap per cell in m/s, ``inf`` where none.

        Parameters
        ----------
        max_speed_m_s : float or None
            The robot's maximum speed, m/s; needed only when a percent cap exists.
        cells : (slice, slice), optional
            Rows and columns to return; default the whole raster.

        Returns
        -------
        (H, W) float64, or the block ``cells`` selects
            The lower of the absolute and the percent cap of each cell.

        Raises
        ------
        ParameterError
            A percent cap exists and ``max_speed_m_s`` is None or not > 0.
        """
        where = cells if cells is not None else (slice(None), slice(None))
        caps = self._caps_m_s_or_none()[where]
        if not self._has_percent:
            return caps
        top = _max_speed(max_speed_m_s, f"zone mask {self.name!r}")
        return np.minimum(caps, self._percent()[where] / 100.0 * top)


@dataclass(frozen=True, eq=False)
class Zones:
    """Every keep-out and speed zone of a map, in the map frame.

    Parameters
    ----------
    keepout : sequence of KeepoutZone
        Polygons the robot must not enter.
    speed : sequence of SpeedZone
        Polygons with a speed cap.
    masks : sequence of ZoneMask
        Raster layers (Nav2 costmap-filter masks).
    name : str
        Free-form label (the file the zones came from).

    Where zones overlap, keep-out wins over any cap and the lowest cap applies.

    Examples
    --------
    >>> zones = Zones(keepout=[KeepoutZone([[1, 1], [3, 1], [3, 2]])])
    >>> grid = OccupancyGrid(np.zeros((3, 4), dtype=bool))
    >>> keepout_mask(zones, grid).astype(int)
    array([[0, 0, 0, 0],
           [0, 1, 1, 0],
           [0, 0, 0, 0]])
    """

    keepout: tuple[KeepoutZone, ...] = ()
    speed: tuple[SpeedZone, ...] = ()
    masks: tuple[ZoneMask, ...] = ()
    name: str = ""

    def __post_init__(self) -> None:
        for field_name, kind in (
            ("keepout", KeepoutZone),
            ("speed", SpeedZone),
            ("masks", ZoneMask),
        ):
            value = getattr(self, field_name)
            if isinstance(value, str | bytes) or not isinstance(value, Iterable):
                raise MapError(f"{field_name} must be a sequence of {kind.__name__}")
            items = tuple(value)
            for item in items:
                if not isinstance(item, kind):
                    raise MapError(
                        f"{field_name} must hold {kind.__name__} objects, got {type(item).__name__}"
                    )
            object.__setattr__(self, field_name, items)
        object.__setattr__(self, "name", _name(self.name))

    @property
    def is_empty(self) -> bool:
        """Whether there is no zone at all."""
        return not (self.keepout or self.speed or self.masks)

    def merged(self, other: Zones) -> Zones:
        """The zones of both collections (``self``'s name, or ``other``'s if empty).

        Parameters
        ----------
        other : Zones
            The zones to add.

        Returns
        -------
        Zones
            A new collection with every zone of both.

        Raises
        ------
        ParameterError
            ``other`` is not a :class:`Zones`.
        """
        if not isinstance(other, Zones):
            raise ParameterError(f"other must be Zones, got {type(other).__name__}")
        return Zones(
            keepout=(*self.keepout, *other.keepout),
            speed=(*self.speed, *other.speed),
            masks=(*self.masks, *other.masks),
            name=self.name or other.name,
        )

    def __repr__(self) -> str:
        label = f"{self.name!r}, " if self.name else ""
        return (
            f"Zones({label}{len(self.keepout)} keep-out, {len(self.speed)} speed, "
            f"{len(self.masks)} masks)"
        )


# -- rasterisation -------------------------------------------------------------------
def _snap(values: NDArray[np.float64]) -> NDArray[np.float64]:
    nearest = np.floor(values + 0.5)
    close = np.abs(values - nearest) <= kernels.SNAP * np.maximum(1.0, np.abs(values))
    return np.where(close, nearest, values)


def _check_zones(zones: object) -> Zones:
    if not isinstance(zones, Zones):
        raise ParameterError(f"zones must be Zones, got {type(zones).__name__}")
    return zones


def _check_grid(grid: object) -> OccupancyGrid:
    if not isinstance(grid, OccupancyGrid):
        raise ParameterError(f"grid must be an OccupancyGrid, got {type(grid).__name__}")
    return grid


def _polygon_cells(polygon: Polygon, grid: OccupancyGrid, out: NDArray[np.bool_]) -> None:
    """OR into ``out`` ((H, W) bool) the cells whose open square overlaps ``polygon``."""
    res = grid.resolution_m
    u = _snap((polygon._xs - grid.origin_x_m) / res)
    v = _snap((polygon._ys - grid.origin_y_m) / res)
    i0 = max(math.floor(float(u.min())), 0)
    j0 = max(math.floor(float(v.min())), 0)
    i1 = min(math.ceil(float(u.max())), grid.width)
    j1 = min(math.ceil(float(v.max())), grid.height)
    if i0 >= i1 or j0 >= j1:
        return
    window = np.zeros((j1 - j0, i1 - i0), dtype=np.bool_)
    kernels.mark_polygon(
        np.ascontiguousarray(u - i0), np.ascontiguousarray(v - j0), polygon._ring_start, window
    )
    out[j0:j1, i0:i1] |= window


def _overlap_ranges(
    n_target: int,
    target_origin: float,
    target_res: float,
    n_mask: int,
    mask_origin: float,
    mask_res: float,
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Per target cell along one axis, the first and last mask cell its open span
    overlaps (``lo > hi`` when none)."""
    k = np.arange(n_target + 1, dtype=np.float64)
    edges = _snap((target_origin + k * target_res - mask_origin) / mask_res)
    lo = np.maximum(np.floor(edges[:-1]), 0).astype(np.int64)
    hi = np.minimum(np.ceil(edges[1:]) - 1, n_mask - 1).astype(np.int64)
    return lo, hi


def _axis_index(
    axis: int, part: slice | NDArray[np.bool_]
) -> tuple[slice | NDArray[np.bool_], ...]:
    index: list[slice | NDArray[np.bool_]] = [slice(None), slice(None)]
    index[axis] = part
    return tuple(index)


def _reduce_axis(
    values: NDArray[np.generic],
    axis: int,
    lo: NDArray[np.int64],
    hi: NDArray[np.int64],
    reduce: np.ufunc,
    identity: float | bool,
) -> NDArray[np.generic]:
    """Along ``axis``, reduce ``values[lo[k]..hi[k]]`` into entry k (``identity`` if empty)."""
    valid = lo <= hi
    shape = list(values.shape)
    shape[axis] = len(lo)
    acc = np.full(shape, identity, dtype=values.dtype)
    if not valid.any():
        return acc
    span = int((hi - lo + 1)[valid].max())
    rows = np.flatnonzero(valid)
    first, last = int(rows[0]), int(rows[-1])
    if span == 1 and last - first + 1 == len(rows) and np.all(np.diff(lo[valid]) == 1):
        # One mask cell per grid cell, in order (the same resolution, aligned): a slice.
        start = int(lo[first])
        src = values[_axis_index(axis, slice(start, start + len(rows)))]
        acc[_axis_index(axis, slice(first, last + 1))] = src
        return acc
    safe_hi = np.where(valid, hi, 0)
    for d in range(span):
        idx = np.minimum(np.where(valid, lo + d, 0), safe_hi)
        acc = reduce(acc, np.take(values, idx, axis=axis))
    acc[_axis_index(axis, ~valid)] = identity
    return acc


def _resample(
    values: NDArray[np.generic],
    mask: ZoneMask,
    grid: OccupancyGrid,
    reduce: np.ufunc,
    identity: float | bool,
) -> NDArray[np.generic]:
    """Reduce (``np.maximum`` for any, ``np.minimum`` for the lowest) ``values`` over
    the mask cells each grid cell overlaps; ``identity`` where it overlaps none."""
    out = values
    for axis, (n_t, o_t, n_m, o_m) in enumerate(
        (
            (grid.height, grid.origin_y_m, mask.shape[0], mask.origin_y_m),
            (grid.width, grid.origin_x_m, mask.shape[1], mask.origin_x_m),
        )
    ):
        lo, hi = _overlap_ranges(n_t, o_t, grid.resolution_m, n_m, o_m, mask.resolution_m)
        out = _reduce_axis(out, axis, lo, hi, reduce, identity)
    return out


def keepout_mask(zones: Zones, grid: OccupancyGrid) -> NDArray[np.bool_]:
    """Cells of ``grid`` that overlap a keep-out zone with positive area.

    Parameters
    ----------
    zones : Zones
        The zones; keep-out polygons and the keep-out cells of masks count.
    grid : OccupancyGrid
        The grid whose cells are tested (its resolution and origin place them).

    Returns
    -------
    (H, W) bool
        True on every cell whose open square meets a keep-out polygon's interior
        or a keep-out mask cell's open square, indexed ``[y, x]``. A mask with the
        grid's own geometry is copied cell for cell.

    Raises
    ------
    ParameterError
        ``zones`` is not :class:`Zones` or ``grid`` not an :class:`OccupancyGrid`.
    """
    zones = _check_zones(zones)
    grid = _check_grid(grid)
    out = np.zeros(grid.shape, dtype=np.bool_)
    for zone in zones.keepout:
        _polygon_cells(zone.polygon, grid, out)
    for mask in zones.masks:
        if mask.has_keepout:
            out |= _resample(mask.keepout, mask, grid, np.maximum, False).astype(np.bool_)
    return out


def speed_limit_map(
    zones: Zones, grid: OccupancyGrid, *, max_speed_m_s: float | None = None
) -> NDArray[np.float64]:
    """The speed cap of each cell of ``grid``: the lowest cap of the zones it overlaps.

    A cell is in a speed zone when its open square overlaps the zone with positive
    area (as for keep-out), so the value is the lowest cap
    :func:`speed_cap_at` gives anywhere inside the cell: a robot that reads the
    cap of the cell it is in never exceeds the cap where it is.

    Parameters
    ----------
    zones : Zones
        The zones; speed polygons and the caps of masks count (keep-out does not).
    grid : OccupancyGrid
        The grid whose cells are given caps.
    max_speed_m_s : float, optional
        The robot's maximum speed, m/s (> 0); required when a cap is in percent.

    Returns
    -------
    (H, W) float64
        Cap in m/s, ``inf`` where no zone applies, indexed ``[y, x]``.

    Raises
    ------
    ParameterError
        A percent cap exists and ``max_speed_m_s`` is missing or not > 0; or
        ``zones``/``grid`` have the wrong type.
    """
    zones = _check_zones(zones)
    grid = _check_grid(grid)
    out = np.full(grid.shape, np.inf)
    scratch = np.zeros(grid.shape, dtype=np.bool_)
    for zone in zones.speed:
        cap = zone.cap_m_s(max_speed_m_s)
        scratch[:] = False
        _polygon_cells(zone.polygon, grid, scratch)
        np.minimum(out, cap, out=out, where=scratch)
    for mask in zones.masks:
        if mask.has_speed_caps:
            caps = mask.caps_m_s(max_speed_m_s)
            np.minimum(out, _resample(caps, mask, grid, np.minimum, math.inf), out=out)
    return out


def _mask_cells_at(mask: ZoneMask, x: float, y: float) -> tuple[slice, slice] | None:
    """Rows and columns of the mask cells whose closed square holds the point."""
    u = float(_snap(np.array([(x - mask.origin_x_m) / mask.resolution_m]))[0])
    v = float(_snap(np.array([(y - mask.origin_y_m) / mask.resolution_m]))[0])
    h, w = mask.shape
    cols = (max(math.ceil(u) - 1, 0), min(math.floor(u), w - 1))
    rows = (max(math.ceil(v) - 1, 0), min(math.floor(v), h - 1))
    if cols[0] > cols[1] or rows[0] > rows[1]:
        return None
    return slice(rows[0], rows[1] + 1), slice(cols[0], cols[1] + 1)


def speed_cap_at(
    zones: Zones, x_m: float, y_m: float, *, max_speed_m_s: float | None = None
) -> float:
    """The exact speed cap at a position of the map frame.

    Parameters
    ----------
    zones : Zones
        The zones.
    x_m, y_m : float
        The position, metres.
    max_speed_m_s : float, optional
        The robot's maximum speed, m/s; required when a cap is in percent.

    Returns
    -------
    float
        The lowest cap, m/s, of the speed zones whose closed region holds the
        point (a point on a zone's edge is in it) and of the mask cells whose
        closed square holds it; ``inf`` when none does.

    Raises
    ------
    ParameterError
        Non-finite coordinates, or a percent cap applies and ``max_speed_m_s`` is
        missing or not > 0.

    Examples
    --------
    >>> zones = Zones(speed=[SpeedZone([[0, 0], [2, 0], [2, 2], [0, 2]], max_speed_m_s=0.3)])
    >>> speed_cap_at(zones, 1.0, 2.0), speed_cap_at(zones, 1.0, 2.5)
    (0.3, inf)
    """
    zones = _check_zones(zones)
    x = _validate.finite("x_m", x_m)
    y = _validate.finite("y_m", y_m)
    cap = math.inf
    for zone in zones.speed:
        if zone.polygon.contains(x, y):
            cap = min(cap, zone.cap_m_s(max_speed_m_s))
    for mask in zones.masks:
        cells = _mask_cells_at(mask, x, y)
        if cells is not None and mask.has_speed_caps:
            cap = min(cap, float(mask.caps_m_s(max_speed_m_s, cells).min()))
    return cap


def _points(name: str, value: ArrayLike) -> NDArray[np.float64]:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be an (N, 2) array of [x, y] metres") from None
    if arr.ndim == 1 and arr.shape == (2,):
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) == 0:
        raise ParameterError(
            f"{name} must be an (N, 2) array of [x, y] metres with N >= 1, got {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name} has a NaN or infinite coordinate")
    return arr


def segment_enters_polygon(polygon: Polygon, start_m: ArrayLike, end_m: ArrayLike) -> bool:
    """Whether the closed segment from ``start_m`` to ``end_m`` meets the polygon's interior.

    Touching the boundary (running along an edge, passing through a vertex,
    grazing a corner) is not entering; crossing it or lying inside is. Holes are
    outside.

    Parameters
    ----------
    polygon : Polygon
        The region.
    start_m, end_m : (2,) array-like of float
        The segment's ends ``[x, y]``, metres; equal ends test one point.

    Returns
    -------
    bool
        True when some point of the segment lies strictly inside the region.

    Raises
    ------
    ParameterError
        ``polygon`` is not a :class:`Polygon`, or an end is not two finite numbers.

    Examples
    --------
    >>> square = Polygon([[0, 0], [2, 0], [2, 2], [0, 2]])
    >>> segment_enters_polygon(square, [-1, 0], [3, 0])  # along an edge
    False
    >>> segment_enters_polygon(square, [-1, 1], [3, 1])
    True
    """
    if not isinstance(polygon, Polygon):
        raise ParameterError(f"polygon must be a Polygon, got {type(polygon).__name__}")
    a = _points("start_m", start_m)
    b = _points("end_m", end_m)
    if len(a) != 1 or len(b) != 1:
        raise ParameterError("start_m and end_m must each be one [x, y] point")
    return bool(
        kernels.segment_enters_rings(
            a[0, 0], a[0, 1], b[0, 0], b[0, 1], polygon._xs, polygon._ys, polygon._ring_start
        )
    )


def path_enters_keepout(zones: Zones, path_m: ArrayLike) -> bool:
    """Whether a polyline meets the interior of a keep-out zone.

    Parameters
    ----------
    zones : Zones
        The zones: keep-out polygons (:func:`segment_enters_polygon` on every
        segment) and the keep-out cells of masks (a segment enters a cell when it
        meets the cell's open square).
    path_m : (N, 2) array-like of float
        The path's points ``[x, y]``, metres, N >= 1 (one point is tested alone).

    Returns
    -------
    bool
        True when some point of the path lies strictly inside a keep-out zone.

    Raises
    ------
    ParameterError
        ``zones`` is not :class:`Zones`, or ``path_m`` is not an (N, 2) array of
        finite numbers.
    """
    zones = _check_zones(zones)
    pts = _points("path_m", path_m)
    if len(pts) == 1:
        pts = np.vstack([pts, pts])
    a, b = pts[:-1], pts[1:]
    seg_lo = np.minimum(a, b)
    seg_hi = np.maximum(a, b)
    for zone in zones.keepout:
        x0, y0, x1, y1 = zone.polygon.bounds
        near = np.flatnonzero(
            (seg_hi[:, 0] >= x0)
            & (seg_lo[:, 0] <= x1)
            & (seg_hi[:, 1] >= y0)
            & (seg_lo[:, 1] <= y1)
        )
        poly = zone.polygon
        for k in near:
            if kernels.segment_enters_rings(
                a[k, 0], a[k, 1], b[k, 0], b[k, 1], poly._xs, poly._ys, poly._ring_start
            ):
                return True
    for mask in zones.masks:
        if not mask.has_keepout:
            continue
        u = _snap((pts[:, 0] - mask.origin_x_m) / mask.resolution_m)
        v = _snap((pts[:, 1] - mask.origin_y_m) / mask.resolution_m)
        for q in range(len(u) - 1):
            if kernels.segment_hits_cells(u[q], v[q], u[q + 1], v[q + 1], mask.keepout):
                return True
    return False
