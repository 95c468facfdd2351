"""The ``afti-fcs`` command: its parser and entry point.

Each command group lives in a module of its own (:mod:`~afti_fcs.cli.cases`,
:mod:`~afti_fcs.cli.graph`, :mod:`~afti_fcs.cli.recording`, :mod:`~afti_fcs.cli.blended`)
and registers its subcommands here. User errors (unknown names, bad files, NaN,
singular designs) print one line ``afti-fcs: error: ...`` and exit with status
2, never a traceback.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys

from afti_fcs import __version__
from afti_fcs.cli import blended, cases, envelope, graph, recording, sweep
from afti_fcs.core.errors import AftiError


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``afti-fcs``."""
    parser = argparse.ArgumentParser(prog="afti-fcs", description="design, simulate, fly and record the AFTI/F-16 loop")
    parser.add_argument("--version", action="version", version=f"afti-fcs {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    for group in (cases, graph, blended, recording, sweep, envelope):
        group.add_parsers(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``afti-fcs`` console script."""
    args = build_parser().parse_args(argv)
    # SIGTERM like Ctrl-C, so the demo's finally blocks stop its node processes (each in a
    # session of its own: neither signal reaches them directly) and the recorder finishes its file.
    previous = signal.signal(signal.SIGTERM, signal.default_int_handler)
    try:
        return args.func(args)
    except BrokenPipeError:
        # The reader went away (`afti-fcs blended --json | head`): stop quietly, as command-line tools do.
        # Python would report the pipe again while flushing stdout at exit; point it at /dev/null.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except AftiError as exc:
        print(f"afti-fcs: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"afti-fcs: error: {exc.filename or ''}: {exc.strerror}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        print(f"afti-fcs: interrupted{f' ({exc})' if str(exc) else ''}", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
