"""The output wrap-around in real time: the plant says which command acts, and fdi_node reads it there.

With a computation delay d > 0 a command that comes after its instant (stamp + d)
never acts: the plant keeps the previous one (an overrun). A detector that took
every command as sent would expect the surfaces to move where they did not, and
with surface sensors a healthy surface would look failed. So the plant publishes
on /afti/applied_command what acts from each instant, and fdi_node reads its
commands there. A PlantNode and an FdiNode are built in this process and driven
by hand; no DDS traffic leaves it (nothing subscribes).
"""

from __future__ import annotations

import numpy as np
import pytest
import rclpy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from support.clocks import WallClock

from afti_fcs.core.units import SURFACE_NAMES
from afti_fcs.wire import topics
from afti_fcs.wire.messages import MEASUREMENT_NAMES, joint_state, stamp_ns

T = 0.02
T_NS = 20_000_000
LATE_FRAME = 5


class _Capture:
    def __init__(self) -> None:
        self.sent: list = []

    def publish(self, msg) -> None:
        self.sent.append(msg)


def _init(params: list[str]) -> None:
    rclpy.init(args=["--ros-args", *[arg for p in params for arg in ("-p", p)]])


def _fly_plant(events: list[tuple[float, int | None]], extra: tuple[str, ...] = ()) -> tuple[list, list, object]:
    """(applied records, commands sent by sample, the plant) of a real-time plant at d = T driven by ``events``.

    Each event is (wall time s, sample index of the command arriving then, or None: the sampling timer).
    """
    from afti_fcs.nodes.plant_node import PlantNode

    _init(["flight_condition:=0.9M", "maneuver:=g_command", "mode:=realtime", f"computation_delay_s:={T}",
           "duration_s:=1.0", "use_failure_injector:=false", *extra])  # fmt: skip
    node = PlantNode()
    wall = {"t": 0.0}
    applied = _Capture()
    node.applied_pub = applied
    node.measurement_pub = node.surfaces_pub = node.state_pub = node.clock_pub = _Capture()
    node.started, node.run_start_ns = True, 0
    node._wall_run_time_s = lambda: wall["t"]
    WallClock(wall).stand_in_for(node)
    sent = {}
    for t, k in sorted(events, key=lambda e: e[0]):
        wall["t"] = t
        if k is None:
            node._realtime_sample()
        else:
            sent[k] = np.radians(np.full(len(SURFACE_NAMES), 0.5 * (k + 1)))
            node._on_command(joint_state(k * T_NS, SURFACE_NAMES, sent[k]))
    return [deserialize_message(m, JointState) for m in applied.sent], sent, node


def _frames(n: int) -> list[tuple[float, None]]:
    return [(k * T + 1e-4, None) for k in range(1, n + 1)]


@pytest.mark.graph  # a node in this process: on the test's own domain
def test_the_plant_says_a_late_command_never_acted_and_the_one_before_it_did(ros_environ):
    # Each command 3 ms after its sample; sample 5's at 0.121 s, 1 ms past its instant and frame 6.
    commands = [(k * T + (0.021 if k == LATE_FRAME else 0.003), k) for k in range(10)]
    try:
        records, sent, node = _fly_plant(_frames(10) + commands)
        # At each frame k the command acting from t_k-1 + d = t_k: sample k-1's, stamped as it.
        assert [stamp_ns(r.header.stamp) for r in records] == [k * T_NS for k in range(10)]
        assert all(r.header.frame_id == topics.APPLIED_COMMAND.frame_id for r in records)
        for k, record in enumerate(records):
            acting = sent[k - 1] if k == LATE_FRAME else sent[k]  # the late one: the command before it
            np.testing.assert_array_equal(record.position, acting)
        assert node.schedule.overruns == 1  # the plant's own count says the same
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


@pytest.mark.graph
def test_once_the_plant_gives_up_on_a_silent_controller_the_fallback_is_what_acts(ros_environ):
    """No command after sample 3: after command_timeout_s the plant commands the trim (neutral)."""
    commands = [(k * T + 0.003, k) for k in range(4)]
    extra = ("command_timeout_s:=0.05", "timeout_action:=neutral")
    try:
        records, sent, node = _fly_plant(_frames(12) + commands, extra)
        values = [np.array(r.position) for r in records]
        for k in range(4):
            np.testing.assert_array_equal(values[k], sent[k])
        held = [np.array_equal(v, sent[3]) for v in values[4:]]
        trim = [not np.any(v) for v in values[4:]]
        assert held[0] and trim[-1]  # the last command held at first, the trim once the timeout acts
        assert all(h or z for h, z in zip(held, trim)) and trim.index(True) == held.index(False)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


@pytest.mark.graph
@pytest.mark.parametrize(
    ("mode", "delay_s", "reads"),
    [("realtime", T, topics.APPLIED_COMMAND), ("realtime", 0.0, topics.ACTUATOR_COMMAND),
     ("lockstep", T, topics.ACTUATOR_COMMAND)],
    ids=["realtime-delay", "realtime-on-arrival", "lockstep"],
)  # fmt: skip
def test_fdi_node_reads_its_commands_where_they_may_not_all_act(ros_environ, mode, delay_s, reads):
    """Only in real time with d > 0 may a command not act: there the wrap-around; else the command itself
    (d = 0: each acts as it arrives; lockstep: the plant waits for each)."""
    from afti_fcs.nodes.fdi_node import FdiNode

    _init(["flight_condition:=0.9M", "maneuver:=g_command", f"mode:={mode}", f"computation_delay_s:={delay_s}",
           f"use_sim_time:={str(mode == 'lockstep').lower()}"])  # fmt: skip
    node = None
    try:
        node = FdiNode()
        assert reads.name in node.subscriptions_in
        other = ({topics.APPLIED_COMMAND.name, topics.ACTUATOR_COMMAND.name} - {reads.name}).pop()
        assert other not in node.subscriptions_in
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


class _Logger:
    def __init__(self) -> None:
        self.errors: list[str] = []

    def error(self, text: str, **_) -> None:
        self.errors.append(text)

    def __getattr__(self, name):  # info, warning: not looked at
        return lambda *a, **k: None


@pytest.mark.graph
def test_a_detector_waiting_for_applied_commands_a_plant_does_not_send_says_why(ros_environ):
    """fdi_node at d = T reads /afti/applied_command; a plant at d = 0 sends none: after 1 s of measurements
    the detector names the parameter, once per 5 s."""
    from afti_fcs.nodes.fdi_node import COMMANDS_MISSING_SAMPLES, FdiNode

    _init(["flight_condition:=0.9M", "maneuver:=g_command", "mode:=realtime", f"computation_delay_s:={T}"])
    node = None
    try:
        node = FdiNode()
        node.run_start_ns = 0
        logger = _Logger()
        node.get_logger = lambda: logger
        for k in range(COMMANDS_MISSING_SAMPLES + 1):
            node._on_measurement(joint_state(k * T_NS, MEASUREMENT_NAMES, np.zeros(len(MEASUREMENT_NAMES))))
        assert len(logger.errors) == 1
        assert topics.APPLIED_COMMAND.name in logger.errors[0] and "computation_delay_s" in logger.errors[0]
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
