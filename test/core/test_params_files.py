"""The committed ROS 2 params files are what the thesis tables generate, block for block."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import pytest
import yaml

from afti_fcs.params_files import write_all

REPO = Path(__file__).resolve().parents[2]
PARAMS = REPO / "config" / "params"
NODES = {"plant_node", "controller_node", "command_node", "failure_injector_node"}
FLIGHT_CONDITIONS = ("0.9M", "0.6M", "1.6M", "0.3M")
MANEUVERS = (
    "g_command",
    "pitch_pointing",
    "longitudinal_translation",
    "roll",
    "sideforce",
    "yaw_pointing",
    "lateral_translation",
)
# 7 maneuvers x 4 flight conditions x {healthy, failed} (Tables 5-1..5-14, D-1..D-42).
CASE_IDS = [f"{fc}_{m}_{kind}" for fc in FLIGHT_CONDITIONS for m in MANEUVERS for kind in ("healthy", "failed")]


@pytest.fixture(scope="module")
def generated(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("params")
    write_all(out)
    return out


def _relative_files(directory: Path) -> list[str]:
    return sorted(str(p.relative_to(directory)) for p in directory.rglob("*.yaml"))


def test_committed_files_are_the_generated_ones(generated):
    names = _relative_files(generated)
    assert [f for f in names if f.startswith("cases/")] == [
        f for f in _relative_files(PARAMS) if f.startswith("cases/")
    ]
    # demo/ may also hold hand-written scenarios (e.g. the stick-blending demo); every generated one is there.
    assert {f for f in names if f.startswith("demo/")} <= {f for f in _relative_files(PARAMS) if f.startswith("demo/")}
    for name in names:
        assert (PARAMS / name).read_bytes() == (generated / name).read_bytes(), f"{name} differs: run `afti-fcs params`"


def test_there_are_56_case_files():
    assert sorted(p.stem for p in (PARAMS / "cases").glob("*.yaml")) == sorted(CASE_IDS)
    assert len(CASE_IDS) == 56


@cache
def _thesis(fc: str) -> dict:
    return yaml.safe_load((REPO / "config" / "cases" / f"{fc}.yaml").read_text(encoding="utf-8"))


def _params(path: Path) -> dict:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


@pytest.mark.parametrize("name", ["g_command_failure_lockstep.yaml", "g_command_failure_realtime.yaml"])
def test_demo_file_has_the_four_node_blocks(name):
    data = _params(PARAMS / "demo" / name)
    assert set(data) == NODES
    assert all(set(block) == {"ros__parameters"} for block in data.values())


@pytest.mark.parametrize("case_id", CASE_IDS)
def test_case_file_carries_the_thesis_design(case_id):
    fc, rest = case_id.split("_", 1)
    maneuver, kind = rest.rsplit("_", 1)
    data = _params(PARAMS / "cases" / f"{case_id}.yaml")
    assert set(data) == NODES
    assert all(set(block) == {"ros__parameters"} for block in data.values())
    controller = data["controller_node"]["ros__parameters"]
    assert controller["flight_condition"] == fc
    assert controller["maneuver"] == maneuver
    assert controller["initial_model"] == kind
    table = _thesis(fc)["cases"][maneuver]
    # Both designs (the run's and the one it reconfigures to) come from the tables as the thesis used them.
    for model in ("healthy", "failed"):
        row = table[model]
        design = controller[model]
        assert design["alpha_bar"] == float(row["alpha_bar"])
        assert design["epsilon"] == float(row["epsilon"])
        assert design["sigma"] == [float(s) for s in row["sigma"]]
    assert controller["sampling_time_s"] == float(table[kind]["sampling_time_s"])
    for node in NODES:
        assert data[node]["ros__parameters"]["sampling_time_s"] == float(table[kind]["sampling_time_s"])
    assert data["command_node"]["ros__parameters"]["segments"]["maneuvers"] == [maneuver]
    assert data["plant_node"]["ros__parameters"]["initial_model"] == kind
