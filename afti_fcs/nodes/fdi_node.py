"""fdi_node: finds the failed surface from what a flight computer has, and says so.

A thin wrapper of :mod:`afti_fcs.core.detection`: every sample it feeds the
detector the measurement (what the sensors gave, /afti/measurement) and the
surface command the controller computed from it (/afti/actuator_command),
publishes the detector's evidence per hypothesis (/afti/fdi/evidence) and,
once it declares a failure, the detection (/afti/fdi/detection, latched). It
is never told the failure: the injector tells only the plant. With
``surface_sensors`` (an aircraft said to have position sensors on its six
surfaces, the plant's ``surface_sensors`` too) it also feeds the detector what
they read (/afti/surface_sensors), and a sample waits for all three.

A controller with ``reconfigure_on: detector`` swaps gains on that word. In
lockstep the word for sample k (/afti/fdi/status: nothing yet, or the
detection) is computed from sample k - 1's measurement and command, so the
controller at sample k waits for it and a lockstep run is the batch run with
the detector in the loop (:func:`afti_fcs.core.simulation.simulate`: a failure
declared at sample k is flown from k + 1). In real time the controller acts on
the latched detection when it arrives; with a computation delay it reads the
commands where the plant says what acted (/afti/applied_command, the output
wrap-around): a command that came after its instant never acted, the one before
it did. Taken as sent, a frame overrun would look to the detector like a
surface that did not follow its command.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState

from afti_fcs.core.errors import MessageError
from afti_fcs.core.plausible import COMMAND_BOUNDS
from afti_fcs.core.sensors import N_SURFACE_SENSORS, SURFACE_SENSOR_NAMES
from afti_fcs.core.units import SURFACE_NAMES
from afti_fcs.nodes import specs
from afti_fcs.nodes.base import AftiNode, Mode
from afti_fcs.wire import topics
from afti_fcs.wire.lockstep import sample_index
from afti_fcs.wire.messages import (
    MEASUREMENT_BOUNDS_SI,
    MEASUREMENT_NAMES,
    JointStateEncoder,
    measurement_from_si,
    read_vector,
    stamp_ns,
)
from afti_fcs.wire.records import DetectionRecord, EventKind, FdiStatus, Ready
from afti_fcs.wire.startup import console_script

REALTIME_PENDING_SAMPLES = 50
"""Real time: samples of inputs kept while waiting for the rest of a sample (1 s at T = 0.02 s)."""

COMMANDS_MISSING_SAMPLES = 50
"""Measurements (1 s at T = 0.02 s) after which a detector that has had no command says why (a plant whose
computation delay is 0 while the detector's is not sends none on /afti/applied_command)."""

SENSORS_UNMATCHED_S = 5.0
"""Surface readings still without a publisher this long after start-up (s), the measurement's matched: say
why (Fast DDS matches endpoints within a second here, or, after a missed discovery burst, at its next
announcement 3 s later)."""

SURFACE_SENSOR_BOUNDS = COMMAND_BOUNDS[:N_SURFACE_SENSORS]
"""Beyond these a /afti/surface_sensors reading is junk (rad): without the Table 3-1 limits a surface
follows its command wherever the law sends it, so the command's bound (:mod:`afti_fcs.core.plausible`)."""


class FdiNode(AftiNode):
    """The failure detector (see module docstring)."""

    PARAMETERS = specs.FDI

    def __init__(self) -> None:
        super().__init__()
        self.maneuver = self.parameter("maneuver")
        self.method = self.parameter("method")
        self.detector = specs.fdi_detector(self._value)
        self.detection: DetectionRecord | None = None
        self.next_k = 0  # the sample the detector takes next
        self.measurements: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self.commands: dict[int, np.ndarray] = {}
        self.surface_sensors = bool(self._value("surface_sensors"))  # declared by fdi_detector
        self.surfaces: dict[int, np.ndarray] = {}  # surface sensor readings (rad), with surface_sensors
        # What a sample needs before the detector takes it.
        self.inputs: tuple[dict[int, object], ...] = (self.measurements, self.commands)
        if self.surface_sensors:
            self.inputs = (*self.inputs, self.surfaces)
        self.rejected = 0
        self.measured = 0  # measurements received
        self.commanded = 0  # commands received (or, in real time with d > 0, what acted)
        self.taken = 0  # samples fed to the detector
        self.gaps = 0  # real time: times samples were missed
        self.hypotheses: tuple[str, ...] | None = None
        self.evidence_cdr: JointStateEncoder | None = None

        self.detection_pub = self.create_publisher(DiagnosticArray, topics.DETECTION.relative, topics.DETECTION.qos)
        self.status_pub = self.create_publisher(DiagnosticArray, topics.FDI_STATUS.relative, topics.FDI_STATUS.qos)
        self.evidence_pub = self.create_publisher(JointState, topics.EVIDENCE.relative, topics.EVIDENCE.qos)
        qos = topics.LIVE_SAMPLE_QOS if self.mode is Mode.REALTIME else topics.MEASUREMENT.qos
        # Real time with d > 0 a command may come after its instant and never act: the plant says what did.
        wrapped = self.mode is Mode.REALTIME and float(self._value("computation_delay_s")) > 0.0
        self.command_topic = topics.APPLIED_COMMAND if wrapped else topics.ACTUATOR_COMMAND
        if wrapped:
            command_sub = self.subscribe(topics.APPLIED_COMMAND, self._on_command, qos)
        else:
            command_sub = self.subscribe(topics.ACTUATOR_COMMAND, self._on_command, qos)
        self.subscriptions_in = {
            topics.MEASUREMENT.name: self.subscribe(topics.MEASUREMENT, self._on_measurement, qos),
            self.command_topic.name: command_sub,
        }
        if self.surface_sensors:
            sensors_sub = self.subscribe(topics.SURFACE_SENSORS, self._on_surface_sensors, qos)
            self.subscriptions_in[topics.SURFACE_SENSORS.name] = sensors_sub
        if self.run_start_sub is not None:  # real time: t = 0, which the sample indices count from
            self.subscriptions_in[topics.RUN_START.name] = self.run_start_sub
        # Like the controller: the plant starts the run once this node says its inputs are matched, so a
        # real-time run does not fly its first samples past a detector still discovering them.
        self.ready_pub = self.create_publisher(DiagnosticArray, topics.READY.relative, topics.READY.qos)
        self._ready_since = time.monotonic()
        self.ready_timer = self.create_wall_timer(0.02, self._announce_ready_when_matched)
        sensors = ", surface sensors" if self.surface_sensors else ""
        self.get_logger().info(
            f"{self.flight_condition} {self.maneuver}: detector {self.method}{sensors} ({self.mode.value})"
        )

    def _announce_ready_when_matched(self) -> None:
        """Once every input has a matched publisher, say so on /afti/ready (the plant waits for it).

        Surface readings unmatched for :data:`SENSORS_UNMATCHED_S` are most likely a plant without its
        ``surface_sensors``: the run would never start, so say which parameter.
        """
        unmatched = [name for name, sub in self.subscriptions_in.items() if sub.get_publisher_count() < 1]
        if unmatched:
            waited_s = time.monotonic() - self._ready_since
            if topics.SURFACE_SENSORS.name in unmatched and topics.MEASUREMENT.name not in unmatched:
                if waited_s > SENSORS_UNMATCHED_S:
                    self._no_surface_readings(f"has no publisher after {SENSORS_UNMATCHED_S:.0f} s")
            return
        self.ready_timer.cancel()
        self.ready_pub.publish(Ready(self.get_name(), tuple(self.subscriptions_in)).to_msg(self.now_ns()))

    def _no_surface_readings(self, what: str) -> None:
        self.get_logger().error(
            f"{topics.SURFACE_SENSORS.name} {what}: plant_node publishes it only with surface_sensors true; "
            f"set plant_node's surface_sensors true or {self.get_name()}'s false",
            throttle_duration_sec=5.0,
        )

    def _value(self, name: str):
        """A parameter's value, declaring it first if it is not yet."""
        return self.get_parameter(name).value if self.has_parameter(name) else self.parameter(name)

    def _reject(self, exc: MessageError, stamp: int) -> None:
        self.rejected += 1
        self.get_logger().warning(f"rejected: {exc}", throttle_duration_sec=1.0)
        self.publish_event(EventKind.INPUT_REJECTED, stamp, level=DiagnosticStatus.WARN, reason=str(exc))

    def _index(self, stamp: int) -> int:
        if self.mode is Mode.LOCKSTEP:
            return sample_index(stamp, self.period_ns)
        return int(round((stamp - (self.run_start_ns or 0)) / self.period_ns))

    def _on_measurement(self, msg: JointState) -> None:
        stamp = stamp_ns(msg.header.stamp)
        try:
            values = read_vector(msg, MEASUREMENT_NAMES, topic=topics.MEASUREMENT.name, bounds=MEASUREMENT_BOUNDS_SI)
        except MessageError as exc:
            self._reject(exc, stamp)
            return
        k = self._index(stamp)
        self.measured += 1
        if (
            self.command_topic is topics.APPLIED_COMMAND
            and not self.commanded
            and self.measured > COMMANDS_MISSING_SAMPLES
        ):
            self.get_logger().error(
                f"{self.measured} measurements and no {topics.APPLIED_COMMAND.name}: plant_node says what acted "
                "only in real time with computation_delay_s > 0; set plant_node's computation_delay_s as "
                f"{self.get_name()}'s",
                throttle_duration_sec=5.0,
            )
        if k == 0 and self.mode is Mode.LOCKSTEP:
            self.status_pub.publish(FdiStatus().to_msg(0))  # sample 0: nothing to say yet
        self.measurements[k] = measurement_from_si(values)
        self._take()

    def _on_command(self, msg: JointState) -> None:
        stamp = stamp_ns(msg.header.stamp)
        try:
            command = read_vector(msg, SURFACE_NAMES, topic=self.command_topic.name, bounds=COMMAND_BOUNDS)
        except MessageError as exc:
            self._reject(exc, stamp)
            return
        self.commanded += 1
        self.commands[self._index(stamp)] = command
        self._take()

    def _on_surface_sensors(self, msg: JointState) -> None:
        stamp = stamp_ns(msg.header.stamp)
        try:
            readings = read_vector(
                msg, SURFACE_SENSOR_NAMES, topic=topics.SURFACE_SENSORS.name, bounds=SURFACE_SENSOR_BOUNDS
            )
        except MessageError as exc:
            self._reject(exc, stamp)
            return
        self.surfaces[self._index(stamp)] = readings  # rad: SI and the thesis' units alike
        self._take()

    def _take(self) -> None:
        """Feed the detector every sample whose inputs (measurement, command, surface sensors) are all in, in order."""
        if self.mode is Mode.REALTIME and all(self.inputs):
            # Real time skips what will not come (a lost message, a run joined late): the oldest complete
            # sample is next. The detector counts its own samples; a gap is one period its model misses.
            complete = sorted(set.intersection(*(set(pending) for pending in self.inputs)))
            if complete and complete[0] > self.next_k:
                if self.taken:
                    self.gaps += 1
                    self.get_logger().warning(
                        f"samples {self.next_k}..{complete[0] - 1} missed", throttle_duration_sec=1.0
                    )
                self.next_k = complete[0]
        k = self.next_k
        if (
            self.surface_sensors
            and not self.taken
            and not self.surfaces
            and k in self.commands
            and k + 1 in self.measurements
        ):
            # Sample k's measurement and command are in, the next measurement too, and not one reading ever came:
            # the plant is not sending them (in lockstep the run waits here for ever).
            self._no_surface_readings(f"has no reading for sample {k}")
        if self.mode is Mode.REALTIME:
            # Real time: inputs that never complete a sample must not pile up (a second's worth is kept).
            newest = max((j for pending in self.inputs for j in pending), default=k)
            for pending in self.inputs:
                for old in [j for j in pending if j < newest - REALTIME_PENDING_SAMPLES]:
                    del pending[old]
        while all(self.next_k in pending for pending in self.inputs):
            k = self.next_k
            y, x1dot = self.measurements.pop(k)
            self._update(k, y, x1dot, self.commands.pop(k), self.surfaces.pop(k, None))
            self.next_k = k + 1
            self.taken += 1
        for pending in self.inputs:
            for old in [j for j in pending if j < self.next_k]:
                del pending[old]

    def _stamp(self, k: int) -> int:
        base = 0 if self.mode is Mode.LOCKSTEP else (self.run_start_ns or 0)
        return base + k * self.period_ns

    def _update(
        self, k: int, y: np.ndarray, x1dot: np.ndarray, command: np.ndarray, surfaces: np.ndarray | None
    ) -> None:
        # Lockstep: the detector's k is the sample's; real time: its own count of the samples it was fed.
        step = self.detector.update(k if self.mode is Mode.LOCKSTEP else self.taken, y, x1dot, command, surfaces)
        if self.evidence_cdr is None:
            self.hypotheses = tuple(step.evidence)
            self.evidence_cdr = JointStateEncoder(self.hypotheses, topics.EVIDENCE.frame_id)
        self.evidence_pub.publish(self.evidence_cdr.encode(self._stamp(k), [step.evidence[h] for h in self.hypotheses]))
        if self.detection is None and step.detection is not None:
            d = step.detection
            self.detection = DetectionRecord(  # a partial failure with the effectiveness the detector estimated
                d.failure.name, k * self.period_s, float(d.confidence), self.method, d.failure.partial_effectiveness
            )
            self.detection_pub.publish(self.detection.to_msg(self._stamp(k)))
            self.get_logger().warning(
                f"detected {d.failure.name} at t = {k * self.period_s:.3f} s (confidence {d.confidence:.3f})"
            )
        if self.mode is Mode.LOCKSTEP:
            self.status_pub.publish(FdiStatus(self.detection).to_msg(self._stamp(k + 1)))

    def diagnostic_status(self) -> tuple[bytes, str, dict[str, object]]:
        """Samples taken, rejections and the detection."""
        values: dict[str, object] = {"samples": self.taken, "gaps": self.gaps, "rejected_messages": self.rejected}
        if self.detection is None:
            return DiagnosticStatus.OK, "no failure detected", values
        return DiagnosticStatus.ERROR, f"detected {self.detection.failure_type}", {**values, **self.detection.values()}


main = console_script(FdiNode, specs.SPECS.values())
"""Console script ``fdi_node``."""

if __name__ == "__main__":
    sys.exit(main())
