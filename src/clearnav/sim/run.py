"""Closed-loop runs: a controller drives the simulated robot along a planned path.

Each step of length ``dt_s``: the controller turns the state into a command, the
kinematics advance the robot (:func:`~clearnav.sim.kinematics.step`), and the
footprint is checked at the new pose. On contact the paper's rule applies: the
new position is rejected (translation zeroed, forward speed set to 0) but the new
heading is kept, so the robot can still turn away. The run ends as soon as the
goal is reached, the robot collides (continuous contact longer than
``max_contact_time_s``), makes no progress for ``stuck_time_s``, or runs out of time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav import _validate
from clearnav.control._path import as_path
from clearnav.control.base import Controller
from clearnav.errors import CellBlockedError, OutOfBoundsError, ParameterError
from clearnav.grid.clearance import ClearanceMap
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.robot.footprint import (
    FOOTPRINT_MODELS,
    ExactFootprint,
    FootprintModel,
    make_footprint,
)
from clearnav.robot.state import RobotState
from clearnav.sim.kinematics import DiffDriveLimits, step
from clearnav.sim.trace import SimTrace

# A run records every step; this bounds its time and memory (a day at 20 Hz is 1.7 M steps).
MAX_STEPS = 2_000_000

__all__ = ["MAX_STEPS", "SimOutcome", "SimParams", "SimResult", "cross_track_errors", "simulate"]


class SimOutcome(str, Enum):
    """How a closed-loop run ended."""

    REACHED = "reached"
    COLLIDED = "collided"
    TIMED_OUT = "timed_out"
    STUCK = "stuck"


@dataclass(frozen=True, kw_only=True)
class SimParams:
    """Settings of a closed-loop run.

    Attributes
    ----------
    dt_s : float
        Step length, seconds (0.05 = the paper's 20 Hz).
    max_time_s : float
        Simulated time budget, seconds.
    robot_radius_m : float
        Robot radius, metres.
    footprint : {"exact", "sampled"}
        Collision model (:mod:`clearnav.sim.footprint`); "sampled" is the paper's.
    rim_points : int
        Rim samples of the "sampled" model (the paper: 8).
    limits : DiffDriveLimits
        Speed and acceleration limits of the base.
    goal_tolerance_m : float
        The run counts as reached within this distance of the last path point,
        metres (also when the controller reports the goal reached first).
    stuck_time_s : float
        The run is stuck when the robot moved less than ``stuck_distance_m`` over
        this long, seconds.
    stuck_distance_m : float
        Displacement below which the robot makes no progress, metres.
    max_contact_time_s : float
        Continuous contact longer than this ends the run as collided, seconds.
    """

    dt_s: float = 0.05
    max_time_s: float = 120.0
    robot_radius_m: float = 0.2
    footprint: FootprintModel = "exact"
    rim_points: int = 8
    limits: DiffDriveLimits = field(default_factory=DiffDriveLimits)
    goal_tolerance_m: float = 0.25
    stuck_time_s: float = 5.0
    stuck_distance_m: float = 0.05
    max_contact_time_s: float = 1.0

    def __post_init__(self) -> None:
        for name in ("dt_s", "max_time_s", "robot_radius_m", "goal_tolerance_m",
                     "stuck_time_s", "stuck_distance_m"):  # fmt: skip
            object.__setattr__(self, name, _validate.positive(name, getattr(self, name)))
        object.__setattr__(
            self,
            "max_contact_time_s",
            _validate.non_negative("max_contact_time_s", self.max_contact_time_s),
        )
        _validate.choice("footprint", self.footprint, FOOTPRINT_MODELS)
        _validate.count("rim_points", self.rim_points)
        if not isinstance(self.limits, DiffDriveLimits):
            raise ParameterError(f"limits must be a DiffDriveLimits, got {self.limits!r}")
        if self.dt_s > self.max_time_s:
            raise ParameterError(
                f"dt_s ({self.dt_s!r}) must not exceed max_time_s ({self.max_time_s!r})"
            )
        steps = self.max_time_s / self.dt_s
        if steps > MAX_STEPS:
            raise ParameterError(
                f"max_time_s / dt_s = {steps:.3g} steps exceeds the limit of {MAX_STEPS:,}: "
                "raise dt_s or lower max_time_s"
            )


@dataclass(frozen=True, eq=False)
class SimResult:
    """What a closed-loop run produced.

    Attributes
    ----------
    outcome : SimOutcome
        reached, collided, timed_out or stuck.
    trace : SimTrace
        Every step, k = 0 the start.
    time_s : float
        Simulated time at the end, seconds.
    length_m : float
        Executed path length (sum of position steps), metres.
    contacts : int
        Contact events: steps where contact starts (rising edges).
    contact_time_s : float
        Total time in contact, seconds.
    min_clearance_m, mean_clearance_m : float
        Exact distance from the robot centre to the nearest blocked square or the
        map border over the executed poses, metres.
    min_margin_m, mean_margin_m : float
        The same minus the robot radius: the gap between the robot's edge and the
        nearest obstacle (negative = overlap), metres.
    cross_track_mean_m, cross_track_max_m : float
        Distance from each executed position to the planned path polyline, metres.
    """

    outcome: SimOutcome
    trace: SimTrace
    time_s: float
    length_m: float
    contacts: int
    contact_time_s: float
    min_clearance_m: float
    mean_clearance_m: float
    min_margin_m: float
    mean_margin_m: float
    cross_track_mean_m: float
    cross_track_max_m: float

    def summary(self) -> dict[str, float | int | str]:
        """The scalar figures as a plain dict (for tables and JSON)."""
        return {
            "outcome": self.outcome.value,
            "time_s": self.time_s,
            "length_m": self.length_m,
            "contacts": self.contacts,
            "contact_time_s": self.contact_time_s,
            "min_clearance_m": self.min_clearance_m,
            "mean_clearance_m": self.mean_clearance_m,
            "min_margin_m": self.min_margin_m,
            "mean_margin_m": self.mean_margin_m,
            "cross_track_mean_m": self.cross_track_mean_m,
            "cross_track_max_m": self.cross_track_max_m,
        }


def cross_track_errors(
    points_m: ArrayLike, path_world_m: ArrayLike, *, chunk: int = 512
) -> NDArray[np.float64]:
    """Distance (m) from each point to the polyline ``path_world_m``.

    Parameters
    ----------
    points_m : (K, 2) float array
        World points, metres.
    path_world_m : (M, 2) float array
        The polyline, M >= 1, metres.

    Returns
    -------
    (K,) float64
        Distance of each point to the nearest segment (or to the single point).

    Examples
    --------
    >>> cross_track_errors([[1.0, 2.0], [-1.0, 0.0]], [[0.0, 0.0], [3.0, 0.0]]).tolist()
    [2.0, 1.0]
    """
    pts = np.asarray(points_m, dtype=np.float64).reshape(-1, 2)
    path = np.asarray(path_world_m, dtype=np.float64).reshape(-1, 2)
    if path.shape[0] == 1:
        out1: NDArray[np.float64] = np.hypot(pts[:, 0] - path[0, 0], pts[:, 1] - path[0, 1])
        return out1
    a = path[:-1]
    d = path[1:] - a
    len2 = np.einsum("ij,ij->i", d, d)
    safe = np.where(len2 > 0.0, len2, 1.0)
    out = np.empty(pts.shape[0], dtype=np.float64)
    for lo in range(0, pts.shape[0], chunk):  # bounds memory at chunk × M
        p = pts[lo : lo + chunk, None, :]
        t = np.clip(np.einsum("kmj,mj->km", p - a[None], d) / safe, 0.0, 1.0)
        q = a[None] + t[..., None] * d[None]
        out[lo : lo + chunk] = np.sqrt(np.min(np.sum((p - q) ** 2, axis=2), axis=1))
    return out


def _check_start(
    grid: OccupancyGrid, start: RobotState, radius_m: float, exact: ExactFootprint
) -> None:
    cell = grid.world_to_cell(start.x_m, start.y_m)
    pose = f"({start.x_m:g} m, {start.y_m:g} m, yaw {start.yaw_rad:g} rad)"
    if not grid.contains_cell(*cell):
        raise OutOfBoundsError(f"start pose {pose} is outside the map (cell {cell})")
    clearance = exact.clearance_m(start.x_m, start.y_m)
    if clearance < radius_m:
        where = "inside an obstacle" if clearance == 0.0 else "overlapping an obstacle"
        raise CellBlockedError(
            f"start pose {pose} is {where}: clearance {clearance:.3f} m < robot radius "
            f"{radius_m:g} m (the map border counts as an obstacle)"
        )


def simulate(
    grid: OccupancyGrid,
    path_world_m: ArrayLike,
    controller: Controller,
    start: RobotState,
    *,
    params: SimParams | None = None,
    clearance: ClearanceMap | None = None,
) -> SimResult:
    """Run ``controller`` along ``path_world_m`` from ``start`` until the run ends.

    Parameters
    ----------
    grid : OccupancyGrid
        The world; blocked = ``grid.blocked(unknown="obstacle")``, outside = blocked.
    path_world_m : (N, 2) float array
        The planned path, world metres, N >= 1 (e.g. ``PlanResult.path_world_m``).
    controller : Controller
        Reset at the start of the run, then called once per step.
    start : RobotState
        Initial pose and velocity.
    params : SimParams, optional
        Step, budget, footprint and limits; defaults to ``SimParams()``.
    clearance : ClearanceMap, optional
        Euclidean clearance map of ``grid`` to reuse; computed once when omitted.

    Returns
    -------
    SimResult
        Outcome, full trace and figures. Contact is an outcome, not an error.

    Raises
    ------
    ParameterError
        Empty or non-finite path, bad ``params``.
    OutOfBoundsError
        The start position lies outside the map.
    CellBlockedError
        The robot's disc at the start overlaps an obstacle or the map border.
    """
    p = SimParams() if params is None else params
    if not isinstance(p, SimParams):
        raise ParameterError(f"params must be a SimParams, got {p!r}")
    if not isinstance(grid, OccupancyGrid):
        raise ParameterError(f"grid must be an OccupancyGrid, got {type(grid).__name__}")
    path = as_path(path_world_m)
    exact = ExactFootprint(grid, p.robot_radius_m, clearance=clearance)
    footprint = (
        exact
        if p.footprint == "exact"
        else make_footprint("sampled", grid, p.robot_radius_m, rim_points=p.rim_points,
                            clearance=clearance)
    )  # fmt: skip
    _check_start(grid, start, p.robot_radius_m, exact)

    dt = p.dt_s
    n_max = math.floor(p.max_time_s / dt + 1e-9) + 1
    stuck_steps = max(round(p.stuck_time_s / dt), 1)
    contact_limit = math.floor(p.max_contact_time_s / dt + 1e-9)
    goal_x, goal_y = float(path[-1, 0]), float(path[-1, 1])

    xs, ys, yaws, vs, ws = (
        [start.x_m],
        [start.y_m],
        [start.yaw_rad],
        [start.v_mps],
        [start.omega_radps],
    )
    cmd_v: list[float] = []
    cmd_w: list[float] = []
    look: list[tuple[float, float]] = []
    contact = [False]
    run = 0  # consecutive contact steps
    state = start
    controller.reset()
    outcome = SimOutcome.TIMED_OUT
    k = 0
    while True:
        out = controller.compute(state, path)
        look.append(out.lookahead_m if out.lookahead_m is not None else (math.nan, math.nan))
        if (
            out.goal_reached
            or math.hypot(state.x_m - goal_x, state.y_m - goal_y) <= p.goal_tolerance_m
        ):
            cmd_v.append(0.0)
            cmd_w.append(0.0)
            outcome = SimOutcome.REACHED
            break
        if run > contact_limit:
            cmd_v.append(0.0)
            cmd_w.append(0.0)
            outcome = SimOutcome.COLLIDED
            break
        if (
            k >= stuck_steps
            and math.hypot(xs[k] - xs[k - stuck_steps], ys[k] - ys[k - stuck_steps])
            < p.stuck_distance_m
        ):
            cmd_v.append(0.0)
            cmd_w.append(0.0)
            outcome = SimOutcome.STUCK
            break
        if k + 1 >= n_max:
            cmd_v.append(0.0)
            cmd_w.append(0.0)
            break
        cmd_v.append(out.command.v_mps)
        cmd_w.append(out.command.omega_radps)
        new = step(state, out.command, dt, p.limits)
        hit = footprint.collides(new.x_m, new.y_m, new.yaw_rad)
        if hit:
            # The paper's rule: forward motion stops, rotation continues.
            new = RobotState(x_m=state.x_m, y_m=state.y_m, yaw_rad=new.yaw_rad, v_mps=0.0,
                             omega_radps=new.omega_radps)  # fmt: skip
        run = run + 1 if hit else 0
        state = new
        k += 1
        xs.append(new.x_m)
        ys.append(new.y_m)
        yaws.append(new.yaw_rad)
        vs.append(new.v_mps)
        ws.append(new.omega_radps)
        contact.append(hit)

    n = len(xs)
    x_arr = np.asarray(xs)
    y_arr = np.asarray(ys)
    contact_arr = np.asarray(contact, dtype=np.bool_)
    trace = SimTrace(
        t_s=np.arange(n, dtype=np.float64) * dt,
        x_m=x_arr,
        y_m=y_arr,
        yaw_rad=np.asarray(yaws),
        v_mps=np.asarray(vs),
        omega_radps=np.asarray(ws),
        cmd_v_mps=np.asarray(cmd_v),
        cmd_omega_radps=np.asarray(cmd_w),
        contact=contact_arr,
        lookahead_m=np.asarray(look, dtype=np.float64).reshape(n, 2),
        path_world_m=path.copy(),
        dt_s=dt,
    )
    clear = np.array(
        [exact.clearance_m(float(a), float(b)) for a, b in zip(x_arr, y_arr, strict=True)]
    )
    xte = cross_track_errors(np.column_stack([x_arr, y_arr]), path)
    rising = int(np.count_nonzero(contact_arr[1:] & ~contact_arr[:-1])) + int(contact_arr[0])
    return SimResult(
        outcome=outcome,
        trace=trace,
        time_s=(n - 1) * dt,
        length_m=float(np.sum(np.hypot(np.diff(x_arr), np.diff(y_arr)))),
        contacts=rising,
        contact_time_s=float(np.count_nonzero(contact_arr)) * dt,
        min_clearance_m=float(clear.min()),
        mean_clearance_m=float(clear.mean()),
        min_margin_m=float(clear.min()) - p.robot_radius_m,
        mean_margin_m=float(clear.mean()) - p.robot_radius_m,
        cross_track_mean_m=float(xte.mean()),
        cross_track_max_m=float(xte.max()),
    )
