"""The simulated aircraft: eight aircraft states, one actuator chain per physical surface.

Each of the seven effectors of :class:`Surface` has its own actuator:
the external part of Eq. 2-39, 72/(s+72) (MULTI Option #4, Ch. III-3), then the
in-plant lag 20/(s+20) whose state is the surface deflection; thrust has
1000/(s+1000) (the "approximately unity" external model of Ch. III-3) then
1/(s+1) (Ch. II-2). Optionally the surfaces use the fourth-order model of
Eq. 2-38, split the same way: 144.8 w^2/((s+144.8)(s^2+2 zeta w s+w^2)) then
20.2/(s+20.2). Position and no-load rate limits (Table 3-1) act on the last
lag, per physical surface.

State layout: ``[aircraft (8) | deflections (7) | pre-filter states]``.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from enum import Enum

import numpy as np
import scipy.signal

from afti_fcs.core.failures import FailureKind, FailureMode, floating
from afti_fcs.core.flight_conditions import FlightCondition
from afti_fcs.core.indices import (
    N_AIRCRAFT_STATES,
    N_SURFACES,
    SURFACE_LIMIT_CLASS,
    OutputVariant,
    Surface,
)
from afti_fcs.core.models import AircraftDynamics, aircraft_dynamics
from afti_fcs.core.turbulence import N_GUSTS, gust_input_matrices

_RAD = np.pi / 180.0


class ActuatorOrder(str, Enum):
    """Surface actuator model: Eq. 2-39 (second order) or Eq. 2-38 (fourth order)."""

    SECOND = "second"
    FOURTH = "fourth"


@dataclass(frozen=True)
class _Chain:
    """One actuator: pre-filter (Ap, Bp, Cp) with output a, then d_dot = pole (a - d)."""

    Ap: np.ndarray
    Bp: np.ndarray
    Cp: np.ndarray
    pole: float


def _chains(fc: FlightCondition, order: ActuatorOrder) -> list[_Chain]:
    c = fc.common
    chains = []
    for surface in Surface:
        if surface is Surface.THRUST or order is ActuatorOrder.SECOND:
            ext = c.thrust_external_pole if surface is Surface.THRUST else c.actuator_external_pole
            pole = c.thrust_plant_pole if surface is Surface.THRUST else c.actuator_plant_pole
            chains.append(_Chain(np.array([[-ext]]), np.array([[ext]]), np.array([[1.0]]), pole))
        else:
            slow, fast = c.fourth_order_poles
            w, zeta = c.fourth_order_omega_n, c.fourth_order_zeta
            num = [fast * w * w]
            den = np.polymul([1.0, fast], [1.0, 2.0 * zeta * w, w * w])
            Ap, Bp, Cp, _ = scipy.signal.tf2ss(num, den)
            chains.append(_Chain(Ap, Bp, Cp, slow))
    return chains


@dataclass(frozen=True)
class SurfaceLimits:
    """Per-surface position (rad) and rate (rad/s) limits; inf where none."""

    position_rad: np.ndarray
    rate_rad_s: np.ndarray

    @classmethod
    def from_table(cls, fc: FlightCondition) -> SurfaceLimits:
        """Table 3-1 limits for every physical surface (thrust unlimited)."""
        pos = np.full(N_SURFACES, np.inf)
        rate = np.full(N_SURFACES, np.inf)
        for surface, kind in SURFACE_LIMIT_CLASS.items():
            if kind is not None:
                pos[surface] = fc.common.limits[kind].position_deg * _RAD
                rate[surface] = fc.common.limits[kind].rate_deg_s * _RAD
        return cls(position_rad=pos, rate_rad_s=rate)


class AircraftPlant:
    """Continuous plant on physical surface commands, with optional limits.

    Parameters
    ----------
    fc : FlightCondition
        Aircraft data.
    variant : OutputVariant
        STANDARD, or ROLL (Y'_phi = 0, sixth output r - p alpha_T).
    actuator_order : ActuatorOrder
        Eq. 2-39 (default) or Eq. 2-38.
    limits : SurfaceLimits, optional
        Position and rate limits; None for the unlimited linear plant.
    """

    def __init__(
        self,
        fc: FlightCondition,
        *,
        variant: OutputVariant = OutputVariant.STANDARD,
        actuator_order: ActuatorOrder = ActuatorOrder.SECOND,
        limits: SurfaceLimits | None = None,
    ) -> None:
        self.fc = fc
        self.variant = variant
        self.actuator_order = actuator_order
        self.limits = limits
        self._chains = _chains(fc, actuator_order)
        self.n_prefilter = [ch.Ap.shape[0] for ch in self._chains]
        self.deflection_slice = slice(N_AIRCRAFT_STATES, N_AIRCRAFT_STATES + N_SURFACES)
        self.n_states = N_AIRCRAFT_STATES + N_SURFACES + sum(self.n_prefilter)
        self._actuator_A, self._actuator_B = self._actuator_matrices()
        E, self.gust_output_matrix = gust_input_matrices(fc, variant)
        self.gust_matrix = np.zeros((self.n_states, N_GUSTS))
        self.gust_matrix[:N_AIRCRAFT_STATES] = E
        self.gust = np.zeros(N_GUSTS)
        """The gust (u_g, v_g, w_g ft/s, p_g rad/s) acting now; the simulator holds one over each period."""
        self.set_failed(frozenset())

    def _actuator_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Linear actuator dynamics on [deflections | pre-filters], input: commands."""
        n_act = self.n_states - N_AIRCRAFT_STATES
        A = np.zeros((n_act, n_act))
        B = np.zeros((n_act, N_SURFACES))
        offset = N_SURFACES
        for i, ch in enumerate(self._chains):
            k = ch.Ap.shape[0]
            pre = slice(offset, offset + k)
            A[pre, pre] = ch.Ap
            B[pre, i] = ch.Bp[:, 0]
            A[i, pre] = ch.pole * ch.Cp[0]
            A[i, i] = -ch.pole
            offset += k
        return A, B

    @property
    def failed(self) -> frozenset[Surface]:
        """Surfaces that have failed, of any kind."""
        return frozenset(m.surface for m in self.failures)

    @property
    def floating(self) -> frozenset[Surface]:
        """Surfaces currently floating free (their deflection is not modelled)."""
        return self.aircraft.failed

    def set_failed(self, failed: Iterable[Surface | FailureMode]) -> None:
        """Apply ``failed`` from now on (a bare Surface floats); the state carries over unchanged.

        Floating zeroes the surface's force and moment; partial scales them by
        its effectiveness; stuck stops its actuator (the deflection's rate is
        zero, so it keeps the deflection it has now and that keeps acting).
        """
        modes = frozenset(floating(f) if isinstance(f, Surface) else f for f in failed)
        by_kind = {kind: [m for m in modes if m.kind is kind] for kind in FailureKind}
        self.failures: frozenset[FailureMode] = modes
        self.aircraft: AircraftDynamics = aircraft_dynamics(
            self.fc,
            variant=self.variant,
            failed=frozenset(m.surface for m in by_kind[FailureKind.FLOATING]),
            effectiveness={m.surface: m.effectiveness for m in by_kind[FailureKind.PARTIAL]},
        )
        n, n1 = self.n_states, N_AIRCRAFT_STATES
        A = np.zeros((n, n))
        A[:n1, :n1] = self.aircraft.A
        A[:n1, self.deflection_slice] = self.aircraft.B
        A[n1:, n1:] = self._actuator_A
        for m in by_kind[FailureKind.STUCK]:
            A[n1 + m.surface, :] = 0.0  # jammed: the deflection no longer moves
        B = np.zeros((n, N_SURFACES))
        B[n1:, :] = self._actuator_B
        self.A, self.B = A, B

    def deflections(self, x: np.ndarray) -> np.ndarray:
        """Physical deflections (rad; thrust dT) in state ``x``."""
        return x[..., self.deflection_slice]

    def sensed_surfaces(self, x: np.ndarray) -> np.ndarray:
        """What position sensors at the six surfaces' hinges read in state ``x`` (rad), before noise.

        A working, partial or stuck surface reads its deflection (a stuck one's is frozen).
        A floating one reads 0, its trim deflection: the thesis' floating tail makes no force
        or moment *perturbation* (its column of B is zeroed, A kept, Eq. 2-41), which in the
        linear model is exactly a tail held at trim. A physically free tail would trail at
        its zero-hinge-moment angle, moving with alpha and q; that needs hinge-moment
        derivatives the thesis does not give (docs/modelling_decisions.md).
        """
        d = np.array(self.deflections(x)[: Surface.THRUST], dtype=float)  # thrust has no position
        for s in self.floating:
            d[int(s)] = 0.0
        return d

    def dynamics(self, t: float, x: np.ndarray, command: np.ndarray) -> np.ndarray:
        """State derivative for the physical surface ``command`` (rad; thrust dT).

        Without limits this is A x + B command. With limits, each surface rate
        is clipped to its no-load rate and held at zero while the surface sits
        on a stop and is driven further into it.
        """
        xdot = self.A @ x + self.B @ command
        gusty = self.gust.any()
        if gusty:
            xdot = xdot + self.gust_matrix @ self.gust
        if self.limits is not None:
            rate = xdot[self.deflection_slice]
            rate = np.clip(rate, -self.limits.rate_rad_s, self.limits.rate_rad_s)
            d = self.deflections(x)
            pos = self.limits.position_rad
            stop = ((d >= pos) & (rate > 0.0)) | ((d <= -pos) & (rate < 0.0))
            rate = np.where(stop, 0.0, rate)
            xdot[self.deflection_slice] = rate
            n1 = N_AIRCRAFT_STATES
            xdot[:n1] = self.aircraft.A @ x[:n1] + self.aircraft.B @ d
            if gusty:
                xdot[:n1] += self.gust_matrix[:n1] @ self.gust
        return xdot

    def surface_rates(self, x: np.ndarray, command: np.ndarray) -> np.ndarray:
        """Surface rates (rad/s; dT/s for thrust) for state ``x`` under ``command``."""
        return self.dynamics(0.0, x, command)[self.deflection_slice]

    def measure(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return (y, x1_dot): the outputs and the aircraft state rates sensed.

        y = C x_ac + D delta in the thesis' units; x1_dot = A x_ac + B delta,
        plus the gust's E g and D_g g (:func:`~afti_fcs.core.turbulence.gust_input_matrices`).
        The controller forms w = y + M x1_dot from these (Eq. A-18).
        """
        n1 = N_AIRCRAFT_STATES
        xa, d = x[:n1], self.deflections(x)
        y = self.aircraft.C @ xa + self.aircraft.D @ d
        x1dot = self.aircraft.A @ xa + self.aircraft.B @ d
        if self.gust.any():
            y = y + self.gust_output_matrix @ self.gust
            x1dot = x1dot + self.gust_matrix[:n1] @ self.gust
        return y, x1dot

    def feedback_matrix(self, M: np.ndarray) -> np.ndarray:
        """Return F with w = y + M x1_dot = F x on this plant's state (Eq. A-18)."""
        n1 = N_AIRCRAFT_STATES
        F = np.zeros((self.aircraft.C.shape[0], self.n_states))
        F[:, :n1] = self.aircraft.C + M @ self.aircraft.A
        F[:, self.deflection_slice] = self.aircraft.D + M @ self.aircraft.B
        return F
