"""Read afti_fcs recordings (finished or not) into arrays in the thesis' units.

:func:`open_recording` reads any MCAP file: a finished one through its index
(mcap's seeking reader, CRCs checked), an unfinished one (recorder killed, no
summary) with the non-seeking stream reader up to the last complete record;
``Recording.finished`` says which. :func:`load_run` turns the afti topics into a
:class:`Run`: a :class:`~afti_fcs.core.simulation.SimulationResult` in thesis
units (so the core's analysis and the figures apply unchanged), plus the
controller's loop timing, the run's events and its metadata. ``load_run`` also
reads the CSV written by ``afti-fcs simulate --csv`` (the batch reference).
"""

from __future__ import annotations

import csv
import importlib
import json
import struct
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from mcap.exceptions import McapError
from mcap.reader import SeekingReader
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

from afti_fcs.core.errors import AftiError
from afti_fcs.core.indices import N_SURFACES, ModelKind, OutputVariant, Surface
from afti_fcs.core.models import control_names
from afti_fcs.core.simulation import SimulationResult
from afti_fcs.core.units import (
    OUTPUT_NAMES,
    STATE_NAMES,
    SURFACE_NAMES,
    outputs_from_si,
    states_from_si,
    surfaces_from_si,
)
from afti_fcs.nodes import topics
from afti_fcs.nodes.messages import stamp_ns
from afti_fcs.recording.writer import RUN_METADATA

MCAP_MAGIC = b"\x89MCAP0\r\n"
DEFAULT_PERIOD_S = 0.02
"""The thesis' T, used when a recording carries no gains message."""

_DEG = 180.0 / np.pi
_RUN_TOPICS = (topics.MEASUREMENT.name, topics.STATE.name, topics.SURFACES.name)


class RecordingError(AftiError):
    """A recording is missing, empty, not MCAP, corrupt, or holds none of the afti topics."""


@dataclass(frozen=True)
class RecordedMessage:
    """One message as stored: topic, type, times (ns) and CDR bytes."""

    topic: str
    type_name: str
    log_time_ns: int
    publish_time_ns: int
    sequence: int
    data: bytes


@dataclass
class Recording:
    """Everything an MCAP file holds, messages in log-time order.

    Attributes
    ----------
    finished : bool
        The file has its summary (the recorder finished it); False after a crash.
    note : str
        Why the file is not finished (where reading stopped), '' otherwise.
    channels : dict
        topic -> (type name, channel metadata).
    schemas : dict
        type name -> ros2msg text.
    metadata : dict
        MCAP metadata records by name.
    """

    path: Path
    finished: bool
    note: str
    profile: str
    channels: dict[str, tuple[str, dict[str, str]]]
    schemas: dict[str, str]
    messages: list[RecordedMessage]
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)

    def counts(self) -> dict[str, int]:
        """Messages per topic."""
        out: dict[str, int] = {}
        for m in self.messages:
            out[m.topic] = out.get(m.topic, 0) + 1
        return out

    def on(self, topic: str) -> list[RecordedMessage]:
        """The messages of ``topic``, in log-time order."""
        return [m for m in self.messages if m.topic == topic]

    def decoded(self, topic: str) -> list[tuple[RecordedMessage, object]]:
        """The messages of ``topic`` deserialized with their rclpy type."""
        out = []
        for m in self.on(topic):
            out.append((m, deserialize(m)))
        return out

    def describe(self) -> str:
        """One line: file, finished or not, message count."""
        state = "finished" if self.finished else f"NOT finished ({self.note})"
        return f"{self.path}: {state}, {len(self.messages)} messages on {len(self.counts())} topics"


def message_class(type_name: str):
    """The rclpy message class of ``pkg/msg/Type``."""
    parts = type_name.split("/")
    if len(parts) != 3:
        raise RecordingError(f"unexpected schema name '{type_name}' (expected pkg/msg/Type)")
    try:
        return getattr(importlib.import_module(f"{parts[0]}.{parts[1]}"), parts[2])
    except (ImportError, AttributeError):
        raise RecordingError(f"no Python message type {type_name} is installed") from None


