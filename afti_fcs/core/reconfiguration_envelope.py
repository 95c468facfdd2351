"""The reconfiguration envelope: how late the gain swap may come after a failure.

Each sweep run flies a thesis case healthy, fails a surface at
``failure_time_s`` and swaps to the failed-model gains ``detection_delay_s``
later (the oracle's reconfiguration, with an integrator policy). The sweeps fly
the thesis' linear loop, without surface limits (``limits=false``), so the
peaks say how much the law would have asked of the surfaces. :func:`run_metrics`
judges one run by three criteria, all over the samples from the failure on:

(a) within_limits
    Every limited physical surface's peak |deflection| stays within its
    Table 3-1 position limit (elevators 25, flaperons 20, rudder 30, canards
    27 deg); a floating surface is not judged, thrust has no limit. Flown
    unlimited, this asks whether the surfaces would have *needed* more than
    Table 3-1 gives them (Ch. V: "the main concern for this study is that the
    control surface responses are within the rate and angular deflection limits
    listed in Table 3-1"). The rate peak is reported but not judged: the thesis
    ramps its commands until the rates fit (Ch. III-7), a choice of command,
    not of the reconfiguration. ``baseline_position_fraction`` is the same peak
    of the healthy loop flown without the failure, over the same samples: where
    it is above 1 already, (a) fails at every delay and says nothing of the
    delay.
(b) bounded
    The aircraft stays inside the departure envelope of
    :mod:`~afti_fcs.core.envelope` at every sample: |alpha|, |beta| <= 30 deg,
    |p|, |q|, |r| <= 10 rad/s, |A_np|, |A_yp| <= 13.5 g, finite. Past these the
    linearised model of Ch. II no longer describes an aircraft, so "bounded"
    means "still a flight the model can speak of"; every thesis case stays
    inside them (test/core/test_envelope.py). A run whose state left the finite
    range (``error``) fails (b).
(c) retracks
    The loop is back on the command within ``SETTLING_LIMIT_S`` of the swap:
    from some instant t_s to the end of the run, every output's tracking error
    stays within |e_h(t)| + band, where e_h is the healthy loop's own error
    (the same case flown without the failure, same disturbances) and the band
    is :mod:`~afti_fcs.core.metrics`' (2 % of the channel's command magnitude,
    Table 4-1's step or plateau value, or the absolute band 0.1 ft/s, 0.005 g,
    0.1 deg/s of a channel commanded zero). Measured against the healthy loop
    because the thesis judges its failed designs by overlaying them on the
    healthy responses (Figures 5-1..5-3, "Healthy/Failed"), and because the
    healthy loop does not itself meet a plain band everywhere (its tracking lag
    on the pulses' ramps; the 0.6M g-command's slow kinematic drift): where the
    healthy loop tracks, this is the failure survey's "settled onto its
    command". All six outputs are judged, commanded or not: a failure that
    leaves the aircraft rolling does not track a zero roll-rate command.
    ``retrack_time_s`` is t_s - swap time (0 if the run was already within
    the band); a run the swap never reached within its record does not retrack
    (the reconfigured loop never flew). A case that starts failed counts from
    0, and so does a run without a failure (its own healthy loop: it retracks).

``SETTLING_LIMIT_S`` = 3 s: about what the healthy thesis loops themselves take
to settle once their command ends (0.9M, this band: g-command 2.2 s,
sideforce 3.3 s, roll 3.6 s), and a window every swept run can show: a
case's record ends 4 s after its command, at least 6 s in
(:func:`~afti_fcs.core.runs.default_duration_s`), and the latest swap of
config/sweeps/envelope.yaml (failure at 1.4 s + 1 s) leaves at least 3.6 s.

``survives`` is (a) and (b) and (c); ``verdict`` names what goes wrong first
in time: ``unbounded`` (first sample outside the envelope, or diverged),
``limits`` (first sample past a position limit), ``tracking`` (swap + limit,
when (c) is known to have failed); ties in that order; ``survives`` otherwise.

:func:`reconfiguration_envelope` turns the rows into the envelope: per case and
policy the longest swept delay d* up to which every delay survives at every
failure instant.
"""

from __future__ import annotations

