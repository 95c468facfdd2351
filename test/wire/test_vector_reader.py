"""VectorReader: the stamp and positions of a per-sample JointState from its bytes, exactly as read_vector reads it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState

from afti_fcs.core.errors import MessageError
from afti_fcs.core.plausible import COMMAND_BOUNDS
from afti_fcs.core.units import OUTPUT_NAMES, SURFACE_NAMES
from afti_fcs.wire import messages
from afti_fcs.wire.messages import (
    MEASUREMENT_BOUNDS_SI,
    MEASUREMENT_NAMES,
    JointStateEncoder,
    VectorReader,
    joint_state,
    read_vector,
)

STAMP = 1_798_000_000_123_456_789  # a 2026 wall-clock stamp (ns): the seconds fill the int32


def _reader(names=MEASUREMENT_NAMES, frame_id="body", bounds=MEASUREMENT_BOUNDS_SI) -> VectorReader:
    return VectorReader(names, topic="/afti/test", frame_id=frame_id, bounds=bounds)


def _no_deserializing(monkeypatch):
    def refuse(*_args):
        raise AssertionError("deserialized: the bytes did not take the direct path")

    monkeypatch.setattr(messages, "deserialize_message", refuse)


@pytest.mark.parametrize("names", [MEASUREMENT_NAMES, SURFACE_NAMES, OUTPUT_NAMES, ("x",)])
@pytest.mark.parametrize("frame_id", ["", "b", "body_stability_axes", "abc"])  # every string padding
def test_the_senders_bytes_read_directly_as_the_message_reads(monkeypatch, names, frame_id):
    values = np.random.default_rng(len(names)).normal(size=len(names))
    packed = JointStateEncoder(names, frame_id).encode(STAMP, values)
    want = read_vector(deserialize_message(packed, JointState), names, topic="/afti/test")
    _no_deserializing(monkeypatch)
    reader = _reader(names, frame_id, None)
    stamp, got = reader.read(packed)
    assert stamp == STAMP and reader.stamp_of(packed) == STAMP
    assert (reader.reads, reader.direct_reads) == (1, 1)
    np.testing.assert_array_equal(got, want)
    got[0] = 1.0  # a copy the node may keep and change, not a view of the message


def test_another_layout_reads_the_same_values():
    """Another frame_id, velocities, a message rclpy serialized: deserialized and read by read_vector."""
    values = np.linspace(-1.0, 1.0, len(MEASUREMENT_NAMES))
    reader = _reader()
    for msg in (
        joint_state(STAMP, MEASUREMENT_NAMES, values, frame_id="other"),
        joint_state(STAMP, MEASUREMENT_NAMES, values, velocity=values, frame_id="body"),
    ):
        for given in (serialize_message(msg), msg):
            stamp, got = reader.read(given)
            assert stamp == STAMP
            np.testing.assert_array_equal(got, values)
    assert (reader.reads, reader.direct_reads) == (4, 0)


@pytest.mark.parametrize(
    ("names", "position", "error"),
    [
        (MEASUREMENT_NAMES, [0.0] * 13 + [math.nan], "non-finite position for d_r"),
        (MEASUREMENT_NAMES, [1e6] + [0.0] * 13, r"implausible position for u: 1e\+06"),
        (MEASUREMENT_NAMES, [0.0] * 7 + [-math.inf] + [0.0] * 6, f"non-finite position for {MEASUREMENT_NAMES[7]}"),
        (MEASUREMENT_NAMES, [math.inf] + [math.nan] * 13, f"non-finite position for {', '.join(MEASUREMENT_NAMES)}$"),
        (MEASUREMENT_NAMES[:-1], [0.0] * 13, "expected 14 position values, found 13"),
        (("a",) * 14, [0.0] * 14, "expected names"),
    ],
)
def test_a_bad_message_is_refused_alike_from_bytes_and_as_a_message(names, position, error):
    msg = joint_state(STAMP, names, position, frame_id="body")
    reader = _reader()
    raised = []
    for given in (JointStateEncoder(names, "body").encode(STAMP, position), msg):
        with pytest.raises(MessageError, match=error) as info:
            reader.read(given)
        raised.append(str(info.value))
        assert reader.stamp_of(given) == STAMP  # the sample a rejection is reported against
    assert raised[0] == raised[1]


def test_bytes_that_are_no_joint_state_are_refused_with_a_reason():
    reader = VectorReader(SURFACE_NAMES, topic="/afti/actuator_command", bounds=COMMAND_BOUNDS)
    with pytest.raises(MessageError, match="/afti/actuator_command: not a sensor_msgs/JointState"):
        reader.read(b"\x00\x01\x00\x00" + b"\xff" * 40)
    assert reader.stamp_of(b"\x00\x01\x00\x00" + b"\xff" * 40) is None  # no sample of theirs to report
    assert reader.stamp_of(b"\x00\x01\x00") is None


@pytest.mark.parametrize("i", range(len(MEASUREMENT_NAMES)))
def test_a_value_at_its_bound_reads_from_bytes_and_the_next_float_beyond_does_not(monkeypatch, i):
    """The bytes' check is exact: |value| <= bound passes (as read_vector), one ulp beyond is refused."""
    _no_deserializing(monkeypatch)
    reader = _reader()
    bound = float(MEASUREMENT_BOUNDS_SI[i])
    for sign in (1.0, -1.0):
        at = np.zeros(len(MEASUREMENT_NAMES))
        at[i] = sign * bound
        _stamp, got = reader.read(JointStateEncoder(MEASUREMENT_NAMES, "body").encode(STAMP, at))
        np.testing.assert_array_equal(got, at)
        at[i] = np.nextafter(sign * bound, sign * math.inf)
        with pytest.raises(MessageError, match=f"implausible position for {MEASUREMENT_NAMES[i]}:"):
            reader.read(JointStateEncoder(MEASUREMENT_NAMES, "body").encode(STAMP, at))


def test_without_bounds_any_finite_value_reads_and_no_infinity_does(monkeypatch):
    _no_deserializing(monkeypatch)
    reader = _reader(bounds=None)
    _stamp, got = reader.read(JointStateEncoder(MEASUREMENT_NAMES, "body").encode(STAMP, [1e300] * 14))
    np.testing.assert_array_equal(got, [1e300] * 14)
    with pytest.raises(MessageError, match="non-finite position for u"):
        reader.read(JointStateEncoder(MEASUREMENT_NAMES, "body").encode(STAMP, [math.inf] + [0.0] * 13))


def test_bounds_for_another_number_of_entries_are_refused():
    with pytest.raises(ValueError, match="/afti/test: 13 bounds for 14 entries"):
        _reader(bounds=MEASUREMENT_BOUNDS_SI[:-1])
