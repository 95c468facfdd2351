"""``afti-fcs topics``, ``echo`` and ``live`` (Foxglove): the graph as a venv user without the ros2 CLI sees it."""

from __future__ import annotations

import json
import re
import signal
import struct
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

import pytest
import rclpy
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from sensor_msgs.msg import JointState

from afti_fcs.cli.main import main
from afti_fcs.wire import topics
from afti_fcs.wire.messages import diagnostic_array

pytestmark = [pytest.mark.graph, pytest.mark.usefixtures("ros_environ")]

RATE_HZ = 50.0
"""The stand-in plant's measurement rate: the loop's 1/T (T = 0.02 s, the thesis' sampling time)."""


@contextmanager
def stand_in_plant(domain: int, namespace: str = "", sign: float = 1.0) -> Iterator[Node]:
    """A stand-in plant_node in ``namespace`` publishing a measurement at 50 Hz and, latched, one failure record.

    The measurement's u counts 0, 1, 2 ... times ``sign``, so two stand-ins' messages tell apart.
    """
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = Node(topics.PLANT_NODE, namespace=namespace or None, context=context)
    measurement = node.create_publisher(JointState, topics.MEASUREMENT.relative, topics.MEASUREMENT.qos)
    latched = node.create_publisher(DiagnosticArray, topics.FAILURE.relative, topics.FAILURE.qos)
    latched.publish(diagnostic_array(0, "afti_fcs/failure", "right tail floating", {"surface": "right_tail"}))
    stop = threading.Event()

    def publish() -> None:
        k = 0
        while not stop.wait(1.0 / RATE_HZ):
            measurement.publish(JointState(name=["u", "a_np"], position=[sign * k, float("nan")]))
            k += 1

    thread = threading.Thread(target=publish, daemon=True)
    thread.start()
    try:
        yield node
    finally:
        stop.set()
        thread.join()
        node.destroy_node()
        context.try_shutdown()


@pytest.fixture
def plant(domain: int) -> Iterator[Node]:
    """The stand-in plant in the root namespace."""
    with stand_in_plant(domain) as node:
        yield node


@pytest.fixture
def two_aircraft(domain: int) -> Iterator[None]:
    """Stand-in plants at the root (u counting up) and in /jet2 (u counting down), on one domain."""
    with stand_in_plant(domain), stand_in_plant(domain, "/jet2", sign=-1.0):
        yield


