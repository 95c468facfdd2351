"""Printed gain matrices of Tables 5-1..5-14 and D-1..D-14 against the Porter design."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from afti_fcs.core.cases import all_cases
from afti_fcs.core.errors import DesignError
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import FLIGHT_CONDITIONS, ModelKind
from afti_fcs.core.models import MEASUREMENT_MATRIX, design_plant
from afti_fcs.core.porter import design, first_markov_rank
from afti_fcs.core.runs import design_case

PRINTED = [c for c in all_cases() if c.K0_printed is not None]
SIGMA_FIXED = [c for c in PRINTED if c.sigma_printed is not None]

# Known misprints: (table, matrix, row, col), 1-based as printed.
MISPRINTS = {
    # Table 5-4: K0(1,2) printed -0.1359E-02, but K1 = 2*K0 with K1(1,2) = -0.2718E-01 implies -0.1359E-01.
    ("5-4", "K0", 1, 2),
    # Table 5-11: K1(1,5) printed 0.4935E-01, but K1 = 6*K0 with K0(1,5) = 0.8225E-04 implies 0.4935E-03.
    ("5-11", "K1", 1, 5),
    # Table 5-14: K1(6,3) printed 0.5838E+01, but K1 = 3*K0 with K0(6,3) = 0.1946 implies 0.5838.
    ("5-14", "K1", 6, 3),
}

# A misprint in the last printed digit, inside the 2% design tolerance but outside 4-digit rounding of
# K1 = alpha_bar K0: Table D-12 K1(3,6) printed 0.2342E+00, 4 x K0(3,6) = 4 x 0.5879E-01 = 0.2352E+00
# (noted in config/cases/0.6M.yaml). Only the transcription check below excepts it.
LAST_DIGIT_MISPRINTS = {("D-12", "K1", 3, 6)}


def _within(computed: float, printed: float, matrix_scale: float) -> bool:
    # 2% of the printed entry, but never below 2% of 1% of the matrix' largest entry (4-digit printing).
    return abs(computed - printed) <= 0.02 * max(abs(printed), 0.01 * matrix_scale)


def test_printed_tables_present():
    tables = sorted(c.table for c in PRINTED)
    expected = sorted([f"5-{i}" for i in range(1, 15)] + [f"D-{i}" for i in range(1, 15)])
    assert tables == expected


@pytest.mark.parametrize("case", PRINTED, ids=[f"{c.table}_{c.case_id}" for c in PRINTED])
@pytest.mark.parametrize("name", ["K0", "K1"])
def test_gains_match_printed(case, name):
    gains = design_case(case).gains
    computed = getattr(gains, name)
    printed = getattr(case, f"{name}_printed")
    scale = np.abs(printed).max()
    bad = []
    for i in range(6):
        for j in range(6):
            ok = _within(computed[i, j], printed[i, j], scale)
            excepted = (case.table, name, i + 1, j + 1) in MISPRINTS
            if excepted:
                # the exception list must not go stale: the misprint really is outside the tolerance ...
                assert not ok, f"Table {case.table} {name}({i + 1},{j + 1}) is no longer a misprint"
            elif not ok:
                bad.append((i + 1, j + 1, printed[i, j], computed[i, j]))
    assert not bad, f"Table {case.table} {name}: entries (row, col, printed, computed) off by > 2%: {bad}"


@pytest.mark.parametrize("key", sorted(MISPRINTS), ids=lambda k: f"{k[0]}_{k[1]}({k[2]},{k[3]})")
def test_misprints_follow_alpha_bar_relation(key):
    table, name, i, j = key
    case = next(c for c in PRINTED if c.table == table)
    ab = case.parameters.alpha_bar
    gains = design_case(case).gains
    # ... and the value implied by K1 = alpha_bar K0 (Eqs.) from the other printed matrix matches
    if name == "K0":
        implied = case.K1_printed[i - 1, j - 1] / ab
    else:
        implied = ab * case.K0_printed[i - 1, j - 1]
    computed = getattr(gains, name)[i - 1, j - 1]
    np.testing.assert_allclose(computed, implied, rtol=0.02)


@pytest.mark.parametrize("case", PRINTED, ids=[f"{c.table}_{c.case_id}" for c in PRINTED])
def test_printed_tables_satisfy_k1_alpha_bar_k0(case):
    # Transcription check of the printed matrices: K1 = alpha_bar K0 (Eqs.) entry by entry,
    # to the 4 printed digits (rounding: <= 5e-4 relative per entry, 1e-3 combined; 1.5e-3 allowed),
    # except the named misprints.
    ab = case.parameters.alpha_bar
    k0, k1 = case.K0_printed, case.K1_printed
    for i in range(6):
        for j in range(6):
            ok = np.isclose(k1[i, j], ab * k0[i, j], rtol=1.5e-3, atol=1e-12)
            misprint = any(m[0] == case.table and m[2:] == (i + 1, j + 1) for m in MISPRINTS | LAST_DIGIT_MISPRINTS)
            assert ok != misprint, f"Table {case.table} ({i + 1},{j + 1}): K0 {k0[i, j]}, K1 {k1[i, j]}, a={ab}"


@pytest.mark.parametrize("case", SIGMA_FIXED, ids=[f"{c.table}_{c.case_id}" for c in SIGMA_FIXED])
def test_sigma_correction(case):
    # Tables 5-7..5-14 print sigma_2 = 1.0 but used 0.1; Tables D-5/D-6 print sigma_1 = 2.0 but used 0.2.
    expected_col = 0 if case.table in ("D-5", "D-6") else 1
    diff = [j for j in range(6) if case.sigma_printed[j] != case.parameters.sigma[j]]
    assert diff == [expected_col]
    fc = load_flight_condition(case.flight_condition)
    model = design_plant(fc, case.kind, variant=case.variant).model
    printed = case.K0_printed
    scale = np.abs(printed).max()
    j = expected_col
    col = printed[:, j]
    nonzero = np.abs(col) > 0.0
    assert nonzero.any()

    def column_matches(params):
        k0 = design(model, params, MEASUREMENT_MATRIX).K0
        return all(_within(k0[i, j], col[i], scale) for i in range(6))

    assert column_matches(case.parameters)
    assert not column_matches(dataclasses.replace(case.parameters, sigma=case.sigma_printed))


@pytest.mark.parametrize("fc_name", FLIGHT_CONDITIONS)
@pytest.mark.parametrize("kind", list(ModelKind), ids=lambda k: k.value)
def test_design_plants_are_irregular(fc_name, kind):
    # Ch. III-4: CB has rank deficiency four (only A_np and A_yp see the actuators directly).
    model = design_plant(load_flight_condition(fc_name), kind).model
    assert first_markov_rank(model) == 2
    assert not design_case(
        next(c for c in all_cases() if c.flight_condition == fc_name and c.kind is kind)
    ).gains.regular


def test_zero_measurement_matrix_is_singular():
    case = PRINTED[0]
    model = design_plant(load_flight_condition(case.flight_condition), case.kind).model
    with pytest.raises(DesignError, match="singular"):
        design(model, case.parameters, np.zeros((6, 8)))


def test_irregular_plant_without_m_is_refused():
    case = PRINTED[0]
    model = design_plant(load_flight_condition(case.flight_condition), case.kind).model
    with pytest.raises(DesignError, match="irregular"):
        design(model, case.parameters, None)
