"""What every afti_fcs control node shares: parameters, run mode, events, diagnostics, shutdown.

Each node subclasses :class:`AftiNode`, names its spec (``PARAMETERS``, from
:mod:`afti_fcs.nodes.specs`), declares its parameters with :meth:`AftiNode.parameter`
and builds its core objects; this base declares the shared ones (``mode``,
``executor``, ``sampling_time_s``, and ``flight_condition`` where the spec has it),
checks ``use_sim_time``, runs the on-set callbacks of the
parameters that may change at run time, and adds the /afti/events and
/diagnostics publishers, wall-clock timers that work before /clock exists, and
a shutdown that waits for reliable messages to be acknowledged so a recorder
gets the last samples. Control inputs come through :meth:`AftiNode.subscribe_from`,
which accepts each topic's messages from its named producers only and reports
any other publisher once as an ``intruder`` (afti_fcs/wire/sender_check.py).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.parameter import Parameter
from std_msgs.msg import Header

from afti_fcs import __version__
from afti_fcs.core.errors import ConfigError
from afti_fcs.nodes.specs import Mode
from afti_fcs.recording.reader import message_class
from afti_fcs.wire import topics
from afti_fcs.wire.collector import process_pauses
from afti_fcs.wire.messages import diagnostic_array, stamp_ns
from afti_fcs.wire.parameters import NodeParameters, declare
from afti_fcs.wire.records import EventKind, RunEvent
from afti_fcs.wire.records import value_text as _text
from afti_fcs.wire.scheduling import set_realtime_priority
from afti_fcs.wire.sender_check import UNNAMED_WAIT_S, Admission, Intruder, SenderCheck, graph_publishers
from afti_fcs.wire.sender_identified import SenderIdentifiedSubscription, sender_identity_available

HELD_RETRY_S = 0.002
"""How often a node asks the graph again about a writer it could not name yet (s; only while one is held)."""


class AftiNode(Node):
    """Base of the control nodes (plant, controller, command, failure injector, stick).

    Attributes
    ----------
    PARAMETERS : NodeParameters
        The node's spec; the node name is its ``node``.
    """

    PARAMETERS: NodeParameters

    def __init__(self, *, follows_run_start: bool = True) -> None:
        super().__init__(self.PARAMETERS.node)
        self.exit_status = 0
        self._on_change: dict[str, Callable[[Any], None]] = {}
        self.add_on_set_parameters_callback(self._check_runtime_parameters)
        self.add_post_set_parameters_callback(self._apply_runtime_parameters)
        self.mode = Mode(self.parameter("mode"))
        self.executor_name = self.parameter("executor")
        # The case's flight condition, for the nodes that fly one (all but the failure injector).
        self.flight_condition = self.parameter("flight_condition") if "flight_condition" in self.PARAMETERS else ""
        self.realtime_priority = self.parameter("realtime_priority")
        self.period_s = self.parameter("sampling_time_s")
        self.period_ns = int(round(self.period_s * 1e9))
        use_sim_time = self.parameter("use_sim_time")
        if self.mode is Mode.LOCKSTEP and not use_sim_time:
            raise ConfigError("parameter 'use_sim_time' must be true in lockstep mode (the plant publishes /clock)")
        self.wall_clock = Clock(clock_type=ClockType.STEADY_TIME)
        self._system_time = self.mode is Mode.REALTIME and not use_sim_time  # now_ns reads the system clock
        self.events_pub = self.create_publisher(DiagnosticArray, topics.EVENTS.relative, topics.EVENTS.qos)
        self.diagnostics_pub = self.create_publisher(
            DiagnosticArray, topics.DIAGNOSTICS.relative, topics.DIAGNOSTICS.qos
        )
        self.create_wall_timer(1.0, self._publish_diagnostics)
        # Garbage-collector pauses of the run (start-up objects are frozen before it: collector.py).
        self.collector = process_pauses()
        self.sender_checks: list[tuple[SenderCheck, Callable[[Any], None]]] = []
        self._held_timer: Any = None
        # t = 0 of the run: sim time 0 in lockstep; in real time the plant's /afti/run_start.
        self.run_start_ns: int | None = 0 if self.mode is Mode.LOCKSTEP else None
        self.run_start_sub = None
        if follows_run_start and self.mode is Mode.REALTIME:
            # Only the plant's: a rogue t = 0 would shift every stamp this node reads and writes.
            self.run_start_sub = self.subscribe(topics.RUN_START, self._on_run_start_msg)
        if self.realtime_priority > 0:
            # Now: the DDS threads that deliver the samples exist, and later ones inherit the policy. In
            # lockstep too: the nodes block between messages, and the loop's ends then preempt the others.
            refused = set_realtime_priority(self.realtime_priority)
            if refused:
                self.get_logger().warning(f"realtime_priority {self.realtime_priority} not applied: {refused}")

    # -- parameters -----------------------------------------------------------
    def parameter(self, name: str, *, default: Any = None, on_change: Callable[[Any], None] | None = None) -> Any:
        """Declare ``name`` from this node's spec and return its value.

        ``default`` is the computed default of a derived parameter. A parameter
        that may be set at run time needs ``on_change``, called with each new
        (checked) value once it is set.
        """
        spec = self.PARAMETERS[name]
        if not spec.read_only and on_change is None:
            raise ConfigError(f"parameter '{name}' is settable at run time but {self.get_name()} does not act on it")
        value = declare(self, spec, default=default)
        if on_change is not None:
            self._on_change[name] = on_change
        return value

    def _check_runtime_parameters(self, params: list[Parameter]) -> SetParametersResult:
        """Refuse a run-time value rclpy's descriptor does not catch (choices, non-finite)."""
        for p in params:
            if p.name in self._on_change:
                try:
                    self.PARAMETERS[p.name].check(p.value)
                except ConfigError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _apply_runtime_parameters(self, params: list[Parameter]) -> None:
        for p in params:
            if p.name == "use_sim_time":  # rclpy's own parameter: its clock follows it, so does now_ns
                self._system_time = self.mode is Mode.REALTIME and not p.value
            if p.name in self._on_change:
                value = self.PARAMETERS[p.name].check(p.value)
                self._on_change[p.name](value)
                self.get_logger().info(f"parameter '{p.name}' set to {value!r}")

    def _on_run_start_msg(self, msg: Header) -> None:
        if self.run_start_ns is None:
            self.run_start_ns = stamp_ns(msg.stamp)
            self.on_run_start()

    def on_run_start(self) -> None:
        """Called once when the run's t = 0 becomes known (real time); subclasses extend."""

    def run_time_s(self, stamp: int) -> float:
        """Run time (s) of a stamp (ns)."""
        return (stamp - (self.run_start_ns or 0)) * 1e-9

    # -- control inputs ---------------------------------------------------
    def subscribe(
        self, topic: topics.Topic, callback: Callable[[Any], None], qos: Any = None, *, raw: bool = False
    ) -> Any:
        """Subscribe to a control input of the loop that only its producers may send.

        The producers are :func:`afti_fcs.wire.topics.producers` of ``topic``;
        ``qos`` defaults to the topic's. A message from any other publisher is
        refused before ``callback`` sees it, and its first one is reported
        (:meth:`report_intruder`). Where the sender cannot be identified (no
        ctypes binding to rcl), a plain subscription, with a warning. ``raw``:
        ``callback`` gets the serialized bytes (a :class:`~afti_fcs.wire.messages.VectorReader` reads them).
        """
        msg_type = message_class(topic.type_name)
        qos = topic.qos if qos is None else qos
        producers = topics.producers(topic)
        if not sender_identity_available():
            self.get_logger().warning(f"cannot identify the senders of {topic.name}: every publisher is accepted")
            return self.create_subscription(msg_type, topic.relative, callback, qos, raw=raw)

        def on_message(msg: Any, gid: bytes) -> None:
            self._deliver(check, check.admit(msg, gid, time.monotonic()), callback)

        sub = SenderIdentifiedSubscription(self, msg_type, topic.relative, on_message, qos, raw=raw)
        namespace = self.get_namespace()
        check = SenderCheck(sub.topic_name, producers, namespace, lambda: graph_publishers(self, sub.topic_name))
        self.sender_checks.append((check, callback))
        return sub

    @staticmethod
    def read_waiting(subscription: Any) -> None:
        """Hand ``subscription``'s callback every message waiting on it now, ahead of the executor.

        For a decision that must not be made on a stale view, such as a deadline timer whose event
        came ahead of a message's. ``subscription`` is what :meth:`subscribe` returned; the executor's
        own take then finds nothing and calls nothing.
        """
        if isinstance(subscription, SenderIdentifiedSubscription):
            subscription.execute(subscription.take_data()).close()  # its awaitable is for an executor
            return
        while True:
            with subscription.handle:
                taken = subscription.handle.take_message(subscription.msg_type, subscription.raw)
            if taken is None:
                return
            subscription.callback(taken[0])

    def _deliver(self, check: SenderCheck, admission: Admission, callback: Callable[[Any], None]) -> None:
        for intruder in admission.intruders:
            self.report_intruder(intruder)
        for msg in admission.accepted:
            callback(msg)
        if check.waiting and self._held_timer is None:
            self._held_timer = self.create_wall_timer(HELD_RETRY_S, self._retry_held)

    def _retry_held(self) -> None:
        """Judge again the messages held for writers the graph did not name yet (wire/sender_check.py)."""
        now_s = time.monotonic()
        for check, callback in self.sender_checks:
            if check.waiting:
                dropped = check.unidentified_messages
                self._deliver(check, check.retry(now_s), callback)
                if check.unidentified_messages > dropped:
                    self.get_logger().warning(
                        f"dropped {check.unidentified_messages - dropped} message(s) on {check.topic}: "
                        f"the graph named no publisher for them within {UNNAMED_WAIT_S} s"
                    )
        if not any(check.waiting for check, _ in self.sender_checks) and self._held_timer is not None:
            self.destroy_timer(self._held_timer)
            self._held_timer = None

    def report_intruder(self, intruder: Intruder) -> None:
        """An ``intruder`` event, an ERROR log line and one ERROR /diagnostics status naming it."""
        text = f"refused {intruder.describe()}: not the topic's producer"
        self.get_logger().error(text)
        self.publish_event(
            EventKind.INTRUDER,
            self.now_ns(),
            level=DiagnosticStatus.ERROR,
            topic=intruder.topic,
            intruder=intruder.node,
            gid=intruder.gid.hex(),
        )
        values = {"topic": intruder.topic, "intruder": intruder.node, "gid": intruder.gid.hex()}
        msg = diagnostic_array(self.now_ns(), f"afti_fcs/{self.get_name()}", text, values, level=DiagnosticStatus.ERROR,
                               frame_id=topics.DIAGNOSTICS.frame_id)  # fmt: skip
        self.diagnostics_pub.publish(msg)

    # -- time -------------------------------------------------------------
    def create_wall_timer(self, period_s: float, callback) -> Any:
        """A timer on the steady clock: runs in lockstep before any /clock arrives."""
        return self.create_timer(period_s, callback, clock=self.wall_clock)

    def now_ns(self) -> int:
        """The node's ROS time (sim time in lockstep, system time in real time), ns.

        Without sim time it reads the system clock itself, as rclpy's ROS clock does (CLOCK_REALTIME):
        on the loop's critical path, with cold caches, ``get_clock().now()`` costs about 100 us here
        (it builds a Time), ``time.time_ns()`` about 15.
        """
        if self._system_time:
            return time.time_ns()
        return self.get_clock().now().nanoseconds

    # -- events and diagnostics -----------------------------------------
    def publish_event(
        self, kind: EventKind, stamp: int | None, *, level: bytes = DiagnosticStatus.OK, **details: object
    ) -> RunEvent:
        """Publish one run event (latched history on /afti/events), log it and return it.

        ``stamp`` (ns): the sample it concerns; None: none is known (e.g. bytes that are no message), now.
        """
        stamp = self.now_ns() if stamp is None else stamp
        t_s = self.run_time_s(stamp)
        event = RunEvent(kind, self.get_name(), t_s, stamp, level, {k: _text(v) for k, v in details.items()})
        self.events_pub.publish(event.to_msg())
        self.get_logger().info(f"event {kind.value} at t = {t_s:.3f} s")
        return event

    def diagnostic_status(self) -> tuple[bytes, str, dict[str, object]]:
        """(level, message, values) of this node's 1 Hz /diagnostics status; subclasses extend."""
        return DiagnosticStatus.OK, "running", {}

    def _publish_diagnostics(self) -> None:
        level, message, values = self.diagnostic_status()
        values = {"mode": self.mode.value, "version": __version__, **values}
        values["gc_full_collections"] = self.collector.full_collections
        values["gc_max_pause_ms"] = round(self.collector.max_pause_s * 1e3, 3)
        intruders = sum(len(check.intruders) for check, _ in self.sender_checks)
        if intruders:
            values["intruders_refused"] = intruders
        msg = diagnostic_array(self.now_ns(), f"afti_fcs/{self.get_name()}", message, values, level=level,
                               frame_id=topics.DIAGNOSTICS.frame_id)  # fmt: skip
        self.diagnostics_pub.publish(msg)

    # -- stopping ---------------------------------------------------------
    def finish(self, status: int = 0) -> None:
        """End the node's run: a last /diagnostics status, then spin returns and the process exits with ``status``.

        The last status matters for short runs: a lockstep run can end before the 1 Hz timer first fires.
        """
        self.exit_status = max(self.exit_status, status)
        self._publish_diagnostics()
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
