"""Porter's discrete PI law as a running controller (Eqs. A-5, A-6, A-17, A-18).

The same object runs in the batch simulator and in the ROS controller node, so
both fly exactly one control law.

Gains may carry an :class:`OutputPredictor` (:class:`PredictiveGains`, designed
by :mod:`afti_fcs.core.delay_design`): the law is then fed the predicted w at
the instant its command reaches the surfaces instead of the measured w. Plain
:class:`~afti_fcs.core.porter.PorterGains` fly the thesis' law unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import NamedTuple

import numpy as np

from afti_fcs.core.errors import DesignError, SimulationError
from afti_fcs.core.failures import FailureMode, floating
from afti_fcs.core.indices import N_AIRCRAFT_STATES, N_OUTPUTS, N_SURFACES, ModelKind, Surface
from afti_fcs.core.models import failure_mixing, mixing_matrix
from afti_fcs.core.porter import PorterGains

SWAP_TIME_EPS = 1e-9
"""A sample within this fraction of T of the reconfiguration time counts as reaching it."""


class IntegratorPolicy(str, Enum):
    """What happens to the integrator z when the gains are swapped.

    KEEP: z carries over, so u jumps by (1/T)(K1_new - K1_old) z.
    RESET: z = 0, the integral action restarts from nothing.
    BUMPLESS: z is remapped so the integral part of the command reaching the
    surfaces is continuous: K1_new z_new = G K1_old z_old, with G the map from
    the old controller outputs to the new ones (for healthy -> failed: the
    healthy mixing followed by picking the surviving surfaces); least squares
    when K1_new is singular.
    """

    KEEP = "keep"
    RESET = "reset"
    BUMPLESS = "bumpless"


def swap_output_map(failure: FailureMode) -> np.ndarray:
    """The healthy controller's outputs in the failed-model ones' terms (6 x 6), for a bumpless swap.

    After a floating or stuck surface the failed mixing picks out the survivors,
    so the map is that selection of the healthy mixing; a partial failure keeps
    the same pseudo-controls (identity).
    """
    healthy = mixing_matrix(ModelKind.HEALTHY)
    if failure.commandable:
        return np.eye(healthy.shape[1])
    return failure_mixing(failure).T @ healthy


class PorterController:
    """Discrete PI controller u(kT) = (1/T)[K0 e(kT) + K1 z(kT)].

    Parameters
    ----------
    gains : PorterGains
        Designed K0, K1 (and the M used to form w).
    """

    def __init__(self, gains: PorterGains) -> None:
        self.gains = gains
        self.z = np.zeros(gains.K0.shape[1])

    @property
    def period_s(self) -> float:
        """Sampling period T (s)."""
        return self.gains.parameters.sampling_time_s

    def feedback(self, y: np.ndarray, x1dot: np.ndarray) -> np.ndarray:
        """W = y + M x1_dot (Eq. A-18)."""
        return y + self.gains.M @ x1dot

    def step(self, v: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One sample: return (u, e) and advance z (Eq. A-6).

        Parameters
        ----------
        v : numpy.ndarray
            Command vector (thesis units).
        w : numpy.ndarray
            Fed-back signal y + M x1_dot.
        """
        if not (np.all(np.isfinite(v)) and np.all(np.isfinite(w))):
            raise SimulationError("controller input is not finite (NaN or inf in v or w)")
        T = self.period_s
        e = v - w
        u = (self.gains.K0 @ e + self.gains.K1 @ self.z) / T
        self.z = self.z + T * e
        return u, e

    def reconfigure(self, gains: PorterGains, policy: IntegratorPolicy, output_map: np.ndarray | None = None) -> None:
        """Swap to new gains, handling z by ``policy``.

        ``output_map`` (6 x 6) expresses the old controller outputs in the new
        ones' terms; it is used by BUMPLESS only (identity when None).
        """
        if policy is IntegratorPolicy.RESET:
            z = np.zeros_like(self.z)
        elif policy is IntegratorPolicy.BUMPLESS:
            G = np.eye(len(self.z)) if output_map is None else output_map
            z = np.linalg.lstsq(gains.K1, G @ self.gains.K1 @ self.z, rcond=None)[0]
        else:
            z = self.z.copy()
        self.gains = gains
        self.z = z


