"""Benchmark of the node graph against the floor of this machine, in the same run.

Not a test: it prints figures. First the floor: a bare two-process rclpy
ping-pong of a measurement-sized JointState (14 values) with each executor,
back to back (both processes hot) and paced at one ping per T, as the loop
sends its messages (both processes idle in between), the paced one once more
as the real-time loop runs (both ends on SCHED_FIFO, the idle CPUs polling:
the floor its fifo runs are measured against). Then, for each executor
(SingleThreadedExecutor and rclpy's EventsExecutor), a real-time run of the
real-time demo's scenario with all nodes and the recorder; every latency is
printed beside the paced floor and as a ratio to it. From the recording and /proc:

- controller period jitter: p50/p99/max of the period between samples, overruns (> 1.5 T);
- the plant's frame: p99/max of the period between measurement publishes, and the
  commands published more than 5 ms after their sample (with d > 0 they still act at
  their sample + d: the controller's period stretches, the frame does not);
- callback count vs expected (run length / T): drift shows as a deficit;
- latency: the measurement's departure (its publish time - its stamp, the frame
  boundary), sensor-to-command (command publish time - measurement stamp) and the
  plant's own plant -> controller -> plant round trip (median/p99 of every command of
  the run, to 10 us, from its last /diagnostics);
- CPU per node process (user + system time over the run's wall time) and of the whole graph;
- garbage collections per node (full ones and the longest pause, its /diagnostics);
- the host beside the run: a cyclictest-like probe on SCHED_FIFO above the loop
  (:data:`PROBE`), its latest wake-ups beside the loop's longest periods, at run time,
  and how many of the loop's periods longer than T + 2 ms overlap a stall of the probe
  (a wake-up more than 2 ms late): those the machine took, not the loop.

Then the same run once more with two busy-loop processes hogging both cores
(started and ended here): did the loop stay stable? Last, the lockstep
real-time factor of a 10 s case with the recorder (simulated s per wall s;
the median of ``--lockstep-runs``, interleaved) on the normal scheduler and
with the plant and the controller on SCHED_FIFO, and its time per sample
against the floor's round trip, and by what the plant sent with the sample
(nothing more, /clock, the tick), with the wait for the first command and the
share of the wall in slow samples (:func:`lockstep_sample_times`). The real-time scenario is the real-time
demo's (config/params/demo/g_command_failure_realtime.yaml: 0.9M, a frame of
computation delay with the delay-tolerant design, right tail fails at 2 s, gain
swap 0.1 s later) with the g command as a doublet, so the aircraft returns to trim.

    .venv/bin/python bench/bench_graph.py                   # 10 min per executor, as issue 3 asks
    .venv/bin/python bench/bench_graph.py --duration 30     # a quick look
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import yaml

from afti_fcs.core.data_files import config_dir
from afti_fcs.core.scenario import thesis_magnitude
from afti_fcs.graph.demo import STOP_ORDER, check_exits, diverged, recorded_graph
from afti_fcs.graph.params_files import REALTIME_PRIORITY
from afti_fcs.recording.reader import Recording, open_recording
from afti_fcs.recording.runs import load_run
from afti_fcs.wire import topics
from afti_fcs.wire.given_parameters import parameters_for
from afti_fcs.wire.messages import stamp_ns
from afti_fcs.wire.scheduling import WakeupLatencyHold, set_normal_scheduler, set_realtime_priority
from afti_fcs.wire.startup import EXECUTORS
from afti_fcs.wire.topics import CONTROL_NODES

T = 0.02
REALTIME_PARAMS = config_dir() / "params" / "demo" / "g_command_failure_realtime.yaml"

ECHO = """
import sys, rclpy, rclpy.executors
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from afti_fcs.wire.scheduling import set_realtime_priority
from afti_fcs.wire.startup import make_executor
rclpy.init()
executor = make_executor(sys.argv[1])  # before the node: the Jazzy EventsExecutor serves only later nodes
node = Node("bench_echo")
qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
pub = node.create_publisher(JointState, "/bench/pong", qos)
node.create_subscription(JointState, "/bench/ping", pub.publish, qos)
executor.add_node(node)
set_realtime_priority(int(sys.argv[2]))  # as a node does, once its DDS threads exist (0: left alone)
print("ready", flush=True)
try:
    while rclpy.ok():
        executor.spin_once(timeout_sec=0.1)
