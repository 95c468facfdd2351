"""Porter's high-gain error-actuated digital PI design (Eslinger 1984, Appendix A).

Regular plants (first Markov parameter CB of full rank) use K0 = [CB]^-1 Sigma
(Eq. A-10). Irregular plants replace C by F = C + M A_1 with x1 the first n - m
states (Eqs. A-12..A-14) and use K0 = [FB]^-1 Sigma (Eq. A-15); the scalar
epsilon of MULTI multiplies Sigma. K1 = alpha_bar K0 (Eqs. A-11, A-16). The
discrete control law, with forward gain 1/T, is (Eqs. A-5, A-6, A-17, A-18)::

    u(kT)      = (1/T) [K0 e(kT) + K1 z(kT)]
    z((k+1)T)  = z(kT) + T e(kT)
    e          = v - w,   w = y + M x1_dot = F x
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.signal

from afti_fcs.core.errors import ConfigError, DesignError
from afti_fcs.core.models import LinearModel


@dataclass(frozen=True)
class DesignParameters:
    """Porter design parameters of one case (Tables 5-1..5-14, D-1..D-42).

    Attributes
    ----------
    sampling_time_s : float
        Sampling period T (s); the thesis uses 0.02 s (50 Hz).
    alpha_bar : float
        Ratio of integral to proportional gain: K1 = alpha_bar K0.
    epsilon : float
        Multiplier of the weighting matrix.
    sigma : tuple[float, ...]
        Diagonal of Sigma, one weight per output.
    """

    sampling_time_s: float
    alpha_bar: float
    epsilon: float
    sigma: tuple[float, ...]

    def __post_init__(self) -> None:
        for name in ("sampling_time_s", "alpha_bar", "epsilon"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0.0:
                raise ConfigError(f"design parameter {name} must be a finite number > 0, found {value!r}")
        if not all(np.isfinite(s) and s > 0.0 for s in self.sigma):
            raise ConfigError(f"design parameter sigma must hold finite numbers > 0, found {list(self.sigma)}")
        object.__setattr__(self, "sigma", tuple(float(s) for s in self.sigma))


@dataclass(frozen=True)
class PorterGains:
    """Result of a Porter design.

    ``F`` maps the plant state to the fed-back signal w (w = F x), ``FB`` is
    the matrix that was inverted, ``regular`` says whether F = C sufficed.
    """

    K0: np.ndarray
    K1: np.ndarray
    F: np.ndarray
    M: np.ndarray
    FB: np.ndarray
    regular: bool
    parameters: DesignParameters


def first_markov_rank(model: LinearModel, *, tol: float = 1e-9) -> int:
    """Rank of CB (Appendix A: regular when it equals the number of inputs)."""
    return int(np.linalg.matrix_rank(model.C @ model.B, tol=tol * max(1.0, np.abs(model.C @ model.B).max())))


def feedback_matrix(model: LinearModel, M: np.ndarray | None) -> np.ndarray:
    """F = C + M [A11 A12] (Eqs. A-12..A-14); C itself when ``M`` is None."""
    if M is None:
        return np.array(model.C)
    m = model.B.shape[1]
    n1 = model.n_states - m
    if M.shape != (model.C.shape[0], n1):
        raise DesignError(f"measurement matrix M has shape {M.shape}; expected {(model.C.shape[0], n1)}")
    if np.any(model.B[:n1] != 0.0):
        raise DesignError("the plant is not in the zero-B1 form of Eq. A-7; M x1_dot would depend on u")
    return model.C + M @ model.A[:n1, :]


def design(model: LinearModel, parameters: DesignParameters, M: np.ndarray | None = None) -> PorterGains:
    """Compute K0 and K1 for ``model`` (Eqs. A-10..A-16).

    Parameters
    ----------
    model : LinearModel
        Square plant (as many inputs as outputs) with D = 0.
    parameters : DesignParameters
        T, alpha_bar, epsilon, Sigma.
    M : numpy.ndarray, optional
        Measurement matrix (l x (n - m)) for an irregular plant, Eq. 3-3.

    Raises
    ------
    DesignError
        The plant is not square, CB is rank deficient and no M is given, or
        [FB] is singular.
    """
    m, ll = model.B.shape[1], model.C.shape[0]
    if m != ll:
        raise DesignError(f"Porter's method needs as many inputs as outputs; found {m} inputs, {ll} outputs")
    if len(parameters.sigma) != ll:
        raise DesignError(f"sigma has {len(parameters.sigma)} entries; expected {ll}, one per output")
    regular = first_markov_rank(model) == m
    if regular:
        F = np.array(model.C)
        M_used = np.zeros((ll, model.n_states - m))
    else:
        if M is None:
            raise DesignError(f"the plant is irregular (rank CB = {first_markov_rank(model)} < {m}); give M")
        F = feedback_matrix(model, M)
        M_used = np.array(M, dtype=float)
    FB = F @ model.B
    cond = np.linalg.cond(FB)
    if not np.isfinite(cond) or cond > 1e12:
        raise DesignError(
            f"[FB] is singular (condition number {cond:.3g}, rank {np.linalg.matrix_rank(FB)} of {m}); "
            "choose a measurement matrix M that gives [FB] full rank (Appendix A)"
        )
    K0 = np.linalg.solve(FB, parameters.epsilon * np.diag(parameters.sigma))
    K1 = parameters.alpha_bar * K0
    return PorterGains(K0=K0, K1=K1, F=F, M=M_used, FB=FB, regular=regular, parameters=parameters)


def transmission_zeros(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray | None = None) -> np.ndarray:
    """Finite transmission zeros of a square system (s-plane), sorted.

    The finite generalized eigenvalues of the Rosenbrock pencil
    [[A, B], [C, D]] - s [[I, 0], [0, 0]] (scipy.linalg.eig), so no
    polynomial factoring is involved (unlike MULTI's Option #6, Ch. III-6).
    """
    n, m = B.shape
    D = np.zeros((C.shape[0], m)) if D is None else D
    pencil_a = np.block([[A, B], [C, D]])
    pencil_b = np.zeros_like(pencil_a)
    pencil_b[:n, :n] = np.eye(n)
    alpha, beta = scipy.linalg.eig(pencil_a, pencil_b, right=False, homogeneous_eigvals=True)
    finite = np.abs(beta) > 1e-9 * np.maximum(1.0, np.abs(alpha))
    zeros = alpha[finite] / beta[finite]
    return np.sort_complex(zeros)


@dataclass(frozen=True)
class AsymptoticRoots:
    """Asymptotic closed-loop roots of Table A-1 (discrete case, z-plane).

    Z1: roots of |lambda I - I + T K0^-1 K1| (1 - alpha_bar T, m-fold).
    Z2: slow roots at the transmission zeros of (A, B, F), mapped by
        z = 1 + T s as the high-gain limit of Table A-1.
    Z3: fast roots of |lambda I - I + F Psi K0 / T|, with Psi the ZOH input
        matrix of the design plant (F B T to first order, Table A-1's C2 B2).
    """

    Z1: np.ndarray
    Z2: np.ndarray
    Z3: np.ndarray
    transmission_zeros_s: np.ndarray


def asymptotic_roots(model: LinearModel, gains: PorterGains) -> AsymptoticRoots:
    """Compute Z1, Z2, Z3 (Table A-1, discrete) for a designed plant."""
    T = gains.parameters.sampling_time_s
    m = model.B.shape[1]
    z1 = np.linalg.eigvals(np.eye(m) - T * np.linalg.solve(gains.K0, gains.K1))
    zeros_s = transmission_zeros(model.A, model.B, gains.F)
    z2 = 1.0 + T * zeros_s
    _, psi = zoh(model.A, model.B, T)
    z3 = np.linalg.eigvals(np.eye(m) - gains.F @ psi @ gains.K0 / T)
    return AsymptoticRoots(
        Z1=np.sort_complex(z1), Z2=np.sort_complex(z2), Z3=np.sort_complex(z3), transmission_zeros_s=zeros_s
    )


def zoh(A: np.ndarray, B: np.ndarray, T: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation (scipy.signal.cont2discrete).

    Returns Phi = e^{AT} and Psi = int_0^T e^{As} ds B.
    """
    n, m = B.shape
    phi, psi, *_ = scipy.signal.cont2discrete((A, B, np.zeros((1, n)), np.zeros((1, m))), T, method="zoh")
    return phi, psi
