"""Republish a recording on its topics with its original timing (``afti-fcs play``).

``ros2 bag play`` is not available with the PyPI wheels, so this does what it
does for our files: one publisher per recorded topic, of the recorded type and
with the recorded offered QoS (``offered_qos_profiles``; the topic table's
profile for the afti topics); the serialized bytes are published as they are
(no re-serialization), message i at wall time start + (log_time_i - log_time_0)
/ rate. Record -> play -> record therefore gives the same bytes per topic, in
the same order.

Playing into a live loop would fly the aircraft with recorded commands (or feed
the controller recorded measurements): :func:`play` refuses to publish a
topic that one of the loop's nodes subscribes to (:data:`LOOP_INPUTS`, read by
:data:`LOOP_NODES`) unless ``into_live_graph`` is set, and, like every node,
refuses to run under ``ROS_SECURITY_ENABLE=true``.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Sequence
from pathlib import Path

import yaml

from afti_fcs.core.errors import AftiError
from afti_fcs.recording.reader import Recording, message_class, open_recording
from afti_fcs.wire import topics
from afti_fcs.wire.dds_profile import use_afti_profile
from afti_fcs.wire.startup import check_security
from afti_fcs.wire.stop_signals import stop_on_signals

_KNOWN = {t.name: t for t in topics.AFTI_TOPICS}

LOOP_INPUTS: tuple[str, ...] = (
    topics.MEASUREMENT.name, topics.SURFACE_SENSORS.name, topics.ACTUATOR_COMMAND.name,
    topics.APPLIED_COMMAND.name, topics.REFERENCE.name,
    topics.FAILURE.name, topics.FAILURE_STATUS.name, topics.TICK.name, topics.RUN_START.name, topics.READY.name,
    topics.DETECTION.name, topics.FDI_STATUS.name, topics.RECORDER_PROGRESS.name, topics.CLOCK_NAME,
)  # fmt: skip
"""Topics the loop's nodes act on: playing one of them into a live graph would steer the run."""
LOOP_NODES: frozenset[str] = frozenset({*topics.CONTROL_NODES, topics.FDI_NODE, topics.STICK_NODE})
"""The nodes of the loop (the recorder only listens)."""
LIVE_GRAPH_WAIT_S = 3.2
"""How long play looks for the loop's nodes before publishing (s): Fast DDS announces a participant in a
burst, then every 3 s, so two that miss each other's burst (a loaded machine) find each other up to 3 s later
(1 s was too short in a loaded test run)."""


class PlaybackError(AftiError):
    """Playback was asked for something the recording cannot give."""


def _qos(topic: str, metadata: dict[str, str], depth: int):
    """The recorded profile, with a history deep enough to hold the whole topic.

    A reader that has just matched may not acknowledge for a while (discovery is
    asymmetric); a writer keeping only the topic's usual depth would then drop
    unacknowledged messages at playback speed.
    """
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    if topic in _KNOWN:
        known = _KNOWN[topic].qos
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=max(int(known.depth), depth),
            reliability=known.reliability,
            durability=known.durability,
        )
    try:
        offered = yaml.safe_load(metadata.get("offered_qos_profiles", "")) or []
    except yaml.YAMLError:
        offered = []
    first = offered[0] if offered and isinstance(offered[0], dict) else {}
    reliable = str(first.get("reliability", "reliable")).lower() in ("reliable", "1")
    latched = str(first.get("durability", "volatile")).lower() in ("transient_local", "1")
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=max(int(first.get("depth", 10) or 10), depth),
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )


def select(rec: Recording, wanted: Sequence[str] | None) -> list[str]:
    """Topics of ``rec`` to play: ``wanted``, which must be recorded, or by default all but the refused.

    What the recorder refused (``/afti/refused/...``: a rogue's messages on the
    loop's topics) is evidence, not the flight: played only when named.

    Raises
    ------
    PlaybackError
        A wanted topic is not in the recording, or nothing is left to play.
    """
    recorded = sorted(rec.counts())
    if not wanted:
        chosen = [t for t in recorded if not topics.is_refused(t)]
    else:
        missing = [t for t in wanted if t not in recorded]
        if missing:
            raise PlaybackError(
                f"{rec.path}: topic(s) {', '.join(missing)} not recorded; recorded: {', '.join(recorded) or 'none'}"
            )
        chosen = list(wanted)
    if not chosen:
        refused = [t for t in recorded if topics.is_refused(t)]
        also = f" but what the recorder refused ({', '.join(refused)}; name it in --topics)" if refused else ""
        raise PlaybackError(f"{rec.path}: no messages to play{also}")
    return chosen


