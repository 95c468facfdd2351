"""The afti_fcs graph: every node's name and every topic's name, type and QoS, defined once.

Nodes, the recorder, the player and the tests take names and profiles from
here; the README's topic table documents the same list. Vectors travel as
``sensor_msgs/JointState`` used as a stamped, named vector: ``name`` says what
each entry is, ``position`` holds the value (SI, REP 103) and, where noted,
``velocity`` its rate. Every message is stamped with the sample time t_k = kT
(lockstep: sim time from 0; real time: wall time), so the sample index is
``stamp_ns // period_ns``.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Per-sample streams. Reliable so the lockstep handshake never loses a sample;
# transient_local so a message published before a late reader matched
# (discovery is asynchronous) still reaches it. The history (20 s at 50 Hz)
# also bounds how far a slow reader (the recorder) may fall behind before
# KEEP_LAST overwrites what it has not acknowledged; the recorder keeps up with
# lockstep in practice, and plant_node's lockstep_ack_every can enforce it.
SAMPLE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1000,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)

# Real time, what a control consumer subscribes with: the present only. A controller that (re)starts
# mid-run must answer the current sample, not the writers' 1000-sample history (volatile readers of a
# transient_local writer get no history); the recorder keeps its own, deep QoS.
LIVE_SAMPLE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)

# Events and state that a late joiner must see: the last value is kept.
LATCHED_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)

# Every event of a run (failure, detection, reconfiguration...), latched as a history.
EVENTS_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=100,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)

CLOCK_NAME = "/clock"
"""rosgraph_msgs/Clock: sim time in lockstep (ROS's own name, not namespaced under /afti).

rclpy's sim-time subscription is absolute: a graph in a namespace remaps it
(``-r /clock:=clock``, :data:`NAMESPACED_CLOCK_REMAP`), as the launcher does."""

NAMESPACED_CLOCK_REMAP = "/clock:=clock"
"""The remap rule that keeps a namespaced graph's /clock in its namespace (``-r`` it to every node)."""


def relative(name: str) -> str:
    """``name`` (``/afti/measurement``) as a node creates it: relative (``afti/measurement``).

    Every node creates its topics and services relative to its namespace, so
    ``-r __ns:=/jet2`` moves a whole graph there and a second aircraft flies
    beside the first on one domain; in the root namespace the names are the
    same. /clock stays absolute: rclpy subscribes to it so
    (:data:`NAMESPACED_CLOCK_REMAP`).
    """
    return name if name == CLOCK_NAME else name.lstrip("/")


# /clock as the plant publishes it: every lockstep_clock_samples ticks, kept for a recorder that subscribes once it
# sees the publisher (rclpy's sim-time subscription, best effort, matches it too).
CLOCK_QOS = SAMPLE_QOS

# Diagnostics are periodic status: newest matters, volatile like diagnostic_updater.
DIAGNOSTICS_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)


# -- nodes ------------------------------------------------------------------------------------------
# Node names equal their params-file keys and console scripts.
PLANT_NODE = "plant_node"
CONTROLLER_NODE = "controller_node"
CONTROLLER_STANDBY = "controller_standby"
"""A hot-standby controller: controller_node run under this name with ``role: standby``."""
COMMAND_NODE = "command_node"
FAILURE_INJECTOR_NODE = "failure_injector_node"
RECORDER_NODE = "recorder_node"
STICK_NODE = "stick_node"
FDI_NODE = "fdi_node"

CONTROL_NODES: tuple[str, ...] = (PLANT_NODE, CONTROLLER_NODE, COMMAND_NODE, FAILURE_INJECTOR_NODE)
"""The four nodes of the control loop (a params file has one block for each)."""

COMMAND_SOURCES: tuple[str, ...] = (COMMAND_NODE, STICK_NODE)
"""Nodes that publish /afti/reference: the scripted maneuvers, or Race's blended stick."""

TICK_NODES: tuple[str, ...] = (COMMAND_NODE, FAILURE_INJECTOR_NODE, STICK_NODE)
"""Nodes driven by the lockstep tick rather than by the measurement."""

NODES: tuple[str, ...] = (*CONTROL_NODES, STICK_NODE, FDI_NODE, RECORDER_NODE)
"""Every node of the package."""


