"""Porter's discrete PI law as a running controller (Eqs. A-5, A-6, A-17, A-18).

The same object runs in the batch simulator and in the ROS controller node, so
both fly exactly one control law.
"""

from __future__ import annotations

from enum import Enum

import numpy as np

from afti_fcs.core.errors import SimulationError
from afti_fcs.core.porter import PorterGains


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
