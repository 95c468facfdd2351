"""The hot standby's takeover decision, in this process: no graph, the timer's callback called by hand."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from sensor_msgs.msg import JointState
from support.process import PARAMS

from afti_fcs.core.units import SURFACE_NAMES
from afti_fcs.graph.launcher import NodeSpec
from afti_fcs.nodes import base
from afti_fcs.nodes.controller_node import ControllerNode
from afti_fcs.wire import topics
from afti_fcs.wire.messages import joint_state, stamp_ns
from afti_fcs.wire.records import EventKind, RunEvent
from afti_fcs.wire.sender_identified import SenderIdentifiedSubscription

pytestmark = pytest.mark.graph

T_NS = 20_000_000


@contextmanager
def _controller(
    tmp_path, domain, *, standby: bool = True, **overrides: str
) -> Iterator[tuple[ControllerNode, rclpy.Context, SingleThreadedExecutor]]:
    """A lockstep ControllerNode (the standby, else the primary) spun by the executor yielded, and a context
    for a stand-in of the other."""
    if standby:
        spec = NodeSpec(topics.CONTROLLER_NODE, PARAMS / "demo" / "g_command_failure_lockstep.yaml",
                        {"role": "standby", **overrides}, name=topics.CONTROLLER_STANDBY)  # fmt: skip
    else:
        spec = NodeSpec(topics.CONTROLLER_NODE, PARAMS / "demo" / "g_command_failure_lockstep.yaml", overrides)
    argv = spec.argv(spec.renamed_params(tmp_path))
    rclpy.init(args=argv[argv.index("--ros-args") :], domain_id=domain)
    theirs = rclpy.Context()  # the remap renames every node of a context: the other gets its own
    rclpy.init(context=theirs, domain_id=domain)
    try:
        node = ControllerNode()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        yield node, theirs, executor
        executor.shutdown()
        for waitable in list(node.waitables):
            waitable.destroy()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=theirs)
        rclpy.try_shutdown()


def _spin_until(executor: SingleThreadedExecutor, done, timeout_s: float = 20.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)


def _stand_in(name: str, context: rclpy.Context) -> tuple[Node, list[int]]:
    """A node named ``name`` (the other controller) and the stamps of the commands it hears, as they come."""
    node = Node(name, context=context)
    heard: list[int] = []
    node.create_subscription(
        JointState, topics.ACTUATOR_COMMAND.name, lambda m: heard.append(stamp_ns(m.header.stamp)),
        topics.ACTUATOR_COMMAND.qos,
    )  # fmt: skip
    return node, heard


@pytest.fixture(params=[True, False], ids=["rcl_take", "rclpy_subscription"])
def standby_and_primary(request, tmp_path, domain, monkeypatch):
    """A lockstep standby ControllerNode and a stand-in primary (a node named controller_node), matched, and
    one of its commands heard (sample 0's: from then on the primary's silence says it is gone)."""
    monkeypatch.setattr(base, "sender_identity_available", lambda: request.param)
    with _controller(tmp_path, domain) as (standby, theirs, executor):
        primary, heard = _stand_in(topics.CONTROLLER_NODE, theirs)
        command = primary.create_publisher(JointState, topics.ACTUATOR_COMMAND.name, topics.ACTUATOR_COMMAND.qos)

        def named() -> bool:  # the standby's sender check must know the primary's writer by name
            writers = standby.get_publishers_info_by_topic(topics.ACTUATOR_COMMAND.name)
            return any(w.node_name == topics.CONTROLLER_NODE for w in writers)

        def matched() -> bool:  # both readers (the standby's, the stand-in's own) matched, both ways
            return command.get_subscription_count() >= 2 and standby.primary_commands.get_publisher_count() >= 2

        _spin_until(executor, lambda: matched() and named())
        assert named(), "the standby never saw the stand-in primary"
        command.publish(joint_state(0, SURFACE_NAMES, [0.0] * len(SURFACE_NAMES)))
        _spin_until(executor, lambda: standby.heard_primary)
        assert standby.heard_primary and standby.primary_stamp == 0
        own = SingleThreadedExecutor(context=theirs)  # the stand-in's own reader takes it too: out of the way
        own.add_node(primary)
        deadline = time.monotonic() + 10.0
        while not heard and time.monotonic() < deadline:
            own.spin_once(timeout_sec=0.05)
        own.shutdown()
        assert heard == [0]
        heard.clear()
        assert isinstance(standby.primary_commands, SenderIdentifiedSubscription) is request.param
        yield standby, primary, command, heard
        primary.destroy_node()


def test_the_standby_is_ready_only_once_the_primary_s_command_is_matched(tmp_path, domain):
    """Its readiness (what the plant waits for) counts the primary's command among its inputs.

    Without it a lockstep run could start, and end, before the standby's reader matched the primary's
    writer: in CI it heard no primary sample at all, and only the run's stall at the kill made it take over
    at the right sample. Its own command publisher is matched to that reader from the start.
    """
    with _controller(tmp_path, domain) as (standby, theirs, executor):
        _spin_until(executor, lambda: False, timeout_s=0.5)
        assert standby.primary_commands.get_publisher_count() == 1  # its own
        assert topics.ACTUATOR_COMMAND.name in standby._unmatched_inputs()  # noqa: SLF001
        primary = Node(topics.CONTROLLER_NODE, context=theirs)
        primary.create_publisher(JointState, topics.ACTUATOR_COMMAND.name, topics.ACTUATOR_COMMAND.qos)
        _spin_until(executor, lambda: topics.ACTUATOR_COMMAND.name not in standby._unmatched_inputs())  # noqa: SLF001
        assert topics.ACTUATOR_COMMAND.name not in standby._unmatched_inputs()  # noqa: SLF001
        primary.destroy_node()


def test_the_standby_is_ready_only_once_it_heard_the_primarys_start_up_gains(tmp_path, domain):
    """Its reader matched to the primary's command writer is only its half of the match.

    The primary's writer sends to it (volatile) only once the primary has discovered the reader too; in
    real time a standby deaf at t = 0 takes over at the first sample. The primary's latched start-up
    gain set, heard on a reader the standby made after its command reader, says the primary has.
    """
    with _controller(tmp_path, domain) as (standby, theirs, executor):
        primary = Node(topics.CONTROLLER_NODE, context=theirs)
        command = primary.create_publisher(JointState, topics.ACTUATOR_COMMAND.name, topics.ACTUATOR_COMMAND.qos)
        _spin_until(executor, lambda: topics.ACTUATOR_COMMAND.name not in standby._unmatched_inputs())  # noqa: SLF001
        _spin_until(executor, lambda: False, timeout_s=0.3)
        assert topics.GAINS.name in standby._unmatched_inputs()  # noqa: SLF001 -- the command matched, no gains heard
        gains = primary.create_publisher(DiagnosticArray, topics.GAINS.name, topics.GAINS.qos)
        gains.publish(standby.gain_set(0, "start-up").to_msg())  # before the standby's reader matched: latched
        _spin_until(executor, lambda: topics.GAINS.name not in standby._unmatched_inputs())  # noqa: SLF001
        assert topics.GAINS.name not in standby._unmatched_inputs()  # noqa: SLF001
        # and what it proves: the primary's command writer sends to the standby
        command.publish(joint_state(0, SURFACE_NAMES, [0.0] * len(SURFACE_NAMES)))
        _wait_until_waiting(standby, timeout_s=2.0)
        primary.destroy_node()


def _wait_until_waiting(standby: ControllerNode, timeout_s: float = 10.0) -> None:
    """Until the standby's subscription to the primary's commands has a message to take (not taking it)."""
    handle = standby.primary_commands.handle
    wait_set = _rclpy.WaitSet(1, 0, 0, 0, 0, 0, standby.context.handle)
    with handle:
        wait_set.clear_entities()
        wait_set.add_subscription(handle)
        wait_set.wait(int(timeout_s * 1e9))
        assert wait_set.is_ready("subscription", 0), "the primary's command never reached the standby's reader"


def test_a_primary_answer_waiting_unread_when_the_deadline_passes_is_read_first(standby_and_primary):
    """The standby was off the CPU past its deadline and wakes with the primary's answer and its timer ready.

    It must read the answer and stay passive: the SingleThreadedExecutor runs the timer first, and without
    that read the standby took over from a primary that had answered. With the sender identified (through
    rcl) or not (rclpy's plain subscription).
    """
    standby, primary, command, heard = standby_and_primary
    stamp = 3 * T_NS
    standby._sample(stamp, stamp * 1e-9, np.zeros(6), np.zeros(6), np.zeros(8))  # noqa: SLF001
    assert standby._held is not None and not standby.active  # noqa: SLF001 -- computed, held for the primary
    command.publish(joint_state(stamp, SURFACE_NAMES, [0.0] * len(SURFACE_NAMES)))
    probe = SingleThreadedExecutor(context=primary.context)  # the stand-in's own reader hears it: delivered
    probe.add_node(primary)
    deadline = time.monotonic() + 10.0
    while not heard and time.monotonic() < deadline:
        probe.spin_once(timeout_sec=0.05)
    probe.shutdown()
    assert heard == [stamp]
    _wait_until_waiting(standby)
    standby._take_over_if_silent()  # noqa: SLF001 -- the deadline's callback, before the standby read the answer
    assert not standby.active
    assert standby._held is None and standby.primary_stamp == stamp  # noqa: SLF001


def test_a_silent_primary_is_taken_over_from(standby_and_primary):
    """Nothing waiting: the deadline's callback takes over, sends the held sample's command and says so."""
    standby, *_ = standby_and_primary
    stamp = 3 * T_NS
    standby._sample(stamp, stamp * 1e-9, np.zeros(6), np.zeros(6), np.zeros(8))  # noqa: SLF001
    standby._take_over_if_silent()  # noqa: SLF001
    assert standby.active and standby._held is None  # noqa: SLF001


def test_a_standby_that_heard_nothing_of_the_primary_takes_over_only_after_its_grace(tmp_path, domain):
    """Started into a running graph, a standby gets the primary's commands only once the primary's process
    has discovered it, and the first one on a new path can be late; until then silence is no proof the
    primary is gone, and neither are its start-up gains. With no command of the primary heard it holds
    off for ``unheard_primary_grace_s`` after its first sample, then takes over. Without the grace, 5 of 19 standbys
    started into the real-time headline case took over from a live primary.
    """
    grace_s = 1.0
    with _controller(tmp_path, domain, unheard_primary_grace_s=str(grace_s)) as (standby, theirs, executor):
        # A primary whose start-up gains came but none of its commands: the gains do not count as heard.
        primary = Node(topics.CONTROLLER_NODE, context=theirs)
        gains = primary.create_publisher(DiagnosticArray, topics.GAINS.name, topics.GAINS.qos)
        gains.publish(standby.gain_set(0, "start-up").to_msg())
        _spin_until(executor, lambda: standby.primary_gains_heard)
        assert standby.primary_gains_heard and not standby.heard_primary
        stamp = 3 * T_NS
        standby._sample(stamp, stamp * 1e-9, np.zeros(6), np.zeros(6), np.zeros(8))  # noqa: SLF001
        standby._take_over_if_silent()  # noqa: SLF001 -- its deadline, well within the grace
        assert not standby.active and standby._held is None  # noqa: SLF001 -- the sample is let go
        _spin_until(executor, lambda: False, timeout_s=grace_s)
        stamp += T_NS
        standby._sample(stamp, stamp * 1e-9, np.zeros(6), np.zeros(6), np.zeros(8))  # noqa: SLF001
        assert standby._held is not None  # noqa: SLF001
        standby._take_over_if_silent()  # noqa: SLF001 -- past the grace: the primary is taken for gone
        assert standby.active and standby._held is None  # noqa: SLF001
        primary.destroy_node()


def test_a_primary_stops_commanding_once_the_standby_announced_its_takeover(tmp_path, domain):
    """A standby takes over when one answer of a live primary comes over ``takeover_after_s`` late (3 of 118
    standbys started into the real-time headline case did); the primary would go on commanding too, but it
    hears the standby's takeover gain set and stops. A start-up gain set does not stop it."""
    with _controller(tmp_path, domain, standby=False) as (primary, theirs, executor):
        standby, commands = _stand_in(topics.CONTROLLER_STANDBY, theirs)
        gains = standby.create_publisher(DiagnosticArray, topics.GAINS.name, topics.GAINS.qos)
        events: list[RunEvent] = []
        standby.create_subscription(
            DiagnosticArray, topics.EVENTS.name, lambda m: events.extend(RunEvent.from_msg(m)), topics.EVENTS.qos
        )
        listen = SingleThreadedExecutor(context=theirs)
        listen.add_node(standby)

        def sample(stamp: int) -> None:
            primary._sample(stamp, stamp * 1e-9, np.zeros(6), np.zeros(6), np.zeros(8))  # noqa: SLF001

        def heard(stamp: int, timeout_s: float = 10.0) -> bool:
            deadline = time.monotonic() + timeout_s
            while stamp not in commands and time.monotonic() < deadline:
                listen.spin_once(timeout_sec=0.05)
            return stamp in commands

        _spin_until(
            executor, lambda: primary.command_pub.get_subscription_count() >= 1 and gains.get_subscription_count() >= 1
        )
        gains.publish(primary.gain_set(0, "start-up").to_msg())  # not a takeover
        _spin_until(executor, lambda: False, timeout_s=0.3)
        sample(T_NS)
        assert primary.active and heard(T_NS)
        gains.publish(primary.gain_set(2 * T_NS, "takeover").to_msg())
        _spin_until(executor, lambda: not primary.active)
        assert not primary.active
        sample(3 * T_NS)
        assert not heard(3 * T_NS, timeout_s=0.5)  # silent: the standby commands now
        # It stood down at the takeover, not at the start-up set before it (stamped 0)
        (stood_down,) = [e for e in events if e.kind == EventKind.STOOD_DOWN]
        assert stood_down.node == topics.CONTROLLER_NODE
        assert float(stood_down.details["sample_s"]) == pytest.approx(0.04, abs=1e-9)
        assert float(stood_down.details["last_command_sample_s"]) == pytest.approx(0.02, abs=1e-9)
        listen.shutdown()
        standby.destroy_node()
