"""``afti-fcs sweep``: thousands of failure-reconfiguration scenarios on Dask, rows in Parquet.

The axes come from ``--spec FILE`` (YAML, :mod:`afti_fcs.sweep.spec`) and/or
flags, a flag overriding the file's key. By default the chunks run on a local
Dask cluster (one worker process per core, on 127.0.0.1); ``--scheduler
tcp://HOST:PORT`` sends them to a running one. A re-run with the same
``--out`` skips the chunks already done (:mod:`afti_fcs.sweep.runner`).
"""

from __future__ import annotations

import argparse
import json
import math
from functools import partial
from pathlib import Path
from typing import Any

from afti_fcs.core.controller import IntegratorPolicy
from afti_fcs.core.data_files import load_yaml
from afti_fcs.core.failures import FailureKind
from afti_fcs.core.turbulence import Severity
from afti_fcs.sweep.runner import dask_client, run_sweep
from afti_fcs.sweep.spec import DEFAULT_CHUNK_SIZE, parse_spec

# flag -> spec key, for the flags that override a spec file's key
_FLAG_KEYS = {
    "--cases": "cases",
    "--failure-times": "failure_times_s",
    "--detection-delays": "detection_delays_s",
    "--policies": "policies",
    "--failure-kinds": "failure_kinds",
    "--failed-surface": "failed_surface",
    "--seeds": "seeds",
    "--turbulence": "turbulence",
    "--sensor-noise": "sensor_noise",
    "--computation-delays": "computation_delays_s",
    "--limits": "limits",
    "--duration": "duration_s",
}


def _words(text: str) -> list[str]:
    return [w.strip() for w in text.split(",") if w.strip()] or [text]


def _floats(text: str) -> list[float]:
    out = []
    for word in _words(text):
        try:
            value = float(word)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected comma-separated numbers, found '{word}'") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"expected finite numbers, found '{word}'")
        out.append(value)
    return out


def _ints(text: str) -> list[int]:
    try:
        return [int(word) for word in _words(text)]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, found '{text}'") from None


def _cases(text: str) -> str | list[str]:
    return "all" if text.strip() == "all" else _words(text)


def _name_or_none(text: str) -> str | None:
    return None if text.strip().lower() in ("none", "null") else text.strip()


def _duration(text: str) -> float | None:
    return None if text.strip() == "default" else _floats(text)[0]


def add_parsers(sub: argparse._SubParsersAction) -> None:
    """Register ``sweep``."""
    p = sub.add_parser(
        "sweep",
        help="fly a sweep of failure scenarios on Dask; results in DIR/results.parquet",
        description="Fly every combination of the axes (healthy thesis cases that lose a surface mid-run) with the "
        "batch simulator, in chunks on a Dask cluster. Lists are comma-separated; a flag overrides its key of --spec.",
    )
    p.add_argument("--spec", type=Path, metavar="FILE", help="a sweep spec (YAML; e.g. config/sweeps/quick.yaml)")
    p.add_argument(
        "--out",
        type=Path,
        required=True,
        metavar="DIR",
        help="the sweep's directory: chunks/, sweep.yaml, results.parquet; a re-run skips the chunks done",
    )
    axes = p.add_argument_group("axes (the spec key in brackets)")
    policies = ", ".join(p.value for p in IntegratorPolicy)
    kinds = ", ".join(k.value for k in FailureKind)
    severities = ", ".join(s.value for s in Severity)
    # SUPPRESS: a flag not given leaves no attribute, so "--turbulence none" (None) can override a spec's key
    axis = partial(axes.add_argument, default=argparse.SUPPRESS)
    axis("--cases", type=_cases, help="'all' (the 28 healthy cases) or e.g. 0.9M/g_command,0.3M/roll [cases]")
    axis(
        "--failure-times", type=_floats, metavar="S,...", help="when the surface fails, s of run time [failure_times_s]"
    )
    axis(
        "--detection-delays",
        type=_floats,
        metavar="S,...",
        help="failure to gain swap, s (default 0) [detection_delays_s]",
    )
    axis(
        "--policies", type=_words, metavar="P,...", help=f"integrator at the swap: {policies} (default keep) [policies]"
    )
    axis("--failure-kinds", type=_words, metavar="K,...", help=f"{kinds} (default floating) [failure_kinds]")
    axis("--failed-surface", metavar="SURFACE", help="the surface that fails (default right_tail) [failed_surface]")
    axis(
        "--seeds",
        type=_ints,
        metavar="N,...",
        help="disturbance seeds (default 0; more than one needs --turbulence or --sensor-noise) [seeds]",
    )
    axis(
        "--turbulence",
        type=_name_or_none,
        metavar="SEVERITY",
        help=f"Dryden turbulence: {severities} or none (default) [turbulence]",
    )
    axis(
        "--sensor-noise",
        type=_name_or_none,
        metavar="PROFILE",
        help="a sensor-noise profile of config/disturbances.yaml or none (default) [sensor_noise]",
    )
    axis(
        "--computation-delays",
        type=_floats,
        metavar="S,...",
        help="sample to surface command, s (default 0) [computation_delays_s]",
    )
    axis(
        "--limits",
        action=argparse.BooleanOptionalAction,
        help="Table 3-1 position and rate limits (default off) [limits]",
    )
    axis(
        "--duration",
        type=_duration,
        metavar="S",
        help="run length, s, or 'default': each case's own (the default) [duration_s]",
    )
    run = p.add_argument_group("where and how")
    run.add_argument(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="a running Dask scheduler (default: a local cluster on 127.0.0.1)",
    )
    run.add_argument(
        "--workers", type=int, metavar="N", help="worker processes of the local cluster (default: one per core)"
    )
    run.add_argument("--chunk-size", type=int, default=DEFAULT_CHUNK_SIZE, metavar="N",
                     help=f"scenarios per chunk, one vectorised batch each (default {DEFAULT_CHUNK_SIZE})")  # fmt: skip
    run.add_argument(
        "--json", action="store_true", help='print {"runs", "wall_s", "scheduler", "results"} (no progress bar)'
    )
    p.set_defaults(func=cmd_sweep)


def _spec_data(args: argparse.Namespace) -> tuple[dict[str, Any], dict[str, str]]:
    """The spec file's keys with the flags given laid over them, and how to name each key in an error."""
    data: dict[str, Any] = {}
    labels: dict[str, str] = {}
    if args.spec is not None:
        # the file's raw keys, checked once with the flags laid over them (a flag may fix a key)
        data = load_yaml(args.spec)
        labels = {key: f"{args.spec}: '{key}'" for key in data}
    for flag, key in _FLAG_KEYS.items():
        dest = flag[2:].replace("-", "_")
        if hasattr(args, dest):
            data[key] = getattr(args, dest)
            labels[key] = flag
    return data, labels


def cmd_sweep(args: argparse.Namespace) -> int:
    """Fly the sweep, print a summary (or the ``--json`` object)."""
    data, labels = _spec_data(args)
    spec = parse_spec(data, labels=labels)
    with dask_client(args.scheduler, workers=args.workers) as (client, where):
        summary = run_sweep(spec, args.out, client, scheduler=where, chunk_size=args.chunk_size, progress=not args.json)
    if args.json:
        print(json.dumps(summary.to_json()))
    else:
        rate = summary.scenario_seconds / summary.wall_s if summary.wall_s > 0 else float("inf")
        print(
            f"{summary.runs} runs ({summary.chunks_run} chunks flown, {summary.chunks_skipped} already done) "
            f"in {summary.wall_s:.1f} s on {summary.scheduler}: {rate:,.0f} scenario-s per wall s; {summary.results}"
        )
    return 0
