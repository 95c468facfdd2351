"""Scripted command sequences: maneuver segments summed into one v(t).

One run can fly maneuver, failure, maneuver: each segment is a Table 4-1
maneuver with its own start time, magnitude and duration, and v(t) is the sum
of the segments' commands. A segment flown with the thesis' magnitude and
duration is the case's own command vector exactly (Tables 5-x, D-x), so a
one-segment schedule reproduces the batch simulator's command bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from afti_fcs.core.cases import load_case
from afti_fcs.core.errors import ConfigError
from afti_fcs.core.indices import Output, OutputVariant
from afti_fcs.core.maneuvers import Command, PulseConvention, Shape

FREE_ELEMENT: dict[str, Output] = {
    # The one free magnitude of each maneuver (Table 4-1); the others follow from it.
    "g_command": Output.A_NP,
    "pitch_pointing": Output.Q,
    "longitudinal_translation": Output.A_NP,
    "roll": Output.P,
    "sideforce": Output.A_YP,
    "yaw_pointing": Output.R,
    "lateral_translation": Output.A_YP,
}
"""Which command element a segment's ``magnitude`` sets (thesis units: g or rad/s)."""


@dataclass(frozen=True)
class Segment:
    """One maneuver of a scripted sequence.

    Attributes
    ----------
    maneuver : str
        One of the seven maneuvers.
    start_time_s : float
        When its command starts (s).
    magnitude : float or None
        The free element (g for accelerations, rad/s for rates); None: the thesis'.
    duration_s : float or None
        Pulse length (s) of a pulse maneuver; for a step maneuver, how long the
        step is held before it ramps back to zero (None: held to the end).
        None for a pulse: the thesis' pulse length.
    """

    maneuver: str
    start_time_s: float = 0.0
    magnitude: float | None = None
    duration_s: float | None = None


def thesis_magnitude(flight_condition: str, maneuver: str) -> float:
    """The magnitude Table 4-1/the case table commands for ``maneuver`` (g or rad/s)."""
    case = load_case(flight_condition, maneuver, "healthy")
    return case.command.magnitudes[FREE_ELEMENT[maneuver]]


def segment_command(
    flight_condition: str,
    segment: Segment,
    *,
    convention: PulseConvention = PulseConvention.HOLD_BETWEEN_RAMPS,
) -> Command:
    """The command of one segment, built from the case table of its maneuver.

    The case's vector is scaled by magnitude / thesis magnitude, which keeps the
    Table 4-1 ratios (q = 32.2/U A_np, r = 32.2/U A_yp) as printed.
    """
    if not np.isfinite(segment.start_time_s) or segment.start_time_s < 0.0:
        raise ConfigError(f"segment '{segment.maneuver}': start time must be >= 0 s, found {segment.start_time_s}")
    case = load_case(flight_condition, segment.maneuver, "healthy")
    base = replace(case.command, start_time_s=segment.start_time_s, convention=convention)
    if segment.magnitude is not None:
        if not np.isfinite(segment.magnitude):
            raise ConfigError(f"segment '{segment.maneuver}': magnitude must be finite, found {segment.magnitude}")
        reference = base.magnitudes[FREE_ELEMENT[segment.maneuver]]
        scale = segment.magnitude / reference
        base = replace(base, magnitudes=tuple(m * scale for m in base.magnitudes))
    if segment.duration_s is not None:
        if not np.isfinite(segment.duration_s) or segment.duration_s <= 0.0:
            raise ConfigError(f"segment '{segment.maneuver}': duration must be > 0 s, found {segment.duration_s}")
        base = replace(base, shape=Shape.PULSE, pulse_length_s=segment.duration_s)
    return base


@dataclass(frozen=True)
class CommandSchedule:
    """v(t) as the sum of segment commands (thesis units)."""

    commands: tuple[Command, ...]
    variant: OutputVariant

    def value(self, t: float) -> np.ndarray:
        """Command vector at time ``t`` (s)."""
        total = np.zeros(len(Output))
        for command in self.commands:
            total = total + command.value(t)
        return total

    @property
    def end_time_s(self) -> float:
        """When the last segment has reached its final value (s)."""
        return max(c.end_time_s for c in self.commands)


def command_schedule(
    flight_condition: str,
    segments: list[Segment],
    *,
    convention: PulseConvention = PulseConvention.HOLD_BETWEEN_RAMPS,
) -> CommandSchedule:
    """Build the schedule of ``segments`` at ``flight_condition``.

    Raises
    ------
    ConfigError
        No segment, or segments that need different output sets (the roll
        maneuver commands r - p alpha_T instead of r, Eq. 4-11).
    """
    if not segments:
        raise ConfigError("a command schedule needs at least one segment")
    variants = {OutputVariant.ROLL if s.maneuver == "roll" else OutputVariant.STANDARD for s in segments}
    if len(variants) > 1:
        raise ConfigError(
            "the roll maneuver commands r - p alpha_T instead of r (Eq. 4-11): "
            "it cannot share a run with other maneuvers"
        )
    commands = tuple(segment_command(flight_condition, s, convention=convention) for s in segments)
    return CommandSchedule(commands=commands, variant=variants.pop())
