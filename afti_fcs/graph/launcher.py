"""Start the node graph as separate processes, wait for the run, stop it cleanly.

What ``ros2 launch`` would do on a full ROS 2 install (launch/afti_fcs.launch.py
mirrors it): each node is its own process started with ``--ros-args
--params-file``, its output goes to a log file, and stopping sends SIGINT,
then SIGTERM, then SIGKILL to whatever is still running. Fast DDS segments of
killed processes are removed afterwards (:mod:`afti_fcs.graph.dds_shm`).

Interrupts. No node outlives its launcher, whenever SIGINT or SIGTERM comes:

- :meth:`NodeGraph.start` and :meth:`NodeGraph.stop` hold both signals (a
  handler only notes them) and deliver them again once every node they
  started is stopped and the segments are cleaned, so a KeyboardInterrupt
  cannot leave half of a stop undone; between the two, the interrupt comes
  at once (the caller's ``finally`` calls stop()).
- Each node asks the kernel for SIGTERM when its launcher dies
  (``PR_SET_PDEATHSIG``), even by SIGKILL: a node then stops as on any SIGTERM.
- A node starts with SIGINT and SIGTERM blocked; :func:`afti_fcs.wire.startup.run_node`
  unblocks them once its own handler is in place, so a stop during its
  imports waits there (pending) and the node then leaves quietly, exit 0.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import yaml

from afti_fcs.core.data_files import load_yaml
from afti_fcs.core.errors import AftiError
from afti_fcs.graph.dds_shm import clean_orphaned_segments
from afti_fcs.wire import topics
from afti_fcs.wire.given_parameters import block_key, parameters_for
from afti_fcs.wire.startup import STACK_DUMP_SIGNAL
from afti_fcs.wire.stop_signals import STOP_SIGNALS


class LaunchError(AftiError):
    """A node could not be started or exited with an error."""


def node_command(executable: str) -> list[str]:
    """How to start a node: its console script next to this Python, on PATH, or ``python -m``."""
    beside = Path(sys.executable).with_name(executable)
    if beside.exists():
        return [str(beside)]
    found = shutil.which(executable)
    if found:
        return [found]
    return [sys.executable, "-m", f"afti_fcs.nodes.{executable}"]


@dataclass
class NodeSpec:
    """One node process: its console script, params file and ``-p`` overrides.

    ``name`` runs the executable under another node name (``-r __node:=name``,
    e.g. a hot-standby ``controller_standby``); its parameters are then the
    params file's block of the executable, given to the node under its own
    name (:meth:`renamed_params`). ``may_crash``: a fault trial expects the
    node to die, so its exit is not a failure. ``namespace`` (``/jet2``) runs
    the node there: every topic of a graph whose nodes share it, /clock
    included, is apart from another aircraft's on the same domain.
    """

    executable: str
    params_file: Path
    overrides: dict[str, str] = field(default_factory=dict)
    name: str = ""
    may_crash: bool = False
    namespace: str = ""

    @property
    def node_name(self) -> str:
        """The node's name (the executable's unless renamed)."""
        return self.name or self.executable

    def renamed_params(self, directory: Path) -> Path:
        """A params file holding the executable's parameters in ``params_file`` under :attr:`node_name`."""
        params = parameters_for(load_yaml(self.params_file), f"/{self.executable}", str(self.params_file))
        if not params:
            raise LaunchError(f"{self.params_file} has no {self.executable} block for {self.node_name}")
        path = Path(directory) / f"{self.node_name}.params.yaml"
        document = {block_key(self.node_name): {"ros__parameters": params}}
        path.write_text(yaml.safe_dump(document, sort_keys=False), encoding="utf-8")
        return path

    def argv(self, params_file: Path | None = None) -> list[str]:
        """The command line, as ``ros2 run afti_fcs <executable> --ros-args ...`` would have it."""
        args = [*node_command(self.executable), "--ros-args", "--params-file", str(params_file or self.params_file)]
        if self.name:
            args += ["-r", f"__node:={self.name}"]
        if self.namespace:  # the whole graph there, its sim time too (rclpy's /clock is absolute)
            args += ["-r", f"__ns:={self.namespace}", "-r", topics.NAMESPACED_CLOCK_REMAP]
        for key, value in self.overrides.items():
            args += ["-p", f"{key}:={value}"]
        return args


