"""Declare and validate node parameters: one call per parameter, one clear error.

Every parameter gets a ``ParameterDescriptor`` (description, range, read-only
for structural values), so ``ros2 param describe`` documents it and an
out-of-range override fails at declaration. Failures are re-raised as
:class:`~afti_fcs.core.errors.ConfigError` naming the node and parameter,
which :func:`afti_fcs.nodes.startup.run_node` prints as one line.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import ParameterException, ParameterUninitializedException
from rclpy.node import Node
from rclpy.parameter import Parameter

from afti_fcs.core.cases import check_maneuver
from afti_fcs.core.errors import AftiError, ConfigError
from afti_fcs.core.failures import FAILURE_MODES, THESIS_FAILURE, FailureMode, failure_mode
from afti_fcs.core.flight_conditions import check_name
from afti_fcs.core.indices import FLIGHT_CONDITIONS, MANEUVERS, ModelKind

T = TypeVar("T")

_TYPES = {
    bool: Parameter.Type.BOOL,
    int: Parameter.Type.INTEGER,
    float: Parameter.Type.DOUBLE,
    str: Parameter.Type.STRING,
}


def declare(
    node: Node,
    name: str,
    default: Any,
    description: str,
    *,
    value_type: type | None = None,
    low: float | None = None,
    high: float | None = None,
    choices: Sequence[str] | None = None,
    read_only: bool = True,
) -> Any:
    """Declare ``name`` on ``node`` and return its value.

    Parameters
    ----------
    default : object
        Default value; ``None`` makes the parameter required (``value_type``
        then gives its type).
    low, high : float, optional
        Inclusive range (numbers); checked by rclpy at declaration.
    choices : sequence of str, optional
        Allowed values of a string parameter.

    Raises
    ------
    ConfigError
        Wrong type, out of range, not one of ``choices``, or required and missing.
    """
    kind = value_type or type(default)
    desc = ParameterDescriptor(name=name, description=description, read_only=read_only)
    if low is not None or high is not None:
        lo = -math.inf if low is None else low
        hi = math.inf if high is None else high
        if kind is int:
            big = 2**62  # an IntegerRange needs finite ends
            lo_i = int(lo) if math.isfinite(lo) else -big
            hi_i = int(hi) if math.isfinite(hi) else big
            desc.integer_range = [IntegerRange(from_value=lo_i, to_value=hi_i, step=0)]
        else:
            desc.floating_point_range = [FloatingPointRange(from_value=float(lo), to_value=float(hi), step=0.0)]
    if choices:
        desc.additional_constraints = f"one of: {', '.join(choices)}"
    where = f"parameter '{name}'"
    try:
        if default is None:
            param = node.declare_parameter(name, _TYPES[kind], desc)
        else:
            param = node.declare_parameter(name, default, desc)
        value = param.value
    except ParameterUninitializedException:
        raise ConfigError(f"{where} is required ({description}) but the params file does not set it") from None
    except (ParameterException, TypeError, ValueError) as exc:
        raise ConfigError(f"{where}: {_reason(exc, kind, low, high)}") from None
    if kind is float and isinstance(value, int):  # a YAML "2" for a double
        value = float(value)
    if kind is float and not math.isfinite(value):
        raise ConfigError(f"{where} must be finite, found {value!r}")
    if choices and value not in choices:
        raise ConfigError(f"{where} must be one of {', '.join(choices)}; found '{value}'")
    return value


def _reason(exc: Exception, kind: type, low: float | None, high: float | None) -> str:
    text = str(exc)
    if "type" in text.lower():
        return f"expected a {kind.__name__} value ({text.splitlines()[0]})"
    if low is not None or high is not None:
        return f"out of range [{low}, {high}] ({text.splitlines()[0]})"
    return text.splitlines()[0]


def named(node: Node, name: str, check: Callable[[], T]) -> T:
    """Run ``check`` (a core constructor or lookup) and name ``name`` in its error."""
    try:
        return check()
    except AftiError as exc:
        raise ConfigError(f"parameter '{name}': {exc}") from None


def declare_case(node: Node) -> tuple[str, str]:
    """Declare the required ``flight_condition`` and ``maneuver`` and check them against the thesis' lists."""
    fc = declare(
        node, "flight_condition", None, f"flight condition, one of {', '.join(FLIGHT_CONDITIONS)}", value_type=str
    )
    named(node, "flight_condition", lambda: check_name(fc))
    maneuver = declare(node, "maneuver", None, f"maneuver, one of {', '.join(MANEUVERS)}", value_type=str)
    named(node, "maneuver", lambda: check_maneuver(maneuver))
    return fc, maneuver


def declare_model(node: Node, name: str, description: str) -> ModelKind:
    """Declare a healthy/failed parameter."""
    return ModelKind(declare(node, name, "healthy", description, choices=[k.value for k in ModelKind]))


def declare_failure(node: Node) -> FailureMode:
    """Declare ``failure_type`` (default: the thesis' right tail floating)."""
    name = declare(
        node, "failure_type", THESIS_FAILURE.name, "failure mode: <surface>_floating", choices=list(FAILURE_MODES)
    )
    return failure_mode(name)
