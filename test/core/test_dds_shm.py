"""clean_orphaned_segments: removes Fast DDS files of dead processes only (in a tmp dir)."""

from __future__ import annotations

import fcntl
import os
import subprocess
import sys
from pathlib import Path

import pytest

from afti_fcs.dds_shm import clean_orphaned_segments

HOLD_LOCK = """
import fcntl, sys, time
f = open(sys.argv[1], "r+")
fcntl.flock(f, fcntl.LOCK_EX)
print("locked", flush=True)
sys.stdin.read()  # until the test closes our stdin
"""


def _segment(directory: Path, name: str, *, semaphore: bool = False) -> list[Path]:
    files = [directory / name, directory / f"{name}_el"]
    if semaphore:
        files.append(directory / f"sem.{name}_mutex")
    for f in files:
        f.write_bytes(b"\0" * 16)
    return files


@pytest.fixture
def locked_by_child(tmp_path):
    """A live process (a child of this test) holding the lock of ``fastrtps_port7411``."""
    files = _segment(tmp_path, "fastrtps_port7411", semaphore=True)
    child = subprocess.Popen(
        [sys.executable, "-c", HOLD_LOCK, str(files[1])], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    try:
        assert child.stdout.readline().strip() == "locked"
        yield files
    finally:
        child.stdin.close()
        child.wait(timeout=10)


def test_orphans_are_removed_with_their_semaphore(tmp_path):
    orphan = _segment(tmp_path, "fastrtps_port7413", semaphore=True)
    participant = _segment(tmp_path, "fastrtps_0123456789abcdef")
    unrelated = tmp_path / "other_segment"
    unrelated.write_bytes(b"x")
    removed = clean_orphaned_segments(tmp_path)
    assert sorted(removed) == sorted(orphan + participant)
    assert not any(p.exists() for p in orphan + participant)
    assert unrelated.exists()


def test_segment_of_a_live_process_is_kept(tmp_path, locked_by_child):
    orphan = _segment(tmp_path, "fastrtps_port7413", semaphore=True)
    removed = clean_orphaned_segments(tmp_path)
    assert sorted(removed) == sorted(orphan)
    assert all(p.exists() for p in locked_by_child)


def test_lock_held_in_this_process_by_another_descriptor(tmp_path):
    files = _segment(tmp_path, "fastrtps_abcdef0123456789")
    fd = os.open(files[1], os.O_RDWR)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        assert clean_orphaned_segments(tmp_path) == []
        assert all(p.exists() for p in files)
    finally:
        os.close(fd)
    # Once released, it is an orphan.
    assert sorted(clean_orphaned_segments(tmp_path)) == sorted(files)


def test_missing_directory(tmp_path):
    assert clean_orphaned_segments(tmp_path / "absent") == []
