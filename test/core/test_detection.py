"""Failure detection and isolation on the headline case: 0.9M, 9 g command, moderate turbulence, tactical IMU.

The runs fly without reconfiguration (detection delay beyond the run), so what the
detector sees up to its declaration is what it would see in a loop that reconfigures
on its word.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from afti_fcs.core.cases import load_case
from afti_fcs.core.delay_design import case_gains
from afti_fcs.core.detection import (
    HEALTHY,
    DetectionMethod,
    GLRSettings,
    MMAESettings,
    build_models,
    detect_run,
    load_detection_config,
    make_detector,
    read_detection_config,
)
from afti_fcs.core.detection.actuators import ActuatorModel
from afti_fcs.core.detection.kalman import FilterBank
from afti_fcs.core.disturbances import Disturbances
from afti_fcs.core.errors import ConfigError, SimulationError, UnknownNameError
from afti_fcs.core.failures import FAILURE_MODES, FailureKind
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import Surface
from afti_fcs.core.plant import ActuatorOrder, AircraftPlant
from afti_fcs.core.runs import design_case, simulate_case
from afti_fcs.core.simulation import SimulationOptions

T = 0.02  # the controller's period (Table 5-1)
FAILURE_TIME_S = 2.0
DURATION_S = 4.0
HEALTHY_SEEDS = (11, 12, 13)
METHODS = [DetectionMethod.MMAE, DetectionMethod.GLR]
IDS = [m.value for m in METHODS]


@pytest.fixture(scope="module")
def design():
    return design_case(load_case("0.9M", "g_command", "healthy"))


def _fly(design, *, seed, surface=None, kind=FailureKind.FLOATING, delay_s=0.0, gains=None, limits=False, **extra):
    options = SimulationOptions(
        **extra,
        duration_s=DURATION_S,
        limits=limits,
        failure_time_s=None if surface is None else FAILURE_TIME_S,
        detection_delay_s=1e3,  # no reconfiguration: the detector, not an oracle, would trigger it
        failed_surface=Surface.RIGHT_TAIL if surface is None else surface,
        failure_kind=kind,
        computation_delay_s=delay_s,
        disturbances=Disturbances(seed=seed, turbulence="moderate", sensor_noise="default"),
    )
    gains = design.gains if gains is None else gains
    return simulate_case(design.case, options, design=design, gains=gains, failed_gains=gains)


@pytest.fixture(scope="module")
def healthy_runs(design):
    return [_fly(design, seed=s) for s in HEALTHY_SEEDS]


@pytest.fixture(scope="module")
def right_tail_floating(design):
    return _fly(design, seed=21, surface=Surface.RIGHT_TAIL)


@pytest.fixture(scope="module")
def detectors():
    return {m: make_detector(m, "0.9M") for m in METHODS}


@pytest.mark.parametrize("method", METHODS, ids=IDS)
def test_healthy_runs_raise_no_alarm(detectors, healthy_runs, method):
    for run in healthy_runs:
        detection, _ = detect_run(run, detectors[method])
        assert detection is None, f"false alarm: {detection}"


@pytest.mark.parametrize("method", METHODS, ids=IDS)
def test_right_tail_floating_is_isolated_within_the_latency_goal(detectors, right_tail_floating, method):
    detection, _ = detect_run(right_tail_floating, detectors[method])
    assert detection is not None
    assert detection.failure is FAILURE_MODES["right_tail_floating"]
    latency = detection.time_s - FAILURE_TIME_S
    # The failure acts from 2.0 s; the first sample that can show it is the next one (2.02 s).
    assert latency >= T - 1e-9
    # The goal: median <= 0.1 s (and p95 <= 0.25 s) for this failure in the thesis maneuvers.
    assert latency <= 0.1
    assert 0.5 < detection.confidence <= 1.0


@pytest.mark.parametrize("method", METHODS, ids=IDS)
def test_stuck_right_tail_is_isolated_as_stuck(design, detectors, method):
    run = _fly(design, seed=22, surface=Surface.RIGHT_TAIL, kind=FailureKind.STUCK)
    # The tail is well off trim when it jams (the 9 g pull-up), so stuck and floating differ.
    assert abs(np.degrees(run.deflection[int(FAILURE_TIME_S / T), Surface.RIGHT_TAIL])) > 0.5
    detection, _ = detect_run(run, detectors[method])
    assert detection is not None
    assert detection.failure is FAILURE_MODES["right_tail_stuck"]
    assert FAILURE_TIME_S + T - 1e-9 <= detection.time_s <= FAILURE_TIME_S + 0.25


@pytest.mark.parametrize("method", METHODS, ids=IDS)
def test_left_tail_floating_is_isolated_as_left(design, detectors, method):
    # Left and right tails pitch alike; only the roll (and sideforce) they make tells them apart.
    run = _fly(design, seed=23, surface=Surface.LEFT_TAIL)
    detection, _ = detect_run(run, detectors[method])
    assert detection is not None
    assert detection.failure is FAILURE_MODES["left_tail_floating"]


def test_mmae_evidence_is_a_probability_distribution(detectors, right_tail_floating):
    detector = detectors[DetectionMethod.MMAE]
    _, evidence = detect_run(right_tail_floating, detector)
    np.testing.assert_allclose(evidence.sum(axis=1), 1.0, rtol=0.0, atol=1e-12)
    floor = load_detection_config().mmae.probability_floor
    # Renormalising after the floor leaves each probability at least floor / (1 + n floor).
    assert evidence.min() >= floor / (1.0 + len(detector.hypotheses) * floor) * (1.0 - 1e-9)
    assert detector.hypotheses[0] == HEALTHY
    before = evidence[int(FAILURE_TIME_S / T)]
    assert before[0] > 0.99  # healthy leads until the failure


def test_glr_evidence_is_zero_for_healthy_and_nonnegative(detectors, healthy_runs):
    _, evidence = detect_run(healthy_runs[0], detectors[DetectionMethod.GLR])
    assert np.all(evidence[:, 0] == 0.0)
    assert evidence[:, 1:].min() >= 0.0
    # Far below the threshold on healthy data: the statistic's healthy maximum is a few units.
    assert evidence[:, 1:].max() < load_detection_config().glr.threshold / 2


@pytest.mark.parametrize("method", METHODS, ids=IDS)
def test_same_inputs_give_identical_outputs(detectors, right_tail_floating, method):
    first = detect_run(right_tail_floating, detectors[method])
    again = detect_run(right_tail_floating, detectors[method])  # detect_run resets the detector
    fresh = detect_run(right_tail_floating, make_detector(method, "0.9M"))
    for other in (again, fresh):
        assert other[0] == first[0]
        np.testing.assert_array_equal(other[1], first[1])


def test_healthy_filter_innovations_are_white_with_their_covariance(healthy_runs):
    """The models are exact, so the healthy filter's normalised innovation squared is chi-square(14)."""
    fc = load_flight_condition("0.9M")
    bank = FilterBank(build_models(fc, failures=())[:1])
    actuators = ActuatorModel(fc, period_s=T)
    nis = []
    for run in healthy_runs:
        bank.reset()
        actuators.reset()
        for k in range(len(run.t_s)):
            surfaces = actuators.step(run.command[k])
            z = np.concatenate([run.y_measured[k], run.x1dot_measured[k]])
            r = bank.innovations(z, surfaces.deflection)
            nis.append(float(r[0] @ bank.S_inv[0, bank.row(k)] @ r[0]))
            bank.correct(r, k)
            bank.predict(surfaces.contribution)
    nis = np.array(nis)
    # chi-square(14): mean 14, variance 28; over n = 603 samples the mean has std sqrt(28 / n) = 0.22.
    assert abs(nis.mean() - 14.0) < 4 * np.sqrt(28.0 / nis.size)
    # P(chi2(14) > 50) = 5e-6: none of 603 samples should reach it.
    assert nis.max() < 50.0


