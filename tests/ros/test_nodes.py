"""The map server and the planner against real rclpy: latched map, paths, GetPlan, bad input, parameters.

One map server, one planner and one probe node are shared by the module's tests (in this process,
on their own rclpy context and executor); the map is the clearance scenario ``corridor`` (two rooms
joined by a 1.2 m corridor, a 0.2 m robot). Every wait is on a message or a future, with a deadline.
"""

from __future__ import annotations

import array
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import pytest
import rclpy
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid as OccupancyGridMsg
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan
from rcl_interfaces.msg import Log
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient

from clearnav.grid.continuous import ClearanceField
from clearnav.grid.navmap import ClearanceParams, navigation_map
from clearnav.maps import load_map
from clearnav.messages import grid_to_msg, msg_to_path, pose_stamped_msg, rclpy_types
from clearnav.planning.escape import escape_cell
from clearnav.planning.params import PenaltyParams
from clearnav.planning.registry import plan
from clearnav.planning.smoothing import SmoothingParams, smooth_path
from clearnav.ros.map_server import MapServer
from clearnav.ros.planner import Planner
from clearnav.ros.qos import topic_qos
from clearnav.ros_interface import PLANNER
from tests.ros.harness import spin_until

MAP = "scenario:corridor"
START = (1.0, 5.2)  # metres, the left room
GOAL = (13.0, 0.8)  # the right room, through the corridor
WAIT_S = 15.0
TYPES = rclpy_types()


@dataclass
class System:
    """The shared nodes and what the probe has received."""

    context: Context
    executor: SingleThreadedExecutor
    map_server: MapServer
    planner: Planner
    probe: Any
    paths: list[Any] = field(default_factory=list)
    logs: list[Any] = field(default_factory=list)
    maps_seen: list[Any] = field(default_factory=list)
    publishers: dict[str, Any] = field(default_factory=dict)

    def spin_until(self, predicate: Callable[[], bool], timeout_s: float = WAIT_S) -> bool:
        return spin_until(None, predicate, timeout_s, executor=self.executor)

    def next_path(self, publish: Callable[[], None]) -> Any:
        """Publish, then the first /vis_path that comes after it."""
        before = len(self.paths)
        publish()
        assert self.spin_until(lambda: len(self.paths) > before), "no /vis_path in time"
        return self.paths[before]

    def goal(self, x: float, y: float, frame: str = "map") -> Any:
        msg = pose_stamped_msg(TYPES, 0.0, 0.0, 0.0, frame_id=frame)
        msg.pose.position.x, msg.pose.position.y = x, y  # NaN too: the builder would refuse it
        return self.next_path(lambda: self.publishers["/goal_pose"].publish(msg))

    def initial_pose(self, x: float, y: float) -> None:
        """Set the planner's start, and take in the path it replans for its goal, if any."""
        msg = PoseWithCovarianceStamped()
        msg.header.frame_id = "map"
        msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
        msg.pose.pose.orientation.w = 1.0
        before = self.planner.plans
        replans = self.planner.goal is not None
        self.publishers["/initialpose"].publish(msg)
        assert self.spin_until(
            lambda: (
                self.planner.start == (x, y)
                and (not replans or self.planner.plans > before)
                and len(self.paths) == self.planner.plans
            )
        ), "the planner did not take the initial pose"

    def errors_since(self, k: int) -> list[str]:
        return [m.msg for m in self.logs[k:] if m.name == PLANNER.name and m.level >= Log.ERROR]

    def warnings_since(self, k: int) -> list[str]:
        return [m.msg for m in self.logs[k:] if m.name == PLANNER.name and m.level == Log.WARN]


def _core_path(start: tuple[float, float], goal: tuple[float, float], **penalty: Any) -> Any:
    grid = load_map(MAP)
    nav = navigation_map(grid, ClearanceParams(), robot_radius_m=0.2)
    result = plan(nav, grid.world_to_cell(*start), grid.world_to_cell(*goal),
                  penalty=PenaltyParams(**penalty))  # fmt: skip
    assert result.found
    return nav, result


