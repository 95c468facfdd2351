"""Typed records of the graph's key/value messages, one definition each.

Every ``diagnostic_msgs/DiagnosticArray`` the graph sends as key/values (the
failure event, the injector's lockstep status (in spans of samples), each gain set, run events,
the controller's readiness) and the recorder's ``afti_fcs`` metadata record is
a frozen dataclass here with ``to_msg`` and ``from_msg`` (``to_metadata`` /
``from_metadata`` for the MCAP record). Senders (the nodes and the batch export)
build the record and publish ``record.to_msg(...)``; readers (the nodes, the
recorder, the run assembly, the tests) call ``from_msg``. So a key is spelt once, and a reader can no longer
look for a key no sender writes.

Values travel as strings (floats with ``repr``, so they round-trip exactly;
matrices as JSON). ``from_msg`` raises :class:`~afti_fcs.core.errors.MessageError`
naming the topic and the missing or malformed key.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from enum import Enum

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from afti_fcs.core.errors import AftiError, MessageError
from afti_fcs.core.failures import FailureKind, FailureMode, failure_at, failure_mode
from afti_fcs.wire import topics
from afti_fcs.wire.messages import diagnostic_array, stamp_ns


class EventKind(str, Enum):
    """The kinds of run event on /afti/events (``DiagnosticStatus.message``)."""

    RUN_START = "run_start"
    FAILURE = "failure"
    FAILURE_APPLIED = "failure_applied"
    FAILURE_DETECTED = "failure_detected"
    RECONFIGURED = "reconfigured"
    COMMAND_TIMEOUT = "command_timeout"
    COMMAND_RESUMED = "command_resumed"
    COMMAND_OVERRUN = "command_overrun"
    INPUT_REJECTED = "input_rejected"
    INTRUDER = "intruder"
    TAKEOVER = "takeover"
    STOOD_DOWN = "stood_down"
    DEPARTED = "departed"
    RUN_COMPLETE = "run_complete"


# -- helpers --------------------------------------------------------------------------------------


def value_text(value: object) -> str:
    """A value as it travels: strings as they are, floats with repr (exact round trip), others via str."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float | np.floating):
        return repr(float(value))
    return str(value)


def _array_msg(
    topic: topics.Topic,
    stamp: int,
    name: str,
    message: str,
    values: Mapping[str, object],
    *,
    level: bytes = DiagnosticStatus.OK,
) -> DiagnosticArray:
    """messages.diagnostic_array for ``topic`` (its frame_id), the values spelt as records spell them (value_text)."""
    texts = {k: value_text(v) for k, v in values.items()}
    return diagnostic_array(stamp, name, message, texts, level=level, frame_id=topic.frame_id)


def _first_status(msg: DiagnosticArray, topic: str) -> DiagnosticStatus:
    if not msg.status:
        raise MessageError(f"{topic}: a DiagnosticArray without a status")
    return msg.status[0]


class _Values:
    """The key/values of one status, read with the topic named in every error."""

    def __init__(self, status: DiagnosticStatus, topic: str) -> None:
        self.values = {kv.key: kv.value for kv in status.values}
        self.topic = topic

    def text(self, key: str) -> str:
        try:
            return self.values[key]
        except KeyError:
            raise MessageError(
                f"{self.topic}: no key '{key}' (keys: {', '.join(sorted(self.values)) or 'none'})"
            ) from None

    def number(self, key: str) -> float:
        text = self.text(key)
        try:
            return float(text)
        except ValueError:
            raise MessageError(f"{self.topic}: key '{key}' should be a number, found '{text}'") from None

    def integer(self, key: str, default: str | None = None) -> int:
        text = self.values.get(key, default) if default is not None else self.text(key)
        try:
            return int(text)
        except ValueError:
            raise MessageError(f"{self.topic}: key '{key}' should be an integer, found '{text}'") from None

    def json(self, key: str) -> object:
        text = self.text(key)
        try:
            return json.loads(text)
        except ValueError:
            raise MessageError(f"{self.topic}: key '{key}' should be JSON, found '{text[:40]}'") from None

    def matrix(self, key: str) -> np.ndarray:
        try:
            value = np.asarray(self.json(key), dtype=float)
        except (TypeError, ValueError):
            value = np.zeros(0)
        if value.ndim != 2 or not np.all(np.isfinite(value)):
            raise MessageError(f"{self.topic}: key '{key}' should be a finite matrix (JSON rows of numbers)")
        return value

    def vector(self, key: str) -> tuple[float, ...]:
        try:
            value = np.asarray(self.json(key), dtype=float)
        except (TypeError, ValueError):
            value = np.zeros((0, 0))
        if value.ndim != 1 or not np.all(np.isfinite(value)):
            raise MessageError(f"{self.topic}: key '{key}' should be a finite list of numbers")
        return tuple(float(v) for v in value)

    def rest(self, known: tuple[str, ...]) -> dict[str, str]:
        return {k: v for k, v in self.values.items() if k not in known}


