"""Sensor noise on what the flight computer measures: y, x1_dot and the surface positions.

y has 6 outputs, x1_dot 8 state rates; the six surface position sensors are read only
where the aircraft is said to have them.

Each channel gets white Gaussian noise of its own standard deviation, an optional
constant bias and, where the sensor is digitised, quantisation to a step ``quantum``
(0 means none)::

    measured = quantum * round((true + bias + std * n) / quantum)      n ~ N(0, 1)

Values, in the thesis' units (y: ft/s, g, rad/s; x1_dot: rad/s, ft/s^2, rad/s^2), come
from the ``sensors`` section of ``config/disturbances.yaml`` with their sources; the
``off`` profile (and :meth:`SensorNoise.off`) leaves the measurement unchanged.

Reproducibility
---------------
The noise of sample ``k`` depends only on (seed, k): it is row ``k % BLOCK_SAMPLES`` of
block ``k // BLOCK_SAMPLES``, drawn from
``numpy.random.Generator(PCG64(SeedSequence(seed, spawn_key=(2, b))))`` as a
(BLOCK_SAMPLES, 14) array of standard normals (6 for y, then 8 for x1_dot). Samples can
be asked for in any order, one at a time or in batches, with the same result; the
turbulence streams (spawn keys starting with 1) are independent of these. The surface
position sensors have their own stream (spawn key (3, b), (BLOCK_SAMPLES, 6) per block),
so switching them on leaves every other number of a run unchanged.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from afti_fcs.core.data_files import config_dir, get_float, get_section, load_yaml
from afti_fcs.core.errors import ConfigError, UnknownNameError
from afti_fcs.core.indices import N_AIRCRAFT_STATES, N_OUTPUTS, Surface
from afti_fcs.core.models import OUTPUT_NAMES, STATE_NAMES

DISTURBANCES_FILE = "disturbances.yaml"
Y_NAMES: tuple[str, ...] = OUTPUT_NAMES
"""Keys of the y channels in the config file: u, A_np, q, A_yp, p, r."""
X1DOT_NAMES: tuple[str, ...] = tuple(f"{s}_dot" for s in STATE_NAMES)
"""Keys of the x1_dot channels: theta_dot, u_dot, alpha_dot, q_dot, phi_dot, beta_dot, p_dot, r_dot."""

SURFACE_SENSOR_NAMES: tuple[str, ...] = tuple(s.label for s in Surface if s is not Surface.THRUST)
"""Keys of the surface position channels: the six surfaces of Figure 2-2 (thrust has no position)."""
N_SURFACE_SENSORS = len(SURFACE_SENSOR_NAMES)

BLOCK_SAMPLES = 1024
"""Samples of noise drawn per random block."""

_STREAM = 2  # first spawn-key entry of the sensor-noise stream (turbulence.py uses 1)
_SURFACE_STREAM = 3  # the surface position sensors' stream
_N_CHANNELS = N_OUTPUTS + N_AIRCRAFT_STATES


def _vector(value: Any, name: str, n: int) -> np.ndarray:
    arr = np.array(value, dtype=float).reshape(-1) if np.ndim(value) else np.full(n, float(value))
    if arr.shape != (n,):
        raise ConfigError(f"sensor noise '{name}' must have {n} entries, found {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise ConfigError(f"sensor noise '{name}' must be finite, found {arr.tolist()}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class SensorNoise:
    """Per-channel noise std, bias and quantisation step of y (6), x1_dot (8) and the surface positions (6).

    Attributes
    ----------
    std_y, bias_y, quantum_y : numpy.ndarray
        Shape (6,), thesis units of y (ft/s, g, rad/s); quantum 0 = not quantised.
    std_x1dot, bias_x1dot, quantum_x1dot : numpy.ndarray
        Shape (8,), units of the state rates (rad/s, ft/s^2, rad/s^2).
    std_surface, bias_surface, quantum_surface : numpy.ndarray
        Shape (6,), rad: the surface position sensors of :data:`SURFACE_SENSOR_NAMES`
        (zero where a profile has no ``surfaces`` section).
    has_surfaces : bool
        Whether the profile says what its surface position sensors are (a file profile
        without a ``surfaces`` section does not: a detector reading them refuses it).
    name : str
        Profile name, e.g. ``"default"``.

    A scalar is broadcast to every channel. Stds and quanta must be >= 0.
    """

    std_y: np.ndarray
    std_x1dot: np.ndarray
    bias_y: np.ndarray = field(default_factory=lambda: np.zeros(N_OUTPUTS))
    bias_x1dot: np.ndarray = field(default_factory=lambda: np.zeros(N_AIRCRAFT_STATES))
    quantum_y: np.ndarray = field(default_factory=lambda: np.zeros(N_OUTPUTS))
    quantum_x1dot: np.ndarray = field(default_factory=lambda: np.zeros(N_AIRCRAFT_STATES))
    std_surface: np.ndarray = field(default_factory=lambda: np.zeros(N_SURFACE_SENSORS))
    bias_surface: np.ndarray = field(default_factory=lambda: np.zeros(N_SURFACE_SENSORS))
    quantum_surface: np.ndarray = field(default_factory=lambda: np.zeros(N_SURFACE_SENSORS))
    name: str = "custom"
    has_surfaces: bool = True

    def __post_init__(self) -> None:
        for attr, n in (
            ("std_y", N_OUTPUTS),
            ("bias_y", N_OUTPUTS),
            ("quantum_y", N_OUTPUTS),
            ("std_x1dot", N_AIRCRAFT_STATES),
            ("bias_x1dot", N_AIRCRAFT_STATES),
            ("quantum_x1dot", N_AIRCRAFT_STATES),
            ("std_surface", N_SURFACE_SENSORS),
            ("bias_surface", N_SURFACE_SENSORS),
            ("quantum_surface", N_SURFACE_SENSORS),
        ):
            arr = _vector(getattr(self, attr), attr, n)
            if not attr.startswith("bias") and np.any(arr < 0.0):
                raise ConfigError(f"sensor noise '{attr}' must be >= 0, found {arr.tolist()}")
            object.__setattr__(self, attr, arr)

    @classmethod
    def off(cls) -> SensorNoise:
        """No noise, no bias, no quantisation: measurements pass unchanged."""
        return cls(std_y=0.0, std_x1dot=0.0, name="off")

    @property
    def is_off(self) -> bool:
        """True if this profile changes nothing."""
        return not any(
            np.any(a != 0.0)
            for a in (
                self.std_y, self.bias_y, self.quantum_y, self.std_x1dot, self.bias_x1dot, self.quantum_x1dot,
                self.std_surface, self.bias_surface, self.quantum_surface,
            )
        )  # fmt: skip


def _channels(section: Mapping[str, Any], names: tuple[str, ...], where: str) -> dict[str, np.ndarray]:
    out = {key: np.zeros(len(names)) for key in ("std", "bias", "quantum")}
    for i, name in enumerate(names):
        entry = get_section(section, name, where)
        w = f"{where}.{name}"
        for key in out:
            out[key][i] = get_float(entry, key, w)
            if key != "bias" and out[key][i] < 0.0:
                raise ConfigError(f"{w}: '{key}' must be >= 0, found {out[key][i]!r}")
    extra = sorted(set(section) - set(names))
    if extra:
        raise ConfigError(f"{where}: unknown channel(s) {', '.join(extra)}; expected {', '.join(names)}")
    return out


def read_sensor_noise(path: Path, name: str) -> SensorNoise:
    """Read the profile ``sensors.<name>`` of a disturbances file."""
    data = load_yaml(path)
    sensors = get_section(data, "sensors", str(path))
    if name not in sensors:
        known = ", ".join(str(key) for key in sensors)
        raise UnknownNameError(f"{path}: unknown sensor-noise profile '{name}'; expected one of {known}")
    where = f"{path}: sensors.{name}"
    profile = get_section(sensors, name, f"{path}: sensors")
    y = _channels(get_section(profile, "y", where), Y_NAMES, f"{where}.y")
    xd = _channels(get_section(profile, "x1dot", where), X1DOT_NAMES, f"{where}.x1dot")
    surfaces = {"std": 0.0, "bias": 0.0, "quantum": 0.0}
    if "surfaces" in profile:
        surfaces = _channels(get_section(profile, "surfaces", where), SURFACE_SENSOR_NAMES, f"{where}.surfaces")
    extra = sorted(set(profile) - {"y", "x1dot", "surfaces"})
    if extra:
        raise ConfigError(f"{where}: unknown section(s) {', '.join(map(str, extra))}; expected y, x1dot, surfaces")
    return SensorNoise(
        std_y=y["std"],
        std_x1dot=xd["std"],
        bias_y=y["bias"],
        bias_x1dot=xd["bias"],
        quantum_y=y["quantum"],
        quantum_x1dot=xd["quantum"],
        std_surface=surfaces["std"],
        bias_surface=surfaces["bias"],
        quantum_surface=surfaces["quantum"],
        name=name,
        has_surfaces="surfaces" in profile,
    )


@cache
def load_sensor_noise(name: str = "default", directory: Path | None = None) -> SensorNoise:
    """Read a sensor-noise profile (``"default"``, ``"off"``) of ``config/disturbances.yaml`` (cached)."""
    base = directory if directory is not None else config_dir()
    return read_sensor_noise(base / DISTURBANCES_FILE, name)


def quantise(value: np.ndarray, quantum: np.ndarray) -> np.ndarray:
    """``value`` rounded to its channel's ``quantum`` (same units; 0: not quantised)."""
    q = np.where(quantum > 0.0, quantum, 1.0)
    return np.where(quantum > 0.0, np.round(value / q) * q, value)


