"""The failure-reconfiguration demo behind ``afti-fcs demo`` and ``make demo``.

Flies config/params/demo/g_command_failure_<mode>.yaml through the real node
graph (plant, controller, command generator, failure injector and recorder,
each its own process), records each run to MCAP, flies the batch simulator on
the same scenario as the reference, and writes the comparisons. Lockstep flies
it once per integrator policy (keep, reset, bumpless): ROS run vs batch
reference (differences, expected at round-off) and the three policies overlaid
(what each does to the transient at the gain swap). Real time flies it once per
executor (single_threaded, events) with frame-synchronous timing and the
delay-tolerant design, compares each run with the batch reference, and writes
summary.json (:mod:`afti_fcs.graph.realtime_summary`).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from afti_fcs.core.cases import load_case
from afti_fcs.core.controller import IntegratorPolicy
from afti_fcs.core.data_files import config_dir, load_yaml
from afti_fcs.core.delay_design import case_gains, resolve_delay_design
from afti_fcs.core.errors import AftiError, ConfigError
from afti_fcs.core.indices import ModelKind
from afti_fcs.core.runs import simulate_case
from afti_fcs.core.simulation import SimulationOptions
from afti_fcs.graph.launcher import LaunchError, NodeExit, NodeGraph, NodeSpec
from afti_fcs.nodes import specs
from afti_fcs.wire import topics
from afti_fcs.wire.given_parameters import parameters_for
from afti_fcs.wire.topics import CONTROL_NODES

POLICIES = tuple(p.value for p in IntegratorPolicy)

EXECUTORS = ("single_threaded", "events")
"""The rclpy executors the real-time demo flies, one run each (every node of the run, the recorder too)."""
RUN_NODES = (*CONTROL_NODES, topics.RECORDER_NODE)
"""The nodes of a real-time demo run: the four control nodes and the recorder."""


@dataclass(frozen=True)
class FlownRun:
    """One recorded run of the graph."""

    label: str
    mcap: Path
    exits: list[NodeExit]


def demo_params_file(realtime: bool) -> Path:
    """The params file of the demo scenario."""
    path = config_dir() / "params" / "demo" / f"g_command_failure_{'realtime' if realtime else 'lockstep'}.yaml"
    if not path.is_file():
        raise AftiError(f"demo params file not found: {path}")
    return path


def scenario_parameters(params_file: Path) -> tuple[dict, dict, dict]:
    """The plant's, controller's and failure injector's ``ros__parameters`` in ``params_file``."""
    params = load_yaml(params_file)
    nodes = (topics.PLANT_NODE, topics.CONTROLLER_NODE, topics.FAILURE_INJECTOR_NODE)
    return tuple(parameters_for(params, f"/{node}", str(params_file)) for node in nodes)


def _is_on(value: object) -> bool:
    """A bool parameter's value as a params file gives it (a bool) or a ``-p`` override (YAML text)."""
    return (yaml.safe_load(value) if isinstance(value, str) else value) is True


def switched_on(params_file: Path, overrides: dict[str, dict[str, str]] | None = None) -> tuple[str, ...]:
    """The switched topics (:attr:`~afti_fcs.wire.topics.Topic.switch`) that ``params_file`` turns on.

    Each by its publisher's parameter in the file, over it the ``overrides`` (as :func:`recorded_graph`'s),
    else the spec's default.
    """
    overrides = overrides or {}
    document = load_yaml(params_file)
    on = []
    for topic in topics.AFTI_TOPICS:
        if not topic.switch:
            continue
        node = topic.publisher
        given = {**parameters_for(document, f"/{node}", str(params_file)), **overrides.get("*", {}),
                 **overrides.get(node, {})}  # fmt: skip
        if _is_on(given.get(topic.switch, specs.SPECS[node][topic.switch].default)):
            on.append(topic.name)
    return tuple(on)


