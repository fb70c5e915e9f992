"""``clearnav_follower``: /vis_path + /odom → /cmd_vel with any controller of the registry.

At ``rate_hz`` (20 Hz, the paper's) the chosen controller
(:data:`~clearnav.control.CONTROLLERS`, parameter ``controller``, its own
parameters under their prefixed names, :data:`~clearnav.control.CONTROLLER_FLAGS`)
turns the latest odometry and path into a Twist. It stops (one zero Twist) on
the goal (the controller's goal test), on an empty path, and when odometry is
older than ``odom_timeout_s``; it starts again on the next path or odometry.
A new path resets the controller's progress.

``regulated`` checks its arc against the map: the follower builds the same
navigation map as the planner from /map, ``robot_radius`` and the clearance
parameters, and waits (stopped) for /map when it has none.
Speed zones from the ``zones_file`` parameter (:func:`~clearnav.maps.load_zones`,
``zones_filter_info`` for a Nav2 speed mask) cap every command at the robot's
position (:class:`~clearnav.control.speed_zones.ZoneSpeedLimit`, the limiter the
simulator applies too): linear speed and yaw rate are scaled together, so the arc
is kept. A percent cap is a share of the base's default top speed, 1 m/s. A file
that cannot be read stops the follower with the reason in the log. The latest
``/speed_zones`` (a ``nav_msgs/OccupancyGrid`` speed mask, as Nav2's SpeedFilter
reads one: by default the value is the cap in percent, 1..100; the
``speed_zones_filter_info`` parameter names a CostmapFilterInfo file for another
type, base or multiplier) adds its caps to the file's; a malformed mask is
refused in the log and the previous one stays.
Poses on /odom are taken as map poses (map→odom is the identity in clearnav's
simulator).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.msg import Odometry, Path
from numpy.typing import NDArray
from rclpy.node import Node

from clearnav.control.base import Controller
from clearnav.control.registry import CONTROLLER_FLAGS, ControllerChoice, make_controller
from clearnav.control.speed_zones import ZoneSpeedLimit
from clearnav.errors import ClearnavError
from clearnav.grid.navmap import ClearanceParams, NavigationMap, navigation_map
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.grid.zones import Zones
from clearnav.maps.zones import (
    KEEPOUT_FILTER,
    SPEED_FILTER_PERCENT,
    CostmapFilterInfo,
    filter_mask_zones,
    load_zones,
    read_filter_info,
)
from clearnav.messages import (
    msg_to_grid,
    msg_to_mask_values,
    msg_to_path,
    msg_to_twist,
    pose_to_xy_yaw,
    twist_msg,
)
from clearnav.robot.params import DiffDriveLimits, RobotParams
from clearnav.robot.state import RobotState
from clearnav.ros._node import message_types, read_mask, run_node
from clearnav.ros.params import NodeParameters
from clearnav.ros.qos import topic_qos
from clearnav.ros_interface import FOLLOWER, FollowerParams, ZoneParams

__all__ = ["Follower", "main"]


class Follower(Node):
    """The path-following node (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(FOLLOWER.name, **kwargs)
        self._types = message_types()
        self._params = NodeParameters(self, FOLLOWER, on_change=self._params_changed)
        self._controller: Controller | None = None
        self._limit: ZoneSpeedLimit | None = None  # read from zones_file on first use
        # The latest /speed_zones: its values and where they lie (msg_to_mask_values).
        self._speed_mask: tuple[NDArray[np.int8], float, float, float] | None = None
        self._grid: OccupancyGrid | None = None
        self._path: NDArray[np.float64] | None = None
        self._state: RobotState | None = None
        self._odom_at = -float("inf")  # time.monotonic() of the last /odom
        self._stopped_for: str | None = "no path yet"
        self.goal_reached = False
        self._cmd_pub = self.create_publisher(self._types.Twist, "/cmd_vel", topic_qos("/cmd_vel"))
        self.create_subscription(Path, "/vis_path", self._on_path, topic_qos("/vis_path"))
        self.create_subscription(Odometry, "/odom", self._on_odom, topic_qos("/odom"))
        self.create_subscription(OccupancyGridMsg, "/map", self._on_map, topic_qos("/map"))
        self.create_subscription(OccupancyGridMsg, "/speed_zones", self._on_speed_zones,
                                 topic_qos("/speed_zones"))  # fmt: skip
        rate = self._params.get(FollowerParams).rate_hz
        self._timer = self.create_timer(1.0 / rate, self._step)

    def _on_path(self, msg: Any) -> None:
        try:
            path = msg_to_path(msg)
        except ClearnavError as exc:
            self.get_logger().error(f"refused /vis_path: {exc}")
            path = np.empty((0, 2))
        self._path = path
        self.goal_reached = False
        if self._controller is not None:
            self._controller.reset()

    def _on_odom(self, msg: Any) -> None:
        try:
            x, y, yaw = pose_to_xy_yaw(msg.pose.pose, field="odom.pose.pose")
            v, w = msg_to_twist(msg.twist.twist, field="odom.twist.twist")
        except ClearnavError as exc:
            self.get_logger().error(f"refused /odom: {exc}")
            return
        self._state = RobotState(x_m=x, y_m=y, yaw_rad=yaw, v_mps=v, omega_radps=w)
        self._odom_at = time.monotonic()

    def _on_map(self, msg: Any) -> None:
        try:
            self._grid = msg_to_grid(msg, name="map")
        except ClearnavError as exc:
            self.get_logger().error(f"refused /map: {exc}")
            return
        if self._params.get(ControllerChoice).controller == "regulated":
            self._controller = None

    def _on_speed_zones(self, msg: Any) -> None:
        mask = read_mask(self, msg, "/speed_zones", msg_to_mask_values, "caps")
        if mask is None:
            return
        # Kept as values: the caps follow speed_zones_filter_info as it is when they are used.
        self._speed_mask = mask
        self._limit = None
        self.get_logger().info(f"/speed_zones: {int((mask[0] >= 1).sum())} cells with a value")

    def _mask_zones(self) -> Zones | None:
        """The latest /speed_zones as zones, read through speed_zones_filter_info."""
        if self._speed_mask is None:
            return None
        path = self._params.get(ZoneParams).speed_zones_filter_info
        info = read_filter_info(path) if path else CostmapFilterInfo(type=SPEED_FILTER_PERCENT)
        if info.type == KEEPOUT_FILTER:
            raise ClearnavError(
                f"speed_zones_filter_info {path!r} is a keep-out filter (type 0); /speed_zones "
                "takes a speed mask (type 1 or 2); keep-out masks go to the planner's "
                "/keepout_zones"
            )
        values, resolution, ox, oy = self._speed_mask
        zones = filter_mask_zones(values, info, resolution_m=resolution, origin_x_m=ox,
                                  origin_y_m=oy, name="/speed_zones")  # fmt: skip
        return zones if zones.masks[0].has_speed_caps else None

    def _params_changed(self, names: set[str]) -> None:
        self._controller = None
        self._limit = None
        if "rate_hz" in names:
            self._timer.cancel()
            self._timer = self.create_timer(1.0 / self._params.get(FollowerParams).rate_hz,
                                            self._step)  # fmt: skip

    def controller(self) -> Controller | None:
        """The controller of the current parameters (None while ``regulated`` waits for /map)."""
        if self._controller is None:
            choice = self._params.get(ControllerChoice)
            world: NavigationMap | None = None
            if choice.controller == "regulated":
                if self._grid is None:
                    return None
                world = navigation_map(
                    self._grid, self._params.get(ClearanceParams),
                    robot_radius_m=self._params.get(RobotParams).robot_radius_m,
                )  # fmt: skip
            flags = self._params.get(CONTROLLER_FLAGS[choice.controller])
            own = {f.name: getattr(flags, f.name) for f in dataclasses.fields(flags)}
            if choice.goal_tolerance_m is not None:
                own["goal_tolerance_m"] = choice.goal_tolerance_m
            self._controller = make_controller(choice.controller, world=world, **own)
        return self._controller

    def speed_limit(self) -> ZoneSpeedLimit:
        """The caps of ``zones_file`` and ``/speed_zones`` (ClearnavError if they cannot be read)."""
        if self._limit is None:
            p = self._params.get(ZoneParams)
            zones = None
            if p.zones_file:
                zones = load_zones(p.zones_file, filter_info=p.zones_filter_info or None)
            mask = self._mask_zones()
            if mask is not None:
                zones = mask if zones is None else zones.merged(mask)
            self._limit = ZoneSpeedLimit(zones, DiffDriveLimits().max_speed_mps)
        return self._limit

    def _step(self) -> None:
        if self._path is None or len(self._path) == 0:
            self._stop("empty path" if self._path is not None else "no path yet")
            return
        if self.goal_reached:
            return
        age = time.monotonic() - self._odom_at
        if self._state is None or age > self._params.get(FollowerParams).odom_timeout_s:
            self._stop("no odometry" if self._state is None else f"odometry {age:.2f} s old")
            return
        controller = self.controller()
        if controller is None:
            self._stop("controller 'regulated' waits for /map")
            return
        out = controller.compute(self._state, self._path)
        if out.goal_reached:
            self.goal_reached = True
            self._stop("goal reached")
            self.get_logger().info(
                f"goal reached at ({self._state.x_m:.3f}, {self._state.y_m:.3f}) m"
            )
            return
        try:
            command = self.speed_limit().limit(out.command, self._state.x_m, self._state.y_m)
        except ClearnavError as exc:
            self._stop(f"speed zones: {exc}")
            return
        self._stopped_for = None
        self._cmd_pub.publish(twist_msg(self._types, command.v_mps, command.omega_radps))

    def _stop(self, reason: str) -> None:
        """One zero Twist when the follower stops (not on every step while stopped)."""
        if self._stopped_for is not None:
            self._stopped_for = reason
            return
        self._stopped_for = reason
        self._cmd_pub.publish(twist_msg(self._types, 0.0, 0.0))
        if reason != "goal reached":
            self.get_logger().warn(f"stopped: {reason}")


def main(args: Sequence[str] | None = None) -> None:
    """Console entry point ``clearnav_follower``."""
    run_node(Follower, args)


if __name__ == "__main__":
    main()
