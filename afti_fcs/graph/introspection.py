"""Look at a running graph without the ros2 CLI: its topics and one topic's messages.

The PyPI set-up has no ``ros2 topic list -v``, ``ros2 topic hz`` or ``ros2
topic echo``; :func:`list_topics` (``afti-fcs topics``) and :func:`echo`
(``afti-fcs echo TOPIC``) are their counterparts for a venv user. Both join
the graph of the environment's ``ROS_DOMAIN_ID`` (discovery on this machine
unless ``ROS_AUTOMATIC_DISCOVERY_RANGE`` says otherwise, as the launcher runs
the nodes) as a hidden node that publishes nothing, so no node's sender check
is involved.

Rates are counted on best-effort, volatile readers: they match every writer,
are not sent a latched history, and never hold a reliable writer back. Echo
reads with the publishers' offered QoS, as rosbag2 and ``ros2 topic echo``
adapt it, so a latched topic (the gains, the failure) shows its last message.
"""

from __future__ import annotations

import array
import os
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, TextIO

import numpy as np
import yaml

from afti_fcs.core.errors import AftiError
from afti_fcs.wire.dds_profile import use_afti_profile

DISCOVERY_S = 1.0
"""Wall time given discovery before the graph is read (s): a participant announces itself within it here."""

RATE_DEPTH = 1000
"""History of a rate reader: a lockstep run sends several hundred messages a second on a topic."""


class GraphLookupError(AftiError):
    """The graph does not have what was asked for (a topic without publishers)."""


@dataclass
class TopicInfo:
    """One topic as the graph shows it, with its measured rate."""

    name: str
    types: list[str]
    publishers: list[str] = field(default_factory=list)
    """Fully qualified names of the publishing nodes, one per writer."""
    subscribers: int = 0
    """Readers, this command's own not counted."""
    rate_hz: float | None = None
    """Messages per second over the window; None if fewer than two came."""

    def as_dict(self) -> dict[str, Any]:
        """The row as JSON-ready values."""
        return {
            "name": self.name,
            "types": self.types,
            "publishers": self.publishers,
            "subscribers": self.subscribers,
            "rate_hz": None if self.rate_hz is None else round(self.rate_hz, 3),
        }


def _qualified(namespace: str, node: str) -> str:
    return f"{namespace.rstrip('/')}/{node}"


