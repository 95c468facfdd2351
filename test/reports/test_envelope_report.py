"""``afti-fcs envelope-report``: the envelope report from a small hand-made results.parquet."""

from __future__ import annotations

import json

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from afti_fcs.cli.main import main
from afti_fcs.core.errors import ConfigError
from afti_fcs.reports.envelope_report import fast_enough, read_latencies, write_envelope_report

DELAYS = (0.0, 0.02, 0.1, 0.5)
INSTANTS = (0.2, 1.0)


def _row(case: str, policy: str, instant: float, delay: float, verdict: str) -> dict[str, object]:
    fc, maneuver = case.split("/")
    return {
        "scenario": 0, "flight_condition": fc, "maneuver": maneuver, "case": case,
        "failure": "right_tail_floating", "failure_kind": "floating", "failed_surface": "right_tail",
        "failure_time_s": instant, "detection_delay_s": delay, "policy": policy, "seed": 0, "turbulence": None,
        "sensor_noise": None, "computation_delay_s": 0.0, "limits": False, "duration_s": 6.0,
        "error": "diverged" if verdict == "unbounded" else None,
        "baseline_position_fraction": 0.86, "peak_position_fraction": 0.9, "survives": verdict == "survives",
        "verdict": verdict,
    }  # fmt: skip


def _verdict(case: str, policy: str, instant: float, delay: float) -> str:
    # 0.9M g-command: keep fails tracking from 0.1 s at the early instant; bumpless survives every delay.
    # 0.3M roll: every delay fails the limits, and 0.5 s diverges.
    if case == "0.3M/roll":
        return "unbounded" if delay == 0.5 else "limits"
    if policy == "keep" and instant == 0.2 and delay >= 0.1:
        return "tracking"
    return "survives"


@pytest.fixture
def sweep_dir(tmp_path):
    cases, policies = ("0.9M/g_command", "0.3M/roll"), ("keep", "bumpless")
    rows = [
        _row(c, p, ft, d, _verdict(c, p, ft, d)) for c in cases for p in policies for ft in INSTANTS for d in DELAYS
    ]
    pq.write_table(pa.Table.from_pylist(rows), tmp_path / "results.parquet")
    return tmp_path


@pytest.fixture
def latencies(tmp_path):
    path = tmp_path / "fdi_study.json"
    path.write_text(json.dumps({"cases": [
        {"flight_condition": "0.9M", "maneuver": "g_command", "detection_latency_p50_s": 0.02,
         "detection_latency_max_s": 0.06},
        {"flight_condition": "0.3M", "maneuver": "roll", "detection_latency_p50_s": 0.04,
         "detection_latency_max_s": 1.7},
    ]}))  # fmt: skip
    return path


def _by(table, case, policy):
    return next(e for e in table if e["case"] == case and e["policy"] == policy)


def test_report_writes_html_json_and_heat_maps(sweep_dir, latencies):
    html, table = write_envelope_report(sweep_dir, latencies=latencies)
    assert html == sweep_dir / "envelope.html" and "<table>" in html.read_text()
    assert (sweep_dir / "envelope_right_tail_floating.png").stat().st_size > 0
    assert list(sweep_dir.glob("envelope_right_tail_floating_*.png"))  # the instant x delay maps
    data = json.loads((sweep_dir / "envelope.json").read_text())
    assert data["runs"] == 32 and len(data["envelope"]) == 4
    keep, bumpless = _by(table, "0.9M/g_command", "keep"), _by(table, "0.9M/g_command", "bumpless")
    assert keep["d_star_s"] == 0.02 and not keep["lower_bound"] and keep["first_failure"] == "tracking"
    assert bumpless["d_star_s"] == 0.5 and bumpless["lower_bound"]
    roll = _by(table, "0.3M/roll", "keep")
    assert (
        roll["d_star_s"] is None and roll["first_failure"] == "limits" and roll["errors"] == 2
    )  # 0.5 s at both instants
    # the detector: 60 ms max against d* = 20 ms (keep) and >= 500 ms (bumpless); 1.7 s at the roll
    assert keep["detector_fast_enough"] == "no" and bumpless["detector_fast_enough"] == "yes"
    assert roll["detector_fast_enough"] == "no" and roll["detector_latency_max_s"] == 1.7
    assert "fast enough?" in html.read_text()


