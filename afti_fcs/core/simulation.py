"""Sampled-data closed loop: continuous aircraft, zero-order hold, Porter's law at kT.

Between samples the plant is advanced either by its exact ZOH discretisation
(linear plant, scipy) or, once position/rate limits make the plant nonlinear,
piecewise: exact between the instants where a limit starts or stops acting
(:mod:`~afti_fcs.core.limited_integration`). A failure can
happen mid-run: the right tail floats free at the failure time (the state
carries over), and the controller swaps to the failed-model gains at the first
sample at or after failure time + detection delay.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import Protocol

import numpy as np

from afti_fcs.core.controller import IntegratorPolicy, ReconfigurableController
from afti_fcs.core.disturbances import STILL_AIR, Disturbances
from afti_fcs.core.errors import ConfigError, DesignError, SimulationError, UnknownNameError
from afti_fcs.core.failures import FailureKind, FailureMode, failure_for_surface
from afti_fcs.core.flight_conditions import FlightCondition
from afti_fcs.core.indices import N_AIRCRAFT_STATES, ModelKind, OutputVariant, Surface
from afti_fcs.core.limited_integration import integrate_limited
from afti_fcs.core.models import control_names
from afti_fcs.core.plant import ActuatorOrder, AircraftPlant, SurfaceLimits
from afti_fcs.core.porter import PorterGains, zoh
from afti_fcs.core.sensors import N_SURFACE_SENSORS

_DEG = 180.0 / np.pi


class Integration(str, Enum):
    """How the plant is advanced between samples."""

    EXACT = "exact"
    FINE = "fine"


BATCH_MAX_DURATION_S = 3600.0
"""Longest batch run (s): an hour, 2-3 orders of magnitude beyond the thesis' runs (6-15 s), whose every
sample is kept in memory (about 100 MB at 50 Hz); 1e12 s asked for petabytes."""


@dataclass(frozen=True)
class SimulationOptions:
    """Options of one closed-loop run.

    Attributes
    ----------
    duration_s : float
        Length of the run (s).
    limits : bool
        Apply Table 3-1 position and rate limits per physical surface.
    actuator_order : ActuatorOrder
        Eq. 2-39 (second order, default) or Eq. 2-38 (fourth order).
    integration : Integration or None
        EXACT or FINE; None picks EXACT unless limits are on.
    failure_time_s : float or None
        When the right tail fails in a run that starts healthy.
    detection_delay_s : float
        Time from the failure to the gain swap (s).
    integrator_policy : IntegratorPolicy
        What the swap does to z.
    failed_surface : Surface
        The surface that fails.
    failure_kind : FailureKind
        How it fails: floating (the thesis), stuck or partial.
    failure_effectiveness : float or None
        The effectiveness a partial failure leaves (fraction; None: the mode's
        default, :data:`~afti_fcs.core.failures.PARTIAL_EFFECTIVENESS`).
    disturbances : Disturbances
        Turbulence and sensor noise (seeded); still air and perfect sensors by default.
    computation_delay_s : float
        When the command computed from sample k reaches the surfaces: at
        kT + computation_delay_s (s). 0 is the thesis' assumption (Appendix A);
        T is a frame-synchronous flight computer (outputs at the next frame).
    """

    duration_s: float
    limits: bool = False
    actuator_order: ActuatorOrder = ActuatorOrder.SECOND
    integration: Integration | None = None
    failure_time_s: float | None = None
    detection_delay_s: float = 0.0
    integrator_policy: IntegratorPolicy = IntegratorPolicy.KEEP
    failed_surface: Surface = Surface.RIGHT_TAIL
    computation_delay_s: float = 0.0
    failure_kind: FailureKind = FailureKind.FLOATING
    failure_effectiveness: float | None = None
    disturbances: Disturbances = STILL_AIR

    def __post_init__(self) -> None:
        if not (np.isfinite(self.computation_delay_s) and self.computation_delay_s >= 0.0):
            raise SimulationError(f"computation delay must be >= 0 s, found {self.computation_delay_s!r}")
        if not (np.isfinite(self.duration_s) and 0.0 < self.duration_s <= BATCH_MAX_DURATION_S):
            top = BATCH_MAX_DURATION_S
            raise SimulationError(f"duration must be > 0 s and <= {top:g} s, found {self.duration_s!r}")
        if self.detection_delay_s < 0.0 or not np.isfinite(self.detection_delay_s):
            raise SimulationError(f"detection delay must be >= 0 s, found {self.detection_delay_s!r}")
        if self.failure_time_s is not None and not (np.isfinite(self.failure_time_s) and self.failure_time_s >= 0):
            raise SimulationError(f"failure time must be >= 0 s, found {self.failure_time_s!r}")
        if self.limits and self.integration is Integration.EXACT:
            raise SimulationError("surface limits make the plant nonlinear: use the fine-step integrator")
        try:
            self.failure  # noqa: B018 - checks the surface, kind and effectiveness go together
        except (ConfigError, UnknownNameError) as exc:
            raise SimulationError(str(exc)) from None

    @property
    def failure(self) -> FailureMode:
        """The failure this run flies (or would fly, with no failure time)."""
        mode = failure_for_surface(self.failed_surface.label, self.failure_kind)
        if self.failure_effectiveness is not None:
            mode = mode.with_effectiveness(self.failure_effectiveness)
        return mode

    @property
    def resolved_integration(self) -> Integration:
        """The integration actually used."""
        if self.integration is not None:
            return self.integration
        return Integration.FINE if self.limits else Integration.EXACT


@dataclass(frozen=True)
class SimulationResult:
    """Time histories at the sample instants t_k = kT, k = 0..N.

    Units are the thesis': states in rad, ft/s, rad/s; y, v, w, e in ft/s, g,
    rad/s; ``u`` the controller outputs (rad; thrust dT); ``deflection`` and
    ``rate`` per physical surface in rad and rad/s (thrust: dT, 1/s), NaN
    for a surface floating free. ``active`` names the gain set used at each
    sample (``healthy`` or ``failed``). ``y`` and ``x`` are the true outputs and
    states; ``y_measured`` and ``x1dot_measured`` what the sensors gave the
    controller (equal to the true ones without sensor noise), ``surface_measured``
    what position sensors at the six surfaces would read (rad; a floating surface
    reads its trim, 0: :meth:`~afti_fcs.core.plant.AircraftPlant.sensed_surfaces`),
    with the profile's surface noise; only a detector built with surface sensors
    reads it. ``gust`` the
    turbulence held over each period (u_g, v_g, w_g ft/s, p_g rad/s; zeros in
    still air). ``info`` says how the run was flown:
    ``gains`` (model -> :class:`~afti_fcs.core.porter.PorterGains` used),
    ``failed_surface``, ``detection_delay_s``, ``integrator_policy``.
    """

    t_s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    v: np.ndarray
    w: np.ndarray
    e: np.ndarray
    z: np.ndarray
    u: np.ndarray
    command: np.ndarray
    deflection: np.ndarray
    rate: np.ndarray
    active: np.ndarray
    control_names: dict[str, tuple[str, ...]]
    variant: OutputVariant
    failure_time_s: float | None = None
    reconfiguration_time_s: float | None = None
    info: dict[str, object] = field(default_factory=dict)
    y_measured: np.ndarray | None = None
    x1dot_measured: np.ndarray | None = None
    gust: np.ndarray | None = None
    surface_measured: np.ndarray | None = None

    @property
    def deflection_deg(self) -> np.ndarray:
        """Surface deflections in deg (thrust column stays dT)."""
        out = self.deflection * _DEG
        out[:, Surface.THRUST] = self.deflection[:, Surface.THRUST]
        return out

    @property
    def rate_deg_s(self) -> np.ndarray:
        """Surface rates in deg/s (thrust column stays dT/s)."""
        out = self.rate * _DEG
        out[:, Surface.THRUST] = self.rate[:, Surface.THRUST]
        return out


CommandFunction = Callable[[float], np.ndarray]


class DetectorStepLike(Protocol):
    """What a failure detector's update returns (:class:`afti_fcs.core.detection.DetectorStep`)."""

    evidence: dict[str, float]
    detection: object | None  # has ``failure`` (FailureMode), ``time_s`` and ``confidence``


