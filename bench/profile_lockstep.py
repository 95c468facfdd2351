"""Where a lockstep run spends its time: wall time and real-time factor per variant, and py-spy profiles.

Flies a lockstep case (default: 0.9M g command, healthy, 10 s simulated) through
the real node graph, with the recorder (:func:`afti_fcs.graph.demo.fly_recorded`)
and without it (the four control nodes in a :class:`~afti_fcs.graph.launcher.NodeGraph`),
on either executor, runs interleaved (A B A B ...). The wall time of a run is
the plant's, from its ``run_start`` event to ``run complete`` (start-up and
shutdown excluded), read from the time stamps of its log lines; the real-time
factor is simulated s per wall s. The figures printed are medians over the runs.

``--py-spy DIR`` also records every node of the first run of each variant with
py-spy (``py-spy record --format raw``, attached once the run has started, idle
samples excluded) and prints each node's top frames by own and total samples;
the collapsed stacks stay in DIR (feed them to flamegraph.pl or speedscope). Each
variant also prints the CPU time each node used per sample, from the run start
until the plant exited (/proc/PID/stat as bench_graph.py reads it, every 5 ms), and their sum over the
CPUs: the wall time a sample would take if the nodes' work packed the CPUs
perfectly.
py-spy is not a project requirement: ``.venv/bin/pip install py-spy``.

Run: ``ROS_DOMAIN_ID=63 .venv/bin/python bench/profile_lockstep.py --runs 3 --py-spy /tmp/afti_prof``.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import shutil
import statistics
import subprocess
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path

from bench_graph import cpu_seconds

from afti_fcs.core.data_files import config_dir
from afti_fcs.graph.demo import STOP_ORDER, check_exits, recorded_graph
from afti_fcs.graph.launcher import NodeGraph, NodeSpec
from afti_fcs.wire import topics

CASE = config_dir() / "params" / "cases" / "0.9M_g_command_healthy.yaml"
CONTROL = [topics.PLANT_NODE, topics.CONTROLLER_NODE, topics.COMMAND_NODE, topics.FAILURE_INJECTOR_NODE]
LOG_TIME = re.compile(r"\[(\d+\.\d+)\] \[plant_node\]: (.*)$")
VARIANTS = ("recorded", "bare", "recorded_events", "bare_events")
"""recorded: the four control nodes and the recorder (fly_recorded's graph); bare: the four alone;
_events: the four control nodes on the EventsExecutor (the recorder on its default, events; --set changes it)."""


def build_graph(variant: str, duration_s: float, log_dir: Path, extra: dict[str, dict[str, str]]) -> NodeGraph:
    """The graph of ``variant`` on the case, ``duration_s`` simulated (not started)."""
    overrides: dict[str, dict[str, str]] = {topics.PLANT_NODE: {"duration_s": str(duration_s)}}
    if variant.endswith("_events"):
        for name in CONTROL:
            overrides.setdefault(name, {})["executor"] = "events"
    for name, values in extra.items():
        overrides[name] = {**overrides.get(name, {}), **values}
    if variant.startswith("recorded"):
        return recorded_graph(CASE, log_dir / "run.mcap", log_dir, overrides=overrides)
    waits = "[" + ", ".join(CONTROL[1:]) + "]"
    plant = {"wait_for_nodes": waits, **overrides.get(topics.PLANT_NODE, {})}
    specs = [NodeSpec(topics.PLANT_NODE, CASE, plant)]
    specs += [NodeSpec(name, CASE, overrides.get(name, {})) for name in CONTROL[1:]]
    return NodeGraph(specs, log_dir=log_dir)


def plant_times(log: Path) -> tuple[float, float]:
    """(run_start, run complete) wall times (s since the epoch) from the plant's log lines."""
    start = end = None
    for line in log.read_text(encoding="utf-8", errors="replace").splitlines():
        m = LOG_TIME.search(line)
        if not m:
            continue
        if m.group(2).startswith("event run_start"):
            start = float(m.group(1))
        elif m.group(2).startswith("run complete"):
            end = float(m.group(1))
    if start is None or end is None:
        raise RuntimeError(f"no run_start / run complete in {log}")
    return start, end


def _wait_for_run_start(graph: NodeGraph) -> None:
    """Return once the plant has logged its run start (or after 120 s)."""
    log = graph.log_dir / f"{topics.PLANT_NODE}.log"
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline:
        if log.exists() and "event run_start" in log.read_text(encoding="utf-8", errors="replace"):
            return
        time.sleep(0.005)


def _meter_cpu(graph: NodeGraph, at_start: dict[str, float], latest: dict[str, float], done: threading.Event) -> None:
    """Each node's CPU time at the plant's run start into ``at_start``, then its latest reading into ``latest``
    every 5 ms until ``done`` (the plant's last reading is the one before its process went)."""

    def read_into(readings: dict[str, float]) -> None:
        for name, proc in graph.processes.items():
            with contextlib.suppress(OSError):  # the process is gone: its last reading stays
                readings[name] = cpu_seconds(proc.pid)

    _wait_for_run_start(graph)
    read_into(at_start)
    while not done.is_set():
        read_into(latest)
        done.wait(0.005)


def _spy_when_started(graph: NodeGraph, out_dir: Path, spies: list[subprocess.Popen]) -> None:
    """Attach py-spy to every node once the plant has logged its run start."""
    _wait_for_run_start(graph)
    spy = shutil.which("py-spy") or str(Path(__file__).resolve().parents[1] / ".venv" / "bin" / "py-spy")
    for name, proc in graph.processes.items():
        cmd = [spy, "record", "--pid", str(proc.pid), "--format", "raw", "--rate", "1000",
               "-o", str(out_dir / f"{name}.txt"), "--nonblocking"]  # fmt: skip
        spies.append(subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))


