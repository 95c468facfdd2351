"""stick_node: Race's blended stick flying the AFTI/F-16 loop, and its refusals of bad input.

The lockstep runs fly config/params/demo/stick_blend_0.9M.yaml (0.7 g stick step at 1 s,
K10 = 1/s, limits on) with stick_node instead of command_node, healthy and with the right
tail failing at 0.5 s. They check the graph against the batch simulator fed the same blend,
and the physics: direct lift first (A_np up, q small), the conventional pull-up
(q = 32.2/U A_np) later, stable either way.
"""

from __future__ import annotations

import math
import re
import time

import domain_coordinator
import numpy as np
import pytest
from sensor_msgs.msg import Joy
from support.process import AFTI_TOPICS, PARAMS, START_TIMEOUT_S, fly, matched, start_node, wait_for

from afti_fcs.core.cases import load_case
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import ModelKind, Output, State, Surface
from afti_fcs.core.race.stick_blending import StickScript, blend_history, stick_blender
from afti_fcs.core.runs import design_case
from afti_fcs.core.simulation import SimulationOptions, simulate
from afti_fcs.core.units import OUTPUT_NAMES, outputs_from_si, states_from_si
from afti_fcs.wire import topics
from afti_fcs.wire.lockstep import TICK_NAMES, tick_position
from afti_fcs.wire.messages import header, joint_state

pytestmark = pytest.mark.graph

PARAMS_FILE = PARAMS / "demo" / "stick_blend_0.9M.yaml"
NODES = ("plant_node", "controller_node", "stick_node", "failure_injector_node")
T = 0.02
T_NS = 20_000_000
DURATION_S = 8.0
STEP_G, STEP_TIME_S, RAMP_S, K10 = 0.7, 1.0, 0.2, 1.0  # as the params file sets them
DETECTION_DELAY_S = 0.1
REL = 1e-9  # the lockstep graph reproduces the batch simulator (issue 3's tolerance)
RUNS = {"healthy": None, "failed-tail": 0.5}  # failure time (s): 0.5 s before the stick step
U_FPS = load_flight_condition("0.9M").vt_fps


@pytest.fixture(scope="module")
def stick_runs(tmp_path_factory):
    """Fly each of RUNS once through the graph; keep what the collector heard."""
    runs = {}
    for run_id, failure in RUNS.items():
        overrides = {
            "plant_node": {},
            "failure_injector_node": {"failure_time_s": str(failure if failure is not None else -1.0)},
        }
        with domain_coordinator.domain_id() as domain:
            runs[run_id] = fly(PARAMS_FILE, domain, tmp_path_factory.mktemp(run_id), overrides=overrides, nodes=NODES)
    return runs


def _blend():
    n = int(round(DURATION_S / T)) + 1
    stick = StickScript(STEP_G, step_time_s=STEP_TIME_S, ramp_time_s=RAMP_S).value(np.arange(n) * T)
    return blend_history(stick_blender("0.9M", k10_per_s=K10, period_s=T), stick)


def _batch(failure_s: float | None):
    """The batch simulator flying the same blended command with the params file's design."""
    blend = _blend()
    gains = design_case(load_case("0.9M", "longitudinal_translation", "healthy")).gains
    failed = design_case(load_case("0.9M", "longitudinal_translation", "failed")).gains if failure_s else None
    options = SimulationOptions(
        duration_s=DURATION_S, limits=True, failure_time_s=failure_s, detection_delay_s=DETECTION_DELAY_S
    )
    fc = load_flight_condition("0.9M")
    return simulate(
        fc,
        lambda t: blend.command[int(round(t / T))],
        gains,
        kind=ModelKind.HEALTHY,
        options=options,
        failed_gains=failed,
    )


def _outputs(run) -> tuple[np.ndarray, np.ndarray]:
    stamps, m_si = run.collector.vectors(topics.MEASUREMENT)
    return stamps * 1e-9, np.array([outputs_from_si(v[: len(OUTPUT_NAMES)]) for v in m_si])


