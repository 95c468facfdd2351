"""Sampled-data closed loops of the 56 cases: stability, tracking, the thesis' Ch. V statements."""

from __future__ import annotations

import dataclasses
from types import MappingProxyType

import numpy as np
import pytest

from afti_fcs.core.analysis import closest_to_limit, pseudo_deflections_deg, surface_peaks
from afti_fcs.core.cases import all_cases, load_case
from afti_fcs.core.controller import IntegratorPolicy
from afti_fcs.core.errors import SimulationError
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import SURFACE_LIMIT_CLASS, ModelKind, Output, State, Surface
from afti_fcs.core.maneuvers import Shape
from afti_fcs.core.models import MEASUREMENT_MATRIX, design_plant
from afti_fcs.core.porter import design, zoh
from afti_fcs.core.runs import default_duration_s, design_case, simulate_case
from afti_fcs.core.simulation import Integration, SimulationOptions, simulate

CASES = all_cases()
IDS = [c.case_id for c in CASES]
T = 0.02


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_closed_loop_stable(case):
    st = design_case(case).stability
    assert st.stable
    assert st.spectral_radius < 1.0
    assert st.neutral <= 4


# Absolute floors per output (thesis units): u ft/s, A_np g, q rad/s, A_yp g, p rad/s, r rad/s.
# 0.02 ft/s on u covers the constant offset the thrust loop leaves against the gravity ramp X'_theta theta
# of a steady pull-up (about 0.01 ft/s); 1e-3 g and 1e-3 rad/s (0.06 deg/s) are far below what the
# thesis' figures resolve.
FLOOR = np.array([0.02, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3])


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_steady_state_tracking(case):
    duration = default_duration_s(case.command) + 6.0
    r = simulate_case(case, SimulationOptions(duration_s=duration))
    v_final = np.asarray(case.command.value(duration))
    if case.command.shape is Shape.PULSE:
        np.testing.assert_allclose(v_final, 0.0, atol=0.0)
    rel = np.full(6, 0.01)
    if case.maneuver == "g_command":
        # A steady pull-up turns theta at q = 32.2 A_np / U (Eq. 4-5); the linear model's gravity terms
        # Z'_theta theta, M'_theta theta grow with it, a ramp disturbance the type-1 loop cannot null, so
        # A_np drifts slowly off (0.5%..3.9% at 12 s across the four flight conditions; with the gravity
        # terms removed the error is < 0.05%, see test_g_command_drift_is_the_gravity_ramp). 5% allowed.
        rel[Output.A_NP] = 0.05
    err = np.abs(r.v[-1] - r.y[-1])
    tol = rel * np.abs(v_final) + FLOOR
    assert np.all(err <= tol), f"final |v - y| {err} exceeds {tol}"


@pytest.mark.parametrize("fc_name", ["0.9M", "0.6M", "1.6M", "0.3M"])
def test_g_command_drift_is_the_gravity_ramp(fc_name):
    # Remove the theta (gravity) terms of the aircraft; the pull-up then tracks A_np to 0.1%.
    case = load_case(fc_name, "g_command", ModelKind.HEALTHY)
    fc = load_flight_condition(fc_name)
    primed = dict(fc.primed)
    for key in ("X_theta", "Z_theta", "M_theta"):
        primed[key] = 0.0
    fc0 = dataclasses.replace(fc, primed=MappingProxyType(primed))
    gains = design(design_plant(fc0, ModelKind.HEALTHY).model, case.parameters, MEASUREMENT_MATRIX)
    r = simulate(fc0, case.command.value, gains, kind=ModelKind.HEALTHY, options=SimulationOptions(duration_s=12.0))
    a_np = case.command.magnitudes[Output.A_NP]
    np.testing.assert_allclose(r.y[-1, Output.A_NP], a_np, rtol=1e-3)