import math
from collections import OrderedDict, defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import replace
from functools import cache

import numpy as np

from afti_fcs.core.batch_simulation import BatchResult, Scenario, simulate_batch
from afti_fcs.core.cases import load_case
from afti_fcs.core.delay_design import OUTPUT_UNITS
from afti_fcs.core.envelope import ALPHA_LIMIT_DEG, BETA_LIMIT_DEG, LOAD_LIMIT_G, RATE_LIMIT_RAD_S
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import N_OUTPUTS, SURFACE_LIMIT_CLASS, ModelKind, Output, State, Surface
from afti_fcs.core.metrics import ABSOLUTE_BAND, DEFAULT_ABSOLUTE_BAND, RELATIVE_BAND
from afti_fcs.core.plant import SurfaceLimits
from afti_fcs.core.simulation import SimulationOptions, SimulationResult

SETTLING_LIMIT_S = 3.0
"""Criterion (c): the loop must be back on the command within this time of the swap (s; module doc)."""

LIMITED_SURFACES: tuple[Surface, ...] = tuple(s for s, kind in SURFACE_LIMIT_CLASS.items() if kind is not None)
"""The surfaces Table 3-1 limits (thrust has none)."""

_LIMITED_INDEX = (
    slice(LIMITED_SURFACES[0], LIMITED_SURFACES[-1] + 1)
    if list(LIMITED_SURFACES) == list(range(LIMITED_SURFACES[0], LIMITED_SURFACES[-1] + 1))
    else list(LIMITED_SURFACES)
)  # a slice (a view) where the limited surfaces are contiguous, as they are

VERDICTS = ("survives", "tracking", "limits", "unbounded")
"""What a run's ``verdict`` can be, from best to worst."""

_FAILURE_ORDER = ("unbounded", "limits", "tracking")  # ties in time: the graver first
_DEG = 180.0 / np.pi
_BASELINE_CACHE_SIZE = 512
_JUDGE_BLOCK = 64  # runs judged at once by batch_metrics


def case_id(flight_condition: str, maneuver: str) -> str:
    """The ``case`` column: ``0.9M/g_command``."""
    return f"{flight_condition}/{maneuver}"


@cache
def _position_limits_rad(flight_condition: str) -> np.ndarray:
    """Table 3-1 position limits of the limited surfaces, in LIMITED_SURFACES order (rad)."""
    limits = SurfaceLimits.from_table(load_flight_condition(flight_condition))
    return limits.position_rad[list(LIMITED_SURFACES)]


@cache
def _rate_limits_rad_s(flight_condition: str) -> np.ndarray:
    limits = SurfaceLimits.from_table(load_flight_condition(flight_condition))
    return limits.rate_rad_s[list(LIMITED_SURFACES)]


@cache
def tracking_band(flight_condition: str, maneuver: str) -> np.ndarray:
    """Criterion (c)'s band per output, in the core's units (ft/s, g, rad/s; see the module doc).

    2 % of the channel's command magnitude, or the absolute band of
    :mod:`~afti_fcs.core.metrics` (converted from its display unit) when that
    is larger (a channel commanded zero).
    """
    magnitudes = np.abs(np.asarray(load_case(flight_condition, maneuver, ModelKind.HEALTHY).command.magnitudes))
    band = np.empty(N_OUTPUTS)
    for output, (unit, factor) in OUTPUT_UNITS.items():
        absolute = ABSOLUTE_BAND.get(unit, DEFAULT_ABSOLUTE_BAND) / factor
        band[output] = max(RELATIVE_BAND * magnitudes[output], absolute)
    return band


# --- the healthy reference of criterion (c) -------------------------------------------------------------


