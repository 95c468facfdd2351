"""``afti-fcs play`` does not steer a live loop unless asked to, and does not run unsecured (issue: faults)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from afti_fcs.core.cases import load_case
from afti_fcs.core.runs import simulate_case
from afti_fcs.core.simulation import SimulationOptions
from afti_fcs.recording.batch import write_batch_mcap
from afti_fcs.wire import topics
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