def fly(variant: str, duration_s: float, log_dir: Path, spy_dir: Path | None, extra) -> tuple[float, dict[str, float]]:
    """Fly one run; return its wall time (s, run start to run complete) and the CPU time (s) each node used
    from the run start until the plant exited."""
    graph = build_graph(variant, duration_s, log_dir, extra)
    spies: list[subprocess.Popen] = []
    at_start: dict[str, float] = {}
    latest: dict[str, float] = {}
    done = threading.Event()
    graph.start()
    meter = threading.Thread(target=_meter_cpu, args=(graph, at_start, latest, done), daemon=True)
    meter.start()
    watcher = None
    if spy_dir is not None:
        spy_dir.mkdir(parents=True, exist_ok=True)
        watcher = threading.Thread(target=_spy_when_started, args=(graph, spy_dir, spies), daemon=True)
        watcher.start()
    used: dict[str, float] = {}
    try:
        rc = graph.wait(topics.PLANT_NODE, 300.0)
        done.set()
        meter.join(5.0)
        used = {name: latest[name] - at_start[name] for name in at_start if name in latest}
    finally:
        done.set()
        exits = graph.stop(order=[n for n in STOP_ORDER if n in graph.processes])
        if watcher is not None:
            watcher.join(5.0)
        for spy in spies:
            spy.wait(30.0)
    check_exits(exits, rc, 300.0, log_dir)
    start, end = plant_times(log_dir / f"{topics.PLANT_NODE}.log")
    return end - start, used


def _frame(entry: str) -> str:
    """``function (file.py:line)`` of one raw py-spy frame, path shortened."""
    m = re.match(r"(.*) \((.*):(\d+)\)$", entry)
    if not m:
        return entry
    func, path, line = m.groups()
    for marker in ("site-packages/", "afti_fcs/", "lib/python3"):
        if marker in path:
            path = path[path.index(marker) :]
            break
    return f"{func} ({path}:{line})"


