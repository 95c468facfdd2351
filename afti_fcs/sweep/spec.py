"""What a sweep flies: its axes (:class:`SweepSpec`), their scenarios and the chunks they go out in.

A spec is read from YAML (``config/sweeps/quick.yaml`` is an example) or built
from the ``afti-fcs sweep`` flags; both go through :func:`parse_spec`, so a bad
value is refused with one line naming the key or the flag. :meth:`SweepSpec.points`
expands the axes into scenarios (their cartesian product, in a fixed order) as
plain values (:class:`SweepPoint`), small enough to send to a Dask worker, which
builds the :class:`~afti_fcs.core.batch_simulation.Scenario` itself.
:func:`make_chunks` splits them into batches for
:func:`~afti_fcs.core.batch_simulation.simulate_batch`, each named by a hash of
what it flies: a re-run finds the chunks already done, and chunks of two
different specs can never share a name.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from afti_fcs.core.batch_simulation import Scenario
from afti_fcs.core.cases import load_case
from afti_fcs.core.controller import IntegratorPolicy
from afti_fcs.core.data_files import load_yaml
from afti_fcs.core.disturbances import Disturbances
from afti_fcs.core.errors import ConfigError
from afti_fcs.core.failures import FailureKind, failure_for_surface
from afti_fcs.core.indices import FLIGHT_CONDITIONS, MANEUVERS, ModelKind, Surface
from afti_fcs.core.plant import ActuatorOrder
from afti_fcs.core.runs import default_duration_s
from afti_fcs.core.turbulence import Severity

ALL_CASES: tuple[str, ...] = tuple(f"{fc}/{m}" for fc in FLIGHT_CONDITIONS for m in MANEUVERS)
"""The 28 healthy cases (``"0.9M/g_command"``, ...), in the thesis' order: what ``cases: all`` flies."""

DEFAULT_CHUNK_SIZE = 256
"""Scenarios per chunk: large enough that numpy's per-call overhead is spread thin, small enough to resume often."""

CHUNK_FORMAT = 2
"""Part of every chunk id: bump it when a chunk's rows change meaning, so old chunk files are not reused."""

SPEC_KEYS: tuple[str, ...] = (
    "cases",
    "failure_times_s",
    "detection_delays_s",
    "policies",
    "failure_kinds",
    "failed_surface",
    "seeds",
    "turbulence",
    "sensor_noise",
    "computation_delays_s",
    "limits",
    "duration_s",
)
"""The keys a sweep spec may have (YAML), in the order :meth:`SweepSpec.to_mapping` writes them."""

_REQUIRED = ("cases", "failure_times_s")


@dataclass(frozen=True)
class SweepPoint:
    """One scenario of a sweep as plain values: what a worker needs to build and fly it.

    A healthy thesis case (``flight_condition``/``maneuver``) whose
    ``failed_surface`` fails (``failure_kind``) at ``failure_time_s`` (s of run
    time); the gains swap ``detection_delay_s`` later (s) with the integrator
    ``policy``. ``duration_s`` is resolved (the case's default filled in).
    """

    flight_condition: str
    maneuver: str
    failure_time_s: float
    detection_delay_s: float
    policy: str
    failure_kind: str
    failed_surface: str
    seed: int
    turbulence: str | None
    sensor_noise: str | None
    computation_delay_s: float
    limits: bool
    duration_s: float

    @property
    def case(self) -> str:
        """``"0.9M/g_command"``."""
        return f"{self.flight_condition}/{self.maneuver}"

    def scenario(self) -> Scenario:
        """The batch simulator's scenario for this point."""
        return Scenario.of(
            load_case(self.flight_condition, self.maneuver, ModelKind.HEALTHY),
            duration_s=self.duration_s,
            limits=self.limits,
            failure_time_s=self.failure_time_s,
            detection_delay_s=self.detection_delay_s,
            integrator_policy=IntegratorPolicy(self.policy),
            failed_surface=Surface[self.failed_surface.upper()],
            failure_kind=FailureKind(self.failure_kind),
            computation_delay_s=self.computation_delay_s,
            disturbances=Disturbances(seed=self.seed, turbulence=self.turbulence, sensor_noise=self.sensor_noise),
        )


