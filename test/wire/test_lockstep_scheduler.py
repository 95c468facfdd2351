"""The plant's lockstep scheduler without processes: order, silence, comeback, end of run.

A fake plant records what the scheduler asks of it (publish sample k, step
sample k with its inputs); a fake wall clock stands in for time.monotonic so
the lockstep_wait_s rule is exercised without sleeping.
"""

from __future__ import annotations

import pytest

from afti_fcs.wire.lockstep import HELD, PACER, LockstepScheduler

WAIT_S = 0.2  # lockstep_wait_s of the silent-controller process test
LEAD_WAIT_S = 1.0  # lockstep_recorder_wait_s, longer than WAIT_S as the plant's is


class FakeClock:
    def __init__(self) -> None:
        self.now_s = 100.0

    def __call__(self) -> float:
        return self.now_s


class FakePlant:
    """Records the scheduler's calls; ``stop_at`` makes step k return False (e.g. the state blew up)."""

    def __init__(self, stop_at: int | None = None) -> None:
        self.published: list[int] = []
        self.steps: list[tuple[int, dict, bool]] = []
        self.silenced: list[tuple[int, list[str]]] = []
        self.stop_at = stop_at

    def publish(self, k: int) -> None:
        self.published.append(k)

    def step(self, k: int, inputs: dict, last: bool) -> bool:
        self.steps.append((k, dict(inputs), last))
        return k != self.stop_at

    def on_silent(self, k: int, streams: list[str]) -> None:
        self.silenced.append((k, streams))

    @property
    def stepped(self) -> list[int]:
        return [k for k, _, _ in self.steps]


def _scheduler(
    plant: FakePlant, clock: FakeClock, *, final_index: int = 10, streams=("command", "failure_status"), lead: int = 0
):
    return LockstepScheduler(
        streams,
        final_index=final_index,
        wait_s=WAIT_S,
        publish=plant.publish,
        step=plant.step,
        on_silent=plant.on_silent,
        monotonic=clock,
        lead=lead,
        lead_wait_s=LEAD_WAIT_S,
    )


def _answer(sched: LockstepScheduler, k: int) -> None:
    """The controller's command for sample k (the scheduler's only stream in the pacing tests)."""
    sched.feed("command", k, f"c{k}")


@pytest.fixture
def clock() -> FakeClock:
    return FakeClock()


def test_start_publishes_sample_zero_and_waits(clock):
    plant = FakePlant()
    sched = _scheduler(plant, clock)
    sched.start()
    assert plant.published == [0]
    assert plant.steps == []
    assert sched.waiting_for() == ["command", "failure_status"]


def test_inputs_before_start_are_dropped(clock):
    plant = FakePlant()
    sched = _scheduler(plant, clock)
    sched.feed("command", 0, "c0")
    sched.feed("failure_status", 0, "s0")
    assert plant.steps == []
    sched.start()
    assert plant.published == [0] and plant.steps == []


def test_a_sample_steps_once_every_stream_answered_whatever_the_order(clock):
    plant = FakePlant()
    sched = _scheduler(plant, clock)
    sched.start()
    sched.feed("failure_status", 0, "s0")
    assert plant.steps == []
    sched.feed("command", 0, "c0")
    assert plant.steps == [(0, {"command": "c0", "failure_status": "s0"}, False)]
    assert plant.published == [0, 1]
    assert sched.k == 1


def test_an_early_message_waits_for_its_own_sample(clock):
    """DDS delivers the next sample's command before this sample's status: the join keeps them apart."""
    plant = FakePlant()
    sched = _scheduler(plant, clock)
    sched.start()
    sched.feed("command", 0, "c0")
    sched.feed("command", 1, "c1")  # early
    assert plant.steps == []
    sched.feed("failure_status", 0, "s0")
    assert plant.steps == [(0, {"command": "c0", "failure_status": "s0"}, False)]
    sched.feed("failure_status", 1, "s1")
    assert plant.steps[1] == (1, {"command": "c1", "failure_status": "s1"}, False)
    assert plant.published == [0, 1, 2]


def test_a_stale_sample_is_ignored(clock):
    """A transient_local re-delivery of a sample already stepped changes nothing."""
    plant = FakePlant()
    sched = _scheduler(plant, clock)
    sched.start()
    sched.feed("command", 0, "c0")
    sched.feed("failure_status", 0, "s0")
    sched.feed("command", 0, "c0 again")
    sched.feed("failure_status", 0, "s0 again")
    assert plant.stepped == [0]
    assert plant.published == [0, 1]
    assert sched.waiting_for() == ["command", "failure_status"]


