"""Sweep throughput: ``afti-fcs sweep`` on Dask against flying the same scenarios one by one.

Prints figures, asserts nothing (issue 12's goals: at least 20,000 simulated
scenario-seconds per wall second on this 2-core machine; 10,000 scenarios on a
two-worker Dask cluster on loopback).

(a) About 10,000 scenarios on the default local cluster (one worker per
    core), beside the reference: ``simulate_case`` timed one by one on a sample
    of the same scenarios, scaled to the sweep's scenario-seconds. Then a
    sweep of a few thousand, where the cluster's fixed costs (each worker's
    first designs, the last chunks' imbalance) weigh three times as much.
(b) The 10,000 on ``dask scheduler`` + 2 ``dask worker`` processes started by
    this script on 127.0.0.1, on fresh workers and again on the same workers.

Wall times are the sweep's own (first chunk handed out to results.parquet
written); starting a cluster is shown apart. Run: ``.venv/bin/python
bench/bench_sweep.py [--quick]`` (about 2 min; --quick: well under one).
"""

from __future__ import annotations

import argparse
import os
import random
import tempfile
import time
from pathlib import Path

from afti_fcs.core.reconfiguration_envelope import run_metrics
from afti_fcs.core.runs import simulate_case
from afti_fcs.sweep.loopback import loopback_cluster
from afti_fcs.sweep.runner import dask_client, run_sweep
from afti_fcs.sweep.spec import ALL_CASES, SweepSpec, parse_spec

SAMPLE = 50
"""Scenarios flown one by one for the reference rate."""


def few_thousand(quick: bool) -> SweepSpec:
    cases = ALL_CASES[:7] if quick else ALL_CASES  # quick: 0.9M only
    return parse_spec(
        {
            "cases": list(cases),
            "failure_times_s": [1.0, 1.5, 2.0, 2.5],
            "detection_delays_s": [0.0, 0.05, 0.1, 0.2, 0.5],
            "policies": ["keep", "reset", "bumpless"],
            "failure_kinds": ["floating", "stuck"],
        }
    )


def ten_thousand(quick: bool) -> SweepSpec:
    cases = ALL_CASES[:7] if quick else ALL_CASES
    return parse_spec(
        {
            "cases": list(cases),
            "failure_times_s": [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0],
            "detection_delays_s": [0.0, 0.05, 0.1, 0.2, 0.5],
            "policies": ["keep", "reset", "bumpless"],
            "failure_kinds": ["floating", "stuck", "partial"],
        }
    )


def one_by_one_rate(spec: SweepSpec, n: int = SAMPLE) -> tuple[float, float, int]:
    """(scenario-s per wall s, wall s, runs) of simulate_case + run_metrics on ``n`` of ``spec``'s scenarios."""
    points = random.Random(0).sample(spec.points(), min(n, len(spec)))
    start = time.perf_counter()
    for point in points:
        scenario = point.scenario()
        run_metrics(scenario, simulate_case(scenario.case, scenario.options))
    wall = time.perf_counter() - start
    return sum(p.duration_s for p in points) / wall, wall, len(points)


def report(name: str, summary, start_s: float) -> None:
    rate = summary.scenario_seconds / summary.wall_s
    print(
        f"{name:<34} {summary.runs:>6} runs  {summary.scenario_seconds:>9,.0f} scenario-s  "
        f"{summary.wall_s:>7.1f} s wall  {rate:>8,.0f} scenario-s/s   (cluster start {start_s:.1f} s)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="0.9M only: smaller sweeps")
    args = parser.parse_args()
    print(f"{os.cpu_count()} cores; rates are simulated scenario-seconds per wall second\n")

    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as tmp:
        out = Path(tmp)
        spec = ten_thousand(args.quick)
        t0 = time.perf_counter()
        with dask_client() as (client, where):
            started = time.perf_counter() - t0
            local = run_sweep(spec, out / "local", client, scheduler=where)
        report(f"(a) sweep on {where}", local, started)

        ref_rate, ref_wall, ref_runs = one_by_one_rate(spec)
        estimate_s = local.scenario_seconds / ref_rate
        print(
            f"{'    simulate_case one by one':<34} {ref_runs:>6} runs sampled, {ref_wall:.1f} s: {ref_rate:,.0f} "
            f"scenario-s/s -> the sweep's {local.scenario_seconds:,.0f} scenario-s would take {estimate_s:,.0f} s "
            f"(x{estimate_s / local.wall_s:,.0f} the sweep's wall)"
        )
        t0 = time.perf_counter()
        with dask_client() as (client, where):
            started = time.perf_counter() - t0
            small = run_sweep(few_thousand(args.quick), out / "local_small", client, scheduler=where)
        report("    a few thousand, fresh cluster", small, started)

        spec = ten_thousand(args.quick)
        t0 = time.perf_counter()
        with loopback_cluster(2) as address:
            started = time.perf_counter() - t0
            with dask_client(address) as (client, where):
                remote = run_sweep(spec, out / "loopback", client, scheduler=where)
                # the same sweep again on the same workers: their designs and discretised loops are cached,
                # what a long-lived cluster running sweep after sweep sees
                again = run_sweep(spec, out / "loopback_again", client, scheduler=where)
        report(f"(b) sweep on {address}", remote, started)
        report("    again, workers warm", again, 0.0)


if __name__ == "__main__":
    main()
