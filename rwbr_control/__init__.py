"""Controller side of rwbr: the TSMC of eq. 5 (pure numpy core) and its 50 Hz ROS node."""
