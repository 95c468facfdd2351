"""Sweep results compared row by row (batch, cluster and one-by-one runs)."""

from __future__ import annotations

import math
from collections.abc import Mapping

ROW_TOL = 1e-9
"""Batch, cluster and one-by-one runs agree to this (issue 12: "identical (within 1e-9)")."""


def assert_rows_equal(actual: Mapping[str, object], expected: Mapping[str, object], where: str = "") -> None:
    """Same columns; numbers within :data:`ROW_TOL` (NaN equals NaN), everything else equal."""
    assert set(actual) == set(expected), f"{where}: columns differ: {set(actual) ^ set(expected)}"
    for key, want in expected.items():
        got = actual[key]
        if isinstance(want, float) and isinstance(got, float):
            same = (math.isnan(want) and math.isnan(got)) or abs(got - want) <= ROW_TOL * max(1.0, abs(want))
            assert same, f"{where}: {key} = {got!r}, expected {want!r}"
        else:
            assert got == want, f"{where}: {key} = {got!r}, expected {want!r}"
