"""Delay-tolerant Porter designs (afti_fcs.core.delay_design) on the thesis' numbers and physics.

Independent checks: the plant held piecewise by scipy's expm of [[A, B], [0, 0]]
(not the code's zoh) with a queue of commands still on their way; the runtime
controller (ReconfigurableController with the predictor's memory) stepped on
basis vectors for the loop matrix; the delay-free thesis loop of design_case
and simulate (Tables 5-1.., Appendix A) for what a right-model predictor must
reproduce; simulation.closed_loop_matrix and critical_delay_s for the designs
without a predictor.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
from support.loops import hold, radius

from afti_fcs.core.cases import all_cases, load_case
from afti_fcs.core.controller import (
    OutputPredictor,
    PredictorMemory,
    ReconfigurableController,
    predictor_of,
)
from afti_fcs.core.delay_design import (
    NO_ROBUSTNESS,
    DelayMethod,
    DelayRequirement,
    IntegralGain,
    capped_gains,
    delayed_loop_matrix,
    design_for_delay,
    design_predictor,
    failure_transient,
    replay_predictions,
    tracking,
    with_predictor,
)
from afti_fcs.core.errors import ConfigError, DesignError
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import N_AIRCRAFT_STATES, N_SURFACES, ModelKind, Output
from afti_fcs.core.models import MEASUREMENT_MATRIX
from afti_fcs.core.plant import ActuatorOrder, AircraftPlant
from afti_fcs.core.runs import default_duration_s, design_case
from afti_fcs.core.simulation import SimulationOptions, closed_loop_matrix, critical_delay_s, simulate

T = 0.02  # Table 5-1: the thesis' sampling period; S = T is a frame-synchronous flight computer
CASES = all_cases()
IDS = [c.case_id for c in CASES]


def _plant(case, order: ActuatorOrder = ActuatorOrder.SECOND) -> AircraftPlant:
    plant = AircraftPlant(load_flight_condition(case.flight_condition), variant=case.variant, actuator_order=order)
    plant.set_failed(design_case(case).loop_plant.failed)
    return plant


@cache
def _predictor_designs() -> dict[str, object]:
    return {c.case_id: design_for_delay(c, T) for c in CASES}


def _fly(case, gains, delay_s: float, *, limits: bool = False):
    options = SimulationOptions(duration_s=default_duration_s(case.command), computation_delay_s=delay_s, limits=limits)
    fc = load_flight_condition(case.flight_condition)
    return simulate(fc, case.command.value, gains, kind=case.kind, options=options, variant=case.variant)


# -- the predictor ------------------------------------------------------------------------------------


@pytest.mark.parametrize("horizon", [T, 1.3 * T, 2 * T, 0.4 * T], ids=["T", "1.3T", "2T", "0.4T"])
def test_prediction_is_w_at_the_horizon_for_the_open_loop_plant(horizon):
    """w(kT + h) of the plant held by hand with the commands on their way, against the predictor's w_hat."""
    case = load_case("0.9M", "g_command", ModelKind.HEALTHY)
    plant = _plant(case)
    predictor = design_predictor(plant, MEASUREMENT_MATRIX, horizon_s=horizon, period_s=T)
    rng = np.random.default_rng(1)
    x = rng.normal(size=plant.n_states) * 0.01
    past = rng.normal(size=(predictor.history_length, N_SURFACES)) * 0.01  # row j-1: c(k-j)
    memory = PredictorMemory(predictor)
    memory.actuator_state = x[N_AIRCRAFT_STATES:].copy()
    memory.past = past.copy()
    y, x1dot = plant.measure(x)
    w_hat = memory.predict(predictor, y + MEASUREMENT_MATRIX @ x1dot, x1dot)
    # The command c(j) acts from jT + h: over [kT, kT + h), c(k-n-1) until kT + f, then c(k-n), ..., c(k-1).
    n, f = int(math.floor(horizon / T + 1e-9)), horizon - math.floor(horizon / T + 1e-9) * T
    segments = ([(f, past[n])] if f > 1e-12 else []) + [(T, past[n - 1 - i]) for i in range(n)]
    for dt, c in segments:
        phi, psi = hold(plant.A, plant.B, dt)
        x = phi @ x + psi @ c
    y, x1dot = plant.measure(x)
    expected = y + MEASUREMENT_MATRIX @ x1dot
    np.testing.assert_allclose(w_hat, expected, rtol=1e-9, atol=1e-12 * np.abs(expected).max())


