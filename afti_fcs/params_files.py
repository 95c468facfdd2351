"""Write the ROS 2 params files: one per thesis case, plus the demo scenarios.

Each file has one block per node name (``plant_node``, ``controller_node``,
``command_node``, ``failure_injector_node``) in the standard
``<node>: ros__parameters:`` layout, so any node takes it with
``--ros-args --params-file``. The case files are generated from
config/cases/*.yaml (the thesis tables) by ``afti-fcs params``, and a test
checks the committed files are what the tables give.

Case files fly the thesis comparison: lockstep, no surface limits, the case's
own command and design parameters; a failed case starts with the right tail
floating. The demo files fly the failure-reconfiguration scenario.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from afti_fcs.core.cases import Case, all_cases, load_case
from afti_fcs.core.indices import ModelKind
from afti_fcs.core.runs import default_duration_s

NODES = ("plant_node", "controller_node", "command_node", "failure_injector_node")


def _design(case: Case) -> dict[str, Any]:
    p = case.parameters
    return {"alpha_bar": float(p.alpha_bar), "epsilon": float(p.epsilon), "sigma": [float(s) for s in p.sigma]}


def case_parameters(
    case: Case,
    *,
    mode: str = "lockstep",
    limits: bool = False,
    failure_time_s: float = -1.0,
    detection_delay_s: float = 0.0,
    integrator_policy: str = "keep",
    duration_s: float | None = None,
) -> dict[str, dict[str, Any]]:
    """The parameters of every node for flying ``case`` (a params-file dict)."""
    healthy = load_case(case.flight_condition, case.maneuver, ModelKind.HEALTHY)
    failed = load_case(case.flight_condition, case.maneuver, ModelKind.FAILED)
    common = {
        "use_sim_time": mode == "lockstep",
        "mode": mode,
        "sampling_time_s": float(case.parameters.sampling_time_s),
    }
    flown = {"flight_condition": case.flight_condition, "maneuver": case.maneuver}
    params = {
        "plant_node": {
            **common,
            **flown,
            "initial_model": case.kind.value,
            "duration_s": float(duration_s if duration_s is not None else default_duration_s(case.command)),
            "limits": limits,
            "actuator_order": "second",
            "command_timeout_s": 0.2,
            "timeout_action": "neutral",
        },
        "controller_node": {
            **common,
            **flown,
            "initial_model": case.kind.value,
            "healthy": _design(healthy),
            "failed": _design(failed),
            "reconfigure": True,
            "detection_delay_s": float(detection_delay_s),
            "integrator_policy": integrator_policy,
        },
        "command_node": {**common, **flown, "segments": {"maneuvers": [case.maneuver]}},
        "failure_injector_node": {
            **common,
            "failure_type": "right_tail_floating",
            "failure_time_s": float(failure_time_s),
        },
    }
    return params


class _Dumper(yaml.SafeDumper):
    """Block mappings, flow lists: the layout of hand-written ROS 2 params files."""


_Dumper.add_representer(list, lambda d, data: d.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=True))


def _document(header: str, params: dict[str, dict[str, Any]]) -> str:
    body = {node: {"ros__parameters": values} for node, values in params.items()}
    lines = [f"# {line}".rstrip() for line in header.strip().splitlines()]
    text = yaml.dump(body, Dumper=_Dumper, sort_keys=False, default_flow_style=False, width=120)
    return "\n".join(lines) + "\n" + text


def case_file_text(case: Case) -> str:
    """The params file of one thesis case."""
    header = f"""{case.case_id}: Eslinger (1984) Table {case.table} (figures {case.figures}).
Generated from config/cases/{case.flight_condition}.yaml by `afti-fcs params`; do not edit by hand.
Thesis comparison: lockstep, no surface limits, the table's command and design parameters.
Fly it: <node> --ros-args --params-file <this file>, for each of the four nodes."""
    return _document(header, case_parameters(case))


def case_file_name(case: Case) -> str:
    """E.g. ``0.9M_g_command_healthy.yaml``."""
    return f"{case.flight_condition}_{case.maneuver}_{case.kind.value}.yaml"


def demo_parameters(mode: str = "lockstep") -> dict[str, dict[str, Any]]:
    """The failure-reconfiguration demo: g-command, right tail fails at 2 s, swap 0.1 s later.

    Lockstep flies 0.9M (Tables 5-1/5-2). Real time flies 0.6M (Tables D-1/D-2):
    the 0.9M design goes unstable beyond 3.0 ms of sensor-to-surface delay,
    about what a Python DDS round trip costs; the 0.6M design tolerates 7.5 ms.
    """
    case = load_case("0.9M" if mode == "lockstep" else "0.6M", "g_command", ModelKind.HEALTHY)
    params = case_parameters(case, mode=mode, limits=True, failure_time_s=2.0, detection_delay_s=0.1, duration_s=6.0)
    return params


DEMO_HEADER = {
    "lockstep": """Failure-reconfiguration demo (lockstep): 0.9M/20,000 ft, 9 g command (Table 5-1), surface
limits on (Table 3-1). The right horizontal tail floats free at t = 2 s; the controller swaps to
the failed-model gains (Table 5-2) after a 0.1 s detection delay. `afti-fcs demo` flies it.""",
    "realtime": """Failure-reconfiguration demo (real time): 0.6M/30,000 ft g command (Tables D-1/D-2), surface
limits on (Table 3-1); right tail floats free at t = 2 s, gain swap 0.1 s later. 0.6M rather than
0.9M because the 0.9M design is unstable with more than 3.0 ms sensor-to-surface delay, which a
Python DDS round trip approaches (afti_fcs.core.simulation.critical_delay_s). `afti-fcs demo --realtime`.""",
}


def write_all(directory: Path) -> list[Path]:
    """Write every case file and the demo files under ``directory``; return their paths."""
    written = []
    cases_dir = directory / "cases"
    cases_dir.mkdir(parents=True, exist_ok=True)
    for case in all_cases():
        path = cases_dir / case_file_name(case)
        path.write_text(case_file_text(case), encoding="utf-8")
        written.append(path)
    demo_dir = directory / "demo"
    demo_dir.mkdir(parents=True, exist_ok=True)
    for mode in ("lockstep", "realtime"):
        path = demo_dir / f"g_command_failure_{mode}.yaml"
        path.write_text(_document(DEMO_HEADER[mode], demo_parameters(mode)), encoding="utf-8")
        written.append(path)
    return written
