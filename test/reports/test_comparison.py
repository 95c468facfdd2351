"""Batch-vs-batch comparisons of recorded runs (step metrics on analytic signals: test/core/test_metrics.py)."""

from __future__ import annotations

import numpy as np
import pytest
from support.recordings import batch_recording

from afti_fcs.core.errors import AftiError
from afti_fcs.core.indices import Output, Surface
from afti_fcs.core.runs import simulate_case
from afti_fcs.recording.runs import load_run
from afti_fcs.reports import comparison
from afti_fcs.reports.html import markdown_html


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("cmp")
    (h, h_result), (f, _f) = batch_recording(d, "healthy"), batch_recording(d, "failed")
    return load_run(h), load_run(f), h_result


def test_recorded_batch_equals_the_simulation(runs):
    healthy, _failed, result = runs
    np.testing.assert_allclose(healthy.result.y, result.y, rtol=0, atol=1e-12)  # SI round trip only
    np.testing.assert_array_equal(healthy.result.deflection, result.deflection)


def test_batch_mcap_vs_batch_csv_differ_below_1e9(runs, tmp_path):
    healthy, _f, _r = runs
    from afti_fcs.cli.main import main as cli_main
    from afti_fcs.core.cases import load_case

    csv = tmp_path / "healthy.csv"
    assert cli_main(["simulate", "--flight-condition", "0.9M", "--maneuver", "g_command", "--csv", str(csv)]) == 0
    ref = load_run(csv)
    diffs = comparison.differences(healthy, ref)
    assert all(d.max_abs < 1e-9 for d in diffs if d.samples), [d for d in diffs if d.max_abs >= 1e-9]
    assert simulate_case(load_case("0.9M", "g_command", "healthy")).t_s.size == ref.result.t_s.size


def test_healthy_vs_failed_left_tail_is_about_twice_the_elevator(runs):
    healthy, failed, _r = runs
    ph, pf = comparison.peaks(healthy), comparison.peaks(failed)
    # Ch. V: with the right tail floating, the left tail does both tails' work
    assert pf[Surface.LEFT_TAIL].peak_deg / ph[Surface.LEFT_TAIL].peak_deg == pytest.approx(2.0, rel=0.1)
    text = comparison.report([healthy, failed])
    assert "## Differences" in text and "left_tail" in text
    y = comparison.output_metrics(healthy)[Output.A_NP]
    assert y.relative_band and y.rise_time_s and y.rise_time_s > 0
    assert y.settling_time_s is not None and 0.0 < y.settling_time_s < healthy.result.t_s[-1]


def test_reconfiguration_latency_from_events(tmp_path):
    path, _ = batch_recording(tmp_path, "healthy", failure_time_s=1.0)
    rc = comparison.reconfiguration(load_run(path))
    assert rc.failure_s == pytest.approx(1.0) and rc.latency_s == pytest.approx(0.1, abs=1e-9)
    assert set(rc.peak_error) and all(np.isfinite(v) for v in rc.peak_error.values())


def test_surface_table_gives_thrust_in_dt_and_says_which_limit(runs, parse_html):
    healthy, _failed, _r = runs
    (table,) = parse_html(markdown_html(comparison.surface_table([healthy]), "t")).tables
    header, rows = table[0], {row[0]: row for row in table[1:]}
    unit, exceeded = header.index("unit"), header.index("exceeded")
    assert rows["thrust"][unit].startswith("dT (fraction of max - trim thrust)")
    # the 9 g flaperons pass Table 3-1's 52 deg/s but stay inside its 20 deg
    assert rows["left_flaperon"][exceeded] == "rate"
    assert rows["left_tail"][exceeded] == "no"


def test_figures_put_commands_events_and_limits_in_the_legend(tmp_path, monkeypatch):
    path, _ = batch_recording(tmp_path, "healthy", failure_time_s=1.0)
    run = load_run(path)
    made = []
    monkeypatch.setattr(comparison, "save_figure", lambda fig, title, p: made.append(fig) or p)
    comparison.output_figure([run], "outputs", tmp_path / "o.png")
    comparison.surface_figure([run], "surfaces", tmp_path / "s.png")
    outputs, surfaces = ([t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
                         for fig in made)  # fmt: skip
    label = run.label
    assert {"command v", f"failure ({label})", f"gain swap ({label})"} <= set(outputs)
    assert {"Table 3-1 limit", f"failure ({label})", f"gain swap ({label})"} <= set(surfaces)
    thrust = next(ax for ax in made[1].axes if ax.get_title().startswith("thrust"))
    assert thrust.get_ylabel() == "dT" and "deflection" not in thrust.get_title()


def test_a_failure_at_1_s_changes_nothing_before_it_and_the_surfaces_after_it(runs, tmp_path):
    """The window of :func:`comparison.differences`: causality. The healthy run and the same run with the
    right tail floating from 1 s are identical before 1 s, and differ from then on."""
    healthy, _f, _r = runs
    path, _ = batch_recording(tmp_path, "healthy", failure_time_s=1.0)
    failed_at_1 = load_run(path)
    before = comparison.differences(failed_at_1, healthy, until_s=1.0)
    after = comparison.differences(failed_at_1, healthy, since_s=1.0)
    n_before = int(np.sum(healthy.result.t_s < 1.0 - 1e-9))
    assert all(d.samples == n_before for d in before if d.samples)
    assert comparison.largest(before).max_abs == 0.0
    # The left tail takes over the floating right tail's work (Ch. V): degrees, not round-off.
    left_tail = next(d for d in after if d.name == "deflection left_tail")
    n_after = int(np.sum((failed_at_1.result.t_s >= 1.0 - 1e-9) & (failed_at_1.result.t_s <= healthy.result.t_s[-1])))
    assert left_tail.samples == n_after and left_tail.max_abs > 1.0, left_tail
    with pytest.raises(AftiError, match="no common sample"):
        comparison.differences(failed_at_1, healthy, since_s=100.0)