class _PredictorLoop:
    """The loop with a delay stepped by hand: runtime controller (its predictor memory) and expm holds."""

    def __init__(self, plant: AircraftPlant, gains, mix: np.ndarray, delay_s: float) -> None:
        self.plant, self.gains, self.mix = plant, gains, mix
        self.n = plant.n_states
        self.whole = int(math.floor(delay_s / T + 1e-9))
        self.frac = delay_s - self.whole * T
        self.frac = 0.0 if self.frac < 1e-12 else self.frac
        p = predictor_of(gains)
        self.ns, self.lp = p.n_actuator_states, p.history_length
        self.lags = max(self.lp, self.whole + (1 if self.frac > 0.0 else 0))

    def step(self, x, z, s, past):
        ctl = ReconfigurableController(self.gains)
        ctl.law.z = z.copy()
        ctl.predictor_memory.actuator_state = s.copy()
        ctl.predictor_memory.past = past[: self.lp].copy()
        y, x1dot = self.plant.measure(x)
        out = ctl.sample(0.0, np.zeros(6), y, x1dot)
        history = [out.command, *past]  # history[j] = c(k-j)
        if self.frac > 0.0:
            phi, psi = hold(self.plant.A, self.plant.B, self.frac)
            x = phi @ x + psi @ history[self.whole + 1]
        phi, psi = hold(self.plant.A, self.plant.B, T - self.frac)
        x = phi @ x + psi @ history[self.whole]
        return x, ctl.law.z, ctl.predictor_memory.actuator_state, np.array(history[: self.lags])

    def matrix(self) -> np.ndarray:
        m, size = 6, self.n + 6 + self.ns + self.lags * N_SURFACES
        cols = []
        for j in range(size):
            e = np.zeros(size)
            e[j] = 1.0
            x, z, s = e[: self.n], e[self.n : self.n + m], e[self.n + m : self.n + m + self.ns]
            past = e[self.n + m + self.ns :].reshape(self.lags, N_SURFACES)
            x, z, s, past = self.step(x, z, s, past)
            cols.append(np.concatenate([x, z, s, past.ravel()]))
        return np.array(cols).T