def recorded_graph(
    params_file: Path,
    mcap: Path,
    log_dir: Path,
    *,
    overrides: dict[str, dict[str, str]] | None = None,
    label: str = "",
    command_source: str = topics.COMMAND_NODE,
    extra_nodes: tuple[str, ...] = (),
    standby: bool = False,
    may_crash: tuple[str, ...] = (),
    namespace: str = "",
) -> NodeGraph:
    """The four control nodes and the recorder on ``params_file`` (not started).

    ``overrides`` maps a node name to ``-p`` overrides (``"*"``: every node);
    ``command_source`` is ``command_node`` or ``stick_node`` (Race's blended stick);
    ``extra_nodes`` start too (e.g. ``fdi_node``) and the plant waits for them;
    ``standby`` adds a hot-standby controller (``controller_standby``, the
    controller's block with ``role: standby``), awaited too; ``may_crash``
    names nodes a fault trial expects to die; ``namespace`` (``/jet2``) runs
    the whole graph there, apart from any other on the domain.
    """
    overrides = overrides or {}
    flown, controller, injector = scenario_parameters(params_file)

    def node_overrides(name: str, base: dict[str, str] | None = None) -> dict[str, str]:
        return {**(base or {}), **overrides.get("*", {}), **overrides.get(name, {})}

    policy = overrides.get(topics.CONTROLLER_NODE, {}).get("integrator_policy", controller["integrator_policy"])
    recorder = {
        "output_path": str(mcap),
        "mode": flown["mode"],
        "flight_condition": flown["flight_condition"],
        "maneuver": flown["maneuver"],
        "case_id": f"{flown['flight_condition']}/{flown['maneuver']}/{flown['initial_model']}",
        "failure_time_s": str(injector["failure_time_s"]),
        "detection_delay_s": str(controller["detection_delay_s"]),
        "integrator_policy": policy,
    }
    if label:  # rcl cannot parse an empty "-p name:=" override
        recorder["description"] = label
    nodes = [command_source if n == topics.COMMAND_NODE else n for n in CONTROL_NODES[1:]] + list(extra_nodes)
    # The run starts once the recorder has matched every per-sample topic of these nodes (StartGate);
    # a switched topic only where it is on, else its publisher never comes.
    awaited = topics.sample_topics_of([topics.PLANT_NODE, *nodes], switched_on(params_file, overrides))
    recorder["await_topics"] = "[" + ", ".join(t.name for t in awaited) + "]"
    standbys = [topics.CONTROLLER_STANDBY] if standby else []
    waits = "[" + ", ".join([*nodes, *standbys, topics.RECORDER_NODE]) + "]"
    specs = [
        NodeSpec(topics.RECORDER_NODE, params_file, node_overrides(topics.RECORDER_NODE, recorder)),
        NodeSpec(topics.PLANT_NODE, params_file, node_overrides(topics.PLANT_NODE, {"wait_for_nodes": waits})),
        *[NodeSpec(name, params_file, node_overrides(name), may_crash=name in may_crash) for name in nodes],
    ]
    if standby:
        standby_overrides = {**node_overrides(topics.CONTROLLER_NODE), "role": "standby",
                             **overrides.get(topics.CONTROLLER_STANDBY, {})}  # fmt: skip
        standby_overrides.pop("crash_at_s", None)  # the primary's fault, not the standby's
        specs.append(NodeSpec(topics.CONTROLLER_NODE, params_file, standby_overrides, name=topics.CONTROLLER_STANDBY))
    for spec in specs:
        spec.namespace = namespace
    mcap.parent.mkdir(parents=True, exist_ok=True)
    return NodeGraph(specs, log_dir=log_dir)


STOP_ORDER = [topics.FAILURE_INJECTOR_NODE, topics.STICK_NODE, topics.COMMAND_NODE, topics.FDI_NODE,
              topics.CONTROLLER_NODE, topics.CONTROLLER_STANDBY, topics.PLANT_NODE, topics.RECORDER_NODE]  # fmt: skip
"""The recorder goes last so it hears everything the others sent."""


def check_exits(exits: list[NodeExit], plant_returncode: int | None, timeout_s: float, log_dir: Path) -> None:
    """Raise LaunchError if a node failed or the plant did not finish."""
    failed = [e for e in exits if e.failed]
    if failed:
        details = "; ".join(f"{e.name} exited {e.returncode}: {e.tail(2)}" for e in failed)
        raise LaunchError(f"{details} (logs in {log_dir})")
    if plant_returncode is None:
        raise LaunchError(f"the plant did not finish within {timeout_s} s (logs in {log_dir})")


