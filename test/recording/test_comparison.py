"""Step metrics on signals with known answers, and batch-vs-batch comparisons."""

from __future__ import annotations

import numpy as np
import pytest
from conftest_data import batch_recording

from afti_fcs import comparison
from afti_fcs.core.indices import Output, Surface
from afti_fcs.core.runs import simulate_case
from afti_fcs.recording.reader import load_run

T = np.arange(0.0, 20.0, 0.001)


def test_first_order_step_has_textbook_rise_and_settling():
    tau = 0.5
    y = 1.0 - np.exp(-T / tau)
    m = comparison.step_metrics(T, y, np.ones_like(T), unit="g")
    # 10-90 %: tau ln 9; 2 % of the final value: tau ln 50 (final value ~1 at t = 20 s)
    assert m.rise_time_s == pytest.approx(tau * np.log(9.0), abs=2e-3)
    assert m.settling_time_s == pytest.approx(tau * np.log(50.0), abs=2e-3)
    assert m.overshoot == 0.0 and m.relative_band
    assert m.steady_state_error == pytest.approx(0.0, abs=1e-9)


def test_second_order_overshoot_matches_formula():
    zeta, wn = 0.4, 4.0
    wd = wn * np.sqrt(1 - zeta**2)
    y = 1 - np.exp(-zeta * wn * T) * (np.cos(wd * T) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * T))
    m = comparison.step_metrics(T, y, np.ones_like(T), unit="g")
    expected = 100.0 * np.exp(-zeta * np.pi / np.sqrt(1 - zeta**2))  # percent overshoot of a 2nd-order system
    assert m.overshoot == pytest.approx(expected, rel=1e-3)


def test_channel_commanded_to_zero_uses_absolute_band():
    # a pulse back to zero: a 2 % band of y_f = 0 would never settle
    y = np.where(T < 1.0, 5.0 * T, 5.0 * np.exp(-(T - 1.0)))
    v = np.where(T < 1.0, 5.0, 0.0)
    m = comparison.step_metrics(T, y, v, unit="deg/s")
    assert not m.relative_band and m.band == comparison.ABSOLUTE_BAND["deg/s"]
    assert m.rise_time_s is None
    assert m.settling_time_s == pytest.approx(1.0 + np.log(5.0 / 0.1), abs=2e-3)
    assert m.overshoot == pytest.approx(5.0, abs=1e-2)  # peak excursion


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("cmp")
    (h, h_result), (f, _f) = batch_recording(d, "healthy"), batch_recording(d, "failed")
    return load_run(h), load_run(f), h_result


def test_recorded_batch_equals_the_simulation(runs):
    healthy, _failed, result = runs
    np.testing.assert_allclose(healthy.result.y, result.y, rtol=0, atol=1e-12)  # SI round trip only
    np.testing.assert_array_equal(healthy.result.deflection, result.deflection)


def test_batch_mcap_vs_batch_csv_differ_below_1e9(runs, tmp_path):
    healthy, _f, _r = runs
    from afti_fcs.cli import main as cli_main
    from afti_fcs.core.cases import load_case

    csv = tmp_path / "healthy.csv"
    assert cli_main(["simulate", "--flight-condition", "0.9M", "--maneuver", "g_command", "--csv", str(csv)]) == 0
    ref = load_run(csv)
    diffs = comparison.differences(healthy, ref)
    assert all(d.max_abs < 1e-9 for d in diffs if d.samples), [d for d in diffs if d.max_abs >= 1e-9]
    assert simulate_case(load_case("0.9M", "g_command", "healthy")).t_s.size == ref.result.t_s.size


def test_healthy_vs_failed_left_tail_is_about_twice_the_elevator(runs):
    healthy, failed, _r = runs
    ph, pf = comparison.peaks(healthy), comparison.peaks(failed)
    # Ch. V: with the right tail floating, the left tail does both tails' work
    assert pf[Surface.LEFT_TAIL].peak_deg / ph[Surface.LEFT_TAIL].peak_deg == pytest.approx(2.0, rel=0.1)
    text = comparison.report([healthy, failed])
    assert "## Differences" in text and "left_tail" in text
    y = comparison.output_metrics(healthy)[Output.A_NP]
    assert y.relative_band and y.rise_time_s and y.rise_time_s > 0


def test_reconfiguration_latency_from_events(tmp_path):
    path, _ = batch_recording(tmp_path, "healthy", failure_time_s=1.0)
    rc = comparison.reconfiguration(load_run(path))
    assert rc.failure_s == pytest.approx(1.0) and rc.latency_s == pytest.approx(0.1, abs=1e-9)
    assert set(rc.peak_error) and all(np.isfinite(v) for v in rc.peak_error.values())
