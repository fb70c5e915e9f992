"""Smoothing that keeps clearance: shortcuts and an elastic band on any planner's path.

A grid path is a staircase of 45° turns. Two ways to take it off, each checked
against the navigation map's exact clearance (:class:`~clearnav.grid.continuous.ClearanceField`)
so that every point of every segment of the result keeps the map's floor (the
robot radius + safety margin to obstacle edges, or ``d_min``):

- ``shortcut``: any-angle post-processing (Theta*-like string pulling): from each
  kept vertex, jump to the farthest later vertex a straight segment reaches while
  keeping the floor;
- ``elastic``: the grid path relaxed in the manner of Nav2's Simple Smoother
  (``w_data`` pulls each point back to its grid cell, ``w_smooth`` to the middle of
  its neighbours, re-run ``smooth_refinements`` times with the last result as the
  data, as Nav2's refinement does) plus a clearance term that pushes a point back up the clearance
  gradient where smoothing has taken it closer to obstacles than its grid cell
  was; with ``min_turning_radius_m`` > 0, sharp turns are straightened further
  (Nav2's Constrained Smoother's curvature term, as a limit that is met where the
  floor allows, and reported when it is not).

For the clearance-seeking planners (``keep_min_clearance``) the floor is raised to
the grid path's own minimum clearance, so smoothing never lowers it. Neither
smoother lengthens a path: a result longer than its grid path is replaced by the
grid path (the shortcut cannot be longer, by the triangle inequality).

References
----------
Nav2 Simple Smoother, ``nav2_smoother/src/simple_smoother.cpp`` (``w_data`` 0.2,
``w_smooth`` 0.3, ``refinement_num`` 2, ``max_its`` 1000, ``tolerance`` 1e-10 in its documented
parameters); Constrained Smoother, ``nav2_constrained_smoother/README.md``
(``minimum_turning_radius`` 0.40 m, "0.0 for diff-drive/holonomic robots").
A. Nash, K. Daniel, S. Koenig, A. Felner, "Theta*: Any-Angle Path Planning on
Grids", AAAI 2007.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav.errors import ParameterError
from clearnav.grid.continuous import ClearanceField, MeasureTo
from clearnav.grid.navmap import NavigationMap
from clearnav.params import check, param
from clearnav.planning import _smooth_kernels as _k
from clearnav.planning.params import PenaltyParams, SearchParams
from clearnav.planning.result import PlanResult

__all__ = ["SMOOTH_MODES", "PathShape", "SmoothMode", "SmoothedPath", "SmoothingParams",
           "path_shape", "seeks_clearance", "smooth_path"]  # fmt: skip

SmoothMode = Literal["none", "shortcut", "elastic"]
SMOOTH_MODES: tuple[SmoothMode, ...] = ("none", "shortcut", "elastic")


@dataclass(frozen=True, kw_only=True)
class SmoothingParams:
    """How a planned path is smoothed (defaults: Nav2's Simple Smoother, no turning limit)."""

    smooth: SmoothMode = param(
        "none",
        help="smooth the grid path, keeping the clearance floor along every segment: "
        "shortcut (any-angle line-of-sight) or elastic (Nav2 Simple Smoother-like, with a "
        "clearance term); clearance-seeking planners also keep the path's minimum clearance",
    )
    smooth_w_data: float = param(
        0.2, ge=0.0, le=1.0, metavar="W",
        help="elastic: pull of each point back to its grid cell (Nav2 Simple Smoother's w_data)",
    )  # fmt: skip
    smooth_w_smooth: float = param(
        0.3, ge=0.0, le=0.5, metavar="W",
        help="elastic: pull of each point to the middle of its neighbours (Nav2's w_smooth; "
        "above 0.5 the sweep overshoots)",
    )  # fmt: skip
    smooth_w_clearance: float = param(
        0.2, ge=0.0, le=1.0, metavar="W",
        help="elastic: push back up the clearance gradient where a point has come closer to "
        "obstacles than its grid cell",
    )  # fmt: skip
    smooth_refinements: int = param(
        2, ge=0, le=100, metavar="N",
        help="elastic: rounds re-run with the last result as the data the points are pulled "
        "to (Nav2 Simple Smoother's refinement_num)",
    )  # fmt: skip
    smooth_max_iterations: int = param(
        1000, ge=1, le=1_000_000, metavar="N",
        help="elastic: most sweeps over the path (Nav2's max_its)",
    )  # fmt: skip
    min_turning_radius_m: float = param(
        0.0, public="min_turning_radius", unit="m", ge=0.0, le=1e3, metavar="M",
        help="elastic: straighten turns tighter than this where the floor allows (Nav2 "
        "Constrained Smoother's minimum_turning_radius; 0 for a diff-drive robot)",
    )  # fmt: skip

    def __post_init__(self) -> None:
        check(self)


# Sweeps stop when the mean squared move of a point falls below this, cells²: a
# thousandth of a cell. Nav2's 1e-10 on the sum is not reached here once the
# clearance term and the floor meet (points then jitter by ~1e-4 cells).
_TOLERANCE_PER_POINT = 1e-6


@dataclass(frozen=True)
class PathShape:
    """Geometry and exact clearance of a polyline path, metres.

    Attributes
    ----------
    length_m : float
        Sum of segment lengths.
    min_clearance_m : float
        Exact least clearance over every point of every segment, on the
        :class:`ClearanceField`'s measure (to obstacle edges for a robot radius).
    mean_clearance_m : float
        Arc-length mean of the exact clearance (sampled every quarter cell).
    max_curvature_per_m, mean_curvature_per_m : float
        Curvature of the path resampled every cell of arc: turning angle per metre
        at each sample (a grid path's 45° turn at 0.05 m/cell is 15.7 /m); 0 for a
        straight path or one of fewer than three samples.
    max_heading_change_rad, total_heading_change_rad : float
        Largest turn at a vertex of the polyline, and the sum of all turns.
    safe_pct : float
        Share of the arc length (in percent) whose clearance is at least the
        ``safe_clearance_m`` asked of :func:`path_shape` (``nan`` when none was).
    """

    length_m: float
    min_clearance_m: float
    mean_clearance_m: float
    max_curvature_per_m: float
    mean_curvature_per_m: float
    max_heading_change_rad: float
    total_heading_change_rad: float
    safe_pct: float = math.nan


@dataclass(frozen=True, eq=False)
class SmoothedPath:
    """A smoothed path and how it compares with the grid path it came from.

    Attributes
    ----------
    mode : {"none", "shortcut", "elastic"}
        The smoother.
    path_world_m : (N, 2) float64
        The smoothed polyline in the map frame, metres, from start to goal (the grid
        path's cell centres for ``none``).
    shape, grid_shape : PathShape
        Figures of the smoothed and of the grid path, measured the same way.
    floor_m : float
        The clearance every point of the result keeps: the map's floor, or the grid
        path's own minimum clearance when that was to be kept and is higher.
    floor_to : {"edges", "centres"}
        What clearance is measured to (the map's floor measure).
    corners : int
        Vertices where the path turns or ends: the shortcut's kept grid cells (its
        points in between lie on straight segments, one cell apart); the number of
        points for the other modes.
    sweeps : int
        Elastic sweeps done (0 for the other modes).
    curvature_limit_met : bool or None
        Whether every turn is within ``min_turning_radius_m`` (None without a limit).
    time_ms : float
        Wall time of the smoothing, measuring both paths included.
    note : str
        Why the grid path was returned unchanged, if it was ("" otherwise).
    """

    mode: SmoothMode
    path_world_m: NDArray[np.float64]
    shape: PathShape
    grid_shape: PathShape
    floor_m: float
    floor_to: MeasureTo
    corners: int
    sweeps: int
    curvature_limit_met: bool | None
    time_ms: float
    note: str = ""


def seeks_clearance(search: SearchParams, penalty: PenaltyParams | None) -> bool:
    """Whether the planner's cost pushes paths away from obstacles.

    Clearance A* with λ > 0 (path or priority penalty) or with the inflation cost
    and a travel multiplier > 0: smoothing its paths should keep their minimum
    clearance (``smooth_path(..., keep_min_clearance=True)``).

    Parameters
    ----------
    search : SearchParams
        The planner.
    penalty : PenaltyParams or None
        Its penalty (ignored unless the planner is Clearance A*).

    Returns
    -------
    bool
        True for a clearance-seeking configuration.

    Examples
    --------
    >>> seeks_clearance(SearchParams(planner="astar"), PenaltyParams())
    False
    >>> seeks_clearance(SearchParams(), PenaltyParams(weight=0.0))
    False
    """
    if search.planner != "clearance-astar" or penalty is None:
        return False
    if penalty.penalty == "inflation":
        return penalty.cost_travel_multiplier > 0.0
    return penalty.weight > 0.0


def path_shape(
    points_m: ArrayLike,
    field: ClearanceField,
    *,
    safe_clearance_m: float | None = None,
    spacing_m: float | None = None,
) -> PathShape:
    """Length, exact clearance, curvature and heading changes of an (N, 2) polyline in metres.

    Parameters
    ----------
    points_m : (N, 2) float array
        The path in the map frame, metres (N >= 1).
    field : ClearanceField
        The map's exact clearance.
    safe_clearance_m : float, optional
        The clearance a point needs to count as safe for ``safe_pct``, metres (the
        robot radius + the Safe% margin on the edges measure).
    spacing_m : float, optional
        Sample spacing of the mean clearance and Safe%, metres (default a quarter
        cell).

    Returns
    -------
    PathShape
        The figures (curvatures per metre, angles in radians).

    Examples
    --------
    >>> from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
    >>> occ = np.zeros((5, 5), dtype=bool); occ[4, :] = True
    >>> field = ClearanceField(navigation_map(OccupancyGrid(occ), ClearanceParams(border="open")))
    >>> s = path_shape([[0.5, 0.5], [2.5, 0.5], [2.5, 2.5]], field)
    >>> s.length_m, s.min_clearance_m, round(s.max_heading_change_rad, 4)
    (4.0, 1.5, 1.5708)
    """
    p = np.asarray(points_m, dtype=np.float64).reshape(-1, 2)
    res = field.nav.grid.resolution_m
    seg = np.hypot(*np.diff(p, axis=0).T) if len(p) > 1 else np.zeros(0)
    turns = _turns(p)
    values, weights = field.profile(p, spacing_m)
    safe = math.nan
    if safe_clearance_m is not None:
        limit = safe_clearance_m - 1e-9
        safe = 100.0 * float(weights[values >= limit].sum() / weights.sum())
    kappa = _k.turning_curvature(*_resample(p, res).T.copy())  # metres in, 1/m out
    interior = kappa[1:-1]
    return PathShape(
        length_m=float(seg.sum()),
        min_clearance_m=field.polyline_min(p),
        mean_clearance_m=float(np.dot(values, weights) / weights.sum()),
        max_curvature_per_m=float(interior.max()) if interior.size else 0.0,
        mean_curvature_per_m=float(interior.mean()) if interior.size else 0.0,
        max_heading_change_rad=float(turns.max()) if turns.size else 0.0,
        total_heading_change_rad=float(turns.sum()),
        safe_pct=safe,
    )


def smooth_path(
    path: PlanResult | ArrayLike,
    nav: NavigationMap,
    params: SmoothingParams | None = None,
    *,
    keep_min_clearance: bool = False,
    field: ClearanceField | None = None,
    safe_clearance_m: float | None = None,
    spacing_m: float | None = None,
    grid_shape: PathShape | None = None,
) -> SmoothedPath:
    """Smooth a grid path so that every point of the result keeps the map's clearance floor.

    Parameters
    ----------
    path : PlanResult or (N, 2) int array
        A found result, or its ``path_cells`` ``[x, y]`` (N >= 1).
    nav : NavigationMap
        The map the path was planned on.
    params : SmoothingParams, optional
        The smoother and its weights (default: ``none``, which measures only).
    keep_min_clearance : bool
        Raise the floor to the grid path's own exact minimum clearance (for the
        clearance-seeking planners: smoothing then never lowers it).
    field : ClearanceField, optional
        The map's exact clearance, when the caller already has one (it is built
        otherwise); its measure must be the map's floor measure.
    safe_clearance_m, spacing_m : float, optional
        Passed to :func:`path_shape` for both paths' figures.
    grid_shape : PathShape, optional
        The grid path's figures when the caller has measured them already (with
        the same ``field``, ``safe_clearance_m`` and ``spacing_m``); they are not
        measured again.

    Returns
    -------
    SmoothedPath
        The smoothed polyline in metres with the figures of it and of the grid path.

    Raises
    ------
    ParameterError
        A result that found no path, an empty or malformed path, a path cell
        outside the map, or a ``field`` of another map or measure.

    Examples
    --------
    >>> from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
    >>> nav = navigation_map(OccupancyGrid(np.zeros((4, 6), dtype=bool)),
    ...                      ClearanceParams(border="open", safety_margin_m=0.0))
    >>> stairs = [[0, 0], [1, 1], [2, 1], [3, 2], [4, 2], [5, 3]]
    >>> s = smooth_path(stairs, nav, SmoothingParams(smooth="shortcut"))
    >>> s.corners, s.path_world_m[[0, -1]].tolist(), len(s.path_world_m)  # one cell apart
    (2, [[0.5, 0.5], [5.5, 3.5]], 7)
    >>> round(s.shape.length_m, 4), round(s.grid_shape.length_m, 4)
    (5.831, 6.2426)
    """
    t0 = time.perf_counter()
    p = SmoothingParams() if params is None else params
    if not isinstance(p, SmoothingParams):
        raise ParameterError(f"params must be a SmoothingParams, got {p!r}")
    cells = _cells(path, nav)
    if field is None:
        field = ClearanceField(nav)
    elif field.nav is not nav or field.to != nav.floor_to:
        raise ParameterError("field must be the ClearanceField of this map on its floor measure")
    grid_m = field.to_metres(cells)

    def measure(points: NDArray[np.float64]) -> PathShape:
        return path_shape(points, field, safe_clearance_m=safe_clearance_m, spacing_m=spacing_m)

    if grid_shape is None:
        grid_shape = measure(grid_m)
    floor_m = field.floor_m
    if keep_min_clearance:
        floor_m = max(floor_m, grid_shape.min_clearance_m)
    res = nav.grid.resolution_m
    floor = floor_m / res
    pad, value, edges = field.kernel_inputs
    xs = np.ascontiguousarray(cells[:, 0], dtype=np.float64)
    ys = np.ascontiguousarray(cells[:, 1], dtype=np.float64)
    sweeps = 0
    corners = len(cells)
    limit_met: bool | None = None
    note = ""
    if p.smooth == "none" or len(cells) < 3:
        out = np.column_stack([xs, ys])
    elif p.smooth == "shortcut":
        keep = _k.shortcut(xs, ys, pad, value, edges, floor)
        corners = len(keep)
        # Points every cell along each straight segment: the same polyline, but dense
        # as every grid path is, for followers that aim at path points (the paper's,
        # Nav2's DWB) and for /vis_path consumers.
        out = _densify(np.column_stack([xs[keep], ys[keep]]), 1.0)
    else:
        target = np.ascontiguousarray(value[cells[:, 1], cells[:, 0]])  # exact at centres
        kappa_max = 0.0 if p.min_turning_radius_m == 0.0 else res / p.min_turning_radius_m
        sx, sy = xs, ys
        for _ in range(1 + p.smooth_refinements):
            sx, sy, done = _k.elastic(sx, sy, target, pad, value, edges, floor, p.smooth_w_data,
                                      p.smooth_w_smooth, p.smooth_w_clearance,
                                      p.smooth_max_iterations, _TOLERANCE_PER_POINT * len(xs),
                                      kappa_max)  # fmt: skip
            sweeps += done
        out = np.column_stack([sx, sy])
        if kappa_max > 0.0:
            limit_met = bool(_k.turning_curvature(sx, sy).max() <= kappa_max + 1e-12)
    out_m = field.to_metres(out)
    shape = measure(out_m) if p.smooth != "none" else grid_shape
    if shape.length_m > grid_shape.length_m + 1e-9:
        note = (f"the {p.smooth} path ({shape.length_m:.4g} m) came out longer than the grid "
                f"path ({grid_shape.length_m:.4g} m); the grid path is returned")  # fmt: skip
        out_m, shape, limit_met = grid_m, grid_shape, None
    return SmoothedPath(
        mode=p.smooth,
        path_world_m=out_m,
        shape=shape,
        grid_shape=grid_shape,
        floor_m=floor_m,
        floor_to=field.to,
        corners=corners if note == "" else len(grid_m),
        sweeps=int(sweeps),
        curvature_limit_met=limit_met,
        time_ms=(time.perf_counter() - t0) * 1e3,
        note=note,
    )


def _cells(path: PlanResult | ArrayLike, nav: NavigationMap) -> NDArray[np.int64]:
    if isinstance(path, PlanResult):
        if not path.found:
            raise ParameterError(f"cannot smooth a result with status {path.status.value}")
        path = path.path_cells
    try:
        cells = np.asarray(path, dtype=np.int64).reshape(-1, 2)
    except (TypeError, ValueError):
        raise ParameterError("path must be an (N, 2) array of [x, y] cells") from None
    if len(cells) == 0:
        raise ParameterError("cannot smooth an empty path")
    h, w = nav.blocked.shape
    if np.any((cells < 0) | (cells >= np.array([w, h]))):
        raise ParameterError(f"path has cells outside the {w}x{h} map")
    return cells


def _turns(p: NDArray[np.float64]) -> NDArray[np.float64]:
    """Absolute turning angle at each interior vertex, skipping repeated points."""
    d = np.diff(p, axis=0)
    d = d[np.hypot(d[:, 0], d[:, 1]) > 0.0]
    if len(d) < 2:
        return np.zeros(0)
    a, b = d[:-1], d[1:]
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    dot = (a * b).sum(axis=1)
    return np.asarray(np.abs(np.arctan2(cross, dot)), dtype=np.float64)


def _densify(p: NDArray[np.float64], spacing: float) -> NDArray[np.float64]:
    """The polyline with points added along each segment, at most ``spacing`` apart; every
    original vertex is kept exactly."""
    parts = [p[:1]]
    for a, b in itertools.pairwise(p):
        n = max(1, math.ceil(float(np.hypot(*(b - a))) / spacing))
        t = np.arange(1, n + 1, dtype=np.float64)[:, None] / n
        seg = a + t * (b - a)
        seg[-1] = b
        parts.append(seg)
    return np.concatenate(parts)


def _resample(p: NDArray[np.float64], spacing: float) -> NDArray[np.float64]:
    """The polyline at evenly spaced arc lengths no farther apart than ``spacing``."""
    if len(p) < 2:
        return p.copy()
    seg = np.hypot(*np.diff(p, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    total = float(s[-1])
    if total == 0.0:
        return p[:1].copy()
    n = max(2, math.ceil(total / spacing) + 1)
    t = np.linspace(0.0, total, n)
    return np.column_stack([np.interp(t, s, p[:, 0]), np.interp(t, s, p[:, 1])])