@dataclass(frozen=True)
class OutputPredictor:
    """Linear prediction of the fed-back signal w at kT + ``horizon_s`` from sample k.

    With a computation delay d the command computed at kT reaches the surfaces
    at kT + d; Porter's law assumes it acts at kT. The predictor feeds the law
    w_hat(k), the model's w at kT + horizon (= d), built from what the flight
    computer knows at kT: the measured w and x1_dot, the state s of its actuator
    model (the seven surface actuators, deflections and pre-filters, driven by
    the physical commands as they reach the surfaces) and the physical commands
    c(k-1) ... c(k-L) already computed::

        w_hat(k) = w(k) + Gx x1_dot(k) + Gs s(k) + sum_j P_j c(k-j)
        s(k+1)   = Phi_s s(k) + sum_{j>=0} Q_j c(k-j)

    Units: the thesis' (w in ft/s, g, rad/s; c in rad and dT).

    Attributes
    ----------
    horizon_s : float
        The delay the prediction spans (s).
    measured_gain : numpy.ndarray
        Gx, 6 x 8, on the measured aircraft state rates x1_dot.
    actuator_gain : numpy.ndarray
        Gs, 6 x n_s, on the actuator model's state.
    pending_gains : tuple of numpy.ndarray
        P_1 ... P_L, 6 x 7 each, on the commands c(k-1) ... c(k-L).
    actuator_transition : numpy.ndarray
        Phi_s, n_s x n_s.
    actuator_inputs : tuple of numpy.ndarray
        Q_0 ... Q_L, n_s x 7 each, on c(k) ... c(k-L).
    """

    horizon_s: float
    measured_gain: np.ndarray
    actuator_gain: np.ndarray
    pending_gains: tuple[np.ndarray, ...]
    actuator_transition: np.ndarray
    actuator_inputs: tuple[np.ndarray, ...]

    def __post_init__(self) -> None:
        n_s = self.actuator_transition.shape[0]
        expected = {
            "measured_gain": (self.measured_gain, (N_OUTPUTS, N_AIRCRAFT_STATES)),
            "actuator_gain": (self.actuator_gain, (N_OUTPUTS, n_s)),
            "actuator_transition": (self.actuator_transition, (n_s, n_s)),
        }
        expected.update({f"pending_gains[{j}]": (g, (N_OUTPUTS, N_SURFACES)) for j, g in enumerate(self.pending_gains)})
        expected.update({f"actuator_inputs[{j}]": (g, (n_s, N_SURFACES)) for j, g in enumerate(self.actuator_inputs)})
        for name, (matrix, shape) in expected.items():
            if np.shape(matrix) != shape:
                raise DesignError(f"output predictor {name} has shape {np.shape(matrix)}; expected {shape}")
        if len(self.actuator_inputs) != len(self.pending_gains) + 1:
            raise DesignError(
                f"output predictor has {len(self.actuator_inputs)} actuator inputs; expected "
                f"{len(self.pending_gains) + 1} (c(k) and one per pending gain)"
            )
        if not (np.isfinite(self.horizon_s) and self.horizon_s >= 0.0):
            raise DesignError(f"output predictor horizon must be >= 0 s, found {self.horizon_s!r}")

    @property
    def history_length(self) -> int:
        """L, the number of past commands the predictor remembers."""
        return len(self.pending_gains)

    @property
    def n_actuator_states(self) -> int:
        """n_s, the size of the actuator model's state."""
        return self.actuator_transition.shape[0]

    def compatible_with(self, other: OutputPredictor) -> bool:
        """Whether ``other`` can take over this predictor's memory (same horizon and actuator model)."""
        return (
            self.horizon_s == other.horizon_s
            and self.history_length == other.history_length
            and np.array_equal(self.actuator_transition, other.actuator_transition)
            and all(np.array_equal(a, b) for a, b in zip(self.actuator_inputs, other.actuator_inputs))
        )