# -- frames ------------------------------------------------------------------------------------------
STABILITY_AXES_FRAME = "afti_stability_axes_frd"
"""The thesis' body stability axes: x forward (along the trim velocity), y right, z down (Eslinger Ch. II).

Not REP 103's body frame (x forward, y left, z up): the ``_frd`` suffix
(forward, right, down) says so, the explicit suffix REP 103 allows for frames
of another convention (its example is ``_ned``). The states, outputs, commands
v, errors and integrators of the loop are in these axes."""

SURFACES_FRAME = "afti_control_surfaces"
"""Not a coordinate frame: one entry per effector (Eq. 2-40), deflection by the thesis' sign convention."""


# -- topics -----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Topic:
    """One topic of the graph.

    Attributes
    ----------
    name : str
        Topic name in the root namespace: what recordings, the README and the
        tools call it. Nodes create it relative (:attr:`relative`).
    type_name : str
        ROS interface, ``pkg/msg/Type``.
    qos : QoSProfile
        Profile used by publishers and subscribers alike.
    publisher : str
        Node that publishes it.
    description : str
        Content, units and frame (the README table says the same).
    frame_id : str
        Every message's ``header.frame_id``: the frame of a vector in space,
        else a name for what the message is (REP 103 leaves it empty only
        where nothing could be said).
    switch : str
        The publisher's bool parameter that turns the topic on ('': always
        published); a reader must not wait for it unless it is on.
    """

    name: str
    type_name: str
    qos: QoSProfile
    publisher: str
    description: str
    frame_id: str = ""
    switch: str = ""

    @property
    def relative(self) -> str:
        """The name as the nodes create it (:func:`relative`)."""
        return relative(self.name)


JOINT_STATE = "sensor_msgs/msg/JointState"
DIAGNOSTIC_ARRAY = "diagnostic_msgs/msg/DiagnosticArray"
HEADER = "std_msgs/msg/Header"

