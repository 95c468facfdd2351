"""Benchmark (prints figures, asserts nothing): all 56 cases, and python-control on the same loops.

Our simulator steps the sampled-data loop sample by sample (it records every
signal and supports mid-run failures and limits); python-control's
``forced_response`` propagates the same closed-loop transition matrix, built by
``afti_fcs.core.simulation.closed_loop_matrix``, in one call.
"""

import time

import control
import numpy as np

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
    cases = all_cases()
    designs = [design_case(c) for c in cases]
    t0 = time.perf_counter()
    for c in cases:
        simulate_case(c)
    ours = time.perf_counter() - t0
    systems = [closed_loop_system(c, d) for c, d in zip(cases, designs)]
    t0 = time.perf_counter()
    for c, sys_ in zip(cases, systems):
        T = sys_.dt
        t = np.arange(int(round(default_duration_s(c.command) / T)) + 1) * T
        v = np.array([c.command.value(tk) for tk in t]).T
        control.forced_response(sys_, T=t, U=v)
    theirs = time.perf_counter() - t0
    print(f"afti_fcs simulate_case, 56 cases: {ours:.3f} s ({1000 * ours / 56:.1f} ms per case)")
    print(f"python-control forced_response, same 56 closed loops: {theirs:.3f} s")
    print(f"ratio afti_fcs / python-control: {ours / theirs:.2f}")


if __name__ == "__main__":
    main()
