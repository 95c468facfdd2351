"""Errors raised by the afti_fcs numerical core.

One base class so callers (the CLI, the nodes) can turn any user error into one
clear line; subclasses say which kind of thing went wrong.
"""

from __future__ import annotations


class AftiError(Exception):
    """Base class of every error the package raises on purpose."""


class ConfigError(AftiError, ValueError):
    """A data or params file is missing, malformed, incomplete or out of range."""


class UnknownNameError(ConfigError):
    """An unknown flight condition, maneuver, model or other enumerated name."""


class DesignError(AftiError):
    """The Porter design cannot be carried out (e.g. a singular [FB])."""


class SimulationError(AftiError):
    """A simulation was asked for something it cannot do (e.g. NaN input)."""


class MessageError(AftiError):
    """A message on a topic does not have the expected names, length or finite values."""