@pytest.mark.parametrize(
    ("horizon", "delay"),
    [(T, T), (1.25 * T, T), (1.25 * T, 1.6 * T), (T, 0.0)],
    ids=["h=T_d=T", "h=1.25T_d=T", "h=1.25T_d=1.6T", "h=T_d=0"],
)
def test_loop_matrix_with_predictor_is_the_runtime_controller_stepped_by_hand(horizon, delay):
    case = load_case("0.9M", "g_command", ModelKind.HEALTHY)
    base = design_case(case)
    plant = _plant(case)
    gains = with_predictor(capped_gains(base, 1.3, IntegralGain.KEPT),
                           design_predictor(plant, MEASUREMENT_MATRIX, horizon_s=horizon, period_s=T))  # fmt: skip
    matrix = delayed_loop_matrix(plant, gains, base.plant.mixing, delay_s=delay)
    expected = _PredictorLoop(plant, gains, base.plant.mixing, delay).matrix()
    assert matrix.shape == expected.shape
    np.testing.assert_allclose(matrix, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


@pytest.mark.parametrize("delay", [0.0, 0.5 * T, T, 1.3 * T], ids=["0", "T/2", "T", "1.3T"])
def test_loop_matrix_without_predictor_has_the_closed_loop_matrix_spectrum(delay):
    case = load_case("1.6M", "lateral_translation", ModelKind.FAILED)
    base = design_case(case)
    mine = np.linalg.eigvals(delayed_loop_matrix(base.loop_plant, base.gains, base.plant.mixing, delay_s=delay))
    theirs = np.linalg.eigvals(closed_loop_matrix(base.loop_plant, base.gains, base.plant.mixing, delay_s=delay))
    # The physical command history adds zero eigenvalues; every other one is the simulation module's.
    for lam in theirs[np.abs(theirs) > 1e-6]:
        assert np.min(np.abs(mine - lam)) < 1e-6 * max(1.0, abs(lam))
    assert radius(delayed_loop_matrix(base.loop_plant, base.gains, base.plant.mixing, delay_s=delay)) == (
        pytest.approx(radius(closed_loop_matrix(base.loop_plant, base.gains, base.plant.mixing, delay_s=delay)))
    )


@pytest.mark.parametrize(
    ("key", "delay_periods"),
    [(("0.9M", "g_command", "healthy"), 1), (("1.6M", "lateral_translation", "failed"), 1),
     (("0.3M", "roll", "healthy"), 2)],
    ids=["0.9M_g_command_T", "1.6M_lateral_translation_failed_T", "0.3M_roll_2T"],
)  # fmt: skip
def test_right_model_predictor_flies_the_thesis_loop_one_delay_later(key, delay_periods):
    """Thesis gains, predictor with h = S: the run is the delay-free thesis run (Table 5-1 ..) shifted by S."""
    case = load_case(*key)
    S = delay_periods * T
    design = design_for_delay(case, S, sigma_cap=math.inf, requirement=NO_ROBUSTNESS, horizon_s=S)
    base = design_case(case)
    np.testing.assert_array_equal(design.gains.K0, base.gains.K0)
    thesis, delayed = _fly(case, base.gains, 0.0), _fly(case, design.gains, S)
    scale = np.abs(thesis.y).max(axis=0) + 1e-6  # thesis units; a channel held at zero is rounding noise
    np.testing.assert_allclose(delayed.y[delay_periods:] / scale, thesis.y[:-delay_periods] / scale, atol=1e-9)
    np.testing.assert_array_equal(delayed.y[:delay_periods], 0.0)  # nothing acts before the first command arrives


def test_right_model_predictor_has_the_thesis_loop_spectrum():
    """The loop at d = S = 1.3 T with a right-model predictor: the delay-free loop's eigenvalues (and zeros)."""
    case = load_case("0.6M", "yaw_pointing", ModelKind.HEALTHY)
    base = design_case(case)
    plant = _plant(case)
    gains = with_predictor(base.gains, design_predictor(plant, MEASUREMENT_MATRIX, horizon_s=1.3 * T, period_s=T))
    mine = np.linalg.eigvals(delayed_loop_matrix(plant, gains, base.plant.mixing, delay_s=1.3 * T))
    thesis = np.linalg.eigvals(closed_loop_matrix(plant, base.gains, base.plant.mixing))
    for lam in thesis[np.abs(thesis) > 1e-3]:
        assert np.min(np.abs(mine - lam)) < 1e-3 * abs(lam)
    assert radius(closed_loop_matrix(plant, base.gains, base.plant.mixing, delay_s=1.3 * T)) > 1.0  # without it
    assert radius(delayed_loop_matrix(plant, gains, base.plant.mixing, delay_s=1.3 * T)) == pytest.approx(
        radius(closed_loop_matrix(plant, base.gains, base.plant.mixing)), rel=1e-6
    )


def test_spectral_radius_is_the_growth_of_the_simulated_response():
    """A predictor design flown outside its delay range (d = 2 T): the batch run grows as radius^k."""
    case = load_case("0.9M", "g_command", ModelKind.HEALTHY)
    design = _predictor_designs()[case.case_id]
    r = radius(delayed_loop_matrix(design.loop_plant, design.gains, design.mixing, delay_s=2 * T))
    assert r > 1.05
    run = _fly(case, design.gains, 2 * T)
    size = np.abs(run.e[:, Output.Q])
    k0, k1 = 150, 250  # past the ramp (0.4 s = 20 samples), the fastest-growing mode dominates
    peak0, peak1 = size[k0 - 10 : k0 + 10].max(), size[k1 - 10 : k1 + 10].max()
    assert (peak1 / peak0) ** (1.0 / (k1 - k0)) == pytest.approx(r, rel=5e-3)


# -- the designs on the 56 cases ----------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_zero_delay_and_no_change_is_the_thesis_design(case):
    """S = 0 and only stability asked for: the thesis gains themselves (Tables 5-1 .., D-1 ..), no predictor."""
    base = design_case(case)
    for method in DelayMethod:
        design = design_for_delay(case, 0.0, method=method, requirement=NO_ROBUSTNESS, base=base)
        assert design.gains is base.gains
        assert design.sigma_cap is None and design.horizon_s is None
    if case.K0_printed is not None:  # and the thesis gains are the printed ones (2 % as test_gains)
        printed = case.K0_printed
        tolerance = 0.02 * np.maximum(np.abs(printed), 0.01 * np.abs(printed).max())
        misprint = case.table == "5-4"  # K0(1,2), see test_gains.MISPRINTS
        assert np.sum(np.abs(design.gains.K0 - printed) > tolerance) == (1 if misprint else 0)


def test_capped_weights_follow_eq_a15():
    """[FB] K0 = diag(min(eps sigma_i, cap)); K1 = alpha_bar K0 (SCALED) or the thesis K1 (KEPT)."""
    case = load_case("0.9M", "lateral_translation", ModelKind.HEALTHY)  # Table 5-13: sigma up to 3.25
    base = design_case(case)
    p = case.parameters
    for integral in IntegralGain:
        gains = capped_gains(base, 1.2, integral)
        expected = np.diag([min(p.epsilon * s, 1.2) for s in p.sigma])
        np.testing.assert_allclose(base.gains.FB @ gains.K0, expected, atol=1e-9)
        K1 = p.alpha_bar * gains.K0 if integral is IntegralGain.SCALED else base.gains.K1
        np.testing.assert_allclose(gains.K1, K1, rtol=1e-12, atol=1e-15)


def test_the_thesis_designs_do_not_survive_a_frame():
    # README: 54 of the 56 thesis designs are unstable at S = T; 0.6M longitudinal translation (20 ms) survives.
    unstable = []
    for case in CASES:
        base = design_case(case)
        if radius(closed_loop_matrix(base.loop_plant, base.gains, base.plant.mixing, delay_s=T)) >= 1.0:
            unstable.append(case.case_id)
    assert len(unstable) == 54
    assert "0.6M_longitudinal_translation_healthy" not in unstable


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_predictor_design_is_stable_from_t_to_one_and_a_half_t_and_with_eq_2_38(case):
    design = _predictor_designs()[case.case_id]
    assert design.meets_requirement
    # a finer grid than the design's T/20 over [T, 1.5 T] (the goal: critical delay >= 1.5 T),
    # and 10 % below T (the default requirement's margin for an early output)
    for d in np.linspace(0.9 * T, 1.5 * T, 49):
        assert radius(delayed_loop_matrix(design.loop_plant, design.gains, design.mixing, delay_s=d)) < 1.0, d
    assert design.critical_delay_s >= 1.5 * T
    # Eq. 2-38: the fourth-order surface actuators, the predictor's model still Eq. 2-39
    fourth = _plant(case, ActuatorOrder.FOURTH)
    assert radius(delayed_loop_matrix(fourth, design.gains, design.mixing, delay_s=T)) < 1.0


@pytest.mark.parametrize(
    "key",
    [("0.9M", "g_command", "healthy"), ("1.6M", "longitudinal_translation", "failed"), ("0.3M", "roll", "healthy")],
    ids=lambda k: "_".join(k),
)
def test_gain_reduction_design_meets_the_requirement_by_the_simulation_module(key):
    """No predictor, so simulation.critical_delay_s (scan from 0) and closed_loop_matrix check it."""
    case = load_case(*key)
    design = design_for_delay(case, T, method=DelayMethod.GAIN_REDUCTION)
    assert design.sigma_cap is not None and design.sigma_cap < max(case.parameters.sigma)
    assert critical_delay_s(design.loop_plant, design.gains, design.mixing) >= 1.5 * T
    fourth = _plant(case, ActuatorOrder.FOURTH)
    assert radius(closed_loop_matrix(fourth, design.gains, design.mixing, delay_s=T)) < 1.0


def test_predictor_tracks_within_ten_percent_of_the_delay_free_settling_time():
    """The issue's goal against the thesis loop (design_case, simulate, step metrics), with its known exception."""
    outside = []
    for case in CASES:
        fc = load_flight_condition(case.flight_condition)
        thesis = tracking(_fly(case, design_case(case).gains, 0.0), case.command, fc)
        flown = tracking(_fly(case, _predictor_designs()[case.case_id].gains, T), case.command, fc)
        if flown.settling_time_s > 1.10 * thesis.settling_time_s:
            outside.append(case.case_id)
        # no Table 3-1 limit newly exceeded by more than 5 %
        assert flown.position_fraction <= max(1.0, 1.05 * thesis.position_fraction), case.case_id
        assert flown.rate_fraction <= max(1.0, 1.05 * thesis.rate_fraction), case.case_id
    # 0.3M lateral translation: the delay range [T, 1.5 T] caps its weights at 1.33 (sigma up to 3.3)
    assert outside == ["0.3M_lateral_translation_healthy", "0.3M_lateral_translation_failed"]


@pytest.mark.parametrize("case_id", ["0.9M_g_command_healthy", "1.6M_roll_healthy", "0.3M_lateral_translation_healthy"])
def test_the_linear_predictor_tracks_with_the_table_3_1_limits_as_the_delay_free_loop(case_id):
    """The predictor's actuator model is linear; with the limits on, the surfaces it predicts can saturate.

    In the thesis maneuvers that costs little: the rate-limited cases (a 9 g ramp, 308 deg/s roll, the
    0.3M translation whose weights are capped most) keep their integrated tracking error within 1.4 times
    the delay-free thesis loop's (all 28 healthy cases: 0.37..1.36) and their peak deflections within 1 deg.
    """
    case = next(c for c in CASES if c.case_id == case_id)
    thesis = _fly(case, design_case(case).gains, 0.0, limits=True)
    flown = _fly(case, _predictor_designs()[case_id].gains, T, limits=True)
    assert np.all(np.isfinite(flown.x))
    iae_thesis, iae_flown = (np.abs(r.e).sum(axis=0) * T for r in (thesis, flown))
    tracked = iae_thesis > 1e-3  # outputs commanded or disturbed: the others' errors are round-off
    assert np.all(iae_flown[tracked] <= 1.4 * iae_thesis[tracked])
    peak = [np.degrees(np.abs(r.deflection[:, : N_SURFACES - 1]).max()) for r in (thesis, flown)]
    assert abs(peak[1] - peak[0]) < 1.0


# -- the failure before its detection -----------------------------------------------------------------


def test_predictor_flies_the_failure_before_its_detection():
    """0.9M g-command, right tail floats at 2 s, swap 0.1 s later, limits on, S = T (issue item 4)."""
    ft = failure_transient("0.9M", "g_command", method=DelayMethod.PREDICTOR, delay_s=T)
    run = ft.result
    assert ft.swap_time_s == pytest.approx(2.1)
    assert np.all(np.isfinite(run.y))
    # the controller's own w_hat is the replayed healthy-model prediction, sample for sample, before the swap
    healthy = predictor_of(run.info["gains"]["healthy"])
    fc = load_flight_condition("0.9M")
    before = run.t_s < ft.swap_time_s - 1e-9
    replayed = replay_predictions(run, healthy, fc, failed_from_s=2.0)
    np.testing.assert_allclose(replayed[before], (run.v - run.e)[before], rtol=0.0, atol=1e-12)
    # while the tail floats the healthy model predicts pitch and roll from a tail that gives none
    assert ft.prediction_error["q"] > 0.5 and ft.prediction_error["p"] > 0.5  # deg/s
    # the transient stays of the size of the delay-free thesis loop's (0.31 g, 1.5 deg/s before the swap)
    thesis = failure_transient("0.9M", "g_command", method=None, delay_s=0.0)
    assert ft.deviation_before["a_np"] < 1.5 * thesis.deviation_before["a_np"]
    assert ft.deviation_after["a_np"] < 1.5 * thesis.deviation_after["a_np"]


# -- bad input ----------------------------------------------------------------------------------------


def test_negative_delay_is_refused():
    with pytest.raises(ConfigError, match="delay must be a finite number >= 0 s"):
        design_for_delay(load_case("0.9M", "g_command", "healthy"), -0.001)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"max_delay_ratio": 0.5}, "max_delay_ratio must be"), ({"min_delay_ratio": 1.5}, "min_delay_ratio must be")],
)
def test_bad_requirement_is_refused(kwargs, message):
    with pytest.raises(ConfigError, match=message):
        DelayRequirement(**kwargs)


def test_predictor_with_a_wrong_shape_is_refused():
    good = design_predictor(_plant(load_case("0.9M", "g_command", "healthy")), MEASUREMENT_MATRIX,
                            horizon_s=T, period_s=T)  # fmt: skip
    with pytest.raises(DesignError, match=r"measured_gain has shape \(6, 7\); expected \(6, 8\)"):
        OutputPredictor(**{**good.__dict__, "measured_gain": np.zeros((6, 7))})


def test_healthy_and_failed_predictors_of_different_horizons_are_refused():
    healthy = design_for_delay(load_case("0.9M", "g_command", "healthy"), T)
    failed = design_for_delay(load_case("0.9M", "g_command", "failed"), 2 * T)
    with pytest.raises(DesignError, match="different horizons"):
        ReconfigurableController(healthy.gains, failed_gains=failed.gains)
