"""Multiple-model adaptive estimation: a bank of Kalman filters and Bayes' rule on their innovations.

One steady-state Kalman filter per hypothesis (healthy, and every failure of
:mod:`.hypotheses`), all fed the same measurement and commands. At each sample the
probability of hypothesis i is updated by the likelihood of its innovation::

    p_i[k] = p_i[k-1] N(r_i[k]; 0, S_i) / sum_j p_j[k-1] N(r_j[k]; 0, S_j)

then floored at ``probability_floor`` and renormalised, so a hypothesis the data
have ruled out can come back when the aircraft changes (Maybeck's lower bound).

A failure that happens mid-run
------------------------------
A failure filter run on healthy data from t = 0 would drift on a wrong model long
before its failure happens. So while healthy is the most probable hypothesis, every
failure filter restarts at each sample from the healthy filter's corrected estimate
(x[k|k]); its next innovation then tests "the failure happened in the last period"
against healthy. Once a failure hypothesis leads, the restarts stop and each filter
runs on its own model. A stuck filter restarts with the actuator model's deflection
now as its jammed deflection (a constant decoupled from the command, with a small
random walk so the steady-state filter keeps settling it).

Declaring
---------
When the most probable failure hypothesis stays at or above ``declare_probability``
for ``confirm_samples`` consecutive samples, it is declared with its probability as
the confidence. Why the floor sets the false-alarm rate: with restarts, the log-odds
of a failure against healthy climbs from about log(floor) by the one-step
log-likelihood ratios, whose exponential is a martingale under healthy data; by
Ville's inequality each climb from the floor to ``declare_probability`` has a
probability at most floor / declare_probability, and a run offers at most one climb
per sample per hypothesis (``config/detection.yaml`` gives the numbers).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.special

from afti_fcs.core.detection.actuators import ActuatorModel
from afti_fcs.core.detection.base import Candidate, DetectionMethod, FailureDetector
from afti_fcs.core.detection.hypotheses import HEALTHY, HypothesisModel
from afti_fcs.core.detection.kalman import FilterBank
from afti_fcs.core.errors import ConfigError
from afti_fcs.core.failures import FailureMode


@dataclass(frozen=True)
class MMAESettings:
    """Tuning of :class:`MMAEDetector` (reasoning in ``config/detection.yaml``).

    Attributes
    ----------
    probability_floor : float
        Lower bound of every hypothesis' probability, in (0, 1 / n_hypotheses).
    declare_probability : float
        Probability a failure hypothesis must reach, in (0.5, 1).
    confirm_samples : int
        Consecutive samples it must stay there (>= 1).
    stuck_walk_rad_per_sqrt_s : float
        Random walk of a jammed deflection in its filter (rad/sqrt(s)).
    """

    probability_floor: float
    declare_probability: float
    confirm_samples: int
    stuck_walk_rad_per_sqrt_s: float

    def __post_init__(self) -> None:
        if not 0.0 < self.probability_floor < 1e-2:
            raise ConfigError(f"mmae probability_floor must be in (0, 0.01), found {self.probability_floor!r}")
        if not 0.5 < self.declare_probability < 1.0:
            raise ConfigError(f"mmae declare_probability must be in (0.5, 1), found {self.declare_probability!r}")
        if isinstance(self.confirm_samples, bool) or not isinstance(self.confirm_samples, int):
            raise ConfigError(f"mmae confirm_samples must be an integer, found {self.confirm_samples!r}")
        if self.confirm_samples < 1:
            raise ConfigError(f"mmae confirm_samples must be >= 1, found {self.confirm_samples!r}")
        if not (np.isfinite(self.stuck_walk_rad_per_sqrt_s) and self.stuck_walk_rad_per_sqrt_s >= 0.0):
            raise ConfigError(f"mmae stuck_walk_rad_per_sqrt_s must be >= 0, found {self.stuck_walk_rad_per_sqrt_s!r}")


class MMAEDetector(FailureDetector):
    """Bank of Kalman filters with Bayesian hypothesis probabilities (see the module docstring).

    Parameters
    ----------
    models : sequence of HypothesisModel
        Healthy first, then the failures (:func:`~.hypotheses.build_models`).
    actuators : ActuatorModel
        The detector's actuator model (deflections and their contributions from the commands).
    settings : MMAESettings
        Floor, declaration probability and persistence.
    """

    def __init__(self, models: Sequence[HypothesisModel], actuators: ActuatorModel, settings: MMAESettings) -> None:
        if not models or models[0].failure is not None:
            raise ConfigError(f"the MMAE bank needs the '{HEALTHY}' model first")
        failures: tuple[FailureMode, ...] = tuple(m.failure for m in models[1:] if m.failure is not None)
        if len(failures) != len(models) - 1:
            raise ConfigError("every MMAE model after the first must carry its failure")
        if settings.probability_floor * len(models) >= 1.0:
            raise ConfigError(
                f"mmae probability_floor {settings.probability_floor:g} is too high for {len(models)} hypotheses"
            )
        super().__init__(
            DetectionMethod.MMAE,
            tuple(m.name for m in models),
            failures,
            models[0].period_s,
            surface_sensors=models[0].surface_sensors,
        )
        self.settings = settings
        self.bank = FilterBank(models)
        self.actuators = actuators
        p = settings.declare_probability
        self.trim_resolution_rad = self.bank.trim_resolution_rad(float(np.log(p / (1.0 - p))))
        """(7,) per surface: a jam within this of trim is the floating surface to the data (rad)."""
        jammed = [(1 + i, int(f.surface)) for i, (f, m) in enumerate(zip(failures, models[1:])) if m.jammed]
        self._jammed_rows = np.array([row for row, _ in jammed], dtype=int)
        self._jammed_surfaces = np.array([surface for _, surface in jammed], dtype=int)
        self._jam = models[0].layout.jam
        self._log_floor = float(np.log(settings.probability_floor))
        self._reset()

    def _reset(self) -> None:
        self.bank.reset()
        self.actuators.reset()
        n = len(self.hypotheses)
        p = np.full(n, self.settings.probability_floor)
        p[0] = 1.0 - (n - 1) * self.settings.probability_floor  # the aircraft takes off healthy
        self._log_p = np.log(p)
        self._leader = -1
        self._held = 0

    @property
    def probabilities(self) -> np.ndarray:
        """Current probability of every hypothesis, healthy first."""
        return np.exp(self._log_p)

    def _step(self, k: int, z: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, Candidate | None]:
        bank = self.bank
        surfaces = self.actuators.step(u)
        r = bank.innovations(z, surfaces.deflection)
        log_p = self._log_p + bank.log_likelihoods(r, k)
        log_p -= scipy.special.logsumexp(log_p)
        log_p = np.maximum(log_p, self._log_floor)
        log_p -= scipy.special.logsumexp(log_p)
        self._log_p = log_p
        bank.correct(r, k)
        if int(np.argmax(log_p)) == 0:
            bank.x[1:] = bank.x[0]  # restart every failure filter from the healthy estimate
            bank.x[self._jammed_rows, self._jam] = surfaces.deflection[self._jammed_surfaces]
        bank.predict(surfaces.contribution)
        p = np.exp(log_p)
        leader = int(np.argmax(p[1:]))
        if p[1 + leader] >= self.settings.declare_probability:
            self._held = self._held + 1 if leader == self._leader else 1
        else:
            self._held = 0
        self._leader = leader
        if self._held >= self.settings.confirm_samples:
            return p, (leader, float(p[1 + leader]))
        return p, None
