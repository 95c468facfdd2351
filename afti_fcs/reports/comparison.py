"""Offline comparison of runs: step metrics, surface peaks vs limits, differences, reconfiguration.

Definitions (thesis units: ft/s, g, deg/s; time in s from the run start):

- rise time, settling time, overshoot, steady-state error: :mod:`afti_fcs.core.metrics`
  (settling within 2 % of the final value, or an absolute band for a channel commanded
  to zero; "-" in the tables when the run ends before the output settles).
- peak deflection / rate: max |.| per physical surface (a floating surface's NaN skipped),
  against Table 3-1 limits.
- RMS difference: sqrt(mean((a - b)^2)) over the samples of run A inside run B's span,
  B linearly interpolated to A's instants (exactly A's samples for two lockstep runs).
- reconfiguration latency: reconfigured event time - failure event time; transient:
  peak |v - y| per output from the failure to the end of the run.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from afti_fcs.core.analysis import SurfacePeak, surface_peaks  # noqa: E402
from afti_fcs.core.errors import AftiError  # noqa: E402
from afti_fcs.core.flight_conditions import load_flight_condition  # noqa: E402
from afti_fcs.core.indices import Output, OutputVariant, State, Surface  # noqa: E402
from afti_fcs.core.metrics import RELATIVE_BAND, StepMetrics, step_metrics  # noqa: E402
from afti_fcs.core.simulation import SimulationResult  # noqa: E402
from afti_fcs.recording.runs import Run  # noqa: E402
from afti_fcs.reports.figures import (  # noqa: E402
    decorate_axes,
    draw_commands,
    ensure_min_span,
    legend_of,
    mark_event,
    save_figure,
)
from afti_fcs.reports.html import markdown_table  # noqa: E402

_DEG = 180.0 / np.pi

OUTPUT_DISPLAY: tuple[tuple[Output, str, str, float], ...] = (
    (Output.U, "forward velocity u", "ft/s", 1.0),
    (Output.A_NP, "normal acceleration A_np", "g", 1.0),
    (Output.Q, "pitch rate q", "deg/s", _DEG),
    (Output.A_YP, "lateral acceleration A_yp", "g", 1.0),
    (Output.P, "roll rate p", "deg/s", _DEG),
    (Output.R, "yaw rate r", "deg/s", _DEG),
)
"""Outputs as the thesis plots them: index, title, unit, factor from the core's units."""

STATE_DISPLAY: tuple[tuple[State, str, str, float], ...] = (
    (State.THETA, "pitch angle theta", "deg", _DEG),
    (State.U, "forward velocity u", "ft/s", 1.0),
    (State.ALPHA, "angle of attack alpha", "deg", _DEG),
    (State.Q, "pitch rate q", "deg/s", _DEG),
    (State.PHI, "roll angle phi", "deg", _DEG),
    (State.BETA, "sideslip beta", "deg", _DEG),
    (State.P, "roll rate p", "deg/s", _DEG),
    (State.R, "yaw rate r", "deg/s", _DEG),
)


def output_metrics(run: Run) -> list[StepMetrics]:
    """:func:`step_metrics` of the six outputs of ``run``, in display units."""
    r = run.result
    return [
        step_metrics(r.t_s, r.y[:, o] * f, r.v[:, o] * f, name=title, unit=unit) for o, title, unit, f in OUTPUT_DISPLAY
    ]


def peaks(run: Run) -> list[SurfacePeak]:
    """Peak deflection and rate of every surface against Table 3-1 (limits are common to all conditions)."""
    return surface_peaks(run.result, load_flight_condition(run.flight_condition or "0.9M"))


def _common(a: Run, b: Run) -> tuple[np.ndarray, np.ndarray]:
    ta, tb = a.result.t_s, b.result.t_s
    mask = (ta >= tb[0] - 1e-9) & (ta <= tb[-1] + 1e-9)
    return mask, ta[mask]