class _Baselines:
    """The healthy loop (no failure) of each scenario: |v - y| and surface peaks, kept for the next batches."""

    def __init__(self, size: int) -> None:
        self._size = size
        self._store: OrderedDict[tuple, tuple[np.ndarray, np.ndarray]] = OrderedDict()

    @staticmethod
    def key(scenario: Scenario) -> tuple | None:
        """What the healthy loop of ``scenario`` depends on (not its failure, delay or policy)."""
        if scenario.gains is not None:  # other gains than the thesis': no shared key
            return None
        case, o = scenario.case, scenario.options
        return (case.flight_condition, case.maneuver, o.duration_s, o.limits, o.actuator_order, o.integration,
                o.computation_delay_s, o.disturbances)  # fmt: skip

    def get(self, scenarios: Sequence[Scenario]) -> list[tuple[np.ndarray, np.ndarray]]:
        """(|e_h| (N, 6), |deflection_h| / limit (N, 6)) of each scenario's healthy loop."""
        keys = [self.key(s) for s in scenarios]
        # what to fly: each missing shared key once, and every scenario with gains of its own
        to_fly: dict[tuple, Scenario] = {}
        for i, (k, s) in enumerate(zip(keys, scenarios)):
            if k is None:
                to_fly[("own", i)] = s
            elif k not in self._store:
                to_fly.setdefault(k, s)
        own: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        if to_fly:
            batch = simulate_batch([_baseline_scenario(s) for s in to_fly.values()])
            for j, (k, s) in enumerate(to_fly.items()):
                value = _baseline_arrays(batch, j, s.case.flight_condition)
                if k[0] == "own":
                    own[k[1]] = value
                else:
                    self._store[k] = value
        out = []
        for i, k in enumerate(keys):
            if k is None:
                out.append(own[i])
            else:
                self._store.move_to_end(k)
                out.append(self._store[k])
        while len(self._store) > self._size:
            self._store.popitem(last=False)
        return out


def _baseline_options(options: SimulationOptions) -> SimulationOptions:
    return replace(options, failure_time_s=None, detection_delay_s=0.0)


def _baseline_scenario(scenario: Scenario) -> Scenario:
    case = scenario.case
    if case.kind is not ModelKind.HEALTHY:
        case = load_case(case.flight_condition, case.maneuver, ModelKind.HEALTHY)
    return Scenario(case, _baseline_options(scenario.options), gains=scenario.gains if case is scenario.case else None)


def _baseline_arrays(batch: BatchResult, i: int, flight_condition: str) -> tuple[np.ndarray, np.ndarray]:
    if batch.error[i] is not None:  # a healthy thesis loop does not diverge; if one does, it sets no allowance
        n = int(batch.n_samples[i])
        return np.zeros((n, N_OUTPUTS)), np.full((n, len(LIMITED_SURFACES)), np.nan)
    r = batch.result(i)
    deflection = np.abs(r.deflection[:, list(LIMITED_SURFACES)]) / _position_limits_rad(flight_condition)
    return np.abs(r.v - r.y), deflection


_BASELINES = _Baselines(_BASELINE_CACHE_SIZE)


# --- one run --------------------------------------------------------------------------------------------


def descriptor(scenario: Scenario, error: str | None = None) -> dict[str, object]:
    """The descriptor columns of a row: which case, failure, delay, policy and disturbances the run flew."""
    case, opts = scenario.case, scenario.options
    d = opts.disturbances
    failure = opts.failure
    return {
        "flight_condition": case.flight_condition,
        "maneuver": case.maneuver,
        "case": case_id(case.flight_condition, case.maneuver),
        "failure": failure.name,
        "failure_kind": failure.kind.value,
        "failed_surface": failure.surface.label,
        "failure_time_s": _failure_time(scenario),
        "detection_delay_s": float(opts.detection_delay_s),
        "policy": opts.integrator_policy.value,
        "seed": int(d.seed),
        "turbulence": None if d.turbulence is None else d.turbulence.value,
        "sensor_noise": d.sensor_noise,
        "computation_delay_s": float(opts.computation_delay_s),
        "limits": bool(opts.limits),
        "duration_s": float(opts.duration_s),
        "error": error,
    }


def _failure_time(scenario: Scenario) -> float | None:
    """When the surface fails: 0 for a case that starts failed, None for a run without a failure."""
    if scenario.case.kind is ModelKind.FAILED:
        return 0.0
    ft = scenario.options.failure_time_s
    return None if ft is None else float(ft)