@contextmanager
def graph_session() -> Iterator[tuple[Any, Callable[[float], None]]]:
    """A hidden node on the environment's domain and ``spin_for(seconds)``; shut down on leaving."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")  # as the launcher runs the nodes
    use_afti_profile()  # its ports, opened by the loop's processes, then do not stall them (dds_profile.py)
    context = rclpy.Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = Node(f"_afti_fcs_cli_{os.getpid()}", context=context, start_parameter_services=False)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)

        def spin_for(seconds: float) -> None:
            end = time.monotonic() + seconds
            while context.ok() and (left := end - time.monotonic()) > 0:
                executor.spin_once(timeout_sec=min(left, 0.05))

        try:
            yield node, spin_for
        finally:
            executor.shutdown()
            node.destroy_node()
    finally:
        context.try_shutdown()


def _message_class(type_name: str) -> type | None:
    from afti_fcs.recording.reader import message_class

    try:
        return message_class(type_name)
    except (AftiError, ImportError, AttributeError, ValueError):
        return None


def list_topics(window_s: float = 1.0, discovery_s: float = DISCOVERY_S, namespace: str = "") -> list[TopicInfo]:
    """Every topic of the graph: types, publishing nodes, readers and the rate over ``window_s`` (s).

    ``namespace`` (``/jet2``): only the topics in it (one aircraft of several on the domain); ``""``: all.
    """
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    with graph_session() as (node, spin_for):
        spin_for(discovery_s)
        rows = []
        inside = namespace.rstrip("/") + "/"
        for name, types in sorted(node.get_topic_names_and_types()):
            if not name.startswith(inside):
                continue
            publishers = [
                _qualified(i.node_namespace, i.node_name)
                for i in node.get_publishers_info_by_topic(name)
                if not i.node_name.startswith("_")  # hidden nodes (this command's own), as ros2 node list hides them
            ]
            rows.append(TopicInfo(name, list(types), publishers, node.count_subscribers(name)))
        quiet = QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=RATE_DEPTH,
            reliability=ReliabilityPolicy.BEST_EFFORT,
            durability=DurabilityPolicy.VOLATILE,
        )
        arrivals: dict[str, list[float]] = {}
        for row in rows:
            msg_type = _message_class(row.types[0]) if row.publishers and len(row.types) == 1 else None
            if msg_type is None:
                continue
            times = arrivals.setdefault(row.name, [])
            node.create_subscription(msg_type, row.name, lambda _d, t=times: t.append(time.monotonic()), quiet,
                                     raw=True)  # fmt: skip
        spin_for(window_s)
        for row in rows:
            times = arrivals.get(row.name, [])
            if len(times) >= 2 and times[-1] > times[0]:
                row.rate_hz = (len(times) - 1) / (times[-1] - times[0])
        return rows


def format_topics(rows: list[TopicInfo]) -> str:
    """The rows as an aligned table, as ``ros2 topic list -v`` and ``hz`` would tell them together."""
    header = ("topic", "type", "rate Hz", "subs", "publishers")
    lines = [
        (
            r.name,
            ", ".join(r.types),
            "-" if r.rate_hz is None else f"{r.rate_hz:.1f}",
            str(r.subscribers),
            ", ".join(sorted(set(r.publishers))) or "-",
        )
        for r in rows
    ]
    widths = [max(len(h), *(len(line[i]) for line in lines)) for i, h in enumerate(header[:-1])] if lines else []
    out = []
    for line in [header, *lines]:
        cells = [c.ljust(widths[i]) if i < len(widths) else c for i, c in enumerate(line)]
        out.append("  ".join(cells).rstrip())
    return "\n".join(out) + "\n"


def message_fields(value: Any) -> Any:
    """A ROS message (or one of its fields) as plain dicts, lists and scalars, in field order."""
    if hasattr(value, "get_fields_and_field_types"):
        return {name: message_fields(getattr(value, name)) for name in value.get_fields_and_field_types()}
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if isinstance(value, (list, tuple, array.array, np.ndarray)):
        return [message_fields(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def message_yaml(msg: Any) -> str:
    """One message as YAML (``nan``/``inf`` spelt as YAML does), vectors on one line."""
    return yaml.safe_dump(message_fields(msg), sort_keys=False, default_flow_style=None, width=10_000)


def echo(
    topic: str,
    out: TextIO,
    *,
    count: int = 0,
    timeout_s: float = 5.0,
    discovery_s: float = DISCOVERY_S,
) -> int:
    """Print ``topic``'s messages to ``out`` as YAML documents; return how many were printed.

    ``count`` > 0 stops after that many, else it runs until interrupted. A
    topic that has no publisher within ``timeout_s`` (s) is a
    :class:`GraphLookupError` naming the topics that do.
    """
    from afti_fcs.wire.topics import offered_qos

    name = topic if topic.startswith("/") else "/" + topic
    with graph_session() as (node, spin_for):
        deadline = time.monotonic() + max(timeout_s, discovery_s)
        spin_for(min(discovery_s, timeout_s))
        while not (infos := node.get_publishers_info_by_topic(name)) and time.monotonic() < deadline:
            spin_for(0.1)
        if not infos:
            published = sorted(n for n, _ in node.get_topic_names_and_types() if node.count_publishers(n))
            raise GraphLookupError(
                f"no publisher of {name} within {timeout_s:g} s on ROS_DOMAIN_ID="
                f"{os.environ.get('ROS_DOMAIN_ID', '0')}; topics with publishers: {', '.join(published) or 'none'}"
            )
        types = sorted({t for n, ts in node.get_topic_names_and_types() if n == name for t in ts})
        msg_type = _message_class(types[0]) if len(types) == 1 else None
        if msg_type is None:
            raise GraphLookupError(f"{name} has type {', '.join(types) or 'unknown'}: not a type this venv can read")
        printed = 0

        def on_message(msg: Any) -> None:
            nonlocal printed
            if count and printed >= count:
                return
            out.write(message_yaml(msg) + "---\n")
            out.flush()
            printed += 1

        qos = offered_qos((i.qos_profile for i in infos), depth=100)
        node.create_subscription(msg_type, name, on_message, qos)
        while not count or printed < count:
            spin_for(0.1)
        return printed
