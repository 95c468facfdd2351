"""Fixtures of the ROS tests: a domain of their own, loopback DDS, the node graph, clean-up.

Every node is a real process (launch_testing is not on PyPI); each test gets a
ROS_DOMAIN_ID from domain_coordinator so parallel runs never cross-talk, and
Fast DDS segments left by killed processes are removed after each test.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import domain_coordinator
import pytest

from afti_fcs.dds_shm import clean_orphaned_segments
from afti_fcs.launcher import CONTROL_NODES, NodeExit, NodeGraph, NodeSpec

sys.path.insert(0, str(Path(__file__).parent))

from collector import Collector  # noqa: E402
from recording_support import ros_env as node_env  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
PARAMS = REPO / "config" / "params"


@pytest.fixture
def domain() -> Iterator[int]:
    """A ROS_DOMAIN_ID no other process on this machine is using."""
    with domain_coordinator.domain_id() as domain_id:
        yield domain_id


@pytest.fixture
def ros_env(domain: int) -> dict[str, str]:
    """Environment for node processes: loopback discovery, this test's domain, no security."""
    return node_env(domain)


@pytest.fixture(autouse=True)
def _clean_shm() -> Iterator[None]:
    yield
    clean_orphaned_segments()


@dataclass
class GraphRun:
    """What a test run of the graph left: every node's exit and what the collector heard."""

    exits: list[NodeExit]
    plant_returncode: int | None
    collector: Collector

    def exit_of(self, name: str) -> NodeExit:
        """The exit of node ``name``."""
        return next(e for e in self.exits if e.name == name)

    def assert_clean(self) -> None:
        """The plant finished and no node failed; else name each culprit with its exit and log tail."""
        culprits = [e for e in self.exits if e.failed or (e.name == "plant_node" and self.plant_returncode != 0)]
        report = "\n".join(f"{e.name} exited {e.returncode}; its log ends:\n{e.tail(20)}" for e in culprits)
        assert self.plant_returncode == 0 and not culprits, f"plant_node returned {self.plant_returncode}\n{report}"


def fly(
    params_file: Path,
    domain: int,
    env: dict[str, str],
    log_dir: Path,
    *,
    overrides: dict[str, dict[str, str]] | None = None,
    nodes: tuple[str, ...] = CONTROL_NODES,
    timeout_s: float = 120.0,
) -> GraphRun:
    """Fly ``params_file`` with the four control nodes and an in-process collector; stop everything.

    The plant waits for the collector (``test_collector``) before t = 0, so every
    sample is heard. ``overrides`` maps a node name to its ``-p`` overrides.
    """
    overrides = overrides or {}
    collector = Collector(domain)
    waits = [n for n in nodes if n != "plant_node"] + ["test_collector"]
    plant_overrides = {"wait_for_nodes": "[" + ", ".join(waits) + "]", **overrides.get("plant_node", {})}
    specs = [NodeSpec(n, params_file, plant_overrides if n == "plant_node" else overrides.get(n, {})) for n in nodes]
    graph = NodeGraph(specs, log_dir=log_dir, env=env)
    graph.start()
    try:
        rc = graph.wait("plant_node", timeout_s)
    finally:
        exits = graph.stop()
    return GraphRun(exits=exits, plant_returncode=rc, collector=collector)


@pytest.fixture
def collectors() -> Iterator[list[Collector]]:
    """Collectors to close after the test."""
    made: list[Collector] = []
    yield made
    for c in made:
        c.close()