@dataclass(frozen=True)
class PredictiveGains(PorterGains):
    """Porter gains flown on the predicted w of ``predictor`` (see :class:`OutputPredictor`)."""

    predictor: OutputPredictor


def predictor_of(gains: PorterGains | None) -> OutputPredictor | None:
    """The output predictor ``gains`` carry, or None for the thesis' law."""
    return gains.predictor if isinstance(gains, PredictiveGains) else None


class PredictorMemory:
    """What an :class:`OutputPredictor` remembers: its actuator model's state and the last L commands."""

    def __init__(self, predictor: OutputPredictor) -> None:
        self.actuator_state = np.zeros(predictor.n_actuator_states)
        self.past = np.zeros((predictor.history_length, N_SURFACES))  # row j-1: c(k-j)

    def predict(self, predictor: OutputPredictor, w: np.ndarray, x1dot: np.ndarray) -> np.ndarray:
        """w_hat(k) from the measured ``w`` and ``x1dot`` at kT (thesis units)."""
        w_hat = w + predictor.measured_gain @ x1dot + predictor.actuator_gain @ self.actuator_state
        for j, gain in enumerate(predictor.pending_gains):
            w_hat = w_hat + gain @ self.past[j]
        return w_hat

    def record(self, predictor: OutputPredictor, command: np.ndarray) -> None:
        """Advance the actuator model over the period and remember ``command`` = c(k)."""
        s = predictor.actuator_transition @ self.actuator_state + predictor.actuator_inputs[0] @ command
        for j, q in enumerate(predictor.actuator_inputs[1:]):
            s = s + q @ self.past[j]
        self.actuator_state = s
        if len(self.past):
            self.past = np.vstack([command, self.past[:-1]])


class _BegunSample(NamedTuple):
    """What :meth:`ReconfigurableController.command` computed, for :meth:`~ReconfigurableController.complete`."""

    t_s: float
    v: np.ndarray
    y: np.ndarray
    x1dot: np.ndarray
    command: np.ndarray
    reconfigured: bool


@dataclass(frozen=True)
class SampleOutput:
    """What one controller sample computes (thesis units).

    ``z`` is the integrator value used at this sample (before its update),
    ``command`` the seven physical surface commands (rad; thrust dT). ``w``
    is the measured y + M x1_dot; ``e`` = v - the w the law was fed, which is
    the predicted w_hat for gains with an :class:`OutputPredictor`.
    """

    u: np.ndarray
    e: np.ndarray
    w: np.ndarray
    z: np.ndarray
    command: np.ndarray
    active: ModelKind
    reconfigured: bool


