"""``afti-fcs demo``, ``params``, ``topics``, ``live``, ``echo``: the graph's demos, params files and a look at it.

Registered on the ``afti-fcs`` parser by :func:`add_parsers`.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from afti_fcs.cli.arguments import add_namespace_argument, number
from afti_fcs.core.errors import ConfigError

_seconds = number(above=0.0, maximum=3600.0, noun="a number of seconds")
_count = number(integer=True, minimum=0)
_port = number(integer=True, minimum=0, maximum=65535, noun="a port number")


def cmd_demo(args: argparse.Namespace) -> int:
    """Fly the failure-reconfiguration demo through the node graph."""
    if args.surface_sensors and not args.detect:
        raise ConfigError("--surface-sensors goes with --detect (the detector reads them)")
    from afti_fcs.graph.demo import run_crash_demo, run_demo, run_detect_demo, run_stick_demo

    if args.controller_crash:
        return run_crash_demo(Path(args.out), realtime=args.realtime)
    if args.stick:
        return run_stick_demo(Path(args.out))
    if args.detect:
        return run_detect_demo(Path(args.out), realtime=args.realtime, surface_sensors=args.surface_sensors)
    return run_demo(Path(args.out), realtime=args.realtime)


def cmd_params(args: argparse.Namespace) -> int:
    """Regenerate the params files of the 56 cases and the demos (and the README's parameter tables)."""
    from afti_fcs.graph.live_view import write_layout
    from afti_fcs.graph.params_files import readme_with_tables, write_all

    paths = write_all(Path(args.out))
    print(f"wrote {len(paths)} params files under {args.out}")
    print(f"wrote the Foxglove layout {write_layout(Path(args.out).parent)}")
    if args.readme:
        readme = Path(args.readme)
        readme.write_text(readme_with_tables(readme.read_text(encoding="utf-8")), encoding="utf-8")
        print(f"wrote the parameter tables of {readme}")
    return 0


def cmd_topics(args: argparse.Namespace) -> int:
    """The running graph's topics: type, rate, readers, publishing nodes (``ros2 topic list -v`` and ``hz``)."""
    from afti_fcs.graph.introspection import format_topics, list_topics

    rows = list_topics(window_s=args.window, namespace=args.namespace)
    if args.json:
        print(json.dumps([r.as_dict() for r in rows], indent=2))
    else:
        print(format_topics(rows), end="")
    return 0


def cmd_live(args: argparse.Namespace) -> int:
    """Serve the running graph's topics to Foxglove over its WebSocket protocol."""
    from afti_fcs.graph.live_view import DEFAULT_TOPICS, serve

    relayed = serve(
        port=args.port, names=args.topics or DEFAULT_TOPICS, duration_s=args.duration, namespace=args.namespace
    )
    print(f"relayed {sum(relayed.values())} messages on {len(relayed)} topics")
    return 0


def cmd_echo(args: argparse.Namespace) -> int:
    """Print a topic's messages as YAML (``ros2 topic echo``)."""
    from afti_fcs.graph.introspection import echo

    echo(args.topic, sys.stdout, count=args.count, timeout_s=args.timeout)
    return 0


def add_parsers(sub: argparse._SubParsersAction) -> None:
    """Register ``demo``, ``params``, ``topics``, ``live`` and ``echo`` on the ``afti-fcs`` subparsers."""
    p = sub.add_parser("demo", help="failure-reconfiguration demo: the node graph, recorded to MCAP, compared")
    p.add_argument("--out", default="out/demo", help="output directory")
    p.add_argument("--realtime", action="store_true", help="wall clock instead of lockstep")
    scenario = p.add_mutually_exclusive_group()  # one demo at a time: a second flag would be dropped
    scenario.add_argument("--stick", action="store_true",
                          help="Race's blended stick (stick_node), healthy and failed tail")  # fmt: skip
    scenario.add_argument(
        "--detect",
        action="store_true",
        help="the headline failure found by fdi_node in turbulence and sensor noise, the controller "
        "reconfiguring on its word, beside the oracle-injected run",
    )
    scenario.add_argument("--controller-crash", action="store_true",
                          help="a hot-standby controller beside the primary, which is killed 1 s after the "
                               "failure; compared with the uninterrupted run")  # fmt: skip
    p.add_argument(
        "--surface-sensors",
        action="store_true",
        help="with --detect: the aircraft has surface position sensors and the detector reads them",
    )
    p.set_defaults(func=cmd_demo)

    p = sub.add_parser("params", help="regenerate the ROS 2 params files from the node specs and case tables")
    p.add_argument("--out", default="config/params", help="output directory")
    p.add_argument("--readme", metavar="FILE", help="also regenerate the parameter tables of this README")
    p.set_defaults(func=cmd_params)

    p = sub.add_parser(
        "topics", help="the running graph's topics: type, rate, readers, publishers (no ros2 CLI needed)"
    )
    p.add_argument("--window", type=_seconds, default=1.0, help="seconds to count messages over (default 1)")
    p.add_argument("--json", action="store_true", help="print JSON rows instead of the table")
    add_namespace_argument(p, "only the topics of the graph in this namespace, all at /")
    p.set_defaults(func=cmd_topics)

    p = sub.add_parser("live", help="serve the running graph to Foxglove (WebSocket on 127.0.0.1; layout in config)")
    p.add_argument("--port", type=_port, default=8765, help="WebSocket port (default 8765, Foxglove's; 0: a free one)")
    p.add_argument("--topics", nargs="+", help="only these topics (default: every afti topic and /clock)")
    p.add_argument("--duration", type=_seconds, help="stop after this many seconds (default: at Ctrl-C)")
    add_namespace_argument(p, "serve the graph in this namespace, under its own topic names")
    p.set_defaults(func=cmd_live)

    p = sub.add_parser("echo", help="print a topic's messages as YAML (no ros2 CLI needed)")
    p.add_argument("topic", help="topic name, e.g. /afti/measurement")
    p.add_argument("--count", type=_count, default=0, help="stop after this many messages (default 0: until Ctrl-C)")
    p.add_argument("--timeout", type=_seconds, default=5.0, help="seconds to wait for a publisher (default 5)")
    p.set_defaults(func=cmd_echo)
