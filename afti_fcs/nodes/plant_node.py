"""plant_node: the AFTI/F-16 and its actuators, integrated between control samples.

Holds the last actuator command (zero-order hold), applies the Table 3-1
position and rate limits (on by default), and publishes what the controller
senses plus the aircraft states and every surface's deflection and rate; with
``surface_sensors``, beside each measurement, what position sensors on the six
surfaces read (/afti/surface_sensors, as the batch simulator computes them). On a
failure it swaps to the failed model at the failure time: the surface floats
free, sticks, or (partial) keeps the effectiveness the injector's record
carries, and the state carries over. It advances with the same
:class:`~afti_fcs.core.simulation.PlantStepper` as the batch simulator.

Timing is frame-synchronous with ``computation_delay_s`` = d: the command
computed from sample k acts on the surfaces at t_k + d, by its stamp (d = T:
the flight computer outputs at the next frame; d = 0: the thesis' assumption).

Lockstep: the plant owns time. It publishes the measurement of sample k,
every ``lockstep_tick_samples`` a reliable tick (whose ``frame_id`` names the
run's last sample and the tick spacing, so the nodes that publish ahead of
the tick send far enough and stop at the end) and every
``lockstep_clock_samples`` /clock, then the state and surfaces of k - 1
(off the critical path), waits for the controller's command for k (and the
failure injector's status for k), then advances one period
(:class:`~afti_fcs.wire.lockstep.LockstepScheduler`), the command passing
through the batch simulator's
:class:`~afti_fcs.core.simulation.CommandDelayLine`, so it acts d after its
sample as in the batch run. Real time: a wall-clock timer samples the
aircraft every ``realtime_sample_s`` (default T), and between events the
state is integrated exactly to the run-time instant of each event. With d = 0
a command is applied when it arrives, so the loop sees the real transport and
compute delay (Porter's high-gain law tolerates only a few ms of it:
:func:`afti_fcs.core.simulation.critical_delay_s`), and each sample is taken
at the wall-clock instant of the timer. With d > 0 the samples are the frame
boundaries j * ``realtime_sample_s`` (a flight computer's A/D converter is
clocked by its frame, not by when its software gets round to it; the timer's
lateness shows in the round trip); a command stamped s that arrives before
s + d is scheduled for s + d
(:class:`~afti_fcs.wire.command_schedule.CommandSchedule`), one that arrives
after it is an overrun: the previous command stays, the overrun is counted in
/diagnostics and reported on /afti/events (``command_overrun``). Once the
command for a frame has come, nothing but a failure can change the state at
the next frame boundary, so the plant integrates to it then, off the critical
path, and the next sample only publishes (the same arithmetic, in the same
order: the result is bit for bit that of integrating at the sample). Either way
the run starts once :class:`~afti_fcs.wire.start_gate.StartGate` finds every
awaited node and endpoint up.

A controller that goes silent: the plant holds the last command for
``command_timeout_s`` (run time), then applies ``timeout_action`` (``hold``:
keep holding; ``neutral``: command zero perturbation, i.e. the trim
deflections) and reports it in /diagnostics and /afti/events
(:class:`~afti_fcs.wire.command_timeout.CommandTimeout`). In lockstep a
sample whose command has not come within ``lockstep_wait_s`` (wall) is
advanced with the held command, so the run never stalls; that sample's
fallback (the held command, or neutral once timed out) enters the delay line
in place of the missing command and acts d after the sample, as a computed one
would.

A recorder paces a lockstep run: once it has said on /afti/recorder/progress
which sample it has taken, the plant publishes no sample more than
``lockstep_recorder_lead_samples`` past it. Lockstep waits for the loop's
nodes, not for the recorder, so a recorder held off the CPU (the plant and the
controller on SCHED_FIFO on both cores, a process stopped) used to fall
behind its 1000-sample history and lose what overflowed it, without a word.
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
from afti_fcs.core.envelope import departure
from afti_fcs.core.errors import ConfigError, MessageError, SimulationError
from afti_fcs.core.failures import FailureMode
from afti_fcs.core.flight_conditions import load_flight_condition
from afti_fcs.core.indices import N_AIRCRAFT_STATES, N_SURFACES, ModelKind, OutputVariant
from afti_fcs.core.plant import ActuatorOrder, AircraftPlant, SurfaceLimits
from afti_fcs.core.plausible import COMMAND_BOUNDS
from afti_fcs.core.runs import default_duration_s
from afti_fcs.core.sensors import SURFACE_SENSOR_NAMES
from afti_fcs.core.simulation import (
    CommandDelayLine,
    Integration,
    PlantStepper,
    failure_in_period,
    plant_surfaces,
)
from afti_fcs.core.units import STATE_NAMES, SURFACE_NAMES, outputs_to_si, states_to_si
from afti_fcs.nodes import specs
from afti_fcs.nodes.base import AftiNode, Mode
from afti_fcs.wire import topics
from afti_fcs.wire.command_schedule import ON_TIME_TOLERANCE_S, CommandSchedule, Overrun
from afti_fcs.wire.command_timeout import CommandTimeout
from afti_fcs.wire.latency import LatencyHistogram
from afti_fcs.wire.lockstep import (
    HELD,
    PACER,
    TICK_NAMES,
    Held,
    LockstepScheduler,
    SpanGaps,
    sample_index,
    tick_position,
)
from afti_fcs.wire.messages import (
    MEASUREMENT_NAMES,
    JointStateEncoder,
    VectorReader,
    header,
    stamp_ns,
    to_time,
)
from afti_fcs.wire.records import EventKind, FailureEvent, FailureStatus, Ready
from afti_fcs.wire.scheduling import WakeupLatencyHold
from afti_fcs.wire.stamps import FreshStamps
from afti_fcs.wire.start_gate import GateNames, GraphView, StartGate
from afti_fcs.wire.startup import console_script

OVERRUN_EVENT_PERIOD_S = 1.0
"""Real time: at most one command_overrun event per this much run time (each carries how many it stands
for), so a loop late at every sample cannot push run_start out of the events' latched history."""

