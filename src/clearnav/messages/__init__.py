"""ROS 2 messages from clearnav's objects and back, with no middleware: pure functions.

Every builder takes a :class:`MessageTypes` first, the message classes of one ROS
implementation: :func:`rclpy_types` for live nodes (:mod:`clearnav.ros`),
:func:`rosbags_types` for bags (:mod:`clearnav.record`) and for tests that need
no ROS install. The two serialise to the same CDR bytes, which the tests check.
This package imports neither rclpy nor rosbags until one of those two is called.

Conventions: planar poses (z = 0, rotation about z), metres, radians, m/s, rad/s,
stamps in integer nanoseconds since the epoch. Occupancy data is row-major from
cell (0, 0), row y = 0 first, the ``[y, x]`` arrays of :mod:`clearnav.grid`
flattened. Readers of messages (``msg_to_*``, ``pose_to_xy_yaw``) validate what
they read and raise :class:`~clearnav.errors.MapFormatError` (maps) or
:class:`~clearnav.errors.ParameterError` (poses, twists, paths) naming the field.

>>> types = rosbags_types()
>>> msg = pose_msg(types, 1.0, 2.0, 0.5)
>>> [round(v, 6) for v in pose_to_xy_yaw(msg)]
[1.0, 2.0, 0.5]
"""

from __future__ import annotations

from clearnav.messages._geometry import (
    header_msg,
    joint_state_msg,
    msg_to_twist,
    ns_to_stamp,
    odometry_msg,
    pose_msg,
    pose_stamped_msg,
    pose_to_xy_yaw,
    quaternion_to_yaw,
    stamp_to_ns,
    tf_msg,
    transform_stamped_msg,
    twist_msg,
    yaw_to_quaternion,
)
from clearnav.messages._grid import (
    CLEARANCE_BLOCKED,
    CLEARANCE_NO_FIT,
    DEFAULT_OCCUPIED_THRESHOLD,
    clearance_to_msg,
    grid_to_msg,
    grid_values,
    msg_to_grid,
    msg_to_keepout_zones,
    msg_to_mask_values,
)
from clearnav.messages._path import msg_to_path, path_to_msg, path_yaws
from clearnav.messages._types import MessageTypes, rclpy_types, rosbags_types

__all__ = [
    "CLEARANCE_BLOCKED",
    "CLEARANCE_NO_FIT",
    "DEFAULT_OCCUPIED_THRESHOLD",
    "MessageTypes",
    "clearance_to_msg",
    "grid_to_msg",
    "grid_values",
    "header_msg",
    "joint_state_msg",
    "msg_to_grid",
    "msg_to_keepout_zones",
    "msg_to_mask_values",
    "msg_to_path",
    "msg_to_twist",
    "ns_to_stamp",
    "odometry_msg",
    "path_to_msg",
    "path_yaws",
    "pose_msg",
    "pose_stamped_msg",
    "pose_to_xy_yaw",
    "quaternion_to_yaw",
    "rclpy_types",
    "rosbags_types",
    "stamp_to_ns",
    "tf_msg",
    "transform_stamped_msg",
    "twist_msg",
    "yaw_to_quaternion",
]
