"""Start, spin and stop an afti_fcs node the same way for every console script.

``run_node`` follows ros2/demos' Jazzy ``main()``: init, spin until Ctrl-C or
SIGTERM (rclpy turns both into a shutdown), destroy, try_shutdown. Start-up
errors (bad params, unknown case, security requested) print one line naming
the problem and exit with status 2; nothing is left half-running.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import uninstall_signal_handlers

from afti_fcs.core.errors import AftiError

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


def executor_parameter(node_name: str) -> str:
    """The ``executor`` parameter the command line gives ``node_name`` (before the node exists).

    The Jazzy EventsExecutor only serves timers of nodes created after it, so
    the executor must be chosen first: a throw-away node reads the overrides.
    """
    probe = Node(node_name, automatically_declare_parameters_from_overrides=True, start_parameter_services=False)
    try:
        value = probe.get_parameter_or("executor", None)
        name = value.value if value is not None and value.value is not None else EXECUTORS[0]
    finally:
        probe.destroy_node()
    return name if name in EXECUTORS else EXECUTORS[0]  # the node's own declaration reports a bad value


def _spin(executor, context) -> None:
    if isinstance(executor, SingleThreadedExecutor):
        executor.spin()
        return
    # The Jazzy EventsExecutor's spin() ignores SIGINT/SIGTERM, and rclpy's handler raising
    # KeyboardInterrupt inside one of its C++ callbacks aborts the process. So: our own
    # handlers set a flag, and spin_once in a loop checks it every 0.1 s.
    stop = threading.Event()
    uninstall_signal_handlers()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    while context.ok() and not stop.is_set():
        executor.spin_once(timeout_sec=0.1)


def run_node(factory: Callable[[], Node], program: str, args: list[str] | None = None) -> int:
    """Create the node from ``factory`` and spin it; return the exit status.

    ``program`` is the node's name (and console script).
    """
    try:
        check_security()
    except AftiError as exc:
        print(f"{program}: error: {exc}", file=sys.stderr)
        return 2
    rclpy.init(args=args)
    node = None
    status = 0
    try:
        executor = make_executor(executor_parameter(program))
        node = factory()
        executor.add_node(node)
        _spin(executor, node.context)
    except (KeyboardInterrupt, ExternalShutdownException):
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
