"""Write the ROS 2 params files: one per thesis case, plus the demo scenarios.

Each file has one block per node name (``plant_node``, ``controller_node``,
``command_node`` or ``stick_node``, ``failure_injector_node``) in the standard
``<node>: ros__parameters:`` layout, so any node takes it with
``--ros-args --params-file``. The case files are generated from
config/cases/*.yaml (the thesis tables) by ``afti-fcs params``, and a test
checks the committed files are what the tables give.

Case files fly the thesis comparison: lockstep, no surface limits, the case's
own command and design parameters; a failed case starts with the right tail
floating. The demo files fly the failure-reconfiguration scenario and
Race's blended stick. Every block lists the node's whole parameter spec
(:mod:`afti_fcs.nodes.specs`), so a file shows every knob with its value.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from afti_fcs.core.cases import Case, all_cases, load_case
from afti_fcs.core.errors import ConfigError
from afti_fcs.core.indices import ModelKind
from afti_fcs.core.runs import default_duration_s
from afti_fcs.graph.node_graph_diagram import NODE_GRAPH_BEGIN, NODE_GRAPH_END, node_graph_block
from afti_fcs.nodes import specs
from afti_fcs.wire import topics
from afti_fcs.wire.given_parameters import block_key
from afti_fcs.wire.parameters import markdown_table, nest, spec_values
from afti_fcs.wire.records import EventKind


def _design(case: Case) -> dict[str, Any]:
    p = case.parameters
    prefix = case.kind.value
    return {
        f"{prefix}.alpha_bar": float(p.alpha_bar),
        f"{prefix}.epsilon": float(p.epsilon),
        f"{prefix}.sigma": [float(s) for s in p.sigma],
    }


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
    """Every parameter of the four control nodes for flying ``case`` (a params-file dict, dotted names).

    Each node's block lists its whole spec (:mod:`afti_fcs.nodes.specs`): the
    values this case sets, the spec's defaults for the rest, and the derived
    defaults (run length, design parameters, the command segment) computed here
    as the nodes compute them.
    """
    healthy = load_case(case.flight_condition, case.maneuver, ModelKind.HEALTHY)
    failed = load_case(case.flight_condition, case.maneuver, ModelKind.FAILED)
    period_s = float(case.parameters.sampling_time_s)
    common = {"use_sim_time": mode == "lockstep", "mode": mode, "sampling_time_s": period_s}
    flown = {"flight_condition": case.flight_condition, "maneuver": case.maneuver}
    duration = float(duration_s if duration_s is not None else default_duration_s(case.command))
    values = [
        (
            specs.PLANT,
            {**common, **flown, "initial_model": case.kind.value, "duration_s": duration, "limits": limits},
            {"realtime_sample_s": period_s},
        ),
        (
            specs.CONTROLLER,
            {
                **common,
                **flown,
                "initial_model": case.kind.value,
                "detection_delay_s": float(detection_delay_s),
                "integrator_policy": integrator_policy,
            },
            {**_design(healthy), **_design(failed), "takeover_after_s": specs.takeover_default_s(mode, period_s)},
        ),  # fmt: skip
        (
            specs.COMMAND,
            {**common, **flown},
            {
                "segments.maneuvers": [case.maneuver],
                "segments.start_times_s": [0.0],
                "segments.magnitudes": [0.0],
                "segments.durations_s": [0.0],
            },
        ),  # fmt: skip
        (specs.FAILURE_INJECTOR, {**common, "failure_time_s": float(failure_time_s)}, {}),
    ]
    return {spec.node: spec_values(spec, given, derived=derived) for spec, given, derived in values}


class _Dumper(yaml.SafeDumper):
    """Block mappings, flow lists: the layout of hand-written ROS 2 params files."""


_Dumper.add_representer(list, lambda d, data: d.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=True))


def _document(header: str, params: dict[str, dict[str, Any]]) -> str:
    # keyed /**/<node>, so a node in a namespace (-r __ns:=/jet2) takes its block too
    body = {block_key(node): {"ros__parameters": nest(values)} for node, values in params.items()}
    lines = [f"# {line}".rstrip() for line in header.strip().splitlines()]
    text = yaml.dump(body, Dumper=_Dumper, sort_keys=False, default_flow_style=False, width=120)
    return "\n".join(lines) + "\n" + text


def case_file_text(case: Case) -> str:
    """The params file of one thesis case."""
    header = f"""{case.case_id}: Eslinger (1984) Table {case.table} (figures {case.figures}).
