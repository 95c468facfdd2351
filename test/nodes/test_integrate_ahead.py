"""The real-time plant's integration ahead of the next frame changes nothing (plant_node, d > 0).

A PlantNode is built in this process and driven by hand: each frame the
controller's command arrives some ms after the frame boundary, then the next
frame is sampled. Run once as it is (the command triggers the integration to
the next boundary) and once with that disabled; the states, the measurements
and the surfaces must be equal bit for bit, through surface limits and a
failure. No DDS traffic leaves the process (nothing subscribes).
"""

from __future__ import annotations

import numpy as np
import pytest
import rclpy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from support.clocks import WallClock

from afti_fcs.core.units import SURFACE_NAMES
from afti_fcs.wire.messages import joint_state
from afti_fcs.wire.records import FailureEvent

T = 0.02
T_NS = 20_000_000


class _Capture:
    """Stands in for a publisher: keeps what would be sent, and the wall time (s) it was sent at."""

    def __init__(self, wall: dict[str, float] | None = None) -> None:
        self.sent: list[bytes] = []
        self.at: list[float] = []
        self.wall = wall or {"t": 0.0}

    def publish(self, msg) -> None:
        self.sent.append(msg)
        self.at.append(self.wall["t"])


def _fly(
    *,
    ahead: bool,
    delay_s: float,
    weather: tuple[str, ...] = (),
    timer_offset_s: float = 1e-4,
    wake_lead_s: float = 5e-4,
    clock_tick_s: float = 0.0,
    late_frame: int | None = None,
    probe: dict | None = None,
) -> tuple[np.ndarray, _Capture, list[bytes], int, int, int]:
    """(final state, the measurements sent, surfaces, segments taken from what was integrated ahead,
    measurements prepared, sampling callbacks counted late).

    The sampling timer calls ``timer_offset_s`` after each frame boundary (negative: before it); with
    ``late_frame`` k its call for frame k comes 0.3 ms after frame k + 1's boundary, and a second one,
    queued behind it, at once. ``probe`` gets the plant's skipped sampling calls and how often the
    wait for a boundary read the monotonic clock (a fake one, 10 us on at every reading).
    """
    from afti_fcs.nodes.plant_node import PlantNode

    params = ["flight_condition:=0.9M", "maneuver:=g_command", "mode:=realtime", f"computation_delay_s:={delay_s}",
              "duration_s:=2.0", "use_failure_injector:=false", f"realtime_wake_lead_s:={wake_lead_s}",
              *weather]  # fmt: skip
    args = ["--ros-args", *[arg for p in params for arg in ("-p", p)]]
    rclpy.init(args=args)
    node = None
    try:
        node = PlantNode()
        wall = {"t": 0.0, "tick": 0.0}
        measurement, surfaces = _Capture(wall), _Capture()
        node.measurement_pub, node.surfaces_pub = measurement, surfaces
        node.state_pub, node.clock_pub = _Capture(), _Capture()
        node.started, node.run_start_ns = True, 0
        hits = []
        if ahead:
            matches = node._ahead_matches

            def counted(t0: float, t1: float) -> bool:
                used = matches(t0, t1)
                hits.extend([t1] if used else [])
                return used

            node._ahead_matches = counted
        else:
            node._integrate_ahead = lambda: None
        node._wall_run_time_s = lambda: wall["t"]
        WallClock(wall).stand_in_for(node)
        monotonic = {"t": 0.0, "reads": 0}

        def fake_monotonic() -> float:
            monotonic["t"] += 1e-5
            monotonic["reads"] += 1
            return monotonic["t"]

        node._monotonic = fake_monotonic
        rng = np.random.default_rng(7)
        k = 0
        while k < 79:
            k += 1
            wall["t"], wall["tick"] = k * T + timer_offset_s, clock_tick_s  # the timer
            if k == late_frame:
                wall["t"], wall["tick"] = (k + 1) * T + 3e-4, 0.0
                node._realtime_sample()  # samples frame k + 1, late; frame k is missed
                node._realtime_sample()  # the call queued behind it
                k += 1
            else:
                node._realtime_sample()
            wall["tick"] = 0.0
            if k == 40:  # the right tail floats free between two frames
                wall["t"] = k * T + 7e-3
                node._on_failure_event(FailureEvent("right_tail_floating", k * T + 7e-3, "test").to_msg(0))
            wall["t"] = k * T + 2e-3 + 1e-3 * rng.random()  # the command, a few ms after the sample
            # Large commands: the flaperon and tail rate limits act (RK45 steps inside the plant).
            command = np.radians(rng.uniform(-15, 15, size=7))
            node._on_command(joint_state(k * T_NS, SURFACE_NAMES, command))
        if probe is not None:
            probe.update(skipped=node.skipped_calls, monotonic_reads=monotonic["reads"])
        return node.x.copy(), measurement, surfaces.sent, len(hits), node.prepared_measurements, node.late_samples
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


