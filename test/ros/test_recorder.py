"""recorder_node in a subprocess, a publisher in this process: no loss, SIGKILL recovery, playback.

Domains 80-89 (one per test). Endpoint matching is awaited, never slept for; the
assertions are on counts and bytes.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest
from recording_support import REPO, ros_env, start_recorder

from afti_fcs.cli import main as recording_main
from afti_fcs.nodes import topics
from afti_fcs.nodes.messages import MEASUREMENT_NAMES, TIMING_NAMES, diagnostic_array, header, joint_state
from afti_fcs.recording.reader import load_run, open_recording

PUBLISHED = (topics.MEASUREMENT, topics.SURFACES, topics.TIMING, topics.EVENTS)


class Publisher:
    """An rclpy node of its own context, on one test domain."""

    def __init__(self, domain_id: int) -> None:
        import rclpy
        from rclpy.node import Node

        self.rclpy = rclpy
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = Node("test_publisher", context=self.context)
        self.pubs = {}

    def add(self, topic) -> None:
        from afti_fcs.recording.reader import message_class

        self.pubs[topic.name] = self.node.create_publisher(message_class(topic.type_name), topic.name, topic.qos)

    def wait_matched(self, timeout_s: float = 20.0) -> None:
        deadline = time.monotonic() + timeout_s
        while any(p.get_subscription_count() < 1 for p in self.pubs.values()):
            assert time.monotonic() < deadline, "recorder did not subscribe"
            time.sleep(0.01)

    def sample(self, k: int) -> None:
        stamp = k * 20_000_000
        self.pubs[topics.MEASUREMENT.name].publish(joint_state(stamp, MEASUREMENT_NAMES, [0.001 * k] * 14))
        self.pubs[topics.SURFACES.name].publish(joint_state(stamp, [f"s{i}" for i in range(7)], [0.0] * 7, [0.0] * 7))
        self.pubs[topics.TIMING.name].publish(joint_state(stamp, TIMING_NAMES, [0.02, 0.001, 0.002, 0.0]))

    def acked(self) -> None:
        for p in self.pubs.values():
            assert p.wait_for_all_acked(self.rclpy.duration.Duration(seconds=10))

    def close(self) -> None:
        self.node.destroy_node()
        self.rclpy.try_shutdown(context=self.context)


def _stop(proc: subprocess.Popen, sig: int) -> tuple[int, str]:
    proc.send_signal(sig)
    try:
        _out, err = proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        _out, err = proc.communicate()
        pytest.fail(f"recorder did not stop on signal {sig}: {err}")
    return proc.returncode, err


@pytest.mark.parametrize(("sig", "n"), [(signal.SIGINT, 1000), (signal.SIGTERM, 200)], ids=["SIGINT-20s", "SIGTERM-4s"])
def test_recorder_keeps_every_message_and_finishes_on_signal(tmp_path, sig, domain, n):
    path = tmp_path / "run.mcap"
    rec = start_recorder(path, domain, "flight_condition:=0.9M", "maneuver:=g_command", "mode:=lockstep")
    pub = Publisher(domain)
    try:
        for t in PUBLISHED + (topics.GAINS, topics.RUN_START):
            pub.add(t)
        pub.pubs[topics.GAINS.name].publish(
            diagnostic_array(0, "afti_fcs/gains", "healthy", {"K0": "[[1.0]]", "case_id": "0.9M_g_command_healthy",
                                                               "effective_stamp_ns": "0", "sampling_time_s": "0.02"})
        )  # fmt: skip
        pub.pubs[topics.RUN_START.name].publish(header(0))
        pub.wait_matched()
        for k in range(n):  # n samples of 50 Hz
            pub.sample(k)
            if k % 40 == 39:  # paced like a lockstep loop: never 50 (the writers' depth) samples ahead
                pub.acked()
        for kind, t in (("failure_applied", 5.0), ("reconfigured", 5.1)):
            pub.pubs[topics.EVENTS.name].publish(diagnostic_array(int(t * 1e9), "afti_fcs/event", kind, {"time_s": t}))
        pub.acked()
        rc, err = _stop(rec, sig)
    finally:
        pub.close()
    assert rc == 0, err
    assert "wrote" in err
    recording = open_recording(path)
    assert recording.finished
    counts = recording.counts()
    assert counts == {topics.MEASUREMENT.name: n, topics.SURFACES.name: n, topics.TIMING.name: n,
                      topics.EVENTS.name: 2, topics.GAINS.name: 1, topics.RUN_START.name: 1}  # fmt: skip
    meta = recording.metadata["afti_fcs"]
    assert meta["flight_condition"] == "0.9M" and meta["healthy.K0"] == "[[1.0]]" and meta["mode"] == "lockstep"
    for m in recording.messages:
        assert m.publish_time_ns <= m.log_time_ns + 1_000_000  # sent before received (same host clock)
    sys.path.insert(0, str(REPO / "test" / "recording"))
    from test_writer import check_rosbag2_conformance, check_rosbags_reads

    check_rosbag2_conformance(path)
    assert check_rosbags_reads(path) == sum(counts.values())
    run = load_run(path)
    assert run.timing["period_s"].size == n
    assert run.event_time("reconfigured") == pytest.approx(5.1)


def test_sigkill_loses_less_than_one_percent_of_older_messages(tmp_path, capsys, domain):
    path = tmp_path / "killed.mcap"
    rec = start_recorder(path, domain, "flush_period_s:=0.25")
    pub = Publisher(domain)
    try:
        for t in PUBLISHED:
            pub.add(t)
        pub.wait_matched()
        sent: list[float] = []  # publish instant of each measurement sample
        k = 0
        start = time.monotonic()
        while time.monotonic() - start < 3.0:  # 3 s at ~100 Hz
            pub.sample(k)
            sent.append(time.monotonic())
            k += 1
            time.sleep(0.01)
        killed_at = time.monotonic()
        rec.send_signal(signal.SIGKILL)
        rec.communicate(timeout=20)
    finally:
        pub.close()
    old = sum(1 for t in sent if t < killed_at - 1.0)
    recording = open_recording(path)
    assert not recording.finished
    got = recording.counts().get(topics.MEASUREMENT.name, 0)
    assert got >= 0.99 * old, f"read back {got} of the {old} samples published > 1 s before the kill"
    # the tools read it and say it was not finished
    assert recording_main(["plot", str(path), "--out", str(tmp_path / "plot")]) == 0
    assert "was not finished" in capsys.readouterr().err


def test_record_play_record_gives_the_same_messages(tmp_path, domain):
    first = tmp_path / "first.mcap"
    rec = start_recorder(first, domain)
    pub = Publisher(domain)
    try:
        for t in PUBLISHED:
            pub.add(t)
        pub.wait_matched()
        for k in range(200):
            pub.sample(k)
            if k % 40 == 39:
                pub.acked()
        pub.acked()
        _stop(rec, signal.SIGINT)
    finally:
        pub.close()
    second = tmp_path / "second.mcap"
    rec = start_recorder(second, domain, f"topics:={[t.name for t in PUBLISHED[:3]]}".replace("'", '"'))
    play = subprocess.run(
        [sys.executable, "-m", "afti_fcs.cli", "play", str(first), "--rate", "4",
         "--wait-for-subscribers", "1"],
        cwd=REPO, env=ros_env(domain), capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert play.returncode == 0, play.stderr
    rc, err = _stop(rec, signal.SIGINT)
    assert rc == 0, err
    a, b = open_recording(first), open_recording(second)
    for topic in (t.name for t in PUBLISHED[:3]):
        assert [m.data for m in a.on(topic)] == [m.data for m in b.on(topic)], topic
