"""Build and check the messages of the afti_fcs graph (see :mod:`afti_fcs.wire.topics`).

Builders take SI values; readers check names, length and finiteness and raise
:class:`~afti_fcs.core.errors.MessageError` with what was expected and found,
so a node can warn and keep its last valid value.
"""

from __future__ import annotations

import math
import operator
import struct
from collections.abc import Mapping, Sequence

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Header

from afti_fcs.core.errors import MessageError
from afti_fcs.core.plausible import OUTPUT_BOUNDS, STATE_RATE_BOUNDS
from afti_fcs.core.units import OUTPUT_NAMES, STATE_NAMES, outputs_to_si, states_to_si

MEASUREMENT_NAMES: tuple[str, ...] = OUTPUT_NAMES + tuple(f"d_{s}" for s in STATE_NAMES)
"""Entries of /afti/measurement: the six outputs y, then the eight state rates x1_dot."""

MEASUREMENT_BOUNDS_SI = np.concatenate([outputs_to_si(OUTPUT_BOUNDS), states_to_si(STATE_RATE_BOUNDS)])
"""Beyond these a /afti/measurement entry is junk, not flight (afti_fcs.core.plausible): rejected like NaN."""

_MEASUREMENT_TO_SI = np.concatenate(
    [outputs_to_si(np.ones(len(OUTPUT_NAMES))), states_to_si(np.ones(len(STATE_NAMES)))]
)
"""SI per thesis unit of each /afti/measurement entry."""


