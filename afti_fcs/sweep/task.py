"""The function a sweep's Dask tasks name: :func:`fly_packed_chunk`, in a module that imports nothing.

Distributed's scheduler unpickles the task graph it is sent, so it imports
the module of every function a task names. Naming
:func:`afti_fcs.sweep.runner.run_chunk` made a separate ``dask scheduler``
import numpy, scipy and pyarrow on a sweep's first chunk (measured: the first
chunk back 1.1 s after it was sent, against 0.25 s with this module). The
simulator is imported where the task runs, on a worker, which has it
preloaded (:data:`~afti_fcs.sweep.runner.WORKER_PRELOAD`).
"""

from __future__ import annotations

import pickle
from typing import Any


def fly_packed_chunk(packed: bytes) -> Any:
    """:func:`~afti_fcs.sweep.runner.run_chunk` of a pickled :class:`~afti_fcs.sweep.spec.Chunk`: its ``pyarrow.Table``.

    The chunk travels as one pickle: handed the Chunk itself, Dask walks every
    field of its points looking for dependencies (0.5 s on the client and about
    1 s on fresh workers per 10,000 scenarios).
    """
    from afti_fcs.sweep import runner  # a worker's preloaded module; looked up at call time, so a test can patch it

    return runner.run_chunk(pickle.loads(packed))
