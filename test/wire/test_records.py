"""Typed records: every key/value message survives the wire (and MCAP metadata) unchanged.

Each record goes to its ROS message, through CDR (serialize/deserialize, as DDS
and the recorder carry it), and back; a message missing a key or holding a bad
value is refused with an error naming the topic and the key.
"""

from __future__ import annotations

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, KeyValue
from rclpy.serialization import deserialize_message, serialize_message

from afti_fcs.core.cases import load_case
from afti_fcs.core.errors import MessageError
from afti_fcs.core.failures import FAILURE_MODES, PARTIAL_EFFECTIVENESS
from afti_fcs.core.runs import design_case
from afti_fcs.wire.records import (
    MAX_SPAN_SAMPLES,
    DetectionRecord,
    EventKind,
    FailureEvent,
    FailureStatus,
    FdiStatus,
    GainSet,
    Ready,
    RunEvent,
    RunMetadata,
)


def _through_cdr(msg: DiagnosticArray) -> DiagnosticArray:
    return deserialize_message(serialize_message(msg), DiagnosticArray)


@pytest.fixture(scope="module")
def gains() -> GainSet:
    """The 0.9M g-command healthy gain set (Table 5-1), as the controller announces it."""
    design = design_case(load_case("0.9M", "g_command", "healthy"))
    g, p = design.gains, design.gains.parameters
    return GainSet(
        model="healthy", flight_condition="0.9M", maneuver="g_command", failure_type="right_tail_floating",
        K0=g.K0, K1=g.K1, M=g.M, alpha_bar=p.alpha_bar, epsilon=p.epsilon, sigma=tuple(p.sigma),
        sampling_time_s=p.sampling_time_s, integrator_policy="bumpless", detection_delay_s=0.1,
        effective_stamp_ns=0, reason="start-up",
    )  # fmt: skip


def test_failure_event_round_trip():
    event = FailureEvent("right_tail_floating", 2.0, "scheduled")
    back = FailureEvent.from_msg(_through_cdr(event.to_msg(2_000_000_000)))
    assert back == event
    assert back.surface == "right_tail"


def test_detection_round_trip_carries_a_partial_failures_estimated_effectiveness():
    partial = DetectionRecord("rudder_partial", 2.04, 0.97, "glr", effectiveness=1 / 3)  # not a short decimal
    floating = DetectionRecord("right_tail_floating", 2.02, 1.0, "glr")
    for record in (partial, floating):
        assert DetectionRecord.from_msg(_through_cdr(record.to_msg(2_040_000_000))) == record
        assert FdiStatus.from_msg(_through_cdr(FdiStatus(record).to_msg(2_060_000_000))).detection == record
    assert partial.failure.effectiveness == 1 / 3 and partial.failure.name == "rudder_partial"
    assert floating.failure.effectiveness == 0.0
    bad = DetectionRecord("right_tail_floating", 2.02, 1.0, "glr", effectiveness=0.5).to_msg(0)
    with pytest.raises(MessageError, match="'effectiveness' must be in \\(0, 1\\) and only for a partial failure"):
        DetectionRecord.from_msg(bad)


def test_failure_status_round_trip_healthy_and_failed():
    healthy = FailureStatus("right_tail_floating")
    failed = FailureStatus("right_tail_floating", FailureEvent("right_tail_floating", 2.01, "service"))
    assert FailureStatus.from_msg(_through_cdr(healthy.to_msg(0))) == healthy
    back = FailureStatus.from_msg(_through_cdr(failed.to_msg(2_020_000_000)))
    assert back == failed and back.failed and not healthy.failed


def test_a_failure_status_spans_a_run_of_samples_and_an_older_one_its_own():
    span = FailureStatus("right_tail_floating", samples=10)
    back = FailureStatus.from_msg(_through_cdr(span.to_msg(200_000_000)))
    assert back == span and back.span(10) == range(10, 20)
    older = span.to_msg(0)
    older.status[0].values = [kv for kv in older.status[0].values if kv.key != "samples"]
    assert FailureStatus.from_msg(_through_cdr(older)).span(3) == range(3, 4)
    for bad in (0, MAX_SPAN_SAMPLES + 1):
        with pytest.raises(MessageError, match="key 'samples' must be 1 .. 1000, found"):
            FailureStatus.from_msg(FailureStatus("right_tail_floating", samples=bad).to_msg(0))


