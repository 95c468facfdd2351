"""Failure modes the failure injector can announce and the plant can apply.

The thesis' failure is the right horizontal tail floating free (no force, no
moment: its column of the control matrix is zeroed, Eq. 2-41). The same
mechanism applies to any one physical surface, so each gets a name here;
only ``right_tail_floating`` is designed and published in Eslinger (1984).
Thrust cannot float.
"""

from __future__ import annotations

from dataclasses import dataclass

from afti_fcs.core.errors import UnknownNameError
from afti_fcs.core.indices import Surface


@dataclass(frozen=True)
class FailureMode:
    """A surface that stops producing force and moment.

    Attributes
    ----------
    name : str
        E.g. ``right_tail_floating``.
    surface : Surface
        The surface that floats free.
    description : str
        One line for events and reports.
    """

    name: str
    surface: Surface
    description: str


FAILURE_MODES: dict[str, FailureMode] = {
    f"{s.label}_floating": FailureMode(
        name=f"{s.label}_floating",
        surface=s,
        description=f"{s.label.replace('_', ' ')} free-floating (no force, no moment)",
    )
    for s in Surface
    if s is not Surface.THRUST
}
"""Every failure mode, keyed by name."""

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


def failure_for_surface(label: str) -> FailureMode:
    """The floating failure of the surface labelled ``label`` (e.g. ``right_tail``)."""
    return failure_mode(f"{label}_floating")