class FailureDetectorLike(Protocol):
    """A failure detector the simulator can fly in the loop (:mod:`afti_fcs.core.detection`)."""

    def update(
        self, k: int, y: np.ndarray, x1dot: np.ndarray, command: np.ndarray, surfaces: np.ndarray | None = None
    ) -> DetectorStepLike:
        """Sample k: its measurement (thesis units), the surface command computed from it, the surface sensors (rad)."""
        ...


def delay_split(delay_s: float, period_s: float) -> tuple[int, float]:
    """``delay_s`` as n whole periods and a fraction f in [0, T): d = n T + f (s)."""
    if not (np.isfinite(delay_s) and delay_s >= 0.0):
        raise SimulationError(f"computation delay must be finite and >= 0 s, found {delay_s!r}")
    n = int(np.floor(delay_s / period_s + 1e-9))
    f = delay_s - n * period_s
    return n, (0.0 if f < 1e-9 * period_s else f)


def closed_loop_matrix(
    plant: AircraftPlant, gains: PorterGains, mixing: np.ndarray, *, delay_s: float = 0.0
) -> np.ndarray:
    """Transition matrix of the complete sampled-data loop on [x_plant, z] (and past commands with a delay).

    x(k+1) = Phi x + Psi mix u, u = (1/T)(K0 (v - F x) + K1 z),
    z(k+1) = z + T (v - F x); the plant includes the external actuator lags.
    With a computation/transport delay d = n T + f (0 <= f < T), u(k) reaches
    the surfaces at kT + d: over period k, u(k-n-1) acts on [0, f) and u(k-n)
    on [f, T), so x(k+1) = Phi x + e^{A(T-f)} Psi(f) mix u(k-n-1) + Psi(T-f) mix u(k-n),
    and the state carries the commands u(k-1) ... u(k-L) still to act
    (L = n + 1 when f > 0, else n). d = T is the frame-synchronous flight
    computer: the command computed from sample k acts from sample k + 1.
    """
    T = gains.parameters.sampling_time_s
    n, f = delay_split(delay_s, T)
    phi, psi = zoh(plant.A, plant.B, T)
    F = plant.feedback_matrix(gains.M)
    m = gains.K0.shape[1]
    nx = phi.shape[0]
    ku_x, ku_z = -gains.K0 @ F / T, gains.K1 / T
    # What acts during the period, by lag j (u(k-j)): the part after the switch, then the part before it.
    acting: dict[int, np.ndarray] = {}
    if f == 0.0:
        acting[n] = psi @ mixing
    else:
        phi_rest, psi_rest = zoh(plant.A, plant.B, T - f)
        _, psi_delay = zoh(plant.A, plant.B, f)
        acting[n] = psi_rest @ mixing
        acting[n + 1] = phi_rest @ psi_delay @ mixing
    lags = max(acting)  # past commands the state must remember
    size = nx + m + lags * m
    A = np.zeros((size, size))
    A[:nx, :nx] = phi
    for j, G in acting.items():
        if j == 0:  # the command of this very sample: u(k) = ku_x x + ku_z z
            A[:nx, :nx] += G @ ku_x
            A[:nx, nx : nx + m] += G @ ku_z
        else:
            col = nx + m + (j - 1) * m
            A[:nx, col : col + m] += G
    A[nx : nx + m, :nx] = -T * F
    A[nx : nx + m, nx : nx + m] = np.eye(m)
    if lags:
        A[nx + m : nx + 2 * m, :nx] = ku_x  # u(k) becomes the next u(k-1)
        A[nx + m : nx + 2 * m, nx : nx + m] = ku_z
        for j in range(2, lags + 1):  # u(k-j+1) becomes the next u(k-j)
            row, col = nx + m + (j - 1) * m, nx + m + (j - 2) * m
            A[row : row + m, col : col + m] = np.eye(m)
    return A


