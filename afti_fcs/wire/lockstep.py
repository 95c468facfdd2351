"""The lockstep handshake: collect one message per stream for each sample index.

In lockstep mode a node acts on sample k only when every stream it needs has
delivered its message for k (keyed by the sample index taken from the stamp,
never by arrival order), so the run is the same however DDS schedules it.
:class:`SampleJoin` is that join; :class:`LockstepScheduler` is the plant's
side of the handshake built on it: publish sample k, step it once its inputs
are in, publish k + 1, and feed a peer that stopped answering with
:data:`HELD` so the run never stalls. :class:`LeadWindow` is the tick-driven
publishers' side: a stream known ahead of time (the reference, a function of
time; the failure status) is sent for samples ahead of the tick, so the join
already holds it when the measurement comes and the loop never waits for it.
Plain Python, no ROS: the nodes feed it, tests drive it directly.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable
from enum import Enum
from typing import Any


def sample_index(stamp_ns: int, period_ns: int) -> int:
    """Sample index k of a stamp t_k = k T (exact: both in integer ns)."""
    k, rest = divmod(int(stamp_ns), int(period_ns))
    if rest:
        # A stamp between samples is off the grid: round to nearest, the
        # sender stamps k*T exactly so this only absorbs float-built stamps.
        k += 1 if 2 * rest >= period_ns else 0
    return k


class SampleJoin:
    """Buffers per-stream messages by sample index and releases complete samples in order.

    Parameters
    ----------
    streams : iterable of str
        The names of the streams every sample needs.
    """

    def __init__(self, streams: Iterable[str]) -> None:
        self.streams = tuple(streams)
        self._pending: dict[int, dict[str, Any]] = {}
        self._rejected: set[int] = set()
        self.next_index = 0
        self.skipped = 0
        """Samples given up: a message of theirs was rejected and a later sample was whole."""

    def add(self, stream: str, k: int, value: Any) -> list[tuple[int, dict[str, Any]]]:
        """Record ``value`` for ``stream`` at sample ``k``; return the samples now complete, in order.

        Messages for samples already released are ignored (a transient_local
        re-delivery); the newest value wins for a repeated (stream, k).
        """
        if stream not in self.streams:
            raise KeyError(f"unknown lockstep stream '{stream}'; expected one of {', '.join(self.streams)}")
        if k < self.next_index:
            return []
        self._pending.setdefault(k, {})[stream] = value
        return self._release()

    def reject(self, k: int) -> list[tuple[int, dict[str, Any]]]:
        """A message for sample ``k`` was rejected (not added); return the samples now complete, in order.

        The sample stays open (a valid message for it may still come), but once
        it is the awaited one and a later sample is whole it is skipped
        (:attr:`skipped`), so one bad message cannot stall the join.
        """
        if k >= self.next_index:
            self._rejected.add(k)
        return self._release()

    def _whole(self, k: int) -> bool:
        return len(self._pending.get(k, ())) == len(self.streams)

    def _release(self) -> list[tuple[int, dict[str, Any]]]:
        ready = []
        while True:
            if self._whole(self.next_index):
                ready.append((self.next_index, self._pending.pop(self.next_index)))
            elif self.next_index in self._rejected and any(
                j > self.next_index and self._whole(j) for j in self._pending
            ):
                self._pending.pop(self.next_index, None)
                self.skipped += 1
            else:
                return ready
            self._rejected.discard(self.next_index)
            self.next_index += 1

    def waiting_for(self) -> list[str]:
        """The streams still missing for the next sample."""
        have = self._pending.get(self.next_index, {})
        return [s for s in self.streams if s not in have]


TICK_NAMES: tuple[str, ...] = ("last_sample", "tick_samples")
"""Entries of the lockstep tick (a JointState, in position): the index of the run's last sample (the plant's
final_index) and the samples from one tick to the next (lockstep_tick_samples)."""


def tick_position(last_index: int, tick_samples: int = 1) -> list[float]:
    """The tick's values (:data:`TICK_NAMES`): the run's last sample ``last_index``, a tick every ``tick_samples``."""
    return [float(last_index), float(tick_samples)]


def read_tick(msg: object) -> tuple[int | None, int]:
    """(the run's last sample index or None, samples to the next tick >= 1) that a tick message says.

    A JointState by :data:`TICK_NAMES`; or a recording's older std_msgs/Header
    tick, whose ``frame_id`` said ``last_sample=N;tick_samples=n`` (one tick per
    sample when it says no spacing).
    """
    names = list(getattr(msg, "name", ()))
    if names:
        values = dict(zip(names, getattr(msg, "position", ())))
        last, spacing = values.get(TICK_NAMES[0]), values.get(TICK_NAMES[1])
        last_index = int(last) if last is not None and math.isfinite(last) and last >= 0 else None
        tick_samples = int(spacing) if spacing is not None and math.isfinite(spacing) and spacing >= 1 else 1
        return last_index, tick_samples
    fields = dict(part.split("=", 1) for part in str(getattr(msg, "frame_id", "")).split(";") if "=" in part)

    def whole(key: str) -> int | None:
        try:
            return int(fields[key])
        except (KeyError, ValueError):
            return None

    spacing = whole(TICK_NAMES[1])  # the Header tick's frame_id used the same names
    return whole(TICK_NAMES[0]), spacing if spacing is not None and spacing >= 1 else 1


class LeadWindow:
    """Which samples a tick-driven publisher sends on tick k: those up to k + ``lead`` not sent yet.

    The first tick sends 0 ... lead (a publisher that joins late starts at the
    tick it first sees: samples before it have been waited for already), never
    past the run's last sample when the tick says which it is
    (:func:`read_tick`), and always the tick's own sample. The lead bounds
    how far a reader may fall behind the writer's history (1000 messages: as
    many samples for the reference, more for the failure status, sent in
    spans) on account of it.

    Parameters
    ----------
    lead : int
        Samples sent ahead of the tick (0: only the tick's own sample).
    """

    def __init__(self, lead: int) -> None:
        if lead < 0:
            raise ValueError(f"lead must be >= 0 samples, found {lead}")
        self.lead = int(lead)
        self.last = -1
        """The last sample sent (-1: none yet)."""

    @property
    def next_index(self) -> int:
        """The first sample not sent (not promised) yet."""
        return self.last + 1

    def on_tick(self, k: int, last_index: int | None = None, tick_samples: int = 1) -> range:
        """The samples to send now that tick ``k`` came, in order (empty for a repeated or old tick).

        ``last_index``: the run's last sample, if known; nothing after it is sent.
        ``tick_samples``: samples until the next tick; the window reaches at
        least to the sample before it, whatever the lead, or the loop would wait
        for a sample no tick asks for.
        """
        first = max(self.last + 1, k)
        ahead = max(self.lead, tick_samples - 1)
        end = k + ahead if last_index is None else max(k, min(k + ahead, last_index))
        if end < first:
            return range(0)
        self.last = end
        return range(first, end + 1)


def runs(samples: range, value_of: Callable[[int], Any], longest: int) -> list[tuple[int, int, Any]]:
    """(first sample, how many, the value) of each run of ``samples`` with equal values, at most ``longest`` long.

    How a publisher sends a stream in spans (the failure status): one message per run instead of per sample.
    """
    found: list[list] = []  # [first sample, how many, value]
    for j in samples:
        value = value_of(j)
        if found and found[-1][2] == value and found[-1][1] < longest:
            found[-1][1] += 1
        else:
            found.append([j, 1, value])
    return [(first, n, value) for first, n, value in found]


class SpanGaps:
    """The samples a stream sent in spans left without a message, found when the next span comes.

    The spans of one publisher come in order and without gaps (reliable), so a
    span that starts after the sample expected next means one was lost or
    rejected: the reader fills the gap with its fallback instead of waiting for
    a message that will not come. A rejected message counts for its own
    sample only (its span is not known).
    """

    def __init__(self) -> None:
        self.next_index = 0
        """The first sample no span has covered yet."""

    def before(self, k: int, samples: int = 1) -> range:
        """The samples left without a message before a span of ``samples`` from ``k``; from now, expect k + samples."""
        gap = range(self.next_index, k)
        self.next_index = max(self.next_index, k + samples)
        return gap


class Held(Enum):
    """Type of :data:`HELD`."""

    HELD = "held"


HELD = Held.HELD
"""Join value standing for "no (valid) message came: use what is held"."""

PACER = "recorder"
"""What :class:`LockstepScheduler` calls its pacer when it says the run waits for it or gave up on it."""

Released = list[tuple[int, dict[str, Any]]]
"""Samples a join released, in order: (sample index k, {stream: value})."""


class LockstepScheduler:
    """The plant's side of the lockstep handshake: which sample is next, when to step it, when the run ends.

    One loop drives the run: publish sample k, then step every sample the join
    releases and publish the next one, until a sample waits for a peer. A peer
    that has not answered the sample now published within ``wait_s`` of wall
    time is declared silent (:meth:`watchdog`) and from then on fed
    :data:`HELD` for every sample as soon as it is published, so a run without
    a controller goes on inside that loop (never recursing sample by sample);
    any message from the peer (:meth:`feed`) un-silences it. The run ends
    after sample ``final_index`` is stepped.

    A pacer (the recorder: ``lead`` > 0) says which sample it has taken last
    (:meth:`pace`); once it has spoken, sample k is published only when k is
    at most ``lead`` samples past that, so a consumer held off the CPU falls
    behind by no more than ``lead`` samples (less than its history holds)
    instead of losing what overflows it. A pacer that lets the run wait
    ``lead_wait_s``, or is gone (:meth:`pacer_gone`), is declared silent
    (:data:`PACER`, to ``on_silent``) and no longer waited for, until it
    speaks again. What comes while a sample is held back waits for its
    publication: no sample steps before it is published.

    Parameters
    ----------
    streams : iterable of str
        The peers' streams every sample needs (e.g. ``command``, ``failure_status``).
    final_index : int
        Index of the last sample, duration / T: samples 0 ... final_index are
        stepped (final_index + 1 in all).
    wait_s : float
        Wall time (s) to wait for a peer's answer to the published sample
        before declaring it silent (the plant's ``lockstep_wait_s``).
    publish : callable (k) -> None
        Publish sample k (its /clock, measurement and tick).
    step : callable (k, inputs, last) -> bool
        Apply sample k's inputs ({stream: value or HELD}) and, unless ``last``
        (k == final_index), advance to k + 1; return False to stop the run.
    on_silent : callable (k, streams) -> None, optional
        Told which streams are declared silent at sample k, before they are fed HELD.
    monotonic : callable () -> float, optional
        The wall clock (s); ``time.monotonic`` unless a test controls time.
    lead : int, optional
        Samples the run may be ahead of its pacer (0: no pacer).
    lead_wait_s : float, optional
        Wall time (s) the run waits for its pacer before declaring it silent.
    """

    def __init__(
        self,
        streams: Iterable[str],
        *,
        final_index: int,
        wait_s: float,
        publish: Callable[[int], None],
        step: Callable[[int, dict[str, Any], bool], bool],
        on_silent: Callable[[int, list[str]], None] | None = None,
        monotonic: Callable[[], float] = time.monotonic,
        lead: int = 0,
        lead_wait_s: float = 30.0,
    ) -> None:
        if final_index < 0:
            raise ValueError(f"final_index must be >= 0, found {final_index}")
        if lead < 0:
            raise ValueError(f"lead must be >= 0 samples, found {lead}")
        self.join = SampleJoin(streams)
        self.final_index = int(final_index)
        self.wait_s = float(wait_s)
        self._publish_cb = publish
        self._step_cb = step
        self._on_silent = on_silent
        self._monotonic = monotonic
        self.k = 0
        """The sample published last, whose inputs are awaited (the next to step)."""
        self.silent: set[str] = set()
        """Streams declared silent: fed HELD at every sample until they send again."""
        self.started = False
        self.done = False
        """True once the final sample was stepped or a step stopped the run."""
        self._published_at = monotonic()
        self.lead = int(lead)
        self.lead_wait_s = float(lead_wait_s)
        self.paced_to: int | None = None
        """The sample the pacer said it has taken last (None: it has not spoken)."""
        self.pacer_silent = False
        self.pauses = 0
        """Times the run waited for its pacer."""
        self._paused_at: float | None = None  # when the run began to wait for its pacer
        self._early: list[tuple[str, int, Any]] = []  # what came while sample k was held back unpublished

    @property
    def streams(self) -> tuple[str, ...]:
        """The streams every sample needs."""
        return self.join.streams

    def start(self) -> None:
        """Begin the run: publish sample 0 and step whatever is already complete."""
        if self.started:
            return
        self.started = True
        self._run(self._publish())

    def feed(self, stream: str, k: int, value: Any) -> None:
        """A message of ``stream`` for sample ``k`` came (``value`` HELD for a rejected one).

        The stream is no longer silent. Before :meth:`start` and after the end
        of the run the value itself is dropped; a sample already stepped is
        ignored (a transient_local re-delivery).
        """
        self.silent.discard(stream)
        if self._paused_at is not None:
            self._early.append((stream, k, value))  # no sample steps before it is published: kept for then
        elif self.started and not self.done:
            self._run(self.join.add(stream, k, value))

    def pace(self, k: int) -> None:
        """The pacer has taken sample ``k`` (and those before it): publish on if the run waited for it."""
        self.paced_to = k if self.paced_to is None else max(self.paced_to, int(k))
        self.pacer_silent = False
        if self._paused_at is not None and not self._waits_for_pacer():
            self._resume()

    def pacer_gone(self) -> None:
        """The pacer is gone (its process exited): if the run waits for it, declare it silent now."""
        if self._paused_at is not None:
            self._give_up_pacer()

    def _give_up_pacer(self) -> None:
        if self._on_silent is not None:
            self._on_silent(self.k, [PACER])
        self.pacer_silent = True
        self._resume()

    def _resume(self) -> None:
        """Publish the sample held back for the pacer, hand the join what came meanwhile, and run on."""
        self._paused_at = None
        early, self._early = self._early, []
        released = self._publish()
        for stream, k, value in early:
            released += self.join.add(stream, k, value)
        self._run(released)

    @property
    def paused(self) -> bool:
        """The run waits for its pacer to take more (sample k is not published yet)."""
        return self._paused_at is not None

    def _waits_for_pacer(self) -> bool:
        """Sample k would be more than ``lead`` past what a pacer that has spoken has taken."""
        return (
            self.lead > 0 and self.paced_to is not None and not self.pacer_silent and self.k > self.paced_to + self.lead
        )

    def watchdog(self) -> list[str]:
        """Declare silent the streams that have not answered sample k within ``wait_s``; return them.

        Call it periodically (the plant: every 50 ms of wall time). The wait
        counts from the publication of the sample now awaited, or, for
        ``lead_wait_s``, from when the run began to wait for its pacer (then
        :data:`PACER` is declared).
        """
        if not self.started or self.done:
            return []
        if self._paused_at is not None:
            if self._monotonic() - self._paused_at < self.lead_wait_s:
                return []
            self._give_up_pacer()
            return [PACER]
        if self._monotonic() - self._published_at < self.wait_s:
            return []
        missing = self.join.waiting_for()
        if not missing:
            return []
        if self._on_silent is not None:
            self._on_silent(self.k, list(missing))
        self.silent.update(missing)
        released: Released = []
        for stream in missing:
            released += self.join.add(stream, self.k, HELD)
        self._run(released)
        return missing

    def waiting_for(self) -> list[str]:
        """The streams still missing for the awaited sample (:data:`PACER` while the run waits for it)."""
        return [PACER] if self.paused else self.join.waiting_for()

    def _publish(self) -> Released:
        """Publish sample k; feed the silent streams HELD for it; return the samples now complete."""
        self._publish_cb(self.k)
        self._published_at = self._monotonic()
        released: Released = []
        for stream in sorted(self.silent):  # a peer already declared silent is not waited for again
            released += self.join.add(stream, self.k, HELD)
        return released

    def _run(self, released: Released) -> None:
        """Step the released samples and publish the next, until a sample waits for a peer."""
        while released and not self.done:
            for k, inputs in released:
                last = k >= self.final_index
                go_on = self._step_cb(k, inputs, last)
                if not last:
                    self.k = k + 1  # the state is at k + 1 now
                if last or not go_on:
                    self.done = True
                    return
            if self._waits_for_pacer():
                self._paused_at = self._monotonic()
                self.pauses += 1
                return
            released = self._publish()