except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
    pass  # terminated by the benchmark
"""
"""The far end of the ping-pong: echoes every /bench/ping on /bench/pong."""


def pingpong(executor: str, count: int, period_s: float = 0.0, *, as_the_loop: bool = False) -> dict[str, float]:
    """Round trip (ms) of a measurement-sized JointState through a second process, both on ``executor``.

    ``period_s`` 0: back to back, each ping as soon as the last pong came (both processes stay hot);
    otherwise one ping at the start of each period, as the loop samples (both processes idle in between).
    ``as_the_loop``: both ends on SCHED_FIFO and the idle CPUs polling, as the real-time demo runs its
    plant and controller (realtime_priority, cpu_wakeup_latency_us 0); needs root, else as without.
    """
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState

    from afti_fcs.wire.messages import MEASUREMENT_NAMES, joint_state

    priority = REALTIME_PRIORITY if as_the_loop else 0
    echo = subprocess.Popen([sys.executable, "-c", ECHO, executor, str(priority)], stdout=subprocess.PIPE, text=True)
    hold = WakeupLatencyHold(0) if as_the_loop else None
    try:
        echo.stdout.readline()  # "ready"
        context = rclpy.Context()
        rclpy.init(context=context)
        # Before the node: the Jazzy EventsExecutor serves only nodes created after it.
        spin = EventsExecutor(context=context) if executor == "events" else SingleThreadedExecutor(context=context)
        node = Node("bench_ping", context=context)
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        got: list[int] = []
        pub = node.create_publisher(JointState, "/bench/ping", qos)
        node.create_subscription(JointState, "/bench/pong", lambda _m: got.append(time.perf_counter_ns()), qos)
        spin.add_node(node)
        refused = set_realtime_priority(priority)  # undone below: the benchmark goes on on the normal scheduler
        if refused or (hold is not None and not hold.held):
            raise RuntimeError(f"the floor as the loop runs needs root: {refused or hold.refused}")
        deadline = time.monotonic() + 30.0
        while pub.get_subscription_count() < 1 or node.count_publishers("/bench/pong") < 1:
            spin.spin_once(timeout_sec=0.05)
            if time.monotonic() > deadline:
                raise RuntimeError("ping-pong endpoints did not match")
        msg = joint_state(0, MEASUREMENT_NAMES, np.zeros(len(MEASUREMENT_NAMES)))
        rtt = []
        next_ping = time.perf_counter()
        for i in range(count + 50):  # the first 50 warm up
            if period_s:  # the next period's start; after a stall, a period from now (not back to back)
                next_ping = max(next_ping + period_s, time.perf_counter())
                time.sleep(max(0.0, next_ping - time.perf_counter()))
            n, t0 = len(got), time.perf_counter_ns()
            pub.publish(msg)
            while len(got) == n:
                spin.spin_once(timeout_sec=1.0)
            if i >= 50:
                rtt.append((got[-1] - t0) * 1e-6)
        node.destroy_node()
        context.try_shutdown()
    finally:
        if priority:
            set_normal_scheduler()
        if hold is not None:
            hold.release()
        echo.terminate()
        echo.wait(10)
    values = np.array(rtt)
    return {"p50_ms": float(np.median(values)), "p99_ms": float(np.percentile(values, 99))}


PROBE = """
import json, os, signal, sys, time
from afti_fcs.wire.scheduling import set_realtime_priority
refused = set_realtime_priority(int(sys.argv[1]))
interval = float(sys.argv[2])
late, stop = [], []
signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
print("ready", flush=True)
while not stop:
    due = time.monotonic() + interval
    time.sleep(interval)
    late.append((time.monotonic() - due, time.time()))
late.sort(reverse=True)
print(json.dumps({"refused": refused, "wakeups": len(late), "worst": late[:5],
                  "over_5ms": sum(1 for d, _ in late if d > 0.005),
                  "stalls": [(d, t) for d, t in late[:5000] if d > 0.002]}))
