"""What ``afti-fcs play`` chooses to play from a recording (no middleware here)."""

from __future__ import annotations

import pytest
from rclpy.serialization import serialize_message

from afti_fcs.recording.playback import PlaybackError, select
from afti_fcs.recording.reader import open_recording
from afti_fcs.recording.writer import Rosbag2McapWriter
from afti_fcs.wire import topics
from afti_fcs.wire.messages import MEASUREMENT_NAMES, joint_state


def _recording(path, names):
    with Rosbag2McapWriter(path) as writer:
        for name in names:
            writer.add_topic(name, topics.MEASUREMENT.type_name, [topics.MEASUREMENT.qos])
            data = serialize_message(joint_state(0, MEASUREMENT_NAMES, [0.0] * 14))
            writer.write(name, data, log_time_ns=1, publish_time_ns=1)
    return open_recording(path)


def test_what_the_recorder_refused_is_played_only_when_named(tmp_path):
    refused = topics.refused_name(topics.MEASUREMENT.name)
    rec = _recording(tmp_path / "r.mcap", [topics.MEASUREMENT.name, refused, topics.CLOCK_NAME])
    assert select(rec, None) == [topics.MEASUREMENT.name, topics.CLOCK_NAME]  # sorted
    assert select(rec, [refused]) == [refused]


def test_a_recording_of_nothing_but_refused_messages_has_nothing_to_play(tmp_path):
    rec = _recording(tmp_path / "r.mcap", [topics.refused_name(topics.MEASUREMENT.name)])
    left = r"no messages to play but what the recorder refused \(/afti/refused/measurement; name it in --topics\)$"
    with pytest.raises(PlaybackError, match=left):
        select(rec, None)
