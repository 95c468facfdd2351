"""Thesis units <-> SI (REP 103) for the signals that cross the ROS boundary.

The core keeps Eslinger's units (ft, ft/s, g, rad); topics carry SI. One g is
the thesis' 32.2 ft/s^2 (List of Symbols, Eqs. 4-5 and 4-13), so a round trip
thesis -> SI -> thesis is exact to rounding, which the lockstep comparison
with the batch simulator (1e-9) relies on.
"""

from __future__ import annotations

import numpy as np

from afti_fcs.core.indices import N_SURFACES, Output, State, Surface
from afti_fcs.core.maneuvers import G_FPS2

FT_M = 0.3048
"""Metres per foot (exact)."""

G_MPS2 = G_FPS2 * FT_M
"""The thesis' g in m/s^2 (32.2 ft/s^2 = 9.81456 m/s^2)."""

OUTPUT_NAMES: tuple[str, ...] = tuple(o.name.lower() for o in Output)
"""Topic names of the six outputs: u, a_np, q, a_yp, p, r (the roll case's r is r - p*alpha_T)."""

STATE_NAMES: tuple[str, ...] = tuple(s.name.lower() for s in State)
"""Topic names of the eight aircraft states: theta, u, alpha, q, phi, beta, p, r."""

SURFACE_NAMES: tuple[str, ...] = tuple(s.label for s in Surface)
"""Topic names of the seven physical effectors, thrust last."""

# Factor from thesis units to SI, per entry.
_OUTPUT_TO_SI = np.array([FT_M, G_MPS2, 1.0, G_MPS2, 1.0, 1.0])  # ft/s, g, rad/s, g, rad/s, rad/s
_STATE_TO_SI = np.array([1.0, FT_M, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])  # only u is in ft/s
_SURFACE_TO_SI = np.ones(N_SURFACES)  # rad and thrust fraction dT: already SI / dimensionless

OUTPUT_UNITS_SI: tuple[str, ...] = ("m/s", "m/s^2", "rad/s", "m/s^2", "rad/s", "rad/s")
STATE_UNITS_SI: tuple[str, ...] = ("rad", "m/s", "rad", "rad/s", "rad", "rad", "rad/s", "rad/s")


def outputs_to_si(y: np.ndarray) -> np.ndarray:
    """Outputs (or commands, errors, integrals) from thesis units to SI."""
    return np.asarray(y, dtype=float) * _OUTPUT_TO_SI


def outputs_from_si(y_si: np.ndarray) -> np.ndarray:
    """Outputs from SI to the thesis' units (ft/s, g, rad/s)."""
    return np.asarray(y_si, dtype=float) / _OUTPUT_TO_SI


def states_to_si(x: np.ndarray) -> np.ndarray:
    """Aircraft states (or their rates) from thesis units to SI."""
    return np.asarray(x, dtype=float) * _STATE_TO_SI


def states_from_si(x_si: np.ndarray) -> np.ndarray:
    """Aircraft states (or their rates) from SI to the thesis' units."""
    return np.asarray(x_si, dtype=float) / _STATE_TO_SI


def surfaces_to_si(d: np.ndarray) -> np.ndarray:
    """Surface deflections/rates: rad and dT are carried as they are."""
    return np.asarray(d, dtype=float) * _SURFACE_TO_SI


def surfaces_from_si(d_si: np.ndarray) -> np.ndarray:
    """Inverse of :func:`surfaces_to_si`."""
    return np.asarray(d_si, dtype=float) / _SURFACE_TO_SI