def critical_delay_s(
    plant: AircraftPlant,
    gains: PorterGains,
    mixing: np.ndarray,
    *,
    max_delay_s: float | None = None,
    resolution_s: float = 1e-5,
) -> float:
    """The smallest sensor-to-surface delay (s) that makes the sampled-data loop unstable.

    Porter's high-gain law assumes the command reaches the surfaces at the
    sampling instant (Appendix A); a distributed loop adds transport and
    compute time, a frame-synchronous flight computer a whole period T. The
    delay is scanned from 0 in steps of T/20 up to ``max_delay_s`` (default 3 T)
    for the first unstable loop (spectral radius, z = 1 modes excluded, at or
    above 1), then bisected; ``max_delay_s`` if none is unstable.
    """
    T = gains.parameters.sampling_time_s
    top = 3.0 * T if max_delay_s is None else max_delay_s

    def stable(d: float) -> bool:
        return loop_stability(closed_loop_matrix(plant, gains, mixing, delay_s=d)).spectral_radius < 1.0

    if not stable(0.0):
        return 0.0
    lo = 0.0
    for hi in np.linspace(0.0, top, int(round(top / (T / 20.0))) + 1)[1:]:
        if not stable(hi):
            break
        lo = hi
    else:
        return top
    while hi - lo > resolution_s:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return hi


