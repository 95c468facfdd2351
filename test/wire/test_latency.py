"""LatencyHistogram: a whole run's percentiles, exact to a bin, in fixed memory."""

from __future__ import annotations

import math

import numpy as np
import pytest

from afti_fcs.wire.latency import LatencyHistogram


def test_percentiles_match_the_sorted_values_to_a_bin():
    rng = np.random.default_rng(7)
    # A round trip's shape: about 1 ms, a tail to a few ms (log-normal), 30,000 samples as in a 600 s run.
    values = rng.lognormal(mean=np.log(1e-3), sigma=0.3, size=30_000)
    histogram = LatencyHistogram()
    for v in values:
        histogram.add(float(v))
    assert histogram.count == 30_000
    for q in (50.0, 99.0, 99.9):
        exact = float(np.percentile(values, q, method="inverted_cdf"))  # nearest rank
        assert exact <= histogram.percentile(q) <= exact + histogram.bin_s
    assert histogram.max_s == values.max()
    assert histogram.percentile(100.0) == values.max()  # a bin's upper edge, but never above the largest


def test_a_percentile_is_never_above_the_largest_latency():
    histogram = LatencyHistogram()
    for v in (0.0010, 0.0035070):  # the largest sits low in its 10 us bin
        histogram.add(v)
    assert histogram.percentile(99.0) == 0.0035070


def test_beyond_the_last_bin_the_largest_seen_and_before_any_nan():
    histogram = LatencyHistogram(bin_s=1e-3, max_s=0.01)
    assert math.isnan(histogram.percentile(50.0))
    for v in (0.0005, 0.0015, 0.5, -1e-6):  # a negative one (clock offset) goes in the first bin
        histogram.add(v)
    assert histogram.above == 1
    assert histogram.percentile(50.0) == pytest.approx(0.001)  # 2nd of 4: the first bin's upper edge
    assert histogram.percentile(75.0) == pytest.approx(0.002)
    assert histogram.percentile(100.0) == 0.5


def test_a_bad_bin_is_refused():
    with pytest.raises(ValueError, match="bin_s"):
        LatencyHistogram(bin_s=0.0)