METRIC_COLUMNS: tuple[str, ...] = (
    "reconfiguration_time_s",
    "peak_position_fraction",
    "peak_surface",
    *(f"position_fraction_{s.label}" for s in LIMITED_SURFACES),
    "peak_rate_fraction",
    "baseline_position_fraction",
    "within_limits",
    "peak_alpha_deg",
    "peak_beta_deg",
    "peak_body_rate_deg_s",
    "peak_load_g",
    "departure",
    "bounded",
    "retrack_time_s",
    "retracks",
    "settling_limit_s",
    "survives",
    "verdict",
)
"""The metric columns of a row, after :func:`descriptor`'s."""

_LIMITED_LABELS = tuple(s.label for s in LIMITED_SURFACES)  # Enum properties are slow to read per row
_POSITION_COLUMNS = tuple(f"position_fraction_{label}" for label in _LIMITED_LABELS)
_DEPARTURE_NAMES = ("alpha", "beta", "p", "q", "r", "A_np", "A_yp")
_DEPARTURE_LIMITS = np.array([ALPHA_LIMIT_DEG, BETA_LIMIT_DEG, *(3 * [RATE_LIMIT_RAD_S]), LOAD_LIMIT_G, LOAD_LIMIT_G])


def _first(mask: np.ndarray) -> np.ndarray:
    """Index of the first True along the last axis of ``mask``, -1 where there is none."""
    k = np.argmax(mask, axis=-1)
    return np.where(np.take_along_axis(mask, k[..., None], axis=-1)[..., 0], k, -1)


def _channel_major(a: np.ndarray) -> np.ndarray:
    """|a| of an (S, N, m) array as a C-contiguous (S, m, N) one.

    numpy reduces along a short trailing axis (m = 6) or a middle one many
    times slower than along a contiguous last axis: with time last, each
    reduction is one pass.
    """
    return np.abs(a.transpose(0, 2, 1), order="C")


def _peak(a: np.ndarray, axis: int | tuple[int, ...]) -> np.ndarray:
    """Largest non-NaN value of ``a`` along ``axis``, -1 where there is none (as nan_to_num(nan=-1) then max)."""
    return np.nan_to_num(np.fmax.reduce(a, axis=axis), nan=-1.0)


class _UniqueBaselines:
    """The distinct baselines of a batch (scenarios of one case share theirs) and which one each scenario has."""

    def __init__(self, baselines: Sequence[tuple[np.ndarray, np.ndarray]], n: int) -> None:
        first: dict[int, int] = {}
        unique: list[tuple[np.ndarray, np.ndarray]] = []
        index = []
        for b in baselines:
            j = first.setdefault(id(b), len(unique))
            if j == len(unique):
                unique.append(b)
            index.append(j)
        self.index = np.array(index, dtype=np.intp)
        # |e_h| (U, 6, N; ft/s, g, rad/s), channel-major as _judge compares it
        self.error = np.ascontiguousarray(_pad([b[0] for b in unique], n, 0.0).transpose(0, 2, 1))
        # the healthy loop's largest |deflection| / limit per sample (U, N; NaN: none), all its peak needs
        self.fraction = np.fmax.reduce(_pad([b[1] for b in unique], n, np.nan), axis=2)


