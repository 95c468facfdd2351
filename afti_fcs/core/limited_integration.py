"""Exact integration of the plant with the Table 3-1 surface limits: piecewise-affine dynamics.

With position and no-load rate limits (:meth:`AircraftPlant.dynamics`) each
surface is, at any instant, in one of three regimes:

- free: its deflection follows its actuator, rate = drive = ``A[j] @ x + B[j] @ u``;
- rate-saturated (sign s): rate = s * R while s * drive > R;
- on a stop (sign s): rate = 0 while it sits on s * P and the drive pushes into it.

In each combination of regimes the plant is affine, x' = A_m x + c_m, and its
solution over a time h is one matrix exponential of the augmented
[[A_m, c_m], [0, 0]]. The regimes switch where a linear function of the
state crosses zero (a deflection reaching a stop, a drive reaching or leaving
the rate limit, a drive turning out of a stop). :func:`integrate_limited`
steps the exact solution from switch to switch: it samples each piece at
:data:`CHECKS` points, and where a switch function changes sign it finds the
instant with Brent's method on the exact solution, then continues in the new
regime from there. A deflection reaching its stop is set on it exactly.

Compared with RK45 (rtol 1e-9) on :meth:`AircraftPlant.dynamics`, which this
replaced, the result is exact to round-off and a limited period takes about a
millisecond instead of 15-30 ms, which the real-time plant needs: it integrates
each period inside the frame. Like any sampled event search, a switch function
that crosses zero and back between two check points (within 1/8 of a piece) is
not seen.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from afti_fcs.core.errors import SimulationError
from afti_fcs.core.plant import AircraftPlant

CHECKS = 8
"""Points at which each piece's switch functions are sampled for a sign change."""

SWITCH_TOLERANCE = 1e-12
"""|g| within this is 'on the switch' (rad, rad/s): whether it is crossed is then g's direction (:func:`_on_switch`)."""

FREE, SATURATED, ON_STOP = 0, 1, 2


@dataclass(frozen=True)
class _Switch:
    """g(z) = w @ z crossing from negative to >= 0 ends the piece: ``surface`` enters ``regime`` (with ``sign``)."""

    w: np.ndarray  # (n + 1,): on z = [x; 1]
    surface: int
    regime: int
    sign: float


def _drive_rows(plant: AircraftPlant, offset: np.ndarray) -> np.ndarray:
    """(7, n + 1): each surface's drive (its unlimited rate) as a linear function of z = [x; 1]."""
    d = plant.deflection_slice
    return np.hstack([plant.A[d], offset[d, None]])


def _regimes(plant: AircraftPlant, drive: np.ndarray, z: np.ndarray) -> list[tuple[int, float]]:
    """Each surface's (regime, sign) at ``z`` = [x; 1], as :meth:`AircraftPlant.dynamics` decides it."""
    limits = plant.limits
    assert limits is not None
    drives = drive @ z
    d = plant.deflections(z[:-1])
    out = []
    for i in range(drives.size):
        rate = float(np.clip(drives[i], -limits.rate_rad_s[i], limits.rate_rad_s[i]))
        if (d[i] >= limits.position_rad[i] and rate > 0.0) or (d[i] <= -limits.position_rad[i] and rate < 0.0):
            out.append((ON_STOP, np.sign(rate)))
        elif abs(drives[i]) > limits.rate_rad_s[i]:
            out.append((SATURATED, np.sign(drives[i])))
        else:
            out.append((FREE, 0.0))
    return out


def _affine(plant: AircraftPlant, offset: np.ndarray, modes: list[tuple[int, float]]) -> np.ndarray:
    """The augmented (n + 1, n + 1) matrix of z' = [A_m x + c_m; 0] in the regimes ``modes``."""
    n = plant.n_states
    m = np.zeros((n + 1, n + 1))
    m[:n, :n] = plant.A
    m[:n, n] = offset
    first = plant.deflection_slice.start
    for i, (regime, sign) in enumerate(modes):
        if regime != FREE:
            m[first + i, :] = 0.0
            m[first + i, n] = sign * plant.limits.rate_rad_s[i] if regime == SATURATED else 0.0
    return m


def _switches(plant: AircraftPlant, drive: np.ndarray, modes: list[tuple[int, float]]) -> list[_Switch]:
    """The switch functions that can end a piece flown in ``modes``."""
    limits = plant.limits
    n = plant.n_states
    first = plant.deflection_slice.start
    out = []
    for i, (regime, sign) in enumerate(modes):
        position, rate = limits.position_rad[i], limits.rate_rad_s[i]
        deflection = np.zeros(n + 1)
        deflection[first + i] = 1.0
        if regime == ON_STOP:
            # the drive turning out of the stop: free again
            out.append(_Switch(-sign * drive[i], i, FREE, 0.0))
            continue
        stop_signs = (sign,) if regime == SATURATED else (1.0, -1.0)
        if np.isfinite(position):
            for s in stop_signs:
                w = s * deflection
                w[n] = -position
                out.append(_Switch(w, i, ON_STOP, s))
        if np.isfinite(rate):
            if regime == SATURATED:
                w = -sign * drive[i]
                w[n] += rate
                out.append(_Switch(w, i, FREE, 0.0))  # the drive falling back inside the rate limit
            else:
                for s in (1.0, -1.0):
                    w = s * drive[i]
                    w[n] -= rate
                    out.append(_Switch(w, i, SATURATED, s))
    return out


