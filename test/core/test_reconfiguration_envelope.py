"""The reconfiguration envelope's criteria, judged against the thesis and the physics of the failed loop."""

from __future__ import annotations

import math

import numpy as np
import pyarrow as pa
import pytest

from afti_fcs.core.batch_simulation import Scenario, simulate_batch
from afti_fcs.core.cases import load_case
from afti_fcs.core.controller import IntegratorPolicy
from afti_fcs.core.indices import Surface
from afti_fcs.core.reconfiguration_envelope import (
    METRIC_COLUMNS,
    SETTLING_LIMIT_S,
    batch_metrics,
    reconfiguration_envelope,
    run_metrics,
)
from afti_fcs.core.runs import design_case

FLAPERON_LIMIT_DEG = 20.0  # Table 3-1
POLICIES = list(IntegratorPolicy)


@pytest.fixture(scope="module")
def g_command_rows() -> list[dict[str, object]]:
    """0.9M g-command, the right tail floating 1 s in, the swap at once, each integrator policy."""
    case = load_case("0.9M", "g_command", "healthy")
    scenarios = [Scenario.of(case, failure_time_s=1.0, detection_delay_s=0.0, integrator_policy=p) for p in POLICIES]
    return batch_metrics(simulate_batch(scenarios))


@pytest.mark.parametrize("policy", POLICIES, ids=[p.value for p in POLICIES])
def test_the_thesis_failure_reconfigured_at_once_survives_the_9g_pull(g_command_rows, policy):
    # Ch. V-1: with the failed model's gains (Table 5-2) the 9 g pull-up is flown with the right tail
    # floating, longitudinal responses "change very little", every surface within Table 3-1 (Figures 5-5, 5-7)
    row = next(r for r in g_command_rows if r["policy"] == policy.value)
    assert row["error"] is None and row["reconfiguration_time_s"] == pytest.approx(1.0)
    assert row["within_limits"] and row["peak_position_fraction"] < 1.0
    assert row["bounded"] and row["peak_load_g"] < 9.5  # the commanded 9 g, not a departure
    assert row["retracks"] and 0.0 <= row["retrack_time_s"] <= SETTLING_LIMIT_S
    assert row["survives"] and row["verdict"] == "survives"


def test_the_healthy_9g_pull_without_a_failure_survives():
    # Ch. V-1, Figures 5-4 and 5-6: the healthy 9 g pull-up keeps every surface inside Table 3-1; without a
    # failure the run is its own reference for (c)
    case = load_case("0.9M", "g_command", "healthy")
    (row,) = batch_metrics(simulate_batch([Scenario.of(case)]))
    assert row["failure_time_s"] is None and row["reconfiguration_time_s"] is None
    assert row["within_limits"] and row["bounded"] and row["retracks"] and row["retrack_time_s"] == 0.0
    assert row["peak_position_fraction"] == pytest.approx(row["baseline_position_fraction"], rel=1e-12)


def test_the_floating_tail_is_not_judged_after_it_floats(g_command_rows):
    row = g_command_rows[0]
    assert row["failure"] == "right_tail_floating" and row["failed_surface"] == "right_tail"
    # the floating tail's deflection is no longer modelled (NaN): at most its value at the failure instant counts
    assert row["peak_surface"] != "right_tail"