@pytest.fixture(scope="module")
def system(private_netns: dict[str, str]) -> Iterator[System]:
    context = Context()
    rclpy.init(context=context)
    executor = SingleThreadedExecutor(context=context)
    nodes: list[Any] = []
    try:
        probe = rclpy.create_node("nodes_probe", context=context)
        nodes.append(probe)
        executor.add_node(probe)
        maps_seen: list[Any] = []
        probe.create_subscription(OccupancyGridMsg, "/map", maps_seen.append, topic_qos("/map"))
        # The map server starts first and publishes once; the planner joins only after the map
        # is out, so only transient-local durability can deliver it.
        map_server = MapServer(
            context=context, parameter_overrides=[Parameter("yaml_filename", value=MAP)]
        )
        nodes.append(map_server)
        executor.add_node(map_server)
        assert spin_until(None, lambda: bool(maps_seen), WAIT_S, executor=executor)
        planner = Planner(context=context)
        nodes.append(planner)
        executor.add_node(planner)
        s = System(context, executor, map_server, planner, probe, maps_seen=maps_seen)
        probe.create_subscription(Path, "/vis_path", s.paths.append, topic_qos("/vis_path"))
        probe.create_subscription(Log, "/rosout", s.logs.append, 100)
        for topic, cls in (
            ("/goal_pose", PoseStamped),
            ("/initialpose", PoseWithCovarianceStamped),
        ):
            s.publishers[topic] = probe.create_publisher(cls, topic, topic_qos(topic))
        assert s.spin_until(
            lambda: (
                all(p.get_subscription_count() > 0 for p in s.publishers.values())
                and probe.count_publishers("/rosout") >= 2
            )
        )
        yield s
    finally:
        executor.shutdown()
        for node in reversed(nodes):
            node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_map_published_before_the_planner_starts_reaches_it(system: System) -> None:
    assert system.spin_until(lambda: system.planner.grid is not None), "planner got no /map"
    grid, core = system.planner.grid, load_map(MAP)
    assert grid is not None
    assert (grid.width, grid.height, grid.resolution_m) == (
        core.width,
        core.height,
        core.resolution_m,
    )
    assert np.array_equal(grid.occupied, core.occupied)
    assert system.maps_seen[0].header.frame_id == "map"


def test_initial_pose_and_goal_give_the_core_planners_path(system: System) -> None:
    system.initial_pose(*START)
    msg = system.goal(*GOAL)
    assert msg.header.frame_id == "map"
    nav, result = _core_path(START, GOAL)
    got = msg_to_path(msg)
    np.testing.assert_array_equal(got, result.path_world_m)
    cells = result.path_cells
    assert nav.passable[cells[:, 1], cells[:, 0]].all(), "a path cell below the clearance floor"
    # Poses face along the path: the first one towards the second point.
    (x0, y0), (x1, y1) = got[0], got[1]
    q = msg.poses[0].pose.orientation
    assert math.isclose(2 * math.atan2(q.z, q.w), math.atan2(y1 - y0, x1 - x0), abs_tol=1e-9)


def test_get_plan_returns_the_same_path(system: System) -> None:
    client = system.probe.create_client(GetPlan, PLANNER.services[0].name)
    assert system.spin_until(client.service_is_ready), "no GetPlan service"
    request = GetPlan.Request()
    request.start = pose_stamped_msg(TYPES, *START, 0.0, frame_id="map")
    request.goal = pose_stamped_msg(TYPES, *GOAL, 0.0, frame_id="map")
    future = client.call_async(request)
    assert system.spin_until(future.done), "GetPlan did not answer"
    _nav, result = _core_path(START, GOAL)
    np.testing.assert_array_equal(msg_to_path(future.result().plan), result.path_world_m)
    # A refused request answers an empty plan.
    request.goal = pose_stamped_msg(TYPES, 100.0, 100.0, 0.0, frame_id="map")
    future = client.call_async(request)
    assert system.spin_until(future.done)
    assert len(future.result().plan.poses) == 0
    system.probe.destroy_client(client)


@pytest.mark.parametrize(
    ("goal", "frame", "reason"),
    [
        ((13.0, 0.8), "odom", "frame 'odom'"),
        ((math.nan, 0.8), "map", "goal_pose.position.x"),
        ((40.0, 0.8), "map", "is outside the 280x120 map"),
        ((7.0, 5.0), "map", "(7.000, 5.000) m: goal cell (140, 100) is"),  # in the wall
    ],
    ids=["other-frame", "nan", "outside", "in-obstacle"],
)
def test_bad_goals_log_an_error_and_clear_the_path(
    system: System, goal: tuple[float, float], frame: str, reason: str
) -> None:
    system.initial_pose(*START)
    k = len(system.logs)
    msg = system.goal(*goal, frame=frame)
    assert len(msg.poses) == 0
    assert system.spin_until(lambda: bool(system.errors_since(k))), "no error log"
    assert reason in system.errors_since(k)[0]
    # The node keeps serving: the next good goal is answered.
    assert len(system.goal(*GOAL).poses) > 0


