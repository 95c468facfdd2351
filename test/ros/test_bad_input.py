"""Real node processes fed bad configuration and bad messages: one clear line, or carry on.

Start-up errors must end the process with status 2 and one ``<node>: error:``
line naming the parameter (afti_fcs/nodes/startup.py), never a traceback. At
run time a bad message is rejected, the last valid value is used, and the
node keeps running. Endpoint matching and conditions are awaited with a
timeout, never slept for; assertions are on counts and values.
"""

from __future__ import annotations

import fcntl
import math
import os
import signal
import subprocess
import sys
import threading
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from pathlib import Path

import domain_coordinator
import numpy as np
import pytest
import rclpy
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from afti_fcs.core.cases import load_case
from afti_fcs.core.controller import ReconfigurableController
from afti_fcs.core.indices import ModelKind
from afti_fcs.core.runs import design_case
from afti_fcs.core.units import OUTPUT_NAMES
from afti_fcs.dds_shm import clean_orphaned_segments
from afti_fcs.nodes import topics
from afti_fcs.nodes.messages import MEASUREMENT_NAMES, joint_state, stamp_ns, status_values

REPO = Path(__file__).resolve().parents[2]
CASE_FILE = REPO / "config" / "params" / "cases" / "0.9M_g_command_healthy.yaml"
BIN = Path(sys.executable).parent
T_NS = 20_000_000  # T = 0.02 s (Table 5-1)
START_TIMEOUT_S = 60.0  # generous: two CPUs, other tests may run at the same time

# Thesis -> SI factors written out (1 ft = 0.3048 m, 1 g = 32.2 ft/s^2): outputs u, a_np, q, a_yp, p, r,
# then the state rates of theta, u, alpha, q, phi, beta, p, r.
G_SI = 32.2 * 0.3048
OUTPUT_SI = np.array([0.3048, G_SI, 1.0, G_SI, 1.0, 1.0])
RATE_SI = np.array([1.0, 0.3048, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])


def _env(domain_id: int, **extra: str) -> dict[str, str]:
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", PYTHONUNBUFFERED="1")
    env.pop("ROS_SECURITY_ENABLE", None)
    env.update(extra)
    return env


def _start(node: str, params: Path, env: dict[str, str], log: Path, **overrides: str) -> subprocess.Popen:
    argv = [str(BIN / node), "--ros-args", "--params-file", str(params)]
    for key, value in overrides.items():
        argv += ["-p", f"{key}:={value}"]
    with open(log, "w", encoding="utf-8") as err:
        return subprocess.Popen(argv, env=env, stdout=subprocess.DEVNULL, stderr=err)


def _stop(proc: subprocess.Popen) -> int:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            return proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
    return proc.wait(timeout=15)


def _params_file(path: Path, node: str, edit: Callable[[dict], None]) -> Path:
    data = yaml.safe_load(CASE_FILE.read_text(encoding="utf-8"))
    edit(data[node]["ros__parameters"])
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


def _segments(maneuvers: list[str]) -> Callable[[dict], None]:
    def edit(params: dict) -> None:
        params["segments"] = {"maneuvers": maneuvers}

    return edit


def _no_change(params: dict) -> None:
    pass


def _wait(predicate: Callable[[], bool], timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not predicate():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.01)


class Probe:
    """An rclpy node of its own context on the test's domain, spun in a background thread."""

    def __init__(self, domain_id: int, name: str = "test_probe") -> None:
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        os.environ.pop("ROS_SECURITY_ENABLE", None)
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = Node(name, context=self.context)
        self.lock = threading.Lock()
        self.messages: dict[str, list] = defaultdict(list)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self) -> None:
        while self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.02)
            except Exception:  # the context was shut down under us
                break

    def subscribe(self, topic: topics.Topic, msg_type, key: str | None = None):
        key = key or topic.name

        def store(msg) -> None:
            with self.lock:
                self.messages[key].append(msg)

        return self.node.create_subscription(msg_type, topic.name, store, topic.qos)

    def got(self, key: str) -> list:
        with self.lock:
            return list(self.messages[key])

    def events(self, key: str = topics.EVENTS.name) -> list[tuple[str, dict[str, str]]]:
        return [(m.status[0].message, status_values(m)) for m in self.got(key)]

    def close(self) -> None:
        self.context.try_shutdown()
        self.thread.join(timeout=5)
        self.node.destroy_node()