"""
"""A cyclictest-like probe of the host: sleeps ``interval`` s again and again on SCHED_FIFO above the loop and
says how late it woke (s), with the wall time (s since the epoch) of its five latest wake-ups and of every
wake-up more than 2 ms late (its stalls)."""
STALL_S = 0.002
"""A loop period longer than T by this much is a long one; a probe wake-up this late is a stall of the host."""


def long_periods_at_stalls(
    timing: list[tuple[float, float]], stalls: list[tuple[float, float]], period_s: float = 0.02
) -> tuple[int, int]:
    """(loop periods longer than T + STALL_S, how many of them overlap a stall of the probe).

    ``timing``: (period s, its sample's stamp s, system clock); the period ends at that sample's
    start, some time after the stamp, so it covers [stamp - T, stamp + (period - T) + 1 ms].
    ``stalls``: (how late s, wall time s of the wake-up); the stall covers [wake-up - late, wake-up].
    """
    long = [(p, t) for p, t in timing if p > period_s + STALL_S]
    spans = [(wall - late, wall) for late, wall in stalls]
    hit = sum(
        1 for p, t in long if any(start < t + (p - period_s) + 0.001 and end > t - period_s for start, end in spans)
    )
    return len(long), hit


PROBE_PRIORITY = 60
"""Above the loop's 50: a stall the probe sees is the machine's, not the loop's work."""


class HostLatency:
    """The probe (:data:`PROBE`) running beside a real-time run, for the duration of a ``with`` block."""

    def __init__(self, interval_s: float = 0.001) -> None:
        self.interval_s = interval_s
        self.result: dict[str, object] = {}

    def __enter__(self) -> HostLatency:
        self.proc = subprocess.Popen(
            [sys.executable, "-c", PROBE, str(PROBE_PRIORITY), str(self.interval_s)], stdout=subprocess.PIPE, text=True
        )
        self.proc.stdout.readline()  # "ready"
        return self

    def __exit__(self, *exc: object) -> None:
        self.proc.terminate()
        out, _ = self.proc.communicate(timeout=30)
        self.result = json.loads(out.strip().splitlines()[-1]) if out.strip() else {}


class Hogs:
    """Busy-loop processes, one per core, for the duration of a ``with`` block."""

    def __enter__(self) -> Hogs:
        self.procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(os.cpu_count() or 2)]
        return self

    def __exit__(self, *exc: object) -> None:
        for proc in self.procs:
            proc.kill()
            proc.wait()


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a live process (s), from /proc/<pid>/stat."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _priority_refused(log_dir: Path, nodes: Iterable[str]) -> bool:
    """Whether a node of ``nodes`` logged that its realtime_priority was not applied (no root)."""
    logs = [log_dir / f"{name}.log" for name in nodes]
    return any("not applied" in log.read_text(errors="replace") for log in logs if log.exists())


