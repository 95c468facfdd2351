"""Frame-synchronous timing through the node graph: the command of sample k acts at t_k + d, by its stamp.

Lockstep flies the batch simulator's delay exactly: every sample within 1e-9
relative of ``simulate_case(..., SimulationOptions(computation_delay_s=d))``,
for 0 < d < T and for d = T (the frame-synchronous flight computer), through a
mid-run failure off the sample grid. Real time: a command arriving after its
instant is an overrun, counted in /diagnostics, on /afti/events and in
run_complete, and the previous command stays.
Real node processes on loopback with a domain of their own (test/support/process.py).
"""

from __future__ import annotations

import domain_coordinator
import numpy as np
import pytest
from support.loops import relative_error
from support.process import PARAMS, fly

from afti_fcs.core.cases import load_case
from afti_fcs.core.delay_design import case_gains
from afti_fcs.core.runs import default_duration_s, design_case, simulate_case
from afti_fcs.core.simulation import SimulationOptions
from afti_fcs.core.units import outputs_from_si, states_from_si
from afti_fcs.wire import topics
from afti_fcs.wire.messages import status_values
from afti_fcs.wire.records import EventKind, RunEvent

pytestmark = pytest.mark.graph

T = 0.02  # the thesis' period (Table 5-1)
T_NS = 20_000_000
REL = 1e-9  # lockstep reproduces the batch simulator within 1e-9 relative (as test_distributed_loop.py)
FAILURE_S = 1.01  # the right tail floats free off the sample grid, inside a period
DETECTION_S = 0.1

LOCKSTEP_RUNS = {
    # id: (flight condition, maneuver, computation delay d, the controller's delay_design)
    # 0.6M g command (Table D-1): stable up to 7.5 ms of delay (README), so 0 < d = 5 ms < T.
    "fraction-of-a-frame": ("0.6M", "g_command", 0.005, "thesis"),
    # 0.6M longitudinal translation (Table D-5): the one thesis design stable with a whole frame (27.7 ms).
    "one-frame": ("0.6M", "longitudinal_translation", T, "thesis"),
    # The headline: 0.9M g command (Tables 5-1/5-2) with a frame of delay, flown by the delay-tolerant
    # design (the predictor; the thesis design is unstable beyond 3.0 ms).
    "one-frame-predictor": ("0.9M", "g_command", T, "predictor"),
}


def _options(case, delay_s: float) -> SimulationOptions:
    return SimulationOptions(
        duration_s=default_duration_s(case.command),
        computation_delay_s=delay_s,
        failure_time_s=FAILURE_S,
        detection_delay_s=DETECTION_S,
    )


@pytest.fixture(scope="module")
def lockstep_runs(tmp_path_factory):
    """Fly each LOCKSTEP_RUNS case once in lockstep, failure at 1.01 s, gain swap 0.1 s later."""
    runs = {}
    for run_id, (fc, maneuver, delay, design) in LOCKSTEP_RUNS.items():
        overrides = {
            "plant_node": {"computation_delay_s": str(delay)},
            "controller_node": {
                "computation_delay_s": str(delay),
                "detection_delay_s": str(DETECTION_S),
                "delay_design": design,
            },  # fmt: skip
            "failure_injector_node": {"failure_time_s": str(FAILURE_S)},
        }
        with domain_coordinator.domain_id() as domain:
            params = PARAMS / "cases" / f"{fc}_{maneuver}_healthy.yaml"
            runs[run_id] = fly(params, domain, tmp_path_factory.mktemp(run_id), overrides=overrides)
    return runs


def test_the_one_frame_case_is_stable_with_a_frame_of_delay():
    # Why that case: its healthy and failed designs survive d = T (simulation.critical_delay_s).
    for kind in ("healthy", "failed"):
        assert design_case(load_case("0.6M", "longitudinal_translation", kind)).critical_delay_s() > T


@pytest.mark.parametrize("run_id", list(LOCKSTEP_RUNS))
def test_lockstep_flies_the_batch_simulators_delay(lockstep_runs, run_id):
    run = lockstep_runs[run_id]
    run.assert_clean()
    fc, maneuver, delay, design = LOCKSTEP_RUNS[run_id]
    case = load_case(fc, maneuver, "healthy")
    twin = load_case(fc, maneuver, "failed")
    gains = case_gains(case, delay, design), case_gains(twin, delay, design)
    batch = simulate_case(case, _options(case, delay), gains=gains[0], failed_gains=gains[1])
    n = len(batch.t_s)
    col = run.collector
    errors = {}
    stamps, x_si = col.vectors(topics.STATE)
    np.testing.assert_array_equal(stamps, np.arange(n) * T_NS)  # every sample, in order, exactly once
    errors["x"] = relative_error(np.array([states_from_si(v) for v in x_si]), batch.x)
    c_stamps, command = col.vectors(topics.ACTUATOR_COMMAND)
    np.testing.assert_array_equal(c_stamps, np.arange(n) * T_NS)
    errors["command"] = relative_error(command, batch.command)
    _, e_si = col.vectors(topics.ERROR)
    _, z_si = col.vectors(topics.INTEGRATOR)
    errors["e"] = relative_error(np.array([outputs_from_si(v) for v in e_si]), batch.e)
    errors["z"] = relative_error(np.array([outputs_from_si(v) for v in z_si]), batch.z)
    # The surfaces at sample k: the deflections, and the rates under the command acting then (not the new one).
    _, deflection = col.vectors(topics.SURFACES)
    _, rate = col.vectors(topics.SURFACES, "velocity")
    np.testing.assert_array_equal(np.isnan(deflection), np.isnan(batch.deflection))  # the tail floats at the same k
    errors["deflection"] = relative_error(deflection, batch.deflection)
    errors["rate"] = relative_error(rate, batch.rate)
    print(f"{run_id} (d = {delay} s): max relative error vs batch {errors}")
    assert max(errors.values()) < REL, errors
    # The delay matters: the same case with d = 0 is far from this run (so 1e-9 is not agreement by default).
    undelayed = simulate_case(case, _options(case, 0.0), gains=gains[0], failed_gains=gains[1])
    assert relative_error(np.array([states_from_si(v) for v in x_si]), undelayed.x) > 1e-4
    # The tail failed inside the period [1.00, 1.02) and the gains swapped at the first sample past 1.11 s.
    events = {e.kind: e for m in col.got(topics.EVENTS) for e in RunEvent.from_msg(m)}
    assert events[EventKind.FAILURE_APPLIED].time_s == pytest.approx(FAILURE_S, abs=1e-9)
    assert events[EventKind.RECONFIGURED].stamp_ns == 56 * T_NS  # ceil(1.11 / 0.02) = 56
    # Lockstep cannot overrun; the plant says which delay it flew.
    plant = [s for m in col.got(topics.DIAGNOSTICS) for s in [m.status[0]] if s.name == "afti_fcs/plant_node"]
    values = {kv.key: kv.value for kv in plant[-1].values}
    assert float(values["computation_delay_s"]) == delay and values["command_overruns"] == "0"


