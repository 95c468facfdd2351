"""Topic names and senders: ``in_namespace`` against a node placed there as the launcher places it; whose
messages the recorder records under each topic."""

from __future__ import annotations

import pytest
import rclpy
from rclpy.node import Node

from afti_fcs.wire import topics


@pytest.mark.graph
@pytest.mark.parametrize("namespace", ["/jet2", "/fleet/jet2"])
def test_each_graph_topic_is_where_a_node_in_the_namespace_creates_it(domain, namespace):
    """A node run with the launcher's arguments (``-r __ns:=NS -r /clock:=clock``) resolves its relative names there."""
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    try:
        args = ["--ros-args", "-r", f"__ns:={namespace}", "-r", topics.NAMESPACED_CLOCK_REMAP]
        node = Node("where", context=context, cli_args=args, start_parameter_services=False)
        try:
            for name in topics.RECORDED_TOPIC_NAMES:
                assert topics.in_namespace(name, namespace) == node.resolve_topic_name(topics.relative(name)), name
        finally:
            node.destroy_node()
    finally:
        context.try_shutdown()


def test_the_root_and_foreign_names_stay_as_given():
    assert topics.in_namespace(topics.MEASUREMENT.name, "") == "/afti/measurement"
    assert topics.in_namespace(topics.CLOCK_NAME, "/") == "/clock"
    assert topics.in_namespace("/tf", "/jet2") == "/tf"  # not the graph's: as the recorder keeps it
    assert topics.in_namespace(topics.DIAGNOSTICS.name, "/jet2") == "/jet2/diagnostics"
    # what a recorder kept apart plays back into the aircraft it was recorded from, not at the root
    refused = topics.refused_name(topics.ACTUATOR_COMMAND.name)
    assert topics.in_namespace(refused, "/jet2") == "/jet2/afti/refused/actuator_command"
    assert topics.in_namespace("/afti/refusedx", "/jet2") == "/afti/refusedx"  # not under the prefix


def test_the_recorder_takes_each_topic_from_the_nodes_that_publish_it_and_no_one_else():
    """Every publisher of the package is a producer of what it publishes (else its messages would go apart)."""
    controller_topics = {t.name for t in topics.AFTI_TOPICS if t.publisher == topics.CONTROLLER_NODE}
    assert controller_topics >= {"/afti/actuator_command", "/afti/controller/gains"}
    for topic in topics.AFTI_TOPICS:
        producers = topics.recorded_producers(topic)
        if topic in (topics.DIAGNOSTICS, topics.STICK):
            assert producers is None  # any ROS node may report; any joystick driver may steer
            continue
        named = set(topics.NODES) if topic is topics.EVENTS else {topic.publisher}
        if topic.name in controller_topics:
            named.add(topics.CONTROLLER_STANDBY)  # it publishes all of them once it took over
        assert named | {topics.PLAYER_NODE} <= set(producers), topic.name
        assert {"rogue_node", topics.FORCED_PLAYER_NODE}.isdisjoint(producers), topic.name
    assert topics.STICK_NODE in topics.recorded_producers(topics.REFERENCE)  # Race's blended stick
    ready = set(topics.recorded_producers(topics.READY))
    assert {topics.CONTROLLER_NODE, topics.CONTROLLER_STANDBY, topics.FDI_NODE, topics.RECORDER_NODE} <= ready
    assert topics.refused_name(topics.ACTUATOR_COMMAND.name) == "/afti/refused/actuator_command"
