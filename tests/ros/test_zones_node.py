"""The planner's zones against real rclpy: the ``zones_file`` parameter and ``/keepout_zones``.

One map server (the clearance scenario ``corridor``), one planner started with a zone file and
one probe node, on their own rclpy context and executor. Every wait has a deadline.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import rclpy
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.msg import Path as PathMsg
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter

from clearnav.grid import KeepoutZone, OccupancyGrid, Zones, path_enters_keepout
from clearnav.maps import load_map
from clearnav.messages import grid_to_msg, msg_to_path, pose_stamped_msg, rclpy_types
from clearnav.ros.map_server import MapServer
from clearnav.ros.planner import Planner
from clearnav.ros.qos import topic_qos
from tests.ros.harness import spin_until

MAP = "scenario:corridor"
START = (1.0, 5.2)
GOAL = (13.0, 0.8)
WAIT_S = 15.0
TYPES = rclpy_types()
# Across the straight line from the start to the corridor's mouth, in the left room.
DOCK = [[1.5, 3.5], [3.2, 3.5], [3.2, 4.8], [1.5, 4.8]]
LAYER = f"keepout:\n  - name: dock\n    polygon: {DOCK}\n"


@pytest.fixture(scope="module")
def nodes(private_netns: dict[str, str], tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    zone_file = tmp_path_factory.mktemp("zones") / "zones.yaml"
    zone_file.write_text(LAYER)
    context = Context()
    rclpy.init(context=context)
    executor = SingleThreadedExecutor(context=context)
    made: list[Any] = []
    try:
        probe = rclpy.create_node("zones_probe", context=context)
        made.append(probe)
        executor.add_node(probe)
        server = MapServer(context=context,
                           parameter_overrides=[Parameter("yaml_filename", value=MAP)])  # fmt: skip
        made.append(server)
        executor.add_node(server)
        planner = Planner(context=context, parameter_overrides=[
            Parameter("zones_file", value=str(zone_file))])  # fmt: skip
        made.append(planner)
        executor.add_node(planner)
        paths: list[Any] = []
        probe.create_subscription(PathMsg, "/vis_path", paths.append, topic_qos("/vis_path"))
        pubs = {
            "/goal_pose": probe.create_publisher(PoseStamped, "/goal_pose", topic_qos("/goal_pose")),
            "/initialpose": probe.create_publisher(PoseWithCovarianceStamped, "/initialpose",
                                                   topic_qos("/initialpose")),
            "/keepout_zones": probe.create_publisher(OccupancyGridMsg, "/keepout_zones",
                                                     topic_qos("/keepout_zones")),
        }  # fmt: skip
        assert spin_until(None, lambda: planner.grid is not None
                          and all(p.get_subscription_count() > 0 for p in pubs.values()),
                          WAIT_S, executor=executor)  # fmt: skip
        yield executor, planner, pubs, paths, zone_file
    finally:
        executor.shutdown()
        for node in reversed(made):
            node.destroy_node()
        rclpy.try_shutdown(context=context)


def _wait_path(executor: Any, paths: list[Any], before: int) -> Any:
    assert spin_until(None, lambda: len(paths) > before, WAIT_S, executor=executor), "no path"
    return paths[-1]


def _mask(grid: OccupancyGrid, x0_m: float, x1_m: float, y1_m: float = 1e9) -> Any:
    """A keep-out mask of the map's geometry: value 100 between x0 and x1, below y1."""
    occ = np.zeros(grid.shape, dtype=bool)
    xs = grid.origin_x_m + (np.arange(grid.width) + 0.5) * grid.resolution_m
    ys = grid.origin_y_m + (np.arange(grid.height) + 0.5) * grid.resolution_m
    occ[np.ix_(ys < y1_m, (xs > x0_m) & (xs < x1_m))] = True
    msg = grid_to_msg(TYPES, OccupancyGrid(occ, resolution_m=grid.resolution_m), frame_id="map")
    return msg


