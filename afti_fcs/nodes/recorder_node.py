"""recorder_node: record the afti topics to a rosbag2-compatible MCAP file.

Subscribes to the afti topics (all of :data:`~afti_fcs.nodes.topics.AFTI_TOPICS`
and /clock by default, or the ``topics`` parameter), takes the serialized
messages as they arrive (raw subscriptions: no deserialization on the hot path)
and writes them with :class:`~afti_fcs.recording.writer.Rosbag2McapWriter`:
log time = receive time, publish time = the publisher's source timestamp.
Known afti topics are subscribed with their own QoS (transient_local where the
publisher latches, so latched gains/failure/events are caught), with a deep
history so a burst is not dropped; any other topic (e.g. /clock) is subscribed
once a publisher appears, with QoS adapted to the publishers' offered QoS as
rosbag2 does. On SIGINT/SIGTERM the pending messages are drained and the file
is finished (summary, ``rosbag2`` and ``afti_fcs`` metadata records).
"""

from __future__ import annotations

import sys
import time
from datetime import datetime
from pathlib import Path

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message

from afti_fcs import __version__
from afti_fcs.core.errors import ConfigError
from afti_fcs.nodes import topics
from afti_fcs.nodes.parameters import declare
from afti_fcs.nodes.startup import EXECUTORS, run_node
from afti_fcs.recording.reader import message_class, metadata_json
from afti_fcs.recording.writer import RUN_METADATA, FlushPolicy, Rosbag2McapWriter

CLOCK_TOPIC = "/clock"
DEFAULT_TOPICS = [t.name for t in topics.AFTI_TOPICS] + [CLOCK_TOPIC]
_KNOWN = {t.name: t for t in topics.AFTI_TOPICS}
_KNOWN_TYPES = {CLOCK_TOPIC: "rosgraph_msgs/msg/Clock"}


def _deep(qos: QoSProfile, depth: int) -> QoSProfile:
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=max(int(qos.depth), depth),
        reliability=qos.reliability,
        durability=qos.durability,
    )


