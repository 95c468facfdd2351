"""The detection study's report: ``fdi_study.json``, ``fdi_study.html`` and the latency figure.

Latencies in s and ms (the thesis swaps 0.1 s after the failure: its oracle's
``detection_delay_s``); one row per thesis case.
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

from afti_fcs.core.detection.study import StudyOutcome, outcome_dict  # noqa: E402
from afti_fcs.reports.html import markdown_html, markdown_table  # noqa: E402


def _ms(value: float | None) -> str:
    return "-" if value is None else f"{value * 1e3:.0f}"


def _fraction(value: float | None) -> str:
    return "-" if value is None else f"{value:.3f}"


def latency_figure(outcomes: list[StudyOutcome], path: Path) -> Path:
    """Histogram of detection latency per failure kind (ms)."""
    fig, ax = plt.subplots(figsize=(7, 3.5))
    by_kind: dict[str, list[float]] = {}
    for o in outcomes:
        if o.latency_s is not None:
            by_kind.setdefault(o.run.failure.rsplit("_", 1)[1], []).append(o.latency_s * 1e3)
    for kind, values in sorted(by_kind.items()):
        ax.hist(values, bins=40, alpha=0.6, label=f"{kind} ({len(values)})")
    ax.set_xlabel("detection latency (ms)")
    ax.set_ylabel("runs")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def _markdown(summary: dict, figure: str) -> str:
    rt = summary["right_tail_floating"]
    lines = [
        f"# Failure detection study: {summary['method']}",
        "",
        f"Turbulence {summary['turbulence']} (Dryden, MIL-F-8785C), sensors {summary['sensor_noise']} "
        "(config/disturbances.yaml); the controller reconfigures on the detector's word. "
        + (
            "The detector also reads position sensors on the six surfaces."
            if summary.get("surface_sensors")
            else "No surface position sensors: the detector has the measurement and its own commands "
            "(analytical redundancy)."
        ),
        "",
        markdown_table(
            [
                "runs failed",
                "runs healthy",
                "healthy flight (s)",
                "false alarms",
                "missed",
                "isolation",
                "latency p50 / p95 / max (ms)",
            ],
            [
                [
                    summary["runs_failed"],
                    summary["runs_healthy"],
                    f"{summary['healthy_flight_s']:.0f}",
                    summary["false_alarms"],
                    summary["missed"],
                    _fraction(summary["isolation_accuracy"]),
                    f"{_ms(summary['detection_latency_p50_s'])} / {_ms(summary['detection_latency_p95_s'])} / "
                    f"{_ms(summary['detection_latency_max_s'])}",
                ]
            ],
        ),
        "",
        f"Isolation is the right surface and kind; {summary.get('look_alike_isolations', 0)} of the isolated runs "
        "named a surface stuck near trim floating, or the reverse: within the detector's trim resolution the two "
        "are one aircraft (the thesis' floating surface is held at trim, Eq. 2-41).",
        "",
        f"The thesis' failure (right tail floating): {rt['detected']} of {rt['runs']} detected, latency p50 / p95 / "
        f"max {_ms(rt['detection_latency_p50_s'])} / {_ms(rt['detection_latency_p95_s'])} / "
        f"{_ms(rt['detection_latency_max_s'])} ms.",
        "",
        *(
            [
                "Partial failures isolated: their effectiveness estimated within "
                f"{summary['partial_effectiveness_error_p50']:.3f} (median) and "
                f"{summary['partial_effectiveness_error_max']:.3f} (max) of the true one.",
                "",
            ]
            if summary.get("partial_effectiveness_error_max") is not None
            else []
        ),
        f"![latency]({figure})",
        "",
        "## Per case",
        "",
        markdown_table(
            [
                "flight condition",
                "maneuver",
                "failed",
                "healthy",
                "false alarms",
                "missed",
                "isolated",
                "latency p50 / max (ms)",
            ],
            [
                [
                    r["flight_condition"],
                    r["maneuver"],
                    r["runs_failed"],
                    r["runs_healthy"],
                    r["false_alarms"],
                    r["missed"],
                    r["isolated"],
                    f"{_ms(r['detection_latency_p50_s'])} / {_ms(r['detection_latency_max_s'])}",
                ]
                for r in summary["cases"]
            ],
        ),
    ]
    return "\n".join(lines) + "\n"


def write_fdi_report(summary: dict, outcomes: list[StudyOutcome], out_dir: Path) -> Path:
    """Write the JSON (summary + every run), the figure and the HTML; return the JSON's path."""
    out_dir.mkdir(parents=True, exist_ok=True)
    js = out_dir / "fdi_study.json"
    js.write_text(json.dumps({**summary, "runs": [outcome_dict(o) for o in outcomes]}, indent=1) + "\n")
    figure = latency_figure(outcomes, out_dir / "fdi_latency.png")
    md = _markdown(summary, figure.name)
    (out_dir / "fdi_study.md").write_text(md)
    (out_dir / "fdi_study.html").write_text(markdown_html(md, "afti_fcs detection study"), encoding="utf-8")
    return js
