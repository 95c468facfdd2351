"""A live view of a running graph in Foxglove (``afti-fcs live``) and the layout that plots the thesis' channels.

The ros2 CLI, rqt and PlotJuggler are not on PyPI; Foxglove is what ROS 2 users
reach for, and ``foxglove-sdk`` is. :func:`serve` joins the graph of the
environment's ``ROS_DOMAIN_ID`` as a hidden node (publishing nothing, so no
node's sender check is involved), subscribes to every afti topic and /clock as
its publishers appear, with the QoS they offer (rosbag2's adaptation), and
relays each message's CDR bytes as they are on a Foxglove WebSocket channel
of ``cdr`` encoding with the type's full ``ros2msg`` schema, the same schema
text the recorder writes into MCAP files. The server listens on 127.0.0.1
only.

:func:`thesis_layout` is the Foxglove layout shipped as
``config/foxglove/afti_fcs_layout.json`` (written by ``afti-fcs params``): the
thesis' channels (outputs against their commands, surfaces, integrators,
timing, events and diagnostics), angles in degrees through Foxglove's
``@degrees`` path modifier so they read as the thesis' figures do; the
accelerations stay in m/s^2 (the topics' SI; 1 g = 9.81456 m/s^2).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from afti_fcs.core.errors import AftiError
from afti_fcs.core.units import OUTPUT_NAMES, STATE_NAMES, SURFACE_NAMES
from afti_fcs.wire import topics
from afti_fcs.wire.messages import MEASUREMENT_NAMES, TIMING_NAMES

DEFAULT_PORT = 8765
"""Foxglove's default WebSocket port."""

LAYOUT_FILE = Path("foxglove") / "afti_fcs_layout.json"
"""The layout's place under config/."""

DEFAULT_TOPICS = topics.RECORDED_TOPIC_NAMES
"""What ``afti-fcs live`` serves unless told otherwise: what the recorder records."""

_TYPES = topics.TYPE_NAMES

SUBSCRIBE_POLL_S = 0.5
"""How often the graph is looked at for topics that got a publisher (s)."""

_ANGLES = frozenset({"q", "p", "r", "theta", "alpha", "phi", "beta"})
"""Entries in rad or rad/s: plotted in degrees."""


class LiveViewError(AftiError):
    """The live view cannot start (the port is taken, an unknown topic)."""


# -- the layout ---------------------------------------------------------------------------


def _series(topic: str, names: Sequence[str], name: str, label: str, field: str = "position"):
    import foxglove.layouts as fl

    degrees = ".@degrees" if name in _ANGLES or name.removeprefix("d_") in _ANGLES else ""
    return fl.PlotSeries(value=f"{topic}.{field}[{names.index(name)}]{degrees}", label=label)


def _plot(title: str, series: list) -> Any:
    import foxglove.layouts as fl

    return fl.PlotPanel(title=title, config=fl.PlotConfig(paths=series))


def _output_plot(name: str, unit: str) -> Any:
    """One thesis output against its command (Figures 5-1 ff.: the response and the command)."""
    return _plot(
        f"{name} ({unit})",
        [
            _series(topics.MEASUREMENT.name, MEASUREMENT_NAMES, name, name),
            _series(topics.REFERENCE.name, OUTPUT_NAMES, name, f"{name} command"),
        ],
    )


def _row(panels: list, direction: str = "row") -> Any:
    import foxglove.layouts as fl

    return fl.SplitContainer(direction=direction, items=[fl.SplitItem(content=p) for p in panels])


def _axis_tab(first: tuple[str, str], second: tuple[str, str], third: tuple[str, str], angles: tuple[str, str]):
    """Three outputs (name, unit) against their commands and two state angles (deg): one axis' tab."""
    states = _plot(f"{', '.join(angles)} (deg)", [_series(topics.STATE.name, STATE_NAMES, a, a) for a in angles])
    return _row([
        _row([_output_plot(*first), _output_plot(*second)], "column"),
        _row([_output_plot(*third), states], "column"),
    ])  # fmt: skip


def thesis_layout() -> Any:
    """The Foxglove layout of the thesis' channels (a ``foxglove.layouts.Layout``)."""
    import foxglove.layouts as fl

    longitudinal = _axis_tab(("a_np", "m/s^2"), ("q", "deg/s"), ("u", "m/s"), ("theta", "alpha"))
    lateral = _axis_tab(("p", "deg/s"), ("r", "deg/s"), ("a_yp", "m/s^2"), ("phi", "beta"))
    angles = [s for s in SURFACE_NAMES if s != "thrust"]
    surfaces = _row([
        _plot("surface positions (deg)", [
            fl.PlotSeries(value=f"{topics.SURFACES.name}.position[{SURFACE_NAMES.index(s)}].@degrees", label=s)
            for s in angles
        ]),
        _plot("surface rates (deg/s)", [
            fl.PlotSeries(value=f"{topics.SURFACES.name}.velocity[{SURFACE_NAMES.index(s)}].@degrees", label=s)
            for s in angles
        ]),
    ], "column")  # fmt: skip
    controller = _row([
        _plot("integrator z (SI s)", [
            fl.PlotSeries(value=f"{topics.INTEGRATOR.name}.position[{i}]", label=name)
            for i, name in enumerate(OUTPUT_NAMES)
        ]),
        _plot("controller timing (s)", [
            fl.PlotSeries(value=f"{topics.TIMING.name}.position[{TIMING_NAMES.index(n)}]", label=n)
            for n in ("period_s", "compute_s", "latency_s")
        ]),
    ], "column")  # fmt: skip
    health = _row([
        fl.DiagnosticsSummaryPanel(config=fl.DiagnosticsSummaryConfig(topic_to_render=topics.DIAGNOSTICS.name)),
        fl.RawMessagesPanel(config=fl.RawMessagesConfig(topic_path=topics.EVENTS.name)),
    ])  # fmt: skip
    return fl.Layout(
        content=fl.TabContainer(
            tabs=[
                fl.TabItem(title="Longitudinal", content=longitudinal),
                fl.TabItem(title="Lateral", content=lateral),
                fl.TabItem(title="Surfaces", content=surfaces),
                fl.TabItem(title="Controller", content=controller),
                fl.TabItem(title="Events and diagnostics", content=health),
            ]
        )
    )


