"""The ROS 2 interface of clearnav's nodes as plain data: no rclpy needed to read it.

Node names, topics, message types, QoS, frames, the planning service and each
node's parameters are written once here. :mod:`clearnav.ros` builds its
publishers, subscriptions and parameter declarations from these tables, and the
launch file, the RViz config and ``config/params.yaml`` of the ament package are
checked against (or generated from) them in the main virtualenv, where rclpy is
absent.

The system is the paper's (``vis_astar``: map server, planner, path follower,
odometry simulator, joint states), with the clearance map added:

================  ==========================  ===============================  =========
topic             type                        QoS                              frame
================  ==========================  ===============================  =========
``/map``          nav_msgs/OccupancyGrid      reliable, transient-local, 1     map
``/initialpose``  PoseWithCovarianceStamped   reliable, volatile, 10           map
``/goal_pose``    geometry_msgs/PoseStamped   reliable, volatile, 10           map
``/vis_path``     nav_msgs/Path               reliable, volatile, 10           map
``/clearance_map``  nav_msgs/OccupancyGrid    reliable, transient-local, 1     map
``/odom``         nav_msgs/Odometry           reliable, volatile, 10           odom
``/cmd_vel``      geometry_msgs/Twist         reliable, volatile, 10           (body)
``/tf``           tf2_msgs/TFMessage          reliable, volatile, 100          odom→base_footprint
``/tf_static``    tf2_msgs/TFMessage          reliable, transient-local, 1     map→odom
``/joint_states`` sensor_msgs/JointState      reliable, volatile, 10           —
================  ==========================  ===============================  =========

The map→odom transform is the identity (a simulator has no drift), so a pose on
``/odom`` is also a pose in ``map``; the planner and the follower rely on that.

The planner's ``nav_msgs/srv/GetPlan`` service is ``/clearnav_planner/make_plan``:
Nav2 defines no standard name and the paper has none; ``make_plan`` under the
node's name is what ROS 1's move_base and navfn called the same service.

Parameters that the schema leaves unset (None: "automatic", "no limit") have a
ROS value meaning "not set", because ROS parameters have no null: ``""`` for
strings, NaN for floats, 0 for integers whose range excludes 0
(:data:`NOT_SET`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Literal

from clearnav.control.registry import CONTROLLER_FLAGS, ControllerChoice
from clearnav.grid.navmap import ClearanceParams
from clearnav.params import ParamSpec, check, param, specs
from clearnav.planning.escape import EscapeParams
from clearnav.planning.params import PenaltyParams, SearchParams
from clearnav.planning.replan import ReplanParams
from clearnav.planning.smoothing import SmoothingParams
from clearnav.robot.params import DiffDriveLimits, RobotParams
from clearnav.sim.run import SimParams

__all__ = [
    "BASE_FRAME",
    "FOLLOWER",
    "JOINT_NAMES",
    "JOINT_STATES",
    "MAP_FRAME",
    "MAP_SERVER",
    "NODES",
    "NOT_SET",
    "ODOMETRY",
    "ODOM_FRAME",
    "PLANNER",
    "TOPICS",
    "Endpoint",
    "FollowerParams",
    "JointStateParams",
    "MapServerParams",
    "NodeInterface",
    "OdometryParams",
    "ParamGroup",
    "QosSpec",
    "ServiceSpec",
    "ZoneParams",
    "node_parameter_specs",
]

MAP_FRAME = "map"
ODOM_FRAME = "odom"
BASE_FRAME = "base_footprint"

#: The two wheel joints of the bundled URDF, left then right (TurtleBot3's names); the
#: joint-state node and the bag writer both publish them.
JOINT_NAMES: tuple[str, str] = ("wheel_left_joint", "wheel_right_joint")

NOT_SET: Mapping[str, Any] = MappingProxyType({"str": "", "float": math.nan, "int": 0})
"""The ROS value of a parameter the schema leaves unset (None), by kind."""


@dataclass(frozen=True)
class QosSpec:
    """A QoS profile as plain data (history is always keep-last)."""

    reliability: Literal["reliable", "best_effort"]
    durability: Literal["volatile", "transient_local"]
    depth: int


#: Latched: a late subscriber still gets the last message (nav2_map_server's /map).
MAP_QOS = QosSpec("reliable", "transient_local", 1)
#: tf2's dynamic broadcaster.
TF_QOS = QosSpec("reliable", "volatile", 100)
#: tf2's static broadcaster.
TF_STATIC_QOS = QosSpec("reliable", "transient_local", 1)
#: rclpy's default (a plain depth of 10).
DEFAULT_QOS = QosSpec("reliable", "volatile", 10)


@dataclass(frozen=True)
class Endpoint:
    """One topic as a node uses it: name, ``pkg/msg/Type``, QoS and the frame of its header."""

    topic: str
    msg_type: str
    qos: QosSpec
    frame: str | None = None


TOPICS: Mapping[str, Endpoint] = MappingProxyType(
    {
        e.topic: e
        for e in (
            Endpoint("/map", "nav_msgs/msg/OccupancyGrid", MAP_QOS, MAP_FRAME),
            Endpoint(
                "/initialpose",
                "geometry_msgs/msg/PoseWithCovarianceStamped",
                DEFAULT_QOS,
                MAP_FRAME,
            ),
            Endpoint("/goal_pose", "geometry_msgs/msg/PoseStamped", DEFAULT_QOS, MAP_FRAME),
            Endpoint("/vis_path", "nav_msgs/msg/Path", DEFAULT_QOS, MAP_FRAME),
            Endpoint("/clearance_map", "nav_msgs/msg/OccupancyGrid", MAP_QOS, MAP_FRAME),
            # A keep-out mask as Nav2's KeepoutFilter reads one: value 100 = keep-out.
            Endpoint("/keepout_zones", "nav_msgs/msg/OccupancyGrid", MAP_QOS, MAP_FRAME),
            # A speed mask as Nav2's SpeedFilter reads one (the follower's caps).
            Endpoint("/speed_zones", "nav_msgs/msg/OccupancyGrid", MAP_QOS, MAP_FRAME),
            Endpoint("/odom", "nav_msgs/msg/Odometry", DEFAULT_QOS, ODOM_FRAME),
            Endpoint("/cmd_vel", "geometry_msgs/msg/Twist", DEFAULT_QOS),
            Endpoint("/tf", "tf2_msgs/msg/TFMessage", TF_QOS),
            Endpoint("/tf_static", "tf2_msgs/msg/TFMessage", TF_STATIC_QOS),
            Endpoint("/joint_states", "sensor_msgs/msg/JointState", DEFAULT_QOS),
        )
    }
)
"""Every topic of the system by name."""


@dataclass(frozen=True)
class ServiceSpec:
    """A service a node offers: its fully qualified name and ``pkg/srv/Type``."""

    name: str
    srv_type: str


@dataclass(frozen=True)
class ParamGroup:
    """Parameters of a node taken from one schema class (all its fields, or those named).

    ``defaults`` gives a node its own default for some of them, ``(public name,
    value)`` pairs, where a robot needs another than the command line (the planner
    escapes its start by default: a robot that drifted into its inflation must
    still be able to leave). The value is checked by the field's rule; the
    declaration, ``config/params.yaml`` and the schema objects built from the
    parameters all take it.

    >>> g = ParamGroup(EscapeParams, defaults=(("escape_start", True),))
    >>> [(s.public, s.default) for s in g.specs()][:2]
    [('escape_start', True), ('escape_goal', False)]
    """

    schema: type[Any]
    only: tuple[str, ...] | None = None
    defaults: tuple[tuple[str, Any], ...] = ()

    def __post_init__(self) -> None:
        names = {s.public for s in specs(self.schema)}
        for name, _value in self.defaults:
            if name not in names or (self.only is not None and name not in self.only):
                raise ValueError(f"{self.schema.__name__} has no parameter {name!r} to default")

    def specs(self) -> tuple[ParamSpec, ...]:
        """The leaf parameters of the group, by public name, in field order (node defaults in)."""
        mine = dict(self.defaults)
        return tuple(
            dataclasses.replace(s, default=s.validate(mine[s.public])) if s.public in mine else s
            for s in specs(self.schema)
            if self.only is None or s.public in self.only
        )


@dataclass(frozen=True, kw_only=True)
class MapServerParams:
    """The map server's parameters (nav2_map_server's name for the file)."""

    yaml_filename: str = param(
        "", help="the map to publish: a map_server YAML, or any map clearnav loads (scenario:NAME)"
    )

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, kw_only=True)
class ZoneParams:
    """Zones from a file: the planner's keep-out (``/keepout_zones`` adds a mask), the follower's caps
    (``/speed_zones`` adds a mask)."""

    zones_file: str = param(
        "", help="keep-out and speed zones in the map frame: a YAML zone layer, GeoJSON or a "
        "Nav2 costmap-filter mask YAML (clearnav.maps.load_zones); empty for none",
    )  # fmt: skip
    zones_filter_info: str = param(
        "", help="the CostmapFilterInfo of a mask zones_file (a costmap_filter_info_server "
        "parameter file); empty: a keep-out mask",
    )  # fmt: skip
    speed_zones_filter_info: str = param(
        "", help="the CostmapFilterInfo of the follower's /speed_zones mask (a "
        "costmap_filter_info_server parameter file, type 1 or 2); empty: type 1, the mask "
        "value is the cap in percent of the top speed",
    )  # fmt: skip

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, kw_only=True)
class FollowerParams:
    """When the path follower stops for want of odometry, and how often it commands."""

    odom_timeout_s: float = param(
        0.5, unit="s", gt=0.0, le=60.0, help="stop when the last /odom is older than this"
    )
    rate_hz: float = param(20.0, unit="Hz", gt=0.0, le=1000.0,
                           help="control rate (the paper's 20 Hz)")  # fmt: skip

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, kw_only=True)
class OdometryParams:
    """The odometry simulator's rate, command timeout and initial pose (map = odom frame)."""

    rate_hz: float = param(
        20.0, unit="Hz", gt=0.0, le=1000.0, help="integration and /odom rate (the paper's 20 Hz)"
    )
    cmd_timeout_s: float = param(
        0.5, unit="s", gt=0.0, le=60.0,
        help="a /cmd_vel older than this counts as zero (as diff_drive_controller's timeout)",
    )  # fmt: skip
    initial_x_m: float = param(0.0, unit="m", public="initial_x", help="initial x")
    initial_y_m: float = param(0.0, unit="m", public="initial_y", help="initial y")
    initial_yaw_rad: float = param(0.0, unit="rad", public="initial_yaw", help="initial heading")

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, kw_only=True)
class JointStateParams:
    """The wheel geometry the joint angles are integrated with (the bag writer's defaults)."""

    wheel_radius_m: float = param(0.033, unit="m", gt=0.0, le=10.0, help="wheel radius")
    wheel_separation_m: float = param(
        0.16, unit="m", gt=0.0, le=100.0, help="distance between the wheels' contact points"
    )

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True)
class NodeInterface:
    """What one node is called, what it publishes, subscribes, serves and declares."""

    name: str
    publishes: tuple[str, ...]
    subscribes: tuple[str, ...]
    services: tuple[ServiceSpec, ...]
    parameters: tuple[ParamGroup, ...]


