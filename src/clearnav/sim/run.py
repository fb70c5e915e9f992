"""Closed-loop runs: a controller drives the simulated robot along a planned path.

Each step of length ``dt_s``: the controller turns the state into a command, the
kinematics advance the robot (:func:`~clearnav.sim.kinematics.step`), and the
footprint is checked at the new pose. On contact the paper's rule applies: the
new position is rejected (translation zeroed, forward speed set to 0) but the new
heading is kept, so the robot can still turn away. The run ends as soon as the
goal is reached (the robot closer than the controller's ``goal_tolerance_m`` to the
last path point: the test the controller stops on, so the two cannot disagree),
the robot collides (continuous contact longer than ``max_contact_time_s``), makes
no progress for ``stuck_time_s``, or runs out of time.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum

import numpy as np
from numpy.typing import ArrayLike, NDArray

from clearnav.control._path import as_path, at_goal
from clearnav.control.base import Controller
from clearnav.control.speed_zones import ZoneSpeedLimit, cap_command
from clearnav.errors import CellBlockedError, OutOfBoundsError, ParameterError
from clearnav.grid.navmap import NavigationMap, navigation_map
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.params import check, param
from clearnav.robot.footprint import ExactFootprint, Footprint, FootprintModel, SampledFootprint
from clearnav.robot.params import DiffDriveLimits, RobotParams
from clearnav.robot.state import RobotState, VelocityCommand
from clearnav.sim.kinematics import step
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
    """Settings of a closed-loop run (the robot itself is :class:`~clearnav.robot.RobotParams`).

    The goal tolerance is not here: it is the controller's ``goal_tolerance_m``.
    """

    dt_s: float = param(0.05, unit="s", gt=0.0, le=10.0, metavar="S",
                        public="dt", help="simulation step (0.05 = the paper's 20 Hz)")  # fmt: skip
    max_time_s: float = param(120.0, unit="s", gt=0.0, metavar="S", public="max_time",
                              help="simulated time budget")  # fmt: skip
    footprint: FootprintModel = param(
        "exact", help="collision model: the exact disc, or the paper's 9 sampled points"
    )
    rim_points: int = param(8, ge=1, le=4096, help="rim samples of the sampled footprint")
    stuck_time_s: float = param(5.0, unit="s", gt=0.0, help="no progress for this long = stuck")
    stuck_distance_m: float = param(
        0.05, unit="m", gt=0.0, help="displacement below which the robot makes no progress"
    )
    max_contact_time_s: float = param(
        1.0, unit="s", ge=0.0, help="continuous contact longer than this ends the run (collided)"
    )

    def __post_init__(self) -> None:
        check(self)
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
    robot_radius_m : float
        The robot's radius, metres.
    goal_tolerance_m : float
        The controller's goal tolerance, which decided "reached", metres.
    clearance_m : (K,) float64
        The exact clearance of the robot centre at every step, metres.
    speed_cap_m_s : (K,) float64
        The speed zones' cap at every pose (:func:`~clearnav.grid.speed_cap_at`),
        m/s; ``inf`` outside every speed zone (and everywhere on a map without
        zones).
    speed_over_cap_m_s : float
        The largest amount by which the robot's speed exceeded the cap at its
        pose, m/s (0 when it never did: the simulator enforces the caps).
    replans : int
        Times the run asked its :class:`Replanner` for a path (0 without one).
    path_swaps : int
        Times the replanner gave a new path and the controller took it.
    swapped_paths : tuple of (float, (M, 2) float64)
        Each new path with the simulated time it was taken at, seconds; the
        cross-track error of a pose is to the path followed at that pose.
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
    robot_radius_m: float
    goal_tolerance_m: float
    clearance_m: NDArray[np.float64]
    speed_cap_m_s: NDArray[np.float64] = dataclasses.field(
        default_factory=lambda: np.empty(0, dtype=np.float64)
    )
    speed_over_cap_m_s: float = 0.0
    replans: int = 0
    path_swaps: int = 0
    swapped_paths: tuple[tuple[float, NDArray[np.float64]], ...] = ()

    def summary(self) -> dict[str, float | int | str]:
        """The scalar figures as a plain dict (for tables and JSON), in field order."""
        out: dict[str, float | int | str] = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, SimOutcome):
                out[f.name] = value.value
            elif isinstance(value, int | float):
                out[f.name] = value
        return out


@dataclass(frozen=True)
class Replanner:
    """Closed-loop replanning: a path source the simulator asks every ``period_s``.

    ``update(state, time_s)`` gets the robot's pose and the simulated time and
    returns the path to follow from now on, or None to keep the current one
    (e.g. a :class:`~clearnav.planning.replan.PathKeeper` decision, which is how
    ``clearnav simulate --replan-period`` counts path flips). On a new path the
    controller is reset and follows it; the goal is that path's last point.
    """

    update: Callable[[RobotState, float], ArrayLike | None]
    period_s: float

    def __post_init__(self) -> None:
        if not callable(self.update):
            raise ParameterError(f"update must be callable, got {self.update!r}")
        period = self.period_s
        if (
            isinstance(period, bool)
            or not isinstance(period, int | float)
            or not (math.isfinite(period) and period > 0.0)
        ):
            raise ParameterError(f"period_s must be a finite number > 0 s, got {period!r}")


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
    chunk : int, default 512
        Points handled per block, so that the work arrays hold ``chunk × M``
        distances at a time (a positive integer; not checked). The result does not
        depend on it.

    Returns
    -------
    (K,) float64 array
        Distance of each point to the nearest segment (or to the single point),
        metres.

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


def _robot_world(
    world: NavigationMap | OccupancyGrid, robot: RobotParams | None
) -> tuple[NavigationMap, RobotParams]:
    """The navigation map and the robot, checked to describe the same robot."""
    if isinstance(world, NavigationMap):
        r = RobotParams(robot_radius_m=world.robot_radius_m) if robot is None else robot
        if r.robot_radius_m != world.robot_radius_m:
            raise ParameterError(
                f"the navigation map was built for a robot of radius {world.robot_radius_m:g} m "
                f"but the robot's radius is {r.robot_radius_m:g} m; build it with robot_radius_m="
                f"{r.robot_radius_m:g}"
            )
        nav = world
    elif isinstance(world, OccupancyGrid):
        r = RobotParams() if robot is None else robot
        nav = navigation_map(world, robot_radius_m=r.robot_radius_m)
    else:
        raise ParameterError(
            f"world must be a NavigationMap or an OccupancyGrid, got {type(world).__name__}"
        )
    if not isinstance(r, RobotParams):
        raise ParameterError(f"robot must be a RobotParams, got {r!r}")
    if r.robot_radius_m <= 0.0:
        raise ParameterError(f"the simulated robot needs a radius > 0 m, got {r.robot_radius_m!r}")
    return nav, r


@dataclass
class _Recorder:
    """The per-step columns of a run, appended as it goes."""

    xs: list[float]
    ys: list[float]
    yaws: list[float]
    vs: list[float]
    ws: list[float]
    clear: list[float]
    contact: list[bool]
    caps: list[float] = dataclasses.field(default_factory=list)
    cmd_v: list[float] = dataclasses.field(default_factory=list)
    cmd_w: list[float] = dataclasses.field(default_factory=list)
    look: list[tuple[float, float]] = dataclasses.field(default_factory=list)
    replans: int = 0
    # (index of the first pose that follows it, the path) for each replanned path.
    swaps: list[tuple[int, NDArray[np.float64]]] = dataclasses.field(default_factory=list)

    @classmethod
    def starting(cls, s: RobotState, clearance_m: float) -> _Recorder:
        return cls([s.x_m], [s.y_m], [s.yaw_rad], [s.v_mps], [s.omega_radps], [clearance_m],
                   [False])  # fmt: skip

    def command(self, v: float, w: float) -> None:
        self.cmd_v.append(v)
        self.cmd_w.append(w)

    def pose(self, s: RobotState, clearance_m: float, hit: bool, cap_m_s: float) -> None:
        self.caps.append(cap_m_s)
        self.xs.append(s.x_m)
        self.ys.append(s.y_m)
        self.yaws.append(s.yaw_rad)
        self.vs.append(s.v_mps)
        self.ws.append(s.omega_radps)
        self.clear.append(clearance_m)
        self.contact.append(hit)


def _stopped_by(
    p: SimParams, rec: _Recorder, k: int, contact_run: int, limits: tuple[int, int, int]
) -> SimOutcome | None:
    """Why the run ends before step ``k`` moves the robot, or None to go on."""
    n_max, stuck_steps, contact_limit = limits
    if contact_run > contact_limit:
        return SimOutcome.COLLIDED
    if k >= stuck_steps and math.hypot(rec.xs[k] - rec.xs[k - stuck_steps],
                                       rec.ys[k] - rec.ys[k - stuck_steps]) < p.stuck_distance_m:  # fmt: skip
        return SimOutcome.STUCK
    if k + 1 >= n_max:
        return SimOutcome.TIMED_OUT
    return None


def _capped_step(
    state: RobotState, command: VelocityCommand, dt: float, limits: DiffDriveLimits,
    caps: ZoneSpeedLimit,
) -> tuple[RobotState, float]:  # fmt: skip
    """One kinematic step whose speed keeps the cap of the pose it starts and ends at.

    The cap lowers the base's speed limits for the step, so the speed is clamped to
    it even when the acceleration limit could not slow the robot that much in one
    step (a hard limit, as the speed filter's limit is for Nav2's controllers). The
    yaw rate is scaled with the speed, which keeps the controller's curvature. When
    the step ends in a zone with a lower cap, it is taken again under that cap, until
    the cap at the end pose is kept (the caps only fall, so this ends).
    """
    cap = caps.cap_at(state.x_m, state.y_m)
    while True:
        if math.isinf(cap):
            new = step(state, command, dt, limits)
        else:
            capped = cap_command(command, cap)
            low = dataclasses.replace(limits, max_speed_mps=min(limits.max_speed_mps, cap),
                                      max_reverse_speed_mps=min(limits.max_reverse_speed_mps,
                                                                cap))  # fmt: skip
            new = step(state, capped, dt, low)
        end_cap = caps.cap_at(new.x_m, new.y_m)
        if abs(new.v_mps) <= end_cap or end_cap >= cap:
            return new, end_cap
        cap = end_cap


def _advance(
    state: RobotState, command: VelocityCommand, dt: float, limits: DiffDriveLimits,
    footprint: Footprint, caps: ZoneSpeedLimit,
) -> tuple[RobotState, bool, float]:  # fmt: skip
    """One kinematic step with the paper's contact rule: on contact only the turn applies.

    Returns the new state, whether it is in contact and the speed cap at its pose.
    """
    new, cap = _capped_step(state, command, dt, limits, caps)
    hit = footprint.collides(new.x_m, new.y_m, new.yaw_rad)
    if hit:
        new = RobotState(x_m=state.x_m, y_m=state.y_m, yaw_rad=new.yaw_rad, v_mps=0.0,
                         omega_radps=new.omega_radps)  # fmt: skip
        cap = caps.cap_at(new.x_m, new.y_m)
    return new, hit, cap


def simulate(
    world: NavigationMap | OccupancyGrid,
    path_world_m: ArrayLike,
    controller: Controller,
    start: RobotState,
    *,
    robot: RobotParams | None = None,
    params: SimParams | None = None,
    replanner: Replanner | None = None,
) -> SimResult:
    """Run ``controller`` along ``path_world_m`` from ``start`` until the run ends.

    Parameters
    ----------
    world : NavigationMap or OccupancyGrid
        The world the plan was made on (blocked cells, robot radius); outside the
        map is blocked. An OccupancyGrid is taken with the default policy. The
        map's speed zones cap the robot's speed at every step, whatever the
        controller commands (a percent cap is of ``robot.limits.max_speed_mps``);
        its keep-out cells are blocked like walls.
    path_world_m : (N, 2) float array
        The planned path, world metres, N >= 1 (e.g. ``PlanResult.path_world_m``).
    controller : Controller
        Reset at the start of the run, then called once per step; the run is
        reached closer than its ``goal_tolerance_m`` to the last path point.
    start : RobotState
        Initial pose and velocity.
    robot : RobotParams, optional
        Radius and base limits; defaults to the navigation map's radius with the
        default limits. Its radius must equal the navigation map's.
    params : SimParams, optional
        Step, budget, footprint model; defaults to ``SimParams()``.
    replanner : Replanner, optional
        Asked for a new path every ``replanner.period_s`` of simulated time (the
        first time one period after the start); None follows ``path_world_m``
        to the end.

    Returns
    -------
    SimResult
        Outcome, full trace and figures. Contact is an outcome, not an error.

    Raises
    ------
    ParameterError
        Empty or non-finite path, bad ``params``, a robot that differs from the map's,
        a controller whose ``goal_tolerance_m`` is not a positive number.
    OutOfBoundsError
        The start position lies outside the map.
    CellBlockedError
        The robot's disc at the start overlaps an obstacle or the map border.
    """
    p = SimParams() if params is None else params
    if not isinstance(p, SimParams):
        raise ParameterError(f"params must be a SimParams, got {p!r}")
    if replanner is not None and not isinstance(replanner, Replanner):
        raise ParameterError(f"replanner must be a Replanner, got {replanner!r}")
    nav, r = _robot_world(world, robot)
    path = planned = as_path(path_world_m)
    exact = ExactFootprint(nav, r.robot_radius_m)
    footprint: Footprint = (
        exact if p.footprint == "exact" else SampledFootprint(nav, r.robot_radius_m, p.rim_points)
    )
    _check_start(nav.grid, start, r.robot_radius_m, exact)
    tolerance = _goal_tolerance(controller)
    dt = p.dt_s
    limits = (
        math.floor(p.max_time_s / dt + 1e-9) + 1,
        max(round(p.stuck_time_s / dt), 1),
        math.floor(p.max_contact_time_s / dt + 1e-9),
    )
    rec = _Recorder.starting(start, exact.clearance_m(start.x_m, start.y_m))
    caps = ZoneSpeedLimit(nav.zones, r.limits.max_speed_mps)
    rec.caps.append(caps.cap_at(start.x_m, start.y_m))
    contact_run = 0
    state = start
    controller.reset()
    k = 0
    # Replans fall every ``every`` steps (a period shorter than a step: every step).
    every = 0 if replanner is None else max(round(replanner.period_s / dt), 1)
    while True:
        if every and k > 0 and k % every == 0:
            path = _replan(replanner, state, k * dt, path, rec, controller)
        out = controller.compute(state, path)
        rec.look.append(out.lookahead_m if out.lookahead_m is not None else (math.nan, math.nan))
        reached = at_goal(state, path, tolerance)
        outcome = SimOutcome.REACHED if reached else _stopped_by(p, rec, k, contact_run, limits)
        if outcome is not None:
            rec.command(0.0, 0.0)
            break
        rec.command(out.command.v_mps, out.command.omega_radps)
        state, hit, cap = _advance(state, out.command, dt, r.limits, footprint, caps)
        contact_run = contact_run + 1 if hit else 0
        k += 1
        rec.pose(state, exact.clearance_m(state.x_m, state.y_m), hit, cap)
    return _result(outcome, rec, planned, dt, r.robot_radius_m, goal_tolerance_m=tolerance)


def _replan(
    replanner: Replanner | None,
    state: RobotState,
    time_s: float,
    path: NDArray[np.float64],
    rec: _Recorder,
    controller: Controller,
) -> NDArray[np.float64]:
    """The path to follow after asking the replanner (the same one when it keeps it)."""
    assert replanner is not None
    rec.replans += 1
    new = replanner.update(state, time_s)
    if new is None:
        return path
    swapped = as_path(new)
    rec.swaps.append((len(rec.xs) - 1, swapped))
    controller.reset()
    return swapped


def _goal_tolerance(controller: Controller) -> float:
    """The controller's goal tolerance (m), checked to be a positive finite number."""
    value = getattr(controller, "goal_tolerance_m", None)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParameterError(
            f"the controller {type(controller).__name__} has no goal_tolerance_m (metres); "
            "the simulator ends the run as reached on it"
        )
    if not (math.isfinite(value) and value > 0.0):
        raise ParameterError(
            f"the controller's goal_tolerance_m must be a finite number > 0 m, got {value!r}"
        )
    return float(value)