@pytest.fixture
def probes() -> Iterator[list[Probe]]:
    made: list[Probe] = []
    yield made
    for p in made:
        p.close()


@pytest.fixture
def processes() -> Iterator[list[subprocess.Popen]]:
    started: list[subprocess.Popen] = []
    yield started
    for p in started:
        _stop(p)
    clean_orphaned_segments()


# -- start-up errors --------------------------------------------------------------------------------------
# (id, node, edit of that node's block, environment, what the error line must name)
BAD_CONFIG = [
    ("controller_wrong_type", "controller_node", _set("sampling_time_s", "fast"), {}, "'sampling_time_s'"),
    ("controller_missing_key", "controller_node", _drop("flight_condition"), {}, "'flight_condition'"),
    ("controller_unknown_fc", "controller_node", _set("flight_condition", "2.0M"), {}, "'flight_condition'"),
    ("controller_unknown_maneuver", "controller_node", _set("maneuver", "barrel_roll"), {}, "'maneuver'"),
    ("controller_out_of_range", "controller_node", _set("detection_delay_s", -1.0), {}, "'detection_delay_s'"),
    ("plant_wrong_type", "plant_node", _set("sampling_time_s", "fast"), {}, "'sampling_time_s'"),
    ("plant_missing_key", "plant_node", _drop("flight_condition"), {}, "'flight_condition'"),
    ("plant_unknown_fc", "plant_node", _set("flight_condition", "2.0M"), {}, "'flight_condition'"),
    ("plant_unknown_maneuver", "plant_node", _set("maneuver", "barrel_roll"), {}, "'maneuver'"),
    ("command_unknown_maneuver", "command_node", _set("maneuver", "barrel_roll"), {}, "'maneuver'"),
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
    """Every BAD_CONFIG process started at once (they are independent), with its exit and stderr.

    Started together to keep the module's wall time down; one domain from
    domain_coordinator for all of them, since none of them gets to talk.
    """
    tmp = tmp_path_factory.mktemp("bad_config")
    results: dict[str, tuple[int | None, str]] = {}
    with domain_coordinator.domain_id() as domain_id:
        running = []
        for case_id, node, edit, extra_env, _ in BAD_CONFIG:
            params = _params_file(tmp / f"{case_id}.yaml", node, edit)
            log = tmp / f"{case_id}.log"
            running.append((case_id, _start(node, params, _env(domain_id, **extra_env), log), log))
        for case_id, proc, log in running:
            try:
                rc = proc.wait(timeout=START_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
                rc = None  # still running: the test reports it
            results[case_id] = (rc, log.read_text(encoding="utf-8", errors="replace"))
    clean_orphaned_segments()
    yield results


@pytest.mark.parametrize(
    ("case_id", "node", "named"), [(c[0], c[1], c[4]) for c in BAD_CONFIG], ids=[c[0] for c in BAD_CONFIG]
)
def test_bad_start_is_one_line_and_status_2(bad_starts, case_id, node, named):
    rc, stderr = bad_starts[case_id]
    assert rc == 2, f"exit status {rc}; stderr:\n{stderr}"
    errors = [line for line in stderr.splitlines() if line.startswith(f"{node}: error:")]
    assert len(errors) == 1, stderr
    assert named in errors[0]
    assert "Traceback" not in stderr
    if case_id.endswith("_security"):
        assert "security" in errors[0].lower()


# -- the controller rejects bad samples and keeps its last valid value ------------------------------------


def _case_controller() -> ReconfigurableController:
    # The node's objects for 0.9M g_command healthy (Table 5-1), reconfiguration on with the Table 5-2 design.
    healthy = design_case(load_case("0.9M", "g_command", ModelKind.HEALTHY)).gains
    failed = design_case(load_case("0.9M", "g_command", ModelKind.FAILED)).gains
    return ReconfigurableController(healthy, failed_gains=failed)


def test_controller_rejects_nan_and_wrong_length(domain, tmp_path, probes, processes):
    probe = Probe(domain)
    probes.append(probe)
    meas_pub = probe.node.create_publisher(JointState, topics.MEASUREMENT.name, topics.MEASUREMENT.qos)
    ref_pub = probe.node.create_publisher(JointState, topics.REFERENCE.name, topics.REFERENCE.qos)
    command_sub = probe.subscribe(topics.ACTUATOR_COMMAND, JointState)
    probe.subscribe(topics.EVENTS, DiagnosticArray)
    probe.subscribe(topics.DIAGNOSTICS, DiagnosticArray)
    proc = _start("controller_node", CASE_FILE, _env(domain), tmp_path / "controller.log", use_failure_injector="false")
    processes.append(proc)
    _wait(
        lambda: (
            meas_pub.get_subscription_count() >= 1
            and ref_pub.get_subscription_count() >= 1
            and command_sub.get_publisher_count() >= 1
        ),
        START_TIMEOUT_S,
        "controller_node to match",
    )

    # Thesis units: y (ft/s, g, rad/s), x1_dot, v; small, deterministic, non-zero.
    rng = np.random.default_rng(1984)
    y = [rng.normal(size=6) * 0.01 for _ in range(4)]
    x1dot = [rng.normal(size=8) * 0.001 for _ in range(4)]
    v = [np.array([0.0, 9.0, 0.3105, 0.0, 0.0, 0.0]) * min(k / 20.0, 1.0) + 0.001 * k for k in range(4)]
    for k in range(4):
        meas = np.concatenate([y[k] * OUTPUT_SI, x1dot[k] * RATE_SI])
        if k == 2:
            meas[1] = math.nan
        ref = v[k] * OUTPUT_SI
        ref_names = OUTPUT_NAMES
        if k == 3:
            ref, ref_names = ref[:5], OUTPUT_NAMES[:5]
        meas_pub.publish(joint_state(k * T_NS, MEASUREMENT_NAMES, meas))
        ref_pub.publish(joint_state(k * T_NS, ref_names, ref))

    _wait(lambda: len(probe.got(topics.ACTUATOR_COMMAND.name)) >= 4, 30.0, "four commands")
    commands = probe.got(topics.ACTUATOR_COMMAND.name)
    assert [stamp_ns(m.header.stamp) for m in commands] == [k * T_NS for k in range(4)]

    # Expected: the same law, fed the last valid measurement at k = 2 and the last valid reference at k = 3.
    law = _case_controller()
    inputs = [(v[0], y[0], x1dot[0]), (v[1], y[1], x1dot[1]), (v[2], y[1], x1dot[1]), (v[2], y[3], x1dot[3])]
    for k, (msg, (vk, yk, xk)) in enumerate(zip(commands, inputs)):
        want = law.sample(k * 0.02, vk, yk, xk).command
        # SI round trip of the inputs (x 0.3048 x 32.2 and back): a few ulp, amplified by K0/T ~ 50.
        np.testing.assert_allclose(msg.position, want, rtol=1e-9, atol=1e-12, err_msg=f"sample {k}")

    _wait(lambda: sum(kind == "input_rejected" for kind, _ in probe.events()) >= 2, 30.0, "two input_rejected events")
    rejected = [values for kind, values in probe.events() if kind == "input_rejected"]
    assert len(rejected) == 2
    assert topics.MEASUREMENT.name in rejected[0]["reason"] and "a_np" in rejected[0]["reason"]
    assert topics.REFERENCE.name in rejected[1]["reason"]

    def diagnosed() -> bool:
        statuses = [status_values(m) for m in probe.got(topics.DIAGNOSTICS.name) if m.status]
        return any(s.get("rejected_messages") == "2" and s.get("samples") == "4" for s in statuses)

    _wait(diagnosed, 10.0, "controller diagnostics counting 2 rejections and 4 samples")
    assert proc.poll() is None, "the controller must keep running"
    assert _stop(proc) == 0


# -- the plant with a silent controller ---------------------------------------------------------------


def _plant_silent(domain, tmp_path, probes, processes, duration_s: float):
    probe = Probe(domain)
    probes.append(probe)
    probe.subscribe(topics.EVENTS, DiagnosticArray)
    probe.subscribe(topics.DIAGNOSTICS, DiagnosticArray)
    proc = _start(
        "plant_node",
        CASE_FILE,
        _env(domain),
        tmp_path / "plant.log",
        wait_for_nodes="[test_probe]",
        use_failure_injector="false",
        lockstep_wait_s="0.2",
        command_timeout_s="0.1",
        duration_s=str(duration_s),
    )
    processes.append(proc)

    def plant_diagnostics() -> list[dict[str, str]]:
        return [
            status_values(m)
            for m in probe.got(topics.DIAGNOSTICS.name)
            if m.status and m.status[0].name == "afti_fcs/plant_node"
        ]

    # The run starts once the measurement has a subscriber: hold it back until the plant's first 1 Hz
    # diagnostics arrived, so at least one is heard before the (short) run ends.
    _wait(lambda: bool(plant_diagnostics()), START_TIMEOUT_S, "plant diagnostics")
    probe.subscribe(topics.MEASUREMENT, JointState)
    try:
        rc = proc.wait(timeout=60.0)
    except subprocess.TimeoutExpired:
        rc = None
    stderr = (tmp_path / "plant.log").read_text(encoding="utf-8", errors="replace")
    return probe, rc, stderr, plant_diagnostics()


def test_plant_flies_on_with_a_silent_controller(domain, tmp_path, probes, processes):
    probe, rc, stderr, diagnostics = _plant_silent(domain, tmp_path, probes, processes, 1.0)
    assert rc == 0, stderr
    assert "Traceback" not in stderr
    _wait(lambda: any(kind == "run_complete" for kind, _ in probe.events()), 10.0, "run_complete")
    events = dict(probe.events())
    assert events["command_timeout"]["action"] == "neutral"
    assert float(events["command_timeout"]["last_command_s"]) == 0.0
    # First sample past command_timeout_s = 0.1 s without a command: t = 0.12 s (k = 6).
    assert float(events["command_timeout"]["time_s"]) == pytest.approx(0.12, abs=1e-9)
    # duration 1.0 s at T = 0.02 s: samples k = 0..50, each measured once.
    stamps = [stamp_ns(m.header.stamp) for m in probe.got(topics.MEASUREMENT.name)]
    assert stamps == [k * T_NS for k in range(51)]
    assert all("controller_silent" in d for d in diagnostics)
    # The plant publishes a status the moment it declares the controller silent.
    assert any(d["controller_silent"] == "True" for d in diagnostics)


def test_plant_does_not_start_while_a_controller_input_has_no_publisher(domain, tmp_path, processes):
    """No command_node: the controller's /afti/reference has no publisher, so no run starts; both say why."""
    env = _env(domain)
    controller = _start("controller_node", CASE_FILE, env, tmp_path / "controller.log")
    injector = _start("failure_injector_node", CASE_FILE, env, tmp_path / "injector.log")
    plant = _start(
        "plant_node",
        CASE_FILE,
        env,
        tmp_path / "plant.log",
        wait_for_nodes="[controller_node, failure_injector_node]",
        startup_timeout_s="8.0",
    )
    processes.extend([controller, injector, plant])
    rc = plant.wait(timeout=60.0)
    text = (tmp_path / "plant.log").read_text(encoding="utf-8")
    assert rc == 1, text
    errors = [line for line in text.splitlines() if "[ERROR]" in line]
    # The plant names what it waited for: only the controller's inputs, everything else was up.
    assert len(errors) == 1 and errors[0].endswith("not up after 8.0 s: controller_node's inputs matched (/afti/ready)")
    assert "event run_start" not in text


def test_plant_survives_a_long_silent_run(domain, tmp_path, probes, processes):
    probe, rc, stderr, _ = _plant_silent(domain, tmp_path, probes, processes, 8.0)
    assert "Traceback" not in stderr
    assert rc == 0
    stamps = [stamp_ns(m.header.stamp) for m in probe.got(topics.MEASUREMENT.name)]
    assert stamps == [k * T_NS for k in range(401)]


# -- the failure injector's service and its latched event -----------------------------------------------


def test_failure_injector_service_and_latched_event(domain, tmp_path, probes, processes):
    probe = Probe(domain)
    probes.append(probe)
    proc = _start("failure_injector_node", CASE_FILE, _env(domain), tmp_path / "injector.log", failure_time_s="-1.0")
    processes.append(proc)
    client = probe.node.create_client(Trigger, topics.TRIGGER_SERVICE)
    assert client.wait_for_service(timeout_sec=START_TIMEOUT_S), "trigger service did not appear"

    def call() -> Trigger.Response:
        future = client.call_async(Trigger.Request())
        _wait(future.done, 10.0, "the trigger response")
        return future.result()

    # wait_for_service sees the request reader; with Fast DDS the response path can still be
    # matching, and the first response is then lost (a known discovery race). The injector
    # answers a repeated request with "already injected": that still proves the first went in.
    first = client.call_async(Trigger.Request())
    deadline = time.monotonic() + 5.0
    while not first.done() and time.monotonic() < deadline:
        time.sleep(0.02)
    if first.done():
        assert first.result().success, first.result().message
        assert "right_tail_floating" in first.result().message
    else:
        retry = call()
        assert retry.success or "already injected" in retry.message, retry.message

    # A subscriber that joins after the event still gets it (transient_local, depth 1).
    late = probe.subscribe(topics.FAILURE, DiagnosticArray)
    _wait(lambda: late.get_publisher_count() >= 1, 10.0, "the late subscriber to match")
    _wait(lambda: len(probe.got(topics.FAILURE.name)) >= 1, 10.0, "the latched failure event")
    (event,) = probe.got(topics.FAILURE.name)
    values = status_values(event)
    assert values["failed"] == "true"
    assert values["failure_type"] == "right_tail_floating"
    assert values["surface"] == "right_tail"
    assert values["source"] == "service"
    # Lockstep before any tick: the failure is placed at the next sample boundary, t = 0.
    assert float(values["failure_time_s"]) == 0.0

    second = call()
    assert not second.success
    assert "already" in second.message
    assert len(probe.got(topics.FAILURE.name)) == 1
    assert proc.poll() is None


# -- SIGKILL leaves Fast DDS files behind; clean_orphaned_segments removes only those ---------------------

SHM = Path("/dev/shm")


def _shm_files_of(pid: int) -> set[Path]:
    """The Fast DDS files under /dev/shm process ``pid`` has open or mapped."""
    found: set[Path] = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = Path(os.readlink(fd))
        except OSError:
            continue
        if target.parent == SHM and "fastrtps_" in target.name:
            found.add(target)
    for line in Path(f"/proc/{pid}/maps").read_text().splitlines():
        parts = line.split(maxsplit=5)
        if len(parts) == 6 and parts[5].startswith("/dev/shm/fastrtps_") and not parts[5].endswith("(deleted)"):
            found.add(Path(parts[5]))
    return found


def _held(lock_file: Path) -> bool:
    fd = os.open(lock_file, os.O_RDWR)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return True
    else:
        fcntl.flock(fd, fcntl.LOCK_UN)
        return False
    finally:
        os.close(fd)


def test_sigkill_leaves_segments_that_the_cleaner_removes(domain, tmp_path, probes, processes):
    probe = Probe(domain)
    probes.append(probe)
    probe.subscribe(topics.DIAGNOSTICS, DiagnosticArray)
    own = _shm_files_of(os.getpid())
    proc = _start("failure_injector_node", CASE_FILE, _env(domain), tmp_path / "injector.log", failure_time_s="-1.0")
    processes.append(proc)
    _wait(
        lambda: any(
            m.status and m.status[0].name == "afti_fcs/failure_injector_node"
            for m in probe.got(topics.DIAGNOSTICS.name)
        ),
        START_TIMEOUT_S,
        "the injector's /diagnostics",
    )
    theirs = _shm_files_of(proc.pid) - own
    locks = {p for p in theirs if p.name.endswith("_el")}
    assert locks, f"no Fast DDS lock file open in the node: {sorted(theirs)}"
    assert all(_held(p) for p in locks)

    proc.send_signal(signal.SIGKILL)
    assert proc.wait(timeout=10) == -signal.SIGKILL
    segments = {p.with_name(p.name.removesuffix("_el")) for p in locks}
    assert all(p.exists() for p in locks | segments), "SIGKILL should leave the segment files behind"
    assert not any(_held(p) for p in locks)

    # What this (live) process holds: its participant's and its listening ports' lock files.
    live_locks = {p for p in _shm_files_of(os.getpid()) if p.name.endswith("_el") and p.exists() and _held(p)}
    live = live_locks | {p.with_name(p.name.removesuffix("_el")) for p in live_locks}
    assert live_locks

    removed = set(clean_orphaned_segments())
    assert locks | segments <= removed
    assert not any(p.exists() for p in locks | segments)
    assert not (removed & live)
    assert all(p.exists() for p in live)
