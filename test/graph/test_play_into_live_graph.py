"""``afti-fcs play``: it does not steer a live loop unless asked to, nor run unsecured; --start-offset and --loop."""

from __future__ import annotations

import signal
import subprocess
import sys

import pytest
from support.process import matched, start_node, wait_for

from afti_fcs.core.cases import load_case
from afti_fcs.core.runs import simulate_case
from afti_fcs.core.simulation import SimulationOptions
from afti_fcs.recording.batch import write_batch_mcap
from afti_fcs.recording.reader import open_recording
from afti_fcs.wire import topics
from afti_fcs.wire.messages import MEASUREMENT_NAMES, joint_state
from afti_fcs.wire.records import RunMetadata


@pytest.fixture
def recording(tmp_path):
    case = load_case("0.9M", "g_command", "healthy")
    path = tmp_path / "batch.mcap"
    result = simulate_case(case, SimulationOptions(duration_s=0.4))
    write_batch_mcap(result, path, period_s=0.02, metadata=RunMetadata(case_id=case.case_id))
    return path


def _play(env, *args: str) -> subprocess.CompletedProcess:
    argv = [sys.executable, "-m", "afti_fcs.cli", "play", *args]
    return subprocess.run(argv, env=env, capture_output=True, text=True, timeout=60)


@pytest.mark.graph
def test_play_refuses_the_loops_inputs_while_a_loop_node_reads_them(ros_env, recording, make_probe):
    # a node named as the loop's controller, reading the measurement, as a live graph's controller does
    make_probe(topics.CONTROLLER_NODE, subscribe=[topics.MEASUREMENT])
    refused = _play(ros_env, str(recording), "--rate", "20")
    assert refused.returncode == 2, refused.stderr
    lines = refused.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("afti-fcs: error: refusing to play into a live graph"), lines
    assert f"{topics.MEASUREMENT.name} is read by {topics.CONTROLLER_NODE}" in lines[0]
    # what the loop does not act on may be played, and so may everything when asked for
    assert _play(ros_env, str(recording), "--rate", "20", "--topics", topics.STATE.name).returncode == 0
    forced = _play(ros_env, str(recording), "--rate", "20", "--into-live-graph")
    assert forced.returncode == 0, forced.stderr
    assert "played" in forced.stdout


@pytest.mark.graph
def test_play_refuses_to_run_unsecured(ros_env, recording):
    refused = _play({**ros_env, "ROS_SECURITY_ENABLE": "true"}, str(recording))
    assert refused.returncode == 2
    assert "ROS_SECURITY_ENABLE=true" in refused.stderr and "refusing to run unsecured" in refused.stderr


def _stamps_s(probe) -> list[float]:
    return [round(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, 6) for m in probe.got(topics.STATE)]


@pytest.mark.graph
def test_start_offset_skips_what_came_before_it(ros_env, recording, make_probe):
    """The 0.4 s batch recording has a state at each t_k = 0, 0.02, ..., 0.4 s; 0.2 s in, k = 10 ... 20 remain."""
    probe = make_probe("test_listener", subscribe=[topics.STATE])
    played = _play(ros_env, str(recording), "--rate", "4", "--topics", topics.STATE.name, "--start-offset", "0.2",
                   "--wait-for-subscribers", "1")  # fmt: skip
    assert played.returncode == 0, played.stderr
    assert "playing 11 messages, 0.20 s of log time at --rate 4: 0.05 s" in played.stdout
    wait_for(lambda: probe.count(topics.STATE) >= 11, 10.0, lambda: "the 11 states")
    assert _stamps_s(probe) == [round(0.02 * k, 6) for k in range(10, 21)]


@pytest.mark.graph
def test_a_start_offset_past_the_end_is_one_line(ros_env, recording):
    refused = _play(ros_env, str(recording), "--start-offset", "5")
    assert refused.returncode == 2
    (line,) = refused.stderr.strip().splitlines()
    assert line == "afti-fcs: error: --start-offset 5 s is past the recording's end (0.40 s of log time)"