def test_the_actuator_model_knows_the_deflections_without_sensing_them(healthy_runs):
    """From the commands alone it reproduces the simulated surfaces (the plant's own actuator chains)."""
    run = healthy_runs[0]
    actuators = ActuatorModel(load_flight_condition("0.9M"), period_s=T)
    model = np.array([actuators.step(u).deflection for u in run.command])
    np.testing.assert_allclose(model, run.deflection, rtol=0.0, atol=1e-12)


def test_a_failure_changes_only_the_weight_of_its_surface():
    fc = load_flight_condition("0.9M")
    names = ["right_tail_floating", "right_tail_partial", "right_tail_stuck"]
    healthy, floating, partial, stuck = build_models(fc, failures=[FAILURE_MODES[n] for n in names])
    plant = AircraftPlant(fc)
    # y = C x + D delta and x1_dot = A x + B delta (AircraftPlant.measure): the surfaces' output is [D; B].
    surface_output = np.vstack([plant.aircraft.D, plant.aircraft.B])
    np.testing.assert_array_equal(healthy.feedthrough, surface_output)
    np.testing.assert_array_equal(healthy.weights, np.ones(7))
    expected = {floating: 0.0, partial: 0.5, stuck: 0.0}  # PARTIAL_EFFECTIVENESS is one half
    for model, weight in expected.items():
        assert model.weights[Surface.RIGHT_TAIL] == weight
        assert np.delete(model.weights, Surface.RIGHT_TAIL).tolist() == [1.0] * 6
        np.testing.assert_array_equal(model.feedthrough, surface_output * model.weights)
    # Only the jam state of the stuck hypothesis acts, through the tail's column of [D; B].
    jam = stuck.layout.jam
    np.testing.assert_array_equal(stuck.H[:, jam], np.vstack([plant.aircraft.D, plant.aircraft.B])[:, 1])
    assert stuck.Phi[jam, jam] == 1.0
    assert not floating.H[:, jam].any() and not floating.Phi[:, jam].any()


