"""recorder_node in a subprocess, a publisher in this process: no loss, SIGKILL recovery, playback, full disk.

Each test on a domain of its own (the ``domain`` fixture, from domain_coordinator).
Endpoint matching is awaited, never slept for; the assertions are on counts and bytes.
"""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
import rclpy
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.serialization import serialize_message
from rosbags.highlevel import AnyReader
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from support.process import PARAMS, REPO, NodeProcess, matched, start_node, wait_for
from support.recordings import check_rosbag2_conformance, check_rosbags_reads

from afti_fcs.cli.main import main as recording_main
from afti_fcs.core.errors import ConfigError
from afti_fcs.graph.demo import recorded_graph
from afti_fcs.graph.launcher import node_command
from afti_fcs.nodes import recorder_node
from afti_fcs.nodes.recorder_node import RecorderNode
from afti_fcs.recording.reader import open_recording
from afti_fcs.recording.repair import recover
from afti_fcs.recording.runs import load_run
from afti_fcs.wire import topics
from afti_fcs.wire.lockstep import TICK_NAMES, tick_position
from afti_fcs.wire.messages import MEASUREMENT_NAMES, TIMING_NAMES, cdr_stamp_ns, header, joint_state, stamp_ns
from afti_fcs.wire.records import EventKind, FailureEvent, GainSet, RunEvent
from afti_fcs.wire.sender_identified import SenderIdentifiedSubscription, TakenInfo

pytestmark = pytest.mark.graph

PUBLISHED = (topics.MEASUREMENT, topics.SURFACES, topics.TIMING, topics.EVENTS)
GAINS = GainSet(
    model="healthy", flight_condition="0.9M", maneuver="g_command", failure_type="right_tail_floating",
    K0=np.array([[1.0]]), K1=np.array([[0.0]]), M=np.array([[1.0]]), alpha_bar=1.0, epsilon=1.0, sigma=(1.0,),
    sampling_time_s=0.02, integrator_policy="keep", detection_delay_s=0.0, effective_stamp_ns=0, reason="start-up",
)  # fmt: skip
"""A (made-up, 1 x 1) gain set: the recorder keeps what it hears, not what a design would give."""


def _start_recorder(env: dict[str, str], tmp_path, path, **params: str):
    params = {"output_path": str(path), **params}
    return start_node("recorder_node", env, tmp_path / f"recorder_{path.stem}.log", params=params)


def _stand_ins(make_probe, published) -> tuple[dict, list]:
    """Publishers of ``published`` by name, each from a probe named as its topic's publisher, and the probes.

    A stand-in plant (and controller, for the controller's topics; the plant sends the events): the recorder
    keeps anyone else's messages apart (keep_intruders_apart).
    """
    probes: dict[str, object] = {}
    pubs = {}
    for topic in published:
        producer = topics.PLANT_NODE if topic is topics.EVENTS else topic.publisher
        if producer not in probes:
            probes[producer] = make_probe(producer)
        pubs[topic.name] = probes[producer].publisher(topic)
    return pubs, list(probes.values())


def _sample(pubs: dict, k: int) -> None:
    stamp = k * 20_000_000
    pubs[topics.MEASUREMENT.name].publish(joint_state(stamp, MEASUREMENT_NAMES, [0.001 * k] * 14))
    pubs[topics.SURFACES.name].publish(joint_state(stamp, [f"s{i}" for i in range(7)], [0.0] * 7, [0.0] * 7))
    pubs[topics.TIMING.name].publish(joint_state(stamp, TIMING_NAMES, [0.02, 0.001, 0.002, 0.0]))


def _acked(pubs: dict) -> None:
    for p in pubs.values():
        assert p.wait_for_all_acked(Duration(seconds=10))


def _stop(proc, sig: int) -> tuple[int, str]:
    rc = proc.stop(sig, timeout_s=20)
    if rc is None:
        pytest.fail(f"recorder did not stop on signal {sig}: {proc.output()}")
    return rc, proc.output()


