"""Write a batch :class:`~afti_fcs.core.simulation.SimulationResult` as an afti recording.

The batch reference then goes through the same reader, plots and comparison as
a ROS run: same topics, same messages (builders of :mod:`afti_fcs.wire.messages`,
SI values), stamps t_k = kT from 0 as in a lockstep run, log and publish time =
stamp. Quantities the result does not carry (the state rates x1_dot of
/afti/measurement and /afti/state velocity, loop timing) are NaN or absent.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

# Private: mcap_ros2's only public encoder is inside mcap_ros2.writer.Writer, which writes the
# MCAP file itself (its channels without rosbag2's QoS / type-hash metadata) and returns no bytes.
# serialize_dynamic is what that Writer calls; requirements.txt pins the mcap-ros2-support
# version it was checked with.
from mcap_ros2._dynamic import serialize_dynamic

from afti_fcs import __version__
from afti_fcs.core.failures import FailureMode, failure_for_surface
from afti_fcs.core.indices import ModelKind
from afti_fcs.core.simulation import FAILURE_TIME_EPS, SimulationResult
from afti_fcs.core.units import (
    OUTPUT_NAMES,
    STATE_NAMES,
    SURFACE_NAMES,
    outputs_to_si,
    states_to_si,
    surfaces_to_si,
)
from afti_fcs.recording.schemas import message_definition
from afti_fcs.recording.writer import Rosbag2McapWriter
from afti_fcs.wire import topics
from afti_fcs.wire.messages import MEASUREMENT_NAMES, header, joint_state
from afti_fcs.wire.records import EventKind, FailureEvent, GainSet, RunEvent, RunMetadata, value_text

_ENCODERS: dict[str, Callable[[object], bytes]] = {}


def serialize(type_name: str, msg) -> bytes:
    """CDR bytes of an rclpy message, exactly as a DDS publisher sends them.

    Not ``rclpy.serialization.serialize_message``: on Jazzy its buffer carries
    trailing bytes past the message (uninitialised), which strict readers
    (rosbags) reject as a size mismatch. mcap_ros2's encoder, built from the
    same ``ros2msg`` text as the schema, writes the exact encoding (one encoder
    per type, cached).
    """
    if type_name not in _ENCODERS:
        _ENCODERS[type_name] = serialize_dynamic(type_name, message_definition(type_name))[type_name]
    return bytes(_ENCODERS[type_name](_Fields(msg)))


class _Fields:
    """An rclpy message as mcap_ros2's encoder reads it (``byte`` fields, bytes in rclpy, as int)."""

    __slots__ = ("_msg",)

    def __init__(self, msg) -> None:
        self._msg = msg

    def __getattr__(self, name: str):
        return _wrap(getattr(self._msg, name))


def _wrap(value):
    if isinstance(value, bytes) and len(value) == 1:
        return value[0]
    if isinstance(value, list | tuple):
        return [_wrap(v) for v in value]
    if hasattr(value, "get_fields_and_field_types"):
        return _Fields(value)
    return value


_BATCH_TOPICS = (
    topics.MEASUREMENT, topics.STATE, topics.SURFACES, topics.ACTUATOR_COMMAND, topics.REFERENCE, topics.ERROR,
    topics.INTEGRATOR, topics.GAINS, topics.FAILURE, topics.EVENTS, topics.RUN_START,
)  # fmt: skip

BATCH_NODE = "batch_simulator"
"""The ``node`` of the batch run's events."""


def _failure(info: dict) -> FailureMode:
    """The failure a run flew (older results name only the floating surface)."""
    return info.get("failure") or failure_for_surface(info["failed_surface"].label)


def gain_sets(result: SimulationResult, metadata: RunMetadata) -> list[GainSet]:
    """The gain sets a controller node would have announced for ``result`` (start-up, then the swap)."""
    info = result.info
    failure_type = (info.get("designed_for") or _failure(info)).name
    out = []
    swaps = [(0, str(result.active[0]), "start-up")]
    if result.reconfiguration_time_s is not None:
        swaps.append((_ns(result.reconfiguration_time_s), ModelKind.FAILED.value, "reconfiguration"))
    for stamp, model, reason in swaps:
        g = info["gains"][model]
        p = g.parameters
        out.append(
            GainSet(
                model=model, flight_condition=metadata.flight_condition, maneuver=metadata.maneuver,
                failure_type=failure_type, K0=g.K0, K1=g.K1, M=g.M, alpha_bar=p.alpha_bar, epsilon=p.epsilon,
                sigma=tuple(p.sigma), sampling_time_s=p.sampling_time_s,
                integrator_policy=info["integrator_policy"].value, detection_delay_s=float(info["detection_delay_s"]),
                effective_stamp_ns=stamp, reason=reason,
            )
        )  # fmt: skip
    return out


def _ns(t_s: float) -> int:
    return int(round(t_s * 1e9))


