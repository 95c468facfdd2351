"""Many closed-loop runs stepped together: numpy over the scenario axis.

:func:`simulate` flies one scenario sample by sample in Python; sweeps fly tens
of thousands. :func:`simulate_batch` flies the same sampled-data loop for a
batch of scenarios at once: each period is one stacked matrix-vector product
per stage (measure, control, advance) over every scenario, each with its own
aircraft, gains, failure, swap, integrator policy, computation delay, gusts and
sensor noise. The plant step is the same exact ZOH map the scalar
:class:`~afti_fcs.core.simulation.PlantStepper` takes (its sub-steps where
limits are on), written as one matrix on [x, held command, new command, gust].

Two things are not linear and go through the scalar stepper, scenario by
scenario, for that one period only, so they are handled exactly as
:func:`simulate` handles them: the period in which a surface fails (the plant
changes mid-period) and, with Table 3-1 limits on, a period in which a surface
touches a position or rate limit at one of the stepper's check points (there
the stepper integrates the limited dynamics piecewise). Every other period is
the vectorised linear step.

Scope: the thesis' law (plain :class:`~afti_fcs.core.porter.PorterGains`; gains
with an output predictor are refused) with the oracle's reconfiguration at
failure time + detection delay. A detector in the loop is :func:`simulate`'s
job. Results equal :func:`~afti_fcs.core.runs.simulate_case` within 1e-9
(test/core/test_batch_simulation.py).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache, lru_cache

import numpy as np

from afti_fcs.core.cases import Case, load_case
from afti_fcs.core.controller import SWAP_TIME_EPS, IntegratorPolicy, PredictiveGains, swap_output_map
from afti_fcs.core.disturbances import Disturbances
from afti_fcs.core.errors import SimulationError
from afti_fcs.core.failures import FailureMode
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import N_AIRCRAFT_STATES, N_OUTPUTS, N_SURFACES, ModelKind, OutputVariant
from afti_fcs.core.maneuvers import Command
from afti_fcs.core.models import MEASUREMENT_MATRIX, design_plant, failure_mixing, mixing_matrix
from afti_fcs.core.plant import ActuatorOrder, AircraftPlant, SurfaceLimits
from afti_fcs.core.porter import PorterGains, design, zoh
from afti_fcs.core.runs import default_duration_s
from afti_fcs.core.sensors import load_sensor_noise, quantise
from afti_fcs.core.simulation import (
    FAILURE_TIME_EPS,
    Integration,
    PlantStepper,
    SimulationOptions,
    SimulationResult,
    _control_names,
    delay_split,
    failure_in_period,
)
from afti_fcs.core.turbulence import N_GUSTS

_N_MEAS = N_OUTPUTS + N_AIRCRAFT_STATES  # [y (6) | x1_dot (8)]


@dataclass(frozen=True)
class Scenario:
    """One run of a batch: a thesis case flown with ``options``.

    ``gains`` and ``failed_gains`` replace the case's own designs (the thesis'
    gains for the run's model and, after a mid-run failure, for the failed twin
    designed for ``options.failure``), as in :func:`~afti_fcs.core.runs.simulate_case`.
    """

    case: Case
    options: SimulationOptions
    gains: PorterGains | None = None
    failed_gains: PorterGains | None = None

    @classmethod
    def of(cls, case: Case, **options: object) -> Scenario:
        """``case`` with :class:`SimulationOptions` ``options`` (duration: the case's default)."""
        options.setdefault("duration_s", default_duration_s(case.command))
        return cls(case, SimulationOptions(**options))  # type: ignore[arg-type]


_HEALTHY_MIXING = mixing_matrix(ModelKind.HEALTHY)
_failure_mixing = cache(failure_mixing)


@cache
def thesis_gains(flight_condition: str, maneuver: str, kind: ModelKind, failure: FailureMode | None) -> PorterGains:
    """The thesis design (Eq. 3-3's M) of a case, the failed model designed for ``failure``.

    Cached: a sweep flies each case's gains in thousands of scenarios.
    """
    case = load_case(flight_condition, maneuver, kind)
    fc = load_flight_condition(flight_condition)
    plant = design_plant(fc, case.kind, variant=case.variant, failure=failure if kind is ModelKind.FAILED else None)
    return design(plant.model, case.parameters, MEASUREMENT_MATRIX)


@dataclass(frozen=True)
class _PlantMatrices:
    """One plant state (healthy or failed) of one aircraft, as the vectorised step needs it."""

    measure: np.ndarray  # (14, n): [y; x1_dot] = measure @ x
    measure_gust: np.ndarray  # (14, 4)
    rates: np.ndarray  # (7, n + 7): surface rates = rates @ [x; acting command] (before limits)
    floating: np.ndarray  # (7,) bool: surfaces whose deflection is not modelled


@cache
def _plant(fc_name: str, variant: OutputVariant, order: ActuatorOrder, limits: bool) -> AircraftPlant:
    """A scalar plant for the periods the scalar stepper flies (its failures set before each use)."""
    fc = load_flight_condition(fc_name)
    return AircraftPlant(
        fc, variant=variant, actuator_order=order, limits=SurfaceLimits.from_table(fc) if limits else None
    )


@cache
def _stepper(
    fc_name: str, variant: OutputVariant, order: ActuatorOrder, limits: bool, method: Integration
) -> PlantStepper:
    return PlantStepper(_plant(fc_name, variant, order, limits), method)


@cache
def _plant_matrices(
    fc_name: str, variant: OutputVariant, order: ActuatorOrder, failures: frozenset[FailureMode]
) -> _PlantMatrices:
    plant = AircraftPlant(load_flight_condition(fc_name), variant=variant, actuator_order=order)
    plant.set_failed(failures)
    n1, n = N_AIRCRAFT_STATES, plant.n_states
    ac = plant.aircraft
    measure = np.zeros((_N_MEAS, n))
    measure[:N_OUTPUTS, :n1], measure[:N_OUTPUTS, plant.deflection_slice] = ac.C, ac.D
    measure[N_OUTPUTS:, :n1], measure[N_OUTPUTS:, plant.deflection_slice] = ac.A, ac.B
    measure_gust = np.vstack([plant.gust_output_matrix, plant.gust_matrix[:n1]])
    rates = np.hstack([plant.A[plant.deflection_slice], plant.B[plant.deflection_slice]])
    floating = np.zeros(N_SURFACES, dtype=bool)
    floating[list(plant.floating)] = True
    return _PlantMatrices(measure, measure_gust, rates, floating)


@cache
def _period_matrices(
    fc_name: str,
    variant: OutputVariant,
    order: ActuatorOrder,
    failures: frozenset[FailureMode],
    period_s: float,
    switch_s: float,
    substeps: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The period's step and its limit check points as linear maps of p = [x; held; new; gust].

    The held command acts on [0, switch_s), the new one on [switch_s, T) (one
    piece when switch_s is 0). Each piece is taken in ``substeps`` equal exact
    ZOH steps, as :class:`~afti_fcs.core.simulation.PlantStepper` does (1: EXACT,
    LIMIT_CHECKS: FINE). Returns ``step`` (n, n + 18), x(k+1) = step @ p, and
    ``checks`` (points * 14, n + 18): deflections (7) and rates (7) at the start
    of each piece and after each of its sub-steps, what the stepper compares
    with the limits.
    """
    plant = _plant(fc_name, variant, order, False)
    plant.set_failed(failures)
    A, B, E = plant.A, plant.B, plant.gust_matrix
    n, m = plant.n_states, N_SURFACES
    size = n + 2 * m + N_GUSTS
    held = np.zeros((m, size))
    held[:, n : n + m] = np.eye(m)
    new = np.zeros((m, size))
    new[:, n + m : n + 2 * m] = np.eye(m)
    gust = np.zeros((N_GUSTS, size))
    gust[:, n + 2 * m :] = np.eye(N_GUSTS)
    pieces = [(period_s, new)] if switch_s == 0.0 else [(switch_s, held), (period_s - switch_s, new)]
    state = np.eye(n, size)
    checks = []
    d = plant.deflection_slice
    for dt, command in pieces:
        phi, psi = zoh(A, B, dt / substeps)
        _, psi_gust = zoh(A, E, dt / substeps)
        checks.append(np.vstack([state[d], A[d] @ state + B[d] @ command]))
        for _ in range(substeps):
            state = phi @ state + psi @ command + psi_gust @ gust
            checks.append(np.vstack([state[d], A[d] @ state + B[d] @ command]))
    return state, np.vstack(checks)


@dataclass
class BatchResult:
    """Time histories of a batch, scenario axis first, at t_k = kT for k < ``n_samples[i]``.

    Arrays have shape (scenarios, samples, ...) with samples the longest run's;
    a run's samples past its own ``n_samples`` are not part of it. Units and
    meanings are :class:`~afti_fcs.core.simulation.SimulationResult`'s;
    ``failed_gains_active`` is True where the failed-model gains flew.
    ``reconfiguration_time_s`` is NaN for a run that never swapped;
    ``error`` names why a run stopped (the state left the finite range), None
    for a completed run.
    """

    scenarios: tuple[Scenario, ...]
    period_s: float
    n_samples: np.ndarray
    x: np.ndarray
    y: np.ndarray
    y_measured: np.ndarray
    x1dot_measured: np.ndarray
    v: np.ndarray
    w: np.ndarray
    e: np.ndarray
    z: np.ndarray
    u: np.ndarray
    command: np.ndarray
    deflection: np.ndarray
    rate: np.ndarray
    gust: np.ndarray
    failed_gains_active: np.ndarray
    reconfiguration_time_s: np.ndarray
    error: list[str | None]
    gains: list[dict[str, PorterGains]]

    def __len__(self) -> int:
        return len(self.scenarios)

    @property
    def t_s(self) -> np.ndarray:
        """Sample instants of the longest run (s)."""
        return np.arange(self.x.shape[1]) * self.period_s

    def result(self, i: int) -> SimulationResult:
        """Run ``i`` as the :class:`SimulationResult` :func:`simulate` returns for it."""
        if self.error[i] is not None:
            raise SimulationError(self.error[i])
        sc, n = self.scenarios[i], int(self.n_samples[i])
        opts = sc.options
        failure_time = opts.failure_time_s if sc.case.kind is ModelKind.HEALTHY else 0.0
        reconfigured = float(self.reconfiguration_time_s[i])
        return SimulationResult(
            t_s=np.arange(n) * self.period_s,
            x=self.x[i, :n],
            y=self.y[i, :n],
            v=self.v[i, :n],
            w=self.w[i, :n],
            e=self.e[i, :n],
            z=self.z[i, :n],
            u=self.u[i, :n],
            command=self.command[i, :n],
            deflection=self.deflection[i, :n],
            rate=self.rate[i, :n],
            active=np.where(
                self.failed_gains_active[i, :n],
                ModelKind.FAILED.value,
                ModelKind.HEALTHY.value,
            ).astype(object),
            control_names=_control_names(opts.failure),
            variant=sc.case.variant,
            failure_time_s=failure_time,
            reconfiguration_time_s=None if np.isnan(reconfigured) else reconfigured,
            info={
                "gains": self.gains[i],
                "designed_for": opts.failure,
                "failed_surface": opts.failed_surface,
                "failure": opts.failure,
                "detection_delay_s": opts.detection_delay_s,
                "integrator_policy": opts.integrator_policy,
                "computation_delay_s": opts.computation_delay_s,
                "disturbances": opts.disturbances,
            },
            y_measured=self.y_measured[i, :n],
            x1dot_measured=self.x1dot_measured[i, :n],
            gust=self.gust[i, :n],
        )


def _matvec(matrices: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """Row-wise matrices[i] @ vectors[i]: (S, r, c) x (S, c) -> (S, r)."""
    return np.matmul(matrices, vectors[:, :, None])[:, :, 0]


def _first_sample_at_or_after(time_s: float, period_s: float, eps: float) -> int:
    """The first k with kT >= time_s - eps T (the controller's and the failure's coincidence rule)."""
    k = max(int(np.floor(time_s / period_s)) - 1, 0)
    while k * period_s < time_s - eps * period_s:
        k += 1
    return k


class _Run:
    """One scenario's fixed data for the batch: its models, events and disturbances."""

    def __init__(self, scenario: Scenario, n_samples: int) -> None:
        case, opts = scenario.case, scenario.options
        self.scenario = scenario
        self.fc_name = case.flight_condition
        self.variant = case.variant
        self.order = opts.actuator_order
        self.limits = opts.limits
        self.integration = opts.resolved_integration
        self.substeps = PlantStepper.LIMIT_CHECKS if self.integration is Integration.FINE else 1
        self.failure = failure = opts.failure  # a property that builds the mode: once
        T = case.parameters.sampling_time_s
        self.period_s = T
        self.n_samples = int(round(opts.duration_s / T)) + 1
        self.policy = opts.integrator_policy
        start_failed = case.kind is ModelKind.FAILED
        self.start_failures = frozenset({failure}) if start_failed else frozenset()
        gains = scenario.gains or thesis_gains(
            case.flight_condition, case.maneuver, case.kind, failure if start_failed else None
        )
        oracle = not start_failed and opts.failure_time_s is not None
        failed_gains = scenario.failed_gains
        if oracle and failed_gains is None:
            failed_gains = thesis_gains(case.flight_condition, case.maneuver, ModelKind.FAILED, failure)
        for g in (gains, failed_gains):
            if isinstance(g, PredictiveGains):
                raise SimulationError(
                    "the batch simulator flies the thesis' law: gains with an output predictor need simulate()"
                )
            if g is not None and g.parameters.sampling_time_s != T:
                raise SimulationError(f"gains sampled at {g.parameters.sampling_time_s} s for a case sampled at {T} s")
        self.gains, self.failed_gains = gains, failed_gains
        self.failed_mixing = _failure_mixing(failure)
        self.start_mixing = self.failed_mixing if start_failed else _HEALTHY_MIXING
        self._loops: dict[tuple[object, ...], _Loop] = {}
        # events: the period the surface fails in, the sample the gains swap at
        self.failure_period = None
        self.fails_on_sample = False
        self.swap_sample = None
        if oracle:
            ft = float(opts.failure_time_s)
            k = _first_sample_at_or_after(ft, T, FAILURE_TIME_EPS) - 1
            while k < self.n_samples - 1 and not failure_in_period(ft, k * T, (k + 1) * T, T):
                k += 1
            self.failure_period = max(k, 0) if k < self.n_samples - 1 else None
            # on the sample (within the coincidence rule): the whole period flies the failed plant
            self.fails_on_sample = self.failure_period is not None and abs(ft - self.failure_period * T) <= (
                FAILURE_TIME_EPS * T
            )
            if failed_gains is not None:
                self.swap_sample = _first_sample_at_or_after(ft + opts.detection_delay_s, T, SWAP_TIME_EPS)
        self.lag, fraction = delay_split(opts.computation_delay_s, T)
        self.switch_s = round(fraction, 12)
        self.delay_s = opts.computation_delay_s
        self.gusts = opts.disturbances.gusts(load_flight_condition(self.fc_name), n_samples, period_s=T)
        self.noise = _noise(opts.disturbances, n_samples)

    def period(self, failures: frozenset[FailureMode]) -> tuple[np.ndarray, np.ndarray]:
        return _period_matrices(
            self.fc_name, self.variant, self.order, failures, self.period_s, self.switch_s, self.substeps
        )

    def plant(self, failures: frozenset[FailureMode]) -> _PlantMatrices:
        return _plant_matrices(self.fc_name, self.variant, self.order, failures)

    def loop(self, plant_failed: bool, swapped: bool, layout: _Layout, *, failing: bool = False) -> _Loop:
        """The loop with the plant failed or as it started, with the failed-model gains or the starting ones.

        ``failing``: the period the failure starts on its sample (measured as started, stepped failed).
        """
        key = (plant_failed, swapped, failing, layout)
        loop = self._loops.get(key)
        if loop is None:
            failures = frozenset({self.failure}) if plant_failed else self.start_failures
            stepped = frozenset({self.failure}) if failing else None
            if swapped:
                loop = _loop(self, failures, self.failed_gains, self.failed_mixing, layout, stepped)
            else:
                loop = _loop(self, failures, self.gains, self.start_mixing, layout, stepped)
            self._loops[key] = loop
        return loop


def _noise(disturbances: Disturbances, n_samples: int) -> tuple[np.ndarray, ...] | None:
    """(std, bias, quantum, unit normals (n, 14)) of the run's sensors, None for perfect ones."""
    source = disturbances.noise_source()
    if source is None:
        return None
    nz = load_sensor_noise(disturbances.sensor_noise)
    return (
        np.concatenate([nz.std_y, nz.std_x1dot]),
        np.concatenate([nz.bias_y, nz.bias_x1dot]),
        np.concatenate([nz.quantum_y, nz.quantum_x1dot]),
        source.standard_normals(0, n_samples),
    )


@dataclass(frozen=True)
class _Layout:
    """Where things sit in the loop state s = [x | z | c(k-1) ... c(k-L)] and in q = [s | v | gust | sensor].

    A batch in still air with perfect sensors leaves the gust and sensor parts
    out of q (they would only multiply zeros).
    """

    n: int  # plant states
    history: int  # L, the past commands s carries (the longest of the batch)
    disturbed: bool  # q has the gust and sensor parts

    def __post_init__(self) -> None:
        size = self.n + N_OUTPUTS + self.history * N_SURFACES
        v = slice(size, size + N_OUTPUTS)
        gust = slice(v.stop, v.stop + (N_GUSTS if self.disturbed else 0))
        sensor = slice(gust.stop, gust.stop + (_N_MEAS if self.disturbed else 0))
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "v", v)
        object.__setattr__(self, "gust", gust)
        object.__setattr__(self, "sensor", sensor)  # what the sensors add to [y; x1_dot]: bias, noise, rounding
        object.__setattr__(self, "width", sensor.stop)
        object.__setattr__(self, "z", slice(self.n, self.n + N_OUTPUTS))

    def past(self, j: int) -> slice:
        """c(k - j), j = 1..L."""
        start = self.n + N_OUTPUTS + (j - 1) * N_SURFACES
        return slice(start, start + N_SURFACES)

    def pick(self, part: slice, size: int | None = None) -> np.ndarray:
        """The rows of the identity that select ``part`` of q (zero rows when q leaves it out)."""
        out = np.zeros((size if size is not None else part.stop - part.start, self.width))
        out[: part.stop - part.start, part] = np.eye(part.stop - part.start)
        return out


@dataclass(frozen=True)
class _Loop:
    """One scenario's loop in one phase (plant healthy or failed, healthy or failed gains), as maps of q.

    ``transition`` gives s(k+1) = transition @ q(k); the others give, from q(k),
    the sensed [y; x1_dot] (``sensed``), the commands acting over the period
    (``held`` before the switch, ``new`` after it), the limit check points
    (``checks``, with limits on) and the recorded signals (``signals``).
    """

    transition: np.ndarray
    sensed: np.ndarray
    held: np.ndarray
    new: np.ndarray
    checks: np.ndarray | None
    signals: np.ndarray  # the recorded signals of sample k, stacked as _SIGNALS says
    floating: np.ndarray  # (7,) bool: surfaces whose deflection is not modelled


def _loop(
    run: _Run,
    failures: frozenset[FailureMode],
    gains: PorterGains,
    mixing: np.ndarray,
    layout: _Layout,
    step_failures: frozenset[FailureMode] | None = None,
) -> _Loop:
    """The closed loop of ``run`` with this plant state and these gains (see :class:`_Loop`).

    ``step_failures``: the plant state of the period's step when it differs from the
    sampled one (a failure at the sample instant: measured healthy, stepped failed).
    """
    step_failures = failures if step_failures is None else step_failures
    key = (run.fc_name, run.variant, run.order, failures, step_failures, id(gains), mixing.tobytes(), run.lag)
    key += (run.switch_s, run.substeps, run.limits, layout)
    hit = _LOOPS.get(key)
    if hit is not None and hit[0] is gains:
        return hit[1]
    n, m, T = layout.n, N_SURFACES, run.period_s
    pm = run.plant(failures)
    X, Z, V = (layout.pick(part) for part in (slice(0, n), layout.z, layout.v))
    G = layout.pick(layout.gust, N_GUSTS)
    sensed = pm.measure @ X + pm.measure_gust @ G + layout.pick(layout.sensor, _N_MEAS)
    feedback = np.hstack([np.eye(N_OUTPUTS), gains.M])  # w = y + M x1_dot (Eq. A-18)
    error = V - feedback @ sensed
    law = np.hstack([gains.K0, gains.K1]) / T  # u = (K0 e + K1 z) / T (Eq. A-17)
    controls = law @ np.vstack([error, Z])
    command = mixing @ controls
    past = [layout.pick(layout.past(j)) for j in range(1, layout.history + 1)]
    zero = np.zeros((m, layout.width))
    new = command if run.lag == 0 else past[run.lag - 1]
    held = past[run.lag] if run.switch_s > 0.0 else zero
    step, checks = run.period(step_failures)
    p = np.vstack([X, held, new, G])  # the step's input [x; held; new; gust]
    rows = [step @ p, Z + T * error]
    if layout.history:
        rows += [command] + past[:-1]
    acting = held if run.switch_s > 0.0 else new  # at the surfaces at t_k (CommandDelayLine.acting_at)
    loop = _Loop(
        transition=np.vstack(rows),
        sensed=sensed,
        held=held,
        new=new,
        checks=checks @ p if run.limits else None,
        signals=np.vstack([sensed, error, controls, command, pm.rates @ np.vstack([X, acting])]),
        floating=pm.floating,
    )
    if len(_LOOPS) > 4096:  # a long-lived worker: keep the cache bounded
        _LOOPS.clear()
    _LOOPS[key] = (gains, loop)
    return loop


_LOOPS: dict[tuple[object, ...], tuple[PorterGains, _Loop]] = {}
_SIGNALS = {
    "sensed": slice(0, 14),
    "e": slice(14, 20),
    "u": slice(20, 26),
    "command": slice(26, 33),
    "rate": slice(33, 40),
}
"""Rows of :attr:`_Loop.signals`: sensed [y; x1_dot], e, u, c, surface rates before the limits."""


@dataclass(frozen=True)
class BatchPlan:
    """A batch ready to fly: its runs, their discretised loops (built and cached) and every sample's inputs.

    :func:`plan_batch` does the work a design does (gains, the ZOH discretisation of each
    loop in each phase it will fly); :func:`simulate_batch` then only steps it.
    """

    scenarios: tuple[Scenario, ...]
    period_s: float
    n_samples: int  # of the longest run
    runs: list[_Run]
    layout: _Layout
    v: np.ndarray  # (S, N, 6) commands
    gust: np.ndarray  # (S, N, 4)
    sensor: np.ndarray  # (S, N, 14) bias + std * normal (the rounding of quantised sensors is added in flight)
    quantum: np.ndarray  # (S, 14)
    quantised: list[int]  # runs with quantised sensors

    @property
    def scenario_seconds(self) -> float:
        """Simulated time of all runs together (s)."""
        return float(sum((r.n_samples - 1) * self.period_s for r in self.runs))


def plan_batch(scenarios: Sequence[Scenario]) -> BatchPlan:
    """Design and discretise the loops of ``scenarios`` and lay out their inputs (see :class:`BatchPlan`).

    Raises
    ------
    SimulationError
        No scenario, scenarios with different sampling periods or actuator
        orders, or gains the batch cannot fly (an output predictor).
    """
    scenarios = tuple(scenarios)
    if not scenarios:
        raise SimulationError("a batch needs at least one scenario")
    periods = {s.case.parameters.sampling_time_s for s in scenarios}
    orders = {s.options.actuator_order for s in scenarios}
    if len(periods) > 1 or len(orders) > 1:
        raise SimulationError("one batch flies one sampling period and one actuator order; split it")
    T = periods.pop()
    N = max(int(round(s.options.duration_s / T)) + 1 for s in scenarios)
    runs = [_Run(s, N) for s in scenarios]
    S = len(runs)
    n = _plant(runs[0].fc_name, runs[0].variant, runs[0].order, False).n_states
    q_gust = np.stack([r.gusts for r in runs])
    disturbed = bool(np.any(q_gust)) or any(r.noise is not None for r in runs)
    layout = _Layout(n=n, history=max(r.lag + (r.switch_s > 0.0) for r in runs), disturbed=disturbed)
    for r in runs:  # every phase each run will fly: the start, after its failure, after its swap
        r.loop(False, False, layout)
        if r.failure_period is not None:
            r.loop(True, False, layout)
            if r.fails_on_sample:
                r.loop(False, r.swap_sample is not None and r.swap_sample <= r.failure_period, layout, failing=True)
        if r.swap_sample is not None:
            r.loop(False, True, layout)
            r.loop(True, True, layout)
    q_v = np.stack([_command_values(s.case.command, N, T) for s in scenarios])
    q_sensor = np.zeros((S, N, _N_MEAS))
    quantised_rows, quantum = [], np.zeros((S, _N_MEAS))
    for i, r in enumerate(runs):
        if r.noise is not None:
            std, bias, quantum[i], normals = r.noise
            q_sensor[i] = bias + std * normals
            if np.any(quantum[i] > 0.0):
                quantised_rows.append(i)
    return BatchPlan(scenarios, T, N, runs, layout, q_v, q_gust, q_sensor, quantum, quantised_rows)


def simulate_batch(scenarios: Sequence[Scenario] | BatchPlan) -> BatchResult:
    """Fly every scenario of ``scenarios`` (one sampling period and actuator order for all), or a planned batch.

    Each period is s(k+1) = L_i q(k) for every scenario i at once, with L_i its
    closed loop (:class:`_Loop`) in its current phase; a scenario changes phase
    at its failure and at its swap. Signals are rebuilt from the recorded q(k)
    after the run, with the maps of the phase each sample was flown in.

    Raises
    ------
    SimulationError
        As :func:`plan_batch`.
    """
    plan = scenarios if isinstance(scenarios, BatchPlan) else plan_batch(scenarios)
    scenarios, T, N, runs, layout = plan.scenarios, plan.period_s, plan.n_samples, plan.runs, plan.layout
    S, n, ns, disturbed = len(runs), layout.n, layout.size, layout.disturbed
    q_v, q_gust, quantum, quantised_rows = plan.v, plan.gust, plan.quantum, plan.quantised
    q_sensor = plan.sensor.copy() if quantised_rows else plan.sensor  # the flight adds each quantised rounding

    # each run flies its loop of the moment: plant as it started or failed, starting or failed-model gains
    plant_failed = np.array([bool(r.start_failures) for r in runs])
    swapped = np.zeros(S, dtype=bool)
    loops = [r.loop(False, False, layout) for r in runs]
    transition = np.stack([lp.transition for lp in loops])
    checks, bounds = _limit_checks(runs, loops)

    swaps_at = _events(np.array([-1 if r.swap_sample is None else r.swap_sample for r in runs]))
    failures_at = _events(np.array([-1 if r.failure_period is None else r.failure_period for r in runs]))
    n_run = np.array([r.n_samples for r in runs])
    swapped_from = np.full(S, N)  # first sample flown with the failed-model gains
    plant_failed_from = np.where(plant_failed, 0, N)  # first sample measured on the failed plant
    reconfigured = np.full(S, np.nan)
    error: list[str | None] = [None] * S
    alive = np.ones(S, dtype=bool)

    # Runs flying the same loop (a sweep's chunk: one case, a few phases) are stepped by one BLAS
    # product for them all; a batch of mostly distinct loops (the 56 thesis cases) by a stacked one.
    shared = _SharedLoops(loops)

    def change_phase(i: int) -> None:
        loops[i] = runs[i].loop(bool(plant_failed[i]), bool(swapped[i]), layout)
        transition[i] = loops[i].transition
        shared.move(i, loops[i])
        if checks is not None:
            checks[i] = _padded(loops[i].checks, checks.shape[1])

    v_part, gust_part, sensor_part = layout.v, layout.gust, layout.sensor
    # q(k) of every sample: the flight writes s(k+1) into it, the signals are rebuilt from it
    rec_q = np.empty((S, N, layout.width))
    rec_q[:, 0, :ns] = 0.0  # trim
    rec_q[:, :, v_part] = q_v
    if disturbed:
        rec_q[:, :, gust_part], rec_q[:, :, sensor_part] = q_gust, q_sensor
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(N):
            for i in swaps_at.get(k, ()):
                rec_q[i, k, layout.z] = _swap_integrator(runs[i], rec_q[i, k, layout.z])
                swapped[i] = True
                change_phase(i)
                swapped_from[i] = k
                reconfigured[i] = k * T
            q = rec_q[:, k]  # s(k) is already in place: the previous period wrote it there
            for i in quantised_rows:  # the one nonlinear sensor effect: rounding to the quantum
                raw = loops[i].sensed @ q[i]
                q_sensor[i, k] += quantise(raw, quantum[i]) - raw
                q[i, sensor_part] = q_sensor[i, k]
            if k == N - 1:
                break
            s_next = rec_q[:, k + 1, :ns]
            if shared.worth_it:
                for rows, matrix in shared.groups():
                    s_next[rows] = q[rows] @ matrix.T
            else:
                np.matmul(transition, q[:, :, None], out=s_next[:, :, None])
            scalar = []
            for i in failures_at.get(k, ()):
                if not runs[i].fails_on_sample:
                    scalar.append(i)  # mid-period: the scalar stepper splits the period at the failure
                    continue
                failing = runs[i].loop(False, bool(swapped[i]), layout, failing=True)
                if checks is not None and np.any(np.abs(failing.checks @ q[i]) >= bounds[i, : failing.checks.shape[0]]):
                    scalar.append(i)
                    continue
                s_next[i] = failing.transition @ q[i]
                plant_failed[i] = True
                plant_failed_from[i] = k + 1
                change_phase(i)
            if checks is not None:
                at_limit = np.flatnonzero(np.any(np.abs(_matvec(checks, q)) >= bounds, axis=1)).tolist()
                done = set(failures_at.get(k, ())) - set(scalar)  # stepped on their failing loop above
                scalar = sorted((set(scalar) | set(at_limit)) - done)
            for i in scalar:
                if not alive[i]:
                    continue
                r, lp = runs[i], loops[i]
                fails = r.failure_period == k
                failures = frozenset({r.failure}) if plant_failed[i] else r.start_failures
                try:
                    s_next[i, :n] = _scalar_period(
                        r, failures, q[i, :n], lp.held @ q[i], lp.new @ q[i], k, q_gust[i, k], fails
                    )
                except SimulationError as exc:  # the limited plant diverged: this run ends, the batch goes on
                    s_next[i] = np.nan
                    error[i] = str(exc)
                if fails:
                    plant_failed[i] = True
                    plant_failed_from[i] = k + 1
                    change_phase(i)
            if not np.isfinite(s_next).all():
                bad = alive & (k + 1 < n_run) & ~np.all(np.isfinite(s_next), axis=1)
                for i in np.flatnonzero(bad):
                    error[i] = error[i] or f"the state left the finite range at t = {(k + 1) * T:.2f} s (unstable loop)"
                alive &= ~bad
                s_next[~np.isfinite(s_next)] = 0.0  # a dead run, or past a run's end: not part of it

    # the signals, rebuilt from q(k) with the maps of the phase each sample was flown in
    rec_s = rec_q[:, :, :ns]
    samples = np.arange(N)[None, :]
    failed_at = samples >= plant_failed_from[:, None]
    swapped_at = samples >= swapped_from[:, None]

    # each stretch of samples a run flew in one loop (at most three: before its failure, after it,
    # after its swap) through that loop's maps: one matrix product per stretch, no gathering
    signals = np.empty((S, N, 40))
    floating = np.empty((S, N, N_SURFACES), dtype=bool)
    for i, r in enumerate(runs):
        cuts = sorted({0, N, min(int(plant_failed_from[i]), N), min(int(swapped_from[i]), N)})
        for a, b in zip(cuts, cuts[1:]):
            lp = r.loop(bool(failed_at[i, a]), bool(swapped_at[i, a]), layout)
            np.matmul(rec_q[i, a:b], lp.signals.T, out=signals[i, a:b])
            floating[i, a:b] = lp.floating
    sensed, e = signals[:, :, _SIGNALS["sensed"]], signals[:, :, _SIGNALS["e"]]
    x = rec_s[:, :, :n]
    deflection = np.where(floating, np.nan, x[:, :, N_AIRCRAFT_STATES : N_AIRCRAFT_STATES + N_SURFACES])
    surface_rate = signals[:, :, _SIGNALS["rate"]]
    limited = np.array([r.limits for r in runs])
    if limited.any():  # PlantAircraft.dynamics: the no-load rate, and nothing further into a stop
        lim = [_limits(r.fc_name) for r in runs]
        position = np.stack([li.position_rad for li in lim])[:, None, :]
        rate_limit = np.where(limited[:, None], np.stack([li.rate_rad_s for li in lim]), np.inf)[:, None, :]
        position = np.where(limited[:, None, None], position, np.inf)
        clipped = np.clip(surface_rate, -rate_limit, rate_limit)
        stop = ((deflection >= position) & (clipped > 0.0)) | ((deflection <= -position) & (clipped < 0.0))
        surface_rate = np.where(stop, 0.0, clipped)
    surface_rate = np.where(floating, np.nan, surface_rate)
    true = sensed - q_sensor if disturbed else sensed
    return BatchResult(
        scenarios=scenarios,
        period_s=T,
        n_samples=n_run,
        x=x[:, :, :N_AIRCRAFT_STATES],
        y=true[:, :, :N_OUTPUTS],
        y_measured=sensed[:, :, :N_OUTPUTS],
        x1dot_measured=sensed[:, :, N_OUTPUTS:],
        v=q_v,
        w=q_v - e,
        e=e,
        z=rec_s[:, :, layout.z],
        u=signals[:, :, _SIGNALS["u"]],
        command=signals[:, :, _SIGNALS["command"]],
        deflection=deflection,
        rate=surface_rate,
        gust=q_gust,
        failed_gains_active=swapped_at | np.array([s.case.kind is ModelKind.FAILED for s in scenarios])[:, None],
        reconfiguration_time_s=reconfigured,
        error=error,
        gains=[
            {
                r.scenario.case.kind.value: r.gains,
                **({ModelKind.FAILED.value: r.failed_gains} if r.failed_gains is not None else {}),
            }
            for r in runs
        ],
    )


class _SharedLoops:
    """Which runs fly which loop now, to step each group of runs sharing one with a single matrix product."""

    GROUPING = 8
    """Group when the runs outnumber their distinct loops this many times over."""

    def __init__(self, loops: list[_Loop]) -> None:
        self._of = [id(lp) for lp in loops]
        self._matrix = {id(lp): lp.transition for lp in loops}
        self._groups: list[tuple[np.ndarray, np.ndarray]] | None = None
        self._worth_it: bool | None = None

    @property
    def worth_it(self) -> bool:
        if self._worth_it is None:
            self._worth_it = len(self._of) >= self.GROUPING * len(set(self._of))
        return self._worth_it

    def move(self, i: int, loop: _Loop) -> None:
        """Run ``i`` flies ``loop`` from now on."""
        self._of[i] = id(loop)
        self._matrix[id(loop)] = loop.transition
        self._groups = self._worth_it = None

    def groups(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """(rows, transition) for each loop flown now."""
        if self._groups is None:
            of = np.array(self._of)
            self._groups = [(np.flatnonzero(of == key), self._matrix[key]) for key in dict.fromkeys(self._of)]
        return self._groups


@cache
def _limits(fc_name: str) -> SurfaceLimits:
    return SurfaceLimits.from_table(load_flight_condition(fc_name))


def _padded(checks: np.ndarray | None, rows: int) -> np.ndarray:
    """A run's check maps padded with zero rows (never at a limit) to the batch's row count."""
    out = np.zeros((rows, checks.shape[1] if checks is not None else 0))
    if checks is not None:
        out[: checks.shape[0]] = checks
    return out


def _limit_checks(runs: list[_Run], loops: list[_Loop]) -> tuple[np.ndarray | None, np.ndarray | None]:
    """The stacked limit check maps and their bounds (limit x margin; inf on padding and unlimited runs)."""
    if not any(r.limits for r in runs):
        return None, None
    rows = max(lp.checks.shape[0] for lp in loops if lp.checks is not None)
    width = next(lp.checks.shape[1] for lp in loops if lp.checks is not None)
    checks = np.zeros((len(runs), rows, width))
    bounds = np.full((len(runs), rows), np.inf)
    for i, (r, lp) in enumerate(zip(runs, loops)):
        if lp.checks is not None:
            checks[i, : lp.checks.shape[0]] = lp.checks
            lim = _limits(r.fc_name)
            per_point = np.hstack([lim.position_rad, lim.rate_rad_s]) * PlantStepper.LIMIT_MARGIN
            bounds[i, : lp.checks.shape[0]] = np.tile(per_point, lp.checks.shape[0] // (2 * N_SURFACES))
    return checks, bounds


def _events(sample: np.ndarray) -> dict[int, list[int]]:
    """Sample index -> the runs with an event there (-1: none)."""
    out: dict[int, list[int]] = {}
    for i, k in enumerate(sample):
        if k >= 0:
            out.setdefault(int(k), []).append(i)
    return out


@lru_cache(maxsize=256)
def _command_values(command: Command, n_samples: int, period_s: float) -> np.ndarray:
    """v(t_k) of ``command`` at t_k = k T, k < n_samples (N, 6): Command.value for all samples at once.

    Cached: a sweep flies each case's command in hundreds of scenarios (read-only).
    """
    t = np.arange(n_samples) * period_s
    out = np.asarray(command.magnitudes)[None, :] * command.profile(t)[:, None]
    out.setflags(write=False)
    return out


def _swap_integrator(run: _Run, z: np.ndarray) -> np.ndarray:
    """The integrator after the swap to the failed-model gains (ReconfigurableController.reconfigure_now)."""
    if run.policy is IntegratorPolicy.RESET:
        return np.zeros_like(z)
    if run.policy is IntegratorPolicy.BUMPLESS:
        return _bumpless_map(run.gains, run.failed_gains, swap_output_map(run.failure).tobytes()) @ z
    return z.copy()


_BUMPLESS: dict[tuple[int, int, bytes], tuple[PorterGains, PorterGains, np.ndarray]] = {}


def _bumpless_map(old: PorterGains, new: PorterGains, output_map: bytes) -> np.ndarray:
    """X with z_new = X z_old: the least-squares K1_new X = G K1_old of PorterController.reconfigure (G: output_map).

    lstsq solves each column alike, so X z equals lstsq's solution for G K1_old z (to round-off).
    """
    key = (id(old), id(new), output_map)
    hit = _BUMPLESS.get(key)
    if hit is None or hit[0] is not old or hit[1] is not new:
        G = np.frombuffer(output_map).reshape(N_OUTPUTS, N_OUTPUTS)
        hit = (old, new, np.linalg.lstsq(new.K1, G @ old.K1, rcond=None)[0])
        if len(_BUMPLESS) > 4096:  # a long-lived worker: keep the cache bounded
            _BUMPLESS.clear()
        _BUMPLESS[key] = hit
    return hit[2]


def _scalar_period(
    run: _Run,
    failures: frozenset[FailureMode],
    x: np.ndarray,
    held: np.ndarray,
    new: np.ndarray,
    k: int,
    gust: np.ndarray,
    fails: bool,
) -> np.ndarray:
    """Period k through the scalar stepper (CommandDelayLine.advance's call), for a failure or a limit."""
    stepper = _stepper(run.fc_name, run.variant, run.order, run.limits, run.integration)
    plant = stepper.plant
    if plant.failures != failures:
        plant.set_failed(failures)
    plant.gust = gust
    T = run.period_s
    t0, t1 = k * T, (k + 1) * T
    failure = (run.scenario.options.failure_time_s, frozenset({run.failure})) if fails else None
    k_new = k - run.lag
    if run.switch_s > 0.0 and k_new >= 0:
        x1 = stepper.advance_period(x, held, new, t0, t1, switch_s=k_new * T + run.delay_s, failure=failure)
    else:
        acting = new if run.switch_s == 0.0 else held
        x1 = stepper.advance_period(x, acting, acting, t0, t1, switch_s=t1, failure=failure)
    return x1