def test_a_partial_failure_event_and_status_carry_its_effectiveness():
    event = FailureEvent("right_tail_partial", 2.0, "scheduled", effectiveness=0.8)
    msg = _through_cdr(event.to_msg(2_000_000_000))
    assert FailureEvent.from_msg(msg) == event
    assert event.failure == FAILURE_MODES["right_tail_partial"].with_effectiveness(0.8)
    assert msg.status[0].message == event.failure.description  # "right tail at 80% effectiveness ..."
    status = FailureStatus("right_tail_partial", event)
    back = FailureStatus.from_msg(_through_cdr(status.to_msg(2_000_000_000)))
    assert back == status and back.failure.failure.effectiveness == 0.8
    # the other kinds have no effectiveness: no key travels
    floating = FailureEvent("right_tail_floating", 2.0, "scheduled").to_msg(0)
    assert "effectiveness" not in {kv.key for kv in floating.status[0].values}


def test_a_partial_failure_from_an_older_sender_without_the_key_is_at_the_default_effectiveness():
    event = FailureEvent("right_tail_partial", 2.0, "scheduled").to_msg(0)
    status = FailureStatus("right_tail_partial", FailureEvent("right_tail_partial", 2.0, "scheduled")).to_msg(0)
    for msg in (event, status):
        assert "effectiveness" not in {kv.key for kv in msg.status[0].values}
    back = FailureEvent.from_msg(_through_cdr(event))
    assert back.effectiveness is None and back.failure.effectiveness == PARTIAL_EFFECTIVENESS
    assert FailureStatus.from_msg(_through_cdr(status)).failure.failure == FAILURE_MODES["right_tail_partial"]


@pytest.mark.parametrize(
    ("failure_type", "value", "match"),
    [
        ("right_tail_partial", "1.0", "'effectiveness' must be in \\(0, 1\\)"),
        ("right_tail_partial", "0.0", "'effectiveness' must be in \\(0, 1\\)"),
        ("right_tail_partial", "nan", "'effectiveness' must be in \\(0, 1\\)"),
        ("right_tail_partial", "most", "key 'effectiveness' should be a number"),
        ("right_tail_floating", "0.5", "only for a partial failure, found 0.5 for right_tail_floating"),
    ],
    ids=["one", "zero", "nan", "text", "floating"],
)
def test_a_bad_failure_effectiveness_is_refused(failure_type, value, match):
    event = FailureEvent(failure_type, 2.0, "scheduled")
    for record, msg in ((FailureEvent, event.to_msg(0)), (FailureStatus, FailureStatus(failure_type, event).to_msg(0))):
        msg.status[0].values.append(KeyValue(key="effectiveness", value=value))
        with pytest.raises(MessageError, match=f"{record.TOPIC.name}: .*{match}"):
            record.from_msg(msg)


def test_gain_set_round_trip_is_exact(gains):
    (back,) = GainSet.from_msg(_through_cdr(gains.to_msg()))
    assert back == gains
    # floats travel with repr: the gains come back bit for bit, not to a print precision
    np.testing.assert_array_equal(back.K0, gains.K0)
    assert back.case_id == "0.9M/g_command/healthy"


def test_run_event_round_trip():
    event = RunEvent(EventKind.FAILURE_DETECTED, "controller_node", 2.1, 2_100_000_000, details={"failure_type": "x"})
    (back,) = RunEvent.from_msg(_through_cdr(event.to_msg()))
    assert back == event
    assert back.kind == "failure_detected"  # a str enum: kinds compare with their names


def test_ready_round_trip():
    ready = Ready("controller_node", ("/afti/measurement", "/afti/reference", "/afti/failure/status"))
    assert Ready.from_msg(_through_cdr(ready.to_msg(5))) == [ready]


def test_run_metadata_round_trip(gains):
    record = RunMetadata(
        mode="lockstep", flight_condition="0.9M", maneuver="g_command", case_id="0.9M/g_command/healthy",
        integrator_policy="bumpless", detection_delay_s=0.1, sampling_time_s=0.02, failure_time_s=2.0,
        failure=FailureEvent("right_tail_floating", 2.0, "scheduled"), gains=(gains,), description="demo",
        package_version="0.1.0", recorder="afti_fcs recorder_node", started_ns=1, stopped_ns=2,
        message_counts={"/afti/measurement": 301},
    )  # fmt: skip
    values = record.to_metadata()
    assert all(isinstance(v, str) for v in values.values())
    assert values["healthy.K0"].startswith("[[")  # flat keys, readable in any MCAP tool
    assert RunMetadata.from_metadata(values) == record