def fly_recorded(
    params_file: Path,
    mcap: Path,
    log_dir: Path,
    *,
    controller_overrides: dict[str, str] | None = None,
    plant_overrides: dict[str, str] | None = None,
    injector_overrides: dict[str, str] | None = None,
    overrides: dict[str, dict[str, str]] | None = None,
    timeout_s: float = 300.0,
    label: str = "",
    command_source: str = topics.COMMAND_NODE,
    extra_nodes: tuple[str, ...] = (),
    standby: bool = False,
    may_crash: tuple[str, ...] = (),
    namespace: str = "",
) -> FlownRun:
    """Fly ``params_file`` with the four control nodes and the recorder; stop all; return the run.

    ``overrides`` maps any node name to further ``-p`` overrides (as :func:`recorded_graph`'s),
    applied over the controller's, plant's and injector's own.

    Raises
    ------
    LaunchError
        A node exited with an error or the plant did not finish within ``timeout_s``.
    """
    given = {
        topics.CONTROLLER_NODE: controller_overrides or {},
        topics.PLANT_NODE: plant_overrides or {},
        topics.FAILURE_INJECTOR_NODE: injector_overrides or {},
    }
    for name, values in (overrides or {}).items():
        given[name] = {**given.get(name, {}), **values}
    overrides = given
    graph = recorded_graph(params_file, mcap, log_dir, overrides=overrides, label=label, command_source=command_source,
                           extra_nodes=extra_nodes, standby=standby, may_crash=may_crash,
                           namespace=namespace)  # fmt: skip
    try:  # start() inside: an interrupt just after it returns still stops the nodes
        graph.start()
        rc = graph.wait(topics.PLANT_NODE, timeout_s)
    finally:
        exits = graph.stop(order=[n for n in STOP_ORDER if n in graph.processes])
    check_exits(exits, rc, timeout_s, log_dir)
    return FlownRun(label=label, mcap=mcap, exits=exits)


def batch_result(params_file: Path, policy: str, *, plant_overrides: dict | None = None):
    """The batch simulator's run of the scenario of ``params_file`` (a SimulationResult) and its case.

    ``plant_overrides`` replace values of the plant's block (e.g. ``limits``), as ``-p`` overrides would.

    With the scenario's ``computation_delay_s`` and the controller's ``delay_design``
    (d = 0 and ``auto``: the thesis' gains, as the nodes fly it).
    """
    plant, controller, injector = scenario_parameters(params_file)
    plant = {**plant, **(plant_overrides or {})}
    case = load_case(plant["flight_condition"], plant["maneuver"], plant["initial_model"])
    failure = float(injector["failure_time_s"])
    delay_s = float(plant.get("computation_delay_s", 0.0))
    # the injector's failure as the node builds it (a partial one at its failure_effectiveness)
    mode = specs.failure_of(lambda name: injector.get(name, specs.FAILURE_INJECTOR[name].default))
    options = SimulationOptions(
        duration_s=float(plant["duration_s"]),
        limits=bool(plant["limits"]),
        failure_time_s=failure if failure >= 0.0 else None,
        detection_delay_s=float(controller["detection_delay_s"]),
        integrator_policy=IntegratorPolicy(policy),
        computation_delay_s=delay_s,
        failed_surface=mode.surface,
        failure_kind=mode.kind,
        failure_effectiveness=mode.partial_effectiveness,
        disturbances=specs.plant_disturbances(plant.__getitem__),
    )
    twin = load_case(case.flight_condition, case.maneuver, ModelKind.FAILED)
    gains = failed_gains = None
    design = str(controller.get("delay_design", "auto"))
    if resolve_delay_design(design, delay_s) is not None:  # the nodes' rule: the predictor when d > 0 on auto
        gains = case_gains(case, delay_s, design)
        if case.kind is ModelKind.HEALTHY and options.failure_time_s is not None:
            failed_gains = case_gains(twin, delay_s, design, failure=mode)
    detector = gains_for = None
    if controller.get("reconfigure_on") == "detector":
        detector = params_detector(params_file)
        if detector.surface_sensors and not _is_on(plant.get("surface_sensors", False)):
            # the graph would fly no such run: fdi_node would wait for readings the plant never sends
            raise ConfigError(f"{params_file}: fdi_node reads the surface sensors, but plant_node's "
                              "surface_sensors is false")  # fmt: skip
        failed_gains = None

        def gains_for(m):
            return case_gains(twin, delay_s, design, failure=m)

    result = simulate_case(case, options, gains=gains, failed_gains=failed_gains, detector=detector,
                           gains_for=gains_for)  # fmt: skip
    return result, case


def params_detector(params_file: Path):
    """The detector the fdi_node block of ``params_file`` builds (as the node does; its ``surface_sensors`` too)."""
    block = parameters_for(load_yaml(params_file), f"/{topics.FDI_NODE}", str(params_file))
    return specs.fdi_detector(block.__getitem__)


def batch_reference(params_file: Path, path: Path, policy: str) -> Path:
    """Fly the batch simulator on the scenario of ``params_file`` (:func:`batch_result`); write it as an afti MCAP."""
    from afti_fcs.recording.batch import write_batch_mcap
    from afti_fcs.wire.records import RunMetadata

    result, case = batch_result(params_file, policy)
    metadata = RunMetadata(
        flight_condition=case.flight_condition,
        maneuver=case.maneuver,
        case_id=case.case_id,
        integrator_policy=policy,
        detection_delay_s=float(result.info["detection_delay_s"]),
        description="batch simulator reference",
    )
    return write_batch_mcap(result, path, period_s=case.parameters.sampling_time_s, metadata=metadata)


