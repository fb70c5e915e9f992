"""Recorders of simulated runs. The only subpackage that imports rosbags.

:func:`write_rosbag` writes a run as a ROS 2 bag (rosbag2, MCAP storage) that
``ros2 bag play`` replays into RViz2 and Foxglove opens directly. Install the
``ros`` extra: ``pip install 'clearnav[ros]'``.
"""

from clearnav.record.rosbag import JOINT_NAMES, ROSBAG2_VERSION, TOPICS, write_rosbag

__all__ = ["JOINT_NAMES", "ROSBAG2_VERSION", "TOPICS", "write_rosbag"]