def test_exact_and_fine_integration_agree():
    case = load_case("0.9M", "g_command", ModelKind.FAILED)
    exact = simulate_case(case, SimulationOptions(duration_s=6.0))
    fine = simulate_case(case, SimulationOptions(duration_s=6.0, integration=Integration.FINE))
    # 1e-6 relative to the response (the lateral outputs of this run are round-off, ~1e-17, so a
    # per-column scale would compare noise with noise)
    np.testing.assert_allclose(fine.y, exact.y, rtol=1e-6, atol=1e-6 * np.abs(exact.y).max())
    np.testing.assert_allclose(fine.deflection_deg, exact.deflection_deg, rtol=1e-6,
                               atol=1e-6 * np.nanmax(np.abs(exact.deflection_deg)))  # fmt: skip


def test_physical_plant_reproduces_design_plant_loop():
    # Independent sampled-data loop on the 14-state Eq. 2-41 plant with the external parts of the
    # actuators per controller input, 72/(s+72) (1000/(s+1000) for thrust), Ch. III-3.
    case = load_case("0.9M", "g_command", ModelKind.FAILED)
    fc = load_flight_condition("0.9M")
    result = simulate_case(case, SimulationOptions(duration_s=6.0))
    model = design_plant(fc, ModelKind.FAILED).model
    gains = design(model, case.parameters, MEASUREMENT_MATRIX)
    K0, K1 = gains.K0, gains.K1
    ext = np.array([72.0] * 5 + [1000.0])
    a = np.zeros((20, 20))
    a[:14, :14] = model.A
    a[:14, 14:] = model.B
    a[14:, 14:] = np.diag(-ext)
    b = np.zeros((20, 6))
    b[14:, :] = np.diag(ext)
    phi, psi = zoh(a, b, T)
    x = np.zeros(20)
    z = np.zeros(6)
    ys = []
    for k in range(len(result.t_s)):
        y = model.C @ x[:14]
        w = y + MEASUREMENT_MATRIX @ (model.A[:8, :14] @ x[:14])  # Eq. A-18
        e = case.command.value(k * T) - w
        u = (K0 @ e + K1 @ z) / T  # Eq. A-17
        z = z + T * e
        ys.append(y)
        x = phi @ x + psi @ u
    ys = np.array(ys)
    scale = np.abs(ys).max()
    np.testing.assert_allclose(result.y, ys, rtol=1e-9, atol=1e-9 * scale)


def test_failed_left_tail_twice_healthy_elevator():
    # Ch. V (Fig. 5-4): "the left elevator deflects approximately twice the amount required when both
    # tail halves are working".
    h = simulate_case(load_case("0.9M", "g_command", ModelKind.HEALTHY))
    f = simulate_case(load_case("0.9M", "g_command", ModelKind.FAILED))
    peak_h = np.max(np.abs(pseudo_deflections_deg(h, ModelKind.HEALTHY)["elevator"]))
    peak_f = np.max(np.abs(pseudo_deflections_deg(f, ModelKind.FAILED)["left_elevator"]))
    assert 1.6 <= peak_f / peak_h <= 2.4


@pytest.mark.parametrize("kind", list(ModelKind), ids=lambda k: k.value)
def test_nine_g_limited_by_flaperon(kind):
    # Ch. V: "The maximum normal acceleration commanded (9g) is limited by the flaperon deflection".
    fc = load_flight_condition("0.9M")
    r = simulate_case(load_case("0.9M", "g_command", kind))
    surface = closest_to_limit(surface_peaks(r, fc)).surface
    assert SURFACE_LIMIT_CLASS[surface] == "flaperon"


@pytest.mark.parametrize("kind", list(ModelKind), ids=lambda k: k.value)
def test_roll_angle_about_1000_deg(kind):
    # Ch. V, 0.9M roll: about 1000 deg of roll.
    r = simulate_case(load_case("0.9M", "roll", kind))
    phi_deg = np.degrees(r.x[-1, State.PHI])
    assert 900.0 <= phi_deg <= 1100.0


