"""Fly a sweep's chunks on Dask and gather their rows into Parquet.

Layout of a sweep's directory ``DIR``:

``DIR/sweep.yaml``
    The spec the last run flew (and its chunk size): what ``results.parquet`` holds.
``DIR/chunks/<id>.parquet``
    One chunk's rows, written as soon as the chunk is back. The id is a hash of
    the chunk's scenarios (:func:`~afti_fcs.sweep.spec.chunk_id`), so a re-run
    with the same spec skips the files it finds, and a different spec in the
    same directory can never pick up another spec's chunks: it has other ids.
``DIR/results.parquet``
    Every row of the spec, in scenario order, with a ``scenario`` column (the
    position in :meth:`~afti_fcs.sweep.spec.SweepSpec.points`) before the
    columns of :func:`~afti_fcs.core.reconfiguration_envelope.run_metrics`.

A worker gets a chunk's :class:`~afti_fcs.sweep.spec.SweepPoint` values, builds
the scenarios, flies them with :func:`~afti_fcs.core.batch_simulation.simulate_batch`
and sends back a table of rows; the client writes the files. Workers therefore
need no access to ``DIR`` (a cluster on other machines works as well as one
on this machine). A run whose state diverged is a row with its error; an
exception in a worker ends the sweep (:class:`SweepError`, naming the chunk)
with the chunks finished so far kept.
"""

from __future__ import annotations

import importlib
import logging
import os
import pickle
import sys
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import dask
import pyarrow as pa
import pyarrow.parquet as pq
import yaml
from distributed import Client, LocalCluster, as_completed
from tqdm import tqdm

from afti_fcs.core.batch_simulation import simulate_batch
from afti_fcs.core.errors import AftiError, ConfigError
from afti_fcs.core.reconfiguration_envelope import batch_metrics
from afti_fcs.sweep.spec import DEFAULT_CHUNK_SIZE, Chunk, SweepSpec, make_chunks
from afti_fcs.sweep.task import fly_packed_chunk

RESULTS_FILE = "results.parquet"
SPEC_FILE = "sweep.yaml"
CHUNKS_DIR = "chunks"
SCENARIO_COLUMN = "scenario"

WORKER_ENV = {
    # One BLAS thread per worker process: the cores are the workers, and a batch's small (14 x 30)
    # matrix products gain nothing from threads but contention. Dask's default config sets these for
    # the processes a nanny spawns; set here so a user's config cannot undo it.
    "OPENBLAS_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    # Dask also sets MALLOC_TRIM_THRESHOLD_, which turns glibc's adaptive mmap threshold off: every
    # array over 128 KiB of a batch is then mapped and unmapped afresh, page faults and all, which
    # cost about a fifth of a chunk's time here. 32 MiB is where the adaptive threshold tops out.
    "MALLOC_MMAP_THRESHOLD_": "33554432",
}
"""Environment of the worker processes of a sweep's local cluster (and of :mod:`~afti_fcs.sweep.loopback`'s)."""


WORKER_PRELOAD = "afti_fcs.sweep.runner"
"""The module a sweep's workers import as they start (``dask worker --preload``): the simulator and its metrics."""


class SweepError(AftiError):
    """A sweep could not be finished: a chunk failed on a worker, or the cluster is out of reach."""


@dataclass(frozen=True)
class SweepSummary:
    """What a sweep did.

    Attributes
    ----------
    runs : int
        Scenarios in ``results`` (the whole spec, chunks skipped on a re-run included).
    wall_s : float
        Wall time from handing out the first chunk to ``results`` written (s);
        starting a local cluster is not included.
    scheduler : str
        Where the chunks ran: ``"local (N workers)"`` or the scheduler's address.
    results : Path
        ``DIR/results.parquet``.
    chunks_run, chunks_skipped : int
        Chunks flown by this run; chunks found done in ``DIR/chunks``.
    scenario_seconds : float
        Simulated time of the whole spec (s), the sum of its runs' durations.
    """

    runs: int
    wall_s: float
    scheduler: str
    results: Path
    chunks_run: int
    chunks_skipped: int
    scenario_seconds: float

    def to_json(self) -> dict[str, object]:
        """The ``afti-fcs sweep --json`` object: runs, wall_s, scheduler, results."""
        return {"runs": self.runs, "wall_s": self.wall_s, "scheduler": self.scheduler, "results": str(self.results)}


