"""What every clearnav node shares: the message classes, the clock in nanoseconds, the spin loop."""

from __future__ import annotations

import functools
import math
import signal
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, TypeVar

import rclpy
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from clearnav.errors import ClearnavError
from clearnav.messages import MessageTypes, rclpy_types
from clearnav.ros_interface import MAP_FRAME

T = TypeVar("T")

__all__ = ["message_types", "now_ns", "ros_session", "run_node", "spin_until_stopped"]


@functools.cache
def message_types() -> MessageTypes:
    """rclpy's message classes, imported once per process."""
    return rclpy_types()


def read_mask(node: Node, msg: Any, topic: str, read: Callable[[Any], T], kept: str) -> T | None:
    """A mask message in the ``map`` frame as ``read`` reads it; None with the refusal logged.

    A mask in another frame, or one ``read`` refuses (a ClearnavError), is logged as
    ``refused TOPIC: reason (the previous KEPT stay)``.
    """
    frame = getattr(getattr(msg, "header", None), "frame_id", MAP_FRAME) or MAP_FRAME
    try:
        if frame != MAP_FRAME:
            raise ClearnavError(f"the mask is in frame {frame!r}, not {MAP_FRAME!r}")
        return read(msg)
    except ClearnavError as exc:
        node.get_logger().error(f"refused {topic}: {exc} (the previous {kept} stay)")
        return None


def now_ns(node: Node) -> int:
    """The node's clock now, nanoseconds (system time unless use_sim_time)."""
    return int(node.get_clock().now().nanoseconds)


@contextmanager
def ros_session(args: Sequence[str] | None = None) -> Iterator[list[bool]]:
    """rclpy started with clearnav's own SIGINT/SIGTERM handling; yields the stop flag.

    rclpy's handlers shut the context down from inside the signal, so the spin loop
    can meet an invalid context half-way (an RCLError traceback). Here a signal only
    sets the flag; the loop ends at its next turn and everything shuts down in order.
    """
    stop = [False]

    def request_stop(_signum: int, _frame: Any) -> None:
        stop[0] = True

    previous = {s: signal.signal(s, request_stop) for s in (signal.SIGINT, signal.SIGTERM)}
    rclpy.init(args=None if args is None else list(args),
               signal_handler_options=SignalHandlerOptions.NO)  # fmt: skip
    try:
        yield stop
    finally:
        rclpy.try_shutdown()
        for s, handler in previous.items():
            signal.signal(s, handler)


def spin_until_stopped(
    executor: Executor, stop: list[bool], max_time_s: float | None = None
) -> None:
    """Spin in 0.1 s turns until the stop flag, the time limit or an external shutdown."""
    deadline = math.inf if max_time_s is None else time.monotonic() + max_time_s
    try:
        while not stop[0] and rclpy.ok() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass


def run_node(factory: Callable[[], Node], args: Sequence[str] | None = None) -> None:
    """Spin one node until Ctrl-C or SIGTERM and shut down without a traceback.

    The console entry point of each node module (``clearnav_planner = clearnav.ros.planner:main``).
    """
    with ros_session(args) as stop:
        node = factory()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        try:
            spin_until_stopped(executor, stop)
        finally:
            executor.shutdown()
            node.destroy_node()
