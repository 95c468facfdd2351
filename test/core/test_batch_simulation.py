"""The vectorised batch simulator flies every scenario exactly as the sample-by-sample one does.

The reference is :func:`afti_fcs.core.runs.simulate_case` (the scalar loop the ROS
nodes share, itself checked against an independent re-implementation and the
thesis' gains); each batch run must equal it within 1e-9 of the signal's own
size, on every recorded signal, whatever else the batch holds.
"""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import pytest

from afti_fcs.core.batch_simulation import Scenario, simulate_batch
from afti_fcs.core.cases import all_cases, load_case
from afti_fcs.core.controller import IntegratorPolicy, PredictiveGains
from afti_fcs.core.disturbances import Disturbances
from afti_fcs.core.errors import SimulationError
from afti_fcs.core.failures import FailureKind
from afti_fcs.core.indices import Surface
from afti_fcs.core.plant import ActuatorOrder
from afti_fcs.core.runs import simulate_case
from afti_fcs.core.simulation import Integration, SimulationOptions

SIGNALS = ("x", "y", "v", "w", "e", "z", "u", "command", "y_measured", "x1dot_measured", "gust")
TOLERANCE = 1e-9


def differences(reference, batch) -> dict[str, float]:
    """Each signal's largest difference as a fraction of its largest value."""
    out = {}
    for name in SIGNALS + ("deflection", "rate"):
        a, b = getattr(reference, name), getattr(batch, name)
        assert a.shape == b.shape, f"{name} shape {b.shape}, expected {a.shape}"
        assert np.array_equal(np.isnan(a), np.isnan(b)), f"{name}: floating surfaces differ"
        out[name] = float(np.nanmax(np.abs(a - b), initial=0.0) / max(np.nanmax(np.abs(a), initial=0.0), 1e-12))
    return out


def perturbed(sc: Scenario):
    """The reference run with its command scaled by 1 + 1e-13: how much the loop itself amplifies round-off."""
    command = replace(sc.case.command, magnitudes=tuple(m * (1.0 + 1e-13) for m in sc.case.command.magnitudes))
    return simulate_case(replace(sc.case, command=command), sc.options)


def assert_same_run(reference, batch, label: str) -> None:
    """Every signal within TOLERANCE of its largest value; the same floating surfaces and gains flown."""
    assert list(reference.active) == list(batch.active), f"{label}: gains flown differ"
    assert reference.reconfiguration_time_s == pytest.approx(batch.reconfiguration_time_s), label
    missed = {name: d for name, d in differences(reference, batch).items() if d > TOLERANCE}
    assert not missed, f"{label}: differ by {missed}"


def fly_both(scenarios: list[Scenario]) -> None:
    batch = simulate_batch(scenarios)
    for i, sc in enumerate(scenarios):
        label = f"{sc.case.flight_condition} {sc.case.maneuver} {sc.case.kind.value} {sc.options}"
        assert_same_run(simulate_case(sc.case, sc.options), batch.result(i), label)


@pytest.mark.parametrize("limits", [False, True], ids=["linear", "table_3_1_limits"])
def test_all_56_thesis_cases_in_one_batch(limits):
    # Different durations, variants (roll's r - p alpha_T) and healthy/failed models share the batch.
    fly_both([Scenario.of(case, limits=limits) for case in all_cases()])


def test_limits_bind_in_the_batch_as_in_the_scalar_loop():
    # 0.6M longitudinal translation, failed: unlimited it exceeds the flaperon limits (test_simulation), so the
    # batch must take the scalar stepper's RK45 periods; the limited run stays within Table 3-1's 20 deg.
    case = load_case("0.6M", "longitudinal_translation", "failed")
    batch = simulate_batch([Scenario.of(case, limits=True), Scenario.of(case)])
    limited, free = batch.result(0), batch.result(1)
    flaperons = [Surface.LEFT_FLAPERON, Surface.RIGHT_FLAPERON]
    assert np.nanmax(np.abs(free.deflection_deg[:, flaperons])) > 20.0
    assert np.nanmax(np.abs(limited.deflection_deg[:, flaperons])) <= 20.0 + 1e-9


@pytest.mark.parametrize("policy", list(IntegratorPolicy))
@pytest.mark.parametrize("limits", [False, True], ids=["linear", "limits"])
def test_mid_run_failures_with_each_policy(policy, limits):
    # Failures on a sample and between samples, with and without a detection delay, of each kind.
    g = load_case("0.9M", "g_command", "healthy")
    roll = load_case("0.9M", "roll", "healthy")
    side = load_case("0.6M", "sideforce", "healthy")
    common = {"integrator_policy": policy, "limits": limits}
    scenarios = [
        Scenario.of(g, failure_time_s=1.0, **common),
        Scenario.of(g, failure_time_s=1.013, detection_delay_s=0.1, **common),
        Scenario.of(roll, failure_time_s=0.5, detection_delay_s=0.04, **common),
        Scenario.of(side, failure_time_s=0.7, failure_kind=FailureKind.STUCK, **common),
        Scenario.of(g, failure_time_s=0.6, failure_kind=FailureKind.PARTIAL, failure_effectiveness=0.3, **common),
        Scenario.of(g, failure_time_s=0.8, failed_surface=Surface.LEFT_FLAPERON, detection_delay_s=0.02, **common),
        Scenario.of(g, **common),  # no failure beside them
    ]
    fly_both(scenarios)