NEUTRAL_TOLERANCE = 1e-4
"""Distance from z = 1 within which a closed-loop eigenvalue counts as neutral."""


@dataclass(frozen=True)
class LoopStability:
    """Eigenvalue summary of a sampled-data closed loop.

    The AFTI/F-16 plants have four transmission zeros at the origin (theta, phi
    and the steady alpha and beta offsets, Eslinger Ch. III-2), which no output
    feedback moves: with integral action they leave closed-loop eigenvalues at
    z = 1 (up to four). ``spectral_radius`` is the largest modulus of the other
    eigenvalues, ``neutral`` how many sit at z = 1.
    """

    spectral_radius: float
    neutral: int
    eigenvalues: np.ndarray

    @property
    def stable(self) -> bool:
        """All non-neutral modes inside the unit circle, at most four neutral."""
        return self.spectral_radius < 1.0 and self.neutral <= 4


def loop_stability(matrix: np.ndarray) -> LoopStability:
    """Classify the eigenvalues of a closed-loop transition matrix.

    The z = 1 eigenvalues are defective (Jordan blocks), which LAPACK splits
    by up to eps^(1/k) for a block of size k, ~1e-4 here; so "neutral" means
    within :data:`NEUTRAL_TOLERANCE` of 1. A mode that close to 1 has a time
    constant above T/1e-4 = 200 s: it is the thesis' kinematic drift, not a
    maneuver-time dynamic.
    """
    eig = np.linalg.eigvals(matrix)
    neutral = np.abs(eig - 1.0) < NEUTRAL_TOLERANCE
    rest = np.abs(eig[~neutral])
    return LoopStability(
        spectral_radius=float(rest.max()) if rest.size else 0.0,
        neutral=int(neutral.sum()),
        eigenvalues=eig,
    )


FAILURE_TIME_EPS = 1e-9
"""Sample instants within this fraction of T of an event count as coinciding with it."""


def failure_in_period(failure_time_s: float, t0: float, t1: float, period_s: float) -> bool:
    """Whether a failure at ``failure_time_s`` happens during the hold [t0, t1)."""
    eps = FAILURE_TIME_EPS * period_s
    return t0 - eps <= failure_time_s < t1 - eps


