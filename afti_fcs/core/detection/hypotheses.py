"""Discrete linear models of the aircraft a failure detector tests: healthy, and one per failure.

Each hypothesis is the sampled aircraft as one linear Gaussian state-space model at the
controller's period T, driven by what the surfaces do (:mod:`.actuators`)::

    x[k+1] = Phi x[k] + sum_j w_j c_j[k] + w[k],                cov w = Q
    z[k]   = H x[k] + G delta[k] + v[k],                        cov v = R

State
-----
``[aircraft (8) | Dryden | jam]``: the eight aircraft states of
:class:`~afti_fcs.core.indices.State`; with turbulence, the six states of the discrete
Dryden shaping filter (:func:`~afti_fcs.core.turbulence.discrete_shaping_filter`), so
the gust g[k] = C_g x_g[k] is a state held over the period as the simulator holds it
(the exact sampled process, not white noise through E); last, the deflection of a
jammed surface (used by the stuck hypotheses only, inert in the others).

Surfaces
--------
The deflections are not estimated: the actuators are driven only by the commands, so
the detector's actuator model knows delta_j[k] and each surface's contribution c_j[k]
to the next aircraft state (:class:`~.actuators.ActuatorModel`). A hypothesis says
which contributions act, by the weights w_j: 1 healthy, 0 for a floating surface, its
effectiveness for a partial one, 0 for a jammed one, whose frozen deflection is then
the jam state: a constant decoupled from the command, entering through
Gamma_j = int_0^T e^{A s} ds B_j and the measurement column [D_j; B_j], with a small
random walk (``stuck_walk_rad_per_sqrt_s``) that lets a steady-state filter keep
settling it.

Measurement
-----------
z = (y (6), x1_dot (8)) in the thesis' units: y = C x_ac + D delta + D_g g and
x1_dot = A x_ac + B delta + E g (:meth:`AircraftPlant.measure`), so the feedthrough G
of the deflections is [D; B] diag(w). With surface position sensors (``surface_sensors``)
z also holds the six surfaces' positions (rad,
:meth:`~afti_fcs.core.plant.AircraftPlant.sensed_surfaces`): under a hypothesis a surface
reads its deflection from the actuator model (healthy, partial), 0 (floating: its trim)
or the jam state (stuck). R is the diagonal of the sensor profile's variances
(:func:`~afti_fcs.core.sensors.load_sensor_noise`), each std floored at :data:`STD_FLOOR`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from afti_fcs.core.errors import ConfigError
from afti_fcs.core.failures import FAILURE_MODES, FailureKind, FailureMode
from afti_fcs.core.flight_conditions import FlightCondition
from afti_fcs.core.indices import N_AIRCRAFT_STATES, N_OUTPUTS, N_SURFACES, OutputVariant
from afti_fcs.core.plant import AircraftPlant
from afti_fcs.core.porter import zoh
from afti_fcs.core.sensors import N_SURFACE_SENSORS, load_sensor_noise
from afti_fcs.core.turbulence import N_GUSTS, Severity, discrete_shaping_filter, dryden_parameters

HEALTHY = "healthy"
"""Name of the no-failure hypothesis (the others carry their :class:`FailureMode` name)."""

N_MEASUREMENTS = N_OUTPUTS + N_AIRCRAFT_STATES
"""z = (y, x1_dot): 6 + 8, without surface position sensors."""

Y_ROWS = slice(0, N_OUTPUTS)
"""Rows of z holding y."""
X1DOT_ROWS = slice(N_OUTPUTS, N_MEASUREMENTS)
"""Rows of z holding x1_dot."""
SURFACE_ROWS = slice(N_MEASUREMENTS, N_MEASUREMENTS + N_SURFACE_SENSORS)
"""Rows of z holding the six surface positions, with surface sensors."""

STD_FLOOR = 1e-6
"""Smallest measurement std used in R (thesis units): keeps R invertible for a perfect channel."""


@dataclass(frozen=True)
class StateLayout:
    """Where each part sits in a hypothesis' state vector.

    Attributes
    ----------
    n_states : int
        Length of the state vector.
    aircraft : slice
        The eight aircraft states of :class:`~afti_fcs.core.indices.State`.
    gust : slice
        The Dryden shaping-filter states (empty without turbulence).
    jam : int
        The jammed deflection (rad; thrust dT) of a stuck hypothesis.
    """

    n_states: int
    aircraft: slice
    gust: slice
    jam: int


@dataclass(frozen=True, eq=False)
class HypothesisModel:
    """One hypothesis as a discrete linear Gaussian model (see the module docstring).

    Attributes
    ----------
    name : str
        ``healthy`` or the failure's name.
    failure : FailureMode or None
        The failure assumed; None for healthy.
    Phi : numpy.ndarray
        (n, n) transition over one period T.
    H : numpy.ndarray
        (m, n) measurement matrix of z = (y, x1_dot[, surface positions]): m = 14, or 20
        with surface sensors.
    weights : numpy.ndarray
        (7,) how much of each surface's contribution acts (1 healthy, its effectiveness
        partial, 0 floating or jammed).
    feedthrough : numpy.ndarray
        (m, 7) G: what a unit deflection of each surface, as the actuator model gives
        it, adds to z under this hypothesis.
    Q : numpy.ndarray
        (n, n) covariance of the process noise over one period.
    R : numpy.ndarray
        (m, m) measurement-noise covariance (diagonal).
    P0 : numpy.ndarray
        (n, n) covariance of the state at k = 0: the aircraft at trim exactly, the gusts
        from their stationary covariance (as :class:`~afti_fcs.core.turbulence.DrydenTurbulence`
        draws them).
    layout : StateLayout
        Where the parts of the state sit.
    period_s : float
        T (s).
    """

    name: str
    failure: FailureMode | None
    Phi: np.ndarray
    H: np.ndarray
    weights: np.ndarray
    feedthrough: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    P0: np.ndarray
    layout: StateLayout
    period_s: float

    @property
    def n_states(self) -> int:
        """Length of the state vector."""
        return self.layout.n_states

    @property
    def n_measurements(self) -> int:
        """Length of z: 14, or 20 with surface sensors."""
        return self.H.shape[0]

    @property
    def surface_sensors(self) -> bool:
        """Whether z holds the surface positions."""
        return self.n_measurements > N_MEASUREMENTS

    @property
    def jammed(self) -> bool:
        """Whether this hypothesis uses the jam state (a stuck surface)."""
        return self.failure is not None and self.failure.kind is FailureKind.STUCK


def measurement_noise(
    sensor_noise: str | None, *, surface_sensors: bool = False, floor: float = STD_FLOOR
) -> np.ndarray:
    """Diagonal R (14 x 14; 20 x 20 with ``surface_sensors``) of ``sensor_noise`` (None: perfect, the floor).

    A quantisation step q adds its uniform error's variance q^2 / 12 (as white noise).

    Raises
    ------
    ConfigError
        The profile has biases (the filters assume zero-mean noise).
    """
    m = N_MEASUREMENTS + (N_SURFACE_SENSORS if surface_sensors else 0)
    if sensor_noise is None:
        std = np.zeros(m)
    else:
        noise = load_sensor_noise(sensor_noise)
        if surface_sensors and not noise.has_surfaces:
            raise ConfigError(
                f"sensor-noise profile '{sensor_noise}' has no 'surfaces' section; the detector reads the surface "
                "position sensors and needs their noise"
            )
        biases = (noise.bias_y, noise.bias_x1dot, *((noise.bias_surface,) if surface_sensors else ()))
        if any(np.any(b != 0.0) for b in biases):
            raise ConfigError(
                f"sensor-noise profile '{sensor_noise}' has biases; the detector's filters assume zero-mean noise"
            )
        std = np.concatenate([noise.std_y, noise.std_x1dot, noise.std_surface])[:m]
        quantum = np.concatenate([noise.quantum_y, noise.quantum_x1dot, noise.quantum_surface])[:m]
        std = np.sqrt(std**2 + quantum**2 / 12.0)
    return np.diag(np.maximum(std, floor) ** 2)


def gust_model(
    fc: FlightCondition, turbulence: Severity | str | None, period_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(Phi_g, Qd, C_g, P_stationary) of the discrete Dryden filter; empty without turbulence."""
    if turbulence is None:
        empty = np.zeros((0, 0))
        return empty, empty, np.zeros((N_GUSTS, 0)), empty
    params = dryden_parameters(fc.altitude_ft, fc.vt_fps, Severity(turbulence), span_ft=fc.common.b_ft)
    return discrete_shaping_filter(params, period_s)


