"""Child node for tests/ros/test_harness.py: publishes one latched 40×30 /map, prints ``ready``, spins.

Run by the test inside its private network namespace; ends on SIGTERM (rclpy's signal handler
shuts the context down) or at the time limit the test gives it.
"""

from __future__ import annotations

import array
import sys

import rclpy
from nav_msgs.msg import OccupancyGrid
from rclpy.executors import ExternalShutdownException
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

MAP_QOS = QoSProfile(
    depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)


def main() -> int:
    rclpy.init()
    node = rclpy.create_node("latched_map_pub")
    try:
        msg = OccupancyGrid()
        msg.header.frame_id = "map"
        msg.info.width, msg.info.height, msg.info.resolution = 40, 30, 0.05
        msg.data = array.array("b", bytes(40 * 30))
        node.create_publisher(OccupancyGrid, "/map", MAP_QOS).publish(msg)
        print("ready", flush=True)
        rclpy.spin(node)
    except (ExternalShutdownException, KeyboardInterrupt):
        pass
    except Exception:
        # SIGTERM's handler can shut the context down while spin_once is building its
        # wait set, which then raises RCLError rather than ExternalShutdownException:
        # after a shutdown that is the same clean end.
        if rclpy.ok():
            raise
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
