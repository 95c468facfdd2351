"""Recorded runs of the real graph (issue 4): no loss, the batch reference, healthy vs failed.

Each run is the node graph plus recorder_node, flown and stopped by
:func:`afti_fcs.graph.demo.fly_recorded` exactly as ``afti-fcs demo`` does it.
"""

from __future__ import annotations

import signal
import time

import numpy as np
import pytest
from support.process import PARAMS, wait_for
from support.recordings import frames_of, max_relative_difference

from afti_fcs.core.indices import Surface
from afti_fcs.graph.demo import STOP_ORDER, batch_reference, check_exits, fly_recorded, recorded_graph
from afti_fcs.recording.reader import open_recording
from afti_fcs.recording.runs import load_run
from afti_fcs.reports.comparison import differences
from afti_fcs.wire import topics
from afti_fcs.wire.messages import stamp_ns, status_values
from afti_fcs.wire.records import FailureEvent, FailureStatus

# The launcher passes this process's environment on to the nodes: ros_environ gives it the test's domain.
pytestmark = [pytest.mark.graph, pytest.mark.usefixtures("ros_environ")]

PER_SAMPLE = (
    topics.MEASUREMENT, topics.STATE, topics.SURFACES, topics.ACTUATOR_COMMAND, topics.REFERENCE,
    topics.ERROR, topics.INTEGRATOR, topics.TIMING,
)  # fmt: skip


def _of(msg, node: str) -> bool:
    return bool(msg.status) and msg.status[0].name == f"afti_fcs/{node}"


def _frame(name: str) -> str:
    return next(t.frame_id for t in topics.AFTI_TOPICS if t.name == name)


def test_twenty_second_lockstep_run_is_recorded_without_loss(tmp_path):
    params = PARAMS / "cases" / "0.9M_g_command_healthy.yaml"
    run = fly_recorded(params, tmp_path / "run.mcap", tmp_path / "logs", label="20 s",
                       plant_overrides={"duration_s": "20.0"})  # fmt: skip
    rec = open_recording(run.mcap)
    assert rec.finished
    counts = rec.counts()
    samples = int(round(20.0 / 0.02)) + 1  # k = 0..1000: the plant publishes each per-sample topic once per k
    for topic in PER_SAMPLE:
        assert counts.get(topic.name) == samples, topic.name
    # The injector's status covers every sample once, a run of samples per message: one per tick here (healthy).
    covered = []
    for _r, m in rec.decoded(topics.FAILURE_STATUS.name):
        status = FailureStatus.from_msg(m)
        assert not status.failed
        covered += status.span(round(stamp_ns(m.header.stamp) / 20_000_000))
    assert covered == list(range(samples))
    assert counts.get(topics.FAILURE_STATUS.name) <= samples // 10 + 2
    assert counts.get(topics.GAINS.name) == 1  # healthy run: the start-up gain set only
    assert counts.get(topics.RUN_START.name) == 1
    # The tick every 10th sample (lockstep_tick_samples), t = 0, 0.2, ..., 20 s, and yet nothing waited for it.
    tick_s = [round(stamp_ns(m.header.stamp) * 1e-9, 9) for _r, m in rec.decoded(topics.TICK.name)]
    assert tick_s == [round(0.2 * i, 9) for i in range(101)]
    # /clock every 5th sample (lockstep_clock_samples), t = 0, 0.1, ..., 20 s: the run's last sample is one.
    clock_s = [round(stamp_ns(m.clock) * 1e-9, 9) for _r, m in rec.decoded("/clock")]
    assert clock_s == [round(0.1 * i, 9) for i in range(201)]
    # The loop's inputs came as the senders packed them, so each was read straight from its bytes (VectorReader).
    plant = [status_values(m) for _r, m in rec.decoded(topics.DIAGNOSTICS.name) if _of(m, topics.PLANT_NODE)]
    assert int(plant[-1]["commands_read"]) >= samples - 1  # its last status, at the end of the run
    assert plant[-1]["commands_read_directly"] == plant[-1]["commands_read"]
    for values in (status_values(m) for _r, m in rec.decoded(topics.DIAGNOSTICS.name)):
        if "inputs_read" in values:  # the controller's
            assert values["inputs_read_directly"] == values["inputs_read"]
    # Every stamped message of the graph has its topic's frame_id (test/recording/test_frames.py).
    frames = frames_of(run.mcap)
    assert frames.keys() >= {t.name for t in (*PER_SAMPLE, topics.FAILURE_STATUS)}
    for name, seen in frames.items():
        assert seen == {_frame(name)}, name


