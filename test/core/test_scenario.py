"""Scripted command schedules: segments of Table 4-1 maneuvers summed into one v(t).

Expected values are built here from config/cases/<fc>.yaml (read directly, not
through the case loader) and from Eq. 4-5, with an independent trapezoid:
ramp up over tau, hold, ramp down over tau (the hold_between_ramps reading).
"""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path

import numpy as np
import pytest
import yaml

from afti_fcs.core.errors import ConfigError, UnknownNameError
from afti_fcs.core.scenario import Segment, command_schedule

CONFIG = Path(__file__).resolve().parents[2] / "config"
FLIGHT_CONDITIONS = ("0.9M", "0.6M", "1.6M", "0.3M")
MANEUVERS = (
    "g_command",
    "pitch_pointing",
    "longitudinal_translation",
    "roll",
    "sideforce",
    "yaw_pointing",
    "lateral_translation",
)
KEYS = ("u", "A_np", "q", "A_yp", "p", "r")  # the order of v (Eq. 3-2)
A_NP, Q = 1, 2


@cache
def _cases(fc: str) -> dict:
    return yaml.safe_load((CONFIG / "cases" / f"{fc}.yaml").read_text(encoding="utf-8"))["cases"]


def _table(fc: str, maneuver: str) -> dict:
    return _cases(fc)[maneuver]["healthy"]


def _vt_fps(fc: str) -> float:
    data = yaml.safe_load((CONFIG / "aircraft" / f"{fc}.yaml").read_text(encoding="utf-8"))
    return float(_find(data, "vt_fps"))


def _find(data, key):
    if isinstance(data, dict):
        if key in data:
            return data[key]
        for value in data.values():
            found = _find(value, key)
            if found is not None:
                return found
    return None


def _trapezoid(t: float, start: float, tau: float, hold: float | None) -> float:
    """Unit profile: 0 before ``start``, ramp over tau, hold ``hold`` s (None: forever), ramp down over tau."""
    s = t - start
    if s < 0.0:
        return 0.0
    up = 1.0 if tau == 0.0 else min(s / tau, 1.0)
    if hold is None:
        return up
    down_start = tau + hold
    down = 0.0 if s < down_start else (1.0 if tau == 0.0 else min((s - down_start) / tau, 1.0))
    return up - down


def _expected(fc: str, maneuver: str, t: float, start: float = 0.0) -> np.ndarray:
    row = _table(fc, maneuver)
    mags = np.array([float(row["command"][k]) for k in KEYS])
    hold = None if row["shape"] == "step" else float(row["pulse_length_s"])
    return mags * _trapezoid(t, start, float(row["ramp_time_s"]), hold)


CASES = [(fc, m) for fc in FLIGHT_CONDITIONS for m in MANEUVERS]
TIMES = np.round(np.arange(0.0, 8.0, 0.01), 10)


@pytest.mark.parametrize(("fc", "maneuver"), CASES, ids=[f"{fc}_{m}" for fc, m in CASES])
def test_default_segment_is_the_case_command(fc, maneuver):
    schedule = command_schedule(fc, [Segment(maneuver)])
    got = np.array([schedule.value(t) for t in TIMES])
    want = np.array([_expected(fc, maneuver, t) for t in TIMES])
    # Same trapezoid from the same table numbers: equal to rounding (the code forms the pulse as a
    # difference of two ramps, so its tail can be 1 - (1 - eps) instead of 0; magnitudes are O(1)).
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)


def test_magnitude_scaling_keeps_eq_4_5():
    fc = "0.9M"
    schedule = command_schedule(fc, [Segment("g_command", magnitude=4.5)])
    v = schedule.value(5.0)  # well after the 0.4 s ramp (Table 5-1)
    u_fps = _vt_fps(fc)
    assert v[A_NP] == pytest.approx(4.5, rel=1e-12)
    # q = 32.2/U A_np (Eq. 4-5); Table 5-1 prints q to 4 digits (0.3105 for 9 g), hence 1e-3.
    assert v[Q] == pytest.approx(32.2 / u_fps * 4.5, rel=1e-3)
    assert np.count_nonzero(v) == 2


def test_duration_turns_a_step_into_a_pulse():
    fc = "0.9M"
    tau = float(_table(fc, "g_command")["ramp_time_s"])  # 0.4 s, Table 5-1
    schedule = command_schedule(fc, [Segment("g_command", start_time_s=1.0, duration_s=1.5)])
    assert schedule.value(0.9)[A_NP] == 0.0
    assert schedule.value(1.0 + tau + 0.75)[A_NP] == pytest.approx(9.0, rel=1e-12)  # on the plateau
    assert schedule.value(1.0 + tau + 1.5 + tau / 2)[A_NP] == pytest.approx(4.5, rel=1e-9)  # half-way down
    np.testing.assert_array_equal(schedule.value(1.0 + 1.5 + 2 * tau + 0.01), np.zeros(6))
    assert schedule.end_time_s == pytest.approx(1.0 + 1.5 + 2 * tau, rel=1e-12)


def test_two_segments_sum():
    fc = "0.6M"
    schedule = command_schedule(fc, [Segment("g_command"), Segment("pitch_pointing", start_time_s=3.0)])
    for t in TIMES:
        want = _expected(fc, "g_command", t) + _expected(fc, "pitch_pointing", t, start=3.0)
        np.testing.assert_allclose(schedule.value(t), want, rtol=1e-12, atol=1e-12, err_msg=f"t = {t}")


def test_roll_cannot_share_a_run():
    with pytest.raises(ConfigError, match="roll"):
        command_schedule("0.9M", [Segment("roll"), Segment("g_command", start_time_s=3.0)])


def test_unknown_maneuver():
    with pytest.raises(UnknownNameError, match="loop_the_loop"):
        command_schedule("0.9M", [Segment("loop_the_loop")])


def test_negative_start_time():
    with pytest.raises(ConfigError, match="start time"):
        command_schedule("0.9M", [Segment("g_command", start_time_s=-0.5)])


def test_nan_magnitude():
    with pytest.raises(ConfigError, match="magnitude"):
        command_schedule("0.9M", [Segment("g_command", magnitude=math.nan)])


def test_no_segment():
    with pytest.raises(ConfigError, match="at least one segment"):
        command_schedule("0.9M", [])
