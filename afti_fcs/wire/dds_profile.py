"""The Fast DDS profile every afti_fcs process loads: shared-memory ports that open without a 333 ms stall.

Fast DDS (2.14, the Jazzy wheels') checks a shared-memory port as it opens it,
the first time a process sends to another (``Port::healthy_check`` in
SharedMemGlobal.hpp): when a listener of the port has not woken since the port's
watchdog last looked, the opening thread sleeps ``healthy_check_timeout_ms / 3``
and looks again, and the process's sends wait behind it. With the default of
1000 ms that is 333 ms, the 300-353 ms gaps in the real-time loop's commands
when a standby controller joined mid-run and at a run's first samples
(docs/time_and_scheduling.md). ``config/fastdds/afti_fcs_profiles.xml`` sets
90 ms (a 30 ms sleep); its comment says what that costs.

A process loads it when :func:`use_afti_profile` runs before ``rclpy.init``: the
nodes (afti_fcs/wire/startup.py), ``afti-fcs topics``, ``echo``, ``live`` and ``play``. A
profile the user names (``FASTRTPS_DEFAULT_PROFILES_FILE`` or
``FASTDDS_DEFAULT_PROFILES_FILE``) wins, and another middleware
(``RMW_IMPLEMENTATION``) is left alone. The timeout is the listening port's:
a participant without the profile (the ros2 CLI, rviz) joining the graph can
still stall a loop's send to it by 333 ms.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping
from pathlib import Path

from afti_fcs.core.data_files import config_dir

PROFILE_ENV = "FASTRTPS_DEFAULT_PROFILES_FILE"
"""The variable Fast DDS 2.x reads its default XML profiles file from."""
PROFILE_ENVS = (PROFILE_ENV, "FASTDDS_DEFAULT_PROFILES_FILE")
"""Either names the user's own profile, which then wins."""
FAST_DDS_DEFAULTS_XML = (
    '<?xml version="1.0"?><profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"/>\n'
)
"""A profiles file naming nothing: a process pointed at it runs on Fast DDS's own defaults (to compare against)."""
FAST_DDS_RMW = "rmw_fastrtps_cpp"
"""The middleware the profile is for (the Jazzy default)."""


def profile_path() -> Path:
    """The shipped Fast DDS profile (``config/fastdds/afti_fcs_profiles.xml``)."""
    return config_dir() / "fastdds" / "afti_fcs_profiles.xml"


def use_afti_profile(environ: MutableMapping[str, str] | None = None) -> Path | None:
    """Point Fast DDS at the shipped profile unless the user named one; return the profile in force here.

    That is the user's profile if one is named, else the shipped one; None when the middleware is not
    Fast DDS or the shipped file is missing. Call before ``rclpy.init``: Fast DDS reads the variable as it
    creates the participant.
    """
    env = os.environ if environ is None else environ
    if env.get("RMW_IMPLEMENTATION", FAST_DDS_RMW) != FAST_DDS_RMW:
        return None
    named = next((env[name] for name in PROFILE_ENVS if env.get(name)), None)
    if named:
        return Path(named)
    path = profile_path()
    if not path.is_file():
        return None  # an install without the file: Fast DDS's defaults, as before
    env[PROFILE_ENV] = str(path)
    return path