def _check_failure_type(name: str, topic: str) -> str:
    try:
        return failure_mode(name).name
    except AftiError as exc:
        raise MessageError(f"{topic}: {exc}") from None


def _effectiveness(v: _Values, failure_type: str, topic: str) -> float | None:
    """The ``effectiveness`` key of a partial failure (fraction in (0, 1)); None when absent (older senders)."""
    if "effectiveness" not in v.values:
        return None
    effectiveness = v.number("effectiveness")
    if not (failure_mode(failure_type).kind is FailureKind.PARTIAL and 0.0 < effectiveness < 1.0):
        raise MessageError(
            f"{topic}: key 'effectiveness' must be in (0, 1) and only for a partial failure, "
            f"found {effectiveness!r} for {failure_type}"
        )
    return effectiveness


# -- the failure ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class FailureEvent:
    """The surface failure (/afti/failure, latched), stamped at the failure instant.

    Attributes
    ----------
    failure_type : str
        ``<surface>_<floating|stuck|partial>`` (:data:`afti_fcs.core.failures.FAILURE_MODES`).
    time_s : float
        Run time of the failure (s).
    source : str
        ``scheduled`` (at ``failure_time_s``) or ``service`` (by hand).
    effectiveness : float or None
        A partial failure's effectiveness (fraction in (0, 1)), sent as a key only
        when set; None for the other kinds, and for a partial one from a sender that
        did not say (then :data:`~afti_fcs.core.failures.PARTIAL_EFFECTIVENESS`).
    """

    failure_type: str
    time_s: float
    source: str
    effectiveness: float | None = None

    STATUS_NAME = "afti_fcs/failure"
    TOPIC = topics.FAILURE

    @property
    def surface(self) -> str:
        """Label of the failed surface (e.g. ``right_tail``)."""
        return failure_mode(self.failure_type).surface.label

    @property
    def failure(self) -> FailureMode:
        """The failure that happened, a partial one with its effectiveness."""
        return failure_at(self.failure_type, self.effectiveness)

    def values(self) -> dict[str, object]:
        """The key/values this record travels as."""
        values = {key: getattr(self, key) for key in ("failure_type", "surface", "time_s", "source")}
        if self.effectiveness is not None:
            values["effectiveness"] = self.effectiveness
        return values

    def to_msg(self, stamp: int) -> DiagnosticArray:
        """The /afti/failure message (``stamp``: the failure instant, ns)."""
        description = self.failure.description
        msg = _array_msg(self.TOPIC, stamp, self.STATUS_NAME, description, self.values(), level=DiagnosticStatus.ERROR)
        msg.status[0].hardware_id = self.surface
        return msg

    @classmethod
    def from_msg(cls, msg: DiagnosticArray, topic: str = topics.FAILURE.name) -> FailureEvent:
        """The record of a /afti/failure message."""
        return cls.from_values(_Values(_first_status(msg, topic), topic), topic)

    @classmethod
    def from_values(cls, v: _Values, topic: str) -> FailureEvent:
        """The record of a status' key/values (the event, or an injector status that carries one)."""
        failure_type = _check_failure_type(v.text("failure_type"), topic)
        effectiveness = _effectiveness(v, failure_type, topic)
        return cls(failure_type, v.number("time_s"), v.text("source"), effectiveness)


MAX_SPAN_SAMPLES = 1000
"""Longest span of a failure status: the injector splits longer runs, a reader refuses a longer one (the
parameters allow at most 501: lockstep_lead_samples up to 500 ahead of the tick's own sample)."""


