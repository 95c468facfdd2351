"""``afti-fcs envelope-report``: the reconfiguration envelope of a sweep, as HTML, JSON and heat maps.

Registered on the ``afti-fcs`` parser by :func:`add_parsers`; a missing or
broken ``results.parquet`` or latencies file is a
:class:`~afti_fcs.core.errors.ConfigError`, which :func:`afti_fcs.cli.main.main`
prints as one line (exit 2).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from afti_fcs.core.errors import ConfigError


def cmd_envelope_report(args: argparse.Namespace) -> int:
    """Read DIR/results.parquet, write DIR/envelope.html, envelope.json and the heat maps."""
    from afti_fcs.reports.envelope_report import write_envelope_report

    out = Path(args.dir)
    if not out.is_dir():
        raise ConfigError(f"{out}: no such sweep directory (expected the --out of `afti-fcs sweep`)")
    if args.instant_maps < 0:
        raise ConfigError(f"--instant-maps must be >= 0, found {args.instant_maps}")
    latencies = Path(args.latencies) if args.latencies is not None else None
    html, table = write_envelope_report(out, latencies=latencies, instant_maps=args.instant_maps)
    if args.json:
        print(json.dumps(table, indent=1))
    else:
        print(f"wrote {html} and {out / 'envelope.json'} ({len(table)} envelope rows)")
    return 0


def add_parsers(sub: argparse._SubParsersAction) -> None:
    """Register this group's subcommands."""
    p = sub.add_parser("envelope-report", help="the reconfiguration envelope of a sweep: heat maps and d* table")
    p.add_argument("dir", metavar="DIR", help="the sweep's output directory (holds results.parquet)")
    p.add_argument("--latencies", metavar="FILE", default=None,
                   help="the detection study's fdi_study.json: its latencies drawn on the envelope")  # fmt: skip
    p.add_argument("--instant-maps", type=int, default=6, metavar="N",
                   help="failure instant x delay maps for the N cases with the shortest d* (default 6)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print the envelope table JSON (also in DIR/envelope.json)")
    p.set_defaults(func=cmd_envelope_report)