def _dead_ends(A: np.ndarray, H: np.ndarray) -> list[int]:
    """Aircraft states that act on no other state and no measurement (phi of the ROLL variant, Y'_phi = 0)."""
    off = np.array(A, dtype=float)
    np.fill_diagonal(off, 0.0)
    return [i for i in range(N_AIRCRAFT_STATES) if not off[:, i].any() and not H[:, i].any()]


def _model(
    failure: FailureMode | None,
    plant: AircraftPlant,
    *,
    gust: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    R: np.ndarray,
    period_s: float,
    stuck_walk_rad_per_sqrt_s: float,
) -> HypothesisModel:
    n1 = N_AIRCRAFT_STATES
    phi_g, qd_g, c_g, p_g = gust
    n_g = phi_g.shape[0]
    n = n1 + n_g + 1
    m = R.shape[0]
    layout = StateLayout(n_states=n, aircraft=slice(0, n1), gust=slice(n1, n1 + n_g), jam=n - 1)
    ac = plant.aircraft
    phi_a, psi_g = zoh(ac.A, plant.gust_matrix[:n1], period_s)
    gamma = zoh(ac.A, ac.B, period_s)[1]
    Phi = np.zeros((n, n))
    Phi[:n1, :n1] = phi_a
    Phi[:n1, layout.gust] = psi_g @ c_g  # the gust g[k] = C_g x_g[k] is held over the period
    Phi[layout.gust, layout.gust] = phi_g
    H = np.zeros((m, n))
    H[Y_ROWS, :n1] = ac.C
    H[X1DOT_ROWS, :n1] = ac.A
    H[Y_ROWS, layout.gust] = plant.gust_output_matrix @ c_g
    H[X1DOT_ROWS, layout.gust] = plant.gust_matrix[:n1] @ c_g
    surface_output = np.zeros((m, N_SURFACES))  # what each deflection adds to z, surface working
    surface_output[Y_ROWS] = ac.D
    surface_output[X1DOT_ROWS] = ac.B
    sensed = np.ones(N_SURFACES)  # 1: its sensor reads the actuator model's deflection
    if m > N_MEASUREMENTS:
        surface_output[SURFACE_ROWS, :N_SURFACE_SENSORS] = np.eye(N_SURFACE_SENSORS)
    for i in _dead_ends(ac.A, H):
        Phi[i, :] = 0.0  # influences nothing measured: not estimated (its covariance would grow unbounded)
    weights = np.ones(N_SURFACES)
    Q = np.zeros((n, n))
    Q[layout.gust, layout.gust] = qd_g
    P0 = np.zeros((n, n))
    P0[layout.gust, layout.gust] = p_g
    if failure is not None:
        j = int(failure.surface)
        weights[j] = failure.effectiveness if failure.kind is FailureKind.PARTIAL else 0.0
        sensed[j] = 1.0 if failure.kind is FailureKind.PARTIAL else 0.0  # floating reads 0, stuck its jam
        if failure.kind is FailureKind.STUCK:
            Phi[:n1, layout.jam] = gamma[:, j]
            Phi[layout.jam, layout.jam] = 1.0
            H[:, layout.jam] = surface_output[:, j]
            Q[layout.jam, layout.jam] = stuck_walk_rad_per_sqrt_s**2 * period_s
    feedthrough = surface_output * weights[None, :]
    if m > N_MEASUREMENTS:
        feedthrough[SURFACE_ROWS] = surface_output[SURFACE_ROWS] * sensed[None, :]
    for mat in (Phi, H, Q, P0, weights, feedthrough):
        mat.setflags(write=False)
    return HypothesisModel(
        name=HEALTHY if failure is None else failure.name,
        failure=failure,
        Phi=Phi,
        H=H,
        weights=weights,
        feedthrough=feedthrough,
        Q=Q,
        R=R,
        P0=P0,
        layout=layout,
        period_s=float(period_s),
    )