@pytest.mark.parametrize(
    ("sig", "n", "executor"),
    [(signal.SIGINT, 1000, "events"), (signal.SIGTERM, 200, "single_threaded")],
    ids=["SIGINT-20s-events", "SIGTERM-4s-single_threaded"],
)
def test_recorder_keeps_every_message_and_finishes_on_signal(
    tmp_path, sig, ros_env, make_probe, processes, n, executor
):
    path = tmp_path / "run.mcap"
    rec = _start_recorder(ros_env, tmp_path, path, flight_condition="0.9M", maneuver="g_command", mode="lockstep",
                          executor=executor)  # fmt: skip
    processes.append(rec)
    pubs, _probes = _stand_ins(make_probe, PUBLISHED + (topics.GAINS, topics.RUN_START))
    pubs[topics.GAINS.name].publish(GAINS.to_msg())
    pubs[topics.RUN_START.name].publish(header(0))
    wait_for(lambda: matched(*pubs.values()), 20.0, "the recorder to subscribe", process=rec)
    for k in range(n):  # n samples of 50 Hz
        _sample(pubs, k)
        if k % 40 == 39:  # paced like a lockstep loop: never 50 (the writers' depth) samples ahead
            _acked(pubs)
    for kind, t in ((EventKind.FAILURE_APPLIED, 5.0), (EventKind.RECONFIGURED, 5.1)):
        pubs[topics.EVENTS.name].publish(RunEvent(kind, topics.PLANT_NODE, t, int(t * 1e9)).to_msg())
    _acked(pubs)
    rc, err = _stop(rec, sig)
    assert rc == 0, err
    assert "wrote" in err
    recording = open_recording(path)
    assert recording.finished
    counts = recording.counts()
    # ... and the recorder's own readiness (it awaits no topic here: at once)
    assert counts == {topics.MEASUREMENT.name: n, topics.SURFACES.name: n, topics.TIMING.name: n,
                      topics.EVENTS.name: 2, topics.GAINS.name: 1, topics.RUN_START.name: 1,
                      topics.READY.name: 1}  # fmt: skip
    meta = recording.metadata["afti_fcs"]
    assert meta["flight_condition"] == "0.9M" and meta["healthy.K0"] == "[[1.0]]" and meta["mode"] == "lockstep"
    for m in recording.messages:
        assert m.publish_time_ns <= m.log_time_ns + 1_000_000  # sent before received (same host clock)
    # The publisher's own count, as rcl took it with each message: 1, 2, ... n in the order sent.
    assert [m.sequence for m in recording.messages if m.topic == topics.MEASUREMENT.name] == list(range(1, n + 1))
    check_rosbag2_conformance(path)
    assert check_rosbags_reads(path) == sum(counts.values())
    run = load_run(path)
    assert run.timing["period_s"].size == n
    assert run.event_time("reconfigured") == pytest.approx(5.1)


@contextmanager
def _recorder_in_this_process(domain: int, path: Path, *params: str) -> Iterator[tuple]:
    """A RecorderNode of /afti/measurement to ``path`` (``-p`` ``params`` too), a stand-in plant's publisher, matched.

    Yields (executor, recorder, publisher); on leaving, the recorder finishes its file and everything is shut down.
    """
    args = ["--ros-args", "-p", f"recorder_node:output_path:={path}", "-p", "recorder_node:topics:=[/afti/measurement]"]
    for param in params:
        args += ["-p", f"recorder_node:{param}"]
    rclpy.init(args=args, domain_id=domain)  # the default context: the node's
    try:
        executor = SingleThreadedExecutor()
        rec = RecorderNode()
        sender = Node(topics.PLANT_NODE)
        pub = sender.create_publisher(JointState, topics.MEASUREMENT.name, topics.MEASUREMENT.qos)
        executor.add_node(rec)
        deadline = time.monotonic() + 20.0
        while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        yield executor, rec, pub
        rec.finish()
        executor.shutdown()
        for waitable in list(rec.waitables):
            waitable.destroy()
        sender.destroy_node()
        rec.destroy_node()
    finally:
        rclpy.try_shutdown()


def _spin_until(executor, done, timeout_s: float = 20.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)


@pytest.mark.parametrize("identified", [True, False], ids=["rcl_take", "rclpy_raw_fallback"])
def test_each_message_keeps_its_times_and_sequence_number_either_way(tmp_path, domain, monkeypatch, identified):
    """Taken through rcl (the default) or, without the ctypes binding, by rclpy's raw subscription: the same record."""
    monkeypatch.setattr(recorder_node, "sender_identity_available", lambda: identified)
    path = tmp_path / "r.mcap"
    with _recorder_in_this_process(domain, path, "executor:=single_threaded") as (executor, rec, pub):
        sub = rec._subs[topics.MEASUREMENT.name]  # noqa: SLF001
        assert isinstance(sub, SenderIdentifiedSubscription) is identified
        before = time.time_ns()
        for k in range(5):
            pub.publish(joint_state(k * 20_000_000, MEASUREMENT_NAMES, [0.001 * k] * 14))
        _spin_until(executor, lambda: rec._writer.counts.get(topics.MEASUREMENT.name, 0) >= 5)  # noqa: SLF001
        after = time.time_ns()
    recorded = [m for m in open_recording(path).messages if m.topic == topics.MEASUREMENT.name]
    assert [m.sequence for m in recorded] == [1, 2, 3, 4, 5]
    assert [cdr_stamp_ns(m.data) for m in recorded] == [k * 20_000_000 for k in range(5)]
    for m in recorded:  # rcl's times, not the recorder's clock when it wrote (which would make them equal)
        assert before <= m.publish_time_ns < m.log_time_ns <= after