def _interp(t: np.ndarray, tb: np.ndarray, yb: np.ndarray) -> np.ndarray:
    if tb.size == t.size and np.allclose(tb, t, atol=1e-9, rtol=0.0):
        return yb  # same samples: no interpolation, so identical runs differ by exactly 0
    ok = np.isfinite(yb)
    if ok.sum() < 2:
        return np.full(t.shape, np.nan)
    return np.interp(t, tb[ok], yb[ok], left=np.nan, right=np.nan)


@dataclass(frozen=True)
class Difference:
    """RMS and max |a - b| of one channel over the common samples (display units)."""

    name: str
    unit: str
    rms: float
    max_abs: float
    samples: int


def differences(a: Run, b: Run, *, since_s: float = -np.inf, until_s: float = np.inf) -> list[Difference]:
    """:class:`Difference` of every output, state, surface deflection and rate.

    Over the samples of ``a`` in [``since_s``, ``until_s``) (s of run time; the whole overlap by default).
    """
    mask, t = _common(a, b)
    if t.size == 0:
        raise AftiError(f"runs {a.label} and {b.label} do not overlap in time")
    window = (t >= since_s - 1e-9) & (t < until_s - 1e-9)
    if not window.any():
        raise AftiError(f"runs {a.label} and {b.label} have no common sample in [{since_s}, {until_s}) s")
    tb = b.result.t_s
    out = []

    def add(name: str, unit: str, ya: np.ndarray, yb: np.ndarray) -> None:
        d = (ya[mask] - _interp(t, tb, yb))[window]
        d = d[np.isfinite(d)]
        rms = float(np.sqrt(np.mean(d**2))) if d.size else float("nan")
        mx = float(np.max(np.abs(d))) if d.size else float("nan")
        out.append(Difference(name, unit, rms, mx, int(d.size)))

    ra, rb = a.result, b.result
    for o, title, unit, f in OUTPUT_DISPLAY:
        add(f"y {title}", unit, ra.y[:, o] * f, rb.y[:, o] * f)
    for s, title, unit, f in STATE_DISPLAY:
        add(f"x {title}", unit, ra.x[:, s] * f, rb.x[:, s] * f)
    for s in Surface:
        f, unit = (1.0, "dT") if s is Surface.THRUST else (_DEG, "deg")
        add(f"deflection {s.label}", unit, ra.deflection[:, s] * f, rb.deflection[:, s] * f)
        add(f"rate {s.label}", f"{unit}/s", ra.rate[:, s] * f, rb.rate[:, s] * f)
    return out


def largest(diffs: list[Difference]) -> Difference:
    """The difference with the largest max |a - b| (one without samples counts as 0)."""
    return max(diffs, key=lambda d: d.max_abs if np.isfinite(d.max_abs) else 0.0)


@dataclass(frozen=True)
class Reconfiguration:
    """Failure, detection and reconfiguration instants (s) and the transient they caused."""

    failure_s: float | None
    detected_s: float | None
    reconfigured_s: float | None
    peak_error: dict[str, float]

    @property
    def latency_s(self) -> float | None:
        """Reconfigured - failure (s)."""
        if self.failure_s is None or self.reconfigured_s is None:
            return None
        return self.reconfigured_s - self.failure_s


def reconfiguration(run: Run) -> Reconfiguration:
    """Events of the failure and the peak tracking error |v - y| after it (display units)."""
    r = run.result
    failure = run.event_time("failure_applied")
    if failure is None:
        failure = r.failure_time_s if r.failure_time_s else None
    reconfigured = run.event_time("reconfigured")
    if reconfigured is None:
        reconfigured = r.reconfiguration_time_s
    peak: dict[str, float] = {}
    if failure is not None:
        after = r.t_s >= failure - 1e-9
        for o, title, unit, f in OUTPUT_DISPLAY:
            err = np.abs(r.v[after, o] - r.y[after, o]) * f
            err = err[np.isfinite(err)]
            peak[f"{title} ({unit})"] = float(np.max(err)) if err.size else float("nan")
    return Reconfiguration(failure, run.event_time("failure_detected"), reconfigured, peak)