def build_models(
    fc: FlightCondition,
    *,
    variant: OutputVariant = OutputVariant.STANDARD,
    sensor_noise: str | None = "default",
    turbulence: Severity | str | None = "moderate",
    period_s: float = 0.02,
    failures: Iterable[FailureMode] | None = None,
    stuck_walk_rad_per_sqrt_s: float = 1e-3,
    surface_sensors: bool = False,
) -> tuple[HypothesisModel, ...]:
    """The healthy model first, then one per failure in ``failures``.

    Parameters
    ----------
    fc : FlightCondition
        Aircraft data of the flight condition flown.
    variant : OutputVariant
        STANDARD, or ROLL (the outputs of the roll maneuver).
    sensor_noise : str or None
        Sensor profile of ``config/disturbances.yaml`` giving R; None: perfect sensors (R at the floor).
    turbulence : Severity or str or None
        Dryden severity the gust states model; None: still air (no gust states).
    period_s : float
        Sampling period T (s).
    failures : iterable of FailureMode, optional
        The failure hypotheses; default every mode of :data:`~afti_fcs.core.failures.FAILURE_MODES`.
    stuck_walk_rad_per_sqrt_s : float
        Random-walk intensity (rad/sqrt(s)) of a jammed deflection's state.
    surface_sensors : bool
        Whether the measurement includes the six surface positions (their noise from the
        profile's ``surfaces`` section).

    Raises
    ------
    ConfigError
        A period or walk out of range, or two failures with the same name.
    """
    if not (np.isfinite(period_s) and period_s > 0.0):
        raise ConfigError(f"detector period_s must be > 0 s, found {period_s!r}")
    if not (np.isfinite(stuck_walk_rad_per_sqrt_s) and stuck_walk_rad_per_sqrt_s >= 0.0):
        raise ConfigError(f"stuck_walk_rad_per_sqrt_s must be >= 0, found {stuck_walk_rad_per_sqrt_s!r}")
    modes = tuple(FAILURE_MODES.values()) if failures is None else tuple(failures)
    names = [m.name for m in modes]
    if len(set(names)) != len(names) or HEALTHY in names:
        raise ConfigError(f"failure hypotheses must have distinct names other than '{HEALTHY}', found {names}")
    plant = AircraftPlant(fc, variant=variant)  # the healthy aircraft: a failure changes only the weights
    R = measurement_noise(sensor_noise, surface_sensors=surface_sensors)
    R.setflags(write=False)
    common = {
        "plant": plant,
        "gust": gust_model(fc, turbulence, period_s),
        "R": R,
        "period_s": period_s,
        "stuck_walk_rad_per_sqrt_s": stuck_walk_rad_per_sqrt_s,
    }
    return (_model(None, **common), *(_model(m, **common) for m in modes))
