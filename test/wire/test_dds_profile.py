"""The Fast DDS profile every afti_fcs process loads (afti_fcs/wire/dds_profile.py, config/fastdds/).

What it changes is how often a shared-memory port's listener wakes while it waits: every
healthy_check_timeout_ms / 3 (Fast DDS 2.14, SharedMemGlobal.hpp), 30 ms with the profile's 90 ms and
333 ms with Fast DDS's 1000 ms. The same third is how long a process opening that port sleeps when the
listener has not woken since the port's watchdog last looked: the 333 ms stalls of the real-time loop.
A participant alone on its domain gets no messages, so its listeners wake only at those timeouts.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from support.process import ros_env

from afti_fcs.wire.dds_profile import FAST_DDS_DEFAULTS_XML, PROFILE_ENV, profile_path, use_afti_profile

# A participant alone on the test's domain: how often each of its shared-memory listeners woke in 1.5 s.
_LISTENER_WAKES = """
import json, os, time
from afti_fcs.wire.dds_profile import use_afti_profile
use_afti_profile()
import rclpy
rclpy.init()
node = rclpy.create_node("profile_probe")
def switches():
    out = {}
    for tid in os.listdir("/proc/self/task"):
        name = open(f"/proc/self/task/{tid}/comm").read().strip()
        if name.startswith("dds.shm.") and name != "dds.shm.wdog":
            status = open(f"/proc/self/task/{tid}/status").read()
            out[name] = int(status.split("voluntary_ctxt_switches:")[1].split()[0])
    return out
time.sleep(0.5)
before = switches()
time.sleep(1.5)
after = switches()
print(json.dumps({name: after[name] - before[name] for name in before}))
"""


def _listener_wakes(env: dict[str, str]) -> dict[str, int]:
    done = subprocess.run([sys.executable, "-c", _LISTENER_WAKES], env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_the_profile_is_shipped_and_names_the_shared_memory_check():
    text = profile_path().read_text(encoding="utf-8")
    assert "<type>SHM</type>" in text and "<healthy_check_timeout_ms>90</healthy_check_timeout_ms>" in text


def test_the_profile_is_set_unless_the_user_named_one_or_another_middleware():
    env: dict[str, str] = {}
    assert use_afti_profile(env) == profile_path() and env[PROFILE_ENV] == str(profile_path())
    mine = {"FASTDDS_DEFAULT_PROFILES_FILE": "/home/me/profiles.xml"}
    assert str(use_afti_profile(mine)) == "/home/me/profiles.xml" and PROFILE_ENV not in mine
    cyclone = {"RMW_IMPLEMENTATION": "rmw_cyclonedds_cpp"}
    assert use_afti_profile(cyclone) is None and PROFILE_ENV not in cyclone


@pytest.mark.graph
def test_fast_dds_takes_the_profile_under_localhost_discovery(domain, tmp_path):
    """rmw_fastrtps appends its own shared-memory transport under LOCALHOST; the profile's must own the ports."""
    default = tmp_path / "fast_dds_defaults.xml"
    default.write_text(FAST_DDS_DEFAULTS_XML, encoding="utf-8")
    with_profile = _listener_wakes(ros_env(domain))
    without = _listener_wakes(ros_env(domain, **{PROFILE_ENV: str(default)}))
    assert with_profile and without, "no shared-memory listener threads (dds.shm.<port>) found"
    # 1.5 s of waiting: about 50 wake-ups at 30 ms, about 4-5 at 333 ms.
    assert min(with_profile.values()) >= 25, with_profile
    assert max(without.values()) <= 10, without
