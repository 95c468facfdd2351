"""The ``afti-fcs`` command: design, simulate and reproduce the thesis cases.

User errors (unknown names, bad files, NaN, singular designs) print one line
``afti-fcs: error: ...`` and exit with status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import signal
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from afti_fcs import __version__
from afti_fcs.blended_cli import add_parsers as add_blended_parsers
from afti_fcs.core.cases import load_case
from afti_fcs.core.controller import IntegratorPolicy
from afti_fcs.core.errors import AftiError
from afti_fcs.core.indices import FLIGHT_CONDITIONS, MANEUVERS, Surface
from afti_fcs.core.maneuvers import PulseConvention
from afti_fcs.core.plant import ActuatorOrder
from afti_fcs.core.runs import default_duration_s, design_case, simulate_case
from afti_fcs.core.simulation import Integration, SimulationOptions
from afti_fcs.recording_cli import add_parsers as add_recording_parsers


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, found '{text}'") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, found '{text}'")
    return value


def _add_case_args(p: argparse.ArgumentParser) -> None:
    # Names are validated by the core (one clear line), not by argparse choices,
    # so the message is the same from the CLI, the API and the nodes.
    p.add_argument("--flight-condition", required=True, help=f"one of {', '.join(FLIGHT_CONDITIONS)}")
    p.add_argument("--maneuver", required=True, help=f"one of {', '.join(MANEUVERS)}")
    p.add_argument("--model", default="healthy", help="healthy or failed (default healthy)")


def _case(args: argparse.Namespace):
    return load_case(args.flight_condition, args.maneuver, args.model)


def _complex_list(values: np.ndarray) -> list[list[float]]:
    return [[float(v.real), float(v.imag)] for v in values]


def cmd_design(args: argparse.Namespace) -> int:
    """Print the designed gains of one case."""
    case = _case(args)
    d = design_case(case)
    out = {
        "flight_condition": case.flight_condition,
        "maneuver": case.maneuver,
        "model": case.kind.value,
        "table": case.table,
        "K0": d.gains.K0.tolist(),
        "K1": d.gains.K1.tolist(),
        "alpha_bar": case.parameters.alpha_bar,
        "epsilon": case.parameters.epsilon,
        "sigma": list(case.parameters.sigma),
        "sampling_time_s": case.parameters.sampling_time_s,
        "closed_loop_spectral_radius": d.stability.spectral_radius,
        "critical_delay_s": d.critical_delay_s(),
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
        print(f"{case.case_id} (Table {case.table})")
        print("K0 =\n", d.gains.K0, "\nK1 =\n", d.gains.K1, sep="")
        print(f"closed-loop spectral radius {d.stability.spectral_radius:.5f} (+{d.stability.neutral} at z = 1)")
        print(f"unstable beyond {d.critical_delay_s() * 1e3:.2f} ms of sensor-to-surface delay")
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    """Simulate one case, optionally writing a CSV of every time history."""
    case = _case(args)
    command = replace(case.command, convention=PulseConvention(args.pulse_convention))
    options = SimulationOptions(
        duration_s=args.duration if args.duration is not None else default_duration_s(command),
        limits=args.limits,
        actuator_order=ActuatorOrder(args.actuators),
        integration=Integration.FINE if args.fine else None,
        failure_time_s=args.failure_time,
        detection_delay_s=args.detection_delay,
        integrator_policy=IntegratorPolicy(args.integrator_policy),
    )
    result = simulate_case(case, options, command=command)
    if args.csv:
        header = ["t_s"] + [f"x_{n}" for n in ("theta", "u", "alpha", "q", "phi", "beta", "p", "r")]
        names = ("u", "A_np", "q", "A_yp", "p", "r")
        for group in ("v", "y", "w", "e", "z"):
            header += [f"{group}_{n}" for n in names]
        header += [f"ctrl_{i}" for i in range(6)]
        header += [f"deflection_{s.label}" for s in Surface] + [f"rate_{s.label}" for s in Surface]
        header += ["active_gains"]
        with open(args.csv, "w", newline="", encoding="utf-8") as fh:
            writer = csv.writer(fh)
            writer.writerow(header)
            for k in range(len(result.t_s)):
                writer.writerow(
                    [f"{result.t_s[k]:.4f}", *result.x[k], *result.v[k], *result.y[k], *result.w[k], *result.e[k],
                     *result.z[k], *result.u[k], *result.deflection_deg[k], *result.rate_deg_s[k], result.active[k]]
                )  # fmt: skip
        print(f"wrote {args.csv} ({len(result.t_s)} samples; angles in rad, surfaces in deg and deg/s)")
    else:
        print(f"{case.case_id}: final outputs {np.round(result.y[-1], 4).tolist()}")
    return 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    """Run all 56 cases and write the report."""
    from afti_fcs.reproduce import reproduce  # matplotlib only when needed

    path = reproduce(Path(args.out), progress=not args.quiet)
    print(f"report: {path}")
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    """Fly the failure-reconfiguration demo through the node graph."""
    from afti_fcs.demo import run_demo, run_stick_demo

    if args.stick:
        return run_stick_demo(Path(args.out))
    return run_demo(Path(args.out), realtime=args.realtime)


def cmd_params(args: argparse.Namespace) -> int:
    """Regenerate the params files of the 56 cases and the demo."""
    from afti_fcs.params_files import write_all

    paths = write_all(Path(args.out))
    print(f"wrote {len(paths)} params files under {args.out}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``afti-fcs``."""
    parser = argparse.ArgumentParser(prog="afti-fcs", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"afti-fcs {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("design", help="design K0, K1 for one case")
    _add_case_args(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_design)

    p = sub.add_parser("simulate", help="simulate one case")
    _add_case_args(p)
    p.add_argument("--csv", help="write the time histories to this CSV file")
    p.add_argument("--duration", type=_finite, help="run length, s (default: command end + 4 s, at least 6 s)")
    p.add_argument("--limits", action="store_true", help="apply Table 3-1 position and rate limits")
    p.add_argument("--actuators", default="second", choices=[a.value for a in ActuatorOrder])
    p.add_argument("--fine", action="store_true", help="fine-step integrator instead of exact ZOH")
    p.add_argument("--failure-time", type=_finite, help="right tail fails at this time, s (healthy runs)")
    p.add_argument("--detection-delay", type=_finite, default=0.0, help="failure to gain swap, s")
    p.add_argument("--integrator-policy", default="keep", choices=[p.value for p in IntegratorPolicy])
    p.add_argument("--pulse-convention", default=PulseConvention.HOLD_BETWEEN_RAMPS.value,
                   choices=[c.value for c in PulseConvention])  # fmt: skip
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("reproduce", help="all 56 cases: report and figures")
    p.add_argument("--out", default="out/reproduce", help="output directory")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_reproduce)

    p = sub.add_parser("demo", help="failure-reconfiguration demo: the node graph, recorded to MCAP, compared")
    p.add_argument("--out", default="out/demo", help="output directory")
    p.add_argument("--realtime", action="store_true", help="wall clock instead of lockstep")
    p.add_argument("--stick", action="store_true", help="Race's blended stick (stick_node), healthy and failed tail")
    p.set_defaults(func=cmd_demo)

    p = sub.add_parser("params", help="regenerate the ROS 2 params files from the case tables")
    p.add_argument("--out", default="config/params", help="output directory")
    p.set_defaults(func=cmd_params)

    add_blended_parsers(sub)
    add_recording_parsers(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``afti-fcs`` console script."""
    args = build_parser().parse_args(argv)
    # SIGTERM like Ctrl-C, so the demo's finally blocks stop its node processes (each in a
    # session of its own: neither signal reaches them directly) and the recorder finishes its file.
    previous = signal.signal(signal.SIGTERM, signal.default_int_handler)
    try:
        return args.func(args)
    except AftiError as exc:
        print(f"afti-fcs: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"afti-fcs: error: {exc.filename or ''}: {exc.strerror}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        print(f"afti-fcs: interrupted{f' ({exc})' if str(exc) else ''}", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