@dataclass
class NodeExit:
    """How a node process ended."""

    name: str
    returncode: int | None
    log: Path
    expected: bool = False  # a fault trial's crash (NodeSpec.may_crash)

    @property
    def failed(self) -> bool:
        """Non-zero exit, or killed (an interrupted node exits 0), unless a fault trial expected it."""
        return not self.expected and self.returncode not in (0, -signal.SIGINT)

    def tail(self, lines: int = 5) -> str:
        """The last lines of the node's log."""
        try:
            text = self.log.read_text(encoding="utf-8", errors="replace").splitlines()
        except OSError:
            return ""
        return "\n".join(text[-lines:])


PR_SET_PDEATHSIG = 1
"""prctl(2) option: the signal this process gets when its parent thread ends (linux/prctl.h)."""

PARENT_DEATH_SIGNAL = signal.SIGTERM
"""What a node gets when its launcher dies: a stop like any other (the node removes its DDS segments)."""


@cache
def _prctl() -> Callable[..., int] | None:
    """The prctl of libc, looked up once in the launcher (not after the fork); None off Linux."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None
    prctl.argtypes = [ctypes.c_int, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_ulong]
    prctl.restype = ctypes.c_int
    return prctl


def _child_setup() -> Callable[[], None]:
    """The ``preexec_fn`` of a node: stop signals blocked, SIGTERM on its launcher's death.

    Runs in the child between fork and exec, so it only makes system calls
    (prctl looked up beforehand, nothing imported). The blocked mask survives
    exec; the node's run_node unblocks it once its handler is installed. The
    death signal is tied to the *thread* that forks (prctl(2)): only the main
    thread, which lives as long as the launcher, may start nodes
    (:meth:`NodeGraph.start` checks).
    """
    prctl = _prctl()
    launcher = os.getpid()
    death_signal = int(PARENT_DEATH_SIGNAL)

    def setup() -> None:
        signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
        if prctl is not None:
            prctl(PR_SET_PDEATHSIG, death_signal, 0, 0, 0)
            if os.getppid() != launcher:  # the launcher died before prctl took effect
                os._exit(1)

    return setup


def _forward(signum: int, handler: object, frame: object) -> None:
    """Act on ``signum`` as ``handler`` (a value of ``signal.getsignal``) would."""
    if callable(handler):
        handler(signum, frame)
    elif handler == signal.SIG_DFL:
        signal.signal(signum, signal.SIG_DFL)
        signal.raise_signal(signum)
    # SIG_IGN: nothing


@contextmanager
def _signals_held() -> Iterator[list[int]]:
    """Note SIGINT and SIGTERM while the block runs; deliver the first one again after it.

    Yields the list of signals caught so far (the block may cut short on it).
    Afterwards the previous handlers come back and the caught signal is raised
    again, as if it came now: KeyboardInterrupt for SIGINT (and for SIGTERM
    under ``afti-fcs``), the default action for a default SIGTERM. The noting
    handler forwards to the previous one once the block is over, so a signal
    that interrupts the restoring itself is not lost either. Off the main
    thread nothing changes: Python runs handlers, and so raises
    KeyboardInterrupt, only there. A handler set outside Python
    (``signal.getsignal`` gives None) is left alone.
    """
    caught: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield caught
        return
    previous = {sig: handler for sig in STOP_SIGNALS if (handler := signal.getsignal(sig)) is not None}
    holding = [True]

    def note(signum: int, frame: object) -> None:
        if holding[0]:
            caught.append(signum)
        else:
            _forward(signum, previous[signum], frame)

    for sig in previous:
        signal.signal(sig, note)
    try:
        yield caught
    finally:
        holding[0] = False
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        if caught:
            signal.raise_signal(caught[0])


def _dump_stacks(proc: subprocess.Popen, wait_s: float = 1.0) -> None:
    """Ask a hung node for its threads' Python stacks (into its log) before it is killed."""
    proc.send_signal(STACK_DUMP_SIGNAL)
    try:
        proc.wait(wait_s)  # normally it stays hung; the dump is written meanwhile
    except subprocess.TimeoutExpired:
        pass


STOP_GRACE_S = 10.0
"""How long a node has after SIGINT before SIGTERM, and half as long again before SIGKILL (s)."""