def summarize(raw: Path, top: int) -> str:
    """Top frames of one collapsed-stack file: by own samples, then by total (inclusive) samples."""
    own: Counter[str] = Counter()
    total: Counter[str] = Counter()
    n = 0
    for line in raw.read_text(encoding="utf-8", errors="replace").splitlines():
        stack, _, count = line.rpartition(" ")
        if not stack or not count.isdigit():
            continue
        c = int(count)
        frames = [_frame(f) for f in stack.split(";")]
        frames = [f for f in frames if not f.startswith(("process ", "thread "))]
        if not frames:
            continue
        n += c
        own[frames[-1]] += c
        for f in set(frames):
            total[f] += c
    if not n:
        return "  (no samples)"
    lines = [f"  {n} busy samples"]
    lines += [f"  own {100 * c / n:5.1f} %  {f}" for f, c in own.most_common(top)]
    lines += [f"  tot {100 * c / n:5.1f} %  {f}" for f, c in total.most_common(top + 8) if "<module>" not in f]
    return "\n".join(lines)


def parse_overrides(items: list[str]) -> dict[str, dict[str, str]]:
    """``node:key=value`` items as {node: {key: value}}."""
    out: dict[str, dict[str, str]] = {}
    for item in items:
        node, _, rest = item.partition(":")
        key, _, value = rest.partition("=")
        if not (node and key and value):
            raise SystemExit(f"--set expects node:key=value, found {item!r}")
        out.setdefault(node, {})[key] = value
    return out


def main() -> None:
    """Fly the variants interleaved and print wall time, real-time factor and (optionally) the profiles."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=10.0, help="simulated length of each run (s)")
    parser.add_argument("--runs", type=int, default=3, help="runs per variant (interleaved)")
    parser.add_argument("--variants", nargs="+", default=["recorded", "bare"], choices=VARIANTS)
    parser.add_argument("--set", nargs="*", default=[], metavar="NODE:KEY=VALUE", help="extra -p overrides")
    parser.add_argument("--py-spy", type=Path, default=None, metavar="DIR", help="profile the first run of each")
    parser.add_argument("--top", type=int, default=12, help="frames listed per node")
    parser.add_argument("--work", type=Path, default=None, help="where logs go (default: a temporary directory)")
    args = parser.parse_args()
    extra = parse_overrides(args.set)
    work = args.work or Path(tempfile.mkdtemp(prefix="afti_profile_"))
    walls: dict[str, list[float]] = {v: [] for v in args.variants}
    cpu: dict[str, dict[str, list[float]]] = {v: {} for v in args.variants}
    samples = round(args.duration / 0.02) + 1
    for i in range(args.runs):
        for variant in args.variants:
            spy_dir = args.py_spy / variant if args.py_spy is not None and i == 0 else None
            wall, used = fly(variant, args.duration, work / f"{variant}_{i}", spy_dir, extra)
            walls[variant].append(wall)
            for name, seconds in used.items():
                cpu[variant].setdefault(name, []).append(seconds)
            print(f"run {i} {variant:16s} wall {wall:6.3f} s  RTF {args.duration / wall:5.1f}", flush=True)
    print(f"\n{args.duration:g} s lockstep case, median of {args.runs} (logs in {work}):")
    for variant, values in walls.items():
        med = statistics.median(values)
        per_sample_ms = med / samples * 1e3
        print(f"  {variant:16s} wall {med:6.3f} s  RTF {args.duration / med:5.1f}  ({per_sample_ms:.2f} ms/sample; "
              f"runs {', '.join(f'{v:.3f}' for v in values)})")  # fmt: skip
        if cpu[variant]:
            per_node = {name: statistics.median(v) / samples * 1e3 for name, v in sorted(cpu[variant].items())}
            listed = ", ".join(f"{name} {ms:.3f}" for name, ms in per_node.items())
            total, cpus = sum(per_node.values()), os.cpu_count() or 1
            print(f"  {'':16s} CPU ms per sample (median): {listed}; all {total:.3f} "
                  f"(on {cpus} CPUs at least {total / cpus:.3f} ms of wall)")  # fmt: skip
    if args.py_spy is not None:
        for variant in args.variants:
            for raw in sorted((args.py_spy / variant).glob("*.txt")):
                print(f"\n[{variant}] {raw.stem}\n{summarize(raw, args.top)}")


if __name__ == "__main__":
    main()
