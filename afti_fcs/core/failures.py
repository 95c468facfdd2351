"""Failure modes the failure injector can announce and the plant can apply.

The thesis' failure is the right horizontal tail floating free (no force, no
moment: its column of the control matrix is zeroed, Eq. 2-41); only that one
is designed and published in Eslinger (1984). Two more kinds are common in the
reconfiguration literature after it (e.g. the AFIT VISTA F-16 work of Menke
and Maybeck, 1995: hard and soft actuator failures):

- ``stuck``: the actuator jams; the surface stays at the deflection it had at
  the failure instant and keeps producing that force and moment;
- ``partial``: the surface keeps following its command but produces only a
  fraction (its effectiveness) of the force and moment, e.g. a surface partly
  shot away.

Every physical effector gets each kind here, named ``<surface>_<kind>``.
Thrust cannot float (an engine produces no "free" force); a stuck throttle and
a partial loss of thrust are modelled.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from enum import Enum

from afti_fcs.core.errors import ConfigError, UnknownNameError
from afti_fcs.core.indices import Surface


class FailureKind(str, Enum):
    """How a failed effector behaves."""

    FLOATING = "floating"
    STUCK = "stuck"
    PARTIAL = "partial"


PARTIAL_EFFECTIVENESS = 0.5
"""Effectiveness left after a ``partial`` failure unless one is given: half the surface.

A choice, not a thesis number: a mid value between a healthy surface (1) and a
floating one (0); studies sweep it with :meth:`FailureMode.with_effectiveness`.
"""


@dataclass(frozen=True)
class FailureMode:
    """One effector that fails, and how.

    Attributes
    ----------
    name : str
        E.g. ``right_tail_floating``.
    surface : Surface
        The effector that fails.
    description : str
        One line for events and reports.
    kind : FailureKind
        Floating (no force, no moment), stuck (frozen at its deflection at the
        failure instant) or partial (a fraction of its force and moment).
    effectiveness : float
        Fraction of the force and moment the effector still produces for its
        deflection: 0 floating, 1 stuck (the frozen deflection acts in full),
        in (0, 1) partial.
    """

    name: str
    surface: Surface
    description: str
    kind: FailureKind = FailureKind.FLOATING
    effectiveness: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.effectiveness <= 1.0:
            raise ConfigError(f"failure '{self.name}': effectiveness must be in [0, 1], found {self.effectiveness!r}")

    @property
    def commandable(self) -> bool:
        """Whether the controller can still move this effector (only a partial failure leaves it so)."""
        return self.kind is FailureKind.PARTIAL

    @property
    def partial_effectiveness(self) -> float | None:
        """The effectiveness a partial failure keeps; None for the other kinds (theirs is fixed by the kind)."""
        return self.effectiveness if self.kind is FailureKind.PARTIAL else None

    def with_effectiveness(self, effectiveness: float) -> FailureMode:
        """The same partial failure with another ``effectiveness`` (fraction in (0, 1))."""
        if self.kind is not FailureKind.PARTIAL:
            raise ConfigError(f"failure '{self.name}' is {self.kind.value}: only a partial one has an effectiveness")
        if not 0.0 < effectiveness < 1.0:
            raise ConfigError(f"failure '{self.name}': partial effectiveness must be in (0, 1), not {effectiveness!r}")
        label = self.surface.label.replace("_", " ")
        return replace(
            self,
            effectiveness=float(effectiveness),
            description=f"{label} at {effectiveness:.0%} effectiveness (force and moment scaled)",
        )


def _mode(surface: Surface, kind: FailureKind) -> FailureMode:
    label = surface.label.replace("_", " ")
    name = f"{surface.label}_{kind.value}"
    if kind is FailureKind.FLOATING:
        return FailureMode(name, surface, f"{label} free-floating (no force, no moment)", kind, 0.0)
    if kind is FailureKind.STUCK:
        return FailureMode(name, surface, f"{label} stuck at its deflection at the failure", kind, 1.0)
    mode = FailureMode(name, surface, "", kind, PARTIAL_EFFECTIVENESS)
    return mode.with_effectiveness(PARTIAL_EFFECTIVENESS)


FAILURE_MODES: dict[str, FailureMode] = {
    m.name: m
    for kind in FailureKind
    for s in Surface
    if not (s is Surface.THRUST and kind is FailureKind.FLOATING)
    for m in (_mode(s, kind),)
}
"""Every failure mode, keyed by name (partial ones at :data:`PARTIAL_EFFECTIVENESS`)."""

THESIS_FAILURE = FAILURE_MODES["right_tail_floating"]
"""The failure of Eslinger (1984): right horizontal tail free-floating."""


def failure_mode(name: str) -> FailureMode:
    """The failure mode called ``name``.

    Raises
    ------
    UnknownNameError
        ``name`` is not one of :data:`FAILURE_MODES`.
    """
    try:
        return FAILURE_MODES[name]
    except KeyError:
        raise UnknownNameError(f"unknown failure type '{name}'; expected one of {', '.join(FAILURE_MODES)}") from None


def failure_at(name: str, effectiveness: float | None) -> FailureMode:
    """The failure called ``name``; a partial one at ``effectiveness`` (fraction) when given, else its default.

    The other kinds have no effectiveness to set: ``effectiveness`` is ignored for them.
    """
    mode = failure_mode(name)
    if effectiveness is not None and mode.kind is FailureKind.PARTIAL:
        return mode.with_effectiveness(effectiveness)
    return mode


def failure_for_surface(label: str, kind: FailureKind = FailureKind.FLOATING) -> FailureMode:
    """The failure of ``kind`` of the surface labelled ``label`` (e.g. ``right_tail``)."""
    return failure_mode(f"{label}_{FailureKind(kind).value}")


def floating(surface: Surface) -> FailureMode:
    """The floating failure of ``surface``."""
    return failure_mode(f"{surface.label}_floating")
