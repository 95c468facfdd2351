"""The parameters of every node, declared once (see :mod:`afti_fcs.wire.parameters`).

The shared keys (``use_sim_time``, ``mode``, ``executor``, ``sampling_time_s``)
and the case keys are defined once here and listed by each node that has them.
Each node declares its parameters from its spec; the params files in
config/params and the README's parameter tables are generated from the same
specs (``afti-fcs params``), and tests check both are current.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import Enum
from typing import Any

from afti_fcs.core.cases import check_maneuver
from afti_fcs.core.controller import IntegratorPolicy
from afti_fcs.core.delay_design import DELAY_DESIGNS
from afti_fcs.core.disturbances import Disturbances
from afti_fcs.core.errors import ConfigError
from afti_fcs.core.failures import (
    FAILURE_MODES,
    PARTIAL_EFFECTIVENESS,
    THESIS_FAILURE,
    FailureMode,
    failure_at,
    failure_mode,
)
from afti_fcs.core.flight_conditions import check_name
from afti_fcs.core.indices import FLIGHT_CONDITIONS, MANEUVERS, ModelKind, OutputVariant
from afti_fcs.core.maneuvers import PulseConvention
from afti_fcs.core.plant import ActuatorOrder
from afti_fcs.core.race.blended import K10_RANGE_PER_S
from afti_fcs.core.sensors import load_sensor_noise
from afti_fcs.core.simulation import Integration
from afti_fcs.core.turbulence import Severity
from afti_fcs.wire import topics
from afti_fcs.wire.command_timeout import TIMEOUT_ACTIONS
from afti_fcs.wire.parameters import REQUIRED, Derived, NodeParameters, ParameterSpec, choices_of
from afti_fcs.wire.parameters import ParameterType as P
from afti_fcs.wire.startup import EXECUTORS


class Mode(str, Enum):
    """How time runs in the graph (the ``mode`` parameter)."""

    LOCKSTEP = "lockstep"  # the plant owns time: one handshake per sample, as fast as the CPU allows
    REALTIME = "realtime"  # the wall clock


MODES = choices_of(Mode)


TURBULENCE = ("none", *choices_of(Severity))


def _check_sensor_noise(name: str) -> str:
    return name if name == "none" else load_sensor_noise(name).name


REALTIME_TRIGGERS = ("measurement", "timer")
RECONFIGURE_ON = ("injector", "detector")
CONTROLLER_ROLES = ("primary", "standby")


UNHEARD_PRIMARY_GRACE_S = 5.0
"""A standby's grace for a primary it has not heard yet (s): Fast DDS's discovery of a participant that
joins a running graph. A new participant announces itself 5 times 100 ms apart, then every 3 s
(InitialAnnouncementConfig, leaseDuration_announcementperiod: Fast DDS's defaults); a standby that missed
the first five is heard at the next, 3.5 s after its start at the latest, and 5 s leaves 1.5 s over that.
Measured here (a standby started into the real-time headline case, 0-2 s into the run): without the grace
5 of 19 starts took over from a live primary; with it, and the primary's start-up gains counted as heard,
1 of 94 still took over before any of its commands had come (started just before t = 0: the primary's
first command came late), hence a command is what counts. The primary was first heard up to 1.49 s after
the standby's first sample."""


def takeover_default_s(mode: str, period_s: float) -> float:
    """The standby's ``takeover_after_s`` unless given (s).

    Real time T/2: its command, sent then, still acts by t_k + T, so with d = T
    (the frame-synchronous default) no sample goes without one. Lockstep 1 s of
    wall time: lockstep has no deadline, so waiting costs only that second once,
    at a real crash, while a standby that takes over from a live primary leaves
    two controllers commanding. 0.2 s was not enough: in a full test run the
    primary answered the first sample 0.21 s after the run start, and the
    standby took over (1 run in 11 of ``test_hot_standby.py``).
    """
    return period_s / 2 if mode == "realtime" else 1.0


DETECTION_METHODS = ("default", "mmae", "glr")
STICK_SOURCES = ("topic", "script")
INTEGRATIONS = ("auto", *choices_of(Integration))

# -- shared keys ----------------------------------------------------------------------------------
USE_SIM_TIME = ParameterSpec(
    "use_sim_time", P.BOOL, False, "run on /clock (the plant's sim time); must be true in lockstep",
    declared_by_rclpy=True,
)  # fmt: skip
MODE = ParameterSpec(
    "mode", P.STRING, "lockstep",
    "lockstep (the plant owns time, one handshake per sample) or realtime (wall clock)", choices=MODES,
)  # fmt: skip
# The EventsExecutor by default: the SingleThreadedExecutor rebuilds its wait set in Python on every
# spin_once, half to two thirds of each node's CPU in lockstep (py-spy, bench/profile_lockstep.py).
EXECUTOR = ParameterSpec(
    "executor", P.STRING, "events", "rclpy executor: events (rclpy's EventsExecutor) or single_threaded",
    choices=EXECUTORS,
)  # fmt: skip
SAMPLING_TIME = ParameterSpec(
    "sampling_time_s", P.DOUBLE, 0.02, "control period T (the thesis flies 0.02 s)", unit="s", low=1e-3, high=1.0
)
# Opt-in: needs root or CAP_SYS_NICE; the real-time demo sets it for the plant and the controller.
REALTIME_PRIORITY = ParameterSpec(
    "realtime_priority", P.INTEGER, 0,
    "SCHED_FIFO priority of every thread of the node (1-98; 0: the normal scheduler); needs root or "
    "CAP_SYS_NICE, else a warning and the normal scheduler; in real time it keeps the frame, in lockstep it "
    "speeds the run (the loop's two ends no longer wait behind the recorder and the other nodes; the recorder "
    "then takes its messages later, and the plant waits once it is lockstep_recorder_lead_samples behind)",
    low=0, high=98,
)  # fmt: skip
COMMON = (USE_SIM_TIME, MODE, EXECUTOR, SAMPLING_TIME, REALTIME_PRIORITY)
"""Every control node has these."""

# -- the case -------------------------------------------------------------------------------------
FLIGHT_CONDITION = ParameterSpec(
    "flight_condition", P.STRING, REQUIRED, "flight condition (0.9M: Mach 0.9 at 20,000 ft; see README)",
    choices=FLIGHT_CONDITIONS, validate=check_name,
)  # fmt: skip
MANEUVER = ParameterSpec(
    "maneuver", P.STRING, REQUIRED, "maneuver (Chapter IV)", choices=MANEUVERS, validate=check_maneuver
)
INITIAL_MODEL = ParameterSpec(
    "initial_model", P.STRING, ModelKind.HEALTHY.value, "model the run starts with: healthy or failed",
    choices=choices_of(ModelKind),
)  # fmt: skip
FAILURE_TYPE = ParameterSpec(
    "failure_type", P.STRING, THESIS_FAILURE.name, "failure mode, <surface>_floating|stuck|partial",
    choices=tuple(FAILURE_MODES), validate=failure_mode,
)  # fmt: skip


def _check_effectiveness(value: float) -> float:
    # (0, 1) open: 0 is the floating failure and 1 a healthy surface, each a kind (or none) of its own
    if not 0.0 < value < 1.0:
        raise ConfigError(f"must be in (0, 1) (a fraction, both ends excluded), found {value!r}")
    return value


FAILURE_EFFECTIVENESS = ParameterSpec(
    "failure_effectiveness", P.DOUBLE, PARTIAL_EFFECTIVENESS,
    "a partial failure_type only: fraction of its force and moment the surface keeps, in (0, 1) (checked "
    "whatever the failure_type, used by a partial one only)", validate=_check_effectiveness,
)  # fmt: skip
USE_FAILURE_INJECTOR = ParameterSpec(
    "use_failure_injector", P.BOOL, True, "lockstep: wait for the failure injector's status of every sample"
)
COMPUTATION_DELAY = ParameterSpec(
    "computation_delay_s", P.DOUBLE, 0.0,
    "computation delay d: the command computed from sample k acts on the surfaces at t_k + d, by its stamp "
    "(d = T: a frame-synchronous flight computer; real time: one arriving later is an overrun, the previous "
    "command stays); 0 (what today's designs assume): at the sample instant, and in real time the instant it "
    "arrives, so none overruns",
    unit="s", low=0.0, high=1.0,
)  # fmt: skip


DETECTION_DELAY = ParameterSpec(
    "detection_delay_s", P.DOUBLE, 0.0, "failure to gain swap", unit="s", low=0.0, high=60.0, read_only=False
)
INTEGRATOR_POLICY = ParameterSpec(
    "integrator_policy", P.STRING, IntegratorPolicy.KEEP.value, "integrator at the swap: keep, reset or bumpless",
    choices=choices_of(IntegratorPolicy),
)  # fmt: skip
FAILURE_TIME = ParameterSpec(
    "failure_time_s", P.DOUBLE, 2.0, "run time of the scheduled failure; negative: by hand only", unit="s"
)


def _described(spec: ParameterSpec, default: object, what: str) -> ParameterSpec:
    """The recorder's copy of a graph parameter: the run's description, '' (or -1) when not said."""
    choices = ("", *spec.choices) if spec.choices else ()
    return spec.but(default=default, description=f"run description: {what}", choices=choices, validate=None,
                    read_only=True, low=None, high=None)  # fmt: skip


DESIGN_PARAMETER_MAX = 1e3
"""Upper bound of alpha_bar, epsilon and each sigma. The thesis' largest are 6, 1 and 3.25 (Tables 5-1..5-14,
D-1..D-42); by Table A-1 the fast roots 1 - epsilon sigma_i leave the unit circle for epsilon sigma_i >= 2 and
Z1 = 1 - alpha_bar T for alpha_bar >= 2/T = 100. The bound leaves unstable designs to study, orders of magnitude
beyond, while the gains stay far from overflow (epsilon 1e300 made them inf)."""


PLANT_MAX_DURATION_S = 1e6
"""Longest plant run (11.6 days): far beyond any flight, and its 5e7 samples index exactly (1e308 overflowed).
The plant streams its samples; the batch simulator keeps them all, so it stops at an hour
(:data:`afti_fcs.core.simulation.BATCH_MAX_DURATION_S`)."""


def _design(model: ModelKind) -> tuple[ParameterSpec, ...]:
    table = f"the {model.value} design's table (Tables 5-1..5-14, D-1..D-42)"
    top = DESIGN_PARAMETER_MAX
    return (
        ParameterSpec(f"{model.value}.alpha_bar", P.DOUBLE, Derived(table), f"alpha_bar of the {model.value} design",
                      low=1e-9, high=top),
        ParameterSpec(f"{model.value}.epsilon", P.DOUBLE, Derived(table), f"epsilon of the {model.value} design",
                      low=1e-9, high=top),
        ParameterSpec(f"{model.value}.sigma", P.DOUBLE_ARRAY, Derived(table),
                      f"diagonal of Sigma of the {model.value} design, one per output (u, A_np, q, A_yp, p, r)",
                      length=6, low=1e-9, high=top),
    )  # fmt: skip


# -- the nodes ------------------------------------------------------------------------------------
PLANT = NodeParameters(
    topics.PLANT_NODE,
    "the aircraft and its actuators, integrated between samples; owns time in lockstep",
    (
        *COMMON, FLIGHT_CONDITION,
        MANEUVER.but(description="maneuver (Chapter IV; roll uses the r - p alpha_T output)"),
        INITIAL_MODEL,
        FAILURE_TYPE.but(description="the failure a run with initial_model failed starts with"),
        FAILURE_EFFECTIVENESS,
        ParameterSpec("cpu_wakeup_latency_us", P.INTEGER, -1,
                      "hold Linux PM QoS (/dev/cpu_dma_latency) at this wake-up latency while the run lasts, so "
                      "idle CPUs answer a message or a timer at once (0: idle by polling, as cyclictest asks; "
                      "afti_fcs.wire.scheduling.WakeupLatencyHold); -1: leave the system's; needs root, else a "
                      "warning", unit="us", low=-1, high=1_000_000),
        ParameterSpec("duration_s", P.DOUBLE, Derived("command end + 4 s, at least 6 s"),
                      "run length; 0 runs until stopped (real time only)", unit="s", low=0.0,
                      high=PLANT_MAX_DURATION_S),
        ParameterSpec("limits", P.BOOL, True, "apply the Table 3-1 position and rate limits per surface"),
        ParameterSpec("actuator_order", P.STRING, ActuatorOrder.SECOND.value,
                      "actuator model: second (Eq. 2-39) or fourth (Eq. 2-38) order",
                      choices=choices_of(ActuatorOrder)),
        ParameterSpec("integration", P.STRING, "auto",
                      "exact (ZOH, linear only), fine (exact between limit switches) or auto (fine with limits)",
                      choices=INTEGRATIONS),
        ParameterSpec("realtime_sample_s", P.DOUBLE, Derived("sampling_time_s"),
                      "real time: measurement/publish period", unit="s", low=1e-4, high=1.0),
        ParameterSpec("realtime_wake_lead_s", P.DOUBLE, 0.0005,
                      "real time, computation_delay_s > 0: the sampling timer wakes this long before each frame "
                      "boundary and the node waits out the rest, so the measurement leaves at the boundary "
                      "instead of a timer wake-up later (0: wake at the boundary; below half of "
                      "realtime_sample_s)", unit="s", low=0.0, high=0.005),
        ParameterSpec("command_timeout_s", P.DOUBLE, 0.2,
                      "hold the last command this long when the controller is silent", unit="s", low=0.0,
                      read_only=False),
        ParameterSpec("timeout_action", P.STRING, "neutral",
                      "after command_timeout_s: hold, or neutral (zero perturbation = trim)", choices=TIMEOUT_ACTIONS,
                      read_only=False),
        ParameterSpec("lockstep_wait_s", P.DOUBLE, 5.0,
                      "lockstep: wall time to wait for a sample's command before holding", unit="s", low=0.01),
        ParameterSpec("lockstep_tick_samples", P.INTEGER, 10,
                      "lockstep: samples between ticks (and the run's last sample); the tick says so, and the nodes "
                      "that send ahead of it send at least that far, so the loop never waits for them; the command "
                      "node and the injector then wake once per 10 samples, not each; 1: every sample",
                      low=1, high=100),
        ParameterSpec("lockstep_clock_samples", P.INTEGER, 5,
                      "lockstep: samples between /clock messages (and the run's last sample); every node runs on "
                      "/clock and wakes for each, yet none needs it per sample (stamps come from the sample index), "
                      "so 5 (0.1 s of sim time) spares the loop's CPU; 1: every sample", low=1, high=1000),
        ParameterSpec("startup_timeout_s", P.DOUBLE, 60.0, "wall time to wait for the nodes in wait_for_nodes",
                      unit="s", low=0.1),
        ParameterSpec("wait_for_nodes", P.STRING_ARRAY,
                      [topics.CONTROLLER_NODE, topics.COMMAND_NODE, topics.FAILURE_INJECTOR_NODE],
                      "nodes that must be up (and matched) before t = 0"),
        ParameterSpec("lockstep_ack_every", P.INTEGER, 0,
                      "lockstep: every this many samples wait until all readers acknowledged (0: never); bounds how "
                      "far a slow recorder falls behind the 1000-sample history; each wait costs a Fast DDS "
                      "heartbeat (~2.5 s)", low=0),
        ParameterSpec("lockstep_recorder_lead_samples", P.INTEGER, 500,
                      "lockstep: stay at most this many samples (and at least lockstep_clock_samples) ahead of "
                      "what the recorder says it has taken (/afti/recorder/progress), so a recorder held off the "
                      "CPU (the loop on SCHED_FIFO, a stop) falls behind by this plus what it had not said yet "
                      "(under 0.5 s of flight), not more than its history_depth (1000), instead of losing what "
                      "overflows it; 0: the recorder does not pace the run", low=0, high=900),
        ParameterSpec("lockstep_recorder_wait_s", P.DOUBLE, 30.0,
                      "lockstep: wall time a recorder may keep the run waiting before it is no longer waited for "
                      "(a warning; until it speaks again; at once if it is gone); longer than lockstep_wait_s "
                      "because a recorder that was held off the CPU may have missed messages that its DDS reader "
                      "recovers only at the writer's next heartbeat (about 3 s; measured: 5 s of waiting after a "
                      "3 s stop)",
                      unit="s", low=0.01),
        USE_FAILURE_INJECTOR, COMPUTATION_DELAY,
        ParameterSpec("turbulence", P.STRING, "none",
                      "Dryden turbulence (MIL-F-8785C, config/disturbances.yaml): none, light, moderate or severe",
                      choices=TURBULENCE),
        ParameterSpec("sensor_noise", P.STRING, "none",
                      "sensor-noise profile of config/disturbances.yaml on the measurement (none, default: a "
                      "tactical IMU, mems)", validate=_check_sensor_noise),
        ParameterSpec("disturbance_seed", P.INTEGER, 0,
                      "seed of the turbulence and the sensor noise: the batch simulator flies the same with it",
                      low=0),
        ParameterSpec("surface_sensors", P.BOOL, False,
                      "the aircraft has position sensors on its six surfaces: publish what they read every sample "
                      f"on {topics.SURFACE_SENSORS.name} (rad, with sensor_noise's surfaces noise); false: no such "
                      "topic"),
    ),
)  # fmt: skip

CONTROLLER = NodeParameters(
    topics.CONTROLLER_NODE,
    "Porter's discrete PI law at 1/T, with gain reconfiguration after a failure",
    (
        *COMMON, FLIGHT_CONDITION, MANEUVER, INITIAL_MODEL,
        FAILURE_TYPE.but(description="the failure the failed-model gains are designed for (another one announced "
                                     "at run time is designed for then)"),
        FAILURE_EFFECTIVENESS,
        ParameterSpec("reconfigure", P.BOOL, True, "swap to the failed-model gains after a failure"),
        ParameterSpec("reconfigure_on", P.STRING, "injector",
                      "who says a surface failed: injector (the oracle: its failure + detection_delay_s) or detector "
                      "(fdi_node's detection, the gains redesigned for the failure it names, from the next sample)",
                      choices=RECONFIGURE_ON),
        DETECTION_DELAY,
        INTEGRATOR_POLICY,
        USE_FAILURE_INJECTOR,
        ParameterSpec("realtime_trigger", P.STRING, "measurement",
                      "real time: compute on each measurement, or on a timer at T sampling the latest one",
                      choices=REALTIME_TRIGGERS),
        COMPUTATION_DELAY,
        ParameterSpec("delay_design", P.STRING, "auto",
                      "gains for computation_delay_s: auto (the predictor when it is > 0, else the thesis'), thesis, "
                      "predictor or gain_reduction (afti_fcs.core.delay_design)", choices=DELAY_DESIGNS),
        *_design(ModelKind.HEALTHY), *_design(ModelKind.FAILED),
        ParameterSpec("role", P.STRING, "primary",
                      "primary (commands the surfaces) or standby (a hot standby, run as controller_standby: computes "
                      "every sample from the same inputs, silent while the primary's command for each sample arrives, "
                      "and takes over for good when one does not within takeover_after_s; a primary that hears the "
                      "takeover stops commanding)", choices=CONTROLLER_ROLES),
        ParameterSpec("takeover_after_s", P.DOUBLE, Derived("T / 2 in real time; 1.0 in lockstep"),
                      "standby: how long after it computed a sample it waits for the primary's command of that "
                      "sample before it sends its own (real time: run time, so the command still acts by t_k + T; "
                      "lockstep: wall time, well above the primary's reply of about 1 ms)", unit="s", low=1e-3,
                      high=10.0),
        ParameterSpec("unheard_primary_grace_s", P.DOUBLE, UNHEARD_PRIMARY_GRACE_S,
                      "standby: having heard no command of the primary yet, it takes over no earlier than this "
                      "long (wall time) after its own first sample. Started into a running graph it gets the "
                      "primary's commands only once the primary's process has discovered it, and the first one on "
                      "a new path can be late: it would otherwise take over from a live primary. 0: no grace",
                      unit="s", low=0.0, high=60.0),
        ParameterSpec("crash_at_s", P.DOUBLE, -1.0,
                      "fault trials: the node kills itself (SIGKILL, no clean-up) at the first sample at or after "
                      "this run time; negative: never", unit="s"),
    ),
)  # fmt: skip

FDI = NodeParameters(
    topics.FDI_NODE,
    "finds the failed surface and how it failed from the measurement and the controller's commands",
    (
        *COMMON, FLIGHT_CONDITION, MANEUVER,
        ParameterSpec("method", P.STRING, "default",
                      "detection method (afti_fcs.core.detection): default, mmae (a bank of Kalman filters) or glr "
                      "(residuals and a generalised likelihood ratio)", choices=DETECTION_METHODS),
        ParameterSpec("sensor_noise", P.STRING, "default",
                      "the sensor-noise profile the detector assumes (config/disturbances.yaml; none: perfect)",
                      validate=_check_sensor_noise),
        ParameterSpec("turbulence", P.STRING, "moderate", "the turbulence the detector assumes (none: still air)",
                      choices=TURBULENCE),
        ParameterSpec("limits", P.BOOL, True,
                      "the detector's actuator model has the Table 3-1 position and rate limits (set as the plant's: "
                      "a linear model false-alarms once turbulence rate-limits a surface)"),
        ParameterSpec("actuator_order", P.STRING, ActuatorOrder.SECOND.value,
                      "the detector's actuator model: second (Eq. 2-39) or fourth (Eq. 2-38) order (set as the "
                      "plant's: the second-order model false-alarms on Eq. 2-38 actuators)",
                      choices=choices_of(ActuatorOrder)),
        COMPUTATION_DELAY,
        ParameterSpec("surface_sensors", P.BOOL, False,
                      f"the detector also reads the surface position sensors ({topics.SURFACE_SENSORS.name}; set "
                      "with plant_node's surface_sensors: each sample waits for their reading); false: the "
                      "measurement and the commands alone"),
    ),
)  # fmt: skip

COMMAND = NodeParameters(
    topics.COMMAND_NODE,
    "the pilot's command vector v(t): the seven maneuvers as a script of segments",
    (
        *COMMON, FLIGHT_CONDITION, MANEUVER,
        ParameterSpec("segments.maneuvers", P.STRING_ARRAY, Derived("[maneuver]"), "maneuver of each segment"),
        ParameterSpec("segments.start_times_s", P.DOUBLE_ARRAY, Derived("0 for each segment"),
                      "start time of each segment", unit="s"),
        ParameterSpec("segments.magnitudes", P.DOUBLE_ARRAY, Derived("0 for each segment"),
                      "magnitude of each segment (g for A_np/A_yp, rad/s for q, p, r; 0: the thesis')",
                      unit="g, rad/s"),
        ParameterSpec("segments.durations_s", P.DOUBLE_ARRAY, Derived("0 for each segment"),
                      "duration of each segment (pulse length, or how long a step is held; 0: the thesis')", unit="s"),
        ParameterSpec("pulse_convention", P.STRING, PulseConvention.HOLD_BETWEEN_RAMPS.value,
                      "pulse reading: hold_between_ramps or half_height", choices=choices_of(PulseConvention)),
    ),
)  # fmt: skip

FAILURE_INJECTOR = NodeParameters(
    topics.FAILURE_INJECTOR_NODE,
    "announces the surface failure at failure_time_s, or when its trigger service is called",
    (
        *COMMON,
        FAILURE_TYPE.but(description="the failure to announce, <surface>_floating|stuck|partial"),
        FAILURE_EFFECTIVENESS.but(description="a partial failure_type only: fraction of its force and moment the "
                                              "surface keeps, in (0, 1), announced with the failure (checked "
                                              "whatever the failure_type, used by a partial one only)"),
        FAILURE_TIME,
        ParameterSpec("lockstep_lead_samples", P.INTEGER, 50,
                      "lockstep: samples whose status is sent ahead of the tick, so the loop never waits for it; a "
                      "by-hand trigger fails the surface at the first sample not yet sent (at most this many T "
                      "ahead; 0: the next sample boundary)", low=0, high=500),
    ),
)  # fmt: skip

STICK = NodeParameters(
    topics.STICK_NODE,
    "Race's (1978) blended stick instead of command_node: g command + direct lift",
    (
        *COMMON, FLIGHT_CONDITION,
        ParameterSpec("k10", P.DOUBLE, 0.1,
                      "blending break frequency K10: K10/(s+K10) to the g command, s/(s+K10) to direct lift (Race "
                      "1978 flew 0.1; larger K10 washes the direct lift out sooner)", unit="1/s",
                      low=K10_RANGE_PER_S[0], high=K10_RANGE_PER_S[1]),
        ParameterSpec("stick_gradient_g", P.DOUBLE, 1.0,
                      "g of normal acceleration per unit of the stick axis (negative: the axis is positive forward)",
                      unit="g", low=-20.0, high=20.0),
        ParameterSpec("stick_axis", P.INTEGER, 0, "index in Joy.axes of the longitudinal stick", low=0, high=63),
        ParameterSpec("stick_source", P.STRING, "topic",
                      f"where the stick comes from: topic ({topics.STICK.name}) or script", choices=STICK_SOURCES),
        ParameterSpec("script.step_g", P.DOUBLE, 0.0, "script: stick command after the step", unit="g", low=-10.0,
                      high=10.0),
        ParameterSpec("script.step_time_s", P.DOUBLE, 1.0, "script: run time of the step", unit="s", low=0.0),
        ParameterSpec("script.ramp_time_s", P.DOUBLE, 0.0, "script: ramp from 0 to step_g (0: a true step)", unit="s",
                      low=0.0),
    ),
)  # fmt: skip

RECORDER = NodeParameters(
    topics.RECORDER_NODE,
    "records the afti topics to a rosbag2-compatible MCAP file",
    (
        USE_SIM_TIME,
        ParameterSpec("output_path", P.STRING, "", "MCAP file to write ('': afti_<date>_<time>.mcap here)"),
        ParameterSpec("topics", P.STRING_ARRAY, Derived("every afti topic but /afti/recorder/progress, and /clock"),
                      "topics to record (absolute names; the graph's own, /afti/..., in the recorder's namespace)"),
        ParameterSpec("await_topics", P.STRING_ARRAY, Derived("none"),
                      "topics (of those recorded) that must each have a matched publisher before the recorder says "
                      "on /afti/ready that it is ready; a plant that waits for recorder_node starts the run only "
                      "then, so no sample is heard late as history (afti-fcs demo sets the loop's per-sample topics)"),
        ParameterSpec("chunk_size_kib", P.INTEGER, 256, "close a chunk at this size", unit="KiB", low=1, high=65536),
        ParameterSpec("flush_period_s", P.DOUBLE, 0.25,
                      "close the open chunk this long after its first message (wall time) or once simulated time is "
                      "this far past the newest sample the file holds, whichever comes first: a SIGKILL loses less "
                      "than this much of the flight", unit="s", low=0.01, high=10.0),
        ParameterSpec("history_depth", P.INTEGER, 1000, "subscription history depth", low=1, high=100000),
        ParameterSpec("gather_s", P.DOUBLE, 0.005,
                      "wall time a wake-up lets further messages arrive before it takes them all: a lockstep sample "
                      "brings about eleven, and each wake-up costs some 0.05 ms of Python on the EventsExecutor, "
                      "0.3 ms on the SingleThreadedExecutor (0: take each as it comes); log times stay the "
                      "middleware's receive times",
                      unit="s", low=0.0, high=0.1),
        ParameterSpec("compression", P.STRING, "none", "chunk compression", choices=("none", "zstd", "lz4")),
        ParameterSpec("keep_intruders_apart", P.BOOL, True,
                      "a message on an afti topic (but /diagnostics and the stick) from a publisher that is not "
                      "one of the topic's producers (afti_fcs.wire.topics.recorded_producers, judged as the nodes "
                      "judge their inputs; afti-fcs play is a producer of every topic, but not with "
                      "--into-live-graph) is recorded under /afti/refused/... (/afti/refused/actuator_command), so "
                      "the loop's topics hold what the loop flew; false: under its topic, as rosbag2 records. Needs "
                      "the ctypes binding to librcl"),
        EXECUTOR,
        _described(MODE, "", "lockstep or realtime ('': not said)"),
        _described(FLIGHT_CONDITION, "", "flight condition"),
        _described(MANEUVER, "", "maneuver"),
        ParameterSpec("case_id", P.STRING, "", "run description: case"),
        _described(FAILURE_TIME, -1.0, "scheduled failure time (< 0: none)"),
        _described(DETECTION_DELAY, 0.0, "detection delay"),
        _described(INTEGRATOR_POLICY, "", "integrator policy"),
        ParameterSpec("description", P.STRING, "", "run description: free text"),
    ),
)  # fmt: skip

SPECS: dict[str, NodeParameters] = {
    s.node: s for s in (PLANT, CONTROLLER, COMMAND, FAILURE_INJECTOR, STICK, FDI, RECORDER)
}
"""Every node's spec, by node name."""


# -- from parameters to core objects (the nodes and the demo's batch reference build them alike) -------------------
def _none_if(name: str) -> str | None:
    return None if name == "none" else name


def failure_of(get: Callable[[str], Any]) -> FailureMode:
    """The failure of a parameter set (``get(name)`` -> value): ``failure_type``, a partial one at its effectiveness.

    ``failure_effectiveness`` (fraction) applies to a partial failure only. The nodes and the demo's batch twin
    build it here alike, so the graph and the batch fly the same failure.
    """
    effectiveness = float(get("failure_effectiveness"))  # read always: every node declares what its spec lists
    return failure_at(get("failure_type"), effectiveness)


def plant_disturbances(get: Callable[[str], Any]) -> Disturbances:
    """The turbulence and sensor noise of a plant_node parameter set (``get(name)`` -> value)."""
    return Disturbances(
        seed=int(get("disturbance_seed")),
        turbulence=_none_if(get("turbulence")),
        sensor_noise=_none_if(get("sensor_noise")),
    )


def fdi_detector(get: Callable[[str], Any]):
    """The detector an fdi_node parameter set builds (``get(name)`` -> value): a FailureDetector."""
    from afti_fcs.core.detection import make_detector  # the bank is built only where a detector runs

    return make_detector(
        get("method"),
        get("flight_condition"),
        variant=OutputVariant.ROLL if get("maneuver") == "roll" else OutputVariant.STANDARD,
        sensor_noise=_none_if(get("sensor_noise")),
        turbulence=_none_if(get("turbulence")),
        computation_delay_s=float(get("computation_delay_s")),
        period_s=float(get("sampling_time_s")),
        limits=bool(get("limits")),
        surface_sensors=bool(get("surface_sensors")),
        actuator_order=str(get("actuator_order")),
    )
