"""A bag written from a real closed-loop run, read back by both independent readers."""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

from clearnav.control import make_controller
from clearnav.grid import navigation_map
from clearnav.maps import get_scenario
from clearnav.planning import clearance_astar
from clearnav.record import write_rosbag
from clearnav.robot import RobotState
from clearnav.sim import SimParams, simulate


def test_bag_of_a_simulated_run_matches_the_run(tmp_path: Path) -> None:
    s = get_scenario("doorway")
    nav = navigation_map(s.grid, robot_radius_m=0.2)
    plan = clearance_astar(nav, s.start_cell, s.goal_cell)
    path = plan.path_world_m
    start = RobotState(x_m=path[0, 0], y_m=path[0, 1], yaw_rad=0.0)
    run = simulate(nav, path, make_controller("paper"), start, params=SimParams())
    assert run.outcome.value == "reached"
    trace = run.trace
    bag = write_rosbag(tmp_path / "bag", s.grid, trace)
    n = len(trace)

    # rosbags
    store = get_typestore(Stores.ROS2_HUMBLE)
    k = n // 2
    with Reader(bag) as reader:
        counts = Counter(c.topic for c, _, _ in reader.messages())
        odom_conn = [c for c in reader.connections if c.topic == "/odom"]
        raw = [data for _, _, data in reader.messages(connections=odom_conn)]
        first = store.deserialize_cdr(raw[k], "nav_msgs/msg/Odometry")
        assert math.isclose(first.pose.pose.position.x, trace.x_m[k], abs_tol=1e-9)
        assert counts == {"/map": 1, "/vis_path": 1, "/tf_static": 1, "/odom": n, "/tf": n,
                          "/cmd_vel": n, "/joint_states": n}  # fmt: skip
        types = {c.topic: c.msgtype for c in reader.connections}
        assert types["/odom"] == "nav_msgs/msg/Odometry"
        assert types["/map"] == "nav_msgs/msg/OccupancyGrid"

    # mcap + mcap_ros2, an independent decoder
    with open(next(bag.glob("*.mcap")), "rb") as f:
        odoms = [
            (msg.log_time, ros)
            for _, _, msg, ros in make_reader(
                f, decoder_factories=[DecoderFactory()]
            ).iter_decoded_messages(topics=["/odom"])
        ]
    assert len(odoms) == n
    stamp_ns, odom = odoms[k]
    assert stamp_ns == round(trace.t_s[k] * 1e9)
    pose = odom.pose.pose
    assert math.isclose(pose.position.x, trace.x_m[k], abs_tol=1e-9)
    assert math.isclose(pose.position.y, trace.y_m[k], abs_tol=1e-9)
    yaw = 2.0 * math.atan2(pose.orientation.z, pose.orientation.w)
    assert math.isclose(math.remainder(yaw - trace.yaw_rad[k], math.tau), 0.0, abs_tol=1e-9)
    assert math.isclose(odom.twist.twist.linear.x, trace.v_mps[k], abs_tol=1e-9)
