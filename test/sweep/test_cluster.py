"""``afti-fcs sweep`` on real Dask processes: the default local cluster, and ``dask scheduler`` + 2 ``dask worker``.

Both on 127.0.0.1; their results.parquet must equal each other and the
in-process run's (issue 12: "results identical (within 1e-9) whether run
locally, on the Dask cluster, or one by one").
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import psutil
import pyarrow.parquet as pq
import pytest
from distributed import Client
from support.sweeps import assert_rows_equal

from afti_fcs.sweep.loopback import loopback_cluster
from afti_fcs.sweep.runner import dask_client, run_sweep
from afti_fcs.sweep.spec import load_spec

pytestmark = pytest.mark.cluster

REPO = Path(__file__).resolve().parents[2]
QUICK = REPO / "config" / "sweeps" / "quick.yaml"
AFTI_FCS = Path(sys.executable).with_name("afti-fcs")


def _sweep_cli(out: Path, *extra: str) -> dict[str, object]:
    args = [str(AFTI_FCS), "sweep", "--spec", str(QUICK), "--out", str(out), "--chunk-size", "5", "--json", *extra]
    done = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def _assert_tables_equal(a: Path, b: Path) -> None:
    rows_a, rows_b = pq.read_table(a).to_pylist(), pq.read_table(b).to_pylist()
    assert len(rows_a) == len(rows_b)
    for ra, rb in zip(rows_a, rows_b):
        assert_rows_equal(ra, rb, where=f"scenario {ra['scenario']}")


def test_local_and_loopback_clusters_give_the_in_process_rows(tmp_path, inprocess_client):
    reference = run_sweep(load_spec(QUICK), tmp_path / "inproc", inprocess_client, scheduler="in-process").results

    local = _sweep_cli(tmp_path / "local")
    assert local["scheduler"] == f"local ({os.cpu_count()} workers)"
    assert local["runs"] == 24
    _assert_tables_equal(Path(local["results"]), reference)

    with loopback_cluster(2) as address:
        assert address.startswith("tcp://127.0.0.1:")
        with Client(address) as client:
            pids = list(client.run(os.getpid).values())
            blas = set(client.run(lambda: os.environ.get("OPENBLAS_NUM_THREADS")).values())
        remote = _sweep_cli(tmp_path / "remote", "--scheduler", address)
    assert len(pids) == 2 and blas == {"1"}
    assert remote["scheduler"] == address and remote["runs"] == 24
    _assert_tables_equal(Path(remote["results"]), reference)
    # the workers are gone with the cluster
    assert not [p for p in pids if psutil.pid_exists(p) and psutil.Process(p).status() != psutil.STATUS_ZOMBIE]


def test_local_cluster_workers_run_one_blas_thread():
    with dask_client(workers=2) as (client, where):
        assert where == "local (2 workers)"
        info = client.scheduler_info()["workers"]
        assert all(w["host"] == "127.0.0.1" and w["nthreads"] == 1 for w in info.values())
        assert set(client.run(lambda: os.environ.get("OPENBLAS_NUM_THREADS")).values()) == {"1"}
