"""Plant side of rwbr: the roll dynamics of eq. 1 (pure numpy core) and its ROS adapters."""