def _judge(
    t: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    v: np.ndarray,
    deflection: np.ndarray,
    rate: np.ndarray,
    n: np.ndarray,
    k0: np.ndarray,
    swap: np.ndarray,
    baselines: _UniqueBaselines,
    baseline: np.ndarray,
    position_limit: np.ndarray,
    rate_limit: np.ndarray,
    band: np.ndarray,
    settling_limit_s: float,
) -> dict[str, list]:
    """Criteria (a), (b), (c) of S runs at once: arrays (S, N, ...) of one sample grid t (N,).

    ``n`` samples per run, ``k0`` its first sample at or after the failure,
    ``swap`` its reconfiguration time (NaN: none); deflection and rate of the
    limited surfaces only; ``baseline`` indexes each run's healthy reference in
    ``baselines``; limits and band per run (S, 6).
    """
    S = len(n)
    k = np.arange(t.size)
    in_run = k[None, :] < n[:, None]
    window = in_run & (k[None, :] >= k0[:, None])  # (S, N): from the failure to the run's end
    outside_window = ~window[:, None, :]
    with np.errstate(invalid="ignore"):
        # (a): a floating surface is NaN, and not judged where it is (-1: never judged); (S, 6, N) from here
        fraction = _channel_major(deflection)
        fraction /= position_limit[:, :, None]
        np.copyto(fraction, np.nan, where=outside_window)
        k_limits = _first(np.any(fraction > 1.0, axis=1))
        peak = _peak(fraction, axis=2)  # (S, 6)
        rate_fraction = _channel_major(rate)
        rate_fraction /= rate_limit[:, :, None]
        np.copyto(rate_fraction, np.nan, where=outside_window)
        rate_peak = _peak(rate_fraction.reshape(S, -1), axis=1)
        base = baselines.fraction[baseline]
        np.copyto(base, np.nan, where=outside_window[:, 0])
        base_peak = _peak(base, axis=1)
        # (b): the departure envelope (NaN crosses); (S, 7, N)
        envelope = np.stack([x[..., State.ALPHA], x[..., State.BETA], x[..., State.P], x[..., State.Q],
                             x[..., State.R], y[..., Output.A_NP], y[..., Output.A_YP]], axis=1)  # fmt: skip
        envelope[:, :2] *= _DEG  # alpha, beta in deg
        np.abs(envelope, out=envelope)
        crossed = ~(envelope <= _DEPARTURE_LIMITS[:, None])
        k_departs = _first(np.any(crossed, axis=1) & window)
        at = np.maximum(k_departs, 0)
        which = np.argmax(crossed[np.arange(S), :, at] & window[np.arange(S), at][:, None], axis=1)
        # (c): outside the healthy loop's error + band, anywhere in the run
        allowed = baselines.error[baseline]
        allowed += band[:, :, None]
        error = np.subtract(v.transpose(0, 2, 1), y.transpose(0, 2, 1), order="C")
        outside = np.any(np.abs(error, out=error) > allowed, axis=1) & in_run
        last_out = np.where(np.any(outside, axis=1), t.size - 1 - np.argmax(outside[:, ::-1], axis=1), -1)
    settled_at = np.where(last_out >= 0, t[np.minimum(last_out + 1, t.size - 1)], t[0])
    settled = (last_out < n - 1) & ~np.isnan(swap)
    retrack_time = np.where(settled, np.maximum(settled_at - np.nan_to_num(swap), 0.0), np.nan)
    # peaks over the window, 0 outside it; a NaN inside it is the peak
    envelope_peak = np.where(window[:, None, :], envelope, 0.0).max(axis=2)  # (S, 7)
    out = {
        "peak": peak,
        "k_limits": k_limits,
        "rate_peak": rate_peak,
        "base_peak": base_peak,
        "k_departs": k_departs,
        "departure": which,
        "retrack_time": retrack_time,
        "retracks": settled & (retrack_time <= settling_limit_s + 1e-9),
        "alpha": envelope_peak[:, 0],
        "beta": envelope_peak[:, 1],
        "body_rate": np.max(envelope_peak[:, 2:5], axis=1) * _DEG,
        "load": np.max(envelope_peak[:, 5:7], axis=1),
        "t_limits": np.where(k_limits >= 0, t[np.maximum(k_limits, 0)], np.nan),
        "t_departs": np.where(k_departs >= 0, t[np.maximum(k_departs, 0)], np.nan),
        "swap": swap,
    }
    return {name: value.tolist() for name, value in out.items()}