def deserialize(message: RecordedMessage):
    """A stored message as an rclpy message."""
    from rclpy.serialization import deserialize_message  # rclpy's C extension, no init needed

    try:
        return deserialize_message(message.data, message_class(message.type_name))
    except RecordingError:
        raise
    except Exception as exc:  # the C deserializer raises plain exceptions for bad bytes
        raise RecordingError(f"cannot deserialize a {message.type_name} on {message.topic}: {exc}") from None


def _check_file(path: Path) -> None:
    if not path.exists():
        raise RecordingError(f"{path}: no such file")
    if path.is_dir():
        raise RecordingError(f"{path}: is a directory, expected an MCAP file")
    size = path.stat().st_size
    if size == 0:
        raise RecordingError(f"{path}: empty file, expected an MCAP recording")
    with path.open("rb") as fh:
        head = fh.read(len(MCAP_MAGIC))
    if head != MCAP_MAGIC:
        raise RecordingError(f"{path}: not an MCAP file (no MCAP magic at the start)")


def _finished_summary(path: Path) -> bool:
    """True when the file ends with a footer pointing at a summary (the recorder finished it)."""
    with path.open("rb") as fh:
        fh.seek(0, 2)
        size = fh.tell()
        if size < len(MCAP_MAGIC) * 2 + 29:
            return False
        fh.seek(size - len(MCAP_MAGIC))
        if fh.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
            return False
    try:
        with path.open("rb") as fh:
            return SeekingReader(fh).get_summary() is not None
    except (McapError, struct.error, ValueError, EOFError):
        return False


_READ_ERRORS = (McapError, struct.error, ValueError, EOFError, zlib.error, UnicodeDecodeError, KeyError)


def _read_indexed(path: Path) -> Recording:
    channels: dict[str, tuple[str, dict[str, str]]] = {}
    schemas: dict[str, str] = {}
    messages = []
    with path.open("rb") as fh:
        reader = SeekingReader(fh, validate_crcs=True)
        header = reader.get_header()
        summary = reader.get_summary()
        if summary is not None:
            for ch in summary.channels.values():
                sc = summary.schemas.get(ch.schema_id)
                if sc is not None:
                    channels[ch.topic] = (sc.name, dict(ch.metadata))
                    schemas[sc.name] = sc.data.decode("utf-8")
        for schema, channel, msg in reader.iter_messages(log_time_order=True):
            type_name = schema.name if schema is not None else ""
            messages.append(
                RecordedMessage(channel.topic, type_name, msg.log_time, msg.publish_time, msg.sequence, bytes(msg.data))
            )
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    return Recording(path, True, "", header.profile, channels, schemas, messages, metadata)


def _read_stream(path: Path) -> Recording:
    """Read an unfinished file record by record, stopping at the first incomplete one."""
    schemas_by_id: dict[int, Schema] = {}
    channels_by_id: dict[int, Channel] = {}
    messages: list[RecordedMessage] = []
    metadata: dict[str, dict[str, str]] = {}
    profile = ""
    note = "no summary: the recorder did not finish the file"
    with path.open("rb") as fh:
        records: Iterator = StreamReader(fh, validate_crcs=True).records
        while True:
            try:
                record = next(records)
            except StopIteration:
                break
            except _READ_ERRORS:
                note = f"the recorder did not finish the file; read up to byte {fh.tell()} of {path.stat().st_size}"
                break
            if isinstance(record, Schema):
                schemas_by_id[record.id] = record
            elif isinstance(record, Channel):
                channels_by_id[record.id] = record
            elif isinstance(record, Message):
                ch = channels_by_id.get(record.channel_id)
                if ch is None:
                    continue
                sc = schemas_by_id.get(ch.schema_id)
                messages.append(
                    RecordedMessage(
                        ch.topic, sc.name if sc else "", record.log_time, record.publish_time, record.sequence,
                        bytes(record.data),
                    )
                )  # fmt: skip
            elif isinstance(record, Metadata):
                metadata[record.name] = dict(record.metadata)
            elif hasattr(record, "profile"):
                profile = record.profile
    messages.sort(key=lambda m: m.log_time_ns)  # stable: receive order within one instant
    channels = {
        ch.topic: (schemas_by_id[ch.schema_id].name if ch.schema_id in schemas_by_id else "", dict(ch.metadata))
        for ch in channels_by_id.values()
    }
    schemas = {s.name: s.data.decode("utf-8", errors="replace") for s in schemas_by_id.values()}
    return Recording(path, False, note, profile, channels, schemas, messages, metadata)


