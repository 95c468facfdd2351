"""What every afti_fcs node shares: run mode, executor, events, diagnostics, shutdown.

Each node subclasses :class:`AftiNode`, declares its own parameters with
:func:`afti_fcs.nodes.parameters.declare` and builds its core objects; this
base adds the parameters every node has (``mode``, ``executor``), the
/afti/events and /diagnostics publishers, wall-clock timers that work before
/clock exists, and a shutdown that waits for reliable messages to be
acknowledged so a recorder gets the last samples.
"""

from __future__ import annotations

from enum import Enum
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.node import Node
from std_msgs.msg import Header

from afti_fcs import __version__
from afti_fcs.core.errors import ConfigError
from afti_fcs.nodes import topics
from afti_fcs.nodes.messages import diagnostic_array, stamp_ns
from afti_fcs.nodes.parameters import declare
from afti_fcs.nodes.startup import EXECUTORS


class Mode(str, Enum):
    """How time runs in the graph."""

    LOCKSTEP = "lockstep"
    REALTIME = "realtime"


EVENT_NAME = "afti_fcs/event"
"""status.name of every /afti/events message; status.message is the event kind."""


class AftiNode(Node):
    """Base of the four control nodes and the recorder."""

    def __init__(self, node_name: str, *, follows_run_start: bool = True) -> None:
        super().__init__(node_name)
        self.exit_status = 0
        self.mode = Mode(
            declare(
                self,
                "mode",
                "lockstep",
                "lockstep (plant owns time, step handshake) or realtime (wall clock)",
                choices=[m.value for m in Mode],
            )
        )
        self.executor_name = declare(
            self, "executor", "single_threaded", "rclpy executor: single_threaded or events", choices=EXECUTORS
        )
        use_sim_time = self.get_parameter("use_sim_time").value
        if self.mode is Mode.LOCKSTEP and not use_sim_time:
            raise ConfigError("parameter 'use_sim_time' must be true in lockstep mode (the plant publishes /clock)")
        self.wall_clock = Clock(clock_type=ClockType.STEADY_TIME)
        self.events_pub = self.create_publisher(DiagnosticArray, topics.EVENTS.name, topics.EVENTS.qos)
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS.name, topics.DIAGNOSTICS.qos)
        self.create_wall_timer(1.0, self._publish_diagnostics)
        # t = 0 of the run: sim time 0 in lockstep; in real time the plant's /afti/run_start.
        self.run_start_ns: int | None = 0 if self.mode is Mode.LOCKSTEP else None
        self.run_start_sub = None
        if follows_run_start and self.mode is Mode.REALTIME:
            self.run_start_sub = self.create_subscription(
                Header, topics.RUN_START.name, self._on_run_start_msg, topics.RUN_START.qos
            )

    def _on_run_start_msg(self, msg: Header) -> None:
        if self.run_start_ns is None:
            self.run_start_ns = stamp_ns(msg.stamp)
            self.on_run_start()

    def on_run_start(self) -> None:
        """Called once when the run's t = 0 becomes known (real time); subclasses extend."""

    def run_time_s(self, stamp: int) -> float:
        """Run time (s) of a stamp (ns)."""
        return (stamp - (self.run_start_ns or 0)) * 1e-9

    # -- time -------------------------------------------------------------
    def create_wall_timer(self, period_s: float, callback) -> Any:
        """A timer on the steady clock: runs in lockstep before any /clock arrives."""
        return self.create_timer(period_s, callback, clock=self.wall_clock)

    def now_ns(self) -> int:
        """The node's ROS time (sim time in lockstep, system time in real time), ns."""
        return self.get_clock().now().nanoseconds

    # -- events and diagnostics -----------------------------------------
    def publish_event(self, kind: str, stamp: int, *, level: bytes = DiagnosticStatus.OK, **values: object) -> None:
        """Publish one run event (latched history on /afti/events) and log it."""
        t_s = self.run_time_s(stamp)
        values = {"node": self.get_name(), "time_s": t_s, "stamp_ns": str(stamp), **values}
        msg = diagnostic_array(stamp, EVENT_NAME, kind, values, level=level)
        self.events_pub.publish(msg)
        self.get_logger().info(f"event {kind} at t = {t_s:.3f} s")

    def diagnostic_status(self) -> tuple[bytes, str, dict[str, object]]:
        """(level, message, values) of this node's 1 Hz /diagnostics status; subclasses extend."""
        return DiagnosticStatus.OK, "running", {}

    def _publish_diagnostics(self) -> None:
        level, message, values = self.diagnostic_status()
        values = {"mode": self.mode.value, "version": __version__, **values}
        msg = diagnostic_array(self.now_ns(), f"afti_fcs/{self.get_name()}", message, values, level=level)
        self.diagnostics_pub.publish(msg)

    # -- stopping ---------------------------------------------------------
    def finish(self, status: int = 0) -> None:
        """End the node's run: spin returns and the process exits with ``status``."""
        self.exit_status = max(self.exit_status, status)
        self._wait_acked()
        self.context.try_shutdown()

    def _wait_acked(self) -> None:
        for pub in list(self.publishers):
            pub.wait_for_all_acked(Duration(seconds=1.0))

    def destroy_node(self) -> None:
        """Wait (briefly) until reliable subscribers acknowledged what was sent, then destroy."""
        if self.context.ok():
            self._wait_acked()
        super().destroy_node()
