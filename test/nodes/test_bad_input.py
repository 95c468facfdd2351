"""Real node processes fed bad configuration and bad messages: one clear line, or carry on.

Start-up errors must end the process with status 2 and one ``<node>: error:``
line naming the parameter (afti_fcs/wire/startup.py), never a traceback. At
run time a bad message is rejected, the last valid value is used, and the
node keeps running. Endpoint matching and conditions are awaited with a
timeout, never slept for; assertions are on counts and values.
"""

from __future__ import annotations

import math
import subprocess
from collections.abc import Callable, Iterator
from pathlib import Path

import domain_coordinator
import numpy as np
import pytest
import yaml
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger
from support.process import PARAMS, START_TIMEOUT_S, matched, ros_env, start_node, wait_for

from afti_fcs.core.cases import load_case
from afti_fcs.core.controller import ReconfigurableController
from afti_fcs.core.indices import ModelKind
from afti_fcs.core.runs import design_case
from afti_fcs.core.units import OUTPUT_NAMES, SURFACE_NAMES
from afti_fcs.graph.dds_shm import clean_orphaned_segments
from afti_fcs.wire import topics
from afti_fcs.wire.given_parameters import block_key
from afti_fcs.wire.messages import MEASUREMENT_NAMES, joint_state, stamp_ns
from afti_fcs.wire.records import FailureEvent, FailureStatus, Ready

pytestmark = pytest.mark.graph

CASE_FILE = PARAMS / "cases" / "0.9M_g_command_healthy.yaml"
T_NS = 20_000_000  # T = 0.02 s (Table 5-1)

# Thesis -> SI factors written out (1 ft = 0.3048 m, 1 g = 32.2 ft/s^2): outputs u, a_np, q, a_yp, p, r,
# then the state rates of theta, u, alpha, q, phi, beta, p, r.
G_SI = 32.2 * 0.3048
OUTPUT_SI = np.array([0.3048, G_SI, 1.0, G_SI, 1.0, 1.0])
RATE_SI = np.array([1.0, 0.3048, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])


def _params_file(path: Path, node: str, edit: Callable[[dict], None] | str | None) -> Path:
    """The case file with ``edit`` applied to ``node``'s block; a str is the whole file; None: no file at all."""
    if edit is None:
        return path  # not written
    if isinstance(edit, str):
        path.write_text(edit, encoding="utf-8")
        return path
    data = yaml.safe_load(CASE_FILE.read_text(encoding="utf-8"))
    edit(data[block_key(node)]["ros__parameters"])
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def _set(key: str, value) -> Callable[[dict], None]:
    def edit(params: dict) -> None:
        params[key] = value

    return edit


def _drop(key: str) -> Callable[[dict], None]:
    def edit(params: dict) -> None:
        del params[key]

    return edit


def _rename(key: str, to: str) -> Callable[[dict], None]:
    def edit(params: dict) -> None:
        params[to] = params.pop(key)

    return edit


def _segments(maneuvers: list[str]) -> Callable[[dict], None]:
    def edit(params: dict) -> None:
        params["segments"] = {"maneuvers": maneuvers}

    return edit


def _no_change(params: dict) -> None:
    pass


