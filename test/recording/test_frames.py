"""Every stamped message carries its topic's frame_id: the frame of a vector in space, else what it is.

The loop's vectors are in the thesis' body stability axes (x forward, y right,
z down: not REP 103's body frame, so an explicit ``_frd`` suffix, as REP 103
allows for another convention); the surfaces are one entry per effector. Checked on the
batch export here and on the real graph's recording in
test/graph/test_recorded_runs.py (both through :func:`frames_of`).
"""

from __future__ import annotations

from support.recordings import frames_of

from afti_fcs.core.cases import load_case
from afti_fcs.core.failures import FailureKind
from afti_fcs.core.indices import ModelKind
from afti_fcs.core.runs import simulate_case
from afti_fcs.core.simulation import SimulationOptions
from afti_fcs.recording.batch import write_batch_mcap
from afti_fcs.recording.runs import load_run
from afti_fcs.wire import topics
from afti_fcs.wire.records import RunMetadata


def test_every_topic_names_a_frame_and_the_loop_vectors_are_in_stability_axes():
    assert all(t.frame_id for t in topics.AFTI_TOPICS if t is not topics.STICK)  # /afti/stick: the joystick's
    loop = (topics.MEASUREMENT, topics.STATE, topics.REFERENCE, topics.ERROR, topics.INTEGRATOR)
    assert {t.frame_id for t in loop} == {"afti_stability_axes_frd"}
    assert "base_link" not in {t.frame_id for t in topics.AFTI_TOPICS}  # not REP 103's body frame


def test_the_batch_export_stamps_every_message_with_its_topics_frame(tmp_path):
    case = load_case("0.9M", "g_command", ModelKind.HEALTHY)
    result = simulate_case(case, SimulationOptions(duration_s=1.0, failure_time_s=0.5, detection_delay_s=0.1))
    path = write_batch_mcap(result, tmp_path / "batch.mcap", period_s=0.02, metadata=RunMetadata(case_id=case.case_id))
    frames = frames_of(path)
    expected = {t.name: {t.frame_id} for t in topics.AFTI_TOPICS}
    assert frames  # the export holds stamped messages
    for name, seen in frames.items():
        assert seen == expected[name], name


def test_the_batch_export_keeps_a_partial_failures_effectiveness(tmp_path):
    """The exported /afti/failure and metadata say how much of the surface was left, as the graph's do."""
    case = load_case("0.9M", "g_command", ModelKind.HEALTHY)
    options = SimulationOptions(duration_s=1.0, failure_time_s=0.5, detection_delay_s=0.1,
                                failure_kind=FailureKind.PARTIAL, failure_effectiveness=0.8)  # fmt: skip
    result = simulate_case(case, options)
    path = write_batch_mcap(result, tmp_path / "batch.mcap", period_s=0.02, metadata=RunMetadata(case_id=case.case_id))
    run = load_run(path)
    assert run.failure is not None and run.failure.failure_type == "right_tail_partial"
    assert run.failure.failure.effectiveness == 0.8
