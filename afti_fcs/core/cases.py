"""The 56 design cases: 7 maneuvers x 4 flight conditions x {healthy, failed}.

Read from ``config/cases/<flight condition>.yaml``, which carry Tables 5-1..5-14
and D-1..D-42: design parameters, command vector, ramp time, pulse length, the
printed K0/K1 where the shared copy has them, and the thesis' claims about the
case. Where a printed design parameter disagrees with the printed gains, the
file holds the value the thesis used (``sigma``) next to the printed one
(``sigma_printed``) and the reason (``correction``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from afti_fcs.core.data_files import as_float, config_dir, get_float, get_matrix, get_section, load_yaml
from afti_fcs.core.errors import ConfigError, UnknownNameError
from afti_fcs.core.flight_conditions import check_name
from afti_fcs.core.indices import FLIGHT_CONDITIONS, MANEUVERS, ModelKind, OutputVariant
from afti_fcs.core.maneuvers import Command, PulseConvention, Shape
from afti_fcs.core.porter import DesignParameters

_COMMAND_KEYS = ("u", "A_np", "q", "A_yp", "p", "r")


@dataclass(frozen=True)
class Claim:
    """A checkable statement of the thesis about one case."""

    kind: str
    text: str
    surface: str | None = None
    value: float | None = None


@dataclass(frozen=True)
class Case:
    """One design case of the thesis (one table).

    Attributes
    ----------
    flight_condition, maneuver : str
        E.g. ``"0.9M"``, ``"g_command"``.
    kind : ModelKind
        HEALTHY or FAILED.
    table : str
        The thesis table, e.g. ``"5-1"``.
    parameters : DesignParameters
        T, alpha_bar, epsilon, Sigma as the thesis used them.
    command : Command
        The command vector (thesis units) with its ramp and pulse.
    K0_printed, K1_printed : numpy.ndarray or None
        The printed gain matrices, when the shared copy has them.
    """

    flight_condition: str
    maneuver: str
    kind: ModelKind
    table: str
    figures: str
    parameters: DesignParameters
    command: Command
    K0_printed: np.ndarray | None
    K1_printed: np.ndarray | None
    sigma_printed: tuple[float, ...] | None
    correction: str | None
    claims: tuple[Claim, ...]

    @property
    def variant(self) -> OutputVariant:
        """ROLL for the roll about the velocity vector (Ch. IV-2), else STANDARD."""
        return OutputVariant.ROLL if self.maneuver == "roll" else OutputVariant.STANDARD

    @property
    def case_id(self) -> str:
        """Identifier used in file names, e.g. ``0.9M_g_command_healthy``."""
        return f"{self.flight_condition}_{self.maneuver}_{self.kind.value}"


def check_maneuver(name: str) -> str:
    """Return ``name`` if it is one of the seven maneuvers, else raise."""
    if name not in MANEUVERS:
        raise UnknownNameError(f"unknown maneuver '{name}'; expected one of {', '.join(MANEUVERS)}")
    return name


def check_model(name: str | ModelKind) -> ModelKind:
    """Return the ModelKind for ``name`` (``healthy`` or ``failed``), else raise."""
    try:
        return ModelKind(name)
    except ValueError:
        raise UnknownNameError(f"unknown model '{name}'; expected healthy or failed") from None


def _read_case(entry: Mapping[str, Any], fc: str, maneuver: str, kind: ModelKind, where: str) -> Case:
    try:
        shape = Shape(entry.get("shape"))
    except ValueError:
        raise ConfigError(f"{where}: 'shape' must be step or pulse, found {entry.get('shape')!r}") from None
    sigma = entry.get("sigma")
    if not isinstance(sigma, list) or len(sigma) != 6:
        raise ConfigError(f"{where}: 'sigma' must be a list of 6 numbers, found {sigma!r}")
    params = DesignParameters(
        sampling_time_s=get_float(entry, "sampling_time_s", where, positive=True),
        alpha_bar=get_float(entry, "alpha_bar", where, positive=True),
        epsilon=get_float(entry, "epsilon", where, positive=True),
        sigma=tuple(as_float(s, f"{where}: sigma[{i + 1}]", positive=True) for i, s in enumerate(sigma)),
    )
    cmd = get_section(entry, "command", where)
    magnitudes = tuple(get_float(cmd, k, f"{where}: command") for k in _COMMAND_KEYS)
    pulse = entry.get("pulse_length_s")
    command = Command(
        magnitudes=magnitudes,
        shape=shape,
        ramp_time_s=get_float(entry, "ramp_time_s", where),
        pulse_length_s=None if pulse is None else as_float(pulse, f"{where}: 'pulse_length_s'", positive=True),
        convention=PulseConvention.HOLD_BETWEEN_RAMPS,
    )
    k0 = entry.get("K0_printed")
    K0 = None if k0 is None else np.array(get_matrix(k0, f"{where}: K0_printed", (6, 6)))
    k1 = entry.get("K1_printed")
    if k1 == "K0":
        K1 = K0
    elif k1 is None:
        K1 = None
    else:
        K1 = np.array(get_matrix(k1, f"{where}: K1_printed", (6, 6)))
    printed = entry.get("sigma_printed")
    claims = []
    for i, raw in enumerate(entry.get("claims") or []):
        if not isinstance(raw, Mapping) or "kind" not in raw:
            raise ConfigError(f"{where}: claims[{i + 1}] must be a mapping with a 'kind'")
        value = next((raw[k] for k in ("value_fps", "value_deg") if k in raw), None)
        claims.append(
            Claim(
                kind=str(raw["kind"]),
                text=str(raw.get("text", "")),
                surface=raw.get("surface"),
                value=None if value is None else as_float(value, f"{where}: claims[{i + 1}] value"),
            )
        )
    return Case(
        flight_condition=fc,
        maneuver=maneuver,
        kind=kind,
        table=str(entry.get("table", "?")),
        figures=str(entry.get("figures", "")),
        parameters=params,
        command=command,
        K0_printed=K0,
        K1_printed=K1,
        sigma_printed=None if printed is None else tuple(float(s) for s in printed),
        correction=entry.get("correction"),
        claims=tuple(claims),
    )


def read_cases(path: Path) -> dict[tuple[str, ModelKind], Case]:
    """Read one ``config/cases/<fc>.yaml`` file: {(maneuver, kind): Case}."""
    data = load_yaml(path)
    fc = data.get("flight_condition")
    if fc not in FLIGHT_CONDITIONS:
        raise ConfigError(f"{path}: 'flight_condition' must be one of {', '.join(FLIGHT_CONDITIONS)}, found {fc!r}")
    cases_raw = get_section(data, "cases", str(path))
    out = {}
    for maneuver in MANEUVERS:
        block = get_section(cases_raw, maneuver, f"{path}: cases")
        for kind in ModelKind:
            where = f"{path}: cases.{maneuver}.{kind.value}"
            entry = get_section(block, kind.value, f"{path}: cases.{maneuver}")
            out[(maneuver, kind)] = _read_case(entry, fc, maneuver, kind, where)
    unknown = set(cases_raw) - set(MANEUVERS)
    if unknown:
        raise ConfigError(f"{path}: unknown maneuver(s) {sorted(unknown)} under 'cases'")
    return out


@cache
def _cases_of(flight_condition: str, directory: Path | None) -> dict[tuple[str, ModelKind], Case]:
    base = directory if directory is not None else config_dir()
    return read_cases(base / "cases" / f"{flight_condition}.yaml")


def load_case(flight_condition: str, maneuver: str, kind: str | ModelKind, *, directory: Path | None = None) -> Case:
    """Return one case, e.g. ``load_case("0.9M", "g_command", "healthy")``."""
    check_name(flight_condition)
    check_maneuver(maneuver)
    return _cases_of(flight_condition, directory)[(maneuver, check_model(kind))]


def all_cases(*, directory: Path | None = None) -> list[Case]:
    """All 56 cases in the thesis' order (flight condition, maneuver, healthy/failed)."""
    return [
        load_case(fc, man, kind, directory=directory)
        for fc in FLIGHT_CONDITIONS
        for man in MANEUVERS
        for kind in ModelKind
    ]