def realtime_run(
    executor: str,
    duration_s: float,
    work: Path,
    tag: str = "",
    *,
    priority: int | None = None,
    recorder_executor: str | None = None,
) -> dict[str, object]:
    """One real-time run with ``executor`` on every control node; return its figures.

    ``priority``: the plant's and the controller's ``realtime_priority`` (None: the params file's, SCHED_FIFO 50).
    ``recorder_executor``: the recorder's (None: ``executor``, as the real-time demo runs it).
    """
    params = REALTIME_PARAMS
    flight_condition = parameters_for(yaml.safe_load(params.read_text()), "/plant_node")["flight_condition"]
    mcap = work / f"realtime_{executor}{tag}.mcap"
    overrides = {name: {"executor": executor} for name in CONTROL_NODES}
    overrides[topics.RECORDER_NODE] = {"executor": recorder_executor or executor}
    overrides["plant_node"]["duration_s"] = str(duration_s)
    if priority is not None:
        for name in ("plant_node", "controller_node"):
            overrides[name]["realtime_priority"] = str(priority)
    # A g-command doublet (1 s up, 1 s down): a pull-up held for minutes would pitch the linear
    # model through hundreds of degrees, and a single pulse leaves theta offset, which the linear
    # gravity terms then drive for minutes (the batch simulator does the same); the doublet returns to trim.
    pull = thesis_magnitude(flight_condition, "g_command")
    overrides["command_node"].update(
        {
            "segments.maneuvers": "[g_command, g_command]",
            "segments.start_times_s": "[0.0, 1.5]",
            "segments.magnitudes": f"[{pull}, {-pull}]",
            "segments.durations_s": "[1.0, 1.0]",
        }
    )
    graph = recorded_graph(params, mcap, work / f"logs_{executor}{tag}", overrides=overrides, label=executor)
    with HostLatency() as probe:
        graph.start()
        cpu0 = {name: (time.monotonic(), 0.0) for name in graph.processes}
        cpu: dict[str, float] = {}
        try:
            deadline = time.monotonic() + duration_s + 120.0
            while time.monotonic() < deadline and graph.processes["plant_node"].poll() is None:
                for name, proc in graph.processes.items():
                    if proc.poll() is None:
                        try:
                            cpu[name] = cpu_seconds(proc.pid)
                        except OSError:
                            pass
                time.sleep(0.5)
            wall = {name: time.monotonic() - t0 for name, (t0, _) in cpu0.items()}
            rc = graph.processes["plant_node"].poll()
        finally:
            exits = graph.stop(order=[n for n in STOP_ORDER if n in graph.processes])
    check_exits(exits, rc, duration_s + 120.0, work)
    run = load_run(mcap, label=executor)
    period = run.timing["period_s"][1:]
    rec = open_recording(mcap)
    # Run time (s) of the loop's three longest periods (each ends at its sample) and of the probe's latest wake-ups.
    timing = [(m.position[0], stamp_ns(m.header.stamp) * 1e-9) for _r, m in rec.decoded(topics.TIMING.name)][1:]
    start_s = stamp_ns(rec.decoded(topics.RUN_START.name)[0][1].stamp) * 1e-9  # the plant's t = 0, system clock
    longest = [(period * 1e3, t - start_s) for period, t in sorted(timing, reverse=True)[:3]]
    host = dict(probe.result)
    long_periods, at_stalls = long_periods_at_stalls(timing, host.pop("stalls", []), T)
    host["worst"] = [(late, wall - start_s) for late, wall in host.get("worst", [])]
    commands = rec.decoded(topics.ACTUATOR_COMMAND.name)
    sensor_to_command = np.array(
        [(m.publish_time_ns - (msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec)) * 1e-9
         for m, msg in commands]
    )  # fmt: skip
    measurement_out = np.array(
        [(m.publish_time_ns - (msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec)) * 1e-9
         for m, msg in rec.decoded(topics.MEASUREMENT.name)]
    )  # fmt: skip
    frame = np.diff(sorted(m.publish_time_ns for m, _msg in rec.decoded(topics.MEASUREMENT.name))) * 1e-9
    plant_diag = [
        {kv.key: kv.value for kv in msg.status[0].values}
        for _, msg in rec.decoded(topics.DIAGNOSTICS.name)
        if msg.status and msg.status[0].name == "afti_fcs/plant_node"
    ]
    last = next((d for d in reversed(plant_diag) if "command_latency_median_s" in d), {})
    # Each control node's garbage-collector pauses, from its last status (the recorder is no AftiNode).
    collector: dict[str, str] = {}
    for _, msg in rec.decoded(topics.DIAGNOSTICS.name):
        values = {kv.key: kv.value for kv in msg.status[0].values} if msg.status else {}
        if "gc_max_pause_ms" in values:
            node = msg.status[0].name.rpartition("/")[2]
            collector[node] = f"{values['gc_full_collections']} full, max {float(values['gc_max_pause_ms']):.1f} ms"
    fifo = priority != 0 and not _priority_refused(work / f"logs_{executor}{tag}", ("plant_node", "controller_node"))
    return {
        "executor": executor,
        "label": f"{executor} {'fifo' if fifo else 'cfs'}",
        "samples": int(period.size + 1),
        "expected": int(round(duration_s / T)) + 1,
        "period_p50_ms": float(np.percentile(period, 50) * 1e3),
        "period_p99_ms": float(np.percentile(period, 99) * 1e3),
        "period_max_ms": float(period.max() * 1e3),
        # The plant's frame: from one measurement's publish to the next (the frame clock the commands act on).
        "frame_p99_ms": float(np.percentile(frame, 99) * 1e3),
        "frame_max_ms": float(frame.max() * 1e3),
        "commands_after_5ms": int(np.sum(sensor_to_command > 0.005)),
        "overruns": int(np.sum(period > 1.5 * T)),
        "out_p50_ms": float(np.median(measurement_out) * 1e3),
        "s2c_p50_ms": float(np.median(sensor_to_command) * 1e3),
        "s2c_p99_ms": float(np.percentile(sensor_to_command, 99) * 1e3),
        "rtt_p50_ms": float(last.get("command_latency_run_median_s", "nan")) * 1e3,  # every command of the run
        "rtt_p99_ms": float(last.get("command_latency_run_p99_s", "nan")) * 1e3,
        "cpu": {name: cpu.get(name, 0.0) / wall[name] * 100.0 for name in graph.processes},
        "stable": not diverged(run),
        "gc": collector,
        "host": host,
        "longest_periods": longest,
        "long_periods": long_periods,
        "long_periods_at_stalls": at_stalls,
    }