def _finite_or_none(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _nonnegative_or_none(value: float) -> float | None:
    return value if value >= 0.0 else None


def _row(scenario: Scenario, judged: dict[str, list], i: int, limit_s: float) -> dict[str, object]:
    """Run ``i``'s row from :func:`_judge`'s results (as lists: numpy scalars are slow to take one by one)."""
    row = descriptor(scenario)
    peak = judged["peak"][i]
    peak = [p if p >= 0.0 else math.nan for p in peak]  # -1: the surface floated throughout
    finite = [p for p in peak if math.isfinite(p)]
    # the first surface within round-off of the largest: a symmetric maneuver's left and right halves tie,
    # and which one wins by 1e-16 must not depend on where the run was flown
    worst = next(j for j, f in enumerate(peak) if f >= max(finite) * (1.0 - 1e-9)) if finite else None
    retracks = judged["retracks"][i]
    swap = judged["swap"][i]
    t_departs, t_limits = judged["t_departs"][i], judged["t_limits"][i]
    failing = []
    if math.isfinite(t_departs):
        failing.append((t_departs, 0, "unbounded"))
    if math.isfinite(t_limits):
        failing.append((t_limits, 1, "limits"))
    if not retracks:
        known_at = ((row["failure_time_s"] or 0.0) if math.isnan(swap) else swap) + limit_s
        failing.append((known_at, 2, "tracking"))
    verdict = min(failing)[2] if failing else "survives"
    bounded = not math.isfinite(t_departs)
    row.update({
        "reconfiguration_time_s": None if row["failure_time_s"] is None else _finite_or_none(swap),
        "peak_position_fraction": None if worst is None else peak[worst],
        "peak_surface": "" if worst is None else _LIMITED_LABELS[worst],
        **dict(zip(_POSITION_COLUMNS, map(_finite_or_none, peak))),
        "peak_rate_fraction": _nonnegative_or_none(judged["rate_peak"][i]),
        "baseline_position_fraction": _nonnegative_or_none(judged["base_peak"][i]),
        "within_limits": not math.isfinite(t_limits),
        "peak_alpha_deg": judged["alpha"][i],
        "peak_beta_deg": judged["beta"][i],
        "peak_body_rate_deg_s": judged["body_rate"][i],
        "peak_load_g": judged["load"][i],
        "departure": None if bounded else _DEPARTURE_NAMES[judged["departure"][i]],
        "bounded": bounded,
        "retrack_time_s": _finite_or_none(judged["retrack_time"][i]),
        "retracks": retracks,
        "settling_limit_s": float(limit_s),
        "survives": verdict == "survives",
        "verdict": verdict,
    })  # fmt: skip
    return row


def _diverged(scenario: Scenario, error: str, settling_limit_s: float) -> dict[str, object]:
    row = descriptor(scenario, error)
    row.update(dict.fromkeys(METRIC_COLUMNS))
    row.update(bounded=False, departure="diverged", settling_limit_s=float(settling_limit_s),
               survives=False, verdict="unbounded")  # fmt: skip
    return row


def _limits(scenarios: Sequence[Scenario]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Position and rate limits and tracking band of each scenario (S, 6), from one row per distinct case."""
    cases: dict[tuple[str, str], int] = {}
    index = np.array([cases.setdefault((s.case.flight_condition, s.case.maneuver), len(cases)) for s in scenarios])
    return (
        np.stack([_position_limits_rad(fc) for fc, _ in cases])[index],
        np.stack([_rate_limits_rad_s(fc) for fc, _ in cases])[index],
        np.stack([tracking_band(fc, maneuver) for fc, maneuver in cases])[index],
    )


def _first_failed_sample(scenario: Scenario, period_s: float) -> int:
    ft = _failure_time(scenario) or 0.0
    return int(np.ceil(ft / period_s - 1e-9))


def _judged_from(scenarios: Sequence[Scenario], reconfigured_s: np.ndarray) -> np.ndarray:
    """Where criterion (c) counts from (s): the swap; NaN where it never came.

    0 for a case that starts failed (its failed-model gains fly from the start)
    and for a run without a failure (nothing to reconfigure).
    """
    out = np.array(reconfigured_s, dtype=float)
    for i, s in enumerate(scenarios):
        if s.case.kind is ModelKind.FAILED or s.options.failure_time_s is None:
            out[i] = 0.0
    return out


def _pad(arrays: Sequence[np.ndarray], n: int, fill: float) -> np.ndarray:
    out = np.full((len(arrays), n, arrays[0].shape[1]), fill)
    for i, a in enumerate(arrays):
        out[i, : min(len(a), n)] = a[:n]
    return out


def run_metrics(
    scenario: Scenario,
    result: SimulationResult | None,
    error: str | None = None,
    *,
    baseline: tuple[np.ndarray, np.ndarray] | None = None,
    settling_limit_s: float = SETTLING_LIMIT_S,
) -> dict[str, object]:
    """One flat row of the sweep's table: the run's descriptor and criteria (a), (b), (c) (module doc).

    Parameters
    ----------
    scenario : Scenario
        The run flown.
    result : SimulationResult or None
        Its time histories; None when it diverged (``error``).
    error : str, optional
        Why the run stopped (the state left the finite range): it fails (b).
    baseline : tuple of numpy.ndarray, optional
        The healthy loop's |v - y| (N, 6; ft/s, g, rad/s) and |deflection| /
        Table 3-1 limit (N, 6, :data:`LIMITED_SURFACES`), flown without the
        failure; flown here when not given.
    settling_limit_s : float
        Criterion (c)'s limit (s).

    Returns
    -------
    dict
        Scalars only (str, float, int, bool, None), the same keys for every
        run: :func:`descriptor`'s, then :data:`METRIC_COLUMNS`. Fractions are
        of Table 3-1's position / rate limits; peaks in deg, deg/s and g; times
        in s. A diverged run has None metrics except ``bounded`` =
        ``survives`` = False, ``departure`` = ``diverged``, ``verdict`` =
        ``unbounded``.
    """
    if error is not None or result is None:
        return _diverged(scenario, error or "no result", settling_limit_s)
    if baseline is None:
        baseline = _BASELINES.get([scenario])[0]
    n = result.t_s.size
    T = scenario.case.parameters.sampling_time_s
    swap = _judged_from([scenario], np.array([np.nan if result.reconfiguration_time_s is None
                                              else result.reconfiguration_time_s], dtype=float))  # fmt: skip
    limited = _LIMITED_INDEX
    position, rate, band = _limits([scenario])
    judged = _judge(
        result.t_s, result.x[None], result.y[None], result.v[None],
        result.deflection[None, :, limited], result.rate[None, :, limited],
        np.array([n]), np.array([_first_failed_sample(scenario, T)]), swap,
        _UniqueBaselines([baseline], n), np.zeros(1, dtype=np.intp), position, rate, band, settling_limit_s,
    )  # fmt: skip
    return _row(scenario, judged, 0, settling_limit_s)


def batch_metrics(batch: BatchResult, *, settling_limit_s: float = SETTLING_LIMIT_S) -> list[dict[str, object]]:
    """:func:`run_metrics` of every scenario of ``batch``, in order (the sweep's rows for one chunk).

    Judged straight from the batch's arrays, :data:`_JUDGE_BLOCK` scenarios at
    a time (numpy over the scenario and time axes). The healthy references of criterion (c) are
    flown once per distinct case and options (one extra batch of a few
    scenarios) and kept for the next chunks of the same process.
    """
    scenarios = batch.scenarios
    T = batch.period_s
    N = batch.x.shape[1]
    t = np.arange(N) * T
    baselines = _BASELINES.get(scenarios)
    limited = _LIMITED_INDEX
    position, rate, band = _limits(scenarios)
    swap = _judged_from(scenarios, np.asarray(batch.reconfiguration_time_s, dtype=float))
    n = np.asarray(batch.n_samples)
    k0 = np.array([_first_failed_sample(s, T) for s in scenarios])
    unique = _UniqueBaselines(baselines, N)
    judged: dict[str, list] = defaultdict(list)
    # in blocks of runs: a block's temporaries stay in cache and in the allocator's reused memory, where the
    # whole batch's would be fresh pages (page faults) on every call
    for lo in range(0, len(scenarios), _JUDGE_BLOCK):
        b = slice(lo, lo + _JUDGE_BLOCK)
        part = _judge(
            t, batch.x[b], batch.y[b], batch.v[b], batch.deflection[b, :, limited], batch.rate[b, :, limited],
            n[b], k0[b], swap[b], unique, unique.index[b], position[b], rate[b], band[b], settling_limit_s,
        )  # fmt: skip
        for name, values in part.items():
            judged[name].extend(values)
    rows = []
    for i, scenario in enumerate(scenarios):
        error = batch.error[i]
        if error is not None:
            rows.append(_diverged(scenario, error, settling_limit_s))
        else:
            rows.append(_row(scenario, judged, i, settling_limit_s))
    return rows


# --- the envelope -----------------------------------------------------------------------------------------

GROUP_KEYS: tuple[str, ...] = (
    "flight_condition",
    "maneuver",
    "case",
    "failure",
    "policy",
    "computation_delay_s",
    "turbulence",
    "sensor_noise",
    "limits",
)
"""What one envelope row is of; the worst is taken over the rest (failure instants and seeds)."""


def _edge(delays: list[float], survives: dict[float, bool]) -> tuple[float | None, bool]:
    """The longest swept delay up to which every delay survives, and whether every one did."""
    edge = None
    for d in delays:
        if not survives[d]:
            return edge, False
        edge = d
    return edge, True


def reconfiguration_envelope(rows: Iterable[dict[str, object]]) -> list[dict[str, object]]:
    """The envelope: per case x failure x policy (x the other :data:`GROUP_KEYS`), the longest safe delay.

    Parameters
    ----------
    rows : iterable of dict
        :func:`run_metrics` rows (a sweep's ``results.parquet``); only the
        descriptor columns, ``survives`` and ``verdict`` are read.

    Returns
    -------
    list of dict
        One per group, JSON-ready: the group keys; ``delays_s`` (the swept
        delays, increasing); ``d_star_s``, the longest swept delay d* such that
        every swept delay <= d* survives at every failure instant and seed (the
        worst instant decides), None when even the smallest swept delay fails
        somewhere; ``lower_bound`` True when every swept delay survives (then
        d* is the largest swept and the true edge lies beyond it);
        ``first_failing_delay_s`` and ``first_failure`` (the commonest verdict
        among the failing runs at that delay); ``non_monotone`` when some
        delay beyond the first failing one survives everywhere again;
        ``per_instant``: for each failure instant its own edge and lower-bound
        flag (the instant x delay heat map's edges); ``runs``, ``errors``;
        ``baseline_position_fraction``: the healthy loop's worst peak over the
        group (above 1: (a) fails whatever the delay).
    """
    groups: dict[tuple, list[dict[str, object]]] = defaultdict(list)
    for r in rows:
        groups[tuple(r[k] for k in GROUP_KEYS)].append(r)
    out = []
    for key, members in groups.items():
        delays = sorted({float(r["detection_delay_s"]) for r in members})
        instants = sorted({float(r["failure_time_s"] or 0.0) for r in members})
        ok: dict[float, bool] = dict.fromkeys(delays, True)
        ok_at: dict[tuple[float, float], bool] = {}
        for r in members:
            d, ft = float(r["detection_delay_s"]), float(r["failure_time_s"] or 0.0)
            survived = bool(r["survives"])
            ok[d] &= survived
            ok_at[(ft, d)] = ok_at.get((ft, d), True) and survived
        d_star, lower_bound = _edge(delays, ok)
        first_failing = next((d for d in delays if not ok[d]), None)
        first_failure = None
        if first_failing is not None:
            verdicts = [str(r["verdict"]) for r in members
                        if float(r["detection_delay_s"]) == first_failing and not r["survives"]]  # fmt: skip
            first_failure = max(_FAILURE_ORDER, key=lambda v: (verdicts.count(v), -_FAILURE_ORDER.index(v)))
        per_instant = []
        for ft in instants:
            swept = [d for d in delays if (ft, d) in ok_at]
            edge, every = _edge(swept, {d: ok_at[(ft, d)] for d in swept})
            per_instant.append({"failure_time_s": ft, "edge_s": edge, "lower_bound": every})
        baselines = [float(r["baseline_position_fraction"]) for r in members
                     if r.get("baseline_position_fraction") is not None]  # fmt: skip
        out.append({
            **dict(zip(GROUP_KEYS, key)),
            "delays_s": delays,
            "d_star_s": d_star,
            "lower_bound": lower_bound,
            "first_failing_delay_s": first_failing,
            "first_failure": first_failure,
            "non_monotone": first_failing is not None and any(ok[d] for d in delays if d > first_failing),
            "per_instant": per_instant,
            "runs": len(members),
            "errors": sum(r.get("error") is not None for r in members),
            "baseline_position_fraction": max(baselines) if baselines else None,
        })  # fmt: skip
    return out
