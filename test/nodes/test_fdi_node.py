"""fdi_node in the loop: the controller reconfigures on the detector's word, as the batch simulator does.

The detection demo's scenario (config/params/demo/g_command_failure_detect_lockstep.yaml: 0.9M, 9 g,
right tail floating at 2 s, Table 3-1 limits on in the plant and in the detector's actuator model,
moderate turbulence, tactical-IMU noise, seed 1):
the injector tells only the plant; fdi_node must find the failure from the measurement and the
commands, and the lockstep run must be the batch run with the same detector in the loop (1e-9).
The same on an aircraft with surface position sensors
(g_command_failure_detect_surface_sensors_lockstep.yaml): the plant publishes what they read and
fdi_node reads them too.
"""

from __future__ import annotations

import numpy as np
import pytest
from support.loops import relative_error
from support.process import PARAMS, fly

from afti_fcs.core.errors import ConfigError
from afti_fcs.core.sensors import SURFACE_SENSOR_NAMES, load_sensor_noise
from afti_fcs.graph.demo import batch_result, fly_recorded, recorded_graph
from afti_fcs.recording.reader import open_recording
from afti_fcs.wire import topics
from afti_fcs.wire.records import DetectionRecord, EventKind, GainSet

pytestmark = pytest.mark.graph

T_NS = 20_000_000
REL = 1e-9  # issue 11: lockstep with fdi_node reproduces the batch detector run within 1e-9 (same seed)
PARAMS_FILE = PARAMS / "demo" / "g_command_failure_detect_lockstep.yaml"
SENSORS_FILE = PARAMS / "demo" / "g_command_failure_detect_surface_sensors_lockstep.yaml"
FAILURE_K = 100  # the right tail floats from t = 2 s: sample 100 is measured before it does


@pytest.fixture(scope="module")
def detect_run(tmp_path_factory):
    import domain_coordinator

    with domain_coordinator.domain_id() as domain:
        return fly(
            PARAMS_FILE, domain, tmp_path_factory.mktemp("detect"), nodes=(*topics.CONTROL_NODES, topics.FDI_NODE)
        )


@pytest.fixture(scope="module")
def sensors_run(tmp_path_factory):
    import domain_coordinator

    with domain_coordinator.domain_id() as domain:
        return fly(
            SENSORS_FILE, domain, tmp_path_factory.mktemp("sensors"), nodes=(*topics.CONTROL_NODES, topics.FDI_NODE)
        )


@pytest.fixture(params=["plain", "surface_sensors"])
def detected(request):
    """(params file, run) of each scenario: without and with the surface position sensors (flown when asked)."""
    if request.param == "plain":
        return PARAMS_FILE, request.getfixturevalue("detect_run")
    return SENSORS_FILE, request.getfixturevalue("sensors_run")


def test_the_detector_finds_the_floating_right_tail_and_the_controller_swaps_on_its_word(detected):
    _params, run = detected
    run.assert_clean()
    (detection,) = [DetectionRecord.from_msg(m) for m in run.collector.got(topics.DETECTION)]
    assert detection.failure_type == "right_tail_floating"
    assert 2.0 <= detection.time_s <= 2.0 + 0.25  # the p95 latency goal
    gains = [g for m in run.collector.got(topics.GAINS) for g in GainSet.from_msg(m)]
    assert [g.model for g in gains] == ["healthy", "failed"]
    # the swap is at the sample after the one the detector spoke at, with gains for what it named
    assert gains[1].effective_stamp_ns == round(detection.time_s / 0.02 + 1) * T_NS
    assert gains[1].failure_type == "right_tail_floating"
    detected = [e for e in run.collector.events() if e.kind is EventKind.FAILURE_DETECTED]
    assert detected and detected[0].details["source"] == "detector"


def test_lockstep_with_the_detector_is_the_batch_run_with_it(detected):
    params, detect_run = detected
    batch, _case = batch_result(params, "keep")
    n = len(batch.t_s)
    detect_run.assert_is_the_batch_run(batch, rel=REL)
    detection = batch.info["detection"]
    (heard,) = [DetectionRecord.from_msg(m) for m in detect_run.collector.got(topics.DETECTION)]
    assert (heard.failure_type, heard.time_s) == (detection.failure.name, pytest.approx(detection.time_s, abs=1e-9))
    # the evidence topic carries the detector's per-hypothesis evidence of every sample
    e_stamps, evidence = detect_run.collector.vectors(topics.EVIDENCE)
    np.testing.assert_array_equal(e_stamps, np.arange(n) * T_NS)
    names = detect_run.collector.got(topics.EVIDENCE)[0].name
    expected = np.array([[step[h] for h in names] for step in batch.info["evidence"]])
    assert relative_error(evidence, expected) < REL


