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
from afti_fcs.wire.messages import joint_state, stamp_ns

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


@pytest.mark.graph  # a node in this process: on the test's own domain
def test_the_plant_says_a_late_command_never_acted_and_the_one_before_it_did(ros_environ):
    from afti_fcs.nodes.plant_node import PlantNode

    _init(["flight_condition:=0.9M", "maneuver:=g_command", "mode:=realtime", f"computation_delay_s:={T}",
           "duration_s:=1.0", "use_failure_injector:=false"])  # fmt: skip
    node = None
    try:
        node = PlantNode()
        wall = {"t": 0.0}
        applied = _Capture()
        node.applied_pub = applied
        node.measurement_pub = node.surfaces_pub = node.state_pub = node.clock_pub = _Capture()
        node.started, node.run_start_ns = True, 0
        node._wall_run_time_s = lambda: wall["t"]
        node.get_clock = lambda: WallClock(wall)
        sent = []
        for k in range(1, 10):
            wall["t"] = k * T + 1e-4
            node._realtime_sample()
            # 3 ms after the sample; frame 5's 25 ms after, 5 ms past its instant.
            wall["t"] = k * T + (0.025 if k == LATE_FRAME else 0.003)
            command = np.radians(np.full(len(SURFACE_NAMES), 0.5 * k))
            sent.append(command)
            node._on_command(joint_state(k * T_NS, SURFACE_NAMES, command))
        records = [deserialize_message(m, JointState) for m in applied.sent]
        assert [stamp_ns(r.header.stamp) for r in records] == [k * T_NS for k in range(1, 10)]
        assert all(r.header.frame_id == topics.APPLIED_COMMAND.frame_id for r in records)
        for k, record in zip(range(1, 10), records):
            acting = sent[k - 2] if k == LATE_FRAME else sent[k - 1]  # the late one: the command before it
            np.testing.assert_array_equal(record.position, acting)
        assert node.schedule.overruns == 1  # the plant's own count says the same
    finally:
        if node is not None:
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