def test_never_reconfigured_the_healthy_law_overdrives_the_flaperons():
    # 1.6M g-command. Not told of the failure, the healthy law keeps commanding roll as the aileron
    # da through both tail halves and both flaperons (Eq. 2-3 mixing); the floating right tail gives
    # nothing, so the flaperons alone must hold the roll the left tail's pull induces (Ch. VI-1: "the
    # flaperons take over complete roll control"), at the healthy law's gains: past Table 3-1's 20 deg.
    # Swapped at once, the failed design (its own allocation) keeps them inside.
    case = load_case("1.6M", "g_command", "healthy")
    never = Scenario.of(case, failure_time_s=1.0, detection_delay_s=10.0)  # the swap would come after the record
    at_once = Scenario.of(case, failure_time_s=1.0, detection_delay_s=0.0, integrator_policy=IntegratorPolicy.BUMPLESS)
    batch = simulate_batch([never, at_once])
    result = batch.result(0)
    after = result.t_s >= 1.0
    flaperon_deg = np.degrees(np.nanmax(np.abs(result.deflection[after, Surface.RIGHT_FLAPERON])))
    assert flaperon_deg > FLAPERON_LIMIT_DEG  # the physics, read off the run: the healthy law asks too much
    rows = batch_metrics(batch)
    assert rows[0]["reconfiguration_time_s"] is None
    assert rows[0]["within_limits"] is False and rows[0]["peak_surface"] == "right_flaperon"
    assert rows[0]["position_fraction_right_flaperon"] == pytest.approx(flaperon_deg / FLAPERON_LIMIT_DEG, rel=1e-9)
    assert rows[0]["retracks"] is False  # the reconfigured loop never flew
    assert not rows[0]["survives"] and rows[0]["verdict"] == "limits"
    assert rows[1]["within_limits"] and rows[1]["survives"]


def test_an_unstable_loop_departs_the_envelope():
    # A computation delay of 40 ms is over ten times the loop's critical delay (its eigenvalues,
    # design_case): the thesis' gains then drive the aircraft out of the linear model's range.
    case = load_case("0.9M", "g_command", "healthy")
    assert design_case(case).critical_delay_s() < 0.01
    scenario = Scenario.of(case, failure_time_s=1.0, computation_delay_s=0.04, duration_s=20.0)
    row = batch_metrics(simulate_batch([scenario]))[0]
    assert row["bounded"] is False and row["departure"] in ("alpha", "beta", "p", "q", "r", "A_np", "A_yp")
    assert not row["survives"] and row["verdict"] == "unbounded"


def test_a_diverged_run_counts_as_unbounded(g_command_rows):
    case = load_case("0.9M", "g_command", "healthy")
    scenario = Scenario.of(case, failure_time_s=1.0, detection_delay_s=0.5)
    row = run_metrics(scenario, None, "the state left the finite range at t = 3.20 s (unstable loop)")
    assert row["error"].startswith("the state left")
    assert row["bounded"] is False and row["departure"] == "diverged"
    assert row["survives"] is False and row["verdict"] == "unbounded"
    assert row.keys() == g_command_rows[0].keys()  # one schema for every row
    assert row["detection_delay_s"] == 0.5 and row["policy"] == "keep" and row["case"] == "0.9M/g_command"


def test_rows_are_flat_scalars_with_one_schema(g_command_rows):
    for row in g_command_rows:
        assert list(row)[-len(METRIC_COLUMNS) :] == list(METRIC_COLUMNS)
        assert all(v is None or isinstance(v, (str, float, int, bool)) for v in row.values())
    table = pa.Table.from_pylist(g_command_rows)  # what the sweep writes
    assert table.num_rows == len(POLICIES) and table.column_names == list(g_command_rows[0])


def test_run_metrics_of_one_result_is_batch_metrics_row():
    case = load_case("0.3M", "roll", "healthy")
    scenarios = [Scenario.of(case, failure_time_s=ft, detection_delay_s=d, integrator_policy=IntegratorPolicy.RESET)
                 for ft, d in ((0.6, 0.1), (1.4, 0.7))]  # fmt: skip
    batch = simulate_batch(scenarios)
    for i, row in enumerate(batch_metrics(batch)):
        alone = run_metrics(scenarios[i], batch.result(i))
        assert alone.keys() == row.keys()
        for key, value in row.items():
            if isinstance(value, float):
                assert alone[key] == pytest.approx(value, rel=1e-12, abs=1e-12), key
            else:
                assert alone[key] == value, key


# --- the envelope's edge, on hand-made rows ------------------------------------------------------------