MEASUREMENT = Topic(
    "/afti/measurement", JOINT_STATE, SAMPLE_QOS, PLANT_NODE,
    "what the controller senses at t_k, in position: the outputs y (u m/s, a_np m/s^2, q rad/s, a_yp m/s^2, "
    "p, r rad/s; the roll case's r is r - p alpha_T) then the aircraft state rates x1_dot named d_<state> (SI)",
    frame_id=STABILITY_AXES_FRAME,
)  # fmt: skip
STATE = Topic(
    "/afti/state", JOINT_STATE, SAMPLE_QOS, PLANT_NODE,
    "the 8 aircraft perturbation states (theta rad, u m/s, alpha rad, q rad/s, phi rad, beta rad, p, r rad/s) "
    "in position, their rates in velocity; body axes of the thesis (stability axes, x forward, z down)",
    frame_id=STABILITY_AXES_FRAME,
)  # fmt: skip
SURFACES = Topic(
    "/afti/surfaces", JOINT_STATE, SAMPLE_QOS, PLANT_NODE,
    "deflection (rad; thrust: fraction dT) in position and rate (rad/s) in velocity of the 7 effectors; "
    "NaN for a surface floating free",
    frame_id=SURFACES_FRAME,
)  # fmt: skip
SURFACE_SENSORS = Topic(
    "/afti/surface_sensors", JOINT_STATE, SAMPLE_QOS, PLANT_NODE,
    "only with plant_node's surface_sensors: what position sensors at the six surfaces' hinges read at t_k "
    "(rad; a floating surface reads 0, its trim), with the sensor-noise profile's surfaces noise, in position; "
    "stamped as /afti/measurement of the same sample",
    frame_id=SURFACES_FRAME, switch="surface_sensors",
)  # fmt: skip
ACTUATOR_COMMAND = Topic(
    "/afti/actuator_command", JOINT_STATE, SAMPLE_QOS, CONTROLLER_NODE,
    "commanded deflection of the 7 effectors (rad; thrust dT) in position, held by the plant until the next one",
    frame_id=SURFACES_FRAME,
)  # fmt: skip
APPLIED_COMMAND = Topic(
    "/afti/applied_command", JOINT_STATE, SAMPLE_QOS, PLANT_NODE,
    "real time with computation_delay_s > 0 only: the command acting on the 7 effectors from t_k + d (rad; "
    "thrust dT) in position, stamped t_k, said at the next frame: the controller's command of sample k if it "
    "came by then, else the one held (an overrun) or the command timeout's fallback. The flight computer's "
    "output wrap-around: fdi_node reads its commands here",
    frame_id=SURFACES_FRAME,
)  # fmt: skip
REFERENCE = Topic(
    "/afti/reference", JOINT_STATE, SAMPLE_QOS, COMMAND_NODE,
    "the command vector v for the six outputs (SI, names as /afti/measurement)",
    frame_id=STABILITY_AXES_FRAME,
)  # fmt: skip
ERROR = Topic(
    "/afti/controller/error", JOINT_STATE, SAMPLE_QOS, CONTROLLER_NODE,
    "tracking error e = v - (y + M x1_dot) (SI, six outputs)",
    frame_id=STABILITY_AXES_FRAME,
)  # fmt: skip
INTEGRATOR = Topic(
    "/afti/controller/integrator", JOINT_STATE, SAMPLE_QOS, CONTROLLER_NODE,
    "integrator state z used at t_k (SI x s, six outputs)",
    frame_id=STABILITY_AXES_FRAME,
)  # fmt: skip
TIMING = Topic(
    "/afti/controller/timing", JOINT_STATE, SAMPLE_QOS, CONTROLLER_NODE,
    "loop timing of sample k: period_s (since the previous sample), compute_s, latency_s (measurement "
    "stamp to command publish), overrun (1 if period > 1.5 T)",
    frame_id="afti_controller_timing",
)  # fmt: skip
GAINS = Topic(
    "/afti/controller/gains", DIAGNOSTIC_ARRAY, EVENTS_QOS, CONTROLLER_NODE,
    "each gain set when it becomes active (latched history: a late joiner gets every set, the last is "
    "the active one): model, case, K0, K1 (JSON), design parameters, effective sample",
    frame_id="afti_controller_gains",
)  # fmt: skip
FAILURE = Topic(
    "/afti/failure", DIAGNOSTIC_ARRAY, LATCHED_QOS, FAILURE_INJECTOR_NODE,
    "the failure event (latched), stamped with the failure time: surface, type, source",
    frame_id="afti_surface_failure",
)  # fmt: skip
FAILURE_STATUS = Topic(
    "/afti/failure/status", DIAGNOSTIC_ARRAY, SAMPLE_QOS, FAILURE_INJECTOR_NODE,
    "lockstep only: the injector's status of sample k (healthy, or the failure if it happens before t_k+1), "
    "one message for each run of samples with the same status (key samples: how many, from the stamp's), "
    "sent up to lockstep_lead_samples ahead of the tick so the loop never waits for it",
    frame_id="afti_surface_failure",
)  # fmt: skip
DETECTION = Topic(
    "/afti/fdi/detection", DIAGNOSTIC_ARRAY, LATCHED_QOS, FDI_NODE,
    "the failure the detector declared (latched), stamped at the sample it declared it: failure_type, surface, "
    "kind, time_s, confidence, method",
    frame_id="afti_fdi_detection",
)  # fmt: skip
FDI_STATUS = Topic(
    "/afti/fdi/status", DIAGNOSTIC_ARRAY, SAMPLE_QOS, FDI_NODE,
    "lockstep only: the detector's word for sample k (nothing yet, or the detection), from the measurement and "
    "command of sample k - 1: the controller with reconfigure_on detector waits for it",
    frame_id="afti_fdi_detection",
)  # fmt: skip
EVIDENCE = Topic(
    "/afti/fdi/evidence", JOINT_STATE, SAMPLE_QOS, FDI_NODE,
    "the detector's evidence after sample k, one entry per hypothesis (healthy, <surface>_<kind>): "
    "probabilities (mmae) or test statistics (glr), in position",
    frame_id="afti_fdi_hypotheses",
)  # fmt: skip
EVENTS = Topic(
    "/afti/events", DIAGNOSTIC_ARRAY, EVENTS_QOS, "all",
    "run events, stamped when they happen (the kinds: afti_fcs.wire.records.EventKind)",
    frame_id="afti_run_events",
)  # fmt: skip
TICK = Topic(
    "/afti/lockstep/tick", JOINT_STATE, SAMPLE_QOS, PLANT_NODE,
    "lockstep only: sample t_k is ready, every lockstep_tick_samples samples and at the last (reliable; /clock "
    "alone can drop ticks); in position the run's last sample index (last_sample) and the tick spacing "
    "(tick_samples), so nodes that send ahead send far enough and stop at the end",
    frame_id="afti_lockstep_tick",
)  # fmt: skip
RUN_START = Topic(
    "/afti/run_start", HEADER, LATCHED_QOS, PLANT_NODE,
    "latched: the instant of t = 0 of the run (sim time 0 in lockstep, wall time in real time)",
    frame_id="afti_run_start",
)  # fmt: skip
READY = Topic(
    "/afti/ready", DIAGNOSTIC_ARRAY, EVENTS_QOS, CONTROLLER_NODE,
    "latched history: the controller (and fdi_node) says once that each of its inputs has a matched publisher, "
    "the recorder that each topic it awaits has (status name: the node); the plant starts the run only then, "
    "so no input is still being discovered at t = 0",
    frame_id="afti_node_ready",
)  # fmt: skip
RECORDER_PROGRESS = Topic(
    "/afti/recorder/progress", HEADER, LATCHED_QOS, RECORDER_NODE,
    "the newest sample instant the recorder has taken (stamp; 0 when it is ready), every 0.5 s of flight or "
    "20 ms of wall time; a lockstep plant stays at most lockstep_recorder_lead_samples ahead of it, so a "
    "recorder held off the CPU falls behind by no more than that instead of losing what overflows its "
    "history; not recorded by default",
    frame_id="afti_recorder_progress",
)  # fmt: skip
DIAGNOSTICS = Topic(
    "/diagnostics", DIAGNOSTIC_ARRAY, DIAGNOSTICS_QOS, "all",
    "1 Hz node status (diagnostic_msgs convention): rates, rejections, timeouts, timing, garbage-collector "
    "pauses; in the graph's namespace like every topic, so two aircraft's statuses stay apart",
    frame_id="afti_node_status",
)  # fmt: skip