def layout_json() -> str:
    """The layout as the JSON file Foxglove imports (Layouts > Import from file)."""
    import json

    return json.dumps(json.loads(thesis_layout().to_json()), indent=2) + "\n"


def write_layout(config: Path) -> Path:
    """Write :func:`layout_json` under ``config`` (the package's config/); return the path."""
    path = config / LAYOUT_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(layout_json(), encoding="utf-8")
    return path


# -- the server ---------------------------------------------------------------------------


class Bridge:
    """Relays the graph's messages to Foxglove channels, subscribing to each topic once it has a publisher.

    Parameters
    ----------
    node : rclpy.node.Node
        The node that subscribes.
    context : foxglove.Context
        The Foxglove context the channels log into (the server's).
    names : sequence of str
        Topics to relay (each a known afti topic or /clock).
    namespace : str
        The graph's namespace (``/jet2``; ``""`` the root): each topic is read
        there and relayed under the graph's own name (``/afti/measurement``),
        which the layout plots.
    """

    def __init__(self, node: Any, context: Any, names: Sequence[str], namespace: str = "") -> None:
        unknown = [n for n in names if n not in _TYPES]
        if unknown:
            raise LiveViewError(f"unknown topic(s) {', '.join(unknown)}; expected some of {', '.join(DEFAULT_TOPICS)}")
        self.node = node
        self.context = context
        self.namespace = namespace
        self.pending = list(names)
        self.channels: dict[str, Any] = {}
        self.relayed: dict[str, int] = {}

    def subscribe_new(self) -> list[str]:
        """Subscribe to the pending topics that have a publisher now; return them."""
        import foxglove
        from rclpy.event_handler import SubscriptionEventCallbacks

        from afti_fcs.recording.reader import message_class
        from afti_fcs.recording.schemas import message_definition

        added = []
        for name in list(self.pending):
            wire = topics.in_namespace(name, self.namespace)
            qos = topics.offered_qos((i.qos_profile for i in self.node.get_publishers_info_by_topic(wire)), 100)
            if qos is None:
                continue
            type_name = _TYPES[name]
            schema = foxglove.Schema(name=type_name, encoding="ros2msg", data=message_definition(type_name).encode())
            channel = foxglove.Channel(name, schema=schema, message_encoding="cdr", context=self.context)
            self.channels[name] = channel
            self.relayed[name] = 0

            def relay(data: bytes, channel=channel, name=name) -> None:
                channel.log(data, log_time=time.time_ns())
                self.relayed[name] += 1

            quiet = SubscriptionEventCallbacks(use_default_callbacks=False)  # no QoS warnings per topic
            self.node.create_subscription(message_class(type_name), wire, relay, qos, raw=True, event_callbacks=quiet)
            self.pending.remove(name)
            added.append(name)
        return added


def serve(
    *,
    port: int = DEFAULT_PORT,
    names: Sequence[str] = DEFAULT_TOPICS,
    duration_s: float | None = None,
    namespace: str = "",
    log: Callable[[str], None] = print,
) -> dict[str, int]:
    """Serve the graph's topics on ws://127.0.0.1:``port`` until SIGINT/SIGTERM (or ``duration_s``).

    ``port`` 0 takes a free one (the first line logged names it); ``namespace``
    (``/jet2``) serves the graph there, under the graph's own topic names. Returns
    the number of messages relayed per topic.
    """
    import foxglove

    from afti_fcs.graph.introspection import graph_session
    from afti_fcs.wire.stop_signals import stop_on_signals

    context = foxglove.Context()
    try:
        server = foxglove.start_server(name="afti_fcs", host="127.0.0.1", port=port, context=context)
    except Exception as exc:  # noqa: BLE001 -- the SDK raises its own error types (a taken port)
        raise LiveViewError(f"cannot serve on 127.0.0.1:{port}: {exc}") from None
    try:
        with stop_on_signals() as stop, graph_session() as (node, spin_for):
            bridge = Bridge(node, context, names, namespace)
            where = "" if topics.is_root(namespace) else f" of {namespace}"
            log(f"serving {len(names)} topics{where} on ws://127.0.0.1:{server.port} (Foxglove: Open connection > "
                f"Foxglove WebSocket; layout: config/{LAYOUT_FILE}); Ctrl-C stops")  # fmt: skip
            end = None if duration_s is None else time.monotonic() + duration_s
            while not stop.is_set() and (end is None or time.monotonic() < end):
                for name in bridge.subscribe_new():
                    wire = topics.in_namespace(name, namespace)
                    log(f"relaying {wire}" if wire == name else f"relaying {wire} as {name}")
                spin_for(SUBSCRIBE_POLL_S)
            return dict(bridge.relayed)
    finally:
        server.stop()
