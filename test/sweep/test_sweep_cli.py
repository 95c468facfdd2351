"""``afti-fcs sweep``: flags and spec files, the --json object, one-line errors (an in-process Dask client)."""

from __future__ import annotations

import json
from contextlib import contextmanager
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from afti_fcs.cli import sweep as sweep_cli
from afti_fcs.cli.main import main

REPO = Path(__file__).resolve().parents[2]
QUICK = REPO / "config" / "sweeps" / "quick.yaml"


@pytest.fixture
def inprocess(monkeypatch, inprocess_client):
    """``afti-fcs sweep`` on the in-process client instead of a local cluster of processes."""

    @contextmanager
    def fake_client(scheduler=None, *, workers=None):
        yield inprocess_client, "in-process"

    monkeypatch.setattr(sweep_cli, "dask_client", fake_client)


def _error_line(capsys) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def test_json_object(tmp_path, capsys, inprocess):
    out = tmp_path / "s"
    args = ["sweep", "--out", str(out), "--cases", "0.9M/g_command", "--failure-times", "1,2", "--json"]
    assert main(args) == 0
    summary = json.loads(capsys.readouterr().out)
    assert list(summary) == ["runs", "wall_s", "scheduler", "results"]
    assert summary["runs"] == 2 and summary["scheduler"] == "in-process" and summary["wall_s"] > 0
    assert summary["results"] == str(out / "results.parquet")
    assert pq.read_table(summary["results"]).column("failure_time_s").to_pylist() == [1.0, 2.0]


def test_flags_override_the_spec_file(tmp_path, capsys, inprocess):
    args = ["sweep", "--spec", str(QUICK), "--out", str(tmp_path), "--policies", "reset", "--cases", "0.3M/roll"]
    assert main([*args, "--json"]) == 0
    rows = pq.read_table(tmp_path / "results.parquet").to_pylist()
    assert len(rows) == 4  # quick.yaml: 2 failure times x 2 detection delays, now one case and one policy
    assert {(r["case"], r["policy"]) for r in rows} == {("0.3M/roll", "reset")}


def test_a_flag_can_make_a_spec_file_valid(tmp_path, capsys, inprocess):
    spec = tmp_path / "seeds.yaml"
    spec.write_text("cases: ['0.9M/g_command']\nfailure_times_s: [1.0]\nseeds: [0, 1]\n")
    assert main(["sweep", "--spec", str(spec), "--out", str(tmp_path / "out"), "--turbulence", "light", "--json"]) == 0
    rows = pq.read_table(tmp_path / "out" / "results.parquet").to_pylist()
    assert [(r["seed"], r["turbulence"]) for r in rows] == [(0, "light"), (1, "light")]


def test_text_summary(tmp_path, capsys, inprocess):
    assert main(["sweep", "--out", str(tmp_path), "--cases", "0.9M/g_command", "--failure-times", "1"]) == 0
    assert "1 runs (1 chunks flown, 0 already done)" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--cases", "0.9M/g_command", "--failure-times", "1", "--policies", "keep,hold"],
         "afti-fcs: error: --policies: unknown value 'hold'; expected one of keep, reset, bumpless"),
        (["--cases", "0.9M/g_command", "--failure-times", "1", "--seeds", "0,1"],
         "afti-fcs: error: --seeds: 2 seeds with still air and perfect sensors"),
        (["--cases", "0.9M/g_command"], "afti-fcs: error: sweep spec: missing key 'failure_times_s'"),
        (["--cases", "0.9M/g_command", "--failure-times", "1", "--chunk-size", "0"],
         "afti-fcs: error: chunk size must be an integer >= 1, found 0"),
    ],
    ids=["bad-policy", "seeds-without-disturbances", "no-failure-times", "chunk-size"],
)  # fmt: skip
def test_user_errors_are_one_line(tmp_path, capsys, inprocess, args, message):
    assert main(["sweep", "--out", str(tmp_path), *args]) == 2
    assert _error_line(capsys).startswith(message)


def test_a_list_that_is_not_numbers(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:  # argparse's own error: its usage, then the one line
        main(["sweep", "--out", str(tmp_path), "--cases", "0.9M/g_command", "--failure-times", "1,x"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert err.strip().splitlines()[-1] == (
        "afti-fcs sweep: error: argument --failure-times: expected comma-separated numbers, found 'x'"
    )


def test_unknown_key_in_a_spec_file(tmp_path, capsys, inprocess):
    spec = tmp_path / "typo.yaml"
    spec.write_text("cases: all\nfailure_times_s: [1.0]\npolicy: [keep]\n")
    assert main(["sweep", "--spec", str(spec), "--out", str(tmp_path / "out")]) == 2
    assert _error_line(capsys).startswith(f"afti-fcs: error: {spec}: 'policy': unknown sweep key")


def test_workers_with_a_scheduler_is_refused(tmp_path, capsys):
    args = ["sweep", "--out", str(tmp_path), "--cases", "0.9M/g_command", "--failure-times", "1"]
    assert main([*args, "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"]) == 2
    assert "--workers sizes the local cluster" in _error_line(capsys)