Generated from config/cases/{case.flight_condition}.yaml by `afti-fcs params`; do not edit by hand.
Thesis comparison: lockstep, no surface limits, the table's command and design parameters.
Fly it: <node> --ros-args --params-file <this file>, for each of the four nodes.
Every parameter of each node is listed (README "Parameters" says what each does)."""
    return _document(header, case_parameters(case))


def case_file_name(case: Case) -> str:
    """E.g. ``0.9M_g_command_healthy.yaml``."""
    return f"{case.flight_condition}_{case.maneuver}_{case.kind.value}.yaml"


REALTIME_COMPUTATION_DELAY_S = 0.02
"""Real-time demo: the computation delay d = T of a frame-synchronous flight computer (s)."""
REALTIME_PRIORITY = 50
"""SCHED_FIFO priority of the real-time demo's plant and controller (ros2_control's default for its loop)."""
FDI_REALTIME_PRIORITY = 40
"""SCHED_FIFO priority of the real-time detection demo's fdi_node: below the loop's (see detect_parameters)."""


def demo_parameters(mode: str = "lockstep") -> dict[str, dict[str, Any]]:
    """The failure-reconfiguration demo: 0.9M g-command, right tail fails at 2 s, swap 0.1 s later.

    Both modes fly 0.9M (Tables 5-1/5-2), surface limits on. Lockstep flies the
    thesis' timing (d = 0). Real time flies frame-synchronous timing, d = T =
    0.02 s on the plant and the controller, with the delay-tolerant design
    (``delay_design: auto``, the output predictor: stable for 7.3-30 ms of
    delay), since the thesis' design goes unstable beyond 3.0 ms of
    sensor-to-surface delay, about what a Python DDS round trip costs.
    """
    case = load_case("0.9M", "g_command", ModelKind.HEALTHY)
    params = case_parameters(case, mode=mode, limits=True, failure_time_s=2.0, detection_delay_s=0.1, duration_s=6.0)
    if mode == "realtime":
        # Idle CPUs quick to wake for the round trips (afti_fcs.wire.scheduling.WakeupLatencyHold); without root a
        # warning. Lockstep is CPU-bound and does not gain.
        params[topics.PLANT_NODE]["cpu_wakeup_latency_us"] = 0
        for node in (topics.PLANT_NODE, topics.CONTROLLER_NODE):
            params[node]["computation_delay_s"] = REALTIME_COMPUTATION_DELAY_S
        params[topics.CONTROLLER_NODE]["delay_design"] = "auto"
        # The loop's two ends on SCHED_FIFO (afti_fcs.wire.scheduling); without root a warning, no failure.
        for node in (topics.PLANT_NODE, topics.CONTROLLER_NODE):
            params[node]["realtime_priority"] = REALTIME_PRIORITY
    return params


DEMO_HEADER = {
    "lockstep": """Failure-reconfiguration demo (lockstep): 0.9M/20,000 ft, 9 g command (Table 5-1), surface
limits on (Table 3-1). The right horizontal tail floats free at t = 2 s; the controller swaps to
the failed-model gains (Table 5-2) after a 0.1 s detection delay. `afti-fcs demo` flies it.""",
    "realtime": """Failure-reconfiguration demo (real time): 0.9M/20,000 ft, 9 g command (Table 5-1), surface
