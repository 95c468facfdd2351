"""MCAP recording, reading and batch export of afti_fcs runs (rosbag2-compatible files).

:mod:`~afti_fcs.recording.schemas` builds the ``ros2msg`` definitions,
:mod:`~afti_fcs.recording.writer` writes the file as rosbag2's MCAP storage
plugin does, :mod:`~afti_fcs.recording.reader` reads finished and unfinished
files back into arrays in the thesis' units.
"""
