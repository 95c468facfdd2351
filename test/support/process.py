"""Support of the process tests: one environment, one probe node, one wait, node processes, the graph.

Every ROS process of the tests is a real process (launch_testing is not on PyPI)
on loopback (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``) with the test's own
``ROS_DOMAIN_ID`` from domain_coordinator (the ``domain`` fixture of
test/conftest.py), built by :func:`ros_env`. A test talks to them through a
:class:`Probe`, waits with :func:`wait_for` (for endpoints to match, for a
condition; never a bare sleep) and flies the whole loop with :func:`fly`.
"""

from __future__ import annotations

import os
import signal
import subprocess
import threading
import time
from collections import defaultdict
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.publisher import Publisher

from afti_fcs.core.units import states_from_si
from afti_fcs.graph.launcher import NodeExit, NodeGraph, NodeSpec, node_command
from afti_fcs.recording.reader import message_class
from afti_fcs.wire import topics
from afti_fcs.wire.messages import stamp_ns, status_values
from afti_fcs.wire.records import RunEvent
from afti_fcs.wire.topics import CONTROL_NODES
from support.loops import relative_error

REPO = Path(__file__).resolve().parents[2]
PARAMS = REPO / "config" / "params"
START_TIMEOUT_S = 60.0
"""How long a node may take to start: generous, two CPUs and other tests may run at the same time."""

AFTI_TOPICS = (
    topics.MEASUREMENT, topics.STATE, topics.SURFACES, topics.ACTUATOR_COMMAND, topics.REFERENCE,
    topics.ERROR, topics.INTEGRATOR, topics.TIMING, topics.SURFACE_SENSORS,
    topics.GAINS, topics.FAILURE, topics.EVENTS, topics.READY, topics.DIAGNOSTICS, topics.DETECTION, topics.EVIDENCE,
)  # fmt: skip
"""What :func:`fly`'s collector hears: every per-sample and every status topic of the loop."""

COLLECTOR = "test_collector"
"""Node name of :func:`fly`'s collector; the plant waits for it before t = 0."""


