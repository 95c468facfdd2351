"""The detection study's bookkeeping, and one healthy and one failed run of it (0.9M, 9 g)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from afti_fcs.core.cases import load_case
from afti_fcs.core.detection import make_detector
from afti_fcs.core.detection.study import (
    FULL_INSTANTS_S,
    PARTIAL_EFFECTIVENESSES,
    QUICK_HEALTHY_SEEDS,
    QUICK_INSTANTS_S,
    StudyOutcome,
    StudyRun,
    fly,
    study_runs,
    summarize,
)
from afti_fcs.core.disturbances import Disturbances
from afti_fcs.core.indices import ModelKind, Surface
from afti_fcs.core.runs import simulate_case
from afti_fcs.core.simulation import SimulationOptions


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


@pytest.mark.parametrize("quick", [True, False], ids=["quick", "full"])
def test_every_partial_effectiveness_fails_at_every_instant(quick):
    """The effectiveness turns with the case as well as the instant: otherwise 25 % would always fail first
    (0.5 s) and the quick study, with two instants, would never fly 75 %."""
    instants = QUICK_INSTANTS_S if quick else FULL_INSTANTS_S
    partial = [r for r in study_runs(quick=quick) if r.effectiveness is not None]
    assert {(r.failure_time_s, r.effectiveness) for r in partial} == set(
        itertools.product(instants, PARTIAL_EFFECTIVENESSES)
    )
    assert all(r.failure.endswith("_partial") for r in partial)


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
    assert s["look_alike_isolations"] == 0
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


def test_a_look_alike_counts_as_isolated_only_as_floating_and_stuck_of_the_same_surface():
    def outcome(failure, detected, look_alike):
        run = StudyRun("0.3M", "sideforce", failure, 0.5, 0)
        return StudyOutcome(run, 6.0, detected, 0.6, 1.0, look_alike=look_alike)

    assert outcome("right_tail_stuck", "right_tail_floating", True).isolated
    assert not outcome("right_tail_stuck", "right_tail_floating", False).isolated
    s = summarize([outcome("right_tail_stuck", "right_tail_floating", True)], method="test")
    assert (s["isolation_accuracy"], s["look_alike_isolations"]) == (1.0, 1)


def test_a_tail_stuck_at_trim_is_the_floating_tail_to_the_detector_and_to_the_study():
    """0.3M sideforce, right tail jammed 0.5 s in: a lateral maneuver, the tail barely off trim.

    Stuck there it is, to the data, the floating tail (Eq. 2-41: floating is held at trim), so the
    detector names it floating without waiting for the kinds to separate, and the study counts it
    isolated as a look-alike. The tail's jam, 0.08 deg, is below the trim resolution: one sample of the
    healthy filter tells 0.24 deg from trim at the isolation margin (config/detection.yaml: 0.45 deg at
    the threshold, 25, so sqrt(7 / 25) of it at the margin, 7).
    """
    run = StudyRun("0.3M", "sideforce", "right_tail_stuck", 0.5, 10_252)
    case = load_case("0.3M", "sideforce", ModelKind.HEALTHY)
    options = SimulationOptions(
        duration_s=1.0, disturbances=Disturbances(seed=10_252, turbulence="moderate", sensor_noise="default")
    )
    jam_deg = np.degrees(simulate_case(case, options).deflection[25, Surface.RIGHT_TAIL])  # 0.5 s, still healthy
    resolution_deg = np.degrees(make_detector("glr", "0.3M").trim_resolution_rad[Surface.RIGHT_TAIL])
    assert resolution_deg == pytest.approx(0.45 * np.sqrt(7.0 / 25.0), abs=0.01)
    assert abs(jam_deg) < resolution_deg
    out = fly(run, method="glr")
    assert out.detected == "right_tail_floating"
    assert out.look_alike and out.isolated
    assert out.latency_s <= 0.1  # not held the 0.5 s kind wait
    assert out.confidence > 0.99  # both kinds' posterior: the surface is certain


def test_a_jam_well_off_trim_is_not_a_look_alike():
    """0.6M lateral translation, right tail jammed at 2.2 deg 0.5 s in: it once was named partial (its
    kinds within the margin for the 5-sample wait); it separates from partial within the 0.5 s wait."""
    run = StudyRun("0.6M", "lateral_translation", "right_tail_stuck", 0.5, 10_723)
    out = fly(run, method="glr")
    assert out.detected == "right_tail_stuck" and out.isolated and not out.look_alike


def test_with_surface_sensors_a_jam_near_trim_is_told_from_floating():
    """0.6M g command, canard jammed at -0.19 deg 0.5 s in (0.05 deg the sample before), surface sensors on.

    The sensors read the jam every sample, so over the kind wait they tell it from trim to 0.03 deg: the
    detector waits for the kinds to separate and names it stuck. With the one-sample resolution (0.15 deg)
    and an onset a sample early it once named it floating at once.
    """
    run = StudyRun("0.6M", "g_command", "canard_stuck", 0.5, 10_411)
    out = fly(run, method="glr", surface_sensors=True)
    assert out.detected == "canard_stuck" and out.isolated and not out.look_alike