@pytest.mark.parametrize(
    ("change", "reason"),
    [({"resolution": 0.0}, "info.resolution"), ({"width": 7}, "len(data)")],
    ids=["zero-resolution", "bad-length"],
)
def test_bad_maps_are_refused_and_planning_goes_on(
    system: System, change: dict[str, Any], reason: str
) -> None:
    bad = grid_to_msg(TYPES, load_map(MAP), frame_id="map")
    for key, value in change.items():
        setattr(bad.info, key, value)
    publisher = system.probe.create_publisher(OccupancyGridMsg, "/map", topic_qos("/map"))
    try:
        k = len(system.logs)
        assert system.spin_until(lambda: publisher.get_subscription_count() > 0)
        publisher.publish(bad)
        assert system.spin_until(lambda: bool(system.errors_since(k))), "no error log"
        assert reason in system.errors_since(k)[0]
    finally:
        system.probe.destroy_publisher(publisher)
    system.initial_pose(*START)
    assert len(system.goal(*GOAL).poses) > 0


def test_invalid_parameter_refused_valid_one_changes_the_next_plan(system: System) -> None:
    client = AsyncParameterClient(system.probe, PLANNER.name)
    assert system.spin_until(client.services_are_ready), "no parameter services"

    def set_params(*params: Parameter) -> Any:
        future = client.set_parameters(list(params))
        assert system.spin_until(future.done)
        return future.result().results[0]

    # Out of the declared range: rclpy refuses it from the descriptor the schema gave.
    refused = set_params(Parameter("lambda", value=-1.0))
    assert not refused.successful and "lambda" in refused.reason
    # Rules only the schema knows: its message is the reason.
    refused = set_params(Parameter("heuristic", value="nonsense"))
    assert not refused.successful
    assert "heuristic must be one of" in refused.reason and "'nonsense'" in refused.reason
    refused = set_params(Parameter("max_expansions", value=-3))
    assert not refused.successful and "max_expansions must be >= 1" in refused.reason
    try:
        # λ = 0 and any shortest path: on this map the clearance tie-break alone finds
        # the λ = 8 path (it is among the shortest), so it would not show the change.
        assert set_params(Parameter("tie_break", value="none")).successful
        assert set_params(Parameter("lambda", value=0.0)).successful
        system.initial_pose(*START)
        got = msg_to_path(system.goal(*GOAL))
        _nav, plain = _core_path(START, GOAL, weight=0.0)
        _nav, penalised = _core_path(START, GOAL)
        # The planner's second query to this goal walks its cost-to-go field: a shortest
        # path like the core's, though ties between equally short ones may fall otherwise.
        length = float(np.hypot(*np.diff(got, axis=0).T).sum())
        assert length == pytest.approx(plain.length_m, abs=1e-9)
        np.testing.assert_array_equal(got[[0, -1]], plain.path_world_m[[0, -1]])
        assert got.shape != penalised.path_world_m.shape or not np.array_equal(
            got, penalised.path_world_m
        )
    finally:
        assert set_params(Parameter("lambda", value=8.0)).successful
        assert set_params(Parameter("tie_break", value="clearance")).successful


def test_map_server_refuses_a_missing_file(system: System) -> None:
    k = len(system.logs)
    system.map_server.set_parameters([Parameter("yaml_filename", value="/no/such/map.yaml")])
    assert system.spin_until(
        lambda: any(
            m.name == "clearnav_map_server" and "cannot load" in m.msg for m in system.logs[k:]
        )
    )


def test_occupancy_data_from_bytes_is_kept_as_is() -> None:
    # The builders fill OccupancyGrid.data from bytes (array.array('b')), the fast path.
    msg = grid_to_msg(TYPES, load_map(MAP), frame_id="map")
    assert isinstance(msg.data, array.array) and msg.data.typecode == "b"


