"""The README's node-graph picture: every node and topic of topics.py, wired as the node modules wire them, current."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from afti_fcs.graph import node_graph_diagram as diagram
from afti_fcs.wire import topics

REPO = Path(__file__).resolve().parents[2]
NODES_DIR = REPO / "afti_fcs" / "nodes"
BOX = re.compile(r"^    (\w+)(?:\[|\(\[)")
EDGE = re.compile(r'^    (\w+) (==>|-->|-\.->)\|"([^"]*)"\| (\w+)$')


def _topic_name(expr: ast.expr) -> str | None:
    """The topic ``topics.X`` (``.name``, ``.relative``) or ``topics.CLOCK_NAME`` stands for, else None."""
    if isinstance(expr, ast.Attribute) and expr.attr in ("name", "relative"):
        expr = expr.value
    if isinstance(expr, ast.Attribute) and isinstance(expr.value, ast.Name) and expr.value.id == "topics":
        value = getattr(topics, expr.attr)
        return value.name if isinstance(value, topics.Topic) else value
    return None


def _wiring(module: str) -> tuple[set[str], set[str]]:
    """(subscribed, published) topic names of a node module, read from its source with ``ast``."""
    tree = ast.parse((NODES_DIR / f"{module}.py").read_text(encoding="utf-8"))
    subscribed, published = set(), set()
    for call in ast.walk(tree):
        if not (isinstance(call, ast.Call) and isinstance(call.func, ast.Attribute)):
            continue
        position = {"subscribe": 0, "create_subscription": 1, "create_publisher": 1}.get(call.func.attr)
        if position is None or len(call.args) <= position:
            continue
        name = _topic_name(call.args[position])
        if name is not None:
            (published if call.func.attr == "create_publisher" else subscribed).add(name)
    return subscribed, published


def _lines() -> list[str]:
    return diagram.node_graph_mermaid().splitlines()


def _edges() -> list[tuple[str, str, list[str], str]]:
    return [(m[1], m[2], m[3].split("<br/>"), m[4]) for line in _lines() if (m := EDGE.match(line))]


def test_the_picture_is_a_left_to_right_flowchart_of_boxes_and_labelled_edges():
    lines = _lines()
    assert lines[0] == "flowchart LR"
    boxes = [m[1] for line in lines if (m := BOX.match(line))]
    edges = _edges()
    assert len(boxes) + len(edges) == len(lines) - 1, "a line that is neither a box nor a labelled edge"
    assert len(set(boxes)) == len(boxes)
    assert {end for source, _, _, target in edges for end in (source, target)} <= set(boxes)


def test_every_node_is_a_box():
    boxes = {m[1] for line in _lines() if (m := BOX.match(line))}
    assert set(topics.NODES) <= boxes
    # the standby is controller_node under another name: named in the controller's box
    assert topics.CONTROLLER_STANDBY in diagram.boxes()[topics.CONTROLLER_NODE]


def test_every_topic_is_on_an_edge():
    on_edges = {name for _, _, names, _ in _edges() for name in names}
    assert on_edges == set(topics.RECORDED_TOPIC_NAMES)


def test_the_critical_path_is_the_plant_controller_round_trip():
    thick = {(source, target, tuple(names)) for source, arrow, names, target in _edges() if arrow == "==>"}
    assert thick == {
        (topics.PLANT_NODE, topics.CONTROLLER_NODE, (topics.MEASUREMENT.name,)),
        (topics.CONTROLLER_NODE, topics.PLANT_NODE, (topics.ACTUATOR_COMMAND.name,)),
    }


def test_a_topic_only_the_recorder_reads_goes_to_the_recorder():
    recorded_only = set(topics.RECORDED_TOPIC_NAMES) - set(diagram.SUBSCRIBERS)
    to_recorder = {name for _, _, names, target in _edges() if target == topics.RECORDER_NODE for name in names}
    assert to_recorder == recorded_only
    assert topics.STATE.name in recorded_only  # the truth, published for the record only


@pytest.mark.parametrize("node", [n for n in topics.NODES if n != topics.RECORDER_NODE])
def test_the_subscriptions_drawn_are_the_node_modules(node):
    subscribed, _ = _wiring(node)
    drawn = {name for name, readers in diagram.SUBSCRIBERS.items() if node in readers}
    if node == topics.CONTROLLER_NODE:
        drawn |= set(diagram.CONTROLLER_READS_OWN)
    assert subscribed == drawn


@pytest.mark.parametrize("node", topics.NODES)
def test_the_publishers_drawn_are_the_node_modules(node):
    _, published = _wiring(node)
    drawn = {name for source, _, names, _ in _edges() if source == node for name in names}
    assert published == drawn


def test_what_every_node_sends_and_reads_is_the_base_nodes():
    subscribed, published = _wiring("base")
    from_every = {name for source, _, names, _ in _edges() if source == diagram.EVERY_NODE for name in names}
    to_every = {name for _, _, names, target in _edges() if target == diagram.EVERY_NODE for name in names}
    assert published == from_every == {topics.EVENTS.name, topics.DIAGNOSTICS.name}
    # /clock reaches every node through rclpy's use_sim_time, not a subscription of ours
    assert subscribed | {topics.CLOCK_NAME} == to_every


def test_the_readme_block_is_current():
    text = (REPO / "README.md").read_text(encoding="utf-8")
    begin = text.index(diagram.NODE_GRAPH_BEGIN) + len(diagram.NODE_GRAPH_BEGIN)
    block = text[begin : text.index(diagram.NODE_GRAPH_END)]
    assert block.strip() == diagram.node_graph_block().strip(), "run `afti-fcs params --readme README.md`"
