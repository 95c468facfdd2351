"""Start, spin and stop an afti_fcs node the same way for every console script.

``run_node`` follows ros2/demos' Jazzy ``main()``: init, spin until Ctrl-C or
SIGTERM, destroy, try_shutdown. Start-up errors (bad params, unknown case,
security requested) print one line naming the problem and exit with status 2;
nothing is left half-running.

SIGINT and SIGTERM only set a flag (afti_fcs/wire/stop_signals.py) that the spin
loop checks between ``spin_once`` calls; the loop then leaves and the context
is shut down here. rclpy's own handlers shut the context down from another
thread, which races with the executor building its next wait set ("failed to
initialize wait set: the given context is not valid", ros2/ros2cli#854,
ros-visualization/rqt#357): seen here as a node exiting 1 with a traceback
after a clean run. The Jazzy EventsExecutor needs the same loop anyway: its
spin() ignores both signals.

A stop during start-up exits quietly with status 0. The launcher
(afti_fcs/graph/launcher.py) starts each node with SIGINT and SIGTERM blocked,
since Python's default handler would raise KeyboardInterrupt somewhere in the
second of imports before ``run_node`` (a traceback in the node's log); the
signal stays pending until the flag's handler is in place and unblocks it,
and the node then leaves before it initialises ROS.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from afti_fcs.core.errors import AftiError
from afti_fcs.wire.collector import freeze_start_up
from afti_fcs.wire.dds_profile import use_afti_profile
from afti_fcs.wire.given_parameters import checked_arguments
from afti_fcs.wire.parameters import NodeParameters, help_text
from afti_fcs.wire.stop_signals import STOP_SIGNALS, stop_on_signals

STACK_DUMP_SIGNAL = signal.SIGUSR1
"""On this signal a node writes every thread's Python stack to its log (the launcher sends it before a kill)."""

EXECUTORS = ("single_threaded", "events")
"""Values of every node's ``executor`` parameter."""


class SecurityUnavailableError(AftiError):
    """ROS 2 security was requested but this middleware cannot provide it."""


def check_security(environ: dict[str, str] | None = None) -> None:
    """Refuse to start when ``ROS_SECURITY_ENABLE=true``.

    The PyPI wheels' Fast DDS is built without the DDS-Security plugins, so a
    node would run unsecured whatever the keystore says; better not to run.
    """
    env = os.environ if environ is None else environ
    if env.get("ROS_SECURITY_ENABLE", "").strip().lower() == "true":
        raise SecurityUnavailableError(
            "ROS_SECURITY_ENABLE=true, but this Fast DDS (PyPI ros-jazzy wheels) has no DDS-Security plugins; "
            "refusing to run unsecured (unset ROS_SECURITY_ENABLE or use a ROS 2 install built with security)"
        )


def make_executor(name: str):
    """The executor named by a node's ``executor`` parameter."""
    if name == "events":
        from rclpy.experimental import EventsExecutor

        return EventsExecutor()
    return SingleThreadedExecutor()


@contextmanager
def executor_choice(node_name: str, default: str = EXECUTORS[0]) -> Iterator[str]:
    """Yield the ``executor`` parameter the command line gives ``node_name`` (before the node exists); else ``default``.

    The Jazzy EventsExecutor only serves timers of nodes created after it, so
    the executor must be chosen first: a throw-away node of that name reads
    the overrides. ``default`` is the node's spec default, so a node started
    without the parameter runs the executor it then reports.

    Create the real node inside the ``with``. rmw_fastrtps deletes a context's
    DDS participant with its last node, so a probe destroyed first took the
    participant down in the middle of the graph's discovery and the real node
    built a new one; twice that deletion hung for good (controller_node stuck
    in the probe's ``destroy_node``, one of them in CI). A hidden anchor node
    keeps the participant until the real node exists. The probe itself goes
    first: the graph drops a node by name, so a probe leaving beside the real
    node could take the real node's writers with it.
    """
    # Not the command line's arguments: a ``__node:=`` remap would give the anchor the real node's name.
    anchor = Node(
        f"_afti_startup_{os.getpid()}",
        use_global_arguments=False,
        enable_rosout=False,
        start_parameter_services=False,
    )
    try:
        probe = Node(node_name, start_parameter_services=False, enable_rosout=False)
        try:
            value = probe._parameter_overrides.get("executor")  # noqa: SLF001 -- read, not declared
        finally:
            probe.destroy_node()
        name = value.value if value is not None and value.value is not None else default
        yield name if name in EXECUTORS else default  # the node's own declaration reports a bad value
    finally:
        anchor.destroy_node()