def test_surface_sensors_read_the_deflection_zero_or_the_jam_by_hypothesis():
    """With surface sensors z gains six rows: the actuator model's deflection, 0 when floating, the jam when stuck."""
    fc = load_flight_condition("0.9M")
    names = ["right_tail_floating", "right_tail_partial", "right_tail_stuck"]
    plain = build_models(fc, failures=[FAILURE_MODES[n] for n in names])
    healthy, floating, partial, stuck = build_models(
        fc, failures=[FAILURE_MODES[n] for n in names], surface_sensors=True
    )
    rows = slice(14, 20)
    assert healthy.n_measurements == 20 and healthy.surface_sensors and not plain[0].surface_sensors
    sensors = np.hstack([np.eye(6), np.zeros((6, 1))])  # thrust has no position sensor
    np.testing.assert_array_equal(healthy.feedthrough[rows], sensors)
    np.testing.assert_array_equal(partial.feedthrough[rows], sensors)  # a partial surface still moves
    for model in (floating, stuck):
        lost = sensors.copy()
        lost[Surface.RIGHT_TAIL] = 0.0
        np.testing.assert_array_equal(model.feedthrough[rows], lost)
    assert stuck.H[rows, stuck.layout.jam].tolist() == [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    # The aircraft rows are those of the model without sensors; R's new diagonal is the profile's surfaces.
    for with_sensors, without in zip((healthy, floating, partial, stuck), plain):
        np.testing.assert_array_equal(with_sensors.feedthrough[:14], without.feedthrough)
        np.testing.assert_array_equal(with_sensors.H[:14], without.H)
    tail_var = 8.727e-4**2 + 2.131e-4**2 / 12.0  # config/disturbances.yaml, default profile
    assert healthy.R[15, 15] == pytest.approx(tail_var, rel=1e-12)


@pytest.mark.parametrize(
    ("method", "delay_s"),
    [(DetectionMethod.GLR, T), (DetectionMethod.MMAE, T), (DetectionMethod.GLR, 0.65 * T)],
    ids=["glr-one-period", "mmae-one-period", "glr-part-period"],
)
def test_a_computation_delay(design, method, delay_s):
    """The command of sample k acts from t_k + d: d = T (frame-synchronous) or a part of T (the period splits).

    The thesis gains are unstable beyond 3 ms of delay; the delay-tolerant design flies it.
    """
    gains = case_gains(design.case, T)
    detector = make_detector(method, "0.9M", computation_delay_s=delay_s)
    healthy = _fly(design, seed=31, delay_s=delay_s, gains=gains)
    assert detect_run(healthy, detector)[0] is None
    failed = _fly(design, seed=32, surface=Surface.RIGHT_TAIL, delay_s=delay_s, gains=gains)
    detection, _ = detect_run(failed, detector)
    assert detection is not None
    assert detection.failure is FAILURE_MODES["right_tail_floating"]
    assert T - 1e-9 <= detection.time_s - FAILURE_TIME_S <= 0.1


def test_surface_limits_are_flown_by_the_actuator_model(design):
    """With Table 3-1 limits the noisy high-gain commands rate-limit the surfaces; the detector's model follows."""
    run = _fly(design, seed=41, limits=True)
    linear = ActuatorModel(load_flight_condition("0.9M"), period_s=T)
    limited = make_detector("glr", "0.9M", limits=True)
    unlimited_deflection = np.array([linear.step(u).deflection for u in run.command])
    # The limits change the deflections by far more than the 0.12 deg a tail needs to be seen in one sample.
    assert np.degrees(np.abs(unlimited_deflection - run.deflection).max()) > 0.5
    model = np.array([limited.actuators.step(u).deflection for u in run.command])
    # Plant and model integrate the limited periods each with RK45 (rtol 1e-9): they agree to 1e-7 rad,
    # four orders below the 2e-3 rad (0.12 deg) a tail needs to show in one sample.
    np.testing.assert_allclose(model, run.deflection, rtol=0.0, atol=1e-7)
    assert detect_run(run, limited)[0] is None
    failed = _fly(design, seed=42, surface=Surface.RIGHT_TAIL, limits=True)
    detection, _ = detect_run(failed, limited)
    assert detection is not None and detection.failure is FAILURE_MODES["right_tail_floating"]
    assert detection.time_s - FAILURE_TIME_S <= 0.1


@pytest.mark.parametrize("effectiveness", [0.2, 0.8])
def test_a_partial_failure_is_isolated_with_how_much_is_left(design, effectiveness):
    """GLR tests a grid of losses and estimates the one it finds: the redesign is for that effectiveness."""
    fly = {"surface": Surface.RIGHT_TAIL, "kind": FailureKind.PARTIAL, "failure_effectiveness": effectiveness}
    run = _fly(design, seed=61, **fly)
    detection, _ = detect_run(run, make_detector("glr", "0.9M"))
    assert detection is not None and detection.failure.name == "right_tail_partial"
    assert detection.failure.effectiveness == pytest.approx(effectiveness, abs=0.05)
    assert T - 1e-9 <= detection.time_s - FAILURE_TIME_S <= 0.1
    # One loss, the hypothesis' own 0.5, fits an 80 % tail worse than another failure does (here: stuck).
    if effectiveness == 0.8:
        one_loss = dataclasses.replace(load_detection_config().glr, partial_losses=(0.5,))
        single, _ = detect_run(run, make_detector("glr", "0.9M", settings=one_loss))
        assert single is not None and single.failure.name == "right_tail_stuck"
    # In the loop: the controller swaps to the six-surface design for the effectiveness the detector found.
    closed = simulate_case(
        design.case,
        SimulationOptions(
            duration_s=DURATION_S, failure_time_s=FAILURE_TIME_S, failed_surface=Surface.RIGHT_TAIL,
            failure_kind=FailureKind.PARTIAL, failure_effectiveness=effectiveness,
            disturbances=Disturbances(seed=61, turbulence="moderate", sensor_noise="default"),
        ),
        design=design,
        detector=make_detector("glr", "0.9M"),
    )  # fmt: skip
    assert closed.info["designed_for"].effectiveness == pytest.approx(effectiveness, abs=0.05)
    assert closed.active[-1] == "failed"


def test_a_partial_failure_estimated_with_nothing_left_is_declared_floating(right_tail_floating):
    """A bank without the floating hypothesis sees the floating tail as partial with its loss estimated at 1:
    effectiveness 0 is the floating model, so the detection names it floating (not partial at 1 %)."""
    names = ("right_tail_partial", "right_tail_stuck")
    detector = make_detector("glr", "0.9M", failures=[FAILURE_MODES[n] for n in names])
    detection, _ = detect_run(right_tail_floating, detector)
    assert detection is not None and detection.failure is FAILURE_MODES["right_tail_floating"]
    assert T - 1e-9 <= detection.time_s - FAILURE_TIME_S <= 0.1
    # The rule has a limit: a tail with 20 % left is still declared partial, at its estimate (test above).


@pytest.mark.parametrize(
    ("name", "surface_sensors", "declared"),
    [("right_tail_partial", False, "right_tail_floating"), ("thrust_partial", False, "thrust_partial"),
     ("right_tail_partial", True, "right_tail_partial")],
    ids=["tail", "thrust-cannot-float", "with-surface-sensors"],
)  # fmt: skip
def test_where_nothing_left_is_not_floating_the_estimate_is_held_at_one_percent(name, surface_sensors, declared):
    """The throttle has no floating failure; with surface sensors floating (reads trim) and partial (reads
    its deflection) are two models. There the declaration stays partial, at the range's 1 %."""
    detector = make_detector("glr", "0.9M", failures=[FAILURE_MODES[name]], surface_sensors=surface_sensors)
    detector.estimated_loss = lambda index: 1.0  # everything lost
    _, _, failure = detector._declare(0, np.array([50.0]))
    assert failure.name == declared
    if declared.endswith("_partial"):
        assert failure.effectiveness == 0.01


def test_the_fourth_order_actuators_of_eq_2_38_are_flown_by_the_actuator_model(design):
    """Eq. 2-38's actuators lag more than Eq. 2-39's: a detector must model the ones the aircraft has.

    The thesis gains are unstable with them at 0.9M; the delay-tolerant design flies them (d = T).
    """
    gains = case_gains(design.case, T)
    fourth = {"actuator_order": ActuatorOrder.FOURTH}
    healthy = _fly(design, seed=51, delay_s=T, gains=gains, **fourth)
    fc = load_flight_condition("0.9M")
    matched = ActuatorModel(fc, period_s=T, computation_delay_s=T, actuator_order=ActuatorOrder.FOURTH)
    second = ActuatorModel(fc, period_s=T, computation_delay_s=T)
    np.testing.assert_allclose(
        [matched.step(u).deflection for u in healthy.command], healthy.deflection, rtol=0.0, atol=1e-9
    )
    # The second-order chains misread every surface by more than the 0.12 deg a tail needs to show in one sample.
    misread = np.abs([second.step(u).deflection for u in healthy.command] - healthy.deflection)
    assert np.degrees(misread[:, : Surface.THRUST].max(axis=0)).min() > 0.25
    failed = _fly(design, seed=52, surface=Surface.RIGHT_TAIL, delay_s=T, gains=gains, **fourth)
    for method in METHODS:
        detector = make_detector(method, fc, computation_delay_s=T, actuator_order="fourth")
        assert detect_run(healthy, detector)[0] is None
        detection, _ = detect_run(failed, detector)
        assert detection is not None and detection.failure is FAILURE_MODES["right_tail_floating"]
        assert T - 1e-9 <= detection.time_s - FAILURE_TIME_S <= 0.1
    with pytest.raises(UnknownNameError, match="unknown actuator order 'third'; expected one of second, fourth"):
        make_detector("glr", fc, actuator_order="third")


@pytest.mark.parametrize("method", METHODS, ids=IDS)
def test_still_air_and_perfect_sensors(design, method):
    """The thesis' own runs: no turbulence, no noise; the detector built for them (R at its floor)."""
    detector = make_detector(method, "0.9M", turbulence=None, sensor_noise=None)
    options = SimulationOptions(duration_s=DURATION_S, failure_time_s=FAILURE_TIME_S, detection_delay_s=1e3)
    healthy = simulate_case(design.case, SimulationOptions(duration_s=DURATION_S), design=design)
    assert detect_run(healthy, detector)[0] is None
    failed = simulate_case(design.case, options, design=design, failed_gains=design.gains)
    detection, _ = detect_run(failed, detector)
    assert detection is not None and detection.failure is FAILURE_MODES["right_tail_floating"]
    assert detection.time_s - FAILURE_TIME_S <= 0.1


def test_the_declaration_is_latched_and_reset_clears_it(right_tail_floating):
    detector = make_detector("glr", "0.9M")
    steps = [
        detector.update(k, right_tail_floating.y_measured[k], right_tail_floating.x1dot_measured[k], c)
        for k, c in enumerate(right_tail_floating.command)
    ]
    first = next(i for i, s in enumerate(steps) if s.detection is not None)
    assert steps[first].new and not any(s.new for s in steps[first + 1 :])
    assert all(s.detection == steps[first].detection for s in steps[first:])
    assert steps[first].detection.time_s == pytest.approx(first * T)
    detector.reset()
    assert detector.detection is None
    step = detector.update(0, right_tail_floating.y_measured[0], right_tail_floating.x1dot_measured[0], np.zeros(7))
    assert step.detection is None


def test_samples_must_come_in_order(detectors):
    detector = detectors[DetectionMethod.GLR]
    detector.reset()
    detector.update(0, np.zeros(6), np.zeros(8), np.zeros(7))
    with pytest.raises(SimulationError, match="expected sample 1, found 2"):
        detector.update(2, np.zeros(6), np.zeros(8), np.zeros(7))
    detector.update(1, np.zeros(6), np.zeros(8), np.zeros(7))
    detector.update(0, np.zeros(6), np.zeros(8), np.zeros(7))  # sample 0 starts a new run
    detector.update(1, np.zeros(6), np.zeros(8), np.zeros(7))


@pytest.mark.parametrize(
    ("y", "x1dot", "command", "match"),
    [
        (np.zeros(5), np.zeros(8), np.zeros(7), "'y' must have 6 entries, found 5"),
        (np.zeros(6), np.zeros(8), np.zeros(6), "'command' must have 7 entries, found 6"),
        (np.zeros(6), np.full(8, np.nan), np.zeros(7), "'x1dot' must be finite"),
    ],
    ids=["short-y", "short-command", "nan-x1dot"],
)
def test_bad_inputs_are_refused(detectors, y, x1dot, command, match):
    detector = detectors[DetectionMethod.MMAE]
    detector.reset()
    with pytest.raises(SimulationError, match=match):
        detector.update(0, y, x1dot, command)


@pytest.fixture(scope="module")
def sensing_detectors():
    return {m: make_detector(m, "0.9M", surface_sensors=True) for m in METHODS}


@pytest.mark.parametrize("method", METHODS, ids=IDS)
def test_with_surface_sensors_healthy_runs_stay_quiet_and_the_floating_tail_is_found(
    sensing_detectors, healthy_runs, right_tail_floating, method
):
    detector = sensing_detectors[method]
    for run in healthy_runs:
        assert detect_run(run, detector)[0] is None
    detection, _ = detect_run(right_tail_floating, detector)
    assert detection is not None and detection.failure is FAILURE_MODES["right_tail_floating"]
    assert T - 1e-9 <= detection.time_s - FAILURE_TIME_S <= 0.1


def test_a_detector_with_surface_sensors_needs_their_readings(sensing_detectors, right_tail_floating):
    detector = sensing_detectors[DetectionMethod.GLR]
    detector.reset()
    with pytest.raises(SimulationError, match="reads the surface position sensors: give their 6 readings"):
        detector.update(0, np.zeros(6), np.zeros(8), np.zeros(7))
    with pytest.raises(SimulationError, match="'surfaces' must have 6 entries, found 7"):
        detector.update(0, np.zeros(6), np.zeros(8), np.zeros(7), np.zeros(7))
    with pytest.raises(ConfigError, match="the run has no surface sensor readings"):
        detect_run(dataclasses.replace(right_tail_floating, surface_measured=None), detector)


def test_unknown_method_and_mismatched_settings_are_refused():
    with pytest.raises(UnknownNameError, match="unknown detection method 'kalman'; expected one of mmae, glr"):
        make_detector("kalman", "0.9M")
    with pytest.raises(ConfigError, match="method glr takes GLRSettings, found MMAESettings"):
        make_detector("glr", "0.9M", settings=load_detection_config().mmae)


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (
            lambda: GLRSettings(threshold=0.0, isolation_margin=1.0, window_samples=10, kind_wait_samples=0),
            "threshold must be > 0",
        ),
        (
            lambda: GLRSettings(threshold=9.0, isolation_margin=1.0, window_samples=0, kind_wait_samples=0),
            "window_samples must be >= 1",
        ),
        (
            lambda: GLRSettings(
                threshold=9.0, isolation_margin=1.0, window_samples=5, kind_wait_samples=0, partial_losses=(0.5, 1.0)
            ),
            r"partial_losses must be a non-empty list of numbers in \(0, 1\), found \(0.5, 1.0\)",
        ),
        (
            lambda: MMAESettings(
                probability_floor=1e-9, declare_probability=0.4, confirm_samples=2, stuck_walk_rad_per_sqrt_s=0.0
            ),
            r"declare_probability must be in \(0.5, 1\), found 0.4",
        ),
    ],
    ids=["glr-threshold", "glr-window", "glr-partial-loss", "mmae-probability"],
)
def test_settings_out_of_range_are_refused(make, match):
    with pytest.raises(ConfigError, match=match):
        make()


