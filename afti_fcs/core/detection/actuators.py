"""The surfaces as the flight computer can know them without position sensors: its own actuator model.

The actuators are driven only by the commands, which the flight computer computed, so
their deflections are known without sensing them (analytical redundancy): the detector
runs the same actuator chains as :class:`~afti_fcs.core.plant.AircraftPlant` (the
72/(s+72) external part, then the 20/(s+20) lag whose state is the deflection, Eq. 2-39;
or the fourth-order chains of Eq. 2-38 when the plant flies them; thrust 1000/(s+1000)
then 1/(s+1)) from the command history, with the Table 3-1 position and rate limits
when the run flies them.

Per period k it gives what the aircraft-state recursion needs: the deflections at the
sample, and each surface's contribution to the aircraft state at the next sample::

    c_j[k] = int_0^T e^{A (T - s)} B_j delta_j(t_k + s) ds         (8-vector, surface j)

so the aircraft state obeys x[k+1] = e^{A T} x[k] + sum_j c_j[k] + (gust). A failure
changes which contributions act: floating j drops c_j, partial scales it, a jam
replaces it by the frozen deflection's Gamma_j delta_j(theta).

Integration mirrors :class:`~afti_fcs.core.simulation.PlantStepper`: the exact ZOH
solution where no limit is touched (checked at the same points), else RK45 (rtol 1e-9)
on the limited actuator dynamics with the contributions integrated alongside. With a
computation delay d = n T + f the period splits at f, where the new command arrives.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.integrate

from afti_fcs.core.errors import SimulationError
from afti_fcs.core.flight_conditions import FlightCondition
from afti_fcs.core.indices import N_AIRCRAFT_STATES, N_SURFACES, OutputVariant
from afti_fcs.core.plant import ActuatorOrder, AircraftPlant, SurfaceLimits
from afti_fcs.core.porter import zoh
from afti_fcs.core.simulation import PlantStepper, delay_split

_N1 = N_AIRCRAFT_STATES


@dataclass(frozen=True, eq=False)
class PeriodInputs:
    """What the surfaces do over one period, as the aircraft-state recursion needs it.

    Attributes
    ----------
    deflection : numpy.ndarray
        (7,) deflections at the sample t_k (rad; thrust dT).
    contribution : numpy.ndarray
        (8, 7) column j: c_j[k], surface j's contribution to the aircraft state at t_{k+1}.
    """

    deflection: np.ndarray
    contribution: np.ndarray


class ActuatorModel:
    """The detector's copy of the seven actuator chains, stepped by the command history.

    Parameters
    ----------
    fc : FlightCondition
        Aircraft and actuator data.
    variant : OutputVariant
        STANDARD or ROLL (the aircraft matrix the contributions go through).
    period_s : float
        Sampling period T (s).
    computation_delay_s : float
        d >= 0 (s): the command of sample k acts from t_k + d.
    limits : SurfaceLimits or None
        Position and rate limits (Table 3-1), or None for the linear actuators.
    actuator_order : ActuatorOrder
        The actuator chains: Eq. 2-39 (second order, the thesis' and the default) or Eq. 2-38.
    """

    def __init__(
        self,
        fc: FlightCondition,
        *,
        variant: OutputVariant = OutputVariant.STANDARD,
        period_s: float,
        computation_delay_s: float = 0.0,
        limits: SurfaceLimits | None = None,
        actuator_order: ActuatorOrder = ActuatorOrder.SECOND,
    ) -> None:
        plant = AircraftPlant(fc, variant=variant, limits=limits, actuator_order=actuator_order)
        self.plant = plant
        self.period_s = float(period_s)
        self.limits = limits
        self.n_lags, self._switch_s = _lags(period_s, computation_delay_s)
        n = plant.n_states
        self._act = slice(_N1, n)
        self._n_act = n - _N1
        # Which surface each actuator state belongs to: its deflection, then its pre-filter states.
        owner = list(range(N_SURFACES))
        for j, k in enumerate(plant.n_prefilter):
            owner += [j] * k
        self._group = np.zeros((self._n_act, N_SURFACES))
        self._group[np.arange(self._n_act), owner] = 1.0
        self._A_act = plant.A[self._act, self._act]
        self._B_act = plant.B[self._act]
        self._A_ac = plant.aircraft.A
        self._B_ac = plant.aircraft.B
        unlimited = np.full(N_SURFACES, np.inf)
        self._position_rad = unlimited if limits is None else limits.position_rad
        self._rate_rad_s = unlimited if limits is None else limits.rate_rad_s
        self._cache: dict[float, tuple[np.ndarray, np.ndarray]] = {}
        self.history = np.zeros((self.n_lags, N_SURFACES))
        """Row lag: u[k - lag], the commands still to act (zeros, trim, before the first)."""
        self.reset()

    def reset(self) -> None:
        """Back to trim: every actuator state zero, no command yet."""
        self._x = np.zeros(self._n_act)
        self.history[:] = 0.0

    @property
    def deflection(self) -> np.ndarray:
        """(7,) deflections now (rad; thrust dT)."""
        return self._x[:N_SURFACES].copy()

    def _zoh(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        key = round(dt, 12)
        if key not in self._cache:
            self._cache[key] = zoh(self.plant.A, self.plant.B, dt)
        return self._cache[key]

    def _segment(self, x_act: np.ndarray, u: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(actuator state after dt, (8, 7) contributions over dt) with ``u`` held."""
        if self.limits is None or self._unlimited(x_act, u, dt):
            phi, psi = self._zoh(dt)
            x_next = phi[self._act, self._act] @ x_act + psi[self._act] @ u
            contribution = (phi[:_N1, self._act] * x_act[None, :]) @ self._group + psi[:_N1] * u[None, :]
            return x_next, contribution
        return self._integrate(x_act, u, dt)

    def _within_limits(self, x_act: np.ndarray, u: np.ndarray) -> bool:
        d = x_act[:N_SURFACES]
        rate = (self._A_act @ x_act + self._B_act @ u)[:N_SURFACES]
        margin = PlantStepper.LIMIT_MARGIN
        return bool(
            np.all(np.abs(d) < self._position_rad * margin) and np.all(np.abs(rate) < self._rate_rad_s * margin)
        )

    def _unlimited(self, x_act: np.ndarray, u: np.ndarray, dt: float) -> bool:
        """The plant stepper's test: no limit touched at its check points along the exact solution."""
        if not self._within_limits(x_act, u):
            return False
        checks = PlantStepper.LIMIT_CHECKS
        phi, psi = self._zoh(dt / checks)
        x = x_act
        for _ in range(checks):
            x = phi[self._act, self._act] @ x + psi[self._act] @ u
            if not self._within_limits(x, u):
                return False
        return True

    def _integrate(self, x_act: np.ndarray, u: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """RK45 on the limited actuators (as :meth:`AircraftPlant.dynamics`), contributions alongside."""
        n_act = self._n_act
        pos, rate_max = self._position_rad, self._rate_rad_s

        def rhs(_t: float, y: np.ndarray) -> np.ndarray:
            xa = y[:n_act]
            xdot = self._A_act @ xa + self._B_act @ u
            d = xa[:N_SURFACES]
            rate = np.clip(xdot[:N_SURFACES], -rate_max, rate_max)
            stop = ((d >= pos) & (rate > 0.0)) | ((d <= -pos) & (rate < 0.0))
            xdot[:N_SURFACES] = np.where(stop, 0.0, rate)
            c = y[n_act:].reshape(_N1, N_SURFACES)
            cdot = self._A_ac @ c + self._B_ac * d[None, :]
            return np.concatenate([xdot, cdot.reshape(-1)])

        y0 = np.concatenate([x_act, np.zeros(_N1 * N_SURFACES)])
        sol = scipy.integrate.solve_ivp(rhs, (0.0, dt), y0, method="RK45", rtol=1e-9, atol=1e-12)
        if not sol.success:
            raise SimulationError(f"the detector's actuator model failed to integrate: {sol.message}")
        y = sol.y[:, -1]
        return y[:n_act], y[n_act:].reshape(_N1, N_SURFACES)

    def step(self, command: np.ndarray) -> PeriodInputs:
        """Record u[k] and advance over period k; the deflections returned are those at t_k."""
        self.history = np.roll(self.history, 1, axis=0)
        self.history[0] = command
        deflection = self.deflection
        n = self.n_lags - (2 if self._switch_s > 0.0 else 1)  # whole periods of delay
        T = self.period_s
        if self._switch_s == 0.0:
            self._x, contribution = self._segment(self._x, self.history[n], T)
        else:
            f = self._switch_s
            x_f, c_first = self._segment(self._x, self.history[n + 1], f)
            self._x, c_rest = self._segment(x_f, self.history[n], T - f)
            contribution = self._zoh(T - f)[0][:_N1, :_N1] @ c_first + c_rest
        return PeriodInputs(deflection=deflection, contribution=contribution)


def _lags(period_s: float, delay_s: float) -> tuple[int, float]:
    """(commands to remember, time f (s) into each period at which the new one arrives)."""
    n, f = delay_split(delay_s, period_s)
    return n + (2 if f > 0.0 else 1), f
