"""Write a rosbag2-compatible MCAP file from already-serialized (CDR) messages.

The file follows rosbag2's MCAP storage plugin (``rosbag2_storage_mcap``, Jazzy):
header profile ``ros2``; one schema per type named ``pkg/msg/Type`` with encoding
``ros2msg`` and the full ``.msg`` text (:mod:`afti_fcs.recording.schemas`); one
channel per topic with message encoding ``cdr`` and metadata
``offered_qos_profiles`` (YAML, rosbag2 metadata version 9 spelling) and
``topic_type_hash``; chunks with CRCs and message indexes; on :meth:`finish`, the
summary (schemas, channels, statistics, chunk and metadata indexes) and a
metadata record ``rosbag2`` holding ``serialized_metadata`` (the bag metadata
YAML), as rosbag2 writes it at close.

Use it as a context manager (``with Rosbag2McapWriter(path) as writer:``): the
file is finished when the block ends, normally or by an exception. On an
exception the file is still finished (summary and ``rosbag2`` record, so what
was written reads through the index like any finished recording), with an extra
metadata record ``afti_fcs_abort`` naming the exception, and the exception
propagates. :meth:`Rosbag2McapWriter.close` instead leaves the file as a crash
would (no summary); a closed writer is not finished on exit.

Crash safety: a chunk is closed and handed to the operating system when it
reaches ``chunk_size_bytes``, or when ``flush_period_s`` has passed since the
open chunk's first message on either clock: wall time, or the simulated time
the caller passes with each message (``sim_time_ns``: in lockstep the flight
runs several times faster than real time, so a wall-clock period alone would
hold several periods of flight). A SIGKILL then loses at most the open chunk:
less than one flush period of flight in either mode; the complete chunks before
it stay readable (:func:`afti_fcs.recording.reader.open_recording`,
:func:`afti_fcs.recording.repair.recover`).

A full disk (or any other write error): the write raises
:class:`RecordingWriteError`, one line; :meth:`Rosbag2McapWriter.finish` then
finishes the file in place as far as it got
(:func:`afti_fcs.recording.repair.finish_in_place`: the half-written record is
cut off, the summary appended; if even that does not fit, the last chunks are
dropped to make room) and raises :class:`RecordingWriteError` saying what the
file holds.
"""

from __future__ import annotations

import contextlib
import io
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType

import yaml
from mcap.writer import CompressionType, Writer

from afti_fcs import __version__
from afti_fcs.core.errors import AftiError, ConfigError
from afti_fcs.recording.layout import (
    MCAP_MAGIC,
    ROS_DISTRO,
    ROSBAG2_METADATA,
    ROSBAG2_VERSION,
    Opener,
    TopicCount,
    open_raw,
    rosbag2_metadata,
)
from afti_fcs.recording.schemas import message_definition, type_hash
from afti_fcs.wire.records import RunMetadata

__all__ = [
    "ABORT_METADATA", "MCAP_MAGIC", "ROSBAG2_VERSION", "ROS_DISTRO", "RUN_COMPLETE", "RUN_METADATA",
    "SAMPLES_EXPECTED", "SAMPLES_RECORDED", "FlushPolicy",
    "RecordingWriteError", "Rosbag2McapWriter", "qos_dicts", "qos_yaml",
]  # fmt: skip

RUN_METADATA = RunMetadata.RECORD_NAME
"""Name of the MCAP metadata record describing the run (flight condition, gains, failure...)."""

ABORT_METADATA = "afti_fcs_abort"
"""Name of the metadata record of a file finished by an exception (key ``error``: type and message)."""

RUN_COMPLETE = "run_complete"
"""Key of the recorder's run metadata: ``true`` once it heard the plant's run_complete event, else ``false``."""
SAMPLES_RECORDED = "samples_recorded"
"""Key of the recorder's run metadata: the /afti/measurement samples it recorded."""
SAMPLES_EXPECTED = "samples_expected"
"""Key of the recorder's run metadata: the samples the run was to have (the run_complete event's count, else the
lockstep tick's last sample + 1); absent when nothing said."""