def _fmt(value: float | None, digits: int = 4) -> str:
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return "-"
    return f"{value:.{digits}g}"


def metrics_table(runs: list[Run]) -> str:
    """Markdown table of the step metrics of every output of every run."""
    rows = []
    per_run = [output_metrics(run) for run in runs]
    for i in range(len(OUTPUT_DISPLAY)):
        for run, metrics in zip(runs, per_run):
            m = metrics[i]
            band = f"{RELATIVE_BAND * 100:.0f} %" if m.relative_band else f"+-{m.band:g} {m.unit}"
            over = f"{_fmt(m.overshoot, 3)} %" if m.relative_band else f"{_fmt(m.overshoot, 3)} {m.unit} peak"
            rows.append(
                [f"{m.name} ({m.unit})", run.label, _fmt(m.commanded_final), _fmt(m.final), _fmt(m.rise_time_s, 3),
                 f"{_fmt(m.settling_time_s, 3)} [{band}]", over, _fmt(m.steady_state_error, 3)]
            )  # fmt: skip
    header = ["output", "run", "v_f", "y_f", "rise 10-90 % (s)", "settling (s) [band]", "overshoot", "ss error"]
    return markdown_table(header, rows)


def exceeded_text(peak: SurfacePeak) -> str:
    """Which Table 3-1 limit ``peak`` exceeds: ``position``, ``rate``, ``position, rate`` or ``no``."""
    over = [name for name, f in (("position", peak.position_fraction), ("rate", peak.rate_fraction)) if f and f > 1.0]
    return ", ".join(over) or "no"


def surface_table(runs: list[Run]) -> str:
    """Markdown table of peak deflection and rate per surface against Table 3-1.

    Surfaces in deg and deg/s; thrust in dT, the fraction of the excess thrust
    (max - trim, Table 2-1), and dT/s, with no limit.
    """
    rows = []
    per_run = [peaks(run) for run in runs]
    for s in Surface:
        unit = "dT (fraction of max - trim thrust), dT/s" if s is Surface.THRUST else "deg, deg/s"
        for run, pk in zip(runs, per_run):
            p = pk[s]
            rows.append(
                [s.label, run.label, unit, _fmt(p.peak_deg), _fmt(p.limit_deg), _fmt(p.peak_rate_deg_s),
                 _fmt(p.rate_limit_deg_s), exceeded_text(p)]
            )  # fmt: skip
    header = ["surface", "run", "unit", "peak", "limit", "peak rate", "rate limit", "exceeded"]
    return markdown_table(header, rows)


def difference_table(diffs: list[Difference]) -> str:
    """Markdown table of RMS and max differences."""
    rows = [[d.name, d.unit, f"{d.rms:.3e}", f"{d.max_abs:.3e}", d.samples] for d in diffs]
    return markdown_table(["channel", "unit", "RMS(A - B)", "max abs", "samples"], rows)


def events_table(runs: list[Run]) -> str:
    """Markdown table of the failure, detection, reconfiguration instants and the transient."""
    rows = []
    for run in runs:
        rc = reconfiguration(run)
        peak = ", ".join(f"{k} {_fmt(v, 3)}" for k, v in rc.peak_error.items()) or "-"
        rows.append(
            [run.label, _fmt(rc.failure_s), _fmt(rc.detected_s), _fmt(rc.reconfigured_s), _fmt(rc.latency_s), peak]
        )
    header = ["run", "failure (s)", "detected (s)", "reconfigured (s)", "latency (s)", "peak |v - y| after failure"]
    return markdown_table(header, rows)


