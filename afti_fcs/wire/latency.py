"""A whole run's latency percentiles in fixed memory and constant time per sample.

The plant's /diagnostics says the command round trip of its last 2000 commands
(40 s at 50 Hz), a live figure. A run's figure must cover every command: a
600 s run has 30,000, and sorting them at 1 Hz in the loop's process would
cost milliseconds as the run grows. :class:`LatencyHistogram` counts each in
a bin of ``bin_s`` (10 us: a hundredth of the round trip's 1 ms goal), so a
percentile is one cumulative sum over the bins, exact to a bin.
Plain Python and numpy, no ROS: the plant feeds it, tests drive it directly.
"""

from __future__ import annotations

import math

import numpy as np


class LatencyHistogram:
    """Counts of latencies (s) in bins of ``bin_s`` up to ``max_s``; above it, counted and the largest kept.

    Parameters
    ----------
    bin_s : float
        Bin width (s).
    max_s : float
        Upper edge of the last bin (s).
    """

    def __init__(self, bin_s: float = 1e-5, max_s: float = 0.1) -> None:
        if not (bin_s > 0.0 and max_s > bin_s):
            raise ValueError(f"need 0 < bin_s < max_s, found bin_s {bin_s!r}, max_s {max_s!r}")
        self.bin_s = float(bin_s)
        self.counts = np.zeros(int(math.ceil(max_s / bin_s)), dtype=np.int64)
        self.count = 0
        self.above = 0  # latencies beyond the last bin
        self.max_s = -math.inf

    def add(self, latency_s: float) -> None:
        """Count one latency (s); a negative one (clock offsets) counts in the first bin."""
        self.count += 1
        self.max_s = max(self.max_s, latency_s)
        i = int(latency_s / self.bin_s) if latency_s > 0.0 else 0
        if i < len(self.counts):
            self.counts[i] += 1
        else:
            self.above += 1

    def percentile(self, q: float) -> float:
        """The ``q``-th percentile (0-100, s), exact to a bin, NaN before the first latency.

        The upper edge of its bin, but never above the largest seen; beyond the bins, the largest seen.
        """
        if self.count == 0:
            return math.nan
        rank = max(1, math.ceil(q / 100.0 * self.count))  # the rank-th smallest (nearest-rank percentile)
        cumulative = np.cumsum(self.counts)
        if rank > cumulative[-1]:
            return self.max_s
        return min((int(np.searchsorted(cumulative, rank)) + 1) * self.bin_s, self.max_s)
