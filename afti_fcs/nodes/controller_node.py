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

A hot standby (``role: standby``, run as ``controller_standby``) flies the same
law on the same inputs, so its integrator and gains stay those of the primary,
but sends nothing while the primary's command for each sample arrives. When
one has not come ``takeover_after_s`` after the standby computed that sample,
it sends its own, announces its gains, reports a ``takeover`` event, and from
then on commands the surfaces itself (for good: a primary that comes back
would send the same commands, computed from the same inputs). A primary that
is alive hears that takeover gain set and stops commanding. Until it has
heard a command of the primary, as when it was started into a running graph
or at the run's first samples, it takes over no earlier than
``unheard_primary_grace_s`` after its own first sample.
"""

from __future__ import annotations

import os
import signal
import sys
import time
from dataclasses import replace

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState

from afti_fcs.core.cases import load_case
from afti_fcs.core.controller import IntegratorPolicy, ReconfigurableController
from afti_fcs.core.delay_design import design_for_delay, resolve_delay_design
from afti_fcs.core.errors import AftiError, ConfigError, MessageError
from afti_fcs.core.failures import FailureMode
from afti_fcs.core.indices import ModelKind
from afti_fcs.core.plausible import OUTPUT_BOUNDS
from afti_fcs.core.porter import DesignParameters, PorterGains
from afti_fcs.core.runs import design_case
from afti_fcs.core.units import (
    OUTPUT_NAMES,
    SURFACE_NAMES,
    outputs_from_si,
    outputs_to_si,
)
from afti_fcs.nodes import specs
from afti_fcs.nodes.base import AftiNode, Mode
from afti_fcs.wire import topics
from afti_fcs.wire.lockstep import SampleJoin, SpanGaps, sample_index
from afti_fcs.wire.messages import (
    MEASUREMENT_BOUNDS_SI,
    MEASUREMENT_NAMES,
    TIMING_NAMES,
    JointStateEncoder,
    VectorReader,
    measurement_from_si,
    stamp_ns,
)
from afti_fcs.wire.parameters import named
from afti_fcs.wire.records import DetectionRecord, EventKind, FailureEvent, FailureStatus, FdiStatus, GainSet, Ready
from afti_fcs.wire.stamps import FreshStamps
from afti_fcs.wire.startup import console_script

N_Y = len(OUTPUT_NAMES)
REFERENCE_BOUNDS_SI = outputs_to_si(OUTPUT_BOUNDS)


class ControllerNode(AftiNode):
    """The 50 Hz Porter controller (see module docstring)."""

    PARAMETERS = specs.CONTROLLER

    def __init__(self) -> None:
        super().__init__()
        self.maneuver = self.parameter("maneuver")
        start = ModelKind(self.parameter("initial_model"))
        self.failure = specs.failure_of(self.parameter)
        self.reconfigure = self.parameter("reconfigure")
        # A new delay applies to a failure learned after the change (a scheduled swap stays).
        self.detection_delay_s = self.parameter("detection_delay_s", on_change=self._set_detection_delay)
        policy = IntegratorPolicy(self.parameter("integrator_policy"))
        self.use_injector = self.parameter("use_failure_injector")
        # With the detector the injector's word is not heard at all: it tells only the plant.
        self.on_detector = self.parameter("reconfigure_on") == "detector"
        self.trigger = self.parameter("realtime_trigger")
        # The plant applies it at the surfaces; the controller designs for it.
        self.computation_delay_s = self.parameter("computation_delay_s")
        self.delay_method = named(
            "delay_design", lambda: resolve_delay_design(self.parameter("delay_design"), self.computation_delay_s)
        )
        self.designs = {kind: self._declare_design(kind) for kind in ModelKind}
        gains = self._design(start, self.failure)
        failed_gains = self._design(ModelKind.FAILED, self.failure) if self.reconfigure else None
        self.law = ReconfigurableController(
            gains, start=start, failed_gains=failed_gains, failure=self.failure, policy=policy
        )
        self.policy = policy
        self.standby = self.parameter("role") == "standby"
        if self.standby and self.get_name() == topics.CONTROLLER_NODE:
            raise ConfigError(
                f"role standby needs a node name of its own: -r __node:={topics.CONTROLLER_STANDBY} (and its params "
                f"block under {topics.CONTROLLER_STANDBY})"
            )
        self.active = not self.standby  # a standby commands once it took over
        takeover_default = specs.takeover_default_s(self.mode.value, self.period_s)
        self.takeover_after_s = self.parameter("takeover_after_s", default=takeover_default)
        self.crash_at_s = self.parameter("crash_at_s")
        self._held: tuple[int, object, float] | None = None  # standby: (stamp, law output, compute start)
        self.primary_stamp = -1  # standby: the latest sample the primary answered (ns)
        self.last_sent_stamp = -1  # the latest sample this node commanded (ns)
        self.unheard_primary_grace_s = self.parameter("unheard_primary_grace_s")
        self._first_held_wall: float | None = None  # standby: when it first held a sample (time.monotonic, s)
        self._grace_said = False

        self.command_pub = self.create_publisher(
            JointState, topics.ACTUATOR_COMMAND.relative, topics.ACTUATOR_COMMAND.qos
        )
        self.error_pub = self.create_publisher(JointState, topics.ERROR.relative, topics.ERROR.qos)
        self.integrator_pub = self.create_publisher(JointState, topics.INTEGRATOR.relative, topics.INTEGRATOR.qos)
        self.timing_pub = self.create_publisher(JointState, topics.TIMING.relative, topics.TIMING.qos)
        # After the command publisher: a standby takes the start-up gains as proof that it does get the commands.
        self.gains_pub = self.create_publisher(DiagnosticArray, topics.GAINS.relative, topics.GAINS.qos)
        # Per-sample messages go out as CDR bytes packed from fixed-name templates (see JointStateEncoder).
        self.command_cdr = JointStateEncoder(SURFACE_NAMES, topics.ACTUATOR_COMMAND.frame_id)
        self.output_cdr = JointStateEncoder(OUTPUT_NAMES, topics.ERROR.frame_id)  # the error's and the integrator's
        self.timing_cdr = JointStateEncoder(TIMING_NAMES, topics.TIMING.frame_id)
        # The two inputs of every sample are read from their bytes (taken raw; see VectorReader).
        self.measurement_reader = VectorReader(
            MEASUREMENT_NAMES, topic=topics.MEASUREMENT.name, frame_id=topics.MEASUREMENT.frame_id,
            bounds=MEASUREMENT_BOUNDS_SI,
        )  # fmt: skip
        self.reference_reader = VectorReader(
            OUTPUT_NAMES, topic=topics.REFERENCE.name, frame_id=topics.REFERENCE.frame_id, bounds=REFERENCE_BOUNDS_SI
        )

        self.last_measurement: tuple[int, np.ndarray] | None = None
        self._early_failure: FailureEvent | None = None  # real time: heard before the run start
        self._timer_sampled: int | None = None  # realtime_trigger timer: the measurement stamp sampled last
        self.last_reference = np.zeros(N_Y)
        self.rejected = 0
        self.samples = 0
        self.overruns = 0
        self.previous_sample_wall: float | None = None
        self._received_wall = time.perf_counter()
        self.failure_seen: FailureMode | None = None
        if self.active:
            self._announce_gains(0, "start-up")

        # Real time: the present only (a restarted controller must not answer the plant's history).
        sample_qos = topics.LIVE_SAMPLE_QOS if self.mode is Mode.REALTIME else topics.MEASUREMENT.qos
        measurement = self.subscribe(topics.MEASUREMENT, self._on_measurement, sample_qos, raw=True)
        reference = self.subscribe(topics.REFERENCE, self._on_reference, sample_qos, raw=True)
        self.inputs = {topics.MEASUREMENT.name: measurement, topics.REFERENCE.name: reference}
        if self.run_start_sub is not None:
            self.inputs[topics.RUN_START.name] = self.run_start_sub
        streams = ["measurement", "reference"]
        if self.on_detector:
            if self.mode is Mode.LOCKSTEP:
                streams.append("fdi_status")
                self.inputs[topics.FDI_STATUS.name] = self.subscribe(topics.FDI_STATUS, self._on_fdi_status)
            else:
                self.inputs[topics.DETECTION.name] = self.subscribe(topics.DETECTION, self._on_detection)
        else:
            failure = self.subscribe(topics.FAILURE, self._on_failure_event)
            if self.use_injector and self.mode is Mode.REALTIME:
                self.inputs[topics.FAILURE.name] = failure
            elif self.use_injector and self.mode is Mode.LOCKSTEP:
                streams.append("failure_status")
                self.inputs[topics.FAILURE_STATUS.name] = self.subscribe(topics.FAILURE_STATUS, self._on_failure_status)
        self.join = SampleJoin(streams)
        self.status_gaps = SpanGaps()
        # Real time: a stale, future or pre-run stamp is refused like a NaN (wire/stamps.py).
        self.fresh = {
            topic.name: FreshStamps(topic.name, self.period_ns) for topic in (topics.MEASUREMENT, topics.REFERENCE)
        }
        # Matched publishers an input needs before this node says it is ready (/afti/ready), where not 1.
        self._publishers_needed: dict[str, int] = {}
        if self.standby:
            self.primary_commands = self.subscribe(topics.ACTUATOR_COMMAND, self._on_primary_command, sample_qos)
            # Ready only once the primary's command is matched too, or a fast lockstep run can end before it
            # is, with the standby deaf to the primary (seen in CI: a takeover with no primary sample heard).
            # Its own command publisher is matched to this reader as well (a participant hears itself).
            self.inputs[topics.ACTUATOR_COMMAND.name] = self.primary_commands
            self._publishers_needed[topics.ACTUATOR_COMMAND.name] = 2
            # That match is this reader's half only: the primary's writer sends nothing to it (volatile)
            # until it has discovered the reader too, and in real time a standby deaf at t = 0 takes over at
            # the first sample (T / 2). The primary's latched start-up gain set, heard on a reader made after
            # the command reader, proves the other half: Fast DDS (simple discovery) announces a process's
            # readers in the order they are made, reliably, and the primary makes its command writer before it
            # announces its start-up gains, so it had paired that writer with the earlier reader first.
            self.primary_gains_heard = False
            self.primary_gains = self.subscribe(topics.GAINS, self._on_primary_gains)
            self.takeover_timer = self.create_wall_timer(self.takeover_after_s, self._take_over_if_silent)
            self.takeover_timer.cancel()
        else:
            # A standby that took over from this primary while it lived (an answer over takeover_after_s late)
            # commands from then on: the primary hears its takeover gain set and stops, or both command.
            self.standby_gains = self.subscribe(topics.GAINS, self._on_standby_gains)
        self.ready_pub = self.create_publisher(DiagnosticArray, topics.READY.relative, topics.READY.qos)
        self.ready_timer = self.create_wall_timer(0.02, self._announce_ready_when_matched)
        if self.mode is Mode.REALTIME:
            if self.trigger == "timer":
                self.timer = self.create_timer(self.period_s, self._on_timer)
        self.get_logger().info(
            f"{self.flight_condition} {self.maneuver}: designed {start.value} gains "
            f"(T = {self.period_s} s, {self.mode.value}, computation delay {self.computation_delay_s} s, "
            f"{self.delay_method.value if self.delay_method else 'thesis'} design), "
            "reconfiguration "
            f"{'to ' + self.failure.name + ' gains' if self.reconfigure else 'off'}, policy {policy.value}"
            + (
                f"; hot standby, takes over {self.takeover_after_s} s after a sample the primary missed"
                if self.standby
                else ""
            )
        )

    # -- design -------------------------------------------------------------
    def _declare_design(self, kind: ModelKind) -> DesignParameters:
        """Design parameters of the healthy or failed model; defaults: the thesis' table."""
        p = load_case(self.flight_condition, self.maneuver, kind).parameters
        prefix = kind.value
        alpha = self.parameter(f"{prefix}.alpha_bar", default=p.alpha_bar)
        eps = self.parameter(f"{prefix}.epsilon", default=p.epsilon)
        sigma = self.parameter(f"{prefix}.sigma", default=list(p.sigma))
        return named(f"{prefix}.sigma", lambda: DesignParameters(self.period_s, alpha, eps, tuple(sigma)))

    def _set_detection_delay(self, value: float) -> None:
        self.detection_delay_s = value

    def _design(self, kind: ModelKind, failure: FailureMode) -> PorterGains:
        case = replace(load_case(self.flight_condition, self.maneuver, kind), parameters=self.designs[kind])
        design = design_case(case, failure=failure)
        if self.delay_method is not None:
            tolerant = design_for_delay(case, self.computation_delay_s, method=self.delay_method, base=design)
            if not tolerant.meets_requirement:
                self.get_logger().warning(
                    f"{kind.value} {self.delay_method.value} design misses: {', '.join(tolerant.limited_by)}"
                )
            return tolerant.gains
        if not design.stability.stable:
            self.get_logger().warning(
                f"{kind.value} design: closed-loop spectral radius {design.stability.spectral_radius:.4f} >= 1"
            )
        return design.gains

    def gain_set(self, effective_ns: int, reason: str) -> GainSet:
        """The record of the active gains, effective from the sample stamped ``effective_ns``."""
        g = self.law.gains
        p = g.parameters
        return GainSet(
            model=self.law.active.value, flight_condition=self.flight_condition, maneuver=self.maneuver,
            failure_type=self.failure.name, K0=g.K0, K1=g.K1, M=g.M, alpha_bar=p.alpha_bar, epsilon=p.epsilon,
            sigma=tuple(p.sigma), sampling_time_s=p.sampling_time_s, integrator_policy=self.policy.value,
            detection_delay_s=float(self.detection_delay_s), effective_stamp_ns=effective_ns, reason=reason,
        )  # fmt: skip

    def _announce_gains(self, effective_ns: int, reason: str) -> None:
        self.gains_pub.publish(self.gain_set(effective_ns, reason).to_msg())

    # -- inputs -------------------------------------------------------------
    def _unmatched_inputs(self) -> list[str]:
        unmatched = [
            name
            for name, sub in self.inputs.items()
            if sub.get_publisher_count() < self._publishers_needed.get(name, 1)
        ]
        if self.standby and not self.primary_gains_heard:
            unmatched.append(topics.GAINS.name)  # the primary's writer may not send to this standby yet
        return unmatched

    def _announce_ready_when_matched(self) -> None:
        """Once every input has a matched publisher, say so on /afti/ready (the plant waits for it).

        Fast DDS discovers participants by a burst of announcements, then one every 3 s:
        two processes that miss each other's burst match up to 3 s later. A failure event
        published before that reached the controller 0.9 s late in a real-time test.
        """
        if self._unmatched_inputs():
            return
        self.ready_timer.cancel()
        heard = (topics.GAINS.name,) if self.standby else ()  # the primary's start-up set, heard
        self.ready_pub.publish(Ready(self.get_name(), (*self.inputs, *heard)).to_msg(self.now_ns()))

    def _reject(self, exc: MessageError, stamp: int | None) -> None:
        """Count and report a rejected input; ``stamp`` None: bytes that are no JointState, so no sample of theirs.

        In lockstep such bytes count against the sample awaited: each topic delivers in order, and a
        rejected sample is skipped only once a later one is whole (SampleJoin.reject).
        """
        self.rejected += 1
        self.get_logger().warning(f"rejected: {exc}; keeping the last valid value", throttle_duration_sec=1.0)
        self.publish_event(EventKind.INPUT_REJECTED, stamp, level=DiagnosticStatus.WARN, reason=str(exc))
        if self.mode is Mode.LOCKSTEP:
            k = self.join.next_index if stamp is None else sample_index(stamp, self.period_ns)
            self._sample_released(self.join.reject(k))

    def _on_measurement(self, msg: bytes | JointState) -> None:
        """A measurement, as CDR bytes (the wire) or a JointState."""
        try:
            t_ns, values = self.measurement_reader.read(msg)
            self._check_fresh(topics.MEASUREMENT.name, t_ns)
            y, x1dot = measurement_from_si(values)
        except MessageError as exc:
            # No control step on a rejected measurement (it would move the integrator on a stale one); in
            # lockstep its sample stays open, and is skipped once a later one is whole (SampleJoin.reject).
            self._reject(exc, self.measurement_reader.stamp_of(msg))
            return
        self.last_measurement = (t_ns, (y, x1dot))
        self._received_wall = time.perf_counter()
        if self.mode is Mode.LOCKSTEP:
            self._join("measurement", t_ns, (y, x1dot))
        elif self.trigger == "measurement" and self.run_start_ns is not None:
            self._sample(t_ns, self.run_time_s(t_ns), self.last_reference, y, x1dot)

    def _on_reference(self, msg: bytes | JointState) -> None:
        """A reference, as CDR bytes (the wire) or a JointState."""
        try:
            t_ns, v_si = self.reference_reader.read(msg)
            self._check_fresh(topics.REFERENCE.name, t_ns)
            self.last_reference = outputs_from_si(v_si)
        except MessageError as exc:
            # real time: the last valid reference stays; lockstep: the slot stays open
            self._reject(exc, self.reference_reader.stamp_of(msg))
            return
        if self.mode is Mode.LOCKSTEP:
            self._join("reference", t_ns, self.last_reference)

    def _check_fresh(self, topic: str, t_ns: int) -> None:
        """Real time: refuse a stamp no live sample could have (raises MessageError)."""
        if self.mode is Mode.REALTIME:
            self.fresh[topic].check(t_ns, self.now_ns(), self.run_start_ns)

    def _on_failure_status(self, msg: DiagnosticArray) -> None:
        try:
            status = FailureStatus.from_msg(msg)
        except MessageError as exc:
            # Rejected, but the sample still needs its slot filled or the join would wait for ever:
            # the injector said nothing usable for k, so nothing changes (as the plant does).
            self._reject(exc, stamp_ns(msg.header.stamp))
            status = FailureStatus(self.failure.name)  # its own sample only: the span is not known
        k = sample_index(stamp_ns(msg.header.stamp), self.period_ns)
        for j in self.status_gaps.before(k, status.samples):  # left by a rejected span: nothing changes
            self._sample_released(self.join.add("failure_status", j, FailureStatus(self.failure.name)))
        for j in status.span(k):
            self._sample_released(self.join.add("failure_status", j, status))

    def _on_fdi_status(self, msg: DiagnosticArray) -> None:
        try:
            status = FdiStatus.from_msg(msg)
        except MessageError as exc:
            self._reject(exc, stamp_ns(msg.header.stamp))
            status = FdiStatus()  # the slot is filled: nothing usable said for k, nothing changes
        self._join("fdi_status", stamp_ns(msg.header.stamp), status)

    def _on_detection(self, msg: DiagnosticArray) -> None:
        """Real time: the detector's latched word; the swap is at the next sample."""
        try:
            detection = DetectionRecord.from_msg(msg)
        except MessageError as exc:
            self.get_logger().error(f"detection not understood: {exc}")
            return
        now = self.now_ns()
        self._learn_detection(detection, now, self.run_time_s(now) if self.run_start_ns is not None else 0.0)

    def _aim_at(self, mode: FailureMode) -> None:
        """``mode`` has happened: the failed-model gains must be designed for it (now, if they were for another)."""
        self.failure_seen = mode
        if self.reconfigure and mode != self.failure:
            try:
                self.failure = mode
                self.law.retarget(self._design(ModelKind.FAILED, mode), mode)
            except AftiError as exc:
                self.get_logger().error(f"no gains for {mode.name}: {exc}; keeping the current gains")
                self.law.failed_gains = None

    def _learn_detection(self, detection: DetectionRecord, stamp: int, swap_s: float) -> None:
        """The detector named a failure: design for it, swap at ``swap_s`` (its word comes after sample k's command)."""
        if self.failure_seen is not None:
            return
        mode = detection.failure  # a partial one with the effectiveness the detector estimated
        self._aim_at(mode)
        self.law.schedule_reconfiguration(swap_s)
        self.publish_event(
            EventKind.FAILURE_DETECTED, stamp, failure_type=mode.name, detection_time_s=detection.time_s,
            reconfiguration_time_s=swap_s, source="detector", method=detection.method,
            confidence=detection.confidence,
            **({} if detection.effectiveness is None else {"effectiveness": detection.effectiveness}),
        )  # fmt: skip

    def _on_failure_event(self, msg: DiagnosticArray) -> None:
        if self.mode is Mode.LOCKSTEP and self.use_injector:
            return  # lockstep: the per-sample status carries the failure, deterministically
        try:
            event = FailureEvent.from_msg(msg)
        except MessageError as exc:
            self.get_logger().error(f"failure event not understood: {exc}")
            return
        if self.run_start_ns is None:
            # A controller (re)started mid-run gets the latched run start and failure in either order.
            self._early_failure = event
            return
        self._learn_failure(event, self.now_ns())

    def on_run_start(self) -> None:
        """Real time: a failure latched before the run start reached this node is learnt now."""
        if self._early_failure is not None:
            self._learn_failure(self._early_failure, self.now_ns())
            self._early_failure = None

    def _learn_failure(self, event: FailureEvent, stamp: int) -> None:
        """A failure is known: schedule the swap at failure time + detection delay."""
        if self.failure_seen is not None:
            return
        mode = event.failure  # a partial one at the effectiveness the injector announced
        self._aim_at(mode)
        swap_s = event.time_s + float(self.detection_delay_s)
        self.law.schedule_reconfiguration(swap_s)
        self.publish_event(
            EventKind.FAILURE_DETECTED,
            stamp,
            failure_type=mode.name,
            failure_time_s=event.time_s,
            reconfiguration_time_s=swap_s,
            detection_delay_s=float(self.detection_delay_s),
        )

    def _join(self, stream: str, t_ns: int, value) -> None:
        self._sample_released(self.join.add(stream, sample_index(t_ns, self.period_ns), value))

    def _sample_released(self, released: list) -> None:
        for k, inputs in released:
            status = inputs.get("failure_status")
            if status is not None and status.failure is not None:
                self._learn_failure(status.failure, k * self.period_ns)
            fdi = inputs.get("fdi_status")
            if fdi is not None and fdi.detection is not None:
                self._learn_detection(fdi.detection, k * self.period_ns, k * self.period_s)
            y, x1dot = inputs["measurement"]
            self._sample(k * self.period_ns, k * self.period_s, inputs["reference"], y, x1dot)

    # -- the law --------------------------------------------------------------
    def _on_timer(self) -> None:
        if self.last_measurement is None or self.run_start_ns is None:
            return
        now = self.now_ns()
        m_stamp, (y, x1dot) = self.last_measurement
        if m_stamp == self._timer_sampled:
            return  # no new measurement since the last tick: a second step on it would move the integrator
        self._timer_sampled = m_stamp
        self._sample(m_stamp, self.run_time_s(now), self.last_reference, y, x1dot)

    def _sample(self, stamp: int, t_s: float, v: np.ndarray, y: np.ndarray, x1dot: np.ndarray) -> None:
        """Compute one sample and send it (a passive standby holds it); ``stamp`` is the measurement's."""
        if self.crash_at_s >= 0.0 and t_s >= self.crash_at_s:
            self.get_logger().error(f"crash_at_s {self.crash_at_s} s reached at t = {t_s:.3f} s: SIGKILL")
            os.kill(os.getpid(), signal.SIGKILL)
        wall = time.perf_counter()
        if self.law.reconfiguration_due(t_s):
            # Announce first, then compute: no sample after the announcement uses stale gains.
            self.law.reconfigure_now(t_s)
            if self.active:
                self._announce_gains(stamp, "reconfiguration")
                self.publish_event(
                    EventKind.RECONFIGURED, stamp, model=self.law.active.value, policy=self.policy.value,
                    run_time_s=t_s,
                )  # fmt: skip
        try:
            command = self.law.command(t_s, v, y, x1dot)
        except AftiError as exc:
            self.get_logger().error(f"sample at {t_s:.3f} s skipped: {exc}")
            return
        # The command goes out first; the rest of the sample (u, e, the integrator's and the
        # predictor's update) is computed after, off the plant's critical path, and whatever the send did.
        try:
            sent = self._send_command(stamp, command) if self.active else None
        finally:
            out = self.law.complete()
        if sent is not None:
            self._send_rest(stamp, out, wall, *sent)
        elif self.standby and stamp > self.primary_stamp:  # the primary has not answered it yet: wait for it
            if self._first_held_wall is None:
                self._first_held_wall = time.monotonic()
            self._held = (stamp, out, wall)
            self.takeover_timer.reset()

    def _send_command(self, stamp: int, command: np.ndarray) -> tuple[float, float]:
        """Publish sample ``stamp``'s command; return (perf_counter at the publish, latency s).

        Latency and compute time end at the command's publish: what the plant waits for.
        """
        self.command_pub.publish(self.command_cdr.encode(stamp, command))
        done = time.perf_counter()
        self.last_sent_stamp = stamp
        latency = (self.now_ns() - stamp) * 1e-9 if self.mode is Mode.REALTIME else done - self._received_wall
        return done, latency

    def _send(self, stamp: int, out, wall: float) -> None:
        """Publish sample ``stamp``'s command, then its error, integrator and timing."""
        self._send_rest(stamp, out, wall, *self._send_command(stamp, out.command))

    def _send_rest(self, stamp: int, out, wall: float, done: float, latency: float) -> None:
        """After sample ``stamp``'s command: publish its error, integrator and timing."""
        self.error_pub.publish(self.output_cdr.encode(stamp, outputs_to_si(out.e)))
        self.integrator_pub.publish(self.output_cdr.encode(stamp, outputs_to_si(out.z)))
        period = 0.0 if self.previous_sample_wall is None else wall - self.previous_sample_wall
        self.previous_sample_wall = wall
        overrun = self.samples > 0 and period > 1.5 * self.period_s
        self.overruns += int(overrun)
        self.samples += 1
        self.timing_pub.publish(self.timing_cdr.encode(stamp, [period, done - wall, latency, float(overrun)]))

    # -- hot standby ----------------------------------------------------------
    def _on_primary_gains(self, msg: DiagnosticArray) -> None:
        """Standby: the primary's gain set came: the primary has discovered this standby's command reader too."""
        if self.active:
            return  # its own, announced at its takeover
        self.primary_gains_heard = True

    def _on_primary_command(self, msg: JointState) -> None:
        """Standby: the primary answered a sample; a held command for it (or an earlier one) is not needed."""
        if self.active:
            return
        if not self.heard_primary:
            self._say_heard_late()
        self.primary_stamp = max(self.primary_stamp, stamp_ns(msg.header.stamp))
        if self._held is not None and self._held[0] <= self.primary_stamp:
            self._held = None
            self.takeover_timer.cancel()

    def _on_standby_gains(self, msg: DiagnosticArray) -> None:
        """Primary: a gain set the standby announced at its takeover: it commands the surfaces, this node stops.

        The history is latched: a takeover stamped before this run's start is an earlier run's (real time;
        lockstep runs all start at 0 and cannot be told apart), and before the start none can be this run's.
        """
        if not self.active or self.run_start_ns is None:
            return
        try:
            takeover = next((g for g in GainSet.from_msg(msg) if g.reason == "takeover"), None)
        except MessageError as exc:
            self.get_logger().warning(f"rejected: {exc}", throttle_duration_sec=1.0)
            return
        if takeover is None or takeover.effective_stamp_ns < self.run_start_ns:
            return  # its own announcements come back here too
        self.active = False
        stamp = takeover.effective_stamp_ns
        t_s = self.run_time_s(stamp)
        last = "none" if self.last_sent_stamp < 0 else f"{self.run_time_s(self.last_sent_stamp):.3f}"
        self.get_logger().warning(
            f"the standby took over at sample t = {t_s:.3f} s (this controller's last command: {last} s): "
            "this controller no longer commands the surfaces"
        )
        self.publish_event(
            EventKind.STOOD_DOWN, stamp, level=DiagnosticStatus.WARN, sample_s=t_s, last_command_sample_s=last
        )

    @property
    def heard_primary(self) -> bool:
        """Standby: whether a command of the primary came: its silence from then on says it is gone.

        Its start-up gains are not enough: they prove the primary's command writer is paired with this
        standby's reader, but the first command on that path can still come late (cold: a standby
        started just before t = 0 took over at the 0.02 s sample, the primary's command for 0.00 s
        sent 16 ms after its stamp and not there 14 ms later).
        """
        return self.primary_stamp >= 0

    def _say_heard_late(self) -> None:
        """Standby: the primary's first command heard, after the grace held off a takeover."""
        if self._grace_said:  # said at a held sample, so _first_held_wall is set
            late_s = time.monotonic() - self._first_held_wall
            self.get_logger().info(
                f"heard the primary's first command {late_s:.3f} s after this standby's first sample"
            )

    def _within_unheard_grace(self) -> bool:
        """Standby: no command of the primary heard yet, and its first sample less than the grace ago."""
        if self.heard_primary or self._first_held_wall is None:
            return False
        return time.monotonic() - self._first_held_wall < self.unheard_primary_grace_s

    def _take_over_if_silent(self) -> None:
        """Standby: the primary did not answer the held sample in time: command the surfaces from now on."""
        self.takeover_timer.cancel()
        if self._held is not None and not self.active:
            # The primary's answer may be here unread: a standby held off the CPU past the deadline can wake
            # with this timer's event queued ahead of it (EventsExecutor), or it landed after the wait.
            self.read_waiting(self.primary_commands)
        if self._held is None or self.active:
            return
        if self._within_unheard_grace():
            # Started into a running graph, the standby gets the primary's commands only once the primary's
            # process has discovered it (Fast DDS: up to a participant announcement period, 3 s, later), and
            # the first one on a new path can be late; silence until then is no proof the primary is gone.
            if not self._grace_said:
                self._grace_said = True
                self.get_logger().warning(
                    "no command of the primary heard yet (started into a running graph?): no takeover until one "
                    f"is heard or {self.unheard_primary_grace_s} s after this standby's first sample"
                )
            self._held = None
            return
        stamp, out, wall = self._held
        self._held = None
        self.active = True
        t_s = self.run_time_s(stamp)
        last = "none" if self.primary_stamp < 0 else f"{self.run_time_s(self.primary_stamp):.3f}"
        self.get_logger().warning(
            f"primary silent for {self.takeover_after_s} s after sample t = {t_s:.3f} s (its last: {last} s): "
            "taking over"
        )
        self._announce_gains(stamp, "takeover")
        self.publish_event(
            EventKind.TAKEOVER, stamp, level=DiagnosticStatus.WARN, sample_s=t_s, primary_last_sample_s=last,
            model=self.law.active.value,
        )  # fmt: skip
        self._send(stamp, out, wall)

    def diagnostic_status(self) -> tuple[bytes, str, dict[str, object]]:
        """Samples, overruns, rejections and the active gains."""
        level = DiagnosticStatus.WARN if self.rejected else DiagnosticStatus.OK
        values = {
            "samples": self.samples,
            "overruns": self.overruns,
            "rejected_messages": self.rejected,
            # the measurements and references taken, and of them those read straight from their bytes
            "inputs_read": self.measurement_reader.reads + self.reference_reader.reads,
            "inputs_read_directly": self.measurement_reader.direct_reads + self.reference_reader.direct_reads,
            "active_gains": self.law.active.value,
            "role": "standby" if self.standby else "primary",
            "commanding": self.active,
        }
        if self.mode is Mode.LOCKSTEP:
            values["waiting_for"] = ",".join(self.join.waiting_for())
        values["unmatched_inputs"] = ",".join(self._unmatched_inputs())
        return level, f"{self.law.active.value} gains", values


main = console_script(ControllerNode, specs.SPECS.values())
"""Console script ``controller_node``."""

if __name__ == "__main__":
    sys.exit(main())
