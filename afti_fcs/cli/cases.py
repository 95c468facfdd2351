"""``afti-fcs design``, ``simulate``, ``failure-survey`` and ``reproduce``: the thesis cases, batch simulator.

Registered on the ``afti-fcs`` parser by :func:`add_parsers`; user errors are
:class:`~afti_fcs.core.errors.AftiError`, which :func:`afti_fcs.cli.main.main`
prints as one line (exit 2).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from afti_fcs.cli.arguments import number
from afti_fcs.core.cases import load_case
from afti_fcs.core.controller import IntegratorPolicy
from afti_fcs.core.delay_design import (
    DELAY_DESIGNS,
    DelayMethod,
    case_gains,
    delayed_loop_matrix,
    design_for_delay,
    resolve_delay_design,
)
from afti_fcs.core.errors import ConfigError, SimulationError
from afti_fcs.core.failures import THESIS_FAILURE, failure_mode
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import FLIGHT_CONDITIONS, MANEUVERS, ModelKind
from afti_fcs.core.maneuvers import PulseConvention
from afti_fcs.core.plant import ActuatorOrder, AircraftPlant
from afti_fcs.core.runs import default_duration_s, design_case, simulate_case
from afti_fcs.core.simulation import Integration, SimulationOptions, loop_stability

_finite = number()


def _add_case_args(p: argparse.ArgumentParser) -> None:
    # Names are validated by the core (one clear line), not by argparse choices,
    # so the message is the same from the CLI, the API and the nodes.
    p.add_argument("--flight-condition", required=True, help=f"one of {', '.join(FLIGHT_CONDITIONS)}")
    p.add_argument("--maneuver", required=True, help=f"one of {', '.join(MANEUVERS)}")
    p.add_argument("--model", default="healthy", help="healthy or failed (default healthy)")


def _add_delay_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--computation-delay", type=_finite, default=0.0, metavar="S",
                   help="the command computed from sample k acts at kT + S (s); T = 0.02 is a frame-synchronous "
                        "flight computer (default 0, the thesis' assumption)")  # fmt: skip
    p.add_argument("--delay-design", default="auto", choices=DELAY_DESIGNS,
                   help="gains for that delay: auto (the predictor when S > 0, else the thesis'), thesis, predictor "
                        "or gain_reduction (default auto)")  # fmt: skip


def _case(args: argparse.Namespace):
    return load_case(args.flight_condition, args.maneuver, args.model)


def _add_failure_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--failure", default=THESIS_FAILURE.name, metavar="NAME",
                   help="the failure of a failed model or a --failure-time: <surface>_floating|stuck|partial "
                        f"(default {THESIS_FAILURE.name}, the thesis')")  # fmt: skip


def _complex_list(values: np.ndarray) -> list[list[float]]:
    return [[float(v.real), float(v.imag)] for v in values]


def _spectral_radius(case, design, gains, delay_s: float, order: ActuatorOrder) -> float:
    """Of the sampled-data loop with ``delay_s`` of computation delay and ``order`` actuators (z = 1 excluded)."""
    plant = AircraftPlant(load_flight_condition(case.flight_condition), variant=case.variant, actuator_order=order)
    plant.set_failed(design.loop_plant.failures)
    mixing = design.plant.mixing
    matrix = delayed_loop_matrix(plant, gains, mixing, delay_s=delay_s)
    return loop_stability(matrix).spectral_radius


def _eq_2_38_verdict(radius: float, radius_eq_2_38: float, method: DelayMethod | None) -> str:
    """Stable or not with the Eq. 2-38 actuators, and what helps (spectral radii with Eq. 2-39's and with them)."""
    if radius_eq_2_38 < 1.0:
        return "stable"
    if method is None and radius < 1.0:
        # The delay-tolerant designs require stability with Eq. 2-38 (DelayRequirement.robust_orders).
        return (
            "unstable: the thesis designs for the Eq. 2-39 actuators; --delay-design gain_reduction or predictor "
            "designs gains stable with Eq. 2-38's too"
        )
    return "unstable"


def cmd_design(args: argparse.Namespace) -> int:
    """Print the designed gains of one case (for a command that acts ``--computation-delay`` after its sample)."""
    case = _case(args)
    d = design_case(case, failure=failure_mode(args.failure))
    delay = args.computation_delay
    method = resolve_delay_design(args.delay_design, delay)
    gains, critical = d.gains, d.critical_delay_s()
    extra: dict[str, object] = {"delay_design": "thesis"}
    if method is not None:
        dd = design_for_delay(case, delay, method=method, base=d)
        gains, critical = dd.gains, dd.critical_delay_s
        extra = {
            "delay_design": method.value,
            "stable_delays_s": list(dd.stable_delays_s),
            "meets_requirement": dd.meets_requirement,
            "sigma_cap": dd.sigma_cap,
            "horizon_s": dd.horizon_s,
        }
    radius = _spectral_radius(case, d, gains, delay, ActuatorOrder.SECOND)
    radius_eq_2_38 = _spectral_radius(case, d, gains, delay, ActuatorOrder.FOURTH)
    out = {
        "flight_condition": case.flight_condition,
        "maneuver": case.maneuver,
        "model": case.kind.value,
        "failure": d.plant.failure.name if d.plant.failure is not None else None,
        "table": case.table,
        "K0": gains.K0.tolist(),
        "K1": gains.K1.tolist(),
        "alpha_bar": case.parameters.alpha_bar,
        "epsilon": case.parameters.epsilon,
        "sigma": list(case.parameters.sigma),
        "sampling_time_s": case.parameters.sampling_time_s,
        "computation_delay_s": delay,
        "closed_loop_spectral_radius": radius,
        "closed_loop_spectral_radius_eq_2_38": radius_eq_2_38,
        "eq_2_38_stable": radius_eq_2_38 < 1.0,
        "critical_delay_s": critical,
        **extra,
        "neutral_modes_at_z1": d.stability.neutral,
        "regular": d.gains.regular,
        "transmission_zeros_s": _complex_list(d.roots.transmission_zeros_s),
        "Z1": _complex_list(d.roots.Z1),
        "Z2": _complex_list(d.roots.Z2),
        "Z3": _complex_list(d.roots.Z3),
    }
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        np.set_printoptions(precision=4, linewidth=120)
        print(
            f"{case.case_id} (Table {case.table}), {out['delay_design']} design, computation delay {delay * 1e3:g} ms"
        )
        print("K0 =\n", gains.K0, "\nK1 =\n", gains.K1, sep="")
        verdict = _eq_2_38_verdict(radius, radius_eq_2_38, method)
        print(f"closed-loop spectral radius {radius:.5f} (+{d.stability.neutral} at z = 1); "
              f"with Eq. 2-38 actuators {radius_eq_2_38:.5f}, {verdict}")  # fmt: skip
        print(f"unstable beyond {critical * 1e3:.2f} ms of sensor-to-surface delay")
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    """Simulate one case, optionally writing a CSV of every time history."""
    case = _case(args)
    failure = failure_mode(args.failure)
    command = replace(case.command, convention=PulseConvention(args.pulse_convention))
    options = SimulationOptions(
        duration_s=args.duration if args.duration is not None else default_duration_s(command),
        limits=args.limits,
        actuator_order=ActuatorOrder(args.actuators),
        integration=Integration.FINE if args.fine else None,
        failure_time_s=args.failure_time,
        detection_delay_s=args.detection_delay,
        integrator_policy=IntegratorPolicy(args.integrator_policy),
        computation_delay_s=args.computation_delay,
        failed_surface=failure.surface,
        failure_kind=failure.kind,
    )
    gains = failed_gains = None
    if resolve_delay_design(args.delay_design, args.computation_delay) is not None:
        gains = case_gains(case, args.computation_delay, args.delay_design, failure=failure)
        if case.kind is ModelKind.HEALTHY and args.failure_time is not None:
            twin = load_case(case.flight_condition, case.maneuver, ModelKind.FAILED)
            failed_gains = case_gains(twin, args.computation_delay, args.delay_design, failure=failure)
    result = simulate_case(case, options, command=command, gains=gains, failed_gains=failed_gains)
    if args.csv:
        from afti_fcs.recording.runs import write_csv  # the recording layer only when asked: it loads rclpy

        write_csv(result, args.csv)
        print(f"wrote {args.csv} ({len(result.t_s)} samples; angles in rad, surfaces in deg and deg/s)")
    else:
        print(f"{case.case_id}: final outputs {np.round(result.y[-1], 4).tolist()}")
    return 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    """Run all 56 cases and write the report."""
    from afti_fcs.reports.reproduce import reproduce  # matplotlib only when needed

    path = reproduce(Path(args.out), progress=not args.quiet)
    print(f"report: {path}")
    return 0


def cmd_failure_survey(args: argparse.Namespace) -> int:
    """Redesign for every failure mode at every flight condition and maneuver; write the table."""
    from afti_fcs.core.failure_survey import failure_survey
    from afti_fcs.reports.failure_survey import write_failure_survey

    conditions = FLIGHT_CONDITIONS if args.flight_conditions == "all" else tuple(args.flight_conditions.split(","))
    for fc in conditions:
        load_flight_condition(fc)  # an unknown name: one line before half a minute of work
    rows = failure_survey(flight_conditions=conditions)
    md, js = write_failure_survey(rows, Path(args.out))
    if args.json:
        print(js.read_text(), end="")
    else:
        print(f"wrote {md} and {js} ({len(rows)} runs)")
    return 0


def cmd_fdi_study(args: argparse.Namespace) -> int:
    """Fly the detection study and write its report; print the summary JSON with --json."""
    from afti_fcs.core.detection.study import fdi_study
    from afti_fcs.reports.fdi_report import write_fdi_report

    conditions = FLIGHT_CONDITIONS if args.flight_conditions == "all" else tuple(args.flight_conditions.split(","))
    for fc in conditions:
        load_flight_condition(fc)

    def progress(done: int, total: int) -> None:
        if not args.json and (done == total or done % 20 == 0):
            print(f"\r{done}/{total} runs", end="\n" if done == total else "", flush=True)

    summary, outcomes = fdi_study(quick=args.quick, method=args.method, flight_conditions=conditions,
                                  workers=args.workers, progress=progress,
                                  surface_sensors=args.surface_sensors)  # fmt: skip
    path = write_fdi_report(summary, outcomes, Path(args.out))
    if args.json:
        print(json.dumps({k: v for k, v in summary.items() if k != "cases"} | {"cases": summary["cases"]}, indent=1))
    else:
        print(f"wrote {path} and {path.with_suffix('.html')}")
    return 0


def cmd_batch(args: argparse.Namespace) -> int:
    """Fly the 56 thesis cases together with the vectorised batch simulator, timed inside this process."""
    from time import perf_counter

    from afti_fcs.core.batch_simulation import Scenario, plan_batch, simulate_batch
    from afti_fcs.core.cases import all_cases

    if not args.all_cases:
        raise ConfigError(
            "afti-fcs batch flies the thesis cases: give --all-cases (a sweep of scenarios: afti-fcs sweep)"
        )
    cases = all_cases()
    scenarios = [Scenario.of(case, limits=args.limits) for case in cases]
    start = perf_counter()
    plan = plan_batch(scenarios)  # Porter's design of every case and its discretised loop
    designed = perf_counter()
    result = simulate_batch(plan)
    flown = perf_counter()
    failed = [e for e in result.error if e is not None]
    if failed:
        raise SimulationError(f"{len(failed)} of the thesis cases did not finish: {failed[0]}")
    out = {
        "cases": len(cases),
        "samples": int(result.n_samples.sum()),
        "design_s": round(designed - start, 6),
        "simulate_s": round(flown - designed, 6),
    }
    if args.json:
        print(json.dumps(out))
    else:
        kind = "Table 3-1 limits" if args.limits else "linear"
        print(
            f"{out['cases']} thesis cases, {out['samples']} samples ({kind}):"
            f" designed in {out['design_s']:.3f} s, flown together in {out['simulate_s']:.3f} s"
        )
    return 0


def add_parsers(sub: argparse._SubParsersAction) -> None:
    """Register ``design``, ``simulate``, ``batch`` and ``reproduce`` on the ``afti-fcs`` subparsers."""
    p = sub.add_parser("design", help="design K0, K1 for one case")
    _add_case_args(p)
    _add_failure_arg(p)
    _add_delay_args(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_design)

    p = sub.add_parser("batch", help="fly all 56 thesis cases at once (vectorised) and time it")
    p.add_argument("--all-cases", action="store_true", help="the 56 thesis cases (the one batch this command flies)")
    p.add_argument("--limits", action="store_true", help="apply the Table 3-1 limits (default off, as the thesis)")
    p.add_argument("--json", action="store_true",
                   help='print {"cases", "samples", "design_s", "simulate_s"}: samples = sample instants of all '
                        "cases together; design_s = Porter's design and the discretised loops; simulate_s = flying "
                        "them")  # fmt: skip
    p.set_defaults(func=cmd_batch)

    p = sub.add_parser("simulate", help="simulate one case")
    _add_case_args(p)
    p.add_argument("--csv", help="write the time histories to this CSV file")
    p.add_argument("--duration", type=_finite, help="run length, s (default: command end + 4 s, at least 6 s)")
    p.add_argument("--limits", action="store_true", help="apply Table 3-1 position and rate limits")
    p.add_argument("--actuators", default="second", choices=[a.value for a in ActuatorOrder])
    p.add_argument("--fine", action="store_true", help="fine-step integrator instead of exact ZOH")
    p.add_argument("--failure-time", type=_finite, help="the --failure happens at this time, s (healthy runs)")
    _add_failure_arg(p)
    p.add_argument("--detection-delay", type=_finite, default=0.0, help="failure to gain swap, s")
    p.add_argument("--integrator-policy", default="keep", choices=[p.value for p in IntegratorPolicy])
    _add_delay_args(p)
    p.add_argument("--pulse-convention", default=PulseConvention.HOLD_BETWEEN_RAMPS.value,
                   choices=[c.value for c in PulseConvention])  # fmt: skip
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("failure-survey", help="every failure kind and surface: designable, stable, tracks, peaks")
    p.add_argument("--out", default="out/failure_survey", help="output directory")
    p.add_argument("--flight-conditions", default="all", metavar="LIST",
                   help=f"comma-separated, of {', '.join(FLIGHT_CONDITIONS)} (default all)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print the JSON written")
    p.set_defaults(func=cmd_failure_survey)

    p = sub.add_parser("fdi-study", help="failure detection with noise and turbulence: false alarms, latency")
    p.add_argument("--out", default="out/fdi_study", help="output directory")
    p.add_argument("--quick", action="store_true",
                   help="5 failures (one partial) at 2 instants and 112 healthy runs (a few minutes on 2 cores); "
                        "default: every failure kind, 3 instants, 1008 healthy runs")  # fmt: skip
    p.add_argument("--method", default="default", help="detector: default, mmae or glr (afti_fcs.core.detection)")
    p.add_argument("--flight-conditions", default="all", metavar="LIST",
                   help=f"comma-separated, of {', '.join(FLIGHT_CONDITIONS)} (default all)")  # fmt: skip
    p.add_argument("--workers", type=int, default=None, help="processes (default: one per core)")
    p.add_argument("--surface-sensors", action="store_true",
                   help="the detector also reads position sensors on the six surfaces (default: analytical "
                        "redundancy alone, from the measurement and its own commands)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print the summary JSON (also in DIR/fdi_study.json)")
    p.set_defaults(func=cmd_fdi_study)

    p = sub.add_parser("reproduce", help="all 56 cases: report and figures")
    p.add_argument("--out", default="out/reproduce", help="output directory")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_reproduce)