class ReconfigurableController:
    """Porter's law with mixing and a scheduled swap to the failed-model gains.

    The batch simulator and the ROS controller node both fly this object, so a
    lockstep ROS run and a batch run compute the same numbers.

    Parameters
    ----------
    gains : PorterGains
        Gains of the model the run starts with.
    start : ModelKind
        HEALTHY or FAILED (the run starts with the surface already floating).
    failed_gains : PorterGains, optional
        Gains to swap to after a failure; None: no reconfiguration.
    failed_surface : Surface
        The surface the failed model leaves out (floating).
    policy : IntegratorPolicy
        What the swap does to z.
    failure : FailureMode, optional
        The failure the failed gains are designed for (overrides
        ``failed_surface``): it says how the controller's outputs map onto the
        surfaces after the swap (:func:`~afti_fcs.core.models.failure_mixing`).
    """

    def __init__(
        self,
        gains: PorterGains,
        *,
        start: ModelKind = ModelKind.HEALTHY,
        failed_gains: PorterGains | None = None,
        failed_surface: Surface = Surface.RIGHT_TAIL,
        policy: IntegratorPolicy = IntegratorPolicy.KEEP,
        failure: FailureMode | None = None,
    ) -> None:
        self.law = PorterController(gains)
        self.active = start
        self.failed_gains = failed_gains
        self.policy = policy
        self._aim(failure if failure is not None else floating(failed_surface))
        self.reconfiguration_time_s: float | None = None
        self.reconfigured_at_s: float | None = None
        self._memory: PredictorMemory | None = None
        self._memory_owner: OutputPredictor | None = None
        self._check_predictors(gains, failed_gains)
        self._command_map: np.ndarray | None = None  # F of command(), formed from the gains in use when needed
        self._open: _BegunSample | None = None  # the sample command() began and complete() ends

    @property
    def period_s(self) -> float:
        """Sampling period T (s)."""
        return self.law.period_s

    @property
    def gains(self) -> PorterGains:
        """The gains in use."""
        return self.law.gains

    @property
    def predictor_memory(self) -> PredictorMemory | None:
        """The output predictor's memory (None when neither gain set carries a predictor)."""
        return self._memory

    def _aim(self, failure: FailureMode) -> None:
        self._command_map = None  # first: the mixing changes below
        self.failure = failure
        self.failed_surface = failure.surface
        self._mix = {ModelKind.HEALTHY: mixing_matrix(ModelKind.HEALTHY), ModelKind.FAILED: failure_mixing(failure)}

    def retarget(self, failed_gains: PorterGains | None, failure: Surface | FailureMode) -> None:
        """Reconfigure, when due, to ``failed_gains`` for ``failure`` instead (a bare Surface floats).

        z and the schedule are kept.
        """
        self._check_predictors(self.law.gains, failed_gains)
        self.failed_gains = failed_gains
        self._aim(floating(failure) if isinstance(failure, Surface) else failure)

    def _check_predictors(self, gains: PorterGains, failed_gains: PorterGains | None) -> None:
        """Set up the predictor memory; both gain sets' predictors must share it (horizon, actuator model)."""
        predictors = [p for p in (predictor_of(gains), predictor_of(failed_gains)) if p is not None]
        if not predictors:
            return
        owner = self._memory_owner or predictors[0]
        for p in predictors:
            if not owner.compatible_with(p):
                raise DesignError(
                    "the healthy and failed gains carry output predictors of different horizons or actuator "
                    f"models ({owner.horizon_s} s and {p.horizon_s} s); one memory must serve both"
                )
        if self._memory is None:
            self._memory, self._memory_owner = PredictorMemory(owner), owner
            self._command_map = None  # its signal now carries the memory

    def schedule_reconfiguration(self, time_s: float) -> None:
        """Swap gains at the first sample at or after ``time_s`` (no-op without failed gains)."""
        if self.failed_gains is None or self.active is ModelKind.FAILED:
            return
        if self.reconfiguration_time_s is None or time_s < self.reconfiguration_time_s:
            self.reconfiguration_time_s = time_s

    def reconfiguration_due(self, t_s: float) -> bool:
        """Whether the sample at ``t_s`` is the one that must use the failed-model gains first."""
        if self.reconfiguration_time_s is None or self.active is ModelKind.FAILED:
            return False
        return t_s >= self.reconfiguration_time_s - SWAP_TIME_EPS * self.period_s

    def reconfigure_now(self, t_s: float) -> None:
        """Swap to the failed-model gains before computing the sample at ``t_s``."""
        assert self.failed_gains is not None  # reconfiguration_due checked it
        self.law.reconfigure(self.failed_gains, self.policy, swap_output_map(self.failure))
        self.active = ModelKind.FAILED
        self.reconfigured_at_s = t_s
        self._command_map = None

    def _form_command_map(self) -> np.ndarray:
        """F with c(k) = F [v, y, x1_dot, s, c(k-1) ... c(k-L), z] for the gains in use (thesis units).

        Eqs. A-5, A-6 and A-18 and the mixing in one map: c = Mix (K0 (v - w_fed) + K1 z) / T,
        where w_fed = y + M x1_dot, and for gains with an :class:`OutputPredictor` also
        + Gx x1_dot + Gs s + sum_j P_j c(k-j). F is 7 x (6 + 6 + 8 + n_s + 7 L + 6); s and the
        past commands are there only with a predictor memory (their columns zero for gains
        without a predictor), else F is 7 x 26.
        """
        gains = self.law.gains
        on_e = self._mix[self.active] @ gains.K0 / self.period_s
        on_z = self._mix[self.active] @ gains.K1 / self.period_s
        predictor = predictor_of(gains)
        blocks = [on_e, -on_e, -on_e @ gains.M]
        if self._memory is not None and predictor is None:
            blocks.append(np.zeros((N_SURFACES, self._memory.actuator_state.size + self._memory.past.size)))
        elif self._memory is not None:
            blocks[2] = -on_e @ (gains.M + predictor.measured_gain)
            blocks += [-on_e @ predictor.actuator_gain, *(-on_e @ p for p in predictor.pending_gains)]
        blocks.append(on_z)
        return np.hstack(blocks)

    def command(self, t_s: float, v: np.ndarray, y: np.ndarray, x1dot: np.ndarray) -> np.ndarray:
        """Begin the sample at ``t_s``: swap gains if due and return the seven surface commands (rad; dT).

        The commands come first, from one product with the map of :meth:`_form_command_map`
        (a flight computer's output waits for nothing else); :meth:`complete` then computes
        the rest of the sample and advances the integrator and the predictor. Thesis units.

        Raises
        ------
        SimulationError
            An input is not finite or of the wrong size, or the last sample was not completed.
        """
        if self._open is not None:
            raise SimulationError(f"sample at {self._open.t_s:.3f} s begun but not completed")
        if (len(v), len(y), len(x1dot)) != (N_OUTPUTS, N_OUTPUTS, N_AIRCRAFT_STATES):
            raise SimulationError(
                f"controller inputs of sizes {len(v)}, {len(y)}, {len(x1dot)} (v, y, x1_dot); "
                f"expected {N_OUTPUTS}, {N_OUTPUTS}, {N_AIRCRAFT_STATES}"
            )
        reconfigured = self.reconfiguration_due(t_s)
        if reconfigured:
            self.reconfigure_now(t_s)
        if self._command_map is None:
            self._command_map = self._form_command_map()
        memory = self._memory
        state = (memory.actuator_state, memory.past.ravel(), self.law.z) if memory is not None else (self.law.z,)
        signal = np.concatenate((v, y, x1dot, *state))
        if not np.isfinite(signal).all():
            raise SimulationError("controller input is not finite (NaN or inf in v, y, x1_dot or the law's state)")
        command = self._command_map @ signal
        self._open = _BegunSample(t_s, v, y, x1dot, command, reconfigured)  # held by reference until complete()
        return command

    def complete(self) -> SampleOutput:
        """End the sample :meth:`command` began: u, e and w, then advance z (Eq. A-6) and the predictor.

        Thesis units; the output's ``command`` is the very array :meth:`command` returned.
        """
        if self._open is None:
            raise SimulationError("complete() without a sample begun by command()")
        _t_s, v, y, x1dot, command, reconfigured = self._open
        self._open = None
        w = self.law.feedback(y, x1dot)
        z = self.law.z.copy()
        predictor = predictor_of(self.law.gains)
        fed = w
        if self._memory is not None and predictor is not None:
            fed = self._memory.predict(predictor, w, np.asarray(x1dot, dtype=float))
        u, e = self.law.step(np.asarray(v, dtype=float), fed)
        if self._memory is not None:
            self._memory.record(predictor or self._memory_owner, command)
        return SampleOutput(u=u, e=e, w=w, z=z, command=command, active=self.active, reconfigured=reconfigured)

    def sample(self, t_s: float, v: np.ndarray, y: np.ndarray, x1dot: np.ndarray) -> SampleOutput:
        """One sample at ``t_s``: swap gains if due, the surface commands, then u and e (command, then complete)."""
        self.command(t_s, v, y, x1dot)
        return self.complete()
