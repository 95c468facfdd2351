"""failure_injector_node: announces the surface failure, on schedule or by hand.

Publishes the failure event on /afti/failure (latched, so a node that joins
late still sees it), stamped with the failure instant, at ``failure_time_s``
of run time (negative: none scheduled), and offers the std_srvs/Trigger
service /afti/failure_injector/trigger to inject it now. The failure type is
a parameter: ``<surface>_floating|stuck|partial`` for any physical surface
(the thesis' is ``right_tail_floating``); a partial one keeps
``failure_effectiveness`` of its force and moment, which the event and the
status carry, so the plant and the controller fly that one.

Lockstep: it publishes /afti/failure/status for every sample j (healthy, or
the failure if it happens before t_j+1), which the plant and the controller
wait for, so they split the step at exactly the failure time. One message
covers a run of samples with the same status (its ``samples`` key): one per
tick while nothing changes, two at the failure. The status
travels ahead of the tick: on tick k it is sent for the samples up to
k + ``lockstep_lead_samples`` not sent yet (never past the run's last sample,
which the tick carries), so the loop never waits for it. A sent status is a
promise: the scheduled failure is known in advance, and a by-hand trigger
fails the surface at the first sample not yet promised (t = that sample's
time, at most ``lockstep_lead_samples`` T after the tick; 0 puts it at the
next sample boundary). The failure event is announced when the tick reaches
the failure's period (scheduled) or at once (by hand), as without the lead.
"""

from __future__ import annotations

import sys
from dataclasses import replace

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from afti_fcs.core.simulation import FAILURE_TIME_EPS
from afti_fcs.nodes import specs
from afti_fcs.nodes.base import AftiNode, Mode
from afti_fcs.wire import topics
from afti_fcs.wire.lockstep import LeadWindow, read_tick, runs, sample_index
from afti_fcs.wire.messages import stamp_ns
from afti_fcs.wire.records import MAX_SPAN_SAMPLES, EventKind, FailureEvent, FailureStatus
from afti_fcs.wire.startup import console_script


class FailureInjectorNode(AftiNode):
    """The failure injector (see module docstring)."""

    PARAMETERS = specs.FAILURE_INJECTOR

    def __init__(self) -> None:
        super().__init__()
        self.failure = specs.failure_of(self.parameter)
        # sent with every event and status of a partial failure (a key only then; the others have none)
        self.effectiveness = self.failure.partial_effectiveness
        self.failure_time_s = self.parameter("failure_time_s")
        self.scheduled = self.failure_time_s >= 0.0
        self.failed_at_s: float | None = None
        self.source = ""
        self.window = LeadWindow(self.parameter("lockstep_lead_samples"))
        self.event_pub = self.create_publisher(DiagnosticArray, topics.FAILURE.relative, topics.FAILURE.qos)
        self.status_pub = self.create_publisher(
            DiagnosticArray, topics.FAILURE_STATUS.relative, topics.FAILURE_STATUS.qos
        )
        service = self.create_service(Trigger, topics.relative(topics.TRIGGER_SERVICE), self._on_trigger)
        if self.mode is Mode.LOCKSTEP:
            self.subscribe(topics.TICK, self._on_tick)
        when = f"at t = {self.failure_time_s} s" if self.scheduled else "by hand only"
        kept = "" if self.effectiveness is None else f" ({self.effectiveness:.0%} effective)"
        self.get_logger().info(f"{self.failure.name}{kept} {when} (service {service.srv_name})")

    def _event(self) -> FailureEvent | None:
        if self.failed_at_s is None:
            return None
        return self._event_at(self.failed_at_s, self.source)

    def _event_at(self, t_s: float, source: str) -> FailureEvent:
        """The failure's record, at run time ``t_s`` (s)."""
        return FailureEvent(self.failure.name, t_s, source, self.effectiveness)

    def _fail(self, t_s: float, source: str) -> None:
        """The surface fails at run time ``t_s``: publish the latched event and log it."""
        if self.failed_at_s is not None:
            return
        self.failed_at_s = t_s
        self.source = source
        stamp = (self.run_start_ns or 0) + int(round(t_s * 1e9))
        self.event_pub.publish(self._event_at(t_s, source).to_msg(stamp))
        self.publish_event(
            EventKind.FAILURE, stamp, level=DiagnosticStatus.ERROR, failure_type=self.failure.name, source=source
        )

    def _before_end_of(self, t_s: float, j: int) -> bool:
        """Whether run time ``t_s`` falls before the end of sample j's period, t_j+1 (the batch's rule)."""
        return t_s < (j + 1) * self.period_s - FAILURE_TIME_EPS * self.period_s

    def _scheduled_by(self, j: int) -> bool:
        """Whether the scheduled failure (not superseded by a trigger) happens within sample j's period or before."""
        return self.scheduled and self.failed_at_s is None and self._before_end_of(self.failure_time_s, j)

    def _status(self, j: int) -> FailureStatus:
        """The status of sample j: the failure if it happens before t_j+1 (scheduled or triggered), else healthy."""
        if self._scheduled_by(j):
            return FailureStatus(self.failure.name, self._event_at(self.failure_time_s, "scheduled"))
        return FailureStatus(self.failure.name, self._event())

    def _on_tick(self, msg: JointState) -> None:
        k = sample_index(stamp_ns(msg.header.stamp), self.period_ns)
        if self._scheduled_by(k):
            self._fail(self.failure_time_s, "scheduled")  # announced when the loop reaches it, as without the lead
        for first, n, status in runs(self.window.on_tick(k, *read_tick(msg)), self._status, MAX_SPAN_SAMPLES):
            self.status_pub.publish(replace(status, samples=n).to_msg(first * self.period_ns))

    def on_run_start(self) -> None:
        """Real time: arm the one-shot timer of the scheduled failure."""
        if self.scheduled:
            delay = max(0.0, self.failure_time_s - self.run_time_s(self.now_ns()))
            self.one_shot = self.create_timer(delay, self._on_schedule)

    def _on_schedule(self) -> None:
        self.one_shot.cancel()
        self._fail(self.run_time_s(self.now_ns()), "scheduled")

    def _on_trigger(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        if self.failed_at_s is not None:
            response.success = False
            response.message = f"{self.failure.name} already injected at t = {self.failed_at_s:.3f} s"
            return response
        if self.mode is Mode.LOCKSTEP:
            if self.window.last >= 0 and self._scheduled_by(self.window.last):
                # The scheduled failure is promised already (sent ahead): it stands; announce it now.
                self._fail(self.failure_time_s, "scheduled")
                return self._on_trigger(request, response)
            t_s = self.window.next_index * self.period_s  # the first sample not promised healthy yet
        elif self.run_start_ns is None:
            response.success = False
            response.message = "the run has not started (no /afti/run_start yet)"
            return response
        else:
            t_s = self.run_time_s(self.now_ns())
        self._fail(t_s, "service")
        response.success = True
        response.message = f"{self.failure.name} injected at t = {t_s:.3f} s"
        return response

    def diagnostic_status(self) -> tuple[bytes, str, dict[str, object]]:
        """Whether the failure has been injected."""
        event = self._event()
        if event is None:
            armed: dict[str, object] = {"failure_type": self.failure.name}
            if self.effectiveness is not None:
                armed["effectiveness"] = self.effectiveness
            return DiagnosticStatus.OK, "armed" if self.scheduled else "idle", armed
        return DiagnosticStatus.ERROR, self.failure.description, event.values()


main = console_script(FailureInjectorNode, specs.SPECS.values())
"""Console script ``failure_injector_node``."""

if __name__ == "__main__":
    sys.exit(main())