def test_what_is_held_for_an_unnamed_writer_at_the_stop_is_recorded_apart_not_lost(tmp_path, domain, monkeypatch):
    """The graph never names the writer (its publishers' list stays empty): the five held go apart, in order."""
    monkeypatch.setattr(recorder_node, "graph_publishers", lambda _node, _topic: [])
    path = tmp_path / "held.mcap"
    with _recorder_in_this_process(domain, path) as (executor, rec, pub):
        check = rec._checks[topics.MEASUREMENT.name]  # noqa: SLF001
        for k in range(5):
            pub.publish(joint_state(k * 20_000_000, MEASUREMENT_NAMES, [0.001 * k] * 14))
        _spin_until(executor, lambda: len(check._held) >= 5)  # noqa: SLF001
        assert len(check._held) == 5 and rec._writer.counts == {}  # noqa: SLF001 -- held, nothing written yet
    recording = open_recording(path)
    assert topics.MEASUREMENT.name not in recording.counts()
    held = recording.on("/afti/refused/measurement")
    assert [cdr_stamp_ns(m.data) for m in held] == [k * 20_000_000 for k in range(5)]


def test_without_the_rcl_binding_the_recorder_says_it_cannot_keep_intruders_apart(tmp_path, domain, monkeypatch,
                                                                                  capfd):  # fmt: skip
    """No sender identity: one warning at start-up, and a rogue's measurement is recorded under the topic."""
    monkeypatch.setattr(recorder_node, "sender_identity_available", lambda: False)
    path = tmp_path / "r.mcap"
    with _recorder_in_this_process(domain, path, "executor:=single_threaded") as (executor, rec, pub):
        rogue = Node("rogue_node")
        fake = rogue.create_publisher(JointState, topics.MEASUREMENT.name, topics.MEASUREMENT.qos)
        _spin_until(executor, lambda: fake.get_subscription_count() >= 1)
        pub.publish(joint_state(0, MEASUREMENT_NAMES, [0.0] * 14))
        fake.publish(joint_state(20_000_000, MEASUREMENT_NAMES, [1.0] * 14))
        _spin_until(executor, lambda: rec._writer.counts.get(topics.MEASUREMENT.name, 0) >= 2)  # noqa: SLF001
        rogue.destroy_node()
    warnings = [line for line in capfd.readouterr().err.splitlines() if "cannot identify the senders" in line]
    assert len(warnings) == 1 and "keep_intruders_apart has no effect" in warnings[0], warnings
    assert open_recording(path).counts() == {topics.MEASUREMENT.name: 2}


def _arrivals(order: str, samples: int) -> list[tuple[str, int]]:
    """(topic, sample) in the order the recorder takes them: ``clock_first`` (another reader's /clock k
    before measurement k), ``bursts`` (a gathered take: three measurements, then their three /clock),
    ``measurement_only``."""
    if order == "clock_first":
        return [(name, k) for k in range(samples) for name in (topics.CLOCK_NAME, topics.MEASUREMENT.name)]
    if order == "bursts":
        return [(name, k) for b in range(0, samples, 3) for name in (topics.MEASUREMENT.name, topics.CLOCK_NAME)
                for k in range(b, min(b + 3, samples))]  # fmt: skip
    return [(topics.MEASUREMENT.name, k) for k in range(samples)]


