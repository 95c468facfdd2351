"""recorder_node: record the afti topics to a rosbag2-compatible MCAP file.

Subscribes to the afti topics (all of :data:`~afti_fcs.wire.topics.AFTI_TOPICS`
but its own /afti/recorder/progress, and /clock, by default, or the ``topics`` parameter), takes the serialized
messages as they arrive, each with rcl's message info (no deserialization on
the hot path; :class:`~afti_fcs.wire.sender_identified.SenderIdentifiedSubscription`,
which either executor serves) and writes them with :class:`~afti_fcs.recording.writer.Rosbag2McapWriter`:
log time = receive time, publish time = the publisher's source timestamp.
Known afti topics are subscribed with their own QoS (transient_local where the
publisher latches, so latched gains/failure/events are caught), with a deep
history so a burst is not dropped; any other topic (e.g. /clock) is subscribed
once a publisher appears, with QoS adapted to the publishers' offered QoS as
rosbag2 does. On SIGINT/SIGTERM the pending messages are drained and the file
is finished (summary, ``rosbag2`` and ``afti_fcs`` metadata records).

Who sent it: a message on an afti topic from a publisher that is not one of
the topic's producers (:func:`~afti_fcs.wire.topics.recorded_producers`: as the
nodes judge their inputs, with afti_fcs/wire/sender_check.py) is recorded under
``/afti/refused/...`` instead (``/afti/refused/actuator_command``), and its
first message makes a warning line (``afti-fcs play`` is a producer of every
topic, so a recording of a playback keeps its topics; not with
``--into-live-graph``, whose messages the loop refuses). So a rogue's commands or a fake failure
never mix with what the loop flew, where ``plot``, ``compare`` and the run's
metadata read it, and the evidence is kept. ``keep_intruders_apart`` false
records everything under its topic, as rosbag2 does.

Crash safety: the open chunk is written out ``flush_period_s`` after its first
message in wall time, or once simulated time is ``flush_period_s`` past the
newest instant the file holds, whichever comes first; the recorder's simulated
clock is the latest stamp recorded on /afti/measurement, or on /clock if the
measurement is not recorded (lockstep flies several times faster than real
time, so a wall-clock period alone would hold several periods of flight). Not
both, and not counted from the chunk's first message: /clock k may be taken
before measurement k (another reader), and a chunk opened at that instant, or
by the next measurement, held a sample more than the period (0.26 s at 0.25 s,
lost in CI). A SIGKILL loses
the open chunk: less than ``flush_period_s`` of flight in either mode, plus
what the middleware had delivered but the recorder had not yet taken, and the
messages held for a writer the graph has not named yet (at most 5 s of them;
a clean stop records them apart).

A full disk: one line on stderr saying what the file holds, the file finished in
place as far as it got (:func:`afti_fcs.recording.repair.finish_in_place`), and
exit status 1; the other nodes fly on.

Pacing: the recorder says on /afti/recorder/progress which sample instant it
has taken last (the newest /afti/measurement stamp; 0 when it says it is
ready), every 0.5 s of flight, or after 20 ms of wall time when it is newer
(a run waiting for the recorder waits no longer for its word). A lockstep plant stays at most
``lockstep_recorder_lead_samples`` (500) ahead of it, so the recorder falls
behind by less than its ``history_depth`` (1000) however long it is held off
the CPU, up to the plant's ``lockstep_recorder_wait_s``; a lockstep run is otherwise
paced by the loop alone, and a recorder behind it lost what overflowed.

The ``afti_fcs`` record says whether the run completed: ``run_complete`` (the
plant's run_complete event was heard), ``samples_recorded`` (/afti/measurement
messages) and, when known, ``samples_expected`` (the event's count, else the
lockstep tick's last sample + 1).
"""

from __future__ import annotations

import sys
import time
from datetime import datetime
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile
from rclpy.serialization import deserialize_message
from rclpy.subscription import Subscription
from std_msgs.msg import Header

