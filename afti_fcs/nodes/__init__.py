"""The ROS 2 nodes of afti_fcs: thin wrappers around the numerical core.

Each node's matrices are tiny (at most 40 x 40): a multi-threaded BLAS only adds
threads that spin between calls (a whole core per node with OpenBLAS). One BLAS
thread per node process, set before numpy is first imported.

SIGUSR1 makes a node write the Python stack of every thread to stderr (its log),
even when it is stuck inside C++: the launcher sends it before it kills a node
that did not stop, so the log says where it hung. (Imported where stderr has no
file descriptor, e.g. in a notebook, it goes without.)
"""

import faulthandler
import io
import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from afti_fcs.wire.startup import STACK_DUMP_SIGNAL  # noqa: E402 -- after the BLAS variables

try:
    faulthandler.register(STACK_DUMP_SIGNAL, all_threads=True)
except io.UnsupportedOperation:
    # sys.stderr without a file descriptor (a notebook, a captured test): the nodes are imported as a
    # library there, not run as the launcher's processes, so no SIGUSR1 will ask for the stacks.
    pass
