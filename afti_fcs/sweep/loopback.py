"""A Dask cluster of separate processes on 127.0.0.1: ``dask scheduler`` and ``dask worker``, as on a real cluster.

For the tests and the benchmark that check ``afti-fcs sweep --scheduler``
against an existing cluster without one: :func:`loopback_cluster` starts the
processes the way an operator would, hands out the scheduler's address and
stops them (their whole process groups) on the way out.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path

from distributed import Client

from afti_fcs.sweep.runner import WORKER_ENV, WORKER_PRELOAD, SweepError

_DASK = Path(sys.executable).with_name("dask")


@contextmanager
def loopback_cluster(n_workers: int = 2, *, timeout_s: float = 60.0) -> Iterator[str]:
    """Start a scheduler and ``n_workers`` one-thread workers on 127.0.0.1; yield ``tcp://127.0.0.1:PORT``.

    No dashboards, and the HTTP servers every scheduler and worker runs anyway
    (health, metrics) on 127.0.0.1 too: by default they listen on every
    interface. The scheduler takes
    a free port (``--port 0``) and writes its address to a scheduler file. If
    this process dies without stopping them, the scheduler exits after 10 min
    idle and the workers follow it.

    Raises
    ------
    SweepError
        The scheduler or the workers did not come up within ``timeout_s`` (s).
    """
    with tempfile.TemporaryDirectory(prefix="afti-dask-") as tmp, ExitStack() as stack:
        tmp_dir = Path(tmp)
        scheduler_file = tmp_dir / "scheduler.json"
        env = {**os.environ, **WORKER_ENV}
        scheduler = stack.enter_context(
            _process(
                [str(_DASK), "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                 "--dashboard-address", "127.0.0.1:0",
                 "--scheduler-file", str(scheduler_file), "--idle-timeout", "600s"],
                tmp_dir / "scheduler.log",
                env,
            )
        )  # fmt: skip
        address = _wait_for_address(scheduler, scheduler_file, timeout_s, tmp_dir / "scheduler.log")
        for i in range(n_workers):
            stack.enter_context(
                _process(
                    [str(_DASK), "worker", address, "--nthreads", "1", "--nworkers", "1", "--host", "127.0.0.1",
                     "--no-dashboard", "--dashboard-address", "127.0.0.1:0", "--death-timeout", "60s",
                     "--preload", WORKER_PRELOAD,
                     "--name", f"loopback-{i}"],
                    tmp_dir / f"worker-{i}.log",
                    env,
                )
            )  # fmt: skip
        with Client(address, timeout=f"{timeout_s}s") as client:
            try:
                client.wait_for_workers(n_workers, timeout=timeout_s)
            except TimeoutError:
                logs = " | ".join(p.read_text(errors="replace")[-300:] for p in sorted(tmp_dir.glob("worker-*.log")))
                raise SweepError(
                    f"{n_workers} dask workers did not join {address} in {timeout_s:g} s: {logs}"
                ) from None
        yield address


@contextmanager
def _process(argv: list[str], log: Path, env: dict[str, str]) -> Iterator[subprocess.Popen]:
    with log.open("wb") as out:
        # a session of its own: stopping its group also stops the worker process a nanny spawned
        proc = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    try:
        yield proc
    finally:
        _stop(proc)


def _stop(proc: subprocess.Popen) -> None:
    for sig, wait_s in ((signal.SIGTERM, 15.0), (signal.SIGKILL, 5.0)):
        if proc.poll() is not None:
            break
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        try:
            proc.wait(wait_s)
        except subprocess.TimeoutExpired:
            continue
    # the group may outlive its leader for a moment (a nanny's worker); it was ours: finish it
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def _wait_for_address(proc: subprocess.Popen, scheduler_file: Path, timeout_s: float, log: Path) -> str:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise SweepError(f"dask scheduler exited ({proc.returncode}): {log.read_text(errors='replace')[-300:]}")
        try:
            return json.loads(scheduler_file.read_text())["address"]
        except (FileNotFoundError, json.JSONDecodeError, KeyError):
            time.sleep(0.1)
    raise SweepError(f"dask scheduler wrote no address to {scheduler_file} in {timeout_s:g} s")