@pytest.mark.graph
def test_loop_plays_again_until_interrupted(ros_env, recording, make_probe):
    probe = make_probe("test_listener", subscribe=[topics.STATE])
    argv = [sys.executable, "-m", "afti_fcs.cli", "play", str(recording), "--topics", topics.STATE.name,
            "--rate", "4", "--loop", "--wait-for-subscribers", "1"]  # fmt: skip
    proc = subprocess.Popen(argv, env=ros_env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(lambda: probe.count(topics.STATE) >= 3 * 21, 30.0, lambda: "three passes of 21 states")
    finally:
        proc.send_signal(signal.SIGINT)
        _out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130 and err.strip().startswith("afti-fcs: interrupted (played "), err
    stamps = _stamps_s(probe)[: 3 * 21]
    assert stamps == [round(0.02 * k, 6) for k in range(21)] * 3  # each pass the whole recording, in order


@pytest.mark.graph
def test_play_into_a_namespace_reaches_the_graph_there_and_refuses_its_live_loop(ros_env, recording, make_probe):
    """``--namespace /jet2``: the recording's /afti/state reaches /jet2's readers (not the root's), and /jet2's
    live controller stops it; at the root that controller is another aircraft's, so play goes ahead."""
    make_probe(topics.CONTROLLER_NODE, subscribe=[topics.MEASUREMENT], namespace="/jet2")
    jet2 = make_probe("test_listener", subscribe=[topics.STATE], namespace="/jet2")
    root = make_probe("test_listener", subscribe=[topics.STATE])
    refused = _play(ros_env, str(recording), "--rate", "20", "--namespace", "/jet2")
    assert refused.returncode == 2, refused.stderr
    (line,) = refused.stderr.strip().splitlines()
    assert f"/jet2{topics.MEASUREMENT.name} is read by {topics.CONTROLLER_NODE}" in line, line
    played = _play(ros_env, str(recording), "--rate", "4", "--topics", topics.STATE.name, "--namespace", "/jet2",
                   "--wait-for-subscribers", "1")  # fmt: skip
    assert played.returncode == 0, played.stderr
    assert "played 21 messages on 1 topics into /jet2" in played.stdout
    wait_for(lambda: jet2.count(topics.STATE) >= 21, 10.0, lambda: "the 21 states in /jet2")
    assert _stamps_s(jet2) == [round(0.02 * k, 6) for k in range(21)]
    assert root.count(topics.STATE) == 0  # another aircraft's topic: nothing reached it
    at_root = _play(ros_env, str(recording), "--rate", "20")
    assert at_root.returncode == 0, at_root.stderr


@pytest.mark.graph
def test_what_is_forced_into_a_live_loop_is_recorded_apart(tmp_path, ros_env, recording, make_probe, processes):
    """``--into-live-graph`` beside a live plant: the recording's /afti/measurement keeps the plant's alone."""
    path = tmp_path / "live.mcap"
    rec = start_node("recorder_node", ros_env, tmp_path / "recorder.log",
                     params={"output_path": str(path), "topics": f"[{topics.MEASUREMENT.name}]"})  # fmt: skip
    processes.append(rec)
    plant = make_probe(topics.PLANT_NODE).publisher(topics.MEASUREMENT)
    make_probe(topics.CONTROLLER_NODE, subscribe=[topics.MEASUREMENT])  # the live loop that play would refuse
    wait_for(lambda: matched(plant), 20.0, "the recorder to subscribe", process=rec)
    for k in range(5):
        plant.publish(joint_state(k * 20_000_000, MEASUREMENT_NAMES, [0.0] * 14))
    forced = _play(ros_env, str(recording), "--rate", "20", "--topics", topics.MEASUREMENT.name, "--into-live-graph",
                   "--wait-for-subscribers", "2")  # fmt: skip
    assert forced.returncode == 0, forced.stderr
    assert rec.stop(signal.SIGINT, timeout_s=20) == 0, rec.output()
    counts = open_recording(path).counts()
    assert counts[topics.MEASUREMENT.name] == 5  # the plant's
    assert counts["/afti/refused/measurement"] == 21  # the batch recording's 21 samples, 0 ... 0.4 s
