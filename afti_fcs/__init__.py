"""AFTI/F-16 digital flight-control loop with a failed control surface.

Reproduces Eslinger (1984), AFIT/GE/ENG/84D-28, as a numerical core
(:mod:`afti_fcs.core`) and ROS 2 nodes (:mod:`afti_fcs.nodes`).
"""

__version__ = "0.1.0"