def _swap_jump_deg(run) -> float:
    """Largest surface-command jump (deg) between the two samples around the gain swap."""
    r = run.result
    t_swap = run.event_time("reconfigured")
    if t_swap is None:
        return float("nan")
    k = int(np.argmin(np.abs(r.t_s - t_swap)))
    if k == 0:
        return float("nan")
    jump = np.abs(r.command[k, :6] - r.command[k - 1, :6])  # the six surfaces (thrust excluded), rad
    return float(np.degrees(np.nanmax(jump)))


def policy_table(runs: list) -> str:
    """Markdown table: what each integrator policy does at the swap."""
    from afti_fcs.reports.comparison import reconfiguration

    lines = [
        "| policy | reconfiguration latency (s) | surface command jump at the swap (deg) | "
        "peak A_np error after the failure (g) | peak q error after the failure (deg/s) |",
        "|---|---|---|---|---|",
    ]
    for run in runs:
        rec = reconfiguration(run)
        a_np = rec.peak_error.get("normal acceleration A_np (g)", float("nan"))
        q = rec.peak_error.get("pitch rate q (deg/s)", float("nan"))
        latency = rec.latency_s if rec.latency_s is not None else float("nan")
        lines.append(f"| {run.label} | {latency:.3f} | {_swap_jump_deg(run):.3f} | {a_np:.4f} | {q:.4f} |")
    return "\n".join(lines) + "\n"


def run_demo(out: Path, *, realtime: bool = False, echo=print) -> int:
    """Fly the demo; write MCAPs, comparisons and a summary under ``out``; return the exit status.

    Real time: :func:`run_realtime_demo`.
    """
    from afti_fcs.recording.runs import load_run
    from afti_fcs.reports import comparison

    if realtime:
        return run_realtime_demo(out, echo=echo)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    params = demo_params_file(False)
    mode = "lockstep"
    echo(f"afti-fcs demo ({mode}): {params.name}, ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')}")
    policies = POLICIES
    flown = []
    for policy in policies:
        mcap = out / f"{mode}_{policy}.mcap"
        echo(f"  flying: integrator policy '{policy}' ...")
        run = fly_recorded(params, mcap, out / "logs" / f"{mode}_{policy}", label=f"ROS {mode} {policy}",
                           controller_overrides={"integrator_policy": policy})  # fmt: skip
        echo(f"  recorded: {run.mcap}")
        flown.append(run)
    reference = batch_reference(params, out / "batch_reference.mcap", policies[0])
    echo(f"  batch reference: {reference}")

    ros_runs = [load_run(r.mcap, label=r.label) for r in flown]
    batch = load_run(reference, label="batch reference")
    summary = [f"# afti_fcs failure-reconfiguration demo ({mode})", "", f"Scenario: `{params}`", ""]

    compare_dir = out / f"{mode}_keep_vs_batch"
    compare_dir.mkdir(parents=True, exist_ok=True)
    report = comparison.report([ros_runs[0], batch])
    (compare_dir / "report.md").write_text(report, encoding="utf-8")
    figures = comparison.write_figures([ros_runs[0], batch], compare_dir, f"{mode}_keep_vs_batch")
    worst = comparison.largest(comparison.differences(ros_runs[0], batch))
    summary += [
        f"## ROS {mode} run vs batch reference",
        "",
        f"Largest difference: {worst.name} {worst.max_abs:.3g} {worst.unit} (report: `{compare_dir / 'report.md'}`).",
        "",
    ]
    echo(f"  ROS vs batch: largest difference {worst.name} = {worst.max_abs:.3g} {worst.unit}")
    if len(ros_runs) > 1:
        table = policy_table(ros_runs)
        policy_dir = out / "policies"
        figures += comparison.write_figures(ros_runs, policy_dir, "policies")
        summary += ["## Integrator policy at the gain swap", "", table]
        echo(table.rstrip())
    summary += ["## Figures", "", *[f"- `{p}`" for p in figures], ""]
    status = 0
    for run in ros_runs:
        if diverged(run):
            latency = run.timing.get("latency_s", np.array([np.nan]))
            note = (
                f"{run.label}: the loop went unstable (sensor-to-command latency median "
                f"{np.nanmedian(latency) * 1e3:.1f} ms, p99 {np.nanpercentile(latency, 99) * 1e3:.1f} ms; "
                "this design tolerates the delay `afti-fcs design` prints, see docs/time_and_scheduling.md)"
            )
            summary += ["## Warning", "", note, ""]
            echo(f"afti-fcs: warning: {note}")
            status = 1
    summary_path = out / "summary.md"
    summary_path.write_text("\n".join(summary), encoding="utf-8")
    echo(f"summary: {summary_path}")
    return status