_ROBOT_RADIUS = ParamGroup(RobotParams, ("robot_radius",))

MAP_SERVER = NodeInterface("clearnav_map_server", ("/map",), (), (), (ParamGroup(MapServerParams),))
PLANNER = NodeInterface(
    "clearnav_planner",
    ("/vis_path", "/clearance_map"),
    ("/map", "/initialpose", "/goal_pose", "/odom", "/keepout_zones"),
    (ServiceSpec("/clearnav_planner/make_plan", "nav_msgs/srv/GetPlan"),),
    (
        ParamGroup(SearchParams),
        ParamGroup(PenaltyParams),
        ParamGroup(SmoothingParams),
        ParamGroup(ClearanceParams),
        _ROBOT_RADIUS,
        # A robot that drifted into its inflation must still be able to leave: the node
        # escapes its start by default, its goal only when asked (as the command line).
        ParamGroup(EscapeParams, defaults=(("escape_start", True),)),
        ParamGroup(ReplanParams),
        ParamGroup(ZoneParams, ("zones_file", "zones_filter_info")),
    ),
)
FOLLOWER = NodeInterface(
    "clearnav_follower",
    ("/cmd_vel",),
    ("/vis_path", "/odom", "/map", "/speed_zones"),
    (),
    (
        ParamGroup(ControllerChoice),
        *(ParamGroup(schema) for schema in CONTROLLER_FLAGS.values()),
        ParamGroup(FollowerParams),
        ParamGroup(ClearanceParams),
        _ROBOT_RADIUS,
        ParamGroup(ZoneParams),
    ),
)
ODOMETRY = NodeInterface(
    "clearnav_odometry",
    ("/odom", "/tf", "/tf_static"),
    ("/cmd_vel", "/map", "/initialpose"),
    (),
    (
        ParamGroup(OdometryParams),
        _ROBOT_RADIUS,
        ParamGroup(DiffDriveLimits),
        ParamGroup(ClearanceParams, ("unknown",)),
        ParamGroup(SimParams, ("footprint", "rim_points")),
    ),
)
JOINT_STATES = NodeInterface(
    "clearnav_joint_states", ("/joint_states",), ("/odom",), (), (ParamGroup(JointStateParams),)
)

NODES: Mapping[str, NodeInterface] = MappingProxyType(
    {n.name: n for n in (MAP_SERVER, PLANNER, FOLLOWER, ODOMETRY, JOINT_STATES)}
)
"""The five nodes by name, in bring-up order."""


def node_parameter_specs(node: NodeInterface) -> dict[str, ParamSpec]:
    """Every parameter a node declares, by its ROS name (the schema's public name).

    Parameters
    ----------
    node : NodeInterface
        One of :data:`NODES`.

    Returns
    -------
    dict of str to ParamSpec
        In declaration order. A default of None is declared as :data:`NOT_SET`
        of its kind.

    Raises
    ------
    ValueError
        Two groups of the node declare the same name.

    Examples
    --------
    >>> node_parameter_specs(JOINT_STATES)["wheel_radius_m"].default
    0.033
    """
    out: dict[str, ParamSpec] = {}
    for group in node.parameters:
        for spec in group.specs():
            if spec.public in out:
                raise ValueError(f"{node.name} declares parameter {spec.public!r} twice")
            out[spec.public] = spec
    return out