def measurement_from_si(values_si: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(y, x1_dot) in the thesis' units from a /afti/measurement's entries (SI).

    One division for both (on the controller's critical path each numpy call counts);
    the same numbers as outputs_from_si and states_from_si of the two parts.
    """
    thesis = np.asarray(values_si, dtype=float) / _MEASUREMENT_TO_SI
    return thesis[: len(OUTPUT_NAMES)], thesis[len(OUTPUT_NAMES) :]


TIMING_NAMES: tuple[str, ...] = ("period_s", "compute_s", "latency_s", "overrun")
"""Entries of /afti/controller/timing."""

_NS = 1_000_000_000
_STAMP_END = 12  # CDR bytes: 4 of encapsulation, then the header stamp (sec int32, nanosec uint32)


def to_time(stamp_ns: int) -> Time:
    """builtin_interfaces/Time from integer nanoseconds."""
    sec, nanosec = divmod(int(stamp_ns), _NS)
    return Time(sec=sec, nanosec=nanosec)


def stamp_ns(stamp: Time) -> int:
    """Integer nanoseconds of a builtin_interfaces/Time."""
    return int(stamp.sec) * _NS + int(stamp.nanosec)


def header(stamp_ns_: int, frame_id: str = "") -> Header:
    """A std_msgs/Header at ``stamp_ns_``."""
    return Header(stamp=to_time(stamp_ns_), frame_id=frame_id)


def joint_state(
    stamp_ns_: int,
    names: Sequence[str],
    position: Sequence[float] | np.ndarray,
    velocity: Sequence[float] | np.ndarray | None = None,
    frame_id: str = "",
) -> JointState:
    """A JointState used as a stamped, named vector (SI values)."""
    msg = JointState(header=header(stamp_ns_, frame_id))
    msg.name = list(names)
    msg.position = np.asarray(position, dtype=float).tolist()
    if velocity is not None:
        msg.velocity = np.asarray(velocity, dtype=float).tolist()
    return msg


class JointStateEncoder:
    """sensor_msgs/JointState with fixed names and frame, packed straight to CDR bytes.

    The per-sample streams have the same names every sample, so everything but
    the stamp and the values is encoded once; ``Publisher.publish`` sends the
    bytes as they are (rclpy's raw publish). That halves the cost of a publish
    on the loop's critical path (about 80 -> 35 us here: building the message
    object and converting its 14 name strings is most of it). The bytes are
    plain little-endian CDR (XCDR1, what rmw_fastrtps sends): every reader
    decodes them as the message :func:`joint_state` builds.

    Parameters
    ----------
    names : sequence of str
        The entry names, in order.
    frame_id : str
        The header's frame_id.
    velocity : bool
        Whether the message carries a velocity per entry (else velocity is empty).
    """

    _ENCAPSULATION = b"\x00\x01\x00\x00"  # CDR, little endian, no options

    def __init__(self, names: Sequence[str], frame_id: str = "", *, velocity: bool = False) -> None:
        self.n = len(names)
        self.velocity = velocity
        body = bytearray(8)  # the stamp, filled per message; offsets below count from the body's start
        self._append_string(body, frame_id)
        self._append_count(body, self.n)
        for name in names:
            self._append_string(body, name)
        self._append_count(body, self.n)
        self._pad(body, 8)
        self._position_at = len(body)
        body += bytes(8 * self.n)
        self._append_count(body, self.n if velocity else 0)
        if velocity:
            self._pad(body, 8)
            self._velocity_at = len(body)
            body += bytes(8 * self.n)
        self._append_count(body, 0)  # effort: empty
        self._template = bytes(body)

    @property
    def positions_at(self) -> int:
        """Where the positions start in the encoded bytes (after the 4 bytes of encapsulation)."""
        return len(self._ENCAPSULATION) + self._position_at

    @staticmethod
    def _pad(buf: bytearray, alignment: int) -> None:
        buf += bytes(-len(buf) % alignment)

    @classmethod
    def _append_count(cls, buf: bytearray, count: int) -> None:
        cls._pad(buf, 4)
        buf += struct.pack("<I", count)

    @classmethod
    def _append_string(cls, buf: bytearray, text: str) -> None:
        data = text.encode("utf-8") + b"\x00"
        cls._append_count(buf, len(data))
        buf += data

    def encode(
        self,
        stamp_ns_: int,
        position: Sequence[float] | np.ndarray,
        velocity: Sequence[float] | np.ndarray | None = None,
    ) -> bytes:
        """The serialized message at ``stamp_ns_`` with these values (SI)."""
        body = bytearray(self._template)
        sec, nanosec = divmod(int(stamp_ns_), _NS)
        struct.pack_into("<iI", body, 0, sec, nanosec)
        values = np.asarray(position, dtype="<f8")
        if values.shape != (self.n,):
            raise ValueError(f"expected {self.n} position values, found {values.size}")
        body[self._position_at : self._position_at + 8 * self.n] = values.tobytes()
        if self.velocity:
            rates = np.asarray(velocity, dtype="<f8")
            if rates.shape != (self.n,):
                raise ValueError(f"expected {self.n} velocity values, found {rates.size}")
            body[self._velocity_at : self._velocity_at + 8 * self.n] = rates.tobytes()
        return self._ENCAPSULATION + bytes(body)


def read_vector(
    msg: JointState,
    names: Sequence[str],
    *,
    topic: str,
    field: str = "position",
    allow_nan: bool = False,
    bounds: np.ndarray | None = None,
) -> np.ndarray:
    """The ``field`` of ``msg`` as an array, after checking it.

    ``bounds``: the largest plausible magnitude of each entry, in the message's
    units (SI; :mod:`afti_fcs.core.plausible`); None: any finite value.

    Raises
    ------
    MessageError
        Wrong names, wrong length, (unless ``allow_nan``) a NaN/inf entry, or an entry beyond its bound.
    """
    values = list(getattr(msg, field))
    if len(values) != len(names):
        raise MessageError(f"{topic}: expected {len(names)} {field} values, found {len(values)}")
    if list(msg.name) != list(names):
        raise MessageError(f"{topic}: expected names {list(names)}, found {list(msg.name)}")
    return _checked(np.asarray(values, dtype=float), names, topic, field, allow_nan, bounds)


def _checked(
    array: np.ndarray, names: Sequence[str], topic: str, field: str, allow_nan: bool, bounds: np.ndarray | None
) -> np.ndarray:
    """``array`` if finite (unless ``allow_nan``) and within ``bounds``; else MessageError naming the entry."""
    if not allow_nan and not np.all(np.isfinite(array)):
        bad = [n for n, v in zip(names, array) if not np.isfinite(v)]
        raise MessageError(f"{topic}: non-finite {field} for {', '.join(bad)}")
    if bounds is not None:
        beyond = np.abs(array) > bounds
        if np.any(beyond):
            i = int(np.argmax(beyond))
            raise MessageError(
                f"{topic}: implausible {field} for {names[i]}: {array[i]:.6g} (beyond +-{bounds[i]:.6g}, SI)"
            )
    return array


def cdr_stamp_ns(data: bytes) -> int | None:
    """The leading builtin_interfaces/Time of a CDR message (ns), without deserializing it.

    That is the header stamp of a stamped message (JointState, Header) and the
    ``clock`` of rosgraph_msgs/Clock: each starts with sec (int32) and nanosec
    (uint32) right after the 4-byte encapsulation header, whose second byte is
    odd for little-endian.
    """
    if len(data) < 12:
        return None
    sec, nanosec = struct.unpack_from("<iI" if data[1] & 1 else ">iI", data, 4)
    return sec * _NS + nanosec


class VectorReader:
    """Reads a per-sample JointState vector (its stamp and positions) from its CDR bytes, as read_vector would.

    The graph's own senders pack these messages with :class:`JointStateEncoder`,
    so their bytes have its template's layout (names, frame_id, no velocity or
    effort) and the reader takes the stamp and positions straight from them:
    about 5 us instead of 27 us for a measurement here, where rclpy's
    deserialization builds the message objects and 14 name strings. Bytes of
    any other layout (another frame_id, velocities, other names) are
    deserialized and checked by :func:`read_vector`; so what is accepted, and
    every error, is the same either way.

    Parameters
    ----------
    names : sequence of str
        The expected entries, in order.
    topic : str
        The topic, for the errors.
    frame_id : str
        The frame its senders stamp (a message with another still reads, by the slow path).
    bounds : numpy.ndarray, optional
        The largest plausible magnitude of each entry (SI), as for :func:`read_vector`.
    """

    def __init__(
        self, names: Sequence[str], *, topic: str, frame_id: str = "", bounds: np.ndarray | None = None
    ) -> None:
        self.names = tuple(names)
        self.topic = topic
        self.bounds = bounds
        layout = JointStateEncoder(names, frame_id)
        template = layout.encode(0, np.zeros(layout.n))
        self._size = len(template)
        self._positions_at = layout.positions_at
        self._positions_end = self._positions_at + 8 * layout.n
        self._encapsulation = template[:4]
        self._fixed = template[_STAMP_END : self._positions_at]  # frame_id, names, the counts
        self._tail = template[self._positions_end :]  # the empty velocity and effort
        if bounds is not None and len(bounds) != layout.n:
            raise ValueError(f"{topic}: {len(bounds)} bounds for {layout.n} entries")
        self._unpack = struct.Struct(f"<{layout.n}d").unpack_from
        self._limits = [math.inf] * layout.n if bounds is None else [float(b) for b in bounds]
        self.reads = 0
        self.direct_reads = 0  # of them, straight from the bytes (the graph's own senders'; /diagnostics says both)

    def stamp_of(self, message: bytes | JointState) -> int | None:
        """The header stamp (ns) of ``message`` (CDR bytes or a JointState); None if the bytes are no JointState.

        For the report of a rejected message: the sample it was meant for.
        """
        if isinstance(message, JointState):
            return stamp_ns(message.header.stamp)
        if isinstance(message, bytes) and self._fits(message):
            return cdr_stamp_ns(message)
        try:
            return stamp_ns(deserialize_message(bytes(message), JointState).header.stamp)
        except Exception:  # noqa: BLE001 -- rclpy raises a bare RuntimeError on bytes it cannot parse
            return None

    def read(self, message: bytes | JointState) -> tuple[int, np.ndarray]:
        """(stamp ns, positions) of ``message`` (CDR bytes as taken raw, or a JointState), checked.

        Raises
        ------
        MessageError
            As :func:`read_vector`; or bytes that are no JointState.
        """
        self.reads += 1
        if isinstance(message, bytes) and self._fits(message):
            self.direct_reads += 1
            # Checked as Python floats, one array made: on the loop's critical path, with the caches
            # cold after 20 ms idle, each numpy call costs 20-60 us (read went 210 -> 60 us here).
            values = self._unpack(message, self._positions_at)
            if not all(map(math.isfinite, values)) or not all(map(operator.le, map(abs, values), self._limits)):
                _checked(np.array(values), self.names, self.topic, "position", False, self.bounds)  # raises
            return cdr_stamp_ns(message), np.array(values)
        if not isinstance(message, JointState):
            try:
                message = deserialize_message(bytes(message), JointState)
            except Exception as exc:  # rclpy raises a bare RuntimeError on bytes it cannot parse
                raise MessageError(f"{self.topic}: not a sensor_msgs/JointState ({exc})") from None
        values = read_vector(message, self.names, topic=self.topic, bounds=self.bounds)
        return stamp_ns(message.header.stamp), values

    def _fits(self, data: bytes) -> bool:
        """The bytes have the template's layout (anything but the stamp and the positions equal)."""
        return (
            len(data) == self._size
            and data[:4] == self._encapsulation
            and data[_STAMP_END : self._positions_at] == self._fixed
            and data[self._positions_end :] == self._tail
        )


def diagnostic_array(
    stamp_ns_: int,
    name: str,
    message: str,
    values: Mapping[str, object],
    *,
    level: bytes = DiagnosticStatus.OK,
    hardware_id: str = "afti_f16",
    frame_id: str = "",
) -> DiagnosticArray:
    """A DiagnosticArray holding one status; values are stringified (floats with repr)."""
    status = DiagnosticStatus(level=level, name=name, message=message, hardware_id=hardware_id)
    status.values = [KeyValue(key=k, value=v if isinstance(v, str) else repr(v)) for k, v in values.items()]
    return DiagnosticArray(header=header(stamp_ns_, frame_id), status=[status])


def status_values(msg: DiagnosticArray) -> dict[str, str]:
    """Key/values of the first status of ``msg`` (empty if none)."""
    if not msg.status:
        return {}
    return {kv.key: kv.value for kv in msg.status[0].values}