def diverged(run) -> bool:
    """Whether a run left the linear model's range: non-finite, or |alpha| above 30 deg."""
    from afti_fcs.graph.realtime_summary import stays_in_range

    return not stays_in_range(run.result.x)


def runs_table(summary: dict) -> list[str]:
    """Markdown table (lines) of the per-executor runs of a real-time demo's summary.json."""
    lines = [
        "| executor | stable | reconfigured | A_np final (g) | samples | round trip p50 / p99 (ms) | "
        "controller period p99 (ms) | overruns |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in summary["runs"]:
        lines.append(
            f"| {r['executor']} | {r['stable']} | {r['reconfigured']} | {r['a_np_final_g']} | "
            f"{r['samples']}/{r['expected_samples']} | {r['round_trip_p50_ms']} / {r['round_trip_p99_ms']} | "
            f"{r['period_p99_ms']} | {r['overruns']} |"
        )
    return lines


def run_realtime_demo(out: Path, *, echo=print) -> int:
    """Fly the real-time demo once per executor; write MCAPs, comparisons, summary.md and summary.json.

    Exit status 1 (after a one-line warning) if a run was not stable
    (:mod:`afti_fcs.graph.realtime_summary` defines it), else 0.
    """
    from afti_fcs.graph.realtime_summary import demo_summary, summarize_run
    from afti_fcs.recording.runs import load_run
    from afti_fcs.reports import comparison

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    params = demo_params_file(True)
    plant, controller, _injector = scenario_parameters(params)
    delay_s = float(plant["computation_delay_s"])
    echo(
        f"afti-fcs demo (realtime): {params.name}, {plant['flight_condition']} {plant['maneuver']}, "
        f"computation delay {delay_s * 1e3:g} ms, delay design {controller['delay_design']}, "
        f"ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')}"
    )
    runs = []
    for executor in EXECUTORS:
        stem = f"realtime_{executor}"
        echo(f"  flying: executor '{executor}' ...")
        flown = fly_recorded(params, out / f"{stem}.mcap", out / "logs" / stem, label=f"ROS realtime {executor}",
                             overrides={name: {"executor": executor} for name in RUN_NODES})  # fmt: skip
        run = summarize_run(
            flown.mcap, executor=executor, duration_s=float(plant["duration_s"]), computation_delay_s=delay_s
        )
        echo(
            f"  recorded: {flown.mcap}: {'stable' if run.stable else 'NOT stable'}, A_np {run.a_np_final_g:.3f} g at "
            f"the end, {run.samples}/{run.expected_samples} samples, {run.overruns} overruns"
        )
        runs.append((flown, run))
    reference = batch_reference(params, out / "batch_reference.mcap", controller["integrator_policy"])
    echo(f"  batch reference: {reference}")
    batch = load_run(reference, label="batch reference")
    summary = demo_summary([run for _flown, run in runs])
    lines = ["# afti_fcs failure-reconfiguration demo (realtime)", "", f"Scenario: `{params}`", ""]
    lines += [*runs_table(summary), "", f"Summary: `{out / 'summary.json'}`.", ""]
    figures: list[Path] = []
    for flown, run in runs:
        ros = load_run(flown.mcap, label=flown.label)
        compare_dir = out / f"realtime_{run.executor}_vs_batch"
        compare_dir.mkdir(parents=True, exist_ok=True)
        (compare_dir / "report.md").write_text(comparison.report([ros, batch]), encoding="utf-8")
        figures += comparison.write_figures([ros, batch], compare_dir, f"realtime_{run.executor}_vs_batch")
        worst = comparison.largest(comparison.differences(ros, batch))
        lines += [
            f"## ROS realtime run ({run.executor}) vs batch reference",
            "",
            f"Largest difference: {worst.name} {worst.max_abs:.3g} {worst.unit} "
            f"(report: `{compare_dir / 'report.md'}`).",
            "",
        ]
        echo(f"  ROS ({run.executor}) vs batch: largest difference {worst.name} = {worst.max_abs:.3g} {worst.unit}")
    lines += ["## Figures", "", *[f"- `{p}`" for p in figures], ""]
    unstable = [run for _flown, run in runs if not run.stable]
    if unstable:
        note = "; ".join(f"{run.executor}: {run.why_unstable()}" for run in unstable)
        note = (
            f"the loop went unstable ({note}; command round trip p99 {summary['round_trip_p99_ms']} ms, "
            f"{summary['overruns']} overruns of the {delay_s * 1e3:g} ms frame; see docs/time_and_scheduling.md)"
        )
        lines += ["## Warning", "", note, ""]
    (out / "summary.md").write_text("\n".join(lines), encoding="utf-8")
    summary_path = out / "summary.json"
    summary_path.write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    echo(f"summary: {summary_path}")
    echo(json.dumps({k: v for k, v in summary.items() if k != "runs"}))
    if unstable:
        echo(f"afti-fcs: warning: {note}")
        return 1
    return 0


CRASH_AT_S = 3.0
"""Run time (s) at which ``demo --controller-crash`` kills the primary: 1 s after the failure, 0.9 s after the swap."""


def run_crash_demo(out: Path, *, realtime: bool = False, echo=print) -> int:
    """The headline case with a hot-standby controller; the primary is SIGKILLed after the failure.

    Flies the demo scenario twice through the node graph: uninterrupted (the
    primary alone), then with ``controller_standby`` beside the primary, which
    kills itself at :data:`CRASH_AT_S`. Writes both MCAPs, the comparison of
    the two runs, ``summary.md`` and ``summary.json`` (``takeover_s``,
    ``commands_lost``, the largest state difference). Exit status 1 if the
    standby did not take over or the crash run left the linear range.
    """
    from afti_fcs.recording.runs import load_run
    from afti_fcs.reports import comparison

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    params = demo_params_file(realtime)
    plant, controller, _injector = scenario_parameters(params)
    mode = "realtime" if realtime else "lockstep"
    echo(f"afti-fcs demo --controller-crash ({mode}): {params.name}, primary killed at t = {CRASH_AT_S} s, "
         f"ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')}")  # fmt: skip
    echo("  flying: uninterrupted (primary alone) ...")
    plain = fly_recorded(params, out / f"{mode}_uninterrupted.mcap", out / "logs" / f"{mode}_uninterrupted",
                         label=f"ROS {mode}, uninterrupted")  # fmt: skip
    echo("  flying: primary crashes, standby takes over ...")
    crashed = fly_recorded(params, out / f"{mode}_controller_crash.mcap", out / "logs" / f"{mode}_controller_crash",
                           label=f"ROS {mode}, primary killed at {CRASH_AT_S} s", standby=True,
                           controller_overrides={"crash_at_s": str(CRASH_AT_S)},
                           may_crash=(topics.CONTROLLER_NODE,))  # fmt: skip
    primary_exit = next(e.returncode for e in crashed.exits if e.name == topics.CONTROLLER_NODE)
    runs = [load_run(plain.mcap, label=plain.label), load_run(crashed.mcap, label=crashed.label)]
    takeover = next((e for e in runs[1].events if e.kind == "takeover"), None)
    # Samples without a recorded command, beyond those the uninterrupted run has (its last sample is never answered).
    missing = [int(np.sum(~np.isfinite(run.result.command[:, 0]))) for run in runs]
    lost = missing[1] - missing[0]
    # Two real-time flights differ before the crash too (where their overruns fall, the first samples):
    # what the takeover did is the difference from the crash on, beside that spread.
    before = comparison.largest(comparison.differences(runs[1], runs[0], until_s=CRASH_AT_S))
    after = comparison.largest(comparison.differences(runs[1], runs[0], since_s=CRASH_AT_S))
    worst = comparison.largest([before, after])  # the two windows make the whole run
    stable = not diverged(runs[1])
    summary = {
        "mode": mode,
        "flight_condition": plant["flight_condition"],
        "maneuver": plant["maneuver"],
        "crash_at_s": CRASH_AT_S,
        "primary_exit": primary_exit,
        "takeover_s": None if takeover is None else takeover.time_s,
        "takeover_sample_s": None if takeover is None else float(takeover.details["sample_s"]),
        "commands_lost": lost,
        "stable": stable,
        "largest_difference": {"channel": worst.name, "value": worst.max_abs, "unit": worst.unit},
        "largest_difference_before_crash": {"channel": before.name, "value": before.max_abs, "unit": before.unit},
        "largest_difference_after_crash": {"channel": after.name, "value": after.max_abs, "unit": after.unit},
    }
    compare_dir = out / f"{mode}_crash_vs_uninterrupted"
    compare_dir.mkdir(parents=True, exist_ok=True)
    (compare_dir / "report.md").write_text(comparison.report(runs), encoding="utf-8")
    figures = comparison.write_figures(runs, compare_dir, f"{mode}_crash_vs_uninterrupted")
    took = "did not take over" if takeover is None else f"took over at t = {takeover.time_s:.3f} s"
    lines = [f"# afti_fcs controller-crash demo ({mode})", "", f"Scenario: `{params}`; the primary controller "
             f"kills itself (SIGKILL) at t = {CRASH_AT_S} s, exit {primary_exit}; the hot standby {took}; "
             f"{lost} sample(s) without a command.", "",
             f"Crash run vs uninterrupted run: largest difference {worst.name} {worst.max_abs:.3g} {worst.unit} "
             f"(report: `{compare_dir / 'report.md'}`); before the crash (the two flights' own spread) "
             f"{before.name} {before.max_abs:.3g} {before.unit}, from it on {after.name} {after.max_abs:.3g} "
             f"{after.unit}.", "",
             "## Figures", "", *[f"- `{p}`" for p in figures], ""]  # fmt: skip
    (out / "summary.md").write_text("\n".join(lines), encoding="utf-8")
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    echo(f"  standby {took}; {lost} sample(s) without a command; crash vs uninterrupted: largest difference "
         f"{worst.name} = {worst.max_abs:.3g} {worst.unit} (before the crash {before.max_abs:.3g} {before.unit}, "
         f"from it on {after.name} = {after.max_abs:.3g} {after.unit})")  # fmt: skip
    echo(f"summary: {out / 'summary.json'}")
    if takeover is None or not stable:
        echo(f"afti-fcs: warning: the standby {took} and the crash run was {'stable' if stable else 'NOT stable'}")
        return 1
    return 0


def detect_params_file(realtime: bool, surface_sensors: bool = False) -> Path:
    """The params file of the detection demo (on an aircraft with surface position sensors if asked)."""
    sensors = "surface_sensors_" if surface_sensors else ""
    name = f"g_command_failure_detect_{sensors}{'realtime' if realtime else 'lockstep'}.yaml"
    path = config_dir() / "params" / "demo" / name
    if not path.is_file():
        raise AftiError(f"demo params file not found: {path}")
    return path


def _detect_row(run, failure_type: str) -> dict[str, object]:
    """What one run of the detection demo did: detection, swap, transient, peak surfaces."""
    from afti_fcs.reports.comparison import peaks, reconfiguration

    rec = reconfiguration(run)
    detected = next((e for e in run.events if e.kind == "failure_detected"), None)
    named = detected.details.get("failure_type") if detected is not None else None
    worst = max(peaks(run), key=lambda p: p.position_fraction or 0.0)
    detection_s = None
    if detected is not None and "detection_time_s" in detected.details:
        detection_s = float(detected.details["detection_time_s"])
    return {
        "label": run.label,
        "failure_time_s": rec.failure_s,
        "detected": named,
        "isolated": named == failure_type,
        "detection_time_s": detection_s,
        "detection_latency_s": None if detection_s is None or rec.failure_s is None else detection_s - rec.failure_s,
        "reconfiguration_time_s": rec.reconfigured_s,
        "peak_a_np_error_g": rec.peak_error.get("normal acceleration A_np (g)"),
        "peak_q_error_deg_s": rec.peak_error.get("pitch rate q (deg/s)"),
        "peak_surface": worst.surface.label,
        "peak_surface_fraction_of_limit": worst.position_fraction,
    }


def run_detect_demo(out: Path, *, realtime: bool = False, surface_sensors: bool = False, echo=print) -> int:
    """The headline case with the detector in the loop, beside the oracle-injected run; recorded and compared.

    Flies config/params/demo/g_command_failure_detect_<mode>.yaml (with ``surface_sensors``:
    g_command_failure_detect_surface_sensors_<mode>.yaml, the detector also reading the
    surface position sensors) twice through the
    node graph with ``fdi_node``: the controller reconfiguring on the detector's
    word, then on the injector's (the oracle, 0.1 s after the failure), both in
    the same turbulence and sensor noise; lockstep also flies the batch simulator
    with the same detector and seed and compares. Writes ``summary.json`` and
    ``summary.md``; exit status 1 if the detector missed the failure or named
    another one.
    """
    from afti_fcs.recording.runs import load_run
    from afti_fcs.reports import comparison

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    params = detect_params_file(realtime, surface_sensors)
    plant, controller, injector = scenario_parameters(params)
    mode = "realtime" if realtime else "lockstep"
    flown_as = f"{mode}, surface sensors" if surface_sensors else mode
    failure_type = injector["failure_type"]
    echo(f"afti-fcs demo --detect ({flown_as}): {params.name}, "
         f"ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')}")  # fmt: skip
    flown = {}
    for who in ("detector", "injector"):
        stem = f"{mode}_{who}"
        echo(f"  flying: reconfigure on the {who} ...")
        flown[who] = fly_recorded(
            params, out / f"{stem}.mcap", out / "logs" / stem, label=f"ROS {mode}, {who}",
            controller_overrides={"reconfigure_on": who}, extra_nodes=(topics.FDI_NODE,),
        )  # fmt: skip
        echo(f"  recorded: {flown[who].mcap}")
    runs = {who: load_run(f.mcap, label=f.label) for who, f in flown.items()}
    rows = [_detect_row(runs[who], failure_type) for who in ("detector", "injector")]
    summary: dict[str, object] = {
        "mode": mode,
        "flight_condition": plant["flight_condition"],
        "maneuver": plant["maneuver"],
        "failure_type": failure_type,
        "turbulence": plant["turbulence"],
        "sensor_noise": plant["sensor_noise"],
        "surface_sensors": _is_on(plant.get("surface_sensors", False)),
        "disturbance_seed": plant["disturbance_seed"],
        "detector": rows[0],
        "oracle": rows[1],
    }
    lines = [f"# afti_fcs failure-detection demo ({flown_as})", "", f"Scenario: `{params}`", "",
             "| run | detected | latency (s) | swap (s) | peak A_np error (g) | peak surface (of its limit) |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for r in rows:
        latency = "-" if r["detection_latency_s"] is None else f"{r['detection_latency_s']:.3f}"
        swap = "-" if r["reconfiguration_time_s"] is None else f"{r['reconfiguration_time_s']:.3f}"
        lines.append(f"| {r['label']} | {r['detected'] or '-'} | {latency} | {swap} | {r['peak_a_np_error_g']:.3f} | "
                     f"{r['peak_surface']} {r['peak_surface_fraction_of_limit']:.2f} |")  # fmt: skip
    figures = comparison.write_figures(list(runs.values()), out / "detector_vs_oracle", "detector_vs_oracle")
    if not realtime:
        reference = batch_reference(params, out / "batch_reference.mcap", controller["integrator_policy"])
        batch = load_run(reference, label="batch reference, detector")
        worst = comparison.largest(comparison.differences(runs["detector"], batch))
        summary["ros_vs_batch_max_difference"] = {"name": worst.name, "value": worst.max_abs, "unit": worst.unit}
        lines += ["", f"ROS lockstep (detector) vs batch with the same detector and seed: largest difference "
                      f"{worst.name} {worst.max_abs:.3g} {worst.unit}."]  # fmt: skip
        echo(f"  ROS vs batch: largest difference {worst.name} = {worst.max_abs:.3g} {worst.unit}")
    lines += ["", "## Figures", "", *[f"- `{p}`" for p in figures], ""]
    (out / "summary.md").write_text("\n".join(lines), encoding="utf-8")
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    echo("\n".join(lines[4 : 6 + len(rows)]))
    echo(f"summary: {out / 'summary.json'}")
    if not rows[0]["isolated"]:
        echo(f"afti-fcs: warning: the detector named {rows[0]['detected'] or 'nothing'}, not {failure_type}")
        return 1
    return 0


STICK_FAILURE_TIME_S = 0.5
"""Stick demo, failed-tail run: the right tail floats 0.5 s before the stick step."""


def run_stick_demo(out: Path, *, echo=print) -> int:
    """Race's blended stick on the AFTI/F-16 at 0.9M, healthy and with the failed tail, recorded."""
    from afti_fcs.recording.runs import load_run
    from afti_fcs.reports import comparison

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    params = config_dir() / "params" / "demo" / "stick_blend_0.9M.yaml"
    echo(f"afti-fcs demo --stick: {params.name}, ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')}")
    runs = []
    for label, failure in (("healthy", -1.0), ("failed tail", STICK_FAILURE_TIME_S)):
        stem = "stick_" + label.replace(" ", "_")
        echo(f"  flying: {label} ...")
        flown = fly_recorded(
            params,
            out / f"{stem}.mcap",
            out / "logs" / stem,
            label=f"stick {label}",
            injector_overrides={"failure_time_s": str(failure)},
            command_source=topics.STICK_NODE,
        )
        echo(f"  recorded: {flown.mcap}")
        runs.append(load_run(flown.mcap, label=f"stick {label}"))
    report = comparison.report(runs)
    (out / "report.md").write_text(report, encoding="utf-8")
    figures = comparison.write_figures(runs, out, "stick_healthy_vs_failed")
    echo(f"report: {out / 'report.md'}")
    echo(f"figures: {', '.join(str(p) for p in figures)}")
    return 0