def test_smooth_parameter_publishes_the_core_smoothed_path(system: System) -> None:
    client = AsyncParameterClient(system.probe, PLANNER.name)
    assert system.spin_until(client.services_are_ready), "no parameter services"

    def set_smooth(mode: str) -> Any:
        future = client.set_parameters([Parameter("smooth", value=mode)])
        assert system.spin_until(future.done)
        return future.result().results[0]

    refused = set_smooth("spline")
    assert not refused.successful and "smooth must be one of" in refused.reason
    try:
        assert set_smooth("shortcut").successful
        system.initial_pose(*START)
        got = msg_to_path(system.goal(*GOAL))
        nav, result = _core_path(START, GOAL)
        want = smooth_path(result, nav, SmoothingParams(smooth="shortcut"), keep_min_clearance=True)
        np.testing.assert_allclose(got, want.path_world_m, atol=1e-9)
        assert want.corners < len(result.path_world_m) and want.shape.length_m < result.length_m
        assert ClearanceField(nav).keeps(got, want.floor_m)
    finally:
        assert set_smooth("none").successful


def _set_hysteresis(system: System, value: float) -> None:
    client = AsyncParameterClient(system.probe, PLANNER.name)
    assert system.spin_until(client.services_are_ready), "no parameter services"
    future = client.set_parameters([Parameter("replan_hysteresis", value=value)])
    assert system.spin_until(future.done)
    assert all(r.successful for r in future.result().results)


def test_a_new_map_keeps_the_path_unless_it_broke_and_counts_the_flips(system: System) -> None:
    system.initial_pose(*START)
    first = msg_to_path(system.goal(*GOAL))
    keeper = system.planner.keeper
    assert keeper is not None
    replans, replacements = keeper.replans, keeper.replacements
    original = load_map(MAP)
    publisher = system.probe.create_publisher(OccupancyGridMsg, "/map", topic_qos("/map"))
    try:
        assert system.spin_until(lambda: publisher.get_subscription_count() > 0)
        # A box far from the route: the path still holds and a new one is not 5 % cheaper.
        occupied = np.array(original.occupied)
        x, y = original.world_to_cell(0.8, 0.8)
        occupied[y - 1 : y + 1, x - 1 : x + 1] = True
        far = replace(original, occupied=occupied)
        kept = msg_to_path(system.next_path(
            lambda: publisher.publish(grid_to_msg(TYPES, far, frame_id="map"))))  # fmt: skip
        assert system.planner.keeper is keeper  # the same planner, its map updated
        assert keeper.replans == replans + 1 and keeper.replacements == replacements
        np.testing.assert_allclose(kept, first, atol=1e-9)
        # A box on the route, in the right room: the path broke and is replaced.
        on = first[int(len(first) * 0.85)]
        occupied = np.array(far.occupied)
        x, y = original.world_to_cell(*on)
        occupied[y - 2 : y + 2, x - 2 : x + 2] = True
        blocked = replace(original, occupied=occupied)
        got = msg_to_path(system.next_path(
            lambda: publisher.publish(grid_to_msg(TYPES, blocked, frame_id="map"))))  # fmt: skip
        assert keeper.replans == replans + 2 and keeper.replacements == replacements + 1
        nav = navigation_map(blocked, ClearanceParams(), robot_radius_m=0.2)
        cells = np.array([blocked.world_to_cell(px, py) for px, py in got])
        assert nav.passable[cells[:, 1], cells[:, 0]].all(), "a path cell below the floor"
        assert keeper.flips <= keeper.replacements
    finally:
        system.next_path(lambda: publisher.publish(grid_to_msg(TYPES, original, frame_id="map")))
        system.probe.destroy_publisher(publisher)


def test_a_new_map_of_the_same_geometry_repairs_the_planners_goal_field(system: System) -> None:
    _set_hysteresis(system, 0.0)  # every replan publishes the new plan, as this test compares
    try:
        _the_goal_field_is_repaired(system)
    finally:
        _set_hysteresis(system, 0.05)


