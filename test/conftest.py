"""Session-wide test set-up: DDS discovery stays on this machine for every rclpy context of the tests."""

import os

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
