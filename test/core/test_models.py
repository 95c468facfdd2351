"""The design plants of Eqs. 2-40/2-41 built by hand from the primed derivatives (Appendix B)."""

from __future__ import annotations

import numpy as np
import pytest

from afti_fcs.core.cases import load_case
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import FLIGHT_CONDITIONS, ModelKind, OutputVariant
from afti_fcs.core.models import design_plant, mixing_matrix, physical_control_matrix
from afti_fcs.core.porter import transmission_zeros
from afti_fcs.core.runs import design_case

# State order of Eqs. 2-40/2-41: theta, u, alpha, q, phi, beta, p, r, then the six actuator states.
TH, U, AL, Q, PHI, BE, P, R = range(8)


def _aircraft_a(d: dict, *, roll: bool = False) -> np.ndarray:
    """Eq. 2-2 / Eqs. 3-1, 3-2 with the primed derivatives (Tables C-3/7/11/15)."""
    a = np.zeros((8, 8))
    a[TH, Q] = 1.0
    a[U, [TH, U, AL, Q]] = [d["X_theta"], d["X_u"], d["X_alpha"], d["X_q"]]
    a[AL, [TH, U, AL, Q]] = [d["Z_theta"], d["Z_u"], d["Z_alpha"], d["Z_q"]]
    a[Q, [TH, U, AL, Q]] = [d["M_theta"], d["M_u"], d["M_alpha"], d["M_q"]]
    a[PHI, P] = 1.0
    a[BE, [PHI, BE, P, R]] = [0.0 if roll else d["Y_phi"], d["Y_beta"], d["Y_p"], d["Y_r"]]
    a[P, [BE, P, R]] = [d["L_beta"], d["L_p"], d["L_r"]]
    a[R, [BE, P, R]] = [d["N_beta"], d["N_p"], d["N_r"]]
    return a


def _column(x=0.0, z=0.0, m=0.0, y=0.0, ll=0.0, n=0.0) -> np.ndarray:
    col = np.zeros(8)
    col[[U, AL, Q, BE, P, R]] = [x, z, m, y, ll, n]
    return col


def _failed_b1(d: dict) -> np.ndarray:
    """Eq. 2-41 input columns (de_l, df_r, df_l, dr, dc, dT) from B-39..B-56."""
    return np.column_stack(
        [
            # left elevator: half the symmetric tail, -0.125 (= -0.5 x 0.25) of the differential tail
            _column(0.5 * d["X_de"], 0.5 * d["Z_de"], 0.5 * d["M_de"],
                    -0.125 * d["Y_dDT"], -0.125 * d["L_dDT"], -0.125 * d["N_dDT"]),
            # right flaperon: half the flap, +0.5 the differential flaperon
            _column(0.5 * d["X_df"], 0.5 * d["Z_df"], 0.5 * d["M_df"],
                    0.5 * d["Y_dDF"], 0.5 * d["L_dDF"], 0.5 * d["N_dDF"]),
            # left flaperon: mirror image
            _column(0.5 * d["X_df"], 0.5 * d["Z_df"], 0.5 * d["M_df"],
                    -0.5 * d["Y_dDF"], -0.5 * d["L_dDF"], -0.5 * d["N_dDF"]),
            _column(y=d["Y_dr"], ll=d["L_dr"], n=d["N_dr"]),
            _column(m=d["M_dc"], y=d["Y_dc"], ll=d["L_dc"], n=d["N_dc"]),
            _column(x=d["X_dT"]),
        ]
    )  # fmt: skip


def _healthy_b1(d: dict) -> np.ndarray:
    """Eq. 2-40 input columns (de_t, df_t, da, dr, dc, dT); da per Eq. B-30/2-3: dDF + 0.25 dDT."""
    return np.column_stack(
        [
            _column(d["X_de"], d["Z_de"], d["M_de"]),
            _column(d["X_df"], d["Z_df"], d["M_df"]),
            _column(y=d["Y_dDF"] + 0.25 * d["Y_dDT"], ll=d["L_dDF"] + 0.25 * d["L_dDT"],
                    n=d["N_dDF"] + 0.25 * d["N_dDT"]),
            _column(y=d["Y_dr"], ll=d["L_dr"], n=d["N_dr"]),
            _column(m=d["M_dc"], y=d["Y_dc"], ll=d["L_dc"], n=d["N_dc"]),
            _column(x=d["X_dT"]),
        ]
    )  # fmt: skip


def _expected_plant(d: dict, b1: np.ndarray, *, roll: bool = False) -> tuple[np.ndarray, np.ndarray]:
    # Eq. 2-39 split: 20/(s+20) surface actuators, 1/(s+1) thrust lag (Ch. II-2) in the design plant.
    poles = np.array([20.0] * 5 + [1.0])
    a = np.zeros((14, 14))
    a[:8, :8] = _aircraft_a(d, roll=roll)
    a[:8, 8:] = b1
    a[8:, 8:] = np.diag(-poles)
    b = np.zeros((14, 6))
    b[8:, :] = np.diag(poles)
    return a, b