def integrate_limited(plant: AircraftPlant, x: np.ndarray, cmd: np.ndarray, t0: float, t1: float) -> np.ndarray:
    """State at ``t1`` from ``x`` at ``t0`` under ``cmd`` held, with the plant's limits (exact, piecewise).

    Parameters
    ----------
    plant : AircraftPlant
        With ``limits`` set; its failures and gust as they act over [t0, t1].
    x : ndarray
        State at ``t0``.
    cmd : ndarray
        Physical surface commands (rad; thrust dT), held.

    Raises
    ------
    SimulationError
        The state left the finite range.
    """
    n = plant.n_states
    offset = plant.B @ cmd + plant.gust_matrix @ plant.gust
    drive = _drive_rows(plant, offset)
    t = t0
    z = np.append(np.asarray(x, dtype=float), 1.0)
    modes = _regimes(plant, drive, z)
    for _ in range(_MAX_PIECES):
        span = t1 - t
        if span <= 0.0:
            break
        m, switches, w = _settle(plant, offset, drive, modes, z)
        # on a switch and moving away (the one just taken): it can still end the piece once g < 0
        g0 = np.where(_on_switch(w, m, z) < 0, -np.inf, w @ z)
        step = scipy.linalg.expm(m * (span / CHECKS))
        a, za, ga, hit = 0.0, z, g0, None
        for c in range(1, CHECKS + 1):
            zb = step @ za
            gb = w @ zb
            crossed = (ga < 0.0) & (gb >= 0.0)
            if crossed.any():
                hit = np.flatnonzero(crossed)
                break
            a, za, ga = c * span / CHECKS, zb, gb
        if hit is None:
            z, t = za, t1
            break
        h = span / CHECKS
        tau, k = min((_first_zero(w[k], m, za, h), k) for k in hit)
        z = scipy.linalg.expm(m * tau) @ za
        t = min(t + a + tau, t1)
        if not np.all(np.isfinite(z)):
            break
        fired = switches[k]
        modes = _regimes(plant, drive, z)
        modes[fired.surface] = (fired.regime, fired.sign)
        if fired.regime == ON_STOP:
            _snap(plant, z, fired)
    else:
        raise SimulationError(f"the limited plant switched regime {_MAX_PIECES} times between {t0:.3f} and {t1:.3f} s")
    if not np.all(np.isfinite(z)):
        raise SimulationError(f"the limited plant's state left the finite range between {t0:.3f} and {t1:.3f} s")
    return z[:n]


_MAX_PIECES = 1000


def _settle(
    plant: AircraftPlant, offset: np.ndarray, drive: np.ndarray, modes: list[tuple[int, float]], z: np.ndarray
) -> tuple[np.ndarray, list[_Switch], np.ndarray]:
    """The piece's matrix and switches, after taking every switch that ``z`` sits on and moves across.

    A surface on a switch at the start of a piece (a twin that reached its
    limit at the same instant as the one that fired) is put in the regime it
    is entering, and a deflection entering a stop is set on it, before the
    piece is flown. ``modes`` is updated in place.
    """
    for _ in range(4 * len(modes)):
        m = _affine(plant, offset, modes)
        switches = _switches(plant, drive, modes)
        w = np.array([s.w for s in switches]) if switches else np.zeros((0, z.size))
        entering = np.flatnonzero(_on_switch(w, m, z) > 0)
        if not entering.size:
            return m, switches, w
        for k in entering:
            s = switches[k]
            modes[s.surface] = (s.regime, s.sign)
            if s.regime == ON_STOP:
                _snap(plant, z, s)
    raise SimulationError("the limited plant's regimes do not settle (a surface chatters on a limit)")


def _on_switch(w: np.ndarray, m: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Per switch: +1 if ``z`` is on it and crossing it, -1 if on it and moving away, 0 otherwise.

    On it: |g| within :data:`SWITCH_TOLERANCE`. The direction is g's first
    derivative, or its second where the first is round-off too (a drive that
    turns out of a stop just as the deflection reaches it).
    """
    mz = m @ z
    g, dg, d2g = w @ z, w @ mz, w @ (m @ mz)
    direction = np.where(np.abs(dg) > SWITCH_TOLERANCE, np.sign(dg), np.sign(d2g))
    return np.where(np.abs(g) <= SWITCH_TOLERANCE, direction, 0.0)


def _snap(plant: AircraftPlant, z: np.ndarray, switch: _Switch) -> None:
    """Set the surface of a stop switch on its stop exactly."""
    i = switch.surface
    z[plant.deflection_slice.start + i] = switch.sign * plant.limits.position_rad[i]


def _first_zero(w: np.ndarray, m: np.ndarray, za: np.ndarray, h: float) -> float:
    """The instant in [0, h] at which g(tau) = w @ expm(m tau) za, negative at 0 or soon after, reaches zero (Brent)."""

    def g(tau: float) -> float:
        return float(w @ (scipy.linalg.expm(m * tau) @ za))

    lo = 0.0
    if g(0.0) >= 0.0:
        # a switch it sat on and moved away from (round-off above zero at 0), back across it within h
        lo = next((tau for tau in np.linspace(0.0, h, 17)[1:-1] if g(tau) < 0.0), None)
        if lo is None:
            return 0.0  # never clearly below: it is crossing now
    return scipy.optimize.brentq(g, lo, h, xtol=1e-15, rtol=4 * np.finfo(float).eps)
