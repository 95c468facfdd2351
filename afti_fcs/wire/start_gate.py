"""The plant's start-up gate: t = 0 only once every awaited node and endpoint is up.

Before the plant publishes sample 0 (lockstep) or starts its clock (real
time), the nodes named in ``wait_for_nodes`` must exist, their endpoints must
have matched the plant's, and the controller (and the detector, when awaited)
must have said on /afti/ready that each of its own inputs has a publisher (Fast DDS can match two processes
seconds apart, and a message sent before that is late or lost); so must the
recorder, of the topics it was told to await (a command it heard 0.7 s late,
as transient-local history, gave a real-time round trip p99 of 648 ms). The node takes
a :class:`GraphView` of what the ROS graph shows and asks :class:`StartGate`
what is still missing. Plain Python, no ROS: tests build the views by hand,
and the names come in from the caller (:mod:`afti_fcs.wire.topics` defines them).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class GateNames:
    """The graph's names the gate needs (the node takes them from :mod:`afti_fcs.wire.topics`).

    Attributes
    ----------
    measurement, command, tick, ready, failure_status : str
        Topic names of the measurement, the actuator command, the lockstep
        tick, the readiness announcements and the per-sample failure status:
        missing endpoints are reported under them.
    controller : str
        The node whose commands the plant applies and whose readiness it awaits.
    tick_nodes : tuple of str
        Nodes driven by the lockstep tick rather than by the measurement.
    recorder : str
        The recorder, whose readiness the plant awaits when it waits for it ('' : none).
    announcing : tuple of str
        Other nodes that say on /afti/ready that their inputs are matched (the detector, a hot standby),
        awaited when the plant waits for them.
    progress : str
        The recorder's progress topic, whose publisher a lockstep run paced by the recorder awaits ('': none).
    """

    measurement: str
    command: str
    tick: str
    ready: str
    failure_status: str
    controller: str
    tick_nodes: tuple[str, ...]
    recorder: str = ""
    announcing: tuple[str, ...] = ()
    progress: str = ""


@dataclass(frozen=True)
class GraphView:
    """What the ROS graph shows the plant at one instant.

    Attributes
    ----------
    nodes : frozenset of str
        Names of the nodes present.
    ready_nodes : frozenset of str
        Nodes that announced on /afti/ready that their inputs are matched.
    measurement_subscribers : int
        Subscriptions matched to the plant's measurement publisher.
    command_publishers : int
        Publishers matched to the plant's actuator-command subscription.
    tick_subscribers : int
        Subscriptions matched to the plant's lockstep tick publisher.
    failure_status_publishers : int
        Publishers matched to the plant's failure-status subscription (0 without one).
    progress_publishers : int
        Publishers matched to the plant's subscription to the recorder's progress (0 without one).
    """

    nodes: frozenset[str]
    ready_nodes: frozenset[str] = frozenset()
    measurement_subscribers: int = 0
    command_publishers: int = 0
    tick_subscribers: int = 0
    failure_status_publishers: int = 0
    progress_publishers: int = 0


@dataclass(frozen=True)
class StartDecision:
    """The gate's answer: go, wait, or give up.

    Attributes
    ----------
    missing : tuple of str
        What is not up yet, one phrase each (empty: go).
    timed_out : bool
        Something is missing and the start-up timeout has passed.
    """

    missing: tuple[str, ...]
    timed_out: bool = False

    @property
    def go(self) -> bool:
        """Everything is up: the run may start."""
        return not self.missing


class StartGate:
    """Decides when the plant's run may start (see module docstring).

    Every awaited node but the tick-driven ones (``names.tick_nodes``) listens
    to the measurement, so the measurement needs that many subscribers; in
    lockstep the tick needs one per awaited tick-driven node. Awaiting the
    controller also means awaiting a command publisher and its readiness.

    Parameters
    ----------
    wait_for_nodes : iterable of str
        The nodes that must be up before t = 0 (the plant's ``wait_for_nodes``).
    lockstep : bool
        Lockstep mode: the tick subscribers (and the failure status) count too.
    awaits_failure_status : bool
        The plant subscribes to the failure injector's per-sample status and
        needs its publisher (lockstep with the injector).
    paced : bool
        The recorder paces the run (lockstep, ``lockstep_recorder_lead_samples`` > 0): an awaited
        recorder's progress publisher must be matched, so its word at t = 0 is heard.
    timeout_s : float
        Wall time (s) from the gate's creation after which a start still
        missing something is given up (the plant's ``startup_timeout_s``).
    names : GateNames
        Topic and node names (what to count, what to report missing).
    monotonic : callable () -> float, optional
        The wall clock (s); ``time.monotonic`` unless a test controls time.
    """

    def __init__(
        self,
        wait_for_nodes: Iterable[str],
        *,
        lockstep: bool,
        awaits_failure_status: bool,
        paced: bool = False,
        timeout_s: float,
        names: GateNames,
        monotonic: Callable[[], float] = time.monotonic,
    ) -> None:
        self.wait_for_nodes = tuple(wait_for_nodes)
        self.lockstep = lockstep
        self.awaits_failure_status = awaits_failure_status
        self.paced = paced
        self.timeout_s = float(timeout_s)
        self.names = names
        self._monotonic = monotonic
        self.began_s = monotonic()

    @property
    def measurement_listeners(self) -> int:
        """How many measurement subscribers the awaited nodes make."""
        return sum(n not in self.names.tick_nodes for n in self.wait_for_nodes)

    @property
    def tick_listeners(self) -> int:
        """How many tick subscribers the awaited nodes make (lockstep)."""
        return sum(n in self.names.tick_nodes for n in self.wait_for_nodes)

    def missing(self, view: GraphView) -> list[str]:
        """What is not up yet among the nodes and endpoints the run needs, in a fixed order."""
        names = self.names
        missing = [n for n in self.wait_for_nodes if n not in view.nodes]
        if view.measurement_subscribers < self.measurement_listeners:
            missing.append(f"{names.measurement} subscribers")
        if names.controller in self.wait_for_nodes:
            if view.command_publishers < 1:
                missing.append(f"{names.command} publisher")
            if names.controller not in view.ready_nodes:
                missing.append(f"{names.controller}'s inputs matched ({names.ready})")
        if names.recorder and names.recorder in self.wait_for_nodes and names.recorder not in view.ready_nodes:
            missing.append(f"{names.recorder}'s topics matched ({names.ready})")
        for node in names.announcing:
            if node in self.wait_for_nodes and node not in view.ready_nodes:
                missing.append(f"{node}'s inputs matched ({names.ready})")
        if self.lockstep:
            if view.tick_subscribers < self.tick_listeners:
                missing.append(f"{names.tick} subscribers")
            if self.awaits_failure_status and view.failure_status_publishers < 1:
                missing.append(f"{names.failure_status} publisher")
            if self.paced and names.recorder in self.wait_for_nodes and view.progress_publishers < 1:
                missing.append(f"{names.progress} publisher")
        return missing

    def check(self, view: GraphView) -> StartDecision:
        """Go when nothing is missing; time out once ``timeout_s`` has passed with something missing."""
        missing = tuple(self.missing(view))
        timed_out = bool(missing) and self._monotonic() - self.began_s > self.timeout_s
        return StartDecision(missing, timed_out)