def _result(
    outcome: SimOutcome, rec: _Recorder, path: NDArray[np.float64], dt: float, radius_m: float,
    *, goal_tolerance_m: float,
) -> SimResult:  # fmt: skip
    """The trace and the figures of a finished run."""
    n = len(rec.xs)
    x_arr = np.asarray(rec.xs)
    y_arr = np.asarray(rec.ys)
    contact_arr = np.asarray(rec.contact, dtype=np.bool_)
    trace = SimTrace(
        t_s=np.arange(n, dtype=np.float64) * dt,
        x_m=x_arr,
        y_m=y_arr,
        yaw_rad=np.asarray(rec.yaws),
        v_mps=np.asarray(rec.vs),
        omega_radps=np.asarray(rec.ws),
        cmd_v_mps=np.asarray(rec.cmd_v),
        cmd_omega_radps=np.asarray(rec.cmd_w),
        contact=contact_arr,
        lookahead_m=np.asarray(rec.look, dtype=np.float64).reshape(n, 2),
        path_world_m=path.copy(),
        dt_s=dt,
    )
    clear = np.asarray(rec.clear, dtype=np.float64)
    clear.setflags(write=False)
    points = np.column_stack([x_arr, y_arr])
    # Each pose against the path it was following (the planned one until the first swap).
    bounds = [0] + [k for k, _ in rec.swaps] + [n]
    followed = [path] + [q for _, q in rec.swaps]
    xte = np.concatenate([cross_track_errors(points[lo:hi], q)
                          for lo, hi, q in zip(bounds[:-1], bounds[1:], followed, strict=True)])  # fmt: skip
    rising = int(np.count_nonzero(contact_arr[1:] & ~contact_arr[:-1])) + int(contact_arr[0])
    cap_arr = np.asarray(rec.caps, dtype=np.float64)
    cap_arr.setflags(write=False)
    # The start's speed was given, not commanded: the caps bind from the first step on.
    over = np.abs(trace.v_mps[1:]) - cap_arr[1:]
    return SimResult(
        outcome=outcome,
        trace=trace,
        time_s=(n - 1) * dt,
        length_m=float(np.sum(np.hypot(np.diff(x_arr), np.diff(y_arr)))),
        contacts=rising,
        contact_time_s=float(np.count_nonzero(contact_arr)) * dt,
        min_clearance_m=float(clear.min()),
        mean_clearance_m=float(clear.mean()),
        min_margin_m=float(clear.min()) - radius_m,
        mean_margin_m=float(clear.mean()) - radius_m,
        cross_track_mean_m=float(xte.mean()),
        cross_track_max_m=float(xte.max()),
        robot_radius_m=radius_m,
        goal_tolerance_m=goal_tolerance_m,
        clearance_m=clear,
        speed_cap_m_s=cap_arr,
        speed_over_cap_m_s=max(float(over.max()), 0.0) if over.size else 0.0,
        replans=rec.replans,
        path_swaps=len(rec.swaps),
        swapped_paths=tuple((k * dt, q) for k, q in rec.swaps),
    )