def test_the_zone_file_and_the_keepout_topic_are_planned_around(nodes: Any) -> None:
    executor, planner, pubs, paths, zone_file = nodes
    pose = PoseWithCovarianceStamped()
    pose.header.frame_id = "map"
    pose.pose.pose.position.x, pose.pose.pose.position.y = START
    pose.pose.pose.orientation.w = 1.0
    pubs["/initialpose"].publish(pose)
    assert spin_until(None, lambda: planner.start == START, WAIT_S, executor=executor)
    before = len(paths)
    pubs["/goal_pose"].publish(pose_stamped_msg(TYPES, *GOAL, 0.0, frame_id="map"))
    got = msg_to_path(_wait_path(executor, paths, before))
    dock = Zones(keepout=(KeepoutZone(DOCK),))
    assert len(got) > 10 and not path_enters_keepout(dock, got)
    assert planner.navigation_map().keepout.any()
    # The straight way through the dock would have been shorter: the zone made the detour.
    assert planner.zones is not None and planner.zones.keepout[0].name == "dock"

    # A keep-out mask across the corridor: no way through, the path is cleared.
    grid = load_map(MAP)
    before = len(paths)
    pubs["/keepout_zones"].publish(_mask(grid, 6.0, 6.5))
    assert len(_wait_path(executor, paths, before).poses) == 0
    assert planner.zones is not None and len(planner.zones.masks) == 1
    # A mask across the lower half of the far room: a path again, round its top.
    before = len(paths)
    pubs["/keepout_zones"].publish(_mask(grid, 11.6, 11.9, 2.0))
    got = msg_to_path(_wait_path(executor, paths, before))
    assert len(got) > 10
    assert not np.any((got[:, 0] > 11.6 - 0.3) & (got[:, 0] < 11.9 + 0.3) & (got[:, 1] < 2.0))
    # An empty mask clears the topic's zones; the file's stay.
    before = len(paths)
    pubs["/keepout_zones"].publish(_mask(grid, -1.0, -0.5))
    got = msg_to_path(_wait_path(executor, paths, before))
    assert planner.zones is not None and not planner.zones.masks and len(got) > 10
    assert Path(zone_file).exists()


@dataclass
class FollowerRig:
    """A follower (pure pursuit) driven by hand along y = 1 m, and what it commands."""

    follower: Any
    executor: SingleThreadedExecutor
    probe: Any
    odom_pub: Any
    cmds: list[Any]

    def speed_at(self, x: float, want: Callable[[float], bool]) -> bool:
        """Send the robot's pose at (x, 1); whether the last command's speed is as wanted."""
        from clearnav.messages import odometry_msg

        self.odom_pub.publish(odometry_msg(TYPES, x, 1.0, 0.0, 0.0, 0.0))
        return bool(self.cmds) and bool(want(self.cmds[-1].linear.x))

    def spin_until(self, predicate: Callable[[], bool]) -> bool:
        return spin_until(None, predicate, WAIT_S, executor=self.executor)