def test_fast_enough():
    assert fast_enough(0.1, False, 0.1) == "yes"
    assert fast_enough(0.1, False, 0.12) == "no"
    assert fast_enough(1.0, True, 1.7) == "unknown (beyond the swept delays)"
    assert fast_enough(None, False, 0.02) == "no"
    assert fast_enough(0.1, False, None) == "-"


def test_cli_json_prints_the_envelope(sweep_dir, capsys):
    assert main(["envelope-report", str(sweep_dir), "--json"]) == 0
    table = json.loads(capsys.readouterr().out)
    assert {(e["case"], e["policy"]) for e in table} == {
        (c, p) for c in ("0.9M/g_command", "0.3M/roll") for p in ("keep", "bumpless")
    }
    assert "detector_fast_enough" not in table[0]  # no latencies given


def _one_line_error(argv, capsys) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("afti-fcs: error: ")
    return err


def test_cli_missing_results_is_one_line(tmp_path, capsys):
    assert "results.parquet" in _one_line_error(["envelope-report", str(tmp_path)], capsys)
    assert "no such sweep directory" in _one_line_error(["envelope-report", str(tmp_path / "nowhere")], capsys)


def test_cli_broken_results_is_one_line(tmp_path, capsys):
    (tmp_path / "results.parquet").write_bytes(b"not parquet at all")
    assert "not a readable Parquet table" in _one_line_error(["envelope-report", str(tmp_path)], capsys)
    pq.write_table(pa.Table.from_pylist([{"case": "0.9M/g_command"}]), tmp_path / "results.parquet")
    assert "missing failure" in _one_line_error(["envelope-report", str(tmp_path)], capsys)


def test_cli_bad_latencies_is_one_line(sweep_dir, tmp_path, capsys):
    argv = ["envelope-report", str(sweep_dir), "--latencies"]
    assert "no such latencies file" in _one_line_error([*argv, str(tmp_path / "none.json")], capsys)
    broken = tmp_path / "broken.json"
    broken.write_text("{ not json")
    assert "not a detection-study JSON" in _one_line_error([*argv, str(broken)], capsys)
    broken.write_text(json.dumps({"method": "glr"}))
    assert "'cases' list" in _one_line_error([*argv, str(broken)], capsys)


def test_latency_rows_need_their_keys(tmp_path):
    path = tmp_path / "fdi_study.json"
    path.write_text(json.dumps({"cases": [{"flight_condition": "0.9M", "maneuver": "roll"}]}))
    with pytest.raises(ConfigError, match=r"cases\[0\] needs"):
        read_latencies(path)


def test_latencies_of_the_failure_the_envelope_is_for(tmp_path):
    # The study's per-case rows pool its failure modes; its runs say which mode each latency belongs to.
    runs = [
        {"flight_condition": "0.9M", "maneuver": "roll", "failure": "right_tail_floating", "latency_s": lat}
        for lat in (0.02, 0.04, 0.26)
    ] + [{"flight_condition": "0.9M", "maneuver": "roll", "failure": "rudder_stuck", "latency_s": 1.5}]
    pooled = {"flight_condition": "0.9M", "maneuver": "roll", "detection_latency_p50_s": 0.04,
              "detection_latency_max_s": 1.5}  # fmt: skip
    path = tmp_path / "fdi_study.json"
    path.write_text(json.dumps({"cases": [pooled], "runs": runs}))
    measured = read_latencies(path)
    assert measured.of("0.9M/roll", "right_tail_floating") == {"p50_s": 0.04, "max_s": 0.26}
    assert measured.of("0.9M/roll", "canard_floating") == {"p50_s": 0.04, "max_s": 1.5}  # not flown: pooled
