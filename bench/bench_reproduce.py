"""Benchmark (prints figures, asserts nothing): all 56 cases, three ways, on the same loops in the same run.

- ``simulate_case`` one case at a time, sample by sample (the scalar loop the ROS nodes share);
- ``simulate_batch``: the 56 cases stepped together, numpy over the scenario axis
  (its ``plan_batch`` -- Porter's design and the discretised loops -- timed apart);
- python-control's ``forced_response`` on the same closed-loop transition matrices
  (built by ``afti_fcs.core.simulation.closed_loop_matrix``, outside its timing, as
  the batch's loops are outside ``simulate_batch``'s), inputs v(t) built beforehand.

The batch and python-control are timed alternately (A B A B, ``--repeats`` times) and
their medians compared, so a busy machine slows both alike.
"""

import argparse
import statistics
import time

import control
import numpy as np

from afti_fcs.core.batch_simulation import Scenario, plan_batch, simulate_batch
from afti_fcs.core.cases import all_cases
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import ModelKind, Surface
from afti_fcs.core.plant import AircraftPlant
from afti_fcs.core.porter import zoh
from afti_fcs.core.runs import default_duration_s, design_case, simulate_case
from afti_fcs.core.simulation import closed_loop_matrix


def closed_loop_system(case, design) -> control.StateSpace:
    """Discrete closed loop from v to y: x+ = Acl x + Bcl v, y = Ccl x."""
    fc = load_flight_condition(case.flight_condition)
    plant = AircraftPlant(fc, variant=case.variant)
    if case.kind is ModelKind.FAILED:
        plant.set_failed(frozenset({Surface.RIGHT_TAIL}))
    gains = design.gains
    T = gains.parameters.sampling_time_s
    acl = closed_loop_matrix(plant, gains, design.plant.mixing)
    _, psi = zoh(plant.A, plant.B, T)
    bcl = np.vstack([psi @ design.plant.mixing @ gains.K0 / T, T * np.eye(6)])
    ccl = np.hstack([plant.feedback_matrix(np.zeros_like(gains.M)), np.zeros((6, 6))])
    return control.ss(acl, bcl, ccl, np.zeros((6, 6)), T)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7, help="alternate timings of each (default 7)")
    args = parser.parse_args()
    cases = all_cases()
    scenarios = [Scenario.of(c) for c in cases]

    start = time.perf_counter()
    plan = plan_batch(scenarios)  # first call in this process: the designs and discretisations from nothing
    design_cold = time.perf_counter() - start
    samples = int(sum(r.n_samples for r in plan.runs))

    t0 = time.perf_counter()
    for c in cases:
        simulate_case(c)
    scalar = time.perf_counter() - t0

    systems = [closed_loop_system(c, design_case(c)) for c in cases]
    inputs = []
    for c, sys_ in zip(cases, systems):
        t = np.arange(int(round(default_duration_s(c.command) / sys_.dt)) + 1) * sys_.dt
        inputs.append((t, np.asarray(c.command.magnitudes)[:, None] * c.command.profile(t)[None, :]))

    ours, theirs = [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        simulate_batch(plan)
        ours.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        for sys_, (t, v) in zip(systems, inputs):
            control.forced_response(sys_, T=t, U=v)
        theirs.append(time.perf_counter() - t0)
    batch, pc = statistics.median(ours), statistics.median(theirs)
    print(f"56 thesis cases, {samples} samples, limits off (as the thesis)")
    print(f"  design (plan_batch, cold: 56 Porter designs + discretised loops): {design_cold:.3f} s  [goal < 0.2 s]")
    print(f"  simulate_case one by one:                 {scalar:.3f} s")
    print(f"  simulate_batch, median of {args.repeats}:             {batch:.4f} s  (min {min(ours):.4f})")
    print(f"  python-control forced_response, median:   {pc:.4f} s  (min {min(theirs):.4f})")
    print(f"  speed-up batch vs python-control: {pc / batch:.1f}x  [goal >= 5x]")
    print(f"  speed-up batch vs one by one: {scalar / batch:.0f}x")


if __name__ == "__main__":
    main()
