"""Conformance of the written MCAP to rosbag2's MCAP storage plugin, and independent reading."""

from __future__ import annotations

import errno
import io
import os
from pathlib import Path

import pytest
from mcap.reader import make_reader
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from support.recordings import batch_recording, check_rosbag2_conformance, check_rosbags_reads

from afti_fcs.core.errors import ConfigError
from afti_fcs.recording.batch import serialize
from afti_fcs.recording.reader import open_recording
from afti_fcs.recording.repair import SALVAGE_METADATA, recover
from afti_fcs.recording.schemas import DELIMITER, message_definition, type_hash
from afti_fcs.recording.writer import (
    ABORT_METADATA,
    RUN_METADATA,
    FlushPolicy,
    RecordingWriteError,
    Rosbag2McapWriter,
)
from afti_fcs.wire import topics
from afti_fcs.wire.messages import joint_state


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> Path:
    path, _ = batch_recording(tmp_path_factory.mktemp("rec"), "healthy", failure_time_s=1.0)
    return path


def test_batch_recording_conforms_to_rosbag2_mcap(recorded):
    check_rosbag2_conformance(recorded)


def test_rosbags_reads_every_message(recorded):
    check_rosbags_reads(recorded)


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


def _write_samples(writer: Rosbag2McapWriter, n: int) -> None:
    writer.add_topic(topics.MEASUREMENT.name, topics.MEASUREMENT.type_name, [topics.MEASUREMENT.qos])
    for k in range(n):
        writer.write(topics.MEASUREMENT.name, _sample(k), log_time_ns=k * 20_000_000, publish_time_ns=k * 20_000_000)


def test_with_block_finishes_the_file(tmp_path):
    path = tmp_path / "with.mcap"
    with Rosbag2McapWriter(path) as writer:
        _write_samples(writer, 10)
    assert writer.finished
    rec = open_recording(path)
    assert rec.finished and len(rec.messages) == 10
    assert ABORT_METADATA not in rec.metadata
    assert check_rosbags_reads(path) == 10


def test_finish_inside_the_with_block_is_kept(tmp_path):
    # the block's finish(run metadata) writes the summary; the end of the block adds nothing
    path = tmp_path / "finished.mcap"
    with Rosbag2McapWriter(path) as writer:
        _write_samples(writer, 3)
        writer.finish({"case_id": "x"})
        writer.finish({"case_id": "ignored"})  # idempotent
    rec = open_recording(path)
    assert rec.finished and rec.metadata[RUN_METADATA] == {"case_id": "x"}
    assert check_rosbags_reads(path) == 3


def test_exception_in_the_with_block_finishes_the_file_and_propagates(tmp_path):
    path = tmp_path / "aborted.mcap"
    with pytest.raises(RuntimeError, match="boom"):
        with Rosbag2McapWriter(path) as writer:
            _write_samples(writer, 7)
            raise RuntimeError("boom")
    rec = open_recording(path)
    # finished (summary and rosbag2 record) with everything written before the exception, and why
    assert rec.finished and len(rec.messages) == 7
    assert rec.metadata[ABORT_METADATA] == {"error": "RuntimeError: boom"}
    assert RUN_METADATA not in rec.metadata
    assert check_rosbags_reads(path) == 7


def test_failed_finish_after_an_exception_keeps_the_exception(tmp_path):
    # the block raises, then the disk fills up while the summary is written: the block's exception
    # propagates, with a note saying what the file holds (finished in place as far as it got)
    path = tmp_path / "disk_full.mcap"
    disk = SmallDisk()
    with pytest.raises(RuntimeError, match="boom") as caught:
        with Rosbag2McapWriter(path, opener=disk.open) as writer:
            _write_samples(writer, 5)
            writer.flush()
            disk.capacity = path.stat().st_size + 200  # room for the abort record, not for the ~4 kB summary
            raise RuntimeError("boom")
    (note,) = caught.value.__notes__
    assert "No space left on device" in note and "left the file unfinished (no room for the" in note
    rec = open_recording(path)
    assert not rec.finished and len(rec.messages) == 5
    assert rec.metadata[ABORT_METADATA] == {"error": "RuntimeError: boom"}  # written before the disk filled up
    assert recover(path, tmp_path / "recovered.mcap").messages == 5
    assert check_rosbags_reads(tmp_path / "recovered.mcap") == 5