def ros_env(domain_id: int, **extra: str) -> dict[str, str]:
    """The environment of a ROS process of the tests: this process's, on loopback and ``domain_id``.

    Security is off (``ROS_SECURITY_ENABLE`` removed) and output unbuffered, so a
    log read after a kill is complete. ``extra`` is set last, e.g.
    ``ROS_SECURITY_ENABLE="true"`` for the test that a node refuses it.
    """
    env = {key: value for key, value in os.environ.items() if key != "ROS_SECURITY_ENABLE"}
    env.update(ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", PYTHONUNBUFFERED="1")
    env.update(extra)
    return env


def _output_of(process: subprocess.Popen) -> str:
    if isinstance(process, NodeProcess):
        return process.output()
    if process.stdout is not None or process.stderr is not None:
        out, err = process.communicate(timeout=10)
        return "".join(part for part in (out, err) if part)
    return ""


def wait_for(
    predicate: Callable[[], object],
    timeout_s: float,
    what: str | Callable[[], str],
    *,
    process: subprocess.Popen | None = None,
    required: bool = True,
    poll_s: float = 0.02,
) -> bool:
    """Poll ``predicate()`` until it is true; fail the test after ``timeout_s`` or if ``process`` exits first.

    ``what`` names what is awaited in the failure message; a callable is asked at
    the moment of failure (say, for the counts the node reported last). With
    ``process`` a crash fails at once, with the process's exit status and output.
    With ``required=False`` a timeout returns False instead of failing.
    """
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if process is not None and process.poll() is not None:
            described = what() if callable(what) else what
            raise AssertionError(
                f"process {process.args[0]} exited {process.returncode} while waiting for {described}; "
                f"its output:\n{_output_of(process)}"
            )
        if time.monotonic() >= deadline:
            if not required:
                return False
            described = what() if callable(what) else what
            raise AssertionError(f"timed out after {timeout_s} s waiting for {described}")
        time.sleep(poll_s)
    return True


def matched(*endpoints) -> bool:
    """Every publisher among ``endpoints`` has a subscription, every subscription a publisher."""
    return all(
        (e.get_subscription_count() if isinstance(e, Publisher) else e.get_publisher_count()) >= 1 for e in endpoints
    )


class Probe:
    """An rclpy node in a context of its own on a test's domain, spun in a background thread.

    It keeps what it hears on each topic it subscribes to, in arrival order, and
    publishes or calls services through :attr:`node`. Close it when done (the
    ``make_probe`` fixture does). ``namespace`` (``/jet2``) puts it in a
    namespaced graph: it reads and writes the topics there, as that graph's nodes do.
    """

    def __init__(
        self, domain_id: int, name: str = "test_probe", *, subscribe: Iterable[topics.Topic] = (), namespace: str = ""
    ) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = Node(name, namespace=namespace or None, context=self.context)
        self.namespace = namespace
        self._lock = threading.Lock()
        self._messages: dict[str, list] = defaultdict(list)
        self._closed = False
        for topic in subscribe:
            self.subscribe(topic)
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, name=f"{name} spin", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while self.context.ok():
            try:
                self._executor.spin_once(timeout_sec=0.02)
            except Exception:  # the context was shut down under us
                break

    def subscribe(self, topic: topics.Topic):
        """Subscribe to ``topic`` with its message type and QoS; return the subscription."""

        def store(msg) -> None:
            with self._lock:
                self._messages[topic.name].append(msg)

        where = topics.in_namespace(topic.name, self.namespace)
        return self.node.create_subscription(message_class(topic.type_name), where, store, topic.qos)

    def publisher(self, topic: topics.Topic):
        """A publisher of ``topic`` with its message type and QoS."""
        return self.node.create_publisher(
            message_class(topic.type_name), topics.in_namespace(topic.name, self.namespace), topic.qos
        )

    def got(self, topic: topics.Topic) -> list:
        """The messages heard on ``topic`` so far, in arrival order."""
        with self._lock:
            return list(self._messages[topic.name])

    def count(self, topic: topics.Topic) -> int:
        """How many messages were heard on ``topic``."""
        with self._lock:
            return len(self._messages[topic.name])

    def vectors(self, topic: topics.Topic, field: str = "position") -> tuple[np.ndarray, np.ndarray]:
        """(stamps_ns, values) of a JointState topic, in arrival order."""
        msgs = self.got(topic)
        return np.array([stamp_ns(m.header.stamp) for m in msgs]), np.array([list(getattr(m, field)) for m in msgs])

    def events(self) -> list[RunEvent]:
        """The run events heard on /afti/events, in arrival order (typed records)."""
        return [e for m in self.got(topics.EVENTS) for e in RunEvent.from_msg(m)]

    def statuses(self, node: str) -> list[dict[str, str]]:
        """The values of each /diagnostics status node ``node`` published, in arrival order."""
        return [
            status_values(m)
            for m in self.got(topics.DIAGNOSTICS)
            if m.status and m.status[0].name == f"afti_fcs/{node}"
        ]

    def close(self) -> None:
        """Stop spinning and shut the context down (again: nothing); what was heard stays readable."""
        if self._closed:
            return
        self._closed = True
        self.context.try_shutdown()
        self._thread.join(timeout=5)
        self.node.destroy_node()


class NodeProcess(subprocess.Popen):
    """A process started by :func:`start_node`: stdout and stderr go to :attr:`log`."""

    def __init__(self, argv: list[str], *, env: dict[str, str], log: Path) -> None:
        self.log = log
        with open(log, "w", encoding="utf-8") as out:
            super().__init__(argv, env=env, cwd=REPO, stdout=out, stderr=subprocess.STDOUT)

    def output(self) -> str:
        """What the process has written so far."""
        return self.log.read_text(encoding="utf-8", errors="replace")

    def stop(self, sig: int = signal.SIGINT, timeout_s: float = 15.0) -> int | None:
        """Send ``sig`` if it is running and wait; its exit status, or None if it had to be killed."""
        if self.poll() is None:
            self.send_signal(sig)
            try:
                return self.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                self.kill()
                self.wait(timeout=timeout_s)
                return None
        return self.returncode


def start_node(
    executable: str,
    env: dict[str, str],
    log: Path,
    *,
    params_file: Path | None = None,
    params: Mapping[str, object] | None = None,
) -> NodeProcess:
    """Start one node as ``ros2 run afti_fcs <executable>`` would, with ``-p key:=value`` for each of ``params``."""
    argv = [*node_command(executable), "--ros-args"]
    if params_file is not None:
        argv += ["--params-file", str(params_file)]
    for key, value in (params or {}).items():
        argv += ["-p", f"{key}:={value}"]
    return NodeProcess(argv, env=env, log=log)


@dataclass
class GraphRun:
    """What a run of the graph left: every node's exit and what the collector heard."""

    exits: list[NodeExit]
    plant_returncode: int | None
    collector: Probe

    def assert_clean(self) -> None:
        """The plant finished and no node failed; else name each culprit with its exit and log tail."""
        culprits = [e for e in self.exits if e.failed or (e.name == "plant_node" and self.plant_returncode != 0)]
        report = "\n".join(f"{e.name} exited {e.returncode}; its log ends:\n{e.tail(20)}" for e in culprits)
        assert self.plant_returncode == 0 and not culprits, f"plant_node returned {self.plant_returncode}\n{report}"

    def assert_is_the_batch_run(self, batch, *, rel: float = 1e-9, period_ns: int = 20_000_000) -> None:
        """Each sample's state and command of this lockstep run are the batch ``SimulationResult``'s, to ``rel``."""
        n = len(batch.t_s)
        stamps, x_si = self.collector.vectors(topics.STATE)
        np.testing.assert_array_equal(stamps, np.arange(n) * period_ns)
        assert relative_error(np.array([states_from_si(v) for v in x_si]), batch.x) < rel
        _, command = self.collector.vectors(topics.ACTUATOR_COMMAND)
        assert relative_error(command, batch.command) < rel


def fly(
    params_file: Path,
    domain_id: int,
    log_dir: Path,
    *,
    overrides: Mapping[str, Mapping[str, str]] | None = None,
    nodes: tuple[str, ...] = CONTROL_NODES,
    timeout_s: float = 120.0,
) -> GraphRun:
    """Fly ``params_file`` with ``nodes`` and a collector (a :class:`Probe` of :data:`AFTI_TOPICS`); stop all.

    The plant waits for the collector (:data:`COLLECTOR`) before t = 0, so every
    sample is heard. ``overrides`` maps a node name to its ``-p`` overrides. The
    collector is closed on return; its messages stay readable.
    """
    overrides = overrides or {}
    waits = [n for n in nodes if n != "plant_node"] + [COLLECTOR]
    plant_overrides = {"wait_for_nodes": "[" + ", ".join(waits) + "]", **overrides.get("plant_node", {})}
    specs = [
        NodeSpec(n, params_file, dict(plant_overrides if n == "plant_node" else overrides.get(n, {}))) for n in nodes
    ]
    collector = Probe(domain_id, COLLECTOR, subscribe=AFTI_TOPICS)
    try:
        graph = NodeGraph(specs, log_dir=log_dir, env=ros_env(domain_id))
        graph.start()
        try:
            rc = graph.wait("plant_node", timeout_s)
        finally:
            exits = graph.stop()
    finally:
        collector.close()
    return GraphRun(exits=exits, plant_returncode=rc, collector=collector)