@pytest.mark.parametrize("delay_s", [0.01, 0.02, 0.03], ids=["half_frame", "frame_synchronous", "frame_and_a_half"])
def test_computation_delays_through_a_mid_run_failure(delay_s):
    # 0.6M g_command tolerates 7.5 ms of delay: d >= 10 ms is unstable there, and the batch must say so in the
    # scalar loop's words (or match it while it is still finite); 0.3M sideforce survives longer delays.
    cases = [load_case("0.3M", "sideforce", "healthy"), load_case("0.6M", "g_command", "healthy")]
    scenarios = [
        Scenario.of(c, computation_delay_s=delay_s, failure_time_s=1.01, detection_delay_s=0.05) for c in cases
    ]
    scenarios.append(Scenario.of(cases[0]))  # no delay beside them: per-run delay lines
    batch = simulate_batch(scenarios)
    for i, sc in enumerate(scenarios):
        try:
            reference = simulate_case(sc.case, sc.options)
        except SimulationError as exc:
            assert batch.error[i] == str(exc)
            continue
        assert batch.error[i] is None
        assert_same_run(reference, batch.result(i), f"{sc.case.maneuver} d = {delay_s}")


def test_turbulence_and_sensor_noise_with_their_seeds():
    g = load_case("0.9M", "g_command", "healthy")
    moderate = Disturbances(seed=7, turbulence="moderate", sensor_noise="default")
    mems = Disturbances(seed=3, turbulence="light", sensor_noise="mems")  # quantised sensors: the nonlinear one
    fly_both(
        [
            Scenario.of(g, disturbances=moderate, failure_time_s=1.0),
            Scenario.of(g, disturbances=mems, failure_time_s=1.0, integrator_policy=IntegratorPolicy.BUMPLESS),
            Scenario.of(g, disturbances=replace(moderate, seed=8)),
            Scenario.of(g),
        ]
    )
    batch = simulate_batch(
        [Scenario.of(g, disturbances=moderate), Scenario.of(g, disturbances=replace(moderate, seed=8))]
    )
    assert not np.allclose(batch.gust[0], batch.gust[1]), "different seeds must give different turbulence"


def test_fourth_order_actuators_and_the_fine_integrator():
    # Eq. 2-38's actuators (0.6M g_command is one of the designs that stays stable with them).
    case = load_case("0.6M", "g_command", "healthy")
    fly_both(
        [
            Scenario.of(case, actuator_order=ActuatorOrder.FOURTH),
            Scenario.of(case, actuator_order=ActuatorOrder.FOURTH, failure_time_s=1.0, limits=True),
        ]
    )
    fly_both([Scenario.of(case, integration=Integration.FINE, failure_time_s=1.0)])


def test_a_diverging_run_ends_alone_with_the_scalar_loops_error():
    # 40 ms of computation delay is over ten times what 0.9M g_command tolerates (3.0 ms): the loop diverges.
    case = load_case("0.9M", "g_command", "healthy")
    unstable = SimulationOptions(duration_s=40.0, computation_delay_s=0.04)  # past 1e308 by ~38 s
    with pytest.raises(SimulationError) as expected:
        simulate_case(case, unstable)
    batch = simulate_batch([Scenario(case, unstable), Scenario.of(case)])  # the neighbour's run is 6 s
    # where a number first overflows near 1e308 depends on the order of the products: a few samples apart
    stopped = [float(re.search(r"t = ([0-9.]+) s", text).group(1)) for text in (str(expected.value), batch.error[0])]
    assert batch.error[0].startswith("the state left the finite range") and abs(stopped[0] - stopped[1]) <= 0.1
    assert batch.error[1] is None
    with pytest.raises(SimulationError, match="finite range"):
        batch.result(0)
    assert_same_run(simulate_case(case), batch.result(1), "the stable neighbour")


def test_what_the_batch_does_not_fly_is_refused():
    case = load_case("0.9M", "g_command", "healthy")
    with pytest.raises(SimulationError, match="at least one"):
        simulate_batch([])
    with pytest.raises(SimulationError, match="actuator order"):
        simulate_batch([Scenario.of(case), Scenario.of(case, actuator_order=ActuatorOrder.FOURTH)])
    gains = simulate_batch([Scenario.of(case)]).gains[0]["healthy"]
    predictive = PredictiveGains(**vars(gains), predictor=None)  # any predictor: the batch flies the thesis' law
    with pytest.raises(SimulationError, match="predictor"):
        simulate_batch([Scenario(case, SimulationOptions(duration_s=1.0), gains=predictive)])


def test_a_limited_loop_does_not_amplify_round_off():
    # With a floating left flaperon, the integrator reset and both tails on their 25 deg stops, the 0.9M
    # 9 g pull is the hardest limited run: with RK45 (rtol 1e-9) across the limits' switches a 1e-13
    # change of its command moved it by 6e-9. Integrated exactly between switches, the loop keeps a
    # perturbation at round-off, and the batch (its periods on the stops flown by the same stepper)
    # equals the scalar loop within 1e-9
    case = load_case("0.9M", "g_command", "healthy")
    sc = Scenario.of(
        case,
        failure_time_s=0.8,
        failed_surface=Surface.LEFT_FLAPERON,
        detection_delay_s=0.02,
        limits=True,
        integrator_policy=IntegratorPolicy.RESET,
    )
    reference = simulate_case(case, sc.options)
    on_stop = np.abs(np.degrees(reference.deflection[:, [Surface.LEFT_TAIL, Surface.RIGHT_TAIL]])) >= 25.0 - 1e-9
    assert on_stop.all(axis=1).sum() >= 10, "both tails on their stops for a while: the case this test is about"
    spread = differences(reference, perturbed(sc))
    assert max(spread.values()) < TOLERANCE / 5, spread  # RK45: 6e-9, six times TOLERANCE
    assert_same_run(reference, simulate_batch([sc]).result(0), "left flaperon floating, reset, tails on stops")
