"""Real-time scheduling of a node's process: SCHED_FIFO for every thread, as a flight computer runs its loop.

Under the normal scheduler (CFS) a node woken by a message or its timer
waits its turn behind whatever else is runnable on the cores: on this
2-core machine, with the recorder and the other nodes running, the
plant -> controller -> plant round trip had a p99 of 12-14 ms and the
controller's period a p99 of 26-28 ms (T = 20 ms). With the plant's and the
controller's threads at SCHED_FIFO priority 50 the same runs gave 1.8-3.2 ms
and 20.3-20.8 ms (bench/bench_graph.py measures it). The thread that asks is
not enough: the DDS threads that receive the samples exist already, so every
thread of the process is set, and threads created later inherit the policy.

Setting it needs root or CAP_SYS_NICE; without either the node says so in
one line and runs on the normal scheduler. The kernel's RT throttling
(``/proc/sys/kernel/sched_rt_runtime_us``, 95 % by default) still leaves
the rest of the machine some time if a real-time thread never sleeps.
"""

from __future__ import annotations

import os
from pathlib import Path

MAX_PRIORITY = 98
"""Highest priority accepted (99 is left to the kernel's own watchdogs)."""


def _threads() -> list[int]:
    """The ids of this process's threads (0, this thread, where /proc is not there)."""
    try:
        return [int(t.name) for t in Path("/proc/self/task").iterdir()]
    except OSError:
        return [0]


def set_normal_scheduler() -> None:
    """Every thread of this process back on the normal scheduler (SCHED_OTHER), as after a SCHED_FIFO spell."""
    for tid in _threads():
        try:
            os.sched_setscheduler(tid, os.SCHED_OTHER, os.sched_param(0))
        except OSError:
            continue  # the thread ended meanwhile


def set_realtime_priority(priority: int) -> str | None:
    """Put every thread of this process on SCHED_FIFO at ``priority`` (1-98); 0 leaves the scheduler alone.

    Returns None on success (or for 0), else why it could not (the caller warns;
    nothing is raised: a node runs on the normal scheduler rather than not at all).
    """
    if priority <= 0:
        return None
    if not hasattr(os, "sched_setscheduler"):
        return "SCHED_FIFO is not available on this platform"
    param = os.sched_param(min(int(priority), MAX_PRIORITY))
    for tid in _threads():
        try:
            os.sched_setscheduler(tid, os.SCHED_FIFO, param)
        except ProcessLookupError:
            continue  # the thread ended meanwhile
        except PermissionError:
            return "SCHED_FIFO needs root or CAP_SYS_NICE (e.g. setcap cap_sys_nice+ep on the Python binary)"
        except OSError as exc:
            return f"SCHED_FIFO refused: {exc.strerror}"
    return None


CPU_DMA_LATENCY = Path("/dev/cpu_dma_latency")
"""Linux PM QoS: the longest wake-up latency the CPUs may have, in microseconds, while a process holds it open."""


class WakeupLatencyHold:
    """Keep every CPU out of the idle states slower to leave than ``microseconds``, while this object lives.

    The Linux PM QoS request that rt-tests' cyclictest makes (it writes 0): an
    idle CPU then waits in a shallow state, and with 0 by polling (here the
    haltpoll cpuidle driver of a KVM guest), so a message or a timer finds it
    awake. On this 2-core VM a woken idle vCPU is a large share of a real-time
    round trip (bench_graph with two busy loops hogging both cores gave shorter
    ones than an idle machine). Holding 0 (in a helper process) measured,
    interleaved A B A B (bench_graph 60 s, EventsExecutor, SCHED_FIFO): floor
    ping-pong p50 0.33/0.29 -> 0.22/0.17 ms, real-time round trip p50
    2.10/1.59 -> 1.84/1.21 ms, p99 2.80/3.28 -> 2.81/2.19 ms, the graph's CPU
    44/44 -> 39/34 % of a core. Lockstep, CPU-bound, does not gain
    (bench/profile_lockstep.py, three pairs: real-time factor 13.4/14.3/14.9
    without, 12.3/13.9/14.6 with). The cost is the idle CPUs' power (the host's
    vCPU threads spin). Needs root; else a reason.
    """

    def __init__(self, microseconds: int) -> None:
        self._fd: int | None = None
        self.refused: str | None = None
        try:
            fd = os.open(CPU_DMA_LATENCY, os.O_WRONLY)
        except FileNotFoundError:
            self.refused = f"{CPU_DMA_LATENCY} does not exist (no PM QoS in this kernel)"
            return
        except PermissionError:
            self.refused = f"writing {CPU_DMA_LATENCY} needs root"
            return
        try:
            os.write(fd, int(microseconds).to_bytes(4, "little", signed=True))  # the kernel reads an s32
        except OSError as exc:
            os.close(fd)
            self.refused = f"{CPU_DMA_LATENCY} refused {microseconds}: {exc.strerror}"
            return
        self._fd = fd  # the request stands while the descriptor is open

    @property
    def held(self) -> bool:
        """Whether the request stands."""
        return self._fd is not None

    def release(self) -> None:
        """Withdraw the request (closing the descriptor; the process's exit does it too)."""
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None