def run_chunk(chunk: Chunk) -> pa.Table:
    """Fly one chunk as one batch: its rows (``scenario`` + the run metrics), in the chunk's order.

    Runs in a Dask worker; the chunk's points are plain values, the scenarios
    (cases, gains) are built here, from the worker's own caches.
    """
    batch = simulate_batch([point.scenario() for point in chunk.points])
    rows = [{SCENARIO_COLUMN: i, **row} for i, row in zip(chunk.scenario_indices, batch_metrics(batch))]
    return pa.Table.from_pylist(rows)


@contextmanager
def dask_client(scheduler: str | None = None, *, workers: int | None = None) -> Iterator[tuple[Client, str]]:
    """A Dask client and a name for where it runs: an existing cluster, or a local one for the duration.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler (``tcp://HOST:PORT``). None: start a
        cluster on this machine, on 127.0.0.1 only, without a dashboard.
    workers : int, optional
        Worker processes of the local cluster (one thread each); default one per core.
    """
    if scheduler is not None:
        if workers is not None:
            raise ConfigError("--workers sizes the local cluster; the cluster at --scheduler has its own workers")
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise SweepError(f"cannot connect to the Dask scheduler at {scheduler}: {_one_line(exc)}") from None
        with client:
            yield client, scheduler
        return
    n_workers = (os.cpu_count() or 1) if workers is None else workers
    if isinstance(n_workers, bool) or not isinstance(n_workers, int) or n_workers < 1:
        raise ConfigError(f"--workers must be an integer >= 1, found {workers!r}")
    spawn_env = {f"distributed.nanny.pre-spawn-environ.{k}": v for k, v in WORKER_ENV.items()}
    with dask.config.set(spawn_env):
        cluster = LocalCluster(
            n_workers=n_workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            # the scheduler serves HTTP (health, metrics) even without a dashboard: loopback, any free port
            scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
            # a failed chunk reaches the user as one SweepError line; Dask's own tracebacks of it (and its
            # shutdown chatter) on stderr would bury that line
            silence_logs=logging.CRITICAL,
            preload=[WORKER_PRELOAD],  # workers import the simulator as they start, not in their first chunk
        )
    with cluster, Client(cluster) as client:
        yield client, f"local ({n_workers} worker{'s' if n_workers != 1 else ''})"


def run_sweep(
    spec: SweepSpec,
    out_dir: Path,
    client: Client,
    *,
    scheduler: str,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    progress: bool = False,
) -> SweepSummary:
    """Fly every chunk of ``spec`` not yet in ``out_dir/chunks`` on ``client``; write ``out_dir/results.parquet``.

    Parameters
    ----------
    spec : SweepSpec
        The axes.
    out_dir : Path
        The sweep's directory (created); see the module's docstring for its files.
    client : distributed.Client
        Where the chunks run (:func:`dask_client`).
    scheduler : str
        Its name in the summary.
    chunk_size : int
        Scenarios per chunk (at most; a chunk holds one run length).
    progress : bool
        A progress bar over the chunks on stderr.

    Raises
    ------
    SweepError
        A chunk raised on its worker; the chunks done before stay in ``out_dir/chunks``.
    """
    out_dir = Path(out_dir)
    chunk_dir = out_dir / CHUNKS_DIR
    chunk_dir.mkdir(parents=True, exist_ok=True)
    chunks = make_chunks(spec.points(), chunk_size)
    results = out_dir / RESULTS_FILE
    # until this run has written its own, no results file may pass for this spec's
    results.unlink(missing_ok=True)
    _write_spec(out_dir / SPEC_FILE, spec, chunk_size)
    todo = [c for c in chunks if not _chunk_path(chunk_dir, c).exists()]
    if todo:
        # a worker that did not preload the simulator (a cluster started elsewhere) imports it now, not
        # inside its first chunk: ~1.5 s of imports that are start-up, not sweep
        client.run(importlib.import_module, WORKER_PRELOAD)
    start = time.perf_counter()
    _fly(client, todo, chunk_dir, total=len(chunks), progress=progress)
    table = pa.concat_tables(
        [pq.read_table(_chunk_path(chunk_dir, c)) for c in chunks], promote_options="permissive"
    ).sort_by(SCENARIO_COLUMN)
    if table.num_rows != len(spec):
        raise SweepError(f"{chunk_dir}: expected {len(spec)} rows in the chunks, found {table.num_rows}")
    _write_atomic(table, results)
    return SweepSummary(
        runs=table.num_rows,
        wall_s=time.perf_counter() - start,
        scheduler=scheduler,
        results=results,
        chunks_run=len(todo),
        chunks_skipped=len(chunks) - len(todo),
        scenario_seconds=spec.scenario_seconds(),
    )


