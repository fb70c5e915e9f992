"""Path geometry shared by the controllers: validation, closest point, lookahead points.

A path is an (N, 2) float64 array of world points (metres), N >= 1, followed from
row 0 to row N-1. Segment ``i`` joins rows ``i`` and ``i + 1``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav.errors import ParameterError
from clearnav.params import param
from clearnav.robot.state import RobotState

# How far along the path (m) beyond the previous closest point the next one is
# searched. The robot moves a few cm per control step; bounding the search stops
# a later stretch of a path that doubles back near itself from capturing the robot.
SEARCH_WINDOW_M = 2.0


def as_path(path_world_m: ArrayLike) -> NDArray[np.float64]:
    """The path as a (N, 2) float64 array; ParameterError when empty or not finite."""
    arr = np.asarray(path_world_m, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ParameterError(f"path_world_m must be an (N, 2) array, got shape {arr.shape}")
    if arr.shape[0] == 0:
        raise ParameterError("path_world_m is empty: a path needs at least one point")
    if not np.all(np.isfinite(arr)):
        raise ParameterError("path_world_m contains NaN or infinite values")
    return arr


@dataclass(frozen=True)
class Projection:
    """The closest point of the path to the robot.

    ``segment`` is the index of the segment holding it (0 for a one-point path),
    ``point`` the world point (m), ``distance_m`` its distance from the robot and
    ``s_m`` its arc length from the path start.
    """

    segment: int
    point: NDArray[np.float64]
    distance_m: float
    s_m: float


def arc_lengths(path: NDArray[np.float64]) -> NDArray[np.float64]:
    """(N,) cumulative arc length at each path point, metres (0 at row 0)."""
    out = np.zeros(path.shape[0], dtype=np.float64)
    if path.shape[0] > 1:
        np.cumsum(np.hypot(*np.diff(path, axis=0).T), out=out[1:])
    return out


def project(
    path: NDArray[np.float64],
    s: NDArray[np.float64],
    x_m: float,
    y_m: float,
    first_segment: int = 0,
    window_m: float = SEARCH_WINDOW_M,
    from_arc_m: float = 0.0,
) -> Projection:
    """Closest point on segments ``first_segment..`` that start within ``window_m`` of arc
    length past ``from_arc_m`` (the previous closest point; the segment's start if earlier).

    The next segment is always searched too, however long the current one: a sparse
    path (a shortcut's few long segments) must not pin the robot to the end of the
    segment it has passed.
    """
    n = path.shape[0]
    p = np.array([x_m, y_m])
    if n == 1:
        return Projection(0, path[0].copy(), float(np.hypot(*(path[0] - p))), 0.0)
    first = min(max(first_segment, 0), n - 2)
    last = int(np.searchsorted(s, max(s[first], from_arc_m) + window_m, side="right"))
    last = min(max(last, first + 2), n - 1)  # segments first..last-1
    a = path[first:last]
    d = path[first + 1 : last + 1] - a
    len2 = np.einsum("ij,ij->i", d, d)
    t = np.einsum("ij,ij->i", p - a, d) / np.where(len2 > 0.0, len2, 1.0)
    t = np.clip(t, 0.0, 1.0)
    q = a + t[:, None] * d
    dist = np.hypot(q[:, 0] - x_m, q[:, 1] - y_m)
    k = int(np.argmin(dist))  # first minimum: ties go to the earlier segment
    seg = first + k
    return Projection(seg, q[k], float(dist[k]), float(s[seg] + t[k] * math.sqrt(float(len2[k]))))


def carrot_on_circle(
    path: NDArray[np.float64], proj: Projection, x_m: float, y_m: float, lookahead_m: float
) -> NDArray[np.float64]:
    """Where the path, walked forward from ``proj``, first leaves the circle of radius L.

    The intersection of the lookahead circle around the robot with the first
    segment (forward of the closest point) whose far end lies at least L away —
    the pure-pursuit goal point (Coulter 1992). When the closest point is itself
    at least L away, it is returned; when the whole rest of the path lies inside
    the circle, the last point.
    """
    if proj.distance_m >= lookahead_m:
        return proj.point.copy()
    p = np.array([x_m, y_m])
    ahead = path[proj.segment + 1 :]
    if ahead.shape[0] == 0:
        return np.array(path[-1], dtype=np.float64)
    outside = np.hypot(ahead[:, 0] - x_m, ahead[:, 1] - y_m) >= lookahead_m
    if not outside.any():
        return np.array(path[-1], dtype=np.float64)
    j = int(np.argmax(outside)) + proj.segment + 1
    a = proj.point if j == proj.segment + 1 else path[j - 1]
    b = path[j]
    # |a + u (b - a) - p| = L with |a - p| < L <= |b - p|: the larger root, in (0, 1].
    d = b - a
    f = a - p
    qa = float(d @ d)
    qb = 2.0 * float(f @ d)
    qc = float(f @ f) - lookahead_m * lookahead_m
    u = (-qb + math.sqrt(max(qb * qb - 4.0 * qa * qc, 0.0))) / (2.0 * qa)
    return np.asarray(a + min(max(u, 0.0), 1.0) * d, dtype=np.float64)


def point_at_arc(
    path: NDArray[np.float64], s: NDArray[np.float64], s_m: float
) -> NDArray[np.float64]:
    """The path point at arc length ``s_m`` (clamped to the path), metres."""
    return np.array([np.interp(s_m, s, path[:, 0]), np.interp(s_m, s, path[:, 1])])


def to_robot_frame(state: RobotState, point: NDArray[np.float64]) -> tuple[float, float]:
    """``point`` (world m) in the robot frame: x forward, y to the left, metres."""
    dx = float(point[0]) - state.x_m
    dy = float(point[1]) - state.y_m
    c, sn = math.cos(state.yaw_rad), math.sin(state.yaw_rad)
    return (c * dx + sn * dy, -sn * dx + c * dy)


def distance_to_goal(state: RobotState, path: NDArray[np.float64]) -> float:
    """Distance from the robot to the last path point, metres."""
    return math.hypot(float(path[-1, 0]) - state.x_m, float(path[-1, 1]) - state.y_m)


def goal_tolerance_param(default_m: float, source: str) -> Any:
    """The ``goal_tolerance_m`` field every controller declares: default and where it comes from.

    One definition, so that the four controllers (and the ``--goal-tolerance`` flag that
    overrides all of them) describe the same rule in the same words.
    """
    return param(
        default_m, unit="m", gt=0.0,
        help="the robot stops (and a run ends) closer than this to the last path point "
        f"({source})",
    )  # fmt: skip


def at_goal(state: RobotState, path: NDArray[np.float64], tolerance_m: float) -> bool:
    """Is the robot closer than ``tolerance_m`` to the last path point?

    The one goal test: each controller stops on it and the simulator ends its run
    on it, both with the controller's ``goal_tolerance_m``, so they cannot disagree.
    """
    return distance_to_goal(state, path) < tolerance_m


class PathTracker:
    """Progress along one path across controller calls: the closest point, found forward.

    The closest point is searched from the previous one's segment onwards, within
    :data:`SEARCH_WINDOW_M` of arc length, so progress never runs backwards and a
    later stretch of the path passing nearby cannot capture the robot. The first
    call on a path (or on a path different from the previous call's) searches the
    whole path.
    """

    def __init__(self) -> None:
        self._path: NDArray[np.float64] | None = None
        self._s: NDArray[np.float64] = np.zeros(1)
        self._segment = 0
        self._arc_m = 0.0

    def reset(self) -> None:
        """Forget the path and the progress along it."""
        self._path = None
        self._segment = 0
        self._arc_m = 0.0

    def locate(
        self, state: RobotState, path_world_m: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], Projection]:
        """The validated path, its cumulative arc lengths (m) and the robot's projection."""
        path = as_path(path_world_m)
        known = self._path
        window = SEARCH_WINDOW_M
        if known is None or path.shape != known.shape or not np.array_equal(path, known):
            # A copy, so that a caller editing its array in place is seen as a new path.
            self._path = path.copy()
            self._s = arc_lengths(path)
            self._segment = 0
            self._arc_m = 0.0
            window = math.inf  # the first search covers the whole path
        proj = project(path, self._s, state.x_m, state.y_m, self._segment, window, self._arc_m)
        self._segment = proj.segment
        self._arc_m = proj.s_m
        return path, self._s, proj