def test_without_surface_sensors_the_plant_publishes_none(detect_run):
    assert detect_run.collector.count(topics.SURFACE_SENSORS) == 0


def test_the_plant_publishes_the_surface_sensors_every_sample_as_the_batch_run_reads_them(sensors_run):
    batch, _case = batch_result(SENSORS_FILE, "keep")
    n = len(batch.t_s)
    # once per sample, stamped as that sample's measurement
    stamps, readings = sensors_run.collector.vectors(topics.SURFACE_SENSORS)
    np.testing.assert_array_equal(stamps, np.arange(n) * T_NS)
    np.testing.assert_array_equal(stamps, sensors_run.collector.vectors(topics.MEASUREMENT)[0])
    (first,) = {tuple(m.name) for m in sensors_run.collector.got(topics.SURFACE_SENSORS)}
    assert first == SURFACE_SENSOR_NAMES
    assert {m.header.frame_id for m in sensors_run.collector.got(topics.SURFACE_SENSORS)} == {topics.SURFACES_FRAME}
    assert relative_error(readings, batch.surface_measured) < REL
    # the floating right tail reads its trim, 0, within the sensor's noise; the working left tail moves
    right = SURFACE_SENSOR_NAMES.index("right_tail")
    std = load_sensor_noise("default").std_surface[right]
    after = readings[FAILURE_K + 1 :]
    assert np.all(np.abs(after[:, right]) < 6 * std)
    assert np.abs(after[:, SURFACE_SENSOR_NAMES.index("left_tail")]).max() > 100 * std


def test_the_recorder_awaits_the_surface_sensors_only_where_the_plant_publishes_them(tmp_path):
    def awaited(params_file, overrides=None) -> list[str]:
        graph = recorded_graph(params_file, tmp_path / "run.mcap", tmp_path / "logs", overrides=overrides,
                               extra_nodes=(topics.FDI_NODE,))  # fmt: skip
        (recorder,) = [spec for spec in graph.specs if spec.node_name == topics.RECORDER_NODE]
        return recorder.overrides["await_topics"].strip("[]").split(", ")

    assert topics.SURFACE_SENSORS.name in awaited(SENSORS_FILE)
    # not published: awaiting it would hold the run's start until the plant's startup timeout
    assert topics.SURFACE_SENSORS.name not in awaited(PARAMS_FILE)
    assert topics.SURFACE_SENSORS.name not in awaited(SENSORS_FILE, {topics.PLANT_NODE: {"surface_sensors": "false"}})
    assert topics.SURFACE_SENSORS.name in awaited(PARAMS_FILE, {topics.PLANT_NODE: {"surface_sensors": "true"}})
    assert topics.MEASUREMENT.name in awaited(PARAMS_FILE)


@pytest.mark.usefixtures("ros_environ")
def test_the_recorder_records_the_surface_sensors_once_per_sample(tmp_path):
    # afti-fcs demo's way: the recorder awaits the topic (it is published), the run starts and is recorded whole
    run = fly_recorded(SENSORS_FILE, tmp_path / "run.mcap", tmp_path / "logs", extra_nodes=(topics.FDI_NODE,))
    rec = open_recording(run.mcap)
    assert rec.finished
    counts = rec.counts()
    assert counts.get(topics.MEASUREMENT.name) == counts.get(topics.SURFACE_SENSORS.name) == 301  # 6 s at 50 Hz


def test_the_batch_twin_refuses_a_detector_reading_sensors_the_plant_does_not_publish():
    with pytest.raises(ConfigError, match="surface_sensors is false"):
        batch_result(SENSORS_FILE, "keep", plant_overrides={"surface_sensors": False})


def test_a_detector_reading_surface_sensors_the_plant_does_not_publish_holds_the_start_and_says_why(tmp_path):
    """fdi_node says on /afti/ready when its inputs are matched, and the plant waits for it: with the surface
    readings never published the run does not start, the plant names fdi_node, fdi_node names the parameter."""
    import domain_coordinator

    overrides = {topics.PLANT_NODE: {"surface_sensors": "false", "startup_timeout_s": "15.0"}}
    with domain_coordinator.domain_id() as domain:
        run = fly(SENSORS_FILE, domain, tmp_path, overrides=overrides, nodes=(*topics.CONTROL_NODES, topics.FDI_NODE),
                  timeout_s=60.0)  # fmt: skip
    assert run.plant_returncode == 1
    logs = {e.name: e.log.read_text(errors="replace") for e in run.exits}
    assert "fdi_node's inputs matched (/afti/ready)" in logs[topics.PLANT_NODE]
    assert "plant_node publishes it only with surface_sensors true" in logs[topics.FDI_NODE]
    assert run.collector.count(topics.MEASUREMENT) == 0  # t = 0 never came
