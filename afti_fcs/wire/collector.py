"""Python's garbage collector kept off a node's loop: start-up objects frozen, every pause measured.

A full (generation 2) collection walks every object the collector tracks. In a
node process, once rclpy, numpy, scipy and the node's designs are loaded, that
is about 84,000 objects, and one such collection took 50-60 ms on this 2-core
machine: two to three frames of the 50 Hz loop, in whichever callback
happened to allocate the object that tipped the count. The collector starts
one on its own once the objects that survived younger collections since the
last reach a quarter of the long-lived ones; how soon depends on what a node
keeps (none came in a 240 s real-time run of the graph here, bench_graph),
but the run should not depend on it.

:func:`freeze_start_up` collects once and moves every object left into the
permanent generation (:func:`gc.freeze`; they are objects made
at start-up that live as long as the process). Later collections then walk
only what was made since. :class:`CollectorPauses` measures every collection
after that (through :data:`gc.callbacks`), for the node's diagnostics: the
pauses of the run, not of start-up.
"""

from __future__ import annotations

import gc
import time


def freeze_start_up() -> int:
    """Collect what start-up left as garbage, then freeze the rest; return how many objects are frozen.

    From then on :func:`process_pauses` counts the collections: the run's, not start-up's.
    """
    pauses = process_pauses()
    pauses.armed = False  # this collection is start-up's
    gc.collect()
    gc.freeze()
    pauses.armed = True
    return gc.get_freeze_count()


class CollectorPauses:
    """Count the garbage collector's runs in this process once armed, and the longest pause (s)."""

    def __init__(self) -> None:
        self.armed = False
        """Whether collections count (:func:`freeze_start_up` arms the process's)."""
        self.collections = 0
        self.full_collections = 0
        """Generation 2 runs: the ones that walk every unfrozen object."""
        self.max_pause_s = 0.0
        self._started: float | None = None
        gc.callbacks.append(self._on_collection)

    def _on_collection(self, phase: str, info: dict[str, int]) -> None:
        if phase == "start":
            self._started = time.perf_counter()
            return
        if self._started is None:
            return  # installed during a collection
        pause = time.perf_counter() - self._started
        self._started = None
        if not self.armed:
            return
        self.collections += 1
        self.full_collections += int(info.get("generation") == 2)
        self.max_pause_s = max(self.max_pause_s, pause)

    def close(self) -> None:
        """Stop measuring."""
        if self._on_collection in gc.callbacks:
            gc.callbacks.remove(self._on_collection)


_PROCESS_PAUSES: CollectorPauses | None = None


def process_pauses() -> CollectorPauses:
    """The measurement of the process (one: the collector is the process's, not a node's)."""
    global _PROCESS_PAUSES
    if _PROCESS_PAUSES is None:
        _PROCESS_PAUSES = CollectorPauses()
    return _PROCESS_PAUSES