@contextmanager
def follower_rig(name: str, *params: Parameter, topics: tuple[str, ...] = ()) -> Iterator[
    tuple[FollowerRig, dict[str, Any]]
]:  # fmt: skip
    """A follower with ``params``, a probe publishing its path (0.5..5.5 m along y = 1 m),
    its odometry and the mask ``topics``; everything ends with the block."""
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry as OdometryMsg

    from clearnav.messages import path_to_msg
    from clearnav.ros.follower import Follower

    context = Context()
    rclpy.init(context=context)
    executor = SingleThreadedExecutor(context=context)
    made: list[Any] = []
    try:
        probe = rclpy.create_node(name, context=context)
        follower = Follower(context=context, parameter_overrides=[
            Parameter("controller", value="pure-pursuit"), *params])  # fmt: skip
        made += [probe, follower]
        for node in made:
            executor.add_node(node)
        cmds: list[Any] = []
        probe.create_subscription(Twist, "/cmd_vel", cmds.append, 100)
        path_pub = probe.create_publisher(PathMsg, "/vis_path", topic_qos("/vis_path"))
        odom_pub = probe.create_publisher(OdometryMsg, "/odom", 10)
        pubs = {t: probe.create_publisher(OccupancyGridMsg, t, topic_qos(t)) for t in topics}
        rig = FollowerRig(follower, executor, probe, odom_pub, cmds)
        assert rig.spin_until(lambda: all(p.get_subscription_count() > 0
                                          for p in (path_pub, odom_pub, *pubs.values())))  # fmt: skip
        path = np.column_stack((np.linspace(0.5, 5.5, 51), np.full(51, 1.0)))
        path_pub.publish(path_to_msg(TYPES, path, frame_id="map"))
        yield rig, pubs
    finally:
        executor.shutdown()
        for node in reversed(made):
            node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_the_follower_keeps_the_speed_zones_cap(
    private_netns: dict[str, str], tmp_path: Path
) -> None:
    layer = tmp_path / "slow.yaml"
    layer.write_text("speed:\n  - name: slow\n    polygon: [[0, 0], [2, 0], [2, 2], [0, 2]]\n"
                     "    max_speed_m_s: 0.1\n")  # fmt: skip
    with follower_rig("zones_follower_probe", Parameter("zones_file", value=str(layer))) as (
        rig, _
    ):  # fmt: skip
        assert rig.spin_until(lambda: rig.speed_at(0.5, lambda v: v > 0.0))
        inside = rig.cmds[-1].linear.x
        assert 0.0 < inside <= 0.1 + 1e-9  # pure pursuit's 0.5 m/s, capped
        assert rig.spin_until(lambda: rig.speed_at(3.0, lambda v: v > 0.2))


def test_the_follower_takes_a_speed_mask_on_speed_zones(
    private_netns: dict[str, str], tmp_path: Path
) -> None:
    # A 6 x 2 m mask at 0.1 m: value 20 (20 % of the 1 m/s top speed) over x < 2 m, 0
    # (no cap) beyond. As a type 2 mask with multiplier 0.005 the same value is 0.1 m/s.
    values = np.zeros((20, 60), dtype=np.int8)
    values[:, :20] = 20
    mask = grid_to_msg(TYPES, OccupancyGrid(np.zeros((20, 60), dtype=bool), resolution_m=0.1),
                       frame_id="map")  # fmt: skip
    mask.data = TYPES.int8_array(values.reshape(-1))
    absolute = tmp_path / "speed_info.yaml"
    absolute.write_text("costmap_filter_info_server:\n  ros__parameters:\n    type: 2\n"
                        "    base: 0.0\n    multiplier: 0.005\n")  # fmt: skip
    with follower_rig("speed_mask_probe", topics=("/speed_zones",)) as (rig, pubs):
        # No mask yet: pure pursuit's own 0.5 m/s.
        assert rig.spin_until(lambda: rig.speed_at(0.5, lambda v: v > 0.3))
        pubs["/speed_zones"].publish(mask)
        assert rig.spin_until(lambda: rig.speed_at(0.5, lambda v: 0.0 < v <= 0.2 + 1e-9)), (
            "the /speed_zones cap of 20 % was not kept")  # fmt: skip
        assert rig.spin_until(lambda: rig.speed_at(3.0, lambda v: v > 0.3)), (
            "the robot stayed slow outside the mask")  # fmt: skip
        # Read through a type 2 filter info, the value 20 is 0.1 m/s (x 0.005 m/s).
        rig.follower.set_parameters([Parameter("speed_zones_filter_info", value=str(absolute))])
        assert rig.spin_until(lambda: rig.speed_at(0.5, lambda v: 0.0 < v <= 0.1 + 1e-9)), (
            "speed_zones_filter_info was not used")  # fmt: skip
        # A malformed mask is refused and the previous caps stay.
        bad = grid_to_msg(TYPES, OccupancyGrid(np.zeros((2, 2), dtype=bool), resolution_m=0.1),
                          frame_id="map")  # fmt: skip
        bad.data = TYPES.int8_array(np.array([5, 5, 5], dtype=np.int8))
        pubs["/speed_zones"].publish(bad)
        rig.follower.set_parameters([Parameter("speed_zones_filter_info", value="")])
        assert rig.spin_until(lambda: rig.speed_at(0.5, lambda v: 0.15 < v <= 0.2 + 1e-9)), (
            "the refused mask replaced the caps")  # fmt: skip