@dataclass(frozen=True)
class Chunk:
    """Scenarios flown as one batch: ``points`` are the sweep's scenarios ``indices`` (in that order)."""

    id: str
    indices: tuple[int, ...]
    points: tuple[SweepPoint, ...]

    def __len__(self) -> int:
        return len(self.points)

    @property
    def scenario_indices(self) -> tuple[int, ...]:
        """The scenarios' positions in the sweep."""
        return self.indices


@dataclass(frozen=True)
class SweepSpec:
    """The axes of a sweep; every combination is one scenario.

    Attributes
    ----------
    cases : tuple of str
        Healthy thesis cases, ``"<flight condition>/<maneuver>"``.
    failure_times_s : tuple of float
        When the surface fails (s of run time, >= 0, before the run's end).
    detection_delays_s : tuple of float
        Failure to gain swap (s, >= 0).
    policies : tuple of str
        Integrator policies at the swap (keep, reset, bumpless).
    failure_kinds : tuple of str
        floating, stuck, partial.
    failed_surface : str
        The surface that fails (a :class:`~afti_fcs.core.indices.Surface` label).
    seeds : tuple of int
        Disturbance seeds (>= 0); more than one only with turbulence or sensor noise.
    turbulence : str or None
        Dryden severity (light, moderate, severe); None: still air.
    sensor_noise : str or None
        Sensor-noise profile of ``config/disturbances.yaml``; None: perfect sensors.
    computation_delays_s : tuple of float
        Sample to surface command (s, >= 0).
    limits : bool
        Table 3-1 position and rate limits.
    duration_s : float or None
        Run length (s); None: each case's default (:func:`~afti_fcs.core.runs.default_duration_s`).
    """

    cases: tuple[str, ...]
    failure_times_s: tuple[float, ...]
    detection_delays_s: tuple[float, ...] = (0.0,)
    policies: tuple[str, ...] = (IntegratorPolicy.KEEP.value,)
    failure_kinds: tuple[str, ...] = (FailureKind.FLOATING.value,)
    failed_surface: str = Surface.RIGHT_TAIL.label
    seeds: tuple[int, ...] = (0,)
    turbulence: str | None = None
    sensor_noise: str | None = None
    computation_delays_s: tuple[float, ...] = (0.0,)
    limits: bool = False
    duration_s: float | None = None

    def __len__(self) -> int:
        return (
            len(self.cases)
            * len(self.failure_kinds)
            * len(self.failure_times_s)
            * len(self.detection_delays_s)
            * len(self.policies)
            * len(self.computation_delays_s)
            * len(self.seeds)
        )

    def duration_of(self, case: str) -> float:
        """Run length of ``case`` (s): ``duration_s``, or the case's default."""
        if self.duration_s is not None:
            return self.duration_s
        fc, maneuver = case.split("/")
        return default_duration_s(load_case(fc, maneuver, ModelKind.HEALTHY).command)

    def points(self) -> list[SweepPoint]:
        """Every scenario, the axes' cartesian product in a fixed order.

        Case, failure kind, failure time, detection delay, policy, computation
        delay, seed: the last varies fastest.
        """
        out = []
        for case in self.cases:
            fc, maneuver = case.split("/")
            duration = self.duration_of(case)
            for kind, failure_time, delay, policy, computation, seed in itertools.product(
                self.failure_kinds,
                self.failure_times_s,
                self.detection_delays_s,
                self.policies,
                self.computation_delays_s,
                self.seeds,
            ):
                out.append(
                    SweepPoint(
                        flight_condition=fc,
                        maneuver=maneuver,
                        failure_time_s=failure_time,
                        detection_delay_s=delay,
                        policy=policy,
                        failure_kind=kind,
                        failed_surface=self.failed_surface,
                        seed=seed,
                        turbulence=self.turbulence,
                        sensor_noise=self.sensor_noise,
                        computation_delay_s=computation,
                        limits=self.limits,
                        duration_s=duration,
                    )
                )
        return out

    def scenario_seconds(self) -> float:
        """Simulated time of the whole sweep (s): the sum of the runs' durations."""
        per_case = len(self) // len(self.cases)
        return sum(self.duration_of(c) for c in self.cases) * per_case

    def to_mapping(self) -> dict[str, Any]:
        """The spec as YAML-ready plain values (lists, not tuples); :func:`parse_spec` reads it back."""
        return {f.name: list(v) if isinstance(v := getattr(self, f.name), tuple) else v for f in fields(self)}