from afti_fcs import __version__
from afti_fcs.core.errors import ConfigError, MessageError
from afti_fcs.nodes import specs
from afti_fcs.recording.reader import message_class
from afti_fcs.recording.writer import (
    RUN_COMPLETE,
    RUN_METADATA,
    SAMPLES_EXPECTED,
    SAMPLES_RECORDED,
    FlushPolicy,
    RecordingWriteError,
    Rosbag2McapWriter,
)
from afti_fcs.wire import topics
from afti_fcs.wire.lockstep import read_tick
from afti_fcs.wire.messages import cdr_stamp_ns, header
from afti_fcs.wire.parameters import declare
from afti_fcs.wire.records import EventKind, FailureEvent, GainSet, Ready, RunEvent, RunMetadata
from afti_fcs.wire.sender_check import UNNAMED_WAIT_S, Admission, SenderCheck, graph_publishers
from afti_fcs.wire.sender_identified import SenderIdentifiedSubscription, TakenInfo, sender_identity_available
from afti_fcs.wire.startup import console_script

CLOCK_TOPIC = topics.CLOCK_NAME
DEFAULT_TOPICS = [name for name in topics.RECORDED_TOPIC_NAMES if name != topics.RECORDER_PROGRESS.name]
"""Every topic of the graph but the recorder's own word to the plant on how far it got (no flight in it)."""
_KNOWN = {t.name: t for t in topics.AFTI_TOPICS}
_KNOWN_TYPES = {CLOCK_TOPIC: topics.CLOCK_TYPE}
_SIM_CLOCK_TOPICS = (topics.MEASUREMENT.name, CLOCK_TOPIC)
"""Topics whose stamp is the sample instant t_k; the first of them recorded is the recorder's simulated clock."""
PROGRESS_PERIOD_NS = 500_000_000
"""Simulated time between two progress messages while the run flies: 25 samples at T = 0.02 s, well inside
the plant's lead (500)."""
PROGRESS_WALL_S = 0.02
"""Wall time after which any newer instant is said anyway: a run paced by the recorder (a lead shorter than
PROGRESS_PERIOD_NS, a recorder catching up) waits no longer than this for its word."""
_DECODED = (topics.GAINS.name, topics.FAILURE.name, topics.EVENTS.name, topics.TICK.name)
"""Topics the recorder reads for the run metadata (rare messages, or only the first one)."""


def _deep(qos: QoSProfile, depth: int) -> QoSProfile:
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=max(int(qos.depth), depth),
        reliability=qos.reliability,
        durability=qos.durability,
    )


