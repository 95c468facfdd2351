"""What every failure detector returns and the loop they share.

A detector is stepped once per sample k = 0, 1, 2, ... with what the flight computer
has at that sample: the measurement (y, x1_dot) of sample k and the physical surface
command it computed from it (which reaches the surfaces at t_k + the computation
delay), and the surface position sensors' reading of sample k where the detector was
built with them (otherwise it ignores them: analytical redundancy alone). It answers
with its evidence for every hypothesis and, once it has declared, the latched
:class:`Detection`. No randomness inside: the same inputs give the same
outputs, bit for bit.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from enum import Enum

import numpy as np

from afti_fcs.core.detection.hypotheses import HEALTHY
from afti_fcs.core.errors import ConfigError, SimulationError
from afti_fcs.core.failures import FailureMode
from afti_fcs.core.indices import N_AIRCRAFT_STATES, N_OUTPUTS, N_SURFACES
from afti_fcs.core.sensors import N_SURFACE_SENSORS


class DetectionMethod(str, Enum):
    """Failure-detection methods of :mod:`afti_fcs.core.detection`."""

    MMAE = "mmae"
    """Bank of Kalman filters, Bayesian hypothesis probabilities (multiple-model adaptive estimation)."""
    GLR = "glr"
    """Healthy Kalman filter's innovations, generalized likelihood ratio over the onset time per failure."""


@dataclass(frozen=True)
class Detection:
    """A declared failure.

    Attributes
    ----------
    failure : FailureMode
        The failure isolated (surface and kind); a partial one with the effectiveness
        the method estimated (GLR), or its hypothesis' (MMAE).
    time_s : float
        Time of the sample at which it was declared, k T (s).
    confidence : float
        In [0, 1]: the hypothesis' probability (MMAE) or its posterior against
        healthy and the other failures from the likelihood ratios, equal priors (GLR;
        a surface named floating for a jam near trim: the two kinds' together).
    """

    failure: FailureMode
    time_s: float
    confidence: float


@dataclass(frozen=True)
class DetectorStep:
    """What a detector says after one sample.

    Attributes
    ----------
    evidence : dict[str, float]
        Per hypothesis (``healthy``, then the failure names): a probability for MMAE
        (they sum to 1), the log-likelihood ratio against healthy for GLR (healthy 0).
    detection : Detection or None
        None until the detector declares; from that sample on, the same Detection (latched).
    new : bool
        True only at the sample of the declaration.
    """

    evidence: dict[str, float]
    detection: Detection | None
    new: bool = False


Candidate = tuple[int, float] | tuple[int, float, FailureMode | None]
"""What a method's step proposes to declare: (failure index, confidence[, the failure as estimated])."""


def _vector(value: np.ndarray, n: int, what: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.shape != (n,):
        raise SimulationError(f"detector input '{what}' must have {n} entries, found {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise SimulationError(f"detector input '{what}' must be finite, found {arr.tolist()}")
    return arr


class FailureDetector(abc.ABC):
    """Common loop of the detectors: input checks, sample order, latching.

    Parameters
    ----------
    method : DetectionMethod
        Which method this is.
    hypotheses : tuple[str, ...]
        ``healthy`` first, then the failure names, in evidence order.
    failures : tuple[FailureMode, ...]
        The failure hypotheses (the names after ``healthy``).
    period_s : float
        Sampling period T (s).
    surface_sensors : bool
        Whether the detector reads the six surface position sensors.
    """

    def __init__(
        self,
        method: DetectionMethod,
        hypotheses: tuple[str, ...],
        failures: tuple[FailureMode, ...],
        period_s: float,
        *,
        surface_sensors: bool = False,
    ) -> None:
        if hypotheses != (HEALTHY, *(f.name for f in failures)):
            raise ConfigError(f"detector hypotheses must be '{HEALTHY}' then the failures; found {hypotheses}")
        self.method = method
        self.hypotheses = hypotheses
        self.failures = failures
        self.period_s = float(period_s)
        self.surface_sensors = bool(surface_sensors)
        self.trim_resolution_rad = np.zeros(N_SURFACES)
        """(7,) per surface: the smallest jam (rad) the method tells from the surface floating (its subclass sets it:
        :meth:`~afti_fcs.core.detection.kalman.FilterBank.trim_resolution_rad` at its own decision level)."""
        self._next = 0
        self._detection: Detection | None = None

    @property
    def detection(self) -> Detection | None:
        """The latched detection, None before the detector declares."""
        return self._detection

    def update(
        self, k: int, y: np.ndarray, x1dot: np.ndarray, command: np.ndarray, surfaces: np.ndarray | None = None
    ) -> DetectorStep:
        """Take sample ``k``: its measurement and the command computed from it.

        Parameters
        ----------
        k : int
            Sample index: 0, 1, 2, ... consecutive; 0 starts a new run (as :meth:`reset`).
        y : numpy.ndarray
            (6,) measured outputs of :class:`~afti_fcs.core.indices.Output` (ft/s, g, rad/s).
        x1dot : numpy.ndarray
            (8,) measured aircraft state rates (rad/s, ft/s^2, rad/s^2).
        command : numpy.ndarray
            (7,) physical surface commands of :class:`~afti_fcs.core.indices.Surface`
            computed at sample k (rad; thrust dT).
        surfaces : numpy.ndarray, optional
            (6,) surface position sensors at sample k (rad), in the order of
            :data:`~afti_fcs.core.sensors.SURFACE_SENSOR_NAMES`; read only by a detector
            built with ``surface_sensors``, which needs them.

        Raises
        ------
        SimulationError
            ``k`` is not the next sample, an input has the wrong length or is not finite,
            or a detector with surface sensors is given none.
        """
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)):
            raise SimulationError(f"detector sample index must be an integer, found {k!r}")
        if k == 0 and self._next != 0:
            self.reset()  # sample 0 starts a new run
        if k != self._next:
            raise SimulationError(f"detector expected sample {self._next}, found {k!r} (k = 0 starts a new run)")
        parts = [_vector(y, N_OUTPUTS, "y"), _vector(x1dot, N_AIRCRAFT_STATES, "x1dot")]
        if self.surface_sensors:
            if surfaces is None:
                raise SimulationError("this detector reads the surface position sensors: give their 6 readings")
            parts.append(_vector(surfaces, N_SURFACE_SENSORS, "surfaces"))
        z = np.concatenate(parts)
        u = _vector(command, N_SURFACES, "command")
        evidence, candidate = self._step(int(k), z, u)
        self._next += 1
        new = False
        if self._detection is None and candidate is not None:
            index, confidence = candidate[:2]
            estimated = candidate[2] if len(candidate) > 2 else None
            self._detection = Detection(
                failure=self.failures[index] if estimated is None else estimated,
                time_s=float(k) * self.period_s,
                confidence=float(min(max(confidence, 0.0), 1.0)),
            )
            new = True
        return DetectorStep(
            evidence={name: float(e) for name, e in zip(self.hypotheses, evidence)},
            detection=self._detection,
            new=new,
        )

    def reset(self) -> None:
        """Back to sample 0 at trim, nothing declared."""
        self._next = 0
        self._detection = None
        self._reset()

    @abc.abstractmethod
    def _step(self, k: int, z: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, Candidate | None]:
        """Evidence per hypothesis, and the :data:`Candidate` if the rule to declare holds now."""

    @abc.abstractmethod
    def _reset(self) -> None:
        """Method-specific part of :meth:`reset`."""