@pytest.mark.parametrize("fc_name", FLIGHT_CONDITIONS)
def test_failed_plant_is_eq_2_41(fc_name):
    fc = load_flight_condition(fc_name)
    model = design_plant(fc, ModelKind.FAILED).model
    a, b = _expected_plant(dict(fc.primed), _failed_b1(dict(fc.primed)))
    np.testing.assert_allclose(model.A, a, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(model.B, b, rtol=1e-12, atol=0.0)


@pytest.mark.parametrize("fc_name", FLIGHT_CONDITIONS)
def test_healthy_plant_is_eq_2_40(fc_name):
    fc = load_flight_condition(fc_name)
    model = design_plant(fc, ModelKind.HEALTHY).model
    a, b = _expected_plant(dict(fc.primed), _healthy_b1(dict(fc.primed)))
    np.testing.assert_allclose(model.A, a, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(model.B, b, rtol=1e-12, atol=0.0)


@pytest.mark.parametrize("fc_name", FLIGHT_CONDITIONS)
def test_healthy_mixing_of_physical_surfaces(fc_name):
    # The aircraft-input block of the healthy design plant (A[:8, 8:], the B of Eq. 2-40) is the
    # physical control matrix through the pseudo-control mixing.
    fc = load_flight_condition(fc_name)
    model = design_plant(fc, ModelKind.HEALTHY).model
    expected = physical_control_matrix(fc) @ mixing_matrix(ModelKind.HEALTHY)
    np.testing.assert_allclose(model.A[:8, 8:], expected, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("fc_name", FLIGHT_CONDITIONS)
@pytest.mark.parametrize("kind", list(ModelKind), ids=lambda k: k.value)
def test_transmission_zeros_at_origin(fc_name, kind):
    # Ch. III-2: four transmission zeros at the origin (theta, phi, steady alpha and beta offsets).
    model = design_plant(load_flight_condition(fc_name), kind).model
    zeros = transmission_zeros(model.A, model.B, model.C)
    assert zeros.size == 4
    assert np.all(np.abs(zeros) < 1e-6)


@pytest.mark.parametrize("fc_name", FLIGHT_CONDITIONS)
@pytest.mark.parametrize("kind", list(ModelKind), ids=lambda k: k.value)
def test_measurement_matrix_adds_zeros_near_minus_reciprocals(fc_name, kind):
    # Ch. III-4: M (Eq. 3-3) adds zeros "approximately minus the reciprocal of the matrix elements":
    # 1/0.1 -> two near -10, 1/0.25 -> two near -4; the four at the origin stay.
    design = design_case(load_case(fc_name, "g_command", kind))
    model = design.plant.model
    zeros = transmission_zeros(model.A, model.B, design.gains.F)
    assert zeros.size == 8
    origin = zeros[np.abs(zeros) < 1e-6]
    rest = np.sort(zeros[np.abs(zeros) >= 1e-6].real)
    assert origin.size == 4
    assert rest.size == 4
    np.testing.assert_allclose(rest, [-10.0, -10.0, -4.0, -4.0], rtol=0.15)
    assert np.all(np.abs(zeros[np.abs(zeros) >= 1e-6].imag) < 0.15 * np.abs(rest).min())


def test_output_rows_match_multi_file_c16():
    # Table C-16 (MULTI file, 0.3M healthy) C row 2, A_np: printed theta, alpha, q, de_t, dc entries.
    # A_n,alpha = 6.91315 and A_n,q = -0.3663 need U = V_T; A_n,theta = -0.000014 = l_x M'_theta / g
    # shows Z'_theta is left out (with it, -U Z'_theta / g would be ~ +0.14).
    fc = load_flight_condition("0.3M")
    c = design_plant(fc, ModelKind.HEALTHY).model.C
    np.testing.assert_allclose(c[1, [2, 3, 8, 12]], [6.91315, -0.3663, -1.06302, -0.0709], rtol=1e-3)
    np.testing.assert_allclose(c[1, 0], -0.000014, atol=1e-6)


@pytest.mark.parametrize("fc_name", FLIGHT_CONDITIONS)
def test_roll_variant(fc_name):
    fc = load_flight_condition(fc_name)
    standard = design_plant(fc, ModelKind.HEALTHY).model
    roll = design_plant(fc, ModelKind.HEALTHY, variant=OutputVariant.ROLL).model
    assert standard.A[BE, PHI] == pytest.approx(fc.primed["Y_phi"], rel=1e-12)
    assert standard.A[BE, PHI] != 0.0
    assert roll.A[BE, PHI] == 0.0  # Ch. IV-2: Y'_phi = 0 for the roll about the velocity vector
    # Eq. 4-12: sixth output r - alpha_T p
    expected = np.zeros(14)
    expected[R] = 1.0
    expected[P] = -fc.alpha_t_rad
    np.testing.assert_allclose(roll.C[5], expected, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(roll.C[:5], standard.C[:5], rtol=1e-12, atol=0.0)


@pytest.mark.parametrize(
    ("fc_name", "x_dt"),
    # Table 2-1: X'_dT, ft/s^2 per unit thrust command
    [("0.9M", 19.254), ("0.6M", 10.555), ("1.6M", 7.230), ("0.3M", 22.291)],
)
def test_thrust_derivative_table_2_1(fc_name, x_dt):
    fc = load_flight_condition(fc_name)
    computed = (fc.max_thrust_lbf - fc.trim_thrust_lbf) / fc.common.m_slug
    np.testing.assert_allclose(computed, x_dt, rtol=1e-3)
    # and the design plant's thrust column uses it
    a = design_plant(fc, ModelKind.FAILED).model.A
    np.testing.assert_allclose(a[U, 13], x_dt, rtol=1e-3)