LOCKSTEP_SCHEDULERS = {
    "cfs": {},
    "fifo": {"plant_node": {"realtime_priority": str(REALTIME_PRIORITY)},
             "controller_node": {"realtime_priority": str(REALTIME_PRIORITY)}},
}  # fmt: skip
"""The lockstep runs' schedulers: cfs the normal one (the params' default), fifo the loop's two ends on SCHED_FIFO
(realtime_priority, as the real-time demo sets it; the other nodes and the recorder stay on the normal one)."""


def lockstep_factor(
    duration_s: float, work: Path, scheduler: str = "cfs", tag: str = ""
) -> tuple[float, float, dict[str, float]]:
    """(simulated s per wall s, wall s, :func:`lockstep_sample_times`) of a recorded lockstep run of
    ``duration_s`` simulated seconds.

    Raises RuntimeError if the recording lost a sample, or if the run was to be on SCHED_FIFO and was not.
    """
    params = config_dir() / "params" / "cases" / "0.9M_g_command_healthy.yaml"
    mcap = work / f"lockstep_{scheduler}{tag}.mcap"
    overrides = {"plant_node": {"duration_s": str(duration_s)}}
    for node, values in LOCKSTEP_SCHEDULERS[scheduler].items():
        overrides[node] = {**overrides.get(node, {}), **values}
    graph = recorded_graph(params, mcap, work / f"logs_lockstep_{scheduler}{tag}", overrides=overrides)
    graph.start()
    try:
        rc = graph.wait("plant_node", 600.0)
    finally:
        exits = graph.stop(order=[n for n in STOP_ORDER if n in graph.processes])
    check_exits(exits, rc, 600.0, work)
    if _priority_refused(work / f"logs_lockstep_{scheduler}{tag}", LOCKSTEP_SCHEDULERS[scheduler]):
        raise RuntimeError(f"lockstep {scheduler}: realtime_priority not applied (needs root or CAP_SYS_NICE)")
    rec = open_recording(mcap)
    samples = int(round(duration_s / T)) + 1
    if rec.counts().get(topics.MEASUREMENT.name) != samples:  # the recorder is not on SCHED_FIFO: did it keep up?
        raise RuntimeError(f"lockstep {scheduler}: the recording lost samples of {samples}")
    ticks = rec.on(topics.TICK.name)
    # First to last sample, start-up excluded, by the plant's publish times (not the recorder's receive times).
    wall = (ticks[-1].publish_time_ns - ticks[0].publish_time_ns) * 1e-9
    return duration_s / wall, wall, lockstep_sample_times(rec)


SLOW_SAMPLE_MS = 2.0
"""A lockstep sample this long (ms) counts as slow: twice and more a plain one's median on this host (0.66-1.06 ms)."""


