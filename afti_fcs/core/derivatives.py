"""Primed body-axis derivatives from the stability-axis coefficients (Appendix B).

Eqs. B-57..B-82 convert the coefficients of Tables C-2/6/10/14 to the body
axis; Eqs. B-1..B-38 dimensionalise them. U is the trim velocity V_T and the
trim pitch angle equals alpha_T (level flight). The thesis' note after B-82
says C_Lu, C_Du, C_mu carry 1/(ft/s) and should have been multiplied by V_T
first; ``units_fix=True`` applies that correction, the default reproduces the
printed tables (which were computed without it).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from afti_fcs.core.flight_conditions import PRIMED_KEYS, FlightCondition


@dataclass(frozen=True)
class DerivativeDifference:
    """A recomputed primed derivative against the printed one."""

    key: str
    printed: float
    computed: float

    @property
    def relative(self) -> float:
        """|computed - printed| / |printed| (absolute when printed is 0)."""
        scale = abs(self.printed) if self.printed != 0.0 else 1.0
        return abs(self.computed - self.printed) / scale


def body_axis_coefficients(c: Mapping[str, float], alpha_t: float, *, u_scale: float = 1.0) -> dict[str, float]:
    """Eqs. B-57..B-82; ``u_scale`` multiplies C_Lu, C_Du, C_mu (V_T for the units fix)."""
    ca, sa = math.cos(alpha_t), math.sin(alpha_t)
    CL, CD, Cm = c["CL"], c["CD"], c["Cm"]
    CLu, CDu, Cmu = c["CL_u"] * u_scale, c["CD_u"] * u_scale, c["Cm_u"] * u_scale
    CLa, CDa = c["CL_alpha"], c["CD_alpha"]
    b = {
        "CX_u": -(CDu + 2 * CD) * ca**2 - (CLa + CD) * sa**2 + (CDa + CLu + CL) * ca * sa,  # B-57
        "CX_alpha": (CL - CDa) * ca**2 + (CLu + 2 * CL) * sa**2 + (CLa - CDu - CD) * ca * sa,  # B-58
        "CX_q": c["CL_q"] * sa,  # B-59
        "CZ_u": (CDa - CL) * sa**2 - (CLu + 2 * CL) * ca**2 + (CLa - CDu - CD) * ca * sa,  # B-61
        "CZ_alpha": -(CLa + CD) * ca**2 - (CDu + 2 * CD) * sa**2 - (CLu + CL + CDa) * ca * sa,  # B-62
        "CZ_q": -c["CL_q"] * ca,  # B-64
        "Cm_u": (Cmu + 2 * Cm) * ca - c["Cm_alpha"] * sa,  # B-66
        "Cm_alpha": c["Cm_alpha"] * ca + (Cmu + 2 * Cm) * sa,  # B-67
        "Cm_alphadot": c["Cm_alphadot"] * ca,  # B-68
        "Cm_q": c["Cm_q"],  # B-69
        "CY_beta": c["CY_beta"],  # B-71
        "CY_p": c["CY_p"] * ca - c["CY_r"] * sa,  # B-72
        "CY_r": c["CY_r"] * ca + c["CY_p"] * sa,  # B-73
        "Cl_beta": c["Cl_beta"] * ca - c["Cn_beta"] * sa,  # B-75
        "Cl_p": c["Cl_p"] * ca**2 + c["Cn_r"] * sa**2 - (c["Cl_r"] + c["Cn_p"]) * sa * ca,  # B-76
        "Cl_r": c["Cl_r"] * ca**2 - c["Cn_p"] * sa**2 + (c["Cl_p"] - c["Cn_r"]) * sa * ca,  # B-77
        "Cn_beta": c["Cn_beta"] * ca + c["Cl_beta"] * sa,  # B-79
        "Cn_p": c["Cn_p"] * ca**2 - c["Cl_r"] * sa**2 + (c["Cl_p"] - c["Cn_r"]) * sa * ca,  # B-80
        "Cn_r": c["Cn_r"] * ca**2 + c["Cl_p"] * sa**2 + (c["Cl_r"] + c["Cn_p"]) * sa * ca,  # B-81
    }
    for s in ("de", "df"):
        b[f"CX_{s}"] = -c[f"CD_{s}"] * ca + c[f"CL_{s}"] * sa  # B-60
        b[f"CZ_{s}"] = -c[f"CL_{s}"] * ca - c[f"CD_{s}"] * sa  # B-65
        b[f"Cm_{s}"] = c[f"Cm_{s}"]  # B-70
    b["Cm_dc"] = c["Cm_dc"]
    for s in ("dDF", "dDT", "dr", "dc"):
        b[f"CY_{s}"] = c[f"CY_{s}"]  # B-74
        b[f"Cl_{s}"] = c[f"Cl_{s}"] * ca - c[f"Cn_{s}"] * sa  # B-78
        b[f"Cn_{s}"] = c[f"Cn_{s}"] * ca + c[f"Cl_{s}"] * sa  # B-82
    return b


def primed_derivatives(fc: FlightCondition, *, units_fix: bool = False) -> dict[str, float]:
    """Compute every primed derivative of Table C-3/7/11/15 from the coefficients.

    Parameters
    ----------
    fc : FlightCondition
        Coefficients and trim of one flight condition.
    units_fix : bool
        Multiply C_Lu, C_Du, C_mu by V_T first (the note after Eq. B-82).
    """
    k = fc.common
    U, q, S, m, g = fc.vt_fps, fc.qbar_psf, k.S_ft2, k.m_slug, k.g_fps2
    cbar, b, Ix, Iy, Iz, Ixz = k.c_ft, k.b_ft, k.Ix, k.Iy, k.Iz, k.Ixz
    th = fc.alpha_t_rad  # level flight: theta_T = alpha_T
    cb = body_axis_coefficients(fc.coefficients, fc.alpha_t_rad, u_scale=U if units_fix else 1.0)
    qS = q * S
    mad = qS * cbar**2 / (2 * U * Iy) * cb["Cm_alphadot"]  # the [ ] factor of B-9..B-12, B-27, B-28
    d: dict[str, float] = {
        "X_theta": -g * math.cos(th),  # B-1
        "X_u": qS / (m * U) * cb["CX_u"],  # B-2
        "X_alpha": qS / m * cb["CX_alpha"],  # B-3
        "X_q": qS * cbar / (2 * m * U) * cb["CX_q"] - U * fc.alpha_t_rad,  # B-4
        "Z_theta": -g / U * math.sin(th),  # B-5
        "Z_u": qS / (m * U**2) * cb["CZ_u"],  # B-6
        "Z_alpha": qS / (m * U) * cb["CZ_alpha"],  # B-7
        "Z_q": 1.0 + qS * cbar / (2 * m * U**2) * cb["CZ_q"],  # B-8
        "Y_phi": g * math.cos(th) / U,  # B-13
        "Y_beta": qS / (m * U) * cb["CY_beta"],  # B-14
        "Y_p": qS * b / (2 * m * U**2) * cb["CY_p"] + fc.alpha_t_rad,  # B-15
        "Y_r": qS * b / (2 * m * U**2) * cb["CY_r"] - 1.0,  # B-16
        "X_dT": (fc.max_thrust_lbf - fc.trim_thrust_lbf) / m,  # Table 2-1
    }
    d["M_theta"] = mad * d["Z_theta"]  # B-9
    d["M_u"] = qS * cbar / (U * Iy) * cb["Cm_u"] + mad * d["Z_u"]  # B-10
    d["M_alpha"] = qS * cbar / Iy * cb["Cm_alpha"] + mad * d["Z_alpha"]  # B-11
    d["M_q"] = qS * cbar**2 / (2 * U * Iy) * (cb["Cm_q"] + cb["Cm_alphadot"] * d["Z_q"])  # B-12
    for s in ("de", "df"):
        d[f"X_{s}"] = qS / m * cb[f"CX_{s}"]  # B-23, B-24
        d[f"Z_{s}"] = qS / (m * U) * cb[f"CZ_{s}"]  # B-25, B-26
        d[f"M_{s}"] = qS * cbar / Iy * cb[f"Cm_{s}"] + mad * d[f"Z_{s}"]  # B-27, B-28
    d["M_dc"] = qS * cbar / Iy * cb["Cm_dc"]  # B-29
    rel = 1.0 + Ixz**2 / (Ix * Iz)

    def roll_yaw(cl: float, cn: float, span_factor: float) -> tuple[float, float]:
        """B-17..B-22, B-33..B-38: L' and N' with the product of inertia."""
        lp = (qS * span_factor / Ix * cl + Ixz / Ix * qS * span_factor / Iz * cn) / rel
        np_ = (qS * span_factor / Iz * cn + Ixz / Iz * qS * span_factor / Ix * cl) / rel
        return lp, np_

    d["L_beta"], d["N_beta"] = roll_yaw(cb["Cl_beta"], cb["Cn_beta"], b)
    d["L_p"], d["N_p"] = roll_yaw(cb["Cl_p"], cb["Cn_p"], b**2 / (2 * U))
    d["L_r"], d["N_r"] = roll_yaw(cb["Cl_r"], cb["Cn_r"], b**2 / (2 * U))
    for s in ("dDF", "dDT", "dr", "dc"):
        d[f"Y_{s}"] = qS / (m * U) * cb[f"CY_{s}"]  # B-30..B-32 (split into DF and DT)
        d[f"L_{s}"], d[f"N_{s}"] = roll_yaw(cb[f"Cl_{s}"], cb[f"Cn_{s}"], b)
    return {key: d[key] for key in PRIMED_KEYS}


def derivative_differences(fc: FlightCondition, *, units_fix: bool = False) -> list[DerivativeDifference]:
    """Every primed derivative, computed against printed, largest relative difference first."""
    computed = primed_derivatives(fc, units_fix=units_fix)
    diffs = [DerivativeDifference(k, fc.primed[k], computed[k]) for k in PRIMED_KEYS]
    return sorted(diffs, key=lambda d: d.relative, reverse=True)
