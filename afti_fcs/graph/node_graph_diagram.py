"""The README's picture of the node graph: a Mermaid flowchart drawn from afti_fcs/wire/topics.py.

Nodes are boxes and topics edge labels, every topic between the same two boxes
on one edge. Each :class:`~afti_fcs.wire.topics.Topic` names its publisher
(:func:`~afti_fcs.wire.topics.producers` adds the second reference source and
the standby controller); who subscribes is declared here, once
(:data:`SUBSCRIBERS`), and a test checks it against the subscriptions the node
modules make. Three kinds of edge keep the picture readable:

- ``==>`` the critical path of every sample, plant -> controller -> plant;
- ``-->`` the other inputs a node acts on (reference, failure, tick, detection, readiness, the recorder's
  progress, stick);
- ``-.->`` what only the recorder reads (it records every topic, so its edges
  from the loop's inputs are left out), and what every node publishes or reads
  (/clock, the run start, events, diagnostics), drawn to and from one "every
  node" box.

``afti-fcs params --readme README.md`` writes the block between
:data:`NODE_GRAPH_BEGIN` and :data:`NODE_GRAPH_END`, beside the topic and
parameter tables (:func:`afti_fcs.graph.params_files.readme_with_tables`), and
a test checks the README's block is current.
"""

from __future__ import annotations

from dataclasses import dataclass

from afti_fcs.wire import topics

NODE_GRAPH_BEGIN = "<!-- node graph: generated from afti_fcs/wire/topics.py by `afti-fcs params`; do not edit -->"
NODE_GRAPH_END = "<!-- end of node graph -->"

EVERY_NODE = "every_node"
"""The box standing for every node: /clock and the run start reach each, events and diagnostics come from each."""

ALL_PUBLISHERS = "all"
"""A :class:`~afti_fcs.wire.topics.Topic`'s publisher when every node publishes it."""

SUBSCRIBERS: dict[str, tuple[str, ...]] = {
    topics.MEASUREMENT.name: (topics.CONTROLLER_NODE, topics.FDI_NODE),
    topics.ACTUATOR_COMMAND.name: (topics.PLANT_NODE, topics.FDI_NODE),
    topics.APPLIED_COMMAND.name: (topics.FDI_NODE,),  # real time, computation_delay_s > 0
    topics.SURFACE_SENSORS.name: (topics.FDI_NODE,),  # surface_sensors: true
    topics.REFERENCE.name: (topics.CONTROLLER_NODE,),
    topics.FAILURE.name: (topics.PLANT_NODE, topics.CONTROLLER_NODE),
    topics.FAILURE_STATUS.name: (topics.PLANT_NODE, topics.CONTROLLER_NODE),  # lockstep
    topics.DETECTION.name: (topics.CONTROLLER_NODE,),  # real time, reconfigure_on: detector
    topics.FDI_STATUS.name: (topics.CONTROLLER_NODE,),  # lockstep, reconfigure_on: detector
    topics.TICK.name: topics.TICK_NODES,
    topics.READY.name: (topics.PLANT_NODE,),
    topics.RECORDER_PROGRESS.name: (topics.PLANT_NODE,),  # lockstep: the recorder paces the run
    topics.STICK.name: (topics.STICK_NODE,),
    topics.RUN_START.name: (EVERY_NODE,),  # real time: each node but the plant learns t = 0 from it
    topics.CLOCK_NAME: (EVERY_NODE,),  # use_sim_time
}
"""Who reads each topic, the recorder aside (it reads every one); a topic not listed only the recorder reads."""

CONTROLLER_READS_OWN: tuple[str, ...] = (topics.ACTUATOR_COMMAND.name, topics.GAINS.name)
"""What controller_node reads of its own topics (as ``controller_standby`` the primary's command and gains, as the
primary a standby's takeover gains): not drawn, a box has no edge to itself."""


CRITICAL_PATH: tuple[tuple[str, str, str], ...] = (
    (topics.PLANT_NODE, topics.CONTROLLER_NODE, topics.MEASUREMENT.name),
    (topics.CONTROLLER_NODE, topics.PLANT_NODE, topics.ACTUATOR_COMMAND.name),
)
"""Every sample's round trip, plant -> controller -> plant, as (source, target, topic)."""

