"""controller_node: Porter's discrete PI law at 50 Hz, with gain reconfiguration.

Designs K0, K1 at start-up from the case's model and design parameters
(alpha_bar, epsilon, Sigma; M of Eq. 3-3) for the healthy and the failed
aircraft, then each sample computes u(kT) = (1/T)[K0 e + K1 z] (Eqs. A-5,
A-6, A-17, A-18), mixes it to the seven surfaces and publishes the command.
After a failure it swaps to the failed-model gains at the first sample at or
after failure time + ``detection_delay_s``, handling z by ``integrator_policy``;
the new gain set is announced (latched) before the first sample that uses it.

Real time: with ``realtime_trigger: measurement`` (default) each sample is
computed as soon as the plant's measurement arrives, as a flight computer
triggered by its A/D converter would; with ``timer`` a wall-clock timer at T
samples the latest measurement and reference, which adds up to one period of
delay (more than this high-gain law tolerates in most cases, see
:func:`afti_fcs.core.simulation.critical_delay_s`).
Lockstep: sample k is computed once the measurement, the reference and (with
an injector) the failure status for k have all arrived.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import replace

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState

from afti_fcs.core.cases import load_case
from afti_fcs.core.controller import IntegratorPolicy, ReconfigurableController
from afti_fcs.core.errors import AftiError, ConfigError, MessageError
from afti_fcs.core.failures import FailureMode, failure_mode
from afti_fcs.core.indices import ModelKind
from afti_fcs.core.porter import DesignParameters, PorterGains
from afti_fcs.core.runs import design_case
from afti_fcs.core.units import OUTPUT_NAMES, SURFACE_NAMES, outputs_from_si, outputs_to_si, states_from_si
from afti_fcs.nodes import topics
from afti_fcs.nodes.base import AftiNode, Mode
from afti_fcs.nodes.lockstep import SampleJoin, sample_index
from afti_fcs.nodes.messages import (
    MEASUREMENT_NAMES,
    TIMING_NAMES,
    diagnostic_array,
    joint_state,
    read_vector,
    stamp_ns,
    status_values,
)
from afti_fcs.nodes.parameters import declare, declare_case, declare_failure, declare_model, named
from afti_fcs.nodes.startup import run_node

N_Y = len(OUTPUT_NAMES)


class ControllerNode(AftiNode):
    """The 50 Hz Porter controller (see module docstring)."""

    def __init__(self) -> None:
        super().__init__("controller_node")
        self.flight_condition, self.maneuver = declare_case(self)
        start = declare_model(self, "initial_model", "model the run starts with: healthy or failed")
        self.period_s = declare(
            self, "sampling_time_s", 0.02, "sampling period T (s); the thesis flies 0.02", low=1e-3, high=1.0
        )
        self.period_ns = int(round(self.period_s * 1e9))
        self.failure = declare_failure(self)
        self.reconfigure = declare(self, "reconfigure", True, "swap to the failed-model gains after a failure")
        self.detection_delay_s = declare(
            self, "detection_delay_s", 0.0, "failure to gain swap (s)", low=0.0, high=60.0, read_only=False
        )
        policy = IntegratorPolicy(
            declare(
                self,
                "integrator_policy",
                "keep",
                "integrator at the swap: keep, reset or bumpless",
                choices=[p.value for p in IntegratorPolicy],
            )
        )
        self.use_injector = declare(
            self, "use_failure_injector", True, "lockstep: wait for the failure injector's status of every sample"
        )
        self.trigger = declare(
            self,
            "realtime_trigger",
            "measurement",
            "real time: compute on each measurement, or on a timer at T sampling the latest one",
            choices=["measurement", "timer"],
        )
        self.designs = {kind: self._declare_design(kind) for kind in ModelKind}
        gains = self._design(start, self.failure)
        failed_gains = self._design(ModelKind.FAILED, self.failure) if self.reconfigure else None
        self.law = ReconfigurableController(
            gains, start=start, failed_gains=failed_gains, failed_surface=self.failure.surface, policy=policy
        )
        self.policy = policy

        self.command_pub = self.create_publisher(JointState, topics.ACTUATOR_COMMAND.name, topics.ACTUATOR_COMMAND.qos)
        self.error_pub = self.create_publisher(JointState, topics.ERROR.name, topics.ERROR.qos)
        self.integrator_pub = self.create_publisher(JointState, topics.INTEGRATOR.name, topics.INTEGRATOR.qos)
        self.timing_pub = self.create_publisher(JointState, topics.TIMING.name, topics.TIMING.qos)
        self.gains_pub = self.create_publisher(DiagnosticArray, topics.GAINS.name, topics.GAINS.qos)

        self.last_measurement: tuple[int, np.ndarray] | None = None
        self.last_reference = np.zeros(N_Y)
        self.rejected = 0
        self.samples = 0
        self.overruns = 0
        self.previous_sample_wall: float | None = None
        self._received_wall = time.perf_counter()
        self.failure_seen: FailureMode | None = None
        self._announce_gains(0, "start-up")

        measurement = self.create_subscription(
            JointState, topics.MEASUREMENT.name, self._on_measurement, topics.MEASUREMENT.qos
        )
        reference = self.create_subscription(
            JointState, topics.REFERENCE.name, self._on_reference, topics.REFERENCE.qos
        )
        failure = self.create_subscription(
            DiagnosticArray, topics.FAILURE.name, self._on_failure_event, topics.FAILURE.qos
        )
        self.inputs = {topics.MEASUREMENT.name: measurement, topics.REFERENCE.name: reference}
        if self.run_start_sub is not None:
            self.inputs[topics.RUN_START.name] = self.run_start_sub
        streams = ["measurement", "reference"]
        if self.use_injector and self.mode is Mode.REALTIME:
            self.inputs[topics.FAILURE.name] = failure
        if self.use_injector and self.mode is Mode.LOCKSTEP:
            streams.append("failure_status")
            self.inputs[topics.FAILURE_STATUS.name] = self.create_subscription(
                DiagnosticArray, topics.FAILURE_STATUS.name, self._on_failure_status, topics.FAILURE_STATUS.qos
            )
        self.join = SampleJoin(streams)
        self.ready_pub = self.create_publisher(DiagnosticArray, topics.READY.name, topics.READY.qos)
        self.ready_timer = self.create_wall_timer(0.02, self._announce_ready_when_matched)
        if self.mode is Mode.REALTIME:
            if self.trigger == "timer":
                self.timer = self.create_timer(self.period_s, self._on_timer)
        self.get_logger().info(
            f"{self.flight_condition} {self.maneuver}: designed {start.value} gains "
            f"(T = {self.period_s} s, {self.mode.value}), reconfiguration "
            f"{'to ' + self.failure.name + ' gains' if self.reconfigure else 'off'}, policy {policy.value}"
        )

    # -- design -------------------------------------------------------------
    def _declare_design(self, kind: ModelKind) -> DesignParameters:
        """Design parameters of the healthy or failed model; defaults: the thesis' table."""
        case = load_case(self.flight_condition, self.maneuver, kind)
        p = case.parameters
        prefix = kind.value
        table = f"the {prefix} design (Table {case.table})"
        alpha = declare(self, f"{prefix}.alpha_bar", p.alpha_bar, f"alpha_bar of {table}", low=1e-9)
        eps = declare(self, f"{prefix}.epsilon", p.epsilon, f"epsilon of {table}", low=1e-9)
        sigma = declare(self, f"{prefix}.sigma", list(p.sigma), f"diagonal of Sigma, six values (Table {case.table})")
        if len(sigma) != N_Y:
            raise ConfigError(f"parameter '{prefix}.sigma': expected {N_Y} values, found {len(sigma)}")
        return named(self, f"{prefix}.sigma", lambda: DesignParameters(self.period_s, alpha, eps, tuple(sigma)))

    def _design(self, kind: ModelKind, failure: FailureMode) -> PorterGains:
        case = replace(load_case(self.flight_condition, self.maneuver, kind), parameters=self.designs[kind])
        design = design_case(case, failed_surface=failure.surface)
        if not design.stability.stable:
            self.get_logger().warning(
                f"{kind.value} design: closed-loop spectral radius {design.stability.spectral_radius:.4f} >= 1"
            )
        return design.gains

    def _announce_gains(self, effective_ns: int, reason: str) -> None:
        g = self.law.gains
        p = g.parameters
        values = {
            "model": self.law.active.value,
            "flight_condition": self.flight_condition,
            "maneuver": self.maneuver,
            "case_id": f"{self.flight_condition}/{self.maneuver}/{self.law.active.value}",
            "failure_type": self.failure.name,
            "K0": json.dumps(g.K0.tolist()),
            "K1": json.dumps(g.K1.tolist()),
            "M": json.dumps(g.M.tolist()),
            "alpha_bar": p.alpha_bar,
            "epsilon": p.epsilon,
            "sigma": json.dumps(list(p.sigma)),
            "sampling_time_s": p.sampling_time_s,
            "integrator_policy": self.policy.value,
            "detection_delay_s": float(self.detection_delay_s),
            "effective_stamp_ns": str(effective_ns),
            "reason": reason,
        }
        self.gains_pub.publish(diagnostic_array(effective_ns, "afti_fcs/gains", self.law.active.value, values))

    # -- inputs -------------------------------------------------------------
    def _unmatched_inputs(self) -> list[str]:
        return [name for name, sub in self.inputs.items() if sub.get_publisher_count() < 1]

    def _announce_ready_when_matched(self) -> None:
        """Once every input has a matched publisher, say so on /afti/ready (the plant waits for it).

        Fast DDS discovers participants by a burst of announcements, then one every 3 s:
        two processes that miss each other's burst match up to 3 s later. A failure event
        published before that reached the controller 0.9 s late in a real-time test.
        """
        if self._unmatched_inputs():
            return
        self.ready_timer.cancel()
        values = {"inputs": ", ".join(self.inputs)}
        self.ready_pub.publish(diagnostic_array(self.now_ns(), self.get_name(), "inputs matched", values))

    def _reject(self, exc: MessageError, stamp: int) -> None:
        self.rejected += 1
        self.get_logger().warning(f"rejected: {exc}; keeping the last valid value", throttle_duration_sec=1.0)
        self.publish_event("input_rejected", stamp, level=DiagnosticStatus.WARN, reason=str(exc))

    def _on_measurement(self, msg: JointState) -> None:
        t_ns = stamp_ns(msg.header.stamp)
        try:
            values = read_vector(msg, MEASUREMENT_NAMES, topic=topics.MEASUREMENT.name)
            y = outputs_from_si(values[:N_Y])
            x1dot = states_from_si(values[N_Y:])
        except MessageError as exc:
            self._reject(exc, t_ns)
            if self.last_measurement is None:
                return
            y, x1dot = self.last_measurement[1]
        self.last_measurement = (t_ns, (y, x1dot))
        self._received_wall = time.perf_counter()
        if self.mode is Mode.LOCKSTEP:
            self._join("measurement", t_ns, (y, x1dot))
        elif self.trigger == "measurement" and self.run_start_ns is not None:
            self._sample(t_ns, self.run_time_s(t_ns), self.last_reference, y, x1dot)

    def _on_reference(self, msg: JointState) -> None:
        t_ns = stamp_ns(msg.header.stamp)
        try:
            self.last_reference = outputs_from_si(read_vector(msg, OUTPUT_NAMES, topic=topics.REFERENCE.name))
        except MessageError as exc:
            self._reject(exc, t_ns)
        if self.mode is Mode.LOCKSTEP:
            self._join("reference", t_ns, self.last_reference)

    def _on_failure_status(self, msg: DiagnosticArray) -> None:
        self._join("failure_status", stamp_ns(msg.header.stamp), status_values(msg))

    def _on_failure_event(self, msg: DiagnosticArray) -> None:
        values = status_values(msg)
        if self.mode is Mode.LOCKSTEP and self.use_injector:
            return  # lockstep: the per-sample status carries the failure, deterministically
        if self.run_start_ns is None:
            self.get_logger().warning("failure event before the run started: ignored")
            return
        self._learn_failure(values, self.run_time_s(stamp_ns(msg.header.stamp)), self.now_ns())

    def _learn_failure(self, values: dict[str, str], failure_time_s: float, stamp: int) -> None:
        """A failure is known: schedule the swap at failure time + detection delay."""
        if self.failure_seen is not None:
            return
        try:
            mode = failure_mode(values.get("failure_type", ""))
        except AftiError as exc:
            self.get_logger().error(f"failure event not understood: {exc}")
            return
        self.failure_seen = mode
        if self.reconfigure and mode != self.failure:
            # The failed-model gains were designed for another surface: design for this one now.
            try:
                self.failure = mode
                self.law.retarget(self._design(ModelKind.FAILED, mode), mode.surface)
            except AftiError as exc:
                self.get_logger().error(f"no gains for {mode.name}: {exc}; keeping the current gains")
                self.law.failed_gains = None
        swap_s = failure_time_s + float(self.detection_delay_s)
        self.law.schedule_reconfiguration(swap_s)
        self.publish_event(
            "failure_detected",
            stamp,
            failure_type=mode.name,
            failure_time_s=failure_time_s,
            reconfiguration_time_s=swap_s,
            detection_delay_s=float(self.detection_delay_s),
        )

    def _join(self, stream: str, t_ns: int, value) -> None:
        for k, inputs in self.join.add(stream, sample_index(t_ns, self.period_ns), value):
            status = inputs.get("failure_status")
            if status and status.get("failed") == "true":
                self._learn_failure(status, float(status["failure_time_s"]), k * self.period_ns)
            y, x1dot = inputs["measurement"]
            self._sample(k * self.period_ns, k * self.period_s, inputs["reference"], y, x1dot)

    # -- the law --------------------------------------------------------------
    def _on_timer(self) -> None:
        if self.last_measurement is None or self.run_start_ns is None:
            return
        now = self.now_ns()
        m_stamp, (y, x1dot) = self.last_measurement
        self._sample(m_stamp, self.run_time_s(now), self.last_reference, y, x1dot)

    def _sample(self, stamp: int, t_s: float, v: np.ndarray, y: np.ndarray, x1dot: np.ndarray) -> None:
        """Compute and publish one sample; ``stamp`` is the measurement's (the sample it answers)."""
        wall = time.perf_counter()
        if self.law.reconfiguration_due(t_s):
            # Announce first, then compute: no sample after the announcement uses stale gains.
            self.law.reconfigure_now(t_s)
            self._announce_gains(stamp, "reconfiguration")
            self.publish_event(
                "reconfigured", stamp, model=self.law.active.value, policy=self.policy.value, run_time_s=t_s
            )
        try:
            out = self.law.sample(t_s, v, y, x1dot)
        except AftiError as exc:
            self.get_logger().error(f"sample at {t_s:.3f} s skipped: {exc}")
            return
        self.command_pub.publish(joint_state(stamp, SURFACE_NAMES, out.command))
        # Latency and compute time end at the command's publish: what the plant waits for.
        done = time.perf_counter()
        latency = (self.now_ns() - stamp) * 1e-9 if self.mode is Mode.REALTIME else done - self._received_wall
        self.error_pub.publish(joint_state(stamp, OUTPUT_NAMES, outputs_to_si(out.e)))
        self.integrator_pub.publish(joint_state(stamp, OUTPUT_NAMES, outputs_to_si(out.z)))
        period = 0.0 if self.previous_sample_wall is None else wall - self.previous_sample_wall
        self.previous_sample_wall = wall
        overrun = self.samples > 0 and period > 1.5 * self.period_s
        self.overruns += int(overrun)
        self.samples += 1
        self.timing_pub.publish(joint_state(stamp, TIMING_NAMES, [period, done - wall, latency, float(overrun)]))

    def diagnostic_status(self) -> tuple[bytes, str, dict[str, object]]:
        """Samples, overruns, rejections and the active gains."""
        level = DiagnosticStatus.WARN if self.rejected else DiagnosticStatus.OK
        values = {
            "samples": self.samples,
            "overruns": self.overruns,
            "rejected_messages": self.rejected,
            "active_gains": self.law.active.value,
        }
        if self.mode is Mode.LOCKSTEP:
            values["waiting_for"] = ",".join(self.join.waiting_for())
        values["unmatched_inputs"] = ",".join(self._unmatched_inputs())
        return level, f"{self.law.active.value} gains", values


def main(args: list[str] | None = None) -> int:
    """Console script ``controller_node``."""
    return run_node(ControllerNode, "controller_node", args)


if __name__ == "__main__":
    sys.exit(main())