def test_the_run_ends_after_the_final_sample(clock):
    plant = FakePlant()
    sched = _scheduler(plant, clock, final_index=3)
    sched.start()
    for k in range(6):  # more answers than the run has samples
        sched.feed("command", k, f"c{k}")
        sched.feed("failure_status", k, f"s{k}")
    assert plant.stepped == [0, 1, 2, 3]  # samples 0 ... final_index
    assert [last for _, _, last in plant.steps] == [False, False, False, True]
    assert plant.published == [0, 1, 2, 3]  # nothing published after the last sample
    assert sched.done


def test_a_step_that_returns_false_stops_the_run(clock):
    plant = FakePlant(stop_at=1)
    sched = _scheduler(plant, clock, streams=("command",))
    sched.start()
    for k in range(4):
        sched.feed("command", k, f"c{k}")
    assert plant.stepped == [0, 1]
    assert plant.published == [0, 1]
    assert sched.done


def test_a_peer_is_not_declared_silent_before_lockstep_wait_s(clock):
    plant = FakePlant()
    sched = _scheduler(plant, clock)
    sched.start()
    clock.now_s += 0.9 * WAIT_S
    assert sched.watchdog() == []
    assert plant.steps == [] and plant.silenced == []


def test_the_watchdog_waits_from_the_latest_publication(clock):
    plant = FakePlant()
    sched = _scheduler(plant, clock)
    sched.start()
    clock.now_s += 0.9 * WAIT_S
    sched.feed("command", 0, "c0")
    sched.feed("failure_status", 0, "s0")  # sample 1 published now
    clock.now_s += 0.9 * WAIT_S  # 1.8 wait_s since sample 0, 0.9 since sample 1
    assert sched.watchdog() == []


def test_the_watchdog_does_nothing_before_start(clock):
    plant = FakePlant()
    sched = _scheduler(plant, clock)
    clock.now_s += 10 * WAIT_S
    assert sched.watchdog() == []
    assert plant.published == []


def test_a_silent_peer_is_fed_held_from_then_on(clock):
    """The controller stops answering: declared silent after lockstep_wait_s, HELD for every later sample."""
    plant = FakePlant()
    sched = _scheduler(plant, clock, final_index=4)
    sched.start()
    sched.feed("failure_status", 0, "s0")
    clock.now_s += 1.01 * WAIT_S
    assert sched.watchdog() == ["command"]
    assert plant.silenced == [(0, ["command"])]
    assert plant.steps == [(0, {"command": HELD, "failure_status": "s0"}, False)]
    assert sched.silent == {"command"}
    # From now on only the injector is waited for; the command is HELD without another wait.
    for k in range(1, 5):
        sched.feed("failure_status", k, f"s{k}")
    assert plant.steps[1:] == [(k, {"command": HELD, "failure_status": f"s{k}"}, k == 4) for k in range(1, 5)]
    assert plant.silenced == [(0, ["command"])]  # declared once


def test_a_run_with_every_peer_silent_goes_to_the_end_without_recursing(clock):
    """Far more samples than Python's recursion limit (1000) in one watchdog call."""
    plant = FakePlant()
    sched = _scheduler(plant, clock, final_index=5000)
    sched.start()
    clock.now_s += WAIT_S + 0.01
    assert sched.watchdog() == ["command", "failure_status"]
    assert plant.stepped == list(range(5001))
    assert all(inputs == {"command": HELD, "failure_status": HELD} for _, inputs, _ in plant.steps)
    assert plant.published == list(range(5001))
    assert sched.done


def test_a_silent_peer_that_sends_again_is_waited_for_again(clock):
    plant = FakePlant()
    sched = _scheduler(plant, clock)
    sched.start()
    sched.feed("failure_status", 0, "s0")
    clock.now_s += 1.01 * WAIT_S
    sched.watchdog()  # command silent: sample 0 steps with HELD, sample 1 is published and fed HELD
    assert plant.published == [0, 1]
    sched.feed("command", 1, "c1")  # the controller is back (its value replaces the HELD)
    assert sched.silent == set()
    sched.feed("failure_status", 1, "s1")
    assert plant.steps[-1] == (1, {"command": "c1", "failure_status": "s1"}, False)
    # Sample 2: the command is awaited again, not fed HELD.
    sched.feed("failure_status", 2, "s2")
    assert plant.stepped == [0, 1]
    assert sched.waiting_for() == ["command"]
    sched.feed("command", 2, "c2")
    assert plant.steps[-1] == (2, {"command": "c2", "failure_status": "s2"}, False)


def test_a_rejected_message_counts_as_an_answer(clock):
    """The node feeds HELD for a message it could not read: the sample steps at once with the held value."""
    plant = FakePlant()
    sched = _scheduler(plant, clock, streams=("command",))
    sched.start()
    sched.feed("command", 0, HELD)
    assert plant.steps == [(0, {"command": HELD}, False)]
    assert plant.silenced == []
    assert sched.silent == set()


