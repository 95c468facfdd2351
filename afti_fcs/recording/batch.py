"""Write a batch :class:`~afti_fcs.core.simulation.SimulationResult` as an afti recording.

The batch reference then goes through the same reader, plots and comparison as
a ROS run: same topics, same messages (builders of :mod:`afti_fcs.nodes.messages`,
SI values), stamps t_k = kT from 0 as in a lockstep run, log and publish time =
stamp. Quantities the result does not carry (the state rates x1_dot of
/afti/measurement and /afti/state velocity, loop timing) are NaN or absent.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from mcap_ros2._dynamic import serialize_dynamic

from afti_fcs import __version__
from afti_fcs.core.units import (
    OUTPUT_NAMES,
    STATE_NAMES,
    SURFACE_NAMES,
    outputs_to_si,
    states_to_si,
    surfaces_to_si,
)
from afti_fcs.nodes import topics
from afti_fcs.nodes.messages import MEASUREMENT_NAMES, diagnostic_array, header, joint_state
from afti_fcs.recording.reader import metadata_json
from afti_fcs.recording.schemas import message_definition
from afti_fcs.recording.writer import Rosbag2McapWriter

_ENCODERS: dict[str, object] = {}


def serialize(type_name: str, msg) -> bytes:
    """CDR bytes of an rclpy message, exactly as a DDS publisher sends them.

    Not ``rclpy.serialization.serialize_message``: on Jazzy its buffer carries
    trailing bytes past the message (uninitialised), which strict readers
    (rosbags) reject as a size mismatch. mcap_ros2's encoder, built from the
    same ``ros2msg`` text as the schema, writes the exact encoding.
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


def write_batch_mcap(
    result, path: str | Path, *, period_s: float, description: Mapping[str, object] | None = None
) -> Path:
    """Write ``result`` to ``path`` as a finished afti recording; return the path.

    Parameters
    ----------
    result : SimulationResult
        Batch run (thesis units).
    period_s : float
        Sampling period T (s) of the run.
    description : mapping, optional
        Run description (flight_condition, maneuver, case_id, design parameters...),
        written to the ``afti_fcs`` metadata record and the gains message.
    """
    path = Path(path)
    info = dict(description or {})
    info.setdefault("mode", "batch")
    info.setdefault("package_version", __version__)
    info["sampling_time_s"] = period_s
    writer = Rosbag2McapWriter(path)
    for topic in _BATCH_TOPICS:
        writer.add_topic(topic.name, topic.type_name, [topic.qos])
    stamps = [int(round(k * period_s * 1e9)) for k in range(len(result.t_s))]

    types = {t.name: t.type_name for t in _BATCH_TOPICS}

    def put(topic: str, stamp: int, msg) -> None:
        writer.write(topic, serialize(types[topic], msg), log_time_ns=stamp, publish_time_ns=stamp)

    gain_values = {k: v for k, v in info.items() if k in ("case_id", "flight_condition", "maneuver")}
    gain_values["sampling_time_s"] = period_s

    def gains(stamp: int, kind: str) -> None:
        values = dict(gain_values, effective_stamp_ns=str(stamp))
        put(topics.GAINS.name, stamp, diagnostic_array(stamp, "afti_fcs/gains", kind, values))

    def event(stamp: int, kind: str, **values) -> None:
        msg = diagnostic_array(stamp, "afti_fcs/event", kind, dict(values, time_s=stamp / 1e9))
        put(topics.EVENTS.name, stamp, msg)

    put(topics.RUN_START.name, 0, header(0))
    gains(0, str(result.active[0]))
    event(0, "run_start", source="batch")
    failure_ns = None if result.failure_time_s is None else int(round(result.failure_time_s * 1e9))
    reconfig_ns = None if result.reconfiguration_time_s is None else int(round(result.reconfiguration_time_s * 1e9))
    nan8 = np.full(len(STATE_NAMES), np.nan)
    failure_written = failure_ns is None
    for k, stamp in enumerate(stamps):
        if not failure_written and failure_ns is not None and failure_ns <= stamp:
            failure_written = True
            values = {"surface": "right_tail", "type": "float", "time_s": failure_ns / 1e9, "source": "batch"}
            put(topics.FAILURE.name, failure_ns, diagnostic_array(failure_ns, "afti_fcs/failure", "failed", values))
            event(failure_ns, "failure_applied", surface="right_tail")
        if reconfig_ns is not None and stamp == reconfig_ns:
            event(stamp, "failure_detected")
            gains(stamp, "failed")
            event(stamp, "reconfigured", gains="failed")
        y = outputs_to_si(result.y[k])
        put(topics.MEASUREMENT.name, stamp, joint_state(stamp, MEASUREMENT_NAMES, np.concatenate([y, nan8])))
        put(topics.STATE.name, stamp, joint_state(stamp, STATE_NAMES, states_to_si(result.x[k]), nan8))
        put(
            topics.SURFACES.name,
            stamp,
            joint_state(stamp, SURFACE_NAMES, surfaces_to_si(result.deflection[k]), surfaces_to_si(result.rate[k])),
        )
        put(topics.ACTUATOR_COMMAND.name, stamp, joint_state(stamp, SURFACE_NAMES, surfaces_to_si(result.command[k])))
        put(topics.REFERENCE.name, stamp, joint_state(stamp, OUTPUT_NAMES, outputs_to_si(result.v[k])))
        put(topics.ERROR.name, stamp, joint_state(stamp, OUTPUT_NAMES, outputs_to_si(result.e[k])))
        put(topics.INTEGRATOR.name, stamp, joint_state(stamp, OUTPUT_NAMES, outputs_to_si(result.z[k])))
    if failure_ns is not None:
        info["failure_time_s"] = failure_ns / 1e9
    writer.finish(metadata_json(info))
    return path
