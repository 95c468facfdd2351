"""summary.json of ``afti-fcs demo --realtime``: its keys (a contract) and values, from recordings.

No node runs here: each recording is written as the recorder would have written
a real-time run of the demo scenario (config/params/demo/g_command_failure_realtime.yaml),
its trajectory the batch simulator's run of that scenario (the predictor design
at d = T), with wall-clock stamps, command log times a known round trip after
their stamps, the controller's timing and the plant's events. The real-time graph
test (test/nodes/test_distributed_loop.py) and ``afti-fcs demo --realtime`` fly it.
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from afti_fcs.core.indices import Output, State
from afti_fcs.core.units import OUTPUT_NAMES, STATE_NAMES, SURFACE_NAMES, outputs_to_si, states_to_si, surfaces_to_si
from afti_fcs.graph.demo import EXECUTORS, batch_result, demo_params_file, scenario_parameters
from afti_fcs.graph.realtime_summary import SUMMARY_KEYS, demo_summary, summarize_run
from afti_fcs.recording.batch import serialize
from afti_fcs.recording.writer import Rosbag2McapWriter
from afti_fcs.wire import topics
from afti_fcs.wire.messages import MEASUREMENT_NAMES, TIMING_NAMES, diagnostic_array, header, joint_state
from afti_fcs.wire.records import EventKind, RunEvent, RunMetadata

PARAMS = demo_params_file(True)
T = 0.02  # Table 5-1's T
T_NS = 20_000_000
T0_NS = 1_800_000_000_000_000_000  # the run's start, wall clock
DURATION_S = 6.0  # the demo scenario's duration_s
EXPECTED = 300  # 6 s at 50 Hz

TOPICS = (
    topics.MEASUREMENT, topics.STATE, topics.SURFACES, topics.ACTUATOR_COMMAND, topics.REFERENCE, topics.TIMING,
    topics.EVENTS, topics.RUN_START, topics.DIAGNOSTICS,
)  # fmt: skip


@pytest.fixture(scope="module")
def batch():
    """The batch run of the demo scenario: 0.9M g command, tail fails at 2 s, swap at 2.1 s, d = T, predictor."""
    result, _case = batch_result(PARAMS, "keep")
    return result


def write_run(
    path,
    result,
    *,
    round_trip_s: np.ndarray,
    period_s: np.ndarray,
    overruns: int | None = 0,
    reconfigured: bool = True,
    complete: bool = True,
):
    """Write ``result`` (thesis units) as the recorder writes a real-time run; return ``path``.

    Sample k (k = 1..300, as the plant samples after t = 0) is stamped T0 + kT; its
    command is logged ``round_trip_s[k - 1]`` after that stamp. ``overruns``: the
    plant's run_complete (``complete``) or, without it, its last /diagnostics.
    """
    nan8 = np.full(len(STATE_NAMES), np.nan)
    with Rosbag2McapWriter(path) as writer:
        for topic in TOPICS:
            writer.add_topic(topic.name, topic.type_name, [topic.qos])

        def put(topic, stamp: int, msg, delay_ns: int = 300_000) -> None:
            writer.write(topic.name, serialize(topic.type_name, msg), log_time_ns=stamp + delay_ns,
                         publish_time_ns=stamp)  # fmt: skip

        def event(kind: EventKind, node: str, stamp: int, **details) -> None:
            msg = RunEvent(kind, node, (stamp - T0_NS) * 1e-9, stamp, details={k: str(v) for k, v in details.items()})
            put(topics.EVENTS, stamp, msg.to_msg())

        put(topics.RUN_START, T0_NS, header(T0_NS))
        event(EventKind.RUN_START, topics.PLANT_NODE, T0_NS)
        for k in range(1, EXPECTED + 1):
            stamp = T0_NS + k * T_NS
            if reconfigured and k == 105:  # the first sample at or after 2.0 + 0.1 s
                event(EventKind.RECONFIGURED, topics.CONTROLLER_NODE, stamp, model="failed", policy="keep")
            y = outputs_to_si(result.y[k])
            put(topics.MEASUREMENT, stamp, joint_state(stamp, MEASUREMENT_NAMES, np.concatenate([y, nan8])))
            put(topics.STATE, stamp, joint_state(stamp, STATE_NAMES, states_to_si(result.x[k]), nan8))
            put(topics.SURFACES, stamp, joint_state(stamp, SURFACE_NAMES, surfaces_to_si(result.deflection[k])))
            put(topics.REFERENCE, stamp, joint_state(stamp, OUTPUT_NAMES, outputs_to_si(result.v[k])))
            command = joint_state(stamp, SURFACE_NAMES, surfaces_to_si(result.command[k]))
            put(topics.ACTUATOR_COMMAND, stamp, command, delay_ns=int(round(round_trip_s[k - 1] * 1e9)))
            timing = [period_s[k - 1], 4e-4, round_trip_s[k - 1], float(period_s[k - 1] > 1.5 * T)]
            put(topics.TIMING, stamp, joint_state(stamp, TIMING_NAMES, timing))
        end = T0_NS + EXPECTED * T_NS
        diagnostics = {"computation_delay_s": T}
        if overruns is not None:
            diagnostics["command_overruns"] = overruns
        put(topics.DIAGNOSTICS, end, diagnostic_array(end, f"afti_fcs/{topics.PLANT_NODE}", "flying", diagnostics))
        if complete:
            event(EventKind.RUN_COMPLETE, topics.PLANT_NODE, end, samples=EXPECTED, late_samples=0,
                  command_overruns=overruns)  # fmt: skip
        metadata = RunMetadata(mode="realtime", flight_condition="0.9M", maneuver="g_command", sampling_time_s=T)
        writer.finish(metadata.to_metadata())
    return path


def summarize(path, executor: str = "single_threaded"):
    return summarize_run(path, executor=executor, duration_s=DURATION_S, computation_delay_s=T)


def test_the_demo_scenario_is_the_headline():
    plant, controller, injector = scenario_parameters(PARAMS)
    # 0.9M g command (Tables 5-1/5-2), limits on, 6 s; the right tail floats at 2 s, gains swap 0.1 s later.
    assert (plant["flight_condition"], plant["maneuver"], plant["mode"]) == ("0.9M", "g_command", "realtime")
    assert plant["limits"] is True and plant["duration_s"] == DURATION_S
    assert injector["failure_time_s"] == 2.0 and injector["failure_type"] == "right_tail_floating"
    assert controller["detection_delay_s"] == 0.1
    # Frame-synchronous: d = T on both ends of the loop, flown by the delay-tolerant design (auto: the predictor).
    assert plant["computation_delay_s"] == controller["computation_delay_s"] == T
    assert controller["delay_design"] == "auto"
    assert set(EXECUTORS) == {"single_threaded", "events"}


def test_summary_json_keys_and_values_from_two_recorded_runs(batch, tmp_path):
    rng = np.random.default_rng(1984)
    trips = {e: 2e-3 + rng.exponential(1e-3, EXPECTED) for e in EXECUTORS}
    periods = {e: T + rng.normal(0.0, 1e-3, EXPECTED) for e in EXECUTORS}
    overruns = {"single_threaded": 2, "events": 1}
    runs = []
    for executor in EXECUTORS:
        path = write_run(tmp_path / f"{executor}.mcap", batch, round_trip_s=trips[executor],
                         period_s=periods[executor], overruns=overruns[executor])  # fmt: skip
        runs.append(summarize(path, executor))
    summary = json.loads(json.dumps(demo_summary(runs), allow_nan=False))  # strict JSON: no NaN
    # The contract: exactly these top-level keys, in this order, then the per-executor breakdown.
    assert list(summary) == [*SUMMARY_KEYS, "runs"]
    assert [list(r) for r in summary["runs"]] == [["executor", *SUMMARY_KEYS]] * 2
    assert [r["executor"] for r in summary["runs"]] == list(EXECUTORS)
    a_np_final = round(float(batch.y[EXPECTED, Output.A_NP]), 4)
    assert 8.5 < a_np_final < 9.0  # the batch run settles just under the 9 g command (Table 5-1)
    assert (
        summary
        == {
            "flight_condition": "0.9M",
            "maneuver": "g_command",
            "mode": "realtime",
            "computation_delay_s": T,
            "stable": True,
            "reconfigured": True,
            "a_np_final_g": a_np_final,
            "samples": 2 * EXPECTED,  # the total of the runs
            "expected_samples": 2 * EXPECTED,
            # Percentiles of both runs' round trips together (the log time minus the stamp, exact to the ns).
            "round_trip_p50_ms": pytest.approx(np.percentile(np.concatenate(list(trips.values())), 50) * 1e3, abs=1e-3),
            "round_trip_p99_ms": pytest.approx(np.percentile(np.concatenate(list(trips.values())), 99) * 1e3, abs=1e-3),
            # The controller's period, its first sample (no period yet) left out.
            "period_p99_ms": pytest.approx(
                np.percentile(np.concatenate([periods[e][1:] for e in EXECUTORS]), 99) * 1e3, abs=1e-3
            ),  # fmt: skip
            "overruns": 3,
            "runs": summary["runs"],
        }
    )
    for r, executor in zip(summary["runs"], EXECUTORS):
        assert r["samples"] == r["expected_samples"] == EXPECTED
        assert r["overruns"] == overruns[executor]
        assert r["round_trip_p99_ms"] == pytest.approx(np.percentile(trips[executor], 99) * 1e3, abs=1e-3)
        assert r["stable"] and r["reconfigured"] and r["a_np_final_g"] == a_np_final


def test_a_run_past_30_deg_of_alpha_makes_the_demo_unstable(batch, tmp_path):
    trips, periods = np.full(EXPECTED, 3e-3), np.full(EXPECTED, T)
    calm = summarize(write_run(tmp_path / "calm.mcap", batch, round_trip_s=trips, period_s=periods))
    diverged = batch.x.copy()
    diverged[200:, State.ALPHA] = np.radians(31.0)  # beyond the linear model's range
    wild = write_run(tmp_path / "wild.mcap", replace(batch, x=diverged), round_trip_s=trips, period_s=periods)
    bad = summarize(wild, "events")
    assert calm.stable and not bad.stable and "alpha" in bad.why_unstable()
    summary = demo_summary([calm, bad])
    assert summary["stable"] is False and [r["stable"] for r in summary["runs"]] == [True, False]


def test_a_run_short_of_its_command_is_unstable_and_reported_as_the_worst(batch, tmp_path):
    trips, periods = np.full(EXPECTED, 3e-3), np.full(EXPECTED, T)
    calm = summarize(write_run(tmp_path / "calm.mcap", batch, round_trip_s=trips, period_s=periods))
    y = batch.y.copy()
    y[-1, Output.A_NP] = 8.0  # 1 g short of the 9 g command: beyond 5 %
    short = summarize(write_run(tmp_path / "short.mcap", replace(batch, y=y), round_trip_s=trips, period_s=periods),
                      "events")  # fmt: skip
    assert not short.stable and "8.00 g against 9.00 g" in short.why_unstable()
    summary = demo_summary([calm, short])
    assert summary["stable"] is False
    assert summary["a_np_final_g"] == 8.0  # the whole demo reports the run farthest from its command


def test_a_run_without_the_swap_or_the_plants_completion(batch, tmp_path):
    trips, periods = np.full(EXPECTED, 3e-3), np.full(EXPECTED, T)
    path = write_run(tmp_path / "run.mcap", batch, round_trip_s=trips, period_s=periods, overruns=4,
                     reconfigured=False, complete=False)  # fmt: skip
    run = summarize(path)
    assert not run.reconfigured
    assert run.overruns == 4  # from the plant's last /diagnostics
    assert run.samples == EXPECTED  # the recorded measurements
    assert demo_summary([run])["reconfigured"] is False


def test_the_demo_writes_summary_json_and_exits_1_when_a_run_is_unstable(batch, tmp_path, monkeypatch):
    """``afti-fcs demo --realtime`` end to end, its flights replaced by recordings (the events run short of 9 g)."""
    from afti_fcs.graph import demo
    from afti_fcs.reports import comparison

    y = batch.y.copy()
    y[-1, Output.A_NP] = 8.0
    flown_results = {"single_threaded": batch, "events": replace(batch, y=y)}
    flown_overrides = []

    def fly_recorded(params_file, mcap, log_dir, *, overrides, label):
        executor = mcap.stem.removeprefix("realtime_")
        flown_overrides.append(overrides)
        mcap.parent.mkdir(parents=True, exist_ok=True)
        write_run(mcap, flown_results[executor], round_trip_s=np.full(EXPECTED, 3e-3), period_s=np.full(EXPECTED, T))
        return demo.FlownRun(label=label, mcap=mcap, exits=[])

    monkeypatch.setattr(demo, "fly_recorded", fly_recorded)
    monkeypatch.setattr(comparison, "write_figures", lambda runs, out_dir, stem: [])  # matplotlib: seconds, not asked
    lines = []
    status = demo.run_demo(tmp_path, realtime=True, echo=lines.append)
    assert status == 1
    warnings = [line for line in lines if line.startswith("afti-fcs: warning:")]
    assert len(warnings) == 1 and "\n" not in warnings[0] and "events: final A_np 8.00 g" in warnings[0]
    # Each run on its executor, every node of it: the four control nodes and the recorder.
    for executor, overrides in zip(EXECUTORS, flown_overrides):
        assert overrides == {node: {"executor": executor} for node in (*topics.CONTROL_NODES, topics.RECORDER_NODE)}
    summary = json.loads((tmp_path / "summary.json").read_text(encoding="utf-8"))
    assert list(summary) == [*SUMMARY_KEYS, "runs"]
    assert summary["stable"] is False and summary["a_np_final_g"] == 8.0
    assert [r["stable"] for r in summary["runs"]] == [True, False]
    assert (tmp_path / "realtime_events_vs_batch" / "report.md").is_file()
