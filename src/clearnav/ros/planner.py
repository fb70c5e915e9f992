"""``clearnav_planner``: /map + a start + /goal_pose → /vis_path, and the GetPlan service.

The paper's planner node on clearnav's planners:

- /map (transient-local) builds the navigation map once per map (and again when
  a clearance or robot parameter changes), publishes it on /clearance_map for
  RViz's costmap colour scheme, and replans; a new map of the same geometry
  (size, resolution, origin) keeps the planner, whose cost-to-go of the goal is
  repaired where cells changed (:meth:`~clearnav.planning.GridPlanner.update_map`),
  so replans to the same goal stay O(path length);
- the start is the latest of /initialpose and /odom (the robot itself when no
  initial pose was given; odom = map, the simulator's map→odom is the identity);
  each /initialpose replans;
- each /goal_pose plans from the start and publishes /vis_path (frame ``map``,
  poses facing along the path);
- ``/clearnav_planner/make_plan`` (``nav_msgs/srv/GetPlan``) plans from the
  request's start to its goal and returns the path without publishing it; its
  ``tolerance`` is ignored (the goal cell must be reachable).

A start inside the robot's clearance floor (a robot that drifted into its
inflation) is moved to the nearest cell where the robot fits, within
``escape_distance`` (:func:`~clearnav.planning.escape_cell`, ``escape_start``, on
by default); the move and its reason are logged as a warning and the path starts
there. A goal is moved alike only with ``escape_goal``. An occupied start, or one
with no such cell within the bound, is refused with the reason.

A replan to the same goal (a new /map, a new /initialpose) keeps the path being
followed unless it has become invalid on the new map, the robot left it, or the
new plan is cheaper by ``replan_hysteresis`` (:class:`~clearnav.planning.replan.PathKeeper`);
each replacement is logged, and ``keeper.flips`` counts the route changes.

A request that cannot be served (a pose in another frame than ``map``, a NaN
pose, a goal outside the map or where the robot does not fit, no path, no map
yet) is an error in the log with the reason and an empty Path, which clears
RViz's; the node keeps serving. A malformed /map (zero resolution, a data length
that is not width × height) is refused in the log; planning goes on with the
previous map.

Keep-out and speed zones: the ``zones_file`` parameter (a YAML zone layer, GeoJSON
or a Nav2 mask YAML, :func:`~clearnav.maps.load_zones`, with ``zones_filter_info``
for a mask) and the latest ``/keepout_zones`` (a ``nav_msgs/OccupancyGrid`` keep-out
mask in the map frame, transient-local like /map, read as Nav2's KeepoutFilter reads
a mask: a cell of value 100 is keep-out, every other value is not;
:func:`~clearnav.messages.msg_to_keepout_zones`) add up. Keep-out cells are blocked
before the clearance transforms, so plans keep the robot's disc and margin out of
them; a start inside one is escaped like a start inside the floor. A new
``/keepout_zones`` (or ``zones_file``) rebuilds the navigation map and replans; a
malformed one is refused in the log and the previous zones stay. An empty mask
(no cell at 100) clears the topic's zones.

Parameters: :class:`~clearnav.planning.SearchParams`,
:class:`~clearnav.planning.PenaltyParams`, :class:`~clearnav.planning.SmoothingParams`
(``smooth``: the published path is the smoothed one), :class:`~clearnav.grid.ClearanceParams`
``robot_radius``, :class:`~clearnav.planning.EscapeParams` and
:class:`~clearnav.planning.replan.ReplanParams` (:mod:`clearnav.ros_interface`); an update takes effect at the next plan.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.msg import Odometry
from nav_msgs.srv import GetPlan
from numpy.typing import NDArray
from rclpy.node import Node

from clearnav.errors import ClearnavError
from clearnav.grid.continuous import ClearanceField
from clearnav.grid.navmap import ClearanceParams, NavigationMap, navigation_map
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.grid.zones import Zones
from clearnav.maps.zones import load_zones
from clearnav.messages import (
    clearance_to_msg,
    msg_to_grid,
    msg_to_keepout_zones,
    path_to_msg,
    pose_to_xy_yaw,
)
from clearnav.planning.escape import Escape, EscapeParams, escape_cell
from clearnav.planning.params import PenaltyParams, SearchParams
from clearnav.planning.registry import GridPlanner, plan
from clearnav.planning.replan import PathKeeper, ReplanParams
from clearnav.planning.result import PlanResult
from clearnav.planning.search import MapUpdate
from clearnav.planning.smoothing import SmoothingParams, seeks_clearance, smooth_path
from clearnav.robot.params import RobotParams
from clearnav.ros._node import message_types, now_ns, read_mask, run_node
from clearnav.ros.params import NodeParameters
from clearnav.ros.qos import topic_qos
from clearnav.ros_interface import MAP_FRAME, ODOM_FRAME, PLANNER, ZoneParams

__all__ = ["PlanRefusedError", "Planner", "main"]

_SERVICE = PLANNER.services[0].name
_NAV_PARAMS = {"robot_radius", "clearance", "unknown", "border", "safety_margin", "d_min"}
_ZONE_PARAMS = {"zones_file", "zones_filter_info"}


class PlanRefusedError(Exception):
    """A pose the planner cannot use (wrong frame, NaN); the message says why."""


class Planner(Node):
    """The planning node (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(PLANNER.name, **kwargs)
        self._types = message_types()
        self._params = NodeParameters(self, PLANNER, on_change=self._params_changed)
        self.grid: OccupancyGrid | None = None
        self._nav: NavigationMap | None = None
        self._field: ClearanceField | None = None  # the smoother's, for self._nav
        self._planner: GridPlanner | None = None
        self._planner_key: tuple[object, ...] | None = None
        # What the last /map did to the planner kept from the one before (None: it
        # was the first, or another geometry, and the planner was built anew).
        self.last_map_update: MapUpdate | None = None
        self._start: tuple[float, float] | None = None
        self._goal: tuple[float, float] | None = None
        self._waiting = False  # a goal that waits for its first start
        self.plans = 0  # published plans, found or not (for tests and logs)
        # The path being followed between replans of one goal (hysteresis, flips).
        self.keeper: PathKeeper | None = None
        # The endpoints the last plan moved out of the floor, by name (for tests and logs).
        self.last_escapes: dict[str, Escape] = {}
        # The zones of zones_file (loaded on first use, again when the parameter changes)
        # and of the latest /keepout_zones; both go into the navigation map.
        self._file_zones: Zones | None = None
        self._topic_zones: Zones | None = None
        # Both merged, kept as one object (the map cache tells zones apart by identity);
        # stale when either part changes.
        self._zones: Zones | None = None
        self._zones_stale = True
        self._file_zones_stale = True
        self._path_pub = self.create_publisher(
            self._types.Path, "/vis_path", topic_qos("/vis_path")
        )
        self._clearance_pub = self.create_publisher(
            self._types.OccupancyGrid, "/clearance_map", topic_qos("/clearance_map")
        )
        self.create_subscription(OccupancyGridMsg, "/map", self._on_map, topic_qos("/map"))
        self.create_subscription(
            PoseWithCovarianceStamped, "/initialpose", self._on_initial_pose,
            topic_qos("/initialpose"),
        )  # fmt: skip
        self.create_subscription(PoseStamped, "/goal_pose", self._on_goal, topic_qos("/goal_pose"))
        self.create_subscription(Odometry, "/odom", self._on_odom, topic_qos("/odom"))
        self.create_subscription(OccupancyGridMsg, "/keepout_zones", self._on_keepout,
                                 topic_qos("/keepout_zones"))  # fmt: skip
        self.create_service(GetPlan, _SERVICE, self._on_get_plan)

    @property
    def start(self) -> tuple[float, float] | None:
        """The start of the next plan, metres in the map frame (None before any)."""
        return self._start

    @property
    def goal(self) -> tuple[float, float] | None:
        """The current goal, metres in the map frame (None before any, or after a refused one)."""
        return self._goal

    # -- inputs ----------------------------------------------------------------

    def _on_map(self, msg: Any) -> None:
        try:
            grid = msg_to_grid(msg, name="map")
        except ClearnavError as exc:
            kept = "no map yet" if self.grid is None else "planning on the previous map"
            self.get_logger().error(f"refused /map: {exc} ({kept})")
            return
        self.grid = grid
        self._nav = None
        self._replan("map")

    def _on_keepout(self, msg: Any) -> None:
        zones = read_mask(self, msg, "/keepout_zones", msg_to_keepout_zones, "zones")
        if zones is None:
            return
        self._topic_zones = zones if zones.masks[0].has_keepout else None
        self._zones_stale = True
        cells = int(zones.masks[0].keepout.sum())
        self.get_logger().info(f"/keepout_zones: {cells} keep-out cells")
        self._nav = None
        self._replan("keep-out zones")

    @property
    def zones(self) -> Zones | None:
        """The zones planned with: ``zones_file``'s and ``/keepout_zones``' (None: none)."""
        if self._file_zones_stale:
            p = self._params.get(ZoneParams)
            self._file_zones = None
            if p.zones_file:
                info = p.zones_filter_info or None
                self._file_zones = load_zones(p.zones_file, filter_info=info)
            self._file_zones_stale = False
            self._zones_stale = True
        if self._zones_stale:
            parts = [z for z in (self._file_zones, self._topic_zones) if z is not None]
            self._zones = (
                None if not parts else parts[0] if len(parts) == 1 else parts[0].merged(parts[1])
            )
            self._zones_stale = False
        return self._zones

    def _on_initial_pose(self, msg: Any) -> None:
        try:
            self._start = _xy(msg.header.frame_id, msg.pose.pose, "initialpose", (MAP_FRAME,))
        except PlanRefusedError as exc:
            self._refuse(str(exc))
            return
        self._replan("initial pose")

    def _on_odom(self, msg: Any) -> None:
        try:
            self._start = _xy(msg.header.frame_id, msg.pose.pose, "odom", (ODOM_FRAME, MAP_FRAME))
        except PlanRefusedError:
            return  # a bad odometry message is the odometry node's to report
        if self._waiting:
            self._replan("start from /odom")

    def _on_goal(self, msg: Any) -> None:
        try:
            self._goal = _xy(msg.header.frame_id, msg.pose, "goal_pose", (MAP_FRAME,))
        except PlanRefusedError as exc:
            self._goal = None
            self._refuse(str(exc))
            return
        self._replan("goal")

    def _on_get_plan(self, request: Any, response: Any) -> Any:
        try:
            start = _xy(request.start.header.frame_id, request.start.pose, "start", (MAP_FRAME,))
            goal = _xy(request.goal.header.frame_id, request.goal.pose, "goal", (MAP_FRAME,))
            path = self.plan_world(start, goal)
        except (PlanRefusedError, ClearnavError) as exc:
            self.get_logger().error(f"{_SERVICE}: {exc}")
            path = np.empty((0, 2))
        response.plan = path_to_msg(self._types, path, stamp_ns=now_ns(self), frame_id=MAP_FRAME)
        return response

    def _params_changed(self, names: set[str]) -> None:
        if names & _ZONE_PARAMS:
            self._file_zones_stale = True
        if names & (_NAV_PARAMS | _ZONE_PARAMS):
            self._nav = None
        self._planner = None

    # -- planning --------------------------------------------------------------

    def navigation_map(self) -> NavigationMap:
        """The navigation map of the current map and parameters (built once, then kept)."""
        if self.grid is None:
            raise PlanRefusedError("no map received on /map yet")
        if self._nav is None:
            radius = self._params.get(RobotParams).robot_radius_m
            nav = navigation_map(self.grid, self._params.get(ClearanceParams),
                                 robot_radius_m=radius, zones=self.zones)  # fmt: skip
            self._nav = nav
            self._clearance_pub.publish(
                clearance_to_msg(self._types, nav, stamp_ns=now_ns(self), frame_id=MAP_FRAME)
            )
            self.get_logger().info(f"navigation map built in {nav.build_ms:.1f} ms: {nav!r}")
        return self._nav

    def plan_cells(self, start: tuple[float, float], goal: tuple[float, float]) -> PlanResult:
        """Plan between two world points (metres, map frame) with the current parameters.

        Raises PlanRefusedError without a map, ClearnavError for a bad request.
        """
        nav = self.navigation_map()
        grid = nav.grid
        s, g = grid.world_to_cell(*start), grid.world_to_cell(*goal)
        escape = self._params.get(EscapeParams)
        self.last_escapes = {}
        s = self._escaped(nav, s, "start", escape.escape_start, escape.escape_distance_m)
        g = self._escaped(nav, g, "goal", escape.escape_goal, escape.escape_distance_m)
        search = self._params.get(SearchParams)
        penalty = self._params.get(PenaltyParams)
        if search.compat is not None:
            return plan(nav, s, g, search=search, penalty=penalty)
        key = (nav, search.planner, search.connectivity, search.corner_cutting,
               search.heuristic, penalty)  # fmt: skip
        kept = self._planner
        same_query = self._planner_key is not None and self._planner_key[1:] == key[1:]
        if (
            kept is not None
            and same_query
            and self._planner_key != key
            and _same_frame(kept.grid, grid)
        ):
            # A new /map of the same geometry: the planner keeps its cost-to-go
            # of the goal and repairs it where cells changed.
            u = self.last_map_update = kept.update_map(nav)
            self._planner_key = key
            self.get_logger().info(
                f"map update: {u.cells_changed} cells changed, goal field {u.field} "
                f"({u.cells_settled} cells settled in {u.repair_ms:.1f} ms)"
            )
        if self._planner is None or self._planner_key != key:
            self._planner = GridPlanner.from_params(nav, search, penalty)
            self._planner_key = key
            self.last_map_update = None
        return self._planner.plan(s, g, max_expansions=search.max_expansions)

    def _kept(self, result: PlanResult) -> PlanResult:
        """``result``, or the path being followed when the keeper keeps it."""
        planner = self._planner
        assert planner is not None  # plan_world checks it
        params = self._params.get(ReplanParams)
        if (
            self.keeper is None
            or self.keeper.planner is not planner
            or self.keeper.params != params
        ):
            self.keeper = PathKeeper(planner, params)
        cells = result.path_cells
        d = self.keeper.update(tuple(cells[0]), tuple(cells[-1]), result=result)
        if d.reason in ("first", "goal"):
            return result
        if d.replaced:
            self.get_logger().info(
                f"path replaced ({d.reason}): {d.distance_m:.2f} m from the old route"
                + (f", a flip ({self.keeper.flips} so far)" if d.flip else "")
            )
            return result
        grid = planner.grid
        world = np.array([grid.cell_to_world(int(x), int(y)) for x, y in d.path_cells])
        length = float(np.sum(np.hypot(*np.diff(d.path_cells, axis=0).T)))
        return replace(result, path_cells=d.path_cells, path_world_m=world, cost=d.kept_cost,
                       length_cells=length, length_m=length * grid.resolution_m)  # fmt: skip

    def _escaped(
        self, nav: NavigationMap, cell: tuple[int, int], name: str, wanted: bool, bound_m: float
    ) -> tuple[int, int]:
        """``cell``, or the nearest cell where the robot fits when ``wanted`` (logged)."""
        if not wanted:
            return cell
        e = escape_cell(nav, cell, bound_m, name=name)
        if e.moved:
            self.last_escapes[name] = e
            grid = nav.grid
            self.get_logger().warn(
                f"{name} moved {e.moved_m:.2f} m from {_fmt(grid.cell_to_world(*e.original))} to "
                f"{_fmt(grid.cell_to_world(*e.cell))}: {e.reason}"
            )
        return e.cell

    def plan_world(
        self, start: tuple[float, float], goal: tuple[float, float], *, keep: bool = False
    ) -> NDArray[np.float64]:
        """The path (N, 2) in metres, or PlanRefusedError/ClearnavError saying why there is none.

        With ``keep`` (the topics' replans, not the service) the path being
        followed is kept unless it became invalid or the new plan is cheaper by
        ``replan_hysteresis`` (:class:`~clearnav.planning.replan.PathKeeper`; its
        ``flips`` count the route changes).
        """
        result = self.plan_cells(start, goal)
        if keep and result.found and self._planner is not None:
            result = self._kept(result)
        if not result.found:
            raise PlanRefusedError(
                f"the search ended with {result.status.value} after {result.expansions} expansions"
            )
        smoothing = self._params.get(SmoothingParams)
        if smoothing.smooth == "none":
            return result.path_world_m
        nav = self.navigation_map()
        if self._field is None or self._field.nav is not nav:
            self._field = ClearanceField(nav)
        seeks = seeks_clearance(self._params.get(SearchParams), self._params.get(PenaltyParams))
        smoothed = smooth_path(result, nav, smoothing, keep_min_clearance=seeks, field=self._field)
        return smoothed.path_world_m

    def _replan(self, why: str) -> None:
        if self._goal is None or self.grid is None:
            return
        self._waiting = self._start is None
        if self._start is None:
            self.get_logger().warn(
                f"goal {_fmt(self._goal)} waits for a start: publish /initialpose or /odom"
            )
            return
        try:
            path = self.plan_world(self._start, self._goal, keep=True)
        except (PlanRefusedError, ClearnavError) as exc:
            self._refuse(f"{_fmt(self._start)} -> {_fmt(self._goal)}: {exc}")
            return
        self._publish(path)
        self.get_logger().info(
            f"planned on new {why}: {_fmt(self._start)} -> {_fmt(self._goal)}, {len(path)} poses"
        )

    def _refuse(self, reason: str) -> None:
        self.get_logger().error(f"no path: {reason}")
        self._publish(np.empty((0, 2)))

    def _publish(self, path: NDArray[np.float64]) -> None:
        self._path_pub.publish(
            path_to_msg(self._types, path, stamp_ns=now_ns(self), frame_id=MAP_FRAME)
        )
        self.plans += 1


def _same_frame(a: OccupancyGrid, b: OccupancyGrid) -> bool:
    """Whether two grids cover the same cells: shape, resolution and origin."""
    return (a.shape == b.shape and a.resolution_m == b.resolution_m
            and (a.origin_x_m, a.origin_y_m) == (b.origin_x_m, b.origin_y_m))  # fmt: skip


def _xy(frame: str, pose: Any, what: str, frames: tuple[str, ...]) -> tuple[float, float]:
    """The position of a pose, refused when its frame is not one of ``frames`` or it is NaN."""
    if frame not in frames:
        raise PlanRefusedError(
            f"{what} is in frame {frame!r}; the planner takes poses in {' or '.join(frames)}"
        )
    try:
        x, y, _yaw = pose_to_xy_yaw(pose, field=what)
    except ClearnavError as exc:
        raise PlanRefusedError(str(exc)) from None
    return x, y


def _fmt(point: tuple[float, float]) -> str:
    return f"({point[0]:.3f}, {point[1]:.3f}) m" if all(map(math.isfinite, point)) else "?"


def main(args: Sequence[str] | None = None) -> None:
    """Console entry point ``clearnav_planner``."""
    run_node(Planner, args)


if __name__ == "__main__":
    main()