# A pilot input behaves like sensor data: the newest value matters and a held value
# covers a lost one. Best effort matches both best-effort and reliable publishers
# (joy_node publishes reliable).
STICK_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=DurabilityPolicy.VOLATILE,
)

STICK = Topic(
    "/afti/stick", "sensor_msgs/msg/Joy", STICK_QOS, "pilot (a joystick driver such as joy_node)",
    "longitudinal stick: axes[stick_axis] x stick_gradient_g = commanded normal acceleration (g), "
    "positive aft (pull, nose up); stamped (lockstep: sim time)",
)  # fmt: skip
STICK_BLEND = Topic(
    "/afti/stick/blend", JOINT_STATE, SAMPLE_QOS, STICK_NODE,
    "the stick command and its two parts (m/s^2): stick, lowpassed (g command), washedout (direct lift); "
    "one per sample, stamped t_k",
    frame_id=STABILITY_AXES_FRAME,
)  # fmt: skip

BLEND_NAMES: tuple[str, ...] = ("stick", "lowpassed", "washedout")
"""Entries of /afti/stick/blend."""

AFTI_TOPICS: tuple[Topic, ...] = (
    MEASUREMENT, STATE, SURFACES, SURFACE_SENSORS, ACTUATOR_COMMAND, APPLIED_COMMAND, REFERENCE, ERROR, INTEGRATOR,
    TIMING,
    GAINS, FAILURE, FAILURE_STATUS, DETECTION, FDI_STATUS, EVIDENCE, EVENTS, TICK, RUN_START, READY,
    RECORDER_PROGRESS, DIAGNOSTICS,
    STICK, STICK_BLEND,
)  # fmt: skip
"""Every topic of the graph (the recorder's default list, but its own /afti/recorder/progress; /clock is added)."""

CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
"""The interface of /clock."""

RECORDED_TOPIC_NAMES: tuple[str, ...] = (*(t.name for t in AFTI_TOPICS), CLOCK_NAME)
"""Every topic of the graph by name, /clock too: what ``afti-fcs live`` serves, and the recorder records (but its
own /afti/recorder/progress)."""

TYPE_NAMES: dict[str, str] = {t.name: t.type_name for t in AFTI_TOPICS} | {CLOCK_NAME: CLOCK_TYPE}
"""The interface of each of :data:`RECORDED_TOPIC_NAMES`."""