def _row(delay: float, instant: float, survives: bool, *, verdict: str | None = None, policy: str = "keep",
         case: str = "0.9M/g_command") -> dict[str, object]:  # fmt: skip
    fc, maneuver = case.split("/")
    return {
        "flight_condition": fc, "maneuver": maneuver, "case": case, "failure": "right_tail_floating",
        "policy": policy, "computation_delay_s": 0.0, "turbulence": None, "sensor_noise": None, "limits": False,
        "failure_time_s": instant, "detection_delay_s": delay, "survives": survives,
        "verdict": verdict or ("survives" if survives else "tracking"), "error": None,
        "baseline_position_fraction": 0.8,
    }  # fmt: skip


def _envelope(rows):
    (only,) = reconfiguration_envelope(rows)
    return only


def test_the_worst_instant_sets_the_edge():
    # instant 1.0 s survives to 0.2 s, instant 0.2 s only to 0.1 s: d* = 0.1 s
    rows = [_row(d, 1.0, d <= 0.2) for d in (0.0, 0.1, 0.2, 0.4)] + [
        _row(d, 0.2, d <= 0.1) for d in (0.0, 0.1, 0.2, 0.4)
    ]
    e = _envelope(rows)
    assert e["d_star_s"] == 0.1 and e["lower_bound"] is False
    assert e["first_failing_delay_s"] == 0.2 and e["first_failure"] == "tracking"
    assert e["per_instant"] == [
        {"failure_time_s": 0.2, "edge_s": 0.1, "lower_bound": False},
        {"failure_time_s": 1.0, "edge_s": 0.2, "lower_bound": False},
    ]
    assert e["delays_s"] == [0.0, 0.1, 0.2, 0.4] and e["runs"] == 8 and e["non_monotone"] is False


def test_when_even_no_delay_fails_there_is_no_edge():
    rows = [_row(d, 1.0, False, verdict="limits") for d in (0.0, 0.1)] + [_row(0.0, 0.2, True)]
    e = _envelope(rows)
    assert e["d_star_s"] is None and e["lower_bound"] is False
    assert e["first_failing_delay_s"] == 0.0 and e["first_failure"] == "limits"
    assert e["per_instant"][0] == {"failure_time_s": 0.2, "edge_s": 0.0, "lower_bound": True}


def test_when_every_delay_survives_the_edge_is_a_lower_bound():
    e = _envelope([_row(d, ft, True) for d in (0.0, 0.5, 1.0) for ft in (0.2, 1.0)])
    assert e["d_star_s"] == 1.0 and e["lower_bound"] is True
    assert e["first_failing_delay_s"] is None and e["first_failure"] is None


def test_a_delay_surviving_past_a_failing_one_does_not_extend_the_edge():
    rows = [_row(0.0, 1.0, True), _row(0.1, 1.0, False, verdict="unbounded"), _row(0.2, 1.0, True)]
    e = _envelope(rows)
    assert e["d_star_s"] == 0.0 and e["non_monotone"] is True and e["first_failure"] == "unbounded"


def test_a_failing_seed_fails_its_delay():
    rows = [_row(0.0, 1.0, True), _row(0.1, 1.0, True), _row(0.1, 1.0, False), _row(0.2, 1.0, True)]
    assert _envelope(rows)["d_star_s"] == 0.0


def test_each_case_and_policy_has_its_own_envelope():
    rows = [_row(d, 1.0, d <= 0.1, policy=p, case=c) for d in (0.0, 0.1, 0.2)
            for p in ("keep", "bumpless") for c in ("0.9M/g_command", "0.3M/roll")]  # fmt: skip
    envelope = reconfiguration_envelope(rows)
    assert len(envelope) == 4
    assert {(e["case"], e["policy"]) for e in envelope} == {
        (c, p) for p in ("keep", "bumpless") for c in ("0.9M/g_command", "0.3M/roll")
    }
    assert all(e["d_star_s"] == 0.1 and not math.isnan(e["baseline_position_fraction"]) for e in envelope)
