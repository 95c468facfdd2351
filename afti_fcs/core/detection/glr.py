"""Residual generator and sequential test: the healthy Kalman filter's innovations, a GLR per failure.

Residuals
---------
One Kalman filter on the healthy model (:mod:`.kalman`). On healthy data its
innovations r[k] are white with covariance S[k]; the models are exact, so this holds
to the sample (the normalised innovation squared averages the number of measurements).

Signatures
----------
A failure changes which surface contributions act (:mod:`.hypotheses`). Written as an
additive fault on the healthy model, from the onset period theta on::

    x[k+1] = Phi x[k] + c[k] 1 + phi_x[k],   z[k] = H x[k] + [D; B] delta[k] + phi_z[k]

with, for surface j, floating or partial (effectiveness e; floating e = 0)::

    phi_x = -(1 - e) c_j[k],   phi_z = -(1 - e) [D_j; B_j] delta_j[k]

and stuck (jammed at its deflection of the onset)::

    phi_x = Gamma_j delta_j[theta] - c_j[k],   phi_z = [D_j; B_j] (delta_j[theta] - delta_j[k])

all known without surface sensors: the actuator model gives delta and c from the
commands (:mod:`.actuators`). In general phi_z = (G_f - G_healthy) delta[k] + h_jam
delta_j[theta], with the hypotheses' feedthroughs G and the stuck model's jam column
h_jam of H; with surface sensors their rows add -delta_j[k] for a floating surface
(it reads 0) and delta_j[theta] - delta_j[k] for a stuck one. The fault's effect on the healthy filter's innovations,
the signature rho, follows the filter's error recursion::

    eps[k+1] = Phi (I - K H) eps[k] + phi_x[k] - Phi K phi_z[k],    rho[k] = H eps[k] + phi_z[k]

Test
----
For each failure f and each onset theta in the last ``window_samples`` periods, the
log-likelihood ratio of "f from theta" against healthy is::

    l(f, theta; k) = sum_{i <= k} rho' S^-1 r - 0.5 rho' S^-1 rho

The magnitude of floating (1) and stuck (1) failures is known, so each is a simple
likelihood ratio. A partial failure's loss nu = 1 - e is not: its signature is nu
times the unit one (rho_u: the hypothesis' signature divided by its nominal loss; without
surface sensors that of the floating surface), so l(nu) = nu a - nu^2 b / 2
with a = sum rho_u' S^-1 r and b = sum rho_u' S^-1 rho_u, and the test takes the
largest over a grid of losses (``partial_losses``), each a simple likelihood ratio
again. At the declaration the loss is estimated, nu_hat = a / b (least squares, its
std 1 / sqrt(b)), and the detection names the partial failure with effectiveness
1 - nu_hat, which the redesign then uses. The statistic of f is
g_f = max(0, max_theta l). The detector
declares the f with the largest g_f once g_f >= ``threshold`` and g_f leads every other
failure by ``isolation_margin`` (the log-likelihood ratio between the two failures).
If the surface is isolated (the lead holds over every failure of another surface) but
its kinds stay within the margin, two cases. A floating surface and one stuck within
the trim resolution of trim (:meth:`~.kalman.FilterBank.trim_resolution_rad` at the
isolation margin: the jam one sample tells from trim) are the same aircraft in the
thesis' model, a floating surface being one held at trim (Eq. 2-41), and differ after
the first samples only by a constant force and moment that the filter's gust states
absorb: the detection names the surface floating at once, with both kinds' posterior,
where the jam is near trim at every onset the data allows (those whose statistic is
within the margin of the best: an onset a sample off may leave the jam off trim). With
surface sensors the two do separate, slowly (a stuck surface reads its jam, a floating
one its trim): there the resolution is what the kind wait's samples tell together.
Other kinds may separate as the surface is commanded: the detector waits up to
``kind_wait_samples`` for the margin, then declares the leading kind with the lower
confidence its posterior then has. (Floating and stuck both mean the controller
must drop the surface.)

While some g_f is above the threshold but the failure is not yet isolated, the window
stops sliding: the onset is among the tested ones, and letting it age out would decide
between two look-alike failures (a floating surface and one stuck near trim) by which
statistic loses its best onset first rather than by the data.

Why the threshold bounds false alarms: under healthy data exp(l(f, theta; k)) is a
martingale in k (rho is known one sample ahead), so by Ville's inequality
P(sup_k l >= h) <= e^-h for each (f, theta); a run of n samples has at most
n_tests x n onsets, with n_tests the floating and stuck failures plus each partial
one once per grid loss, so P(false alarm per run) <= n_tests n e^-h
(``config/detection.yaml`` gives the numbers).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from afti_fcs.core.detection.actuators import ActuatorModel
from afti_fcs.core.detection.base import Candidate, DetectionMethod, FailureDetector
from afti_fcs.core.detection.hypotheses import HEALTHY, HypothesisModel
from afti_fcs.core.detection.kalman import FilterBank
from afti_fcs.core.errors import ConfigError
from afti_fcs.core.failures import FAILURE_MODES, FailureKind, FailureMode, floating
from afti_fcs.core.indices import Surface

EFFECTIVENESS_RANGE = (0.01, 0.99)
"""An estimated effectiveness is kept inside this range: a partial failure's is in (0, 1); below it the
surface is declared floating, above it the estimate is held at its top."""


@dataclass(frozen=True)
class GLRSettings:
    """Tuning of :class:`GLRDetector` (reasoning in ``config/detection.yaml``).

    Attributes
    ----------
    threshold : float
        h: the log-likelihood ratio against healthy to declare (> 0).
    isolation_margin : float
        Lead of the declared failure's statistic over every other failure's (>= 0).
    window_samples : int
        Onset times tested: the last ``window_samples`` periods (>= 1).
    kind_wait_samples : int
        Samples (>= 0) to wait, once the surface is isolated, for its kinds to separate
        before declaring the leading kind anyway.
    partial_losses : tuple[float, ...]
        Losses of effectiveness nu = 1 - e, each in (0, 1), a partial failure is tested at.
    """

    threshold: float
    isolation_margin: float
    window_samples: int
    kind_wait_samples: int
    partial_losses: tuple[float, ...] = (0.5,)

    def __post_init__(self) -> None:
        if not (np.isfinite(self.threshold) and self.threshold > 0.0):
            raise ConfigError(f"glr threshold must be > 0, found {self.threshold!r}")
        if not (np.isfinite(self.isolation_margin) and self.isolation_margin >= 0.0):
            raise ConfigError(f"glr isolation_margin must be >= 0, found {self.isolation_margin!r}")
        if isinstance(self.window_samples, bool) or not isinstance(self.window_samples, int):
            raise ConfigError(f"glr window_samples must be an integer, found {self.window_samples!r}")
        if self.window_samples < 1:
            raise ConfigError(f"glr window_samples must be >= 1, found {self.window_samples!r}")
        if isinstance(self.kind_wait_samples, bool) or not isinstance(self.kind_wait_samples, int):
            raise ConfigError(f"glr kind_wait_samples must be an integer, found {self.kind_wait_samples!r}")
        if self.kind_wait_samples < 0:
            raise ConfigError(f"glr kind_wait_samples must be >= 0, found {self.kind_wait_samples!r}")
        losses = tuple(self.partial_losses)
        if not losses or not all(isinstance(v, (int, float)) and 0.0 < v < 1.0 for v in losses):
            raise ConfigError(f"glr partial_losses must be a non-empty list of numbers in (0, 1), found {losses!r}")
        object.__setattr__(self, "partial_losses", tuple(float(v) for v in losses))


class GLRDetector(FailureDetector):
    """Healthy Kalman filter plus a generalized likelihood ratio per failure (see the module docstring).

    Parameters
    ----------
    models : sequence of HypothesisModel
        Healthy first, then the failures (:func:`~.hypotheses.build_models`); only the
        healthy one is filtered, the failures give the weights and jams of the signatures.
    actuators : ActuatorModel
        The detector's actuator model (deflections and their contributions from the commands).
    settings : GLRSettings
        Threshold, isolation margin, onset window and kind wait.
    """

    def __init__(self, models: Sequence[HypothesisModel], actuators: ActuatorModel, settings: GLRSettings) -> None:
        if not models or models[0].failure is not None:
            raise ConfigError(f"the GLR detector needs the '{HEALTHY}' model first")
        failures: tuple[FailureMode, ...] = tuple(m.failure for m in models[1:] if m.failure is not None)
        if len(failures) != len(models) - 1 or not failures:
            raise ConfigError("the GLR detector needs at least one failure model, each carrying its failure")
        super().__init__(
            DetectionMethod.GLR,
            tuple(m.name for m in models),
            failures,
            models[0].period_s,
            surface_sensors=models[0].surface_sensors,
        )
        self.settings = settings
        self.actuators = actuators
        healthy = models[0]
        self.filter = FilterBank([healthy])
        self._n1 = healthy.layout.aircraft.stop
        self._weight_change = np.stack([m.weights - healthy.weights for m in models[1:]])  # (F, 7)
        self._feedthrough_change = np.stack([m.feedthrough - healthy.feedthrough for m in models[1:]])  # (F, m, 7)
        self._stuck = np.array([m.jammed for m in models[1:]])
        self._partial = np.array([f.kind is FailureKind.PARTIAL for f in failures])
        # a, b of a partial hypothesis (built at its nominal loss 1 - e) times these are the unit loss's
        self._unit = np.where(self._partial, 1.0 / np.maximum(1.0 - np.array([f.effectiveness for f in failures]),
                                                              1e-12), 1.0)  # fmt: skip
        self._losses = np.array(settings.partial_losses)
        self._jam_surface = np.array([int(f.surface) for f in failures])
        gamma = np.stack([m.Phi[: self._n1, m.layout.jam] for m in models[1:]])  # (F, 8); zero unless stuck
        self._jam_state = np.zeros((len(failures), healthy.n_states))  # how a jammed deflection enters phi_x
        self._jam_state[:, : self._n1] = gamma
        self._jam_output = np.stack([m.H[:, m.layout.jam] for m in models[1:]])  # (F, m); zero unless stuck
        surfaces = np.array([f.surface for f in failures])
        self._same_surface = surfaces[:, None] == surfaces[None, :]
        self._floating = np.array([f.kind is FailureKind.FLOATING for f in failures])
        self.trim_resolution_rad = self.filter.trim_resolution_rad(settings.isolation_margin)
        """(7,) per surface: a jam within this of trim is the floating surface to the data (rad; see _decide).
        Without surface sensors what one sample tells (later ones add nothing: the gust states absorb a
        constant force); with them, what the kind wait's samples tell together (a sensor reads the jam
        in each: 1 / sqrt(kind_wait_samples + 1) of it)."""
        if self.surface_sensors:
            self.trim_resolution_rad = self.trim_resolution_rad / np.sqrt(settings.kind_wait_samples + 1.0)
        self._reset()

    def _reset(self) -> None:
        F, W, n = len(self.failures), self.settings.window_samples, self.filter.x.shape[1]
        self.filter.reset()
        self.actuators.reset()
        self._eps = np.zeros((F, W, n))
        self._a = np.zeros((F, W))
        self._b = np.zeros((F, W))
        self._jam_value = np.zeros((F, W))  # delta_j[theta] of each stuck hypothesis and slot
        self._onset = np.full(W, -1)  # onset period theta of each slot; -1: empty
        self._surface_held = 0  # samples the leading surface has been isolated but not its kind
        self._best_slot = np.zeros(F, dtype=int)
        self._slot_llr = np.full((F, W), -np.inf)  # the last sample's log-likelihood ratio per failure and onset

    def _step(self, k: int, z: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, Candidate | None]:
        flt = self.filter
        row = flt.row(k)
        H = flt.H[0]
        K = flt.K[0, row]
        S_inv = flt.S_inv[0, row]
        surfaces = self.actuators.step(u)
        delta, c = surfaces.deflection, surfaces.contribution
        r = flt.innovations(z, delta)[0]
        S_inv_r = S_inv @ r
        live = (self._onset >= 0) & (self._onset < k)  # faults that started in an earlier period
        # Measurement faults at k: the lost part of the surface's output, and a jam's frozen one.
        lost_z = self._feedthrough_change @ delta  # (F, m)
        phi_z = lost_z[:, None, :] + self._jam_value[:, :, None] * self._jam_output[:, None, :]
        rho = self._eps @ H.T + phi_z
        self._a += np.where(live, rho @ S_inv_r, 0.0)
        self._b += np.where(live, np.sum((rho @ S_inv) * rho, axis=-1), 0.0)
        llr = np.where(live, self._llr(), -np.inf)
        self._slot_llr = llr
        self._best_slot = np.argmax(llr, axis=1)
        g = np.maximum(llr.max(axis=1), 0.0)
        flt.correct(r[None, :], k)
        # State faults of period k, then the signature states at k + 1.
        lost_x = np.zeros((len(self.failures), H.shape[1]))
        lost_x[:, : self._n1] = self._weight_change @ c.T
        phi_x = lost_x[:, None, :] + self._jam_value[:, :, None] * self._jam_state[:, None, :]
        A_err = flt.Phi[0] @ (np.eye(H.shape[1]) - K @ H)
        drive = flt.Phi[0] @ K  # (n, m)
        eps = self._eps @ A_err.T + phi_x - phi_z @ drive.T
        self._eps = np.where((self._onset >= 0)[None, :, None], eps, 0.0)
        # Above the threshold the onset is among the slots: keep them all until the failure is
        # isolated (a slot leaving the window would decide between look-alikes, not the data).
        if g.max() < self.settings.threshold:
            slot = int(np.argmin(self._onset))  # the oldest onset (or an empty slot) leaves, theta = k enters
            jam = np.where(self._stuck, delta[self._jam_surface], 0.0)
            self._onset[slot] = k
            self._eps[:, slot] = lost_x + jam[:, None] * self._jam_state
            self._a[:, slot] = 0.0
            self._b[:, slot] = 0.0
            self._jam_value[:, slot] = jam
        flt.predict(c)
        evidence = np.concatenate([[0.0], g])
        return evidence, self._decide(g)

    def _llr(self) -> np.ndarray:
        """(F, W) log-likelihood ratio of every failure and onset slot; partial ones at their best grid loss."""
        fixed = self._a - 0.5 * self._b
        if not self._partial.any():
            return fixed
        a_u = self._a * self._unit[:, None]
        b_u = self._b * (self._unit**2)[:, None]
        nu = self._losses[:, None, None]
        graded = (nu * a_u[None] - 0.5 * nu**2 * b_u[None]).max(axis=0)
        return np.where(self._partial[:, None], graded, fixed)

    def estimated_loss(self, index: int) -> float | None:
        """Least-squares loss nu_hat = a / b of partial failure ``index`` at its best onset now, in [0, 1]."""
        if not self._partial[index]:
            return None
        slot = int(self._best_slot[index])
        b = self._b[index, slot] * self._unit[index] ** 2
        if not b > 0.0:
            return None
        return float(np.clip(self._a[index, slot] * self._unit[index] / b, 0.0, 1.0))

    def _trim_look_alikes(self, kinds: np.ndarray) -> bool:
        """Whether failures ``kinds`` (indices, one surface) are its floating one and a jam within trim resolution."""
        if len(kinds) != 2 or self._floating[kinds].sum() != 1 or self._stuck[kinds].sum() != 1:
            return False
        stuck = int(kinds[self._stuck[kinds]][0])
        # Every onset the data leaves the jam (its statistic within the margin of the best) puts it near trim.
        llr = self._slot_llr[stuck]
        onsets = llr >= llr.max() - self.settings.isolation_margin
        jams = self._jam_value[stuck, onsets]
        return bool(np.all(np.abs(jams) <= self.trim_resolution_rad[self._jam_surface[stuck]]))

    def _declare(
        self, best: int, g: np.ndarray, confidence: float | None = None
    ) -> tuple[int, float, FailureMode | None]:
        """The declaration of failure ``best``: a partial one with its estimated effectiveness.

        Without surface sensors an estimate below the range's 1 % is the surface floating: at e = 0
        the two are one model (the surface's contributions gone, its actuator's state kept), so the
        detection names it so, where the surface can float (thrust cannot). With the sensors they
        differ (a floating surface reads its trim, a partial one its deflection): the estimate is held
        at 1 %.
        """
        loss = self.estimated_loss(best)
        failure = None
        if loss is not None:
            effectiveness = float(np.clip(1.0 - loss, *EFFECTIVENESS_RANGE))
            surface = self.failures[best].surface
            if 1.0 - loss < EFFECTIVENESS_RANGE[0] and not self.surface_sensors and _can_float(surface):
                failure = floating(surface)
            else:
                failure = self.failures[best].with_effectiveness(effectiveness)
        return best, _posterior(g, best) if confidence is None else confidence, failure

    def _decide(self, g: np.ndarray) -> tuple[int, float, FailureMode | None] | None:
        """(failure, confidence, failure as estimated) to declare now, or None (see the module docstring)."""
        best = int(np.argmax(g))
        if g[best] < self.settings.threshold:
            self._surface_held = 0
            return None
        lead = g[best] - g
        lead[best] = np.inf
        margin = self.settings.isolation_margin
        if np.all(lead >= margin):
            return self._declare(best, g)
        if np.all((lead >= margin) | self._same_surface[best]):
            # The surface is isolated, its kinds are not (yet). Floating and stuck within the
            # trim resolution are one aircraft to the data: declare floating, with both kinds'
            # posterior. Other look-alikes may still separate: wait for them.
            kinds = np.append(np.flatnonzero(lead < margin), best)  # its kinds within the margin
            if self._trim_look_alikes(kinds):
                floating_index = int(kinds[self._floating[kinds]][0])
                return self._declare(floating_index, g, confidence=sum(_posterior(g, i) for i in kinds))
            self._surface_held += 1
            if self._surface_held > self.settings.kind_wait_samples:
                return self._declare(best, g)
        else:
            self._surface_held = 0
        return None


def _can_float(surface: Surface) -> bool:
    """Whether ``surface`` has a floating failure (the throttle has none)."""
    return f"{surface.label}_floating" in FAILURE_MODES


def _posterior(g: np.ndarray, best: int) -> float:
    """Posterior of failure ``best`` among healthy and all failures, equal priors, log-LRs ``g`` against healthy."""
    return float(1.0 / (np.exp(-g[best]) + np.sum(np.exp(g - g[best]))))