def open_recording(path: str | Path) -> Recording:
    """Read an MCAP file, finished or not.

    Raises
    ------
    RecordingError
        Missing, empty, not MCAP, or corrupt (one line saying which).
    """
    path = Path(path)
    _check_file(path)
    try:
        if _finished_summary(path):
            return _read_indexed(path)
        return _read_stream(path)
    except _READ_ERRORS as exc:
        raise RecordingError(f"{path}: corrupt MCAP file ({type(exc).__name__}: {exc})") from None


# --- runs -----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Event:
    """One run event (/afti/events): kind, run time (s), values."""

    kind: str
    time_s: float
    values: dict[str, str]


@dataclass
class Run:
    """One run in the thesis' units, from a recording or from the batch simulator.

    Attributes
    ----------
    result : SimulationResult
        Time histories at the samples (``u``, the pseudo-controls, is NaN for
        recordings: no topic carries it; ``w = v - e``).
    timing : dict[str, numpy.ndarray]
        ``t_s`` and TIMING_NAMES per controller sample (empty for batch runs).
    events : list[Event]
        Run events in time order.
    metadata : dict[str, str]
        Run description (the recorder's metadata record, the gains and failure messages).
    finished : bool
        False for a recording the recorder did not finish.
    counts : dict[str, int]
        Messages per topic (empty for CSV input).
    """

    label: str
    source: Path
    kind: str
    result: SimulationResult
    timing: dict[str, np.ndarray]
    events: list[Event]
    metadata: dict[str, str]
    finished: bool = True
    note: str = ""
    counts: dict[str, int] = field(default_factory=dict)

    @property
    def flight_condition(self) -> str:
        """Flight condition name, '' if unknown."""
        return self.metadata.get("flight_condition", "")

    def event_time(self, kind: str) -> float | None:
        """Time (s) of the first event of ``kind``."""
        return next((e.time_s for e in self.events if e.kind == kind), None)


def _status_dict(status) -> dict[str, str]:
    return {kv.key: kv.value for kv in status.values}


def _float(text: str | None) -> float | None:
    try:
        value = float(text) if text is not None else None
    except ValueError:
        return None
    return value if value is not None and np.isfinite(value) else None


def _stamp_ns(msg) -> int:
    return stamp_ns(msg.stamp if hasattr(msg, "stamp") else msg.header.stamp)  # Header itself, or a stamped message


def _vector(msg, names: tuple[str, ...], field_name: str = "position") -> np.ndarray:
    """Entries of a JointState by name (NaN for any missing)."""
    values = list(getattr(msg, field_name))
    index = {n: i for i, n in enumerate(msg.name)}
    return np.array([values[index[n]] if n in index and index[n] < len(values) else np.nan for n in names])


def load_run(path: str | Path, *, label: str | None = None) -> Run:
    """A :class:`Run` from an MCAP recording or an ``afti-fcs simulate --csv`` file.

    Raises
    ------
    RecordingError
        Unreadable file, or none of the expected topics in it.
    """
    path = Path(path)
    if path.suffix.lower() == ".csv":
        return _load_csv(path, label)
    return run_from_recording(open_recording(path), label=label)


