"""Stopping a node with SIGINT or SIGTERM: exit 0, no traceback, whatever the executor.

rclpy's own signal handlers shut the context down from another thread, which
races with the executor building its next wait set: once in a few hundred stops
a node exited 1 with "failed to initialize wait set: the given context is not
valid" after a clean run (seen in CI). afti_fcs/stop_signals.py therefore
installs handlers that only set a flag. The tests check that invariant, that
real node processes stop cleanly on either signal, that SIGUSR1 dumps a node's
stacks, and that ``afti-fcs play`` and ``afti-fcs demo`` stop cleanly too.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rclpy
from rclpy.node import Node

from afti_fcs.core.cases import load_case
from afti_fcs.core.runs import simulate_case
from afti_fcs.nodes import STACK_DUMP_SIGNAL, topics
from afti_fcs.nodes.startup import SPIN_POLL_S
from afti_fcs.recording.batch import write_batch_mcap
from afti_fcs.recording.reader import open_recording
from afti_fcs.stop_signals import stop_on_signals

REPO = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
REALTIME = REPO / "config" / "params" / "demo" / "g_command_failure_realtime.yaml"
START_TIMEOUT_S = 60.0

SIGNAL_LEAVES_CONTEXT = """
import os, signal, time
import rclpy
from rclpy.signals import SignalHandlerOptions
from afti_fcs.stop_signals import stop_on_signals
with stop_on_signals() as stop:
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    context = rclpy.get_default_context()
    os.kill(os.getpid(), signal.{sig})
    time.sleep(0.05)
    print(stop.is_set(), context.ok())
    rclpy.try_shutdown()
"""


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_stop_on_signals_sets_the_event_then_restores_the_handler(sig):
    before = signal.getsignal(sig)
    with stop_on_signals() as stop:
        os.kill(os.getpid(), sig)
        assert stop.wait(5.0)
    assert signal.getsignal(sig) is before


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_signal_sets_the_stop_flag_and_leaves_the_context_alone(ros_env, sig):
    out = subprocess.run(
        [sys.executable, "-c", SIGNAL_LEAVES_CONTEXT.format(sig=sig)],
        env=ros_env,
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    )
    # Stop requested, and the context still valid: only the spin loop's owner shuts it down.
    assert out.stdout.split() == ["True", "True"], out.stderr


def _spinning_injector(ros_env: dict[str, str], log: Path, executor: str = "single_threaded") -> subprocess.Popen:
    """A failure_injector_node (real time, idle) that has started spinning; output to ``log``."""
    argv = [str(BIN / "failure_injector_node"), "--ros-args", "--params-file", str(REALTIME)]
    argv += ["-p", f"executor:={executor}"]
    with open(log, "w", encoding="utf-8") as out:
        proc = subprocess.Popen(argv, env=ros_env, stdout=out, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + START_TIMEOUT_S
    # Its start-up line is logged after the node (timers, service) exists and before spinning.
    while "failure_injector_node]: right_tail_floating" not in log.read_text(encoding="utf-8"):
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"failure_injector_node did not start: {log.read_text(encoding='utf-8')}")
        time.sleep(0.05)
    time.sleep(1.5)  # spinning: the 1 Hz diagnostics timer has fired
    return proc


@pytest.mark.parametrize("executor", ["single_threaded", "events"])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_spinning_node_stops_cleanly(ros_env, tmp_path, executor, sig):
    log = tmp_path / "failure_injector_node.log"
    proc = _spinning_injector(ros_env, log, executor)
    try:
        sent = time.monotonic()
        proc.send_signal(sig)
        rc = proc.wait(timeout=30)
        stopped_s = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    text = log.read_text(encoding="utf-8")
    assert rc == 0, text
    assert "Traceback" not in text, text
    # The loop notices the flag within one spin_once wait; allow for a loaded machine.
    assert stopped_s < SPIN_POLL_S + 5.0


def test_sigusr1_writes_every_threads_stack_and_the_node_carries_on(ros_env, tmp_path):
    log = tmp_path / "failure_injector_node.log"
    proc = _spinning_injector(ros_env, log)
    try:
        proc.send_signal(STACK_DUMP_SIGNAL)
        deadline = time.monotonic() + 30.0
        while "in _spin" not in log.read_text(encoding="utf-8") and time.monotonic() < deadline:
            time.sleep(0.05)
        text = log.read_text(encoding="utf-8")
        assert "Current thread" in text and "in _spin" in text, text  # the main thread, in the spin loop
        assert proc.poll() is None  # still running
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=30) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_ctrl_c_on_play_says_interrupted(domain, ros_env, tmp_path):
    case = load_case("0.9M", "g_command", "healthy")
    recording = tmp_path / "batch.mcap"
    write_batch_mcap(simulate_case(case), recording, period_s=0.02, description={"case_id": case.case_id})
    # At 1/100 speed the 6 s run takes 600 s: it is certainly still playing when interrupted.
    argv = [sys.executable, "-m", "afti_fcs.cli", "play", str(recording), "--rate", "0.01"]
    proc = subprocess.Popen(argv, env=ros_env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    probe = Node("test_probe", context=context)
    try:
        # Interrupt once it is playing: its publishers exist (so it is inside play's try block).
        deadline = time.monotonic() + START_TIMEOUT_S
        while probe.count_publishers(topics.STATE.name) < 1:
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        probe.destroy_node()
        rclpy.try_shutdown(context=context)
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    last = err.strip().splitlines()[-1]
    n = len(open_recording(recording).messages)
    assert re.fullmatch(rf"afti-fcs: interrupted \(played \d+ of {n} messages\)", last) and "Traceback" not in err, err


def _processes_mentioning(text: str) -> list[str]:
    """Command lines of the live processes whose argv contains ``text``."""
    found = []
    for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
        try:
            argv = cmdline.read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue  # exited meanwhile
        if text in argv:
            found.append(argv)
    return found


def test_sigterm_on_the_demo_stops_every_node_and_finishes_the_recording(ros_env, tmp_path):
    out = tmp_path / "demo"
    argv = [sys.executable, "-m", "afti_fcs.cli", "demo", "--out", str(out)]
    proc = subprocess.Popen(argv, env=ros_env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + START_TIMEOUT_S
        # Mid-run: the first run's plant has started flying (its run_start event is logged).
        plant_log = out / "logs" / "lockstep_keep" / "plant_node.log"
        while not (plant_log.exists() and "event run_start" in plant_log.read_text(encoding="utf-8")):
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.05)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1] == "afti-fcs: interrupted" and "Traceback" not in err, err
    assert _processes_mentioning(str(out)) == []  # the recorder's argv names its file under out/
    rec = open_recording(out / "lockstep_keep.mcap")
    assert rec.finished and rec.counts()  # stopped last, the recorder finished a readable file
