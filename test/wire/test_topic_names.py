"""Where a graph's topics are in a namespace: ``in_namespace`` against a node placed there as the launcher places it."""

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
