"""`afti-fcs fdi-study`: the JSON contract of the issue, the report, and what surface sensors gain.

One flight condition of the quick study (0.9M: 7 maneuvers, 28 healthy and 70 failed runs),
so the command runs end to end in seconds; the full numbers are in the README.
"""

from __future__ import annotations

import json

import pytest

from afti_fcs.cli.main import main

KEYS = {  # the issue names these exactly
    "runs_failed", "runs_healthy", "healthy_flight_s", "false_alarms", "missed", "isolation_accuracy",
    "detection_latency_p50_s", "detection_latency_p95_s", "detection_latency_max_s", "cases",
}  # fmt: skip


@pytest.fixture(scope="module")
def studies(tmp_path_factory):
    out = {}
    for sensors in (False, True):
        d = tmp_path_factory.mktemp("sensors" if sensors else "plain")
        argv = ["fdi-study", "--quick", "--flight-conditions", "0.9M", "--out", str(d), "--workers", "2"]
        assert main(argv + (["--surface-sensors"] if sensors else [])) == 0
        out[sensors] = (d, json.loads((d / "fdi_study.json").read_text()))
    return out


def test_the_summary_has_the_issues_keys_and_counts_every_run(studies):
    d, summary = studies[False]
    assert KEYS <= set(summary)
    assert (summary["runs_healthy"], summary["runs_failed"]) == (7 * 4, 7 * 5 * 2)
    assert summary["healthy_flight_s"] > 0 and summary["surface_sensors"] is False
    assert len(summary["runs"]) == 7 * (4 + 10)
    assert len(summary["cases"]) == 7 and {c["flight_condition"] for c in summary["cases"]} == {"0.9M"}
    html = (d / "fdi_study.html").read_text()
    assert "Failure detection study" in html and "analytical redundancy" in html
    assert f"{summary['look_alike_isolations']} of the isolated runs" in html
    assert (d / "fdi_latency.png").stat().st_size > 0
    assert "fdi_latency.png" in html


def test_no_false_alarm_every_failure_isolated_and_partial_effectiveness_estimated(studies):
    for sensors in (False, True):
        _, summary = studies[sensors]
        assert summary["false_alarms"] == 0 and summary["missed"] == 0
        assert summary["isolation_accuracy"] == 1.0
        # the quick study's partial flaperon leaves 25, 50 and 75 %; the estimate is the loss a / b
        assert summary["partial_effectiveness_error_max"] < 0.1
        partial = [r for r in summary["runs"] if r["failure"] == "left_flaperon_partial"]
        assert {r["effectiveness"] for r in partial} == {0.25, 0.5, 0.75}


def test_surface_sensors_make_detection_no_slower(studies):
    """The sensors add six rows to z: the same runs (same seeds) are found sooner on the whole, none later."""
    plain = {(r["maneuver"], r["failure"], r["failure_time_s"]): r for r in studies[False][1]["runs"] if r["failure"]}
    sensed = {(r["maneuver"], r["failure"], r["failure_time_s"]): r for r in studies[True][1]["runs"] if r["failure"]}
    assert plain.keys() == sensed.keys()
    assert studies[True][1]["surface_sensors"] is True
    gain = [plain[k]["latency_s"] - sensed[k]["latency_s"] for k in plain]
    assert min(gain) >= -0.02 - 1e-9  # none later by more than a sample
    assert sum(gain) > 0.0
