"""A stand-in for a node's clock in tests that drive a node by hand."""

from __future__ import annotations


class WallClock:
    """The wall time a test sets (``wall["t"]``, s), moved on by ``wall["tick"]`` s at every reading.

    Stands in for ``node.get_clock()`` and ``node.now_ns()``: ``now().nanoseconds`` reads it (a busy
    wait on it ends when the tick is set).
    """

    def __init__(self, wall: dict[str, float]) -> None:
        self.wall = wall

    def stand_in_for(self, node) -> None:
        """Be ``node``'s clock: its ``get_clock()`` and its ``now_ns()`` (which reads the system clock in real time)."""
        node.get_clock = lambda: self
        node.now_ns = lambda: self.nanoseconds

    def now(self) -> WallClock:
        return self

    @property
    def nanoseconds(self) -> int:
        self.wall["t"] += self.wall.get("tick", 0.0)
        return int(self.wall["t"] * 1e9)
