"""Who may send a node its control inputs: the named producer, and nobody else.

Every control input of the loop has one producer (the plant's commands come
from controller_node, the controller's reference from command_node or
stick_node, the failure from failure_injector_node...), and the start-up
handshake waits for exactly those nodes. A consumer keeps that list, and for
each message asks :class:`SenderCheck` whether its sender (the DDS writer's
GID, from :mod:`afti_fcs.wire.sender_identified`) is a publisher of that topic
which the ROS graph attributes to one of those nodes, in the consumer's own
namespace. Anything else is refused: the first message of each such publisher
makes an :class:`Intruder` for the node to report; later ones are refused
quietly. A message from a writer the graph does not name yet (discovery still
under way) is held until it does, then accepted or refused.

What this relies on: the graph's binding of a writer GID to a node name, which
each participant announces for its own nodes. It stops stray and rogue local
publishers (another run on the domain, a script, ``afti-fcs play`` forced into a
live loop); it does not stop a process that takes the producer's node name,
which only authenticated identities (SROS2, not in the PyPI wheels) can. Plain
Python, no ROS: the node passes a function that lists the topic's publishers.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"
"""The graph's node name of a writer whose participant has not named its nodes yet."""


@dataclass(frozen=True)
class Publisher:
    """One publisher of a topic, as the graph shows it.

    Attributes
    ----------
    node : str
        Name of the node that owns it (``_NODE_NAME_UNKNOWN_`` while discovery is under way).
    namespace : str
        That node's namespace (``/`` at the root).
    gid : bytes
        The writer's GID (16 bytes).
    """

    node: str
    namespace: str
    gid: bytes


def graph_publishers(node: Any, topic: str) -> list[Publisher]:
    """``topic``'s publishers as ``node`` (an rclpy Node) sees the graph now."""
    return [
        Publisher(info.node_name, info.node_namespace, bytes(info.endpoint_gid))
        for info in node.get_publishers_info_by_topic(topic)
    ]


@dataclass(frozen=True)
class Intruder:
    """A publisher refused on a topic (reported once).

    Attributes
    ----------
    topic : str
        The topic it published on.
    node : str
        Its node's fully qualified name, from the graph.
    gid : bytes
        Its writer GID.
    """

    topic: str
    node: str
    gid: bytes

    def describe(self) -> str:
        """One phrase: who, on what, with which GID."""
        return f"{self.node} (writer {self.gid.hex()}) on {self.topic}"


def qualified_name(namespace: str, node: str) -> str:
    """``/ns/node`` of a node (``/node`` at the root)."""
    return f"{namespace.rstrip('/')}/{node}"


@dataclass
class Admission:
    """What :meth:`SenderCheck.admit` or :meth:`SenderCheck.retry` let through.

    Attributes
    ----------
    accepted : list
        Messages to hand on, in arrival order.
    intruders : list of Intruder
        Publishers refused for the first time (to report).
    refused : list
        Messages refused (a consumer drops them; the recorder keeps them apart), in arrival order.
    unidentified : list
        Messages held :data:`UNNAMED_WAIT_S` without the graph naming their writer, given up on.
    """

    accepted: list[Any] = field(default_factory=list)
    intruders: list[Intruder] = field(default_factory=list)
    refused: list[Any] = field(default_factory=list)
    unidentified: list[Any] = field(default_factory=list)


UNNAMED_WAIT_S = 5.0
"""How long a message from a writer the graph does not name yet is held (s) before it is given up on.

A writer's data can arrive a few milliseconds before its participant's
``ros_discovery_info`` names its node (seen here on the first lockstep tick).
Both come from a participant that has been discovered, so the name follows
within milliseconds; 5 s is generous and still bounds the queue.
"""


class SenderCheck:
    """Accepts a topic's messages from its expected producers only (see the module docstring).

    A message from a writer the graph does not name yet is held, in order,
    until the graph names it (:meth:`retry`; the node calls it every few
    milliseconds while :attr:`waiting`) or :data:`UNNAMED_WAIT_S` has passed.

    Parameters
    ----------
    topic : str
        The topic (as the consumer resolved it).
    producers : iterable of str
        Node names allowed to publish it.
    namespace : str
        The consumer's namespace: producers must be in the same one.
    publishers : callable () -> iterable of Publisher
        The topic's publishers as the graph shows them now (called only for a sender not judged yet).
    """

    def __init__(
        self,
        topic: str,
        producers: Iterable[str],
        namespace: str,
        publishers: Callable[[], Iterable[Publisher]],
    ) -> None:
        self.topic = topic
        self.producers = frozenset(producers)
        self.namespace = namespace or "/"
        self._publishers = publishers
        self._accepted: set[bytes] = set()
        self._refused: set[bytes] = set()
        self._held: list[tuple[bytes, Any, float]] = []  # (gid, message, arrival s) of unnamed writers
        self.intruders: list[Intruder] = []
        self.refused_messages = 0
        self.unidentified_messages = 0  # given up on after UNNAMED_WAIT_S (a consumer drops them)

    @property
    def waiting(self) -> bool:
        """Messages are held for a writer the graph does not name yet."""
        return bool(self._held)

    def admit(self, message: Any, gid: bytes, now_s: float) -> Admission:
        """Judge a message from writer ``gid`` that arrived at ``now_s`` (s, any monotonic clock)."""
        if gid in self._accepted:
            return Admission([message])
        if gid in self._refused:
            self.refused_messages += 1
            return Admission(refused=[message])
        self._held.append((gid, message, now_s))
        return self.retry(now_s)

    def retry(self, now_s: float) -> Admission:
        """Judge the held messages again against the graph as it is now."""
        out = Admission()
        graph: list[Publisher] | None = None
        held, self._held = self._held, []
        for gid, message, arrived_s in held:
            if gid not in self._accepted and gid not in self._refused:
                if graph is None:
                    graph = list(self._publishers())
                intruder = self._judge(gid, graph)
                if intruder is not None:
                    out.intruders.append(intruder)
            if gid in self._accepted:
                out.accepted.append(message)  # a writer's messages stay in order: all of them were held
            elif gid in self._refused:
                self.refused_messages += 1
                out.refused.append(message)
            elif now_s - arrived_s < UNNAMED_WAIT_S:
                self._held.append((gid, message, arrived_s))
            else:
                self.unidentified_messages += 1
                out.unidentified.append(message)
        return out

    def give_up(self) -> list[Any]:
        """The messages still held (their writers not named yet), counted unidentified: the consumer is stopping."""
        held, self._held = [message for _gid, message, _t in self._held], []
        self.unidentified_messages += len(held)
        return held

    def _judge(self, gid: bytes, graph: list[Publisher]) -> Intruder | None:
        """Accept or refuse ``gid`` if the graph names it; the new intruder, if it is one."""
        sender = next((p for p in graph if p.gid == gid), None)
        if sender is None or sender.node == UNKNOWN_NODE:
            return None
        if sender.node in self.producers and (sender.namespace or "/") == self.namespace:
            self._accepted.add(gid)
            return None
        self._refused.add(gid)
        intruder = Intruder(self.topic, qualified_name(sender.namespace, sender.node), gid)
        self.intruders.append(intruder)
        return intruder
