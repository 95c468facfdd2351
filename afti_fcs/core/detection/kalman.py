"""Kalman filters for the detection hypotheses: gain schedules and a vectorised bank.

The models are linear, time-invariant and exact (:mod:`.hypotheses`), so every filter
runs on a precomputed gain schedule: the Riccati recursion from the known initial
covariance for the first samples (the gust states start from their stationary
covariance, far wider than the steady-state error), then the steady-state gain of the
discrete algebraic Riccati equation. On healthy data the healthy filter's normalised
innovation squared averages m (14 measurements, 20 with surface sensors) from the second sample on, which
is what makes its innovations usable as white residuals.

Filter form (predictor-corrector, one step per sample k), with the surfaces' known
deflections delta[k] and contributions c[k] (:mod:`.actuators`) weighted by the
hypothesis (:mod:`.hypotheses`)::

    r[k]     = z[k] - H x[k|k-1] - G delta[k]                  innovation, cov S[k]
    x[k|k]   = x[k|k-1] + K[k] r[k]
    x[k+1|k] = Phi x[k|k] + c[k] w                             (aircraft rows)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from afti_fcs.core.detection.hypotheses import HypothesisModel
from afti_fcs.core.errors import DesignError
from afti_fcs.core.indices import N_AIRCRAFT_STATES

TRANSIENT_SAMPLES = 10
"""Samples of time-varying gain before the steady-state one (the gust prior has decayed by then)."""


@dataclass(frozen=True, eq=False)
class GainSchedule:
    """Kalman gains, inverse innovation covariances and their log-determinants by sample.

    Entry i < N applies at sample k = i; the last entry (the steady state) at every k >= N.

    Attributes
    ----------
    K : numpy.ndarray
        (N + 1, n, m) gains (m measurements).
    S_inv : numpy.ndarray
        (N + 1, m, m) inverse innovation covariances.
    log_det_S : numpy.ndarray
        (N + 1,) log-determinants of S (thesis units).
    """

    K: np.ndarray
    S_inv: np.ndarray
    log_det_S: np.ndarray

    def index(self, k: int) -> int:
        """Row of the schedule that applies at sample ``k``."""
        return min(k, self.K.shape[0] - 1)


def _gain(model: HypothesisModel, P: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    S = model.H @ P @ model.H.T + model.R
    S = 0.5 * (S + S.T)
    chol = scipy.linalg.cho_factor(S, lower=True)
    S_inv = scipy.linalg.cho_solve(chol, np.eye(S.shape[0]))
    K = P @ model.H.T @ S_inv
    return K, 0.5 * (S_inv + S_inv.T), 2.0 * float(np.sum(np.log(np.diag(chol[0]))))


def steady_state_covariance(model: HypothesisModel) -> np.ndarray:
    """Steady-state prediction covariance P = cov(x[k] - x[k|k-1]) (scipy's discrete ARE).

    Raises
    ------
    DesignError
        The Riccati equation has no stabilising solution (a mode neither driven
        nor seen, or the solver fails).
    """
    try:
        P = scipy.linalg.solve_discrete_are(model.Phi.T, model.H.T, model.Q, model.R)
    except (np.linalg.LinAlgError, ValueError) as exc:
        # Nearly noise-free models (still air, perfect sensors) can defeat the Schur reordering;
        # the Riccati recursion itself still converges.
        P = _iterate_riccati(model)
        if P is None:
            raise DesignError(f"hypothesis '{model.name}': no steady-state Kalman filter ({exc})") from None
    return 0.5 * (P + P.T)


def _iterate_riccati(model: HypothesisModel, *, max_samples: int = 100_000, rtol: float = 1e-12) -> np.ndarray | None:
    """Steady state of the Joseph-form recursion from P0 + Q, or None if it does not settle."""
    P = np.array(model.P0 + model.Q, dtype=float)
    eye = np.eye(model.n_states)
    for _ in range(max_samples):
        K, _, _ = _gain(model, P)
        IKH = eye - K @ model.H
        P_next = model.Phi @ (IKH @ P @ IKH.T + K @ model.R @ K.T) @ model.Phi.T + model.Q
        P_next = 0.5 * (P_next + P_next.T)
        if not np.all(np.isfinite(P_next)):
            return None
        if np.abs(P_next - P).max() <= rtol * max(np.abs(P_next).max(), np.finfo(float).tiny):
            return P_next
        P = P_next
    return None


def gain_schedule(model: HypothesisModel, *, transient_samples: int = TRANSIENT_SAMPLES) -> GainSchedule:
    """Time-varying gains from ``model.P0`` for ``transient_samples``, then the steady state.

    The covariance recursion uses the Joseph form (it stays symmetric and positive
    semi-definite where the plain form drifts: the 0.9M plant is open-loop unstable).
    """
    Ks, S_invs, logdets = [], [], []
    P = np.array(model.P0, dtype=float)
    eye = np.eye(model.n_states)
    for _ in range(transient_samples):
        K, S_inv, logdet = _gain(model, P)
        Ks.append(K)
        S_invs.append(S_inv)
        logdets.append(logdet)
        IKH = eye - K @ model.H
        P = model.Phi @ (IKH @ P @ IKH.T + K @ model.R @ K.T) @ model.Phi.T + model.Q
        P = 0.5 * (P + P.T)
    K, S_inv, logdet = _gain(model, steady_state_covariance(model))
    Ks.append(K)
    S_invs.append(S_inv)
    logdets.append(logdet)
    return GainSchedule(K=np.array(Ks), S_inv=np.array(S_invs), log_det_S=np.array(logdets))


class FilterBank:
    """Kalman filters of several hypotheses stepped together (stacked arrays, one numpy call per stage).

    Parameters
    ----------
    models : sequence of HypothesisModel
        Same state layout for all.
    transient_samples : int
        Time-varying samples of each gain schedule.
    """

    def __init__(self, models: Sequence[HypothesisModel], *, transient_samples: int = TRANSIENT_SAMPLES) -> None:
        if not models:
            raise DesignError("a filter bank needs at least one hypothesis")
        n = models[0].n_states
        for m in models:
            if m.n_states != n or m.n_measurements != models[0].n_measurements:
                raise DesignError(
                    f"hypothesis '{m.name}' has {m.n_states} states and {m.n_measurements} measurements; "
                    f"expected those of '{models[0].name}'"
                )
        self.models = tuple(models)
        self.names = tuple(m.name for m in models)
        schedules = [gain_schedule(m, transient_samples=transient_samples) for m in models]
        self.schedules = tuple(schedules)
        self.Phi = np.stack([m.Phi for m in models])
        self.H = np.stack([m.H for m in models])
        self.weights = np.stack([m.weights for m in models])  # (h, 7)
        self.feedthrough = np.stack([m.feedthrough for m in models])  # (h, m, 7)
        self.K = np.stack([s.K for s in schedules])  # (h, N + 1, n, m)
        self.S_inv = np.stack([s.S_inv for s in schedules])
        self.log_det_S = np.stack([s.log_det_S for s in schedules])
        self._last = self.K.shape[1] - 1
        self.x = np.zeros((len(models), n))
        """Predicted states x[k|k-1] before :meth:`correct`, corrected x[k|k] after it."""

    def row(self, k: int) -> int:
        """Row of the gain schedules that applies at sample ``k``."""
        return min(k, self._last)

    def innovations(self, z: np.ndarray, deflection: np.ndarray) -> np.ndarray:
        """(h, m): r = z - H x[k|k-1] - G delta of every filter; ``deflection`` (7,) at sample k."""
        return z[None, :] - np.einsum("hmn,hn->hm", self.H, self.x) - self.feedthrough @ deflection

    def log_likelihoods(self, r: np.ndarray, k: int) -> np.ndarray:
        """(h,): log N(r; 0, S) of every filter's innovation, without the common -7 log(2 pi)."""
        i = self.row(k)
        quad = np.einsum("hm,hmp,hp->h", r, self.S_inv[:, i], r)
        return -0.5 * (quad + self.log_det_S[:, i])

    def correct(self, r: np.ndarray, k: int) -> None:
        """x[k|k] = x[k|k-1] + K r, in place."""
        self.x += np.einsum("hnm,hm->hn", self.K[:, self.row(k)], r)

    def predict(self, contribution: np.ndarray) -> None:
        """x[k+1|k] = Phi x[k|k] + c w (aircraft rows), in place; ``contribution`` (8, 7) of period k."""
        self.x = np.einsum("hij,hj->hi", self.Phi, self.x)
        self.x[:, :N_AIRCRAFT_STATES] += self.weights @ contribution.T

    def trim_resolution_rad(self, log_likelihood_ratio: float) -> np.ndarray:
        """(7,) per surface: the smallest constant deflection (rad) one measurement tells from trim.

        A jam delta of surface j adds G_j delta to z, where G_j is the first (healthy)
        hypothesis' feedthrough column; in one sample its log-likelihood ratio against trim is
        delta^2 G_j' S^-1 G_j / 2 (steady S). The value returned reaches ``log_likelihood_ratio``;
        below it a surface stuck there and one floating (held at trim, Eq. 2-41) differ by less
        than the test can tell, and a constant force the gust states absorb over later samples.
        """
        G = self.feedthrough[0]
        info = np.einsum("mj,mp,pj->j", G, self.S_inv[0, self._last], G)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.sqrt(2.0 * float(log_likelihood_ratio) / info)

    def reset(self) -> None:
        """Back to trim: every state zero (the prior mean)."""
        self.x[:] = 0.0
