"""Who may command the aircraft: the loop flies its own commands while a rogue process shouts its own.

Lockstep, 0.9M, 9 g, right tail floating at 2 s, swap 0.1 s later (Table 5-1 -> 5-2 gains). A rogue node
on the domain answers every measurement with an actuator command of its own (both tails +25 deg, the
Table 3-1 limit, stamped like the sample), latches a fake ``left_tail_floating`` failure at t = 0, sends
a left-tail-failed status for every sample, and says on /afti/ready that the controller is ready (which
would start the run before the controller's inputs are matched). Before sender identification the rogue won every sample
(alpha 2.7e4 deg) and the fake failure retuned the controller. Now each consumer refuses it: the
aircraft's state equals the batch run to 1e-9, and each refused (consumer, topic) is reported once.
"""

from __future__ import annotations

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticStatus
from sensor_msgs.msg import JointState
from support.loops import relative_error
from support.process import COLLECTOR, CONTROL_NODES, PARAMS, Probe, fly

from afti_fcs.core.cases import load_case
from afti_fcs.core.runs import default_duration_s, simulate_case
from afti_fcs.core.simulation import SimulationOptions
from afti_fcs.core.units import SURFACE_NAMES, states_from_si
from afti_fcs.recording.reader import open_recording
from afti_fcs.recording.runs import load_run
from afti_fcs.wire import topics
from afti_fcs.wire.messages import joint_state, stamp_ns
from afti_fcs.wire.records import FailureEvent, FailureStatus, Ready

pytestmark = pytest.mark.graph

T_NS = 20_000_000
ROGUE = "rogue_node"
FAKE = "left_tail_floating"
TAILS_UP = np.array([np.deg2rad(25.0), np.deg2rad(25.0), 0, 0, 0, 0, 0])  # rad: both tails at their limit


def _start_rogue(domain: int) -> Probe:
    rogue = Probe(domain, ROGUE)
    command_pub = rogue.publisher(topics.ACTUATOR_COMMAND)
    status_pub = rogue.publisher(topics.FAILURE_STATUS)
    rogue.publisher(topics.FAILURE).publish(FailureEvent(FAKE, 0.0, "scheduled").to_msg(0))
    rogue.publisher(topics.READY).publish(Ready("controller_node", (topics.MEASUREMENT.name,)).to_msg(0))

    def answer(msg: JointState) -> None:
        stamp = stamp_ns(msg.header.stamp)
        command_pub.publish(joint_state(stamp, SURFACE_NAMES, TAILS_UP))
        status_pub.publish(FailureStatus(FAKE, FailureEvent(FAKE, 0.0, "scheduled")).to_msg(stamp))

    rogue.node.create_subscription(JointState, topics.MEASUREMENT.name, answer, topics.MEASUREMENT.qos)
    return rogue


def test_the_loop_refuses_a_rogue_publisher_and_reports_it_once(domain, tmp_path):
    rogue = _start_rogue(domain)
    try:
        # The plant waits for the rogue too (its measurement reader matched): a 15 s lockstep run takes under
        # a second of wall time, less than discovery may take on a busy machine.
        waits = f"[controller_node, command_node, failure_injector_node, recorder_node, {COLLECTOR}, {ROGUE}]"
        overrides = {
            "plant_node": {"limits": "false", "wait_for_nodes": waits},
            "recorder_node": {"output_path": str(tmp_path / "rogue.mcap")},
            "controller_node": {"detection_delay_s": "0.1"},
            "failure_injector_node": {"failure_time_s": "2.0"},
        }
        run = fly(PARAMS / "cases" / "0.9M_g_command_healthy.yaml", domain, tmp_path, overrides=overrides,
                  nodes=(*CONTROL_NODES, topics.RECORDER_NODE))  # fmt: skip
    finally:
        rogue.close()
    run.assert_clean()

    case = load_case("0.9M", "g_command", "healthy")
    options = SimulationOptions(duration_s=default_duration_s(case.command), failure_time_s=2.0,
                                detection_delay_s=0.1)  # fmt: skip
    batch = simulate_case(case, options)
    stamps, x_si = run.collector.vectors(topics.STATE)
    np.testing.assert_array_equal(stamps, np.arange(len(batch.t_s)) * T_NS)
    assert relative_error(np.array([states_from_si(v) for v in x_si]), batch.x) < 1e-9

    intruders = [e for e in run.collector.events() if e.kind == "intruder"]
    reported = sorted((e.node, e.detail("topic")) for e in intruders)
    assert reported == sorted([
        ("plant_node", topics.ACTUATOR_COMMAND.name),
        ("plant_node", topics.FAILURE.name),
        ("plant_node", topics.FAILURE_STATUS.name),
        ("plant_node", topics.READY.name),
        ("controller_node", topics.FAILURE.name),
        ("controller_node", topics.FAILURE_STATUS.name),
    ])  # fmt: skip
    assert all(e.detail("intruder") == f"/{ROGUE}" and len(e.detail("gid")) == 32 for e in intruders)
    assert all(e.level == DiagnosticStatus.ERROR for e in intruders)
    statuses = [m.status[0] for m in run.collector.got(topics.DIAGNOSTICS)]
    named = [s for s in statuses if any(kv.key == "intruder" for kv in s.values)]
    assert all(s.level == DiagnosticStatus.ERROR and s.message.startswith(f"refused /{ROGUE}") for s in named)
    # Once per intruder (/diagnostics is volatile: one sent before the collector matched is not heard, so at
    # most once); every later status counts them.
    said = [(s.name, next(kv.value for kv in s.values if kv.key == "topic")) for s in named]
    assert len(said) == len(set(said))
    assert run.collector.statuses("plant_node")[-1]["intruders_refused"] == "4"
    assert run.collector.statuses("controller_node")[-1]["intruders_refused"] == "2"
    # The failure the loop flew is the real one, reconfigured for 0.1 s after it.
    failures = {e.detail("failure_type") for e in run.collector.events() if e.kind in ("failure", "failure_applied")}
    assert failures == {"right_tail_floating"}
    # The recording holds what the loop flew: the controller's commands under /afti/actuator_command (the
    # batch run's, sample by sample), the real failure; the rogue's tails-up commands and fake failure apart.
    recording = open_recording(tmp_path / "rogue.mcap")
    ros = load_run(tmp_path / "rogue.mcap", label="with a rogue")
    assert relative_error(ros.result.command[:-1], batch.command[:-1]) < 1e-9
    assert ros.failure is not None and ros.failure.failure_type == "right_tail_floating"
    rogue_commands = [np.array(m.position) for _r, m in recording.decoded("/afti/refused/actuator_command")]
    assert len(rogue_commands) >= len(batch.t_s) - 1 and all(np.array_equal(c, TAILS_UP) for c in rogue_commands)
    assert {FailureEvent.from_msg(m).failure_type for _r, m in recording.decoded("/afti/refused/failure")} == {FAKE}
    refused = {name for name in recording.counts() if name.startswith(topics.REFUSED_PREFIX)}
    assert refused == {"/afti/refused/actuator_command", "/afti/refused/failure", "/afti/refused/failure/status",
                       "/afti/refused/ready"}  # the rogue's four, and nothing of the loop's own  # fmt: skip