def _median_ms(values: np.ndarray) -> float:
    return float(np.median(values)) if values.size else float("nan")


def lockstep_sample_times(rec: Recording) -> dict[str, float]:
    """Where a recorded lockstep run's wall time goes, by what the plant sent with each sample (ms, or a share).

    A sample's time is from its measurement's publish to the next one's (the plant's clock); sample k is
    the measurement's stamp over T. ``tick_ms``: the median over the samples the plant sent a tick with
    (the tick-driven nodes wake and send their next samples; with the default spacings, 10 and 5, /clock
    goes with it); ``clock_ms``: with /clock and no tick (every node wakes for /clock); ``plain_ms``:
    with neither. ``first_command_ms``: from the first measurement to the first command (the reference
    and the failure status of sample 0 can only be sent on the first tick). ``slow_share``: the share of
    the run's wall time in samples over :data:`SLOW_SAMPLE_MS`. NaN where the run has no such sample.
    """
    measurements = rec.decoded(topics.MEASUREMENT.name)
    commands = rec.on(topics.ACTUATOR_COMMAND.name)
    if len(measurements) < 2 or not commands:
        nan = float("nan")
        return {"plain_ms": nan, "clock_ms": nan, "tick_ms": nan, "first_command_ms": nan, "slow_share": nan}
    period_ns = int(round(T * 1e9))
    published = np.array([m.publish_time_ns for m, _ in measurements], dtype=float) * 1e-6
    took = np.diff(published)
    k = np.array([round(stamp_ns(msg.header.stamp) / period_ns) for _, msg in measurements[:-1]])
    with_tick = [round(stamp_ns(msg.header.stamp) / period_ns) for _, msg in rec.decoded(topics.TICK.name)]
    with_clock = [round(stamp_ns(msg.clock) / period_ns) for _, msg in rec.decoded(topics.CLOCK_NAME)]
    tick = np.isin(k, with_tick)
    clock = np.isin(k, with_clock) & ~tick
    return {
        "plain_ms": _median_ms(took[~tick & ~clock]),
        "clock_ms": _median_ms(took[clock]),
        "tick_ms": _median_ms(took[tick]),
        "first_command_ms": float(commands[0].publish_time_ns * 1e-6 - published[0]),
        "slow_share": float(took[took > SLOW_SAMPLE_MS].sum() / took.sum()),
    }


def _ratio(value: float, floor: float) -> str:
    return f"{value:7.2f} ({value / floor:5.1f}x)" if floor > 0 else f"{value:7.2f}"