class SmallDisk:
    """A disk with room for ``capacity`` bytes of one file: a write past it writes what fits, then ENOSPC.

    The writer's test seam (``opener``) for a full disk; truncating the file frees room, as on a real one.
    """

    def __init__(self, capacity: int = 1 << 40) -> None:
        self.capacity = capacity
        self.refused = 0

    def open(self, path: Path, mode: str) -> io.FileIO:
        disk = self

        class File(io.FileIO):
            def write(self, data) -> int:
                room = disk.capacity - self.tell()
                if room <= 0:
                    disk.refused += 1
                    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
                return super().write(memoryview(data)[:room])

        return File(path, mode.replace("b", ""))


def _fill(writer: Rosbag2McapWriter, limit: int = 100_000) -> int:
    """Write samples until the disk is full; how many were handed over (the last one's write failed)."""
    writer.add_topic(topics.MEASUREMENT.name, topics.MEASUREMENT.type_name, [topics.MEASUREMENT.qos])
    with pytest.raises(RecordingWriteError, match="cannot write .*: No space left on device") as caught:
        for k in range(limit):
            writer.write(topics.MEASUREMENT.name, _sample(k), log_time_ns=k * 20_000_000, publish_time_ns=k)
    assert "\n" not in str(caught.value)
    return k + 1


def _positions(rec) -> list[float]:
    return [deserialize_message(m.data, JointState).position[0] for m in rec.messages]


