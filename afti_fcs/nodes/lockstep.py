"""The lockstep handshake: collect one message per stream for each sample index.

In lockstep mode a node acts on sample k only when every stream it needs has
delivered its message for k (keyed by the sample index taken from the stamp,
never by arrival order), so the run is the same however DDS schedules it.
Plain Python, no ROS: the nodes feed it, tests drive it directly.
"""

from __future__ import annotations

from collections.abc import Iterable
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
        self.next_index = 0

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
        ready = []
        while len(self._pending.get(self.next_index, {})) == len(self.streams):
            ready.append((self.next_index, self._pending.pop(self.next_index)))
            self.next_index += 1
        return ready

    def waiting_for(self) -> list[str]:
        """The streams still missing for the next sample."""
        have = self._pending.get(self.next_index, {})
        return [s for s in self.streams if s not in have]
