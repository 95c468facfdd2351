"""The detection study's bookkeeping, and one healthy and one failed run of it (0.9M, 9 g)."""

from __future__ import annotations

import pytest

from afti_fcs.core.detection.study import (
    QUICK_HEALTHY_SEEDS,
    StudyOutcome,
    StudyRun,
    fly,
    study_runs,
    summarize,
)


def _outcome(failure, t_f, detected, t_d, fc="0.9M", maneuver="g_command", flight_s=6.0) -> StudyOutcome:
    return StudyOutcome(StudyRun(fc, maneuver, failure, t_f, 0), flight_s, detected, t_d, None if t_d is None else 1.0)


def test_quick_study_has_at_least_100_healthy_runs_over_every_case():
    runs = study_runs(quick=True)
    healthy = [r for r in runs if r.failure is None]
    assert len(healthy) == 28 * QUICK_HEALTHY_SEEDS >= 100  # the issue: --quick still has >= 100 healthy runs
    assert {(r.flight_condition, r.maneuver) for r in runs} == {(r.flight_condition, r.maneuver) for r in healthy}
    assert len({r.seed for r in runs if r.failure is not None}) == len(runs) - len(healthy)  # no seed reused


def test_full_study_has_1000_healthy_runs_and_every_kind():
    runs = study_runs(quick=False)
    assert sum(r.failure is None for r in runs) >= 1000
    assert {r.failure.rsplit("_", 1)[1] for r in runs if r.failure} == {"floating", "stuck", "partial"}


def test_summary_counts_false_alarms_misses_isolation_and_latency():
    outcomes = [
        _outcome(None, None, None, None),  # quiet healthy run
        _outcome(None, None, "rudder_stuck", 3.0),  # false alarm in a healthy run
        _outcome("right_tail_floating", 2.0, "right_tail_floating", 2.04),  # right, 40 ms
        _outcome("right_tail_floating", 2.0, "left_tail_floating", 2.10),  # detected, wrong surface, 100 ms
        _outcome("right_tail_stuck", 2.0, "right_tail_stuck", 1.5),  # before the failure: a false alarm
        _outcome("rudder_stuck", 1.0, None, None),  # missed
    ]
    s = summarize(outcomes, method="test")
    assert (s["runs_failed"], s["runs_healthy"], s["healthy_flight_s"]) == (4, 2, 12.0)
    assert (s["false_alarms"], s["missed"]) == (2, 1)
    assert s["isolation_accuracy"] == 0.5  # of the two detected after their failure, one named right
    assert s["detection_latency_max_s"] == pytest.approx(0.10)
    assert s["detection_latency_p50_s"] == pytest.approx(0.07)
    assert s["right_tail_floating"]["runs"] == 2 and s["right_tail_floating"]["detected"] == 2


def test_a_healthy_run_stays_quiet_and_the_thesis_failure_is_found():
    quiet = fly(StudyRun("0.9M", "g_command", None, None, 3), method="default")
    assert quiet.detected is None and not quiet.false_alarm
    found = fly(StudyRun("0.9M", "g_command", "right_tail_floating", 1.5, 10_003), method="default")
    assert found.isolated and 0.0 <= found.latency_s <= 0.25  # the p95 goal for this failure


def test_surface_sensors_see_a_jammed_tail_before_its_force_does():
    """0.6M pitch pointing, right tail jammed 0.5 s in: the study's slowest stuck-tail run without sensors.

    Without sensors the jam shows only through the moment of the tail's missing motion, which must
    outgrow moderate turbulence; a position sensor shows the tail not following its command as soon
    as the command has moved it a few sensor stds (0.05 deg, config/disturbances.yaml).
    """
    run = StudyRun("0.6M", "pitch_pointing", "right_tail_stuck", 0.5, 10_066)
    without = fly(run, method="glr")
    with_sensors = fly(run, method="glr", surface_sensors=True)
    assert without.isolated and with_sensors.isolated
    assert with_sensors.latency_s < without.latency_s - 0.05
    assert with_sensors.latency_s <= 0.06 + 1e-9