class RecorderNode(Node):
    """Record the afti topics to MCAP (see the module docstring)."""

    PARAMETERS = specs.RECORDER

    def __init__(self) -> None:
        super().__init__(self.PARAMETERS.node)
        self._writer: Rosbag2McapWriter | None = None
        self.exit_status = 0
        self._sim_ns: int | None = None  # the latest sample instant recorded on self._sim_clock_topic
        self._last_sample: int | None = None  # the run's last sample index, from the first lockstep tick
        self._complete: RunEvent | None = None  # the plant's run_complete event
        self._finishing = False
        spec = self.PARAMETERS

        def param(name: str, default: object = None):
            return declare(self, spec[name], default=default)

        output = param("output_path")
        self._topics = list(param("topics", DEFAULT_TOPICS))
        chunk_kib = param("chunk_size_kib")
        flush_s = param("flush_period_s")
        self._depth = param("history_depth")
        self._gather_s = param("gather_s")
        self._keep_apart = param("keep_intruders_apart")
        if self._keep_apart and not sender_identity_available():
            self.get_logger().warning(
                "cannot identify the senders (no ctypes binding to librcl): keep_intruders_apart has no effect, "
                "every message is recorded under its topic"
            )
        compression = param("compression")
        self.executor_name = param("executor")
        if self.executor_name == "events" and not sender_identity_available():
            raise ConfigError(
                "parameter 'executor': events needs the ctypes binding to librcl, which does not load here "
                "(the Jazzy EventsExecutor cannot serve rclpy's raw subscriptions with message info); "
                "use -p executor:=single_threaded"
            )
        self._description = {
            key: param(key)
            for key in ("flight_condition", "maneuver", "case_id", "mode", "failure_time_s", "detection_delay_s",
                        "integrator_policy", "description")
        }  # fmt: skip
        self._sim_clock_topic = next((t for t in _SIM_CLOCK_TOPICS if t in self._topics), None)
        bad = [t for t in self._topics if not t.startswith("/")]
        if bad:
            raise ConfigError(f"parameter 'topics' needs absolute names, found {', '.join(bad)}")
        path = Path(output or datetime.now().strftime("afti_%Y%m%d_%H%M%S.mcap"))
        if path.parent and not path.parent.exists():
            raise ConfigError(f"parameter 'output_path': directory {path.parent} does not exist")
        policy = FlushPolicy(chunk_size_bytes=int(chunk_kib) * 1024, flush_period_s=float(flush_s))
        try:
            self._writer = Rosbag2McapWriter(path, policy=policy, compression=compression)
        except OSError as exc:
            raise ConfigError(f"recorder_node: cannot write {path}: {exc.strerror}") from None
        self.output_path = path
        self._started_ns = time.time_ns()
        self._gains: dict[str, GainSet] = {}  # the last gain set heard of each model
        self._failure: FailureEvent | None = None
        self._writer.add_metadata(RUN_METADATA + "/start", self.run_metadata(final=False))
        self._writer.flush()  # a full disk here: RecordingWriteError, one line, exit 2 (run_node)
        self._subs: dict[str, SenderIdentifiedSubscription | Subscription] = {}
        self._types: dict[str, str] = {}
        self._checks: dict[str, SenderCheck] = {}  # keep_intruders_apart: by recorded topic name
        for name in self._topics:
            if name in _KNOWN:
                self._subscribe(name, _KNOWN[name].type_name, _deep(_KNOWN[name].qos, self._depth))
        self._pending = [n for n in self._topics if n not in self._subs]
        self._await = list(param("await_topics", []))
        unrecorded = [t for t in self._await if t not in self._subs]
        if unrecorded:
            raise ConfigError(f"parameter 'await_topics': {', '.join(unrecorded)} not among the recorded afti topics")
        self.ready_pub = self.create_publisher(DiagnosticArray, topics.READY.relative, topics.READY.qos)
        self.progress_pub = self.create_publisher(
            Header, topics.RECORDER_PROGRESS.relative, topics.RECORDER_PROGRESS.qos
        )
        self._progress_ns: int | None = None  # the sample instant said last on /afti/recorder/progress
        self._progress_said_s = 0.0  # when (monotonic s)
        self._ready_timer = self.create_timer(0.02, self._announce_ready_when_matched,
                                              clock=Clock(clock_type=ClockType.STEADY_TIME))  # fmt: skip
        # Wall time (steady), not the node's clock: with use_sim_time a sim-time timer stops with /clock,
        # and the last chunk of a run would stay open until the recorder is stopped.
        self.create_timer(policy.flush_period_s / 2.0, self._on_timer, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"recording {len(self._topics)} topics to {path}")

    def _announce_ready_when_matched(self) -> None:
        """Once each awaited topic has a matched publisher, say so on /afti/ready (a plant may wait for it)."""
        if any(self._subs[name].get_publisher_count() < 1 for name in self._await):
            return
        self._ready_timer.cancel()
        self.ready_pub.publish(Ready(self.get_name(), tuple(self._await)).to_msg(time.time_ns()))
        if self._sim_clock_topic is not None:  # else it could not say how far it got, and must not hold the run
            self._progress_ns = 0
            self.progress_pub.publish(header(0, topics.RECORDER_PROGRESS.frame_id))

    def _report_progress(self) -> None:
        """Say the newest sample instant taken: 0.5 s of flight after the last word, or 20 ms of wall time."""
        sim_ns, said_ns = self._sim_ns, self._progress_ns
        writer = self._writer
        if sim_ns is None or sim_ns == said_ns or self._finishing or writer is None or writer.failed:
            return
        now_s = time.monotonic()
        if said_ns is not None and 0 <= sim_ns - said_ns < PROGRESS_PERIOD_NS:
            if now_s - self._progress_said_s < PROGRESS_WALL_S:
                return
        self._progress_ns, self._progress_said_s = sim_ns, now_s
        try:
            self.progress_pub.publish(header(sim_ns, topics.RECORDER_PROGRESS.frame_id))
        except Exception:  # noqa: BLE001 -- the context is shutting down (a stop, a full disk): nobody waits now
            return

    def _subscribe(self, name: str, type_name: str, qos: QoSProfile) -> None:
        self._types[name] = type_name
        msg_type, topic = message_class(type_name), self._on_wire(name)
        if sender_identity_available():
            # Taken through rcl with the message info (afti_fcs/wire/sender_identified.py): both executors serve
            # it, where the Jazzy EventsExecutor fails on rclpy's raw subscription whose callback takes the info.
            sub = self._subs[name] = SenderIdentifiedSubscription(
                self, msg_type, topic, lambda taken, n=name: self._on_wake(n, taken), qos,
                raw=True, info=True, batch=True,
            )  # fmt: skip
            producers = topics.recorded_producers(_KNOWN[name]) if name in _KNOWN else None
            if self._keep_apart and producers is not None:
                wire = sub.topic_name
                self._checks[name] = SenderCheck(
                    wire, producers, self.get_namespace(), lambda: graph_publishers(self, wire)
                )
            return
        # No middleware-event handlers (incompatible QoS/type warnings): each costs the SingleThreadedExecutor
        # Python work in every wait-set rebuild (a fifth of the recorder's CPU in lockstep, py-spy), and the
        # recorder offers what the publishers offer (_adapted_qos).
        self._subs[name] = self.create_subscription(
            msg_type, topic, lambda data, info, n=name: self._on_wake(n, [(data, TakenInfo.from_rclpy(info))]),
            qos, raw=True, event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False),
        )  # fmt: skip

    @staticmethod
    def _take(sub: SenderIdentifiedSubscription | Subscription) -> list[tuple[bytes, TakenInfo]]:
        """The messages queued on ``sub``, as (serialized bytes, info)."""
        if isinstance(sub, SenderIdentifiedSubscription):
            return sub.take_data()
        taken = []
        with sub.handle:
            while (one := sub.handle.take_message(sub.msg_type, sub.raw)) is not None:
                taken.append((one[0], TakenInfo.from_rclpy(one[1])))
        return taken

    def _on_wake(self, name: str, taken: list[tuple[bytes, TakenInfo]]) -> None:
        """A subscription's callback: record what it took, let more come for ``gather_s``, then take them all.

        Eleven messages a lockstep sample each cost the SingleThreadedExecutor a
        wait-set rebuild in Python (most of the recorder's CPU, py-spy; about
        0.3 ms a wake-up here, against 0.05 ms on the EventsExecutor); taking
        the whole burst on one wake-up leaves the executor a ready subscription
        with nothing to take, which it skips. Waiting a few milliseconds first makes the burst
        several samples long, so the recorder no longer takes a core from the
        loop it records (bench/profile_lockstep.py).
        """
        for data, info in taken:
            self._on_message(name, data, info)
        if self._gather_s > 0.0:
            time.sleep(self._gather_s)
        self._take_waiting()

    def _take_waiting(self) -> None:
        """Take the messages queued on every subscription, one subscription after the other, until none is left.

        Also the last step before the file is finished: what was received before the stop.
        """
        while True:
            writer = self._writer
            if writer is None or writer.finished or writer.failed:
                return  # finished (or the disk is full): what is left is not recorded
            took = False
            for name, sub in list(self._subs.items()):
                try:
                    taken = self._take(sub)
                except Exception:  # noqa: BLE001 -- the middleware may be gone at shutdown
                    return
                for data, info in taken:
                    took = True
                    self._on_message(name, data, info)
            self._report_progress()
            if not took:
                return

    def _on_wire(self, name: str) -> str:
        """Where topic ``name`` is in the graph: a graph topic in this recorder's namespace, any other as given.

        The recording keeps the graph's names (``/afti/measurement``) and says
        the namespace in its metadata.
        """
        return self.resolve_topic_name(topics.relative(name)) if name in topics.TYPE_NAMES else name

    def _adapted_qos(self, name: str) -> QoSProfile | None:
        """rosbag2's QoS adaptation (:func:`~afti_fcs.wire.topics.offered_qos`) to ``name``'s publishers now."""
        offered = self.get_publishers_info_by_topic(self._on_wire(name))
        return topics.offered_qos((i.qos_profile for i in offered), self._depth)

    def _on_timer(self) -> None:
        self._retry_held()
        self._report_progress()  # what the retry recorded, and the last of a burst the 20 ms rule held back
        if self._pending:
            types = dict(self.get_topic_names_and_types())
            for name in list(self._pending):
                type_names = types.get(self._on_wire(name)) or ([_KNOWN_TYPES[name]] if name in _KNOWN_TYPES else [])
                qos = self._adapted_qos(name) if self._on_wire(name) in types else None
                if qos is not None and type_names:
                    self._subscribe(name, type_names[0], qos)
                    self._pending.remove(name)
        writer = self._writer
        if writer is not None and not writer.finished and not writer.failed:
            try:
                writer.maybe_flush(self._sim_ns)
            except RecordingWriteError:
                self._stop_on_write_error()

    def _on_message(self, name: str, data: bytes, info: TakenInfo) -> None:
        """Record a message taken on ``name``: under it, or apart if its sender is not the topic's producer."""
        check = self._checks.get(name)
        writer = self._writer
        if writer is None or writer.finished or writer.failed:
            return  # finished, or the disk is full: nothing more is recorded (nor the graph asked about it)
        if check is None:
            self._record(name, data, info)
        else:
            self._record_judged(name, check, check.admit((data, info), info.publisher_gid, time.monotonic()))

    def _record_judged(self, name: str, check: SenderCheck, admission: Admission) -> None:
        for intruder in admission.intruders:
            self.get_logger().warning(
                f"{intruder.describe()} is not the topic's producer: its messages go to {topics.refused_name(name)}"
            )
        for data, info in admission.accepted:
            self._record(name, data, info)
        if admission.unidentified:
            self.get_logger().warning(
                f"{len(admission.unidentified)} message(s) on {check.topic} from a publisher the graph did not name "
                f"within {UNNAMED_WAIT_S} s: recorded under {topics.refused_name(name)}"
            )
        for data, info in admission.refused + admission.unidentified:
            self._record(topics.refused_name(name), data, info, like_topic=name)

    def _retry_held(self, *, give_up: bool = False) -> None:
        """Judge again what is held for writers the graph did not name yet; ``give_up``: record it apart."""
        now_s = time.monotonic()
        for name, check in self._checks.items():
            writer = self._writer
            if writer is None or writer.finished or writer.failed:
                return  # the disk filled up on the way: the node's context is shutting down
            if check.waiting:
                self._record_judged(name, check, check.retry(now_s))
            if give_up and check.waiting:
                self._record_judged(name, check, Admission(unidentified=check.give_up()))

    def _record(self, name: str, data: bytes, info: TakenInfo, like_topic: str | None = None) -> None:
        """Write one message on ``name``; ``like_topic``: the topic whose type and QoS it has (a refused one's)."""
        writer = self._writer
        if writer is None or writer.finished or writer.failed:
            return
        received = info.received_timestamp or time.time_ns()
        sent = info.source_timestamp or received
        if name == self._sim_clock_topic:
            self._sim_ns = cdr_stamp_ns(data)
        source = like_topic or name
        try:
            if not writer.has_topic(name):
                offered = [i.qos_profile for i in self.get_publishers_info_by_topic(self._on_wire(source))]
                fallback = [_KNOWN[source].qos] if source in _KNOWN else []
                writer.add_topic(name, self._types[source], offered or fallback)
            if name in _DECODED:
                self._remember(name, data)
            writer.write(
                name,
                data,
                log_time_ns=received,
                publish_time_ns=sent,
                sequence=info.publication_sequence_number,
                sim_time_ns=self._sim_ns,
            )
        except RecordingWriteError:
            self._stop_on_write_error()

    def _stop_on_write_error(self) -> None:
        """The disk is full (or failing): stop recording; destroy_node finishes the file and says so."""
        self.exit_status = 1
        self.context.try_shutdown()

    def _remember(self, name: str, data: bytes) -> None:
        """Keep what the run metadata needs: the latest gains of each model, the failure, the end of the run."""
        if name == topics.TICK.name and self._last_sample is not None:
            return  # every tick carries the same last sample
        msg = deserialize_message(data, message_class(self._types[name]))
        try:
            if name == topics.GAINS.name:
                self._gains.update((g.model, g) for g in GainSet.from_msg(msg))
            elif name == topics.FAILURE.name:
                self._failure = FailureEvent.from_msg(msg)
            elif name == topics.EVENTS.name:
                for event in RunEvent.from_msg(msg):
                    if event.kind is EventKind.RUN_COMPLETE and event.node == topics.PLANT_NODE:
                        self._complete = event
            elif name == topics.TICK.name:
                self._last_sample = read_tick(msg)[0]
        except MessageError as exc:
            self.get_logger().warning(f"recorded, but not in the run metadata: {exc}")

    def run_metadata(self, *, final: bool = True) -> dict[str, str]:
        """The ``afti_fcs`` metadata record: the run description, then what was heard and counted."""
        d = self._description
        failure_time_s = float(d["failure_time_s"])
        gains = tuple(self._gains.values())
        record = RunMetadata(
            mode=d["mode"], flight_condition=d["flight_condition"] or (gains[0].flight_condition if gains else ""),
            maneuver=d["maneuver"] or (gains[0].maneuver if gains else ""),
            case_id=d["case_id"] or (gains[0].case_id if gains else ""),
            integrator_policy=d["integrator_policy"] or (gains[0].integrator_policy if gains else ""),
            detection_delay_s=float(d["detection_delay_s"]),
            sampling_time_s=gains[0].sampling_time_s if gains else None,
            failure_time_s=self._failure.time_s if self._failure else (failure_time_s if failure_time_s >= 0 else None),
            failure=self._failure, gains=gains,
            description=d["description"], package_version=__version__, recorder="afti_fcs recorder_node",
            namespace="" if self.get_namespace() == "/" else self.get_namespace(),
            started_ns=self._started_ns, stopped_ns=time.time_ns() if final else None,
            message_counts=self._writer.counts if final and self._writer is not None else {},
        )  # fmt: skip
        values = record.to_metadata()
        if final:
            values.update(self.completeness())
        return values

    def completeness(self) -> dict[str, str]:
        """Whether the run completed: ``run_complete``, ``samples_recorded`` and (when known) ``samples_expected``."""
        counts = self._writer.counts if self._writer is not None else {}
        out = {
            RUN_COMPLETE: "true" if self._complete is not None else "false",
            SAMPLES_RECORDED: str(counts.get(topics.MEASUREMENT.name, 0)),
        }
        expected = self._complete.details.get("samples") if self._complete is not None else None
        if expected is None and self._last_sample is not None:
            expected = str(self._last_sample + 1)
        if expected is not None:
            out[SAMPLES_EXPECTED] = str(expected)
        return out

    def finish(self) -> None:
        """Drain, then write the summary and metadata and close the file (idempotent).

        After a write error (disk full) the file is finished in place as far as it
        got, and one line says what it holds; the exit status is then 1.
        """
        writer = self._writer
        if writer is None or writer.finished or self._finishing:
            return
        self._finishing = True
        if not writer.failed:
            self._take_waiting()
            self._retry_held(give_up=True)  # a writer still unnamed: its messages apart, not lost
        try:
            writer.finish(self.run_metadata())
        except RecordingWriteError as exc:
            self.exit_status = 1
            print(f"recorder_node: error: {exc}", file=sys.stderr, flush=True)
            return
        total = sum(writer.counts.values())
        print(f"recorder_node: wrote {self.output_path} ({total} messages)", file=sys.stderr, flush=True)

    def destroy_node(self) -> None:
        """Finish the file before the node goes (run_node calls this on SIGINT/SIGTERM)."""
        status = self.exit_status
        try:
            self.finish()
        finally:
            super().destroy_node()
        if self.exit_status > status:
            # run_node took the exit status before this call: a write that failed only now (the disk filled
            # up with the summary) must still end the process non-zero.
            rclpy.try_shutdown()
            raise SystemExit(self.exit_status)


main = console_script(RecorderNode, specs.SPECS.values())
"""Console script ``recorder_node``."""

if __name__ == "__main__":
    sys.exit(main())