def play(
    path: str | Path,
    *,
    rate: float = 1.0,
    topic_names: Sequence[str] | None = None,
    wait_for_subscribers: int = 0,
    wait_timeout_s: float = 10.0,
    into_live_graph: bool = False,
    start_offset_s: float = 0.0,
    loop: bool = False,
    namespace: str = "",
    args: list[str] | None = None,
    log=print,
) -> int:
    """Play ``path``; return the number of messages published.

    Parameters
    ----------
    rate : float
        Speed factor (2 = twice as fast); > 0.
    topic_names : sequence of str, optional
        Only these topics (default: all recorded but ``/afti/refused/...``, :func:`select`).
    start_offset_s : float
        Start this far (s of log time) into the recording, as ``ros2 bag play
        --start-offset``; what came before is not played.
    loop : bool
        Play again from the start (offset) each time the end is reached, until interrupted.
    wait_for_subscribers : int
        Before starting, wait until every publisher has this many subscriptions
        (so a recorder that is starting catches the first message).
    into_live_graph : bool
        Publish the loop's inputs even where a node of a live loop subscribes to them.
    namespace : str
        Play into the graph in this namespace (``/jet2``): the graph's topics go
        where its nodes have them (:func:`~afti_fcs.wire.topics.in_namespace`),
        any other recorded topic as recorded. ``""``: the root.

    Raises
    ------
    PlaybackError
        A live loop's node subscribes to a topic to be played (and not ``into_live_graph``).
    SecurityUnavailableError
        ``ROS_SECURITY_ENABLE=true``: this Fast DDS cannot honour it.

    KeyboardInterrupt
        After SIGINT or SIGTERM, once the node is cleaned up (how many were played in its message).
    """
    import rclpy
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    check_security()
    if not rate > 0.0:
        raise PlaybackError(f"--rate must be > 0, found {rate!r}")
    rec = open_recording(path)
    chosen = set(select(rec, topic_names))
    left_out = [] if topic_names else [t for t in sorted(rec.counts()) if topics.is_refused(t)]
    if left_out:
        log(f"leaving out what the recorder refused: {', '.join(left_out)} (name them in --topics to play them)")
    if not rec.finished:
        log(f"afti-fcs: warning: {rec.path} was not finished ({rec.note}); playing what was read")
    messages = [m for m in rec.messages if m.topic in chosen]
    messages = _from_offset(messages, start_offset_s)
    span_s = (messages[-1].log_time_ns - messages[0].log_time_ns) * 1e-9 if messages else 0.0
    log(f"playing {len(messages)} messages, {span_s:.2f} s of log time at --rate {rate:g}: "
        f"{span_s / rate:.2f} s{' a pass, looping' if loop else ''}")  # fmt: skip
    with stop_on_signals() as stop:
        use_afti_profile()  # a player joining a live graph opens ports without a 333 ms stall (dds_profile.py)
        context = rclpy.Context()
        rclpy.init(args=args, context=context, signal_handler_options=SignalHandlerOptions.NO)
        # In the graph's namespace: a recorder there takes the played topics as its own (topics.recorded_producers),
        # unless they are played into a live loop, beside what the loop sends.
        node_name = topics.FORCED_PLAYER_NODE if into_live_graph else topics.PLAYER_NODE
        node = Node(node_name, namespace=namespace or None, context=context)
        try:
            pubs = {}
            for name in sorted(chosen):
                type_name, metadata = rec.channels.get(name, ("", {}))
                type_name = type_name or next(m.type_name for m in messages if m.topic == name)
                depth = min(max(sum(1 for m in messages if m.topic == name), 1), 100000)
                wire = topics.in_namespace(name, namespace)
                pubs[name] = node.create_publisher(message_class(type_name), wire, _qos(name, metadata, depth))
            if not into_live_graph:
                _refuse_a_live_loop(node, [topics.in_namespace(n, namespace) for n in pubs if n in LOOP_INPUTS], stop)
            _wait_for_subscribers(pubs, wait_for_subscribers, wait_timeout_s, stop)
            played = _publish_on_time(pubs, messages, rate, stop)
            while loop and messages and not stop.is_set():
                played += _publish_on_time(pubs, messages, rate, stop)
            if not stop.is_set():
                for pub in pubs.values():
                    pub.wait_for_all_acked(rclpy.duration.Duration(seconds=wait_timeout_s))
        finally:
            node.destroy_node()
            rclpy.try_shutdown(context=context)
    if stop.is_set():
        # Raised here, after the clean-up, not wherever the signal happened to land.
        raise KeyboardInterrupt(f"played {played} of {len(messages)} messages")
    where = "" if topics.is_root(namespace) else f" into {namespace}"
    log(f"played {played} messages on {len(pubs)} topics{where} from {rec.path}")
    return played