def test_a_recorder_held_off_the_cpu_paces_the_lockstep_run_and_loses_nothing(tmp_path):
    # A recorder that falls behind (here stopped for 3 s, as a SCHED_FIFO loop on both cores or a stalled disk
    # would hold it) used to lose what overflowed its 1000-sample history while the plant flew on: a 60 s run
    # with the plant and controller on SCHED_FIFO recorded 2703 of 3001 measurements, and said nothing. The
    # plant now stays at most lockstep_recorder_lead_samples (500) ahead of what the recorder says it took.
    params = PARAMS / "cases" / "0.9M_g_command_healthy.yaml"
    mcap, logs = tmp_path / "run.mcap", tmp_path / "logs"
    graph = recorded_graph(params, mcap, logs, overrides={"plant_node": {"duration_s": "60.0"}})
    graph.start()
    try:
        plant_log = logs / "plant_node.log"
        wait_for(lambda: plant_log.exists() and "event run_start" in plant_log.read_text(), 90.0, "the run start",
                 process=graph.processes["plant_node"])  # fmt: skip
        time.sleep(0.2)
        recorder = graph.processes["recorder_node"]
        recorder.send_signal(signal.SIGSTOP)
        try:
            time.sleep(3.0)  # under lockstep_recorder_wait_s (30 s): a stopped recorder is waited for
        finally:
            recorder.send_signal(signal.SIGCONT)
        rc = graph.wait("plant_node", 120.0)
    finally:
        exits = graph.stop(order=[n for n in STOP_ORDER if n in graph.processes])
    check_exits(exits, rc, 120.0, logs)
    rec = open_recording(mcap)
    counts = rec.counts()
    for topic in PER_SAMPLE:
        assert counts.get(topic.name) == 3001, topic.name
    assert "without waiting for it" not in plant_log.read_text(), "the plant never gave up on the recorder"
    plant = [status_values(m) for _r, m in rec.decoded(topics.DIAGNOSTICS.name) if _of(m, topics.PLANT_NODE)]
    assert int(plant[-1]["recorder_pauses"]) >= 1  # it did wait: the stop held the recorder back


def test_recorded_lockstep_failure_run_matches_the_batch_reference(tmp_path):
    params = PARAMS / "demo" / "g_command_failure_lockstep.yaml"
    flown = fly_recorded(params, tmp_path / "ros.mcap", tmp_path / "logs", label="ROS")
    ros = load_run(flown.mcap, label="ROS")
    batch = load_run(batch_reference(params, tmp_path / "batch.mcap", "keep"), label="batch")
    assert ros.result.t_s.shape == batch.result.t_s.shape
    assert max_relative_difference(ros, batch) < 1e-9  # issue 4: a recorded lockstep run matches the batch reference
    assert all(np.isfinite(d.rms) for d in differences(ros, batch) if d.samples)
    kinds = [e.kind for e in ros.events]
    for kind in ("run_start", "failure_applied", "failure_detected", "reconfigured", "run_complete"):
        assert kind in kinds
    assert ros.event_time("reconfigured") - ros.event_time("failure_applied") == pytest.approx(0.1, abs=1e-9)
    # The status spans: healthy through sample 99, failed from sample 100 (failure_time_s 2.0 is before t_101).
    failed_from = [
        (round(stamp_ns(m.header.stamp) / 20_000_000), status.samples, status.failed)
        for _r, m in open_recording(flown.mcap).decoded(topics.FAILURE_STATUS.name)
        for status in [FailureStatus.from_msg(m)]
    ]
    covered = [j for k, n, _f in failed_from for j in range(k, k + n)]
    assert covered == list(range(ros.result.t_s.size))
    assert {j for k, n, f in failed_from if f for j in range(k, k + n)} == set(range(100, ros.result.t_s.size))
    # The typed records: the controller's announcements and the injector's failure, as the recorder kept them,
    # are the records the batch export writes for the same scenario (Tables 5-1/5-2 gains, bit for bit).
    assert [g.model for g in ros.gain_sets] == ["healthy", "failed"]
    assert ros.gain_sets == batch.gain_sets
    assert ros.failure == batch.failure == FailureEvent("right_tail_floating", 2.0, "scheduled")
    assert ros.metadata.gains == batch.metadata.gains
    assert ros.metadata.failure == batch.metadata.failure

    def events(run, kinds=("failure_applied", "failure_detected", "reconfigured")):
        return [(e.kind, e.time_s, dict(e.details)) for e in run.events if e.kind in kinds]

    # The plant's and the controller's events of the failure and the swap: same instants, same details.
    assert events(ros) == events(batch)
    assert len(events(ros)) == 3


def test_recorded_healthy_vs_failed_left_tail_about_twice(tmp_path):
    """Eslinger Ch. V: with the right tail floating the left tail deflects about twice the healthy elevator."""
    peaks = {}
    for kind in ("healthy", "failed"):
        params = PARAMS / "cases" / f"0.9M_g_command_{kind}.yaml"
        flown = fly_recorded(params, tmp_path / f"{kind}.mcap", tmp_path / f"logs_{kind}", label=kind)
        run = load_run(flown.mcap, label=kind)
        peaks[kind] = np.nanmax(np.abs(run.result.deflection[:, Surface.LEFT_TAIL]))
    assert 1.8 < peaks["failed"] / peaks["healthy"] < 2.2