def main() -> None:
    """Run the benchmark and print its figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=600.0, help="real-time run length per executor (s)")
    parser.add_argument("--lockstep-duration", type=float, default=10.0, help="simulated length of the lockstep run")
    parser.add_argument(
        "--lockstep-runs", type=int, default=5, help="lockstep runs per scheduler (interleaved; 0: none)"
    )
    parser.add_argument("--executors", nargs="+", default=["single_threaded", "events"])
    parser.add_argument("--pings", type=int, default=2000, help="round trips of the floor's back-to-back ping-pong")
    parser.add_argument("--paced-pings", type=int, default=500, help="round trips of the floor's ping-pong paced at T")
    parser.add_argument("--no-hogs", action="store_true", help="skip the run with both cores hogged")
    parser.add_argument("--no-cfs", action="store_true", help="skip the run on the normal scheduler")
    parser.add_argument(
        "--recorder-executor", choices=EXECUTORS, default=None, help="the recorder's executor (default: each run's)"
    )
    args = parser.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    print(f"ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')}, {os.cpu_count()} CPUs")
    floor = {e: pingpong(e, args.pings) for e in args.executors}
    # The loop's own pacing: one message per period, each after the processes sat idle (on this KVM
    # guest a hop after 20 ms idle costs several times a back-to-back one, even with idle CPUs polling).
    paced = {e: pingpong(e, args.paced_pings, period_s=T) for e in args.executors}
    # And as the real-time loop runs (SCHED_FIFO, idle CPUs polling): the floor of the fifo runs.
    try:
        paced_loop = {e: pingpong(e, args.paced_pings, period_s=T, as_the_loop=True) for e in args.executors}
    except RuntimeError as exc:
        print(f"{exc}; the fifo runs are measured against the plain paced floor")
        paced_loop = paced
    print(
        f"\nfloor: bare two-process JointState ping-pong, back to back ({args.pings} round trips) and one per "
        f"{T * 1e3:.0f} ms ({args.paced_pings}), the latter also as the loop runs (SCHED_FIFO {REALTIME_PRIORITY}, "
        "cpu_dma_latency 0):"
    )
    for e in args.executors:
        print(
            f"  {e:16} back to back p50 {floor[e]['p50_ms']:.3f} ms, p99 {floor[e]['p99_ms']:.3f} ms; "
            f"paced p50 {paced[e]['p50_ms']:.3f} ms, p99 {paced[e]['p99_ms']:.3f} ms; "
            f"paced as the loop p50 {paced_loop[e]['p50_ms']:.3f} ms, p99 {paced_loop[e]['p99_ms']:.3f} ms"
        )
    with tempfile.TemporaryDirectory(prefix="afti_bench_") as tmp:
        work = Path(tmp)
        rec = args.recorder_executor
        results = [realtime_run(e, args.duration, work, recorder_executor=rec) for e in args.executors]
        if not args.no_cfs:  # the same on the normal scheduler: what SCHED_FIFO buys
            results.append(
                realtime_run(args.executors[-1], args.duration, work, tag="_cfs", priority=0, recorder_executor=rec)
            )
        print(f"\nreal time, {args.duration:.0f} s per executor ({REALTIME_PARAMS.name}, all nodes + recorder);")
        print("fifo: the plant and the controller on SCHED_FIFO 50 (realtime_priority), cfs: the normal scheduler;")
        print("latencies in ms and (x) as a ratio to the paced floor's (one ping per T) of the same executor,")
        print("for the fifo runs the floor paced as the loop runs:")
        header = (
            f"{'run':16} {'samples':>8} {'expected':>8} {'p50 ms':>7} {'p99 ms':>7} {'max ms':>7} "
            f"{'overruns':>8} {'out p50':>7} {'s2c p50':>16} {'s2c p99':>16} {'rtt p50':>16} {'rtt p99':>16} stable"
        )
        print(header)
        for r in results:
            f = (paced if r["label"].endswith("cfs") else paced_loop)[r["executor"]]
            print(f"{r['label']:16} {r['samples']:8d} {r['expected']:8d} {r['period_p50_ms']:7.2f} "
                  f"{r['period_p99_ms']:7.2f} {r['period_max_ms']:7.2f} {r['overruns']:8d} {r['out_p50_ms']:7.2f} "
                  f"{_ratio(r['s2c_p50_ms'], f['p50_ms'])} {_ratio(r['s2c_p99_ms'], f['p99_ms'])} "
                  f"{_ratio(r['rtt_p50_ms'], f['p50_ms'])} {_ratio(r['rtt_p99_ms'], f['p99_ms'])} "
                  f"{r['stable']}")  # fmt: skip
        print("\nthe plant's frame (measurement publish to publish; with d > 0 a command acts at its sample + d,")
        print("so the controller's period may stretch while the frame holds), and the commands published")
        print("more than 5 ms after their sample:")
        for r in results:
            print(f"  {r['label']:16} frame p99 {r['frame_p99_ms']:.2f} ms, max {r['frame_max_ms']:.2f} ms; "
                  f"{r['commands_after_5ms']} commands > 5 ms of {r['samples']}")  # fmt: skip
        print("\nCPU per node (% of one core):")
        for r in results:
            total = sum(r["cpu"].values())
            print(
                f"  {r['label']:16} whole graph {total:.0f}%: "
                + ", ".join(f"{n} {c:.0f}%" for n, c in r["cpu"].items())
            )
        print(
            f"\nthe host beside each run: a probe on SCHED_FIFO {PROBE_PRIORITY} (above the loop) sleeping 1 ms"
            " again and again, how late it woke;\nthe loop's longest periods (at run time t, s):"
        )
        for r in results:
            host = r["host"]
            worst = ", ".join(f"{d * 1e3:.1f} ms at t = {t:.2f}" for d, t in host.get("worst", [])[:3])
            loop = ", ".join(f"{p:.1f} ms at t = {t:.2f}" for p, t in r["longest_periods"])
            print(f"  {r['label']:16} probe: {host.get('wakeups', 0)} wake-ups, {host.get('over_5ms', 0)} late by "
                  f"> 5 ms, latest {worst or '-'}{' (' + host['refused'] + ')' if host.get('refused') else ''}; "
                  f"loop: {loop}; {r['long_periods']} periods > {(T + STALL_S) * 1e3:.0f} ms, "
                  f"{r['long_periods_at_stalls']} of them over a probe stall > {STALL_S * 1e3:.0f} ms")  # fmt: skip
        print("\ngarbage collections per node (generation 2, which walk every unfrozen object; longest pause):")
        for r in results:
            print(f"  {r['label']:16} " + "; ".join(f"{n} {g}" for n, g in sorted(r["gc"].items())))
        if not args.no_hogs:
            executor = args.executors[-1]
            with Hogs() as hogs:
                hogged = realtime_run(executor, args.duration, work, tag="_hogged")
            print(f"\nwith {len(hogs.procs)} busy-loop processes hogging the cores ({hogged['label']}): samples "
                  f"{hogged['samples']} of {hogged['expected']}, period p99 {hogged['period_p99_ms']:.2f} ms, "
                  f"rtt p50/p99 {hogged['rtt_p50_ms']:.2f}/{hogged['rtt_p99_ms']:.2f} ms; "
                  f"the loop {'stayed stable' if hogged['stable'] else 'did NOT stay stable'}")  # fmt: skip
        if not args.lockstep_runs:
            return
        # Interleaved (cfs fifo cfs fifo ...): the host's noise falls on both alike; medians.
        factors: dict[str, list[float]] = {name: [] for name in LOCKSTEP_SCHEDULERS}
        samples: dict[str, list[dict[str, float]]] = {name: [] for name in LOCKSTEP_SCHEDULERS}
        failed: dict[str, str] = {}
        for i in range(args.lockstep_runs):
            for name in LOCKSTEP_SCHEDULERS:
                if name in failed:
                    continue
                try:
                    factor, _wall, times = lockstep_factor(args.lockstep_duration, work, name, tag=f"_{i}")
                except RuntimeError as exc:
                    failed[name] = str(exc)  # said below; that scheduler's figure is not printed
                    continue
                factors[name].append(factor)
                samples[name].append(times)
        base = floor[args.executors[0]]["p50_ms"]
        print(f"\nlockstep, {args.lockstep_duration:.0f} s simulated with the recorder, {args.lockstep_runs} runs each "
              f"(fifo: the plant and the controller on SCHED_FIFO {REALTIME_PRIORITY}):")  # fmt: skip
        for name, values in factors.items():
            if name in failed:
                print(f"  {name:5} not measured: {failed[name]}")
                continue
            factor = float(np.median(values))
            per_sample_ms = T / factor * 1e3
            print(f"  {name:5} real-time factor median {factor:5.1f} (runs {', '.join(f'{v:.1f}' for v in values)}); "
                  f"{per_sample_ms:.3f} ms per sample = {per_sample_ms / base:.1f}x the floor's round trip "
                  f"({args.executors[0]}, {base:.3f} ms)")  # fmt: skip
            med = {key: float(np.median([run[key] for run in samples[name]])) for key in samples[name][0]}
            print(f"  {'':5} a sample (median of the runs' medians): {med['plain_ms']:.3f} ms plain, "
                  f"{med['clock_ms']:.3f} with /clock, {med['tick_ms']:.3f} with the tick; the first command "
                  f"{med['first_command_ms']:.1f} ms after the first measurement; {med['slow_share']:.0%} of the "
                  f"wall in samples over {SLOW_SAMPLE_MS:g} ms")  # fmt: skip


if __name__ == "__main__":
    main()