def write_batch_mcap(
    result: SimulationResult, path: str | Path, *, period_s: float, metadata: RunMetadata | None = None
) -> Path:
    """Write ``result`` to ``path`` as a finished afti recording; return the path.

    Parameters
    ----------
    result : SimulationResult
        Batch run (thesis units), as :func:`afti_fcs.core.runs.simulate_case` returns it.
    period_s : float
        Sampling period T (s) of the run.
    metadata : RunMetadata, optional
        Run description (flight condition, maneuver, case...); the gains, the
        failure and the mode (``batch``) are filled in from ``result``.
    """
    path = Path(path)
    metadata = metadata or RunMetadata()
    failure = None
    if result.failure_time_s is not None and "failed_surface" in result.info:
        mode = _failure(result.info)
        failure = FailureEvent(mode.name, result.failure_time_s, "scheduled", mode.partial_effectiveness)
    sets = gain_sets(result, metadata) if "gains" in result.info else []
    metadata = replace(
        metadata,
        mode=metadata.mode or "batch",
        package_version=metadata.package_version or __version__,
        sampling_time_s=period_s,
        failure=failure,
        failure_time_s=None if failure is None else failure.time_s,
        gains=tuple({g.model: g for g in sets}.values()),
    )
    types = {t.name: t.type_name for t in _BATCH_TOPICS}
    stamps = [_ns(k * period_s) for k in range(len(result.t_s))]
    nan8 = np.full(len(STATE_NAMES), np.nan)
    with Rosbag2McapWriter(path) as writer:
        for topic in _BATCH_TOPICS:
            writer.add_topic(topic.name, topic.type_name, [topic.qos])

        def put(topic: str, stamp: int, msg) -> None:
            writer.write(topic, serialize(types[topic], msg), log_time_ns=stamp, publish_time_ns=stamp)

        def vector(topic: topics.Topic, stamp: int, names, position, velocity=None) -> None:
            put(topic.name, stamp, joint_state(stamp, names, position, velocity, frame_id=topic.frame_id))

        def event(kind: EventKind, stamp: int, **details: object) -> None:
            # time_s as the nodes compute it (AftiNode.run_time_s), so the two agree to the bit
            msg = RunEvent(
                kind, BATCH_NODE, stamp * 1e-9, stamp, details={k: value_text(v) for k, v in details.items()}
            )
            put(topics.EVENTS.name, stamp, msg.to_msg())

        put(topics.RUN_START.name, 0, header(0, topics.RUN_START.frame_id))
        pending_sets = list(sets)
        if pending_sets and pending_sets[0].effective_stamp_ns == 0:
            put(topics.GAINS.name, 0, pending_sets.pop(0).to_msg())
        event(EventKind.RUN_START, 0, flight_condition=metadata.flight_condition, maneuver=metadata.maneuver)
        # The events the nodes would publish, with the same instants and details: the plant applies the
        # failure at its instant, the controller learns it at the sample whose period holds it and swaps
        # gains at the first sample at or after failure + detection delay.
        failure_ns = None if failure is None else _ns(failure.time_s)
        applied = detected = failure is None
        period_ns = _ns(period_s)
        delay_s = float(result.info.get("detection_delay_s", 0.0))
        for k, stamp in enumerate(stamps):
            if not detected and failure_ns < stamp + period_ns - FAILURE_TIME_EPS * period_ns:
                detected = True
                event(EventKind.FAILURE_DETECTED, stamp, failure_type=failure.failure_type,
                      failure_time_s=failure.time_s, reconfiguration_time_s=failure.time_s + delay_s,
                      detection_delay_s=delay_s)  # fmt: skip
            if not applied and failure_ns <= stamp:
                applied = True
                put(topics.FAILURE.name, failure_ns, failure.to_msg(failure_ns))
                event(EventKind.FAILURE_APPLIED, failure_ns, failure_type=failure.failure_type, surface=failure.surface)
            if pending_sets and pending_sets[0].effective_stamp_ns == stamp:
                g = pending_sets.pop(0)
                put(topics.GAINS.name, stamp, g.to_msg())
                event(EventKind.RECONFIGURED, stamp, model=g.model, policy=g.integrator_policy,
                      run_time_s=result.reconfiguration_time_s)  # fmt: skip
            y = outputs_to_si((result.y if result.y_measured is None else result.y_measured)[k])  # what was sensed
            vector(topics.MEASUREMENT, stamp, MEASUREMENT_NAMES, np.concatenate([y, nan8]))
            vector(topics.STATE, stamp, STATE_NAMES, states_to_si(result.x[k]), nan8)
            vector(topics.SURFACES, stamp, SURFACE_NAMES, surfaces_to_si(result.deflection[k]),
                   surfaces_to_si(result.rate[k]))  # fmt: skip
            vector(topics.ACTUATOR_COMMAND, stamp, SURFACE_NAMES, surfaces_to_si(result.command[k]))
            vector(topics.REFERENCE, stamp, OUTPUT_NAMES, outputs_to_si(result.v[k]))
            vector(topics.ERROR, stamp, OUTPUT_NAMES, outputs_to_si(result.e[k]))
            vector(topics.INTEGRATOR, stamp, OUTPUT_NAMES, outputs_to_si(result.z[k]))
        if stamps:  # the plant's last event: the run flew to its end, with this many samples
            event(EventKind.RUN_COMPLETE, stamps[-1], samples=len(stamps))
        writer.finish(metadata.to_metadata())
    return path