# -- start-up errors --------------------------------------------------------------------------------------
# (id, node, edit of that node's block, environment, what the error line must name)
BAD_CONFIG = [
    ("controller_wrong_type", "controller_node", _set("sampling_time_s", "fast"), {}, "'sampling_time_s'"),
    ("controller_missing_key", "controller_node", _drop("flight_condition"), {}, "'flight_condition'"),
    ("controller_unknown_fc", "controller_node", _set("flight_condition", "2.0M"), {}, "'flight_condition'"),
    ("controller_unknown_maneuver", "controller_node", _set("maneuver", "barrel_roll"), {}, "'maneuver'"),
    ("controller_out_of_range", "controller_node", _set("detection_delay_s", -1.0), {}, "'detection_delay_s'"),
    # A standby under the primary's name would be taken for it; it needs a name of its own.
    ("controller_standby_unrenamed", "controller_node", _set("role", "standby"), {}, "-r __node:=controller_standby"),
    ("plant_wrong_type", "plant_node", _set("sampling_time_s", "fast"), {}, "'sampling_time_s'"),
    ("plant_missing_key", "plant_node", _drop("flight_condition"), {}, "'flight_condition'"),
    (
        "plant_misspelt_required_key",
        "plant_node",
        _rename("flight_condition", "flight_conditon"),
        {},
        "unknown parameter 'flight_conditon' for plant_node",
    ),
    # Before ROS starts (afti_fcs/wire/given_parameters.py): rcl and rclpy answered these with tracebacks.
    # test_params_file_fuzz.py has the sixty-odd mutations in process; these are the process's side of it.
    (
        "plant_tab_indent",
        "plant_node",
        CASE_FILE.read_text(encoding="utf-8").replace("    mode:", "\tmode:", 1),
        {},
        "is not valid YAML at line",
    ),
    ("plant_no_such_file", "plant_node", None, {}, "does not exist"),
    ("plant_sim_time_quoted", "plant_node", _set("use_sim_time", "true"), {}, "'use_sim_time'"),
    ("controller_sigma_empty", "controller_node", lambda p: p["healthy"].update(sigma=[]), {}, "'healthy.sigma'"),
    ("plant_no_block", "plant_node", "/**/controller_node:\n  ros__parameters: {}\n", {}, "is for /plant_node"),
    ("plant_unknown_fc", "plant_node", _set("flight_condition", "2.0M"), {}, "'flight_condition'"),
    ("plant_unknown_maneuver", "plant_node", _set("maneuver", "barrel_roll"), {}, "'maneuver'"),
    ("command_unknown_maneuver", "command_node", _set("maneuver", "barrel_roll"), {}, "'maneuver'"),
    # A typo is not silently ignored (the run would fly the default): the key and the closest name.
    ("plant_unknown_key", "plant_node", _set("limts", False), {}, "'limts' for plant_node; did you mean 'limits'"),
    (
        "controller_unknown_key",
        "controller_node",
        _set("detection_delay", 0.3),
        {},
        "did you mean 'detection_delay_s'",
    ),
    (
        "command_unknown_segment",
        "command_node",
        _segments(["g_command", "barrel_roll"]),
        {},
        "'segments.maneuvers'",
    ),
    *[
        (f"{n}_security", n, _no_change, {"ROS_SECURITY_ENABLE": "true"}, "ROS_SECURITY_ENABLE")
        for n in ("plant_node", "controller_node", "command_node", "failure_injector_node")
    ],
]


