"""Conformance of the written MCAP to rosbag2's MCAP storage plugin, and independent reading."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest_data import batch_recording
from mcap.reader import make_reader
from rclpy.serialization import deserialize_message
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore
from sensor_msgs.msg import JointState

from afti_fcs.core.errors import ConfigError
from afti_fcs.nodes import topics
from afti_fcs.nodes.messages import joint_state
from afti_fcs.recording.batch import serialize
from afti_fcs.recording.reader import message_class, open_recording
from afti_fcs.recording.schemas import DELIMITER, message_definition, type_hash
from afti_fcs.recording.writer import FlushPolicy, Rosbag2McapWriter


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> Path:
    path, _ = batch_recording(tmp_path_factory.mktemp("rec"), "healthy", failure_time_s=1.0)
    return path


def check_rosbag2_conformance(path: Path) -> None:
    """Every rosbag2 MCAP property of the issue, on one finished file."""
    with path.open("rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert summary is not None, "finished file must have a summary"
        for schema in summary.schemas.values():
            assert schema.encoding == "ros2msg"
            pkg, ns, name = schema.name.split("/")
            assert ns == "msg"
            assert schema.data.decode() == message_definition(schema.name)
        for channel in summary.channels.values():
            assert channel.message_encoding == "cdr"
            qos = yaml.safe_load(channel.metadata["offered_qos_profiles"])
            assert isinstance(qos, list) and qos
            assert {"history", "depth", "reliability", "durability", "deadline", "lifespan", "liveliness"} <= set(
                qos[0]
            )
            assert channel.metadata.get("topic_type_hash", "").startswith("RIHS01_")
        assert summary.chunk_indexes, "chunked"
        for index in summary.chunk_indexes:
            assert index.message_index_offsets, "every chunk has message indexes"
        assert summary.statistics.message_count > 0
        # time-ordered read relies on the message indexes
        times = [m.log_time for _s, _c, m in reader.iter_messages(log_time_order=True)]
        assert times == sorted(times) and len(times) == summary.statistics.message_count
        for _s, _c, m in reader.iter_messages():
            assert m.publish_time > 0 or m.log_time == 0
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    bag = yaml.safe_load(meta["rosbag2"]["serialized_metadata"])
    assert bag["storage_identifier"] == "mcap" and bag["version"] == 9
    assert bag["message_count"] == summary.statistics.message_count
    assert {t["topic_metadata"]["name"] for t in bag["topics_with_message_count"]} == {
        c.topic for c in summary.channels.values()
    }
    assert "afti_fcs" in meta and meta["afti_fcs"]["package_version"]
    # chunk CRCs present
    from mcap.stream_reader import StreamReader

    with path.open("rb") as fh:
        chunks = [r for r in StreamReader(fh, emit_chunks=True).records if type(r).__name__ == "Chunk"]
    assert chunks and all(c.uncompressed_crc != 0 for c in chunks)


def test_batch_recording_conforms_to_rosbag2_mcap(recorded):
    check_rosbag2_conformance(recorded)


def test_rosbags_reads_every_message(recorded):
    check_rosbags_reads(recorded)


def check_rosbags_reads(path: Path) -> int:
    store = get_typestore(Stores.ROS2_JAZZY)
    n = 0
    with Reader(path) as reader:
        for conn in reader.connections:
            assert conn.msgtype in {"sensor_msgs/msg/JointState", "diagnostic_msgs/msg/DiagnosticArray",
                                    "std_msgs/msg/Header", "rosgraph_msgs/msg/Clock"}  # fmt: skip
        for conn, _t, raw in reader.messages():
            msg = store.deserialize_cdr(raw, conn.msgtype)
            ours = deserialize_message(raw, message_class(conn.msgtype))
            if conn.msgtype == "sensor_msgs/msg/JointState":
                assert list(msg.name) == list(ours.name)
                np.testing.assert_array_equal(msg.position, np.asarray(ours.position))
            n += 1
    assert n == sum(open_recording(path).counts().values())
    return n


def test_schema_text_follows_rosbag2_order():
    text = message_definition("diagnostic_msgs/msg/DiagnosticArray")
    headers = [line for line in text.splitlines() if line.startswith("MSG: ")]
    # depth first, each level's dependencies sorted (rosbag2's std::set)
    assert headers == ["MSG: diagnostic_msgs/DiagnosticStatus", "MSG: diagnostic_msgs/KeyValue",
                       "MSG: std_msgs/Header", "MSG: builtin_interfaces/Time"]  # fmt: skip
    assert f"\n{DELIMITER}\nMSG: std_msgs/Header\n" in text
    assert type_hash("sensor_msgs/msg/JointState").startswith("RIHS01_")


def test_unknown_type_is_one_clear_error():
    with pytest.raises(ConfigError, match="no .msg definition of nope_msgs/msg/Nothing"):
        message_definition("nope_msgs/msg/Nothing")


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def _sample(k: int) -> bytes:
    return serialize(topics.MEASUREMENT.type_name, joint_state(k * 20_000_000, ["a", "b"], [float(k), 2.0 * k]))


def test_flush_period_closes_chunks_and_unfinished_file_is_readable(tmp_path):
    clock = FakeClock()
    path = tmp_path / "killed.mcap"
    writer = Rosbag2McapWriter(path, policy=FlushPolicy(chunk_size_bytes=1 << 20, flush_period_s=0.25), monotonic=clock)
    writer.add_topic(topics.MEASUREMENT.name, topics.MEASUREMENT.type_name, [topics.MEASUREMENT.qos])
    for k in range(100):  # 2 s at 50 Hz
        clock.t = k * 0.02
        writer.write(topics.MEASUREMENT.name, _sample(k), log_time_ns=k * 20_000_000, publish_time_ns=k * 20_000_000)
    # a SIGKILL now: no summary; the open chunk (< 0.25 s of messages) is lost
    rec = open_recording(path)
    assert not rec.finished and "not finish" in rec.note
    assert writer.flushes >= 7  # 2 s / 0.25 s
    assert 100 - 13 <= len(rec.messages) < 100  # at most one flush period (12.5 samples) lost
    got = [deserialize_message(m.data, JointState).position[0] for m in rec.messages]
    assert got == [float(k) for k in range(len(got))]
    writer.close()


def test_truncated_mid_chunk_reads_complete_chunks(tmp_path, recorded):
    data = recorded.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    rec = open_recording(cut)
    full = open_recording(recorded)
    assert not rec.finished
    assert 0 < len(rec.messages) < len(full.messages)
    assert [m.data for m in rec.messages] == [m.data for m in full.messages[: len(rec.messages)]]


def test_flush_policy_rejects_nonsense():
    with pytest.raises(ConfigError, match="flush period"):
        FlushPolicy(flush_period_s=0.0)
