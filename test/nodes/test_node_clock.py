"""A node's ``now_ns``: the system clock in real time (read directly), the ROS clock with sim time.

Real time reads ``time.time_ns()`` instead of rclpy's ``get_clock().now()``, which costs
about 100 us with cold caches on the loop's critical path; both read CLOCK_REALTIME, so
the two must agree. With ``use_sim_time`` (set at start, or mid-run by ``set_parameters``
as the parameter service sets it) it must follow rclpy's clock, which then runs on /clock
(0 until one comes).
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager

import pytest
import rclpy
from rclpy.parameter import Parameter

pytestmark = pytest.mark.graph  # a node in this process: on the test's own domain


@contextmanager
def _plant(*params: str) -> Iterator:
    """A PlantNode in this process with ``params`` (name:=value), destroyed after."""
    from afti_fcs.nodes.plant_node import PlantNode

    base = ["flight_condition:=0.9M", "maneuver:=g_command", "use_failure_injector:=false", *params]
    rclpy.init(args=["--ros-args", *[arg for p in base for arg in ("-p", p)]])
    node = None
    try:
        node = PlantNode()
        yield node
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


def test_real_time_reads_the_system_clock_as_rclpy_does(ros_environ):
    with _plant("mode:=realtime", "use_sim_time:=false") as node:
        before = time.time_ns()
        rclpys = node.get_clock().now().nanoseconds
        clock = node.get_clock
        node.get_clock = lambda: pytest.fail("now_ns asked rclpy's clock")
        ours = node.now_ns()
        node.get_clock = clock
        after = time.time_ns()
        assert before <= rclpys <= ours <= after
        assert after - before < 50_000_000  # read together: within a scheduling hiccup


def test_with_sim_time_it_is_the_ros_clock_even_when_set_mid_run(ros_environ):
    with _plant("mode:=realtime", "use_sim_time:=false") as node:
        assert node.now_ns() > 1_700_000_000 * 10**9  # the system clock: after 2023
        node.set_parameters([Parameter("use_sim_time", value=True)])
        assert node.now_ns() == node.get_clock().now().nanoseconds == 0  # sim time, no /clock yet
        node.set_parameters([Parameter("use_sim_time", value=False)])
        assert node.now_ns() > 1_700_000_000 * 10**9


def test_real_time_on_sim_time_from_the_start_is_the_ros_clock(ros_environ):
    with _plant("mode:=realtime", "use_sim_time:=true") as node:
        assert node.now_ns() == node.get_clock().now().nanoseconds == 0