def test_lateral_translation_commanded_velocity():
    # Ch. V: 25 ft/s; 0.6 g x 32.2 ft/s^2/g x (1 s pulse + 0.3 s ramp) = 25.1 ft/s.
    case = load_case("0.9M", "lateral_translation", ModelKind.HEALTHY)
    velocity = case.command.area()[Output.A_YP] * 32.2
    np.testing.assert_allclose(velocity, 0.6 * 32.2 * 1.3, rtol=1e-12)
    np.testing.assert_allclose(velocity, 25.0, rtol=0.01)


def _mid_run(policy: IntegratorPolicy):
    case = load_case("0.9M", "g_command", ModelKind.HEALTHY)
    options = SimulationOptions(duration_s=6.0, failure_time_s=2.0, detection_delay_s=0.1, integrator_policy=policy)
    return simulate_case(case, options)


def test_mid_run_failure_reconfigures():
    r = _mid_run(IntegratorPolicy.KEEP)
    assert r.reconfiguration_time_s == pytest.approx(2.1, abs=1e-9)
    k = int(round(2.1 / T))
    assert all(a == "healthy" for a in r.active[:k])
    assert all(a == "failed" for a in r.active[k:])
    assert np.all(np.isnan(r.deflection[int(round(2.0 / T)) + 1 :, Surface.RIGHT_TAIL]))
    np.testing.assert_allclose(r.y[-1, Output.A_NP], 9.0, rtol=0.01)  # still tracks the 9 g of Table 5-1


def test_integrator_policy_only_matters_after_swap():
    keep, reset = _mid_run(IntegratorPolicy.KEEP), _mid_run(IntegratorPolicy.RESET)
    k = int(round(2.1 / T))
    np.testing.assert_array_equal(keep.u[:k], reset.u[:k])
    np.testing.assert_array_equal(keep.y[: k + 1], reset.y[: k + 1])
    assert np.max(np.abs(keep.u[k:] - reset.u[k:])) > 1e-6
    assert np.max(np.abs(keep.y[k + 1 :] - reset.y[k + 1 :])) > 1e-6


def test_limits_respected():
    # 0.6M longitudinal translation, failed: the unlimited run exceeds the Table 3-1 flaperon limits.
    case = load_case("0.6M", "longitudinal_translation", ModelKind.FAILED)
    fc = load_flight_condition("0.6M")
    free = simulate_case(case, SimulationOptions(duration_s=6.0))
    limited = simulate_case(case, SimulationOptions(duration_s=6.0, limits=True))

    def worst(result, attr, field):
        out = 0.0
        for surface, kind in SURFACE_LIMIT_CLASS.items():
            if kind is None:
                continue
            values = getattr(result, attr)[:, surface]
            values = values[np.isfinite(values)]
            if values.size:
                out = max(out, np.max(np.abs(values)) / getattr(fc.common.limits[kind], field))
        return out

    assert worst(free, "deflection_deg", "position_deg") > 1.01
    assert worst(limited, "deflection_deg", "position_deg") <= 1.005
    assert worst(limited, "rate_deg_s", "rate_deg_s") <= 1.005


def test_nan_command_rejected():
    case = load_case("0.9M", "g_command", ModelKind.HEALTHY)
    fc = load_flight_condition("0.9M")
    gains = design_case(case).gains

    def command(t):
        return np.full(6, np.nan) if t > 0.5 else np.zeros(6)

    with pytest.raises(SimulationError, match="not finite"):
        simulate(fc, command, gains, kind=ModelKind.HEALTHY, options=SimulationOptions(duration_s=1.0))


def test_zero_duration_rejected():
    with pytest.raises(SimulationError, match="duration"):
        SimulationOptions(duration_s=0)


def test_limits_need_fine_integrator():
    with pytest.raises(SimulationError, match="fine-step"):
        SimulationOptions(duration_s=1.0, limits=True, integration=Integration.EXACT)
