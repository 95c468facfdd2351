"""Real time: commands waiting for their instant at the surfaces, and the ones that came too late.

With a computation delay d > 0 the command answering the measurement stamped
s acts on the surfaces at run time s + d, by its stamp, not its arrival (the
frame-synchronous flight computer: d = T). A command that arrives before its
instant waits here until the plant's state is integrated up to it; one that
arrives after it is an overrun: it never acts, the previous command stays, and
the overrun is counted. Lockstep and the batch simulator need none of this:
there every command is on time by construction
(:class:`~afti_fcs.core.simulation.CommandDelayLine`).
Plain Python + numpy, no ROS: the plant feeds it, tests drive it directly.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np

ON_TIME_TOLERANCE_S = 1e-9
"""Run times are float sums of ns stamps: a command this close to its instant is on time."""


@dataclass(frozen=True)
class Overrun:
    """A command that arrived after its instant at the surfaces (run times, s)."""

    sample_time_s: float
    """Run time of the measurement it answers (its stamp)."""
    due_s: float
    """When it should have acted: sample time + computation delay."""
    arrival_s: float
    """When it arrived."""

    @property
    def lateness_s(self) -> float:
        """How late it came (s): arrival - due."""
        return self.arrival_s - self.due_s


class CommandSchedule:
    """Commands on time for their instant (sample time + ``delay_s``), in the order they act.

    Parameters
    ----------
    delay_s : float
        The computation delay d > 0 (s).

    Attributes
    ----------
    overruns : int
        Commands that arrived after their instant (dropped).
    max_lateness_s : float
        The largest lateness of an overrun so far (s; 0 before the first).
    """

    def __init__(self, delay_s: float) -> None:
        if not (np.isfinite(delay_s) and delay_s > 0.0):
            raise ValueError(f"a command schedule needs a computation delay > 0 s, found {delay_s!r}")
        self.delay_s = float(delay_s)
        self.overruns = 0
        self.max_lateness_s = 0.0
        self._pending: list[tuple[float, int, np.ndarray]] = []
        self._offered = 0  # tie-break: of two commands due at once the later offered acts last

    def offer(self, sample_time_s: float, command: np.ndarray, arrival_s: float) -> Overrun | None:
        """A command answering the sample at ``sample_time_s`` arrived at ``arrival_s`` (run times, s).

        On time: it is scheduled for ``sample_time_s + delay_s`` and None is
        returned. Late: it is dropped, counted, and the :class:`Overrun` returned.
        """
        due = sample_time_s + self.delay_s
        if arrival_s > due + ON_TIME_TOLERANCE_S:
            overrun = Overrun(sample_time_s, due, arrival_s)
            self.overruns += 1
            self.max_lateness_s = max(self.max_lateness_s, overrun.lateness_s)
            return overrun
        self._offered += 1
        bisect.insort(self._pending, (due, self._offered, np.asarray(command, dtype=float)), key=lambda e: e[:2])
        return None

    def due_by(self, t_s: float) -> list[tuple[float, np.ndarray]]:
        """Remove and return the commands due at or before run time ``t_s``: (due, command), in order."""
        n = 0
        while n < len(self._pending) and self._pending[n][0] <= t_s + ON_TIME_TOLERANCE_S:
            n += 1
        due, self._pending = self._pending[:n], self._pending[n:]
        return [(t, command) for t, _, command in due]

    def pending(self) -> list[tuple[float, np.ndarray]]:
        """The commands waiting for their instant, (due, command) in the order they act; nothing is removed."""
        return [(t, command) for t, _, command in self._pending]

    def __len__(self) -> int:
        """How many commands wait for their instant."""
        return len(self._pending)