def _realtime(domain, tmp_path, delay_s: float, duration_s: float = 3.0):
    """0.6M longitudinal translation in real time (the case stable with d = T), no failure."""
    realtime = {"mode": "realtime", "use_sim_time": "false"}
    overrides = {
        "plant_node": {**realtime, "computation_delay_s": str(delay_s), "duration_s": str(duration_s)},
        "controller_node": {**realtime, "computation_delay_s": str(delay_s)},
        "command_node": realtime,
        "failure_injector_node": {**realtime, "failure_time_s": "-1.0"},
    }
    params = PARAMS / "cases" / "0.6M_longitudinal_translation_healthy.yaml"
    run = fly(params, domain, tmp_path, overrides=overrides, timeout_s=60.0)
    run.assert_clean()
    events = [e for m in run.collector.got(topics.EVENTS) for e in RunEvent.from_msg(m)]
    complete = next(e for e in events if e.kind is EventKind.RUN_COMPLETE and e.node == "plant_node")
    overrun_events = [e for e in events if e.kind is EventKind.COMMAND_OVERRUN]
    return run, complete, overrun_events


def test_realtime_overruns_are_counted_with_a_frame_of_delay(domain, tmp_path):
    """d = T in real time: a command on time waits for its frame; one later than that is counted, not applied."""
    run, complete, overrun_events = _realtime(domain, tmp_path, T)
    overruns = int(complete.details["command_overruns"])
    print(f"real time, d = T: {overruns} overruns in {complete.details['samples']} samples")
    # Every overrun is in the events (each stands for those since the previous one), each says how late.
    assert sum(int(e.details["overruns"]) for e in overrun_events) == overruns
    for e in overrun_events:
        assert float(e.details["max_lateness_s"]) > 0.0
        assert float(e.details["computation_delay_s"]) == T
    # A round trip of a few ms against a 20 ms frame: most commands are on time, and the loop holds.
    commands = run.collector.count(topics.ACTUATOR_COMMAND)
    assert overruns < 0.5 * commands
    # The plant's round trips: the whole run's (every command it took, to 10 us) and, over a run shorter
    # than 2000 commands, the live figure of its last 2000 are of the same commands. Its last status
    # heard (the final one may come after the collector stopped), each figure of that one status.
    plant = [m for m in run.collector.got(topics.DIAGNOSTICS) if m.status[0].name == "afti_fcs/plant_node"]
    values = status_values(plant[-1])
    assert 0 < int(values["command_latency_run_count"]) == int(values["commands_read"]) <= commands
    run_median = float(values["command_latency_run_median_s"])
    assert 0.0 < run_median < T
    assert run_median == pytest.approx(float(values["command_latency_median_s"]), abs=1e-4)
    assert run_median <= float(values["command_latency_run_p99_s"]) <= float(values["command_latency_run_max_s"])
    _, x_si = run.collector.vectors(topics.STATE)
    assert np.all(np.isfinite(x_si))


def test_realtime_commands_later_than_their_instant_never_act(domain, tmp_path):
    """d = 1 us, less than any DDS round trip: every command is an overrun, so the surfaces stay at trim."""
    run, complete, overrun_events = _realtime(domain, tmp_path, 1e-6, duration_s=2.0)
    col = run.collector
    commands = col.count(topics.ACTUATOR_COMMAND)
    overruns = int(complete.details["command_overruns"])
    # Commands sent after the plant's last sample may not have reached it: all those it got overran.
    assert commands - 2 <= overruns <= commands and overruns > 50
    assert sum(int(e.details["overruns"]) for e in overrun_events) == overruns
    # Rate-limited: about one event a second of run time, not one per late command.
    assert 1 <= len(overrun_events) <= 4
    first = overrun_events[0].details
    assert float(first["lateness_s"]) > 0.0
    assert float(first["due_s"]) == pytest.approx(float(first["sample_time_s"]) + 1e-6, abs=1e-12)
    # No command ever acted: trim throughout (zero perturbation), and the plant says so.
    _, deflection = col.vectors(topics.SURFACES)
    np.testing.assert_array_equal(deflection, 0.0)
    plant = [m.status[0] for m in col.got(topics.DIAGNOSTICS) if m.status[0].name == "afti_fcs/plant_node"]
    assert any(int({kv.key: kv.value for kv in s.values}["command_overruns"]) > 0 for s in plant)
