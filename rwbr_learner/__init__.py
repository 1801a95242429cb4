"""Learner side of rwbr: RADP actor-critic cores (RS-, R-, S-TSMC) and the 25 Hz ROS node."""
