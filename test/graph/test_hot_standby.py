"""A hot-standby controller keeps the loop flying when the primary is SIGKILLed (issue: faults).

The headline case (0.9M, 9 g, right tail floating at 2 s, swap 0.1 s later, Tables 5-1/5-2, limits on),
recorded as ``afti-fcs demo`` flies it, with ``controller_standby`` beside the primary, which kills itself
at t = 3 s (after the swap). The standby computed every sample from the same inputs, so it holds the
primary's integrator and failed-model gains: in lockstep it answers the sample the primary did not, and
the run equals the batch simulator's uninterrupted run to 1e-9 (the same bound as the run without a crash).
"""

from __future__ import annotations

import numpy as np
import pytest
from support.process import PARAMS

from afti_fcs.graph.demo import STOP_ORDER, batch_reference, fly_recorded, recorded_graph
from afti_fcs.recording.reader import open_recording
from afti_fcs.recording.runs import load_run
from afti_fcs.wire import topics

pytestmark = [pytest.mark.graph, pytest.mark.usefixtures("ros_environ")]

CRASH_AT_S = 3.0


def test_the_standby_takes_over_from_a_killed_primary_without_losing_a_sample(tmp_path, record_property):
    params = PARAMS / "demo" / "g_command_failure_lockstep.yaml"
    flown = fly_recorded(params, tmp_path / "crash.mcap", tmp_path / "logs", label="crash", standby=True,
                         controller_overrides={"crash_at_s": str(CRASH_AT_S)},
                         may_crash=(topics.CONTROLLER_NODE,))  # fmt: skip
    exits = {e.name: e.returncode for e in flown.exits}
    assert exits[topics.CONTROLLER_NODE] == -9 and exits[topics.CONTROLLER_STANDBY] == 0
    ros = load_run(flown.mcap, label="crash")
    batch = load_run(batch_reference(params, tmp_path / "batch.mcap", "keep"), label="batch")

    (takeover,) = [e for e in ros.events if e.kind == "takeover"]
    assert takeover.node == topics.CONTROLLER_STANDBY
    assert takeover.time_s == pytest.approx(CRASH_AT_S, abs=1e-9)  # the very sample the primary did not answer
    assert float(takeover.details["primary_last_sample_s"]) == pytest.approx(CRASH_AT_S - 0.02, abs=1e-9)
    assert takeover.details["model"] == "failed"  # it had swapped with the primary at 2.1 s
    # Every sample but the last (never answered) has a command, and the aircraft flew the uninterrupted run.
    assert ros.result.t_s.shape == batch.result.t_s.shape
    record_property("commands_lost", int(np.sum(~np.isfinite(ros.result.command[:-1, 0]))))
    assert np.isfinite(ros.result.command[:-1]).all()
    for ours, theirs in ((ros.result.x, batch.result.x), (ros.result.command[:-1], batch.result.command[:-1])):
        scale = np.maximum(np.abs(theirs).max(axis=0), 1e-6)
        assert (np.abs(ours - theirs).max(axis=0) / scale).max() < 1e-9
    # The standby announced its gains (the failed set) when it took over; the primary's two sets came before.
    assert [(g.model, g.reason) for g in ros.gain_sets] == [
        ("healthy", "start-up"), ("failed", "reconfiguration"), ("failed", "takeover"),
    ]  # fmt: skip


def test_without_a_standby_a_killed_controller_ends_in_a_departure_and_a_finished_recording(tmp_path, record_property):
    """Real time, the demo's frame-synchronous loop, no standby: SIGKILL of the controller at 3 s.

    The plant holds the last command for command_timeout_s (0.2 s), then flies neutral surfaces; 0.9M is
    unstable open loop (max Re(eig A) = 0.97 1/s, Table 5-1's model), so the 9 g pull-up diverges and the
    plant ends the run at the envelope (afti_fcs.core.envelope) instead of integrating to 1e50; every
    other node stops cleanly and the recording is finished.
    """
    params = PARAMS / "demo" / "g_command_failure_realtime.yaml"
    graph = recorded_graph(params, tmp_path / "run.mcap", tmp_path / "logs",
                           overrides={topics.CONTROLLER_NODE: {"crash_at_s": str(CRASH_AT_S)}},
                           may_crash=(topics.CONTROLLER_NODE,))  # fmt: skip
    try:
        graph.start()
        plant_rc = graph.wait(topics.PLANT_NODE, 60.0)
    finally:
        exits = graph.stop(order=[n for n in STOP_ORDER if n in graph.processes])
    codes = {e.name: e.returncode for e in exits}
    assert plant_rc == 1 and codes[topics.CONTROLLER_NODE] == -9
    assert all(codes[n] == 0 for n in (topics.RECORDER_NODE, topics.COMMAND_NODE, topics.FAILURE_INJECTOR_NODE))
    assert open_recording(tmp_path / "run.mcap").finished
    run = load_run(tmp_path / "run.mcap", label="killed")
    # The kill's timeout. On a host overloaded by other work a command can also come late at start-up
    # (once, at 0.22 s, with a second graph test running beside this one): recorded, not this test's point.
    timeouts = [e.time_s for e in run.events if e.kind == "command_timeout"]
    timeout = next((t for t in timeouts if t >= CRASH_AT_S), None)
    record_property("command_timeouts_before_kill", sum(t < CRASH_AT_S for t in timeouts))
    departed = next(e for e in run.events if e.kind == "departed")
    record_property("departed_after_kill_s", departed.time_s - CRASH_AT_S)
    assert timeout is not None, f"no command timeout after the kill at {CRASH_AT_S} s (timeouts at {timeouts})"
    assert CRASH_AT_S + 0.2 <= timeout <= CRASH_AT_S + 0.3  # held for command_timeout_s, then neutral
    assert timeout < departed.time_s < 6.0
    assert np.isfinite(run.result.x).all()  # ended at the envelope, not at 1e50
