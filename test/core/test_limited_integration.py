"""The exact piecewise integration of the limited plant, against a fine DOP853 run of its dynamics and the limits."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import Surface
from afti_fcs.core.limited_integration import integrate_limited
from afti_fcs.core.plant import AircraftPlant, SurfaceLimits

T = 0.02
DEG = np.pi / 180.0


def limited_plant(failures=()) -> AircraftPlant:
    fc = load_flight_condition("0.9M")
    plant = AircraftPlant(fc, limits=SurfaceLimits.from_table(fc))
    plant.set_failed(failures)
    return plant


def reference(plant: AircraftPlant, x: np.ndarray, cmd: np.ndarray, dt: float) -> np.ndarray:
    """DOP853 (rtol 1e-11) on AircraftPlant.dynamics: no event logic, its step control finds the kinks."""
    sol = scipy.integrate.solve_ivp(
        plant.dynamics, (0.0, dt), x, args=(cmd,), method="DOP853", rtol=1e-11, atol=1e-14, max_step=1e-3
    )
    return sol.y[:, -1]


def commands() -> list[np.ndarray]:
    """A tail doublet past the stops (25 deg), and the flaperons into their 52 deg/s rate limit and back."""
    out = []
    for k in range(40):
        cmd = np.zeros(7)
        cmd[[Surface.LEFT_TAIL, Surface.RIGHT_TAIL]] = (40.0 if k < 25 else -40.0) * DEG
        cmd[[Surface.LEFT_FLAPERON, Surface.RIGHT_FLAPERON]] = (15.0 if k % 10 < 5 else -15.0) * DEG
        out.append(cmd)
    return out


@pytest.mark.parametrize("failures", [(), (Surface.RIGHT_TAIL,)], ids=["healthy", "right_tail_floating"])
def test_periods_through_the_stops_and_rate_limits_match_a_fine_integration(failures):
    plant = limited_plant(failures)
    x = np.zeros(plant.n_states)
    scale = 0.0
    worst = 0.0
    for cmd in commands():
        exact, fine = integrate_limited(plant, x, cmd, 0.0, T), reference(plant, x, cmd, T)
        scale = max(scale, np.max(np.abs(fine)))
        worst = max(worst, np.max(np.abs(exact - fine)))
        x = fine  # both from the same state each period: the comparison is per period
    assert worst <= 1e-10 * scale, worst / scale  # measured: 1e-12 (healthy), 3e-12 (tail floating)


def test_deflections_stay_within_their_stops_and_rates_within_their_no_load_rates():
    plant = limited_plant()
    limits = plant.limits
    x = np.zeros(plant.n_states)
    d = plant.deflection_slice
    reached = np.zeros(7, dtype=bool)
    for cmd in commands():
        # ten sub-intervals of the period, each from the last: every one within the limits
        for j in range(10):
            x_next = integrate_limited(plant, x, cmd, j * T / 10, (j + 1) * T / 10)
            rate = (x_next[d] - x[d]) / (T / 10)
            assert np.all(np.abs(x_next[d]) <= limits.position_rad * (1 + 1e-12))
            assert np.all(np.abs(rate) <= limits.rate_rad_s * (1 + 1e-9))
            reached |= np.abs(x_next[d]) == limits.position_rad  # on the stop exactly, not near it
            x = x_next
    assert reached[[Surface.LEFT_TAIL, Surface.RIGHT_TAIL]].all()


def test_a_surface_leaves_its_stop_when_its_drive_turns():
    plant = limited_plant()
    x = np.zeros(plant.n_states)
    tail = plant.deflection_slice.start + Surface.LEFT_TAIL
    history = []
    for cmd in commands():
        x = integrate_limited(plant, x, cmd, 0.0, T)
        history.append(x[tail])
    history = np.degrees(history)
    on_stop = np.flatnonzero(history == 25.0)
    assert on_stop.size >= 3 and on_stop.max() < 25  # held on the stop until the command reverses at k = 25
    # then off it, driven far beyond its rate limit: down at the no-load rate of Table 3-1, 60 deg/s
    np.testing.assert_allclose(np.diff(history[28:]), -60.0 * T, rtol=1e-9)


def test_linear_where_no_limit_is_reached():
    # a small command: no switch, so the result is the matrix exponential of the linear plant
    plant = limited_plant()
    cmd = np.full(7, 0.1 * DEG)
    x = integrate_limited(plant, np.zeros(plant.n_states), cmd, 0.0, T)
    n = plant.n_states
    m = np.zeros((n + 1, n + 1))
    m[:n, :n], m[:n, n] = plant.A, plant.B @ cmd
    np.testing.assert_allclose(x, (scipy.linalg.expm(m * T) @ np.append(np.zeros(n), 1.0))[:n], rtol=0, atol=1e-15)


def test_a_switch_left_at_round_off_above_zero_is_found_when_crossed_again():
    # g = x of an undamped oscillator leaving x = +1e-13 downwards: back across zero at t = pi, not at 0
    from afti_fcs.core.limited_integration import _first_zero

    m = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    za = np.array([1e-13, -1.0, 1.0])
    assert _first_zero(np.array([1.0, 0.0, 0.0]), m, za, 4.0) == pytest.approx(np.pi, abs=1e-12)