@pytest.mark.parametrize("order", ["clock_first", "bursts", "measurement_only"])
def test_the_open_chunk_holds_less_than_a_flush_period_of_flight(tmp_path, domain, order):
    """Whatever order /clock and the measurement are taken in: under 0.25 s of flight unflushed, at any instant.

    The wall clock is frozen, so only the simulated-time flush closes chunks. What a SIGKILL would lose is the
    flight between the last measurement written and the last one in the file. With the latest stamp of either
    topic as the recorder's clock, a chunk opened at /clock k held measurements k .. k + 12 (0.26 s, lost in CI);
    with a chunk's period counted from its first message, one opened by measurement k did too.
    """
    path = tmp_path / f"{order}.mcap"
    names = [topics.MEASUREMENT.name] if order == "measurement_only" else [topics.CLOCK_NAME, topics.MEASUREMENT.name]
    with _recorder_in_this_process(domain, path, f"topics:=[{','.join(names)}]") as (executor, rec, _pub):
        clock_source = Node("clock_source")
        if topics.CLOCK_NAME in names:
            clock_source.create_publisher(Clock, topics.CLOCK_NAME, topics.CLOCK_QOS).publish(Clock())
            _spin_until(executor, lambda: topics.CLOCK_NAME in rec._subs)  # noqa: SLF001 -- subscribed when seen
        writer = rec._writer  # noqa: SLF001
        writer._monotonic = lambda: 0.0  # noqa: SLF001 -- wall time stands still
        writer._last_flush = 0.0  # noqa: SLF001
        written, flushed, unflushed = [], [None], []
        flush = writer.flush

        def flush_and_note() -> None:
            flush()
            flushed.append(written[-1] if written else None)

        writer.flush = flush_and_note
        record = rec._record  # noqa: SLF001 -- as _on_message would, in the order chosen
        for sequence, (name, k) in enumerate(_arrivals(order, 100), start=1):  # 2 s of flight at T = 0.02 s
            stamp, now = k * 20_000_000, time.time_ns()
            info = TakenInfo(source_timestamp=now, received_timestamp=now, publication_sequence_number=sequence,
                             publisher_gid=bytes(16))  # fmt: skip
            if name == topics.CLOCK_NAME:
                record(name, serialize_message(Clock(clock=Duration(nanoseconds=stamp).to_msg())), info)
                continue
            written.append(stamp)  # before: a flush inside this write holds it
            record(name, serialize_message(joint_state(stamp, MEASUREMENT_NAMES, [0.0] * 14)), info)
            if flushed[-1] is not None:  # as the kill test counts: from the last sample the file holds
                unflushed.append(stamp - flushed[-1])
        writer.flush = flush
        clock_source.destroy_node()
    assert len(flushed) - 1 >= 7  # 2 s of flight, a flush every 0.26 s of it at most: closed by simulated time
    assert max(unflushed) < 250_000_000, f"{max(unflushed) * 1e-9:.2f} s of flight in the open chunk"
    measured = open_recording(path).on(topics.MEASUREMENT.name)
    assert [cdr_stamp_ns(m.data) for m in measured] == [k * 20_000_000 for k in range(100)]


def test_without_the_rcl_binding_the_events_executor_is_one_line(tmp_path, domain, monkeypatch):
    """rclpy's raw subscription with message info fails on the Jazzy EventsExecutor: refuse it at start-up."""
    monkeypatch.setattr(recorder_node, "sender_identity_available", lambda: False)
    path = tmp_path / "r.mcap"
    rclpy.init(args=["--ros-args", "-p", f"recorder_node:output_path:={path}"], domain_id=domain)
    try:
        with pytest.raises(ConfigError, match=r"^parameter 'executor': events needs .*executor:=single_threaded$"):
            RecorderNode()
    finally:
        rclpy.try_shutdown()
    assert not path.exists()  # refused before the file was started


def test_sigkill_loses_less_than_one_percent_of_older_messages(
    tmp_path, capsys, ros_env, make_probe, processes, record_property
):
    path = tmp_path / "killed.mcap"
    rec = _start_recorder(ros_env, tmp_path, path, flush_period_s="0.25")
    processes.append(rec)
    pubs, _probes = _stand_ins(make_probe, PUBLISHED)
    wait_for(lambda: matched(*pubs.values()), 20.0, "the recorder to subscribe", process=rec)
    sent: list[float] = []  # publish instant of each measurement sample
    k = 0
    start = time.monotonic()
    while time.monotonic() - start < 3.0:  # 3 s at ~100 Hz
        _sample(pubs, k)
        sent.append(time.monotonic())
        k += 1
        time.sleep(0.01)
    killed_at = time.monotonic()
    rec.send_signal(signal.SIGKILL)
    rec.wait(timeout=20)
    old = sum(1 for t in sent if t < killed_at - 1.0)
    recording = open_recording(path)
    assert not recording.finished
    got = recording.counts().get(topics.MEASUREMENT.name, 0)
    record_property("older_messages_lost", max(old - got, 0))  # for bench/fault_campaign.py
    assert got >= 0.99 * old, f"read back {got} of the {old} samples published > 1 s before the kill"
    # the tools read it and say it was not finished
    assert recording_main(["plot", str(path), "--out", str(tmp_path / "plot")]) == 0
    assert "was not finished" in capsys.readouterr().err