@pytest.mark.graph  # a node in this process: on the test's own domain
@pytest.mark.parametrize(
    ("delay_s", "weather"),
    [(T, ()), (0.012, ()), (T, ("turbulence:=moderate", "sensor_noise:=default", "disturbance_seed:=3"))],
    ids=["frame", "12ms", "frame-turbulence-noise"],
)
def test_integrating_ahead_is_bit_for_bit_the_same(ros_environ, delay_s, weather):
    x_ahead, sent_ahead, surf_ahead, used, prepared, late = _fly(ahead=True, delay_s=delay_s, weather=weather)
    x_plain, sent_plain, surf_plain, none, unprepared, _ = _fly(ahead=False, delay_s=delay_s, weather=weather)
    meas_ahead, meas_plain = sent_ahead.sent, sent_plain.sent
    assert late == 0  # every callback 0.1 ms after its frame
    # Every frame but the one with the failure came from the segments integrated ahead (2 per frame if d < T),
    # and its measurement was made then, sent first thing at the frame (the gust and noise of its sample).
    assert none == 0 and used >= (77 if delay_s == T else 150)
    assert unprepared == 0 and prepared >= 77
    assert len(meas_ahead) == len(meas_plain) == 79
    np.testing.assert_array_equal(x_ahead, x_plain)
    assert meas_ahead == meas_plain  # the CDR bytes: every stamp and value
    assert surf_ahead == surf_plain
    # The failure acted (the right tail floats: NaN deflection) and the limits made it nonlinear.
    last = deserialize_message(surf_ahead[-1], JointState)
    assert np.isnan(last.position[SURFACE_NAMES.index("right_tail")])
    assert np.all(np.isfinite(x_ahead)) and np.abs(x_ahead).max() > 0.0


@pytest.mark.graph  # a node in this process: on the test's own domain
def test_an_early_timer_call_waits_for_its_frame_boundary(ros_environ):
    """realtime_wake_lead_s: a sampling call 0.3 ms early waits out the lead and sends the frame's measurement
    at the boundary, the same bytes as a call 0.1 ms late; without the lead it would send it early."""
    on_time = _fly(ahead=True, delay_s=T)
    early = _fly(ahead=True, delay_s=T, timer_offset_s=-3e-4, clock_tick_s=1e-5)
    assert early[1].sent == on_time[1].sent  # every stamp and value
    boundaries = T * np.arange(1, 80)
    sent_at = np.array(early[1].at)
    # At the boundary, to the clock's 10 us step: not before it (the controller would answer early) nor late.
    assert np.all(sent_at >= boundaries - 1e-9) and np.all(sent_at < boundaries + 2e-5)
    assert early[5] == 0  # none counted late
    no_lead = _fly(ahead=True, delay_s=T, timer_offset_s=-3e-4, wake_lead_s=0.0)
    assert np.all(np.array(no_lead[1].at) < boundaries)  # the check above can fail


@pytest.mark.graph  # a node in this process: on the test's own domain
def test_the_wait_for_a_frame_boundary_ends_if_the_clock_does_not_get_there(ros_environ):
    """A system clock that stands still (or was stepped back) must not hold the sample: the wait ends after
    the lead and a margin by the monotonic clock, and the frame is sampled anyway."""
    from afti_fcs.nodes.plant_node import WAKE_WAIT_MARGIN_S

    probe: dict = {}
    stuck = _fly(ahead=True, delay_s=T, timer_offset_s=-3e-4, clock_tick_s=0.0, probe=probe)
    assert len(stuck[1].sent) == 79
    # each of the 79 waits gave up after (lead + margin) / 10 us readings of the fake monotonic clock
    per_wait = (5e-4 + WAKE_WAIT_MARGIN_S) / 1e-5
    assert 79 * (per_wait - 2) <= probe["monotonic_reads"] <= 79 * (per_wait + 2)


@pytest.mark.graph  # a node in this process: on the test's own domain
def test_a_call_queued_behind_a_late_one_is_skipped_not_waited_on(ros_environ):
    """A sampling call held more than a period samples the boundary it comes after (missing one frame); the
    call queued behind it would be a period early for the next frame: skipped, no wait, nothing sent early."""
    probe: dict = {}
    late = _fly(ahead=True, delay_s=T, late_frame=40, probe=probe)
    sent = late[1]
    assert probe["skipped"] == 1 and late[5] == 1  # the one queued call; the one late sample
    headers = [deserialize_message(m, JointState).header.stamp for m in sent.sent]
    stamps = np.array([h.sec + h.nanosec * 1e-9 for h in headers])
    expected = T * np.array([k for k in range(1, 80) if k != 40])  # frame 40 missed
    np.testing.assert_allclose(stamps, expected, atol=1e-9)
    assert np.all(np.array(sent.at) >= stamps - 1e-9)  # no measurement before its instant
    # no wait went past its boundary: only the 78 on-time calls read the clock, 0.4 ms of readings each at most
    assert probe["monotonic_reads"] <= 78 * (5e-4 / 1e-5 + 2)