def run_from_recording(rec: Recording, *, label: str | None = None) -> Run:
    """Assemble the afti topics of ``rec`` on the sample grid of /afti/measurement."""
    counts = rec.counts()
    present = [t for t in _RUN_TOPICS if counts.get(t)]
    if not present:
        found = ", ".join(sorted(counts)) or "no messages at all"
        unfinished = "" if rec.finished else f" (the file was not finished: {rec.note})"
        raise RecordingError(
            f"{rec.path}: none of the expected topics ({', '.join(_RUN_TOPICS)}) in the file; found: {found}"
            + unfinished
        )
    metadata: dict[str, str] = {}
    for name in (RUN_METADATA + "/start", RUN_METADATA):
        metadata.update(rec.metadata.get(name, {}))
    # Gains: each published set, in receive order; the metadata records the last of each kind.
    gains: list[tuple[int, str]] = []
    for _m, msg in rec.decoded(topics.GAINS.name):
        for status in msg.status:
            values = _status_dict(status)
            gains.append((int(values.get("effective_stamp_ns", _stamp_ns(msg))), status.message))
            for key in ("case_id", "flight_condition", "maneuver", "sampling_time_s", "integrator_policy"):
                if key in values:
                    metadata.setdefault(key, values[key])
            for key in ("K0", "K1", "alpha_bar", "epsilon", "sigma"):
                if key in values:
                    metadata[f"{status.message}.{key}"] = values[key]
    failure_time = _float(metadata.get("failure_time_s"))
    for _m, msg in rec.decoded(topics.FAILURE.name):
        values = status_values = _status_dict(msg.status[0]) if msg.status else {}
        failure_time = _float(values.get("time_s")) if _float(values.get("time_s")) is not None else failure_time
        for key in ("surface", "type", "source"):
            if key in status_values:
                metadata[f"failure.{key}"] = status_values[key]
    period_s = _float(metadata.get("sampling_time_s")) or DEFAULT_PERIOD_S
    period_ns = int(round(period_s * 1e9))

    run_start = rec.decoded(topics.RUN_START.name)
    primary = present[0]
    primary_msgs = rec.decoded(primary)
    t0_ns = _stamp_ns(run_start[0][1]) if run_start else min(_stamp_ns(m) for _r, m in primary_msgs)

    def index(msg) -> int:
        return int(round((_stamp_ns(msg) - t0_ns) / period_ns))

    ks = sorted({index(m) for _r, m in primary_msgs if index(m) >= 0})
    if not ks:
        raise RecordingError(f"{rec.path}: no {primary} sample at or after the run start")
    row = {k: i for i, k in enumerate(ks)}
    n = len(ks)

    def grid(topic: str, names: tuple[str, ...], field_name: str = "position") -> np.ndarray:
        out = np.full((n, len(names)), np.nan)
        for _r, msg in rec.decoded(topic):
            i = row.get(index(msg))
            if i is not None:
                out[i] = _vector(msg, names, field_name)
        return out

    meas = grid(topics.MEASUREMENT.name, OUTPUT_NAMES)
    y = outputs_from_si(meas)
    x = states_from_si(grid(topics.STATE.name, STATE_NAMES))
    deflection = surfaces_from_si(grid(topics.SURFACES.name, SURFACE_NAMES))
    rate = surfaces_from_si(grid(topics.SURFACES.name, SURFACE_NAMES, "velocity"))
    command = surfaces_from_si(grid(topics.ACTUATOR_COMMAND.name, SURFACE_NAMES))
    v = outputs_from_si(grid(topics.REFERENCE.name, OUTPUT_NAMES))
    e = outputs_from_si(grid(topics.ERROR.name, OUTPUT_NAMES))
    z = outputs_from_si(grid(topics.INTEGRATOR.name, OUTPUT_NAMES))
    t_s = np.array(ks, dtype=float) * period_s

    events = []
    for _r, msg in rec.decoded(topics.EVENTS.name):
        for status in msg.status:
            values = _status_dict(status)
            t = _float(values.get("time_s"))
            if t is None:
                t = (_stamp_ns(msg) - t0_ns) / 1e9
            events.append(Event(status.message, t, values))
    events.sort(key=lambda ev: ev.time_s)
    if failure_time is None:
        failure_time = next((ev.time_s for ev in events if ev.kind == "failure_applied"), None)
    reconfig = next((ev.time_s for ev in events if ev.kind == "reconfigured"), None)

    active = np.full(n, ModelKind.HEALTHY.value, dtype=object)
    for eff_ns, kind in sorted(gains):
        if kind in (ModelKind.HEALTHY.value, ModelKind.FAILED.value):
            active[t_s >= (eff_ns - t0_ns) / 1e9 - 1e-9 * period_s] = kind
    if reconfig is None and ModelKind.FAILED.value in active and active[0] == ModelKind.HEALTHY.value:
        reconfig = float(t_s[np.argmax(active == ModelKind.FAILED.value)])

    timing_msgs = rec.decoded(topics.TIMING.name)
    timing: dict[str, np.ndarray] = {}
    if timing_msgs:
        from afti_fcs.nodes.messages import TIMING_NAMES

        timing["t_s"] = np.array([(_stamp_ns(m) - t0_ns) / 1e9 for _r, m in timing_msgs])
        values = np.array([_vector(m, TIMING_NAMES) for _r, m in timing_msgs])
        for j, name in enumerate(TIMING_NAMES):
            timing[name] = values[:, j]

    variant = OutputVariant.ROLL if metadata.get("maneuver") == "roll" else OutputVariant.STANDARD
    result = SimulationResult(
        t_s=t_s, x=x, y=y, v=v, w=v - e, e=e, z=z, u=np.full((n, 6), np.nan), command=command,
        deflection=deflection, rate=rate, active=active,
        control_names={k.value: control_names(k) for k in ModelKind}, variant=variant,
        failure_time_s=failure_time, reconfiguration_time_s=reconfig,
        info={"t0_ns": t0_ns, "period_s": period_s},
    )  # fmt: skip
    kind = metadata.get("mode", "ros")
    return Run(
        label=label or rec.path.stem, source=rec.path, kind=kind, result=result, timing=timing, events=events,
        metadata=metadata, finished=rec.finished, note=rec.note, counts=counts,
    )  # fmt: skip