_COMPRESSION = {"none": CompressionType.NONE, "zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4}
_MESSAGE_OVERHEAD = 1 + 8 + 2 + 4 + 8 + 8  # opcode, length, channel, sequence, log and publish time


class RecordingWriteError(AftiError):
    """Writing a recording failed (disk full, I/O error); the message says what the file holds."""


@dataclass(frozen=True)
class FlushPolicy:
    """When the open chunk is closed and written out.

    Attributes
    ----------
    chunk_size_bytes : int
        Close the chunk once it holds about this many bytes of messages.
    flush_period_s : float
        Close the chunk this long after its first message in wall time (s), or
        once the simulated time (the ``sim_time_ns`` passed with the messages) is
        this far past the newest instant the file already holds, whichever comes
        first: an unfinished file then misses less than this much of the flight.
    """

    chunk_size_bytes: int = 256 * 1024
    flush_period_s: float = 0.25

    def __post_init__(self) -> None:
        if self.chunk_size_bytes < 1024:
            raise ConfigError(f"chunk size must be >= 1024 bytes, found {self.chunk_size_bytes}")
        if not self.flush_period_s > 0.0:
            raise ConfigError(f"flush period must be > 0 s, found {self.flush_period_s!r}")


def _duration(value) -> dict[str, int]:
    ns = int(getattr(value, "nanoseconds", value))
    sec, nsec = divmod(ns, 1_000_000_000)
    return {"sec": sec, "nsec": nsec}


def _policy(value) -> str:
    return value.name.lower() if hasattr(value, "name") else str(value).lower()


def qos_dicts(profiles: Iterable) -> list[dict[str, object]]:
    """Rclpy QoS profiles as rosbag2 (metadata version 9) writes them."""
    out = []
    for p in profiles:
        if isinstance(p, Mapping):
            out.append(dict(p))
            continue
        out.append(
            {
                "history": _policy(p.history),
                "depth": int(p.depth),
                "reliability": _policy(p.reliability),
                "durability": _policy(p.durability),
                "deadline": _duration(p.deadline),
                "lifespan": _duration(p.lifespan),
                "liveliness": _policy(p.liveliness),
                "liveliness_lease_duration": _duration(p.liveliness_lease_duration),
                "avoid_ros_namespace_conventions": bool(p.avoid_ros_namespace_conventions),
            }
        )
    return out


def qos_yaml(profiles: Iterable) -> str:
    """The ``offered_qos_profiles`` channel metadata: YAML of :func:`qos_dicts`."""
    return yaml.safe_dump(qos_dicts(profiles), default_flow_style=False, sort_keys=False).strip()


@dataclass
class _Channel:
    id: int
    topic: str
    type_name: str
    qos: str
    type_hash: str
    count: int = 0


class Rosbag2McapWriter:
    """Chunked MCAP writer in rosbag2's layout, taking serialized messages.

    A context manager: ``with Rosbag2McapWriter(path) as writer:`` finishes the file
    at the end of the block (see the module docstring for an exception).

    Parameters
    ----------
    path : str or Path
        Output file (created or truncated).
    policy : FlushPolicy
        Chunk size and flush period.
    compression : str
        ``none`` (rosbag2's default, and the most robust to a crash), ``zstd`` or ``lz4``.
    monotonic : callable
        Clock of the wall flush period (s); injectable for tests.
    opener : callable
        ``opener(path, mode)`` -> unbuffered binary file (:data:`~afti_fcs.recording.layout.Opener`);
        injectable for tests (a disk that fills up).
    """

    def __init__(
        self,
        path: str | Path,
        *,
        policy: FlushPolicy | None = None,
        compression: str = "none",
        monotonic: Callable[[], float] = time.monotonic,
        opener: Opener = open_raw,
    ) -> None:
        if compression not in _COMPRESSION:
            raise ConfigError(f"compression must be one of {', '.join(_COMPRESSION)}; found '{compression}'")
        self.path = Path(path)
        self.policy = policy or FlushPolicy()
        self._period_ns = int(round(self.policy.flush_period_s * 1e9))
        self._monotonic = monotonic
        self._opener = opener
        self._raw = opener(self.path, "wb")
        self._file = io.BufferedWriter(self._raw)  # closed in finish()/close()
        self._writer = Writer(
            self._file, chunk_size=self.policy.chunk_size_bytes, compression=_COMPRESSION[compression]
        )
        self._writer.start(profile="ros2", library=f"afti_fcs/{__version__} rosbag2_storage_mcap-compatible")
        self._file.flush()
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, _Channel] = {}
        self._pending_bytes = 0
        self._last_flush = self._monotonic()
        # The simulated-time flush counts from what the file holds, not from the open chunk's first
        # message: that one may already be a sample past it (a chunk opened by the next measurement
        # held 0.26 s of flight at a 0.25 s period).
        self._sim_held_ns: int | None = None  # the newest simulated instant in the file (or the first one given)
        self._sim_latest_ns: int | None = None  # the newest simulated instant written
        self._first_ns: int | None = None
        self._last_ns: int | None = None
        self._finished = False
        self._closed = False
        self._error: OSError | None = None
        self._error_text = ""
        self._persisted: dict[str, int] | None = None  # after a write error: the messages the file holds
        self.salvage = None
        """After a write error, what :meth:`finish` made of the file (a :class:`~afti_fcs.recording.repair.Salvage`)."""
        self.flushes = 0

    def __enter__(self) -> Rosbag2McapWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        """Finish the file (unless finished or closed already); an exception propagates."""
        if self._finished or self._closed:
            return
        if exc is None:
            self.finish()
            return
        # What was written stays readable through the index; the abort record says why the
        # run metadata may be missing. The block's exception matters more than a failed summary.
        try:
            if self._error is None:
                self.add_metadata(ABORT_METADATA, {"error": f"{type(exc).__name__}: {exc}"})
            self.finish()
        except RecordingWriteError as err:
            if err is not exc:
                exc.add_note(str(err))
        except Exception as err:
            exc.add_note(f"{self.path}: left unfinished ({type(err).__name__}: {err})")
            with contextlib.suppress(Exception):
                self.close()

    @property
    def finished(self) -> bool:
        """True once :meth:`finish` has written the summary."""
        return self._finished

    @property
    def failed(self) -> str:
        """Why writing failed ('' while it has not)."""
        return self._error_text

    @property
    def counts(self) -> dict[str, int]:
        """Messages written so far, per topic (after a write error: those the file holds)."""
        if self.salvage is not None:
            return dict(self.salvage.counts)
        if self._persisted is not None:
            return dict(self._persisted)
        return {c.topic: c.count for c in self._channels.values()}

    def has_topic(self, topic: str) -> bool:
        """True when ``topic`` has a channel."""
        return topic in self._channels

    def _fail(self, exc: OSError) -> RecordingWriteError:
        """Remember the write error, let go of the file, and say so (one line)."""
        if self._error is None:
            self._error = exc
            total = sum(c.count for c in self._channels.values())
            self._error_text = f"cannot write {self.path}: {exc.strerror or exc} (after {total} messages)"
            # The buffer holds what did not fit; the file is finished from what reached it (finish()).
            with contextlib.suppress(Exception):
                self._file.close()
            with contextlib.suppress(Exception):
                self._raw.close()
            from afti_fcs.recording.repair import RepairError, scan  # repair builds on the writer's layout

            with contextlib.suppress(RepairError, OSError):
                self._persisted = {topic: n for topic, n in scan(self.path).counts().items() if n}
        return RecordingWriteError(self._error_text)

    def _check_open(self) -> None:
        if self._error is not None:
            raise RecordingWriteError(self._error_text)
        if self._finished or self._closed:
            raise ConfigError(f"{self.path}: the recording is {'finished' if self._finished else 'closed'}")

    def add_topic(self, topic: str, type_name: str, offered_qos: Iterable | str = ()) -> int:
        """Register ``topic`` (schema once per type, then its channel); return the channel id.

        Raises
        ------
        ConfigError
            The topic is registered already, or its type has no installed definition.
        RecordingWriteError
            The file cannot be written (disk full).
        """
        self._check_open()
        if topic in self._channels:
            raise ConfigError(f"topic {topic} is registered twice")
        try:
            if type_name not in self._schemas:
                text = message_definition(type_name)
                self._schemas[type_name] = self._writer.register_schema(type_name, "ros2msg", text.encode("utf-8"))
            qos = offered_qos if isinstance(offered_qos, str) else qos_yaml(offered_qos)
            digest = type_hash(type_name)
            metadata = {"offered_qos_profiles": qos}
            if digest:
                metadata["topic_type_hash"] = digest
            channel_id = self._writer.register_channel(topic, "cdr", self._schemas[type_name], metadata)
        except OSError as exc:
            raise self._fail(exc) from None
        self._channels[topic] = _Channel(channel_id, topic, type_name, qos, digest)
        return channel_id

    def write(
        self,
        topic: str,
        data: bytes,
        *,
        log_time_ns: int,
        publish_time_ns: int,
        sequence: int = 0,
        sim_time_ns: int | None = None,
    ) -> None:
        """Append one serialized message (log time = receive time, publish time = send time).

        ``sim_time_ns`` is the simulated time at which it arrives (the recorder's
        /clock), for the simulated-time flush period; None: wall time only.

        Raises
        ------
        RecordingWriteError
            The file cannot be written (disk full): one line; :meth:`finish` then saves what it can.
        """
        self._check_open()
        channel = self._channels[topic]
        try:
            self._writer.add_message(
                channel_id=channel.id,
                log_time=int(log_time_ns),
                data=bytes(data),
                publish_time=int(publish_time_ns),
                sequence=int(sequence) & 0xFFFFFFFF,
            )
        except OSError as exc:
            raise self._fail(exc) from None
        channel.count += 1
        self._first_ns = log_time_ns if self._first_ns is None else min(self._first_ns, log_time_ns)
        self._last_ns = log_time_ns if self._last_ns is None else max(self._last_ns, log_time_ns)
        self._pending_bytes += len(data) + _MESSAGE_OVERHEAD
        if sim_time_ns is not None:
            self._sim_latest_ns = int(sim_time_ns)
            if self._sim_held_ns is None:
                self._sim_held_ns = self._sim_latest_ns
        self.maybe_flush(sim_time_ns)

    def maybe_flush(self, sim_time_ns: int | None = None) -> bool:
        """Close the open chunk if it is full or a flush period has passed (wall or simulated); True if flushed."""
        if self._pending_bytes == 0:
            self._last_flush = self._monotonic()
            return False
        due = self._pending_bytes >= self.policy.chunk_size_bytes
        due = due or self._monotonic() - self._last_flush >= self.policy.flush_period_s
        if not due and sim_time_ns is not None and self._sim_held_ns is not None:
            elapsed = int(sim_time_ns) - self._sim_held_ns
            due = elapsed >= self._period_ns or elapsed < 0  # < 0: time went back (a new run)
        if not due:
            return False
        self.flush()
        return True

    def flush(self) -> None:
        """Close the open chunk and hand everything written to the operating system."""
        self._check_open()
        try:
            self._writer.flush()
        except OSError as exc:
            raise self._fail(exc) from None
        self._pending_bytes = 0
        self._last_flush = self._monotonic()
        self._sim_held_ns = self._sim_latest_ns
        self.flushes += 1

    def add_metadata(self, name: str, values: Mapping[str, object]) -> None:
        """An MCAP metadata record (values stringified)."""
        self._check_open()
        try:
            self._writer.add_metadata(name, _strings(values))
        except OSError as exc:
            raise self._fail(exc) from None

    def bag_metadata(self) -> dict[str, object]:
        """rosbag2's BagMetadata (version 9) of what was written so far."""
        return yaml.safe_load(self._rosbag2_record()["serialized_metadata"])

    def _rosbag2_record(self) -> dict[str, str]:
        topics = [TopicCount(c.topic, c.type_name, c.qos, c.type_hash, c.count) for c in self._channels.values()]
        start = self._first_ns or 0
        return rosbag2_metadata(self.path.name, topics, start, self._last_ns or start)

    def finish(self, run_metadata: Mapping[str, object] | None = None) -> None:
        """Write the run metadata, the ``rosbag2`` record and the summary, then close the file.

        Idempotent: a second call (the end of a ``with`` block after an explicit
        ``finish``) does nothing.

        Raises
        ------
        RecordingWriteError
            Writing failed (now or before): the file was finished in place as far as it got
            (:attr:`salvage`); the message says what it holds.
        """
        if self._finished or self._closed:
            return  # finished, closed, or already finished in place after a write error (and said so)
        if self._error is None:
            try:
                if run_metadata is not None:
                    self.add_metadata(RUN_METADATA, run_metadata)
                self.add_metadata(ROSBAG2_METADATA, self._rosbag2_record())
                self._writer.finish()
                self._file.close()
                self._finished = True
                return
            except RecordingWriteError:
                pass
            except OSError as exc:
                self._fail(exc)
        from afti_fcs.recording.repair import RepairError, finish_in_place  # repair builds on the writer's layout

        self._closed = True
        records = [(RUN_METADATA, _strings(run_metadata))] if run_metadata is not None else []
        records.append((ABORT_METADATA, {"error": f"{type(self._error).__name__}: {self._error_text}"}))
        try:
            self.salvage = finish_in_place(self.path, records, opener=self._opener)
        except (RepairError, OSError) as exc:
            raise RecordingWriteError(f"{self._error_text}; the file is left as it was ({exc})") from None
        self._finished = self.salvage.finished
        raise RecordingWriteError(f"{self._error_text}; {self.salvage.describe()}")

    def close(self) -> None:
        """Close without a summary (as a crash would leave the file): only for tests and aborts."""
        if not self._finished and not self._closed and self._error is None:
            self._closed = True
            try:
                self._writer.flush()
            finally:
                self._file.close()


def _strings(values: Mapping[str, object]) -> dict[str, str]:
    return {str(k): v if isinstance(v, str) else str(v) for k, v in values.items()}
