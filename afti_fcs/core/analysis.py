"""Figures of merit of a run: peak deflections and rates against Table 3-1, tracking.

Reports use the thesis' units (deg, deg/s, g, ft/s) so they compare with its figures.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afti_fcs.core.flight_conditions import FlightCondition
from afti_fcs.core.indices import SURFACE_LIMIT_CLASS, ModelKind, Output, State, Surface
from afti_fcs.core.simulation import SimulationResult


@dataclass(frozen=True)
class SurfacePeak:
    """Peak |deflection| and |rate| of one physical surface against its limits."""

    surface: Surface
    peak_deg: float
    peak_rate_deg_s: float
    limit_deg: float | None
    rate_limit_deg_s: float | None

    @property
    def position_fraction(self) -> float | None:
        """Peak deflection as a fraction of the position limit."""
        return None if self.limit_deg is None else self.peak_deg / self.limit_deg

    @property
    def rate_fraction(self) -> float | None:
        """Peak rate as a fraction of the rate limit."""
        return None if self.rate_limit_deg_s is None else self.peak_rate_deg_s / self.rate_limit_deg_s

    @property
    def exceeded(self) -> bool:
        """True when the position or the rate limit is exceeded."""
        return any(f is not None and f > 1.0 for f in (self.position_fraction, self.rate_fraction))


def _nanmax_abs(values: np.ndarray) -> float:
    finite = values[np.isfinite(values)]
    return float(np.max(np.abs(finite))) if finite.size else float("nan")


def surface_peaks(result: SimulationResult, fc: FlightCondition) -> list[SurfacePeak]:
    """Peaks of every physical surface (floating surfaces after the failure skipped)."""
    peaks = []
    defl, rate = result.deflection_deg, result.rate_deg_s
    for surface in Surface:
        kind = SURFACE_LIMIT_CLASS[surface]
        limit = None if kind is None else fc.common.limits[kind]
        peaks.append(
            SurfacePeak(
                surface=surface,
                peak_deg=_nanmax_abs(defl[:, surface]),
                peak_rate_deg_s=_nanmax_abs(rate[:, surface]),
                limit_deg=None if limit is None else limit.position_deg,
                rate_limit_deg_s=None if limit is None else limit.rate_deg_s,
            )
        )
    return peaks


def closest_to_limit(peaks: list[SurfacePeak]) -> SurfacePeak:
    """The limited surface whose peak deflection is the largest fraction of its limit."""
    limited = [p for p in peaks if p.position_fraction is not None and np.isfinite(p.peak_deg)]
    return max(limited, key=lambda p: p.position_fraction or 0.0)


def pseudo_deflections_deg(result: SimulationResult, kind: ModelKind) -> dict[str, np.ndarray]:
    """Deflections in the thesis' plotted variables (deg).

    Healthy: elevator de_t = (e_L + e_R)/2, flap df_t = (f_L + f_R)/2 and
    aileron da = (f_R - f_L)/2 (the inverse of the mixing in
    :mod:`afti_fcs.core.models`). Failed: the left tail and the two flaperons.
    """
    d = result.deflection_deg
    if kind is ModelKind.HEALTHY:
        return {
            "elevator": (d[:, Surface.LEFT_TAIL] + d[:, Surface.RIGHT_TAIL]) / 2.0,
            "flap": (d[:, Surface.LEFT_FLAPERON] + d[:, Surface.RIGHT_FLAPERON]) / 2.0,
            "aileron": (d[:, Surface.RIGHT_FLAPERON] - d[:, Surface.LEFT_FLAPERON]) / 2.0,
        }
    return {
        "left_elevator": d[:, Surface.LEFT_TAIL],
        "right_flaperon": d[:, Surface.RIGHT_FLAPERON],
        "left_flaperon": d[:, Surface.LEFT_FLAPERON],
    }


def flight_path_angle_rad(result: SimulationResult) -> np.ndarray:
    """Gamma = theta - alpha (Eq. 4-1), rad."""
    return result.x[:, State.THETA] - result.x[:, State.ALPHA]


def normal_velocity_fps(result: SimulationResult, u_fps: float) -> np.ndarray:
    """Upward normal velocity change -U alpha (ft/s; body z points down), Ch. IV-1 translation."""
    return -u_fps * result.x[:, State.ALPHA]


def lateral_velocity_fps(result: SimulationResult, u_fps: float) -> np.ndarray:
    """Lateral velocity change v = U beta (ft/s)."""
    return u_fps * result.x[:, State.BETA]


def tracking_error(result: SimulationResult) -> np.ndarray:
    """Final |v - y| per output, thesis units."""
    return np.abs(result.v[-1] - result.y[-1])


def tracking_scale(result: SimulationResult) -> np.ndarray:
    """Per-output scale for judging tracking: the largest |v| among outputs of the same unit.

    Elements commanded to zero are so judged against an absolute band (the
    largest command in their unit: g, rad/s or ft/s), since a band relative to
    a zero final value is meaningless; a unit with no command uses the largest
    command of any unit.
    """
    peak = np.max(np.abs(result.v), axis=0)
    scale = np.zeros_like(peak)
    for group in ((Output.U,), (Output.A_NP, Output.A_YP), (Output.Q, Output.P, Output.R)):
        scale[list(group)] = max(peak[list(group)])
    return np.where(scale > 0.0, scale, np.max(peak))