def _load_csv(path: Path, label: str | None) -> Run:
    """The CSV of ``afti-fcs simulate --csv`` (surfaces in deg, deg/s)."""
    if not path.exists():
        raise RecordingError(f"{path}: no such file")
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError) as exc:
        raise RecordingError(f"{path}: cannot read ({exc})") from None
    if len(rows) < 2:
        raise RecordingError(f"{path}: empty CSV, expected the output of 'afti-fcs simulate --csv'")
    header = rows[0]
    col = {name: i for i, name in enumerate(header)}
    needed = ["t_s"] + [f"x_{s}" for s in STATE_NAMES] + [f"deflection_{s.label}" for s in Surface]
    missing = [c for c in needed if c not in col]
    if missing:
        raise RecordingError(f"{path}: not an 'afti-fcs simulate --csv' file (missing columns {', '.join(missing)})")
    try:
        data = np.array([[float(v) for v in r[:-1]] for r in rows[1:]])
    except (ValueError, IndexError):
        raise RecordingError(f"{path}: non-numeric value in the CSV") from None
    out_names = ("u", "A_np", "q", "A_yp", "p", "r")

    def cols(prefix: str, names) -> np.ndarray:
        return data[:, [col[f"{prefix}_{n}"] for n in names]]

    deg = np.ones(N_SURFACES) / _DEG
    deg[Surface.THRUST] = 1.0
    n = len(data)
    result = SimulationResult(
        t_s=data[:, col["t_s"]], x=cols("x", STATE_NAMES), y=cols("y", out_names), v=cols("v", out_names),
        w=cols("w", out_names), e=cols("e", out_names), z=cols("z", out_names),
        u=data[:, [col[f"ctrl_{i}"] for i in range(6)]], command=np.full((n, N_SURFACES), np.nan),
        deflection=cols("deflection", SURFACE_NAMES) * deg, rate=cols("rate", SURFACE_NAMES) * deg,
        active=np.array([r[-1] for r in rows[1:]], dtype=object),
        control_names={k.value: control_names(k) for k in ModelKind}, variant=OutputVariant.STANDARD,
    )  # fmt: skip
    return Run(label=label or path.stem, source=path, kind="batch", result=result, timing={}, events=[], metadata={})


def metadata_json(values: dict[str, object]) -> dict[str, str]:
    """Metadata values as strings (JSON for anything not a string)."""
    return {k: v if isinstance(v, str) else json.dumps(v) for k, v in values.items()}