def test_disk_full_finishes_the_file_as_far_as_it_got(tmp_path):
    # The disk fills up three quarters into the third 16 kB chunk: cutting that chunk off frees ~12 kB,
    # room for the ~4 kB summary (found from the same file written on a disk with room)
    policy = FlushPolicy(chunk_size_bytes=16384, flush_period_s=100.0)
    with Rosbag2McapWriter(tmp_path / "roomy.mcap", policy=policy) as roomy:
        _write_samples(roomy, 2000)
    with (tmp_path / "roomy.mcap").open("rb") as fh:
        third = make_reader(fh).get_summary().chunk_indexes[2]
    path = tmp_path / "full.mcap"
    disk = SmallDisk(capacity=third.chunk_start_offset + 3 * third.chunk_length // 4)
    writer = Rosbag2McapWriter(path, policy=policy, opener=disk.open)
    accepted = _fill(writer)
    assert writer.failed and disk.refused >= 1
    on_disk = writer.counts[topics.MEASUREMENT.name]  # after the error: what reached the file
    assert 0 < on_disk <= accepted
    with pytest.raises(RecordingWriteError, match=f"finished the file with the {on_disk} messages written before$"):
        writer.finish({"case_id": "x"})
    writer.finish()  # said once; idempotent
    assert path.stat().st_size <= disk.capacity
    rec = open_recording(path)
    assert rec.finished
    # the complete chunks before the failed write: a prefix of what was written, nothing altered
    assert _positions(rec) == [float(k) for k in range(on_disk)]
    assert accepted - on_disk < 16384 // 60  # at most one chunk (~60-byte messages) was in the air
    assert rec.metadata[RUN_METADATA] == {"case_id": "x"}
    assert "No space left on device" in rec.metadata[ABORT_METADATA]["error"]
    assert rec.metadata[SALVAGE_METADATA]["dropped_messages"] == "0"
    check_rosbag2_indexes(path, on_disk)
    assert check_rosbags_reads(path) == on_disk


def test_disk_full_drops_the_last_chunks_when_the_index_does_not_fit(tmp_path):
    # the run metadata (10 kB) does not fit in what the half-written chunk frees: whole trailing chunks go
    path = tmp_path / "full.mcap"
    disk = SmallDisk(capacity=60_000)
    writer = Rosbag2McapWriter(path, policy=FlushPolicy(chunk_size_bytes=2048, flush_period_s=100.0), opener=disk.open)
    _fill(writer)
    on_disk = writer.counts[topics.MEASUREMENT.name]
    with pytest.raises(RecordingWriteError, match="dropped the last") as caught:
        writer.finish({"description": "x" * 10_000})
    salvage = writer.salvage
    assert salvage.finished and salvage.dropped > 0 and salvage.messages + salvage.dropped == on_disk
    assert f"finished the file with the {salvage.messages} messages" in str(caught.value)
    rec = open_recording(path)
    assert rec.finished and _positions(rec) == [float(k) for k in range(salvage.messages)]
    assert rec.metadata[SALVAGE_METADATA]["dropped_messages"] == str(salvage.dropped)
    check_rosbag2_indexes(path, salvage.messages)
    assert check_rosbags_reads(path) == salvage.messages


def test_disk_full_without_room_for_any_index_leaves_a_clean_unfinished_file(tmp_path):
    path = tmp_path / "full.mcap"
    disk = SmallDisk(capacity=20_000)
    writer = Rosbag2McapWriter(path, policy=FlushPolicy(chunk_size_bytes=4096, flush_period_s=100.0), opener=disk.open)
    _fill(writer)
    on_disk = writer.counts[topics.MEASUREMENT.name]
    with pytest.raises(RecordingWriteError, match="left the file unfinished .*no room for the .*afti-fcs recover"):
        writer.finish({"description": "x" * 50_000})
    rec = open_recording(path)
    # cut at the end of its valid data: nothing half-written is left, every complete chunk stays
    assert not rec.finished and "(" not in rec.note.split("valid data ends")[1]
    assert _positions(rec) == [float(k) for k in range(on_disk)]
    assert recover(path, tmp_path / "recovered.mcap").messages == on_disk


def test_flush_period_in_simulated_time(tmp_path):
    # lockstep: simulated time runs 10 x faster than the (frozen) wall clock; a chunk still closes within
    # 0.25 s of flight of what the file holds, so an unfinished file misses less than 0.25 s of it at any instant
    clock = FakeClock()
    path = tmp_path / "lockstep.mcap"
    writer = Rosbag2McapWriter(path, policy=FlushPolicy(chunk_size_bytes=1 << 20, flush_period_s=0.25), monotonic=clock)
    writer.add_topic(topics.MEASUREMENT.name, topics.MEASUREMENT.type_name, [topics.MEASUREMENT.qos])
    n = 101  # 2 s of flight at 50 Hz, t_k = k T
    held, missing = None, []  # the last sample the file holds; what a kill after each sample would lose (s)
    for k in range(n):
        clock.t = k * 0.002
        t_ns = k * 20_000_000
        flushes = writer.flushes
        writer.write(topics.MEASUREMENT.name, _sample(k), log_time_ns=t_ns, publish_time_ns=t_ns, sim_time_ns=t_ns)
        held = k if writer.flushes > flushes else held
        if held is not None:
            missing.append((k - held) * 0.02)
    # the first chunk closes at its first sample >= 0.25 s after its first (samples 0-13), every later one
    # at its first sample >= 0.25 s after the last the file holds: 14-26, 27-39, ..., 79-91
    assert writer.flushes == 7
    assert max(missing) == pytest.approx(0.24)  # a chunk opened at its first message held 0.26 s
    rec = open_recording(path)
    last_s = _positions(rec)[-1] * 0.02
    assert last_s == pytest.approx(1.82) and 2.0 - last_s < 0.25
    writer.close()


def test_flush_period_in_wall_time_without_simulated_time(tmp_path):
    # without sim_time_ns (or with /clock stopped) the wall clock alone closes chunks
    clock = FakeClock()
    writer = Rosbag2McapWriter(
        tmp_path / "w.mcap", policy=FlushPolicy(chunk_size_bytes=1 << 20, flush_period_s=0.25), monotonic=clock
    )
    writer.add_topic(topics.MEASUREMENT.name, topics.MEASUREMENT.type_name, [topics.MEASUREMENT.qos])
    for k in range(10):
        writer.write(topics.MEASUREMENT.name, _sample(k), log_time_ns=k, publish_time_ns=k, sim_time_ns=0)
    assert writer.flushes == 0
    clock.t = 0.25
    assert writer.maybe_flush(0) and writer.flushes == 1
    writer.close()


def test_close_in_the_with_block_leaves_the_file_unfinished(tmp_path):
    # close() simulates a crash; the end of the block must not finish the file behind it
    path = tmp_path / "crashed.mcap"
    with Rosbag2McapWriter(path) as writer:
        _write_samples(writer, 4)
        writer.close()
    assert not writer.finished
    rec = open_recording(path)
    assert not rec.finished and len(rec.messages) == 4


def check_rosbag2_indexes(path: Path, n: int) -> None:
    """The summary of a file finished in place indexes its ``n`` messages as mcap's own writer would."""
    with path.open("rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        summary = reader.get_summary()
        assert summary.statistics.message_count == n
        assert sum(summary.statistics.channel_message_counts.values()) == n
        assert summary.chunk_indexes and all(c.message_index_offsets for c in summary.chunk_indexes)
        times = [m.log_time for _s, _c, m in reader.iter_messages(log_time_order=True)]
        assert len(times) == n and times == sorted(times)
        names = [m.name for m in reader.iter_metadata()]
    assert "rosbag2" in names