SPIN_POLL_S = 0.1
"""Longest wait of one spin_once: how soon a node notices SIGINT/SIGTERM (s)."""


def _spin(executor, context, stop: threading.Event) -> None:
    """Serve callbacks until a signal sets ``stop`` or the node shuts the context down."""
    while context.ok() and not stop.is_set():
        executor.spin_once(timeout_sec=SPIN_POLL_S)


def run_node(
    factory: Callable[[], Node],
    spec: NodeParameters,
    args: list[str] | None = None,
    *,
    graph: Iterable[NodeParameters],
) -> int:
    """Create the node from ``factory`` and spin it; return the exit status.

    ``spec`` is the node's parameter spec (its ``node`` is the node's name and
    console script); ``graph`` every node's, for the params-file blocks that
    serve several nodes (afti_fcs/wire/given_parameters.py). Its params files
    and ``-p`` overrides are checked before ROS starts: a typo, a wrong type or
    a broken file is one line and status 2.
    """
    program = spec.node
    given = sys.argv if args is None else args
    try:
        check_security()
        checked = checked_arguments(given, spec, graph)
    except AftiError as exc:
        print(f"{program}: error: {exc}", file=sys.stderr)
        return 2
    for warning in checked.warnings:
        print(f"{program}: warning: {warning}", file=sys.stderr)
    default_executor = spec["executor"].default if "executor" in spec else EXECUTORS[0]
    with stop_on_signals() as stop:
        try:
            # A stop that came during the imports, held by the launcher, arrives now (and sets the flag).
            signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)
            if stop.is_set():
                return 0
            use_afti_profile()  # shared-memory ports that open without a 333 ms stall (dds_profile.py)
            try:
                rclpy.init(args=checked.args, signal_handler_options=SignalHandlerOptions.NO)
            except Exception as exc:  # noqa: BLE001 -- rcl's argument errors (RCLError, UnknownROSArgsError)
                print(f"{program}: error: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}",
                      file=sys.stderr)  # fmt: skip
                return 2
        finally:
            checked.remove_copies()  # rcl has read them (or will not)
        node = None
        status = 0
        try:
            with executor_choice(program, default_executor) as executor_name:
                executor = make_executor(executor_name)
                node = factory()
            executor.add_node(node)
            freeze_start_up()  # a full collection of the start-up objects held the loop 50-60 ms (collector.py)
            _spin(executor, node.context, stop)
        except ExternalShutdownException:
            pass
        except AftiError as exc:
            print(f"{program}: error: {exc}", file=sys.stderr)
            status = 2
        finally:
            if node is not None:
                status = max(status, getattr(node, "exit_status", 0))
                node.destroy_node()
            rclpy.try_shutdown()
    return status


def console_script(factory: Callable[[], Node], graph: Iterable[NodeParameters]) -> Callable[[list[str] | None], int]:
    """The ``main(args)`` of a node's console script: :func:`run_node` of ``factory``, named as the node.

    ``factory`` is a node class with a ``PARAMETERS`` spec, whose ``node`` is the
    node name and the console script's name; ``graph`` every node's spec.
    """
    spec = factory.PARAMETERS  # type: ignore[attr-defined]
    program = spec.node
    graph = tuple(graph)

    def main(args: list[str] | None = None) -> int:
        given = sys.argv[1:] if args is None else args
        own = given[: given.index("--ros-args")] if "--ros-args" in given else given
        if "--help" in own or "-h" in own:  # before ROS starts: works without a domain or a params file
            print(help_text(spec))
            return 0
        return run_node(factory, spec, args, graph=graph)

    main.__doc__ = f"Console script ``{program}``."
    return main