class NodeGraph:
    """A set of node processes sharing one ROS domain on loopback.

    Parameters
    ----------
    specs : list of NodeSpec
        The nodes, started in this order.
    log_dir : Path
        Where each node's output goes (``<node name>.log``).
    env : dict, optional
        Environment; ROS_AUTOMATIC_DISCOVERY_RANGE is forced to LOCALHOST.
    """

    def __init__(self, specs: list[NodeSpec], *, log_dir: Path, env: dict[str, str] | None = None) -> None:
        self.specs = specs
        self.log_dir = Path(log_dir)
        self.env = dict(os.environ if env is None else env)
        self.env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        self.env.setdefault("PYTHONUNBUFFERED", "1")
        self.processes: dict[str, subprocess.Popen] = {}
        self._logs: dict[str, Path] = {}
        self._may_crash: set[str] = set()

    def start(self) -> None:
        """Start every node, in order.

        SIGINT or SIGTERM meanwhile (held, see :func:`_signals_held`) ends the
        start-up: the nodes started so far are stopped, then the signal takes
        its course. So does any other error (say, a missing executable), which
        is raised afterwards.

        Raises
        ------
        LaunchError
            Called from a thread other than the main thread: the kernel would
            stop the nodes when that thread ends (``PR_SET_PDEATHSIG``).
        """
        if threading.current_thread() is not threading.main_thread():
            raise LaunchError("NodeGraph.start() must run in the main thread (nodes die with the thread that forks)")
        self.log_dir.mkdir(parents=True, exist_ok=True)
        with _signals_held() as caught:
            try:
                for spec in self.specs:
                    if caught:
                        break
                    self._spawn(spec)
            except BaseException:
                self._stop_all(None, STOP_GRACE_S)
                raise
            if caught:
                self._stop_all(None, STOP_GRACE_S)

    def join(self, spec: NodeSpec) -> None:
        """Start one more node into the running graph (a standby started mid-run); stopped with the others."""
        self.specs.append(spec)
        self._spawn(spec)

    def _spawn(self, spec: NodeSpec) -> None:
        name = spec.node_name
        log = self.log_dir / f"{name}.log"
        self._logs[name] = log
        if spec.may_crash:
            self._may_crash.add(name)
        params = spec.renamed_params(self.log_dir) if spec.name else None
        with open(log, "w", encoding="utf-8") as out:
            # A session of its own: Ctrl-C in a terminal (and its hang-up) reaches the launcher
            # only, which stops the nodes in its order (the recorder last, so it hears everything).
            self.processes[name] = subprocess.Popen(
                spec.argv(params),
                stdout=out,
                stderr=subprocess.STDOUT,
                env=self.env,
                start_new_session=True,
                # No import, no lock in it: another thread of the launcher cannot deadlock the child.
                preexec_fn=_child_setup(),
            )

    def wait(self, name: str, timeout_s: float) -> int | None:
        """Wait for node ``name`` to exit; None if it is still running after ``timeout_s``.

        Returns early (None) if any other node exits with an error first.
        """
        deadline = time.monotonic() + timeout_s
        proc = self.processes[name]
        while time.monotonic() < deadline:
            rc = proc.poll()
            if rc is not None:
                return rc
            if any(e.failed for e in self.exited() if e.name != name):
                return None
            time.sleep(0.05)
        return None

    def exited(self) -> list[NodeExit]:
        """The nodes that have exited so far."""
        return [self._exit_of(name, proc) for name, proc in self.processes.items() if proc.poll() is not None]

    def _exit_of(self, name: str, proc: subprocess.Popen) -> NodeExit:
        return NodeExit(name, proc.returncode, self._logs[name], expected=name in self._may_crash)

    def stop(self, *, order: list[str] | None = None, grace_s: float = STOP_GRACE_S) -> list[NodeExit]:
        """Stop the nodes still running (in ``order``, then the rest in reverse start order); return every exit.

        Each node gets SIGINT, SIGTERM after ``grace_s``, SIGKILL ``grace_s / 2``
        later; then the segments of killed nodes are removed. SIGINT or SIGTERM
        meanwhile is held until all that is done, then delivered (so under
        ``afti-fcs`` this raises KeyboardInterrupt instead of returning).
        """
        with _signals_held():
            self._stop_all(order, grace_s)
        return [self._exit_of(name, proc) for name, proc in self.processes.items()]

    def _stop_all(self, order: list[str] | None, grace_s: float) -> None:
        named = [name for name in order or [] if name in self.processes]
        names = named + [name for name in reversed(self.processes) if name not in named]
        for name in names:
            proc = self.processes[name]
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
                try:
                    proc.wait(grace_s)
                except subprocess.TimeoutExpired:
                    proc.terminate()
                    try:
                        proc.wait(grace_s / 2)
                    except subprocess.TimeoutExpired:
                        _dump_stacks(proc)
                        proc.kill()
                        proc.wait()
        clean_orphaned_segments()

    def __enter__(self) -> NodeGraph:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
