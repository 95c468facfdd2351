"""plant_node: the AFTI/F-16 and its actuators, integrated between control samples.

Holds the last actuator command (zero-order hold), applies the Table 3-1
position and rate limits (on by default), and publishes what the controller
senses plus the aircraft states and every surface's deflection and rate. On a
failure it swaps to the failed-tail model at the failure time: the surface
floats free and the state carries over. It advances with the same
:class:`~afti_fcs.core.simulation.PlantStepper` as the batch simulator.

Lockstep: the plant owns time. It publishes /clock, the measurement and a
reliable tick for sample k, waits for the controller's command for k (and the
failure injector's status for k), then advances one period. Real time: a
wall-clock timer samples the aircraft every ``realtime_sample_s`` (default T),
and between events the state is integrated exactly to the wall-clock instant
of each event: a command is applied when it arrives, so the loop sees the
real transport and compute delay (Porter's high-gain law tolerates only a few
ms of it: :func:`afti_fcs.core.simulation.critical_delay_s`).

A controller that goes silent: the plant holds the last command for
``command_timeout_s`` (run time), then applies ``timeout_action`` (``hold``:
keep holding; ``neutral``: command zero perturbation, i.e. the trim
deflections) and reports it in /diagnostics and /afti/events. In lockstep a
sample whose command has not come within ``lockstep_wait_s`` (wall) is
advanced with the held command, so the run never stalls.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Header

from afti_fcs.core.cases import load_case
from afti_fcs.core.errors import AftiError, ConfigError, MessageError
from afti_fcs.core.failures import FailureMode, failure_mode
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import N_AIRCRAFT_STATES, N_SURFACES, ModelKind, OutputVariant
from afti_fcs.core.plant import ActuatorOrder, AircraftPlant, SurfaceLimits
from afti_fcs.core.runs import default_duration_s
from afti_fcs.core.simulation import Integration, PlantStepper, failure_in_period, plant_surfaces
from afti_fcs.core.units import STATE_NAMES, SURFACE_NAMES, outputs_to_si, states_to_si
from afti_fcs.nodes import topics
from afti_fcs.nodes.base import AftiNode, Mode
from afti_fcs.nodes.lockstep import SampleJoin, sample_index
from afti_fcs.nodes.messages import (
    MEASUREMENT_NAMES,
    header,
    joint_state,
    read_vector,
    stamp_ns,
    status_values,
    to_time,
)
from afti_fcs.nodes.parameters import declare, declare_case, declare_failure, declare_model
from afti_fcs.nodes.startup import run_node

TIMEOUT_ACTIONS = ("hold", "neutral")
TICK_NODES = ("command_node", "failure_injector_node", "stick_node")
"""Nodes driven by the lockstep tick rather than the measurement."""
HELD = "held"
"""Join value standing for "no message came: use what is held"."""


class PlantNode(AftiNode):
    """The aircraft + actuator integrator (see module docstring)."""

    def __init__(self) -> None:
        super().__init__("plant_node", follows_run_start=False)
        self.flight_condition, self.maneuver = declare_case(self)
        start = declare_model(self, "initial_model", "model the run starts with: healthy or failed")
        start_failure = declare_failure(self)
        self.period_s = declare(self, "sampling_time_s", 0.02, "control period T (s)", low=1e-3, high=1.0)
        self.period_ns = int(round(self.period_s * 1e9))
        case = load_case(self.flight_condition, self.maneuver, start)
        duration = declare(
            self,
            "duration_s",
            default_duration_s(case.command),
            "run length (s); 0 runs until stopped (real time only)",
            low=0.0,
        )
        limits = declare(self, "limits", True, "apply the Table 3-1 position and rate limits per surface")
        order = ActuatorOrder(
            declare(
                self,
                "actuator_order",
                ActuatorOrder.SECOND.value,
                "actuator model: second (Eq. 2-39) or fourth (Eq. 2-38) order",
                choices=[a.value for a in ActuatorOrder],
            )
        )
        integration = declare(
            self,
            "integration",
            "auto",
            "exact (ZOH, linear only), fine (RK45) or auto",
            choices=["auto", *[i.value for i in Integration]],
        )
        self.sample_s = declare(
            self, "realtime_sample_s", self.period_s, "real time: measurement/publish period (s)", low=1e-4, high=1.0
        )
        self.command_timeout_s = declare(
            self,
            "command_timeout_s",
            0.2,
            "hold the last command this long (s) when the controller is silent",
            low=0.0,
            read_only=False,
        )
        self.timeout_action = declare(
            self,
            "timeout_action",
            "neutral",
            "after command_timeout_s: hold, or neutral (zero perturbation = trim)",
            choices=TIMEOUT_ACTIONS,
            read_only=False,
        )
        self.lockstep_wait_s = declare(
            self, "lockstep_wait_s", 5.0, "lockstep: wall time to wait for a sample's command before holding", low=0.01
        )
        self.startup_timeout_s = declare(
            self, "startup_timeout_s", 60.0, "wall time to wait for the nodes in wait_for_nodes", low=0.1
        )
        self.wait_for_nodes = declare(
            self,
            "wait_for_nodes",
            ["controller_node", "command_node", "failure_injector_node"],
            "nodes that must be up (and matched) before t = 0",
        )
        self.ack_every = declare(
            self,
            "lockstep_ack_every",
            0,
            "lockstep: every this many samples wait until all readers acknowledged (0: never). Bounds how far "
            "a slow recorder falls behind the 1000-sample history; each wait costs a Fast DDS heartbeat (~2.5 s)",
            low=0,
        )
        self.use_injector = declare(
            self, "use_failure_injector", True, "lockstep: wait for the failure injector's status of every sample"
        )

        fc = load_flight_condition(self.flight_condition)
        variant = OutputVariant.ROLL if self.maneuver == "roll" else OutputVariant.STANDARD
        self.plant = AircraftPlant(
            fc, variant=variant, actuator_order=order, limits=SurfaceLimits.from_table(fc) if limits else None
        )
        method = Integration.FINE if limits else Integration.EXACT
        if integration != "auto":
            method = Integration(integration)
        if limits and method is Integration.EXACT:
            raise ConfigError("parameter 'integration': exact ZOH cannot apply limits; use fine or auto")
        self.stepper = PlantStepper(self.plant, method)
        if start is ModelKind.FAILED:
            self.plant.set_failed(frozenset({start_failure.surface}))
        if self.mode is Mode.LOCKSTEP and duration <= 0.0:
            raise ConfigError("parameter 'duration_s' must be > 0 in lockstep mode")
        self.n_samples = int(round(duration / self.period_s)) if duration > 0 else None

        self.x = np.zeros(self.plant.n_states)
        self.command = np.zeros(N_SURFACES)
        self.last_command_s = 0.0  # run time of the last valid command (the run starts at trim)
        self.timed_out = False
        self.failure_time_s: float | None = 0.0 if start is ModelKind.FAILED else None
        self.pending_failure: tuple[FailureMode, float] | None = None
        self.rejected = 0
        self.latencies: list[float] = []
        self.started = False
        self.t_state = 0.0  # run time of self.x
        self.late_samples = 0  # real time: sampling callbacks that came more than half a period late
        self.k = 0

        self.clock_pub = self.create_publisher(Clock, "/clock", topics.CLOCK_QOS)
        self.measurement_pub = self.create_publisher(JointState, topics.MEASUREMENT.name, topics.MEASUREMENT.qos)
        self.state_pub = self.create_publisher(JointState, topics.STATE.name, topics.STATE.qos)
        self.surfaces_pub = self.create_publisher(JointState, topics.SURFACES.name, topics.SURFACES.qos)
        self.tick_pub = self.create_publisher(Header, topics.TICK.name, topics.TICK.qos)
        self.run_start_pub = self.create_publisher(Header, topics.RUN_START.name, topics.RUN_START.qos)
        self.command_sub = self.create_subscription(
            JointState, topics.ACTUATOR_COMMAND.name, self._on_command, topics.ACTUATOR_COMMAND.qos
        )
        self.create_subscription(DiagnosticArray, topics.FAILURE.name, self._on_failure_event, topics.FAILURE.qos)
        streams = ["command"]
        self.status_sub = None
        if self.mode is Mode.LOCKSTEP and self.use_injector:
            streams.append("failure_status")
            self.status_sub = self.create_subscription(
                DiagnosticArray, topics.FAILURE_STATUS.name, self._on_failure_status, topics.FAILURE_STATUS.qos
            )
        self.join = SampleJoin(streams)
        self.silent: set[str] = set()
        self.waiting_since = time.monotonic()
        self.startup_began = time.monotonic()
        self.ready_nodes: set[str] = set()
        self.create_subscription(DiagnosticArray, topics.READY.name, self._on_ready, topics.READY.qos)
        self.startup_timer = self.create_wall_timer(0.02, self._try_start)
        self.get_logger().info(
            f"{self.flight_condition} {self.maneuver} ({start.value}), {self.mode.value}, limits "
            f"{'on' if limits else 'off'}, {method.value} integration; waiting for {', '.join(self.wait_for_nodes)}"
        )

    # -- start-up -------------------------------------------------------------
    def _missing(self) -> list[str]:
        """What is not up yet among the nodes and endpoints the run needs."""
        present = set(self.get_node_names())
        missing = [n for n in self.wait_for_nodes if n not in present]
        # Every awaited node but the two tick-driven ones listens to the measurement (controller, recorder, probes).
        need_meas = sum(n not in TICK_NODES for n in self.wait_for_nodes)
        if self.measurement_pub.get_subscription_count() < need_meas:
            missing.append(f"{topics.MEASUREMENT.name} subscribers")
        if "controller_node" in self.wait_for_nodes:
            if self.command_sub.get_publisher_count() < 1:
                missing.append(f"{topics.ACTUATOR_COMMAND.name} publisher")
            if "controller_node" not in self.ready_nodes:
                missing.append(f"controller_node's inputs matched ({topics.READY.name})")
        if self.mode is Mode.LOCKSTEP:
            need_tick = sum(n in TICK_NODES for n in self.wait_for_nodes)
            if self.tick_pub.get_subscription_count() < need_tick:
                missing.append(f"{topics.TICK.name} subscribers")
            if self.status_sub is not None and self.status_sub.get_publisher_count() < 1:
                missing.append(f"{topics.FAILURE_STATUS.name} publisher")
        return missing

    def _on_ready(self, msg: DiagnosticArray) -> None:
        self.ready_nodes.update(status.name for status in msg.status)

    def _try_start(self) -> None:
        missing = self._missing()
        if missing:
            if time.monotonic() - self.startup_began > self.startup_timeout_s:
                self.get_logger().error(f"not up after {self.startup_timeout_s} s: {', '.join(missing)}")
                self.finish(1)
            return
        self.startup_timer.cancel()
        self.started = True
        self.run_start_ns = 0 if self.mode is Mode.LOCKSTEP else self.get_clock().now().nanoseconds
        self.run_start_pub.publish(header(self.run_start_ns))
        self.publish_event(
            "run_start", self.run_start_ns, flight_condition=self.flight_condition, maneuver=self.maneuver
        )
        if self.mode is Mode.LOCKSTEP:
            self.create_wall_timer(0.05, self._watchdog)
            self._run_lockstep(self._publish_sample())
        else:
            self.create_timer(self.sample_s, self._realtime_sample)

    # -- inputs -----------------------------------------------------------------
    def _on_command(self, msg: JointState) -> None:
        t_ns = stamp_ns(msg.header.stamp)
        try:
            command = read_vector(msg, SURFACE_NAMES, topic=topics.ACTUATOR_COMMAND.name)
        except MessageError as exc:
            self.rejected += 1
            self.get_logger().warning(f"rejected: {exc}; holding the last valid command", throttle_duration_sec=1.0)
            self.publish_event("input_rejected", t_ns, level=DiagnosticStatus.WARN, reason=str(exc))
            command = HELD
        if self.mode is Mode.LOCKSTEP:
            self.silent.discard("command")
            self._lockstep_input("command", sample_index(t_ns, self.period_ns), command)
            return
        if command is not HELD and self.started:
            # Real time: the new command acts from its arrival; integrate up to now with the old one.
            now = self._wall_run_time_s()
            self._advance_to(now)
            self._accept_command(command, now)
            self.latencies.append((self.get_clock().now().nanoseconds - t_ns) * 1e-9)
            del self.latencies[:-2000]

    def _accept_command(self, command: np.ndarray, t_s: float) -> None:
        self.command = command
        self.last_command_s = t_s
        if self.timed_out:
            self.timed_out = False
            self.publish_event("command_resumed", self._stamp_of(t_s), silent_until_s=t_s)

    def _on_failure_status(self, msg: DiagnosticArray) -> None:
        self.silent.discard("failure_status")
        self._lockstep_input(
            "failure_status", sample_index(stamp_ns(msg.header.stamp), self.period_ns), status_values(msg)
        )

    def _on_failure_event(self, msg: DiagnosticArray) -> None:
        if self.mode is Mode.LOCKSTEP and self.use_injector:
            return  # lockstep: the per-sample status carries the failure, deterministically
        values = status_values(msg)
        try:
            mode = failure_mode(values.get("failure_type", ""))
        except AftiError as exc:
            self.get_logger().error(f"failure event not understood: {exc}")
            return
        # Real time: the surface fails now (the event is published at the failure instant).
        if self.started:
            now = self._wall_run_time_s()
            self._advance_to(now)
            self.pending_failure = (mode, now)
        else:
            self.pending_failure = (mode, 0.0)

    # -- failure ------------------------------------------------------------------
    def _failure_applied(self, mode: FailureMode, t_s: float) -> None:
        self.failure_time_s = t_s
        self.publish_event(
            "failure_applied",
            self._stamp_of(t_s),
            level=DiagnosticStatus.ERROR,
            failure_type=mode.name,
            surface=mode.surface.label,
        )

    def _advance(self, t0: float, t1: float) -> None:
        """Advance the state over [t0, t1] with the held command, failing a surface inside it if due."""
        pending = self.pending_failure
        if pending is not None and failure_in_period(max(pending[1], t0), t0, t1, self.period_s):
            mode, t_f = pending
            t_f = max(t_f, t0)  # a late-notified failure happens now
            self.pending_failure = None
            failed = self.plant.failed | {mode.surface}
            self.x = self.stepper.advance_across_failure(self.x, self.command, t0, t1, t_f, failed)
            self._failure_applied(mode, t_f)
        else:
            self.x = self.stepper.advance(self.x, self.command, t0, t1)
        if not np.all(np.isfinite(self.x)):
            self.get_logger().error(f"the state left the finite range at t = {t1:.3f} s (unstable loop)")
            self.finish(1)

    # -- command timeout ------------------------------------------------------------
    def _check_timeout(self, t_s: float) -> None:
        silent_s = t_s - self.last_command_s
        if silent_s <= self.command_timeout_s + 1e-9 or self.timed_out:
            return
        self.timed_out = True
        if self.timeout_action == "neutral":
            self.command = np.zeros(N_SURFACES)
        self.get_logger().warning(f"no valid command for {silent_s:.3f} s (> command_timeout_s): {self.timeout_action}")
        self._publish_diagnostics()  # report the silence now, not at the next 1 Hz status
        self.publish_event(
            "command_timeout",
            self._stamp_of(t_s),
            level=DiagnosticStatus.WARN,
            action=self.timeout_action,
            last_command_s=self.last_command_s,
        )

    # -- publishing -----------------------------------------------------------------
    def _stamp_of(self, t_s: float) -> int:
        return self.run_start_ns + int(round(t_s * 1e9))

    def _run_time_s(self) -> float:
        return self.k * self.period_s if self.mode is Mode.LOCKSTEP else self.t_state

    def _wall_run_time_s(self) -> float:
        return (self.get_clock().now().nanoseconds - self.run_start_ns) * 1e-9

    def _publish_measurement(self, stamp: int) -> None:
        y, x1dot = self.plant.measure(self.x)
        values = np.concatenate([outputs_to_si(y), states_to_si(x1dot)])
        self.measurement_pub.publish(joint_state(stamp, MEASUREMENT_NAMES, values))

    def _publish_state_and_surfaces(self, stamp: int) -> None:
        y, x1dot = self.plant.measure(self.x)
        xa = self.x[:N_AIRCRAFT_STATES]
        self.state_pub.publish(joint_state(stamp, STATE_NAMES, states_to_si(xa), states_to_si(x1dot)))
        deflection, rate = plant_surfaces(self.plant, self.x, self.command)
        self.surfaces_pub.publish(joint_state(stamp, SURFACE_NAMES, deflection, rate))

    # -- lockstep -------------------------------------------------------------------
    # One loop drives the run: publish sample k, then step every sample the join has
    # released, and publish the next one. Silent peers are fed HELD at once, so a run
    # without a controller goes on in this loop instead of recursing sample by sample.
    def _publish_sample(self) -> list[tuple[int, dict]]:
        """Publish /clock, the measurement and the tick of sample k; return samples already complete."""
        if self.ack_every and self.k and self.k % self.ack_every == 0:
            for pub in (self.measurement_pub, self.state_pub, self.surfaces_pub, self.tick_pub):
                pub.wait_for_all_acked(Duration(seconds=5.0))
        stamp = self.k * self.period_ns
        self.clock_pub.publish(Clock(clock=to_time(stamp)))
        self._publish_measurement(stamp)
        self.tick_pub.publish(header(stamp))
        self.waiting_since = time.monotonic()
        ready = []
        for stream in self.silent:  # a peer already declared silent is not waited for again
            ready += self.join.add(stream, self.k, HELD)
        return ready

    def _run_lockstep(self, ready: list[tuple[int, dict]]) -> None:
        """Step the released samples and publish the next, until a sample waits for a peer."""
        while ready and self.context.ok():
            for k, inputs in ready:
                if not self._lockstep_step(k, inputs):
                    return
            ready = self._publish_sample()

    def _lockstep_input(self, stream: str, k: int, value) -> None:
        if self.started:
            self._run_lockstep(self.join.add(stream, k, value))

    def _lockstep_step(self, k: int, inputs: dict) -> bool:
        """Apply sample k's inputs and advance to k + 1; False when the run is over."""
        t = k * self.period_s
        command = inputs["command"]
        if command is not HELD:
            self._accept_command(command, t)
        else:
            self._check_timeout(t)
        status = inputs.get("failure_status")
        if status not in (None, HELD) and status.get("failed") == "true" and self.failure_time_s is None:
            if self.pending_failure is None:
                self.pending_failure = (failure_mode(status["failure_type"]), float(status["failure_time_s"]))
        self._publish_state_and_surfaces(k * self.period_ns)
        if self.n_samples is not None and k >= self.n_samples:
            self.publish_event("run_complete", k * self.period_ns, samples=k + 1)
            self.get_logger().info(f"run complete: {k + 1} samples, t = {t:.2f} s")
            self.finish(0)
            return False
        self._advance(t, (k + 1) * self.period_s)
        self.k = k + 1
        return self.context.ok()

    def _watchdog(self) -> None:
        """Lockstep: a peer that has not answered sample k within lockstep_wait_s is declared silent."""
        if time.monotonic() - self.waiting_since < self.lockstep_wait_s:
            return
        missing = self.join.waiting_for()
        if not missing:
            return
        self.get_logger().warning(f"sample {self.k}: no {', '.join(missing)} after {self.lockstep_wait_s} s")
        self.silent.update(missing)
        ready = []
        for stream in missing:
            ready += self.join.add(stream, self.k, HELD)
        self._run_lockstep(ready)

    # -- real time ------------------------------------------------------------------
    def _advance_to(self, t_s: float) -> None:
        """Real time: integrate the held command from the state's time to run time ``t_s``."""
        if t_s > self.t_state:
            self._check_timeout(t_s)
            self._advance(self.t_state, t_s)
            self.t_state = t_s

    def _realtime_sample(self) -> None:
        """Sample the aircraft at the wall-clock instant and publish."""
        now = self._wall_run_time_s()
        end = None if self.n_samples is None else self.n_samples * self.period_s
        if end is not None:
            now = min(now, end)
        if self.k and now - self.k * self.sample_s > 0.5 * self.sample_s:
            self.late_samples += 1
        self.k += 1
        self._advance_to(now)
        stamp = self._stamp_of(now)
        self.clock_pub.publish(Clock(clock=to_time(stamp)))
        self._publish_measurement(stamp)
        self._publish_state_and_surfaces(stamp)
        if end is not None and now >= end - 1e-9:
            self.publish_event("run_complete", stamp, samples=self.k, late_samples=self.late_samples)
            self.finish(0)

    def diagnostic_status(self) -> tuple[bytes, str, dict[str, object]]:
        """Run time, failure, command timeout, rejections and the command latency."""
        values: dict[str, object] = {
            "run_time_s": round(self._run_time_s(), 4),
            "failed_surfaces": ",".join(s.label for s in sorted(self.plant.failed)) or "none",
            "rejected_messages": self.rejected,
            "controller_silent": self.timed_out,
            "late_samples": self.late_samples,
        }
        if self.latencies:
            values["command_latency_median_s"] = float(np.median(self.latencies))
            values["command_latency_p99_s"] = float(np.percentile(self.latencies, 99))
        if self.mode is Mode.LOCKSTEP:
            values["waiting_for"] = ",".join(self.join.waiting_for())
        if not self.started:
            return DiagnosticStatus.WARN, f"waiting for {', '.join(self._missing())}", values
        if self.timed_out:
            return DiagnosticStatus.WARN, f"controller silent: {self.timeout_action}", values
        return DiagnosticStatus.OK, "flying", values


def main(args: list[str] | None = None) -> int:
    """Console script ``plant_node``."""
    return run_node(PlantNode, "plant_node", args)


if __name__ == "__main__":
    sys.exit(main())