class PlantStepper:
    """Advances the plant over [t0, t1] with a held command (the batch and ROS plants share it).

    EXACT is the ZOH transition matrix of the linear plant. FINE (needed once
    limits make the plant nonlinear) takes the exact ZOH solution where it is
    valid, i.e. where no surface reaches a position or rate limit: it checks
    the exact solution at :data:`LIMIT_CHECKS` points across the step and,
    only if a limit is touched, integrates that step on the limited dynamics
    (:func:`~afti_fcs.core.limited_integration.integrate_limited`: exact
    between switches, about 1-6 ms a period, which the real-time plant needs).
    """

    LIMIT_CHECKS = 4
    LIMIT_MARGIN = 1.0 - 1e-9
    """A surface within this fraction of a limit counts as on it (the exact step is then not trusted)."""

    def __init__(self, plant: AircraftPlant, method: Integration) -> None:
        self.plant = plant
        self.method = method
        self._cache: dict[tuple[object, ...], tuple[np.ndarray, np.ndarray]] = {}

    def _zoh(self, dt: float, *, gust: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """(Phi, Psi) over ``dt`` on the command, or on the gust (``gust``: Psi of the gust matrix E)."""
        key = (self.plant.failures, round(dt, 12), gust)
        if key not in self._cache:
            if len(self._cache) >= 64:  # real time steps by arbitrary dt: keep the cache bounded
                self._cache.clear()
            self._cache[key] = zoh(self.plant.A, self.plant.gust_matrix if gust else self.plant.B, dt)
        return self._cache[key]

    def _linear_step(self, x: np.ndarray, cmd: np.ndarray, dt: float) -> np.ndarray:
        """The exact ZOH step over ``dt``: the command and the plant's gust held."""
        phi, psi = self._zoh(dt)
        y = phi @ x + psi @ cmd
        if self.plant.gust.any():
            y = y + self._zoh(dt, gust=True)[1] @ self.plant.gust
        return y

    def _within_limits(self, x: np.ndarray, cmd: np.ndarray) -> bool:
        """No surface at or beyond a position limit, none at its rate limit (margin 1e-9)."""
        limits = self.plant.limits
        if limits is None:
            return True
        d = self.plant.deflections(x)
        rate = (self.plant.A @ x + self.plant.B @ cmd)[self.plant.deflection_slice]
        margin = self.LIMIT_MARGIN
        return bool(
            np.all(np.abs(d) < limits.position_rad * margin) and np.all(np.abs(rate) < limits.rate_rad_s * margin)
        )

    def _exact_if_unlimited(self, x: np.ndarray, cmd: np.ndarray, dt: float) -> np.ndarray | None:
        """The exact ZOH state after ``dt`` if no limit is touched on the way, else None."""
        if not self._within_limits(x, cmd):
            return None
        y = x
        for _ in range(self.LIMIT_CHECKS):
            y = self._linear_step(y, cmd, dt / self.LIMIT_CHECKS)
            if not self._within_limits(y, cmd):
                return None
        return y

    def advance(self, x: np.ndarray, cmd: np.ndarray, t0: float, t1: float) -> np.ndarray:
        """State at ``t1`` from ``x`` at ``t0`` with ``cmd`` held (exact ZOH; piecewise exact where limits act)."""
        dt = t1 - t0
        if dt <= 0.0:
            return x
        if self.method is Integration.EXACT:
            return self._linear_step(x, cmd, dt)
        exact = self._exact_if_unlimited(x, cmd, dt)
        if exact is not None:
            return exact
        return self._integrate_limited(x, cmd, t0, t1)

    def _integrate_limited(self, x: np.ndarray, cmd: np.ndarray, t0: float, t1: float) -> np.ndarray:
        """The limited dynamics, exactly: affine between the switches of the limits (:mod:`.limited_integration`)."""
        return integrate_limited(self.plant, x, cmd, t0, t1)

    def advance_across_failure(
        self,
        x: np.ndarray,
        cmd: np.ndarray,
        t0: float,
        t1: float,
        failure_time_s: float,
        failed: frozenset[Surface | FailureMode],
    ) -> np.ndarray:
        """Advance over [t0, t1] with ``failed`` applied from ``failure_time_s`` (state carries over)."""
        x = self.advance(x, cmd, t0, failure_time_s)
        self.plant.set_failed(failed)
        return self.advance(x, cmd, failure_time_s, t1)

    def advance_period(
        self,
        x: np.ndarray,
        held: np.ndarray,
        cmd: np.ndarray,
        t0: float,
        t1: float,
        *,
        switch_s: float,
        failure: tuple[float, frozenset[Surface | FailureMode]] | None = None,
    ) -> np.ndarray:
        """Advance over [t0, t1]: ``held`` until ``switch_s``, ``cmd`` from then on; a failure inside it applied.

        ``switch_s`` is when the new command reaches the surfaces (t0 + the
        computation delay; at or after t1: ``held`` throughout). ``failure`` is
        (time, surfaces) of a surface failure inside [t0, t1), or None.
        """
        switch = min(max(switch_s, t0), t1)
        failure_s = None if failure is None else min(max(failure[0], t0), t1)
        x_t, t = x, t0
        for boundary in sorted({switch, t1} | ({failure_s} if failure_s is not None else set())):
            x_t = self.advance(x_t, held if t < switch else cmd, t, boundary)
            t = boundary
            if failure is not None and boundary == failure_s:
                self.plant.set_failed(failure[1])
        return x_t


class CommandDelayLine:
    """Commands on their way to the surfaces: the one computed from sample k arrives at kT + delay.

    The batch simulator and the ROS plant share it, so a lockstep run applies
    every command at the same instant as the batch run. Before the first
    command arrives the surfaces hold ``initial`` (trim: zero perturbation).

    Parameters
    ----------
    delay_s : float
        Computation delay d >= 0 (s): 0 the thesis' assumption, T a frame-synchronous flight computer.
    period_s : float
        Sampling period T (s).
    initial : numpy.ndarray
        The command acting before any computed one arrives.
    """

    def __init__(self, delay_s: float, period_s: float, initial: np.ndarray) -> None:
        delay_split(delay_s, period_s)  # checks the delay
        self.delay_s = float(delay_s)
        self.period_s = float(period_s)
        self.acting = np.asarray(initial, dtype=float)
        self._pending: list[tuple[float, np.ndarray]] = []

    def _eps(self) -> float:
        return FAILURE_TIME_EPS * self.period_s

    def push(self, sample_time_s: float, command: np.ndarray) -> None:
        """The command computed from the sample at ``sample_time_s``; it arrives ``delay_s`` later."""
        self._pending.append((sample_time_s + self.delay_s, np.asarray(command, dtype=float)))

    def acting_at(self, t_s: float) -> np.ndarray:
        """The command at the surfaces at ``t_s`` (every command due by then has arrived)."""
        while self._pending and self._pending[0][0] <= t_s + self._eps():
            self.acting = self._pending.pop(0)[1]
        return self.acting

    def advance(
        self,
        stepper: PlantStepper,
        x: np.ndarray,
        t0: float,
        t1: float,
        *,
        failure: tuple[float, frozenset[Surface]] | None = None,
    ) -> np.ndarray:
        """The state at ``t1`` from ``x`` at ``t0``: the acting command, switched when one arrives inside.

        Commands arrive T apart, so at most one arrives inside a period.
        """
        held = self.acting_at(t0)
        if self._pending and self._pending[0][0] < t1 - self._eps():
            arrives_s, command = self._pending.pop(0)
            self.acting = command
            return stepper.advance_period(x, held, command, t0, t1, switch_s=arrives_s, failure=failure)
        return stepper.advance_period(x, held, held, t0, t1, switch_s=t1, failure=failure)


def plant_surfaces(plant: AircraftPlant, x: np.ndarray, command: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Deflections and rates of the seven effectors (rad, rad/s); NaN for a floating surface."""
    deflection = np.array(plant.deflections(x), dtype=float)
    rate = plant.surface_rates(x, command)
    for s in plant.floating:
        deflection[s] = rate[s] = np.nan  # floating: deflection not modelled
    return deflection, rate


def _control_names(failure: FailureMode) -> dict[str, tuple[str, ...]]:
    """Names of the controller's outputs before and after ``failure``."""
    healthy = control_names(ModelKind.HEALTHY)
    return {
        ModelKind.HEALTHY.value: healthy,
        ModelKind.FAILED.value: healthy if failure.commandable else control_names(ModelKind.FAILED, failure.surface),
    }


def simulate(
    fc: FlightCondition,
    command: CommandFunction,
    gains: PorterGains,
    *,
    kind: ModelKind,
    options: SimulationOptions,
    variant: OutputVariant = OutputVariant.STANDARD,
    failed_gains: PorterGains | None = None,
    detector: FailureDetectorLike | None = None,
    gains_for: Callable[[FailureMode], PorterGains] | None = None,
) -> SimulationResult:
    """Fly the sampled-data closed loop.

    Parameters
    ----------
    fc : FlightCondition
        Aircraft data.
    command : callable
        v(t): command vector (thesis units) at time t (s).
    gains : PorterGains
        Gains of the model the run starts with.
    kind : ModelKind
        HEALTHY (start healthy, optionally fail mid-run) or FAILED (failed from t = 0).
    options : SimulationOptions
        Duration, limits, integration, failure timing.
    variant : OutputVariant
        STANDARD or ROLL.
    failed_gains : PorterGains, optional
        Gains to reconfigure to after a mid-run failure; without them the
        healthy gains stay (no reconfiguration).
    detector : FailureDetectorLike, optional
        Reconfigure on this detector's word instead of the oracle's
        (failure time + detection delay): it sees each sample's measurement
        and command; a failure it declares at sample k is flown from sample
        k + 1 on, with the gains ``gains_for`` designs for the failure it names
        (none: no reconfiguration). Its evidence and detection go to ``info``.
    gains_for : callable, optional
        FailureMode -> the gains for it (with a detector).
    """
    T = gains.parameters.sampling_time_s
    n_steps = int(round(options.duration_s / T))
    limits = SurfaceLimits.from_table(fc) if options.limits else None
    plant = AircraftPlant(fc, variant=variant, actuator_order=options.actuator_order, limits=limits)
    failure_set = frozenset({options.failure})
    failure_time = None
    if kind is ModelKind.FAILED:
        plant.set_failed(failure_set)
    elif options.failure_time_s is not None:
        failure_time = options.failure_time_s
    controller = ReconfigurableController(
        gains,
        start=kind,
        failed_gains=failed_gains,
        failure=options.failure,
        policy=options.integrator_policy,
    )
    if failure_time is not None and detector is None:
        controller.schedule_reconfiguration(failure_time + options.detection_delay_s)
    detection = None
    evidence: list[dict[str, float]] = []
    stepper = PlantStepper(plant, options.resolved_integration)

    n = n_steps + 1
    rec = {name: np.zeros((n, 6)) for name in ("y", "v", "w", "e", "z", "u")}
    xs = np.zeros((n, N_AIRCRAFT_STATES))
    cmds = np.zeros((n, 7))
    defl = np.zeros((n, 7))
    rates = np.zeros((n, 7))
    active_log = np.empty(n, dtype=object)
    x = np.zeros(plant.n_states)
    line = CommandDelayLine(options.computation_delay_s, T, np.zeros(7))
    gusts = options.disturbances.gusts(fc, n, period_s=T)
    sensors = options.disturbances.noise_source()
    y_meas, x1dot_meas = np.zeros((n, 6)), np.zeros((n, N_AIRCRAFT_STATES))
    surf_meas = np.zeros((n, N_SURFACE_SENSORS))
    for k in range(n):
        t = k * T
        plant.gust = gusts[k]  # held over [kT, (k+1)T); sensed from t_k on
        y, x1dot = plant.measure(x)
        y_meas[k], x1dot_meas[k] = (y, x1dot) if sensors is None else sensors.corrupt(k, y, x1dot)
        sensed = plant.sensed_surfaces(x)
        surf_meas[k] = sensed if sensors is None else sensors.corrupt_surfaces(k, sensed)
        v = np.asarray(command(t), dtype=float)
        out = controller.sample(t, v, y_meas[k], x1dot_meas[k])
        for name, value in (("y", y), ("v", v), ("w", out.w), ("e", out.e), ("z", out.z), ("u", out.u)):
            rec[name][k] = value
        xs[k] = x[:N_AIRCRAFT_STATES]
        cmds[k] = out.command
        if detector is not None:
            step = detector.update(k, y_meas[k], x1dot_meas[k], out.command, surf_meas[k])
            evidence.append(step.evidence)
            if detection is None and step.detection is not None:
                detection = step.detection
                if gains_for is not None:  # from the next sample: the detector speaks after this command
                    try:
                        controller.retarget(gains_for(detection.failure), detection.failure)
                        controller.schedule_reconfiguration((k + 1) * T)
                    except DesignError:  # e.g. a stuck throttle: nothing to swap to, the gains stay
                        pass
        line.push(t, out.command)
        defl[k], rates[k] = plant_surfaces(plant, x, line.acting_at(t))
        active_log[k] = out.active.value
        if k == n - 1:
            break
        t_next = (k + 1) * T
        failure = None
        if failure_time is not None and not plant.failed and failure_in_period(failure_time, t, t_next, T):
            failure = (failure_time, failure_set)
        x = line.advance(stepper, x, t, t_next, failure=failure)
        if not np.all(np.isfinite(x)):
            raise SimulationError(f"the state left the finite range at t = {t_next:.2f} s (unstable loop)")
    reconfigured_at = controller.reconfigured_at_s
    return SimulationResult(
        t_s=np.arange(n) * T,
        x=xs,
        command=cmds,
        deflection=defl,
        rate=rates,
        active=active_log,
        control_names=_control_names(options.failure),
        variant=variant,
        failure_time_s=failure_time if kind is ModelKind.HEALTHY else 0.0,
        reconfiguration_time_s=reconfigured_at,
        info={
            "gains": {
                kind.value: gains,
                **({ModelKind.FAILED.value: controller.failed_gains} if controller.failed_gains else {}),
            },
            "designed_for": controller.failure,  # the failure the failed gains are for (the detector's, if one)
            "failed_surface": options.failed_surface,
            "failure": options.failure,
            "detection_delay_s": options.detection_delay_s,
            "integrator_policy": options.integrator_policy,
            "computation_delay_s": options.computation_delay_s,
            "disturbances": options.disturbances,
            **({"detection": detection, "evidence": evidence} if detector is not None else {}),
        },
        y_measured=y_meas,
        x1dot_measured=x1dot_meas,
        gust=gusts,
        surface_measured=surf_meas,
        **rec,
    )
