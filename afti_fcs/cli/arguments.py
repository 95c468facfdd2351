"""Checked number arguments for the ``afti-fcs`` commands: one argparse ``type`` factory, one wording."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable


def number(
    *,
    integer: bool = False,
    finite: bool = True,
    above: float | None = None,
    minimum: float | None = None,
    maximum: float | None = None,
    noun: str | None = None,
) -> Callable[[str], float | int]:
    """An argparse ``type``: the text as a float (an int if ``integer``) within its bounds, else one-line error.

    ``above`` is an open lower bound, ``minimum`` and ``maximum`` closed ones;
    ``finite`` False lets NaN and inf through (for a core that names the parameter itself).
    """
    noun = noun or ("a whole number" if integer else "a number")
    bounds = [f"> {above:g}" if above is not None else "", f">= {minimum:g}" if minimum is not None else "",
              f"<= {maximum:g}" if maximum is not None else ""]  # fmt: skip
    wanted = " and ".join(b for b in bounds if b)

    def parse(text: str) -> float | int:
        try:
            value = int(text) if integer else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {noun}, found '{text}'") from None
        if finite and not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"expected a finite {noun.removeprefix('a ')}, found '{text}'")
        if (
            (above is not None and not value > above)
            or (minimum is not None and not value >= minimum)
            or (maximum is not None and not value <= maximum)
        ):
            raise argparse.ArgumentTypeError(f"expected {noun} {wanted}, found '{text}'")
        return value

    return parse


def namespace(text: str) -> str:
    """An argparse ``type``: a ROS namespace (``/jet2``; ``/`` the root), else a one-line error saying why."""
    from rclpy.exceptions import InvalidNamespaceException
    from rclpy.validate_namespace import validate_namespace

    try:
        validate_namespace(text)
    except InvalidNamespaceException as exc:
        # rclpy's message: "Invalid namespace: <why>:\n<text>\n<caret>"; its first line says why
        why = str(exc).splitlines()[0].removeprefix("Invalid namespace: ").rstrip(":")
        raise argparse.ArgumentTypeError(f"'{text}' is not a ROS namespace: {why}") from None
    return text


def add_namespace_argument(parser: argparse.ArgumentParser, what: str) -> None:
    """``--namespace NS`` (:func:`namespace`, default ``/``, the root) on ``parser``; ``what`` it does, for the help."""
    parser.add_argument(
        "--namespace", type=namespace, default="/", metavar="NS",
        help=f"{what} (/jet2: a graph run with -r __ns:=/jet2; default /)",
    )  # fmt: skip
