"""An in-process subscriber that collects the afti topics of a run (test helper)."""

from __future__ import annotations

import threading
import time
from collections import defaultdict

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import JointState

from afti_fcs.nodes import topics
from afti_fcs.nodes.messages import stamp_ns

VECTOR_TOPICS = (
    topics.MEASUREMENT, topics.STATE, topics.SURFACES, topics.ACTUATOR_COMMAND, topics.REFERENCE,
    topics.ERROR, topics.INTEGRATOR, topics.TIMING,
)  # fmt: skip
STATUS_TOPICS = (topics.GAINS, topics.FAILURE, topics.EVENTS, topics.READY, topics.DIAGNOSTICS)


class Collector:
    """Subscribes to every afti topic in a background thread; ``messages[topic]`` keeps them in order."""

    def __init__(self, domain_id: int) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = Node("test_collector", context=self.context)
        self.messages: dict[str, list] = defaultdict(list)
        self.received_ns: dict[str, list[int]] = defaultdict(list)
        self.lock = threading.Lock()
        for topic in VECTOR_TOPICS:
            self.node.create_subscription(JointState, topic.name, self._callback(topic.name), topic.qos)
        for topic in STATUS_TOPICS:
            self.node.create_subscription(DiagnosticArray, topic.name, self._callback(topic.name), topic.qos)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _callback(self, name: str):
        def store(msg) -> None:
            with self.lock:
                self.messages[name].append(msg)
                self.received_ns[name].append(time.monotonic_ns())

        return store

    def _spin(self) -> None:
        while self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Exception:  # context shut down under us
                break

    def vectors(self, topic: str, field: str = "position"):
        """(stamps_ns, values) of a JointState topic, in arrival order."""
        import numpy as np

        with self.lock:
            msgs = list(self.messages[topic])
        return np.array([stamp_ns(m.header.stamp) for m in msgs]), np.array([list(getattr(m, field)) for m in msgs])

    def wait_until(self, predicate, timeout_s: float) -> bool:
        """Poll ``predicate()`` until true or ``timeout_s`` passes."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self.lock:
                if predicate():
                    return True
            time.sleep(0.05)
        return False

    def close(self) -> None:
        """Stop spinning and shut the context down."""
        self.context.try_shutdown()
        self.thread.join(timeout=5)
        self.node.destroy_node()