def _the_goal_field_is_repaired(system: System) -> None:
    system.initial_pose(*START)
    system.goal(*GOAL)
    system.initial_pose(START[0] + 0.1, START[1])  # the second query to the goal: its field
    original = load_map(MAP)
    occupied = np.array(original.occupied)
    # A box in the far corner of the start's room: the cells it shades from the goal
    # are a small part of the map, so the field is repaired, not recomputed.
    x, y = original.world_to_cell(0.8, 0.8)
    occupied[y - 1 : y + 1, x - 1 : x + 1] = True
    changed = replace(original, occupied=occupied)
    publisher = system.probe.create_publisher(OccupancyGridMsg, "/map", topic_qos("/map"))
    try:
        assert system.spin_until(lambda: publisher.get_subscription_count() > 0)
        msg = system.next_path(lambda: publisher.publish(grid_to_msg(TYPES, changed,
                                                                     frame_id="map")))  # fmt: skip
        update = system.planner.last_map_update
        assert update is not None and update.field == "repaired" and update.cells_changed > 4
        got = msg_to_path(msg)
        nav = navigation_map(changed, ClearanceParams(), robot_radius_m=0.2)
        start = (START[0] + 0.1, START[1])
        want = plan(nav, changed.world_to_cell(*start), changed.world_to_cell(*GOAL))
        assert want.found
        assert float(np.hypot(*np.diff(got, axis=0).T).sum()) == pytest.approx(want.length_m)
        cells = np.array([changed.world_to_cell(px, py) for px, py in got])
        assert nav.passable[cells[:, 1], cells[:, 0]].all(), "a path cell below the floor"
        # The original map back: repaired again, and the path is the first one's.
        back = system.next_path(lambda: publisher.publish(grid_to_msg(TYPES, original,
                                                                      frame_id="map")))  # fmt: skip
        assert system.planner.last_map_update is not None
        assert system.planner.last_map_update.field == "repaired"
        _nav, first = _core_path(start, GOAL)
        length = float(np.hypot(*np.diff(msg_to_path(back), axis=0).T).sum())
        assert length == pytest.approx(first.length_m)
    finally:
        system.probe.destroy_publisher(publisher)


def test_a_start_inside_the_floor_escapes_by_default_and_a_goal_only_when_asked(
    system: System,
) -> None:
    client = AsyncParameterClient(system.probe, PLANNER.name)
    assert system.spin_until(client.services_are_ready), "no parameter services"

    def set_params(*params: Parameter) -> None:
        future = client.set_parameters(list(params))
        assert system.spin_until(future.done)
        assert all(r.successful for r in future.result().results)

    near_wall = (0.2, 5.2)  # 0.125 m from the left room's wall, the floor is 0.3 m
    nav, _ = _core_path(START, GOAL)
    want = escape_cell(nav, nav.grid.world_to_cell(*near_wall), 0.5)
    assert want.moved and want.cell == (8, 104)
    assert system.planner.get_parameter("escape_start").value is True  # the node's default
    assert system.planner.get_parameter("escape_goal").value is False
    k = len(system.logs)
    system.initial_pose(*near_wall)
    got = msg_to_path(system.goal(*GOAL))
    assert len(got) > 0
    np.testing.assert_allclose(got[0], nav.grid.cell_to_world(*want.cell))
    moved = system.planner.last_escapes["start"]
    assert moved.cell == want.cell and moved.moved_m == pytest.approx(0.2)
    assert system.spin_until(lambda: bool(system.warnings_since(k))), "no warning of the move"
    assert "start moved 0.20 m from (0.225, 5.225) m" in system.warnings_since(k)[0]
    assert "below the robot's floor of 0.3 m" in system.warnings_since(k)[0]
    # The goal stays where it was asked unless escape_goal is set.
    system.initial_pose(*START)
    k = len(system.logs)
    assert len(system.goal(*near_wall).poses) == 0
    assert system.spin_until(lambda: bool(system.errors_since(k))), "no error log"
    assert "goal cell (4, 104)" in system.errors_since(k)[0]
    try:
        set_params(Parameter("escape_goal", value=True))
        got = msg_to_path(system.goal(*near_wall))
        np.testing.assert_allclose(got[-1], nav.grid.cell_to_world(*want.cell))
        # Nothing within the bound: refused with the reason.
        set_params(Parameter("escape_distance", value=0.1))
        system.initial_pose(*START)
        k = len(system.logs)
        assert len(system.goal(*near_wall).poses) == 0
        assert system.spin_until(lambda: bool(system.errors_since(k))), "no error log"
        assert "no cell within 0.1 m where the robot fits" in system.errors_since(k)[0]
    finally:
        set_params(Parameter("escape_goal", value=False), Parameter("escape_distance", value=0.5))