def test_record_play_record_gives_the_same_messages(tmp_path, ros_env, make_probe, processes):
    first = tmp_path / "first.mcap"
    rec = _start_recorder(ros_env, tmp_path, first)
    processes.append(rec)
    pubs, probes = _stand_ins(make_probe, PUBLISHED)
    wait_for(lambda: matched(*pubs.values()), 20.0, "the recorder to subscribe", process=rec)
    for k in range(200):
        _sample(pubs, k)
        if k % 40 == 39:
            _acked(pubs)
    _acked(pubs)
    _stop(rec, signal.SIGINT)
    for probe in probes:  # nothing of the first recording's publishers may reach the second recorder
        probe.close()
    second = tmp_path / "second.mcap"
    rec = _start_recorder(ros_env, tmp_path, second, topics=json.dumps([t.name for t in PUBLISHED[:3]]))
    processes.append(rec)
    play = subprocess.run(
        [sys.executable, "-m", "afti_fcs.cli", "play", str(first), "--rate", "4",
         "--wait-for-subscribers", "1", "--topics", *(t.name for t in PUBLISHED[:3])],
        cwd=REPO, env=ros_env, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert play.returncode == 0, play.stderr
    rc, err = _stop(rec, signal.SIGINT)
    assert rc == 0, err
    a, b = open_recording(first), open_recording(second)
    for topic in (t.name for t in PUBLISHED[:3]):
        assert [m.data for m in a.on(topic)] == [m.data for m in b.on(topic)], topic


@pytest.mark.parametrize("apart", [True, False], ids=["kept_apart", "as_rosbag2"])
def test_a_rogue_s_messages_are_kept_apart_from_the_loop_s(tmp_path, ros_env, make_probe, processes, apart):
    """A rogue beside the plant and the injector: its measurements and fake failure go to /afti/refused/...

    The loop's topics then hold what the loop sent, and the run's metadata names the real failure; with
    keep_intruders_apart false, everything is under its topic, as rosbag2 records.
    """
    path = tmp_path / "rogue.mcap"
    rec = _start_recorder(ros_env, tmp_path, path, keep_intruders_apart=str(apart).lower())
    processes.append(rec)
    pubs, _probes = _stand_ins(make_probe, (topics.MEASUREMENT, topics.FAILURE))  # plant, injector
    rogue = make_probe("rogue_node")
    fake = {t.name: rogue.publisher(t) for t in (topics.MEASUREMENT, topics.FAILURE)}
    pubs[topics.FAILURE.name].publish(FailureEvent("right_tail_floating", 2.0, "scheduled").to_msg(2_000_000_000))
    wait_for(lambda: matched(*pubs.values(), *fake.values()), 20.0, "the recorder to subscribe", process=rec)
    fake[topics.FAILURE.name].publish(FailureEvent("left_tail_floating", 0.0, "scheduled").to_msg(0))
    for k in range(50):
        pubs[topics.MEASUREMENT.name].publish(joint_state(k * 20_000_000, MEASUREMENT_NAMES, [0.001 * k] * 14))
        fake[topics.MEASUREMENT.name].publish(joint_state(k * 20_000_000, MEASUREMENT_NAMES, [-1.0] * 14))
    _acked(pubs)
    _acked(fake)
    rc, out = _stop(rec, signal.SIGINT)
    assert rc == 0, out
    recording = open_recording(path)
    counts = recording.counts()

    def u(topic: str) -> list[float]:
        return [msg.position[0] for _m, msg in recording.decoded(topic)]

    def failures(topic: str) -> list[str]:
        return [FailureEvent.from_msg(msg).failure_type for _m, msg in recording.decoded(topic)]

    meta = recording.metadata["afti_fcs"]
    if apart:
        assert u(topics.MEASUREMENT.name) == [0.001 * k for k in range(50)]  # one writer's: in order
        assert u("/afti/refused/measurement") == [-1.0] * 50
        assert failures(topics.FAILURE.name) == ["right_tail_floating"]
        assert failures("/afti/refused/failure") == ["left_tail_floating"]
        assert meta["failure.failure_type"] == "right_tail_floating"
        assert re.search(r"/rogue_node \(writer [0-9a-f]{32}\) on /afti/measurement is not the topic's producer: "
                         r"its messages go to /afti/refused/measurement", out), out  # fmt: skip
    else:
        assert counts[topics.MEASUREMENT.name] == 100 and sorted(failures(topics.FAILURE.name)) == [
            "left_tail_floating", "right_tail_floating"
        ]  # fmt: skip
        assert not any(name.startswith(topics.REFUSED_PREFIX) for name in counts)


def _caught_up(proc, path, *, quiet_s: float = 0.05, timeout_s: float = 5.0) -> None:
    """Wait until the recorder ``proc`` sleeps with nothing left to take, and ``path`` has stopped growing.

    Its main thread (the executor) sleeping in the wait set for ``quiet_s`` on end, while the file did
    not grow: everything the middleware had delivered is taken and written, as far as it will be.
    """
    stat = Path(f"/proc/{proc.pid}/stat")
    deadline = time.monotonic() + timeout_s
    size, since = -1, time.monotonic()
    while time.monotonic() < deadline:
        sleeping = stat.read_text().rsplit(")", 1)[1].split()[0] == "S"
        now_size = path.stat().st_size
        if now_size != size or not sleeping:
            size, since = now_size, time.monotonic()
        elif time.monotonic() - since >= quiet_s:
            return
        time.sleep(0.001)
    pytest.fail(f"the recorder did not catch up within {timeout_s} s")


def _stalled(sent: list, *, quiet_s: float = 0.2, timeout_s: float = 10.0) -> None:
    """Wait until no new sample has been heard for ``quiet_s``: the lockstep plant waits for a command."""
    deadline = time.monotonic() + timeout_s
    count, since = -1, time.monotonic()
    while time.monotonic() < deadline:
        if len(sent) != count:
            count, since = len(sent), time.monotonic()
        elif time.monotonic() - since >= quiet_s:
            return
        time.sleep(0.005)
    pytest.fail(f"the plant did not wait for the held controller within {timeout_s} s")


@pytest.mark.usefixtures("ros_environ")
def test_lockstep_sigkill_loses_at_most_a_flush_period_of_flight(tmp_path, make_probe, record_property):
    # Lockstep flies several times faster than real time: with only the 0.25 s wall-clock flush a SIGKILL lost
    # up to 1.18 s of flight. Kill the recorder mid-run; the recovered file ends within 0.25 s of flight of the
    # sample the plant had sent last (the plant's own send times say which). Just before the kill the
    # controller is held (SIGSTOP), so the lockstep plant waits for its command, until the recorder has taken
    # what the middleware delivered: that lag (up to ~3 s of flight here, on two busy cores) is not what a
    # flush period can bound. The plant itself stays alive: a reliable sample the recorder's queue dropped is
    # resent by the plant's writer (holding the plant instead once left the recorder 1.36 s behind, for
    # good). The hold is usually well short of the 0.25 s wall-clock flush, so what the file holds is what
    # the simulated-time flush wrote.
    params = PARAMS / "cases" / "0.9M_g_command_healthy.yaml"
    mcap = tmp_path / "killed.mcap"
    probe = make_probe("test_kill_probe", subscribe=[topics.EVENTS])
    sent: list[tuple[int, int]] = []  # (the plant's send time, stamp) of each measurement

    def heard(data: bytes, info: dict) -> None:
        sent.append((int(info["source_timestamp"]), cdr_stamp_ns(data)))

    probe.node.create_subscription(JointState, topics.MEASUREMENT.name, heard, topics.MEASUREMENT.qos, raw=True)
    waits = "[controller_node, command_node, failure_injector_node, recorder_node, test_kill_probe]"
    graph = recorded_graph(params, mcap, tmp_path / "logs",
                           overrides={"plant_node": {"duration_s": "8.0", "wait_for_nodes": waits,
                                                     "lockstep_wait_s": "60.0"}})  # fmt: skip
    graph.start()
    try:
        recorder, plant = graph.processes["recorder_node"], graph.processes["plant_node"]
        controller = graph.processes["controller_node"]
        wait_for(lambda: sent and max(s for _t, s in sent) >= 1_000_000_000, 90.0, "1 s of flight", process=plant)
        controller.send_signal(signal.SIGSTOP)
        try:
            _stalled(sent)
            _caught_up(recorder, mcap)
            recorder.send_signal(signal.SIGKILL)
            recorder.wait(timeout=10)
            held_ns = time.time_ns()
        finally:
            controller.send_signal(signal.SIGCONT)
        # the other nodes fly on to the end
        wait_for(lambda: any(e.kind is EventKind.RUN_COMPLETE for e in probe.events()), 30.0, "run_complete")
        wait_for(lambda: len(sent) == 401, 10.0, lambda: f"the probe to hear all 401 samples (heard {len(sent)})")
    finally:
        # Killed: with the recorder gone, each node's clean stop would wait a second per reliable publisher
        # for acknowledgements that never come (afti_fcs.nodes.base); nothing of theirs is checked here.
        for proc in graph.processes.values():
            if proc.poll() is None:
                proc.kill()
        graph.stop()
    at_kill_ns = max(stamp for t, stamp in sent if t <= held_ns)
    assert 1e9 <= at_kill_ns < 8e9, "the kill must land mid-run"
    broken = open_recording(mcap)
    assert not broken.finished
    recovered = recover(mcap, tmp_path / "recovered.mcap")
    rec = open_recording(recovered.target)
    assert rec.finished and len(rec.messages) == len(broken.messages) == recovered.messages
    stamps = [stamp_ns(m.header.stamp) for _r, m in rec.decoded(topics.MEASUREMENT.name)]
    assert stamps == [k * 20_000_000 for k in range(len(stamps))]  # every sample up to the last, none missing
    lost_s = (at_kill_ns - stamps[-1]) * 1e-9
    record_property("flight_lost_s", lost_s)  # for bench/fault_campaign.py
    assert lost_s < 0.25, f"lost {lost_s:.3f} s of flight (the plant had sent {at_kill_ns * 1e-9:.2f} s)"
    with AnyReader([recovered.target]) as reader:  # an independent reader opens the recovered file
        assert sum(1 for _ in reader.messages()) == len(rec.messages)


def test_the_recorder_says_how_far_it_has_taken_the_run(tmp_path, ros_env, make_probe, processes):
    # What paces a lockstep plant (lockstep_recorder_lead_samples): t = 0 once ready, then the newest
    # measurement stamp taken, 0.5 s of flight (25 samples) or 20 ms of wall time after the last, and at last
    # the stamp where the measurements stopped (a run that waits for the recorder waits for that word).
    rec = _start_recorder(ros_env, tmp_path, tmp_path / "paced.mcap", mode="lockstep")
    processes.append(rec)
    listener = make_probe("test_progress_listener", subscribe=[topics.RECORDER_PROGRESS])
    pubs, _probes = _stand_ins(make_probe, (topics.MEASUREMENT,))
    wait_for(lambda: matched(*pubs.values()), 20.0, "the recorder to subscribe", process=rec)
    wait_for(lambda: listener.count(topics.RECORDER_PROGRESS) >= 1, 20.0, "the recorder to say it is ready")
    for k in range(61):  # t = 0 ... 1.2 s
        pubs[topics.MEASUREMENT.name].publish(joint_state(k * 20_000_000, MEASUREMENT_NAMES, [0.0] * 14))
        time.sleep(0.002)
    _acked(pubs)
    last = lambda: stamp_ns(listener.got(topics.RECORDER_PROGRESS)[-1].stamp)  # noqa: E731
    wait_for(lambda: last() == 1_200_000_000, 20.0, lambda: f"progress to 1.2 s (at {last()} ns)")
    said = [stamp_ns(m.stamp) for m in listener.got(topics.RECORDER_PROGRESS)]
    assert said[0] == 0
    assert all(b > a for a, b in zip(said, said[1:])), said  # each word newer than the last
    assert all(s % 20_000_000 == 0 and s <= 1_200_000_000 for s in said), said  # sample instants it took
    assert len(said) <= 1 + 61, said  # at most one word per sample taken
    assert {m.frame_id for m in listener.got(topics.RECORDER_PROGRESS)} == {topics.RECORDER_PROGRESS.frame_id}
    rc, err = _stop(rec, signal.SIGINT)
    assert rc == 0, err


def test_a_recorder_that_records_no_sample_instant_says_no_progress(tmp_path, ros_env, make_probe, processes):
    # Without /afti/measurement or /clock it cannot say how far it got, so it must not hold a lockstep run.
    rec = _start_recorder(
        ros_env, tmp_path, tmp_path / "events.mcap", mode="lockstep", topics=json.dumps([topics.EVENTS.name])
    )
    processes.append(rec)
    listener = make_probe("test_progress_listener", subscribe=[topics.RECORDER_PROGRESS, topics.READY])
    wait_for(lambda: listener.count(topics.READY) >= 1, 20.0, "the recorder to say it is ready", process=rec)
    time.sleep(0.5)
    assert listener.count(topics.RECORDER_PROGRESS) == 0
    rc, err = _stop(rec, signal.SIGINT)
    assert rc == 0, err


def test_stopped_run_is_recorded_as_incomplete(tmp_path, capsys, ros_env, make_probe, processes):
    # a run stopped by Ctrl-C after 47 of 301 samples: the file is finished, its metadata says the run is not
    path = tmp_path / "stopped.mcap"
    rec = _start_recorder(ros_env, tmp_path, path, mode="lockstep")
    processes.append(rec)
    pubs, _probes = _stand_ins(make_probe, (topics.MEASUREMENT, topics.TICK, topics.RUN_START))
    pubs[topics.RUN_START.name].publish(header(0))
    wait_for(lambda: matched(*pubs.values()), 20.0, "the recorder to subscribe", process=rec)
    for k in range(47):
        pubs[topics.MEASUREMENT.name].publish(joint_state(k * 20_000_000, MEASUREMENT_NAMES, [0.0] * 14))
        pubs[topics.TICK.name].publish(
            joint_state(k * 20_000_000, TICK_NAMES, tick_position(300), frame_id=topics.TICK.frame_id)
        )
    _acked(pubs)
    rc, err = _stop(rec, signal.SIGINT)
    assert rc == 0, err
    recording = open_recording(path)
    assert recording.finished
    meta = recording.metadata["afti_fcs"]
    assert (meta["run_complete"], meta["samples_recorded"], meta["samples_expected"]) == ("false", "47", "301")
    run = load_run(path)
    assert not run.complete and run.samples_expected == 301
    assert recording_main(["plot", str(path), "--out", str(tmp_path / "plot")]) == 0
    captured = capsys.readouterr()
    assert "incomplete: 47 of 301 samples recorded" in captured.err and "## Incomplete runs" in captured.out


TMPFS_KIB = 192
"""Size of the small disk the recorder fills up (a tmpfs in a user and mount namespace of its own)."""

_ON_SMALL_DISK = (
    "disk=$1; copy=$2; shift 2\n"
    f'mount -t tmpfs -o size={TMPFS_KIB}k afti_small_disk "$disk" || exit 97\n'
    '"$@" & pid=$!\n'
    "trap 'kill -TERM $pid' INT TERM\n"
    "wait $pid; status=$?\n"
    "while kill -0 $pid 2>/dev/null; do wait $pid; status=$?; done\n"
    'cp "$disk/run.mcap" "$copy"\n'
    "exit $status\n"
)
"""Mount a tmpfs on $1, run the command on it, then copy run.mcap out to $2 (the mount dies with the namespace)."""


def _small_disk_available(tmp_path) -> bool:
    probe = tmp_path / "probe_disk"
    probe.mkdir()
    script = f'mount -t tmpfs -o size={TMPFS_KIB}k afti_probe "{probe}"'
    try:
        done = subprocess.run(["unshare", "--user", "--map-root-user", "--mount", "sh", "-c", script],
                              capture_output=True, timeout=10)  # fmt: skip
    except (OSError, subprocess.TimeoutExpired):
        return False
    return done.returncode == 0


def test_disk_full_is_one_line_a_finished_file_and_a_nonzero_exit(tmp_path, ros_env, make_probe, processes):
    # A real full disk: the recorder writes to a 192 KiB tmpfs (mounted without root in a user and mount
    # namespace) until it is full, then says so in one line, finishes the file as far as it got and exits 1.
    if not _small_disk_available(tmp_path):
        pytest.skip("cannot mount a tmpfs in a user namespace here (unshare -rm): no small disk to fill")
    disk, copy = tmp_path / "disk", tmp_path / "copied.mcap"
    disk.mkdir()
    node = [*node_command("recorder_node"), "--ros-args", "-p", f"output_path:={disk / 'run.mcap'}",
            "-p", "flight_condition:=0.9M"]  # fmt: skip
    argv = ["unshare", "--user", "--map-root-user", "--mount", "sh", "-c", _ON_SMALL_DISK, "sh", str(disk), str(copy)]
    rec = NodeProcess([*argv, *node], env=ros_env, log=tmp_path / "recorder_small_disk.log")
    processes.append(rec)
    pubs, _probes = _stand_ins(make_probe, PUBLISHED)
    wait_for(lambda: matched(*pubs.values()), 20.0, "the recorder to subscribe", process=rec)
    k = 0
    while rec.poll() is None and k < 5000:  # ~1.2 kB a sample, 200 a second: the disk is full after ~150
        _sample(pubs, k)
        k += 1
        time.sleep(0.005)
    assert rec.wait(timeout=30) == 1, rec.output()
    log = rec.output()
    errors = [line for line in log.splitlines() if "error" in line.lower() or "Traceback" in line]
    assert len(errors) == 1, log
    assert errors[0].startswith("recorder_node: error: cannot write ") and "No space left on device" in errors[0]
    assert re.search(r"finished the file with the \d+ messages written before", errors[0]), errors[0]
    assert copy.stat().st_size <= TMPFS_KIB * 1024
    recording = open_recording(copy)
    assert recording.finished
    counts = recording.counts()
    stamps = [stamp_ns(m.header.stamp) for _r, m in recording.decoded(topics.MEASUREMENT.name)]
    assert 50 < len(stamps) < k and stamps == [j * 20_000_000 for j in range(len(stamps))]  # a prefix, intact
    assert "No space left on device" in recording.metadata["afti_fcs_abort"]["error"]
    assert recording.metadata["afti_fcs"]["flight_condition"] == "0.9M"
    assert check_rosbags_reads(copy) == sum(counts.values())