def test_unknown_stream_is_refused(clock):
    sched = _scheduler(FakePlant(), clock)
    sched.start()
    with pytest.raises(KeyError, match="unknown lockstep stream 'reference'"):
        sched.feed("reference", 0, "v0")


# -- pacing by the recorder -------------------------------------------------------------------------


def test_a_pacer_that_has_not_spoken_does_not_hold_the_run(clock):
    """No recorder in the graph (or an older one): the loop alone paces the run."""
    plant = FakePlant()
    sched = _scheduler(plant, clock, streams=("command",), lead=3)
    sched.start()
    for k in range(8):
        _answer(sched, k)
    assert plant.published == list(range(9))
    assert not sched.paused


def test_the_run_stays_at_most_lead_samples_ahead_of_its_pacer(clock):
    plant = FakePlant()
    sched = _scheduler(plant, clock, streams=("command",), lead=3)
    sched.start()
    sched.pace(0)  # the recorder is ready (it says t = 0)
    for k in range(3):
        _answer(sched, k)
    assert plant.published == [0, 1, 2, 3]  # sample 3 = 0 + lead
    _answer(sched, 3)
    assert plant.stepped == [0, 1, 2, 3]
    assert plant.published == [0, 1, 2, 3]  # sample 4 waits for the recorder: stepped, not published
    assert sched.paused and sched.waiting_for() == [PACER]
    sched.pace(1)
    assert plant.published == [0, 1, 2, 3, 4]
    assert not sched.paused
    sched.pace(7)
    for k in range(4, 10):
        _answer(sched, k)
    assert plant.published == list(range(11))  # 7 + lead = 10 = the final sample
    _answer(sched, 10)
    assert sched.done and plant.stepped == list(range(11))


def _held_back_at_sample_2(plant: FakePlant, clock: FakeClock, **kwargs) -> LockstepScheduler:
    """A run with a lead of 1 whose recorder said sample 0: samples 0 and 1 stepped, sample 2 held back."""
    sched = _scheduler(plant, clock, streams=("command",), lead=1, **kwargs)
    sched.start()
    sched.pace(0)
    _answer(sched, 0)
    _answer(sched, 1)
    assert sched.paused and plant.published == [0, 1]
    return sched


def test_the_controller_is_not_declared_silent_while_the_run_waits_for_the_recorder(clock):
    plant = FakePlant()
    sched = _held_back_at_sample_2(plant, clock)
    clock.now_s += 0.99 * LEAD_WAIT_S  # far past WAIT_S, since sample 1's publication
    assert sched.watchdog() == []
    assert plant.silenced == [] and sched.silent == set()
    assert plant.published == [0, 1]


def test_a_pacer_that_holds_the_run_lead_wait_s_is_given_up_until_it_speaks_again(clock):
    plant = FakePlant()
    sched = _held_back_at_sample_2(plant, clock, final_index=20)
    clock.now_s += 1.01 * LEAD_WAIT_S
    assert sched.watchdog() == [PACER]
    assert plant.silenced == [(2, [PACER])]
    assert plant.published == [0, 1, 2] and not sched.paused
    for k in range(2, 6):
        _answer(sched, k)
    assert plant.published == list(range(7))  # not waited for: 6 > 0 + lead
    sched.pace(5)  # it speaks again: waited for again
    _answer(sched, 6)
    assert plant.published == list(range(7))  # sample 7 > 5 + lead
    assert sched.paused
    sched.pace(6)
    assert plant.published == list(range(8))


def test_lead_must_not_be_negative():
    with pytest.raises(ValueError, match="lead must be >= 0 samples"):
        LockstepScheduler(("command",), final_index=1, wait_s=1.0, publish=print, step=print, lead=-1)


def test_a_pacer_that_is_gone_is_given_up_at_once(clock):
    """The recorder exited (a full disk, a crash): the run does not wait lead_wait_s for it."""
    plant = FakePlant()
    idle = _scheduler(plant, clock, streams=("command",), lead=1)
    idle.start()
    idle.pacer_gone()  # not waiting: nothing to give up
    assert plant.silenced == []
    plant = FakePlant()
    sched = _held_back_at_sample_2(plant, clock)
    assert sched.pauses == 1
    sched.pacer_gone()
    assert plant.silenced == [(2, [PACER])]
    assert plant.published == [0, 1, 2] and not sched.paused


def test_no_sample_steps_before_it_is_published(clock):
    """A command for the held-back sample (a controller ahead of the plant) waits for the sample's publication."""
    plant = FakePlant()
    sched = _held_back_at_sample_2(plant, clock)
    _answer(sched, 2)  # sample 2 is not published yet
    assert plant.stepped == [0, 1]
    sched.pace(1)
    assert plant.published == [0, 1, 2]  # published, then stepped with the command that came early
    assert plant.steps[-1] == (2, {"command": "c2"}, False)
    assert sched.paused  # sample 3 > 1 + lead
