"""A standby controller started into a running real-time loop: does the loop stall, with and without the profile?

Flies the real-time headline graph (``config/params/demo/g_command_failure_realtime.yaml``: 0.9M, 9 g,
right tail floating at 2 s, the recorder on) and starts ``controller_standby`` into it ``--join-s`` after
the graph (the run starts some 3-5 s after the graph; the joins land 0.5-3 s into the 6 s run). Each
join is a new participant, and every process that sends to it opens its shared-memory ports then
(Fast DDS 2.14, ``Port::healthy_check``). Runs alternate between two arms, A B A B:

- ``profile``: the nodes load ``config/fastdds/afti_fcs_profiles.xml`` (afti_fcs/wire/dds_profile.py),
  as every afti_fcs process does;
- ``fast_dds_defaults``: ``FASTRTPS_DEFAULT_PROFILES_FILE`` names an empty profile, so the ports have
  Fast DDS's own ``healthy_check_timeout_ms`` (1000 ms).

Per run it prints the longest gap between the primary's commands in the recording (publish times) and
how many gaps were over 40 ms (two frames); per arm, how many joins had a gap over 100 ms and the
largest gap. A gap of about 333 ms is Fast DDS's check sleeping a third of its 1000 ms.

    ROS_DOMAIN_ID=64 .venv/bin/python bench/bench_standby_join.py --runs 12

About 15 s a run.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from afti_fcs.core.data_files import config_dir
from afti_fcs.graph.demo import STOP_ORDER, recorded_graph
from afti_fcs.graph.launcher import NodeSpec
from afti_fcs.recording.reader import open_recording
from afti_fcs.wire import topics
from afti_fcs.wire.dds_profile import FAST_DDS_DEFAULTS_XML, PROFILE_ENV

PARAMS = config_dir() / "params" / "demo" / "g_command_failure_realtime.yaml"
ARMS = ("profile", "fast_dds_defaults")
STALL_S = 0.1
"""A gap between commands this long is a stall: five frames, far beyond the host's scheduling noise (20-26 ms)."""


def command_gaps_s(mcap: Path) -> np.ndarray:
    """Gaps (s) between consecutive recorded commands, by their publish times."""
    sent = np.array([m.publish_time_ns for m in open_recording(mcap).on(topics.ACTUATOR_COMMAND.name)]) * 1e-9
    return np.diff(sent)


def fly_one(arm: str, join_s: float, work: Path) -> np.ndarray:
    """One run of ``arm`` with a standby started ``join_s`` after the graph; the command gaps (s)."""
    run_dir = Path(tempfile.mkdtemp(prefix=f"{arm}_", dir=work))
    graph = recorded_graph(PARAMS, run_dir / "run.mcap", run_dir / "logs")
    if arm == "fast_dds_defaults":
        empty = work / "fast_dds_defaults.xml"
        empty.write_text(FAST_DDS_DEFAULTS_XML, encoding="utf-8")
        graph.env[PROFILE_ENV] = str(empty)
    else:
        graph.env.pop(PROFILE_ENV, None)  # each node points Fast DDS at the shipped profile itself
    try:
        graph.start()
        time.sleep(join_s)
        graph.join(NodeSpec(topics.CONTROLLER_NODE, PARAMS, {"role": "standby"}, name=topics.CONTROLLER_STANDBY))
        graph.wait(topics.PLANT_NODE, 60.0)
    finally:
        graph.stop(order=[n for n in STOP_ORDER if n in graph.processes])
    return command_gaps_s(run_dir / "run.mcap")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=12, help="runs per arm (alternating)")
    parser.add_argument("--join-s", type=float, default=6.0, help="standby start after the graph's (s); +0, 0.5, 1")
    parser.add_argument("--work", type=Path, default=None, help="where runs go (default: a temporary directory)")
    args = parser.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    work = args.work or Path(tempfile.mkdtemp(prefix="afti_standby_join_"))
    work.mkdir(parents=True, exist_ok=True)
    largest: dict[str, list[float]] = {arm: [] for arm in ARMS}
    for i in range(args.runs):
        for arm in ARMS:
            gaps = fly_one(arm, args.join_s + 0.5 * (i % 3), work)
            largest[arm].append(float(gaps.max()))
            print(f"run {i:2d} {arm:18s} longest command gap {gaps.max() * 1e3:6.1f} ms, "
                  f"{int(np.sum(gaps > 0.04))} over 40 ms", flush=True)  # fmt: skip
    print(f"\nstandby joins into the real-time headline loop, {args.runs} per arm (runs in {work}):")
    for arm in ARMS:
        g = np.array(largest[arm]) * 1e3
        print(f"  {arm:18s} joins with a gap > {STALL_S * 1e3:.0f} ms: {int(np.sum(g > STALL_S * 1e3))} of {len(g)}; "
              f"longest gap median {statistics.median(g):.1f} ms, max {g.max():.1f} ms")  # fmt: skip


if __name__ == "__main__":
    main()
