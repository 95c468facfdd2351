"""The real-time plant's command schedule without processes: on time waits for stamp + d, late is an overrun.

Run times in s at T = 0.02 s; d = T (a frame-synchronous flight computer) unless
said. Commands are per-surface vectors (rad), distinct so which one acts shows.
"""

from __future__ import annotations

import numpy as np
import pytest

from afti_fcs.wire.command_schedule import CommandSchedule, Overrun

T = 0.02
C1 = np.array([0.01, -0.02, 0.03, -0.04, 0.05, -0.06, 0.07])
C2 = -2.0 * C1


def test_an_on_time_command_acts_at_its_stamp_plus_the_delay():
    schedule = CommandSchedule(T)
    assert schedule.offer(0.0, C1, arrival_s=0.003) is None  # 3 ms round trip: on time for 0.02
    assert schedule.due_by(0.019) == []  # not yet: the previous command still acts
    ((due, command),) = schedule.due_by(0.021)
    assert due == pytest.approx(T, abs=1e-15)
    np.testing.assert_array_equal(command, C1)
    assert len(schedule) == 0 and schedule.overruns == 0


def test_arrival_exactly_at_its_instant_is_on_time():
    schedule = CommandSchedule(0.005)
    assert schedule.offer(0.02, C1, arrival_s=0.025) is None
    assert [due for due, _ in schedule.due_by(0.025)] == [pytest.approx(0.025, abs=1e-15)]


def test_a_late_command_is_an_overrun_and_never_acts():
    schedule = CommandSchedule(0.005)
    overrun = schedule.offer(0.02, C1, arrival_s=0.0262)
    assert overrun == Overrun(sample_time_s=0.02, due_s=pytest.approx(0.025), arrival_s=0.0262)
    assert overrun.lateness_s == pytest.approx(0.0012, abs=1e-12)
    assert schedule.overruns == 1 and schedule.max_lateness_s == pytest.approx(0.0012, abs=1e-12)
    assert schedule.due_by(1.0) == []  # dropped: the previous command stays


def test_commands_act_in_the_order_of_their_instants():
    schedule = CommandSchedule(1.5 * T)  # more than a frame: two commands can be on their way
    assert schedule.offer(T, C2, arrival_s=T + 0.001) is None
    assert schedule.offer(0.0, C1, arrival_s=T + 0.002) is None  # stamp 0 came after stamp T, still on time
    due = schedule.due_by(1.0)
    assert [t for t, _ in due] == [pytest.approx(1.5 * T), pytest.approx(2.5 * T)]
    np.testing.assert_array_equal(due[0][1], C1)
    np.testing.assert_array_equal(due[1][1], C2)


def test_overruns_and_their_worst_lateness_accumulate():
    schedule = CommandSchedule(T)
    for k, late_s in enumerate([0.001, 0.0, 0.004, 0.002]):
        schedule.offer(k * T, C1, arrival_s=k * T + T + late_s)
    assert schedule.overruns == 3  # lateness 0 is on time
    assert schedule.max_lateness_s == pytest.approx(0.004, abs=1e-12)


@pytest.mark.parametrize("delay_s", [0.0, -0.01, float("nan")], ids=["zero", "negative", "nan"])
def test_a_schedule_needs_a_positive_delay(delay_s):
    # d = 0 in real time means "acts on arrival": the plant does not schedule then.
    with pytest.raises(ValueError, match="computation delay > 0 s"):
        CommandSchedule(delay_s)
