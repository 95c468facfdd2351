"""The recording subcommands of ``afti-fcs``: ``play``, ``compare``, ``plot``, ``recover``.

:func:`add_parsers` registers them on the ``afti-fcs`` subparsers; errors are
:class:`~afti_fcs.core.errors.AftiError` so :func:`afti_fcs.cli.main.main` prints one
line and exits 2. ``plot`` and ``compare`` read finished and unfinished MCAP
recordings (saying when a file was not finished, and when a run is incomplete:
samples recorded of expected) and the CSV of ``afti-fcs simulate --csv`` or an
MCAP written by :func:`afti_fcs.recording.batch.write_batch_mcap` (the batch
reference). ``recover IN OUT`` writes a finished, indexed copy of everything
readable in an unfinished file (:func:`afti_fcs.recording.repair.recover`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from afti_fcs.cli.arguments import add_namespace_argument, number

_positive = number(above=0.0)
_non_negative = number(minimum=0.0)


def _load(path: str, label: str | None):
    from afti_fcs.recording.runs import load_run

    run = load_run(path, label=label)
    if not run.finished:
        print(f"afti-fcs: warning: {run.source} was not finished ({run.note}); using what was read", file=sys.stderr)
    if not run.complete:
        print(f"afti-fcs: warning: {run.source}: {run.completeness()}", file=sys.stderr)
    return run


def _with_completeness(text: str, runs) -> str:
    """The report, with a section naming each incomplete run (samples recorded of expected)."""
    incomplete = [r for r in runs if not r.complete]
    if not incomplete:
        return text
    lines = [f"- {r.label}: {r.completeness()}" for r in incomplete]
    return text.rstrip("\n") + "\n\n## Incomplete runs\n\n" + "\n".join(lines) + "\n"


def cmd_plot(args: argparse.Namespace) -> int:
    """Report and figures of one run."""
    from afti_fcs.reports import comparison

    run = _load(args.run, args.label)
    out = Path(args.out)
    text = _with_completeness(comparison.report([run]), [run])
    print(text, end="")
    paths = comparison.write_figures([run], out, run.source.stem)
    (out / f"{run.source.stem}_report.md").write_text(text, encoding="utf-8")
    print(f"figures: {', '.join(str(p) for p in paths)}")
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    """Report and figures of two runs overlaid."""
    from afti_fcs.reports import comparison

    labels = args.labels or [None, None]
    a, b = _load(args.a, labels[0]), _load(args.b, labels[1])
    if a.label == b.label:
        a.label, b.label = f"A {a.label}", f"B {b.label}"
    out = Path(args.out)
    text = _with_completeness(comparison.report([a, b]), [a, b])
    print(text, end="")
    stem = f"{a.source.stem}_vs_{b.source.stem}"
    paths = comparison.write_figures([a, b], out, stem)
    (out / f"{stem}_report.md").write_text(text, encoding="utf-8")
    print(f"figures: {', '.join(str(p) for p in paths)}")
    return 0


def cmd_play(args: argparse.Namespace) -> int:
    """Republish a recording."""
    from afti_fcs.recording.playback import play

    play(
        args.run,
        rate=args.rate,
        topic_names=args.topics,
        wait_for_subscribers=args.wait_for_subscribers,
        wait_timeout_s=args.wait_timeout,
        into_live_graph=args.into_live_graph,
        start_offset_s=args.start_offset,
        loop=args.loop,
        namespace=args.namespace,
    )
    return 0


def cmd_recover(args: argparse.Namespace) -> int:
    """A finished, indexed copy of what is readable in an unfinished recording."""
    from afti_fcs.recording.repair import recover

    print(recover(args.input, args.output).describe())
    return 0


def add_parsers(sub) -> None:
    """Register ``play``, ``compare``, ``plot`` and ``recover`` on the ``afti-fcs`` subparsers."""
    p = sub.add_parser("play", help="republish a recorded MCAP with its original timing")
    p.add_argument("run", help="MCAP recording")
    p.add_argument("--rate", type=_positive, default=1.0,
                   help="speed factor (default 1: the pace it was recorded at, wall time; a lockstep run was "
                        "recorded as fast as it flew)")  # fmt: skip
    p.add_argument("--start-offset", type=_non_negative, default=0.0, metavar="S",
                   help="start S seconds into the recording (default 0)")  # fmt: skip
    p.add_argument("--loop", action="store_true", help="play again from the start until interrupted")
    p.add_argument(
        "--topics",
        nargs="+",
        help="only these topics (default: all recorded but what the recorder refused, /afti/refused/...)",
    )
    p.add_argument("--wait-for-subscribers", type=int, default=0, metavar="N",
                   help="wait until every topic has N subscribers before starting (default 0)")  # fmt: skip
    p.add_argument("--wait-timeout", type=_positive, default=10.0, help="seconds to wait for subscribers/acks")
    add_namespace_argument(p, "play into the graph in this namespace")
    p.add_argument("--into-live-graph", action="store_true",
                   help="publish the loop's inputs even where a live loop's node subscribes to them")  # fmt: skip
    p.set_defaults(func=cmd_play)

    p = sub.add_parser("compare", help="compare two runs (MCAP recordings or batch CSV): table and figures")
    p.add_argument("a", help="run A (.mcap, or .csv from 'afti-fcs simulate --csv')")
    p.add_argument("b", help="run B")
    p.add_argument("--labels", nargs=2, metavar=("A", "B"), help="legend labels (default: file names)")
    p.add_argument("--out", default="out/compare", help="directory for the PNG figures and report")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("plot", help="report and figures of one run (MCAP recording or batch CSV)")
    p.add_argument("run", help=".mcap recording, or .csv from 'afti-fcs simulate --csv'")
    p.add_argument("--label", help="legend label (default: file name)")
    p.add_argument("--out", default="out/plot", help="directory for the PNG figures and report")
    p.set_defaults(func=cmd_plot)

    p = sub.add_parser(
        "recover",
        help="write a finished, indexed MCAP of everything readable in an unfinished one (recorder killed, disk full)",
    )
    p.add_argument("input", metavar="IN", help="MCAP recording, finished or not")
    p.add_argument("output", metavar="OUT", help="MCAP file to write (not IN)")
    p.set_defaults(func=cmd_recover)