@dataclass(frozen=True)
class FailureStatus:
    """The failure injector's lockstep status of a span of samples (/afti/failure/status).

    Stamped t_k, it holds for samples k ... k + ``samples`` - 1: the injector
    sends one message for each run of samples whose status is the same (one
    per tick while healthy, two at the failure) instead of one per sample, so
    the loop's two ends and the recorder take one message per
    ``lockstep_tick_samples`` (10) samples.

    Attributes
    ----------
    failure_type : str
        The failure the injector is armed with.
    failure : FailureEvent or None
        The failure, once it has happened before t_k+1 (and so for every sample of the span); None
        while healthy.
    samples : int
        Samples covered, from the stamp's (1 .. :data:`MAX_SPAN_SAMPLES`; 1 when a sender, or a
        recording made before spans, does not say).
    """

    failure_type: str
    failure: FailureEvent | None = None
    samples: int = 1

    STATUS_NAME = FailureEvent.STATUS_NAME
    TOPIC = topics.FAILURE_STATUS

    @property
    def failed(self) -> bool:
        """Whether the failure has happened."""
        return self.failure is not None

    def to_msg(self, stamp: int) -> DiagnosticArray:
        """The status message of the span from sample ``stamp`` (ns)."""
        if self.failure is None:
            values: dict[str, object] = {
                "failed": False,
                "failure_type": self.failure_type,
                "time_s": "none",
                "samples": self.samples,
            }
            return _array_msg(self.TOPIC, stamp, self.STATUS_NAME, "healthy", values)
        values = {"failed": True, **self.failure.values(), "samples": self.samples}
        message = self.failure.failure.description
        return _array_msg(self.TOPIC, stamp, self.STATUS_NAME, message, values, level=DiagnosticStatus.ERROR)

    @classmethod
    def from_msg(cls, msg: DiagnosticArray, topic: str = topics.FAILURE_STATUS.name) -> FailureStatus:
        """The record of a status message."""
        v = _Values(_first_status(msg, topic), topic)
        failure_type = _check_failure_type(v.text("failure_type"), topic)
        samples = v.integer("samples", default="1")
        if not 1 <= samples <= MAX_SPAN_SAMPLES:
            raise MessageError(f"{topic}: key 'samples' must be 1 .. {MAX_SPAN_SAMPLES}, found {samples}")
        if v.text("failed") != "true":
            return cls(failure_type, samples=samples)
        return cls(failure_type, FailureEvent.from_values(v, topic), samples)

    def span(self, k: int) -> range:
        """The sample indices this status covers when stamped at sample ``k``."""
        return range(k, k + self.samples)


# -- the detector ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class DetectionRecord:
    """A failure the detector declared (/afti/fdi/detection, latched).

    Attributes
    ----------
    failure_type : str
        The failure it names, ``<surface>_<floating|stuck|partial>``.
    time_s : float
        Run time of the sample it declared it at (s).
    confidence : float
        Its confidence, 0..1 (the hypothesis probability, or the test's margin).
    method : str
        The detection method (``mmae``, ``glr``).
    effectiveness : float or None
        A partial failure's effectiveness as the detector estimated it (fraction in
        (0, 1)); None for the other kinds (and in recordings made before it existed).
    """

    failure_type: str
    time_s: float
    confidence: float
    method: str
    effectiveness: float | None = None

    STATUS_NAME = "afti_fcs/fdi"
    TOPIC = topics.DETECTION

    @property
    def failure(self) -> FailureMode:
        """The failure named, a partial one with the estimated effectiveness."""
        return failure_at(self.failure_type, self.effectiveness)

    def values(self) -> dict[str, object]:
        """The key/values this record travels as."""
        mode = failure_mode(self.failure_type)
        values = {"failure_type": self.failure_type, "surface": mode.surface.label, "kind": mode.kind.value,
                  "time_s": self.time_s, "confidence": self.confidence, "method": self.method}  # fmt: skip
        if self.effectiveness is not None:
            values["effectiveness"] = self.effectiveness
        return values

    def to_msg(self, stamp: int) -> DiagnosticArray:
        """The /afti/fdi/detection message (``stamp``: the declaring sample, ns)."""
        mode = self.failure
        msg = _array_msg(self.TOPIC, stamp, self.STATUS_NAME, f"detected: {mode.description}", self.values(),
                         level=DiagnosticStatus.ERROR)  # fmt: skip
        msg.status[0].hardware_id = mode.surface.label
        return msg

    @classmethod
    def from_msg(cls, msg: DiagnosticArray, topic: str = topics.DETECTION.name) -> DetectionRecord:
        """The record of a detection message."""
        return cls.from_values(_Values(_first_status(msg, topic), topic), topic)

    @classmethod
    def from_values(cls, v: _Values, topic: str) -> DetectionRecord:
        """The record of a status' key/values (a detection, or a status that carries one)."""
        failure_type = _check_failure_type(v.text("failure_type"), topic)
        effectiveness = _effectiveness(v, failure_type, topic)
        return cls(failure_type, v.number("time_s"), v.number("confidence"), v.text("method"), effectiveness)