def in_namespace(name: str, namespace: str) -> str:
    """Where the graph's topic ``name`` (``/afti/measurement``, ``/clock``) is when the graph runs in ``namespace``.

    As its nodes create it there (relative, /clock remapped into the namespace:
    :data:`NAMESPACED_CLOCK_REMAP`): ``/jet2/afti/measurement``, ``/jet2/clock``;
    the recorder's ``/afti/refused/...`` goes there too. A name that is not the
    graph's stays as given, as the recorder keeps it; in the root namespace
    (:func:`is_root`) every name stays.
    """
    if is_root(namespace) or not (name in TYPE_NAMES or is_refused(name)):
        return name
    return namespace.rstrip("/") + name


def is_root(namespace: str) -> bool:
    """``namespace`` is the root one (``/``; ``""`` as a default)."""
    return namespace in ("", "/")


def sample_topics_of(nodes: tuple[str, ...] | list[str], switched_on: Iterable[str] = ()) -> tuple[Topic, ...]:
    """The per-sample (SAMPLE_QOS) topics that ``nodes`` publish: what a recorder of their run awaits.

    A topic with a :attr:`Topic.switch` only if its name is among ``switched_on`` (its publisher's
    parameter is true): one the publisher does not publish never gets a publisher to wait for.
    """
    on = set(switched_on)
    return tuple(
        t for t in AFTI_TOPICS if t.qos == SAMPLE_QOS and t.publisher in nodes and (not t.switch or t.name in on)
    )


def producers(topic: Topic) -> tuple[str, ...]:
    """The nodes allowed to publish ``topic`` into a consumer (see afti_fcs/wire/sender_check.py).

    Its publisher; the reference has two sources, the readiness every node the plant may wait for
    on it, and what the controller publishes (the command above all) a primary and a standby
    controller, which publishes all of it once it took over.
    """
    if topic is REFERENCE:
        return COMMAND_SOURCES
    if topic is READY:
        return (CONTROLLER_NODE, CONTROLLER_STANDBY, FDI_NODE, RECORDER_NODE)
    if topic.publisher == CONTROLLER_NODE:
        return (CONTROLLER_NODE, CONTROLLER_STANDBY)
    return (topic.publisher,)


PLAYER_NODE = "afti_player"
"""The node of ``afti-fcs play``: a recording of a playback keeps the played topics (see :func:`recorded_producers`)."""

FORCED_PLAYER_NODE = "afti_player_into_live_graph"
"""The node of ``afti-fcs play --into-live-graph``: the loop's nodes refuse what it plays, and so does the
recorder (under /afti/refused/...), so a recording of the live loop holds what the loop flew."""

REFUSED_PREFIX = "/afti/refused"
"""Where the recorder keeps what it refused: /afti/actuator_command from a rogue -> /afti/refused/actuator_command."""


def refused_name(name: str) -> str:
    """The recording's topic for messages on ``name`` (``/afti/...``) that did not come from its producers."""
    return REFUSED_PREFIX + name.removeprefix("/afti")


def is_refused(name: str) -> bool:
    """``name`` is where the recorder kept what it refused (:func:`refused_name`)."""
    return name.startswith(REFUSED_PREFIX + "/")


def recorded_producers(topic: Topic) -> tuple[str, ...] | None:
    """The nodes whose messages on ``topic`` the recorder records under it; None: anyone's.

    The consumers' producers (:func:`producers`), every node of the package on
    the events, and the player on every topic: a recording of ``afti-fcs play``
    keeps the played topics.
    /diagnostics (any ROS node may report there) and the pilot's stick take
    anyone's.
    """
    if topic is DIAGNOSTICS or topic is STICK:
        return None
    if topic is EVENTS:
        return (*NODES, CONTROLLER_STANDBY, PLAYER_NODE)
    return (*producers(topic), PLAYER_NODE)


def offered_qos(offered: Iterable[QoSProfile], depth: int) -> QoSProfile | None:
    """A reader's QoS for what a topic's publishers offer; None if it has none.

    rosbag2's adaptation: reliable, and transient_local (latched messages
    too), only where every publisher offers it, so the reader matches them all.
    """
    profiles = list(offered)
    if not profiles:
        return None
    reliable = all(q.reliability == ReliabilityPolicy.RELIABLE for q in profiles)
    latched = all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in profiles)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )


TRIGGER_SERVICE = "/afti/failure_injector/trigger"
"""std_srvs/srv/Trigger: inject the configured failure now."""
