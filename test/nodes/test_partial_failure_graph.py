"""A partial failure's effectiveness through the node graph: lockstep flies its batch twin's run.

The failure demo (config/params/demo/g_command_failure_lockstep.yaml: 0.9M, 9 g, Table 3-1 limits, failure
at 2 s, the oracle swap 0.1 s later) with the injector's failure the right tail at 80 % effectiveness
(right_tail_partial, failure_effectiveness 0.8, not the default 0.5). Only the injector is told: its
status and event carry the effectiveness, the plant applies it, and the controller designs the failed
gains for it; the run is the batch twin's (:func:`afti_fcs.graph.demo.batch_result`) to 1e-9. The same
with the detector in the loop (g_command_failure_detect_lockstep.yaml: moderate turbulence, sensor noise):
it names the partial failure and estimates its effectiveness, and the run is its batch twin's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from support.loops import relative_error
from support.process import PARAMS, fly

from afti_fcs.core.cases import load_case
from afti_fcs.core.failures import FAILURE_MODES
from afti_fcs.core.runs import design_case
from afti_fcs.graph.demo import batch_result
from afti_fcs.wire import topics
from afti_fcs.wire.records import DetectionRecord, FailureEvent, GainSet

pytestmark = pytest.mark.graph

T_NS = 20_000_000
REL = 1e-9  # issue 11: lockstep reproduces the batch run within 1e-9
EFFECTIVENESS = 0.8
PARTIAL = FAILURE_MODES["right_tail_partial"].with_effectiveness(EFFECTIVENESS)
ORACLE_FILE = PARAMS / "demo" / "g_command_failure_lockstep.yaml"
DETECT_FILE = PARAMS / "demo" / "g_command_failure_detect_lockstep.yaml"
TWIN = load_case("0.9M", "g_command", "failed")  # the failed model the controller designs the swap's gains on


def partial_params(source: Path, out: Path, effectiveness: float = EFFECTIVENESS) -> Path:
    """``source`` with the injector's failure the right tail at ``effectiveness``, written to ``out``.

    A file, not ``-p`` overrides: the graph and :func:`batch_result` then read the same scenario.
    """
    document = yaml.safe_load(source.read_text(encoding="utf-8"))
    injector = document[f"/**/{topics.FAILURE_INJECTOR_NODE}"]["ros__parameters"]
    injector.update(failure_type=PARTIAL.name, failure_effectiveness=effectiveness)
    out.write_text(yaml.safe_dump(document, sort_keys=False), encoding="utf-8")
    return out


def _fly(source: Path, tmp_path_factory, name: str, nodes: tuple[str, ...]):
    import domain_coordinator

    out = tmp_path_factory.mktemp(name)
    params = partial_params(source, out / "partial.yaml")
    with domain_coordinator.domain_id() as domain:
        return params, fly(params, domain, out, nodes=nodes)


@pytest.fixture(scope="module")
def oracle_run(tmp_path_factory):
    """(params file, run) of the demo with the right tail at 80 %, the swap on the injector's word."""
    return _fly(ORACLE_FILE, tmp_path_factory, "oracle", topics.CONTROL_NODES)


@pytest.fixture(scope="module")
def detect_run(tmp_path_factory):
    """(params file, run) of the detection demo with the right tail at 80 %, the swap on fdi_node's word."""
    return _fly(DETECT_FILE, tmp_path_factory, "detect", (*topics.CONTROL_NODES, topics.FDI_NODE))


def gain_sets(run) -> list[GainSet]:
    """The gain sets the controller announced, in order."""
    return [g for m in run.collector.got(topics.GAINS) for g in GainSet.from_msg(m)]


def test_the_injector_announces_the_partial_failure_with_its_effectiveness(oracle_run):
    _params, run = oracle_run
    run.assert_clean()
    (event,) = [FailureEvent.from_msg(m) for m in run.collector.got(topics.FAILURE)]
    assert (event.failure_type, event.effectiveness, event.time_s) == (PARTIAL.name, EFFECTIVENESS, 2.0)
    assert event.failure == PARTIAL


def test_lockstep_flies_the_batch_twin_of_the_partial_failure_at_its_effectiveness(oracle_run, tmp_path):
    params, run = oracle_run
    batch, _case = batch_result(params, "keep")
    assert batch.info["failure"] == PARTIAL
    run.assert_is_the_batch_run(batch, rel=REL)
    # not the default effectiveness's run: 0.8 is flown, not 0.5
    default, _ = batch_result(partial_params(ORACLE_FILE, tmp_path / "half.yaml", 0.5), "keep")
    assert relative_error(default.x, batch.x) > 1e-4


def test_the_gains_after_the_swap_are_designed_for_the_announced_effectiveness(oracle_run):
    _params, run = oracle_run
    healthy, failed = gain_sets(run)
    assert (healthy.model, failed.model, failed.failure_type) == ("healthy", "failed", PARTIAL.name)
    assert failed.effective_stamp_ns == round((2.0 + 0.1) / 0.02) * T_NS  # the oracle's swap, 0.1 s after
    expected = design_case(TWIN, failure=PARTIAL).gains.K0
    np.testing.assert_allclose(failed.K0, expected, rtol=REL, atol=REL * np.abs(expected).max())
    half = design_case(TWIN, failure=FAILURE_MODES["right_tail_partial"]).gains.K0
    assert np.abs(half - expected).max() > 1e-3 * np.abs(expected).max()  # the 0.5 design is another


def test_the_detector_estimates_the_effectiveness_and_lockstep_flies_the_batch_twin(detect_run):
    params, run = detect_run
    run.assert_clean()
    (heard,) = [DetectionRecord.from_msg(m) for m in run.collector.got(topics.DETECTION)]
    assert heard.failure_type == PARTIAL.name
    assert heard.effectiveness == pytest.approx(EFFECTIVENESS, abs=0.05)
    batch, _case = batch_result(params, "keep")
    detection = batch.info["detection"]
    assert heard.time_s == pytest.approx(detection.time_s, abs=1e-9)
    # as every lockstep figure, to 1e-9: the node reads the measurement in SI, the batch in thesis units
    assert heard.effectiveness == pytest.approx(detection.failure.effectiveness, rel=REL)
    run.assert_is_the_batch_run(batch, rel=REL)
    # the swap's gains are designed for the failure the detector named, at its estimate
    _healthy, failed = gain_sets(run)
    expected = design_case(TWIN, failure=heard.failure).gains.K0
    np.testing.assert_allclose(failed.K0, expected, rtol=REL, atol=REL * np.abs(expected).max())