_LABELS = {
    topics.CONTROLLER_NODE: f"{topics.CONTROLLER_NODE}<br/>(and {topics.CONTROLLER_STANDBY})",
    topics.RECORDER_NODE: f"{topics.RECORDER_NODE}<br/>(records every topic)",
    EVERY_NODE: "every node",
}

_ORDER = (
    topics.COMMAND_NODE, topics.STICK_NODE, topics.FAILURE_INJECTOR_NODE, topics.CONTROLLER_NODE, topics.PLANT_NODE,
    topics.FDI_NODE, topics.RECORDER_NODE,
)  # fmt: skip
"""Box order in the Mermaid source (Mermaid lays the boxes out by the edges): inputs, the loop, then the observers."""


@dataclass(frozen=True)
class Edge:
    """One arrow of the picture: the topics one box sends another.

    Attributes
    ----------
    source, target : str
        Box ids (node names, :data:`EVERY_NODE` or an outside publisher's id).
    arrow : str
        Mermaid arrow: ``==>`` (critical path), ``-->`` (an input acted on) or ``-.->`` (recorded or every node's).
    topics : tuple of str
        Topic names, in the order of :data:`afti_fcs.wire.topics.AFTI_TOPICS` (/clock last).
    """

    source: str
    target: str
    arrow: str
    topics: tuple[str, ...]

    def mermaid(self) -> str:
        """The edge as one Mermaid line, its topics one per label line."""
        return f'    {self.source} {self.arrow}|"{"<br/>".join(self.topics)}"| {self.target}'


def _box_id(publisher: str) -> str:
    """A Mermaid id for a publisher: a node's name, or an outside publisher's first word (``pilot``)."""
    if publisher == ALL_PUBLISHERS:
        return EVERY_NODE
    return publisher if publisher in topics.NODES else publisher.split()[0]


def publishers(topic: topics.Topic) -> tuple[str, ...]:
    """The boxes that publish ``topic``: its producers (a standby controller drawn as the controller).

    /afti/ready has three boxes: the recorder says on it that each topic it awaits has a publisher,
    the controller (and its standby) and fdi_node that each of their inputs has.
    """
    return tuple(_box_id(n) for n in topics.producers(topic) if n != topics.CONTROLLER_STANDBY)


def _all_topics() -> list[tuple[str, tuple[str, ...]]]:
    """Every topic of the graph by name with its publishing boxes, /clock last."""
    rows = [(t.name, publishers(t)) for t in topics.AFTI_TOPICS]
    return [*rows, (topics.CLOCK_NAME, (topics.PLANT_NODE,))]


def edges() -> list[Edge]:
    """Every arrow of the picture, topics between the same two boxes with the same arrow merged."""
    merged: dict[tuple[str, str, str], list[str]] = {}
    for name, sources in _all_topics():
        readers = SUBSCRIBERS.get(name, (topics.RECORDER_NODE,))
        for source in sources:
            for target in readers:
                if (source, target, name) in CRITICAL_PATH:
                    arrow = "==>"
                elif target == topics.RECORDER_NODE or EVERY_NODE in (source, target):
                    arrow = "-.->"
                else:
                    arrow = "-->"
                merged.setdefault((source, target, arrow), []).append(name)
    return [Edge(source, target, arrow, tuple(names)) for (source, target, arrow), names in merged.items()]


def boxes() -> dict[str, str]:
    """Box id -> label: every node of topics.NODES, then the outside publishers and the "every node" box."""
    out = {node: _LABELS.get(node, node) for node in _ORDER}
    out |= {node: _LABELS.get(node, node) for node in topics.NODES if node not in out}
    for topic in topics.AFTI_TOPICS:
        box = _box_id(topic.publisher)
        if box not in out and box != EVERY_NODE:
            out[box] = topic.publisher
    out[EVERY_NODE] = _LABELS[EVERY_NODE]
    return out


def node_graph_mermaid() -> str:
    """The picture as Mermaid ``flowchart LR`` source (no code fence)."""
    lines = ["flowchart LR"]
    for box, label in boxes().items():
        if box in topics.NODES:
            lines.append(f'    {box}["{label}"]')
        else:  # outside the package: a rounded box
            lines.append(f'    {box}(["{label}"])')
    lines += [edge.mermaid() for edge in edges()]
    return "\n".join(lines) + "\n"


def node_graph_block() -> str:
    """What the README holds between the node-graph markers: the fenced Mermaid picture."""
    return f"```mermaid\n{node_graph_mermaid()}```\n"