def test_topics_lists_each_topic_with_its_type_publisher_and_rate(plant, capsys):
    assert main(["topics", "--json", "--window", "2"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    measurement = rows[topics.MEASUREMENT.name]
    assert measurement["types"] == [topics.MEASUREMENT.type_name]
    assert measurement["publishers"] == ["/plant_node"]
    # A loose band: the stand-in sleeps 20 ms between messages on a shared 2-core machine.
    assert 0.6 * RATE_HZ < measurement["rate_hz"] < 1.1 * RATE_HZ
    failure = rows[topics.FAILURE.name]
    assert failure["publishers"] == ["/plant_node"] and failure["rate_hz"] is None  # one latched message
    assert not any(p.startswith("/_") for r in rows.values() for p in r["publishers"])  # its own node is hidden


def test_the_table_has_a_row_per_topic(plant, capsys):
    assert main(["topics"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["topic", "type", "rate", "Hz", "subs", "publishers"]
    (row,) = [line for line in lines if line.startswith(topics.MEASUREMENT.name + " ")]
    assert row.split()[1] == topics.MEASUREMENT.type_name and row.split()[-1] == "/plant_node"


def test_topics_of_a_namespace_are_that_aircraft_s_only(two_aircraft, capsys):
    assert main(["topics", "--json", "--window", "1", "--namespace", "/jet2"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert set(rows) >= {"/jet2/afti/measurement", "/jet2/afti/failure"}
    assert all(name.startswith("/jet2/") for name in rows), sorted(rows)  # not the root's, nor /rosout
    assert rows["/jet2/afti/measurement"]["publishers"] == ["/jet2/plant_node"]


def test_echo_prints_yaml_documents_with_the_values_sent(plant, capsys):
    assert main(["echo", topics.MEASUREMENT.name, "--count", "3"]) == 0
    docs = [d for d in yaml.safe_load_all(capsys.readouterr().out) if d is not None]
    assert len(docs) == 3
    assert all(d["name"] == ["u", "a_np"] for d in docs)
    u = [d["position"][0] for d in docs]
    assert u == sorted(u) and len(set(u)) == 3  # consecutive messages, in order
    assert all(d["position"][1] != d["position"][1] for d in docs)  # NaN printed as YAML's .nan


def test_echo_of_a_latched_topic_shows_its_last_message(plant, capsys):
    """The failure record was sent once, before echo started: the offered QoS brings it."""
    assert main(["echo", topics.FAILURE.name, "--count", "1"]) == 0
    (doc,) = [d for d in yaml.safe_load_all(capsys.readouterr().out) if d is not None]
    (status,) = doc["status"]
    assert status["message"] == "right tail floating"
    assert {"key": "surface", "value": "right_tail"} in status["values"]


def test_echo_of_a_topic_nobody_publishes_is_one_line(plant, capsys):
    started = time.monotonic()
    assert main(["echo", "/afti/nothing", "--timeout", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("afti-fcs: error: no publisher of /afti/nothing within 1 s")
    assert topics.MEASUREMENT.name in err[0]  # it names the topics that have publishers
    assert time.monotonic() - started < 10.0


@pytest.mark.parametrize(
    "argv",
    [["topics", "--window", "0"], ["topics", "--window", "nan"], ["echo", "/x", "--count", "-1"],
     ["echo", "/x", "--timeout", "soon"]],
    ids=["zero-window", "nan-window", "negative-count", "word-timeout"],
)  # fmt: skip
def test_bad_arguments_are_refused_before_joining_the_graph(argv, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    assert "Traceback" not in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "why"),
    [(["topics", "--namespace", "jet2"], "it must lead with a '/'"),
     (["live", "--namespace", "/jet2/"], "must not end with a '/'"),
     (["play", "run.mcap", "--namespace", "/2jet"], "starts with a number")],
    ids=["relative", "trailing-slash", "digit"],
)  # fmt: skip
def test_a_bad_namespace_is_one_line_saying_why(argv, why, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    (line,) = [ln for ln in capsys.readouterr().err.splitlines() if "error:" in ln]
    assert f"argument --namespace: '{argv[-1]}' is not a ROS namespace" in line and why in line, line


def _foxglove_client(url: str):
    from websockets.sync.client import connect

    return connect(url, subprotocols=["foxglove.sdk.v1", "foxglove.websocket.v1"], open_timeout=10)


def _live_measurements(ros_env: dict[str, str], *args: str) -> tuple[list[JointState], str]:
    """Run ``afti-fcs live --port 0 ARGS`` and read three /afti/measurement messages as a Foxglove client does.

    The client must see the channel advertised with its ros2msg schema; returns the decoded messages and
    the command's stdout once SIGINT stopped it.
    """
    from rclpy.serialization import deserialize_message

    argv = [sys.executable, "-m", "afti_fcs.cli", "live", "--port", "0", "--duration", "60", *args]
    proc = subprocess.Popen(argv, env=ros_env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = proc.stdout.readline()
        match = re.search(r"ws://127\.0\.0\.1:(\d+)", first)
        assert match, first + proc.stderr.read() if proc.poll() is not None else first
        with _foxglove_client(f"ws://127.0.0.1:{match.group(1)}") as ws:
            channel = None
            deadline = time.monotonic() + 20.0
            while channel is None and time.monotonic() < deadline:
                frame = ws.recv(timeout=20.0)
                if isinstance(frame, str) and json.loads(frame).get("op") == "advertise":
                    advertised = json.loads(frame)["channels"]
                    channel = next((c for c in advertised if c["topic"] == topics.MEASUREMENT.name), None)
            assert channel is not None, "no advertisement of the measurement"
            assert (channel["encoding"], channel["schemaEncoding"]) == ("cdr", "ros2msg")
            assert channel["schemaName"] == topics.MEASUREMENT.type_name
            assert "string[] name" in channel["schema"] and "MSG: std_msgs/Header" in channel["schema"]
            ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 7, "channelId": channel["id"]}]}))
            decoded = []
            while len(decoded) < 3:
                frame = ws.recv(timeout=20.0)
                if isinstance(frame, bytes) and frame[0] == 0x01:  # messageData: op, subscription id, time, payload
                    (subscription,) = struct.unpack_from("<I", frame, 1)
                    assert subscription == 7
                    decoded.append(deserialize_message(frame[13:], JointState))
    finally:
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    assert re.search(r"relayed \d+ messages on \d+ topics", out), out
    return decoded, first + out


def test_live_serves_the_measurement_to_a_foxglove_client(plant, ros_env):
    """``afti-fcs live``: a WebSocket client sees the channel advertised and decodes the CDR it is sent."""
    decoded, _out = _live_measurements(ros_env)
    assert all(list(m.name) == ["u", "a_np"] for m in decoded)
    u = [m.position[0] for m in decoded]
    assert u == sorted(u) and len(set(u)) == 3


def test_live_in_a_namespace_serves_that_aircraft_under_the_graph_s_names(two_aircraft, ros_env):
    """``--namespace /jet2``: /jet2/afti/measurement (u counting down) on the layout's /afti/measurement channel."""
    decoded, out = _live_measurements(ros_env, "--namespace", "/jet2")
    u = [m.position[0] for m in decoded]
    assert u == sorted(u, reverse=True) and len(set(u)) == 3 and max(u) <= 0.0, u  # jet2's, not the root's
    assert "serving" in out and " of /jet2 on ws://" in out
    assert "relaying /jet2/afti/measurement as /afti/measurement" in out


def test_the_shipped_foxglove_layout_is_current_and_plots_topics_that_exist():
    from afti_fcs.core.data_files import config_dir
    from afti_fcs.graph.live_view import LAYOUT_FILE, layout_json

    shipped = (config_dir() / LAYOUT_FILE).read_text(encoding="utf-8")
    assert shipped == layout_json(), "config/foxglove is stale: run afti-fcs params --out config/params"
    paths = re.findall(r'"value": "(/[^".\[]+)', shipped)
    known = {t.name for t in topics.AFTI_TOPICS}
    assert paths and set(paths) <= known
    # The thesis' longitudinal figure pair: A_np (measurement index 1) beside its command (reference index 1).
    assert '"/afti/measurement.position[1]"' in shipped and '"/afti/reference.position[1]"' in shipped
