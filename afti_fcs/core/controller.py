"""Porter's discrete PI law as a running controller (Eqs. A-5, A-6, A-17, A-18).

The same object runs in the batch simulator and in the ROS controller node, so
both fly exactly one control law.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from afti_fcs.core.errors import SimulationError
from afti_fcs.core.indices import ModelKind, Surface
from afti_fcs.core.models import mixing_matrix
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
class SampleOutput:
    """What one controller sample computes (thesis units).

    ``z`` is the integrator value used at this sample (before its update),
    ``command`` the seven physical surface commands (rad; thrust dT).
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
        The surface the failed model leaves out.
    policy : IntegratorPolicy
        What the swap does to z.
    """

    def __init__(
        self,
        gains: PorterGains,
        *,
        start: ModelKind = ModelKind.HEALTHY,
        failed_gains: PorterGains | None = None,
        failed_surface: Surface = Surface.RIGHT_TAIL,
        policy: IntegratorPolicy = IntegratorPolicy.KEEP,
    ) -> None:
        self.law = PorterController(gains)
        self.active = start
        self.failed_gains = failed_gains
        self.failed_surface = failed_surface
        self.policy = policy
        self._mix = {k: mixing_matrix(k, failed_surface) for k in ModelKind}
        self.reconfiguration_time_s: float | None = None
        self.reconfigured_at_s: float | None = None

    @property
    def period_s(self) -> float:
        """Sampling period T (s)."""
        return self.law.period_s

    @property
    def gains(self) -> PorterGains:
        """The gains in use."""
        return self.law.gains

    def retarget(self, failed_gains: PorterGains | None, failed_surface: Surface) -> None:
        """Reconfigure, when due, to ``failed_gains`` for ``failed_surface`` instead (z and schedule kept)."""
        self.failed_gains = failed_gains
        self.failed_surface = failed_surface
        self._mix = {k: mixing_matrix(k, failed_surface) for k in ModelKind}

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
        output_map = self._mix[ModelKind.FAILED].T @ self._mix[ModelKind.HEALTHY]
        self.law.reconfigure(self.failed_gains, self.policy, output_map)
        self.active = ModelKind.FAILED
        self.reconfigured_at_s = t_s

    def sample(self, t_s: float, v: np.ndarray, y: np.ndarray, x1dot: np.ndarray) -> SampleOutput:
        """One sample at ``t_s``: swap gains if due, then u, e and the surface commands."""
        reconfigured = self.reconfiguration_due(t_s)
        if reconfigured:
            self.reconfigure_now(t_s)
        w = self.law.feedback(y, x1dot)
        z = self.law.z.copy()
        u, e = self.law.step(np.asarray(v, dtype=float), w)
        return SampleOutput(
            u=u, e=e, w=w, z=z, command=self._mix[self.active] @ u, active=self.active, reconfigured=reconfigured
        )
