"""Turbulence and sensor noise through the node graph: the same seed flies the batch simulator's run.

0.9M, 9 g, right tail floating at 2 s, swap 0.1 s later, moderate Dryden turbulence and the default
(tactical IMU) sensor noise, seed 7: the plant node sets each period's gust and corrupts the
measurement it publishes, sample for sample as :func:`afti_fcs.core.simulation.simulate` does.
"""

from __future__ import annotations

import numpy as np
import pytest
from support.loops import relative_error
from support.process import PARAMS, fly

from afti_fcs.core.cases import load_case
from afti_fcs.core.disturbances import Disturbances
from afti_fcs.core.runs import default_duration_s, simulate_case
from afti_fcs.core.simulation import SimulationOptions
from afti_fcs.core.units import outputs_from_si
from afti_fcs.wire import topics

pytestmark = pytest.mark.graph

T_NS = 20_000_000
REL = 1e-9  # issue 11: lockstep reproduces the batch run within 1e-9 (same seed)
SEED = 7


def test_lockstep_flies_the_batch_runs_gusts_and_sensor_noise(domain, tmp_path):
    overrides = {
        "plant_node": {"limits": "false", "turbulence": "moderate", "sensor_noise": "default",
                       "disturbance_seed": str(SEED)},
        "controller_node": {"detection_delay_s": "0.1"},
        "failure_injector_node": {"failure_time_s": "2.0"},
    }  # fmt: skip
    run = fly(PARAMS / "cases" / "0.9M_g_command_healthy.yaml", domain, tmp_path, overrides=overrides)
    run.assert_clean()
    case = load_case("0.9M", "g_command", "healthy")
    disturbances = Disturbances(seed=SEED, turbulence="moderate", sensor_noise="default")
    options = SimulationOptions(duration_s=default_duration_s(case.command), failure_time_s=2.0,
                                detection_delay_s=0.1, disturbances=disturbances)  # fmt: skip
    batch = simulate_case(case, options)
    run.assert_is_the_batch_run(batch, rel=REL)
    # the measurement topic carries what the sensors gave (noise included), the state topic the truth
    _, measured = run.collector.vectors(topics.MEASUREMENT)
    y_sensed = np.array([outputs_from_si(v[:6]) for v in measured])
    assert relative_error(y_sensed, batch.y_measured) < REL
    assert np.abs(batch.y_measured - batch.y).max() > 1e-4  # the noise is there to be reproduced
    # the turbulence moved the aircraft: this is not the still-air run
    calm = simulate_case(case, SimulationOptions(duration_s=options.duration_s, failure_time_s=2.0,
                                                 detection_delay_s=0.1))  # fmt: skip
    assert np.abs(batch.y - calm.y).max() > 0.05