@dataclass(frozen=True)
class FdiStatus:
    """The detector's word for lockstep sample k (/afti/fdi/status): nothing yet, or its detection."""

    detection: DetectionRecord | None = None

    STATUS_NAME = DetectionRecord.STATUS_NAME
    TOPIC = topics.FDI_STATUS

    def to_msg(self, stamp: int) -> DiagnosticArray:
        """The status message for sample ``stamp`` (ns)."""
        if self.detection is None:
            return _array_msg(self.TOPIC, stamp, self.STATUS_NAME, "no failure detected", {"detected": False})
        values = {"detected": True, **self.detection.values()}
        return _array_msg(self.TOPIC, stamp, self.STATUS_NAME, "failure detected", values, level=DiagnosticStatus.ERROR)

    @classmethod
    def from_msg(cls, msg: DiagnosticArray, topic: str = topics.FDI_STATUS.name) -> FdiStatus:
        """The record of a status message."""
        v = _Values(_first_status(msg, topic), topic)
        if v.text("detected") != "true":
            return cls()
        return cls(DetectionRecord.from_values(v, topic))


# -- gains ----------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class GainSet:
    """One gain set, announced when it becomes active (/afti/controller/gains).

    Gains are Porter's K0, K1 (Eqs. A-17, A-18) with the M of Eq. 3-3, in the
    core's (thesis) units; ``effective_stamp_ns`` is the stamp of the first
    sample computed with them.
    """

    model: str
    flight_condition: str
    maneuver: str
    failure_type: str
    K0: np.ndarray
    K1: np.ndarray
    M: np.ndarray
    alpha_bar: float
    epsilon: float
    sigma: tuple[float, ...]
    sampling_time_s: float
    integrator_policy: str
    detection_delay_s: float
    effective_stamp_ns: int
    reason: str

    STATUS_NAME = "afti_fcs/gains"
    TOPIC = topics.GAINS

    @property
    def case_id(self) -> str:
        """``<flight condition>/<maneuver>/<model>``."""
        return f"{self.flight_condition}/{self.maneuver}/{self.model}"

    def to_msg(self) -> DiagnosticArray:
        """The gains message, stamped at its effective sample."""
        return _array_msg(self.TOPIC, self.effective_stamp_ns, self.STATUS_NAME, self.model, self.values())

    def values(self) -> dict[str, object]:
        """The key/values this record travels as."""
        return {
            "model": self.model,
            "flight_condition": self.flight_condition,
            "maneuver": self.maneuver,
            "case_id": self.case_id,
            "failure_type": self.failure_type,
            "K0": json.dumps(np.asarray(self.K0).tolist()),
            "K1": json.dumps(np.asarray(self.K1).tolist()),
            "M": json.dumps(np.asarray(self.M).tolist()),
            "alpha_bar": float(self.alpha_bar),
            "epsilon": float(self.epsilon),
            "sigma": json.dumps([float(s) for s in self.sigma]),
            "sampling_time_s": float(self.sampling_time_s),
            "integrator_policy": self.integrator_policy,
            "detection_delay_s": float(self.detection_delay_s),
            "effective_stamp_ns": str(int(self.effective_stamp_ns)),
            "reason": self.reason,
        }

    @classmethod
    def from_msg(cls, msg: DiagnosticArray, topic: str = topics.GAINS.name) -> list[GainSet]:
        """Every gain set of a gains message (one status each)."""
        out = []
        for status in msg.status:
            v = _Values(status, topic)
            out.append(
                cls(
                    model=v.text("model"), flight_condition=v.text("flight_condition"), maneuver=v.text("maneuver"),
                    failure_type=v.text("failure_type"), K0=v.matrix("K0"), K1=v.matrix("K1"), M=v.matrix("M"),
                    alpha_bar=v.number("alpha_bar"), epsilon=v.number("epsilon"),
                    sigma=v.vector("sigma"), sampling_time_s=v.number("sampling_time_s"),
                    integrator_policy=v.text("integrator_policy"), detection_delay_s=v.number("detection_delay_s"),
                    effective_stamp_ns=v.integer("effective_stamp_ns"), reason=v.text("reason"),
                )
            )  # fmt: skip
        return out

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, GainSet):
            return NotImplemented
        return all(np.array_equal(getattr(self, f.name), getattr(other, f.name)) for f in fields(self))

    __hash__ = None  # type: ignore[assignment] -- holds arrays


