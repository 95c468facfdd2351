"""The plant's start-up gate without processes: what is missing, when to go, when to give up.

The missing phrases are the ones the plant logs and the process tests match
(e.g. "controller_node's inputs matched (/afti/ready)"), so they are written
out here rather than built from the gate's own names.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from afti_fcs.nodes.plant_node import GATE_NAMES
from afti_fcs.wire.start_gate import GateNames, GraphView, StartGate

NAMES = GateNames(
    measurement="/afti/measurement",
    command="/afti/actuator_command",
    tick="/afti/lockstep/tick",
    ready="/afti/ready",
    failure_status="/afti/failure_status",
    controller="controller_node",
    tick_nodes=("command_node", "failure_injector_node", "stick_node"),
)
DEFAULT_WAIT = ("controller_node", "command_node", "failure_injector_node")  # the plant's wait_for_nodes default
TIMEOUT_S = 60.0


class FakeClock:
    def __init__(self) -> None:
        self.now_s = 50.0

    def __call__(self) -> float:
        return self.now_s


def _gate(wait=DEFAULT_WAIT, *, lockstep=True, status=True, clock=None) -> StartGate:
    return StartGate(
        wait,
        lockstep=lockstep,
        awaits_failure_status=status,
        timeout_s=TIMEOUT_S,
        names=NAMES,
        monotonic=clock or FakeClock(),
    )


def _all_up(**changes) -> GraphView:
    """The default lockstep graph with everything up: controller (1 measurement reader), two tick readers."""
    view = dict(
        nodes=frozenset({"plant_node", *DEFAULT_WAIT}),
        ready_nodes=frozenset({"controller_node"}),
        measurement_subscribers=1,
        command_publishers=1,
        tick_subscribers=2,
        failure_status_publishers=1,
    )
    view.update(changes)
    return GraphView(**view)


def test_everything_up_is_go():
    decision = _gate().check(_all_up())
    assert decision.go and decision.missing == () and not decision.timed_out


@pytest.mark.parametrize(
    ("change", "missing"),
    [
        ({"nodes": frozenset({"plant_node", "controller_node", "command_node"})}, ["failure_injector_node"]),
        ({"measurement_subscribers": 0}, ["/afti/measurement subscribers"]),
        ({"command_publishers": 0}, ["/afti/actuator_command publisher"]),
        ({"ready_nodes": frozenset()}, ["controller_node's inputs matched (/afti/ready)"]),
        ({"tick_subscribers": 1}, ["/afti/lockstep/tick subscribers"]),
        ({"failure_status_publishers": 0}, ["/afti/failure_status publisher"]),
    ],
    ids=["node", "measurement", "command", "ready", "tick", "failure_status"],
)
def test_each_missing_piece_is_named(change, missing):
    decision = _gate().check(_all_up(**change))
    assert not decision.go
    assert list(decision.missing) == missing


def test_nothing_up_lists_everything_in_order():
    view = GraphView(nodes=frozenset({"plant_node"}))
    assert _gate().missing(view) == [
        "controller_node",
        "command_node",
        "failure_injector_node",
        "/afti/measurement subscribers",
        "/afti/actuator_command publisher",
        "controller_node's inputs matched (/afti/ready)",
        "/afti/lockstep/tick subscribers",
        "/afti/failure_status publisher",
    ]


def test_every_awaited_node_but_the_tick_driven_reads_the_measurement():
    """Controller, recorder and a test probe read the measurement; command and injector nodes read the tick."""
    wait = ("controller_node", "command_node", "failure_injector_node", "recorder_node", "test_collector")
    gate = _gate(wait)
    nodes = frozenset({"plant_node", *wait})
    assert gate.missing(_all_up(nodes=nodes, measurement_subscribers=2)) == ["/afti/measurement subscribers"]
    assert gate.missing(_all_up(nodes=nodes, measurement_subscribers=3)) == []


def test_without_the_controller_neither_its_command_nor_its_readiness_is_awaited():
    """The silent-controller process test: the plant waits only for a probe reading the measurement."""
    gate = _gate(("test_probe",), status=False)
    view = GraphView(nodes=frozenset({"plant_node", "test_probe"}), measurement_subscribers=1)
    assert gate.check(view).go


def test_real_time_awaits_neither_tick_nor_failure_status():
    gate = _gate(lockstep=False, status=False)
    assert gate.check(_all_up(tick_subscribers=0, failure_status_publishers=0)).go


def test_lockstep_without_injector_does_not_await_the_status():
    gate = _gate(("controller_node", "command_node"), status=False)
    view = _all_up(
        nodes=frozenset({"plant_node", "controller_node", "command_node"}),
        tick_subscribers=1,
        failure_status_publishers=0,
    )
    assert gate.check(view).go


def test_start_up_times_out_only_after_startup_timeout_s():
    clock = FakeClock()
    gate = _gate(clock=clock)
    view = _all_up(ready_nodes=frozenset())
    clock.now_s += TIMEOUT_S  # exactly the timeout: still waiting
    decision = gate.check(view)
    assert not decision.go and not decision.timed_out
    clock.now_s += 0.01
    decision = gate.check(view)
    assert decision.timed_out
    assert decision.missing == ("controller_node's inputs matched (/afti/ready)",)


def test_a_complete_graph_is_go_even_after_the_timeout():
    clock = FakeClock()
    gate = _gate(clock=clock)
    clock.now_s += 10 * TIMEOUT_S
    decision = gate.check(_all_up())
    assert decision.go and not decision.timed_out


ANNOUNCING = [
    # A recorder that matched the controller's command 0.7 s late heard it as history: round trip p99 648 ms.
    pytest.param("recorder_node", replace(NAMES, recorder="recorder_node"), True,
                 "recorder_node's topics matched (/afti/ready)", id="recorder"),
    # fdi_node reads the measurement, the command and (surface_sensors) the surface readings: a real-time
    # run that started while it was still discovering them would fly its first samples past the detector.
    pytest.param("fdi_node", replace(NAMES, announcing=("fdi_node",)), False,
                 "fdi_node's inputs matched (/afti/ready)", id="detector"),
    # The standby must hear the primary's commands from t = 0: a 3 s lockstep run takes 0.23 s of wall
    # time, and one that started before (CI, stop 29) ended with the standby deaf to all 150 of them.
    # The plant's own names, not the test's.
    pytest.param("controller_standby", GATE_NAMES, True,
                 "controller_standby's inputs matched (/afti/ready)", id="hot_standby"),
]  # fmt: skip


@pytest.mark.parametrize(("node", "names", "lockstep", "phrase"), ANNOUNCING)
def test_an_awaited_node_that_announces_its_readiness_must_have_said_so(node, names, lockstep, phrase):
    wait = (*DEFAULT_WAIT, node)
    gate = StartGate(wait, lockstep=lockstep, awaits_failure_status=lockstep, timeout_s=TIMEOUT_S, names=names,
                     monotonic=FakeClock())  # fmt: skip
    up = dict(nodes=frozenset({"plant_node", *wait}), measurement_subscribers=2)
    assert gate.missing(_all_up(**up)) == [phrase]
    assert gate.check(_all_up(**up, ready_nodes=frozenset({"controller_node", node}))).go
    # not awaited: not needed
    assert StartGate(DEFAULT_WAIT, lockstep=lockstep, awaits_failure_status=lockstep, timeout_s=TIMEOUT_S,
                     names=names, monotonic=FakeClock()).check(_all_up()).go  # fmt: skip


def test_a_lockstep_run_paced_by_an_awaited_recorder_waits_for_its_progress_publisher():
    """Its word at t = 0 (latched) is then heard: a recorder starved from the start still paces the run."""
    names = replace(NAMES, recorder="recorder_node", progress="/afti/recorder/progress")
    wait = (*DEFAULT_WAIT, "recorder_node")
    up = dict(nodes=frozenset({"plant_node", *wait}), measurement_subscribers=2,
              ready_nodes=frozenset({"controller_node", "recorder_node"}))  # fmt: skip

    def gate(*, paced: bool, lockstep: bool = True, wait_for=wait) -> StartGate:
        return StartGate(wait_for, lockstep=lockstep, awaits_failure_status=lockstep, paced=paced,
                         timeout_s=TIMEOUT_S, names=names, monotonic=FakeClock())  # fmt: skip

    assert gate(paced=True).missing(_all_up(**up)) == ["/afti/recorder/progress publisher"]
    assert gate(paced=True).check(_all_up(**up, progress_publishers=1)).go
    assert gate(paced=False).check(_all_up(**up)).go  # lockstep_recorder_lead_samples 0
    assert gate(paced=True, lockstep=False).check(_all_up(**up, failure_status_publishers=0)).go  # real time
    assert gate(paced=True, wait_for=DEFAULT_WAIT).check(_all_up()).go  # no recorder awaited