def test_a_run_at_another_period_is_refused(right_tail_floating):
    detector = make_detector("glr", "0.9M", period_s=0.01)
    with pytest.raises(ConfigError, match="the run is sampled every 0.02 s; the detector expects 0.01 s"):
        detect_run(right_tail_floating, detector)


def test_the_default_method_is_the_studys_choice():
    assert make_detector("default", "0.9M").method is DetectionMethod.GLR


def test_a_candidate_subset_orders_the_evidence(right_tail_floating):
    candidates = [FAILURE_MODES["left_tail_floating"], FAILURE_MODES["right_tail_floating"]]
    detector = make_detector("mmae", "0.9M", failures=candidates)
    assert detector.hypotheses == (HEALTHY, "left_tail_floating", "right_tail_floating")
    detection, evidence = detect_run(right_tail_floating, detector)
    assert evidence.shape == (len(right_tail_floating.t_s), 3)
    assert detection is not None and detection.failure is FAILURE_MODES["right_tail_floating"]


@pytest.mark.parametrize(
    ("text", "error", "match"),
    [
        ("default_method: glr\nmmae: {}\n", ConfigError, "missing key 'glr'"),
        (
            "default_method: kalman\nmmae: {}\nglr: {}\n",
            UnknownNameError,
            "unknown detection method 'kalman'",
        ),
        (
            "default_method: glr\n"
            "mmae: {probability_floor: 1.0e-10, declare_probability: 0.99, confirm_samples: 3,"
            " stuck_walk_rad_per_sqrt_s: 1.0e-3}\n"
            "glr: {threshold: 25.0, isolation_margin: 7.0, window_samples: 2.5, kind_wait_samples: 5}\n",
            ConfigError,
            "'window_samples' must be an integer, found 2.5",
        ),
        (
            "default_method: glr\n"
            "mmae: {probability_floor: 1.0e-10, declare_probability: 0.99, confirm_samples: 3,"
            " stuck_walk_rad_per_sqrt_s: 1.0e-3}\n"
            "glr: {threshold: 25.0, isolation_margin: 7.0, window_samples: 50, kind_wait_samples: 5,"
            " partial_losses: 0.5}\n",
            ConfigError,
            "'partial_losses' must be a non-empty list of numbers in \\(0, 1\\), found 0.5",
        ),
    ],
    ids=["missing-section", "unknown-method", "non-integer-window", "scalar-partial-losses"],
)
def test_a_bad_detection_file_is_refused_naming_it(tmp_path, text, error, match):
    path = tmp_path / "detection.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(error, match=match) as info:
        read_detection_config(path)
    assert str(path) in str(info.value)


