"""Sweeps on an in-process Dask client: rows as the one-by-one runs give them, Parquet files, resuming, errors."""

from __future__ import annotations

import subprocess
import sys

import pyarrow.parquet as pq
import pytest
import yaml
from support.sweeps import assert_rows_equal

from afti_fcs.core.errors import SimulationError
from afti_fcs.core.reconfiguration_envelope import run_metrics
from afti_fcs.core.runs import simulate_case
from afti_fcs.sweep import runner
from afti_fcs.sweep.runner import SweepError, run_sweep
from afti_fcs.sweep.spec import make_chunks, parse_spec

SMALL = {
    "cases": ["0.9M/g_command", "0.3M/roll"],
    "failure_times_s": [1.0],
    "detection_delays_s": [0.0, 0.1],
    "policies": ["keep", "bumpless"],
}


def _rows(path):
    return pq.read_table(path).to_pylist()


def _sweep(spec, out, client, chunk_size=3):
    return run_sweep(spec, out, client, scheduler="in-process", chunk_size=chunk_size)


def test_rows_equal_simulate_case_one_by_one(tmp_path, inprocess_client):
    # disturbances and a stuck surface on top of the small sweep: the batch's other paths. No computation
    # delay: with the thesis' gains it destabilises these loops, and an unstable loop grows the last-digit
    # differences of two summation orders past any tolerance
    spec = parse_spec(
        {
            **SMALL,
            "cases": ["0.6M/sideforce"],
            "failure_kinds": ["stuck"],
            "seeds": [4, 5],
            "turbulence": "light",
            "sensor_noise": "default",
        }
    )
    summary = _sweep(spec, tmp_path, inprocess_client)
    rows = _rows(summary.results)
    assert summary.runs == len(rows) == len(spec) == 8
    assert [r["scenario"] for r in rows] == list(range(8))
    for point, row in zip(spec.points(), rows):
        scenario = point.scenario()
        expected = run_metrics(scenario, simulate_case(scenario.case, scenario.options))
        assert_rows_equal(
            {k: v for k, v in row.items() if k != "scenario"}, expected, where=f"scenario {row['scenario']}"
        )


def test_files_and_summary(tmp_path, inprocess_client):
    spec = parse_spec(SMALL)
    summary = _sweep(spec, tmp_path / "out", inprocess_client)
    chunks = make_chunks(spec.points(), 3)
    assert sorted(p.name for p in (tmp_path / "out" / "chunks").iterdir()) == sorted(f"{c.id}.parquet" for c in chunks)
    assert summary.results == tmp_path / "out" / "results.parquet"
    assert (summary.runs, summary.chunks_run, summary.chunks_skipped) == (8, len(chunks), 0)
    assert summary.to_json() == {
        "runs": 8,
        "wall_s": summary.wall_s,
        "scheduler": "in-process",
        "results": str(tmp_path / "out" / "results.parquet"),
    }
    assert parse_spec(yaml.safe_load((tmp_path / "out" / "sweep.yaml").read_text())) == spec
    rows = _rows(summary.results)
    assert [(r["case"], r["detection_delay_s"], r["policy"]) for r in rows[:3]] == [
        ("0.9M/g_command", 0.0, "keep"),
        ("0.9M/g_command", 0.0, "bumpless"),
        ("0.9M/g_command", 0.1, "keep"),
    ]


def test_rerun_flies_only_the_missing_chunk(tmp_path, inprocess_client):
    spec = parse_spec(SMALL)
    first = _sweep(spec, tmp_path, inprocess_client)
    before = _rows(first.results)
    files = sorted((tmp_path / "chunks").iterdir())
    stamps = {p: p.stat().st_mtime_ns for p in files}
    files[1].unlink()
    again = _sweep(spec, tmp_path, inprocess_client)
    assert (again.chunks_run, again.chunks_skipped) == (1, len(files) - 1)
    assert files[1].exists()
    assert all(p.stat().st_mtime_ns == stamps[p] for p in files if p != files[1])
    assert _rows(again.results) == before
    # nothing missing: nothing flown
    assert _sweep(spec, tmp_path, inprocess_client).chunks_run == 0


def test_another_spec_in_the_same_directory_does_not_mix(tmp_path, inprocess_client):
    _sweep(parse_spec(SMALL), tmp_path, inprocess_client)
    other = parse_spec({**SMALL, "policies": ["reset"]})
    summary = _sweep(other, tmp_path, inprocess_client)
    rows = _rows(summary.results)
    assert len(rows) == len(other) == 4
    assert {r["policy"] for r in rows} == {"reset"}
    assert parse_spec(yaml.safe_load((tmp_path / "sweep.yaml").read_text())) == other


def test_a_diverged_run_is_a_row(tmp_path, inprocess_client):
    # 0.06 s from sample to surfaces destabilises the thesis' 0.9M loop: the state overflows at about 39 s
    spec = parse_spec(
        {"cases": ["0.9M/g_command"], "failure_times_s": [1.0], "computation_delays_s": [0.0, 0.06], "duration_s": 60.0}
    )
    rows = _rows(_sweep(spec, tmp_path, inprocess_client).results)
    assert rows[0]["error"] is None
    assert "left the finite range" in rows[1]["error"]


def test_a_worker_exception_ends_the_sweep_naming_the_chunk(tmp_path, inprocess_client, monkeypatch):
    spec = parse_spec(SMALL)
    chunks = make_chunks(spec.points(), 3)
    bad = chunks[1]
    flown = runner.run_chunk

    def fly_or_fail(chunk):
        if chunk.id == bad.id:
            raise SimulationError("boom\non two lines")
        return flown(chunk)

    monkeypatch.setattr(runner, "run_chunk", fly_or_fail)
    with pytest.raises(SweepError) as info:
        _sweep(spec, tmp_path, inprocess_client)
    message = str(info.value)
    assert f"chunk {bad.id} ({len(bad)} scenarios in {min(bad.indices)}..{max(bad.indices)}" in message
    assert "SimulationError: boom on two lines" in message and "\n" not in message
    assert not (tmp_path / "results.parquet").exists()
    # the chunks finished before are on disk (the rest were cancelled); the re-run flies the others only
    kept = {p.stem for p in (tmp_path / "chunks").iterdir()}
    assert chunks[0].id in kept and bad.id not in kept
    monkeypatch.setattr(runner, "run_chunk", flown)
    assert _sweep(spec, tmp_path, inprocess_client).chunks_run == len(chunks) - len(kept)


def test_the_task_module_imports_nothing_a_scheduler_would_have_to_load():
    # a Dask scheduler unpickles the graph, so it imports the module of the function each task names: that
    # module must not pull in the simulator (numpy, scipy, pyarrow), which cost a fresh cluster 1 s per sweep
    code = "import sys, afti_fcs.sweep.task; print(sorted({'numpy', 'scipy', 'pyarrow'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_each_worker_gets_one_contiguous_block_of_chunks():
    # neighbouring chunks fly the same cases, and a worker designs each case it meets once
    chunks = make_chunks(parse_spec(SMALL).points(), 1)

    class TwoWorkers:
        def scheduler_info(self, n_workers):
            return {"workers": {"tcp://127.0.0.1:2": {}, "tcp://127.0.0.1:1": {}}}

    blocks = runner._blocks_per_worker(TwoWorkers(), chunks)
    assert [w for w, _ in blocks] == ["tcp://127.0.0.1:1", "tcp://127.0.0.1:2"]
    assert [c for _, block in blocks for c in block] == chunks
    assert [len(block) for _, block in blocks] == [4, 4]
