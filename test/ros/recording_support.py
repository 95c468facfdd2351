"""Helpers of the recorder/playback ROS tests: environment and the recorder process."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def ros_env(domain_id: int) -> dict[str, str]:
    """Environment of a ROS process of these tests: loopback discovery, the test's own domain."""
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", PYTHONUNBUFFERED="1")
    env.pop("ROS_SECURITY_ENABLE", None)
    return env


def start_recorder(path: Path, domain_id: int, *params: str) -> subprocess.Popen:
    """Start recorder_node (as a module: works before the console script is installed)."""
    args = [sys.executable, "-m", "afti_fcs.nodes.recorder_node", "--ros-args", "-p", f"output_path:={path}"]
    for p in params:
        args += ["-p", p]
    return subprocess.Popen(
        args, cwd=REPO, env=ros_env(domain_id), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