def test_run_metadata_keeps_a_partial_failures_effectiveness():
    record = RunMetadata(failure=FailureEvent("rudder_partial", 2.0, "service", effectiveness=0.3))
    values = record.to_metadata()
    assert values["failure.effectiveness"] == "0.3"
    assert RunMetadata.from_metadata(values) == record
    with pytest.raises(MessageError, match="key 'effectiveness' must be in"):
        RunMetadata.from_metadata({**values, "failure.effectiveness": "1.5"})


def test_merged_lays_later_fields_over_earlier():
    start = RunMetadata(mode="lockstep", flight_condition="0.9M", started_ns=1)
    final = RunMetadata(mode="lockstep", stopped_ns=9, message_counts={"/a": 1})
    merged = start.merged(final)
    assert (merged.flight_condition, merged.started_ns, merged.stopped_ns) == ("0.9M", 1, 9)


@pytest.mark.parametrize(
    ("drop", "match"),
    [("failure_type", "no key 'failure_type'"), ("time_s", "no key 'time_s'")],
)
def test_a_failure_event_missing_a_key_is_refused(drop, match):
    msg = FailureEvent("right_tail_floating", 2.0, "scheduled").to_msg(0)
    msg.status[0].values = [kv for kv in msg.status[0].values if kv.key != drop]
    with pytest.raises(MessageError, match=f"/afti/failure: {match}"):
        FailureEvent.from_msg(msg)


def test_an_unknown_failure_type_is_refused():
    msg = FailureEvent("right_tail_floating", 2.0, "scheduled").to_msg(0)
    next(kv for kv in msg.status[0].values if kv.key == "failure_type").value = "left_wing_missing"
    with pytest.raises(MessageError, match="unknown failure type 'left_wing_missing'"):
        FailureEvent.from_msg(msg)


def test_a_gain_matrix_that_is_not_json_is_refused(gains):
    msg = gains.to_msg()
    next(kv for kv in msg.status[0].values if kv.key == "K1").value = "[[1, 2"
    with pytest.raises(MessageError, match="key 'K1' should be JSON"):
        GainSet.from_msg(msg)


def test_an_unknown_event_kind_is_refused():
    msg = RunEvent(EventKind.RUN_START, "plant_node", 0.0, 0).to_msg()
    msg.status[0].message = "lunch"
    with pytest.raises(MessageError, match="unknown event kind 'lunch'"):
        RunEvent.from_msg(msg)


@pytest.mark.parametrize(
    ("key", "value", "match"),
    [
        ("effective_stamp_ns", "soon", "key 'effective_stamp_ns' should be an integer"),
        ("K0", "[[1, 2], [3]]", "key 'K0' should be a finite matrix"),
        ("sigma", "[1, [2]]", "key 'sigma' should be a finite list of numbers"),
        ("M", "[[NaN]]", "key 'M' should be a finite matrix"),
    ],
    ids=["stamp", "ragged", "sigma", "nan"],
)
def test_a_malformed_gain_value_is_a_message_error_not_a_crash(gains, key, value, match):
    msg = gains.to_msg()
    next(kv for kv in msg.status[0].values if kv.key == key).value = value
    with pytest.raises(MessageError, match=match):
        GainSet.from_msg(msg)


def test_an_older_recordings_metadata_keeps_what_it_has():
    # The record as the recorder of version 0.1.0 (before the typed records) wrote it: partial gain keys.
    old = {"mode": "lockstep", "flight_condition": "0.9M", "healthy.K0": "[[1.0]]", "healthy.alpha_bar": "1.0",
           "failure.surface": "right_tail", "message_counts": '{"/afti/measurement": 301}'}  # fmt: skip
    record = RunMetadata.from_metadata(old)
    assert (record.mode, record.flight_condition, record.gains) == ("lockstep", "0.9M", ())
    assert record.message_counts == {"/afti/measurement": 301}


def test_the_readme_names_every_event_kind():
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    (row,) = [line for line in readme.splitlines() if line.startswith("| `/afti/events`")]
    assert [k.value for k in EventKind if k.value not in row] == []
