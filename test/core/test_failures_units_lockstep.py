"""Failure registry, thesis <-> SI units and the lockstep sample join (plain Python, no ROS)."""

from __future__ import annotations

import numpy as np
import pytest

from afti_fcs.core.errors import UnknownNameError
from afti_fcs.core.failures import FAILURE_MODES, THESIS_FAILURE, failure_mode
from afti_fcs.core.indices import Output, State, Surface
from afti_fcs.core.units import (
    G_MPS2,
    outputs_from_si,
    outputs_to_si,
    states_from_si,
    states_to_si,
    surfaces_from_si,
    surfaces_to_si,
)
from afti_fcs.nodes.lockstep import SampleJoin, sample_index

# -- failures -------------------------------------------------------------------


def test_thesis_failure_is_the_right_tail():
    # Eslinger (1984): the right horizontal tail floats free (Eq. 2-41).
    assert THESIS_FAILURE.name == "right_tail_floating"
    assert THESIS_FAILURE.surface is Surface.RIGHT_TAIL
    assert failure_mode("right_tail_floating") is THESIS_FAILURE


def test_every_physical_surface_but_thrust_can_float():
    assert set(FAILURE_MODES) == {
        "left_tail_floating",
        "right_tail_floating",
        "left_flaperon_floating",
        "right_flaperon_floating",
        "rudder_floating",
        "canard_floating",
    }
    assert all(m.surface is not Surface.THRUST for m in FAILURE_MODES.values())
    with pytest.raises(UnknownNameError):
        failure_mode("thrust_floating")


def test_unknown_failure_names_the_choices():
    with pytest.raises(UnknownNameError, match=r"wing_falls_off.*right_tail_floating.*canard_floating"):
        failure_mode("wing_falls_off")


# -- units ----------------------------------------------------------------------


def test_known_conversions():
    y = np.zeros(6)
    y[Output.U] = 1000.0  # ft/s
    y[Output.A_NP] = 9.0  # g
    y[Output.Q] = 0.3105  # rad/s, unchanged
    y[Output.A_YP] = -1.0  # g
    si = outputs_to_si(y)
    assert si[Output.U] == pytest.approx(304.8, rel=1e-15)  # 1 ft = 0.3048 m exactly
    assert si[Output.A_NP] == pytest.approx(88.33104, rel=1e-12)  # 9 x 32.2 ft/s^2 x 0.3048 m/ft
    assert si[Output.Q] == 0.3105
    assert si[Output.A_YP] == pytest.approx(-9.81456, rel=1e-12)
    assert pytest.approx(9.81456, rel=1e-15) == G_MPS2  # 32.2 x 0.3048 (List of Symbols)


def test_only_u_is_converted_among_the_states():
    x = np.arange(1.0, 9.0)
    si = states_to_si(x)
    want = x.copy()
    want[State.U] *= 0.3048
    np.testing.assert_allclose(si, want, rtol=1e-15, atol=0.0)


def test_round_trips():
    rng = np.random.default_rng(1984)
    y, x, d = rng.normal(size=6) * 100, rng.normal(size=8) * 100, rng.normal(size=7)
    # Multiply then divide by the same factor: at most one rounding each way.
    np.testing.assert_allclose(outputs_from_si(outputs_to_si(y)), y, rtol=4e-16, atol=0.0)
    np.testing.assert_allclose(states_from_si(states_to_si(x)), x, rtol=4e-16, atol=0.0)
    np.testing.assert_array_equal(surfaces_from_si(surfaces_to_si(d)), d)


# -- lockstep join ----------------------------------------------------------------


def test_join_releases_only_complete_samples_in_order():
    join = SampleJoin(["measurement", "reference"])
    assert join.add("measurement", 1, "m1") == []  # sample 1 before sample 0: held back
    assert join.add("reference", 1, "r1") == []  # 1 is complete, but 0 is not
    assert join.add("measurement", 0, "m0") == []
    assert join.waiting_for() == ["reference"]
    released = join.add("reference", 0, "r0")
    assert released == [(0, {"measurement": "m0", "reference": "r0"}), (1, {"measurement": "m1", "reference": "r1"})]
    assert join.waiting_for() == ["measurement", "reference"]


def test_join_ignores_redelivery_of_released_samples():
    join = SampleJoin(["a", "b"])
    join.add("a", 0, 1)
    assert join.add("b", 0, 2) == [(0, {"a": 1, "b": 2})]
    # A transient_local re-delivery of sample 0 must not start a new sample 0.
    assert join.add("a", 0, 99) == []
    assert join.add("b", 0, 99) == []
    assert join.waiting_for() == ["a", "b"]
    join.add("a", 1, 3)
    assert join.add("b", 1, 4) == [(1, {"a": 3, "b": 4})]


def test_join_newest_value_wins_for_a_repeated_stream():
    join = SampleJoin(["a", "b"])
    join.add("a", 0, "old")
    join.add("a", 0, "new")
    assert join.add("b", 0, "b") == [(0, {"a": "new", "b": "b"})]


def test_join_rejects_unknown_stream():
    join = SampleJoin(["a"])
    with pytest.raises(KeyError, match="unknown lockstep stream 'z'"):
        join.add("z", 0, None)


@pytest.mark.parametrize("k", [0, 1, 2, 49, 50, 299, 10**6, 3 * 10**9])
def test_sample_index_exact_on_the_grid(k):
    assert sample_index(k * 20_000_000, 20_000_000) == k


def test_sample_index_rounds_float_built_stamps():
    period = 20_000_000
    # 0.06 s built from floats: 3 * 0.02 * 1e9 truncates to 59_999_999 or so; still sample 3.
    assert sample_index(int(3 * 0.02 * 1e9) - 1, period) == 3
    assert sample_index(3 * period + 1, period) == 3
    assert sample_index(3 * period + period // 2 - 1, period) == 3
    assert sample_index(3 * period + period // 2, period) == 4
