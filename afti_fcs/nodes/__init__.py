"""The ROS 2 nodes of afti_fcs: thin wrappers around the numerical core.

Each node's matrices are tiny (at most 40 x 40): a multi-threaded BLAS only adds
threads that spin between calls (a whole core per node with OpenBLAS). One BLAS
thread per node process, set before numpy is first imported.
"""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
