"""Build a failure detector by name, and run one over a recorded batch run.

>>> from afti_fcs.core.detection import make_detector, detect_run
>>> detector = make_detector("glr", "0.9M")
>>> detection, evidence = detect_run(result, detector)    # result: a SimulationResult

Tunables come from ``config/detection.yaml`` (each with its reasoning), unless a
settings object is given.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from afti_fcs.core.data_files import as_float, config_dir, get_float, get_section, load_yaml
from afti_fcs.core.detection.actuators import ActuatorModel
from afti_fcs.core.detection.base import Detection, DetectionMethod, FailureDetector
from afti_fcs.core.detection.glr import GLRDetector, GLRSettings
from afti_fcs.core.detection.hypotheses import build_models
from afti_fcs.core.detection.mmae import MMAEDetector, MMAESettings
from afti_fcs.core.errors import ConfigError, UnknownNameError
from afti_fcs.core.failures import FAILURE_MODES, FailureMode
from afti_fcs.core.flight_conditions import FlightCondition, load_flight_condition
from afti_fcs.core.indices import OutputVariant
from afti_fcs.core.plant import ActuatorOrder, SurfaceLimits
from afti_fcs.core.simulation import SimulationResult
from afti_fcs.core.turbulence import Severity

DETECTION_FILE = "detection.yaml"


@dataclass(frozen=True)
class DetectionConfig:
    """The contents of ``config/detection.yaml``.

    Attributes
    ----------
    default_method : DetectionMethod
        The method :func:`make_detector` builds when asked for ``"default"``.
    mmae : MMAESettings
        Tuning of the MMAE bank.
    glr : GLRSettings
        Tuning of the GLR test.
    source : Path
        The file read.
    """

    default_method: DetectionMethod
    mmae: MMAESettings
    glr: GLRSettings
    source: Path


def as_method(value: DetectionMethod | str) -> DetectionMethod:
    """``value`` as a :class:`DetectionMethod`, or UnknownNameError naming the choices."""
    try:
        return DetectionMethod(value)
    except ValueError:
        raise UnknownNameError(
            f"unknown detection method {value!r}; expected one of {', '.join(m.value for m in DetectionMethod)}"
        ) from None


def _actuator_order(value: ActuatorOrder | str) -> ActuatorOrder:
    try:
        return ActuatorOrder(value)
    except ValueError:
        raise UnknownNameError(
            f"unknown actuator order {value!r}; expected one of {', '.join(o.value for o in ActuatorOrder)}"
        ) from None


def _get_losses(section: Mapping[str, Any], where: str) -> tuple[float, ...]:
    if "partial_losses" not in section:
        raise ConfigError(f"{where}: missing key 'partial_losses'")
    value = section["partial_losses"]
    if not isinstance(value, list) or not value:
        raise ConfigError(f"{where}: 'partial_losses' must be a non-empty list of numbers in (0, 1), found {value!r}")
    losses = [as_float(v, f"{where}: partial_losses") for v in value]
    if len(set(losses)) != len(losses):
        raise ConfigError(f"{where}: 'partial_losses' has a loss twice, found {value!r} (each is a test of its own)")
    return tuple(losses)


def _get_int(section: dict, key: str, where: str) -> int:
    value = section.get(key)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(f"{where}: '{key}' must be an integer, found {value!r}")
    return value


def read_detection_config(path: Path) -> DetectionConfig:
    """Read and check a detection file (``config/detection.yaml``)."""
    data = load_yaml(path)
    where = str(path)
    mmae = get_section(data, "mmae", where)
    glr = get_section(data, "glr", where)
    try:
        return DetectionConfig(
            default_method=as_method(data.get("default_method")),
            mmae=MMAESettings(
                probability_floor=get_float(mmae, "probability_floor", f"{where}: mmae", positive=True),
                declare_probability=get_float(mmae, "declare_probability", f"{where}: mmae", positive=True),
                confirm_samples=_get_int(dict(mmae), "confirm_samples", f"{where}: mmae"),
                stuck_walk_rad_per_sqrt_s=get_float(mmae, "stuck_walk_rad_per_sqrt_s", f"{where}: mmae"),
            ),
            glr=GLRSettings(
                threshold=get_float(glr, "threshold", f"{where}: glr", positive=True),
                isolation_margin=get_float(glr, "isolation_margin", f"{where}: glr"),
                window_samples=_get_int(dict(glr), "window_samples", f"{where}: glr"),
                kind_wait_samples=_get_int(dict(glr), "kind_wait_samples", f"{where}: glr"),
                partial_losses=_get_losses(glr, f"{where}: glr"),
            ),
            source=Path(path),
        )
    except ConfigError as exc:
        msg = str(exc)
        raise type(exc)(msg if msg.startswith(where) else f"{where}: {msg}") from None


@cache
def load_detection_config(directory: Path | None = None) -> DetectionConfig:
    """Read ``config/detection.yaml`` (cached)."""
    base = directory if directory is not None else config_dir()
    return read_detection_config(base / DETECTION_FILE)


def make_detector(
    method: DetectionMethod | str,
    flight_condition: str | FlightCondition,
    *,
    variant: OutputVariant = OutputVariant.STANDARD,
    sensor_noise: str | None = "default",
    turbulence: Severity | str | None = "moderate",
    computation_delay_s: float = 0.0,
    period_s: float = 0.02,
    failures: Iterable[FailureMode] | None = None,
    limits: bool = False,
    settings: MMAESettings | GLRSettings | None = None,
    surface_sensors: bool = False,
    actuator_order: ActuatorOrder | str = ActuatorOrder.SECOND,
) -> FailureDetector:
    """A failure detector for one flight condition.

    Parameters
    ----------
    method : DetectionMethod or str
        ``mmae``, ``glr``, or ``default`` (the file's ``default_method``).
    flight_condition : str or FlightCondition
        E.g. ``"0.9M"``.
    variant : OutputVariant
        STANDARD, or ROLL for the roll maneuver's outputs.
    sensor_noise : str or None
        Sensor profile the measurement-noise covariance comes from; None: perfect sensors.
    turbulence : Severity or str or None
        Dryden severity modelled in the filters; None: still air.
    computation_delay_s : float
        When the command of sample k reaches the surfaces: t_k + this (s).
    period_s : float
        Sampling period T (s), the controller's.
    failures : iterable of FailureMode, optional
        The candidates; default all of :data:`~afti_fcs.core.failures.FAILURE_MODES`.
    limits : bool
        Whether the surfaces fly with the Table 3-1 position and rate limits (as
        ``SimulationOptions.limits``): the actuator model then applies them.
    settings : MMAESettings or GLRSettings, optional
        Tuning of the chosen method; default from ``config/detection.yaml``.
    surface_sensors : bool
        Whether the aircraft has position sensors on its six surfaces and the detector
        reads them (noise from ``sensor_noise``'s ``surfaces`` section); default False:
        analytical redundancy alone, from the measurement and the commands.
    actuator_order : ActuatorOrder or str
        The actuator chains of the detector's model, as the plant's (Eq. 2-39 ``second``,
        the default, or Eq. 2-38 ``fourth``).

    Raises
    ------
    UnknownNameError
        Unknown method, flight condition or severity.
    ConfigError
        Settings of the other method, or inconsistent hypotheses.
    """
    config = load_detection_config()
    chosen = config.default_method if method == "default" else as_method(method)
    fc = flight_condition if isinstance(flight_condition, FlightCondition) else load_flight_condition(flight_condition)
    candidates = tuple(FAILURE_MODES.values()) if failures is None else tuple(failures)
    if chosen is DetectionMethod.MMAE:
        mmae = config.mmae if settings is None else settings
        if not isinstance(mmae, MMAESettings):
            raise ConfigError(f"method mmae takes MMAESettings, found {type(settings).__name__}")
        walk = mmae.stuck_walk_rad_per_sqrt_s
    else:
        glr = config.glr if settings is None else settings
        if not isinstance(glr, GLRSettings):
            raise ConfigError(f"method glr takes GLRSettings, found {type(settings).__name__}")
        walk = config.mmae.stuck_walk_rad_per_sqrt_s  # unused by the signatures (healthy filter only)
    models = build_models(
        fc,
        variant=variant,
        sensor_noise=sensor_noise,
        turbulence=turbulence,
        period_s=period_s,
        failures=candidates,
        stuck_walk_rad_per_sqrt_s=walk,
        surface_sensors=surface_sensors,
    )
    actuators = ActuatorModel(
        fc,
        variant=variant,
        period_s=period_s,
        computation_delay_s=computation_delay_s,
        limits=SurfaceLimits.from_table(fc) if limits else None,
        actuator_order=_actuator_order(actuator_order),
    )
    if chosen is DetectionMethod.MMAE:
        return MMAEDetector(models, actuators, mmae)
    return GLRDetector(models, actuators, glr)


def detect_run(
    result: SimulationResult, detector: FailureDetector, *, stop_at_detection: bool = False
) -> tuple[Detection | None, np.ndarray]:
    """Run ``detector`` (reset first) over a batch run's measured y, x1_dot and commands.

    Parameters
    ----------
    result : SimulationResult
        A run of :func:`~afti_fcs.core.simulation.simulate` (its ``y_measured``,
        ``x1dot_measured`` and ``command``: what the flight computer had; and
        ``surface_measured`` for a detector with surface sensors).
    detector : FailureDetector
        Built for the run's flight condition, period and computation delay.
    stop_at_detection : bool
        Stop at the declaring sample (the later rows of the history are NaN).

    Returns
    -------
    detection : Detection or None
        What the detector declared, if anything.
    evidence : numpy.ndarray
        (n_samples, n_hypotheses) evidence at every sample, columns ``detector.hypotheses``.

    Raises
    ------
    ConfigError
        The run has no measured signals, or its period is not the detector's.
    """
    if result.y_measured is None or result.x1dot_measured is None:
        raise ConfigError("the run has no measured y and x1_dot (fly it with afti_fcs.core.simulation.simulate)")
    n = len(result.t_s)
    if n > 1:
        period = float(result.t_s[1] - result.t_s[0])
        if not np.isclose(period, detector.period_s, rtol=1e-9, atol=0.0):
            raise ConfigError(f"the run is sampled every {period:g} s; the detector expects {detector.period_s:g} s")
    surfaces = result.surface_measured
    if detector.surface_sensors and surfaces is None:
        raise ConfigError("the run has no surface sensor readings; the detector reads them")
    detector.reset()
    evidence = np.full((n, len(detector.hypotheses)), np.nan)
    for k in range(n):
        surface = None if surfaces is None else surfaces[k]
        step = detector.update(k, result.y_measured[k], result.x1dot_measured[k], result.command[k], surface)
        evidence[k] = list(step.evidence.values())
        if stop_at_detection and step.detection is not None:
            break
    return detector.detection, evidence
