"""Floating, stuck and partly lost effectors in the plant, the redesign and the closed loop (0.9M, 9 g)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from afti_fcs.core.cases import load_case
from afti_fcs.core.errors import DesignError
from afti_fcs.core.failures import FailureKind, failure_mode
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import N_AIRCRAFT_STATES, ModelKind, Output, State, Surface
from afti_fcs.core.models import physical_control_matrix
from afti_fcs.core.plant import AircraftPlant
from afti_fcs.core.runs import design_case, simulate_case
from afti_fcs.core.simulation import SimulationOptions

FAILURE_S = 1.0  # mid pull-up: the right tail is well away from trim (about -4 deg)
K_FAILURE = 50  # the sample at FAILURE_S (T = 0.02 s)


@pytest.fixture(scope="module")
def healthy():
    return load_case("0.9M", "g_command", "healthy")


def _fly(case, kind: FailureKind, **options):
    o = SimulationOptions(duration_s=8.0, failure_time_s=FAILURE_S, detection_delay_s=0.1, failure_kind=kind, **options)
    return simulate_case(case, o)


def test_stuck_surface_keeps_its_deflection_and_its_force(healthy):
    run = _fly(healthy, FailureKind.STUCK)
    stuck = run.deflection[K_FAILURE, Surface.RIGHT_TAIL]
    assert abs(np.degrees(stuck)) > 1.0  # a stuck surface away from trim, or the test says nothing
    assert_allclose(run.deflection[K_FAILURE:, Surface.RIGHT_TAIL], stuck, rtol=0, atol=0)
    assert_allclose(run.rate[K_FAILURE + 1 :, Surface.RIGHT_TAIL], 0.0, atol=0)
    # its force and moment still act: the state rates are those of the deflections, the stuck one included
    fc = load_flight_condition("0.9M")
    plant = AircraftPlant(fc)
    B = physical_control_matrix(fc)
    k = K_FAILURE + 30
    x = np.zeros(plant.n_states)
    x[:N_AIRCRAFT_STATES] = run.x[k]
    x[plant.deflection_slice] = run.deflection[k]
    _y, x1dot = plant.measure(x)
    assert_allclose(x1dot, plant.aircraft.A @ run.x[k] + B @ run.deflection[k], rtol=1e-12)


def test_stuck_at_trim_is_floating(healthy):
    # A surface jammed at trim produces no perturbation force: from t = 0 it is the thesis' floating tail.
    failed = load_case("0.9M", "g_command", "failed")
    runs = {}
    for kind in (FailureKind.FLOATING, FailureKind.STUCK):
        runs[kind] = simulate_case(failed, SimulationOptions(duration_s=4.0, failure_kind=kind))
    assert_allclose(runs[FailureKind.STUCK].y, runs[FailureKind.FLOATING].y, rtol=0, atol=1e-12)
    assert_allclose(runs[FailureKind.STUCK].deflection[:, Surface.RIGHT_TAIL], 0.0, atol=0)


def test_stuck_mid_maneuver_is_not_floating_and_the_redesign_recovers(healthy):
    stuck, floating = _fly(healthy, FailureKind.STUCK), _fly(healthy, FailureKind.FLOATING)
    after = slice(K_FAILURE + 1, K_FAILURE + 40)
    # the jammed tail (about -4 deg, trailing edge up) keeps pitching the nose up where a floating one does not
    assert np.abs(stuck.y[after, Output.Q] - floating.y[after, Output.Q]).max() > 1e-3
    # the integral action of the six-surface redesign removes the stuck tail's constant moment: 9 g is held
    for run in (stuck, floating):
        assert run.active[-1] == "failed"
        assert abs(run.y[-1, Output.A_NP] - 9.0) < 0.1


def test_partial_loss_rolls_the_aircraft_in_a_symmetric_pull(healthy):
    # Half the right tail gone: the symmetric elevator command now makes a rolling moment (B-51, B-54 terms).
    failed = load_case("0.9M", "g_command", "failed")
    healthy_gains = design_case(healthy).gains
    mode = failure_mode("right_tail_partial")
    o = SimulationOptions(duration_s=3.0, failure_kind=FailureKind.PARTIAL)
    weak = simulate_case(failed, o, gains=healthy_gains)  # the healthy law flying the weakened tail
    assert weak.info["failure"] is mode
    sound = simulate_case(healthy, SimulationOptions(duration_s=3.0))
    assert np.abs(sound.x[:, State.P]).max() < 1e-12  # a symmetric pull does not roll the sound aircraft
    assert np.abs(weak.x[:, State.P]).max() > 1e-4


def test_partial_redesign_keeps_every_surface_commanded(healthy):
    design = design_case(load_case("0.9M", "g_command", "failed"), failure=failure_mode("right_tail_partial"))
    # the pseudo-controls of Eq. 2-40 stay (the tail still moves); its column is scaled by the effectiveness
    assert design.plant.model.input_names[0] == "de_t_i"
    assert np.abs(design.plant.mixing[Surface.RIGHT_TAIL]).sum() == 2.0
    fc = load_flight_condition("0.9M")
    healthy_plant = design_case(healthy).plant.model
    assert_allclose(design.plant.model.A[:8, 8:] @ [1, 0, 0, 0, 0, 0], healthy_plant.A[:8, 8:] @ [1, 0, 0, 0, 0, 0]
                    - 0.5 * physical_control_matrix(fc)[:, Surface.RIGHT_TAIL], rtol=1e-12, atol=1e-12)  # fmt: skip
    assert design.stability.stable
    run = _fly(healthy, FailureKind.PARTIAL)
    assert run.active[-1] == "failed" and abs(run.y[-1, Output.A_NP] - 9.0) < 0.1


def test_a_stuck_throttle_cannot_be_designed_for():
    # u has thrust as its only direct control (Table 2-1: thrust acts along x alone)
    with pytest.raises(DesignError, match="thrust"):
        design_case(load_case("0.9M", "g_command", "failed"), failure=failure_mode("thrust_stuck"))


@pytest.mark.parametrize("kind", [FailureKind.FLOATING, FailureKind.STUCK], ids=lambda k: k.value)
def test_surface_that_cannot_move_is_dropped_from_the_redesign(kind):
    design = design_case(load_case("0.9M", "g_command", ModelKind.FAILED), failure=failure_mode(f"rudder_{kind.value}"))
    assert not design.plant.mixing[Surface.RUDDER].any()
    assert design.plant.model.input_names == tuple(
        f"{s}_i" for s in ("left_tail", "right_tail", "right_flaperon", "left_flaperon", "canard", "thrust")
    )


@pytest.mark.parametrize("kind", [FailureKind.FLOATING, FailureKind.STUCK, FailureKind.PARTIAL])
def test_surface_position_sensors_read_what_the_surface_does(healthy, kind):
    """Perfect sensors: the deflection of a working surface; a stuck one's frozen value; a floating one its trim, 0.

    The floating tail of the thesis makes no force perturbation, the aircraft of a tail held at trim
    (test_stuck_at_trim_is_floating), so its sensor reads 0 while the actuator behind it follows the command.
    """
    run = _fly(healthy, kind)
    sensed = run.surface_measured
    assert sensed.shape == (len(run.t_s), 6)
    tail = Surface.RIGHT_TAIL
    others = [s for s in range(6) if s != tail]
    assert_allclose(sensed[:, others], run.deflection[:, others], rtol=0, atol=0)
    before, after = slice(0, K_FAILURE + 1), slice(K_FAILURE + 1, None)
    assert_allclose(sensed[before, tail], run.deflection[before, tail], rtol=0, atol=0)
    assert abs(np.degrees(sensed[K_FAILURE, tail])) > 1.0  # off trim at the failure, or the test says nothing
    expected = {
        FailureKind.FLOATING: np.zeros(len(run.t_s) - K_FAILURE - 1),
        FailureKind.STUCK: np.full(len(run.t_s) - K_FAILURE - 1, run.deflection[K_FAILURE, tail]),
        FailureKind.PARTIAL: run.deflection[after, tail],
    }[kind]
    assert_allclose(sensed[after, tail], expected, rtol=0, atol=0)
