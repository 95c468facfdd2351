"""Numerical core: numpy/scipy only, no ROS import (a test checks this)."""
