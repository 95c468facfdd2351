"""The detection study: whether a detector finds the failure, how fast, and with how many false alarms.

Batch runs, no ROS. Every thesis case (flight condition x maneuver) is flown
with turbulence and sensor noise on, the detector in the loop (the controller
reconfigures on its word, :func:`afti_fcs.core.runs.simulate_case` with a
detector): healthy runs count false alarms, runs with a failure at several
instants of the maneuver count detections, isolation and latency.

What the defaults are and why:

- turbulence ``moderate`` (MIL-F-8785C, exceeded 0.1 % of flight time) and the
  ``default`` sensors (a tactical IMU, ``config/disturbances.yaml``): a detector
  quiet in them is quiet in 99.9 % of flight;
- failure instants 0.5 s and 1.5 s into the maneuver (the surfaces are on
  their way and away from trim), and 2.5 s in the full study;
- a partial failure leaves 25 %, 50 % or 75 % effectiveness
  (:data:`PARTIAL_EFFECTIVENESSES`), taken in turn along the instants and on
  from case to case, so every effectiveness fails at every instant (and the
  quick study's two instants still fly all three): the detector must find how
  much, not only that (its estimate is in each outcome);
- no surface limits in the plant nor in the detector's actuator model (the
  thesis cases fly without them; ``make_detector(limits=True)`` models them);
- a false alarm is a detection in a healthy run, or one before the failure
  in a failed run; a miss, a failed run with no detection by its end;
- isolated means the right surface and kind, where a surface stuck within the
  detector's trim resolution of trim and the same surface floating count as one
  kind: in the thesis' model (Eq. 2-41) a floating surface is one held at trim,
  so the two are the same aircraft to the data (``look_alike`` in each outcome,
  counted apart in the summary);
- no surface position sensors (analytical redundancy alone, as the issue asks
  first); ``surface_sensors=True`` flies the same runs with the detector reading
  the six surface positions too, to measure what they gain.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext
from dataclasses import asdict, dataclass
from functools import cache, partial

import numpy as np

from afti_fcs.core.cases import load_case
from afti_fcs.core.detection.detector import make_detector
from afti_fcs.core.disturbances import Disturbances
from afti_fcs.core.failures import FAILURE_MODES, FailureKind, FailureMode, failure_mode
from afti_fcs.core.indices import FLIGHT_CONDITIONS, MANEUVERS, ModelKind, OutputVariant, Surface
from afti_fcs.core.runs import default_duration_s, simulate_case
from afti_fcs.core.simulation import SimulationOptions

TURBULENCE = "moderate"
SENSOR_NOISE = "default"
QUICK_FAILURES = (
    "right_tail_floating",
    "right_tail_stuck",
    "left_flaperon_floating",
    "rudder_stuck",
    "left_flaperon_partial",
)
"""The quick study's failures: the thesis' one, its stuck twin, a flaperon, the rudder, a partial flaperon."""
PARTIAL_EFFECTIVENESSES = (0.25, 0.5, 0.75)
"""Effectiveness left by a partial failure, taken in turn at the study's instants (a choice: the range's quarters)."""
QUICK_INSTANTS_S = (0.5, 1.5)
FULL_INSTANTS_S = (0.5, 1.5, 2.5)
QUICK_HEALTHY_SEEDS = 4  # x 28 cases = 112 healthy runs (the issue asks for >= 100)
FULL_HEALTHY_SEEDS = 36  # x 28 cases = 1008 (>= 1,000)


@dataclass(frozen=True)
class StudyRun:
    """One scenario: a thesis case, healthy (``failure`` None) or with a failure at ``failure_time_s``."""

    flight_condition: str
    maneuver: str
    failure: str | None
    failure_time_s: float | None
    seed: int
    effectiveness: float | None = None
    """The effectiveness a partial failure leaves (None for the other kinds)."""


@dataclass(frozen=True)
class StudyOutcome:
    """What the detector made of one run (times in s of run time)."""

    run: StudyRun
    flight_s: float
    detected: str | None
    detection_time_s: float | None
    confidence: float | None
    estimated_effectiveness: float | None = None
    """The effectiveness the detector named with a partial failure (None otherwise)."""
    look_alike: bool = False
    """Named the other of floating and stuck for a surface within the detector's trim resolution of trim
    when it failed (:meth:`~afti_fcs.core.detection.kalman.FilterBank.trim_resolution_rad`): the same aircraft."""

    @property
    def false_alarm(self) -> bool:
        """A detection in a healthy run, or before the failure."""
        if self.detected is None:
            return False
        return self.run.failure is None or self.detection_time_s < self.run.failure_time_s - 1e-9

    @property
    def missed(self) -> bool:
        """A failed run the detector never flagged."""
        return self.run.failure is not None and self.detected is None

    @property
    def isolated(self) -> bool:
        """Detected after the failure as the right surface and kind (floating and stuck at trim one kind)."""
        if self.run.failure is None or self.detected is None or self.false_alarm:
            return False
        return self.detected == self.run.failure or self.look_alike

    @property
    def effectiveness_error(self) -> float | None:
        """|estimated - true| effectiveness of an isolated partial failure."""
        if not self.isolated or self.run.effectiveness is None or self.estimated_effectiveness is None:
            return None
        return abs(self.estimated_effectiveness - self.run.effectiveness)

    @property
    def latency_s(self) -> float | None:
        """Detection time less failure time (a failed run detected after its failure)."""
        if self.run.failure is None or self.detected is None or self.false_alarm:
            return None
        return self.detection_time_s - self.run.failure_time_s


def study_failures(quick: bool) -> tuple[str, ...]:
    """The failures of the study: every kind on every surface (full), or :data:`QUICK_FAILURES`.

    A stuck throttle is left out: it is not designable (:mod:`afti_fcs.core.failure_survey`),
    and thrust changes little a detector can see in a few seconds.
    """
    if quick:
        return QUICK_FAILURES
    return tuple(n for n, m in FAILURE_MODES.items() if m.surface is not Surface.THRUST)


def study_runs(*, quick: bool, flight_conditions: Sequence[str] = FLIGHT_CONDITIONS) -> list[StudyRun]:
    """Every scenario of the study, healthy ones first."""
    cases = [(fc, m) for fc in flight_conditions for m in MANEUVERS]
    seeds = QUICK_HEALTHY_SEEDS if quick else FULL_HEALTHY_SEEDS
    runs = [StudyRun(fc, m, None, None, seed) for fc, m in cases for seed in range(seeds)]
    instants = QUICK_INSTANTS_S if quick else FULL_INSTANTS_S
    seed = 10_000  # failed runs' seeds: apart from the healthy ones
    for c, (fc, m) in enumerate(cases):
        for f in study_failures(quick):
            partial = FAILURE_MODES[f].kind is FailureKind.PARTIAL
            for i, t in enumerate(instants):
                # In turn along the instants and on from case to case: each effectiveness at each instant.
                turn = (c + i) % len(PARTIAL_EFFECTIVENESSES)
                effectiveness = PARTIAL_EFFECTIVENESSES[turn] if partial else None
                runs.append(StudyRun(fc, m, f, t, seed, effectiveness))
                seed += 1
    return runs


@cache
def _detector(method: str, flight_condition: str, variant: OutputVariant, surface_sensors: bool):
    """One detector per method and flight condition in each process, reset for every run (building one takes ~0.4 s)."""
    return make_detector(
        method,
        flight_condition,
        variant=variant,
        sensor_noise=SENSOR_NOISE,
        turbulence=TURBULENCE,
        limits=False,
        surface_sensors=surface_sensors,
    )


def fly(run: StudyRun, *, method: str, surface_sensors: bool = False) -> StudyOutcome:
    """Fly one scenario with the detector ``method`` in the loop (reading the surface sensors if asked)."""
    case = load_case(run.flight_condition, run.maneuver, ModelKind.HEALTHY)
    mode = failure_mode(run.failure) if run.failure is not None else None
    options = SimulationOptions(
        duration_s=default_duration_s(case.command),
        failure_time_s=run.failure_time_s,
        failed_surface=mode.surface if mode else Surface.RIGHT_TAIL,
        failure_kind=mode.kind if mode else FailureKind.FLOATING,
        failure_effectiveness=run.effectiveness,
        disturbances=Disturbances(seed=run.seed, turbulence=TURBULENCE, sensor_noise=SENSOR_NOISE),
    )
    variant = OutputVariant.ROLL if run.maneuver == "roll" else OutputVariant.STANDARD
    detector = _detector(method, run.flight_condition, variant, surface_sensors)
    detector.reset()
    result = simulate_case(case, options, detector=detector)
    detection = result.info["detection"]
    look_alike = False
    if detection is not None and mode is not None:
        look_alike = _trim_look_alike(mode, detection.failure, result, detector.trim_resolution_rad)
    return StudyOutcome(
        run=run,
        flight_s=float(result.t_s[-1]),
        detected=None if detection is None else detection.failure.name,
        detection_time_s=None if detection is None else float(detection.time_s),
        confidence=None if detection is None else float(detection.confidence),
        estimated_effectiveness=None if detection is None else detection.failure.partial_effectiveness,
        look_alike=look_alike,
    )


def _trim_look_alike(true: FailureMode, named: FailureMode, result, resolution_rad: np.ndarray) -> bool:
    """Whether ``named`` is the other of floating and stuck for ``true``'s surface, near trim when it failed.

    Near: within ``resolution_rad`` (7,) of trim, by a stuck surface's jam, or a floating one's
    deflection the sample before (it is NaN from the failure on).
    """
    kinds = {true.kind, named.kind}
    if named.surface is not true.surface or kinds != {FailureKind.FLOATING, FailureKind.STUCK}:
        return False
    k = int(np.searchsorted(result.t_s, result.failure_time_s - 1e-9))
    deflection = result.deflection[k, int(true.surface)]
    if not np.isfinite(deflection):
        deflection = result.deflection[max(k - 1, 0), int(true.surface)]
    return bool(abs(deflection) <= resolution_rad[int(true.surface)])


def _fly_all(
    runs: Sequence[StudyRun], method: str, workers: int, progress, surface_sensors: bool
) -> list[StudyOutcome]:
    flown = partial(fly, method=method, surface_sensors=surface_sensors)
    if workers > 1:
        os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one BLAS thread per worker: the cores are the workers
    with ProcessPoolExecutor(max_workers=workers) if workers > 1 else nullcontext() as pool:
        out = []
        for outcome in pool.map(flown, runs) if pool is not None else map(flown, runs):
            out.append(outcome)
            if progress:
                progress(len(out), len(runs))
        return out


def _percentile(values: Sequence[float], q: float) -> float | None:
    return float(np.percentile(values, q)) if values else None


def summarize(outcomes: Iterable[StudyOutcome], *, method: str, surface_sensors: bool = False) -> dict[str, object]:
    """The study's JSON: totals, latency percentiles, the thesis failure's latencies and per-case rows."""
    outcomes = list(outcomes)
    failed = [o for o in outcomes if o.run.failure is not None]
    healthy = [o for o in outcomes if o.run.failure is None]
    detected = [o for o in failed if o.latency_s is not None]
    latencies = [o.latency_s for o in detected]
    thesis = [o.latency_s for o in detected if o.run.failure == "right_tail_floating"]
    effectiveness_errors = [o.effectiveness_error for o in outcomes if o.effectiveness_error is not None]
    rows = []
    for fc in dict.fromkeys(o.run.flight_condition for o in outcomes):
        for m in dict.fromkeys(o.run.maneuver for o in outcomes):
            mine = [o for o in outcomes if (o.run.flight_condition, o.run.maneuver) == (fc, m)]
            if not mine:
                continue
            lat = [o.latency_s for o in mine if o.latency_s is not None]
            rows.append({
                "flight_condition": fc, "maneuver": m,
                "runs_failed": sum(o.run.failure is not None for o in mine),
                "runs_healthy": sum(o.run.failure is None for o in mine),
                "false_alarms": sum(o.false_alarm for o in mine),
                "missed": sum(o.missed for o in mine),
                "isolated": sum(o.isolated for o in mine),
                "look_alike": sum(o.look_alike and o.isolated for o in mine),
                "detection_latency_p50_s": _percentile(lat, 50),
                "detection_latency_max_s": max(lat) if lat else None,
            })  # fmt: skip
    return {
        "method": method,
        "turbulence": TURBULENCE,
        "sensor_noise": SENSOR_NOISE,
        "surface_sensors": surface_sensors,
        "runs_failed": len(failed),
        "runs_healthy": len(healthy),
        "healthy_flight_s": round(sum(o.flight_s for o in healthy), 3),
        "false_alarms": sum(o.false_alarm for o in outcomes),
        "missed": sum(o.missed for o in failed),
        "isolation_accuracy": (sum(o.isolated for o in detected) / len(detected)) if detected else None,
        "look_alike_isolations": sum(o.look_alike for o in detected),
        "detection_latency_p50_s": _percentile(latencies, 50),
        "detection_latency_p95_s": _percentile(latencies, 95),
        "detection_latency_max_s": max(latencies) if latencies else None,
        "partial_effectiveness_error_p50": _percentile(effectiveness_errors, 50),
        "partial_effectiveness_error_max": max(effectiveness_errors) if effectiveness_errors else None,
        "right_tail_floating": {
            "runs": sum(o.run.failure == "right_tail_floating" for o in failed),
            "detected": len(thesis),
            "detection_latency_p50_s": _percentile(thesis, 50),
            "detection_latency_p95_s": _percentile(thesis, 95),
            "detection_latency_max_s": max(thesis) if thesis else None,
        },
        "cases": rows,
    }


def fdi_study(
    *,
    quick: bool,
    method: str = "default",
    flight_conditions: Sequence[str] = FLIGHT_CONDITIONS,
    workers: int | None = None,
    progress=None,
    surface_sensors: bool = False,
) -> tuple[dict[str, object], list[StudyOutcome]]:
    """Fly the study (:func:`study_runs`) with ``method``; return the summary and every outcome.

    ``workers`` processes (default: one per core); ``progress(done, total)`` after each run;
    ``surface_sensors``: the detector reads the six surface positions too.
    """
    runs = study_runs(quick=quick, flight_conditions=flight_conditions)
    workers = (os.cpu_count() or 1) if workers is None else workers
    outcomes = _fly_all(runs, method, workers, progress, surface_sensors)
    return summarize(outcomes, method=method, surface_sensors=surface_sensors), outcomes


def outcome_dict(o: StudyOutcome) -> dict[str, object]:
    """One outcome as JSON-ready values (its scenario flattened in)."""
    return {**asdict(o.run), "flight_s": o.flight_s, "detected": o.detected,
            "detection_time_s": o.detection_time_s, "confidence": o.confidence,
            "estimated_effectiveness": o.estimated_effectiveness, "false_alarm": o.false_alarm,
            "missed": o.missed, "isolated": o.isolated, "look_alike": o.look_alike,
            "latency_s": o.latency_s}  # fmt: skip