def timing_table(runs: list[Run]) -> str:
    """Markdown table of the controller's loop timing (runs that recorded it)."""
    rows = []
    for run in runs:
        tm = run.timing
        if not tm:
            rows.append([run.label, "-", "-", "-", "-", "-"])
            continue

        def mm(key: str, tm: dict[str, np.ndarray] = tm) -> str:
            v = tm[key][np.isfinite(tm[key])] * 1e3
            return f"{_fmt(float(np.mean(v)), 3)} / {_fmt(float(np.max(v)), 3)}" if v.size else "-"

        lat = tm["latency_s"][np.isfinite(tm["latency_s"])]
        rows.append(
            [run.label, tm["t_s"].size, mm("period_s"), mm("compute_s"),
             _fmt(float(np.max(lat)) * 1e3 if lat.size else None, 3), int(np.nansum(tm["overrun"]))]
        )  # fmt: skip
    header = ["run", "samples", "period mean/max (ms)", "compute mean/max (ms)", "latency max (ms)", "overruns"]
    return markdown_table(header, rows)


def report(runs: list[Run]) -> str:
    """Markdown report of one run (plot) or of two runs A, B (compare)."""
    parts = []
    for run in runs:
        state = "finished" if run.finished else f"NOT finished: {run.note}"
        parts.append(f"- {run.label}: {run.source} ({run.kind}; {run.result.t_s.size} samples; {state})")
    parts += ["", "## Outputs", "", metrics_table(runs), "", "## Surfaces", "", surface_table(runs)]
    parts += [
        "",
        "## Failure and reconfiguration",
        "",
        events_table(runs),
        "",
        "## Loop timing",
        "",
        timing_table(runs),
    ]
    if len(runs) == 2:
        parts += ["", f"## Differences A = {runs[0].label}, B = {runs[1].label}", ""]
        parts.append(difference_table(differences(runs[0], runs[1])))
    return "\n".join(parts) + "\n"


# --- figures (thesis layout: both runs overlaid, thesis units) -------------------------------------------

_STYLES = (
    {"color": "tab:blue", "ls": "-"},
    {"color": "tab:red", "ls": "--"},
    {"color": "tab:green", "ls": "-."},
    {"color": "tab:purple", "ls": ":"},
)
"""Line styles of the overlaid runs (A, B, and up to two more, e.g. the three integrator policies)."""


def _events(ax, run: Run, style: dict) -> None:
    for kind, name in (("failure_applied", "failure"), ("reconfigured", "gain swap")):
        mark_event(ax, name, run.event_time(kind), color=style["color"], run_label=run.label)


def _series(runs: list[Run]) -> list[tuple[str, SimulationResult, dict]]:
    return [(run.label, run.result, style) for run, style in zip(runs, _STYLES)]


def output_figure(runs: list[Run], title: str, path: Path) -> Path:
    """Six outputs with their commands (dotted), runs overlaid; failure and gain swap as vertical lines."""
    fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for ax, (o, name, unit, f) in zip(axes.flat, OUTPUT_DISPLAY):
        decorate_axes(ax, name, unit)
        for run, style in zip(runs, _STYLES):
            ax.plot(run.result.t_s, run.result.y[:, o] * f, label=run.label, **style)
            _events(ax, run, style)
        draw_commands(ax, _series(runs), o, f)
        ensure_min_span(ax, unit)
    legend_of(axes.flat, axes.flat[0])
    for ax in axes[-1]:
        ax.set_xlabel("time (s)", fontsize=8)
    return save_figure(fig, title, path)


_COMMANDED_STATE = {State.U: Output.U, State.Q: Output.Q, State.P: Output.P, State.R: Output.R}
"""States that are commanded outputs (Eq. 3-2); r is not in the roll maneuver (r - p alpha_T, Eq. 4-11)."""