GATE_NAMES = GateNames(
    measurement=topics.MEASUREMENT.name,
    command=topics.ACTUATOR_COMMAND.name,
    tick=topics.TICK.name,
    ready=topics.READY.name,
    failure_status=topics.FAILURE_STATUS.name,
    controller=topics.CONTROLLER_NODE,
    tick_nodes=topics.TICK_NODES,
    recorder=topics.RECORDER_NODE,
    # A standby is ready once it hears the primary: a lockstep run that started before would end with it deaf.
    announcing=(topics.FDI_NODE, topics.CONTROLLER_STANDBY),
    progress=topics.RECORDER_PROGRESS.name,
)


WAKE_WAIT_MARGIN_S = 0.001
"""Real time: the wait for a frame boundary ends this long after the lead at the latest (s)."""


def frame_sampled(now_s: float, last_frame: int, sample_s: float) -> int:
    """Real time, d > 0: the frame a sampling call for run time ``now_s`` (s) samples.

    The boundary passed last, but never one sampled already: a call that
    comes a little early takes the next frame (the caller decides whether it
    is near enough to wait for), a late one (more than a period) the latest
    boundary, skipping those it missed.
    """
    return max(last_frame + 1, int(now_s / sample_s + 1e-9))


class PlantNode(AftiNode):
    """The aircraft + actuator integrator (see module docstring)."""

    PARAMETERS = specs.PLANT

    def __init__(self) -> None:
        super().__init__(follows_run_start=False)
        self.maneuver = self.parameter("maneuver")
        start = ModelKind(self.parameter("initial_model"))
        start_failure = specs.failure_of(self.parameter)
        case = load_case(self.flight_condition, self.maneuver, start)
        duration = self.parameter("duration_s", default=default_duration_s(case.command))
        limits = self.parameter("limits")
        order = ActuatorOrder(self.parameter("actuator_order"))
        integration = self.parameter("integration")
        self.sample_s = self.parameter("realtime_sample_s", default=self.period_s)
        self.wake_lead_s = self.parameter("realtime_wake_lead_s")
        if self.mode is Mode.REALTIME and self.wake_lead_s >= 0.5 * self.sample_s:
            raise ConfigError(
                f"parameter 'realtime_wake_lead_s' ({self.wake_lead_s} s) must be below half of "
                f"realtime_sample_s ({self.sample_s} s)"
            )
        command_timeout_s = self.parameter("command_timeout_s", on_change=self._set_command_timeout)
        timeout_action = self.parameter("timeout_action", on_change=self._set_timeout_action)
        self.lockstep_wait_s = self.parameter("lockstep_wait_s")
        self.clock_samples = self.parameter("lockstep_clock_samples")
        self.tick_samples = self.parameter("lockstep_tick_samples")
        self.startup_timeout_s = self.parameter("startup_timeout_s")
        self.wait_for_nodes = self.parameter("wait_for_nodes")
        self.ack_every = self.parameter("lockstep_ack_every")
        self.recorder_lead = self.parameter("lockstep_recorder_lead_samples")
        self.recorder_wait_s = self.parameter("lockstep_recorder_wait_s")
        self.use_injector = self.parameter("use_failure_injector")
        self.computation_delay_s = self.parameter("computation_delay_s")
        self.disturbances = specs.plant_disturbances(self.parameter)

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
        # The world's disturbances, by sample index as the batch simulator has them: the gust held over
        # each period, the sensor noise on the measurement only (the state topic stays the truth).
        self.gusts = self.disturbances.gust_source(fc, period_s=self.period_s)
        self.sensors = self.disturbances.noise_source()
        if start is ModelKind.FAILED:
            self.plant.set_failed({start_failure})
        if self.mode is Mode.LOCKSTEP and duration <= 0.0:
            raise ConfigError("parameter 'duration_s' must be > 0 in lockstep mode")
        self.n_samples = int(round(duration / self.period_s)) if duration > 0 else None
        # Idle CPUs kept quick to wake for the run (one process's request serves the whole machine).
        latency_us = self.parameter("cpu_wakeup_latency_us")
        self.wakeup_hold = WakeupLatencyHold(latency_us) if latency_us >= 0 else None
        if self.wakeup_hold is not None and self.wakeup_hold.refused:
            self.get_logger().warning(f"cpu_wakeup_latency_us {latency_us} not applied: {self.wakeup_hold.refused}")

        self.x = np.zeros(self.plant.n_states)
        # The held command and the silence policy; command_timeout_s and timeout_action act through it.
        self.timeout = CommandTimeout(np.zeros(N_SURFACES), timeout_s=command_timeout_s, action=timeout_action)
        # Lockstep: every sample's command (or fallback) on its way to the surfaces, as in the batch simulator.
        self.line = CommandDelayLine(self.computation_delay_s, self.period_s, np.zeros(N_SURFACES))
        # Real time with d > 0: commands waiting for their instant s + d, and the overruns.
        self.schedule: CommandSchedule | None = None
        if self.mode is Mode.REALTIME and self.computation_delay_s > 0.0:
            self.schedule = CommandSchedule(self.computation_delay_s)
        self._unreported_overruns = 0  # real time: overruns since the last command_overrun event
        self._unreported_lateness_s = 0.0
        self._overrun_event_s: float | None = None
        self.failure_time_s: float | None = 0.0 if start is ModelKind.FAILED else None
        self.pending_failure: tuple[FailureMode, float] | None = None
        self.rejected = 0
        self.ended = False  # departed (or not integrable): nothing more is integrated or published
        # Real time: a stale, future or pre-run command stamp is refused like a NaN (wire/stamps.py).
        self.fresh_commands = FreshStamps(topics.ACTUATOR_COMMAND.name, self.period_ns)
        self.latencies: list[float] = []  # the last 2000 round trips (s): the live figure
        self.round_trips = LatencyHistogram()  # every one of the run: its percentiles
        self.started = False
        self.t_state = 0.0  # real time: run time of self.x
        self.late_samples = 0  # real time: sampling callbacks that came more than half a period late
        self._sample_due_s = 0.0  # real time: run time the last sampling callback was due at
        self.k = 0  # real time: samples taken
        self.frame = 0  # real time, d > 0: index of the last frame boundary sampled
        self.skipped_calls = 0  # real time, d > 0: sampling calls queued behind a late one, whose frame was ahead
        self._applied_next = 0  # real time, d > 0: the next sample whose applied command is to be said
        self._monotonic = time.monotonic  # the wait for a frame boundary gives up by it (a test may set it)
        # Real time, d > 0: segments (t0, t1, x at t0, command, x at t1) integrated ahead of the next sample.
        self._ahead: list[tuple[float, float, np.ndarray, np.ndarray, np.ndarray]] = []
        # Real time, d > 0: (frame time, state there, CDR bytes) of the next frame's measurement, made
        # with the segments integrated ahead, so the frame's callback publishes it before anything else.
        self._prepared: tuple[float, np.ndarray, bytes] | None = None
        self.prepared_measurements = 0  # frames whose measurement went out prepared
        self._deferred: tuple[bytes, bytes] | None = None  # lockstep: state, surfaces of the last step

        self.clock_pub = self.create_publisher(Clock, topics.CLOCK_NAME, topics.CLOCK_QOS)
        self.measurement_pub = self.create_publisher(JointState, topics.MEASUREMENT.relative, topics.MEASUREMENT.qos)
        # Per-sample messages go out as CDR bytes packed from fixed-name templates (see JointStateEncoder).
        self.measurement_cdr = JointStateEncoder(MEASUREMENT_NAMES, topics.MEASUREMENT.frame_id)
        self.state_cdr = JointStateEncoder(STATE_NAMES, topics.STATE.frame_id, velocity=True)
        self.surfaces_cdr = JointStateEncoder(SURFACE_NAMES, topics.SURFACES.frame_id, velocity=True)
        self.tick_cdr = JointStateEncoder(TICK_NAMES, topics.TICK.frame_id)
        self.state_pub = self.create_publisher(JointState, topics.STATE.relative, topics.STATE.qos)
        self.surfaces_pub = self.create_publisher(JointState, topics.SURFACES.relative, topics.SURFACES.qos)
        self.tick_pub = self.create_publisher(JointState, topics.TICK.relative, topics.TICK.qos)
        # Published in real time with d > 0 only; there in every mode, so a reader that awaits it can start.
        self.applied_pub = self.create_publisher(
            JointState, topics.APPLIED_COMMAND.relative, topics.APPLIED_COMMAND.qos
        )
        self.applied_cdr = JointStateEncoder(SURFACE_NAMES, topics.APPLIED_COMMAND.frame_id)
        # Only an aircraft said to have surface position sensors publishes them: none, no work on the loop.
        self.surface_sensors_pub = None
        if self.parameter("surface_sensors"):
            self.surface_sensors_pub = self.create_publisher(
                JointState, topics.SURFACE_SENSORS.relative, topics.SURFACE_SENSORS.qos
            )
            self.surface_sensors_cdr = JointStateEncoder(SURFACE_SENSOR_NAMES, topics.SURFACE_SENSORS.frame_id)
        self._acked_pubs = [self.measurement_pub, self.state_pub, self.surfaces_pub, self.tick_pub]
        if self.surface_sensors_pub is not None:
            self._acked_pubs.append(self.surface_sensors_pub)
        self.run_start_pub = self.create_publisher(Header, topics.RUN_START.relative, topics.RUN_START.qos)
        # Read from its bytes (taken raw; see VectorReader): the command closes the loop's round trip.
        self.command_reader = VectorReader(
            SURFACE_NAMES, topic=topics.ACTUATOR_COMMAND.name, frame_id=topics.ACTUATOR_COMMAND.frame_id,
            bounds=COMMAND_BOUNDS,
        )  # fmt: skip
        self.command_sub = self.subscribe(topics.ACTUATOR_COMMAND, self._on_command, raw=True)
        self.subscribe(topics.FAILURE, self._on_failure_event)
        streams = ["command"]
        self.status_sub = None
        self.status_gaps = SpanGaps()
        if self.mode is Mode.LOCKSTEP and self.use_injector:
            streams.append("failure_status")
            self.status_sub = self.subscribe(topics.FAILURE_STATUS, self._on_failure_status)
        # Lockstep only; at least a /clock spacing: a recorder of /clock alone knows the time only that often.
        paced = self.mode is Mode.LOCKSTEP and self.recorder_lead > 0
        self.lockstep = LockstepScheduler(
            streams,
            final_index=self.n_samples or 0,
            wait_s=self.lockstep_wait_s,
            publish=self._publish_sample,
            step=self._lockstep_step,
            on_silent=self._on_silent,
            lead=max(self.recorder_lead, self.clock_samples) if paced else 0,
            lead_wait_s=self.recorder_wait_s,
        )
        self.progress_sub = None
        if self.lockstep.lead:
            self.progress_sub = self.subscribe(topics.RECORDER_PROGRESS, self._on_recorder_progress)
        # The tick carries the run's last sample, so the nodes that publish ahead of it stop there.
        self._tick_values = tick_position(self.lockstep.final_index, self.tick_samples)
        self.ready_nodes: set[str] = set()
        self.subscribe(topics.READY, self._on_ready)  # only from the nodes that may say so: a rogue could start us
        self.gate = StartGate(
            self.wait_for_nodes,
            lockstep=self.mode is Mode.LOCKSTEP,
            awaits_failure_status=self.status_sub is not None,
            paced=self.progress_sub is not None,
            timeout_s=self.startup_timeout_s,
            names=GATE_NAMES,
        )
        self.startup_timer = self.create_wall_timer(0.02, self._try_start)
        self.get_logger().info(
            f"{self.flight_condition} {self.maneuver} ({start.value}), {self.mode.value}, limits "
            f"{'on' if limits else 'off'}, {method.value} integration, computation delay "
            f"{self.computation_delay_s} s; waiting for {', '.join(self.wait_for_nodes)}"
        )

    # -- parameters set at run time ----------------------------------------------
    def _set_command_timeout(self, value: float) -> None:
        self.timeout.timeout_s = value

    def _set_timeout_action(self, value: str) -> None:
        self.timeout.action = value

    # -- start-up -------------------------------------------------------------
    def _graph_view(self) -> GraphView:
        """What the graph shows now: the start gate's input."""
        return GraphView(
            # another aircraft's nodes (another namespace) are not this graph's
            nodes=frozenset(n for n, ns in self.get_node_names_and_namespaces() if ns == self.get_namespace()),
            ready_nodes=frozenset(self.ready_nodes),
            measurement_subscribers=self.measurement_pub.get_subscription_count(),
            command_publishers=self.command_sub.get_publisher_count(),
            tick_subscribers=self.tick_pub.get_subscription_count(),
            failure_status_publishers=0 if self.status_sub is None else self.status_sub.get_publisher_count(),
            progress_publishers=0 if self.progress_sub is None else self.progress_sub.get_publisher_count(),
        )

    def _on_ready(self, msg: DiagnosticArray) -> None:
        try:
            self.ready_nodes.update(ready.node for ready in Ready.from_msg(msg))
        except MessageError as exc:
            self.get_logger().warning(f"rejected: {exc}")

    def _try_start(self) -> None:
        decision = self.gate.check(self._graph_view())
        if decision.timed_out:
            self.get_logger().error(f"not up after {self.gate.timeout_s} s: {', '.join(decision.missing)}")
            self.finish(1)
        if not decision.go:
            return
        self.startup_timer.cancel()
        self.started = True
        if self.mode is Mode.LOCKSTEP:
            self.run_start_ns = 0
        else:
            # Run time 0 is the sampling timer's phase, so its calls fall on the frame boundaries j T
            # (with d > 0, realtime_wake_lead_s before them: _realtime_sample waits out the rest).
            timer = self.create_timer(self.sample_s, self._realtime_sample)
            next_call_ns = self.now_ns() + (timer.time_until_next_call() or 0)
            lead_s = self.wake_lead_s if self.schedule is not None else 0.0
            self.run_start_ns = next_call_ns - int(round((self.sample_s - lead_s) * 1e9))
        self.run_start_pub.publish(header(self.run_start_ns, topics.RUN_START.frame_id))
        self.publish_event(
            EventKind.RUN_START, self.run_start_ns, flight_condition=self.flight_condition, maneuver=self.maneuver
        )
        if self.mode is Mode.LOCKSTEP:
            self.create_wall_timer(0.05, self._watchdog)
            self.lockstep.start()

    # -- inputs -----------------------------------------------------------------
    def _on_command(self, msg: bytes | JointState) -> None:
        """An actuator command, as CDR bytes (the wire) or a JointState."""
        if self.ended:
            return  # departed: the run is over, and the node's context is shutting down
        try:
            t_ns, command = self.command_reader.read(msg)
            if self.mode is Mode.REALTIME and self.started:
                self.fresh_commands.check(t_ns, self.now_ns(), self.run_start_ns)
        except MessageError as exc:
            self.rejected += 1
            self.get_logger().warning(f"rejected: {exc}; holding the last valid command", throttle_duration_sec=1.0)
            stamp = self.command_reader.stamp_of(msg)
            self.publish_event(EventKind.INPUT_REJECTED, stamp, level=DiagnosticStatus.WARN, reason=str(exc))
            # A rejected command does not fill its lockstep slot: a valid one may still come; if none
            # does, the watchdog holds after lockstep_wait_s.
            return
        if self.mode is Mode.LOCKSTEP:
            self.lockstep.feed("command", sample_index(t_ns, self.period_ns), command)
            return
        if self.started:
            now = self._wall_run_time_s()
            overrun = None
            if self.schedule is None:
                # d = 0: the new command acts from its arrival; integrate up to now with the old one.
                self._advance_to(now)
                if self.ended:
                    return
                self._accept_command(command, now)
            else:
                # d > 0: it acts at its stamp + d (the state gets there at the next event), unless that has passed.
                overrun = self.schedule.offer(self.run_time_s(t_ns), command, now)
            latency = (self.now_ns() - t_ns) * 1e-9
            self.latencies.append(latency)
            del self.latencies[:-2000]
            self.round_trips.add(latency)
            if self.schedule is not None:
                if overrun is not None:
                    self._on_overrun(overrun)
                self._integrate_ahead()

    def _on_failure_status(self, msg: DiagnosticArray) -> None:
        try:
            status: FailureStatus | Held = FailureStatus.from_msg(msg)
        except MessageError as exc:
            self.rejected += 1
            self.get_logger().warning(f"rejected: {exc}", throttle_duration_sec=1.0)
            status = HELD
        k = sample_index(stamp_ns(msg.header.stamp), self.period_ns)
        span = range(k, k + 1) if status is HELD else status.span(k)  # a rejected one: its own sample
        for j in self.status_gaps.before(k, len(span)):  # after a rejected span: held, not waited for
            self.lockstep.feed("failure_status", j, HELD)
        for j in span:
            self.lockstep.feed("failure_status", j, status)

    def _on_recorder_progress(self, msg: Header) -> None:
        self.lockstep.pace(sample_index(stamp_ns(msg.stamp), self.period_ns))

    def _on_failure_event(self, msg: DiagnosticArray) -> None:
        if self.mode is Mode.LOCKSTEP and self.use_injector:
            return  # lockstep: the per-sample status carries the failure, deterministically
        try:
            mode = FailureEvent.from_msg(msg).failure  # a partial one at the effectiveness it carries
        except MessageError as exc:
            self.get_logger().error(f"failure event not understood: {exc}")
            return
        # Real time: the surface fails now (the event is published at the failure instant); the next
        # integration applies it at that instant. What was integrated ahead of it is void.
        self._ahead.clear()
        self.pending_failure = (mode, max(self._wall_run_time_s(), self.t_state) if self.started else 0.0)

    # -- failure ------------------------------------------------------------------
    def _failure_applied(self, mode: FailureMode, t_s: float) -> None:
        self.failure_time_s = t_s
        self.publish_event(
            EventKind.FAILURE_APPLIED,
            self._stamp_of(t_s),
            level=DiagnosticStatus.ERROR,
            failure_type=mode.name,
            surface=mode.surface.label,
        )

    def _advance(self, t0: float, t1: float) -> None:
        """Advance the state over [t0, t1], failing a surface inside it if due.

        Lockstep: the delay line's commands, switched where one reaches the
        surfaces, as the batch simulator steps a period. Real time: the held
        command (the caller splits the interval where a scheduled one acts).
        """
        if self.ended:
            return
        pending = self.pending_failure
        failure = None
        if pending is not None and failure_in_period(max(pending[1], t0), t0, t1, self.period_s):
            mode, t_f = pending
            t_f = max(t_f, t0)  # a late-notified failure happens now
            self.pending_failure = None
            failure = (t_f, self.plant.failures | {mode})
        try:
            if self.mode is Mode.LOCKSTEP:
                self.x = self.line.advance(self.stepper, self.x, t0, t1, failure=failure)
            elif failure is not None:
                self._ahead.clear()
                self.x = self.stepper.advance_across_failure(self.x, self.timeout.command, t0, t1, *failure)
            elif self._ahead and self._ahead_matches(t0, t1):
                self.x = self._ahead.pop(0)[4]  # integrated ahead, from this state with this command
            else:
                self._ahead.clear()
                self.x = self.stepper.advance(self.x, self.timeout.command, t0, t1)
        except SimulationError as exc:
            self._end_run(f"{exc}; run ended")
            return
        if failure is not None:
            self._failure_applied(mode, t_f)
        gone = departure(self.x[:N_AIRCRAFT_STATES], self.plant.measure(self.x)[0])
        if gone is not None:
            self.publish_event(
                EventKind.DEPARTED, self._stamp_of(t1), level=DiagnosticStatus.ERROR, quantity=gone.quantity,
                value=gone.value, limit=gone.limit, unit=gone.unit,
            )  # fmt: skip
            self._end_run(f"departed at t = {t1:.3f} s: {gone} (afti_fcs.core.envelope); run ended")

    def _end_run(self, why: str) -> None:
        """The aircraft left the model's envelope (or could not be integrated): say so, end the run, exit 1."""
        self.ended = True
        self.get_logger().error(why)
        self._publish_deferred()
        self.finish(1)

    # -- command timeout ------------------------------------------------------------
    def _accept_command(self, command: np.ndarray, t_s: float) -> None:
        if self.timeout.accept(command, t_s):
            self.publish_event(EventKind.COMMAND_RESUMED, self._stamp_of(t_s), silent_until_s=t_s)

    def _check_timeout(self, t_s: float) -> None:
        if not self.timeout.check(t_s):
            return
        action = self.timeout.action.value
        self.get_logger().warning(
            f"no valid command for {self.timeout.silent_s(t_s):.3f} s (> command_timeout_s): {action}"
        )
        self._publish_diagnostics()  # report the silence now, not at the next 1 Hz status
        self.publish_event(
            EventKind.COMMAND_TIMEOUT,
            self._stamp_of(t_s),
            level=DiagnosticStatus.WARN,
            action=action,
            last_command_s=self.timeout.last_command_s,
        )

    # -- overruns (real time, d > 0) ----------------------------------------------------
    def _on_overrun(self, overrun: Overrun) -> None:
        """A command came after its instant: the previous one stays; count it, report it (rate-limited)."""
        self.get_logger().warning(
            f"command for t = {overrun.sample_time_s:.3f} s came {overrun.lateness_s * 1e3:.2f} ms after its "
            f"instant (stamp + computation_delay_s): overrun, the previous command stays",
            throttle_duration_sec=1.0,
        )
        self._unreported_overruns += 1
        self._unreported_lateness_s = max(self._unreported_lateness_s, overrun.lateness_s)
        if self._overrun_event_s is None or overrun.arrival_s - self._overrun_event_s >= OVERRUN_EVENT_PERIOD_S:
            self._report_overruns(overrun)

    def _report_overruns(self, last: Overrun | None = None) -> None:
        """Publish one command_overrun event for the overruns not reported yet (``last``: the newest)."""
        if not self._unreported_overruns or self.schedule is None:
            return
        details: dict[str, object] = {}
        if last is not None:
            details = {"sample_time_s": last.sample_time_s, "due_s": last.due_s, "lateness_s": last.lateness_s}
        t_s = self.t_state if last is None else last.arrival_s
        self.publish_event(
            EventKind.COMMAND_OVERRUN,
            self._stamp_of(t_s),
            level=DiagnosticStatus.WARN,
            **details,
            overruns=self._unreported_overruns,
            max_lateness_s=self._unreported_lateness_s,
            total_overruns=self.schedule.overruns,
            computation_delay_s=self.computation_delay_s,
        )
        self._overrun_event_s = t_s
        self._unreported_overruns = 0
        self._unreported_lateness_s = 0.0

    # -- publishing -----------------------------------------------------------------
    def _stamp_of(self, t_s: float) -> int:
        return self.run_start_ns + int(round(t_s * 1e9))

    def _run_time_s(self) -> float:
        return self.lockstep.k * self.period_s if self.mode is Mode.LOCKSTEP else self.t_state

    def _wall_run_time_s(self) -> float:
        return (self.now_ns() - self.run_start_ns) * 1e-9

    def _publish_measurement(self, stamp: int, k: int) -> None:
        """The measurement of sample k (its gust set), through the sensors' noise if any; then the surface sensors'."""
        self.measurement_pub.publish(self._measurement_bytes(stamp, k, self.x))
        if self.surface_sensors_pub is not None:
            self._publish_surface_sensors(stamp, k)

    def _publish_surface_sensors(self, stamp: int, k: int) -> None:
        """What the surface position sensors read at sample k in the current state (rad), as the batch simulator.

        :meth:`~afti_fcs.core.plant.AircraftPlant.sensed_surfaces`, through the noise
        source's own surface stream if any; stamped as the measurement of sample k.
        """
        sensed = self.plant.sensed_surfaces(self.x)
        if self.sensors is not None:
            sensed = self.sensors.corrupt_surfaces(k, sensed)
        self.surface_sensors_pub.publish(self.surface_sensors_cdr.encode(stamp, sensed))

    def _measurement_bytes(self, stamp: int, k: int, x: np.ndarray) -> bytes:
        """The CDR measurement of sample k in state ``x``, with the plant's gust as it is now."""
        y, x1dot = self.plant.measure(x)
        if self.sensors is not None:
            y, x1dot = self.sensors.corrupt(k, y, x1dot)
        return self.measurement_cdr.encode(stamp, np.concatenate([outputs_to_si(y), states_to_si(x1dot)]))

    def _state_and_surfaces(self, stamp: int, t_s: float) -> tuple[bytes, bytes]:
        """The state and the surfaces at run time ``t_s``, with the command acting on them then (CDR bytes)."""
        y, x1dot = self.plant.measure(self.x)
        xa = self.x[:N_AIRCRAFT_STATES]
        state = self.state_cdr.encode(stamp, states_to_si(xa), states_to_si(x1dot))
        acting = self.line.acting_at(t_s) if self.mode is Mode.LOCKSTEP else self.timeout.command
        deflection, rate = plant_surfaces(self.plant, self.x, acting)
        return state, self.surfaces_cdr.encode(stamp, deflection, rate)

    def _publish_state_and_surfaces(self, stamp: int, t_s: float) -> None:
        state, surfaces = self._state_and_surfaces(stamp, t_s)
        self.state_pub.publish(state)
        self.surfaces_pub.publish(surfaces)

    def _publish_deferred(self) -> None:
        """Lockstep: publish the state and surfaces of the sample stepped last (off the critical path)."""
        if self._deferred is not None:
            state, surfaces = self._deferred
            self._deferred = None
            self.state_pub.publish(state)
            self.surfaces_pub.publish(surfaces)

    # -- lockstep (the scheduler calls these) ------------------------------------
    def _publish_sample(self, k: int) -> None:
        """Publish sample k's measurement, tick and /clock, then k - 1's state and surfaces.

        The measurement goes first: the controller answers it, and nothing else
        is on the loop's critical path (the reference and the failure status
        travel ahead of the tick; the state, surfaces and /clock only inform).
        The tick goes every ``lockstep_tick_samples`` samples, /clock every
        ``lockstep_clock_samples``, both at the last.
        """
        if self.ack_every and k and k % self.ack_every == 0:
            self._publish_deferred()
            for pub in self._acked_pubs:
                pub.wait_for_all_acked(Duration(seconds=5.0))
        stamp = k * self.period_ns
        self.plant.gust = self.gusts.at(k)  # held over [t_k, t_k+1): sensed at k, integrated through
        self._publish_measurement(stamp, k)
        last = k >= self.lockstep.final_index
        if k % self.tick_samples == 0 or last:
            self.tick_pub.publish(self.tick_cdr.encode(stamp, self._tick_values))
        if k % self.clock_samples == 0 or last:
            self.clock_pub.publish(Clock(clock=to_time(stamp)))
        self._publish_deferred()

    def _lockstep_step(self, k: int, inputs: dict, last: bool) -> bool:
        """Apply sample k's inputs and, unless it is the last, advance to k + 1; False stops the run."""
        t = k * self.period_s
        command = inputs["command"]
        if command is not HELD:
            self._accept_command(command, t)
        else:
            self._check_timeout(t)
        # What sample k sends to the surfaces, d later: the command, or the silence policy's fallback.
        self.line.push(t, self.timeout.command)
        status = inputs.get("failure_status")
        if isinstance(status, FailureStatus) and status.failure is not None and self.failure_time_s is None:
            if self.pending_failure is None:
                self.pending_failure = (status.failure.failure, status.failure.time_s)
        # Sent after the next measurement (_publish_sample): the controller need not wait for them.
        self._deferred = self._state_and_surfaces(k * self.period_ns, t)
        if last:
            self._publish_deferred()
            self.publish_event(EventKind.RUN_COMPLETE, k * self.period_ns, samples=k + 1)
            self.get_logger().info(f"run complete: {k + 1} samples, t = {t:.2f} s")
            self.finish(0)
            return False
        self._advance(t, (k + 1) * self.period_s)
        return self.context.ok()

    def _watchdog(self) -> None:
        if self.lockstep.paused and self.progress_sub is not None and self.progress_sub.get_publisher_count() == 0:
            self.lockstep.pacer_gone()  # the recorder exited (a full disk, a crash): nothing to wait for
        self.lockstep.watchdog()

    def _on_silent(self, k: int, streams: list[str]) -> None:
        if streams == [PACER]:
            self.get_logger().warning(
                f"sample {k}: the recorder has said it took sample {self.lockstep.paced_to} and nothing more "
                f"(gone, or silent for {self.recorder_wait_s} s): the run goes on without waiting for it (what "
                "overflows its history is lost)"
            )
            return
        self.get_logger().warning(f"sample {k}: no {', '.join(streams)} after {self.lockstep_wait_s} s")

    # -- real time ------------------------------------------------------------------
    def _advance_to(self, t_s: float) -> None:
        """Real time: integrate from the state's time to run time ``t_s``, switching where a scheduled command acts."""
        if self.schedule is not None:
            for due_s, command in self.schedule.due_by(t_s):
                self._integrate_to(due_s)
                if self.ended:
                    return  # departed on the way: nothing more is accepted or published
                self._accept_command(command, max(due_s, self.t_state))
        self._integrate_to(t_s)

    def _integrate_to(self, t_s: float) -> None:
        """Real time: integrate the held command from the state's time to run time ``t_s``."""
        if t_s > self.t_state:
            self._check_timeout(t_s)
            self._advance(self.t_state, t_s)
            self.t_state = t_s

    def _integrate_ahead(self) -> None:
        """Real time, d > 0: integrate now to the next frame boundary, as the next sample would.

        The segments are those :meth:`_advance_to` will take (up to each
        command that acts before the boundary, then to it), computed with the
        same calls from the same state; :meth:`_advance` uses them if nothing
        changed in between (a failure or a new state voids them). Skipped
        where the next sample would report a timeout or apply a failure.
        """
        self._ahead.clear()
        self._prepared = None
        t_next = (self.frame + 1) * self.sample_s
        if self.n_samples is not None:
            t_next = min(t_next, self.n_samples * self.period_s)
        if self.pending_failure is not None or not self.started:
            return
        t, x, held = self.t_state, self.x, self.timeout.command
        due = [(d, c) for d, c in self.schedule.pending() if d <= t_next + ON_TIME_TOLERANCE_S]
        for t1, command in [*due, (t_next, None)]:
            if t1 > t:
                if self.timeout.would_time_out(t1):
                    self._ahead.clear()
                    return
                x1 = self.stepper.advance(x, held, t, t1)
                self._ahead.append((t, t1, x, held, x1))
                t, x = t1, x1
            if command is not None:
                held = np.asarray(command, dtype=float)
        # the chain ends at t_next, or at a command due within ON_TIME_TOLERANCE_S of it: the frame's state
        if self._ahead and self._ahead[-1][1] >= t_next:
            k = self._period_index(t_next)
            gust, self.plant.gust = self.plant.gust, self.gusts.at(k)  # the gust sensed at t_next
            try:
                self._prepared = (t_next, x, self._measurement_bytes(self._stamp_of(t_next), k, x))
            finally:
                self.plant.gust = gust  # still the one acting until t_next

    def _take_prepared(self, t_s: float) -> tuple[bytes, np.ndarray] | None:
        """(CDR bytes, state) of the measurement prepared for frame ``t_s``, if its segments are still to be taken."""
        prepared, self._prepared = self._prepared, None
        if prepared is None or prepared[0] != t_s or self.pending_failure is not None:
            return None
        if not self._ahead or self._ahead[-1][4] is not prepared[1]:
            return None
        return prepared[2], prepared[1]

    def _ahead_matches(self, t0: float, t1: float) -> bool:
        """The next segment integrated ahead is [t0, t1] from the current state with the held command."""
        s0, s1, x0, held, _ = self._ahead[0]
        return (s0, s1) == (t0, t1) and x0 is self.x and np.array_equal(held, self.timeout.command)

    def _period_index(self, t_s: float) -> int:
        """The period run time ``t_s`` falls in (its start counts as in it)."""
        return int(np.floor(t_s / self.period_s + 1e-9))

    def _wait_for_frame(self, frame: int) -> float:
        """Real time, d > 0: wait (busy) for the boundary of ``frame``, this early timer call's; the run time then.

        The timer wakes ``realtime_wake_lead_s`` early because its wake-up is
        late by a variable 0.1-0.5 ms here; waiting out the rest on the clock
        puts the measurement out at the boundary, as a flight computer's frame
        clock would. Nothing else is due then: the frame's command came long
        before and the next one answers this measurement. The wait ends after
        the lead and :data:`WAKE_WAIT_MARGIN_S` by the monotonic clock at the
        latest, so a system clock that was stepped back cannot hold it.
        """
        boundary_ns = self.run_start_ns + round(frame * self.sample_s * 1e9)
        give_up = self._monotonic() + self.wake_lead_s + WAKE_WAIT_MARGIN_S
        while self.now_ns() < boundary_ns and self._monotonic() < give_up:
            pass
        return self._wall_run_time_s()

    def _realtime_sample(self) -> None:
        """Sample the aircraft and publish: the measurement first, the controller waits for it."""
        if self.ended:
            return  # departed: the run is over, and the node's context is shutting down
        now = self._wall_run_time_s()
        if self.schedule is None:
            t = now  # d = 0: the wall instant
        else:
            frame = frame_sampled(now + self.wake_lead_s, self.frame, self.sample_s)
            ahead_s = frame * self.sample_s - now
            if ahead_s > self.wake_lead_s + WAKE_WAIT_MARGIN_S:
                # Queued behind a call held more than a period (the boundary it sampled late was this
                # call's): its frame is still a period away. The timer's next call takes it.
                self.skipped_calls += 1
                return
            if self.wake_lead_s > 0.0 and ahead_s > 0.0:
                now = self._wait_for_frame(frame)
            self.frame = frame
            t = frame * self.sample_s
        end = None if self.n_samples is None else self.n_samples * self.period_s
        if end is not None:
            t = min(t, end)
        # the timer is due on the grid j T (its first call at T); one that comes half a period after its
        # instant is late, and the next is due on the grid after the instant it came at
        due = self._sample_due_s + self.sample_s
        if now - due > 0.5 * self.sample_s:
            self.late_samples += 1
        self._sample_due_s = due + np.floor((now - due) / self.sample_s) * self.sample_s if now > due else due
        self.k += 1
        prepared = self._take_prepared(t)
        if prepared is not None:
            # first: the controller waits for it, and what follows reaches the same state (checked below)
            self.measurement_pub.publish(prepared[0])
        self._advance_to(t)
        if self.ended:
            return  # departed on the way to t: nothing more is published
        stamp = self._stamp_of(t)
        k = self._period_index(t)
        self.plant.gust = self.gusts.at(k)
        if prepared is None:
            self._publish_measurement(stamp, k)
        else:
            if self.x is prepared[1]:
                self.prepared_measurements += 1
            else:  # not expected: the segments are only prepared from where the state will be
                self.get_logger().error(f"frame {t:.3f} s: the measurement prepared ahead was not the state reached")
            if self.surface_sensors_pub is not None:  # off the controller's path: from the state reached
                self._publish_surface_sensors(stamp, k)
        self.clock_pub.publish(Clock(clock=to_time(stamp)))
        self._publish_state_and_surfaces(stamp, t)
        if self.schedule is not None:
            self._publish_applied(t)
        if end is not None and t >= end - 1e-9:
            self._report_overruns()
            overruns = 0 if self.schedule is None else self.schedule.overruns
            self.publish_event(
                EventKind.RUN_COMPLETE, stamp, samples=self.k, late_samples=self.late_samples, command_overruns=overruns
            )
            self.finish(0)

    def _publish_applied(self, t_s: float) -> None:
        """Real time, d > 0: the output wrap-around of the newest sample j whose instant t_j + d has passed.

        What acts from then: sample j's command if it came in time, else the one held, or the timeout's
        fallback (the state is at ``t_s`` and the next command acts after it). The detector reads it.
        A sample skipped by a late frame is not said (its command is not known any more): a gap.
        """
        j = int(np.floor((t_s - self.computation_delay_s) / self.period_s + 1e-9))
        if j >= self._applied_next:
            self._applied_next = j + 1
            self.applied_pub.publish(self.applied_cdr.encode(self._stamp_of(j * self.period_s), self.timeout.command))

    def diagnostic_status(self) -> tuple[bytes, str, dict[str, object]]:
        """Run time, failure, command timeout, rejections, overruns and the command latency."""
        values: dict[str, object] = {
            "run_time_s": round(self._run_time_s(), 4),
            "failed_surfaces": ",".join(s.label for s in sorted(self.plant.failed)) or "none",
            "rejected_messages": self.rejected,
            # the commands taken, and of them those read straight from their bytes (VectorReader)
            "commands_read": self.command_reader.reads,
            "commands_read_directly": self.command_reader.direct_reads,
            "controller_silent": self.timeout.timed_out,
            "late_samples": self.late_samples,
            "skipped_sampling_calls": self.skipped_calls,
            "computation_delay_s": self.computation_delay_s,
            "command_overruns": 0 if self.schedule is None else self.schedule.overruns,
        }
        if self.schedule is not None and self.schedule.overruns:
            values["command_overrun_max_s"] = self.schedule.max_lateness_s
        if self.latencies:
            # The last 2000 commands (40 s), then the whole run's (to 10 us, LatencyHistogram).
            values["command_latency_median_s"] = float(np.median(self.latencies))
            values["command_latency_p99_s"] = float(np.percentile(self.latencies, 99))
            values["command_latency_run_count"] = self.round_trips.count
            values["command_latency_run_median_s"] = self.round_trips.percentile(50.0)
            values["command_latency_run_p99_s"] = self.round_trips.percentile(99.0)
            values["command_latency_run_max_s"] = self.round_trips.max_s
        if self.mode is Mode.LOCKSTEP:
            values["waiting_for"] = ",".join(self.lockstep.waiting_for())
            values["recorder_pauses"] = self.lockstep.pauses  # times the run waited for the recorder
        if not self.started:
            return DiagnosticStatus.WARN, f"waiting for {', '.join(self.gate.missing(self._graph_view()))}", values
        if self.timeout.timed_out:
            return DiagnosticStatus.WARN, f"controller silent: {self.timeout.action.value}", values
        return DiagnosticStatus.OK, "flying", values


main = console_script(PlantNode, specs.SPECS.values())
"""Console script ``plant_node``."""

if __name__ == "__main__":
    sys.exit(main())