@pytest.fixture(scope="module")
def bad_starts(tmp_path_factory) -> Iterator[dict[str, tuple[int | None, str]]]:
    """Every BAD_CONFIG process started at once (they are independent), with its exit and output.

    Started together to keep the module's wall time down; one domain from
    domain_coordinator for all of them, since none of them gets to talk.
    """
    tmp = tmp_path_factory.mktemp("bad_config")
    results: dict[str, tuple[int | None, str]] = {}
    with domain_coordinator.domain_id() as domain_id:
        running = []
        for case_id, node, edit, extra_env, _ in BAD_CONFIG:
            params = _params_file(tmp / f"{case_id}.yaml", node, edit)
            env = ros_env(domain_id, **extra_env)
            running.append((case_id, start_node(node, env, tmp / f"{case_id}.log", params_file=params)))
        for case_id, proc in running:
            try:
                rc = proc.wait(timeout=START_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
                rc = None  # still running: the test reports it
            results[case_id] = (rc, proc.output())
    clean_orphaned_segments()
    yield results


@pytest.mark.parametrize(
    ("case_id", "node", "named"), [(c[0], c[1], c[4]) for c in BAD_CONFIG], ids=[c[0] for c in BAD_CONFIG]
)
def test_bad_start_is_one_line_and_status_2(bad_starts, case_id, node, named):
    rc, output = bad_starts[case_id]
    assert rc == 2, f"exit status {rc}; output:\n{output}"
    errors = [line for line in output.splitlines() if line.startswith(f"{node}: error:")]
    assert len(errors) == 1, output
    assert named in errors[0]
    assert "Traceback" not in output
    if case_id.endswith("_security"):
        assert "security" in errors[0].lower()


# -- the controller rejects bad samples and keeps its last valid value ------------------------------------


def _lone_controller(probe, make_probe, ros_env, tmp_path, processes, *, injector: bool):
    """controller_node on CASE_FILE with stand-ins for its producers: (measurement, reference, status pub, process).

    The controller takes its inputs from their producers only (wire/sender_check.py): the stand-ins go by their
    names. ``probe`` takes the commands; ``injector``: the controller also hears a stand-in failure injector
    (its status publisher, else None).
    """
    meas_pub = make_probe("plant_node").publisher(topics.MEASUREMENT)
    ref_pub = make_probe("command_node").publisher(topics.REFERENCE)
    status_pub = make_probe("failure_injector_node").publisher(topics.FAILURE_STATUS) if injector else None
    command_sub = probe.subscribe(topics.ACTUATOR_COMMAND)
    proc = start_node("controller_node", ros_env, tmp_path / "controller.log", params_file=CASE_FILE,
                      params={"use_failure_injector": str(injector).lower()})  # fmt: skip
    processes.append(proc)
    endpoints = [p for p in (meas_pub, ref_pub, status_pub, command_sub) if p is not None]
    wait_for(lambda: matched(*endpoints), START_TIMEOUT_S, "controller_node to match", process=proc)
    return meas_pub, ref_pub, status_pub, proc


def _case_controller() -> ReconfigurableController:
    # The node's objects for 0.9M g_command healthy (Table 5-1), reconfiguration on with the Table 5-2 design.
    healthy = design_case(load_case("0.9M", "g_command", ModelKind.HEALTHY)).gains
    failed = design_case(load_case("0.9M", "g_command", ModelKind.FAILED)).gains
    return ReconfigurableController(healthy, failed_gains=failed)


def test_controller_rejects_nan_wrong_length_and_implausible_values(ros_env, tmp_path, make_probe, processes):
    """Lockstep: a rejected measurement or reference leaves its sample open; no control step is run on it,
    the integrator does not move, and the sample is skipped once a later one is whole. Bytes that are no
    JointState are refused too (they have no sample of their own)."""
    probe = make_probe(subscribe=(topics.EVENTS, topics.DIAGNOSTICS))
    meas_pub, ref_pub, _, proc = _lone_controller(probe, make_probe, ros_env, tmp_path, processes, injector=False)

    # Thesis units: y (ft/s, g, rad/s), x1_dot, v; small, deterministic, non-zero.
    rng = np.random.default_rng(1984)
    n = 7
    y = [rng.normal(size=6) * 0.01 for _ in range(n)]
    x1dot = [rng.normal(size=8) * 0.001 for _ in range(n)]
    v = [np.array([0.0, 9.0, 0.3105, 0.0, 0.0, 0.0]) * min(k / 20.0, 1.0) + 0.001 * k for k in range(n)]
    for k in range(n):
        meas = np.concatenate([y[k] * OUTPUT_SI, x1dot[k] * RATE_SI])
        if k == 2:
            meas[1] = math.nan
        if k == 5:
            meas[1] = 1e300  # A_np: no aircraft pulls that (afti_fcs.core.plausible)
        ref = v[k] * OUTPUT_SI
        ref_names = OUTPUT_NAMES
        if k == 3:
            ref, ref_names = ref[:5], OUTPUT_NAMES[:5]
        ref_pub.publish(joint_state(k * T_NS, ref_names, ref))
        if k == 1:
            meas_pub.publish(b"\x00\x01\x00\x00" + b"\xff" * 40)  # no JointState, so no sample of its own
        meas_pub.publish(joint_state(k * T_NS, MEASUREMENT_NAMES, meas))

    answered = [0, 1, 4, 6]  # 2 and 3 were skipped when 4 was whole, 5 when 6 was
    wait_for(lambda: probe.count(topics.ACTUATOR_COMMAND) >= len(answered), 30.0, "four commands")
    commands = probe.got(topics.ACTUATOR_COMMAND)
    assert [stamp_ns(m.header.stamp) for m in commands] == [k * T_NS for k in answered]

    # Expected: the same law, stepped on the answered samples only (the integrator skips the others).
    law = _case_controller()
    for msg, k in zip(commands, answered):
        want = law.sample(k * 0.02, v[k], y[k], x1dot[k]).command
        # SI round trip of the inputs (x 0.3048 x 32.2 and back): a few ulp, amplified by K0/T ~ 50.
        np.testing.assert_allclose(msg.position, want, rtol=1e-9, atol=1e-12, err_msg=f"sample {k}")

    wait_for(lambda: sum(e.kind == "input_rejected" for e in probe.events()) >= 4, 30.0, "four input_rejected events")
    rejected = [e.detail("reason") for e in probe.events() if e.kind == "input_rejected"]
    assert len(rejected) == 4
    # The two topics are separate subscriptions: the executor may serve a reference before a measurement,
    # so the rejections are matched by what they say, not by order.
    (nan_reason,) = [r for r in rejected if "non-finite" in r]
    (length_reason,) = [r for r in rejected if "found 5" in r]
    (implausible_reason,) = [r for r in rejected if "implausible" in r]
    assert topics.MEASUREMENT.name in nan_reason and "a_np" in nan_reason
    assert topics.REFERENCE.name in length_reason
    assert topics.MEASUREMENT.name in implausible_reason and "a_np" in implausible_reason
    (garbage_reason,) = [r for r in rejected if "not a sensor_msgs/JointState" in r]
    assert topics.MEASUREMENT.name in garbage_reason  # and sample 1 was still answered: the join did not stall

    def diagnosed() -> bool:
        return any(
            s.get("rejected_messages") == "4" and s.get("samples") == "4" for s in probe.statuses("controller_node")
        )

    wait_for(diagnosed, 10.0, "controller diagnostics counting 4 rejections and 4 samples")
    assert proc.poll() is None, "the controller must keep running"
    assert proc.stop() == 0


def test_a_rejected_failure_status_span_costs_its_samples_nothing_more(ros_env, tmp_path, make_probe, processes):
    """Lockstep: the injector's status comes in spans (one message per run of samples). A rejected one
    leaves its span without a status; the next span fills the gap with "nothing changes", so every sample
    is still answered (without that, the join waited for sample 6 for ever)."""
    probe = make_probe(subscribe=(topics.EVENTS,))
    meas_pub, ref_pub, status_pub, proc = _lone_controller(
        probe, make_probe, ros_env, tmp_path, processes, injector=True
    )

    healthy = FailureStatus("right_tail_floating", samples=5)
    bad = healthy.to_msg(5 * T_NS)
    bad.status[0].values = [kv for kv in bad.status[0].values if kv.key != "failure_type"]  # not understood
    for msg in (healthy.to_msg(0), bad, healthy.to_msg(10 * T_NS)):  # samples 0-4, 5-9 (rejected), 10-14
        status_pub.publish(msg)
    n = 15
    for k in range(n):
        ref_pub.publish(joint_state(k * T_NS, OUTPUT_NAMES, np.zeros(len(OUTPUT_NAMES))))
        meas_pub.publish(joint_state(k * T_NS, MEASUREMENT_NAMES, np.zeros(len(MEASUREMENT_NAMES))))

    wait_for(lambda: probe.count(topics.ACTUATOR_COMMAND) >= n, 30.0, f"{n} commands")
    assert [stamp_ns(m.header.stamp) for m in probe.got(topics.ACTUATOR_COMMAND)] == [k * T_NS for k in range(n)]
    wait_for(lambda: any(e.kind == "input_rejected" for e in probe.events()), 10.0, "the rejection's event")
    (reason,) = [e.detail("reason") for e in probe.events() if e.kind == "input_rejected"]
    assert topics.FAILURE_STATUS.name in reason and "failure_type" in reason
    assert proc.poll() is None, "the controller must keep running"
    assert proc.stop() == 0


# -- the plant with a silent controller ---------------------------------------------------------------


def _plant_silent(ros_env, tmp_path, make_probe, processes, duration_s: float):
    probe = make_probe(subscribe=(topics.EVENTS, topics.DIAGNOSTICS))
    params = {
        "wait_for_nodes": "[test_probe]",
        "use_failure_injector": "false",
        "lockstep_wait_s": "0.2",
        "command_timeout_s": "0.1",
        "duration_s": str(duration_s),
    }
    proc = start_node("plant_node", ros_env, tmp_path / "plant.log", params_file=CASE_FILE, params=params)
    processes.append(proc)
    # The run starts once the measurement has a subscriber: hold it back until the plant's first 1 Hz
    # diagnostics arrived, so at least one is heard before the (short) run ends.
    wait_for(lambda: probe.statuses("plant_node"), START_TIMEOUT_S, "plant diagnostics")
    probe.subscribe(topics.MEASUREMENT)
    try:
        rc = proc.wait(timeout=60.0)
    except subprocess.TimeoutExpired:
        rc = None
    return probe, rc, proc.output(), probe.statuses("plant_node")


def test_plant_flies_on_with_a_silent_controller(ros_env, tmp_path, make_probe, processes):
    probe, rc, output, diagnostics = _plant_silent(ros_env, tmp_path, make_probe, processes, 1.0)
    assert rc == 0, output
    assert "Traceback" not in output
    wait_for(lambda: any(e.kind == "run_complete" for e in probe.events()), 10.0, "run_complete")
    timeout = next(e for e in probe.events() if e.kind == "command_timeout")
    assert timeout.detail("action") == "neutral"
    assert float(timeout.detail("last_command_s")) == 0.0
    # First sample past command_timeout_s = 0.1 s without a command: t = 0.12 s (k = 6).
    assert timeout.time_s == pytest.approx(0.12, abs=1e-9)
    # duration 1.0 s at T = 0.02 s: samples k = 0..50, each measured once.
    stamps = [stamp_ns(m.header.stamp) for m in probe.got(topics.MEASUREMENT)]
    assert stamps == [k * T_NS for k in range(51)]
    assert all("controller_silent" in d for d in diagnostics)
    # The plant publishes a status the moment it declares the controller silent.
    assert any(d["controller_silent"] == "True" for d in diagnostics)


def _stand_in_controller(make_probe, subscribe: tuple[topics.Topic, ...]):
    """A probe named controller_node (the plant takes commands from it only) that has said it is ready."""
    probe = make_probe(topics.CONTROLLER_NODE, subscribe=subscribe)
    probe.publisher(topics.READY).publish(Ready(topics.CONTROLLER_NODE, ()).to_msg(0))
    return probe


STAND_IN = {"wait_for_nodes": f"[{topics.CONTROLLER_NODE}]"}
"""The plant's params when a stand-in controller is all it waits for."""


def _fly_plant(probe, answer, params: dict, ros_env, tmp_path, processes) -> tuple[int, str]:
    """Run plant_node on CASE_FILE with ``params``, the probe's ``answer`` to each measurement its controller."""
    proc = start_node("plant_node", ros_env, tmp_path / "plant.log", params_file=CASE_FILE, params=params)
    processes.append(proc)
    probe.node.create_subscription(JointState, topics.MEASUREMENT.name, answer, topics.MEASUREMENT.qos)
    rc = proc.wait(timeout=60.0)
    return rc, proc.output()


def _rejections(probe) -> list[str]:
    return [e.detail("reason") for e in probe.events() if e.kind == "input_rejected"]


def test_plant_rejects_bad_commands_without_filling_their_slot(ros_env, tmp_path, make_probe, processes):
    """Lockstep: a NaN command before the valid one for the same sample does not take its slot (the valid
    one acts), bytes that are no JointState are refused (they made the plant segfault), and a 1e300
    command is rejected as implausible: the plant holds after lockstep_wait_s and flies on instead of
    stopping (it used to end in "integration failed ... step size")."""
    probe = _stand_in_controller(make_probe, (topics.EVENTS, topics.SURFACES))
    command_pub = probe.publisher(topics.ACTUATOR_COMMAND)
    kick = np.zeros(7)
    kick[SURFACE_NAMES.index("left_tail")] = 0.01  # rad: sample 3's valid command, the only non-zero one

    def answer(msg) -> None:
        k = stamp_ns(msg.header.stamp) // T_NS
        if k == 3:
            command_pub.publish(joint_state(k * T_NS, SURFACE_NAMES, [math.nan] * 7))
        if k == 5:
            command_pub.publish(b"\x00\x01\x00\x00" + b"\xff" * 40)  # bytes that are no JointState
        if k == 6:
            command_pub.publish(joint_state(k * T_NS, SURFACE_NAMES, [1e300] * 7))
            return  # nothing valid for 6: the plant holds after lockstep_wait_s
        command_pub.publish(joint_state(k * T_NS, SURFACE_NAMES, kick if k == 3 else np.zeros(7)))

    params = {**STAND_IN, "use_failure_injector": "false", "lockstep_wait_s": "0.3",
              "duration_s": "0.2"}  # fmt: skip
    rc, output = _fly_plant(probe, answer, params, ros_env, tmp_path, processes)
    assert rc == 0 and "Traceback" not in output, output
    wait_for(lambda: any(e.kind == "run_complete" for e in probe.events()), 10.0, "run_complete")
    reasons = _rejections(probe)
    assert len(reasons) == 3
    assert any("non-finite" in r for r in reasons) and any("implausible" in r for r in reasons)
    assert any("not a sensor_msgs/JointState" in r for r in reasons)  # refused, not a crash in the executor
    assert not any(e.kind == "command_timeout" for e in probe.events())
    # The valid command of sample 3 (the only non-zero one) acted over [3T, 4T]: the left tail moved.
    wait_for(lambda: probe.count(topics.SURFACES) >= 11, 10.0, "the surfaces of every sample")
    deflections = {stamp_ns(m.header.stamp) // T_NS: m.position[0] for m in probe.got(topics.SURFACES)}
    assert deflections[3] == 0.0 and 0.0 < deflections[4] < 0.01
    assert all(abs(d) < 0.01 for d in deflections.values())  # the 1e300 never reached a surface


def test_realtime_plant_refuses_stale_and_future_command_stamps(ros_env, tmp_path, make_probe, processes):
    """Real time: a command stamped older than the last one accepted, or a second ahead, is no fresh sample."""
    probe = _stand_in_controller(make_probe, (topics.EVENTS,))
    command_pub = probe.publisher(topics.ACTUATOR_COMMAND)
    stamps: list[int] = []

    def answer(msg) -> None:
        stamp = stamp_ns(msg.header.stamp)
        stamps.append(stamp)
        command_pub.publish(joint_state(stamp, SURFACE_NAMES, np.zeros(7)))
        if len(stamps) == 10:
            command_pub.publish(joint_state(stamps[3], SURFACE_NAMES, np.zeros(7)))  # a replay
            command_pub.publish(joint_state(stamp + 1_000_000_000, SURFACE_NAMES, np.zeros(7)))  # 1 s ahead

    params = {**STAND_IN, "use_failure_injector": "false", "mode": "realtime",
              "use_sim_time": "false", "duration_s": "0.5"}  # fmt: skip
    rc, output = _fly_plant(probe, answer, params, ros_env, tmp_path, processes)
    assert rc == 0 and "Traceback" not in output, output
    wait_for(lambda: any(e.kind == "run_complete" for e in probe.events()), 10.0, "run_complete")
    reasons = _rejections(probe)
    assert len(reasons) == 2, reasons
    assert any("ahead of this node's clock" in r for r in reasons)
    assert any("older than the last one accepted" in r for r in reasons)


@pytest.mark.parametrize("mode", ["lockstep", "realtime"])
def test_plant_ends_the_run_when_the_aircraft_departs(ros_env, tmp_path, make_probe, processes, mode):
    """0.9M is unstable open loop (max Re(eig A) = 0.97 1/s): a 0.2 s tail pulse, then trim commands, and the
    aircraft diverges. The plant ends the run at the envelope (afti_fcs.core.envelope) instead of
    integrating to 1e50: one ERROR line, a departed event, exit 1, no traceback. In real time too, with a
    frame delay and surface sensors: the sampling timer that fires after the end publishes nothing (it
    once raised on the closed context)."""
    probe = _stand_in_controller(make_probe, (topics.EVENTS, topics.MEASUREMENT))
    command_pub = probe.publisher(topics.ACTUATOR_COMMAND)
    pulse = np.zeros(7)
    pulse[:2] = -0.1  # both tails, rad
    first: list[int] = []

    def answer(msg) -> None:
        stamp = stamp_ns(msg.header.stamp)
        first.extend([] if first else [stamp])  # real time: stamps count from the run start
        k = (stamp - first[0]) // T_NS
        command_pub.publish(joint_state(stamp, SURFACE_NAMES, pulse if k < 10 else np.zeros(7)))

    params = {**STAND_IN, "use_failure_injector": "false", "duration_s": "6.0"}
    if mode == "realtime":
        params.update(mode="realtime", use_sim_time="false", computation_delay_s="0.02", surface_sensors="true")
    rc, output = _fly_plant(probe, answer, params, ros_env, tmp_path, processes)
    assert rc == 1 and "Traceback" not in output, output
    errors = [line for line in output.splitlines() if "[ERROR]" in line]
    assert len(errors) == 1 and "departed at t = " in errors[0], errors
    wait_for(lambda: any(e.kind == "departed" for e in probe.events()), 10.0, "a departed event")
    event = next(e for e in probe.events() if e.kind == "departed")
    assert event.detail("quantity") in ("alpha", "A_np") and abs(float(event.detail("value"))) > 13.5
    assert 0.5 < event.time_s < 3.0  # the open-loop divergence takes about a second here
    assert not any(e.kind == "run_complete" for e in probe.events())
    last = max(stamp_ns(m.header.stamp) for m in probe.got(topics.MEASUREMENT))
    assert last <= event.stamp_ns  # nothing measured after the departure


def test_plant_does_not_start_while_a_controller_input_has_no_publisher(ros_env, tmp_path, processes):
    """No command_node: the controller's /afti/reference has no publisher, so no run starts; both say why."""
    for node in ("controller_node", "failure_injector_node"):
        processes.append(start_node(node, ros_env, tmp_path / f"{node}.log", params_file=CASE_FILE))
    params = {"wait_for_nodes": "[controller_node, failure_injector_node]", "startup_timeout_s": "8.0"}
    plant = start_node("plant_node", ros_env, tmp_path / "plant.log", params_file=CASE_FILE, params=params)
    processes.append(plant)
    rc = plant.wait(timeout=60.0)
    text = plant.output()
    assert rc == 1, text
    errors = [line for line in text.splitlines() if "[ERROR]" in line]
    # The plant names what it waited for: only the controller's inputs, everything else was up.
    assert len(errors) == 1 and errors[0].endswith("not up after 8.0 s: controller_node's inputs matched (/afti/ready)")
    assert "event run_start" not in text


def test_plant_survives_a_long_silent_run(ros_env, tmp_path, make_probe, processes):
    probe, rc, output, _ = _plant_silent(ros_env, tmp_path, make_probe, processes, 8.0)
    assert "Traceback" not in output
    assert rc == 0
    stamps = [stamp_ns(m.header.stamp) for m in probe.got(topics.MEASUREMENT)]
    assert stamps == [k * T_NS for k in range(401)]


# -- the failure injector's service and its latched event -----------------------------------------------


def test_failure_injector_service_and_latched_event(ros_env, tmp_path, make_probe, processes):
    probe = make_probe()
    proc = start_node("failure_injector_node", ros_env, tmp_path / "injector.log", params_file=CASE_FILE,
                      params={"failure_time_s": "-1.0"})  # fmt: skip
    processes.append(proc)
    client = probe.node.create_client(Trigger, topics.TRIGGER_SERVICE)
    assert client.wait_for_service(timeout_sec=START_TIMEOUT_S), "trigger service did not appear"

    def call() -> Trigger.Response:
        future = client.call_async(Trigger.Request())
        wait_for(future.done, 10.0, "the trigger response")
        return future.result()

    # wait_for_service sees the request reader; with Fast DDS the response path can still be
    # matching, and the first response is then lost (a known discovery race). The injector
    # answers a repeated request with "already injected": that still proves the first went in.
    first = client.call_async(Trigger.Request())
    if wait_for(first.done, 5.0, "the first trigger response", required=False):
        assert first.result().success, first.result().message
        assert "right_tail_floating" in first.result().message
    else:
        retry = call()
        assert retry.success or "already injected" in retry.message, retry.message

    # A subscriber that joins after the event still gets it (transient_local, depth 1).
    late = probe.subscribe(topics.FAILURE)
    wait_for(lambda: matched(late), 10.0, "the late subscriber to match")
    wait_for(lambda: probe.count(topics.FAILURE) >= 1, 10.0, "the latched failure event")
    (msg,) = probe.got(topics.FAILURE)
    # Lockstep before any tick: the failure is placed at the next sample boundary, t = 0.
    assert FailureEvent.from_msg(msg) == FailureEvent("right_tail_floating", 0.0, "service")
    assert FailureEvent.from_msg(msg).surface == "right_tail"

    second = call()
    assert not second.success
    assert "already" in second.message
    assert probe.count(topics.FAILURE) == 1
    assert proc.poll() is None
