"""Remove the Fast DDS shared-memory files that killed processes left behind.

Fast DDS keeps, per participant and per listening port, a segment
``/dev/shm/fastrtps_<id>`` and a lock file ``fastrtps_<id>_el`` that its owner
holds with ``flock`` while it lives (``port`` segments also have a named
semaphore ``sem.fastrtps_<id>_mutex``). A process killed with SIGKILL never
removes them. A lock file that nobody holds any more marks an orphan: this
module takes the lock to prove it, then deletes the segment, the lock file
and the semaphore. Files of live processes are never touched.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

SHM_DIR = Path("/dev/shm")


def _orphaned(lock_file: Path) -> bool:
    try:
        fd = os.open(lock_file, os.O_RDWR)
    except OSError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return False  # a live process holds it
    else:
        fcntl.flock(fd, fcntl.LOCK_UN)
        return True
    finally:
        os.close(fd)


def clean_orphaned_segments(directory: Path = SHM_DIR) -> list[Path]:
    """Delete the Fast DDS segments no live process holds; return what was removed."""
    removed: list[Path] = []
    if not directory.is_dir():
        return removed
    for lock_file in sorted(directory.glob("fastrtps_*_el")):
        if not _orphaned(lock_file):
            continue
        name = lock_file.name[: -len("_el")]
        for path in (directory / name, lock_file, directory / f"sem.{name}_mutex"):
            try:
                path.unlink()
                removed.append(path)
            except FileNotFoundError:
                pass
    return removed