limits on (Table 3-1); the right tail floats free at t = 2 s, gain swap (Table 5-2) 0.1 s later.
Frame-synchronous timing: computation_delay_s = T = 0.02 s on the plant and the controller (the
command of sample k acts at t_k + T; one arriving later is an overrun), flown by the delay-tolerant
design (delay_design: auto, the output predictor of afti_fcs.core.delay_design, stable for 7.3-30 ms
of delay; the thesis' design is unstable beyond 3.0 ms). The plant and the controller run on SCHED_FIFO
(realtime_priority: 50; without root or CAP_SYS_NICE a warning and the normal scheduler), and the plant
keeps idle CPUs quick to wake (cpu_wakeup_latency_us: 0, Linux PM QoS; without root a warning).
`afti-fcs demo --realtime` flies it once per executor (-p executor:=single_threaded on the four control
nodes and the recorder for the first run, events for the second).""",
}


DETECT_SEED = 1
"""The detection demo's disturbance seed (turbulence and sensor noise): any fixed one makes it reproducible."""


def detect_parameters(mode: str = "lockstep") -> dict[str, dict[str, Any]]:
    """The detection demo: the failure demo, but the controller reconfigures on ``fdi_node``'s word.

    Moderate Dryden turbulence and the default (tactical IMU) sensor noise on
    the plant, seed :data:`DETECT_SEED`; the injector tells only the plant.
    """
    params = demo_parameters(mode)
    plant = params[topics.PLANT_NODE]
    plant.update({"turbulence": "moderate", "sensor_noise": "default", "disturbance_seed": DETECT_SEED})
    plant["wait_for_nodes"] = [*plant["wait_for_nodes"], topics.FDI_NODE]
    params[topics.CONTROLLER_NODE]["reconfigure_on"] = "detector"
    common = {k: params[topics.COMMAND_NODE][k] for k in ("use_sim_time", "mode", "sampling_time_s")}
    fdi = {**common, "flight_condition": "0.9M", "maneuver": "g_command", "limits": plant["limits"],
           "computation_delay_s": params[topics.CONTROLLER_NODE]["computation_delay_s"]}  # fmt: skip
    if mode == "realtime":
        # Below the loop's, as a flight computer runs its monitors below the control law: at the loop's
        # own priority the detector reading surface sensors (its larger filter bank) took a core from the
        # controller at start-up, and the command for 0.02 s came 12-22 ms after its instant (an overrun).
        fdi["realtime_priority"] = FDI_REALTIME_PRIORITY
    params[topics.FDI_NODE] = spec_values(specs.FDI, fdi, derived={})
    return params


DETECT_HEADER = {
    "lockstep": """Failure-detection demo (lockstep): the failure-reconfiguration demo (0.9M/20,000 ft, 9 g, Table 5-1;
limits on; right tail floats free at t = 2 s) with moderate Dryden turbulence and tactical-IMU sensor noise
(config/disturbances.yaml, seed 1). The injector tells only the plant: fdi_node finds the failure from the
measurement and the controller's commands, and the controller (reconfigure_on: detector) swaps to gains
redesigned for the failure it names, from the sample after the detection. `afti-fcs demo --detect` flies it.""",
    "realtime": """Failure-detection demo (real time): the detection demo of g_command_failure_detect_lockstep.yaml
on the real-time demo's timing (computation_delay_s = T, the delay-tolerant design, SCHED_FIFO).
`afti-fcs demo --detect --realtime` flies it.""",
}


def detect_surface_sensors_parameters(mode: str = "lockstep") -> dict[str, dict[str, Any]]:
    """The detection demo on an aircraft with surface position sensors, read by the detector.

    :func:`detect_parameters` with ``surface_sensors: true`` on the plant (it publishes
    /afti/surface_sensors) and on fdi_node (it reads them).
    """
    params = detect_parameters(mode)
    for node in (topics.PLANT_NODE, topics.FDI_NODE):
        params[node]["surface_sensors"] = True
    return params


DETECT_SURFACE_SENSORS_HEADER = {
    "lockstep": """Failure-detection demo with surface position sensors (lockstep): the detection
demo of g_command_failure_detect_lockstep.yaml (0.9M/20,000 ft, 9 g, limits on, right tail floats free at t = 2 s,
moderate turbulence, tactical-IMU noise, seed 1) on an aircraft with position sensors on its six surfaces
(surface_sensors: true): the plant publishes what they read (/afti/surface_sensors, with the profile's surfaces
noise) and fdi_node reads them beside the measurement and the commands.
`afti-fcs demo --detect --surface-sensors` flies it; test/nodes/test_fdi_node.py too.""",
    "realtime": """Failure-detection demo with surface position sensors (real time): the detection demo of
g_command_failure_detect_surface_sensors_lockstep.yaml on the real-time demo's timing (computation_delay_s = T,
the delay-tolerant design, SCHED_FIFO). `afti-fcs demo --detect --surface-sensors --realtime` flies it.""",
}


STICK_HEADER = """Blended-stick demo (lockstep): Race's (1978) blending applied to the AFTI/F-16 at 0.9M/20,000 ft.
stick_node runs instead of command_node: a 0.7 g stick step at t = 1 s (0.2 s ramp) is split by
K10 = 1/s into a washed-out direct-lift command (A_np, q = 0) and a low-passed g command
(A_np, q = 32.2/U A_np), so A_np answers at once and q builds up with time constant 1/K10 = 1 s.
Surface limits on (Table 3-1); 0.7 g keeps the flaperons inside +-20 deg during the direct lift.
Healthy as written; the failed tail: failure_injector_node -p failure_time_s:=0.5 (the right tail
floats free 0.5 s before the stick step, gains swap 0.1 s later).
Fly it: plant_node / controller_node / stick_node / failure_injector_node --ros-args --params-file <this>
(the plant waits for stick_node instead of command_node).

Controller design: Tables 5-5/5-6 (0.9M longitudinal translation), not the g command's Tables
5-1/5-2. The designs differ only in sigma_2, the A_np weight of Sigma: 2.0 here, 0.1 for the
g command. The blended command asks A_np to follow the stick with q = 0 first (direct lift);
with sigma_2 = 0.1 the A_np loop is too slow for that: the batch simulator gives A_np 0.22 g at
0.5 s after a 1 g blended step (the g command's own response, no direct lift), against 0.82 g
with sigma_2 = 2.0. Both designs track the steady pull-up the blend ends in (integral action)."""


def stick_parameters() -> dict[str, dict[str, Any]]:
    """Race's blended stick on the AFTI/F-16 at 0.9M (``afti-fcs demo --stick``): see :data:`STICK_HEADER`."""
    case = load_case("0.9M", "longitudinal_translation", ModelKind.HEALTHY)
    params = case_parameters(case, limits=True, detection_delay_s=0.1, duration_s=8.0)
    waits = [topics.CONTROLLER_NODE, topics.STICK_NODE, topics.FAILURE_INJECTOR_NODE]
    params[topics.PLANT_NODE]["wait_for_nodes"] = waits
    common = {k: params[topics.COMMAND_NODE][k] for k in ("use_sim_time", "mode", "sampling_time_s")}
    stick = {**common, "flight_condition": "0.9M", "k10": 1.0, "stick_source": "script", "script.step_g": 0.7,
             "script.step_time_s": 1.0, "script.ramp_time_s": 0.2}  # fmt: skip
    params[topics.STICK_NODE] = spec_values(specs.STICK, stick, derived={})
    del params[topics.COMMAND_NODE]
    order = (topics.PLANT_NODE, topics.CONTROLLER_NODE, topics.STICK_NODE, topics.FAILURE_INJECTOR_NODE)
    return {node: params[node] for node in order}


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
    for mode in ("lockstep", "realtime"):
        path = demo_dir / f"g_command_failure_detect_{mode}.yaml"
        path.write_text(_document(DETECT_HEADER[mode], detect_parameters(mode)), encoding="utf-8")
        written.append(path)
    for mode in ("lockstep", "realtime"):
        path = demo_dir / f"g_command_failure_detect_surface_sensors_{mode}.yaml"
        text = _document(DETECT_SURFACE_SENSORS_HEADER[mode], detect_surface_sensors_parameters(mode))
        path.write_text(text, encoding="utf-8")
        written.append(path)
    path = demo_dir / "stick_blend_0.9M.yaml"
    path.write_text(_document(STICK_HEADER, stick_parameters()), encoding="utf-8")
    return [*written, path]


README_BEGIN = "<!-- parameter tables: generated from afti_fcs/nodes/specs.py by `afti-fcs params`; do not edit -->"
README_END = "<!-- end of parameter tables -->"


def parameter_tables() -> str:
    """The README's parameter tables, one per node, from the specs."""
    parts = []
    for spec in specs.SPECS.values():
        parts += [f"#### `{spec.node}`: {spec.summary}", "", markdown_table(spec), ""]
    return "\n".join(parts)


TOPICS_BEGIN = "<!-- topic table: generated from afti_fcs/wire/topics.py by `afti-fcs params`; do not edit -->"
TOPICS_END = "<!-- end of topic table -->"


def qos_text(qos) -> str:
    """A QoS profile in the README's words: reliability, durability, history."""
    history = f"keep last {qos.depth}" if qos.history.name == "KEEP_LAST" else "keep all"
    return f"{qos.reliability.name.lower()}, {qos.durability.name.lower()}, {history}"


def topic_table() -> str:
    """The README's topic table: every topic of topics.py (and /clock) with its type, publisher, QoS and content."""

    def content(topic: topics.Topic) -> str:
        if topic is topics.EVENTS:  # the kinds themselves, so the README cannot fall behind the enum
            return f"{topic.description}: {', '.join(kind.value for kind in EventKind)}"
        return topic.description

    rows = [(t.name, t.type_name, t.publisher, qos_text(t.qos), t.frame_id, content(t)) for t in topics.AFTI_TOPICS]
    rows.append((topics.CLOCK_NAME, topics.CLOCK_TYPE, topics.PLANT_NODE, qos_text(topics.CLOCK_QOS), "",
                 "sim time in lockstep, every lockstep_clock_samples samples and at the last (real time: each "
                 "sample instant, for the recorder)"))  # fmt: skip
    lines = ["| topic | type | publisher | QoS | frame_id | content |", "|---|---|---|---|---|---|"]
    lines += [
        f"| `{name}` | {kind} | {who} | {qos} | {f'`{frame}`' if frame else ''} | {what.replace('|', '/')} |"
        for name, kind, who, qos, frame, what in rows
    ]
    return "\n".join(lines) + "\n"


def _between(text: str, begin: str, end: str, body: str, what: str) -> str:
    try:
        head, rest = text.split(begin, 1)
        _old, tail = rest.split(end, 1)
    except ValueError:
        raise ConfigError(f"no {what} markers ({begin} ... {end}) in the README") from None
    return f"{head}{begin}\n\n{body}\n{end}{tail}"


def readme_with_tables(text: str) -> str:
    """``text`` (the README) with its parameter tables, its topic table and its node-graph picture regenerated.

    Raises
    ------
    ConfigError
        The README lacks the markers of any of them.
    """
    text = _between(text, NODE_GRAPH_BEGIN, NODE_GRAPH_END, node_graph_block(), "node-graph")
    text = _between(text, README_BEGIN, README_END, parameter_tables(), "parameter-table")
    return _between(text, TOPICS_BEGIN, TOPICS_END, topic_table(), "topic-table")
