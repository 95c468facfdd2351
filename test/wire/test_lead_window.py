"""Publishing ahead of the lockstep tick: afti_fcs.wire.lockstep.LeadWindow and what the tick says."""

from __future__ import annotations

import pytest
from sensor_msgs.msg import JointState
from std_msgs.msg import Header

from afti_fcs.wire.lockstep import TICK_NAMES, LeadWindow, SpanGaps, read_tick, runs, tick_position


def test_each_sample_is_sent_once_and_in_order_lead_ahead_of_the_tick():
    window = LeadWindow(3)
    assert list(window.on_tick(0)) == [0, 1, 2, 3]
    assert list(window.on_tick(1)) == [4]
    assert list(window.on_tick(1)) == []  # a repeated tick (transient_local re-delivery) sends nothing
    assert list(window.on_tick(5)) == [5, 6, 7, 8]  # ticks 2-4 unseen: nothing is skipped that is due
    assert window.next_index == 9


def test_lead_zero_answers_only_the_tick():
    window = LeadWindow(0)
    assert [list(window.on_tick(k)) for k in range(3)] == [[0], [1], [2]]
    assert window.next_index == 3  # a by-hand failure goes at the next sample boundary, as without the lead


def test_nothing_is_sent_past_the_runs_last_sample():
    window = LeadWindow(50)
    assert list(window.on_tick(0, 4)) == [0, 1, 2, 3, 4]
    assert [list(window.on_tick(k, 4)) for k in range(1, 5)] == [[], [], [], []]


def test_a_late_joiner_starts_at_the_tick_it_sees():
    assert list(LeadWindow(2).on_tick(7)) == [7, 8, 9]


def test_negative_lead_is_refused():
    with pytest.raises(ValueError, match="lead must be >= 0 samples, found -1"):
        LeadWindow(-1)


def _tick(last, spacing):
    return JointState(name=list(TICK_NAMES), position=tick_position(last, spacing))


@pytest.mark.parametrize(
    "msg, expected",
    [
        (_tick(500, 10), (500, 10)),
        (_tick(500, 1), (500, 1)),
        (_tick(500, 0), (500, 1)),  # no spacing below one sample
        (JointState(name=["last_sample"], position=[7.0]), (7, 1)),
        (JointState(name=list(TICK_NAMES), position=[float("nan"), 10.0]), (None, 10)),
        # a recording of an earlier version: a std_msgs/Header tick with the fields in its frame_id
        (Header(frame_id="last_sample=500;tick_samples=10"), (500, 10)),
        (Header(frame_id="last_sample=500"), (500, 1)),
        (Header(frame_id="last_sample=x;tick_samples=0"), (None, 1)),
        (Header(frame_id=""), (None, 1)),
    ],
    ids=["spaced", "every-sample", "zero-spacing", "no-spacing", "nan-last", "header-spaced", "header",
         "header-garbled", "header-empty"],
)  # fmt: skip
def test_the_tick_says_the_runs_last_sample_and_how_far_the_next_one_is(msg, expected):
    assert read_tick(msg) == expected


def test_ticks_every_n_samples_still_cover_every_sample_once_whatever_the_lead():
    """With a tick every 10 samples and lead 0, tick k sends k ... k + 9: the plant never waits for a sample."""
    window = LeadWindow(0)
    sent = [j for k in range(0, 101, 10) for j in window.on_tick(k, last_index=100, tick_samples=10)]
    assert sent == list(range(101))
    # A lead beyond the spacing keeps its own reach.
    window = LeadWindow(50)
    assert list(window.on_tick(0, last_index=1000, tick_samples=10)) == list(range(51))
    assert list(window.on_tick(10, last_index=1000, tick_samples=10)) == list(range(51, 61))


def test_runs_of_equal_values_are_one_span_each_and_no_longer_than_asked():
    failed_from = 7  # the failure status: healthy before sample 7, failed from it
    spans = runs(range(3, 13), lambda j: j >= failed_from, longest=100)
    assert spans == [(3, 4, False), (7, 6, True)]
    assert runs(range(0, 5), lambda j: 0, longest=2) == [(0, 2, 0), (2, 2, 0), (4, 1, 0)]
    assert runs(range(0), lambda j: 0, longest=2) == []


def test_span_gaps_are_the_samples_a_lost_or_rejected_span_left():
    gaps = SpanGaps()
    assert list(gaps.before(0, 5)) == []  # 0-4
    assert list(gaps.before(5, 1)) == []  # a rejected message: its own sample, 5
    assert list(gaps.before(10, 5)) == [6, 7, 8, 9]  # the rest of the rejected span
    assert list(gaps.before(12, 1)) == []  # a re-delivery of what was covered: no gap, nothing moves back
    assert gaps.next_index == 15
