"""Appendix B recomputation of the primed derivatives against Tables C-3/C-7/C-11/C-15."""

from __future__ import annotations

import pytest

from afti_fcs.core.derivatives import derivative_differences
from afti_fcs.core.flight_conditions import PRIMED_KEYS, load_flight_condition
from afti_fcs.core.indices import FLIGHT_CONDITIONS

# Entries whose stability-axis coefficient transcription is suspect (comments in config/aircraft/*.yaml).
SUSPECT = {
    # Table C-2: Cn_dr duplicates Cn_r; Cl_dDT/Cn_dDT and Cl_dc/Cn_dc look swapped.
    "0.9M": {"N_dr", "L_dr", "L_dc", "N_dc", "N_dDT", "L_dDT"},
    "0.6M": set(),
    # Table C-11 prints Z'_u = -0.000002, one significant digit.
    "1.6M": {"Z_u"},
    # Table C-14: Cm_dc looks like a per-rad value labelled 1/deg; CL_df and CD_df look duplicated.
    "0.3M": {"M_dc", "Z_df", "X_df"},
}


def _agrees(d) -> bool:
    # 2% relative, or 1e-5 absolute for tiny entries (printed with 6 decimals)
    return d.relative <= 0.02 or abs(d.computed - d.printed) <= 1e-5


@pytest.mark.parametrize("fc_name", FLIGHT_CONDITIONS)
def test_primed_derivatives_reproduced(fc_name):
    diffs = derivative_differences(load_flight_condition(fc_name))
    assert sorted(d.key for d in diffs) == sorted(PRIMED_KEYS)
    bad = [(d.key, d.printed, d.computed) for d in diffs if d.key not in SUSPECT[fc_name] and not _agrees(d)]
    assert not bad, f"{fc_name}: (key, printed, computed) not reproduced by Appendix B: {bad}"


@pytest.mark.parametrize(
    ("fc_name", "key"), [(fc, k) for fc, keys in SUSPECT.items() for k in sorted(keys)], ids=lambda v: str(v)
)
def test_suspect_entries_really_differ(fc_name, key):
    # The exception list must not go stale: each suspect entry is more than 2% off.
    d = next(d for d in derivative_differences(load_flight_condition(fc_name)) if d.key == key)
    assert d.relative > 0.02, f"{fc_name} {key} now agrees (printed {d.printed}, computed {d.computed})"


def test_one_digit_z_u_rounds_to_printed():
    # Table C-11 Z'_u = -0.000002: the recomputed value rounds to it at the printed precision.
    d = next(d for d in derivative_differences(load_flight_condition("1.6M")) if d.key == "Z_u")
    assert round(d.computed, 6) == pytest.approx(-0.000002, abs=1e-12)