# -- events and readiness -------------------------------------------------------------------------


@dataclass(frozen=True)
class RunEvent:
    """One run event (/afti/events), stamped when it happens.

    Attributes
    ----------
    kind : EventKind
        What happened.
    node : str
        Who says so.
    time_s : float
        Run time of the event (s).
    stamp_ns : int
        Its stamp (lockstep: sim time; real time: wall time).
    level : bytes
        ``DiagnosticStatus`` level (OK, WARN, ERROR).
    details : dict
        Further values of this kind of event (strings), e.g. ``failure_type``.
    """

    kind: EventKind
    node: str
    time_s: float
    stamp_ns: int
    level: bytes = DiagnosticStatus.OK
    details: Mapping[str, str] = field(default_factory=dict)

    STATUS_NAME = "afti_fcs/event"
    TOPIC = topics.EVENTS
    _KEYS = ("node", "time_s", "stamp_ns")

    def to_msg(self) -> DiagnosticArray:
        """The /afti/events message."""
        values = {"node": self.node, "time_s": self.time_s, "stamp_ns": str(self.stamp_ns), **self.details}
        return _array_msg(self.TOPIC, self.stamp_ns, self.STATUS_NAME, self.kind.value, values, level=self.level)

    @classmethod
    def from_msg(cls, msg: DiagnosticArray, topic: str = topics.EVENTS.name) -> list[RunEvent]:
        """Every event of an events message (events of unknown kinds raise MessageError)."""
        out = []
        for status in msg.status:
            v = _Values(status, topic)
            try:
                kind = EventKind(status.message)
            except ValueError:
                kinds = ", ".join(k.value for k in EventKind)
                raise MessageError(f"{topic}: unknown event kind '{status.message}'; expected one of {kinds}") from None
            stamp = v.integer("stamp_ns", default=str(stamp_ns(msg.header.stamp)))
            details = {k: str(val) for k, val in v.rest(cls._KEYS).items()}
            out.append(cls(kind, v.values.get("node", ""), v.number("time_s"), stamp, status.level, details))
        return out

    def detail(self, key: str) -> str | None:
        """One of :attr:`details`, or None."""
        return self.details.get(key)


@dataclass(frozen=True)
class Ready:
    """A node says each of its inputs has a matched publisher (/afti/ready, latched history).

    The plant starts the run only when the nodes it waits for have said so.
    """

    TOPIC = topics.READY

    node: str
    inputs: tuple[str, ...]

    def to_msg(self, stamp: int) -> DiagnosticArray:
        """The /afti/ready message."""
        return _array_msg(self.TOPIC, stamp, self.node, "inputs matched", {"inputs": ", ".join(self.inputs)})

    @classmethod
    def from_msg(cls, msg: DiagnosticArray, topic: str = topics.READY.name) -> list[Ready]:
        """Every readiness of a /afti/ready message."""
        out = []
        for status in msg.status:
            inputs = _Values(status, topic).text("inputs")
            out.append(cls(status.name, tuple(i for i in inputs.split(", ") if i)))
        return out


# -- the recorder's run metadata ------------------------------------------------------------------