def _fly(client: Client, todo: list[Chunk], chunk_dir: Path, *, total: int, progress: bool) -> None:
    """Hand ``todo`` out, write each chunk's file as it comes back."""
    # keys named by chunk (readable on a dashboard) and by run: a key reused across runs could hand back a
    # previous run's result, or its cancellation, without flying the chunk
    run_id = uuid.uuid4().hex[:8]
    # each chunk goes as one pickle, to a function the scheduler can unpickle cheaply (see sweep.task)
    futures = []
    for worker, block in _blocks_per_worker(client, todo):
        futures += client.map(
            fly_packed_chunk,
            [pickle.dumps(c) for c in block],
            key=[f"afti-sweep-{run_id}-{c.id}" for c in block],
            workers=worker,
            allow_other_workers=worker is not None,
        )
    chunk_of = {f.key: c for f, c in zip(futures, todo)}
    done = 0
    with tqdm(
        total=total, initial=total - len(todo), unit="chunk", desc="sweep", file=sys.stderr, disable=not progress
    ) as bar:
        try:
            for future in as_completed(futures):
                chunk = chunk_of[future.key]
                if future.status != "finished":
                    exc = future.exception() if future.status == "error" else None
                    why = (
                        f"{type(exc).__name__}: {_one_line(exc)}"
                        if exc is not None
                        else f"the task was {future.status}"
                    )
                    first, last = min(chunk.indices), max(chunk.indices)
                    raise SweepError(
                        f"chunk {chunk.id} ({len(chunk)} scenarios in {first}..{last}, {chunk.points[0].case} ...) "
                        f"failed on its worker: {why}; the {done} chunk(s) finished by this run "
                        f"are kept in {chunk_dir}"
                    )
                _write_atomic(future.result(), _chunk_path(chunk_dir, chunk))
                future.release()  # its table is on disk: free the worker's copy
                done += 1
                bar.update()
        finally:
            client.cancel(futures)


def _blocks_per_worker(client: Client, todo: list[Chunk]) -> list[tuple[str | None, list[Chunk]]]:
    """``todo`` in one contiguous block per worker, each block preferring its worker.

    Neighbouring chunks fly the same cases, and a worker designs each case it
    meets once: contiguous blocks halve the designs of a cold two-worker
    cluster, where handing chunks out in turn makes every worker design every
    case. The preference is loose (``allow_other_workers``): Dask still moves a
    chunk to a worker that has run out of its own.
    """
    workers = sorted(client.scheduler_info(n_workers=-1)["workers"])
    if len(workers) < 2:
        return [(None, todo)]
    bounds = [round(i * len(todo) / len(workers)) for i in range(len(workers) + 1)]
    return [(w, todo[a:b]) for w, a, b in zip(workers, bounds, bounds[1:]) if b > a]


def _chunk_path(chunk_dir: Path, chunk: Chunk) -> Path:
    return chunk_dir / f"{chunk.id}.parquet"


def _write_atomic(table: pa.Table, path: Path) -> None:
    # a sweep stopped mid-write must not leave a truncated chunk that a re-run would take as done
    partial = path.with_name(path.name + ".partial")
    pq.write_table(table, partial)
    os.replace(partial, path)


def _write_spec(path: Path, spec: SweepSpec, chunk_size: int) -> None:
    text = (
        "# The sweep whose rows are in results.parquet (afti-fcs sweep --spec reads this file).\n"
        f"# Chunk size {chunk_size}: chunks/<id>.parquet are named by a hash of their scenarios.\n"
    )
    path.write_text(text + yaml.safe_dump(spec.to_mapping(), sort_keys=False), encoding="utf-8")


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or "(no message)"