def test_floating_and_a_jam_are_look_alikes_only_where_every_onset_left_puts_the_jam_near_trim():
    """GLR's rule on its own: the stuck right tail's statistic over the onsets, and the jam each puts."""
    detector = make_detector("glr", "0.9M")
    names = [f.name for f in detector.failures]
    stuck, floating = names.index("right_tail_stuck"), names.index("right_tail_floating")
    resolution = detector.trim_resolution_rad[Surface.RIGHT_TAIL]
    assert np.degrees(resolution) == pytest.approx(0.12 * np.sqrt(7.0 / 25.0), abs=0.005)  # config/detection.yaml
    kinds = np.array([stuck, floating])
    detector._slot_llr[stuck, :3] = [30.0, 27.0, 10.0]  # onsets 0 and 1 within the margin (7) of the best
    detector._jam_value[stuck, :3] = [0.5 * resolution, 0.9 * resolution, 5.0 * resolution]
    assert detector._trim_look_alikes(kinds)  # the third onset is ruled out by the data
    detector._jam_value[stuck, 1] = 1.5 * resolution
    assert not detector._trim_look_alikes(kinds)  # an onset the data allows puts the jam off trim
    partial = names.index("right_tail_partial")
    assert not detector._trim_look_alikes(np.array([stuck, floating, partial]))  # a third kind may separate