@pytest.mark.parametrize("run_id", list(RUNS))
def test_reference_is_the_blended_stick(stick_runs, run_id):
    run = stick_runs[run_id]
    run.assert_clean()
    blend = _blend()
    stamps, v_si = run.collector.vectors(topics.REFERENCE)
    np.testing.assert_array_equal(stamps, np.arange(len(blend.t_s)) * T_NS)  # one per tick, in order
    v = np.array([outputs_from_si(r) for r in v_si])
    np.testing.assert_allclose(v, blend.command, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("run_id", list(RUNS))
def test_graph_reproduces_the_batch_simulator(stick_runs, run_id):
    run = stick_runs[run_id]
    run.assert_clean()
    batch = _batch(RUNS[run_id])
    stamps, x_si = run.collector.vectors(topics.STATE)
    np.testing.assert_array_equal(stamps, np.arange(len(batch.t_s)) * T_NS)
    x = np.array([states_from_si(r) for r in x_si])
    # Relative per state; a state that stays at round-off in both (the lateral ones: the failed
    # design cancels the floating tail's roll and yaw to 1e-16, and the SI round trip of the
    # topic adds 1e-16 of its own) is measured against 1e-3 of the largest state instead.
    scale = np.maximum(np.abs(batch.x).max(axis=0), 1e-3 * np.abs(batch.x).max())
    assert (np.abs(x - batch.x).max(axis=0) / scale).max() < REL


@pytest.mark.parametrize("run_id", list(RUNS))
def test_direct_lift_first_then_the_conventional_pull_up(stick_runs, run_id):
    run = stick_runs[run_id]
    run.assert_clean()
    t, y = _outputs(run)
    a_np, q = y[:, Output.A_NP], y[:, Output.Q]
    q_g_command = 32.2 / U_FPS * a_np  # Eq. 4-5: the pitch rate of a steady pull-up at a_np
    early = np.isclose(t, STEP_TIME_S + 0.3)  # 0.1 s after the ramp has reached the stick command
    # Direct lift dominates: most of the stick's A_np already, at a fraction of the g command's q.
    assert a_np[early][0] > 0.7 * STEP_G
    assert q[early][0] < 0.2 * q_g_command[early][0]
    # Held for 7 time constants 1/K10: the conventional g command, A_np at the stick, q = 32.2/U A_np.
    late = t >= DURATION_S - 0.5
    np.testing.assert_allclose(a_np[late], STEP_G, rtol=0.02)
    np.testing.assert_allclose(q[late], q_g_command[late], rtol=0.03)


@pytest.mark.parametrize("run_id", list(RUNS))
def test_stable_healthy_and_with_the_failed_tail(stick_runs, run_id):
    run = stick_runs[run_id]
    run.assert_clean()
    stamps, x_si = run.collector.vectors(topics.STATE)
    x = np.array([states_from_si(r) for r in x_si])
    assert np.all(np.isfinite(x))
    # Longitudinal maneuver: the lateral states stay small, with or without the floating tail.
    assert np.abs(x[:, State.BETA]).max() < math.radians(0.5)
    assert np.abs(x[:, State.PHI]).max() < math.radians(2.0)
    _, deflection = run.collector.vectors(topics.SURFACES)
    floating = np.isnan(deflection).any(axis=0)
    assert floating.sum() == (1 if RUNS[run_id] is not None else 0)  # the right tail only
    # The direct-lift surfaces stay off their Table 3-1 stops (flaperons +-20 deg): 0.7 g is within reach.
    flaperons = deflection[:, [Surface.LEFT_FLAPERON, Surface.RIGHT_FLAPERON]]
    assert np.abs(flaperons).max() < math.radians(20.0) - math.radians(1.0)
    events = [e.kind for e in run.collector.events()]
    if RUNS[run_id] is not None:
        assert "failure_applied" in events and "reconfigured" in events
    assert "command_timeout" not in events and "input_rejected" not in events


# -- bad input ----------------------------------------------------------------------------------


def _start_stick_node(env: dict[str, str], log, **params: str):
    return start_node("stick_node", env, log, params_file=PARAMS_FILE, params=params)


@pytest.mark.parametrize(
    "override, message",
    [
        ("k10:=0.0", r"stick_node: error: parameter 'k10' \(-p k10:=0.0\): must be finite and in \[0.001, "),
        ("k10:=-1.0", r"stick_node: error: parameter 'k10' \(-p k10:=-1.0\): must be finite and in \[0.001, "),
        ("flight_condition:=0.8M", r"unknown flight condition '0.8M'; expected one of 0.9M, 0.6M, 1.6M, 0.3M"),
        ("script.step_g:=.nan", r"stick_node: error: parameter 'script.step_g'"),
        ("stick_gradient_g:=0.0", r"'stick_gradient_g' must not be 0"),
        ("stick_source:=keyboard", r"'stick_source' must be one of topic, script; found 'keyboard'"),
    ],
    ids=["k10-zero", "k10-negative", "unknown-flight-condition", "nan-script", "zero-gradient", "bad-source"],
)
def test_bad_parameter_is_one_clear_line(ros_env, tmp_path, processes, override, message):
    key, value = override.split(":=")
    proc = _start_stick_node(ros_env, tmp_path / "stick_node.log", **{key: value})
    processes.append(proc)
    proc.wait(timeout=60)
    output = proc.output()
    assert proc.returncode == 2, output
    assert "Traceback" not in output, output
    lines = [line for line in output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("stick_node: error: "), output
    assert re.search(message, lines[0]), lines[0]


def _joy(stamp: int, *axes: float) -> Joy:
    return Joy(header=header(stamp), axes=[float(a) for a in axes])


def _stick_status(probe) -> dict[str, str]:
    statuses = probe.statuses("stick_node")
    return statuses[-1] if statuses else {}


def test_nan_stick_is_rejected_and_the_last_value_kept(ros_env, tmp_path, make_probe, processes):
    """Lockstep, topic input: 0.5 stick at t = 0, then NaN and a message without the axis; ticks 0..3."""
    probe = make_probe(subscribe=AFTI_TOPICS)
    joy_pub = probe.publisher(topics.STICK)
    tick_pub = make_probe(topics.PLANT_NODE).publisher(topics.TICK)  # the tick is taken from the plant only
    params = {"stick_source": "topic", "stick_gradient_g": "2.0", "stick_axis": "1"}
    proc = _start_stick_node(ros_env, tmp_path / "stick_node.log", **params)
    processes.append(proc)
    wait_for(lambda: matched(joy_pub, tick_pub), START_TIMEOUT_S, "match", process=proc)

    def stick_messages() -> None:
        joy_pub.publish(_joy(0, 0.0, 0.5))  # 0.5 x 2 g = 1 g from t = 0
        joy_pub.publish(_joy(T_NS, 0.0, math.nan))  # rejected: 1 g kept
        joy_pub.publish(_joy(T_NS, 0.3))  # rejected: no axis 1

    def counted() -> bool:
        status = _stick_status(probe)
        if int(status.get("received", 0)) >= 1 and int(status.get("rejected", 0)) >= 2:
            return True
        stick_messages()  # repeats change nothing
        return False

    # The node counts what it took and refused in /diagnostics (1 Hz); best effort may drop a
    # message, so publish again until both counts show.
    stick_messages()
    wait_for(counted, 30, lambda: f"1 received and 2 rejected, not {_stick_status(probe)}", process=proc, poll_s=0.3)
    for k in range(4):
        tick_pub.publish(joint_state(k * T_NS, TICK_NAMES, tick_position(3)))  # a tick every sample, to k = 3
    wait_for(lambda: probe.count(topics.REFERENCE) >= 4, 30, "4 references")
    assert proc.poll() is None  # still running
    stamps, v_si = probe.vectors(topics.REFERENCE)
    np.testing.assert_array_equal(stamps, np.arange(4) * T_NS)
    v = np.array([outputs_from_si(r) for r in v_si])
    np.testing.assert_allclose(v[:, Output.A_NP], 1.0, rtol=1e-12)  # the valid 1 g throughout
    assert np.all(np.isfinite(v))
    reasons = " | ".join(e.detail("reason") for e in probe.events() if e.kind == "input_rejected")
    assert "non-finite stick value nan on axis 1" in reasons and "expected at least 2 axes, found 1" in reasons
    wait_for(lambda: _stick_status(probe).get("published") == "4", 10, "diagnostics after the ticks")
    assert float(_stick_status(probe)["stick_g"]) == 1.0


def test_realtime_publishes_the_blend_every_period(ros_env, tmp_path, make_probe, processes):
    """Real time, topic input: after /afti/run_start the reference follows a 0.5 g stick."""
    probe = make_probe(subscribe=AFTI_TOPICS)
    joy_pub = probe.publisher(topics.STICK)
    start_pub = make_probe(topics.PLANT_NODE).publisher(topics.RUN_START)  # the run start only from the plant
    params = {"mode": "realtime", "use_sim_time": "false", "stick_source": "topic"}
    proc = _start_stick_node(ros_env, tmp_path / "stick_node.log", **params)
    processes.append(proc)
    wait_for(lambda: matched(joy_pub, start_pub), START_TIMEOUT_S, "match", process=proc)
    start_pub.publish(header(time.time_ns()))
    wait_for(lambda: probe.count(topics.REFERENCE) >= 5, 30, "references")

    def received() -> bool:
        if int(_stick_status(probe).get("received", 0)) >= 1:
            return True
        joy_pub.publish(_joy(time.time_ns(), 0.5))
        return False

    wait_for(received, 30, lambda: f"a stick message received, not {_stick_status(probe)}", process=proc, poll_s=0.3)
    n0 = probe.count(topics.REFERENCE)
    wait_for(lambda: probe.count(topics.REFERENCE) >= n0 + 25, 30, "0.5 s more references")
    stamps, v_si = probe.vectors(topics.REFERENCE)
    v = np.array([outputs_from_si(r) for r in v_si])
    assert np.all(np.isfinite(v))
    # The stick is held: A_np at 0.5 g (direct lift at once), q on its way up (< the g command's).
    np.testing.assert_allclose(v[-1, Output.A_NP], 0.5, rtol=1e-12)
    assert 0.0 < v[-1, Output.Q] < 32.2 / U_FPS * 0.5
    # About one message per period (wall clock; loose: a loaded machine delays timers).
    period = np.median(np.diff(stamps)) * 1e-9
    assert 0.5 * T < period < 2.0 * T
    assert float(_stick_status(probe)["stick_g"]) == 0.5
