"""MULTI data files (Tables C-13, C-16, C-17) against the design plants."""

from __future__ import annotations

import math

import numpy as np

from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.multi_files import multi_file_differences

# The reviewed differences: (table, matrix, row, col), 1-based.
REVIEWED = {
    ("C-13", "A", 7, 8),  # L'_r printed .0160287 for 0.160287
    ("C-13", "C", 4, 7),  # A_yp,p: small difference of large numbers
    ("C-16", "A", 2, 1),  # X'_theta -32.8627 for -31.8627
    ("C-16", "C", 2, 10),  # A_n,df 1.4553 for 1.14554
    ("C-16", "C", 4, 7),
    ("C-17", "A", 2, 1),
    ("C-17", "C", 4, 7),
}


def test_differences_are_exactly_the_reviewed_set():
    diffs = multi_file_differences()
    found = [(d.table, d.matrix, d.row, d.col) for d in diffs]
    assert len(found) == len(set(found))
    assert set(found) == REVIEWED
    assert all(d.trusted != "unexplained" for d in diffs)


def test_c16_x_theta_slip():
    d = next(d for d in multi_file_differences() if (d.table, d.matrix, d.row, d.col) == ("C-16", "A", 2, 1))
    np.testing.assert_allclose(d.file_value, -32.8627, rtol=0, atol=1e-9)  # as printed in Table C-16
    # Eq. B-1: X'_theta = -g cos(theta_T), level flight theta_T = alpha_T
    fc = load_flight_condition("0.3M")
    np.testing.assert_allclose(d.model_value, -32.2 * math.cos(fc.alpha_t_rad), rtol=2e-5)
    np.testing.assert_allclose(d.file_value - d.model_value, -1.0, atol=1e-3)  # a one-digit slip
