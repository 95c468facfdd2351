"""ReconfigurableController.command and complete: the surface commands first, then the rest of the sample.

The independent check writes the law out from the thesis' equations, not from the
controller's command map: w = y + M x1_dot (Eq. A-18), for gains with an output
predictor w_hat = w + Gx x1_dot + Gs s + sum_j P_j c(k-j), e = v - w_hat,
u = (K0 e + K1 z) / T (Eq. A-5), c = Mix u, z += T e (Eq. A-6), and the
predictor's actuator state and past commands advanced by its own matrices.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from afti_fcs.core.cases import load_case
from afti_fcs.core.controller import ReconfigurableController, predictor_of
from afti_fcs.core.delay_design import design_for_delay
from afti_fcs.core.errors import SimulationError
from afti_fcs.core.indices import N_SURFACES, ModelKind, Surface
from afti_fcs.core.models import mixing_matrix
from afti_fcs.core.runs import design_case

T = 0.02  # Table 5-1
SWAP_S = 0.05  # the failed gains fly from sample 3


@cache
def _gains(kind: ModelKind, predictive: bool):
    case = load_case("0.9M", "g_command", kind)
    return design_for_delay(case, T).gains if predictive else design_case(case).gains


def _inputs(k: int):
    rng = np.random.default_rng(100 + k)
    return rng.normal(size=6), rng.normal(size=6) * 0.1, rng.normal(size=8) * 0.01


class _HandLaw:
    """The law of the module docstring, with its own integrator and predictor memory."""

    def __init__(self, predictor) -> None:
        self.predictor = predictor
        self.z = np.zeros(6)
        self.s = np.zeros(predictor.n_actuator_states)
        self.past = [np.zeros(N_SURFACES) for _ in range(predictor.history_length)]  # past[j-1] = c(k-j)

    def command(self, gains, mix, v, y, x1dot):
        w_hat = y + gains.M @ x1dot
        p = predictor_of(gains)
        if p is not None:
            w_hat = w_hat + p.measured_gain @ x1dot + p.actuator_gain @ self.s
            w_hat = w_hat + sum(P @ c for P, c in zip(p.pending_gains, self.past))
        e = v - w_hat
        return mix @ ((gains.K0 @ e + gains.K1 @ self.z) / T), e

    def advance(self, c, e) -> None:
        p = self.predictor
        self.s = p.actuator_transition @ self.s + p.actuator_inputs[0] @ c
        self.s = self.s + sum(Q @ old for Q, old in zip(p.actuator_inputs[1:], self.past))
        self.past = [c, *self.past[:-1]]
        self.z = self.z + T * e


@pytest.mark.parametrize("healthy_predictive", [True, False], ids=["predictor_both", "thesis_then_predictor"])
def test_the_command_is_the_law_and_the_sample_moves_no_state_until_completed(healthy_predictive):
    healthy, failed = _gains(ModelKind.HEALTHY, healthy_predictive), _gains(ModelKind.FAILED, True)
    ctl = ReconfigurableController(healthy, failed_gains=failed)
    ctl.schedule_reconfiguration(SWAP_S)
    hand = _HandLaw(predictor_of(failed))
    mix = {ModelKind.HEALTHY: mixing_matrix(ModelKind.HEALTHY), ModelKind.FAILED: mixing_matrix(ModelKind.FAILED)}
    memory = ctl.predictor_memory
    for k in range(8):
        kind = ModelKind.HEALTHY if k < 3 else ModelKind.FAILED
        gains = healthy if kind is ModelKind.HEALTHY else failed
        v, y, x1dot = _inputs(k)
        want, e = hand.command(gains, mix[kind], v, y, x1dot)
        before = (ctl.law.z.copy(), memory.actuator_state.copy(), memory.past.copy())
        command = ctl.command(k * T, v, y, x1dot)
        np.testing.assert_allclose(command, want, rtol=1e-11, atol=1e-11 * np.abs(want).max())
        for held, now in zip(before, (ctl.law.z, memory.actuator_state, memory.past)):
            np.testing.assert_array_equal(now, held)  # the command touched no state
        out = ctl.complete()
        hand.advance(want, e)
        assert out.active is kind and out.reconfigured == (k == 3)
        assert out.command is command  # what went out is what the sample records
        np.testing.assert_allclose(out.e, e, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(ctl.law.z, hand.z, rtol=1e-11, atol=1e-13)
        np.testing.assert_allclose(memory.actuator_state, hand.s, rtol=1e-11, atol=1e-13)
        np.testing.assert_allclose(memory.past, np.array(hand.past), rtol=1e-11, atol=1e-13)
        if k >= 3:
            assert command[Surface.RIGHT_TAIL] == 0.0  # the floating tail gets no command (Eq. 2-41)


def test_a_retarget_that_brings_a_predictor_flies_it_from_the_swap():
    """Thesis gains and no failed gains (no predictor memory, a 26-column map), then the detector names the
    failure and the predictive failed gains come by retarget: the memory (made empty then) and a new map fly.
    """
    healthy, failed = _gains(ModelKind.HEALTHY, False), _gains(ModelKind.FAILED, True)
    ctl = ReconfigurableController(healthy)
    assert ctl.predictor_memory is None
    hand = _HandLaw(predictor_of(failed))
    mix = {ModelKind.HEALTHY: mixing_matrix(ModelKind.HEALTHY), ModelKind.FAILED: mixing_matrix(ModelKind.FAILED)}
    for k in range(7):
        if k == 2:
            ctl.retarget(failed, Surface.RIGHT_TAIL)
            ctl.schedule_reconfiguration(SWAP_S)
            hand.s, hand.past = np.zeros_like(hand.s), [np.zeros(N_SURFACES)] * len(hand.past)  # made empty now
        kind = ModelKind.HEALTHY if k < 3 else ModelKind.FAILED
        v, y, x1dot = _inputs(k)
        want, e = hand.command(healthy if kind is ModelKind.HEALTHY else failed, mix[kind], v, y, x1dot)
        command = ctl.command(k * T, v, y, x1dot)
        np.testing.assert_allclose(command, want, rtol=1e-11, atol=1e-11 * np.abs(want).max())
        ctl.complete()
        hand.advance(want, e)
    np.testing.assert_allclose(ctl.predictor_memory.actuator_state, hand.s, rtol=1e-11, atol=1e-13)


def test_inputs_of_the_wrong_size_give_no_command():
    ctl = ReconfigurableController(_gains(ModelKind.HEALTHY, True))
    v, y, x1dot = _inputs(0)
    with pytest.raises(SimulationError, match=r"sizes 6, 8, 6 \(v, y, x1_dot\); expected 6, 6, 8"):
        ctl.command(0.0, v, x1dot, y)  # y and x1_dot swapped: the same total length


def test_a_begun_sample_must_be_completed_and_only_once():
    ctl = ReconfigurableController(_gains(ModelKind.HEALTHY, True))
    with pytest.raises(SimulationError, match="without a sample begun"):
        ctl.complete()
    ctl.command(0.0, *_inputs(0))
    with pytest.raises(SimulationError, match=r"sample at 0.000 s begun but not completed"):
        ctl.command(T, *_inputs(1))
    ctl.complete()
    with pytest.raises(SimulationError, match="without a sample begun"):
        ctl.complete()


def test_a_non_finite_input_gives_no_command_and_the_next_sample_flies():
    ctl = ReconfigurableController(_gains(ModelKind.HEALTHY, True))
    v, y, x1dot = _inputs(0)
    y[2] = np.nan
    with pytest.raises(SimulationError, match="not finite"):
        ctl.command(0.0, v, y, x1dot)
    np.testing.assert_array_equal(ctl.law.z, np.zeros(6))
    reference = ReconfigurableController(_gains(ModelKind.HEALTHY, True))
    np.testing.assert_array_equal(ctl.sample(0.0, *_inputs(1)).command, reference.sample(0.0, *_inputs(1)).command)
