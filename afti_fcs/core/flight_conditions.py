"""Aircraft data per flight condition, read from ``config/aircraft/*.yaml``.

The files carry Eslinger (1984) Appendix C (Tables C-1..C-3, C-6, C-7, C-10,
C-11, C-14, C-15), Table 2-1 (thrust) and Table 3-1 (limits), each number with
the table it came from. This module only reads and checks them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import MappingProxyType

from afti_fcs.core.data_files import (
    as_float,
    config_dir,
    get_float,
    get_section,
    load_yaml,
)
from afti_fcs.core.errors import ConfigError, UnknownNameError
from afti_fcs.core.indices import FLIGHT_CONDITIONS

PRIMED_KEYS: tuple[str, ...] = (
    "X_theta", "X_u", "X_alpha", "X_q", "X_de", "X_df", "X_dT",
    "Z_theta", "Z_u", "Z_alpha", "Z_q", "Z_de", "Z_df",
    "M_theta", "M_u", "M_alpha", "M_q", "M_de", "M_df", "M_dc",
    "Y_phi", "Y_beta", "Y_p", "Y_r", "Y_dDF", "Y_dDT", "Y_dr", "Y_dc",
    "L_beta", "L_p", "L_r", "L_dDF", "L_dDT", "L_dr", "L_dc",
    "N_beta", "N_p", "N_r", "N_dDF", "N_dDT", "N_dr", "N_dc",
)  # fmt: skip
"""Primed body-axis derivatives of Tables C-3/C-7/C-11/C-15 (per rad, per ft/s)."""

COEFFICIENT_KEYS: tuple[str, ...] = (
    "CL", "CD", "CL_u", "CD_u", "CL_alpha", "CD_alpha", "CL_alphadot", "CL_q",
    "CL_de", "CD_de", "CL_df", "CD_df",
    "Cm", "Cm_u", "Cm_alpha", "Cm_alphadot", "Cm_q", "Cm_de", "Cm_df", "Cm_dc",
    "CY_beta", "CY_p", "CY_r", "CY_dDF", "CY_dDT", "CY_dr", "CY_dc",
    "Cl_beta", "Cl_p", "Cl_r", "Cl_dDF", "Cl_dDT", "Cl_dr", "Cl_dc",
    "Cn_beta", "Cn_p", "Cn_r", "Cn_dDF", "Cn_dDT", "Cn_dr", "Cn_dc",
)  # fmt: skip
"""Stability-axis coefficients of Tables C-2/C-6/C-10/C-14."""

_DEG_PER_RAD = 57.29577951308232
_PER_FACTORS = {"none": 1.0, "rad": 1.0, "deg": _DEG_PER_RAD, "fps": 1.0}


@dataclass(frozen=True)
class SurfaceLimit:
    """Position and no-load rate limit of one surface type (Table 3-1)."""

    position_deg: float
    rate_deg_s: float


@dataclass(frozen=True)
class CommonData:
    """Data common to all flight conditions (Table C-1, Eqs. 2-38/2-39, Table 3-1)."""

    S_ft2: float
    c_ft: float
    b_ft: float
    m_slug: float
    Ix: float
    Iy: float
    Iz: float
    Ixz: float
    g_fps2: float
    lx_ft: float
    actuator_plant_pole: float
    actuator_external_pole: float
    thrust_plant_pole: float
    thrust_external_pole: float
    fourth_order_poles: tuple[float, float]
    fourth_order_omega_n: float
    fourth_order_zeta: float
    limits: Mapping[str, SurfaceLimit]


@dataclass(frozen=True)
class FlightCondition:
    """One flight condition: trim, coefficients, primed derivatives, thrust.

    Attributes
    ----------
    name : str
        ``"0.9M"``, ``"0.6M"``, ``"1.6M"`` or ``"0.3M"``.
    qbar_psf, vt_fps, alpha_t_rad : float
        Trim dynamic pressure (lbf/ft^2), velocity (ft/s) and angle of attack.
    coefficients : Mapping[str, float]
        Stability-axis coefficients converted to per rad (angles) and per ft/s.
    primed : Mapping[str, float]
        Printed primed body-axis derivatives (Tables C-3, C-7, C-11, C-15).
    """

    name: str
    description: str
    mach: float
    altitude_ft: float
    qbar_psf: float
    vt_fps: float
    alpha_t_rad: float
    max_thrust_lbf: float
    trim_thrust_lbf: float
    coefficients: Mapping[str, float]
    primed: Mapping[str, float]
    common: CommonData
    source: Path


def _read_common(path: Path) -> CommonData:
    data = load_yaml(path)
    where = str(path)
    geo = get_section(data, "geometry", where)
    act = get_section(data, "actuators", where)
    second = get_section(act, "second_order", f"{where}: actuators")
    fourth = get_section(act, "fourth_order", f"{where}: actuators")
    thrust = get_section(act, "thrust", f"{where}: actuators")
    lim = get_section(data, "limits", where)
    limits = {}
    for kind in ("elevator", "flaperon", "rudder", "canard"):
        entry = get_section(lim, kind, f"{where}: limits")
        limits[kind] = SurfaceLimit(
            position_deg=get_float(entry, "position_deg", f"{where}: limits.{kind}", positive=True),
            rate_deg_s=get_float(entry, "rate_deg_s", f"{where}: limits.{kind}", positive=True),
        )
    poles = fourth.get("gain_poles")
    if not isinstance(poles, list) or len(poles) != 2:
        raise ConfigError(f"{where}: actuators.fourth_order.gain_poles must be a list of 2 poles")
    g = f"{where}: geometry"
    return CommonData(
        S_ft2=get_float(geo, "S_ft2", g, positive=True),
        c_ft=get_float(geo, "c_ft", g, positive=True),
        b_ft=get_float(geo, "b_ft", g, positive=True),
        m_slug=get_float(geo, "m_slug", g, positive=True),
        Ix=get_float(geo, "Ix_slugft2", g, positive=True),
        Iy=get_float(geo, "Iy_slugft2", g, positive=True),
        Iz=get_float(geo, "Iz_slugft2", g, positive=True),
        Ixz=get_float(geo, "Ixz_slugft2", g),
        g_fps2=get_float(geo, "g_fps2", g, positive=True),
        lx_ft=get_float(geo, "lx_ft", g),
        actuator_plant_pole=get_float(second, "plant_pole", where, positive=True),
        actuator_external_pole=get_float(second, "external_pole", where, positive=True),
        thrust_plant_pole=get_float(thrust, "plant_pole", where, positive=True),
        thrust_external_pole=get_float(thrust, "external_pole", where, positive=True),
        fourth_order_poles=(
            as_float(poles[0], f"{where}: gain_poles[1]", positive=True),
            as_float(poles[1], f"{where}: gain_poles[2]", positive=True),
        ),
        fourth_order_omega_n=get_float(fourth, "omega_n", where, positive=True),
        fourth_order_zeta=get_float(fourth, "zeta", where, positive=True),
        limits=MappingProxyType(limits),
    )


def read_flight_condition(path: Path, common: CommonData) -> FlightCondition:
    """Read and check one ``config/aircraft/<name>.yaml`` file."""
    data = load_yaml(path)
    where = str(path)
    name = data.get("flight_condition")
    if not isinstance(name, str):
        raise ConfigError(f"{where}: missing key 'flight_condition'")
    trim = get_section(data, "trim", where)
    thrust = get_section(data, "thrust", where)
    coeffs_raw = get_section(data, "stability_coefficients", where)
    primed_raw = get_section(data, "primed_derivatives", where)
    coefficients: dict[str, float] = {}
    for key in COEFFICIENT_KEYS:
        entry = get_section(coeffs_raw, key, f"{where}: stability_coefficients")
        per = entry.get("per")
        if per not in _PER_FACTORS:
            raise ConfigError(
                f"{where}: stability_coefficients.{key}.per must be one of {sorted(_PER_FACTORS)}, found {per!r}"
            )
        value = get_float(entry, "value", f"{where}: stability_coefficients.{key}")
        coefficients[key] = value * _PER_FACTORS[per]
    primed = {k: get_float(primed_raw, k, f"{where}: primed_derivatives") for k in PRIMED_KEYS}
    t = f"{where}: trim"
    return FlightCondition(
        name=name,
        description=str(data.get("description", name)),
        mach=get_float(data, "mach", where, positive=True),
        altitude_ft=get_float(data, "altitude_ft", where),
        qbar_psf=get_float(trim, "qbar_psf", t, positive=True),
        vt_fps=get_float(trim, "vt_fps", t, positive=True),
        alpha_t_rad=get_float(trim, "alpha_t_rad", t),
        max_thrust_lbf=get_float(thrust, "max_lbf", f"{where}: thrust", positive=True),
        trim_thrust_lbf=get_float(thrust, "trim_lbf", f"{where}: thrust", positive=True),
        coefficients=MappingProxyType(coefficients),
        primed=MappingProxyType(primed),
        common=common,
        source=Path(path),
    )


def check_name(name: str) -> str:
    """Return ``name`` if it is a known flight condition, else raise."""
    if name not in FLIGHT_CONDITIONS:
        raise UnknownNameError(f"unknown flight condition '{name}'; expected one of {', '.join(FLIGHT_CONDITIONS)}")
    return name


@cache
def load_common(directory: Path | None = None) -> CommonData:
    """Read ``aircraft/common.yaml`` (cached)."""
    base = directory if directory is not None else config_dir()
    return _read_common(base / "aircraft" / "common.yaml")


@cache
def load_flight_condition(name: str, directory: Path | None = None) -> FlightCondition:
    """Read the data of one flight condition, e.g. ``load_flight_condition("0.9M")``."""
    check_name(name)
    base = directory if directory is not None else config_dir()
    fc = read_flight_condition(base / "aircraft" / f"{name}.yaml", load_common(base))
    if fc.name != name:
        raise ConfigError(f"{fc.source}: flight_condition is '{fc.name}', expected '{name}'")
    return fc
