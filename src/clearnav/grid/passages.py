"""Bottlenecks: the narrow passages of a map, and the ones a path goes through.

A *passage* is a stretch of the medial axis (:mod:`clearnav.grid.medial`) where the
free width is below a threshold and that joins two wider places: a doorway, a
corridor between rooms, the gap between two shelves. One
:class:`Passage` per such stretch, reported at its narrowest point.

Width and what fits, exactly: at an axis cell the free width ``W`` is the diameter
of the largest disc centred there, twice its ``body_clearance`` (the distance to
the nearest obstacle *edge*), raised by at most one cell to the gap between the
two obstacle squares it lies between (:attr:`MedialAxis.width_cells`; a corridor of
``w`` free cells has ``W = w``). In the plane a disc of radius ``R`` passes a gap
``W`` iff ``W >= 2R``. The planners keep the robot's centre on cell centres whose
body clearance is at least its floor ``R' = robot radius + safety margin``
(:attr:`NavigationMap.min_clearance_cells`), so :attr:`Passage.fits` asks exactly
that of the passage's narrowest cell: it holds when ``W >= 2R' + 1`` cell always,
and for a passage of ``W = 2R'`` when its middle is a cell centre (an odd number of
cells across an axis-aligned passage); with an even number the grid puts the robot
half a cell off the middle and it does not fit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav import _validate
from clearnav.errors import ParameterError
from clearnav.grid import _medial_kernels, _passage_kernels
from clearnav.grid.medial import MedialAxis, medial_axis
from clearnav.grid.navmap import NavigationMap

__all__ = [
    "DEFAULT_WIDTH_FACTOR",
    "Passage",
    "PassageCrossing",
    "PathBottlenecks",
    "bottlenecks",
    "plan_bottlenecks",
]

# Two robot widths: narrower than that, two robots cannot pass each other, so one of
# a fleet waits; the places a fleet operator looks at first.
DEFAULT_WIDTH_FACTOR = 2.0

_OFFSETS = ((-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1))


@dataclass(frozen=True, eq=False)
class Passage:
    """One narrow passage, at its narrowest point.

    Attributes
    ----------
    cell : (int, int)
        The narrowest point ``(x, y)``: the axis cell where the best route between
        two of the passage's ends keeps the least clearance (a saddle of the body
        clearance along the axis; of equally narrow cells, as along a corridor,
        the one nearest their middle).
    world_m : (float, float)
        Its centre in the map frame, metres.
    width_m : float
        The free width across the passage there, metres (see the module).
    clearance_m : float
        Body clearance of that cell, metres: the most a robot's centre can keep to
        obstacle edges anywhere on the way through.
    fits : bool
        Whether the robot of the map passes: the narrowest cell meets the map's
        floor (``NavigationMap.passable`` there).
    length_m : float
        Length of the narrow stretch along the axis, metres (the longest path
        inside it, plus one cell).
    cells : (N, 2) int64 array
        The axis cells ``[x, y]`` of the narrow stretch, row-major, read-only.
    """

    cell: tuple[int, int]
    world_m: tuple[float, float]
    width_m: float
    clearance_m: float
    fits: bool
    length_m: float
    cells: NDArray[np.int64]

    def __repr__(self) -> str:
        fits = "fits" if self.fits else "does not fit"
        return (
            f"Passage(at {self.cell}, {self.width_m:.3f} m wide, clearance "
            f"{self.clearance_m:.3f} m, {self.length_m:.2f} m long, robot {fits})"
        )


def _threshold_cells(
    nav: NavigationMap, width_factor: float | None, max_width_m: float | None
) -> float:
    """The width below which the axis is narrow, cells, from exactly one of the two."""
    if width_factor is not None and max_width_m is not None:
        raise ParameterError(
            f"give width_factor ({width_factor!r}) or max_width_m ({max_width_m!r}), not both"
        )
    if max_width_m is not None:
        return _validate.non_negative("max_width_m", max_width_m) / nav.grid.resolution_m
    factor = DEFAULT_WIDTH_FACTOR if width_factor is None else width_factor
    factor = _validate.positive("width_factor", factor)
    if nav.robot_radius_m <= 0.0:
        raise ParameterError(
            f"width_factor ({factor:g}) multiplies the robot's width, but the map's robot is a "
            "point (robot_radius_m 0): give max_width_m instead"
        )
    return factor * 2.0 * nav.robot_radius_m / nav.grid.resolution_m


def _flat_neighbours(flat: NDArray[np.int64], shape: tuple[int, int]) -> NDArray[np.int64]:
    """(8 * N,) flat indices of the in-map 8-neighbours of the flat cells ``flat``."""
    h, w = shape
    ys, xs = np.divmod(flat, w)
    out = []
    for dx, dy in _OFFSETS:
        nx, ny = xs + dx, ys + dy
        keep = (nx >= 0) & (ny >= 0) & (nx < w) & (ny < h)
        out.append(ny[keep] * w + nx[keep])
    return np.unique(np.concatenate(out)) if out else flat[:0]


def _length_cells(section: NDArray[np.bool_], start: tuple[int, int]) -> float:
    """Length of a thin region along itself, cells: a double sweep of its farthest cells."""
    ux, uy, _ = _passage_kernels.farthest(section, start[0], start[1])
    _vx, _vy, d = _passage_kernels.farthest(section, ux, uy)
    return float(d) + 1.0


def _middle_of_ties(
    body: NDArray[np.float64], saddle: int, xs: NDArray[np.int64], ys: NDArray[np.int64]
) -> tuple[int, int]:
    """``(y, x)``: of the section cells as narrow as the saddle, the one nearest their middle.

    Along a corridor of constant width every axis cell is a saddle; the union-find
    meets the last of them in row-major order, an end of the corridor. Its middle
    is where a reader looks for it.
    """
    value = body.flat[saddle]
    tied = np.abs(body[ys, xs] - value) <= 1e-9
    tx, ty = xs[tied], ys[tied]
    k = int(np.argmin((tx - tx.mean()) ** 2 + (ty - ty.mean()) ** 2))
    return int(ty[k]), int(tx[k])


def _passages(nav: NavigationMap, axis: MedialAxis, threshold: float) -> list[Passage]:
    shape = axis.mask.shape
    narrow = axis.mask & (axis.width_cells < threshold)
    sections, n_sections = _medial_kernels.label8(np.ascontiguousarray(narrow))
    if n_sections == 0:
        return []
    flat_narrow = np.flatnonzero(narrow)
    around = _flat_neighbours(flat_narrow, shape)
    contact = np.zeros(shape, dtype=np.bool_)
    contact.flat[around] = True
    contact &= axis.mask & ~narrow
    contacts, n_contacts = _medial_kernels.label8(contact)
    body = nav.body_clearance.distance_cells
    # Widest first; ties in row-major order, so the report is the same on every run.
    order = flat_narrow[np.lexsort((flat_narrow, -body.flat[flat_narrow]))]
    joins, saddle = _passage_kernels.saddles(order.astype(np.int64), sections, n_sections,
                                             contacts, n_contacts)  # fmt: skip
    labels = sections.flat[flat_narrow]
    by_section = np.argsort(labels, kind="stable")
    bounds = np.searchsorted(labels[by_section], np.arange(1, n_sections + 2))
    res = nav.grid.resolution_m
    passable = nav.passable
    out = []
    for s in range(1, n_sections + 1):
        if joins[s] == 0:
            continue  # a dead end (a room corner's bisector, a niche): nothing passes
        flat = flat_narrow[by_section[bounds[s - 1] : bounds[s]]]
        ys, xs = np.divmod(flat, shape[1])
        y, x = _middle_of_ties(body, int(saddle[s]), xs, ys)
        x0, y0 = int(xs.min()), int(ys.min())
        box = sections[y0 : int(ys.max()) + 1, x0 : int(xs.max()) + 1] == s
        cells = np.column_stack([xs, ys]).astype(np.int64)
        cells.setflags(write=False)
        out.append(
            Passage(
                cell=(x, y),
                world_m=nav.grid.cell_to_world(x, y),
                width_m=float(axis.width_cells[y, x]) * res,
                clearance_m=float(body[y, x]) * res,
                fits=bool(passable[y, x]),
                length_m=_length_cells(np.ascontiguousarray(box), (x - x0, y - y0)) * res,
                cells=cells,
            )
        )
    out.sort(key=lambda p: (p.width_m, p.clearance_m, p.cell[1], p.cell[0]))
    return out


def bottlenecks(
    nav: NavigationMap, *, width_factor: float | None = None, max_width_m: float | None = None
) -> tuple[Passage, ...]:
    """Every passage of ``nav`` narrower than a threshold, narrowest first.

    The medial-axis cells narrower than the threshold are grouped into 8-connected
    stretches; a stretch is a passage when it joins two wider places (two of the
    wider axis cells next to it, not next to each other). Dead ends are left out:
    the bisector of a room corner, a niche, a free pocket narrower than the
    threshold everywhere; nothing passes through them.

    Parameters
    ----------
    nav : NavigationMap
        The world and the robot (its radius, its floor).
    width_factor : float, optional
        The threshold as a multiple of the robot's width, ``2 * nav.robot_radius_m``
        (> 0); default :data:`DEFAULT_WIDTH_FACTOR` (2: two robots cannot pass each
        other) unless ``max_width_m`` is given.
    max_width_m : float, optional
        The threshold in metres (>= 0), instead of ``width_factor``.

    Returns
    -------
    tuple of Passage
        Sorted by width, then clearance, then row and column of the narrowest
        point; empty when the map has no obstacle, no free cell or no passage.

    Raises
    ------
    ParameterError
        ``nav`` is not a :class:`NavigationMap`; both thresholds are given; one is
        NaN, infinite or negative (``width_factor`` also 0); or ``width_factor``
        is used for a point robot (``robot_radius_m`` 0).
    MemoryLimitError
        The medial axis would not fit the memory limit (:mod:`clearnav.memory`).

    Examples
    --------
    >>> from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
    >>> occ = np.zeros((9, 15), dtype=bool)
    >>> occ[:, 7] = True; occ[3:6, 7] = False  # a wall with a door 3 cells wide
    >>> policy = ClearanceParams(safety_margin_m=0.0)
    >>> nav = NavigationMap.build(OccupancyGrid(occ, resolution_m=0.1), policy,
    ...                           robot_radius_m=0.1)
    >>> (door,) = bottlenecks(nav)
    >>> door.cell, round(door.width_m, 3), door.fits
    ((7, 4), 0.3, True)
    """
    if not isinstance(nav, NavigationMap):
        raise ParameterError(f"nav must be a NavigationMap, got {type(nav).__name__}")
    threshold = _threshold_cells(nav, width_factor, max_width_m)
    return tuple(_passages(nav, medial_axis(nav), threshold))


@dataclass(frozen=True, eq=False)
class PassageCrossing:
    """A passage a path goes through, and how the path goes through it.

    Attributes
    ----------
    passage : Passage
        The passage.
    path_index : int
        Index in the path of the cell nearest the passage's narrowest point.
    path_cell : (int, int)
        That cell ``(x, y)``.
    offset_m : float
        Its distance from the narrowest point, metres: how far off the passage's
        middle the path goes through.
    path_clearance_m : float
        The least body clearance of the path inside the passage (the path cells
        within its disc, see :func:`plan_bottlenecks`), metres.
    """

    passage: Passage
    path_index: int
    path_cell: tuple[int, int]
    offset_m: float
    path_clearance_m: float


@dataclass(frozen=True, eq=False)
class PathBottlenecks:
    """The passages a path goes through and its own tightest point.

    Attributes
    ----------
    crossings : tuple of PassageCrossing
        The passages narrower than the threshold that the path goes through,
        narrowest first (as :func:`bottlenecks` sorts them).
    tightest_index : int
        Index in the path of its cell of least body clearance (the first of equals).
    tightest_cell : (int, int)
        That cell ``(x, y)``.
    tightest_world_m : (float, float)
        Its centre in the map frame, metres.
    tightest_clearance_m : float
        Its body clearance, metres: the least the path keeps to obstacle edges
        anywhere, in a passage or not.
    """

    crossings: tuple[PassageCrossing, ...]
    tightest_index: int
    tightest_cell: tuple[int, int]
    tightest_world_m: tuple[float, float]
    tightest_clearance_m: float


def _path_array(nav: NavigationMap, path_cells: ArrayLike) -> NDArray[np.int64]:
    arr = np.asarray(path_cells)
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] == 0:
        raise ParameterError(f"path_cells must be an (N, 2) array of cells with N >= 1, got "
                             f"shape {arr.shape}")  # fmt: skip
    if not np.issubdtype(arr.dtype, np.integer):
        raise ParameterError(f"path_cells must hold integer cells [x, y], got dtype {arr.dtype}")
    h, w = nav.blocked.shape
    outside = (arr[:, 0] < 0) | (arr[:, 0] >= w) | (arr[:, 1] < 0) | (arr[:, 1] >= h)
    if outside.any():
        k = int(np.argmax(outside))
        raise ParameterError(f"path_cells[{k}] = {arr[k].tolist()} is outside the {w}x{h} map")
    return arr.astype(np.int64)


def plan_bottlenecks(
    nav: NavigationMap,
    path_cells: ArrayLike,
    *,
    width_factor: float | None = None,
    max_width_m: float | None = None,
) -> PathBottlenecks:
    """The passages a path goes through, how it goes through them, and its tightest point.

    A path *goes through* a passage when one of its cells lies within the disc of
    the passage's narrowest point, of radius its body clearance plus one cell:
    every way through the passage crosses the chord between the two obstacle edges
    that disc touches, and an 8-connected path of cell centres cannot cross it
    farther than a cell out. The clearance the path keeps there is the least body
    clearance of its cells inside that disc.

    Parameters
    ----------
    nav : NavigationMap
        The world the path was planned on.
    path_cells : (N, 2) int array
        The path's cells ``[x, y]``, N >= 1 (``PlanResult.path_cells``).
    width_factor, max_width_m : float, optional
        The threshold, as for :func:`bottlenecks`.

    Returns
    -------
    PathBottlenecks
        The passages crossed (none when the path crosses no passage narrower than
        the threshold) and the path's own tightest cell, always.

    Raises
    ------
    ParameterError
        As for :func:`bottlenecks`; or ``path_cells`` is not an (N, 2) integer
        array with N >= 1, or has a cell outside the map.
    MemoryLimitError
        The medial axis would not fit the memory limit (:mod:`clearnav.memory`).

    Examples
    --------
    >>> from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
    >>> occ = np.zeros((9, 15), dtype=bool)
    >>> occ[:, 7] = True; occ[3:6, 7] = False
    >>> nav = NavigationMap.build(OccupancyGrid(occ, resolution_m=0.1),
    ...                           ClearanceParams(safety_margin_m=0.0), robot_radius_m=0.1)
    >>> path = [[x, 4] for x in range(2, 13)]
    >>> report = plan_bottlenecks(nav, path)
    >>> [c.passage.cell for c in report.crossings], report.tightest_cell
    ([(7, 4)], (7, 4))
    >>> round(report.tightest_clearance_m, 3)
    0.15
    """
    if not isinstance(nav, NavigationMap):
        raise ParameterError(f"nav must be a NavigationMap, got {type(nav).__name__}")
    path = _path_array(nav, path_cells)
    passages = bottlenecks(nav, width_factor=width_factor, max_width_m=max_width_m)
    res = nav.grid.resolution_m
    body = nav.body_clearance.distance_cells
    along = body[path[:, 1], path[:, 0]]
    crossings = []
    for p in passages:
        dist = np.hypot(path[:, 0] - p.cell[0], path[:, 1] - p.cell[1])
        inside = dist <= p.clearance_m / res + 1.0
        if not inside.any():
            continue
        k = int(np.argmin(dist))
        crossings.append(PassageCrossing(
            passage=p, path_index=k, path_cell=(int(path[k, 0]), int(path[k, 1])),
            offset_m=float(dist[k]) * res, path_clearance_m=float(along[inside].min()) * res,
        ))  # fmt: skip
    t = int(np.argmin(along))
    cell = (int(path[t, 0]), int(path[t, 1]))
    clearance = float(along[t]) * res
    return PathBottlenecks(
        crossings=tuple(crossings),
        tightest_index=t,
        tightest_cell=cell,
        tightest_world_m=nav.grid.cell_to_world(*cell),
        tightest_clearance_m=clearance if math.isfinite(clearance) else math.inf,
    )