def _refuse_a_live_loop(node, names: list[str], stop: threading.Event) -> None:
    """Raise PlaybackError if a node of :data:`LOOP_NODES` subscribes to one of ``names`` (looked for a while)."""
    deadline = time.monotonic() + LIVE_GRAPH_WAIT_S
    while names and not stop.is_set():
        live = {
            name: sorted({i.node_name for i in node.get_subscriptions_info_by_topic(name)} & LOOP_NODES)
            for name in names
        }
        live = {name: nodes for name, nodes in live.items() if nodes}
        if live:
            what = "; ".join(f"{name} is read by {', '.join(nodes)}" for name, nodes in live.items())
            raise PlaybackError(
                f"refusing to play into a live graph ({what}): its commands would steer the run; "
                "stop the graph, choose other --topics, or pass --into-live-graph"
            )
        if time.monotonic() >= deadline:
            return
        time.sleep(0.05)


def _from_offset(messages: list, start_offset_s: float) -> list:
    """The messages from ``start_offset_s`` (s) after the first one's log time on."""
    if not start_offset_s >= 0.0:
        raise PlaybackError(f"--start-offset must be >= 0 s, found {start_offset_s!r}")
    if not messages or start_offset_s == 0.0:
        return messages
    start_ns = messages[0].log_time_ns + int(round(start_offset_s * 1e9))
    kept = [m for m in messages if m.log_time_ns >= start_ns]
    if not kept:
        span_s = (messages[-1].log_time_ns - messages[0].log_time_ns) * 1e-9
        raise PlaybackError(
            f"--start-offset {start_offset_s:g} s is past the recording's end ({span_s:.2f} s of log time)"
        )
    return kept


def _wait_for_subscribers(pubs: dict, count: int, timeout_s: float, stop: threading.Event) -> None:
    """Until every publisher has ``count`` subscriptions (or ``stop`` is set)."""
    deadline = time.monotonic() + timeout_s
    while any(p.get_subscription_count() < count for p in pubs.values()) and not stop.is_set():
        if time.monotonic() > deadline:
            slow = [p.topic_name for p in pubs.values() if p.get_subscription_count() < count]
            raise PlaybackError(f"no subscriber matched within {timeout_s} s on {', '.join(slow)}")
        stop.wait(0.01)


def _publish_on_time(pubs: dict, messages: list, rate: float, stop: threading.Event) -> int:
    """Publish message i at start + (log_time_i - log_time_0) / rate; the number published before ``stop``."""
    start = time.monotonic()
    t0 = messages[0].log_time_ns if messages else 0
    for i, m in enumerate(messages):
        delay = start + (m.log_time_ns - t0) / 1e9 / rate - time.monotonic()
        if stop.wait(max(delay, 0.0)):
            return i
        pubs[m.topic].publish(m.data)
    return len(messages)