class NoiseSource:
    """Seeded sensor noise, reproducible per sample index.

    Parameters
    ----------
    noise : SensorNoise
        Std, bias and quantisation per channel.
    seed : int
        Seed (>= 0); the noise of sample k depends only on (seed, k).
    """

    def __init__(self, noise: SensorNoise, *, seed: int) -> None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ConfigError(f"sensor-noise seed must be an integer >= 0, found {seed!r}")
        self.noise = noise
        self.seed = int(seed)
        self._cached: dict[int, tuple[int, np.ndarray]] = {}

    def _block(self, stream: int, b: int) -> np.ndarray:
        width = _N_CHANNELS if stream == _STREAM else N_SURFACE_SENSORS
        cached = self._cached.get(stream)
        if cached is None or cached[0] != b:
            seq = np.random.SeedSequence(self.seed, spawn_key=(stream, b))
            rng = np.random.Generator(np.random.PCG64(seq))
            cached = self._cached[stream] = (b, rng.standard_normal((BLOCK_SAMPLES, width)))
        return cached[1]

    def standard_normals(self, k0: int, n: int, *, surfaces: bool = False) -> np.ndarray:
        """Unit normals of samples k0..k0+n-1: shape (n, 14), 6 for y then 8 for x1_dot; (n, 6) with ``surfaces``."""
        if isinstance(k0, bool) or not isinstance(k0, (int, np.integer)) or k0 < 0:
            raise ConfigError(f"sample index must be an integer >= 0, found {k0!r}")
        stream = _SURFACE_STREAM if surfaces else _STREAM
        out = np.empty((n, N_SURFACE_SENSORS if surfaces else _N_CHANNELS))
        k, filled = int(k0), 0
        while filled < n:
            b, i = divmod(k, BLOCK_SAMPLES)
            take = min(BLOCK_SAMPLES - i, n - filled)
            out[filled : filled + take] = self._block(stream, b)[i : i + take]
            filled += take
            k += take
        return out

    def corrupt_surfaces(self, k: int, positions: np.ndarray) -> np.ndarray:
        """The surface position sensors' reading at sample ``k`` of the true ``positions`` (6,) (rad)."""
        positions = np.asarray(positions, dtype=float)
        if positions.shape != (N_SURFACE_SENSORS,):
            raise ConfigError(f"expected {N_SURFACE_SENSORS} surface positions, found shape {positions.shape}")
        nz = self.noise
        n = self.standard_normals(k, 1, surfaces=True)[0]
        return quantise(positions + nz.bias_surface + nz.std_surface * n, nz.quantum_surface)

    def corrupt(self, k: int, y: np.ndarray, x1dot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return (y_meas, x1dot_meas) of sample ``k`` from the true ``y`` (6) and ``x1dot`` (8)."""
        y_meas, x_meas = self.corrupt_sequence(np.asarray(y)[None, :], np.asarray(x1dot)[None, :], k0=k)
        return y_meas[0], x_meas[0]

    def corrupt_sequence(self, y: np.ndarray, x1dot: np.ndarray, *, k0: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Corrupt samples k0..k0+n-1 at once: ``y`` (n, 6), ``x1dot`` (n, 8); same as :meth:`corrupt` per row."""
        y = np.asarray(y, dtype=float)
        x1dot = np.asarray(x1dot, dtype=float)
        if y.ndim != 2 or y.shape[1] != N_OUTPUTS or x1dot.shape != (y.shape[0], N_AIRCRAFT_STATES):
            raise ConfigError(
                f"expected y of shape (n, {N_OUTPUTS}) and x1dot of shape (n, {N_AIRCRAFT_STATES}); "
                f"found {y.shape} and {x1dot.shape}"
            )
        nz = self.noise
        if nz.is_off:
            return y.copy(), x1dot.copy()
        n = self.standard_normals(k0, y.shape[0])
        y_meas = quantise(y + nz.bias_y + nz.std_y * n[:, :N_OUTPUTS], nz.quantum_y)
        x_meas = quantise(x1dot + nz.bias_x1dot + nz.std_x1dot * n[:, N_OUTPUTS:], nz.quantum_x1dot)
        return y_meas, x_meas