@dataclass(frozen=True)
class RunMetadata:
    """The ``afti_fcs`` metadata record of a recording: what was flown, with what, and what happened.

    Written by the recorder (its run description, then what it heard on the gains
    and failure topics) and by the batch export; read by the run assembly. Every
    field may be empty when nobody said. As MCAP metadata (string key/values, so
    any MCAP tool shows them): the plain fields by name, the failure as
    ``failure.<key>``, and the last gain set of each model as ``<model>.<key>``
    (e.g. ``healthy.K0``).

    Attributes
    ----------
    mode, flight_condition, maneuver, case_id, integrator_policy, description : str
        The run description (the recorder's parameters, else the controller's gain sets).
    detection_delay_s, sampling_time_s : float or None
        Failure to gain swap, and T (s).
    failure_time_s : float or None
        When the failure happened (s); before it did, when it was scheduled.
    failure : FailureEvent or None
        The failure, if one happened.
    gains : tuple of GainSet
        The last gain set of each model.
    package_version, recorder : str
        Who wrote the file.
    namespace : str
        The graph's ROS namespace ("/jet2"; empty: the root). Topics are
        recorded under their names in it (``/afti/measurement``), so every
        tool reads a recording of any aircraft alike.
    started_ns, stopped_ns : int or None
        Wall time of the recorder's start and stop (ns since the epoch).
    message_counts : mapping
        Messages per topic.
    """

    mode: str = ""
    flight_condition: str = ""
    maneuver: str = ""
    case_id: str = ""
    integrator_policy: str = ""
    detection_delay_s: float | None = None
    sampling_time_s: float | None = None
    failure_time_s: float | None = None
    failure: FailureEvent | None = None
    gains: tuple[GainSet, ...] = ()
    description: str = ""
    package_version: str = ""
    recorder: str = ""
    namespace: str = ""
    started_ns: int | None = None
    stopped_ns: int | None = None
    message_counts: Mapping[str, int] = field(default_factory=dict)

    RECORD_NAME = "afti_fcs"
    _PLAIN = ("mode", "flight_condition", "maneuver", "case_id", "integrator_policy", "description",
              "package_version", "recorder", "namespace")  # fmt: skip
    _NUMBERS = ("detection_delay_s", "sampling_time_s", "failure_time_s")
    _INTS = ("started_ns", "stopped_ns")

    def to_metadata(self) -> dict[str, str]:
        """The record's string key/values (empty fields left out)."""
        out: dict[str, str] = {k: getattr(self, k) for k in self._PLAIN if getattr(self, k)}
        for key in (*self._NUMBERS, *self._INTS):
            if getattr(self, key) is not None:
                out[key] = value_text(getattr(self, key))
        if self.failure is not None:
            out.update({f"failure.{k}": value_text(v) for k, v in self.failure.values().items()})
        for g in self.gains:
            out.update({f"{g.model}.{k}": value_text(v) for k, v in g.values().items()})
        if self.message_counts:
            out["message_counts"] = json.dumps(dict(sorted(self.message_counts.items())))
        return out

    @classmethod
    def from_metadata(cls, values: Mapping[str, str], where: str = "afti_fcs metadata") -> RunMetadata:
        """The record of an MCAP metadata record's key/values (keys it does not know are ignored)."""
        kwargs: dict[str, object] = {k: values[k] for k in cls._PLAIN if k in values}
        for key in cls._NUMBERS:
            if values.get(key) not in (None, "", "none"):
                kwargs[key] = _number(values[key], key, where)
        for key in cls._INTS:
            if values.get(key) not in (None, ""):
                kwargs[key] = int(_number(values[key], key, where))
        if "failure.failure_type" in values:
            failure_type = _check_failure_type(values["failure.failure_type"], where)
            # the failure's own keys, read (and checked) as a message's
            failure_keys = [KeyValue(key=k.removeprefix("failure."), value=v) for k, v in values.items()
                            if k.startswith("failure.")]  # fmt: skip
            failure_values = _Values(DiagnosticStatus(values=failure_keys), f"{where} (failure.*)")
            kwargs["failure"] = FailureEvent(
                failure_type,
                _number(values.get("failure.time_s", ""), "failure.time_s", where),
                values.get("failure.source", ""),
                _effectiveness(failure_values, failure_type, failure_values.topic),
            )
        gains = []
        for model in sorted({k.split(".", 1)[0] for k in values if k.endswith(".K0")}):
            prefix = model + "."
            status = DiagnosticStatus(name=GainSet.STATUS_NAME, message=model)
            status.values = [KeyValue(key=k[len(prefix) :], value=v) for k, v in values.items() if k.startswith(prefix)]
            try:
                gains += GainSet.from_msg(DiagnosticArray(status=[status]), f"{where} ({model} gains)")
            except MessageError:
                continue  # a recording of an older version lacks keys: the rest of the record still holds
        kwargs["gains"] = tuple(gains)
        if values.get("message_counts"):
            try:
                kwargs["message_counts"] = {str(k): int(v) for k, v in json.loads(values["message_counts"]).items()}
            except (ValueError, AttributeError):
                raise MessageError(f"{where}: key 'message_counts' is not a JSON object of counts") from None
        return cls(**kwargs)  # type: ignore[arg-type]

    def merged(self, later: RunMetadata) -> RunMetadata:
        """Every non-empty field of ``later`` laid over this record."""
        empty = RunMetadata()
        changes = {
            f.name: getattr(later, f.name) for f in fields(self) if getattr(later, f.name) != getattr(empty, f.name)
        }
        return replace(self, **changes)


def _number(text: str, key: str, where: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise MessageError(f"{where}: key '{key}' should be a number, found '{text}'") from None
    if not math.isfinite(value):
        raise MessageError(f"{where}: key '{key}' should be finite, found '{text}'")
    return value