def make_chunks(points: Sequence[SweepPoint], size: int = DEFAULT_CHUNK_SIZE) -> list[Chunk]:
    """Split ``points`` into chunks of at most ``size`` scenarios, each one batch.

    A chunk never mixes sampling periods, actuator orders (one batch flies one
    of each) or run lengths (every run of a batch is stepped to the longest),
    but gathers every scenario sharing them, whatever their case: 24 of the 28
    thesis cases run 6 s, so a chunk holds several cases and a batch is large.
    Scenarios keep their sweep order within a chunk. Its id is a hash of its
    contents and their positions, stable across processes and machines.
    """
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise ConfigError(f"chunk size must be an integer >= 1, found {size!r}")
    keys = [_batch_key(p) for p in points]
    order = sorted(range(len(points)), key=keys.__getitem__)  # stable: sweep order within a key
    chunks = []
    for _, group in itertools.groupby(order, key=keys.__getitem__):
        group = list(group)
        for start in range(0, len(group), size):
            indices = tuple(group[start : start + size])
            part = tuple(points[i] for i in indices)
            chunks.append(Chunk(id=chunk_id(part, indices), indices=indices, points=part))
    return chunks


def chunk_id(points: Sequence[SweepPoint], indices: Sequence[int] = ()) -> str:
    """A 16-hex-digit name for a chunk: a SHA-256 of its scenarios, their positions and :data:`CHUNK_FORMAT`."""
    text = json.dumps([CHUNK_FORMAT, list(indices), [asdict(p) for p in points]], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _batch_key(point: SweepPoint) -> tuple[float, str, float]:
    case = load_case(point.flight_condition, point.maneuver, ModelKind.HEALTHY)
    # every sweep scenario flies the default (Eq. 2-39) actuators; named so a new axis has to say otherwise
    return case.parameters.sampling_time_s, ActuatorOrder.SECOND.value, point.duration_s


def load_spec(path: Path) -> SweepSpec:
    """Read a sweep spec (YAML with the keys of :data:`SPEC_KEYS`)."""
    data = load_yaml(path)
    return parse_spec(data, labels={key: f"{path}: '{key}'" for key in data})


def parse_spec(data: Mapping[str, Any], *, labels: Mapping[str, str] | None = None) -> SweepSpec:
    """Check ``data`` (YAML-like values: lists, numbers, strings, null) and make it a :class:`SweepSpec`.

    ``labels`` names each key in error messages (a file's key, a command-line
    flag); default ``'key'``. Raises ConfigError, one line naming the key, for
    an unknown or missing key, a value of the wrong type or out of range.
    """
    labels = labels or {}

    def label(key: str) -> str:
        return labels.get(key, f"'{key}'")

    unknown = [k for k in data if k not in SPEC_KEYS]
    if unknown:
        raise ConfigError(f"{label(unknown[0])}: unknown sweep key; expected one of {', '.join(SPEC_KEYS)}")
    missing = [k for k in _REQUIRED if data.get(k) is None]
    if missing:
        raise ConfigError(f"sweep spec: missing key '{missing[0]}'")
    spec = SweepSpec(**{key: _PARSERS[key](value, label(key)) for key, value in data.items()})
    _check_failures(spec, label)
    _check_seeds(spec, label)
    return spec


def _check_failures(spec: SweepSpec, label) -> None:
    for kind in spec.failure_kinds:
        try:
            failure_for_surface(spec.failed_surface, FailureKind(kind))
        except ConfigError as exc:
            raise ConfigError(f"{label('failure_kinds')}: {kind} {spec.failed_surface}: {exc}") from None
    for case in spec.cases:
        duration = spec.duration_of(case)
        late = [t for t in spec.failure_times_s if t >= duration]
        if late:
            raise ConfigError(
                f"{label('failure_times_s')}: failure at {late[0]:g} s is not before the end of {case}'s "
                f"{duration:g} s run"
            )


def _check_seeds(spec: SweepSpec, label) -> None:
    quiet = Disturbances(turbulence=spec.turbulence, sensor_noise=spec.sensor_noise)
    if len(spec.seeds) > 1 and quiet.turbulence is None and quiet.noise_source() is None:
        raise ConfigError(
            f"{label('seeds')}: {len(spec.seeds)} seeds with still air and perfect sensors fly the same run "
            "each time; add --turbulence or --sensor-noise (turbulence:/sensor_noise: in a spec), or give one seed"
        )


def _list(value: Any, what: str) -> list[Any]:
    if not isinstance(value, list) or not value:
        raise ConfigError(f"{what}: expected a non-empty list, found {value!r}")
    for i, v in enumerate(value):
        if v in value[:i]:
            raise ConfigError(f"{what}: {v!r} appears twice")
    return value


def _number(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (0.0 <= float(value) < float("inf")):
        raise ConfigError(f"{what}: expected finite numbers >= 0 (s), found {value!r}")
    return float(value)


def _numbers(value: Any, what: str) -> tuple[float, ...]:
    return tuple(_number(v, what) for v in _list(value, what))


def _choices(allowed: Sequence[str]):
    def parse(value: Any, what: str) -> tuple[str, ...]:
        items = _list(value, what)
        for v in items:
            if v not in allowed:
                raise ConfigError(f"{what}: unknown value {v!r}; expected one of {', '.join(allowed)}")
        return tuple(items)

    return parse


def _cases(value: Any, what: str) -> tuple[str, ...]:
    if value == "all":
        return ALL_CASES
    if isinstance(value, str):
        raise ConfigError(f"{what}: expected 'all' or a list like ['0.9M/g_command'], found {value!r}")
    for v in _list(value, what):
        if v not in ALL_CASES:
            raise ConfigError(
                f"{what}: unknown case {v!r}; expected <flight condition>/<maneuver> with a flight condition of "
                f"{', '.join(FLIGHT_CONDITIONS)} and a maneuver of {', '.join(MANEUVERS)}"
            )
    return tuple(value)


def _seeds(value: Any, what: str) -> tuple[int, ...]:
    items = _list(value, what)
    for v in items:
        if isinstance(v, bool) or not isinstance(v, int) or v < 0:
            raise ConfigError(f"{what}: expected integers >= 0, found {v!r}")
    return tuple(items)


def _surface(value: Any, what: str) -> str:
    labels = [s.label for s in Surface]
    if value not in labels:
        raise ConfigError(f"{what}: unknown surface {value!r}; expected one of {', '.join(labels)}")
    return value


def _turbulence(value: Any, what: str) -> str | None:
    if value is None:
        return None
    return _choices([s.value for s in Severity])([value], what)[0]


def _sensor_noise(value: Any, what: str) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str):
        raise ConfigError(f"{what}: expected a sensor-noise profile name or null, found {value!r}")
    try:
        Disturbances(sensor_noise=value)
    except ConfigError as exc:
        raise ConfigError(f"{what}: {exc}") from None
    return value


def _limits(value: Any, what: str) -> bool:
    if not isinstance(value, bool):
        raise ConfigError(f"{what}: expected true or false, found {value!r}")
    return value


def _duration(value: Any, what: str) -> float | None:
    if value is None:
        return None
    duration = _number(value, what)
    if duration == 0.0:
        raise ConfigError(f"{what}: expected a duration > 0 s, found {value!r}")
    return duration


_PARSERS = {
    "cases": _cases,
    "failure_times_s": _numbers,
    "detection_delays_s": _numbers,
    "policies": _choices([p.value for p in IntegratorPolicy]),
    "failure_kinds": _choices([k.value for k in FailureKind]),
    "failed_surface": _surface,
    "seeds": _seeds,
    "turbulence": _turbulence,
    "sensor_noise": _sensor_noise,
    "computation_delays_s": _numbers,
    "limits": _limits,
    "duration_s": _duration,
}