class RecorderNode(Node):
    """Record the afti topics to MCAP (see the module docstring)."""

    def __init__(self) -> None:
        super().__init__("recorder_node")
        self._writer: Rosbag2McapWriter | None = None
        self.exit_status = 0
        output = declare(self, "output_path", "", "MCAP file to write ('' = afti_<date>_<time>.mcap here)")
        self._topics = list(declare(self, "topics", DEFAULT_TOPICS, "topics to record (absolute names)"))
        chunk_kib = declare(self, "chunk_size_kib", 256, "close a chunk at this size (KiB)", low=1, high=65536)
        flush_s = declare(self, "flush_period_s", 0.25, "close the open chunk this often (s)", low=0.01, high=10.0)
        self._depth = declare(self, "history_depth", 1000, "subscription history depth", low=1, high=100000)
        compression = declare(self, "compression", "none", "chunk compression", choices=("none", "zstd", "lz4"))
        # rclpy 7.1's EventsExecutor fails on raw subscriptions ("SystemError: null argument to
        # internal routine"), which the recorder is made of: it runs on the SingleThreadedExecutor.
        self.executor_name = declare(
            self,
            "executor",
            "single_threaded",
            "rclpy executor (the recorder needs raw subscriptions)",
            choices=EXECUTORS[:1],
        )
        self._description = {
            "flight_condition": declare(self, "flight_condition", "", "run description: flight condition"),
            "maneuver": declare(self, "maneuver", "", "run description: maneuver"),
            "case_id": declare(self, "case_id", "", "run description: case"),
            "mode": declare(self, "mode", "", "run description: lockstep or realtime"),
            "failure_time_s": declare(self, "failure_time_s", -1.0, "run description: failure time (s; < 0: none)"),
            "detection_delay_s": declare(self, "detection_delay_s", 0.0, "run description: detection delay (s)"),
            "integrator_policy": declare(self, "integrator_policy", "", "run description: integrator policy"),
            "description": declare(self, "description", "", "run description: free text"),
        }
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
        self._writer.add_metadata(
            RUN_METADATA + "/start",
            metadata_json(dict(self._run_description(), started_ns=self._started_ns)),
        )
        self._writer.flush()
        self._subs: dict[str, object] = {}
        self._types: dict[str, str] = {}
        self._status: dict[str, dict[str, dict[str, str]]] = {}
        for name in self._topics:
            if name in _KNOWN:
                self._subscribe(name, _KNOWN[name].type_name, _deep(_KNOWN[name].qos, self._depth))
        self._pending = [n for n in self._topics if n not in self._subs]
        self.create_timer(policy.flush_period_s / 2.0, self._on_timer)
        self.get_logger().info(f"recording {len(self._topics)} topics to {path}")

    def _run_description(self) -> dict[str, object]:
        out: dict[str, object] = {k: v for k, v in self._description.items() if v != ""}
        if float(self._description["failure_time_s"]) < 0.0:
            out.pop("failure_time_s")
        out["package_version"] = __version__
        out["recorder"] = "afti_fcs recorder_node"
        return out

    def _subscribe(self, name: str, type_name: str, qos: QoSProfile) -> None:
        self._types[name] = type_name
        self._subs[name] = self.create_subscription(
            message_class(type_name), name, lambda data, info, n=name: self._on_message(n, data, info), qos, raw=True
        )

    def _adapted_qos(self, name: str) -> QoSProfile | None:
        """rosbag2's QoS adaptation: reliable/transient_local only if every publisher offers it."""
        infos = self.get_publishers_info_by_topic(name)
        if not infos:
            return None
        reliable = all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos)
        latched = all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos)
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=self._depth,
            reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
            durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
        )

    def _on_timer(self) -> None:
        if self._pending:
            types = dict(self.get_topic_names_and_types())
            for name in list(self._pending):
                type_names = types.get(name) or ([_KNOWN_TYPES[name]] if name in _KNOWN_TYPES else [])
                qos = self._adapted_qos(name) if name in types else None
                if qos is not None and type_names:
                    self._subscribe(name, type_names[0], qos)
                    self._pending.remove(name)
        if self._writer is not None and not self._writer.finished:
            self._writer.maybe_flush()

    def _on_message(self, name: str, data: bytes, info: dict) -> None:
        writer = self._writer
        if writer is None or writer.finished:
            return
        received = int(info.get("received_timestamp") or 0) or time.time_ns()
        sent = int(info.get("source_timestamp") or 0) or received
        if not writer.has_topic(name):
            offered = [i.qos_profile for i in self.get_publishers_info_by_topic(name)]
            fallback = [_KNOWN[name].qos] if name in _KNOWN else []
            writer.add_topic(name, self._types[name], offered or fallback)
        if name in (topics.GAINS.name, topics.FAILURE.name):
            self._remember(name, data)
        writer.write(
            name,
            data,
            log_time_ns=received,
            publish_time_ns=sent,
            sequence=int(info.get("publication_sequence_number") or 0),
        )

    def _remember(self, name: str, data: bytes) -> None:
        """Keep the latest gains of each kind and the failure, for the run metadata."""
        msg = deserialize_message(data, message_class(self._types[name]))
        for status in msg.status:
            self._status.setdefault(name, {})[status.message] = {kv.key: kv.value for kv in status.values}

    def _drain(self) -> None:
        """Take what is still queued in the subscriptions (messages received before the stop)."""
        for name, sub in list(self._subs.items()):
            for _ in range(100000):
                try:
                    taken = sub.handle.take_message(sub.msg_type, sub.raw)
                except Exception:  # noqa: BLE001 -- the middleware may be gone at shutdown
                    break
                if taken is None:
                    break
                self._on_message(name, taken[0], taken[1])

    def run_metadata(self) -> dict[str, str]:
        """The ``afti_fcs`` metadata record: run description, gains, failure, detection, counts."""
        out = self._run_description()
        for kind, values in self._status.get(topics.GAINS.name, {}).items():
            for key in ("case_id", "flight_condition", "maneuver", "sampling_time_s", "integrator_policy"):
                if key in values and not out.get(key):
                    out[key] = values[key]
            for key in ("K0", "K1", "alpha_bar", "epsilon", "sigma", "effective_stamp_ns"):
                if key in values:
                    out[f"{kind}.{key}"] = values[key]
        for values in self._status.get(topics.FAILURE.name, {}).values():
            for key in ("surface", "failure_type", "time_s", "source"):
                if key in values:
                    out[f"failure.{key}"] = values[key]
            if "time_s" in values:
                out["failure_time_s"] = values["time_s"]
        if self._writer is not None:
            out["message_counts"] = dict(sorted(self._writer.counts.items()))
        out["stopped_ns"] = time.time_ns()
        return metadata_json(out)

    def finish(self) -> None:
        """Drain, then write the summary and metadata and close the file (idempotent)."""
        writer = self._writer
        if writer is None or writer.finished:
            return
        self._drain()
        writer.finish(self.run_metadata())
        total = sum(writer.counts.values())
        print(f"recorder_node: wrote {self.output_path} ({total} messages)", file=sys.stderr, flush=True)

    def destroy_node(self) -> None:
        """Finish the file before the node goes (run_node calls this on SIGINT/SIGTERM)."""
        try:
            self.finish()
        finally:
            super().destroy_node()


def main(args: list[str] | None = None) -> int:
    """Console script ``recorder_node``."""
    return run_node(RecorderNode, "recorder_node", args)


if __name__ == "__main__":
    sys.exit(main())
