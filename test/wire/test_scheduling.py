"""SCHED_FIFO for every thread of a node's process (in a child process), and the PM QoS wake-up latency hold."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from afti_fcs.wire.scheduling import CPU_DMA_LATENCY, WakeupLatencyHold

CHILD = """
import json, os, sys, threading, time
from pathlib import Path
from afti_fcs.wire.scheduling import set_realtime_priority
stop = threading.Event()
early = threading.Thread(target=stop.wait)  # exists before the call, as the DDS threads do
early.start()
refused = set_realtime_priority(int(sys.argv[1]))
late = threading.Thread(target=stop.wait)  # created after: inherits from its creator
late.start()
time.sleep(0.05)
tids = [int(t.name) for t in Path("/proc/self/task").iterdir()]
policies = {tid: [os.sched_getscheduler(tid), os.sched_getparam(tid).sched_priority] for tid in tids}
stop.set()
print(json.dumps({"refused": refused, "policies": list(policies.values()), "fifo": os.SCHED_FIFO}))
"""


def _child(priority: int) -> dict:
    out = subprocess.run([sys.executable, "-c", CHILD, str(priority)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def test_every_thread_runs_fifo_or_the_reason_is_given():
    got = _child(20)
    assert len(got["policies"]) == 3  # main, early, late
    if got["refused"] is None:
        assert all(policy == [got["fifo"], 20] for policy in got["policies"]), got
    else:  # an unprivileged machine: one line saying what is needed, and nothing changed
        assert "CAP_SYS_NICE" in got["refused"] and "\n" not in got["refused"]
        assert all(policy[0] != got["fifo"] for policy in got["policies"])


def test_zero_leaves_the_scheduler_alone():
    got = _child(0)
    assert got["refused"] is None
    assert all(policy[0] != got["fifo"] for policy in got["policies"])


def _cpu_latency_target_us() -> int:
    with open(CPU_DMA_LATENCY, "rb") as f:  # the kernel's aggregate of every request, an s32
        return int.from_bytes(f.read(4), "little", signed=True)


@pytest.mark.skipif(not CPU_DMA_LATENCY.exists() or os.geteuid() != 0, reason="PM QoS needs the device and root")
def test_the_wakeup_latency_request_stands_while_held_and_goes_with_its_release():
    before = _cpu_latency_target_us()
    hold = WakeupLatencyHold(0)
    try:
        assert hold.held and hold.refused is None
        assert _cpu_latency_target_us() == 0
    finally:
        hold.release()
    assert not hold.held
    assert _cpu_latency_target_us() == before


def test_a_refused_request_says_why(monkeypatch, tmp_path):
    monkeypatch.setattr("afti_fcs.wire.scheduling.CPU_DMA_LATENCY", tmp_path / "no_such_device")
    hold = WakeupLatencyHold(0)
    assert not hold.held and "does not exist" in hold.refused


NODE_CHILD = """
import json, os, sys
import rclpy
from afti_fcs.nodes.command_node import CommandNode
rclpy.init(args=["--ros-args", "-p", "mode:=lockstep", "-p", "use_sim_time:=true",
                 "-p", "flight_condition:=0.9M", "-p", "maneuver:=g_command", "-p", "realtime_priority:=15"])
node = CommandNode()
print(json.dumps({"policy": os.sched_getscheduler(0), "priority": os.sched_getparam(0).sched_priority,
                  "fifo": os.SCHED_FIFO}))
node.destroy_node()
rclpy.shutdown()
"""


@pytest.mark.graph  # an rclpy context on the test's domain
@pytest.mark.skipif(os.geteuid() != 0, reason="SCHED_FIFO needs root (or CAP_SYS_NICE)")
def test_a_lockstep_node_with_a_realtime_priority_runs_on_sched_fifo(ros_env):
    # Lockstep too (it speeds the run: docs/time_and_scheduling.md); before, the priority was real time only.
    out = subprocess.run([sys.executable, "-c", NODE_CHILD], capture_output=True, text=True, env=ros_env, timeout=60)
    assert out.returncode == 0, out.stderr[-2000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["policy"] == got["fifo"] and got["priority"] == 15