def state_figure(runs: list[Run], title: str, path: Path) -> Path:
    """The eight aircraft states, runs overlaid, with the commands of u, q, p and r (dotted)."""
    fig, axes = plt.subplots(4, 2, figsize=(11, 10), sharex=True)
    roll = any(run.result.variant is OutputVariant.ROLL for run in runs)
    for ax, (s, name, unit, f) in zip(axes.flat, STATE_DISPLAY):
        decorate_axes(ax, name, unit)
        for run, style in zip(runs, _STYLES):
            ax.plot(run.result.t_s, run.result.x[:, s] * f, label=run.label, **style)
            _events(ax, run, style)
        if s in _COMMANDED_STATE and not (roll and s is State.R):
            draw_commands(ax, _series(runs), _COMMANDED_STATE[s], f)
        ensure_min_span(ax, unit)
    legend_of(axes.flat, axes.flat[0])
    for ax in axes[-1]:
        ax.set_xlabel("time (s)", fontsize=8)
    return save_figure(fig, title, path)


def surface_figure(runs: list[Run], title: str, path: Path, *, rates: bool = False) -> Path:
    """Deflection (or rate) of the seven effectors, runs overlaid, Table 3-1 limits dashed grey.

    Surfaces in deg (deg/s); thrust in dT, the fraction of the excess thrust (max - trim), (dT/s).
    """
    fig, axes = plt.subplots(4, 2, figsize=(11, 10), sharex=True)
    limits = peaks(runs[0])
    for ax, s in zip(axes.flat, Surface):
        thrust = s is Surface.THRUST
        f = 1.0 if thrust else _DEG
        unit = ("dT/s" if rates else "dT") if thrust else ("deg/s" if rates else "deg")
        name = "thrust dT (fraction of max - trim thrust)" if thrust else f"{s.label} deflection"
        decorate_axes(ax, f"{name} rate" if rates else name, unit)
        for run, style in zip(runs, _STYLES):
            data = run.result.rate if rates else run.result.deflection
            ax.plot(run.result.t_s, data[:, s] * f, label=run.label, **style)
            _events(ax, run, style)
        lim = limits[s].rate_limit_deg_s if rates else limits[s].limit_deg
        if lim is not None:
            for sign in (-1, 1):
                ax.axhline(sign * lim, color="grey", ls="--", lw=0.6, label="Table 3-1 limit")
        ensure_min_span(ax, unit)
    spare = axes.flat[-1]
    spare.axis("off")
    legend_of(axes.flat[: len(Surface)], spare, loc="center")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)", fontsize=8)
    axes[-2][-1].xaxis.set_tick_params(labelbottom=True)  # the spare panel below has no time axis
    return save_figure(fig, title, path)


def timing_figure(runs: list[Run], title: str, path: Path) -> Path | None:
    """Controller period and compute time per sample (runs that recorded timing)."""
    timed = [(run, style) for run, style in zip(runs, _STYLES) if run.timing]
    if not timed:
        return None
    fig, axes = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    for ax, key, name in zip(axes, ("period_s", "compute_s"), ("period", "compute time")):
        decorate_axes(ax, name, "ms")
        for run, style in timed:
            ax.plot(run.timing["t_s"], run.timing[key] * 1e3, label=run.label, **style)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("time (s)", fontsize=8)
    return save_figure(fig, title, path)


def write_figures(runs: list[Run], out_dir: Path, stem: str) -> list[Path]:
    """All figures of ``runs`` into ``out_dir``; return their paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    title = " vs ".join(run.label for run in runs)
    paths = [
        output_figure(runs, f"{title}: outputs", out_dir / f"{stem}_outputs.png"),
        state_figure(runs, f"{title}: states", out_dir / f"{stem}_states.png"),
        surface_figure(runs, f"{title}: surface deflections", out_dir / f"{stem}_surfaces.png"),
        surface_figure(runs, f"{title}: surface rates", out_dir / f"{stem}_rates.png", rates=True),
    ]
    timing = timing_figure(runs, f"{title}: controller timing", out_dir / f"{stem}_timing.png")
    return paths + ([timing] if timing else [])
