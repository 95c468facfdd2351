"""SenderIdentifiedSubscription: each message comes with the GID the graph gives its publisher, on both executors."""

from __future__ import annotations

import time
from contextlib import contextmanager

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from afti_fcs.wire import topics
from afti_fcs.wire.sender_identified import (
    GID_SIZE,
    SenderIdentifiedSubscription,
    TakenInfo,
    sender_identity_available,
)
from afti_fcs.wire.startup import EXECUTORS

EXECUTOR_CLASSES = {"single_threaded": SingleThreadedExecutor, "events": EventsExecutor}


@contextmanager
def _node_on(executor_name: str, domain: int, name: str):
    """(executor, node) in a context of their own on ``domain``; torn down in the order the EventsExecutor needs."""
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    try:
        executor = EXECUTOR_CLASSES[executor_name](context=context)
        node = Node(name, context=context)
        yield executor, node
        executor.shutdown()  # before the subscriptions go: the EventsExecutor holds their callbacks
        for waitable in list(node.waitables):
            waitable.destroy()
        node.destroy_node()
    finally:
        context.try_shutdown()


def _spin_until(executor, done, timeout_s: float = 10.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)


pytestmark = pytest.mark.graph


def test_the_binding_loads_here():
    """Else every node would fall back to accepting any publisher (with a warning)."""
    assert sender_identity_available()


@pytest.mark.parametrize("executor_name", EXECUTORS)
def test_each_message_carries_its_publishers_gid(domain, executor_name):
    with _node_on(executor_name, domain, "sender_probe") as (executor, node):
        first = node.create_publisher(JointState, "/afti/identity_test", topics.SAMPLE_QOS)
        second = node.create_publisher(JointState, "/afti/identity_test", topics.SAMPLE_QOS)
        got: list[tuple[float, bytes]] = []
        sub = SenderIdentifiedSubscription(
            node, JointState, "/afti/identity_test", lambda m, gid: got.append((m.position[0], gid)), topics.SAMPLE_QOS
        )
        executor.add_node(node)
        for k in range(6):
            (first if k % 2 == 0 else second).publish(JointState(name=["k"], position=[float(k)]))
        _spin_until(executor, lambda: len(got) >= 6)
        assert [value for value, _ in got] == [float(k) for k in range(6)]
        graph = [bytes(info.endpoint_gid) for info in node.get_publishers_info_by_topic("/afti/identity_test")]
        assert len(graph) == 2 and all(len(gid) == GID_SIZE for gid in graph)
        senders = [gid for _, gid in got]
        assert senders[0::2] == [senders[0]] * 3 and senders[1::2] == [senders[1]] * 3
        assert senders[0] != senders[1] and set(senders[:2]) == set(graph)
        assert sub.get_publisher_count() == 2


@pytest.mark.parametrize("executor_name", EXECUTORS)
def test_a_raw_subscription_hands_over_the_bytes_as_they_are_taken(domain, executor_name):
    """raw=True: the callback gets the serialized message; execute calls back before the executor awaits it."""
    with _node_on(executor_name, domain, "raw_probe") as (executor, node):
        pub = node.create_publisher(JointState, "/afti/raw_test", topics.SAMPLE_QOS)
        got: list[bytes] = []
        sub = SenderIdentifiedSubscription(
            node, JointState, "/afti/raw_test", lambda m, gid: got.append(m), topics.SAMPLE_QOS, raw=True
        )
        executor.add_node(node)
        sent = [JointState(name=["k"], position=[float(k)]) for k in range(3)]
        for msg in sent:
            pub.publish(msg)
        _spin_until(executor, lambda: len(got) >= 3)
        assert all(isinstance(data, bytes) for data in got)
        assert [deserialize_message(data, JointState) for data in got] == sent

        # The work is done in execute itself, not in what it returns (a task on the next spin).
        pending = sub.execute([(b"raw bytes", TakenInfo(0, 0, 0, bytes(GID_SIZE)))])
        assert got[-1] == b"raw bytes"
        with pytest.raises(StopIteration):
            pending.send(None)  # nothing left to do


@pytest.mark.parametrize("executor_name", EXECUTORS)
def test_with_info_each_message_comes_with_its_timestamps_and_sequence(domain, executor_name):
    """info=True (the recorder's): source and receive times on the wall clock, in order; sequence numbers 1, 2, 3."""
    with _node_on(executor_name, domain, "info_probe") as (executor, node):
        pub = node.create_publisher(JointState, "/afti/info_test", topics.SAMPLE_QOS)
        got: list[tuple[bytes, TakenInfo]] = []
        SenderIdentifiedSubscription(
            node, JointState, "/afti/info_test", lambda m, info: got.append((m, info)), topics.SAMPLE_QOS,
            raw=True, info=True,
        )  # fmt: skip
        executor.add_node(node)
        before = time.time_ns()
        for k in range(3):
            pub.publish(JointState(name=["k"], position=[float(k)]))
        _spin_until(executor, lambda: len(got) >= 3)
        after = time.time_ns()
        infos = [info for _, info in got]
        assert [info.publication_sequence_number for info in infos] == [1, 2, 3]
        for info in infos:
            assert before <= info.source_timestamp <= info.received_timestamp <= after
        assert [i.source_timestamp for i in infos] == sorted(i.source_timestamp for i in infos)
        graph = [bytes(i.endpoint_gid) for i in node.get_publishers_info_by_topic("/afti/info_test")]
        assert {info.publisher_gid for info in infos} == set(graph)


def test_batch_hands_over_one_take_in_one_call_in_order(domain):
    """batch=True (the recorder's): one call per take with everything it took, and none for an empty take."""
    with _node_on("single_threaded", domain, "batch_probe") as (executor, node):
        calls: list[list] = []
        sub = SenderIdentifiedSubscription(
            node, JointState, "/afti/batch_test", calls.append, topics.SAMPLE_QOS, raw=True, info=True, batch=True
        )
        taken = [(bytes([k]), TakenInfo(k, k + 1, k, bytes(GID_SIZE))) for k in range(3)]
        for batch in (taken, []):
            sub.execute(batch).close()  # the work is done in execute; what it returns has none left
        assert calls == [taken]
